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
    let g = creature_gltf::read::read_glb(bytes).unwrap();
    let named = |values: Vec<Mat4>| -> HashMap<String, Mat4> {
        g.nodes.iter().zip(values).map(|(n, m)| (n.name.clone(), m)).collect()
    };
    g.clips
        .iter()
        .enumerate()
        .map(|(ci, k)| Sampled {
            name: k.name.clone(),
            world: (0..k.times.len()).map(|i| named(g.world(Some(ci), i))).collect(),
            local_rot: (0..k.times.len())
                .map(|i| g.nodes.iter().map(|n| n.name.clone()).zip(g.local_rotations(Some(ci), i)).collect())
                .collect(),
            root: k.translations.iter().find_map(Clone::clone).unwrap_or_default(),
            extras: k.extras.clone(),
        })
        .collect()
}

/// The angle between two rotations, radians, accurate near zero (`Quat::angle_between` takes
/// an `acos` of a dot product, which reads two equal quaternions of length `1 - 1e-7` as
/// 0.001 rad apart).
fn angle(a: Quat, b: Quat) -> f32 {
    let d = a.inverse() * b;
    2.0 * d.xyz().length().atan2(d.w.abs())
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
                let on = creature_gltf::contacts_from_runs(&contacts[&l.name], clip.world.len()).expect("stance runs");
                assert_eq!(on.len(), clip.world.len(), "a contact per key");
                let foot = &c.skeleton.names[l.joints[2]];
                let (mut slide, mut drift, mut step) = (0.0, 0.0f32, 0.0f32);
                let mut planted_at = None;
                for k in 0..on.len() {
                    let b = clip.world[k][foot].w_axis.truncate();
                    if !on[k] {
                        planted_at = None;
                        continue;
                    }
                    let at = *planted_at.get_or_insert(b);
                    drift = drift.max((b - at).with_y(0.0).length());
                    if k > 0 && on[k - 1] {
                        let a = clip.world[k - 1][foot].w_axis.truncate();
                        slide += (b - a).with_y(0.0).length();
                        step = step.max((b - a).with_y(0.0).length());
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
                    // Standing: the foot stays within 0.1% of the body length of where it was
                    // planted, and never moves more than 0.1 mm from one key to the next (the
                    // file's 16-bit rotation keys jitter a foot at the end of a leg by a few
                    // hundredths of a millimetre a key: summed over the clip, that is no slide).
                    assert!(
                        drift < 1e-3 * c.body_length && step < 1e-4,
                        "seed {seed} {}: a standing foot moves {drift} m (steps up to {step} m, {slide} m in all), body {}",
                        clip.name,
                        c.body_length
                    );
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
                        turn = turn.max(angle(clip.local_rot[k - 1][*name], clip.local_rot[k][*name]));
                    }
                    assert!(
                        turn.to_degrees() <= 60.0,
                        "{kind} {seed} {} {name}: {}° between keys",
                        clip.name,
                        turn.to_degrees()
                    );
                    let ends = angle(clip.local_rot[0][*name], clip.local_rot[last][*name]);
                    assert!(ends < 1e-3 || !looping, "{kind} {seed} {} {name}: does not loop", clip.name);
                }
            }
        }
    }
}

/// Walkers' looping clips, turns above all, are whole gait cycles that come round to where
/// they began: the seam each file records (measured before it is closed) is under 0.5° for
/// every clip of 200 walkers (seeds 0–199; seed 42's turns, whose middle foot stood by the
/// turn's centre and drifted round it once a turn, had 2.1° and 1.9°).
#[test]
fn walkers_clips_loop_over_200_seeds() {
    let mut worst = (0.0f64, String::new());
    for seed in 0..200 {
        let c = creature::build(&Genome::sample(Kind::Walking, seed));
        let g = creature_gltf::read::read_glb(&creature_gltf::to_glb(&c)).unwrap();
        assert!(g.clips.iter().any(|k| k.name == "turn_left") && g.clips.iter().any(|k| k.name == "turn_right"));
        for clip in &g.clips {
            let seam = clip.extras["seam_deg"].as_f64().expect("a seam in the clip's extras");
            if seam > worst.0 {
                worst = (seam, format!("seed {seed} {}", clip.name));
            }
            assert!(seam < 0.5, "seed {seed} {}: seam {seam}°", clip.name);
        }
    }
    println!("worst seam {:.3}° ({})", worst.0, worst.1);
}
