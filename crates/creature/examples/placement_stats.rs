//! Prints how walkers' legs were placed over many seeds: rules, repairs, pair counts, arms.
//!     cargo run --release -p creature --example placement_stats -- 10000
use std::collections::BTreeMap;

use creature::attach::walking::Repair;
use creature::{Genome, Kind};

fn main() {
    let n: u64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(1000);
    let mut rules: BTreeMap<String, u64> = BTreeMap::new();
    let mut pairs: BTreeMap<usize, u64> = BTreeMap::new();
    let (mut added, mut single, mut arms, mut moved) = (0, 0, 0, 0);
    for seed in 0..n {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let p = c.placement.as_ref().expect("walkers have a placement");
        *rules.entry(format!("{:?}", p.rule)).or_default() += 1;
        *pairs.entry(p.legs.len()).or_default() += 1;
        if p.repairs.iter().any(|r| matches!(r, Repair::AddedPair(_))) {
            added += 1;
        }
        if p.repairs.iter().any(|r| matches!(r, Repair::SinglePairUnderMass(_))) {
            single += 1;
        }
        arms += u64::from(p.arms.is_some());
        moved += u64::from(p.repairs.iter().any(|r| matches!(r, Repair::MovedPairs(..))));
    }
    let pct = |x: u64| 100.0 * x as f64 / n as f64;
    println!("{n} walkers");
    for (r, k) in &rules {
        println!("rule {r:<14} {:5.1}%", pct(*k));
    }
    for (p, k) in &pairs {
        println!("{p} leg pairs       {:5.1}%", pct(*k));
    }
    println!("repair: added a pair      {:5.1}%", pct(added));
    println!("repair: one pair under mass {:5.1}%", pct(single));
    println!("repair: moved to two pairs {:5.1}%", pct(moved));
    println!("with arms                 {:5.1}%", pct(arms));
}
