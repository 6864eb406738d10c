//! The runtime: [`Animator`] advances a creature's root motion and writes its [`Pose`] on a
//! fixed time step, for any [`Ground`] and [`Control`] input. It allocates nothing per tick.
//!
//! A tick runs in phases, each in its own module with its inputs and outputs spelled out, and
//! reads only the creature's [`crate::Motion`] data (its [`super::rig::MotionRig`], gaits and
//! wing or swimming rig) and the animator's own state: no genome, no joint names.
//!
//! 1. root motion and body height ([`super::root`]);
//! 2. the gait clock ([`super::clock`]), then the rhythm of the creature's kind: breathing,
//!    slithering or hopping for walkers, wing beats ([`super::fly`]), the body wave
//!    ([`super::swim`]);
//! 3. one local-to-world pass over the joints (`pass`);
//! 4. the limbs: feet stepping on the clock ([`super::feet`]), two-bone IK ([`super::ik`]) and
//!    aiming each chain (`legs`), then the hips' roll and a hop's pitch.

use glam::{Affine3A, Quat, Vec3};

use super::clock::Clock;
use super::damped;
use super::feet::Foot;
use super::fly::{self, FlyState};
use super::gait::{Beat, GaitName};
use super::legs::{self, Leg, LegsInput, height};
use super::pass::{self, Joint, Motions, SpineMotion};
use super::rig::{JointMode, LegRig, MotionRig};
use super::root::{self, Body, GroundInput, RootMotion};
use super::swim::{self, SwimState};
use crate::creature::{Creature, LimbKind};
use crate::ground::Ground;
use crate::rig::Transform;

/// The default fixed time step: 60 Hz.
pub const DEFAULT_STEP: f32 = 1.0 / 60.0;

/// Breaths per second of a standing walker (also its arms' idle sway).
pub const BREATH_HZ: f32 = 0.35;

/// The body's turn rate (radians a second) beyond which the neck and tail bend no further.
pub const MAX_BEND_TURN: f32 = 1.5;

/// How far each neck and tail joint turns about its own `y` axis per radian a second of the
/// body's turn rate, radians: they bend into the turn, at most
/// [`MAX_BEND`] (6°) a joint.
pub const BEND_PER_TURN: f32 = 0.07;

/// The most each neck and tail joint bends into a turn, radians: [`MAX_BEND_TURN`] times
/// [`BEND_PER_TURN`].
pub const MAX_BEND: f32 = MAX_BEND_TURN * BEND_PER_TURN;

/// The most a leg or arm joint turns in one tick, radians (28°): a chain that would turn
/// faster lags its target for a tick.
pub const MAX_TICK_TURN: f32 = 28.0 * std::f32::consts::PI / 180.0;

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

/// A pose's transforms borrowed for writing: what a tick writes into, whether they live in a
/// [`Pose`] or in a batch's arrays.
pub(crate) struct PoseMut<'a> {
    pub(crate) local: &'a mut [Transform],
    pub(crate) world: &'a mut [Affine3A],
}

impl Pose {
    /// Borrows both arrays for writing.
    pub(crate) fn as_mut(&mut self) -> PoseMut<'_> {
        PoseMut { local: &mut self.local, world: &mut self.world }
    }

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
    /// speed, turn, body height, hanging feet, hip roll, lowering the body, gait frequency,
    /// the head's look.
    factors: (f32, [f32; 8]),
    ticks: u64,
    /// Root position on the ground plane (its `y` follows the ground).
    pub position: Vec3,
    /// Heading: rotation about `+y`, 0 facing `+z`.
    pub yaw: f32,
    root: RootMotion,
    body: Body,
    roll: f32,
    /// Joints, limbs, feet and swimming scratch (empty in an [`super::batch::AnimatorBatch`],
    /// which keeps them in its own arrays).
    store: Store,
    /// The gait clock: phase, gait, blended beats, frequency.
    clock: Clock,
    /// Body pitch of hopping.
    pitch: f32,
    /// The period of the slowest of the last tick's rhythms, seconds.
    period: f32,
    /// A swimmer's body wave, fast start, C bend and bank.
    swim: SwimState,
    /// A flyer's wingbeat phase, bank and pitch.
    fly: FlyState,
    /// Where the head is asked to look (world), if anywhere.
    look_at: Option<Vec3>,
    /// The head's turn from the body's heading: yaw (left positive), pitch (nose down
    /// positive), radians.
    look: glam::Vec2,
}

/// An animator's arrays: one entry per joint, per limb, per walking foot, and per swimming
/// spine segment.
#[derive(Clone, Debug, Default)]
pub(crate) struct Store {
    pub(crate) joints: Vec<Joint>,
    pub(crate) legs: Vec<Leg>,
    pub(crate) feet: Vec<Foot>,
    /// Scratch: each spine bone's local yaw from the body wave this tick.
    pub(crate) swim_angles: Vec<f32>,
    /// Scratch: each spine bone's heading from the body wave and C bend.
    pub(crate) swim_headings: Vec<f32>,
}

impl Store {
    pub(crate) fn arrays(&mut self) -> Arrays<'_> {
        Arrays {
            joints: &mut self.joints,
            legs: &mut self.legs,
            feet: &mut self.feet,
            swim_angles: &mut self.swim_angles,
            swim_headings: &mut self.swim_headings,
        }
    }
}

/// An animator's arrays borrowed, from its own [`Store`] or from a batch's.
pub(crate) struct Arrays<'a> {
    pub(crate) joints: &'a mut [Joint],
    pub(crate) legs: &'a mut [Leg],
    pub(crate) feet: &'a mut [Foot],
    pub(crate) swim_angles: &'a mut [f32],
    pub(crate) swim_headings: &'a mut [f32],
}

/// The rhythm of a creature's kind in one tick (see [`Animator::rhythm`]).
#[derive(Clone, Copy, Debug, Default)]
struct Rhythm {
    /// A standing walker's breath: the first spine joint's rise.
    breath: f32,
    /// A slitherer's wave: frequency and amplitude.
    wave: Option<(f32, f32)>,
    /// Wing flap (a swimmer's pectoral scull) and sweep.
    flap: Option<f32>,
    sweep: f32,
    /// The body's rise (a hop, a wing beat).
    bob: f32,
    /// A swimmer's head sway, sideways.
    head_offset: f32,
    /// Flyers' and swimmers' bank and pitch.
    bank: f32,
    body_pitch: f32,
    /// The period of the slowest rhythm, seconds.
    period: f32,
}

impl Animator {
    /// A new animator for `c`, standing at the origin facing `+z` on `ground`.
    #[must_use]
    pub fn new<G: Ground + ?Sized>(c: &Creature, ground: &G) -> Animator {
        let rig = &c.motion.rig;
        let mut a = Animator {
            step: DEFAULT_STEP,
            accumulator: 0.0,
            factors: (0.0, [0.0; 8]),
            ticks: 0,
            position: Vec3::ZERO,
            yaw: 0.0,
            root: RootMotion::default(),
            body: Body { y: height(ground, 0.0, 0.0, 0.0), ..Body::default() },
            roll: 0.0,
            store: Store {
                joints: Joint::all(rig),
                legs: rig.legs.iter().map(Leg::new).collect(),
                feet: rig
                    .legs
                    .iter()
                    .filter(|l| l.kind != LimbKind::HangingLeg)
                    .map(|l| Foot::planted_at(l.rest_tip))
                    .collect(),
                swim_angles: vec![0.0; c.motion.swim.as_ref().map_or(0, |r| r.segments.len())],
                swim_headings: vec![0.0; c.motion.swim.as_ref().map_or(0, |r| r.segments.len())],
            },
            clock: Clock::new(&c.motion.gaits),
            pitch: 0.0,
            period: 1.0 / BREATH_HZ,
            swim: SwimState::default(),
            fly: FlyState::default(),
            look_at: None,
            look: glam::Vec2::ZERO,
        };
        a.reset(c, ground);
        a
    }

    /// Puts the creature back at rest at its current position and heading, feet planted.
    pub fn reset<G: Ground + ?Sized>(&mut self, c: &Creature, ground: &G) {
        let mut store = std::mem::take(&mut self.store);
        self.reset_in(&mut store.arrays(), c, ground);
        self.store = store;
    }

    /// [`Animator::reset`] on arrays kept elsewhere.
    pub(crate) fn reset_in<G: Ground + ?Sized>(&mut self, arr: &mut Arrays<'_>, c: &Creature, ground: &G) {
        let rot = Quat::from_rotation_y(self.yaw);
        self.body.y =
            height(ground, self.position.x, self.position.z, if self.body.y.is_finite() { self.body.y } else { 0.0 });
        for (k, rig) in c.motion.rig.legs.iter().enumerate() {
            let p = self.rest_target(rig, rot, ground);
            let leg = &mut arr.legs[k];
            leg.rest_prev = p;
            leg.last = None;
            leg.knee_turn = 0.0;
            match rig.kind {
                LimbKind::HangingLeg => leg.hang = p,
                _ => arr.feet[rig.foot] = Foot::planted_at(p),
            }
        }
        // Damped bones start at their rest world rotation.
        for (joint, r) in arr.joints.iter_mut().zip(&c.motion.rig.joints) {
            if let JointMode::Damped { .. } = r.mode {
                joint.damp = rot * r.rest_rotation;
            }
        }
        self.root = RootMotion::default();
        self.roll = 0.0;
        self.body.drop = 0.0;
        self.pitch = 0.0;
        self.body.slope_pitch = 0.0;
        self.body.slope_roll = 0.0;
        self.swim = SwimState::default();
        self.fly = FlyState::default();
        self.look = glam::Vec2::ZERO;
        self.clock.reset(&c.motion.gaits);
    }

    /// Asks a flyer to land: it comes down over [`fly::LAND_S`] onto its hanging legs (or its
    /// belly) on the ground under it, slowing to a stop, then folds its wings. No effect on
    /// other kinds.
    pub fn land(&mut self) {
        self.fly.aloft = false;
    }

    /// Asks a flyer to take off: it opens its wings, then rises over [`fly::TAKE_OFF_S`] to
    /// its flying height, picking up the asked speed as it rises. No effect on other kinds;
    /// a new animator's flyer is already flying.
    pub fn take_off(&mut self) {
        self.fly.aloft = true;
    }

    /// Puts a flyer down at once: standing, wings folded, feet on the ground under them (as
    /// after a landing). No effect on other kinds.
    pub fn land_now<G: Ground + ?Sized>(&mut self, c: &Creature, ground: &G) {
        let mut store = std::mem::take(&mut self.store);
        self.land_now_in(&mut store.arrays(), c, ground);
        self.store = store;
    }

    /// [`Animator::land_now`] on arrays kept elsewhere.
    pub(crate) fn land_now_in<G: Ground + ?Sized>(&mut self, arr: &mut Arrays<'_>, c: &Creature, ground: &G) {
        if c.kind() != crate::Kind::Flying {
            return;
        }
        self.fly = FlyState::landed();
        let rot = Quat::from_rotation_y(self.yaw);
        for (leg, rig) in arr.legs.iter_mut().zip(&c.motion.rig.legs).filter(|(_, r)| r.kind == LimbKind::HangingLeg) {
            let b = self.position.with_y(0.0) + rot * rig.rest_tip.with_y(0.0);
            let g = height(ground, b.x, b.z, self.body.y);
            // Its rest point under the lowered body, the last tick's as far as the next tick
            // knows (else it would carry the foot down by the whole drop, into the ground,
            // and the foot rise back over many ticks, its leg straightened into the belly).
            let rest = b.with_y(g + rig.rest_tip.y - c.motion.rig.land_drop);
            leg.rest_prev = rest;
            // On the ground, or where the body rests on its belly, hanging at its rest point.
            leg.hang = rest.with_y(rest.y.max(g + super::rig::STAND_FOOT * (rig.l1 + rig.l2)));
            leg.last = None;
        }
    }

    /// How far a flyer is between standing (0) and flying (1); 1 for other kinds.
    #[must_use]
    pub fn airborne(&self) -> f32 {
        self.fly.air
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
        let mut store = std::mem::take(&mut self.store);
        let n = self.advance_in(&mut store.arrays(), c, ground, control, dt, &mut pose.as_mut());
        self.store = store;
        n
    }

    /// [`Animator::advance`] on arrays kept elsewhere.
    pub(crate) fn advance_in<G: Ground + ?Sized>(
        &mut self,
        arr: &mut Arrays<'_>,
        c: &Creature,
        ground: &G,
        control: Control,
        dt: f32,
        pose: &mut PoseMut<'_>,
    ) -> u32 {
        // Counted in ticks, with a tolerance of a ten-thousandth of a tick, so that 1/30 s is
        // exactly two ticks of 1/60 s whatever the rounding of either.
        self.accumulator += f64::from(dt.max(0.0)) / f64::from(self.step);
        let mut n = 0;
        while self.accumulator >= 1.0 - 1e-4 {
            self.accumulator -= 1.0;
            self.tick_in(arr, c, ground, control, pose);
            n += 1;
        }
        n
    }

    /// The animator's own arrays (taken out when a batch adopts it).
    pub(crate) fn store_mut(&mut self) -> &mut Store {
        &mut self.store
    }

    fn rest_target<G: Ground + ?Sized>(&self, leg: &LegRig, rot: Quat, ground: &G) -> Vec3 {
        let base = self.position.with_y(0.0) + rot * leg.rest_tip.with_y(0.0);
        match leg.kind {
            LimbKind::Leg => {
                let g = height(ground, base.x, base.z, self.body.y);
                base.with_y(g + leg.rest_tip.y)
            }
            _ => base.with_y(self.body.y + leg.rest_tip.y),
        }
    }

    /// One fixed step of `self.step` seconds; writes the pose.
    ///
    /// # Panics
    /// If `pose` was not made for this creature.
    pub fn tick<G: Ground + ?Sized>(&mut self, c: &Creature, ground: &G, control: Control, pose: &mut Pose) {
        let mut store = std::mem::take(&mut self.store);
        self.tick_in(&mut store.arrays(), c, ground, control, &mut pose.as_mut());
        self.store = store;
    }

    /// [`Animator::tick`] on arrays kept elsewhere (its own [`Store`], or a batch's).
    pub(crate) fn tick_in<G: Ground + ?Sized>(
        &mut self,
        arr: &mut Arrays<'_>,
        c: &Creature,
        ground: &G,
        control: Control,
        pose: &mut PoseMut<'_>,
    ) {
        let rig = &c.motion.rig;
        let h = self.step;
        let n = arr.joints.len();
        debug_assert_eq!(c.skeleton.len(), n, "animator made for another creature");
        assert!(pose.local.len() == n && pose.world.len() == n, "pose made for another creature");
        self.ticks += 1;
        let t = self.time() as f32;
        if self.factors.0 != h {
            self.factors = (h, [0.25, 0.2, 0.08, 0.15, 0.1, 0.03, 0.15, 0.2].map(|tau| damped::follow_factor(h, tau)));
            for (j, r) in arr.joints.iter_mut().zip(&rig.joints) {
                if let JointMode::Damped { tau, max_lag } = r.mode {
                    j.follow = damped::Follow::new(h, tau, max_lag);
                }
            }
        }
        let [f_speed, f_turn, f_body, f_hang, f_roll, f_drop_down, f_freq, f_look] = self.factors.1;

        // 1. Root motion, with the control smoothed so starts and stops ease in (a flyer
        // goes only as fast as it is off the ground); the body's height over the ground.
        let control = if rig.kind == crate::Kind::Flying && self.fly.air < 1.0 {
            let forward = control.forward.max(0.0) * self.fly.height_share();
            self.root.speed = self.root.speed.min(forward);
            Control { forward, ..control }
        } else {
            control
        };
        let (rot, want) = self.root.advance(control, (h, f_speed, f_turn), &mut self.position, &mut self.yaw);
        let pace = (self.root.speed / rig.pace_speed).min(2.0);
        let walking = rig.kind == crate::Kind::Walking;
        // The turn rate the neck and tail bend by (beyond `MAX_BEND_TURN` they bend no further).
        let bend_turn = self.root.turn.clamp(-MAX_BEND_TURN, MAX_BEND_TURN);
        let inp = GroundInput {
            base: self.position.with_y(0.0),
            rot,
            walking,
            flight: (rig.kind == crate::Kind::Flying).then_some((self.fly.bank, self.fly.pitch, rig.side_probes)),
            body_length: rig.body_length,
            belly_probes: &rig.belly_probes,
            belly_bends: &rig.belly_bends,
            bend: bend_turn / MAX_BEND_TURN,
            f_body,
        };
        let bump = root::follow_ground(&mut self.body, &rig.legs, arr.legs, ground, &inp);

        // 2. The gait clock: the Froude number picks the gait, a change blends phases and
        // duties over two cycles, and speed sets the frequency. Then the kind's rhythm.
        let gaits = &c.motion.gaits;
        self.clock.advance(gaits, self.root.speed, self.root.turn, h, f_freq);
        let hopping = self.gait_name(c) == Some(GaitName::Hop);
        // No swing much shorter than the gait's shortest, blends and speed changes included
        // (15% over it, so that a swing of exactly the shortest, cut into whole ticks, lands
        // on time).
        let max_rate = 1.15 / gaits.shortest_swing().max(1e-3);
        let r = self.rhythm(c, t, pace, want, hopping, arr);
        self.period = r.period;
        // Turning bends neck and tail towards the turn, more for longer spines (a swimmer's
        // whole spine bends into a C with its body wave).
        let bend = bend_turn * BEND_PER_TURN;
        let q_bend = (bend != 0.0).then(|| Quat::from_rotation_y(bend));
        let drop = root::lowering(&rig.legs, arr.feet, (self.position, self.body.y, rot), rig.belly_clearance, bump);
        let f_drop = if drop > self.body.drop { f_drop_down } else { f_hang };
        self.body.drop += (drop - self.body.drop) * f_drop;
        self.body.drop = self.body.drop.min((self.body.y - bump).max(0.0));
        // A swimmer's head sways with the body wave: the whole chain hangs from it, so the root
        // carries the sway (periodic, so root motion stays on its path on average).
        let mut translation = Vec3::new(self.position.x, self.body.y + r.bob - self.body.drop, self.position.z);
        if rig.kind == crate::Kind::Swimming {
            translation += pass::Yaw::of(rot).rotate(Vec3::new(r.head_offset, 0.0, 0.0));
        }
        let root = Transform {
            translation,
            rotation: if walking || (r.bank == 0.0 && r.body_pitch == 0.0) {
                rot * self.body.tilt()
            } else {
                // Flyers and swimmers bank about their heading and pitch with climb.
                rot * pass::rotation_z(r.bank) * pass::rotation_x(self.body.slope_pitch + r.body_pitch)
            },
        };

        let head = self.head_motion(rig, t, pace, rot, f_look, pose.world);

        // 3. Local to world.
        let motions = Motions {
            t,
            spine: walking.then_some(SpineMotion {
                joint: rig.spine0,
                breath: r.breath,
                roll: self.roll,
                pitch: self.pitch,
            }),
            wave: r.wave,
            swim_angles: arr.swim_angles,
            swim_headings: arr.swim_headings,
            fin_heading: fin_heading(rig, arr.swim_headings),
            flap: r.flap,
            sweep: r.sweep,
            bend: q_bend,
            // Borrowed: the motions' struct is built every tick, the head's turns rarely used.
            head: head.as_ref(),
            root,
        };
        pass::forward(&rig.joints, arr.joints, &motions, pose);

        // 4. Feet step, chains are solved; the hips roll over the lifted feet.
        let inp = LegsInput {
            h,
            t,
            rot,
            body_y: self.body.y,
            pace,
            pace_speed: rig.pace_speed,
            beats: self.clock.beats(),
            phase: self.clock.phase,
            frequency: self.clock.frequency,
            stance_max: &gaits.stance_max,
            passing: &gaits.passing,
            max_rate,
            f_hang,
        };
        let out = legs::solve(&rig.legs, arr.legs, arr.feet, arr.joints, pose, ground, &inp);
        if out.count > 0.0 {
            // Hip roll: the body dips towards the planted side, rises over a lifted foot.
            let width = rig.body_length * 0.25;
            let want = (out.lift_sum / out.count / width).atan().clamp(-0.2, 0.2) * 0.5;
            self.roll += (want - self.roll) * f_roll;
        }
        // Hopping pitches the body: nose up as it takes off, down as it lands.
        self.pitch = if hopping { -0.12 * (std::f32::consts::TAU * out.flight).sin() } else { 0.0 };
    }

    /// The head's motion this tick: it turns towards [`Animator::look_at`]'s point (read
    /// from last tick's pose, at most 70° aside and 35° up or down), or, for a standing walker,
    /// looks around, breathes through its jaw and blinks, all on its breath, so an idle loops
    /// on one breath; walking without a point to look at, it looks ahead and nothing moves.
    fn head_motion(
        &mut self,
        rig: &super::rig::MotionRig,
        t: f32,
        pace: f32,
        rot: Quat,
        f_look: f32,
        world: &[Affine3A],
    ) -> Option<[(Quat, Vec3); 4]> {
        use std::f32::consts::{PI, TAU};
        let hr = rig.head.as_ref()?;
        let still = if rig.kind == crate::Kind::Walking { (1.0 - 4.0 * pace).clamp(0.0, 1.0) } else { 0.0 };
        let breath = TAU * BREATH_HZ * t;
        let want = if let Some(p) = self.look_at {
            let d = rot.inverse() * (p - Vec3::from(world[hr.head].translation));
            let flat = d.with_y(0.0).length();
            if flat + d.y.abs() < 1e-6 {
                glam::Vec2::ZERO
            } else {
                glam::Vec2::new(d.x.atan2(d.z).clamp(-1.2, 1.2), (-d.y).atan2(flat).clamp(-0.6, 0.6))
            }
        } else if still > 0.0 {
            // Holds a look to one side, then the other, turning quickly between.
            let hold = (3.0 * (breath + 0.7).sin()).tanh() / 3f32.tanh();
            glam::Vec2::new(0.5 * hold, 0.12 * (2.0 * breath).sin()) * still
        } else {
            glam::Vec2::ZERO
        };
        self.look += (want - self.look) * f_look;
        if want == glam::Vec2::ZERO && self.look.length_squared() < 1e-8 {
            self.look = glam::Vec2::ZERO;
        }
        if self.look == glam::Vec2::ZERO && still == 0.0 {
            return None;
        }
        let mut out = [(Quat::IDENTITY, Vec3::ZERO); 4];
        out[0].0 = Quat::from_axis_angle(hr.up, self.look.x) * Quat::from_axis_angle(hr.side, self.look.y);
        // The jaw opens a little with each breath in; the eyes close once a breath.
        if let Some((_, axis)) = hr.jaw {
            out[1].0 = Quat::from_axis_angle(axis, still * 0.07 * (0.5 - 0.5 * breath.cos()));
        }
        let u = super::gait::fract(BREATH_HZ * t);
        let blink = if (0.62..0.68).contains(&u) { (PI * (u - 0.62) / 0.06).sin() } else { 0.0 };
        for (slot, &(_, inward)) in out[2..].iter_mut().zip(&hr.eyes) {
            slot.1 = inward * (1.3 * still * blink);
        }
        Some(out)
    }

    /// Turns the head towards `target` (world) while it is `Some`, as far as a neck allows
    /// (70° aside, 35° up or down); `None` lets it look ahead (and look around while it
    /// stands).
    pub fn look_at(&mut self, target: Option<Vec3>) {
        self.look_at = target.filter(|p| p.is_finite());
    }

    /// This tick's rhythm of the creature's kind: a walker breathes standing, slithers
    /// without legs and rises with hops; a flyer beats its wings; a swimmer sends its body
    /// wave (writing `swim_angles`).
    fn rhythm(&mut self, c: &Creature, t: f32, pace: f32, want: f32, hopping: bool, arr: &mut Arrays<'_>) -> Rhythm {
        let rig = &c.motion.rig;
        let h = self.step;
        let mut r = Rhythm { period: 1.0, ..Rhythm::default() };
        match rig.kind {
            crate::Kind::Walking => {
                // Breathing: a slow bob of the body, larger for larger creatures, while it
                // stands (it fades out as it starts to walk, so walking is periodic in its gait).
                let still = (1.0 - 4.0 * pace).clamp(0.0, 1.0);
                // Walking, there is no breath: no sine.
                r.breath = if still == 0.0 {
                    0.0
                } else {
                    still * 0.006 * rig.body_length * (std::f32::consts::TAU * BREATH_HZ * t).sin()
                };
                r.period = if pace <= 0.0 || self.clock.frequency <= 0.0 {
                    1.0 / BREATH_HZ
                } else {
                    1.0 / self.clock.frequency
                };
                if hopping {
                    // The body rises over each hop.
                    r.bob = self.pitch.abs() * 0.5 * rig.body_length;
                }
                if rig.slither {
                    // Lateral undulation: a travelling wave, faster and wider with speed (twice
                    // the breath at rest, so idling loops on one breath).
                    let freq = 2.0 * BREATH_HZ + 1.3 * pace;
                    r.period = if still > 0.0 { 1.0 / BREATH_HZ } else { 1.0 / freq };
                    let amp = 0.05 + 0.2 * pace.min(1.0);
                    r.wave = Some((freq, amp));
                }
            }
            crate::Kind::Flying => {
                if let Some(fr) = &c.motion.fly {
                    // Taking off or landing, the body is lowered towards standing and levels
                    // out and stills its bob as it nears the ground (a slow flyer's nose-up
                    // pitch would put its tail in it, a wing beat's bob its belly). The climb that pitches the body is the flight's over the
                    // ground, not the landing's descent.
                    let o = fly::tick(fr, &mut self.fly, self.root.speed, self.root.turn, self.body.y, h);
                    let lower = self.fly.lowered(rig.land_drop);
                    let level = if self.fly.air < 1.0 { self.fly.height_share() } else { 1.0 };
                    (r.flap, r.sweep, r.bob, r.bank, r.body_pitch, r.period) =
                        (Some(o.flap), o.sweep, o.bob * level - lower, o.bank * level, o.pitch * level, o.period);
                }
            }
            crate::Kind::Swimming => {
                if let Some(sr) = &c.motion.swim {
                    let (angles, headings) = (&mut *arr.swim_angles, &mut *arr.swim_headings);
                    let o = swim::tick(sr, &mut self.swim, self.root.speed, want, self.root.turn, h, angles, headings);
                    (r.head_offset, r.flap, r.sweep, r.bank, r.body_pitch, r.period) =
                        (o.head_offset, Some(o.scull.0), o.scull.1, o.bank, o.pitch, o.period);
                }
            }
        }
        r
    }

    /// Height of the ground the body follows (under the feet for walkers, under the body
    /// otherwise), as of the last tick.
    #[must_use]
    pub fn ground_height(&self) -> f32 {
        self.body.y
    }

    /// Foot states of the walking limbs: one per [`LimbKind::Leg`] or [`LimbKind::Arm`] limb,
    /// in [`Creature::limbs`] order (world space). For debug drawing and game logic such as
    /// footstep sounds (a foot lands when `stepping` turns false).
    #[must_use]
    pub fn feet(&self) -> &[Foot] {
        &self.store.feet
    }

    /// Whether the foot of leg limb `limb` (an index into [`Creature::limbs`]) is in the air.
    #[must_use]
    pub fn foot_stepping(&self, c: &Creature, limb: usize) -> Option<bool> {
        let idx = c.limbs.iter().take(limb).filter(|l| matches!(l.kind, LimbKind::Leg | LimbKind::Arm)).count();
        matches!(c.limbs.get(limb)?.kind, LimbKind::Leg | LimbKind::Arm).then(|| self.store.feet[idx].stepping)
    }
}

/// The heading a swimmer's pectoral fins hold this tick: the mean of their segments'.
fn fin_heading(rig: &MotionRig, swim_headings: &[f32]) -> f32 {
    let sum: f32 = rig.fin_stations.iter().filter_map(|&k| swim_headings.get(usize::from(k))).sum();
    sum / rig.fin_stations.len().max(1) as f32
}
