//! Grounds with no answer somewhere (past an edge, a hole, a NaN hit): the animator keeps the
//! last ground height it knows, and nothing in the pose leaves the finite numbers.

use creature::ground::Hit;
use creature::{Animator, Control, Creature, Genome, Ground, HeightField, Kind, LimbKind, Pose};
use glam::Vec3;

/// Where the grounds below stop answering.
const EDGE: f32 = 2.0;

/// A rolling height field that ends at `x = EDGE`: what it answers beyond is `beyond`.
struct Ends {
    field: HeightField,
    beyond: Option<Vec3>,
}

impl Ground for Ends {
    fn ray_down(&self, from: Vec3) -> Option<Hit> {
        if from.x <= EDGE {
            self.field.ray_down(from)
        } else {
            // `None` (the edge of the world) or a hit at a broken point.
            self.beyond.map(|p| Hit { point: Vec3::new(from.x, p.y, from.z), normal: p })
        }
    }
}

fn grounds() -> Vec<(&'static str, Box<dyn Ground>)> {
    let field = || HeightField::rolling(30.0, 0.5, 0.25);
    vec![
        ("edge (None)", Box::new(Ends { field: field(), beyond: None })),
        ("NaN hits", Box::new(Ends { field: field(), beyond: Some(Vec3::NAN) })),
        ("infinite hits", Box::new(Ends { field: field(), beyond: Some(Vec3::new(0.0, f32::INFINITY, 0.0)) })),
        ("-infinite hits", Box::new(Ends { field: field(), beyond: Some(Vec3::new(0.0, f32::NEG_INFINITY, 0.0)) })),
        // The core's height field continues its edges: walked off, it still answers.
        ("height field edge", Box::new(HeightField::rolling(4.0, 0.5, 0.25))),
    ]
}

/// Walks `c` towards `+x` from `x = 0` for `seconds` on `ground`; checks every tick.
fn walk_off(c: &Creature, ground: &dyn Ground, seconds: f32, what: &str) {
    let mut a = Animator::new(c, ground);
    a.yaw = std::f32::consts::FRAC_PI_2; // facing +x
    a.reset(c, ground);
    let mut pose = Pose::rest(c);
    let control = Control { forward: c.speed, turn: 0.0 };
    let ticks = (seconds / a.step) as usize;
    // Past the edge by more than the creature's size: no foot, probe or body ray has ground.
    let clear = EDGE + 2.0 * c.body_length + 1.0;
    let mut held: Option<f32> = None;
    for t in 0..ticks {
        a.tick(c, ground, control, &mut pose);
        let at = format!("{what}, {} seed {:?}, tick {t}", c.kind(), c.genome.seed);
        assert!(pose.world.iter().all(|m| m.is_finite()), "{at}: a world transform is not finite");
        assert!(
            pose.local.iter().all(|l| l.translation.is_finite() && l.rotation.is_finite()),
            "{at}: a local transform is not finite"
        );
        assert!(a.position.is_finite() && a.ground_height().is_finite(), "{at}: root motion not finite");
        if a.position.x > clear && what != "height field edge" {
            // Beyond every ray's reach the body keeps its height...
            let h = *held.get_or_insert(a.ground_height());
            assert_eq!(a.ground_height(), h, "{at}: the body's height changed over no ground");
            // ...and every planted foot stands at it.
            let walking = c.limbs.iter().filter(|l| matches!(l.kind, LimbKind::Leg | LimbKind::Arm));
            for (limb, foot) in walking.zip(a.feet()) {
                if limb.kind == LimbKind::Leg && !foot.stepping && foot.planted.x > clear {
                    let off = foot.planted.y - (h + limb.tip.y);
                    assert!(off.abs() < 1e-4, "{at}: a planted foot is {off} m off the held height");
                }
            }
        }
    }
    // It kept walking all the way.
    assert!(a.position.x > 0.5 * c.speed * seconds, "{what}: only reached x = {}", a.position.x);
    if what != "height field edge" {
        assert!(held.is_some(), "{what}: never got past the edge");
    }
}

#[test]
fn creatures_walk_off_grounds_with_no_answer_and_stay_finite_for_20_s() {
    for (what, ground) in grounds() {
        for kind in Kind::ALL {
            for seed in 0..3 {
                let c = creature::build(&Genome::sample(kind, seed));
                walk_off(&c, ground.as_ref(), 20.0, what);
            }
        }
    }
}

#[test]
fn a_reset_over_no_ground_keeps_the_last_height() {
    let c = creature::build(&Genome::sample(Kind::Walking, 5));
    let g = Ends { field: HeightField::rolling(30.0, 0.5, 0.25), beyond: None };
    let mut a = Animator::new(&c, &g);
    a.position = Vec3::new(1.0, 0.0, 0.7);
    a.reset(&c, &g);
    let before = a.ground_height();
    a.position = Vec3::new(50.0, 0.0, 0.7);
    a.reset(&c, &g);
    assert_eq!(a.ground_height(), before);
    assert!(a.feet().iter().all(|f| f.planted.is_finite()));
}

#[test]
fn a_ground_that_overrides_height_or_with_nan_is_guarded() {
    struct Broken;
    impl Ground for Broken {
        fn ray_down(&self, from: Vec3) -> Option<Hit> {
            Some(Hit { point: from.with_y(f32::NAN), normal: Vec3::Y })
        }
        fn height_or(&self, _: f32, _: f32, _: f32) -> f32 {
            f32::NAN
        }
    }
    for kind in Kind::ALL {
        let c = creature::build(&Genome::sample(kind, 8));
        let mut a = Animator::new(&c, &Broken);
        let mut pose = Pose::rest(&c);
        for _ in 0..600 {
            a.tick(&c, &Broken, Control { forward: c.speed, turn: 0.5 }, &mut pose);
        }
        assert!(pose.world.iter().all(|m| m.is_finite()), "{kind}");
        assert_eq!(a.ground_height(), 0.0, "{kind}: a new animator's height is 0 over no ground");
    }
}
