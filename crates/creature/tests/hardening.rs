//! Regressions of issue 12 ("Hardening"), D: genomes `validate` accepts but `sample` never
//! draws, whose legs used to fold through themselves.

use creature::limb_genes::LegGenes;
use creature::{Genome, Kind, LimbKind, Limbs, quality};

/// The sampled genome of `kind` and `seed` with the legs' reach 0.6 and upper share 0.7: both
/// in range, but the upper bone alone is longer than the rest distance from hip to foot.
fn short_reach_long_thigh(kind: Kind, seed: u64) -> Genome {
    let mut g = Genome::sample(kind, seed);
    let legs: &mut LegGenes = match &mut g.limbs {
        Limbs::Walking(w) => &mut w.legs,
        Limbs::Flying(f) => &mut f.legs,
        Limbs::Swimming(_) => unreachable!("swimmers have no legs"),
    };
    legs.reach = 0.6;
    legs.upper = 0.7;
    g
}

fn joint(c: &creature::Creature, j: usize) -> glam::Vec3 {
    glam::Vec3::from(c.skeleton.rest_model()[j].translation)
}

/// Walkers: every knee above its foot and the ground (they were 5–7 cm under it in 23 of 30
/// seeds), nothing below the ground, no leg folded back past its foot.
#[test]
fn walkers_with_reach_0_6_and_upper_0_7_keep_their_knees_above_the_ground() {
    for seed in 0..30 {
        let g = short_reach_long_thigh(Kind::Walking, seed);
        let c = creature::try_build(&g).unwrap();
        let legs: Vec<_> = c.limbs.iter().filter(|l| l.kind == LimbKind::Leg).collect();
        assert!(!legs.is_empty(), "seed {seed}");
        for l in legs {
            let (knee, foot) = (joint(&c, l.joints[1]), joint(&c, l.joints[2]));
            assert!(knee.y > foot.y && knee.y > l.radius, "seed {seed} {}: knee at {knee}, foot at {foot}", l.name);
        }
        assert!(quality::lowest_point(&c) >= 0.0, "seed {seed}: {}", quality::lowest_point(&c));
        for check in quality::audit(&c) {
            assert!(check.passed(), "seed {seed}: {} fails by {}", check.name, check.margin);
        }
    }
}

/// Flyers: hanging legs' knees between hip and foot (they used to fold back past the foot).
#[test]
fn flyers_with_reach_0_6_and_upper_0_7_hang_unfolded_legs() {
    for seed in 0..30 {
        let c = creature::try_build(&short_reach_long_thigh(Kind::Flying, seed)).unwrap();
        let legs: Vec<_> = c.limbs.iter().filter(|l| l.kind == LimbKind::HangingLeg).collect();
        assert!(!legs.is_empty(), "seed {seed}");
        for l in legs {
            let (hip, knee, foot) = (joint(&c, l.joints[0]), joint(&c, l.joints[1]), joint(&c, l.joints[2]));
            // Both bones run towards the foot.
            let line = foot - hip;
            assert!((knee - hip).dot(line) > 0.0 && (foot - knee).dot(line) > 0.0, "seed {seed} {}", l.name);
        }
        for check in quality::audit(&c) {
            assert!(check.passed(), "seed {seed}: {} fails by {}", check.name, check.margin);
        }
    }
}

/// The fix moves the upper share only where the knee has no room: sampled legs keep the
/// genome's share (so sampled creatures are unchanged), a digitigrade leg's at most 0.5.
#[test]
fn sampled_legs_keep_the_genome_upper_share() {
    for kind in [Kind::Walking, Kind::Flying] {
        for seed in 0..200 {
            let g = Genome::sample(kind, seed);
            let share = match &g.limbs {
                Limbs::Walking(w) => w.legs.upper,
                Limbs::Flying(f) => f.legs.upper,
                Limbs::Swimming(_) => unreachable!(),
            };
            let c = creature::build(&g);
            for l in c.limbs.iter().filter(|l| matches!(l.kind, LimbKind::Leg | LimbKind::HangingLeg)) {
                let share = if l.hock > 0.0 { share.min(0.5) } else { share };
                let got = l.lengths[0] / l.length();
                assert!((got - share).abs() < 1e-5, "{kind} {seed} {}: {got} vs {share}", l.name);
            }
        }
    }
}
