//! `creature gait`: the footfall diagram.

use std::process::Command;

fn creature(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_creature")).args(args).output().expect("the binary runs")
}

#[test]
fn footfall_diagram_has_a_row_per_foot_and_the_gait_in_its_caption() {
    let dir = std::env::temp_dir().join(format!("creature-gait-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("g.svg");
    let o = creature(&["gait", "--seed", "1", "--speed", "2.5", "-o", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let svg = std::fs::read_to_string(&out).unwrap();
    let c = creature::build(&creature::Genome::sample(creature::Kind::Walking, 1));
    for l in c.limbs.iter().filter(|l| l.kind == creature::LimbKind::Leg) {
        assert!(svg.contains(&format!(">{}<", l.name)), "a row for {}", l.name);
    }
    assert!(svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"));
    assert!(svg.contains("Froude number") && svg.contains("duty") && svg.contains("phase"));
    assert!(svg.matches("<rect").count() > 4, "stance bars");
    // The same seed and speed draw the same diagram.
    let again = dir.join("h.svg");
    assert!(creature(&["gait", "--seed", "1", "--speed", "2.5", "-o", again.to_str().unwrap()]).status.success());
    assert_eq!(svg, std::fs::read_to_string(&again).unwrap());
    // Creatures without walking legs: a one-line error and no file.
    let none = dir.join("none.svg");
    let o = creature(&["gait", "--kind", "flying", "--seed", "1", "-o", none.to_str().unwrap()]);
    assert!(!o.status.success() && String::from_utf8_lossy(&o.stderr).lines().count() == 1);
    assert!(!none.exists());
    let _ = std::fs::remove_dir_all(&dir);
}
