//! `creature breed`: children of two genome files, or mutants of one, every one valid, the
//! same for the same seed; bad input is one line on standard error with nothing written.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use creature::{Genome, Kind};

fn creature(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_creature")).args(args).output().expect("the binary runs")
}

fn tmpdir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("creature-breed-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn genome_file(d: &Path, kind: Kind, seed: u64) -> PathBuf {
    let p = d.join(format!("{kind}_{seed}.json"));
    std::fs::write(&p, Genome::sample(kind, seed).to_json()).unwrap();
    p
}

fn assert_one_line_error(o: &Output, needle: &str) {
    assert!(!o.status.success(), "expected failure");
    let e = String::from_utf8_lossy(&o.stderr);
    assert_eq!(e.trim_end().lines().count(), 1, "one line: {e:?}");
    assert!(e.contains(needle), "{e:?} should mention {needle:?}");
    assert!(!e.contains("panicked"), "{e}");
}

fn files(d: &Path) -> Vec<String> {
    let mut v: Vec<String> =
        std::fs::read_dir(d).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    v.sort();
    v
}

#[test]
fn breed_writes_valid_children_deterministically() {
    let d = tmpdir("two");
    let (a, b) = (genome_file(&d, Kind::Walking, 3), genome_file(&d, Kind::Walking, 8));
    let (out1, out2) = (d.join("one"), d.join("two"));
    for out in [&out1, &out2] {
        let o = creature(&["breed", s(&a), s(&b), "--count", "5", "--seed", "40", "--out", s(out)]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    let names = files(&out1);
    assert_eq!(names.len(), 10, "{names:?}");
    assert_eq!(names, files(&out2));
    let (ga, gb) = (Genome::sample(Kind::Walking, 3), Genome::sample(Kind::Walking, 8));
    let mut children = Vec::new();
    for i in 0..5 {
        let json = std::fs::read_to_string(out1.join(format!("child_{i:03}.json"))).unwrap();
        let child = Genome::from_json(&json).expect("every child validates");
        // Child i is the library's cross with seed 40 + i, and differs from both parents.
        assert_eq!(child, Genome::cross(&ga, &gb, 40 + i).unwrap());
        assert!(child != ga && child != gb);
        let glb = std::fs::read(out1.join(format!("child_{i:03}.glb"))).unwrap();
        let summary = creature_gltf::read_summary(&glb).unwrap();
        assert_eq!(summary.genome.as_ref(), Some(&child), "the .glb carries the child's genome");
        assert_eq!(glb, std::fs::read(out2.join(format!("child_{i:03}.glb"))).unwrap());
        children.push(child);
    }
    assert!(children.windows(2).all(|w| w[0] != w[1]), "different seeds, different children");
}

#[test]
fn breed_mutates_one_parent_with_mutate() {
    let d = tmpdir("one");
    let a = genome_file(&d, Kind::Swimming, 5);
    let out = d.join("out");
    let o = creature(&["breed", s(&a), "--mutate", "0.3", "-n", "3", "-s", "7", "-o", s(&out)]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json = std::fs::read_to_string(out.join("child_002.json")).unwrap();
    assert_eq!(Genome::from_json(&json).unwrap(), Genome::sample(Kind::Swimming, 5).mutate(0.3, 9).unwrap());
}

#[test]
fn bad_breeding_is_one_line_and_writes_nothing() {
    let d = tmpdir("bad");
    let (w, f) = (genome_file(&d, Kind::Walking, 1), genome_file(&d, Kind::Flying, 1));
    let out = d.join("out");
    assert_one_line_error(&creature(&["breed", s(&w), s(&f), "-s", "1", "-o", s(&out)]), "cannot cross a walking");
    assert_one_line_error(&creature(&["breed", s(&w), "-s", "1", "-o", s(&out)]), "--mutate");
    assert_one_line_error(&creature(&["breed", s(&w), "--mutate", "1.5", "-o", s(&out)]), "--mutate must be");
    assert_one_line_error(&creature(&["breed", s(&w), s(&w), "-n", "0", "-o", s(&out)]), "--count");
    let bad = d.join("bad.json");
    std::fs::write(&bad, Genome::sample(Kind::Walking, 2).to_json().replace("\"scale\": ", "\"scale\": 9.0, \"x\": "))
        .unwrap();
    assert_one_line_error(&creature(&["breed", s(&w), s(&bad), "-s", "1", "-o", s(&out)]), "bad.json");
    assert!(!out.exists(), "nothing written");
}
