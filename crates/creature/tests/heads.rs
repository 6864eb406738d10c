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
            assert_eq!(c.eyes.len(), 2, "{kind} {seed}");
            // The joints the build records are the ones engines find by name.
            for (eye, name) in c.eyes.iter().zip(["eye_L", "eye_R"]) {
                assert_eq!(sk.find(name), Some(eye.joint), "{kind} {seed}: {name}");
            }
            if let Some(h) = &c.head {
                assert_eq!((sk.find("head"), Some(h.jaw)), (Some(h.joint), Some(jaw)), "{kind} {seed}");
            }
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

/// A fish whose front is a thread and whose pectoral fins' roots stand taller than it: a
/// genome at the edge of the accepted space, found by the property test, whose eyes were
/// hidden from the side and the front wherever the first search looked. They go where the
/// fins leave them in sight.
#[test]
fn a_thin_front_behind_tall_fins_still_shows_its_eyes() {
    let g = Genome::from_json(THIN_FRONT).expect("the genome parses");
    g.validate().expect("the genome is accepted");
    let c = creature::build(&g);
    assert_eq!(c.eyes.len(), 2);
    assert_eq!(quality::hidden_eyes(&c), 0, "eyes {:?}", c.eyes);
    assert!(quality::audit(&c).iter().all(|check| check.passed()), "{:?}", quality::audit(&c));
}

const THIN_FRONT: &str = r#"{"version":1,"kind":"swimming","seed":null,"bodies":["lizard","serpent","bird"],"weights":[1.0,0.0,0.0],"ffd_x":[0.3,0.3,0.3,0.3,0.3,0.3,0.3,0.3,0.3,0.52686673,0.3358955],"ffd_y":[0.3,0.3,0.3,0.3,0.3,0.3,0.3,0.3,0.3,0.3,0.3],"ffd_z":[0.3,0.3,0.3,2.0,2.0,2.0,0.3,0.3,2.0,2.0],"ride_height":0.0,"neck_bend":-1.0,"tail_bend":-1.0,"head_size":0.6,"scale":0.5,"speed_factor":0.5,"palette":{"back":[0.0,0.0,0.0],"belly":[0.0,0.0,0.0],"accent":[0.0,0.0,0.0]},"stripes":0,"limbs":{"swimming":{"dorsal":[],"pectoral":[{"style":"paddle","bone":0.0,"scale":[2.0,2.0,2.0]}],"tail":{"style":"forked","bone":0.0,"scale":[0.5,0.5,0.5]}}},"gait":{"hop":0.0,"bound":0.0,"lead":0.0},"head":{"snout":0.0,"taper":0.0,"jaw":0.0,"dome":0.0,"eye_size":0.0,"eye_front":0.0,"ears":0.0,"ear_size":0.0,"horns":0.0,"horn_length":0.0,"horn_curve":0.0,"horn_twist":0.0,"antennae":0.0,"crest":0.0,"eye":[0.0,0.0,0.0],"pupil":[0.0,0.0,0.0],"keratin":[0.0,0.0,0.0]},"paint":{"countershade":0.0,"spots":0.0,"bands":0.0,"mottle":0.0,"offset":0.0},"accessories":{"back":"none","back_size":0.0,"back_count":0.0,"back_extent":0.0,"tail":"none","tail_size":0.0,"tint":0.0,"feet":"pad","toe_length":0.0,"mane":"none","mane_size":0.0},"fish":{"profile":"fusiform","profile_amount":0.0,"ridge":0.0,"ridge_height":0.0,"anal":0.0,"anal_size":0.0,"pelvic":0.0,"pelvic_size":0.0,"sword":0.0,"sword_length":0.0}}"#;
