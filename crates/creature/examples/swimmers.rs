//! Builds swimmers of seeds `0..N` and prints how often each fish part appears (the cost of
//! building them, for `valgrind --tool=callgrind`, is the point; the counts are a check).
//!     cargo run --release -p creature --example swimmers -- 200
use std::collections::BTreeMap;

use creature::{Genome, Kind};

fn main() {
    let n: u64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(200);
    let mut parts: BTreeMap<String, u64> = BTreeMap::new();
    let mut triangles = 0;
    for seed in 0..n {
        let c = creature::build(&Genome::sample(Kind::Swimming, seed));
        triangles += c.mesh.triangles.len();
        for p in &c.parts {
            let name = p.name.trim_end_matches(|ch: char| ch.is_ascii_digit() || ch == '_' || ch == 'L' || ch == 'R');
            *parts.entry(name.to_owned()).or_default() += 1;
        }
    }
    println!("{n} swimmers, {triangles} triangles");
    for (name, count) in parts {
        println!("{name:>16} {count}");
    }
}
