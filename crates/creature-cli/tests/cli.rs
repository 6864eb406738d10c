//! The `creature` binary end to end: outputs, and clear one-line errors on bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn creature(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_creature")).args(args).output().expect("the binary runs")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("creature-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn assert_one_line_error(o: &Output, needle: &str) {
    assert!(!o.status.success(), "expected failure");
    let e = stderr(o);
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e:?}");
    assert!(e.contains(needle), "{e:?} should mention {needle:?}");
    assert!(!e.contains("panicked"), "{e}");
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn new_is_deterministic_and_genome_file_regenerates_it() {
    let d = tmpdir("new");
    let (a, b, c) = (d.join("a.glb"), d.join("b.glb"), d.join("c.glb"));
    assert!(creature(&["new", "--kind", "flying", "--seed", "77", "-o", s(&a)]).status.success());
    assert!(creature(&["new", "-k", "flying", "-s", "77", "-o", s(&b)]).status.success());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&b).unwrap());

    let g = creature(&["genome", "--kind", "flying", "--seed", "77"]);
    assert!(g.status.success());
    let gpath = d.join("g.json");
    std::fs::write(&gpath, &g.stdout).unwrap();
    assert!(creature(&["new", "--genome", s(&gpath), "-o", s(&c)]).status.success());
    assert_eq!(std::fs::read(&a).unwrap(), std::fs::read(&c).unwrap());

    let i = creature(&["inspect", s(&a)]);
    assert!(i.status.success());
    let text = String::from_utf8_lossy(&i.stdout);
    for key in [
        "kind         flying",
        "seed         77",
        "vertices",
        "triangles",
        "joints",
        "sockets",
        "scale",
        "speed",
        "ride height",
        "bodies",
    ] {
        assert!(text.contains(key), "inspect lacks {key}: {text}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn batch_writes_one_file_per_seed_and_an_index() {
    let d = tmpdir("batch");
    let out = d.join("fish");
    let o = creature(&["batch", "--kind", "swimming", "--count", "6", "--start", "10", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let index: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("index.json")).unwrap()).unwrap();
    let list = index["creatures"].as_array().unwrap();
    assert_eq!(list.len(), 6);
    for (n, e) in list.iter().enumerate() {
        assert_eq!(e["seed"].as_u64().unwrap(), 10 + n as u64);
        let file = out.join(e["file"].as_str().unwrap());
        let single = d.join("single.glb");
        assert!(creature(&["new", "-k", "swimming", "-s", &(10 + n).to_string(), "-o", s(&single)]).status.success());
        assert_eq!(std::fs::read(&file).unwrap(), std::fs::read(&single).unwrap(), "batch and new agree");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_flags_kinds_and_numbers_are_one_line_errors() {
    assert_one_line_error(&creature(&["new", "--bogus"]), "--bogus");
    assert_one_line_error(&creature(&["new", "--kind", "crawling", "-o", "x.glb"]), "crawling");
    assert_one_line_error(&creature(&["genome", "--seed", "minus-one"]), "minus-one");
    assert_one_line_error(&creature(&["frobnicate"]), "frobnicate");
    assert_one_line_error(&creature(&["batch", "--count", "0", "--out", "/tmp/never-made-creature"]), "--count");
    assert!(!Path::new("/tmp/never-made-creature").exists());
}

#[test]
fn bad_genome_file_names_the_file_and_field_and_writes_nothing() {
    let d = tmpdir("badgenome");
    let out = d.join("out.glb");
    let g = creature(&["genome", "--kind", "walking", "--seed", "3"]);
    let mut v: serde_json::Value = serde_json::from_slice(&g.stdout).unwrap();
    v["scale"] = 9.0.into();
    let bad = d.join("bad.json");
    std::fs::write(&bad, v.to_string()).unwrap();
    let o = creature(&["new", "--genome", s(&bad), "-o", s(&out)]);
    assert_one_line_error(&o, "`scale`");
    assert!(stderr(&o).contains("bad.json") && stderr(&o).contains("[0.5, 2]"));
    assert!(!out.exists());

    std::fs::write(&bad, "{ not json").unwrap();
    assert_one_line_error(&creature(&["new", "--genome", s(&bad), "-o", s(&out)]), "bad.json");
    assert_one_line_error(&creature(&["new", "--genome", s(&d.join("missing.json")), "-o", s(&out)]), "missing.json");
    assert!(!out.exists());

    std::fs::write(&bad, b"garbage").unwrap();
    assert_one_line_error(&creature(&["inspect", s(&bad)]), "bad.json");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn unwritable_output_is_an_error_with_nothing_half_written() {
    let d = tmpdir("unwritable");
    let target = d.join("no/such/dir/out.glb");
    assert_one_line_error(&creature(&["new", "-s", "1", "-o", s(&target)]), "no/such/dir/out.glb");
    // A directory where the file should go.
    let o = creature(&["new", "-s", "1", "-o", s(&d)]);
    assert!(!o.status.success());
    let left: Vec<_> = std::fs::read_dir(&d).unwrap().collect();
    assert!(left.is_empty(), "nothing left behind: {left:?}");
    std::fs::remove_dir_all(&d).unwrap();
}
