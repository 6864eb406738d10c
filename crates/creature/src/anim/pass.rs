//! The local-to-world phase of a tick: one pass over the joints, parents first. Each joint's
//! local transform is its rest pose moved by this tick's procedural motions ([`Motions`]),
//! then composed with its parent's; damped bones follow their parents with lag; IK chains are
//! left for [`super::legs`]. Inputs: the joints' constants and damping state, the motions and
//! the root transform; output: the pose's local and world transforms.

use glam::{Affine3A, Quat};

use super::animator::Pose;
use super::damped;
use super::rig::{JointMode, JointMoves, JointRig};
use crate::rig::Transform;

/// No parent: the root.
const NO_PARENT: u32 = u32::MAX;

/// One joint's constants and state, side by side so that a tick walks one array.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Joint {
    pub rest: Transform,
    /// Scratch: world rotation this tick (transforms are rigid, so this saves decomposing
    /// matrices).
    pub rot: Quat,
    /// Damped joints: the lagging world rotation, and its follow factor for the current step.
    pub damp: Quat,
    pub damp_factor: f32,
    parent: u32,
    pub mode: JointMode,
    moves: JointMoves,
}

impl Joint {
    pub fn new(r: &JointRig) -> Joint {
        Joint {
            rest: r.rest,
            rot: Quat::IDENTITY,
            damp: Quat::IDENTITY,
            damp_factor: 0.0,
            parent: r.parent.unwrap_or(NO_PARENT),
            mode: r.mode,
            moves: r.moves,
        }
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
    /// Wing (or pectoral fin) flap about `z` and sweep about `y`.
    pub flap: Option<f32>,
    pub sweep: f32,
    /// Neck and tail bend into a turn.
    pub bend: Option<Quat>,
    /// The head's motion: per slot (head, jaw, the eyes) a turn and a shift of its local
    /// transform.
    pub head: Option<[(Quat, glam::Vec3); 4]>,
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
pub(crate) fn forward(joints: &mut [Joint], m: &Motions, pose: &mut Pose) {
    for i in 0..joints.len() {
        let j = joints[i];
        let mut local = j.rest;
        if let Some(s) = m.spine.filter(|s| s.joint == i) {
            local.translation.y += s.breath;
            local.rotation *= Quat::from_rotation_z(s.roll) * Quat::from_rotation_x(s.pitch);
        }
        if let Some(w) = j.moves.wave {
            let yaw = match m.wave {
                Some((freq, amp)) => {
                    let phase = std::f32::consts::TAU * freq * m.t - 0.9 * f32::from(w);
                    amp * phase.sin()
                }
                None => m.swim_angles.get(usize::from(w)).copied().unwrap_or(0.0),
            };
            local.rotation *= Quat::from_rotation_y(yaw);
        }
        if let (Some(flap), Some(sign)) = (m.flap, j.moves.flap) {
            // Sweep forward (about `y`), then flap up (about `z`).
            if m.sweep != 0.0 {
                local.rotation *= Quat::from_rotation_y(-sign * m.sweep);
            }
            local.rotation *= Quat::from_rotation_z(sign * flap);
        }
        if let (Some(q), true) = (m.bend, j.moves.bend) {
            local.rotation *= q;
        }
        if let (Some(h), Some(k)) = (&m.head, j.moves.head) {
            let (q, t) = h[usize::from(k)];
            local.rotation *= q;
            local.translation += t;
        }
        if i == 0 {
            local = m.root;
        }
        let parent = (j.parent != NO_PARENT).then_some(j.parent as usize);
        if let (JointMode::Damped { max_lag, .. }, Some(p)) = (j.mode, parent) {
            let prot = joints[p].rot;
            let target = prot * local.rotation;
            let s = damped::follow_by(j.damp, target, j.damp_factor, max_lag);
            joints[i].damp = s;
            local.rotation = (prot.inverse() * s).normalize();
        }
        pose.local[i] = local;
        if matches!(j.mode, JointMode::Ik) {
            continue;
        }
        // Rigid transforms compose as rotation and translation; one matrix per joint.
        let (r, t) = match parent {
            Some(p) => (joints[p].rot * local.rotation, pose.world[p].transform_point3(local.translation)),
            None => (local.rotation, local.translation),
        };
        joints[i].rot = r;
        pose.world[i] = Affine3A::from_rotation_translation(r, t);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Genome, Kind, build};

    /// With no motions and the root at rest, the pass gives the rest pose (IK chains aside).
    #[test]
    fn still_motions_give_the_rest_pose() {
        for kind in [Kind::Walking, Kind::Flying, Kind::Swimming] {
            for seed in 0..10 {
                let c = build(&Genome::sample(kind, seed));
                let mut joints: Vec<Joint> = c.motion.rig.joints.iter().map(Joint::new).collect();
                let mut pose = Pose::rest(&c);
                let rest = c.skeleton.rest_model();
                let m = Motions::still(c.skeleton.rest[0]);
                // Damped joints start at their rest world rotation, as `Animator::reset` sets.
                for (j, r) in joints.iter_mut().zip(&c.motion.rig.joints) {
                    j.damp = r.rest_rotation;
                    j.damp_factor = 0.5;
                }
                forward(&mut joints, &m, &mut pose);
                for (i, j) in joints.iter().enumerate() {
                    if j.mode == JointMode::Ik {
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
        let mut joints: Vec<Joint> = c.motion.rig.joints.iter().map(Joint::new).collect();
        let (mut a, mut b) = (Pose::rest(&c), Pose::rest(&c));
        let mut m = Motions::still(c.skeleton.rest[0]);
        forward(&mut joints, &m, &mut a);
        m.bend = Some(Quat::from_rotation_y(0.1));
        forward(&mut joints, &m, &mut b);
        let bending: Vec<usize> = (0..joints.len()).filter(|&i| c.motion.rig.joints[i].moves.bend).collect();
        assert!(!bending.is_empty());
        for i in 0..joints.len() {
            let turned = a.local[i].rotation.angle_between(b.local[i].rotation);
            if bending.contains(&i) {
                assert!((turned - 0.1).abs() < 1e-3, "joint {i} turned {turned}");
            } else if joints[i].mode != JointMode::Ik {
                assert!(turned < 1e-6, "joint {i} turned {turned}");
            }
        }
    }
}
