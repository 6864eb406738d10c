//! The runtime: [`Animator`] advances a creature's root motion and writes its [`Pose`] on a
//! fixed time step, for any [`Ground`] and [`Control`] input. It allocates nothing per tick.

use glam::{Affine3A, Quat, Vec3};

use super::clock::Clock;
use super::damped;
use super::feet::{Foot, FootInput};
use super::fly::{self, FlyState};
use super::gait::{self, Beat, GaitName};
use super::ik;
use super::swim::{self, SwimState};
use crate::creature::{Creature, LimbKind};
use crate::ground::Ground;
use crate::rig::Transform;

/// The default fixed time step: 60 Hz.
pub const DEFAULT_STEP: f32 = 1.0 / 60.0;

/// Breaths per second of a standing walker (also its arms' idle sway).
pub const BREATH_HZ: f32 = 0.35;

/// The most a leg or arm joint turns in one tick, radians (28°): a chain that would turn
/// faster lags its target for a tick.
pub const MAX_TICK_TURN: f32 = 28.0 * std::f32::consts::PI / 180.0;

/// The most a swinging leg's knee turns out to the side to keep above its foot, radians (45°).
const KNEE_TURN: f32 = std::f32::consts::FRAC_PI_4;
/// The most that turn changes in a tick, radians (14°).
const KNEE_TICK: f32 = 0.25;

/// What the creature is asked to do: the only input.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Control {
    /// Forward speed in metres per second (negative is treated as 0).
    pub forward: f32,
    /// Turn rate in radians per second, positive to the left (counter-clockwise from above).
    pub turn: f32,
}

/// Joint transforms of one moment: local (parent-relative) and world (model space of the
/// scene, root motion included). Kept by the caller and rewritten in place.
#[derive(Clone, Debug, PartialEq)]
pub struct Pose {
    /// Parent-relative transforms, as glTF nodes or Bevy `Transform`s take them.
    pub local: Vec<Transform>,
    /// World transforms.
    pub world: Vec<Affine3A>,
}

impl Pose {
    /// The creature's rest pose, at the origin.
    #[must_use]
    pub fn rest(c: &Creature) -> Pose {
        Pose { local: c.skeleton.rest.clone(), world: c.skeleton.rest_model() }
    }

    /// Skinning matrices (`world × inverse bind`) into `out`, which must be as long as the
    /// skeleton; `inverse_binds` from [`Creature::inverse_binds`].
    ///
    /// # Panics
    /// If the lengths differ.
    pub fn skinning(&self, inverse_binds: &[Affine3A], out: &mut [Affine3A]) {
        assert!(inverse_binds.len() == self.world.len() && out.len() == self.world.len(), "skeleton length differs");
        for ((o, w), ib) in out.iter_mut().zip(&self.world).zip(inverse_binds) {
            *o = *w * *ib;
        }
    }
}

impl Creature {
    /// Inverse bind matrices: the inverse of each joint's rest transform in model space.
    #[must_use]
    pub fn inverse_binds(&self) -> Vec<Affine3A> {
        self.skeleton.rest_model().iter().map(|m| m.inverse()).collect()
    }
}

/// How a joint's rotation is set each tick.
#[derive(Clone, Copy, Debug)]
enum Mode {
    Rigid,
    /// Follows its parent with lag: `tau` seconds, at most `max_lag` radians behind.
    Damped {
        tau: f32,
        max_lag: f32,
    },
    /// Set by IK after the forward pass (legs, arms): skipped there.
    Ik,
}

/// No parent: the root.
const NO_PARENT: u32 = u32::MAX;

/// Which of a tick's procedural motions move a joint, on top of its rest pose.
#[derive(Clone, Copy, Debug, Default)]
struct Moves {
    /// Place along the spine, front to back, for a slithering walker's travelling wave or a
    /// swimmer's body wave.
    wave: Option<u16>,
    /// A wing root (or a swimmer's pectoral fin root, which sculls): sweeps about `y` and
    /// flaps about `z`, this sign (left `1`, right `-1`).
    flap: Option<f32>,
    /// Neck or tail: bends towards a turn.
    bend: bool,
}

/// One joint's constants and state, side by side so that a tick walks one array.
#[derive(Clone, Copy, Debug)]
struct Joint {
    rest: Transform,
    /// Scratch: world rotation this tick (transforms are rigid, so this saves decomposing
    /// matrices).
    rot: Quat,
    /// Damped joints: the lagging world rotation, and its follow factor for the current step.
    damp: Quat,
    damp_factor: f32,
    parent: u32,
    mode: Mode,
    moves: Moves,
}

#[derive(Clone, Copy, Debug)]
struct LegRig {
    kind: LimbKind,
    upper: usize,
    lower: usize,
    tip: usize,
    parent: usize,
    l1: f32,
    l2: f32,
    pole: Vec3,
    /// Unit directions of the upper and lower bones in their own joints' frames.
    dir_upper: Vec3,
    dir_lower: Vec3,
    /// Rest position of the tip joint, model space (ground at 0).
    rest_tip: Vec3,
    /// Rest position of the hip (or shoulder), model space.
    rest_hip: Vec3,
    step: f32,
    lift: f32,
    /// Index of its foot state, for legs and arms.
    foot: usize,
    /// Legs: index of its beat in the gait; arms: 0 (left) or 1 (right).
    beat: usize,
    /// Legs: cycles per gait cycle.
    rate: f32,
}

/// One limb's rig and state.
#[derive(Clone, Copy, Debug)]
struct Leg {
    rig: LegRig,
    /// Rest point on the previous tick, for its velocity.
    rest_prev: Vec3,
    /// Scratch: rest point this tick.
    rest_now: Vec3,
    /// Hanging legs: the damped foot target (world).
    hang: Vec3,
    /// The chain's local rotations on the previous tick (none after a reset).
    last: Option<[Quat; 3]>,
    /// The knee's turn out of its plane on the previous tick (see [`ik::knee_above`]).
    knee_turn: f32,
}

/// Per-creature runtime state: root motion, foot plants and steps, damped-chain state.
///
/// Its state lives in three arrays (joints, limbs, feet), so that a tick of many creatures
/// reads few separate blocks of memory.
///
/// # Where the ground has no answer
///
/// Where the [`Ground`] misses (a hole, past the edge of a finite world) or answers a height
/// that is not finite, the animator keeps the last ground height it knows: the body's ground
/// height ([`Animator::ground_height`]) stands in for the missing one. So planted feet stay
/// planted where they are; a foot that steps onto such a spot lands at the body's last ground
/// height (plus its rest height); the body keeps its height where every foot's rest point
/// misses (and follows the feet that still have ground where only some miss); a flyer or
/// swimmer over no ground keeps its height. [`Animator::reset`] over no ground keeps the
/// height the animator had (0 for a new one). The pose stays finite for finite controls.
#[derive(Clone, Debug)]
pub struct Animator {
    /// The fixed time step in seconds.
    pub step: f32,
    /// Real time not yet simulated, in ticks.
    accumulator: f64,
    /// Smoothing factors for the current step, recomputed when `step` changes:
    /// speed, turn, body height, hanging feet, hip roll, lowering the body, gait frequency.
    factors: (f32, [f32; 7]),
    ticks: u64,
    /// Root position on the ground plane (its `y` follows the ground).
    pub position: Vec3,
    /// Heading: rotation about `+y`, 0 facing `+z`.
    pub yaw: f32,
    body_y: f32,
    speed: f32,
    turn: f32,
    roll: f32,
    /// How far the body is lowered so that planted legs keep within reach.
    drop: f32,
    joints: Vec<Joint>,
    legs: Vec<Leg>,
    feet: Vec<Foot>,
    /// The gait clock: phase, gait, blended beats, frequency.
    clock: Clock,
    /// Body pitch of hopping.
    pitch: f32,
    /// Body pitch following the ground's slope under the feet.
    slope_pitch: f32,
    /// The period of the slowest of the last tick's rhythms, seconds.
    period: f32,
    spine0: usize,
    /// The lowest body vertex in each of six slices along the body and its two ends, at rest
    /// (model space):
    /// the ground is checked under them so bumps do not pierce the belly.
    belly_probes: [Vec3; 8],
    /// The lowest of `belly_probes`' heights (at least 0): the body never drops by more than
    /// 30% of it.
    belly_clearance: f32,
    /// A walker with no legs slithers: a wave of side-to-side bends runs down its spine.
    slither: bool,
    kind: crate::Kind,
    body_length: f32,
    top_speed: f32,
    /// A swimmer's body wave, fast start, C bend and bank.
    swim: SwimState,
    /// Scratch: each spine bone's local yaw from the body wave this tick.
    swim_angles: Vec<f32>,
    /// A flyer's wingbeat phase, bank and pitch.
    fly: FlyState,
}

/// The ground's height under `(x, z)`, or `fallback` where it has none: a miss, or a height
/// that is not finite (also from a [`Ground::height_or`] of the ground's own).
#[inline]
fn height<G: Ground + ?Sized>(ground: &G, x: f32, z: f32, fallback: f32) -> f32 {
    let y = ground.height_or(x, z, fallback);
    if y.is_finite() { y } else { fallback }
}

fn yaw_dir(yaw: f32) -> Vec3 {
    Vec3::new(yaw.sin(), 0.0, yaw.cos())
}

impl Animator {
    /// A new animator for `c`, standing at the origin facing `+z` on `ground`.
    #[must_use]
    pub fn new<G: Ground + ?Sized>(c: &Creature, ground: &G) -> Animator {
        let sk = &c.skeleton;
        let n = sk.len();
        let find = |name: &str| sk.find(name);
        let spine0 = find("spine_00").unwrap_or(0);
        let names_with = |p: &str| -> Vec<usize> { (0..n).filter(|&i| sk.names[i].starts_with(p)).collect() };
        // Turns bend the neck and tail; for walkers only beyond the legs, so that hips stay
        // put over planted feet.
        let legs_on: Vec<usize> = c.limbs.iter().filter(|l| l.kind == LimbKind::Leg).map(|l| l.spine_index).collect();
        let (front_leg, back_leg) = (legs_on.iter().copied().min(), legs_on.iter().copied().max());
        let spine_index = |j: usize| c.spine.iter().position(|&s| s == j);
        let neck: Vec<usize> = names_with("neck_")
            .into_iter()
            .filter(|&j| front_leg.is_none_or(|f| spine_index(j).is_some_and(|k| k < f)))
            .collect();
        let tail: Vec<usize> = names_with("tail_")
            .into_iter()
            .filter(|&j| back_leg.is_none_or(|b| spine_index(j).is_some_and(|k| k > b)))
            .collect();
        let rest = sk.rest_model();
        let pos = |j: usize| Vec3::from(rest[j].translation);

        let mut joints: Vec<Joint> = (0..n)
            .map(|i| Joint {
                rest: sk.rest[i],
                rot: Quat::IDENTITY,
                damp: Quat::IDENTITY,
                damp_factor: 0.0,
                parent: sk.parents[i].map_or(NO_PARENT, |p| u32::try_from(p).expect("skeletons are small")),
                mode: Mode::Rigid,
                moves: Moves::default(),
            })
            .collect();
        let damp_joint = |j: usize, tau: f32, max_lag: f32, joints: &mut Vec<Joint>| {
            joints[j].mode = Mode::Damped { tau, max_lag };
        };
        match c.kind() {
            crate::Kind::Flying => {
                // Damped transforms on every other bone from the middle to the tail tip.
                for (k, &j) in tail.iter().enumerate() {
                    if k % 2 == 1 || k + 1 == tail.len() {
                        damp_joint(j, 0.12, 0.5, &mut joints);
                    }
                }
            }
            crate::Kind::Swimming => {
                // The body wave sets every spine bone directly; fins lag through damped bones.
                for (k, &j) in c.spine.iter().enumerate() {
                    joints[j].moves.wave = Some(u16::try_from(k).expect("spines are short"));
                }
                for l in c.limbs.iter().filter(|l| l.kind == LimbKind::PectoralFin) {
                    joints[l.joints[0]].moves.flap = Some(if l.side == Some(crate::Side::Right) { -1.0 } else { 1.0 });
                }
            }
            crate::Kind::Walking => {}
        }
        let mut legs = Vec::new();
        let mut feet = Vec::new();
        let mut hang = Vec::new();
        let mut beat = 0;
        for l in &c.limbs {
            match l.kind {
                LimbKind::Leg | LimbKind::Arm | LimbKind::HangingLeg => {
                    let left = l.side == Some(crate::Side::Left);
                    let foot = match l.kind {
                        LimbKind::HangingLeg => {
                            hang.push(pos(l.joints[2]));
                            hang.len() - 1
                        }
                        _ => {
                            feet.push(Foot::planted_at(pos(l.joints[2])));
                            feet.len() - 1
                        }
                    };
                    let (my_beat, rate) = if l.kind == LimbKind::Leg {
                        beat += 1;
                        (beat - 1, c.motion.gaits.rates.get(beat - 1).map_or(1.0, |&r| f32::from(r)))
                    } else {
                        (usize::from(!left), 1.0)
                    };
                    // Feet lift at most 0.3 of the hip's height, so a knee never folds under
                    // its foot.
                    let hip_y = pos(l.joints[0]).y;
                    let lift = (c.motion.lift * l.length()).min(0.3 * hip_y);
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
                    });
                }
                LimbKind::Wing => {
                    let sign = if l.side == Some(crate::Side::Right) { -1.0 } else { 1.0 };
                    joints[l.joints[0]].moves.flap = Some(sign);
                    // Flapping wings bend a little behind the stroke: a lag of a quarter radian
                    // of the beat (ω·τ = 0.25), so the tip keeps most of the stroke.
                    let tau = c.motion.fly.map_or(0.06, |f| 0.25 / (std::f32::consts::TAU * f.freq));
                    for &j in &l.joints[1..] {
                        damp_joint(j, tau, 0.5, &mut joints);
                    }
                }
                LimbKind::DorsalFin | LimbKind::PectoralFin | LimbKind::TailFin => {
                    for &j in &l.joints[1..] {
                        damp_joint(j, 0.07, 0.6, &mut joints);
                    }
                }
            }
        }
        for leg in &legs {
            joints[leg.upper].mode = Mode::Ik;
            joints[leg.lower].mode = Mode::Ik;
            joints[leg.tip].mode = Mode::Ik;
        }
        let slither = c.kind() == crate::Kind::Walking && !c.limbs.iter().any(|l| l.kind == LimbKind::Leg);
        if slither {
            for (i, &j) in c.spine.iter().enumerate() {
                joints[j].moves.wave = Some(u16::try_from(i).expect("spines are short"));
            }
        }
        for &j in neck.iter().chain(&tail) {
            joints[j].moves.bend = true;
        }
        // Six slices' lowest points, then the body's two ends (which a pitch or a bend
        // lowers most).
        let mut belly_probes = [Vec3::new(0.0, f32::MAX, 0.0); 8];
        if let Some(b) = c.part("body") {
            let verts = &c.mesh.positions[b.vertices.clone()];
            let (lo, hi) = verts.iter().fold((f32::MAX, f32::MIN), |(l, h), p| (l.min(p.z), h.max(p.z)));
            let (mut back, mut front) = (Vec3::new(0.0, 0.0, f32::MAX), Vec3::new(0.0, 0.0, f32::MIN));
            for p in verts {
                let k = (((p.z - lo) / (hi - lo).max(1e-6)) * 6.0) as usize;
                let slot = &mut belly_probes[k.min(5)];
                if p.y < slot.y {
                    *slot = *p;
                }
                if p.z < back.z {
                    back = *p;
                }
                if p.z > front.z {
                    front = *p;
                }
            }
            (belly_probes[6], belly_probes[7]) = (back, front);
        }
        for p in &mut belly_probes {
            if p.y == f32::MAX {
                p.y = 0.0;
            }
        }
        let legs = legs
            .into_iter()
            .map(|rig| Leg {
                rig,
                rest_prev: Vec3::ZERO,
                rest_now: Vec3::ZERO,
                hang: if rig.kind == LimbKind::HangingLeg { hang[rig.foot] } else { Vec3::ZERO },
                last: None,
                knee_turn: 0.0,
            })
            .collect();
        let body_y = height(ground, 0.0, 0.0, 0.0);

        let mut a = Animator {
            step: DEFAULT_STEP,
            accumulator: 0.0,
            factors: (0.0, [0.0; 7]),
            ticks: 0,
            position: Vec3::ZERO,
            yaw: 0.0,
            body_y,
            speed: 0.0,
            turn: 0.0,
            roll: 0.0,
            drop: 0.0,
            joints,
            legs,
            feet,
            clock: Clock::new(&c.motion.gaits),
            pitch: 0.0,
            slope_pitch: 0.0,
            period: 1.0 / BREATH_HZ,
            spine0,
            belly_probes,
            belly_clearance: belly_probes.iter().map(|p| p.y).fold(f32::MAX, f32::min).max(0.0),
            slither,
            kind: c.kind(),
            body_length: c.body_length,
            top_speed: c.speed.max(1e-3),
            swim: SwimState::default(),
            swim_angles: vec![0.0; c.motion.swim.as_ref().map_or(0, |r| r.segments.len())],
            fly: FlyState::default(),
        };
        a.reset(c, ground);
        a
    }

    /// Puts the creature back at rest at its current position and heading, feet planted.
    pub fn reset<G: Ground + ?Sized>(&mut self, c: &Creature, ground: &G) {
        let rot = Quat::from_rotation_y(self.yaw);
        self.body_y =
            height(ground, self.position.x, self.position.z, if self.body_y.is_finite() { self.body_y } else { 0.0 });
        for k in 0..self.legs.len() {
            let rig = self.legs[k].rig;
            let p = self.rest_target(&rig, rot, ground);
            let leg = &mut self.legs[k];
            leg.rest_prev = p;
            leg.last = None;
            leg.knee_turn = 0.0;
            match rig.kind {
                LimbKind::HangingLeg => leg.hang = p,
                _ => self.feet[rig.foot] = Foot::planted_at(p),
            }
        }
        // Damped bones start at their rest world rotation.
        let rest = c.skeleton.rest_model();
        for (j, joint) in self.joints.iter_mut().enumerate() {
            if let Mode::Damped { .. } = joint.mode {
                let (_, r, _) = rest[j].to_scale_rotation_translation();
                joint.damp = rot * r;
            }
        }
        self.speed = 0.0;
        self.turn = 0.0;
        self.roll = 0.0;
        self.drop = 0.0;
        self.pitch = 0.0;
        self.slope_pitch = 0.0;
        self.swim = SwimState::default();
        self.fly = FlyState::default();
        self.clock.reset(&c.motion.gaits);
    }

    /// The current gait's name (`None` for creatures without legs).
    #[must_use]
    pub fn gait_name(&self, c: &Creature) -> Option<GaitName> {
        c.motion.gaits.gaits.get(self.clock.gait).map(|g| g.name)
    }

    /// The Froude number `v² / (g·h)` of the current speed (`h` the mean hip height), as of the
    /// last tick; 0 for creatures without legs.
    #[must_use]
    pub fn froude(&self) -> f32 {
        self.clock.froude
    }

    /// The period of the motion as of the last tick, seconds: under a steady control the
    /// pose repeats after it (once smoothing and damping have settled). A gait cycle for a
    /// moving walker, a breath for a standing one, a wing beat (thirteen for a hovering
    /// buzzer), a swimming stroke. Baked clips are whole periods.
    #[must_use]
    pub fn loop_period(&self) -> f32 {
        self.period
    }

    /// Whether the feet are still blending from one gait (or duty factor jump) into the next.
    #[must_use]
    pub fn blending(&self) -> bool {
        self.clock.blending()
    }

    /// Gait cycles per second, as of the last tick.
    #[must_use]
    pub fn frequency(&self) -> f32 {
        self.clock.frequency
    }

    /// The gait clock's phase in `[0, 1)`.
    #[must_use]
    pub fn clock(&self) -> f32 {
        self.clock.phase
    }

    /// The beats (per leg foot: touch-down phase and duty factor) the feet follow now,
    /// blends included.
    #[must_use]
    pub fn beats(&self) -> &[Beat] {
        self.clock.beats()
    }

    /// Fixed ticks run so far.
    #[must_use]
    pub fn ticks(&self) -> u64 {
        self.ticks
    }

    /// Simulated time so far, seconds.
    #[must_use]
    pub fn time(&self) -> f64 {
        self.ticks as f64 * f64::from(self.step)
    }

    /// Advances by `dt` seconds of real time: runs as many fixed ticks as fit (an
    /// accumulator), so the motion is the same at any frame rate. Returns the ticks run.
    pub fn advance<G: Ground + ?Sized>(
        &mut self,
        c: &Creature,
        ground: &G,
        control: Control,
        dt: f32,
        pose: &mut Pose,
    ) -> u32 {
        // Counted in ticks, with a tolerance of a ten-thousandth of a tick, so that 1/30 s is
        // exactly two ticks of 1/60 s whatever the rounding of either.
        self.accumulator += f64::from(dt.max(0.0)) / f64::from(self.step);
        let mut n = 0;
        while self.accumulator >= 1.0 - 1e-4 {
            self.accumulator -= 1.0;
            self.tick(c, ground, control, pose);
            n += 1;
        }
        n
    }

    fn rest_target<G: Ground + ?Sized>(&self, leg: &LegRig, rot: Quat, ground: &G) -> Vec3 {
        let base = self.position.with_y(0.0) + rot * leg.rest_tip.with_y(0.0);
        match leg.kind {
            LimbKind::Leg => {
                let g = height(ground, base.x, base.z, self.body_y);
                base.with_y(g + leg.rest_tip.y)
            }
            _ => base.with_y(self.body_y + leg.rest_tip.y),
        }
    }

    /// One fixed step of `self.step` seconds; writes the pose.
    ///
    /// # Panics
    /// If `pose` was not made for this creature.
    pub fn tick<G: Ground + ?Sized>(&mut self, c: &Creature, ground: &G, control: Control, pose: &mut Pose) {
        let h = self.step;
        let n = self.joints.len();
        debug_assert_eq!(c.skeleton.len(), n, "animator made for another creature");
        assert!(pose.local.len() == n && pose.world.len() == n, "pose made for another creature");
        self.ticks += 1;
        let t = self.time() as f32;
        let len = self.body_length;

        // Root motion, with the control smoothed so starts and stops ease in.
        let want = control.forward.max(0.0);
        if self.factors.0 != h {
            self.factors = (h, [0.25, 0.2, 0.08, 0.15, 0.1, 0.03, 0.15].map(|tau| damped::follow_factor(h, tau)));
            for j in &mut self.joints {
                if let Mode::Damped { tau, .. } = j.mode {
                    j.damp_factor = damped::follow_factor(h, tau);
                }
            }
        }
        let [f_speed, f_turn, f_body, f_hang, f_roll, f_drop_down, f_freq] = self.factors.1;
        self.speed += (want - self.speed) * f_speed;
        self.turn += (control.turn - self.turn) * f_turn;
        self.yaw += self.turn * h;
        let dir = yaw_dir(self.yaw);
        self.position += dir * (self.speed * h);
        let rot = Quat::from_rotation_y(self.yaw);
        let pace = (self.speed / self.top_speed).min(2.0);

        // Body height follows the ground: under the feet for walkers, under the body otherwise.
        // Rest points of the feet (one ground query each, reused below).
        let base = self.position.with_y(0.0);
        let mut sum = 0.0;
        let mut k = 0.0f32;
        // A line fitted through the ground under the feet along the body (z, height): the
        // body pitches to follow it.
        let (mut sz, mut szz, mut sg, mut szg) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
        for leg in &mut self.legs {
            let b = base + rot * leg.rig.rest_tip.with_y(0.0);
            leg.rest_now = if leg.rig.kind == LimbKind::Leg {
                let g = height(ground, b.x, b.z, self.body_y);
                sum += g;
                k += 1.0;
                let z = leg.rig.rest_tip.z;
                (sz, szz, sg, szg) = (sz + z, szz + z * z, sg + g, szg + z * g);
                b.with_y(g + leg.rig.rest_tip.y)
            } else {
                b
            };
        }
        let var = szz - sz * sz / k.max(1.0);
        let slope =
            if k > 0.0 && var > 1e-4 * self.body_length * self.body_length { (szg - sz * sg / k) / var } else { 0.0 };
        // Half the ground's pitch, at most 15°: hips follow a slope part of the way.
        let want_pitch = -(0.5 * slope.atan()).clamp(-0.26, 0.26);
        self.slope_pitch += (want_pitch - self.slope_pitch) * f_body;
        let mut bump = f32::MIN;
        let ground_y = if self.kind == crate::Kind::Walking && k > 0.0 {
            let feet = sum / k;
            // Never let a bump bring the belly closer to the ground than 35% of its rest
            // clearance, with the body pitched as it is (a pitched body lowers one end), so
            // that with the hip roll and the body lowered to reach it keeps 30%.
            let pitch = Quat::from_rotation_x(self.slope_pitch);
            for p in self.belly_probes {
                let q = pitch * p;
                let b = base + rot * q.with_y(0.0);
                bump = bump.max(height(ground, b.x, b.z, feet) - q.y + 0.35 * p.y);
            }
            feet.max(bump)
        } else {
            height(ground, self.position.x, self.position.z, self.body_y)
        };
        // Smoothed, but never lagging below a bump's floor.
        self.body_y += (ground_y - self.body_y) * f_body;
        self.body_y = self.body_y.max(bump);

        // The gait clock: the Froude number picks the gait, a change blends phases and duties
        // over two cycles, and speed sets the frequency.
        let gaits = &c.motion.gaits;
        self.clock.advance(gaits, self.speed, self.turn, h, f_freq);
        let hopping = self.gait_name(c) == Some(GaitName::Hop);
        // No swing much shorter than the gait's shortest, blends and speed changes included
        // (15% over it, so that a swing of exactly the shortest, cut into whole ticks, lands
        // on time).
        let max_rate = 1.15 / gaits.shortest_swing().max(1e-3);

        // This tick's procedural motions, applied to each joint's rest pose below.
        let (mut breath, mut wave, mut flap, mut bob) = (0.0, None, None, 0.0);
        // Flyers' wing sweep (swimmers' pectoral feathering), swimmers' head offset, and both
        // kinds' bank and pitch of the body.
        let (mut sweep, mut head_offset, mut bank, mut body_pitch) = (0.0, 0.0, 0.0, 0.0);
        let mut period: f32;
        match self.kind {
            crate::Kind::Walking => {
                // Breathing: a slow bob of the body, larger for larger creatures, while it
                // stands (it fades out as it starts to walk, so walking is periodic in its gait).
                let still = (1.0 - 4.0 * pace).clamp(0.0, 1.0);
                breath = still * 0.006 * len * (std::f32::consts::TAU * BREATH_HZ * t).sin();
                period = if pace <= 0.0 || self.clock.frequency <= 0.0 {
                    1.0 / BREATH_HZ
                } else {
                    1.0 / self.clock.frequency
                };
                if hopping {
                    // The body rises over each hop.
                    bob = self.pitch.abs() * 0.5 * len;
                }
                if self.slither {
                    // Lateral undulation: a travelling wave, faster and wider with speed (twice
                    // the breath at rest, so idling loops on one breath).
                    let freq = 2.0 * BREATH_HZ + 1.3 * pace;
                    period = if still > 0.0 { 1.0 / BREATH_HZ } else { 1.0 / freq };
                    let amp = 0.05 + 0.2 * pace.min(1.0);
                    wave = Some((freq, amp));
                }
            }
            crate::Kind::Flying => {
                period = 1.0;
                if let Some(rig) = &c.motion.fly {
                    let o = fly::tick(rig, &mut self.fly, self.speed, self.turn, self.body_y, h);
                    (flap, sweep, bob, bank, body_pitch, period) =
                        (Some(o.flap), o.sweep, o.bob, o.bank, o.pitch, o.period);
                }
            }
            crate::Kind::Swimming => {
                period = 1.0;
                if let Some(rig) = &c.motion.swim {
                    let o = swim::tick(rig, &mut self.swim, self.speed, want, self.turn, h, &mut self.swim_angles);
                    (head_offset, flap, sweep, bank, body_pitch, period) =
                        (o.head_offset, Some(o.scull.0), o.scull.1, o.bank, o.pitch, o.period);
                }
            }
        }
        self.period = period;
        // Turning bends neck and tail towards the turn, more for longer spines (a swimmer's
        // whole spine bends into a C with its body wave).
        let bend = self.turn.clamp(-1.5, 1.5) * 0.07;
        let q_bend = (bend != 0.0).then(|| Quat::from_rotation_y(bend));
        // Lower the body where a planted foot would otherwise pull its leg past 96% of its
        // length (a long stance, a foot in a dip), at most a quarter of the hip's height.
        let mut drop = 0.0f32;
        for leg in &self.legs {
            if leg.rig.kind != LimbKind::Leg {
                continue;
            }
            let f = self.feet[leg.rig.foot];
            let foot = if f.stepping { f.target } else { f.planted };
            let hip = Vec3::new(self.position.x, self.body_y, self.position.z) + rot * leg.rig.rest_hip;
            let reach = 0.96 * (leg.rig.l1 + leg.rig.l2);
            let flat2 = (hip - foot).with_y(0.0).length_squared();
            let up = (reach * reach - flat2).max(0.0).sqrt();
            let weight = if f.stepping { f.progress * f.progress } else { 1.0 };
            drop = drop.max(weight * (hip.y - foot.y - up).clamp(0.0, 0.25 * leg.rig.rest_hip.y));
        }
        // Never more than 30% of the belly's clearance.
        drop = drop.min(0.3 * self.belly_clearance);
        // Nor below the belly's floor over bumps (30% of its rest clearance).
        drop = drop.min((self.body_y - bump).max(0.0));
        let f_drop = if drop > self.drop { f_drop_down } else { f_hang };
        self.drop += (drop - self.drop) * f_drop;
        self.drop = self.drop.min((self.body_y - bump).max(0.0));
        // A swimmer's head sways with the body wave: the whole chain hangs from it, so the root
        // carries the sway (periodic, so root motion stays on its path on average).
        let mut translation = Vec3::new(self.position.x, self.body_y + bob - self.drop, self.position.z);
        if self.kind == crate::Kind::Swimming {
            translation += rot * Vec3::new(head_offset, 0.0, 0.0);
        }
        let root = Transform {
            translation,
            rotation: if self.kind == crate::Kind::Walking || (bank == 0.0 && body_pitch == 0.0) {
                rot * Quat::from_rotation_x(self.slope_pitch)
            } else {
                // Flyers and swimmers bank about their heading and pitch with climb.
                rot * Quat::from_rotation_z(bank) * Quat::from_rotation_x(self.slope_pitch + body_pitch)
            },
        };

        // One pass over the joints, parents first: each joint's local transform is its rest
        // pose moved by this tick's motions, then composed with its parent's; damped bones
        // follow their parents with lag.
        for i in 0..n {
            let j = self.joints[i];
            let mut local = j.rest;
            if i == self.spine0 {
                match self.kind {
                    crate::Kind::Walking => {
                        local.translation.y += breath;
                        local.rotation *= Quat::from_rotation_z(self.roll) * Quat::from_rotation_x(self.pitch);
                    }
                    crate::Kind::Flying | crate::Kind::Swimming => {}
                }
            }
            if let Some(w) = j.moves.wave {
                let yaw = match wave {
                    Some((freq, amp)) => {
                        let phase = std::f32::consts::TAU * freq * t - 0.9 * f32::from(w);
                        amp * phase.sin()
                    }
                    // A swimmer's body wave.
                    None => self.swim_angles.get(usize::from(w)).copied().unwrap_or(0.0),
                };
                local.rotation *= Quat::from_rotation_y(yaw);
            }
            if let (Some(flap), Some(sign)) = (flap, j.moves.flap) {
                // Sweep forward (about `y`), then flap up (about `z`).
                if sweep != 0.0 {
                    local.rotation *= Quat::from_rotation_y(-sign * sweep);
                }
                local.rotation *= Quat::from_rotation_z(sign * flap);
            }
            if let (Some(q), true) = (q_bend, j.moves.bend) {
                local.rotation *= q;
            }
            if i == 0 {
                local = root;
            }
            let parent = (j.parent != NO_PARENT).then_some(j.parent as usize);
            if let (Mode::Damped { max_lag, .. }, Some(p)) = (j.mode, parent) {
                let prot = self.joints[p].rot;
                let target = prot * local.rotation;
                let s = damped::follow_by(j.damp, target, j.damp_factor, max_lag);
                self.joints[i].damp = s;
                local.rotation = (prot.inverse() * s).normalize();
            }
            pose.local[i] = local;
            if matches!(j.mode, Mode::Ik) {
                continue;
            }
            // Rigid transforms compose as rotation and translation; one matrix per joint.
            let (r, t) = match parent {
                Some(p) => (self.joints[p].rot * local.rotation, pose.world[p].transform_point3(local.translation)),
                None => (local.rotation, local.translation),
            };
            self.joints[i].rot = r;
            pose.world[i] = Affine3A::from_rotation_translation(r, t);
        }

        // Feet: step, then solve each chain.
        let mut flight = 0.0f32;
        let mut roll_sum = 0.0;
        let mut roll_n = 0.0;
        for k in 0..self.legs.len() {
            let Leg { rig: leg, rest_now, rest_prev, .. } = self.legs[k];
            let hip = pose.world[leg.parent].transform_point3(pose.local[leg.upper].translation);
            let mut rest = rest_now;
            if leg.kind != LimbKind::Leg {
                rest.y = self.body_y + leg.rest_tip.y;
            }
            self.legs[k].rest_prev = rest;
            let target = match leg.kind {
                LimbKind::HangingLeg => {
                    // The damped foot rides along with the body (a flyer cruises at tens of
                    // body lengths a second) and lags only the body's bob and turns.
                    let p = self.legs[k].hang + (rest - rest_prev);
                    let next = p + (rest - p) * f_hang;
                    self.legs[k].hang = next;
                    next
                }
                LimbKind::Leg => {
                    let b = self.clock.beats()[leg.beat];
                    let phase = gait::foot_phase(b, leg.rate, self.clock.phase);
                    // Each foot goes by its own rest point's speed: turning on the spot moves
                    // the outer feet while the body stands.
                    let velocity = ((rest - rest_prev) / h).with_y(0.0);
                    let input = FootInput {
                        phase,
                        duty: b.duty,
                        rate: leg.rate * self.clock.frequency,
                        rest,
                        velocity,
                        moving: velocity.length() > 0.03 * self.top_speed,
                        settle: 0.1 * leg.step,
                        search: 0.3 * leg.step,
                        tip_y: leg.rest_tip.y,
                        max_rate,
                        dt: h,
                        stance_max: gaits.stance_max[leg.beat],
                        hip,
                        reach: 0.98 * (leg.l1 + leg.l2),
                    };
                    let body_y = self.body_y;
                    let mut f = self.feet[leg.foot];
                    f.update(&input, &mut |x, z| height(ground, x, z, body_y));
                    self.feet[leg.foot] = f;
                    let mut p = f.position(leg.lift);
                    if f.stepping {
                        // A swinging foot never dips into the ground (a step's edge).
                        p.y = p.y.max(height(ground, p.x, p.z, body_y) + leg.rest_tip.y);
                        if leg.beat == 0 {
                            flight = f.progress;
                        }
                    }
                    p
                }
                LimbKind::Arm => {
                    // Arms keep off the ground and swing with the gait clock, the two half a
                    // cycle apart, more the faster the creature goes; standing, they sway.
                    let side = if leg.beat == 0 { 0.0 } else { 0.5 };
                    let (s, co) = (std::f32::consts::TAU * (self.clock.phase + side)).sin_cos();
                    let amount = pace.min(1.0);
                    let mut p =
                        rest + rot * Vec3::new(0.0, 0.25 * leg.lift * amount * (1.0 - co), 0.3 * leg.step * amount * s);
                    p.y += (1.0 - amount) * 0.04 * leg.l1 * (std::f32::consts::TAU * BREATH_HZ * t + k as f32).sin();
                    self.feet[leg.foot] = Foot::planted_at(p);
                    p
                }
                _ => rest,
            };
            let pole = rot * leg.pole;
            let (mut knee, mut tip) = ik::solve_soft(hip, target, leg.l1, leg.l2, pole, 0.97);
            if leg.kind == LimbKind::Leg {
                // A swinging foot far ahead of a backward knee (or behind a forward one) would
                // lift above its knee: hold it lower, never below the ground.
                let mut t = target;
                let mut floor = None;
                for _ in 0..2 {
                    let under = tip.y - knee.y;
                    if under <= 0.0 {
                        break;
                    }
                    let floor =
                        *floor.get_or_insert_with(|| height(ground, target.x, target.z, self.body_y) + leg.rest_tip.y);
                    if t.y <= floor {
                        break;
                    }
                    t.y = (t.y - 1.5 * under).max(floor);
                    (knee, tip) = ik::solve_soft(hip, t, leg.l1, leg.l2, pole, 0.97);
                }
                // Where that is not enough (the foot held on the ground), a swinging leg's knee
                // turns out to the side (at most 45°, at most 14° more a tick, the same way
                // while it must) rather than under its foot.
                let f = self.feet[leg.foot];
                self.legs[k].knee_turn = if f.stepping {
                    // Fading out over the last quarter of the swing, so the knee is back in its
                    // plane when the foot lands.
                    let most = KNEE_TURN * (4.0 * (1.0 - f.progress)).min(1.0);
                    let prefer = self.legs[k].knee_turn;
                    let turns = ((prefer - KNEE_TICK).clamp(-most, most), (prefer + KNEE_TICK).clamp(-most, most));
                    let floor = tip.y + 0.01 * (leg.l1 + leg.l2);
                    let (turned, turn) = ik::knee_above(hip, knee, tip, floor, turns, prefer);
                    knee = turned;
                    turn
                } else {
                    0.0
                };
            }
            let last = self.legs[k].last;
            let now = self.aim(pose, leg, knee, tip, rot, last);
            self.legs[k].last = Some(now);
            if leg.kind == LimbKind::Leg {
                let sign = if leg.foot.is_multiple_of(2) { 1.0 } else { -1.0 };
                roll_sum += sign * (tip.y - rest.y);
                roll_n += 1.0;
            }
        }
        if roll_n > 0.0 {
            // Hip roll: the body dips towards the planted side, rises over a lifted foot.
            let width = self.body_length * 0.25;
            let want = (roll_sum / roll_n / width).atan().clamp(-0.2, 0.2) * 0.5;
            self.roll += (want - self.roll) * f_roll;
        }
        // Hopping pitches the body: nose up as it takes off, down as it lands.
        self.pitch = if hopping { -0.12 * (std::f32::consts::TAU * flight).sin() } else { 0.0 };
    }

    /// Rotates a two-bone chain so its knee and tip land where IK put them, and keeps the
    /// foot (or hand) level with the body's heading. With `last` (the chain's local rotations
    /// on the previous tick), no joint turns more than [`MAX_TICK_TURN`] from it: the chain
    /// lags its target by the rest for a tick (a landing near full stretch, where two-bone IK
    /// swings the knee fast). Returns the local rotations written.
    fn aim(
        &self,
        pose: &mut Pose,
        leg: LegRig,
        knee: Vec3,
        tip: Vec3,
        heading: Quat,
        last: Option<[Quat; 3]>,
    ) -> [Quat; 3] {
        // |dot| of unit quaternions is cos(angle / 2): compared first, so the usual tick
        // takes no arc cosine.
        let cos_half = (0.5 * MAX_TICK_TURN).cos();
        let limit = |i: usize, q: Quat| match last {
            Some(l) if l[i].dot(q).abs() < cos_half => {
                let a = l[i].angle_between(q);
                l[i].slerp(q, MAX_TICK_TURN / a).normalize()
            }
            _ => q,
        };
        // World rotations and positions are known here, so each joint's world matrix is built
        // directly rather than composed from its parent's (unit quaternions multiplied a few
        // times per tick, from rest each tick, need no renormalising).
        let parent = pose.world[leg.parent];
        let prot = self.joints[leg.parent].rot;
        let hip = parent.transform_point3(pose.local[leg.upper].translation);
        let w_upper_rest = prot * pose.local[leg.upper].rotation;
        // IK keeps bone lengths exactly, so dividing by them normalises.
        let d_rest = w_upper_rest * leg.dir_upper;
        let q_upper = Quat::from_rotation_arc(d_rest, (knee - hip) / leg.l1) * w_upper_rest;
        // Positions by forward kinematics from the (limited) local rotations, so the world
        // matrices always agree with the locals that clips and engines replay.
        let l_upper = limit(0, prot.inverse() * q_upper);
        let (q_upper, knee) = if last.is_some() {
            let q = prot * l_upper;
            (q, hip + q * pose.local[leg.lower].translation)
        } else {
            (q_upper, knee)
        };
        pose.local[leg.upper].rotation = l_upper;
        pose.world[leg.upper] = Affine3A::from_rotation_translation(q_upper, hip);

        let w_lower_rest = q_upper * pose.local[leg.lower].rotation;
        let d_rest = w_lower_rest * leg.dir_lower;
        let q_lower = Quat::from_rotation_arc(d_rest, (tip - knee).normalize_or(d_rest)) * w_lower_rest;
        let l_lower = limit(1, q_upper.inverse() * q_lower);
        let (q_lower, tip) = if last.is_some() {
            let q = q_upper * l_lower;
            (q, knee + q * pose.local[leg.tip].translation)
        } else {
            (q_lower, tip)
        };
        pose.local[leg.lower].rotation = l_lower;
        pose.world[leg.lower] = Affine3A::from_rotation_translation(q_lower, knee);

        let l_tip = limit(2, q_lower.inverse() * heading);
        pose.local[leg.tip].rotation = l_tip;
        pose.world[leg.tip] = Affine3A::from_rotation_translation(q_lower * l_tip, tip);
        [l_upper, l_lower, l_tip]
    }

    /// Height of the ground the body follows (under the feet for walkers, under the body
    /// otherwise), as of the last tick.
    #[must_use]
    pub fn ground_height(&self) -> f32 {
        self.body_y
    }

    /// Foot states of the walking limbs: one per [`LimbKind::Leg`] or [`LimbKind::Arm`] limb,
    /// in [`Creature::limbs`] order (world space). For debug drawing and game logic such as
    /// footstep sounds (a foot lands when `stepping` turns false).
    #[must_use]
    pub fn feet(&self) -> &[Foot] {
        &self.feet
    }

    /// Whether the foot of leg limb `limb` (an index into [`Creature::limbs`]) is in the air.
    #[must_use]
    pub fn foot_stepping(&self, c: &Creature, limb: usize) -> Option<bool> {
        let idx = c.limbs.iter().take(limb).filter(|l| matches!(l.kind, LimbKind::Leg | LimbKind::Arm)).count();
        matches!(c.limbs.get(limb)?.kind, LimbKind::Leg | LimbKind::Arm).then(|| self.feet[idx].stepping)
    }
}
