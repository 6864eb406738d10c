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

/// Seeds below `range` whose genome shows the failure when built with `fixes`.
fn triggering(range: u64, fixes: Fixes, fails: impl Fn(&creature::Creature) -> bool) -> Vec<u64> {
    (0..range).filter(|&s| fails(&creature::build::try_build_with(&walker(s), fixes).unwrap())).collect()
}

/// Failure 1: a first pair so large it blocks every other socket, and the thesis' rules
/// leave the creature tipping over; the repair (add, move, or one pair under the mass)
/// balances every such genome.
#[test]
fn regression_unbalanced_first_pair_is_repaired() {
    let seeds = triggering(200, thesis_without(|f| f.balance = false), |c| quality::balance_margin(c) < 0.0);
    assert!(seeds.len() >= 5, "too few genomes trigger the failure: {seeds:?}");
    for seed in seeds {
        let fixed = creature::build(&walker(seed));
        let m = quality::balance_margin(&fixed);
        assert!(m >= creature::attach::walking::BALANCE_MARGIN, "seed {seed}: margin {m}");
        assert!(!fixed.placement.as_ref().unwrap().repairs.is_empty(), "seed {seed}: balanced by a repair");
    }
}

fn centre_socket_height(c: &creature::Creature) -> f32 {
    c.socket(&format!("socket_{:02}_L", c.spine.len() / 2)).unwrap().position.y
}

fn lowest_hip(c: &creature::Creature) -> f32 {
    c.limbs.iter().filter(|l| l.kind == LimbKind::Leg).map(|l| l.root.y).fold(f32::MAX, f32::min)
}

/// Failure 2: the spine bend brings a wide socket near the ground and the thesis hangs tiny
/// legs there; sockets below 60% of the centre bone's height take no legs.
#[test]
fn regression_no_tiny_legs_on_sockets_near_the_ground() {
    let off = thesis_without(|f| f.low_sockets = false);
    let seeds = triggering(2000, off, |c| lowest_hip(c) < MIN_SOCKET_HEIGHT * centre_socket_height(c));
    assert!(seeds.len() >= 3, "too few genomes trigger the failure: {seeds:?}");
    for seed in seeds {
        let broken = creature::build::try_build_with(&walker(seed), off).unwrap();
        let fixed = creature::build(&walker(seed));
        let h = centre_socket_height(&fixed);
        assert!(
            lowest_hip(&fixed) >= MIN_SOCKET_HEIGHT * h - 1e-5,
            "seed {seed}: hip at {} of {h}",
            lowest_hip(&fixed)
        );
        let shortest = |c: &creature::Creature| {
            c.limbs.iter().filter(|l| l.kind == LimbKind::Leg).map(|l| l.length()).fold(f32::MAX, f32::min)
        };
        assert!(shortest(&fixed) > shortest(&broken), "seed {seed}: the shortest leg grows");
    }
}

/// Failure 3: overlap checks that ignore leg size let a large leg's stride sweep over its
/// neighbour's; sized footprints keep every stride range apart.
#[test]
fn regression_stride_ranges_account_for_leg_size() {
    let seeds = triggering(100, thesis_without(|f| f.sized_overlap = false), |c| quality::stride_gap(c) < 0.0);
    assert!(seeds.len() >= 5, "too few genomes trigger the failure: {seeds:?}");
    for seed in seeds {
        let fixed = creature::build(&walker(seed));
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
                assert_eq!(c.skeleton.parents[root], Some(c.spine[l.spine_index]), "{kind} {seed} {}", l.name);
                let first = &c.skeleton.names[root];
                match l.kind {
                    LimbKind::Leg | LimbKind::HangingLeg => {
                        assert!(first.starts_with("leg") && first.contains("_upper_"))
                    }
                    LimbKind::Arm => {
                        assert!(first.starts_with("arm") && c.skeleton.names[l.joints[2]].contains("_hand_"))
                    }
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
                    assert_eq!(c.limbs.iter().filter(|l| l.kind == LimbKind::Wing).count(), 2);
                    let pairs = c.limbs.iter().filter(|l| l.kind == LimbKind::HangingLeg).count() / 2;
                    assert!((1..=8).contains(&pairs), "{seed}: {pairs} pairs");
                }
                Kind::Swimming => assert_eq!(c.limbs.iter().filter(|l| l.kind == LimbKind::TailFin).count(), 1),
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
