//! The local-to-world phase of a tick: one pass over the joints, parents first. Each joint's
//! local transform is its rest pose moved by this tick's procedural motions ([`Motions`]),
//! then composed with its parent's; damped bones follow their parents with lag; IK chains are
//! left for [`super::legs`]. Inputs: the joints' constants and damping state, the motions and
//! the root transform; output: the pose's local and world transforms.

use glam::{Affine3A, Mat3A, Quat, Vec3, Vec3A};

use super::animator::PoseMut;
use super::damped;
use super::rig::{FIN_HOLD, JointMode, JointMoves, JointRig, MotionRig, TAIL_COUNTER};
use crate::rig::Transform;

/// One joint's state: what changes from tick to tick (its constants are the creature's
/// [`JointRig`], shared by every animator of that creature).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Joint {
    /// Scratch: world rotation this tick (transforms are rigid, so this saves decomposing
    /// matrices).
    pub rot: Quat,
    /// Damped joints: the lagging world rotation, and how it follows for the current step.
    pub damp: Quat,
    pub follow: damped::Follow,
    /// Which of the tick's motions can move it ([`Moves`] bits of its rig's [`JointMoves`],
    /// and [`Moves::SPINE`] for the first spine joint, which a walker breathes and rolls):
    /// read once here, in what would be padding, with `class` and `parent`. None for a
    /// [`Class::Bent`] joint, which its class turns.
    moves: u8,
    /// How the pass places it when no motion moves it ([`Class`]).
    class: Class,
    /// Its parent's index, for [`Class::Child`], [`Class::Bent`] and [`Class::Damped`].
    parent: u16,
}

/// Bits of the motions that can move a joint: a joint that none of this tick's motions move
/// (most joints most ticks; the head's while a walker walks) keeps its rest local transform.
struct Moves;

impl Moves {
    const SPINE: u8 = 1;
    const WAVE: u8 = 2;
    const FLAP: u8 = 4;
    const STEADY: u8 = 8;
    const BEND: u8 = 16;
    const COUNTER: u8 = 32;
    const HEAD: u8 = 64;

    /// The bits of `moves` (and [`Moves::SPINE`] where `spine`).
    fn of(moves: &JointMoves, spine: bool) -> u8 {
        let bit = |on: bool, b: u8| if on { b } else { 0 };
        bit(spine, Moves::SPINE)
            | bit(moves.wave.is_some(), Moves::WAVE)
            | bit(moves.flap.is_some(), Moves::FLAP)
            | bit(moves.steady.is_some(), Moves::STEADY)
            | bit(moves.bend, Moves::BEND)
            | bit(moves.counter, Moves::COUNTER)
            | bit(moves.head.is_some(), Moves::HEAD)
    }

    /// The bits of the motions that are on this tick. A joint that only motions that are off
    /// could move is placed at rest: [`moved_local`] skips each of those, so it would leave
    /// the rest as it is. (The spine's motion is on for walkers, and its joint is always the
    /// rig's first spine joint, the one with [`Moves::SPINE`].)
    fn active(m: &Motions, wings: bool) -> u8 {
        let mut on = Moves::WAVE | Moves::STEADY;
        if m.spine.is_some() {
            on |= Moves::SPINE;
        }
        if m.spine.is_some_and(|s| s.pitch != 0.0) {
            on |= Moves::COUNTER;
        }
        if wings {
            on |= Moves::FLAP;
        }
        if m.bend.is_some() {
            on |= Moves::BEND;
        }
        if m.head.is_some() {
            on |= Moves::HEAD;
        }
        on
    }
}

/// How the pass places a joint that no motion moves this tick.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Class {
    /// A rigid joint with a parent: its rest composed with its parent's.
    Child,
    /// A rigid joint with a parent that only the bend into a turn moves (a neck or tail
    /// joint): its rest, turned by the bend where it is on, composed with its parent's.
    Bent,
    /// An IK chain's joint: only its local, at rest (IK sets its rotation and its world
    /// transform later).
    Ik,
    /// A damped joint with a parent: it lags behind its rest composed with its parent's.
    Damped,
    /// Any other (a root, a parent index past `u16`): the general path.
    Other,
}

impl Joint {
    /// Joint `i` of `rig`.
    pub fn new(rig: &MotionRig, i: usize) -> Joint {
        let r = &rig.joints[i];
        let parent = r.parent.and_then(|p| u16::try_from(p).ok());
        let moves = Moves::of(&r.moves, i == rig.spine0);
        let class = match (r.mode, parent) {
            (JointMode::Ik, _) => Class::Ik,
            (JointMode::Rigid, Some(_)) if moves == Moves::BEND => Class::Bent,
            (JointMode::Rigid, Some(_)) => Class::Child,
            (JointMode::Damped { .. }, Some(_)) => Class::Damped,
            _ => Class::Other,
        };
        Joint {
            rot: Quat::IDENTITY,
            damp: Quat::IDENTITY,
            follow: damped::Follow::with_factor(0.0, 0.0),
            // A bent joint's one motion is its class's.
            moves: if class == Class::Bent { 0 } else { moves },
            class,
            parent: parent.unwrap_or(0),
        }
    }

    /// Every joint of `rig`.
    pub fn all(rig: &MotionRig) -> Vec<Joint> {
        (0..rig.joints.len()).map(|i| Joint::new(rig, i)).collect()
    }
}

/// A walker's first spine joint: breathing lifts it, the hips roll and hops pitch it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct SpineMotion {
    pub joint: usize,
    pub breath: f32,
    pub roll: f32,
    pub pitch: f32,
}

/// This tick's procedural motions, applied on top of each joint's rest pose.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Motions<'a> {
    /// Time, seconds (a slithering walker's wave runs on it).
    pub t: f32,
    pub spine: Option<SpineMotion>,
    /// A slithering walker's wave: frequency and amplitude; `None` takes each wave joint's
    /// yaw from `swim_angles` (a swimmer's body wave).
    pub wave: Option<(f32, f32)>,
    pub swim_angles: &'a [f32],
    /// Each spine bone's heading from a swimmer's body wave and C bend, relative to the root.
    pub swim_headings: &'a [f32],
    /// The heading a swimmer's pectoral fins hold: the mean of their segments'.
    pub fin_heading: f32,
    /// Wing (or pectoral fin) flap about `z` and sweep about `y`.
    pub flap: Option<f32>,
    pub sweep: f32,
    /// Neck and tail bend into a turn.
    pub bend: Option<Quat>,
    /// The head's motion: per slot (head, jaw, the eyes) a turn and a shift of its local
    /// transform.
    pub head: Option<&'a [(Quat, glam::Vec3); 4]>,
    /// The root joint's transform.
    pub root: Transform,
}

#[cfg(test)]
impl Motions<'_> {
    /// No motion at all: every joint at its rest, the root at `root`.
    pub fn still(root: Transform) -> Motions<'static> {
        Motions {
            t: 0.0,
            spine: None,
            wave: None,
            swim_angles: &[],
            swim_headings: &[],
            fin_heading: 0.0,
            flap: None,
            sweep: 0.0,
            bend: None,
            head: None,
            root,
        }
    }
}

/// Writes every joint's local and world transform except IK chains' (see the
/// [module](self)).
pub(crate) fn forward(rigs: &[JointRig], joints: &mut [Joint], m: &Motions, pose: &mut PoseMut<'_>) {
    // Turns shared by many joints are made once a tick: the wing roots' sweep (about `y`) then
    // flap (about `z`), for the left side and the right.
    let wings = m.flap.map(|flap| {
        let side = |sign: f32| {
            let q = Quat::from_rotation_z(sign * flap);
            if m.sweep != 0.0 { Quat::from_rotation_y(-sign * m.sweep) * q } else { q }
        };
        [side(1.0), side(-1.0)]
    });
    // Slices of the joints' length, so that indexing by the joint needs no bounds checks.
    let n = joints.len();
    let (rigs, locals, worlds) = (&rigs[..n], &mut pose.local[..n], &mut pose.world[..n]);
    if n == 0 {
        return;
    }
    // The root takes the root motion; the loop after it needs no test for it.
    place(0, &rigs[0], m.root, joints, locals, worlds);
    let active = Moves::active(m, wings.is_some());
    // The bend's turn, where it is on (read once, not at each joint).
    let bend = m.bend;
    for i in 1..n {
        // Fields read one by one: copying the whole joint costs more than the pass's maths.
        let j = &rigs[i];
        let local = if joints[i].moves & active != 0 {
            moved_local(j.rest, i, &j.moves, m, wings.as_ref())
        } else {
            match joints[i].class {
                Class::Bent => {
                    // A rigid neck or tail joint that only the bend turns (`moved_local` with the
                    // bend alone, then `place` of a rigid joint, without their tests).
                    let p = usize::from(joints[i].parent);
                    let mut local = j.rest;
                    if let Some(q) = bend {
                        local.rotation *= q;
                    }
                    locals[i] = local;
                    let r = joints[p].rot * local.rotation;
                    joints[i].rot = r;
                    worlds[i] = rigid(r, worlds[p].transform_point3(local.translation));
                    continue;
                }
                Class::Child => {
                    // `place` of a rigid joint at rest, without its tests.
                    let p = usize::from(joints[i].parent);
                    let rest = j.rest;
                    locals[i] = rest;
                    let r = joints[p].rot * rest.rotation;
                    joints[i].rot = r;
                    worlds[i] = rigid(r, worlds[p].transform_point3(rest.translation));
                    continue;
                }
                Class::Ik => {
                    locals[i] = j.rest;
                    continue;
                }
                Class::Damped => {
                    // `place` of a damped joint at rest, without its tests.
                    let p = usize::from(joints[i].parent);
                    let mut local = j.rest;
                    let prot = joints[p].rot;
                    let s = joints[i].follow.step(joints[i].damp, prot * local.rotation);
                    joints[i].damp = s;
                    local.rotation = prot.inverse() * s;
                    locals[i] = local;
                    joints[i].rot = s;
                    worlds[i] = rigid(s, worlds[p].transform_point3(local.translation));
                    continue;
                }
                Class::Other => j.rest,
            }
        };
        place(i, j, local, joints, locals, worlds);
    }
}

/// Writes joint `i`'s local transform, `local` (made from its rest and this tick's motions),
/// and, unless IK sets it later, its world transform and rotation, composed with its parent's
/// (written before it).
#[inline(always)]
fn place(
    i: usize,
    j: &JointRig,
    mut local: Transform,
    joints: &mut [Joint],
    locals: &mut [Transform],
    worlds: &mut [Affine3A],
) {
    let (parent, mode) = (j.parent, j.mode);
    let parent = parent.map(|p| p as usize);
    // A damped joint's world rotation is its lagging one; its local follows from it (both
    // unit, from unit quaternions made fresh each tick, so neither drifts).
    let mut lagging = None;
    if let (JointMode::Damped { .. }, Some(p)) = (mode, parent) {
        let prot = joints[p].rot;
        let target = prot * local.rotation;
        let s = joints[i].follow.step(joints[i].damp, target);
        joints[i].damp = s;
        local.rotation = prot.inverse() * s;
        lagging = Some(s);
    }
    locals[i] = local;
    if matches!(mode, JointMode::Ik) {
        return;
    }
    // Rigid transforms compose as rotation and translation; one matrix per joint.
    let (r, t) = match parent {
        Some(p) => {
            (lagging.unwrap_or_else(|| joints[p].rot * local.rotation), worlds[p].transform_point3(local.translation))
        }
        None => (local.rotation, local.translation),
    };
    joints[i].rot = r;
    worlds[i] = rigid(r, t);
}

/// `Quat::from_rotation_x(angle)`, the same quaternion, without the `sincosf` call for no turn
/// (sin ±0 = ±0, cos 0 = 1): a walker's body pitch and hop pitch are 0 on level ground.
#[inline]
pub(crate) fn rotation_x(angle: f32) -> Quat {
    if angle == 0.0 { Quat::from_xyzw(angle * 0.5, 0.0, 0.0, 1.0) } else { Quat::from_rotation_x(angle) }
}

/// `Quat::from_rotation_z(angle)`, the same quaternion, without the `sincosf` call for no turn.
#[inline]
pub(crate) fn rotation_z(angle: f32) -> Quat {
    if angle == 0.0 { Quat::from_xyzw(0.0, 0.0, angle * 0.5, 1.0) } else { Quat::from_rotation_z(angle) }
}

/// A turn about `+y` (a heading: `Quat::from_rotation_y`'s `(0, s, 0, w)`), which turns
/// vectors with a third of a general quaternion's arithmetic. glam's `q * v` is
/// `v·(w² − |a|²) + a·2(v·a) + (a × v)·2w` (`a` the vector part); with `a = (0, s, 0)` each
/// component has two terms that are not exactly zero, and [`Yaw::rotate`] works out those
/// two, with the same operations in the same order. So it gives the same vector as `q * v`,
/// but for the sign of a component that comes out exactly zero (and for vectors that are not
/// finite).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Yaw {
    /// `w² − s²` in each lane.
    k: Vec3A,
    /// `(s, s, −s)`, with `v.zyx()` the cross product's and the dot product's factors.
    s: Vec3A,
    /// `(2w, 2s, 2w)`.
    c: Vec3A,
}

impl Yaw {
    /// The turn of `q`, which must be a rotation about `+y` (zero `x` and `z`).
    #[inline]
    pub(crate) fn of(q: Quat) -> Yaw {
        debug_assert!(q.x == 0.0 && q.z == 0.0, "not a heading: {q}");
        let (s, w) = (q.y, q.w);
        Yaw { k: Vec3A::splat(w * w - s * s), s: Vec3A::new(s, s, -s), c: Vec3A::new(w * 2.0, s * 2.0, w * 2.0) }
    }

    /// `q * v`: `x = v.x·k + (v.z·s)·2w`, `y = v.y·k + (v.y·s)·2s`, `z = v.z·k + (v.x·−s)·2w`.
    #[inline]
    pub(crate) fn rotate(&self, v: Vec3) -> Vec3 {
        use glam::Vec3Swizzles;
        let v = Vec3A::from(v);
        (v * self.k + v.zyx() * self.s * self.c).into()
    }

    /// `(q.inverse() * v).x`, the same way (the inverse's vector part is `(−0, −s, −0)`).
    #[inline]
    pub(crate) fn unrotate_x(&self, v: Vec3) -> f32 {
        v.x * self.k.x + (v.z * -self.s.x) * self.c.x
    }
}

/// A turn about `+x` (`rotation_x`'s `(s, 0, 0, w)`), the same way as [`Yaw`]:
/// `x = v.x·k + (v.x·s)·2s`, `y = v.y·k + (v.z·−s)·2w`, `z = v.z·k + (v.y·s)·2w`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Pitch {
    /// `w² − s²` in each lane.
    k: Vec3A,
    /// `(s, −s, s)`, the factors of `v.xzy()`.
    s: Vec3A,
    /// `(2s, 2w, 2w)`.
    c: Vec3A,
}

impl Pitch {
    /// The turn of `q`, which must be a rotation about `+x` (zero `y` and `z`).
    #[inline]
    pub(crate) fn of(q: Quat) -> Pitch {
        debug_assert!(q.y == 0.0 && q.z == 0.0, "not a pitch: {q}");
        let (s, w) = (q.x, q.w);
        Pitch { k: Vec3A::splat(w * w - s * s), s: Vec3A::new(s, -s, s), c: Vec3A::new(s * 2.0, w * 2.0, w * 2.0) }
    }

    /// `q * v`.
    #[inline]
    pub(crate) fn rotate(&self, v: Vec3) -> Vec3 {
        use glam::Vec3Swizzles;
        let v = Vec3A::from(v);
        (v * self.k + v.xzy() * self.s * self.c).into()
    }
}

/// The matrix of rotation `q` (a unit quaternion) then translation `t`, the same as
/// `Affine3A::from_rotation_translation` but built with vector arithmetic, one column per
/// step (Rodrigues: column `i` is `eᵢ + 2(aᵢ·a + w·(a × eᵢ) − |a|²·eᵢ)`, `a` the vector part):
/// a tick builds one for every joint.
#[inline]
pub(crate) fn rigid(q: Quat, t: Vec3) -> Affine3A {
    let a = Vec3A::from_vec4(q.into());
    let a2 = a + a;
    let wa = a2 * q.w;
    let n = 1.0 - a.dot(a2);
    Affine3A {
        matrix3: Mat3A::from_cols(
            a2 * a.x + Vec3A::new(n, wa.z, -wa.y),
            a2 * a.y + Vec3A::new(-wa.z, n, wa.x),
            a2 * a.z + Vec3A::new(wa.y, -wa.x, n),
        ),
        translation: t.into(),
    }
}

/// Joint `i`'s local transform, `local` at rest, moved by this tick's motions; `wings` the
/// wing roots' turns for the left and the right side.
#[inline]
fn moved_local(
    mut local: Transform,
    i: usize,
    moves: &JointMoves,
    m: &Motions,
    wings: Option<&[Quat; 2]>,
) -> Transform {
    if let Some(s) = m.spine.filter(|s| s.joint == i) {
        local.translation.y += s.breath;
        local.rotation *= rotation_z(s.roll) * rotation_x(s.pitch);
    }
    if let Some(w) = moves.wave {
        let yaw = match m.wave {
            Some((freq, amp)) => {
                let phase = std::f32::consts::TAU * freq * m.t - 0.9 * f32::from(w);
                amp * phase.sin()
            }
            None => m.swim_angles.get(usize::from(w)).copied().unwrap_or(0.0),
        };
        local.rotation *= Quat::from_rotation_y(yaw);
    }
    if let (Some(q), Some(sign)) = (wings, moves.flap) {
        local.rotation *= q[usize::from(sign < 0.0)];
    }
    if let Some(k) = moves.steady {
        // Turned about the parent's vertical from the body's heading there towards the fins'.
        let heading = m.swim_headings.get(usize::from(k)).copied().unwrap_or(0.0);
        local.rotation = Quat::from_rotation_y(FIN_HOLD * (m.fin_heading - heading)) * local.rotation;
    }
    if let (Some(q), true) = (m.bend, moves.bend) {
        local.rotation *= q;
    }
    if let (true, Some(s)) = (moves.counter, m.spine)
        && s.pitch != 0.0
    {
        local.rotation *= Quat::from_rotation_x(-TAIL_COUNTER * s.pitch);
    }
    if let (Some(h), Some(k)) = (m.head, moves.head) {
        let (q, t) = h[usize::from(k)];
        local.rotation *= q;
        local.translation += t;
    }
    local
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::Pose;
    use crate::{Genome, Kind, build};

    #[test]
    fn rotations_match_glam_bit_for_bit() {
        for angle in [0.0f32, -0.0, 1e-30, -1e-30, 0.3, -2.0, 7.0] {
            assert_eq!(
                rotation_x(angle).to_array().map(f32::to_bits),
                Quat::from_rotation_x(angle).to_array().map(f32::to_bits)
            );
            assert_eq!(
                rotation_z(angle).to_array().map(f32::to_bits),
                Quat::from_rotation_z(angle).to_array().map(f32::to_bits)
            );
        }
    }

    /// Turns about `y` and `x` give glam's vectors bit for bit (but for the sign of an exact
    /// zero), and the inverse heading's `x` likewise.
    #[test]
    fn yaw_and_pitch_turn_as_glam_does() {
        let same = |a: f32, b: f32| a == b && (a == 0.0 || a.to_bits() == b.to_bits());
        for k in 0..4000 {
            let x = k as f32;
            let angle = match k % 5 {
                0 => 0.0,
                1 => -0.0,
                _ => 7.0 * (0.37 * x).sin(),
            };
            let mut v = Vec3::new((1.3 * x).sin(), (0.71 * x).cos() * 2.0, (0.29 * x).sin() - 0.3) * (1.0 + x);
            if k % 7 == 0 {
                v.y = 0.0;
            }
            if k % 11 == 0 {
                v.x = -0.0;
            }
            let q = Quat::from_rotation_y(angle);
            let (a, b) = (Yaw::of(q).rotate(v), q * v);
            assert!(same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z), "yaw {angle} {v}: {a} {b}");
            assert!(same(Yaw::of(q).unrotate_x(v), (q.inverse() * v).x), "inverse yaw {angle} {v}");
            let p = rotation_x(angle);
            let (a, b) = (Pitch::of(p).rotate(v), p * v);
            assert!(same(a.x, b.x) && same(a.y, b.y) && same(a.z, b.z), "pitch {angle} {v}: {a} {b}");
        }
    }

    #[test]
    fn rigid_matches_glam() {
        for k in 0..500 {
            let x = k as f32;
            let axis = Vec3::new((0.37 * x).sin(), (0.71 * x).cos(), (1.3 * x).sin() + 0.1).normalize();
            let q = Quat::from_axis_angle(axis, 6.0 * (0.17 * x).sin());
            let t = Vec3::new(x, -2.0 * x, 0.5);
            let (a, b) = (rigid(q, t), Affine3A::from_rotation_translation(q, t));
            assert!(a.abs_diff_eq(b, 1e-6), "{a:?} {b:?}");
        }
    }

    /// With no motions and the root at rest, the pass gives the rest pose (IK chains aside).
    #[test]
    fn still_motions_give_the_rest_pose() {
        for kind in [Kind::Walking, Kind::Flying, Kind::Swimming] {
            for seed in 0..10 {
                let c = build(&Genome::sample(kind, seed));
                let mut joints = Joint::all(&c.motion.rig);
                let mut pose = Pose::rest(&c);
                let rest = c.skeleton.rest_model();
                let m = Motions::still(c.skeleton.rest[0]);
                // Damped joints start at their rest world rotation, as `Animator::reset` sets.
                for (j, r) in joints.iter_mut().zip(&c.motion.rig.joints) {
                    j.damp = r.rest_rotation;
                    if let JointMode::Damped { max_lag, .. } = r.mode {
                        j.follow = damped::Follow::with_factor(0.5, max_lag);
                    }
                }
                forward(&c.motion.rig.joints, &mut joints, &m, &mut pose.as_mut());
                for (i, j) in joints.iter().enumerate() {
                    if c.motion.rig.joints[i].mode == JointMode::Ik {
                        continue;
                    }
                    let d = (pose.world[i].translation - rest[i].translation).length();
                    assert!(d < 1e-4, "{kind:?} {seed} joint {i}: {d}");
                    for axis in [glam::Vec3A::X, glam::Vec3A::Y, glam::Vec3A::Z] {
                        let e = (glam::Vec3A::from(j.rot * glam::Vec3::from(axis)) - rest[i].matrix3 * axis).length();
                        assert!(e < 1e-4, "{kind:?} {seed} joint {i}: {e}");
                    }
                }
            }
        }
    }

    /// A bend turns exactly the neck and tail joints' locals, and moves nothing upstream.
    #[test]
    fn bend_moves_only_bending_joints() {
        let c = build(&Genome::sample(Kind::Walking, 3));
        let mut joints = Joint::all(&c.motion.rig);
        let (mut a, mut b) = (Pose::rest(&c), Pose::rest(&c));
        let mut m = Motions::still(c.skeleton.rest[0]);
        forward(&c.motion.rig.joints, &mut joints, &m, &mut a.as_mut());
        m.bend = Some(Quat::from_rotation_y(0.1));
        forward(&c.motion.rig.joints, &mut joints, &m, &mut b.as_mut());
        let bending: Vec<usize> = (0..joints.len()).filter(|&i| c.motion.rig.joints[i].moves.bend).collect();
        assert!(!bending.is_empty());
        for i in 0..joints.len() {
            let turned = a.local[i].rotation.angle_between(b.local[i].rotation);
            if bending.contains(&i) {
                assert!((turned - 0.1).abs() < 1e-3, "joint {i} turned {turned}");
            } else if c.motion.rig.joints[i].mode != JointMode::Ik {
                assert!(turned < 1e-6, "joint {i} turned {turned}");
            }
        }
    }
}
