//! The exported .glb read back with the `gltf` crate: structure, skin, determinism, extras.

use creature::{Genome, Kind};
use glam::{Mat4, Quat, Vec3};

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

fn node_matrix(n: &gltf::Node) -> Mat4 {
    let (t, r, s) = n.transform().decomposed();
    Mat4::from_scale_rotation_translation(Vec3::from(s), Quat::from_array(r), Vec3::from(t))
}

#[test]
fn skin_matches_the_skeleton_and_inverse_binds_invert_the_rest_pose() {
    for kind in Kind::ALL {
        for seed in 0..20 {
            let (c, bytes) = glb(kind, seed);
            let g = gltf::Gltf::from_slice(&bytes).unwrap();
            let blob = g.blob.as_deref().unwrap();
            let doc = &g.document;
            let skin = doc.skins().next().unwrap();
            let joints: Vec<gltf::Node> = skin.joints().collect();
            let names: Vec<&str> = joints.iter().map(|j| j.name().unwrap()).collect();
            assert_eq!(names, c.skeleton.names.iter().map(String::as_str).collect::<Vec<_>>());

            // World matrices from the file's own node hierarchy.
            let mut parent = vec![None; doc.nodes().len()];
            for n in doc.nodes() {
                for ch in n.children() {
                    parent[ch.index()] = Some(n.index());
                }
            }
            let world = |mut i: usize| {
                let nodes: Vec<gltf::Node> = doc.nodes().collect();
                let mut m = node_matrix(&nodes[i]);
                while let Some(p) = parent[i] {
                    m = node_matrix(&nodes[p]) * m;
                    i = p;
                }
                m
            };
            let reader = skin.reader(|_| Some(blob));
            let ibm: Vec<Mat4> =
                reader.read_inverse_bind_matrices().unwrap().map(|m| Mat4::from_cols_array_2d(&m)).collect();
            assert_eq!(ibm.len(), joints.len());
            for (j, inv) in joints.iter().zip(&ibm) {
                let id = world(j.index()) * *inv;
                assert!(id.abs_diff_eq(Mat4::IDENTITY, 1e-4), "{kind} {seed} {}: {id}", j.name().unwrap());
            }

            // The skinned mesh node sits at the scene root (no NODE_SKINNED_MESH_NON_ROOT).
            let scene = doc.default_scene().unwrap();
            assert!(scene.nodes().any(|n| n.skin().is_some() && n.mesh().is_some()));

            // Sockets: named nodes under their bone, at the socket's rest position.
            for s in &c.sockets {
                let n = doc.nodes().find(|n| n.name() == Some(s.name.as_str())).unwrap();
                assert_eq!(parent[n.index()], Some(s.joint));
                let p = world(n.index()).transform_point3(Vec3::ZERO);
                assert!(p.distance(s.position) < 1e-4, "{kind} {seed} {}", s.name);
            }
        }
    }
}

#[test]
fn mesh_is_flat_shaded_with_valid_attributes() {
    for kind in Kind::ALL {
        let (c, bytes) = glb(kind, 5);
        let g = gltf::Gltf::from_slice(&bytes).unwrap();
        let blob = g.blob.as_deref().unwrap();
        let prim = g.document.meshes().next().unwrap().primitives().next().unwrap();
        assert!(prim.indices().is_none(), "unwelded: no index buffer");
        let r = prim.reader(|_| Some(blob));
        let pos: Vec<Vec3> = r.read_positions().unwrap().map(Vec3::from).collect();
        let nor: Vec<Vec3> = r.read_normals().unwrap().map(Vec3::from).collect();
        let col: Vec<[f32; 4]> = r.read_colors(0).unwrap().into_rgba_f32().collect();
        let w: Vec<[f32; 4]> = r.read_weights(0).unwrap().into_f32().collect();
        let j: Vec<[u16; 4]> = r.read_joints(0).unwrap().into_u16().collect();
        assert_eq!(pos.len(), 3 * c.mesh.triangles.len());
        for t in 0..pos.len() / 3 {
            let (a, b, cc) = (pos[3 * t], pos[3 * t + 1], pos[3 * t + 2]);
            let face = (b - a).cross(cc - a).normalize();
            for k in 0..3 {
                assert!((nor[3 * t + k].length() - 1.0).abs() < 1e-5);
                assert!(nor[3 * t + k].dot(face) > 0.999, "face normal");
                assert_eq!(col[3 * t + k], col[3 * t], "one colour per face");
            }
        }
        assert!(col.iter().flatten().all(|x| (0.0..=1.0).contains(x)));
        for (w, j) in w.iter().zip(&j) {
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
            for k in 0..4 {
                assert!(w[k] >= 0.0);
                assert!(w[k] > 0.0 || j[k] == 0);
                assert!((j[k] as usize) < c.skeleton.len());
            }
        }
        assert!(pos.iter().all(|p| p.y >= 0.0));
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
        let flat = creature_gltf::to_glb(&c);
        let opts = creature_gltf::ExportOptions { style: Style::Smooth, ..Default::default() };
        let smooth = creature_gltf::to_glb_with(&c, opts);
        assert_ne!(flat, smooth);
        let read = |bytes: &[u8]| {
            let g = gltf::Gltf::from_slice(bytes).unwrap();
            let blob = g.blob.clone().unwrap();
            let prim = g.document.meshes().next().unwrap().primitives().next().unwrap();
            let r = prim.reader(|_| Some(&blob));
            let pos: Vec<Vec3> = r.read_positions().unwrap().map(Vec3::from).collect();
            let nor: Vec<Vec3> = r.read_normals().unwrap().map(Vec3::from).collect();
            (pos, nor)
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
