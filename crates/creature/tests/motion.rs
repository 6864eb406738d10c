//! The animation runtime over many creatures: fixed-step determinism and the motion audit.

use creature::{Animator, Control, Flat, Genome, Kind, LimbKind, Pose, quality};

#[test]
fn pose_is_identical_at_30_60_and_144_hz() {
    for kind in Kind::ALL {
        let c = creature::build(&Genome::sample(kind, 12));
        let g = Flat::default();
        let control = Control { forward: c.speed, turn: 0.4 };
        let mut poses = Vec::new();
        for hz in [30u32, 60, 144] {
            let mut a = Animator::new(&c, &g);
            let mut pose = Pose::rest(&c);
            for _ in 0..2 * hz {
                a.advance(&c, &g, control, 1.0 / hz as f32, &mut pose);
            }
            assert_eq!(a.ticks(), 120, "{kind} at {hz} Hz");
            poses.push(pose);
        }
        assert_eq!(poses[0], poses[1], "{kind}: 30 Hz and 60 Hz differ");
        assert_eq!(poses[1], poses[2], "{kind}: 60 Hz and 144 Hz differ");
    }
}

#[test]
fn walking_forward_moves_the_root_forward_and_turning_turns() {
    for kind in Kind::ALL {
        let c = creature::build(&Genome::sample(kind, 3));
        let g = Flat::default();
        let mut a = Animator::new(&c, &g);
        let mut pose = Pose::rest(&c);
        for _ in 0..300 {
            a.tick(&c, &g, Control { forward: c.speed, turn: 0.0 }, &mut pose);
        }
        assert!(a.position.z > 2.0 * c.speed, "{kind}: moved {}", a.position.z);
        assert!(pose.world.iter().all(|m| m.is_finite()));
        let root = glam::Vec3::from(pose.world[0].translation);
        assert!((root.z - a.position.z).abs() < 1e-4, "the root joint carries the root motion");
        for _ in 0..120 {
            a.tick(&c, &g, Control { forward: 0.0, turn: 1.0 }, &mut pose);
        }
        assert!(a.yaw > 1.0, "{kind}: turned {}", a.yaw);
    }
}

#[test]
fn a_standing_walker_plants_every_foot() {
    for seed in 0..20 {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let g = Flat::default();
        let mut a = Animator::new(&c, &g);
        let mut pose = Pose::rest(&c);
        for _ in 0..120 {
            a.tick(&c, &g, Control { forward: c.speed, turn: 0.0 }, &mut pose);
        }
        for _ in 0..180 {
            a.tick(&c, &g, Control::default(), &mut pose);
        }
        for (i, l) in c.limbs.iter().enumerate() {
            if l.kind == LimbKind::Leg {
                assert_eq!(a.foot_stepping(&c, i), Some(false), "seed {seed} {} left hanging", l.name);
                let tip = pose.world[l.joints[2]].translation;
                assert!((tip.y - l.tip.y).abs() < 1e-3, "seed {seed} {}: foot on the ground", l.name);
            }
        }
    }
}

const SEEDS: u64 = 150;

/// The motion audit on flat and rough ground. Every check is at 100% but foot slide, which
/// reaches about 99% (see the closing note of the animation issue); this pins it there.
#[test]
fn motion_audit_over_seeds() {
    for kind in Kind::ALL {
        let mut report = quality::AuditReport::new(&quality::MOTION_CHECKS);
        for seed in 0..SEEDS {
            let c = creature::build(&Genome::sample(kind, seed));
            report.add(seed, &quality::motion(&c, &Flat::default(), 20.0));
            report.add(seed, &quality::motion(&c, &quality::rough_ground(&c), 20.0));
        }
        for s in &report.checks {
            if s.name == "foot_slide" {
                let rate = s.passed as f64 / s.total as f64;
                assert!(rate >= 0.97, "{kind} foot slide passes {rate}: {:?}", s.worst);
                assert!(s.worst.iter().all(|(_, m)| *m > -0.05), "{kind}: a foot slides over 7%: {:?}", s.worst);
            } else {
                assert_eq!(s.passed, s.total, "{kind} {}: {:?}", s.name, s.worst);
            }
        }
    }
}

#[test]
fn a_legless_walker_slithers() {
    let mut c = creature::build(&Genome::sample(Kind::Walking, 5));
    c.limbs.retain(|l| l.kind != LimbKind::Leg && l.kind != LimbKind::Arm);
    let g = Flat::default();
    let mut a = Animator::new(&c, &g);
    let mut pose = Pose::rest(&c);
    let mid = c.spine[c.spine.len() / 2];
    let mut yaws = Vec::new();
    for _ in 0..240 {
        a.tick(&c, &g, Control { forward: c.speed, turn: 0.0 }, &mut pose);
        let q = pose.local[mid].rotation * c.skeleton.rest[mid].rotation.inverse();
        yaws.push(q.to_euler(glam::EulerRot::YXZ).0);
    }
    let (lo, hi) = yaws.iter().fold((f32::MAX, f32::MIN), |(l, h), y| (l.min(*y), h.max(*y)));
    assert!(lo < -0.05 && hi > 0.05, "the spine bends both ways: {lo}..{hi}");
    assert!(a.position.z > 1.0 * c.speed);
}
