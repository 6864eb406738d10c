//! Limb placement on generated creatures: the audit over thousands of seeds, and regression
//! tests for the three failures thesis 4.2.3 names, each from a genome that triggers it.

use creature::attach::walking::{Fixes, MIN_SOCKET_HEIGHT};
use creature::{Genome, Kind, LimbKind, quality};

const AUDIT_SEEDS: u64 = 2000;

#[test]
fn audit_passes_for_two_thousand_seeds_of_each_kind() {
    for kind in Kind::ALL {
        let mut report = quality::AuditReport::default();
        for seed in 0..AUDIT_SEEDS {
            let c = creature::build(&Genome::sample(kind, seed));
            report.add(seed, &quality::audit(&c));
        }
        for c in &report.checks {
            assert_eq!(c.passed, c.total, "{kind} {}: worst {:?}", c.name, c.worst);
        }
    }
}

fn walker(seed: u64) -> Genome {
    Genome::sample(Kind::Walking, seed)
}

fn thesis_without(fix: impl Fn(&mut Fixes)) -> Fixes {
    let mut f = Fixes::default();
    fix(&mut f);
    f
}

/// Failure 1: a single large pair takes every socket near it and the thesis' rules leave the
/// creature tipping over; the repair balances it.
#[test]
fn regression_unbalanced_first_pair_is_repaired() {
    for seed in [1, 3, 9] {
        let g = walker(seed);
        let broken =
            creature::build::try_build_with(&g, thesis_without(|f| f.balance = false)).unwrap();
        assert!(
            quality::balance_margin(&broken) < 0.0,
            "seed {seed} no longer triggers the failure"
        );
        let fixed = creature::build(&g);
        let m = quality::balance_margin(&fixed);
        assert!(
            m >= creature::attach::walking::BALANCE_MARGIN,
            "seed {seed}: margin {m}"
        );
        assert!(
            !fixed.placement.as_ref().unwrap().repairs.is_empty(),
            "seed {seed}: balanced by a repair"
        );
    }
}

fn leg_lengths(c: &creature::Creature) -> Vec<f32> {
    c.limbs
        .iter()
        .filter(|l| l.kind == LimbKind::Leg)
        .map(|l| l.length())
        .collect()
}

/// Failure 2: the bend brings sockets near the ground and the thesis attaches tiny legs
/// there; low sockets are skipped.
#[test]
fn regression_no_tiny_legs_on_sockets_near_the_ground() {
    for seed in [1298, 7488, 10450] {
        let g = walker(seed);
        let broken =
            creature::build::try_build_with(&g, thesis_without(|f| f.low_sockets = false)).unwrap();
        let l = leg_lengths(&broken);
        let ratio =
            l.iter().copied().fold(f32::MAX, f32::min) / l.iter().copied().fold(0.0, f32::max);
        assert!(
            ratio < 0.35,
            "seed {seed} no longer triggers the failure: {l:?}"
        );

        let fixed = creature::build(&g);
        let centre = fixed
            .socket(&format!("socket_{:02}_L", fixed.spine.len() / 2))
            .unwrap()
            .position
            .y;
        for limb in fixed.limbs.iter().filter(|l| l.kind == LimbKind::Leg) {
            assert!(
                limb.root.y >= MIN_SOCKET_HEIGHT * centre - 1e-5,
                "seed {seed} {}: hip at {}",
                limb.name,
                limb.root.y
            );
        }
        let l = leg_lengths(&fixed);
        let fixed_ratio =
            l.iter().copied().fold(f32::MAX, f32::min) / l.iter().copied().fold(0.0, f32::max);
        assert!(
            fixed_ratio > ratio && fixed_ratio >= 0.45,
            "seed {seed}: {l:?}"
        );
    }
}

/// Failure 3: overlap checks that ignore leg size let a large leg's stride sweep over its
/// neighbour's; sized footprints keep every stride range apart.
#[test]
fn regression_stride_ranges_account_for_leg_size() {
    for seed in [0, 1, 2] {
        let g = walker(seed);
        let broken =
            creature::build::try_build_with(&g, thesis_without(|f| f.sized_overlap = false))
                .unwrap();
        assert!(
            quality::stride_gap(&broken) < 0.0,
            "seed {seed} no longer triggers the failure"
        );
        let fixed = creature::build(&g);
        assert!(quality::stride_gap(&fixed) >= 0.0, "seed {seed}");
    }
}

#[test]
fn limbs_are_named_as_designed_and_parented_to_their_bone() {
    for kind in Kind::ALL {
        for seed in 0..50 {
            let c = creature::build(&Genome::sample(kind, seed));
            for l in &c.limbs {
                let root = l.joints[0];
                assert_eq!(
                    c.skeleton.parents[root],
                    Some(c.spine[l.spine_index]),
                    "{kind} {seed} {}",
                    l.name
                );
                let first = &c.skeleton.names[root];
                match l.kind {
                    LimbKind::Leg | LimbKind::HangingLeg => {
                        assert!(first.starts_with("leg") && first.contains("_upper_"))
                    }
                    LimbKind::Arm => assert!(
                        first.starts_with("arm")
                            && c.skeleton.names[l.joints[2]].contains("_hand_")
                    ),
                    LimbKind::Wing => assert!(first.starts_with("wing0_00_")),
                    LimbKind::DorsalFin => {
                        assert!(first.starts_with("fin_dorsal") && first.ends_with("_00"))
                    }
                    LimbKind::PectoralFin => assert!(first.starts_with("fin_pectoral")),
                    LimbKind::TailFin => assert_eq!(first, "tailfin_00"),
                }
                if let Some(side) = l.side {
                    assert!(first.ends_with(&format!("_{}", side.suffix())), "{first}");
                }
            }
            match kind {
                Kind::Walking => assert!(c.limbs.iter().any(|l| l.kind == LimbKind::Leg)),
                Kind::Flying => {
                    assert_eq!(
                        c.limbs.iter().filter(|l| l.kind == LimbKind::Wing).count(),
                        2
                    );
                    let pairs = c
                        .limbs
                        .iter()
                        .filter(|l| l.kind == LimbKind::HangingLeg)
                        .count()
                        / 2;
                    assert!((1..=8).contains(&pairs), "{seed}: {pairs} pairs");
                }
                Kind::Swimming => assert_eq!(
                    c.limbs
                        .iter()
                        .filter(|l| l.kind == LimbKind::TailFin)
                        .count(),
                    1
                ),
            }
        }
    }
}

#[test]
fn a_larger_creature_has_proportionally_larger_limbs() {
    let mut g = Genome::sample(Kind::Walking, 21);
    g.scale = 1.0;
    let one = creature::build(&g);
    g.scale = 2.0;
    let two = creature::build(&g);
    assert_eq!(one.limbs.len(), two.limbs.len());
    for (a, b) in one.limbs.iter().zip(&two.limbs) {
        assert!((b.length() / a.length() - 2.0).abs() < 1e-3);
        assert!((b.radius / a.radius - 2.0).abs() < 1e-3);
    }
}
