//! The runtime's rig: everything a tick needs from the creature, found once by
//! [`crate::build()`] and kept in [`crate::Motion::rig`], so that the [`super::Animator`]
//! reads no genome, looks up no joint by name and walks no mesh while it runs.
//!
//! It holds each joint's rest transform, parent and how the tick moves it ([`JointRig`]), each
//! limb's two-bone chain with its lengths, pole and stepping constants ([`LegRig`]), and the
//! body's constants (its lowest points, for bumps; the spine joint that breathes and rolls).

use glam::{Quat, Vec3};

use crate::anim::animator::MAX_BEND;
use crate::anim::gait::KneeTilt;
use crate::creature::{Creature, LimbKind};
use crate::rig::Transform;
use crate::{Kind, Side};

/// Damped tail bones of a flyer: lag, seconds, and the most they trail their parent, radians.
pub const FLY_TAIL_DAMPING: (f32, f32) = (0.12, 0.5);
/// Damped fin bones (dorsal, pectoral, tail fins): lag, seconds, and the most they trail.
pub const FIN_DAMPING: (f32, f32) = (0.07, 0.6);
/// The most a flapping wing's outer bones trail their parent, radians; their lag is a quarter
/// radian of the wing beat (ω·τ = 0.25), so the tip keeps most of the stroke.
pub const WING_MAX_LAG: f32 = 0.5;
/// A wing's outer bones' lag where the creature has no wing beat, seconds.
pub const WING_DEFAULT_LAG: f32 = 0.06;
/// A standing flyer's hanging feet rest this share of their leg's length over the ground…
pub const STAND_FOOT: f32 = 0.05;
/// …and its body comes down this share of the leg's length further, so the legs bend. (At
/// 0.1 the bend raised the knees of splayed legs into the wings of 2 flyers in 1,000 as they
/// opened or folded on the ground, and a hind knee into the belly of another.)
pub const STAND_BEND: f32 = 0.04;
/// Swing height of feet at most this share of the hip's height, so a knee never folds under
/// its foot.
pub const MAX_LIFT_OF_HIP: f32 = 0.3;

/// The share of the way a swimmer's pectoral fin root turns from its spine segment's heading
/// to the mean of every pectoral segment's ([`JointMoves::steady`]). Fins several pairs long
/// on a bending body close on each other where it curves: over 1,000 swimmers' baked clips,
/// 19% had two fins on one side crossing. Held all the way, the flank swings into the end
/// fins instead (4% crossing the body); with [`crate::attach::swimming::PECTORAL_GAP`], 60%
/// leaves the fewest crossings (0.4%).
pub const FIN_HOLD: f32 = 0.6;

/// How a joint's rotation is set each tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum JointMode {
    /// Its rest pose moved by the tick's motions (see [`JointMoves`]), composed with its
    /// parent's.
    Rigid,
    /// Follows its parent with lag: `tau` seconds, at most `max_lag` radians behind.
    Damped {
        /// The lag's time constant, seconds.
        tau: f32,
        /// The most it trails its parent, radians.
        max_lag: f32,
    },
    /// Set by IK after the forward pass (legs, arms): skipped there.
    Ik,
}

/// Which of a tick's procedural motions move a joint, on top of its rest pose.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointMoves {
    /// Place along the spine, front to back, for a slithering walker's travelling wave or a
    /// swimmer's body wave.
    pub wave: Option<u16>,
    /// A wing root (or a swimmer's pectoral fin root, which sculls): sweeps about `y` and
    /// flaps about `z`, this sign (left `1`, right `-1`).
    pub flap: Option<f32>,
    /// A swimmer's pectoral fin root on this spine segment: it turns from the body's heading
    /// there, [`FIN_HOLD`] of the way, to the mean heading of every pectoral fin's segment
    /// ([`MotionRig::fin_stations`]), so that fins along one side stay parallel instead of
    /// closing on each other where the body wave or a turn's C bend curves the body.
    pub steady: Option<u16>,
    /// Neck or tail: bends towards a turn.
    pub bend: bool,
    /// A hopping walker's tail root: the tail swings from it against the body's pitch with
    /// each hop ([`TAIL_COUNTER`]).
    pub counter: bool,
    /// Head, jaw or eye: moved by the tick's head motion ([`HeadRig`]), this slot of it
    /// (0 head, 1 jaw, 2 and 3 the eyes).
    pub head: Option<u8>,
}

impl JointMoves {
    /// Whether any of the tick's motions move the joint (most joints only follow their
    /// parent).
    #[inline]
    #[must_use]
    pub fn any(&self) -> bool {
        self.wave.is_some()
            | self.flap.is_some()
            | self.steady.is_some()
            | self.bend
            | self.head.is_some()
            | self.counter
    }
}

/// How far a hopper's tail turns against the body's pitch, in all, as a multiple of that
/// pitch: 1.5, so that the tail tilts the other way from the body (by half the body's pitch),
/// a counterweight to each hop.
pub const TAIL_COUNTER: f32 = 1.5;

/// One joint's constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointRig {
    /// Rest transform, parent-relative.
    pub rest: Transform,
    /// Rest rotation in model space (damped joints start from it).
    pub rest_rotation: Quat,
    /// Its parent joint, `None` for the root.
    pub parent: Option<u32>,
    /// How the tick sets it.
    pub mode: JointMode,
    /// The tick's motions that move it.
    pub moves: JointMoves,
}

/// One leg's, arm's or hanging leg's two-bone chain and its stepping constants.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegRig {
    /// Leg, arm or hanging leg.
    pub kind: LimbKind,
    /// The upper bone's joint (hip or shoulder).
    pub upper: usize,
    /// The lower bone's joint (knee or elbow).
    pub lower: usize,
    /// The tip joint (ankle or wrist).
    pub tip: usize,
    /// The upper joint's parent.
    pub parent: usize,
    /// Upper and lower bone lengths.
    pub l1: f32,
    /// See `l1`.
    pub l2: f32,
    /// Which way the knee bends, model space.
    pub pole: Vec3,
    /// Unit direction of the upper bone in its own joint's frame.
    pub dir_upper: Vec3,
    /// Unit direction of the lower bone in its own joint's frame.
    pub dir_lower: Vec3,
    /// Rest position of the tip joint, model space (ground at 0).
    pub rest_tip: Vec3,
    /// Rest position of the hip (or shoulder), model space.
    pub rest_hip: Vec3,
    /// Step length.
    pub step: f32,
    /// Swing height: the creature's lift per unit of limb length, at most
    /// [`MAX_LIFT_OF_HIP`] of the hip's height, halved for arms.
    pub lift: f32,
    /// Index of its foot state (legs and arms) or hanging target (hanging legs).
    pub foot: usize,
    /// Legs: index of its beat in the gait; arms: 0 (left) or 1 (right).
    pub beat: usize,
    /// Legs: cycles per gait cycle.
    pub rate: f32,
    /// Hanging legs: the rest tip and the knee's bend (unit), in the parent joint's rest
    /// frame, and the foot's rotation in it (level in straight, level flight, as the tick's
    /// heading holds other feet); the body carries them (zero and identity for other limbs).
    pub carried: (Vec3, Vec3, Quat),
    /// Legs: how far under its hip a swinging foot stays at least, metres:
    /// `SWING_UNDER_HIP` (0.4) of the leg, or more for a leg whose upper bone
    /// is the longer (see [`swing_under`]).
    pub swing_under: f32,
    /// Legs: how far the knee turns out round the belly as the foot reaches ahead of the hip
    /// towards the knee's side ([`crate::anim::gait::GaitSet::knee_tilts`]).
    pub knee_tilt: KneeTilt,
}

/// How far under its hip a leg's swinging foot must stay, metres, for its knee to be able to
/// stay above it: `SWING_UNDER_HIP` (0.4) of the leg, or, for an upper bone
/// `l1` longer than the lower `l2`, √(l1² − l2²) and 2% of the leg more. Nearer its hip
/// than √(l1² − l2²), a foot straight under the hip has its knee below it whichever way the
/// knee turns: the knee's circle lies beyond the foot.
#[must_use]
pub fn swing_under(l1: f32, l2: f32) -> f32 {
    let leg = l1 + l2;
    let fold = (l1 * l1 - l2 * l2).max(0.0).sqrt();
    (crate::anim::legs::SWING_UNDER_HIP * leg).max(if fold > 0.0 { fold + 0.02 * leg } else { 0.0 })
}

/// The head's joints and the axes its motions turn about, in each joint's own frame: the
/// head looks around (yaw about `up`, pitch about `side`), the jaw opens about its hinge, the
/// eyes close by sinking into the head.
#[derive(Clone, Debug, PartialEq)]
pub struct HeadRig {
    /// The `head` joint, and its up and left axes in its own frame.
    pub head: usize,
    /// See `head`.
    pub up: Vec3,
    /// See `head`.
    pub side: Vec3,
    /// The `jaw` joint and its hinge axis (the body's left) in its own frame; positive turns
    /// about it open the jaw.
    pub jaw: Option<(usize, Vec3)>,
    /// Each eye's joint and the way into the head in its parent's frame, as long as the
    /// eyeball's radius.
    pub eyes: Vec<(usize, Vec3)>,
}

/// Everything the runtime reads from a creature (see the [module](self)).
#[derive(Clone, Debug, PartialEq)]
pub struct MotionRig {
    /// Per joint, in skeleton order (parents first).
    pub joints: Vec<JointRig>,
    /// Legs, arms and hanging legs, in [`Creature::limbs`] order.
    pub legs: Vec<LegRig>,
    /// How many foot states the legs and arms use.
    pub feet: usize,
    /// The first spine joint: it breathes, rolls over the feet and pitches with hops.
    pub spine0: usize,
    /// The lowest body vertex in each of six slices along the body and its two ends, at rest
    /// (model space): the ground is checked under them so bumps do not pierce the belly.
    pub belly_probes: [Vec3; 8],
    /// How far a turn's bend of the neck and tail carries each belly probe along the ground
    /// (model space, `y` 0), at the largest bend of a positive turn (`[0]`) and of a negative
    /// one (`[1]`); zero where no bending joint carries it. The runtime scales it by the bend's share, so
    /// that the ground is checked where the bent body is.
    pub belly_bends: [[Vec3; 2]; 8],
    /// The lowest of `belly_probes`' heights (at least 0): the body never drops by more than
    /// 30% of it.
    pub belly_clearance: f32,
    /// The body's leftmost and rightmost vertices at rest (model space): a banking flyer's
    /// lowest points.
    pub side_probes: [Vec3; 2],
    /// A walker with no legs slithers: a wave of side-to-side bends runs down its spine.
    pub slither: bool,
    /// The creature's kind.
    pub kind: Kind,
    /// Body length, m.
    pub body_length: f32,
    /// The speed the runtime measures its pace against (the creature's cruise, at least
    /// 1 mm/s), m/s.
    pub pace_speed: f32,
    /// How far a flyer's root comes down from its flying height to stand: on its hanging
    /// legs, bent a little ([`STAND_FOOT`], [`STAND_BEND`]), or on its belly where it has
    /// none (or they are too long to stand on without the belly touching); 0 for other kinds.
    pub land_drop: f32,
    /// The head's joints, where it has a `head` joint.
    pub head: Option<HeadRig>,
    /// A swimmer's pectoral fins' spine segments (indices into the body wave's), one per
    /// pair: their mean heading is the one the fins hold ([`JointMoves::steady`]).
    pub fin_stations: Vec<u16>,
}

impl MotionRig {
    /// A rig that moves nothing, for a creature being built.
    pub(crate) fn empty(kind: Kind) -> MotionRig {
        MotionRig {
            joints: Vec::new(),
            legs: Vec::new(),
            feet: 0,
            spine0: 0,
            belly_probes: [Vec3::ZERO; 8],
            belly_bends: [[Vec3::ZERO; 2]; 8],
            belly_clearance: 0.0,
            side_probes: [Vec3::ZERO; 2],
            slither: false,
            kind,
            body_length: 0.0,
            pace_speed: 1e-3,
            land_drop: 0.0,
            head: None,
            fin_stations: Vec::new(),
        }
    }

    /// The rig of `c`, from its skeleton, limbs, spine, body mesh and motion data (the
    /// flyer's wing beat sets its wings' lag, so [`crate::Motion::fly`] is set first).
    #[must_use]
    pub fn of(c: &Creature) -> MotionRig {
        let sk = &c.skeleton;
        let n = sk.len();
        let (spine0, necks, tails) = spine_chains(c);
        // Turns bend the neck and tail, only beyond the legs and wings: a walker's hips stay
        // put over planted feet, and a flyer's body keeps its shape about its hanging legs and
        // its wings' roots (a bend there turns the belly about the thighs, the flank into a
        // wing).
        let legs_on: Vec<usize> = c
            .limbs
            .iter()
            .filter(|l| matches!(l.kind, LimbKind::Leg | LimbKind::HangingLeg | LimbKind::Wing))
            .map(|l| l.spine_index)
            .collect();
        let (front_leg, back_leg) = (legs_on.iter().copied().min(), legs_on.iter().copied().max());
        let spine_index = |j: usize| c.spine.iter().position(|&s| s == j);
        let neck: Vec<usize> =
            necks.into_iter().filter(|&j| front_leg.is_none_or(|f| spine_index(j).is_some_and(|k| k < f))).collect();
        let tail: Vec<usize> =
            tails.into_iter().filter(|&j| back_leg.is_none_or(|b| spine_index(j).is_some_and(|k| k > b))).collect();
        let rest = sk.rest_model();
        let pos = |j: usize| Vec3::from(rest[j].translation);

        let mut joints: Vec<JointRig> = (0..n)
            .map(|i| JointRig {
                rest: sk.rest[i],
                rest_rotation: rest[i].to_scale_rotation_translation().1,
                parent: sk.parents[i].map(|p| u32::try_from(p).expect("skeletons are small")),
                mode: JointMode::Rigid,
                moves: JointMoves::default(),
            })
            .collect();
        let damped = |(tau, max_lag): (f32, f32)| JointMode::Damped { tau, max_lag };
        let mut fin_stations = Vec::new();
        match c.kind() {
            Kind::Flying => {
                // Damped transforms on every other bone from the middle to the tail tip.
                for (k, &j) in tail.iter().enumerate() {
                    if k % 2 == 1 || k + 1 == tail.len() {
                        joints[j].mode = damped(FLY_TAIL_DAMPING);
                    }
                }
            }
            Kind::Swimming => {
                // The body wave sets every spine bone directly; fins lag through damped bones.
                for (k, &j) in c.spine.iter().enumerate() {
                    joints[j].moves.wave = Some(u16::try_from(k).expect("spines are short"));
                }
                for l in c.limbs.iter().filter(|l| l.kind == LimbKind::PectoralFin) {
                    let root = l.joints[0];
                    joints[root].moves.flap = Some(if l.side == Some(Side::Right) { -1.0 } else { 1.0 });
                    let station = sk.parents[root].and_then(|p| c.spine.iter().position(|&s| s == p));
                    let station = station.and_then(|k| u16::try_from(k).ok());
                    joints[root].moves.steady = station;
                    if let (Some(k), true) = (station, l.side != Some(Side::Right)) {
                        fin_stations.push(k);
                    }
                }
            }
            Kind::Walking => {}
        }
        let mut legs = Vec::new();
        let (mut feet, mut hanging, mut beat) = (0, 0, 0);
        for l in &c.limbs {
            match l.kind {
                LimbKind::Leg | LimbKind::Arm | LimbKind::HangingLeg => {
                    let left = l.side == Some(Side::Left);
                    let counter = if l.kind == LimbKind::HangingLeg { &mut hanging } else { &mut feet };
                    let foot = *counter;
                    *counter += 1;
                    let (my_beat, rate) = if l.kind == LimbKind::Leg {
                        beat += 1;
                        (beat - 1, c.motion.gaits.rates.get(beat - 1).map_or(1.0, |&r| f32::from(r)))
                    } else {
                        (usize::from(!left), 1.0)
                    };
                    let hip_y = pos(l.joints[0]).y;
                    let lift = (c.motion.lift * l.length()).min(MAX_LIFT_OF_HIP * hip_y);
                    legs.push(LegRig {
                        kind: l.kind,
                        upper: l.joints[0],
                        lower: l.joints[1],
                        tip: l.joints[2],
                        parent: sk.parents[l.joints[0]].unwrap_or(0),
                        l1: l.lengths[0],
                        l2: l.lengths[1],
                        pole: l.pole,
                        dir_upper: sk.rest[l.joints[1]].translation.normalize_or(Vec3::NEG_Y),
                        dir_lower: sk.rest[l.joints[2]].translation.normalize_or(Vec3::NEG_Y),
                        rest_tip: pos(l.joints[2]),
                        rest_hip: pos(l.joints[0]),
                        step: l.step,
                        lift: if l.kind == LimbKind::Arm { 0.5 * lift } else { lift },
                        foot,
                        beat: my_beat,
                        rate,
                        carried: if l.kind == LimbKind::HangingLeg {
                            let parent = rest[sk.parents[l.joints[0]].unwrap_or(0)].inverse();
                            let (hip, knee, tip) = (pos(l.joints[0]), pos(l.joints[1]), pos(l.joints[2]));
                            let bend = rest_bend(hip, knee, tip).unwrap_or(l.pole);
                            let (_, turn, _) = parent.to_scale_rotation_translation();
                            (
                                parent.transform_point3(tip),
                                parent.transform_vector3(bend).normalize_or(Vec3::Z),
                                turn.normalize(),
                            )
                        } else {
                            (Vec3::ZERO, Vec3::ZERO, Quat::IDENTITY)
                        },
                        swing_under: swing_under(l.lengths[0], l.lengths[1]),
                        knee_tilt: if l.kind == LimbKind::Leg {
                            c.motion.gaits.knee_tilts.get(my_beat).copied().unwrap_or(KneeTilt::NONE)
                        } else {
                            KneeTilt::NONE
                        },
                    });
                }
                LimbKind::Wing => {
                    let sign = if l.side == Some(Side::Right) { -1.0 } else { 1.0 };
                    joints[l.joints[0]].moves.flap = Some(sign);
                    let tau = c.motion.fly.map_or(WING_DEFAULT_LAG, |f| 0.25 / (std::f32::consts::TAU * f.freq));
                    for &j in &l.joints[1..] {
                        joints[j].mode = damped((tau, WING_MAX_LAG));
                    }
                }
                LimbKind::DorsalFin | LimbKind::PectoralFin | LimbKind::TailFin => {
                    for &j in &l.joints[1..] {
                        joints[j].mode = damped(FIN_DAMPING);
                    }
                }
            }
        }
        for leg in &legs {
            for j in [leg.upper, leg.lower, leg.tip] {
                joints[j].mode = JointMode::Ik;
            }
        }
        let slither = c.kind() == Kind::Walking && !c.limbs.iter().any(|l| l.kind == LimbKind::Leg);
        if slither {
            for (i, &j) in c.spine.iter().enumerate() {
                joints[j].moves.wave = Some(u16::try_from(i).expect("spines are short"));
            }
        }
        let tail_bending = tail_bend_joints(c, &rest, &tail);
        let neck_bending = neck_bend_joints(c, &rest, &neck);
        for &j in neck[..neck_bending].iter().chain(&tail[..tail_bending]) {
            joints[j].moves.bend = true;
        }
        // A hopper's tail is its counterweight: it swings from its root against the body's
        // pitch.
        if c.motion.gaits.gaits.iter().any(|g| g.name == crate::anim::gait::GaitName::Hop)
            && let Some(&j) = tail.first()
        {
            joints[j].moves.counter = true;
        }
        let head = head_rig(c, &rest);
        if let Some(h) = &head {
            joints[h.head].moves.head = Some(0);
            if let Some((j, _)) = h.jaw {
                joints[j].moves.head = Some(1);
            }
            for (k, &(j, _)) in h.eyes.iter().enumerate() {
                joints[j].moves.head = Some(2 + k as u8);
            }
        }
        let (belly_probes, probe_vertices) = belly_probes(c);
        let belly_bends = belly_bends(c, &rest, &joints, &belly_probes, &probe_vertices);
        let belly_clearance = belly_probes.iter().map(|p| p.y).fold(f32::MAX, f32::min).max(0.0);
        let land_drop = if c.kind() == Kind::Flying {
            let stand = legs
                .iter()
                .filter(|l| l.kind == LimbKind::HangingLeg)
                .map(|l| l.rest_tip.y - (STAND_FOOT - STAND_BEND) * (l.l1 + l.l2))
                .fold(f32::MAX, f32::min);
            stand.min(belly_clearance).max(0.0)
        } else {
            0.0
        };
        MotionRig {
            joints,
            legs,
            feet,
            spine0,
            belly_probes,
            belly_bends,
            belly_clearance,
            side_probes: side_probes(c),
            slither,
            kind: c.kind(),
            body_length: c.body_length,
            pace_speed: c.speed.max(1e-3),
            land_drop,
            head,
            fin_stations,
        }
    }
}

/// The way a chain at rest bends: from the hip–tip line to the knee, unit; `None` for a
/// straight one. A hanging leg's rest pose was swung out to clear the belly after its pole was
/// chosen: solved with this pole, a foot at its rest point puts the knee back where it was.
fn rest_bend(hip: Vec3, knee: Vec3, tip: Vec3) -> Option<Vec3> {
    let dir = (tip - hip).normalize_or_zero();
    let off = knee - hip;
    (off - dir * off.dot(dir)).try_normalize()
}

/// The spine's root bone (`spine_00`, the one joint of [`Creature::spine`] the root carries;
/// joint 0 without one) and, for centre-rooted kinds, the neck's and the tail's joints from
/// the body out: [`Creature::spine`] runs from the head's end to the tail's, the neck, the
/// root bone and the tail in turn.
fn spine_chains(c: &Creature) -> (usize, Vec<usize>, Vec<usize>) {
    let sk = &c.skeleton;
    match c.spine.iter().position(|&j| sk.parents.get(j) == Some(&Some(0))) {
        Some(k) if c.kind().centre_rooted() => {
            (c.spine[k], c.spine[..k].iter().rev().copied().collect(), c.spine[k + 1..].to_vec())
        }
        Some(k) => (c.spine[k], Vec::new(), Vec::new()),
        None => (0, Vec::new(), Vec::new()),
    }
}

/// The head's joints (`head`, `jaw`, `eye_L`, `eye_R`, as the build records them in
/// [`Creature::head`] and [`Creature::eyes`]), with the axes of their
/// motions brought into their own frames.
fn head_rig(c: &Creature, rest: &[glam::Affine3A]) -> Option<HeadRig> {
    let sk = &c.skeleton;
    let info = c.head.as_ref()?;
    let head = info.joint;
    let rot = |j: usize| rest[j].to_scale_rotation_translation().1;
    let local = |j: usize, v: Vec3| (rot(j).inverse() * v).normalize_or(v);
    let jaw = Some(info.jaw).filter(|&j| j != 0).map(|j| (j, local(j, Vec3::X)));
    let eyes = c
        .eyes
        .iter()
        .filter_map(|eye| {
            let parent = sk.parents[eye.joint]?;
            Some((eye.joint, rot(parent).inverse() * (-eye.direction * eye.radius)))
        })
        .collect();
    Some(HeadRig { head, up: local(head, Vec3::Y), side: local(head, Vec3::X), jaw, eyes })
}

/// The body's leftmost and rightmost vertices (the origin without a body).
fn side_probes(c: &Creature) -> [Vec3; 2] {
    c.body_part().map_or([Vec3::ZERO; 2], |b| {
        c.mesh.positions[b.vertices.clone()]
            .iter()
            .fold([Vec3::new(f32::MIN, 0.0, 0.0), Vec3::new(f32::MAX, 0.0, 0.0)], |[l, r], p| {
                [if p.x > l.x { *p } else { l }, if p.x < r.x { *p } else { r }]
            })
    })
}

/// How far a turning walker's body yaws over a planted foot in half a stance, radians, as
/// the turn clips and the audit turn (about 0.9 rad/s over half of a stance of about half a
/// second): in the body's frame each planted foot swings this far either way about the root.
pub const TURN_STANCE_YAW: f32 = 0.25;

/// The clearance from the legs' turning sweeps ([`TURN_STANCE_YAW`]), as a share of the
/// body length, beyond which a bent tail's tip may come nearer them than it stands at rest.
pub const TAIL_TIP_ROOM: f32 = 0.05;

/// How many of the tail's joints (from the body out) bend into a turn: all of them, or as
/// many as keep the tail's end (a club or a tuft, as a sphere about its vertices) as clear of
/// the hindmost legs as it is at rest (or [`TAIL_TIP_ROOM`] clear), with the largest bend
/// either way carrying it and each of those legs swung through its stride and yawed
/// [`TURN_STANCE_YAW`] either way about the root (a planted hind foot comes in under a tail
/// turning the other way); the joints nearest the tip are held straight first. A tail hanging between the hind legs would otherwise swing
/// its tuft into a leg on every turn.
fn tail_bend_joints(c: &Creature, rest: &[glam::Affine3A], tail: &[usize]) -> usize {
    let m = &c.mesh;
    let tips: Vec<usize> =
        c.parts.iter().filter(|p| p.kind == crate::PartKind::TailTip).flat_map(|p| p.vertices.clone()).collect();
    if tips.is_empty() || tail.is_empty() {
        return tail.len();
    }
    let centre = tips.iter().map(|&v| m.positions[v]).sum::<Vec3>() / tips.len() as f32;
    let radius = tips.iter().map(|&v| m.positions[v].distance(centre)).fold(0.0, f32::max);
    // The sphere's centre moves with the joint that carries most of the tip's weight.
    let carrier = {
        let mut weight = vec![0.0f32; c.skeleton.len()];
        for &v in &tips {
            for (j, w) in m.joints[v].iter().zip(m.weights[v]) {
                weight[usize::from(*j)] += w;
            }
        }
        (0..weight.len()).fold(0, |best, j| if weight[j] > weight[best] { j } else { best })
    };
    let at = |j: usize| Vec3::from(rest[j].translation);
    // The hindmost pair of legs: the ones a tail's end can reach.
    let legs = || c.limbs.iter().filter(|l| l.kind == LimbKind::Leg && l.joints.len() == 3);
    let hind = legs().map(|l| l.spine_index).max();
    let mut capsules = Vec::new();
    for l in legs().filter(|l| Some(l.spine_index) == hind) {
        let (hip, knee, foot) = (at(l.joints[0]), at(l.joints[1]), at(l.joints[2]));
        let swing = crate::quality::swing_angle(l);
        for yaw in [-1.0, 0.0, 1.0] {
            let turn = glam::Quat::from_rotation_y(yaw * TURN_STANCE_YAW);
            for k in -4..=4 {
                let q = glam::Quat::from_rotation_x(swing * k as f32 / 4.0);
                let (h, k2, f2) = (turn * hip, turn * (hip + q * (knee - hip)), turn * (hip + q * (foot - hip)));
                capsules.push((h, k2, l.radius));
                capsules.push((k2, f2, 0.7 * l.radius));
            }
        }
    }
    if capsules.is_empty() {
        return tail.len();
    }
    // The least clearance of the tip's sphere bent by the first `k` tail joints, either way.
    let clearance = |k: usize| {
        let mut least = f32::INFINITY;
        for angle in [MAX_BEND, -MAX_BEND] {
            let q = bent(c, rest, carrier, centre, angle, |b| tail[..k].contains(&b));
            for (a, b, r) in &capsules {
                least = least.min(crate::geometry::point_segment_distance(q, *a, *b) - r - radius);
            }
        }
        least
    };
    // A bend may bring the tip no nearer than it is at rest, unless it stays
    // [`TAIL_TIP_ROOM`] away: the model is rough, so a tip it finds near is kept straight.
    let want = clearance(0).min(TAIL_TIP_ROOM * c.body_length);
    (0..=tail.len()).rev().find(|&k| clearance(k) >= want).unwrap_or(0)
}

/// How many of a flyer's neck joints (from the body out) bend into a turn: all of them, or
/// as many as keep its head clear of the wing's beat where it clears it with the neck
/// straight. The head (its parts, each vertex carried by its strongest joint) is bent by the
/// largest bend ([`MAX_BEND`] at each bending joint) towards the left wing and tested
/// against that wing over its widest stroke (hovering), with its sweep: at the top, at the
/// bottom and at the points either side of each ([`super::fly::STROKE_SIDES`]); the bend
/// the other way brings the head to the right wing, the left's mirror. A neck bending into
/// a turn would otherwise swing the head through the inner wing's up-stroke: 5 of the 23
/// flyers of seeds 0–999 whose baked clips crossed parts did (50 of the 1,000 bend fewer
/// joints, 60 of the 1,677 that bent), tested at the top alone; a head beside a buzzing
/// wing's root met it lower in the stroke (seed 341). Walkers and swimmers bend their whole
/// neck.
fn neck_bend_joints(c: &Creature, rest: &[glam::Affine3A], neck: &[usize]) -> usize {
    let (Some(fly), Some(w)) =
        (c.motion.fly, c.limbs.iter().find(|l| l.kind == LimbKind::Wing && l.side == Some(Side::Left)))
    else {
        return neck.len();
    };
    let head: Vec<&crate::creature::Part> = c.parts.iter().filter(|p| p.kind.on_head()).collect();
    if neck.is_empty() || head.is_empty() {
        return neck.len();
    }
    let m = &c.mesh;
    // The wing at rest with each triangle's box, and the turns that bring a point into the
    // frame of the wing at points of its beat: the head is brought into the wing's frame at
    // rest instead of the (larger) wing into its pose.
    let (_, r, t) = rest[w.joints[0]].to_scale_rotation_translation();
    let wing: Vec<([Vec3; 3], (Vec3, Vec3))> = m.triangles[c.parts[w.part].triangles.clone()]
        .iter()
        .map(|tri| {
            let p = tri.map(|i| m.positions[i as usize]);
            (p, (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2])))
        })
        .collect();
    // The widest stroke (hovering) rises highest; a slow stroke also sweeps, and swept
    // forward it reaches for the head; a head beside a wing's root meets it lower in the
    // stroke too (buzzer 341 in its turns). So the whole beat: its top, its bottom and the
    // points either side of each.
    let (amp, sweep) = (fly.stroke(0.0).1, fly.sweep_amp(0.0));
    let beat = super::fly::stroke_sides(sweep).flat_map(|(cos, sin)| [(cos, sin), (cos, -sin)]);
    let poses: Vec<glam::Affine3A> = [(0.0, 1.0), (0.0, -1.0)]
        .into_iter()
        .chain(beat)
        .map(|(cos, sin)| {
            let turn = Quat::from_rotation_y(-sweep * cos) * Quat::from_rotation_z(amp * sin + fly.lift(amp));
            let back = (r * turn * r.inverse()).inverse();
            glam::Affine3A::from_rotation_translation(back, t - back * t)
        })
        .collect();
    // The head's vertices at rest, each with its strongest joint (as an index into the few
    // joints that carry the head), and its triangles over them.
    let (mut points, mut carried, mut carriers, mut tris) = (Vec::new(), Vec::new(), Vec::<usize>::new(), Vec::new());
    for p in &head {
        let offset = points.len() as u32;
        for v in p.vertices.clone() {
            let (js, ws) = (m.joints[v], m.weights[v]);
            let j = usize::from(js[(0..4).fold(0, |b, i| if ws[i] > ws[b] { i } else { b })]);
            let k = carriers.iter().position(|&c| c == j).unwrap_or_else(|| {
                carriers.push(j);
                carriers.len() - 1
            });
            points.push(m.positions[v]);
            carried.push(k);
        }
        let first = p.vertices.start as u32;
        tris.extend(m.triangles[p.triangles.clone()].iter().map(|t| t.map(|i| i - first + offset)));
    }
    if points.is_empty() {
        return neck.len();
    }
    let eps = crate::clash::EPS * c.body_length;
    let tolerance = 0.5 * crate::quality::PARTS_TOLERANCE * c.body_length;
    // The head's vertices with the first `k` neck joints bent by `angle`: each
    // carrier's map is its joint's chain of turns (`bent`'s, the deepest first).
    let head_at = |k: usize, angle: f32| -> Vec<Vec3> {
        let maps: Vec<glam::Affine3A> = carriers
            .iter()
            .map(|&j| {
                let mut a = glam::Affine3A::IDENTITY;
                let mut at = Some(j);
                while let Some(b) = at {
                    if neck[..k].contains(&b) {
                        let (o, q) = bend_turn(rest, b, angle);
                        a = glam::Affine3A::from_rotation_translation(q, o - q * o) * a;
                    }
                    at = c.skeleton.parents[b];
                }
                a
            })
            .collect();
        points.iter().zip(&carried).map(|(&p, &i)| maps[i].transform_point3(p)).collect()
    };
    // Whether the head (its vertices bent) clears the wing at a point of its beat (`pose`):
    // apart where no triangle's box of either meets the other's box.
    let meets = |lo: Vec3, hi: Vec3| wing.iter().any(|(_, (l, h))| l.cmple(hi).all() && h.cmpge(lo).all());
    let clears_at = |pose: &glam::Affine3A, verts: &[Vec3], (bl, bh): (Vec3, Vec3)| {
        // First the box of the head's box turned (it holds the turned head): most of the beat
        // keeps the wing well away from the head.
        let corners = (0..8)
            .map(|k| pose.transform_point3(Vec3::select(glam::BVec3::new(k & 1 != 0, k & 2 != 0, k & 4 != 0), bh, bl)));
        let (cl, ch) = corners.fold((Vec3::MAX, Vec3::MIN), |(l, h), p| (l.min(p), h.max(p)));
        if !meets(cl - eps, ch + eps) {
            return true;
        }
        let moved: Vec<Vec3> = verts.iter().map(|&p| pose.transform_point3(p)).collect();
        let (lo, hi) = moved.iter().fold((Vec3::MAX, Vec3::MIN), |(l, h), p| (l.min(*p), h.max(*p)));
        let (lo, hi) = (lo - eps, hi + eps);
        let near: Vec<[Vec3; 3]> =
            wing.iter().filter(|(_, (l, h))| l.cmple(hi).all() && h.cmpge(lo).all()).map(|(p, _)| *p).collect();
        if near.is_empty() {
            return true;
        }
        let near = crate::clash::Soup::new(near);
        let (wl, wh) = near.bound();
        let (wl, wh) = (wl - eps, wh + eps);
        let head: Vec<[Vec3; 3]> = tris
            .iter()
            .map(|t| t.map(|i| moved[i as usize]))
            .filter(|p| p[0].min(p[1]).min(p[2]).cmple(wh).all() && p[0].max(p[1]).max(p[2]).cmpge(wl).all())
            .collect();
        head.is_empty() || !crate::clash::crosses_beyond(&head, &near, &[], eps, tolerance)
    };
    let clears = |verts: &[Vec3]| {
        let bound = verts.iter().fold((Vec3::MAX, Vec3::MIN), |(l, h), p| (l.min(*p), h.max(*p)));
        poses.iter().all(|pose| clears_at(pose, verts, bound))
    };
    // The bend that brings the head towards the left wing (`x` grows): the other brings it
    // towards the right wing, which is the left's mirror as the bend is.
    let centre = points.iter().sum::<Vec3>() / points.len() as f32;
    let towards = if bent(c, rest, carriers[0], centre, MAX_BEND, |b| neck.contains(&b)).x >= centre.x {
        MAX_BEND
    } else {
        -MAX_BEND
    };
    // A bend may not bring the head into the wing where it clears it straight.
    let straight = std::cell::OnceCell::new();
    let keeps = |k: usize| clears(&head_at(k, towards)) || !*straight.get_or_init(|| clears(&points));
    (1..=neck.len()).rev().find(|&k| keeps(k)).unwrap_or(0)
}

/// The lowest body vertex in each of six slices along the body, then the body's two ends
/// (which a pitch or a bend lowers most); height 0 for an empty slice. With each, the index
/// of its vertex in the mesh (`None` for an empty slice).
fn belly_probes(c: &Creature) -> ([Vec3; 8], [Option<usize>; 8]) {
    let mut probes = [Vec3::new(0.0, f32::MAX, 0.0); 8];
    let mut vertices = [None; 8];
    if let Some(b) = c.body_part() {
        let verts = &c.mesh.positions[b.vertices.clone()];
        let (lo, hi) = verts.iter().fold((f32::MAX, f32::MIN), |(l, h), p| (l.min(p.z), h.max(p.z)));
        let (mut back, mut front) = (Vec3::new(0.0, 0.0, f32::MAX), Vec3::new(0.0, 0.0, f32::MIN));
        for (i, p) in verts.iter().enumerate() {
            let v = b.vertices.start + i;
            let k = (((p.z - lo) / (hi - lo).max(1e-6)) * 6.0) as usize;
            if p.y < probes[k.min(5)].y {
                (probes[k.min(5)], vertices[k.min(5)]) = (*p, Some(v));
            }
            if p.z < back.z {
                (back, vertices[6]) = (*p, Some(v));
            }
            if p.z > front.z {
                (front, vertices[7]) = (*p, Some(v));
            }
        }
        (probes[6], probes[7]) = (back, front);
    }
    for p in &mut probes {
        if p.y == f32::MAX {
            p.y = 0.0;
        }
    }
    (probes, vertices)
}

/// Point `p` (model space, at rest) carried by joint `j`, with each joint from `j` up to the
/// root that `bends` picks turned by `angle` about its own `y` axis at rest, the deepest
/// first: as the pass turns those joints' locals by a turn's bend.
fn bent(c: &Creature, rest: &[glam::Affine3A], j: usize, p: Vec3, angle: f32, bends: impl Fn(usize) -> bool) -> Vec3 {
    let mut q = p;
    let mut j = Some(j);
    while let Some(k) = j {
        if bends(k) {
            let (at, turn) = bend_turn(rest, k, angle);
            q = at + turn * (q - at);
        }
        j = c.skeleton.parents[k];
    }
    q
}

/// The bend of joint `j` by `angle` at rest: about its own `y` axis, through its origin (the
/// origin and the turn).
fn bend_turn(rest: &[glam::Affine3A], j: usize, angle: f32) -> (Vec3, Quat) {
    let axis = rest[j].transform_vector3(Vec3::Y).normalize_or(Vec3::Y);
    (Vec3::from(rest[j].translation), Quat::from_axis_angle(axis, angle))
}

/// Where the largest bend of a turn either way ([`MAX_BEND`] at each neck and tail joint)
/// carries each belly probe, as an offset along the ground: its vertex [`bent`] with its
/// strongest joint by the joints that bend.
fn belly_bends(
    c: &Creature,
    rest: &[glam::Affine3A],
    joints: &[JointRig],
    probes: &[Vec3; 8],
    vertices: &[Option<usize>; 8],
) -> [[Vec3; 2]; 8] {
    let mut bends = [[Vec3::ZERO; 2]; 8];
    for ((bend, &p), v) in bends.iter_mut().zip(probes).zip(vertices) {
        let Some(v) = *v else { continue };
        let (js, ws) = (c.mesh.joints[v], c.mesh.weights[v]);
        let strongest = usize::from(js[(0..js.len()).fold(0, |best, i| if ws[i] > ws[best] { i } else { best })]);
        for (side, angle) in [(0, MAX_BEND), (1, -MAX_BEND)] {
            bend[side] = (bent(c, rest, strongest, p, angle, |k| joints[k].moves.bend) - p).with_y(0.0);
        }
    }
    bends
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Genome, build};

    #[test]
    fn a_foot_kept_swing_under_its_hip_keeps_its_knee_above_it() {
        use crate::anim::ik;
        use crate::anim::legs::SWING_UNDER_HIP;
        let hip = Vec3::new(0.0, 1.0, 0.0);
        for share in [0.3f32, 0.5, 0.55, 0.6, 0.65, 0.7] {
            let (l1, l2) = (share, 1.0 - share);
            let under = swing_under(l1, l2);
            assert!(under >= SWING_UNDER_HIP - 1e-6, "{share}: {under}");
            for pole in [Vec3::Z, Vec3::NEG_Z, Vec3::X] {
                // Straight under the hip, as near as the bound allows: the knee is above the foot.
                let (knee, tip) = ik::solve_soft(hip, hip - Vec3::Y * under, l1, l2, pole, 0.97);
                assert!(knee.y > tip.y, "{share}: knee {knee} under its foot {tip}");
            }
            // Nearer than √(l1² − l2²), the knee is below it whichever way it bends.
            if l1 > l2 {
                let near = 0.95 * (l1 * l1 - l2 * l2).sqrt();
                let (knee, tip) = ik::solve_soft(hip, hip - Vec3::Y * near, l1, l2, Vec3::Z, 0.97);
                assert!(knee.y < tip.y, "{share}: the bound is not needed at {near}");
            }
        }
    }

    fn creature(kind: Kind, seed: u64) -> Creature {
        build(&Genome::sample(kind, seed))
    }

    /// The bend offsets match the skeleton posed with its neck and tail bent (each bending
    /// joint's local rotation turned about its `y`, as the runtime's pass does): the probe's
    /// vertex, carried by its strongest joint, lands where probe plus offset says.
    #[test]
    fn belly_bends_follow_the_bent_skeleton() {
        let most = MAX_BEND;
        let mut carried = 0;
        for seed in 0..40 {
            let c = creature(Kind::Walking, seed);
            let rig = &c.motion.rig;
            let sk = &c.skeleton;
            let rest = sk.rest_model();
            let (probes, vertices) = belly_probes(&c);
            assert_eq!(probes, rig.belly_probes);
            for (side, angle) in [(0, most), (1, -most)] {
                let mut local = sk.rest.clone();
                for (l, j) in local.iter_mut().zip(&rig.joints) {
                    if j.moves.bend {
                        l.rotation *= glam::Quat::from_rotation_y(angle);
                    }
                }
                let mut bent = vec![glam::Affine3A::IDENTITY; sk.len()];
                sk.model_from_local(&local, &mut bent);
                for k in 0..8 {
                    let Some(v) = vertices[k] else { continue };
                    let (js, ws) = (c.mesh.joints[v], c.mesh.weights[v]);
                    let j = usize::from(js[(0..4).fold(0, |b, i| if ws[i] > ws[b] { i } else { b })]);
                    let at = (bent[j] * rest[j].inverse()).transform_point3(probes[k]);
                    let want = (at - probes[k]).with_y(0.0);
                    let off = rig.belly_bends[k][side];
                    assert!(off.distance(want) < 1e-4 * c.body_length, "{seed} probe {k}: {off} against {want}");
                    carried += usize::from(off.length() > 1e-3 * c.body_length);
                }
            }
        }
        // Tails and necks carry some probes: the test compares real offsets.
        assert!(carried > 40, "{carried}");
    }

    #[test]
    fn chains_follow_the_skeleton() {
        for kind in [Kind::Walking, Kind::Flying, Kind::Swimming] {
            for seed in 0..20 {
                let c = creature(kind, seed);
                let r = &c.motion.rig;
                assert_eq!(r.joints.len(), c.skeleton.len());
                let rest = c.skeleton.rest_model();
                for leg in &r.legs {
                    // upper → lower → tip is a parent chain, and the lengths are the bones'.
                    assert_eq!(c.skeleton.parents[leg.lower], Some(leg.upper));
                    assert_eq!(c.skeleton.parents[leg.tip], Some(leg.lower));
                    let (h, k, t) =
                        (rest[leg.upper].translation, rest[leg.lower].translation, rest[leg.tip].translation);
                    assert!((Vec3::from(h - k).length() - leg.l1).abs() < 1e-4, "{kind:?} {seed}");
                    assert!((Vec3::from(k - t).length() - leg.l2).abs() < 1e-4, "{kind:?} {seed}");
                    for j in [leg.upper, leg.lower, leg.tip] {
                        assert_eq!(r.joints[j].mode, JointMode::Ik);
                    }
                }
                // Every foot state and beat is used once.
                let mut feet: Vec<usize> =
                    r.legs.iter().filter(|l| l.kind != LimbKind::HangingLeg).map(|l| l.foot).collect();
                feet.sort_unstable();
                assert_eq!(feet, (0..r.feet).collect::<Vec<_>>());
                let beats = r.legs.iter().filter(|l| l.kind == LimbKind::Leg).count();
                if !c.motion.gaits.is_empty() {
                    assert_eq!(beats, c.motion.gaits.rates.len());
                }
            }
        }
    }

    #[test]
    fn motions_by_kind() {
        for seed in 0..20 {
            let w = creature(Kind::Walking, seed);
            let r = &w.motion.rig;
            // Walkers bend only neck and tail joints, beyond the legs; none flaps.
            assert!(r.joints.iter().all(|j| j.moves.flap.is_none()));
            for (j, jr) in r.joints.iter().enumerate() {
                if jr.moves.bend {
                    let name = &w.skeleton.names[j];
                    assert!(name.starts_with("neck_") || name.starts_with("tail_"), "{name}");
                }
            }
            assert!(r.belly_clearance >= 0.0 && r.belly_clearance <= w.ride_height + 1e-4);
            let f = creature(Kind::Flying, seed);
            let flaps = f.motion.rig.joints.iter().filter(|j| j.moves.flap.is_some()).count();
            assert_eq!(flaps, f.limbs.iter().filter(|l| l.kind == LimbKind::Wing).count());
            let s = creature(Kind::Swimming, seed);
            let waves = s.motion.rig.joints.iter().filter(|j| j.moves.wave.is_some()).count();
            assert_eq!(waves, s.spine.len());
        }
    }
}
