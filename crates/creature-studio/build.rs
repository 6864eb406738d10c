//! Builds the studio page from `web/` into `OUT_DIR` and writes `assets.rs`, the list the
//! binary embeds with `include_bytes!`.
//!
//! With Node.js present: `npm ci` from `web/package-lock.json` into `OUT_DIR/web` (once per
//! lock file: a stamp remembers which), then esbuild bundles `web/src/main.js` with three.js
//! into `OUT_DIR/dist/app.js`. Without Node.js, or when a step fails, the crate still builds
//! and the page answers with the reason; `CREATURE_STUDIO_REQUIRE_PAGE=1` makes that an error
//! instead (the test script sets it). Cargo reruns this only when `web/` changes.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The files of the page: name served under, MIME type, path in `OUT_DIR/dist` or `web/`.
const STATIC: &[(&str, &str)] = &[("index.html", "text/html; charset=utf-8"), ("style.css", "text/css")];

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR"));
    let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    let web = manifest.join("web");
    for p in ["src", "index.html", "style.css", "package.json", "package-lock.json"] {
        println!("cargo:rerun-if-changed=web/{p}");
    }
    println!("cargo:rerun-if-env-changed=CREATURE_STUDIO_REQUIRE_PAGE");
    println!("cargo:rerun-if-env-changed=CREATURE_STUDIO_SKIP_PAGE");
    let result = if std::env::var_os("CREATURE_STUDIO_SKIP_PAGE").is_some() {
        Err("the page was skipped (CREATURE_STUDIO_SKIP_PAGE was set when creature-studio was built)".to_owned())
    } else {
        build_page(&web, &out)
    };
    let assets = match result {
        Ok(list) => list,
        Err(why) => {
            if std::env::var_os("CREATURE_STUDIO_REQUIRE_PAGE").is_some_and(|v| v == "1") {
                panic!("creature-studio: the page could not be built: {why}");
            }
            println!("cargo:warning=creature-studio: page not built: {why}");
            let code = format!(
                "/// The page's files: name, MIME type, bytes (none: the page was not built).\n\
                 pub static ASSETS: &[(&str, &str, &[u8])] = &[];\n\
                 /// Why the page is missing.\n\
                 pub const MISSING: &str = {:?};\n",
                format!("{why}. Install Node.js and npm (scripts/setup does) and rebuild creature-studio.")
            );
            std::fs::write(out.join("assets.rs"), code).expect("OUT_DIR is writable");
            return;
        }
    };
    let mut code =
        String::from("/// The page's files: name, MIME type, bytes.\npub static ASSETS: &[(&str, &str, &[u8])] = &[\n");
    for (name, mime, path) in &assets {
        code.push_str(&format!("    ({name:?}, {mime:?}, include_bytes!({:?})),\n", path.display().to_string()));
    }
    code.push_str("];\n/// Why the page is missing (it is not).\npub const MISSING: &str = \"\";\n");
    std::fs::write(out.join("assets.rs"), code).expect("OUT_DIR is writable");
}

fn run(cmd: &mut Command, what: &str) -> Result<(), String> {
    let o = cmd.output().map_err(|e| format!("{what} could not start: {e}"))?;
    if o.status.success() {
        return Ok(());
    }
    let err = String::from_utf8_lossy(&o.stderr);
    let line = err.lines().find(|l| !l.trim().is_empty()).unwrap_or("no message").trim().to_owned();
    Err(format!("{what} failed ({}): {line}", o.status))
}

fn build_page(web: &Path, out: &Path) -> Result<Vec<(String, String, PathBuf)>, String> {
    if Command::new("npm").arg("--version").output().map(|o| !o.status.success()).unwrap_or(true) {
        return Err("Node.js (npm) was not found when creature-studio was built".into());
    }
    let deps = out.join("web");
    std::fs::create_dir_all(&deps).map_err(|e| e.to_string())?;
    let lock = std::fs::read(web.join("package-lock.json")).map_err(|e| format!("web/package-lock.json: {e}"))?;
    let stamp = deps.join("installed-lock.json");
    if std::fs::read(&stamp).ok().as_deref() != Some(&lock[..]) || !deps.join("node_modules").is_dir() {
        for f in ["package.json", "package-lock.json"] {
            std::fs::copy(web.join(f), deps.join(f)).map_err(|e| format!("web/{f}: {e}"))?;
        }
        run(
            Command::new("npm").args(["ci", "--no-audit", "--no-fund", "--loglevel=error"]).current_dir(&deps),
            "npm ci",
        )?;
        std::fs::write(&stamp, &lock).map_err(|e| e.to_string())?;
    }
    let dist = out.join("dist");
    std::fs::create_dir_all(&dist).map_err(|e| e.to_string())?;
    let esbuild = deps.join("node_modules/.bin/esbuild");
    run(
        Command::new(&esbuild)
            .arg(web.join("src/main.js"))
            .args(["--bundle", "--minify", "--format=esm", "--target=es2020", "--log-level=error"])
            .arg(format!("--outfile={}", dist.join("app.js").display()))
            .env("NODE_PATH", deps.join("node_modules")),
        "esbuild",
    )?;
    let mut list = vec![("app.js".to_owned(), "text/javascript".to_owned(), dist.join("app.js"))];
    // Copied beside the bundle, so that the embedded paths all lie in OUT_DIR (a source path
    // recorded by an earlier build in another checkout would go stale).
    for (name, mime) in STATIC {
        std::fs::copy(web.join(name), dist.join(name)).map_err(|e| format!("web/{name}: {e}"))?;
        list.push(((*name).to_owned(), (*mime).to_owned(), dist.join(name)));
    }
    Ok(list)
}
