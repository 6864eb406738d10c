//! Procedural heads over many seeds: the joints engines look for, the allometric bounds, the
//! eyes, and the head's height over a standing walker's shoulders.

use creature::{Genome, Kind, quality};

#[test]
fn every_head_has_a_jaw_and_two_seen_eyes() {
    for kind in Kind::ALL {
        for seed in 0..150 {
            let c = creature::build(&Genome::sample(kind, seed));
            let sk = &c.skeleton;
            let jaw = sk.find("jaw").unwrap_or_else(|| panic!("{kind} {seed}: no jaw"));
            for eye in ["eye_L", "eye_R"] {
                assert!(sk.find(eye).is_some(), "{kind} {seed}: no {eye}");
            }
            assert_eq!(c.eyes.len(), 2, "{kind} {seed}");
            assert_eq!(quality::hidden_eyes(&c), 0, "{kind} {seed}: an eye is hidden");
            // The eyes are mirror images: same height and depth, opposite sides.
            let (l, r) = (c.eyes[0], c.eyes[1]);
            assert!(l.centre.x > 0.0 && r.centre.x < 0.0, "{kind} {seed}");
            assert!((l.centre.x + r.centre.x).abs() < 1e-4 && (l.centre.y - r.centre.y).abs() < 1e-4);
            if kind.centre_rooted() {
                let head = sk.find("head").expect("a head joint");
                assert_eq!(sk.parents[jaw], Some(head), "{kind} {seed}: jaw not under head");
                let h = c.head.as_ref().expect("head measures");
                let share = h.length / c.body_length;
                assert!((0.12..=0.35).contains(&share), "{kind} {seed}: head {share} of body length");
                assert!(h.width <= creature::head::WIDTH_FACTOR * h.neck_width + 1e-6, "{kind} {seed}");
                // Never wider than the body (seed 42's ball head was).
                let body_width = c.hip_widths.iter().copied().fold(0.0, f32::max);
                assert!(h.width < body_width, "{kind} {seed}: head {} wider than body {body_width}", h.width);
            } else {
                assert!(c.head.is_none());
                assert!(c.part("gill_L").is_some() && c.part("gill_R").is_some(), "{seed}: no gills");
            }
        }
    }
}

#[test]
fn a_standing_walkers_head_is_not_below_its_shoulders() {
    for seed in 0..300 {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let h = c.head.as_ref().expect("walkers have heads");
        let front = c.limbs.iter().filter(|l| l.kind == creature::LimbKind::Leg && l.pair == 0);
        for leg in front.filter(|l| l.spine_index <= c.spine.len() / 2) {
            assert!(h.centre.y >= leg.root.y, "seed {seed}: head {} below shoulder {}", h.centre.y, leg.root.y);
        }
        assert!(quality::head_height_margin(&c) >= 0.0, "seed {seed}");
    }
}

#[test]
fn head_genes_vary_the_heads() {
    let walkers: Vec<_> = (0..200).map(|s| creature::build(&Genome::sample(Kind::Walking, s))).collect();
    let with = |name: &str| walkers.iter().filter(|c| c.part(name).is_some()).count();
    // Ears, horns and crests each appear on some heads and not on others.
    for part in ["ear_L", "horn0_L"] {
        let n = with(part);
        assert!(n > 10 && n < 190, "{part}: {n} of 200");
    }
    let flyers: Vec<_> = (0..200).map(|s| creature::build(&Genome::sample(Kind::Flying, s))).collect();
    let beaks = flyers.iter().filter(|c| c.part("beak").is_some()).count();
    let antennae = flyers.iter().filter(|c| c.part("antenna0_L").is_some()).count();
    assert!(beaks > 10 && antennae > 10, "beaks {beaks}, antennae {antennae}");
    let lengths: Vec<f32> = walkers.iter().map(|c| c.head.as_ref().unwrap().length / c.body_length).collect();
    let (lo, hi) = lengths.iter().fold((f32::MAX, f32::MIN), |(a, b), &x| (a.min(x), b.max(x)));
    assert!(hi - lo > 0.05, "head lengths {lo}..{hi}");
}
