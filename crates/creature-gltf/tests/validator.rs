//! The Khronos glTF Validator over files of every kind, encoding and style: 0 errors and 0
//! warnings. It runs where the validator is installed (`scripts/setup` puts it in
//! `tools/gltf-validate`; `CREATURE_VALIDATOR` may name another `validate.mjs`) and says so
//! where it is not.

use std::path::PathBuf;
use std::process::Command;

use creature::{Genome, Kind, Style};
use creature_gltf::{Encoding, ExportOptions};

fn validator() -> Option<PathBuf> {
    if let Some(p) = std::env::var_os("CREATURE_VALIDATOR") {
        return Some(PathBuf::from(p));
    }
    let tools = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tools/gltf-validate"));
    tools.join("node_modules/gltf-validator").is_dir().then(|| tools.join("validate.mjs"))
}

#[test]
fn the_khronos_validator_passes_every_encoding_of_every_kind() {
    let Some(script) = validator() else {
        eprintln!("skipped: no glTF validator installed (run scripts/setup, or set CREATURE_VALIDATOR)");
        return;
    };
    let dir = std::env::temp_dir().join(format!("creature-gltf-validator-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let mut files = 0;
    for kind in Kind::ALL {
        for seed in 0..4 {
            let c = creature::build(&Genome::sample(kind, seed));
            for encoding in Encoding::ALL {
                for style in [Style::Lowpoly, Style::Smooth] {
                    let opts = ExportOptions::default().with_encoding(encoding).with_style(style);
                    let path = dir.join(format!("{kind}_{seed}_{encoding}_{style}.glb"));
                    std::fs::write(&path, creature_gltf::to_glb_with(&c, opts)).unwrap();
                    files += 1;
                }
            }
        }
    }
    let out = Command::new("node").arg(&script).arg(&dir).output().expect("node runs");
    let text = String::from_utf8_lossy(&out.stdout).into_owned() + &String::from_utf8_lossy(&out.stderr);
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(out.status.success(), "{text}");
    assert!(text.contains(&format!("validator: {files} passed, 0 failed")), "{text}");
}
