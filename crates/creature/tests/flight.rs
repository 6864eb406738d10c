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

/// A flyer put down at once ([`Animator::land_now`]) stands from its first tick as it stays:
/// its hanging feet do not move over its first second (the first tick used to carry them down
/// by the whole drop from flying height, onto the ground, and a foot whose rest point under a
/// body standing on its belly is above it rose back over a second, its leg straightened into
/// the belly).
#[test]
fn flyers_put_down_stand_still_from_the_first_tick() {
    let g = creature::Flat::default();
    let (mut legs, mut hanging_free) = (0, 0);
    for seed in 0..60 {
        let c = creature::build(&Genome::sample(Kind::Flying, seed));
        let feet: Vec<usize> = c.limbs.iter().filter(|l| l.kind == LimbKind::HangingLeg).map(|l| l.joints[2]).collect();
        if feet.is_empty() {
            continue;
        }
        let mut a = Animator::new(&c, &g);
        let mut pose = Pose::rest(&c);
        a.land_now(&c, &g);
        let still = Control { forward: 0.0, turn: 0.0 };
        a.tick(&c, &g, still, &mut pose);
        let first: Vec<Vec3> = feet.iter().map(|&j| Vec3::from(pose.world[j].translation)).collect();
        for _ in 0..60 {
            a.tick(&c, &g, still, &mut pose);
        }
        for (&j, p) in feet.iter().zip(&first) {
            let now = Vec3::from(pose.world[j].translation);
            let moved = now.distance(*p) / c.body_length;
            assert!(moved < 1e-3, "seed {seed}: a standing foot moved {moved} body lengths in its first second");
            legs += 1;
            let leg = c.limbs.iter().find(|l| l.kind == LimbKind::HangingLeg && l.joints[2] == j).unwrap();
            if now.y > 2.0 * STAND_FOOT * leg.length() {
                hanging_free += 1;
            }
        }
    }
    // Some feet hang over the ground (their body rests on its belly): the case that moved.
    assert!(hanging_free > 0 && legs > hanging_free, "{hanging_free} of {legs} feet off the ground");
}

/// A hanging foot keeps its turn against the body in a banked turn as in straight flight: the
/// body carries it, as it carries the leg (held level to the heading, a foot under a body
/// banked by 45° turned as far against it and its shin, its toes into the belly).
#[test]
fn hanging_feet_bank_with_the_body() {
    let g = creature::Flat::default();
    let (mut banked, mut feet) = (0, 0);
    for seed in 0..24 {
        let c = creature::build(&Genome::sample(Kind::Flying, seed));
        let (mut a, mut b) = (Animator::new(&c, &g), Animator::new(&c, &g));
        let (mut pa, mut pb) = (Pose::rest(&c), Pose::rest(&c));
        for _ in 0..120 {
            a.tick(&c, &g, Control { forward: c.speed, turn: 0.0 }, &mut pa);
            b.tick(&c, &g, Control { forward: c.speed, turn: 1.0 }, &mut pb);
        }
        let (_, ra, _) = pa.world[0].to_scale_rotation_translation();
        let (_, rb, _) = pb.world[0].to_scale_rotation_translation();
        let (_, _, roll) = (ra.inverse() * rb).to_euler(glam::EulerRot::YXZ);
        if roll.abs() > 0.2 {
            banked += 1;
        }
        for l in c.limbs.iter().filter(|l| l.kind == LimbKind::HangingLeg) {
            // The foot's rotation in the frame of the body joint its leg hangs from.
            let parent = c.skeleton.parents[l.joints[0]].unwrap();
            let carried =
                |p: &Pose| (p.world[parent].inverse() * p.world[l.joints[2]]).to_scale_rotation_translation().1;
            let turn = carried(&pa).angle_between(carried(&pb));
            assert!(turn < 0.02, "seed {seed}: {} turned {turn} rad against the body in a turn", l.name);
            feet += 1;
        }
    }
    assert!(banked > 12 && feet > 0, "{banked} banked, {feet} feet");
}
