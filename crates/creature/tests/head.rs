//! The head's motion (issue 11): it looks at a point, looks around, breathes through its jaw
//! and blinks while it stands, and keeps still while it walks with nothing to look at.

use creature::{Animator, Control, Flat, Genome, Kind, Pose};
use glam::{Quat, Vec3};

fn joint(c: &creature::Creature, name: &str) -> usize {
    c.skeleton.find(name).unwrap_or_else(|| panic!("no {name}"))
}

#[test]
fn heads_look_at_a_point_within_the_neck_s_reach() {
    let g = Flat::default();
    for seed in 0..12 {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let head = joint(&c, "head");
        let mut a = Animator::new(&c, &g);
        let mut pose = Pose::rest(&c);
        let rest_fwd = |pose: &Pose| {
            let r = Quat::from_mat3a(&pose.world[head].matrix3);
            r * Vec3::Z
        };
        // A point 40° to the left, at the head's height, far away.
        let at = Vec3::from(pose.world[head].translation);
        let aim = Quat::from_rotation_y(40f32.to_radians()) * Vec3::Z;
        a.look_at(Some(at + 50.0 * c.body_length * aim));
        let mut before = None;
        for k in 0..120 {
            a.tick(&c, &g, Control::default(), &mut pose);
            if k == 0 {
                before = Some(rest_fwd(&pose));
            }
        }
        // The head's forward turned about 40° left of where it was at rest.
        let (b, f) = (before.unwrap().with_y(0.0).normalize(), rest_fwd(&pose).with_y(0.0).normalize());
        let turned = b.cross(f).y.atan2(b.dot(f)).to_degrees();
        assert!((turned - 40.0).abs() < 6.0, "seed {seed}: turned {turned}°");
        // A point behind: no more than the neck's 70°.
        a.look_at(Some(at - 50.0 * c.body_length * Vec3::Z + Vec3::X * 0.01));
        for _ in 0..120 {
            a.tick(&c, &g, Control::default(), &mut pose);
        }
        let f = rest_fwd(&pose).with_y(0.0).normalize();
        let turned = b.cross(f).y.atan2(b.dot(f)).to_degrees().abs();
        assert!(turned <= 71.0 && turned > 60.0, "seed {seed}: turned {turned}°");
        // A point that is not finite is no point.
        a.look_at(Some(Vec3::NAN));
        a.tick(&c, &g, Control::default(), &mut pose);
        assert!(pose.world.iter().all(|m| m.is_finite()));
    }
}

#[test]
fn standing_heads_look_around_breathe_and_blink_walking_ones_keep_still() {
    let g = Flat::default();
    let mut blinked = 0;
    for seed in 0..12 {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let (head, jaw) = (joint(&c, "head"), joint(&c, "jaw"));
        let eye = joint(&c, "eye_L");
        let mut a = Animator::new(&c, &g);
        let mut pose = Pose::rest(&c);
        let rest = c.skeleton.rest.clone();
        let (mut head_turn, mut jaw_open, mut eye_sink) = (0.0f32, 0.0f32, 0.0f32);
        let mut last = pose.local[head].rotation;
        let mut fastest = 0.0f32;
        // Two breaths standing.
        for _ in 0..(2.0 / creature::anim::animator::BREATH_HZ * 60.0) as u32 {
            a.tick(&c, &g, Control::default(), &mut pose);
            head_turn = head_turn.max(pose.local[head].rotation.angle_between(rest[head].rotation));
            jaw_open = jaw_open.max(pose.local[jaw].rotation.angle_between(rest[jaw].rotation));
            eye_sink = eye_sink.max(pose.local[eye].translation.distance(rest[eye].translation));
            fastest = fastest.max(pose.local[head].rotation.angle_between(last));
            last = pose.local[head].rotation;
        }
        assert!(head_turn > 20f32.to_radians(), "seed {seed}: the head looks around by {head_turn}");
        assert!(jaw_open > 0.03 && jaw_open < 0.1, "seed {seed}: the jaw opens by {jaw_open}");
        assert!(fastest < 10f32.to_radians(), "seed {seed}: the head turned {fastest} in a tick");
        let r = c.eyes[0].radius;
        assert!(eye_sink > r && eye_sink < 1.5 * r, "seed {seed}: the eye sinks {eye_sink} (radius {r})");
        blinked += 1;
        // Walking, the head, jaw and eyes keep their rest.
        let mut w = Animator::new(&c, &g);
        let mut pose = Pose::rest(&c);
        for _ in 0..120 {
            w.tick(&c, &g, Control { forward: c.speed, turn: 0.0 }, &mut pose);
        }
        for j in [head, jaw, eye] {
            assert_eq!(pose.local[j], rest[j], "seed {seed}: joint {j} moved while walking");
        }
    }
    assert_eq!(blinked, 12);
}
