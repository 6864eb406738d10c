// The studio in a real browser (Debian's Chromium, headless, driven by playwright-core):
// starts `creature studio` on a free port, loads the page and checks what a designer does.
//   node crates/creature-studio/web/test/browser.mjs --bin PATH/TO/creature \
//        [--validator tools/gltf-validate/validate.mjs] [--screenshot docs/studio.png]
// Uses node's test runner: prints its summary, exits non-zero on any failure.

import { test, after, before } from 'node:test';
import assert from 'node:assert/strict';
import { spawn, spawnSync } from 'node:child_process';
import { mkdtempSync, existsSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { chromium } from 'playwright-core';

const { values: args } = parseArgs({
  options: {
    bin: { type: 'string' },
    validator: { type: 'string', default: 'tools/gltf-validate/validate.mjs' },
    screenshot: { type: 'string' },
    chromium: { type: 'string', default: '/usr/bin/chromium' },
  },
});
if (!args.bin) throw new Error('--bin PATH/TO/creature is required');

const FLAGS = [
  '--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--ignore-gpu-blocklist',
  '--disable-dev-shm-usage', '--no-first-run', '--disable-background-networking', '--disable-component-update',
  '--proxy-server=direct://', '--proxy-bypass-list=*',
];

let server;
let browser;
let page;
let url;
const problems = [];

/** Starts the studio on any free port and resolves with its address. */
function startStudio() {
  return new Promise((resolve, reject) => {
    server = spawn(args.bin, ['studio', '--port', '0'], { stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    server.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:\d+\//);
      if (m) resolve(m[0]);
    });
    server.stderr.on('data', (d) => process.stderr.write(d));
    server.on('exit', (code) => reject(new Error(`creature studio exited (${code}): ${out}`)));
    setTimeout(() => reject(new Error(`no address from creature studio: ${out}`)), 20000);
  });
}

const studio = (expr) => page.evaluate(expr);

before(async () => {
  url = await startStudio();
  browser = await chromium.launch({ executablePath: args.chromium, headless: true, args: FLAGS });
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
  page = await context.newPage();
  page.on('console', (m) => {
    if (m.type() === 'error') problems.push(`console: ${m.text()}`);
  });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  await page.goto(`${url}?seed=7`);
  await page.waitForFunction(() => window.__studio && window.__studio.ready && window.__studio.frames > 10, null, { timeout: 60000 });
});

after(async () => {
  await browser?.close();
  server?.kill();
});

/** Pixels of the canvas that differ from the same view with the creature hidden. */
async function creaturePixels() {
  return page.evaluate(async () => {
    const s = window.__studio;
    const grab = () => {
      const c = document.getElementById('canvas');
      const tmp = document.createElement('canvas');
      tmp.width = c.width;
      tmp.height = c.height;
      const ctx = tmp.getContext('2d');
      ctx.drawImage(c, 0, 0);
      return ctx.getImageData(0, 0, c.width, c.height).data;
    };
    s.freeze(true);
    s.render();
    const shown = grab();
    s.setModelVisible(false);
    s.render();
    const hidden = grab();
    s.setModelVisible(true);
    s.freeze(false);
    let differ = 0;
    let colours = new Set();
    for (let i = 0; i < shown.length; i += 4) {
      const d = Math.abs(shown[i] - hidden[i]) + Math.abs(shown[i + 1] - hidden[i + 1]) + Math.abs(shown[i + 2] - hidden[i + 2]);
      if (d > 30) differ++;
      if (i % 64 === 0) colours.add((shown[i] << 16) | (shown[i + 1] << 8) | shown[i + 2]);
    }
    return { differ, total: shown.length / 4, colours: colours.size };
  });
}

test('the page loads with no console error and streams poses', async () => {
  const s = await studio(() => ({ frames: window.__studio.frames, errors: window.__studio.errors }));
  assert.ok(s.frames > 10, `frames ${s.frames}`);
  assert.deepEqual(s.errors, []);
  assert.deepEqual(problems, []);
});

test('the canvas is not blank and shows the creature', async () => {
  const p = await creaturePixels();
  assert.ok(p.colours > 50, `only ${p.colours} colours: blank canvas`);
  assert.ok(p.differ > 0.005 * p.total, `the creature covers ${p.differ} of ${p.total} pixels`);
});

test('pressing W walks the creature forward (the streamed root moves)', async () => {
  const before = await studio(() => window.__studio.root.slice());
  await page.locator('#canvas').click();
  for (let i = 0; i < 4; i++) await page.keyboard.press('w');
  await page.waitForTimeout(2000);
  const after = await studio(() => window.__studio.root.slice());
  const moved = Math.hypot(after[0] - before[0], after[2] - before[2]);
  assert.ok(moved > 0.3, `root moved ${moved} m: ${before} -> ${after}`);
  // The bone the stream drives carries the skinned mesh with it.
  const bone = await studio(() => window.__studio.rootBone());
  assert.ok(Math.hypot(bone[0] - after[0], bone[2] - after[2]) < 0.5, `root bone ${bone}, stream ${after}`);
});

test('moving a slider rebuilds a different mesh', async () => {
  const before = await studio(() => ({ size: window.__studio.meshSize(), builds: window.__studio.builds }));
  await page.evaluate(() => {
    const input = document.querySelector('input[data-path="scale"]');
    input.value = input.value > 1.2 ? '0.6' : '1.9';
    input.dispatchEvent(new Event('input', { bubbles: true }));
    input.dispatchEvent(new Event('change', { bubbles: true }));
  });
  await page.waitForFunction((b) => window.__studio.builds > b + 1 && !window.__studio.busy(), before.builds);
  const after = await studio(() => ({ size: window.__studio.meshSize(), scale: window.__studio.genome.scale }));
  const ratio = after.size / before.size;
  assert.ok(Math.abs(ratio - 1) > 0.15, `mesh size ${before.size} -> ${after.size} (scale ${after.scale})`);
});

test('breeding the two latest creatures gives children in the strip', async () => {
  const thumbs = await page.locator('.thumb').count();
  assert.ok(thumbs >= 2, `${thumbs} creatures in the history`);
  await page.fill('#count', '4');
  await page.click('#breed');
  await page.waitForFunction(() => window.__studio.children.length === 4);
  assert.equal(await page.locator('.thumb').count(), thumbs + 4);
  const kinds = await studio(() => window.__studio.children.map((c) => c.kind));
  assert.deepEqual(kinds, ['walking', 'walking', 'walking', 'walking']);
  // Thumbnails are drawn for the children.
  await page.waitForFunction(() => [...document.querySelectorAll('.thumb')].every((t) => t.style.backgroundImage.startsWith('url(')));
  // Loading a child shows it.
  await page.locator('.thumb').last().click();
  await page.waitForFunction(() => window.__studio.genome.seed === null);
});

test('the downloaded .glb passes the Khronos validator', async (t) => {
  if (!existsSync(args.validator) || !existsSync(join(args.validator, '..', 'node_modules'))) {
    t.skip(`no validator at ${args.validator} (scripts/setup installs it)`);
    return;
  }
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-glb')]);
  const dir = mkdtempSync(join(tmpdir(), 'studio-'));
  const file = join(dir, download.suggestedFilename());
  await download.saveAs(file);
  assert.match(file, /\.glb$/);
  const r = spawnSync('node', [args.validator, file], { encoding: 'utf8' });
  assert.equal(r.status, 0, `${r.stdout}${r.stderr}`);
  assert.match(r.stdout, /1 passed, 0 failed/);
});

test('a bad genome upload shows the one-line error in the page', async () => {
  const g = await studio(() => structuredClone(window.__studio.genome));
  g.scale = 9;
  await page.setInputFiles('#upload', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(g)) });
  await page.waitForSelector('#error:not([hidden])');
  // The browser logs the refused request itself; that one is expected.
  const i = problems.findIndex((p) => p.includes('status of 400'));
  if (i >= 0) problems.splice(i, 1);
  const text = await page.textContent('#error');
  assert.match(text, /genome field `scale` is 9, allowed range is \[0\.5, 2\]/);
  // Fix it again: the error goes.
  g.scale = 1;
  await page.setInputFiles('#upload', { name: 'good.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(g)) });
  await page.waitForSelector('#error', { state: 'hidden' });
});

test('no console error over the whole session', async () => {
  if (args.screenshot) {
    // A clean view for the README: the first creature, walking.
    await page.locator('.thumb').first().click();
    await page.waitForTimeout(300);
    await page.locator('#canvas').click();
    for (let i = 0; i < 3; i++) await page.keyboard.press('w');
    await page.waitForTimeout(2500);
    await page.screenshot({ path: args.screenshot });
  }
  assert.deepEqual(problems, []);
});
