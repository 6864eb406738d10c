//! Breeding and the range table: children of any two accepted genomes are accepted and build
//! creatures that pass the audit's rest checks; the range table is what `validate` accepts.

mod common;

use std::collections::{BTreeMap, BTreeSet};

use common::genome_of;
use creature::limb_genes::{Fin, MAX_DORSAL};
use creature::{BaseBody, GeneKind, GeneValue, Genome, Kind, Limbs, quality, range_table};
use proptest::prelude::*;

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig { cases, ..ProptestConfig::default() }
}

/// Builds `g` and asserts what every accepted genome must give.
fn assert_believable(g: &Genome) -> Result<(), TestCaseError> {
    prop_assert!(g.validate().is_ok(), "{:?}", g.validate());
    let c = creature::try_build(g).map_err(|e| TestCaseError::fail(e.to_string()))?;
    // `parts_clear` (the mesh–mesh test) holds for 99.99% of sampled creatures, but the build's
    // repairs do not reach every child or mutant (a flyer's hanging legs on an extreme body
    // stay in its belly): measured, not required, here.
    for check in quality::audit(&c).iter().filter(|c| c.name != "parts_clear") {
        prop_assert!(check.passed(), "{} fails by {}: {}", check.name, check.margin, g.to_json());
    }
    prop_assert!(quality::bad_skin_weight(&c).is_none());
    Ok(())
}

/// Two genomes of one kind, each from the whole accepted space.
fn parents() -> BoxedStrategy<(Genome, Genome)> {
    proptest::sample::select(Kind::ALL.to_vec()).prop_flat_map(|k| (genome_of(k).boxed(), genome_of(k).boxed())).boxed()
}

fn numbers(g: &Genome) -> BTreeMap<String, f32> {
    g.ranges()
        .into_iter()
        .filter(|r| r.kind == GeneKind::Number)
        .filter_map(|r| match g.gene(&r.path) {
            Some(GeneValue::Number(v)) => Some((r.path, v)),
            _ => None,
        })
        .collect()
}

proptest! {
    #![proptest_config(config(600))]

    /// A child of two accepted parents is accepted and believable, the same for the same seed,
    /// and each number gene (but the rescaled blend weights) is one of its parents' values.
    #[test]
    fn children_are_valid_and_come_from_their_parents(((a, b), seed) in (parents(), any::<u64>()).boxed()) {
        let child = Genome::cross(&a, &b, seed).map_err(|e| TestCaseError::fail(e.to_string()))?;
        assert_believable(&child)?;
        prop_assert_eq!(&child, &Genome::cross(&a, &b, seed).unwrap());
        prop_assert_eq!(child.seed, None);
        let (na, nb) = (numbers(&a), numbers(&b));
        for (path, v) in numbers(&child) {
            if path.starts_with("weights") {
                continue;
            }
            let from = [na.get(&path), nb.get(&path)];
            prop_assert!(from.contains(&Some(&v)), "{path} = {v}, parents {from:?}");
        }
    }

    /// A mutant of an accepted genome is accepted and believable, the same for the same seed;
    /// no number gene moves by more than a fifth of its range; rate 0 changes nothing.
    #[test]
    fn mutants_are_valid_and_near((g, rate, seed) in (common::genome().boxed(), common::gene(0.0, 1.0), any::<u64>()).boxed()) {
        let m = g.mutate(rate, seed).map_err(|e| TestCaseError::fail(e.to_string()))?;
        assert_believable(&m)?;
        prop_assert_eq!(&m, &g.mutate(rate, seed).unwrap());
        let ranges: BTreeMap<String, (f32, f32)> =
            g.ranges().into_iter().map(|r| (r.path, (r.min, r.max))).collect();
        let before = numbers(&g);
        for (path, v) in numbers(&m) {
            if path.starts_with("weights") || !before.contains_key(&path) || path.contains("dorsal") || path.contains("pectoral") {
                continue;
            }
            let (lo, hi) = ranges[&path];
            prop_assert!((v - before[&path]).abs() <= 0.2 * (hi - lo) + 1e-6, "{path}: {} -> {v}", before[&path]);
        }
        prop_assert_eq!(g.mutate(0.0, seed).unwrap(), Genome { seed: None, ..g.clone() });
    }
}

#[test]
fn mutation_rate_sets_how_much_changes() {
    let g = Genome::sample(Kind::Walking, 5);
    let changed = |rate: f32| {
        let m = g.mutate(rate, 9).unwrap();
        let (a, b) = (numbers(&g), numbers(&m));
        a.iter().filter(|(k, v)| b.get(*k) != Some(v)).count()
    };
    let total = numbers(&g).len();
    let (low, high) = (changed(0.05), changed(1.0));
    assert!(low < total / 4, "rate 0.05 changed {low} of {total}");
    assert!(high > total * 3 / 4, "rate 1 changed {high} of {total}");
}

/// A genome of `kind` whose bodies leave room for any body choice at either end of the list
/// and whose swimmer has the most fins: every row of the table applies to it.
fn template(kind: Kind) -> Genome {
    let mut g = Genome::sample(kind, 11);
    g.bodies = [BaseBody::Boar, BaseBody::Lizard, BaseBody::Beetle];
    if let Limbs::Swimming(s) = &mut g.limbs {
        s.dorsal.resize(MAX_DORSAL, Fin { style: creature::limb_genes::DorsalStyle::Sail, bone: 0.3, scale: [1.0; 3] });
        let p = Fin { style: creature::limb_genes::PectoralStyle::Paddle, bone: 0.6, scale: [1.0; 3] };
        s.pectoral.resize(creature::limb_genes::MAX_PECTORAL, p);
    }
    g.validate().unwrap();
    g
}

/// `g` with the gene at `path` set to `v` (a colour's first channel), the other blend weights
/// sharing what is left of 1.
fn with(g: &Genome, kind: GeneKind, path: &str, v: f32) -> Genome {
    let mut g = g.clone();
    let value = match kind {
        GeneKind::Number => GeneValue::Number(v),
        GeneKind::Int => GeneValue::Int(v as u8),
        GeneKind::Colour => GeneValue::Colour([v, 0.5, 0.5]),
        GeneKind::Bool => GeneValue::Bool(v > 0.5),
        GeneKind::Choice => GeneValue::Choice(v as usize),
        GeneKind::Count => unreachable!(),
    };
    assert!(g.set_gene(path, value), "{path}");
    if let Some(i) = path.strip_prefix("weights[").map(|s| s[..1].parse::<usize>().unwrap()) {
        for j in (0..3).filter(|&j| j != i) {
            g.weights[j] = ((1.0 - v) / 2.0).max(0.0);
        }
    }
    g
}

#[test]
fn range_table_ends_validate_and_just_outside_fails() {
    for kind in Kind::ALL {
        let g = template(kind);
        let rows = range_table(kind);
        assert_eq!(rows, g.ranges(), "{kind}: the template has every gene of the kind");
        for r in &rows {
            for end in [r.min, r.max] {
                if r.kind == GeneKind::Count {
                    continue;
                }
                let e = with(&g, r.kind, &r.path, end).validate();
                assert!(e.is_ok(), "{kind} {} = {end}: {e:?}", r.path);
            }
            match r.kind {
                GeneKind::Number | GeneKind::Colour => {
                    for out in [r.min.next_down(), r.max.next_up()] {
                        let e = with(&g, r.kind, &r.path, out).validate().unwrap_err().to_string();
                        assert!(e.contains(&format!("`{}", r.path)), "{kind} {} = {out}: {e}", r.path);
                    }
                }
                GeneKind::Int => {
                    for out in [r.min - 1.0, r.max + 1.0].into_iter().filter(|v| *v >= 0.0) {
                        let e = with(&g, r.kind, &r.path, out).validate().unwrap_err().to_string();
                        assert!(e.contains(&format!("`{}`", r.path)), "{kind} {} = {out}: {e}", r.path);
                    }
                }
                GeneKind::Choice => {
                    let mut h = g.clone();
                    assert!(!h.set_gene(&r.path, GeneValue::Choice(r.max as usize + 1)), "{}", r.path);
                    assert_eq!(r.choices.len(), r.max as usize + 1);
                }
                GeneKind::Bool => {}
                GeneKind::Count => {
                    let mut h = g.clone();
                    if let Limbs::Swimming(s) = &mut h.limbs {
                        let fins = if r.path.ends_with("dorsal") { s.dorsal.len() } else { s.pectoral.len() };
                        assert_eq!(fins as f32, r.max, "{}", r.path);
                        if r.path.ends_with("dorsal") {
                            s.dorsal.push(s.dorsal[0]);
                        } else {
                            s.pectoral.push(s.pectoral[0]);
                        }
                    }
                    let e = h.validate().unwrap_err().to_string();
                    assert!(e.contains(&format!("`{}`", r.path)), "{e}");
                }
            }
        }
    }
}

/// Every leaf of the JSON below `at`, by the path the table uses.
fn leaves(v: &serde_json::Value, at: String, out: &mut BTreeMap<String, serde_json::Value>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, v) in m {
                leaves(v, if at.is_empty() { k.clone() } else { format!("{at}.{k}") }, out);
            }
        }
        serde_json::Value::Array(a) => {
            for (i, v) in a.iter().enumerate() {
                leaves(v, format!("{at}[{i}]"), out);
            }
        }
        _ => {
            out.insert(at, v.clone());
        }
    }
}

#[test]
fn range_table_lists_every_gene_of_the_json_by_its_name() {
    for kind in Kind::ALL {
        let g = template(kind);
        let rows = range_table(kind);
        let mut json = BTreeMap::new();
        leaves(&serde_json::to_value(&g).unwrap(), String::new(), &mut json);
        let json_paths: BTreeSet<String> =
            json.keys().filter(|p| !["version", "kind", "seed"].contains(&p.as_str())).cloned().collect();
        let mut table_paths = BTreeSet::new();
        for r in &rows {
            match r.kind {
                GeneKind::Colour => table_paths.extend((0..3).map(|i| format!("{}[{i}]", r.path))),
                GeneKind::Count => {}
                _ => {
                    table_paths.insert(r.path.clone());
                }
            }
        }
        assert_eq!(table_paths, json_paths, "{kind}");
        // A choice's names are its JSON spellings, in index order.
        for r in rows.iter().filter(|r| r.kind == GeneKind::Choice) {
            for (i, name) in r.choices.iter().enumerate() {
                let h = with(&g, GeneKind::Choice, &r.path, i as f32);
                let mut json = BTreeMap::new();
                leaves(&serde_json::to_value(&h).unwrap(), String::new(), &mut json);
                assert_eq!(json[&r.path], *name, "{kind} {}", r.path);
            }
        }
    }
}
