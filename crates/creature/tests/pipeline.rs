//! The whole body pipeline over many seeds of each kind: the invariants of thesis 4.1.

use creature::{Genome, Kind, Side, quality};

const SEEDS: u64 = 1000;

fn each_creature(mut f: impl FnMut(Kind, u64, &creature::Creature)) {
    for kind in Kind::ALL {
        for seed in 0..SEEDS {
            let c = creature::try_build(&Genome::sample(kind, seed)).unwrap();
            f(kind, seed, &c);
        }
    }
}

#[test]
fn nothing_below_ground_and_no_nan_for_a_thousand_seeds_of_each_kind() {
    each_creature(|kind, seed, c| {
        assert!(quality::all_finite(c), "{kind} {seed}: non-finite number");
        let low = quality::lowest_point(c);
        assert!(low >= 0.0, "{kind} {seed}: vertex at y = {low}");
        // The ride height is the body centre's height, above the lowest point.
        assert!(c.ride_height > low);
    });
}

#[test]
fn head_in_front_of_tail_and_bones_inside_the_body() {
    each_creature(|kind, seed, c| {
        // The head/tail rule runs on the straight body, before the bend.
        let mut g = c.genome.clone();
        g.neck_bend = 0.0;
        g.tail_bend = 0.0;
        let straight = creature::build(&g);
        let p = &straight.mesh.positions;
        assert!(p[c.head_vertex].z > p[c.tail_vertex].z, "{kind} {seed}: head behind tail");
        assert_eq!((straight.head_vertex, straight.tail_vertex), (c.head_vertex, c.tail_vertex));
        let out = quality::bones_outside_body(c);
        assert!(out.is_empty(), "{kind} {seed}: bone points outside the body: {out:?}");
    });
}

#[test]
fn sockets_lie_on_the_surface_and_pair_up() {
    each_creature(|kind, seed, c| {
        let worst = quality::worst_socket_offset(c);
        assert!(worst < 1e-3, "{kind} {seed}: a socket is {worst} body lengths off the surface");
        let n = c.spine.len();
        assert_eq!(c.sockets.len(), 3 * (n - 2), "{kind} {seed}");
        for s in &c.sockets {
            assert!((1..n - 1).contains(&s.spine_index));
            assert_eq!(s.joint, c.spine[s.spine_index]);
            let dx = s.position.x;
            match s.side {
                Side::Left => assert!(dx > 0.0, "{kind} {seed} {}: left socket at x {dx}", s.name),
                Side::Right => {
                    assert!(dx < 0.0, "{kind} {seed} {}: right socket at x {dx}", s.name)
                }
                Side::Top => {}
            }
        }
        for k in 1..n - 1 {
            assert!(c.hip_widths[k] > 0.0);
            // Mirror images: the body is symmetric, and so are its sockets.
            let l = c.socket(&format!("socket_{k:02}_L")).unwrap().position;
            let r = c.socket(&format!("socket_{k:02}_R")).unwrap().position;
            let asym = (l - glam::Vec3::new(-r.x, r.y, r.z)).length() / c.body_length;
            assert!(asym < 1e-4, "{kind} {seed} socket {k}: left and right differ by {asym}");
        }
    });
}

#[test]
fn skin_weights_are_valid() {
    each_creature(|kind, seed, c| {
        if let Some((v, why)) = quality::bad_skin_weight(c) {
            panic!("{kind} {seed}: vertex {v}: {why}");
        }
    });
}

#[test]
fn skeleton_is_depth_first_and_named_as_designed() {
    each_creature(|kind, seed, c| {
        let sk = &c.skeleton;
        assert_eq!(sk.names[0], "root");
        for (i, p) in sk.parents.iter().enumerate().skip(1) {
            assert!(p.is_some_and(|p| p < i), "{kind} {seed}: joint {i} parent {p:?}");
        }
        for n in &sk.names {
            assert!(n.chars().all(|ch| ch.is_ascii_alphanumeric() || ch == '_'), "{n}");
        }
        let model = sk.rest_model();
        assert!(model[0].translation.length() < 1e-6, "root stands at the origin");
        if kind.centre_rooted() {
            assert!(sk.find("head").is_some() && sk.find("neck_00").is_some() && sk.find("tail_00").is_some());
            assert!(c.part("head").is_some());
        } else {
            assert_eq!(sk.parents[sk.find("spine_00").unwrap()], Some(0));
            // Swimmers are rooted at the head: spine_00 is the front-most bone.
            assert_eq!(c.spine[0], sk.find("spine_00").unwrap());
        }
    });
}

#[test]
fn bend_stays_within_its_limit() {
    for kind in [Kind::Walking, Kind::Flying] {
        for seed in 0..200 {
            let c = creature::build(&Genome::sample(kind, seed));
            let limit = (2.0 * creature::build::MAX_CHAIN_BEND_DEG / c.spine.len() as f32).to_radians();
            let mut total = 0.0;
            for (i, name) in c.skeleton.names.iter().enumerate() {
                if name.starts_with("neck_") || name.starts_with("tail_") {
                    let a = c.skeleton.rest[i].rotation.to_axis_angle().1;
                    assert!(a <= limit + 1e-5, "{kind} {seed} {name}: {a} > {limit}");
                    if name.starts_with("neck_") {
                        total += a;
                    }
                }
            }
            assert!(total.to_degrees() < creature::build::MAX_CHAIN_BEND_DEG + 1e-3);
        }
    }
}

#[test]
fn different_seeds_give_different_bodies_and_scales_vary() {
    for kind in Kind::ALL {
        let a = creature::build(&Genome::sample(kind, 10));
        let b = creature::build(&Genome::sample(kind, 11));
        assert_ne!(a.mesh.positions, b.mesh.positions);
        let scales: Vec<f32> = (0..200).map(|s| creature::build(&Genome::sample(kind, s)).scale).collect();
        let lo = scales.iter().copied().fold(f32::MAX, f32::min);
        let hi = scales.iter().copied().fold(0.0, f32::max);
        assert!(lo >= 0.5 && hi <= 2.0 && hi - lo > 1.0, "{kind}: scales {lo}..{hi}");
    }
}

#[test]
fn scale_makes_a_larger_animal_of_the_same_shape() {
    let mut g = Genome::sample(Kind::Walking, 5);
    g.scale = 1.0;
    let one = creature::build(&g);
    g.scale = 2.0;
    let two = creature::build(&g);
    for (a, b) in one.mesh.positions.iter().zip(&two.mesh.positions) {
        assert!((*a * 2.0 - *b).length() < 1e-4);
    }
    assert!((two.ride_height - 2.0 * one.ride_height).abs() < 1e-4);
    // Legs double, so do their stances and hip height; speed grows, but by Froude similarity
    // (v ∝ √h) where the gait caps it, not beyond twice.
    let (g1, g2) = (&one.motion.gaits, &two.motion.gaits);
    assert!((g2.hip_height - 2.0 * g1.hip_height).abs() < 1e-4);
    for (a, b) in g1.stance_max.iter().zip(&g2.stance_max) {
        assert!((b - 2.0 * a).abs() < 1e-4);
    }
    assert!(two.speed > one.speed && two.speed <= 2.0 * one.speed + 1e-5, "{} vs {}", two.speed, one.speed);
    for c in [&one, &two] {
        let fr = creature::anim::gait::froude(c.speed, c.motion.gaits.hip_height);
        assert!(fr <= creature::anim::gait::CRUISE_FR + 1e-4, "cruising at Fr {fr}");
    }
}

#[test]
fn ride_height_is_raised_when_the_bend_would_reach_the_ground() {
    // A lowered head and tail on the lowest ride height must lift the body, not sink the head.
    let mut g = Genome::sample(Kind::Walking, 8);
    g.ride_height = 0.0;
    g.neck_bend = -1.0;
    g.tail_bend = -1.0;
    g.head_size = 1.6;
    let c = creature::build(&g);
    assert!(quality::lowest_point(&c) >= 0.0);
    g.neck_bend = 0.0;
    g.tail_bend = 0.0;
    let straight = creature::build(&g);
    assert!(c.ride_height > straight.ride_height, "{} <= {}", c.ride_height, straight.ride_height);
}

#[test]
fn an_invalid_genome_is_an_error_from_try_build() {
    let mut g = Genome::sample(Kind::Flying, 1);
    g.ffd_z[2] = 0.0;
    let e = creature::try_build(&g).unwrap_err().to_string();
    assert!(e.contains("ffd_z[2]"), "{e}");
}

#[test]
fn every_part_has_the_kind_its_stage_gave_it() {
    use creature::{LimbKind, PartKind};
    each_creature(|kind, seed, c| {
        assert_eq!(c.parts[0].kind, PartKind::Body, "{kind} {seed}");
        let (mut feet, mut eyes) = (0, 0);
        for (k, p) in c.parts.iter().enumerate() {
            let limb = c.limbs.iter().find(|l| l.part == k);
            match p.kind {
                PartKind::Body => assert_eq!(k, 0, "{kind} {seed}: a second body"),
                PartKind::Limb(lk) => {
                    let l = limb.unwrap_or_else(|| panic!("{kind} {seed}: {} has no limb", p.name));
                    assert_eq!((l.kind, &l.name), (lk, &p.name), "{kind} {seed}");
                }
                PartKind::Foot { limb } => {
                    // On a standing leg, named after it.
                    let l = &c.limbs[limb];
                    assert!(l.kind == LimbKind::Leg && p.name.ends_with(&format!("_{}", l.name)), "{}", p.name);
                    feet += 1;
                }
                PartKind::Eye(i) => {
                    // The eye's centre lies within its part's box.
                    let e = c.eyes[i].centre;
                    let v = &c.mesh.positions[p.vertices.clone()];
                    let (lo, hi) = v.iter().fold((v[0], v[0]), |(l, h), q| (l.min(*q), h.max(*q)));
                    assert!(e.cmpge(lo).all() && e.cmple(hi).all(), "{kind} {seed}: {} is not eye {i}", p.name);
                    eyes += 1;
                }
                PartKind::Mane | PartKind::Back(_) => assert_eq!(kind, Kind::Walking, "{}", p.name),
                PartKind::TailTip => assert_ne!(kind, Kind::Swimming),
                _ => assert!(limb.is_none(), "{kind} {seed}: {} is a limb's part", p.name),
            }
        }
        assert_eq!(eyes, c.eyes.len(), "{kind} {seed}: eyes");
        if kind != Kind::Walking {
            assert_eq!(feet, 0);
        }
    });
}

/// A digitigrade walker's legs stand on their toes: each ankle is its hock's height over the
/// top of its pad, the pad on the ground ahead of it, a metatarsus between them on the foot
/// joint; a plantigrade walker's pads are under their ankles, and so are those of legs with
/// other than forward knees whatever the gene.
#[test]
fn digitigrade_walkers_stand_on_their_toes() {
    let (mut digitigrade, mut kept) = (0, 0);
    for seed in 0..300 {
        let g = Genome::sample(Kind::Walking, seed);
        let creature::Limbs::Walking(w) = &g.limbs else { unreachable!() };
        let c = creature::build(&g);
        let legs: Vec<&creature::Limb> = c.limbs.iter().filter(|l| l.kind == creature::LimbKind::Leg).collect();
        if w.legs.digitigrade == 0.0 || w.legs.knee != creature::Knee::Forward {
            assert!(legs.iter().all(|l| l.hock == 0.0), "walker {seed}: a plantigrade leg with a hock");
            continue;
        }
        digitigrade += 1;
        if legs.iter().any(|l| l.hock > 0.0) {
            kept += 1;
        }
        for l in legs.iter().filter(|l| l.hock > 0.0) {
            let leg_length: f32 = l.lengths.iter().sum();
            assert!(l.tip.y > l.hock, "walker {seed} {}: ankle at {} under its hock {}", l.name, l.tip.y, l.hock);
            let part = &c.parts[l.part];
            let at = |v: usize| c.mesh.positions[v];
            // The sole: the leg's vertices near the ground lie ahead of the ankle.
            let sole: Vec<usize> = part.vertices.clone().filter(|&v| at(v).y < 0.25 * l.hock).collect();
            assert!(!sole.is_empty(), "walker {seed} {}: no pad", l.name);
            let ahead = sole.iter().map(|&v| at(v).z - l.tip.z).sum::<f32>() / sole.len() as f32;
            assert!(ahead > 0.2 * l.hock, "walker {seed} {}: pad {ahead} ahead of the ankle", l.name);
            // The metatarsus: the foot joint carries the leg from its pad up to its ankle.
            let foot = l.joints[2] as u16;
            let ys: Vec<f32> =
                part.vertices.clone().filter(|&v| c.mesh.joints[v][0] == foot).map(|v| at(v).y).collect();
            let span = ys.iter().fold(f32::MIN, |a, &b| a.max(b)) - ys.iter().fold(f32::MAX, |a, &b| a.min(b));
            assert!(span > 0.8 * l.hock, "walker {seed} {}: the foot spans {span} of a hock {}", l.name, l.hock);
            assert!(l.hock < 0.5 * leg_length, "walker {seed} {}: hock {} of a {leg_length} leg", l.name, l.hock);
        }
    }
    assert!(digitigrade > 40, "{digitigrade} digitigrade walkers of 300");
    assert!(kept as f32 >= 0.95 * digitigrade as f32, "{kept} of {digitigrade} keep a hock");
}
