// Validates .glb files with the Khronos glTF Validator and fails on any error or warning.
//   node validate.mjs FILE_OR_DIR...
// Prints one line per file with a problem, then "validator: N passed, N failed".
import { readFileSync, readdirSync, statSync } from "node:fs";
import { join } from "node:path";
import validator from "gltf-validator";

function collect(path, out) {
  if (statSync(path).isDirectory()) {
    for (const name of readdirSync(path).sort()) collect(join(path, name), out);
  } else if (path.endsWith(".glb") || path.endsWith(".gltf")) {
    out.push(path);
  }
}

const files = [];
for (const arg of process.argv.slice(2)) collect(arg, files);
if (files.length === 0) {
  console.error("validate.mjs: no .glb files given");
  process.exit(2);
}
let passed = 0, failed = 0;
for (const file of files) {
  const report = await validator.validateBytes(new Uint8Array(readFileSync(file)), {
    maxIssues: 0,
    writeTimestamp: false,
    ignoredIssues: [],
  });
  const { numErrors, numWarnings, messages } = report.issues;
  if (numErrors === 0 && numWarnings === 0) {
    passed++;
  } else {
    failed++;
    const shown = messages.filter((m) => m.severity <= 1).slice(0, 5)
      .map((m) => `${m.code} ${m.pointer ?? m.offset ?? ""}: ${m.message}`).join("; ");
    console.log(`${file}: ${numErrors} errors, ${numWarnings} warnings: ${shown}`);
  }
}
console.log(`validator: ${passed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
