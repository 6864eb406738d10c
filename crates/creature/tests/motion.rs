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

/// The motion audit on flat and rough ground: every check passes for every creature.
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
            assert_eq!(s.passed, s.total, "{kind} {}: {:?}", s.name, s.worst);
        }
    }
}
