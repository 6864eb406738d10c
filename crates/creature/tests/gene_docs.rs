//! The gene fields' doc comments state their accepted ranges in prose (``in `[0.3, 2]` ``,
//! `` `1..=8` ``, or a struct's "each in `[0, 1]`"); the ranges themselves live once, in
//! `creature::gene_spec`. This test reads the sources and checks that every range a doc
//! states is the one `validate` accepts (the range table's rows), so the two cannot drift.

use std::collections::BTreeMap;

use creature::Kind;
use creature::genes::GeneKind;

/// Each gene struct's source, its name, and the range-table path prefixes of its fields.
const STRUCTS: [(&str, &str, &[&str]); 12] = [
    (include_str!("../src/genome.rs"), "Genome", &[""]),
    (include_str!("../src/genome.rs"), "Palette", &["palette."]),
    (include_str!("../src/genome.rs"), "GaitGenes", &["gait."]),
    (include_str!("../src/head/mod.rs"), "HeadGenes", &["head."]),
    (include_str!("../src/paint/mod.rs"), "PaintGenes", &["paint."]),
    (include_str!("../src/accessories/mod.rs"), "AccessoryGenes", &["accessories."]),
    (include_str!("../src/fish.rs"), "FishGenes", &["fish."]),
    (include_str!("../src/limb_genes.rs"), "LegGenes", &["limbs.walking.legs.", "limbs.flying.legs."]),
    (include_str!("../src/limb_genes.rs"), "WalkGenes", &["limbs.walking."]),
    (include_str!("../src/limb_genes.rs"), "FlyGenes", &["limbs.flying."]),
    (
        include_str!("../src/limb_genes.rs"),
        "Fin",
        &["limbs.swimming.dorsal.", "limbs.swimming.pectoral.", "limbs.swimming.tail."],
    ),
    (include_str!("../src/limb_genes.rs"), "SwimGenes", &["limbs.swimming."]),
];

/// The first range a doc text states: `` `[a, b]` `` or `` `a..=b` ``.
fn stated_range(doc: &str) -> Option<(f32, f32)> {
    let mut rest = doc;
    while let Some(k) = rest.find('`') {
        let after = &rest[k + 1..];
        let end = after.find('`')?;
        let quoted = &after[..end];
        let pair = if let Some(inner) = quoted.strip_prefix('[').and_then(|q| q.strip_suffix(']')) {
            inner.split_once(", ")
        } else {
            quoted.split_once("..=")
        };
        if let Some((a, b)) = pair
            && let (Ok(a), Ok(b)) = (a.trim().parse::<f32>(), b.trim().parse::<f32>())
        {
            return Some((a, b));
        }
        rest = &after[end + 1..];
    }
    None
}

/// The fields of struct `name` in `source` with the range their docs state, and whether it
/// is their own (or the struct doc's "each in ...", where they state none).
fn documented_fields(source: &str, name: &str) -> Vec<(String, (f32, f32), bool)> {
    let mut doc = String::new();
    let mut struct_range = None;
    let mut inside = false;
    let mut out = Vec::new();
    for line in source.lines() {
        let t = line.trim();
        if let Some(d) = t.strip_prefix("///") {
            doc.push_str(d);
            doc.push(' ');
            continue;
        }
        if t.starts_with("#[") {
            continue;
        }
        if !inside {
            let opens = t.strip_prefix("pub struct ").is_some_and(|r| r.split(['<', ' ', '{']).next() == Some(name));
            if opens {
                inside = true;
                struct_range = doc.find("each in").and_then(|k| stated_range(&doc[k..]));
            }
        } else if t == "}" {
            break;
        } else if let Some(field) = t.strip_prefix("pub ").and_then(|r| r.split_once(':')).map(|(f, _)| f) {
            match (stated_range(&doc), struct_range) {
                (Some(own), _) => out.push((field.to_string(), own, true)),
                (None, Some(each)) => out.push((field.to_string(), each, false)),
                (None, None) => {}
            }
        }
        doc.clear();
    }
    assert!(inside, "no struct {name}");
    out
}

#[test]
fn every_range_a_gene_doc_states_is_the_accepted_one() {
    // Every numeric gene path of every kind (indices dropped) with its accepted range (a
    // choice's or a switch's row holds indices, which no doc states as a range).
    let mut rows: BTreeMap<String, Vec<(f32, f32)>> = BTreeMap::new();
    for kind in Kind::ALL {
        for r in creature::genes::range_table(kind) {
            if matches!(r.kind, GeneKind::Choice | GeneKind::Bool) {
                continue;
            }
            let mut path = String::new();
            let mut skip = false;
            for ch in r.path.chars() {
                match ch {
                    '[' => skip = true,
                    ']' => skip = false,
                    _ if !skip => path.push(ch),
                    _ => {}
                }
            }
            rows.entry(path).or_default().push((r.min, r.max));
        }
    }
    let mut checked = 0;
    for (source, name, prefixes) in STRUCTS {
        for (field, (lo, hi), own) in documented_fields(source, name) {
            let found: Vec<&(f32, f32)> =
                prefixes.iter().filter_map(|p| rows.get(&format!("{p}{field}"))).flatten().collect();
            if found.is_empty() && !own {
                // A choice under a struct's "each in": not a number.
                continue;
            }
            assert!(!found.is_empty(), "{name}.{field}: its doc states [{lo}, {hi}] but no numeric gene has that path");
            for &&(min, max) in &found {
                assert!(
                    (min - lo).abs() < 1e-6 && (max - hi).abs() < 1e-6,
                    "{name}.{field}: its doc states [{lo}, {hi}], validate accepts [{min}, {max}]"
                );
            }
            checked += 1;
        }
    }
    // The docs state ranges for most genes: the test compares real text.
    assert!(checked >= 60, "only {checked} documented ranges found");
}
