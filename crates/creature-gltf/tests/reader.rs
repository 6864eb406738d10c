//! The `.glb` reader against broken and hostile files: each malformation refused with one
//! line naming it, and a fuzz-style property test (random bytes, truncations, byte mutations
//! and JSON edits of a real export) that it never panics and its errors stay bounded.

use std::sync::OnceLock;

use creature::{Genome, Kind};
use creature_gltf::{MAX_ERROR_CHARS, read_summary};
use proptest::prelude::*;
use serde_json::{Value, json};

/// A real export, made once.
fn real() -> &'static [u8] {
    static GLB: OnceLock<Vec<u8>> = OnceLock::new();
    GLB.get_or_init(|| creature_gltf::to_glb(&creature::build(&Genome::sample(Kind::Walking, 4))))
}

fn split(glb: &[u8]) -> (Value, Vec<u8>) {
    let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
    (serde_json::from_slice(&glb[20..20 + json_len]).unwrap(), glb[28 + json_len..].to_vec())
}

fn join(json: &Value, bin: &[u8]) -> Vec<u8> {
    creature_gltf::pack_glb(&serde_json::to_vec(json).unwrap(), bin.to_vec())
}

fn edited(f: impl FnOnce(&mut Value)) -> Vec<u8> {
    let (mut j, bin) = split(real());
    f(&mut j);
    join(&j, &bin)
}

/// The error of reading `bytes`, checked to be one bounded line.
fn refusal(bytes: &[u8]) -> String {
    let e = read_summary(bytes).expect_err("refused").to_string();
    assert!(!e.contains(['\n', '\r']), "one line: {e}");
    // The message plus the longest prefix ("no creature genome in the file: ").
    assert!(e.chars().count() <= MAX_ERROR_CHARS + 40, "bounded: {e}");
    e
}

#[test]
fn the_real_export_and_its_json_round_trip_read() {
    let a = read_summary(real()).unwrap();
    let (j, bin) = split(real());
    assert_eq!(read_summary(&join(&j, &bin)).unwrap(), a);
    assert!(a.vertices > 0 && a.joints > 0 && a.genome.is_some());
}

#[test]
fn each_malformation_is_named() {
    let (j, bin) = split(real());
    let pos = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"].as_u64().unwrap() as usize;
    let view = j["accessors"][pos]["bufferView"].as_u64().unwrap() as usize;
    let n_nodes = j["nodes"].as_array().unwrap().len();
    let root = j["scenes"][0]["nodes"][0].as_u64().unwrap() as usize;
    let child = j["nodes"][root]["children"][0].as_u64().unwrap() as usize;
    let other = (0..n_nodes).find(|&n| n != root && n != child).unwrap();
    let cases: Vec<(Vec<u8>, String)> = vec![
        (edited(|j| j["accessors"][pos]["count"] = json!(4_294_967_295u64)), format!("accessor {pos} ")),
        (edited(|j| j["accessors"][pos]["count"] = json!(0)), "count of 0".into()),
        (edited(|j| j["accessors"][pos]["byteOffset"] = json!(1 << 30)), "reaches past the end of buffer view".into()),
        (edited(|j| j["bufferViews"][view]["byteStride"] = json!(2)), "byteStride".into()),
        (edited(|j| j["bufferViews"][view]["byteStride"] = json!(256)), "byteStride".into()),
        (
            edited(|j| j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(99_999)),
            "accessor 99999".into(),
        ),
        (edited(|j| j["bufferViews"][view]["byteLength"] = json!(1u64 << 40)), format!("buffer view {view} ")),
        (edited(|j| j["buffers"][0]["byteLength"] = json!(bin.len() - 16)), "BIN chunk holds".into()),
        (edited(|j| j["nodes"][other]["children"] = json!([child])), format!("node {child} is a child of both")),
        (edited(|j| j["nodes"][child]["children"] = json!([root])), "cycle".into()),
        (edited(|j| j["scenes"][0]["nodes"] = json!([child])), "not a root".into()),
        (
            edited(|j| {
                let attrs = &mut j["meshes"][0]["primitives"][0]["attributes"];
                let colour = attrs["COLOR_0"].as_u64().unwrap() as usize;
                // A second accessor over the same data, one element short.
                let mut short = j["accessors"][colour].clone();
                short["count"] = json!(short["count"].as_u64().unwrap() - 1);
                let arr = j["accessors"].as_array_mut().unwrap();
                arr.push(short);
                let idx = arr.len() - 1;
                j["meshes"][0]["primitives"][0]["attributes"]["COLOR_0"] = json!(idx);
            }),
            "elements".into(),
        ),
        (
            {
                // A second JSON chunk after the BIN chunk.
                let mut g = real().to_vec();
                g.extend_from_slice(&4u32.to_le_bytes());
                g.extend_from_slice(b"JSON{}  ");
                let n = g.len() as u32;
                g[8..12].copy_from_slice(&n.to_le_bytes());
                g
            },
            "second JSON chunk".into(),
        ),
        ({ serde_json::to_vec(&j).unwrap() }, "no BIN chunk".into()),
        ({ b"glTF\x01\0\0\0\x0c\0\0\0".to_vec() }, "version 1".into()),
        ({ b"glTF\x02\0\0\0\x0c\0\0\0".to_vec() }, "no JSON chunk".into()),
    ];
    for (bytes, needle) in cases {
        let e = refusal(&bytes);
        assert!(e.contains(&needle), "{e:?} should name {needle:?}");
    }
    // An unknown chunk type after BIN is ignored, as the specification says.
    let mut g = real().to_vec();
    g.extend_from_slice(&4u32.to_le_bytes());
    g.extend_from_slice(b"XTRAabcd");
    let n = g.len() as u32;
    g[8..12].copy_from_slice(&n.to_le_bytes());
    assert!(read_summary(&g).is_ok());
}

#[test]
fn a_huge_string_in_the_genome_gives_a_short_error() {
    for field in ["kind", "scale", "bodies"] {
        let e = refusal(&edited(|j| j["asset"]["extras"]["creature"]["genome"][field] = json!("q".repeat(100_000))));
        assert!(e.contains("genome"), "{e}");
        assert!(e.contains("qqq"), "quotes a prefix: {e}");
    }
}

/// A value for a JSON edit: what a hostile or careless file might hold.
fn hostile_value() -> impl Strategy<Value = Value> {
    prop_oneof![
        Just(json!(null)),
        Just(json!(-1)),
        Just(json!(0)),
        Just(json!(1.5)),
        Just(json!(4_294_967_295u64)),
        Just(json!(u64::MAX)),
        Just(json!(1e300)),
        Just(json!([])),
        Just(json!({})),
        Just(json!([0, 0, 0])),
        Just(json!("q".repeat(5000))),
        (0u64..400).prop_map(|n| json!(n)),
        "[a-zA-Z_]{0,12}".prop_map(Value::String),
    ]
}

/// Every JSON pointer in `v` (objects and arrays walked), in document order.
fn pointers(v: &Value, at: String, out: &mut Vec<String>) {
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                let p = format!("{at}/{}", k.replace('~', "~0").replace('/', "~1"));
                out.push(p.clone());
                pointers(x, p, out);
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                let p = format!("{at}/{i}");
                out.push(p.clone());
                pointers(x, p, out);
            }
        }
        _ => {}
    }
}

fn all_pointers() -> &'static [String] {
    static P: OnceLock<Vec<String>> = OnceLock::new();
    P.get_or_init(|| {
        let mut out = Vec::new();
        pointers(&split(real()).0, String::new(), &mut out);
        out
    })
}

/// Reading never panics; an error is one bounded line.
fn check(bytes: &[u8]) {
    if let Err(e) = read_summary(bytes) {
        let e = e.to_string();
        assert!(!e.contains(['\n', '\r']), "one line: {e}");
        assert!(e.chars().count() <= MAX_ERROR_CHARS + 40, "bounded: {e}");
    }
}

fn fuzz_cases() -> u32 {
    std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(1000)
}

proptest! {
    // 1000 cases each (about a second); `PROPTEST_CASES=100000` for a longer hunt.
    #![proptest_config(ProptestConfig { cases: fuzz_cases(), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes(bytes in proptest::collection::vec(any::<u8>(), 0..512), glb_magic: bool) {
        let mut bytes = bytes;
        if glb_magic {
            // Past the magic check, into the container parser.
            let mut g = b"glTF\x02\0\0\0".to_vec();
            g.extend_from_slice(&((bytes.len() + 12) as u32).to_le_bytes());
            g.extend_from_slice(&bytes);
            bytes = g;
        }
        check(&bytes);
    }

    #[test]
    fn truncations(len in any::<prop::sample::Index>()) {
        let g = real();
        let len = len.index(g.len());
        check(&g[..len]);
        // Cut, with the header's length made to agree.
        let mut cut = g[..len].to_vec();
        if cut.len() >= 12 {
            let n = cut.len() as u32;
            cut[8..12].copy_from_slice(&n.to_le_bytes());
        }
        check(&cut);
    }

    #[test]
    fn byte_mutations(edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..16),
                      head in proptest::collection::vec((0usize..64, any::<u8>()), 0..4)) {
        let mut g = real().to_vec();
        for (i, b) in edits {
            let i = i.index(g.len());
            g[i] = b;
        }
        // The header and the first chunk header, where a flipped byte matters most.
        for (i, b) in head {
            g[i] = b;
        }
        check(&g);
    }

    #[test]
    fn json_edits(edits in proptest::collection::vec((any::<prop::sample::Index>(), hostile_value(), any::<bool>()), 1..6)) {
        let (mut j, bin) = split(real());
        for (at, value, remove) in edits {
            let p = at.get(all_pointers());
            if remove {
                let (parent, key) = p.rsplit_once('/').unwrap();
                match j.pointer_mut(parent) {
                    Some(Value::Object(m)) => { m.remove(key); }
                    Some(Value::Array(a)) => {
                        if let Ok(i) = key.parse::<usize>() && i < a.len() { a.remove(i); }
                    }
                    _ => {}
                }
            } else if let Some(slot) = j.pointer_mut(p) {
                *slot = value;
            }
        }
        check(&join(&j, &bin));
    }
}
