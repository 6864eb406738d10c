//! Baked clips: the core's animator run on flat ground, recorded and cut on whole cycles.
//!
//! Each clip is found by warming the gait up, then searching for the period after which the
//! pose comes back to the first frame (the smallest largest joint-angle difference). The
//! remaining seam error is spread evenly over the clip, so the last frame equals the first
//! and the loop has no pop; [`Clip::seam_deg`] reports the error before it was spread.

use creature::{Animator, Control, Creature, Flat, Kind, Pose};
use glam::{Quat, Vec3};

/// Frames per second of baked clips.
pub const FPS: f32 = 30.0;

/// One baked clip.
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    /// Name: `idle`, `walk`, `fly`, `swim`, `turn_left`, `turn_right`.
    pub name: String,
    /// Key times, seconds, from 0.
    pub times: Vec<f32>,
    /// Local rotation of every joint at every key: `rotations[joint][key]`.
    pub rotations: Vec<Vec<Quat>>,
    /// Translation of the root joint at every key (root motion).
    pub root_translation: Vec<Vec3>,
    /// Largest joint-rotation difference between the cycle's two ends before the seam was
    /// spread, degrees.
    pub seam_deg: f32,
}

impl Clip {
    /// Duration in seconds.
    #[must_use]
    pub fn duration(&self) -> f32 {
        self.times.last().copied().unwrap_or(0.0)
    }
}

struct Recording {
    rotations: Vec<Vec<Quat>>,
    root: Vec<Vec3>,
}

fn record(c: &Creature, control: Control, warmup: f32, span: f32) -> Recording {
    let ground = Flat::default();
    let mut anim = Animator::new(c, &ground);
    let mut pose = Pose::rest(c);
    let ticks_per_key = (1.0 / (FPS * anim.step)).round().max(1.0) as u32;
    let warm = (warmup / anim.step).round() as u32;
    for _ in 0..warm {
        anim.tick(c, &ground, control, &mut pose);
    }
    let keys = (span * FPS).round() as usize;
    let n = c.skeleton.len();
    let mut rotations = vec![Vec::with_capacity(keys); n];
    let mut root = Vec::with_capacity(keys);
    let start = pose.local[0];
    let inv = start.rotation.inverse();
    for _ in 0..keys {
        for (j, r) in rotations.iter_mut().enumerate() {
            let q = if j == 0 { inv * pose.local[0].rotation } else { pose.local[j].rotation };
            r.push(q.normalize());
        }
        // Root motion relative to where the clip starts, in the creature's starting frame.
        root.push(inv * (pose.local[0].translation - start.translation.with_y(0.0)));
        for _ in 0..ticks_per_key {
            anim.tick(c, &ground, control, &mut pose);
        }
    }
    Recording { rotations, root }
}

fn angle(a: Quat, b: Quat) -> f32 {
    a.angle_between(b)
}

/// The key count `p` in `[lo, hi]` whose frame best matches frame 0 (ignoring the root's own
/// heading, which turn clips change on purpose), with that error in radians.
fn best_period(r: &Recording, lo: usize, hi: usize) -> (usize, f32) {
    let mut best = (hi, f32::MAX);
    for p in lo..=hi.min(r.root.len() - 1) {
        let mut worst = 0.0f32;
        for rot in r.rotations.iter().skip(1) {
            worst = worst.max(angle(rot[0], rot[p]));
            if worst >= best.1 {
                break;
            }
        }
        if worst < best.1 {
            best = (p, worst);
        }
    }
    best
}

fn cut(name: &str, r: Recording, period: usize, err: f32) -> Clip {
    let keys = period + 1;
    let mut rotations: Vec<Vec<Quat>> = r
        .rotations
        .into_iter()
        .map(|mut v| {
            v.truncate(keys);
            v
        })
        .collect();
    // Spread each joint's seam error linearly over the cycle so the last key equals the
    // first (the root's heading excepted: turning clips turn).
    for (j, rot) in rotations.iter_mut().enumerate() {
        if j == 0 {
            continue;
        }
        let fix = rot[0] * rot[period].inverse();
        for (i, q) in rot.iter_mut().enumerate() {
            let t = i as f32 / period as f32;
            *q = (Quat::IDENTITY.slerp(fix, t) * *q).normalize();
        }
        // Keep neighbouring keys in the same hemisphere so interpolation takes the short way.
        for i in 1..rot.len() {
            if rot[i].dot(rot[i - 1]) < 0.0 {
                rot[i] = -rot[i];
            }
        }
    }
    let mut root = r.root;
    root.truncate(keys);
    Clip {
        name: name.to_owned(),
        times: (0..keys).map(|i| i as f32 / FPS).collect(),
        rotations,
        root_translation: root,
        seam_deg: err.to_degrees(),
    }
}

/// Bakes the clips of a creature's kind: walkers `idle`, `walk`, `turn_left`, `turn_right`;
/// flyers `idle`, `fly`, …; swimmers `idle`, `swim`, …. Each loops on whole cycles.
#[must_use]
pub fn bake(c: &Creature) -> Vec<Clip> {
    let v = c.speed;
    let moving = match c.kind() {
        Kind::Walking => "walk",
        Kind::Flying => "fly",
        Kind::Swimming => "swim",
    };
    let clips: [(&str, Control, f32, f32); 4] = [
        ("idle", Control::default(), 3.0, 3.2),
        (moving, Control { forward: v, turn: 0.0 }, 4.0, 6.0),
        ("turn_left", Control { forward: 0.5 * v, turn: 0.9 }, 4.0, 6.0),
        ("turn_right", Control { forward: 0.5 * v, turn: -0.9 }, 4.0, 6.0),
    ];
    clips
        .iter()
        .map(|&(name, control, warmup, max_period)| {
            let r = record(c, control, warmup, max_period + 0.5);
            let lo = (0.4 * FPS) as usize;
            let hi = (max_period * FPS) as usize;
            let (p, err) = best_period(&r, lo, hi);
            cut(name, r, p, err)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use creature::Genome;

    #[test]
    fn clips_loop_and_carry_root_motion() {
        for kind in Kind::ALL {
            let c = creature::build(&Genome::sample(kind, 4));
            let clips = bake(&c);
            assert_eq!(clips.len(), 4);
            for clip in &clips {
                assert!(clip.times.len() >= 12, "{kind} {}: {} keys", clip.name, clip.times.len());
                for rot in clip.rotations.iter().skip(1) {
                    let d = rot[0].angle_between(*rot.last().unwrap()).to_degrees();
                    assert!(d < 2.0, "{kind} {}: seam {d}°", clip.name);
                }
            }
            // Cycle finding, not only the spread seam: hovering, swimming and idling come
            // back to their first pose on their own.
            for clip in &clips {
                let periodic = clip.name == "idle" || kind != Kind::Walking;
                if periodic {
                    assert!(clip.seam_deg < 7.0, "{kind} {}: raw seam {}°", clip.name, clip.seam_deg);
                }
            }
            let walk = &clips[1];
            let travelled = walk.root_translation.last().unwrap().z - walk.root_translation[0].z;
            assert!(travelled > 0.3 * c.speed * walk.duration(), "{kind}: root moves forward");
        }
    }
}
