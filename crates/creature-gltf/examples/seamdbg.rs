//! scratch
use creature::{Animator, Control, Flat, Pose};
fn main() {
    let seed: u64 = std::env::args().nth(1).unwrap().parse().unwrap();
    let c = creature::build(&creature::Genome::sample(creature::Kind::Flying, seed));
    let g = Flat::default();
    let mut a = Animator::new(&c, &g);
    let mut p = Pose::rest(&c);
    let ctl = Control { forward: c.speed, turn: 0.0 };
    for _ in 0..240 {
        a.tick(&c, &g, ctl, &mut p);
    }
    let period = a.loop_period();
    let cycles = (1.0 / period).ceil();
    let span = cycles * period;
    let keys = (span * 30.0).round() as usize;
    a.step = span / (keys * 2) as f32;
    for _ in 0..((2.0 / a.step) as u32) {
        a.tick(&c, &g, ctl, &mut p);
    }
    let start = p.local.clone();
    for _ in 0..keys * 2 {
        a.tick(&c, &g, ctl, &mut p);
    }
    let mut v: Vec<(f32, &String)> = start
        .iter()
        .zip(&p.local)
        .enumerate()
        .skip(1)
        .map(|(j, (x, y))| (x.rotation.angle_between(y.rotation).to_degrees(), &c.skeleton.names[j]))
        .collect();
    v.sort_by(|a, b| b.0.total_cmp(&a.0));
    println!("period {period} speed {} {:?}", c.speed, &v[..5]);
}
