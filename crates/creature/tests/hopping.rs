//! Hopping bipeds swing their tails against the body's pitch: a counterweight to each hop.

use creature::anim::gait::GaitName;
use creature::{Animator, Control, Flat, Genome, Kind, Pose, build};
use glam::Vec3;

#[test]
fn a_hoppers_tail_swings_against_its_body() {
    let ground = Flat::default();
    let mut checked = 0;
    for seed in 0..400 {
        let c = build(&Genome::sample(Kind::Walking, seed));
        let hops = c.motion.gaits.gaits.iter().any(|g| g.name == GaitName::Hop);
        let tail: Vec<usize> = (0..c.skeleton.len()).filter(|&j| c.skeleton.names[j].starts_with("tail_")).collect();
        if !hops || tail.len() < 2 {
            continue;
        }
        let spine0 = c.motion.rig.spine0;
        let (root_of_tail, tip) = (tail[0], *tail.last().unwrap());
        let mut a = Animator::new(&c, &ground);
        let mut pose = Pose::rest(&c);
        let control = Control { forward: c.speed, turn: 0.0 };
        // Pitch (nose up positive) of a direction, about the heading's side axis.
        let pitch = |d: Vec3| d.y.atan2(d.z.hypot(d.x));
        let (mut body, mut tails) = (Vec::new(), Vec::new());
        for t in 0..360 {
            a.tick(&c, &ground, control, &mut pose);
            if t < 120 || a.gait_name(&c) != Some(GaitName::Hop) {
                continue;
            }
            let fwd = Vec3::from(pose.world[spine0].matrix3 * glam::Vec3A::Z);
            let along = Vec3::from(pose.world[tip].translation - pose.world[root_of_tail].translation);
            body.push(pitch(fwd));
            // The tail's turn in the body's sense of pitch (a tail turned with a nose-up body
            // points down): measured on the reverse of its direction, which points forwards.
            tails.push(pitch(-along));
        }
        assert!(body.len() > 100, "seed {seed}: hopped for {} ticks", body.len());
        let mean = |v: &[f32]| v.iter().sum::<f32>() / v.len() as f32;
        let (mb, mt) = (mean(&body), mean(&tails));
        let cov: f32 = body.iter().zip(&tails).map(|(b, t)| (b - mb) * (t - mt)).sum();
        let var = |v: &[f32], m: f32| v.iter().map(|x| (x - m) * (x - m)).sum::<f32>();
        let corr = cov / (var(&body, mb) * var(&tails, mt)).sqrt().max(1e-12);
        let span = |v: &[f32]| v.iter().copied().fold(f32::MIN, f32::max) - v.iter().copied().fold(f32::MAX, f32::min);
        assert!(span(&body) > 0.05, "seed {seed}: the body pitches with its hops ({})", span(&body));
        assert!(corr < -0.8, "seed {seed}: the tail's pitch follows the body's (correlation {corr})");
        assert!(span(&tails) > 0.3 * span(&body), "seed {seed}: tail swing {} body {}", span(&tails), span(&body));
        checked += 1;
        if checked == 4 {
            break;
        }
    }
    assert!(checked >= 2, "only {checked} hoppers with tails in seeds 0–399");
}
