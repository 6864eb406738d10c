//! The exported .glb read back with the `gltf` crate: structure, skin, determinism, extras.

use creature::{Genome, Kind};
use creature_gltf::{Encoding, ExportOptions};
use glam::{Mat4, Vec3};

fn glb(kind: Kind, seed: u64) -> (creature::Creature, Vec<u8>) {
    let c = creature::build(&Genome::sample(kind, seed));
    let bytes = creature_gltf::to_glb(&c);
    (c, bytes)
}

#[test]
fn same_seed_same_bytes_different_seed_different_bytes() {
    for kind in Kind::ALL {
        for seed in [0, 1, 99] {
            assert_eq!(glb(kind, seed).1, glb(kind, seed).1, "{kind} {seed}");
        }
        assert_ne!(glb(kind, 3).1, glb(kind, 4).1);
    }
}

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3))
}

/// Golden hashes of a few files: a change to the generator's output must be deliberate.
/// Regenerate with `CREATURE_BLESS=1 cargo test -p creature-gltf --test export golden`.
#[test]
fn golden_hashes() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/glb_fnv1a.txt");
    let mut lines = Vec::new();
    for kind in Kind::ALL {
        for seed in [0u64, 7, 12345] {
            lines.push(format!("{kind} {seed} {:016x}", fnv1a(&glb(kind, seed).1)));
        }
    }
    let now = lines.join("\n") + "\n";
    if std::env::var_os("CREATURE_BLESS").is_some() {
        std::fs::write(path, &now).unwrap();
        return;
    }
    let want = std::fs::read_to_string(path).expect("golden file missing: run with CREATURE_BLESS=1 once");
    assert_eq!(now, want, "output changed; if on purpose, regenerate with CREATURE_BLESS=1");
}

fn encoded(c: &creature::Creature, encoding: Encoding) -> Vec<u8> {
    creature_gltf::to_glb_with(c, ExportOptions::default().with_encoding(encoding))
}

/// Largest distance a position may move in `encoding`, metres: quantized positions lie on a
/// grid of 65,535 steps over the creature's largest extent, at most half a step's diagonal
/// (0.87 step) from where they were.
fn position_tolerance(c: &creature::Creature, encoding: Encoding) -> f32 {
    let (lo, hi) = c.mesh.bounds();
    if encoding == Encoding::Quantized { 0.87 * (hi - lo).max_element() / 65534.0 + 1e-5 } else { 1e-5 }
}

#[test]
fn skin_matches_the_skeleton_and_inverse_binds_invert_the_rest_pose() {
    for kind in Kind::ALL {
        for seed in 0..12 {
            let c = creature::build(&Genome::sample(kind, seed));
            for encoding in Encoding::ALL {
                let g = creature_gltf::read::read_glb(&encoded(&c, encoding)).unwrap();
                let mesh = g.mesh.as_ref().unwrap();
                let names: Vec<&str> = mesh.joint_nodes.iter().map(|&j| g.nodes[j].name.as_str()).collect();
                assert_eq!(names, c.skeleton.names.iter().map(String::as_str).collect::<Vec<_>>());

                // World matrices from the file's own node hierarchy: each joint's rest world
                // matrix times its inverse bind is one and the same matrix, the identity but
                // for quantized positions, where it is their dequantizing transform: a uniform
                // scale (normals keep their direction) and an offset.
                let world = g.world(None, 0);
                let first = world[mesh.joint_nodes[0]] * mesh.inverse_binds[0];
                for (&j, inv) in mesh.joint_nodes.iter().zip(&mesh.inverse_binds) {
                    let m = world[j] * *inv;
                    let scale = first.x_axis.length();
                    assert!(
                        m.abs_diff_eq(first, 1e-4 * scale.max(1.0)),
                        "{kind} {seed} {encoding} {}: {m}",
                        g.nodes[j].name
                    );
                }
                let (s, r, _) = first.to_scale_rotation_translation();
                assert!(
                    r.angle_between(glam::Quat::IDENTITY) < 1e-4
                        && (s - Vec3::splat(s.x)).abs().max_element() < 1e-6 * s.x
                );
                // The dequantizing scale is the creature's extent (positions decode to the unit
                // cube), not one grid step: inverse bind matrices that scale by 30,000 import
                // into Blender 3.4 centimetres off.
                assert!((0.05..50.0).contains(&s.x), "{kind} {seed} {encoding}: dequantizing scale {}", s.x);
                if encoding != Encoding::Quantized {
                    assert!(first.abs_diff_eq(Mat4::IDENTITY, 1e-4), "{kind} {seed} {encoding}: {first}");
                }
                // Skinned at rest, the file's positions are the creature's.
                let rest = g.skin_positions(&world).unwrap();
                let corners = c.mesh.styled_corners(creature::Style::Lowpoly);
                for (p, k) in rest.iter().zip(&corners) {
                    assert!(
                        p.distance(k.position) <= position_tolerance(&c, encoding),
                        "{kind} {seed} {encoding}: {p} vs {}",
                        k.position
                    );
                }

                // The skinned mesh node sits at the scene root (no NODE_SKINNED_MESH_NON_ROOT).
                let node = g.node("creature").unwrap();
                assert_eq!(g.nodes[node].parent, None);

                // Sockets: named nodes under their bone, at the socket's rest position.
                for s in &c.sockets {
                    let n = g.node(&s.name).unwrap();
                    assert_eq!(g.nodes[n].parent, Some(s.joint));
                    let p = world[n].transform_point3(Vec3::ZERO);
                    assert!(p.distance(s.position) < 1e-4, "{kind} {seed} {}", s.name);
                }
            }
        }
    }
}

#[test]
fn mesh_is_flat_shaded_with_valid_attributes() {
    for kind in Kind::ALL {
        let c = creature::build(&Genome::sample(kind, 5));
        for encoding in Encoding::ALL {
            let bytes = encoded(&c, encoding);
            let g = creature_gltf::read::read_glb(&bytes).unwrap();
            let m = g.mesh.as_ref().unwrap();
            let j = gltf::Gltf::from_slice_without_validation(&bytes).unwrap();
            let prim = j.document.meshes().next().unwrap().primitives().next().unwrap();
            assert!(prim.indices().is_none(), "unwelded: no index buffer");
            let pos = g.skin_positions(&g.world(None, 0)).unwrap();
            assert_eq!(pos.len(), 3 * c.mesh.triangles.len());
            // Normals within their encoding's precision of unit length and of the face's
            // normal (taken from the float mesh: a tiny face's own quantized corners tilt it).
            // The quantized encoding stores none: clients compute flat ones (glTF's rule).
            let stored = prim.get(&gltf::Semantic::Normals).is_some();
            assert_eq!(stored, encoding != Encoding::Quantized, "{kind} {encoding}: NORMAL stored");
            for (t, tri) in c.mesh.triangles.iter().enumerate() {
                let [a, b, cc] = tri.map(|i| c.mesh.positions[i as usize]);
                let face = (b - a).cross(cc - a).try_normalize().unwrap_or(Vec3::Y);
                for k in 0..3 {
                    if stored {
                        let n = m.normals[3 * t + k];
                        assert!((n.length() - 1.0).abs() <= 1e-5, "{kind} {encoding}: |n| = {}", n.length());
                        assert!(n.normalize().dot(face) > 0.99999, "{kind} {encoding}: face normal");
                    }
                    assert_eq!(m.colours[3 * t + k], m.colours[3 * t], "one colour per face");
                }
            }
            assert!(m.colours.iter().flatten().all(|x| (0.0..=1.0).contains(x)));
            for (w, j) in m.weights.iter().zip(&m.joints) {
                assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6, "{kind} {encoding}: weights sum {w:?}");
                for k in 0..4 {
                    assert!(w[k] >= 0.0);
                    assert!(w[k] > 0.0 || j[k] == 0);
                    assert!((j[k] as usize) < c.skeleton.len());
                }
            }
            assert!(pos.iter().all(|p| p.y >= -position_tolerance(&c, encoding)));
        }
    }
}

#[test]
fn genome_in_extras_regenerates_the_file() {
    for kind in Kind::ALL {
        let (c, bytes) = glb(kind, 31);
        let s = creature_gltf::read_summary(&bytes).unwrap();
        let g = s.genome.unwrap();
        assert_eq!(g, c.genome);
        assert_eq!(creature_gltf::to_glb(&creature::build(&g)), bytes);
        assert_eq!(s.joints, c.skeleton.len());
        assert_eq!(s.sockets.len(), c.sockets.len());
        assert_eq!(s.triangles, c.mesh.triangles.len());
        let speed = s.figures.iter().find(|(k, _)| k == "speed").unwrap().1;
        assert!((speed - f64::from(c.speed)).abs() < 1e-6);
    }
}

#[test]
fn broken_files_are_errors() {
    let (_, bytes) = glb(Kind::Walking, 1);
    assert!(creature_gltf::read_summary(&bytes[..bytes.len() / 2]).is_err());
    assert!(creature_gltf::read_summary(b"not a gltf").is_err());
    assert!(creature_gltf::read_summary(&[]).is_err());
}

#[test]
fn write_is_atomic_and_reports_the_path() {
    let c = creature::build(&Genome::sample(Kind::Swimming, 2));
    let e = creature_gltf::write_glb(&c, std::path::Path::new("/nonexistent-dir/x.glb")).unwrap_err();
    assert!(e.to_string().contains("/nonexistent-dir/x.glb"), "{e}");
    let dir = std::env::temp_dir().join(format!("creature-gltf-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("fish.glb");
    creature_gltf::write_glb(&c, &out).unwrap();
    assert_eq!(std::fs::read(&out).unwrap(), creature_gltf::to_glb(&c));
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(leftovers.len(), 1, "no temporary file left: {leftovers:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn smooth_style_shares_normals_at_vertices_and_keeps_the_geometry() {
    use creature::Style;
    for kind in Kind::ALL {
        let c = creature::build(&Genome::sample(kind, 9));
        // The style's own property, in floats (the encodings are tested above).
        let precise = ExportOptions::default().with_encoding(Encoding::Precise);
        let flat = creature_gltf::to_glb_with(&c, precise);
        let smooth = creature_gltf::to_glb_with(&c, precise.with_style(Style::Smooth));
        assert_ne!(flat, smooth);
        let read = |bytes: &[u8]| {
            let m = creature_gltf::read::read_glb(bytes).unwrap().mesh.unwrap();
            (m.positions, m.normals)
        };
        let (fp, fnor) = read(&flat);
        let (sp, snor) = read(&smooth);
        assert_eq!(fp, sp, "{kind}: the style changes normals only");
        // Unit normals, never facing more than the crease angle away from their face.
        let crease = creature::creature::CREASE_DEG.to_radians().cos() - 1e-4;
        let mut differ = 0;
        for (f, s) in fnor.iter().zip(&snor) {
            assert!((s.length() - 1.0).abs() < 1e-4);
            assert!(s.dot(*f) >= crease, "{kind}: smooth normal past the crease");
            differ += usize::from(s.dot(*f) < 0.9999);
        }
        assert!(differ > fnor.len() / 2, "{kind}: only {differ} of {} normals smoothed", fnor.len());
        // Corners of one vertex share its normal where no crease splits them: the body's
        // corners at each welded vertex agree.
        let body = c.part("body").unwrap();
        let mut at: std::collections::HashMap<u32, Vec<Vec3>> = Default::default();
        for (t, tri) in c.mesh.triangles.iter().enumerate().take(body.triangles.end) {
            for k in 0..3 {
                at.entry(tri[k]).or_default().push(snor[3 * t + k]);
            }
        }
        let shared = at.values().filter(|ns| ns.iter().all(|n| n.dot(ns[0]) > 0.9999)).count();
        assert!(shared * 10 > at.len() * 8, "{kind}: {shared} of {} body vertices smooth", at.len());
    }
}
