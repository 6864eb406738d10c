//! Take-off and landing (issue 15): flyers come down onto their hanging legs (or belly) on
//! any ground and stand, then rise back to flight, with no joint turning faster than the
//! motion audit allows and nothing under the ground.

use creature::anim::fly::{LAND_S, TAKE_OFF_S, WING_OPEN_S};
use creature::anim::rig::STAND_FOOT;
use creature::{Animator, Control, Creature, Genome, Ground, HeightField, Kind, LimbKind, Pose};
use glam::{Affine3A, Vec3};

/// The lowest skinned vertex of the body part over the ground under it, and the lowest
/// hanging foot joint's height over the ground (`None` without hanging legs), as fractions
/// of the body length.
fn clearances<G: Ground>(c: &Creature, ground: &G, pose: &Pose, ib: &[Affine3A]) -> (f32, Option<f32>) {
    let mut skin = vec![Affine3A::IDENTITY; ib.len()];
    pose.skinning(ib, &mut skin);
    let body = c.part("body").expect("a body");
    let mut low = f32::MAX;
    for v in body.vertices.clone() {
        let (j, w) = (c.mesh.joints[v], c.mesh.weights[v]);
        let p = c.mesh.positions[v];
        let q: Vec3 = (0..4).filter(|&i| w[i] > 0.0).map(|i| w[i] * skin[j[i] as usize].transform_point3(p)).sum();
        low = low.min(q.y - ground.height_or(q.x, q.z, 0.0));
    }
    let feet = c
        .limbs
        .iter()
        .filter(|l| l.kind == LimbKind::HangingLeg)
        .map(|l| {
            let t = Vec3::from(pose.world[l.joints[2]].translation);
            t.y - ground.height_or(t.x, t.z, 0.0)
        })
        .fold(None, |m: Option<f32>, y| Some(m.map_or(y, |m| m.min(y))));
    (low / c.body_length, feet.map(|f| f / c.body_length))
}

#[test]
fn flyers_land_stand_and_take_off_again() {
    let ground = HeightField::rolling(400.0, 0.5, 0.3);
    let (mut stood, mut on_legs) = (0, 0);
    for seed in 0..24 {
        let c = creature::build(&Genome::sample(Kind::Flying, seed));
        let ib = c.inverse_binds();
        let mut a = Animator::new(&c, &ground);
        let mut pose = Pose::rest(&c);
        let fly = Control { forward: c.speed, turn: 0.0 };
        let ticks = |s: f32| (s * 60.0).ceil() as u32;
        for _ in 0..ticks(2.0) {
            a.tick(&c, &ground, fly, &mut pose);
        }
        let flying_y = pose.world[0].translation.y - a.ground_height();
        let mut last: Vec<_> = pose.local.iter().map(|t| t.rotation).collect();
        let mut worst_turn = 0.0f32;
        let mut step = |a: &mut Animator, pose: &mut Pose, control: Control| {
            a.tick(&c, &ground, control, pose);
            for (j, (l, t)) in last.iter_mut().zip(&pose.local).enumerate() {
                let wing = c.limbs.iter().any(|l| l.kind == LimbKind::Wing && l.joints.contains(&j));
                if j > 0 && !(wing && c.motion.buzzing) {
                    worst_turn = worst_turn.max(l.angle_between(t.rotation));
                }
                *l = t.rotation;
            }
            assert!(pose.world.iter().all(|m| m.is_finite()), "seed {seed}: NaN");
        };
        // Landing, still asked to fly forward: it slows to a stop as it comes down.
        a.land();
        for k in 0..ticks(LAND_S + WING_OPEN_S + 0.5) {
            step(&mut a, &mut pose, fly);
            if k % 6 == 0 {
                let (belly, _) = clearances(&c, &ground, &pose, &ib);
                assert!(belly > -0.02, "seed {seed}: landing, the body {belly} body lengths into the ground");
            }
        }
        assert_eq!(a.airborne(), 0.0, "seed {seed}");
        let stand_y = pose.world[0].translation.y - a.ground_height();
        assert!(stand_y < flying_y - 0.5 * c.motion.rig.land_drop, "seed {seed}: {stand_y} vs {flying_y}");
        let x0 = a.position;
        for _ in 0..ticks(1.0) {
            step(&mut a, &mut pose, fly);
        }
        assert!(a.position.distance(x0) < 0.01 * c.body_length, "seed {seed}: a standing flyer travels");
        let (belly, feet) = clearances(&c, &ground, &pose, &ib);
        assert!(belly > -0.02, "seed {seed}: the body {belly} body lengths into the ground");
        if let Some(f) = feet {
            // Its feet rest on the ground (their joint at its standing height, give or take
            // the ground's slope under a foot).
            let leg = c.limbs.iter().find(|l| l.kind == LimbKind::HangingLeg).unwrap().length();
            assert!(f > -0.01, "seed {seed}: a foot {f} body lengths in the ground");
            if f * c.body_length < 3.0 * STAND_FOOT * leg {
                on_legs += 1;
            }
        }
        stood += 1;
        // Taking off again: back to flying height.
        a.take_off();
        for _ in 0..ticks(TAKE_OFF_S + WING_OPEN_S + 1.0) {
            step(&mut a, &mut pose, fly);
        }
        assert_eq!(a.airborne(), 1.0, "seed {seed}");
        let y = pose.world[0].translation.y - a.ground_height();
        assert!((y - flying_y).abs() < 0.1 * c.body_length, "seed {seed}: {y} vs {flying_y}");
        assert!(worst_turn < 30f32.to_radians(), "seed {seed}: a joint turned {}° in a tick", worst_turn.to_degrees());
    }
    assert_eq!(stood, 24);
    println!("{on_legs} of the flyers with hanging legs stood on them");
    assert!(on_legs > 0);
}

/// Other kinds ignore the requests.
#[test]
fn walkers_and_swimmers_ignore_landing() {
    let g = creature::Flat::default();
    for kind in [Kind::Walking, Kind::Swimming] {
        let c = creature::build(&Genome::sample(kind, 3));
        let (mut a, mut b) = (Animator::new(&c, &g), Animator::new(&c, &g));
        a.land();
        a.land_now(&c, &g);
        let (mut pa, mut pb) = (Pose::rest(&c), Pose::rest(&c));
        for _ in 0..120 {
            let ctl = Control { forward: c.speed, turn: 0.3 };
            a.tick(&c, &g, ctl, &mut pa);
            b.tick(&c, &g, ctl, &mut pb);
        }
        assert_eq!(pa, pb);
        assert_eq!(a.airborne(), 1.0);
    }
}
