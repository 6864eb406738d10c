//! Baked clips: the core's animator run on flat ground under a steady control, recorded over
//! a whole number of its motion's periods ([`creature::Animator::loop_period`]: gait cycles
//! from the gait clock, wing beats, strokes, breaths).
//!
//! After a warm-up the animator's time step is set so that the clip's periods span a whole
//! number of keys exactly (two ticks a key, close to 60 Hz), and it warms up again; then the
//! last key repeats the first but for what the motion has not settled. Of the windows of
//! whole spans recorded, the clip is the one whose ends match best (reported as
//! [`Clip::seam_deg`], before any correction); that residual, a small fraction of a degree,
//! is spread over the clip so the loop closes exactly.

use creature::{Animator, Control, Creature, Flat, Kind, LimbKind, Pose};
use glam::{Quat, Vec3};

/// Keys per second of baked clips (about: each clip's step is adjusted to whole periods).
pub const FPS: f32 = 30.0;

/// One baked clip.
#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    /// Name: `idle`, `walk`, `run` (or the gait it is: `trot`, `gallop`, `bound`, `hop`),
    /// `fly`, `swim`, `turn_left`, `turn_right`, `takeoff`, `land`.
    pub name: String,
    /// Key times, seconds, from 0.
    pub times: Vec<f32>,
    /// Local rotation of every joint at every key: `rotations[joint][key]`.
    pub rotations: Vec<Vec<Quat>>,
    /// Translation of the root joint at every key (root motion).
    pub root_translation: Vec<Vec3>,
    /// Largest joint-rotation difference between the clip's two ends before the residual was
    /// spread, degrees.
    pub seam_deg: f32,
    /// Whole periods of the motion the clip spans.
    pub cycles: u32,
    /// For walkers' leg feet, in limb order: their names and whether each is planted at each
    /// key.
    pub contacts: Vec<(String, Vec<bool>)>,
    /// Whether the clip loops (every clip but flyers' one-shot `takeoff` and `land`, which
    /// have no seam and span no whole periods: `seam_deg` and `cycles` are 0).
    pub looping: bool,
}

impl Clip {
    /// Duration in seconds.
    #[must_use]
    pub fn duration(&self) -> f32 {
        self.times.last().copied().unwrap_or(0.0)
    }
}

/// Appends one key: every joint's local rotation (the root's with `inv`, the clip's start
/// heading, taken out) and the root's travel from `start`, in the starting frame.
fn push_key(rotations: &mut [Vec<Quat>], root: &mut Vec<Vec3>, pose: &Pose, inv: Quat, start: Vec3) {
    for (j, r) in rotations.iter_mut().enumerate() {
        let q = if j == 0 { inv * pose.local[0].rotation } else { pose.local[j].rotation };
        r.push(q.normalize());
    }
    root.push(inv * (pose.local[0].translation - start.with_y(0.0)));
}

/// Keeps neighbouring keys in the same hemisphere, so interpolation takes the short way.
fn same_hemisphere(rot: &mut [Quat]) {
    for i in 1..rot.len() {
        if rot[i].dot(rot[i - 1]) < 0.0 {
            rot[i] = -rot[i];
        }
    }
}

/// A seam small enough to stop looking for a better window, radians (0.25°).
const GOOD_SEAM: f32 = 0.25 * std::f32::consts::PI / 180.0;

/// The most spans recorded while looking for a window that closes within [`GOOD_SEAM`].
const MAX_SPANS: usize = 32;

/// Records a clip of `control` on flat ground: warm up, fit the step to whole periods, warm
/// up again, record.
fn record(c: &Creature, name: &str, control: Control) -> Clip {
    let ground = Flat::default();
    let mut anim = Animator::new(c, &ground);
    let mut pose = Pose::rest(c);
    for _ in 0..240 {
        anim.tick(c, &ground, control, &mut pose);
    }
    // Whole periods of at least a second (or one, if longer), a whole number of keys.
    let period = anim.loop_period().clamp(1e-2, 30.0);
    let cycles = (1.0 / period).ceil().max(1.0);
    let span = cycles * period;
    let keys = (span * FPS).round().max(8.0) as usize;
    let ticks_per_key = 2;
    anim.step = span / (keys * ticks_per_key) as f32;
    for _ in 0..((2.0 / anim.step) as u32) {
        anim.tick(c, &ground, control, &mut pose);
    }
    let n = c.skeleton.len();
    let legs: Vec<usize> = (0..c.limbs.len()).filter(|&i| c.limbs[i].kind == LimbKind::Leg).collect();
    // Four spans are recorded, and the clip is the window of one or two spans, starting on
    // whichever key, whose ends match best: a motion whose feet settle into a pattern of
    // two periods (a forced early step every other cycle) loops on two, and a turn whose
    // footfalls drift a little from cycle to cycle loops where they come round closest.
    // Where no window closes within `GOOD_SEAM`, recording goes on, four spans at a time up
    // to `MAX_SPANS`, and windows of three to six spans are tried too: a few walkers' legs vary
    // from cycle to cycle by a degree or more, and come round close only now and then.
    const SPANS: usize = 4;
    let mut total = SPANS * keys;
    let mut contacts: Vec<(String, Vec<bool>)> =
        legs.iter().map(|&i| (c.limbs[i].name.clone(), Vec::with_capacity(total + 1))).collect();
    let mut rotations = vec![Vec::with_capacity(total + 1); n];
    let mut root = Vec::with_capacity(total + 1);
    let start = pose.local[0];
    // Walkers' clips start level (their root turns only about `y` on flat ground); flyers and
    // swimmers bank and pitch, which the clip keeps: only the heading is taken out.
    let inv = if c.kind() == Kind::Walking { start.rotation.inverse() } else { Quat::from_rotation_y(-anim.yaw) };
    let mut recorded = 0;
    let (from, keys, cycles) = loop {
        for k in recorded..=total {
            if k > 0 {
                for _ in 0..ticks_per_key {
                    anim.tick(c, &ground, control, &mut pose);
                }
            }
            push_key(&mut rotations, &mut root, &pose, inv, start.translation);
            for (slot, &i) in contacts.iter_mut().zip(&legs) {
                slot.1.push(!anim.foot_stepping(c, i).unwrap_or(false));
            }
        }
        recorded = total + 1;
        let seam = |from: usize, to: usize| {
            rotations.iter().skip(1).map(|r| r[from].angle_between(r[to])).fold(0.0f32, f32::max)
        };
        // The best start for a window of `len` keys, and its seam.
        let best = |len: usize| {
            (0..=total - len)
                .map(|s| (s, seam(s, s + len)))
                .fold((0, f32::INFINITY), |a, b| if b.1 < a.1 { b } else { a })
        };
        let (one, two) = (best(keys), best(2 * keys));
        let mut pick = if one.1 <= 1e-3 || one.1 <= two.1 { (one, 1) } else { (two, 2) };
        for m in 3..=6 {
            if pick.0.1 > GOOD_SEAM && m * keys <= total {
                let longer = best(m * keys);
                if longer.1 < pick.0.1 {
                    pick = (longer, m);
                }
            }
        }
        if pick.0.1 <= GOOD_SEAM || total >= MAX_SPANS * keys {
            let ((from, _), m) = pick;
            break (from, m * keys, m as f32 * cycles);
        }
        total += SPANS * keys;
    };
    let key_dt = anim.step * ticks_per_key as f32;
    for r in &mut rotations {
        r.drain(..from);
        r.truncate(keys + 1);
    }
    root.drain(..from);
    root.truncate(keys + 1);
    for slot in &mut contacts {
        slot.1.drain(..from);
        slot.1.truncate(keys + 1);
    }
    if from > 0 {
        // The window starts where the creature stood then, facing the way it faced.
        let at = root[0].with_y(0.0);
        let f = rotations[0][0] * Vec3::Z;
        let turn = Quat::from_rotation_y(-f.x.atan2(f.z));
        for (q, t) in rotations[0].iter_mut().zip(&mut root) {
            *q = (turn * *q).normalize();
            *t = turn * (*t - at);
        }
    }
    let mut clip = Clip {
        name: name.to_owned(),
        times: (0..=keys).map(|i| i as f32 * key_dt).collect(),
        rotations,
        root_translation: root,
        seam_deg: 0.0,
        cycles: cycles as u32,
        contacts,
        looping: true,
    };
    close_seam(&mut clip);
    clip
}

/// A flyer's one-shot clip: `takeoff` from standing (wings folded) to flight at its cruise
/// speed, or `land` from cruising flight to standing, wings folded; keys at [`FPS`] from the
/// request to a moment after the motion settles.
fn record_flight(c: &Creature, take_off: bool) -> Clip {
    use creature::anim::fly::{LAND_S, TAKE_OFF_S, WING_OPEN_S};
    let ground = Flat::default();
    let mut anim = Animator::new(c, &ground);
    let mut pose = Pose::rest(c);
    let control = Control { forward: c.speed, turn: 0.0 };
    if take_off {
        anim.land_now(c, &ground);
        for _ in 0..30 {
            anim.tick(c, &ground, control, &mut pose);
        }
        anim.take_off();
    } else {
        for _ in 0..240 {
            anim.tick(c, &ground, control, &mut pose);
        }
        anim.land();
    }
    let span = if take_off { WING_OPEN_S + TAKE_OFF_S + 0.5 } else { LAND_S + WING_OPEN_S + 0.3 };
    let ticks_per_key = 2;
    anim.step = 1.0 / (FPS * ticks_per_key as f32);
    let keys = (span * FPS).ceil() as usize;
    let n = c.skeleton.len();
    let mut rotations = vec![Vec::with_capacity(keys + 1); n];
    let mut root = Vec::with_capacity(keys + 1);
    let start = pose.local[0];
    let inv = Quat::from_rotation_y(-anim.yaw);
    for k in 0..=keys {
        push_key(&mut rotations, &mut root, &pose, inv, start.translation);
        if k < keys {
            for _ in 0..ticks_per_key {
                anim.tick(c, &ground, control, &mut pose);
            }
        }
    }
    for r in &mut rotations {
        same_hemisphere(r);
    }
    let key_dt = anim.step * ticks_per_key as f32;
    Clip {
        name: if take_off { "takeoff" } else { "land" }.to_owned(),
        times: (0..=keys).map(|i| i as f32 * key_dt).collect(),
        rotations,
        root_translation: root,
        seam_deg: 0.0,
        cycles: 0,
        contacts: Vec::new(),
        looping: false,
    }
}

/// Measures the seam (the largest joint-rotation difference between the first and last
/// keys, the root's heading excepted: turning clips turn), then spreads it linearly over the
/// clip so the last key equals the first.
fn close_seam(clip: &mut Clip) {
    let last = clip.times.len() - 1;
    let mut worst = 0.0f32;
    for rot in clip.rotations.iter().skip(1) {
        worst = worst.max(rot[0].angle_between(rot[last]));
    }
    clip.seam_deg = worst.to_degrees();
    for rot in clip.rotations.iter_mut().skip(1) {
        let fix = rot[0] * rot[last].inverse();
        for (i, q) in rot.iter_mut().enumerate() {
            let t = i as f32 / last as f32;
            *q = (Quat::IDENTITY.slerp(fix, t) * *q).normalize();
        }
        same_hemisphere(rot);
    }
}

/// The name of a walker's fast clip: the gait it runs in (`trot`, `gallop`, `bound`, `hop`),
/// or `run`.
fn run_name(c: &Creature) -> &'static str {
    let gaits = &c.motion.gaits;
    let g = gaits.cycle(c.motion.run_speed, 0.0).gait;
    match gaits.gaits.get(g).map(|d| d.name) {
        Some(creature::anim::gait::GaitName::Trot) => "trot",
        Some(creature::anim::gait::GaitName::Gallop) => "gallop",
        Some(creature::anim::gait::GaitName::Bound) => "bound",
        Some(creature::anim::gait::GaitName::Hop) => "hop",
        _ => "run",
    }
}

/// Bakes the clips of a creature's kind: walkers `idle`, `walk`, their fast gait (`run`,
/// `trot`, `gallop`, `bound` or `hop`, where their legs go faster than they cruise),
/// `turn_left`, `turn_right`; flyers `idle`, `fly`, `turn_left`, `turn_right` and the one-shot
/// `takeoff` and `land`; swimmers `idle`, `swim`, `turn_left`, `turn_right`. Each looping clip
/// is a whole number of its motion's periods.
#[must_use]
pub fn bake(c: &Creature) -> Vec<Clip> {
    let v = c.speed;
    let moving = match c.kind() {
        Kind::Walking => "walk",
        Kind::Flying => "fly",
        Kind::Swimming => "swim",
    };
    let mut clips: Vec<(&str, Control)> =
        vec![("idle", Control::default()), (moving, Control { forward: v, turn: 0.0 })];
    if c.kind() == Kind::Walking && !c.motion.gaits.is_empty() && c.motion.run_speed > 1.1 * v {
        clips.push((run_name(c), Control { forward: c.motion.run_speed, turn: 0.0 }));
    }
    // Turning at half the cruise; walkers at half their run where it is close to their cruise
    // (their cruise is at most 1/1.3 of it, so at most 0.65 of the cruise).
    let turn_v = if c.kind() == Kind::Walking { 0.5 * c.motion.run_speed.min(1.3 * v) } else { 0.5 * v };
    clips.push(("turn_left", Control { forward: turn_v, turn: 0.9 }));
    clips.push(("turn_right", Control { forward: turn_v, turn: -0.9 }));
    let mut out: Vec<Clip> = clips.iter().map(|&(name, control)| record(c, name, control)).collect();
    if c.kind() == Kind::Flying {
        out.push(record_flight(c, true));
        out.push(record_flight(c, false));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use creature::Genome;

    /// Walkers whose legs vary from cycle to cycle (a front foot at the end of its reach
    /// lifting a tick early on some cycles, not on others) still loop within 0.5°: each had a
    /// clip over it while the clip was chosen from four spans only.
    #[test]
    fn walkers_that_vary_from_cycle_to_cycle_still_loop_closely() {
        for seed in [497, 582, 834, 915, 2342] {
            let c = creature::build(&Genome::sample(Kind::Walking, seed));
            for clip in bake(&c).iter().filter(|c| c.looping) {
                assert!(clip.seam_deg < 0.5, "walker {seed} {}: raw seam {}°", clip.name, clip.seam_deg);
            }
        }
    }

    #[test]
    fn clips_are_whole_periods_and_carry_root_motion() {
        for kind in Kind::ALL {
            for seed in [4, 9] {
                let c = creature::build(&Genome::sample(kind, seed));
                let clips = bake(&c);
                assert!(clips.len() >= 4);
                for clip in &clips {
                    assert!(clip.times.len() >= 9, "{kind} {}: {} keys", clip.name, clip.times.len());
                    if !clip.looping {
                        assert_eq!(kind, Kind::Flying, "{}", clip.name);
                        continue;
                    }
                    assert!(clip.seam_deg < 0.5, "{kind} {seed} {}: raw seam {}°", clip.name, clip.seam_deg);
                    for rot in clip.rotations.iter().skip(1) {
                        assert!(rot[0].angle_between(*rot.last().unwrap()) < 1e-3, "{kind} {}: closed", clip.name);
                    }
                }
                let walk = &clips[1];
                let travelled = walk.root_translation.last().unwrap().z - walk.root_translation[0].z;
                assert!(travelled > 0.3 * c.speed * walk.duration(), "{kind}: root moves forward");
                if kind == Kind::Flying {
                    // Taking off rises, landing comes down, by the flyer's standing drop.
                    let names: Vec<&str> = clips.iter().map(|c| c.name.as_str()).collect();
                    assert_eq!(names[names.len() - 2..], ["takeoff", "land"]);
                    let drop = c.motion.rig.land_drop;
                    let (up, down) = (&clips[clips.len() - 2], &clips[clips.len() - 1]);
                    let rise = |c: &Clip| c.root_translation.last().unwrap().y - c.root_translation[0].y;
                    assert!((rise(up) - drop).abs() < 0.1 * drop + 1e-3, "takeoff rises {} of {drop}", rise(up));
                    assert!((rise(down) + drop).abs() < 0.1 * drop + 1e-3, "land comes down {} of {drop}", rise(down));
                }
            }
        }
    }
}
