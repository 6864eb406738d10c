//! Prints motion-audit margins for a few seeds of each kind, on flat and rolling ground.
fn main() {
    let n: u64 = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(10);
    for kind in creature::Kind::ALL {
        let mut fails = std::collections::BTreeMap::<&str, (u64, f32, u64)>::new();
        for seed in 0..n {
            let c = creature::build(&creature::Genome::sample(kind, seed));
            let rough = creature::quality::rough_ground(&c);
            for (gname, checks) in [
                ("flat", creature::quality::motion(&c, &creature::Flat::default(), 20.0)),
                ("rough", creature::quality::motion(&c, &rough, 20.0)),
            ] {
                for ch in checks {
                    let e = fails.entry(ch.name).or_insert((0, f32::MAX, 0));
                    if !ch.passed() {
                        e.0 += 1;
                    }
                    if ch.margin < e.1 {
                        e.1 = ch.margin;
                        e.2 = seed;
                    }
                    let _ = gname;
                }
            }
        }
        println!("{kind}: {fails:?}");
    }
}
