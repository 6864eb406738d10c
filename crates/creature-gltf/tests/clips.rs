//! The baked clips read back from the exported `.glb`: planted feet (from the clips'
//! `contacts` extras) stay put, clips loop, and no limb joint turns too fast.

use std::collections::HashMap;

use creature::{Genome, Kind, LimbKind};
use glam::{Mat4, Quat, Vec3};

/// One clip sampled at its keys: every node's world matrix per key, the root's translation
/// per key, and the clip's extras.
struct Sampled {
    name: String,
    world: Vec<HashMap<String, Mat4>>,
    local_rot: Vec<HashMap<String, Quat>>,
    root: Vec<Vec3>,
    extras: serde_json::Value,
}

fn sample(bytes: &[u8]) -> Vec<Sampled> {
    let g = gltf::Gltf::from_slice(bytes).unwrap();
    let blob = g.blob.as_deref().unwrap();
    let doc = &g.document;
    let mut parent: HashMap<usize, usize> = HashMap::new();
    for n in doc.nodes() {
        for ch in n.children() {
            parent.insert(ch.index(), n.index());
        }
    }
    let nodes: Vec<gltf::Node> = doc.nodes().collect();
    let mut out = Vec::new();
    for anim in doc.animations() {
        let mut rot: HashMap<usize, Vec<Quat>> = HashMap::new();
        let mut trans: HashMap<usize, Vec<Vec3>> = HashMap::new();
        let mut keys = 0;
        for ch in anim.channels() {
            let r = ch.reader(|_| Some(blob));
            keys = r.read_inputs().unwrap().count();
            let node = ch.target().node().index();
            match r.read_outputs().unwrap() {
                gltf::animation::util::ReadOutputs::Rotations(q) => {
                    rot.insert(node, q.into_f32().map(Quat::from_array).collect());
                }
                gltf::animation::util::ReadOutputs::Translations(t) => {
                    trans.insert(node, t.map(Vec3::from).collect());
                }
                _ => {}
            }
        }
        let mut world = Vec::new();
        let mut local_rot = Vec::new();
        let mut root = Vec::new();
        for k in 0..keys {
            let mut locals: Vec<Mat4> = Vec::with_capacity(nodes.len());
            let mut rots = HashMap::new();
            for n in &nodes {
                let (t, r, s) = n.transform().decomposed();
                let r = rot.get(&n.index()).map_or(Quat::from_array(r), |v| v[k]);
                let t = trans.get(&n.index()).map_or(Vec3::from(t), |v| v[k]);
                if let Some(v) = trans.get(&n.index()) {
                    root.push(v[k]);
                }
                rots.insert(n.name().unwrap_or("").to_owned(), r);
                locals.push(Mat4::from_scale_rotation_translation(Vec3::from(s), r, t));
            }
            let mut w = HashMap::new();
            for n in &nodes {
                let mut m = locals[n.index()];
                let mut i = n.index();
                while let Some(&p) = parent.get(&i) {
                    m = locals[p] * m;
                    i = p;
                }
                w.insert(n.name().unwrap_or("").to_owned(), m);
            }
            world.push(w);
            local_rot.push(rots);
        }
        out.push(Sampled {
            name: anim.name().unwrap_or("").to_owned(),
            world,
            local_rot,
            root,
            extras: serde_json::from_str(anim.extras().as_ref().map_or("{}", |e| e.get())).unwrap(),
        });
    }
    out
}

const WALKERS: u64 = 24;

/// Planted feet slide at most 2% of the root's travel in every moving clip, read from the
/// file; the contact curves say which feet are planted.
#[test]
fn planted_feet_stay_put_in_every_exported_clip() {
    let mut worst = (0.0f32, String::new());
    for seed in 0..WALKERS {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let clips = sample(&creature_gltf::to_glb(&c));
        assert!(clips.iter().any(|k| k.name == "walk") && clips.iter().any(|k| k.name == "turn_left"));
        for clip in &clips {
            let travel: f32 = clip.root.windows(2).map(|w| (w[1] - w[0]).with_y(0.0).length()).sum();
            let contacts = clip.extras["contacts"].as_object().expect("contact curves");
            for l in c.limbs.iter().filter(|l| l.kind == LimbKind::Leg) {
                let on: Vec<bool> =
                    contacts[&l.name].as_array().unwrap().iter().map(|v| v.as_u64() == Some(1)).collect();
                assert_eq!(on.len(), clip.world.len(), "a contact per key");
                let foot = &c.skeleton.names[l.joints[2]];
                let mut slide = 0.0;
                for k in 1..on.len() {
                    if on[k] && on[k - 1] {
                        let a = clip.world[k - 1][foot].w_axis.truncate();
                        let b = clip.world[k][foot].w_axis.truncate();
                        slide += (b - a).with_y(0.0).length();
                    }
                }
                if travel > 1e-3 {
                    // Walking feet take turns: planted for a good share of the keys, in the air for some.
                    let planted = on.iter().filter(|&&p| p).count() as f32 / on.len() as f32;
                    assert!((0.2..1.0).contains(&planted), "seed {seed} {} {}: planted {planted}", clip.name, l.name);
                    let share = slide / travel;
                    if share > worst.0 {
                        worst = (share, format!("seed {seed} {} {}", clip.name, l.name));
                    }
                    assert!(share <= 0.02, "seed {seed} {} {}: slide {share}", clip.name, l.name);
                } else {
                    assert!(slide < 1e-3 * c.body_length, "seed {seed} {}: a standing foot moves", clip.name);
                }
            }
        }
    }
    println!("worst slide {:.4} ({})", worst.0, worst.1);
}

/// Clips loop (the seam before closing is under 0.5°) and no limb joint turns more than 30°
/// in a 60 Hz tick (60° between keys two ticks apart), buzzing wings excepted.
#[test]
fn clips_loop_and_limbs_turn_smoothly_in_the_file() {
    for kind in Kind::ALL {
        for seed in 0..12 {
            let c = creature::build(&Genome::sample(kind, seed));
            let clips = sample(&creature_gltf::to_glb(&c));
            let limb_joints: Vec<&String> = c
                .limbs
                .iter()
                .filter(|l| !(l.kind == LimbKind::Wing && c.motion.buzzing))
                .flat_map(|l| l.joints.iter().map(|&j| &c.skeleton.names[j]))
                .collect();
            for clip in &clips {
                // Flyers' one-shot `takeoff` and `land` do not loop: their turns are checked.
                let looping = clip.extras["loop"].as_bool().unwrap();
                assert_eq!(looping, !["takeoff", "land"].contains(&clip.name.as_str()), "{}", clip.name);
                let seam = clip.extras["seam_deg"].as_f64().unwrap();
                assert!(seam < 0.5, "{kind} {seed} {}: seam {seam}°", clip.name);
                let last = clip.local_rot.len() - 1;
                for name in &limb_joints {
                    let mut turn = 0.0f32;
                    for k in 1..=last {
                        turn = turn.max(clip.local_rot[k - 1][*name].angle_between(clip.local_rot[k][*name]));
                    }
                    assert!(
                        turn.to_degrees() <= 60.0,
                        "{kind} {seed} {} {name}: {}° between keys",
                        clip.name,
                        turn.to_degrees()
                    );
                    let ends = clip.local_rot[0][*name].angle_between(clip.local_rot[last][*name]);
                    assert!(ends < 1e-3 || !looping, "{kind} {seed} {} {name}: does not loop", clip.name);
                }
            }
        }
    }
}
