//! Fuzz-style property tests of `Genome::from_json`: whatever the text (random bytes,
//! truncations, valid genomes with fields removed, renamed or replaced by huge strings, NaN
//! tokens, deep nesting), reading never panics, and every error is one line of bounded length.

use creature::{Genome, Kind};
use proptest::prelude::*;
use proptest::sample::Index;
use serde_json::Value;

/// Longest error message accepted, in characters.
const MAX_MESSAGE: usize = 500;

/// Reads `text`; an error must be one short line, a genome must build.
fn read(text: &str) -> Result<(), TestCaseError> {
    match Genome::from_json(text) {
        Ok(g) => {
            prop_assert!(creature::try_build(&g).is_ok(), "an accepted genome builds");
        }
        Err(e) => {
            let m = e.to_string();
            prop_assert!(!m.contains(['\n', '\r']), "not one line: {m:?}");
            prop_assert!(m.chars().count() <= MAX_MESSAGE, "{} characters: {}", m.chars().count(), m);
        }
    }
    Ok(())
}

/// Every JSON pointer inside `v` (objects' keys and arrays' items), the root excluded.
fn pointers(v: &Value, at: &str, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = format!("{at}/{}", k.replace('~', "~0").replace('/', "~1"));
                out.push(p.clone());
                pointers(x, &p, out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                let p = format!("{at}/{i}");
                out.push(p.clone());
                pointers(x, &p, out);
            }
        }
        _ => {}
    }
}

/// A value nested `depth` deep in arrays or objects.
fn nested(depth: usize, objects: bool) -> Value {
    let mut v = Value::from(1);
    for _ in 0..depth {
        v = if objects { serde_json::json!({ "a": v }) } else { Value::Array(vec![v]) };
    }
    v
}

/// One change to a valid genome's JSON value.
#[derive(Clone, Debug)]
enum Mutation {
    Remove,
    Rename(String),
    Replace(Value),
    AddKey(String),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let value = prop_oneof![
        (1usize..200_000).prop_map(|n| Value::from("é".repeat(n))),
        "\\PC{0,60}".prop_map(Value::from),
        any::<f64>().prop_map(Value::from),
        any::<i64>().prop_map(Value::from),
        any::<bool>().prop_map(Value::from),
        Just(Value::Null),
        (0usize..300, any::<bool>()).prop_map(|(d, o)| nested(d, o)),
    ];
    prop_oneof![
        Just(Mutation::Remove),
        "[a-z_]{0,12}".prop_map(Mutation::Rename),
        value.prop_map(Mutation::Replace),
        prop_oneof!["[a-z_]{1,12}", (1usize..100_000).prop_map(|n| "k".repeat(n))].prop_map(Mutation::AddKey),
    ]
}

/// Applies `m` at the `at`-th place of `v`.
fn mutate(v: &mut Value, at: Index, m: &Mutation) {
    let mut ps = Vec::new();
    pointers(v, "", &mut ps);
    let p = ps[at.index(ps.len())].clone();
    let (parent, last) = p.rsplit_once('/').expect("pointers start with /");
    let Some(target) = v.pointer_mut(parent) else { return };
    match (target, m) {
        (Value::Object(o), Mutation::Remove) => {
            o.remove(last);
        }
        (Value::Array(a), Mutation::Remove) => {
            a.remove(last.parse().expect("array index"));
        }
        (Value::Object(o), Mutation::Rename(to)) => {
            if let Some(x) = o.remove(last) {
                o.insert(to.clone(), x);
            }
        }
        (Value::Object(o), Mutation::AddKey(k)) => {
            o.insert(k.clone(), Value::from(1));
        }
        (t, Mutation::Replace(x)) => {
            if let Some(slot) = t.pointer_mut(&format!("/{last}")) {
                *slot = x.clone();
            }
        }
        _ => {}
    }
}

fn valid_text() -> impl Strategy<Value = String> {
    (prop::sample::select(Kind::ALL.to_vec()), any::<u64>()).prop_map(|(k, s)| Genome::sample(k, s).to_json())
}

/// Replaces the `at`-th number of `text` with `token`.
fn replace_number(text: &str, at: Index, token: &str) -> String {
    let starts: Vec<usize> = text
        .char_indices()
        .filter(|&(i, c)| {
            (c.is_ascii_digit() || c == '-') && !text[..i].ends_with(|p: char| p.is_ascii_alphanumeric() || p == '.')
        })
        .map(|(i, _)| i)
        .collect();
    if starts.is_empty() {
        return text.to_owned();
    }
    let i = starts[at.index(starts.len())];
    let end = text[i..].find([',', '\n', ']', '}']).map_or(text.len(), |e| i + e);
    format!("{}{token}{}", &text[..i], &text[end..])
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        read(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,400}") {
        read(&text)?;
    }

    #[test]
    fn truncated_genomes_never_panic(text in valid_text(), cut in any::<Index>()) {
        let mut at = cut.index(text.len() + 1);
        while !text.is_char_boundary(at) {
            at -= 1;
        }
        read(&text[..at])?;
    }

    #[test]
    fn mutated_genomes_never_panic(
        text in valid_text(),
        changes in proptest::collection::vec((any::<Index>(), mutation()), 1..4),
    ) {
        let mut v: Value = serde_json::from_str(&text).unwrap();
        for (at, m) in &changes {
            mutate(&mut v, *at, m);
        }
        read(&serde_json::to_string_pretty(&v).unwrap())?;
        read(&v.to_string())?;
        // The value reader, as a .glb reader uses it, gives the same bounded errors.
        if let Err(e) = Genome::from_json_value(&v) {
            let m = e.to_string();
            prop_assert!(!m.contains('\n') && m.chars().count() <= MAX_MESSAGE, "{m}");
        }
    }

    #[test]
    fn non_numbers_and_flipped_bytes_never_panic(
        text in valid_text(),
        at in any::<Index>(),
        token in prop::sample::select(vec!["NaN", "-NaN", "Infinity", "-inf", "nan", "1e999", "-1e999", "0x10", "1.", ".5", "--1", "\"0.5\""]),
        flip in any::<(Index, u8)>(),
    ) {
        let t = replace_number(&text, at, token);
        read(&t)?;
        let mut bytes = t.into_bytes();
        let i = flip.0.index(bytes.len());
        bytes[i] = flip.1;
        read(&String::from_utf8_lossy(&bytes))?;
    }

    #[test]
    fn deep_nesting_never_panics(depth in 0usize..5000, objects in any::<bool>(), at in any::<Index>()) {
        let open = if objects { "{\"limbs\":" } else { "[" };
        read(&open.repeat(depth))?;
        // Deep nesting in place of a gene.
        let text = Genome::sample(Kind::Flying, 3).to_json();
        let deep = format!("{}1{}", open.repeat(depth.min(2000)), if objects { "}" } else { "]" }.repeat(depth.min(2000)));
        read(&replace_number(&text, at, &deep))?;
    }
}
