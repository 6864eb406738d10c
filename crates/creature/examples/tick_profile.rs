//! Ticks a few walkers many times, for profiling the animator (e.g. under callgrind).
fn main() {
    let g = creature::Flat::default();
    let mut live: Vec<_> = (0..8)
        .map(|s| {
            let c = creature::build(&creature::Genome::sample(creature::Kind::Walking, s));
            let a = creature::Animator::new(&c, &g);
            let p = creature::Pose::rest(&c);
            (c, a, p)
        })
        .collect();
    for _ in 0..2000 {
        for (c, a, p) in &mut live {
            a.tick(c, &g, creature::Control { forward: c.speed, turn: 0.2 }, p);
        }
    }
    println!("{}", live[0].1.position);
}
