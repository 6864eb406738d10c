//! Root motion and body height, the first phase of a tick.
//!
//! - [`RootMotion::advance`]: speed and turn rate ease towards the [`Control`], the root moves
//!   along its heading.
//! - `follow_ground`: each foot's rest point is found on the ground; the body's height
//!   follows the ground under the feet (under the body for flyers, swimmers and slitherers),
//!   never so low that a bump under the belly pierces it, and pitches to the line fitted
//!   through the ground under the feet.
//! - `lowering`: how far to lower the body so that planted legs keep within reach, no
//!   further than their knees can stay over their feet.

use glam::{Quat, Vec3};

use super::animator::Control;
use super::feet::Foot;
use super::ik;
use super::legs::{KNEE_TURN, Leg, height};
use super::pass::{Pitch, Yaw, rotation_x, rotation_z};
use super::rig::LegRig;
use crate::creature::LimbKind;
use crate::ground::Ground;

/// The body pitches by this share of the ground's slope under its feet…
pub const SLOPE_PITCH_SHARE: f32 = 0.5;
/// …at most this much, radians (15°).
pub const MAX_SLOPE_PITCH: f32 = 0.26;
/// A bump never brings the belly closer to the ground than this share of its rest clearance
/// (with the body pitched as it is), so that with the hip roll and the body lowered to reach
/// it keeps [`MIN_BELLY_SHARE`].
pub const BUMP_BELLY_SHARE: f32 = 0.35;
/// The body is never lowered by more than this share of the belly's rest clearance.
pub const MIN_BELLY_SHARE: f32 = 0.3;
/// Planted legs are kept within this share of their length by lowering the body…
pub const REACH_SHARE: f32 = 0.96;
/// …by at most this share of the hip's height.
pub const MAX_DROP_OF_HIP: f32 = 0.25;
/// The body is lowered no further than lets each planted leg's knee stand this share of the
/// leg over its foot.
pub const KNEE_ROOM: f32 = 0.02;

/// The root's motion state: speed and turn rate, eased towards the control.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RootMotion {
    /// Forward speed, m/s.
    pub speed: f32,
    /// Turn rate, rad/s.
    pub turn: f32,
}

impl RootMotion {
    /// Eases speed and turn towards `control` by the follow factors of this step, turns
    /// `yaw` and moves `position` along the new heading for `h` seconds. Returns the
    /// heading's rotation and the control's forward speed (at least 0).
    pub fn advance(
        &mut self,
        control: Control,
        (h, f_speed, f_turn): (f32, f32, f32),
        position: &mut Vec3,
        yaw: &mut f32,
    ) -> (Quat, f32) {
        let want = control.forward.max(0.0);
        self.speed += (want - self.speed) * f_speed;
        self.turn += (control.turn - self.turn) * f_turn;
        *yaw += self.turn * h;
        let dir = Vec3::new(yaw.sin(), 0.0, yaw.cos());
        *position += dir * (self.speed * h);
        (Quat::from_rotation_y(*yaw), want)
    }
}

/// The body's height state.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Body {
    /// Height of the ground the body follows.
    pub y: f32,
    /// Pitch following the ground's slope under the feet, radians.
    pub slope_pitch: f32,
    /// Roll following the ground's slope across the feet, radians (positive about the body's
    /// forward axis, `+z`).
    pub slope_roll: f32,
    /// How far the body is lowered so that planted legs keep within reach.
    pub drop: f32,
}

impl Body {
    /// The body's tilt over the ground's slope: pitch, then roll (none on level ground).
    #[must_use]
    pub fn tilt(&self) -> Quat {
        let pitch = rotation_x(self.slope_pitch);
        if self.slope_roll == 0.0 { pitch } else { pitch * rotation_z(self.slope_roll) }
    }
}

/// What [`follow_ground`] reads besides the body and the legs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct GroundInput<'a> {
    /// The root on the ground plane, and the heading.
    pub base: Vec3,
    pub rot: Quat,
    /// Walkers' body follows the ground under their feet and clears bumps.
    pub walking: bool,
    /// A flyer's bank and pitch from its flight (last tick's) and its body's sides: its body
    /// clears bumps under it too, banked and pitched so.
    pub flight: Option<(f32, f32, [Vec3; 2])>,
    pub body_length: f32,
    pub belly_probes: &'a [Vec3; 8],
    /// Where the largest bend either way carries each probe along the ground
    /// ([`crate::anim::rig::MotionRig::belly_bends`]).
    pub belly_bends: &'a [[Vec3; 2]; 8],
    /// The neck and tail's bend this tick, as a share of the largest (positive: to the left,
    /// as a left turn bends them).
    pub bend: f32,
    /// Follow factor of the body's height and pitch for this step.
    pub f_body: f32,
}

/// Sets each leg's rest point for this tick and moves the body's height and slope pitch
/// (see the [module](self)). Returns the floor a bump sets under the body (`f32::MIN` where
/// there is none).
pub(crate) fn follow_ground<G: Ground + ?Sized>(
    body: &mut Body,
    rigs: &[LegRig],
    legs: &mut [Leg],
    ground: &G,
    inp: &GroundInput,
) -> f32 {
    let (base, rot) = (inp.base, Yaw::of(inp.rot));
    let mut sum = 0.0;
    let mut k = 0.0f32;
    // A plane fitted through the ground under the feet (height over the body's z and x; the
    // two fitted apart, as left and right feet pair up so that x and z do not correlate): the
    // body pitches and rolls to follow it.
    let (mut sz, mut szz, mut sg, mut szg) = (0.0f32, 0.0f32, 0.0f32, 0.0f32);
    let (mut sx, mut sxx, mut sxg) = (0.0f32, 0.0f32, 0.0f32);
    // Hanging legs' rest points ride with the body part their hip is on (`legs::solve`).
    for (leg, rig) in legs.iter_mut().zip(rigs).filter(|(_, r)| r.kind != LimbKind::HangingLeg) {
        let b = base + rot.rotate(rig.rest_tip.with_y(0.0));
        leg.rest_now = if rig.kind == LimbKind::Leg {
            let g = height(ground, b.x, b.z, body.y);
            sum += g;
            k += 1.0;
            let z = rig.rest_tip.z;
            (sz, szz, sg, szg) = (sz + z, szz + z * z, sg + g, szg + z * g);
            let x = rig.rest_tip.x;
            (sx, sxx, sxg) = (sx + x, sxx + x * x, sxg + x * g);
            b.with_y(g + rig.rest_tip.y)
        } else {
            b
        };
    }
    let var = szz - sz * sz / k.max(1.0);
    let slope = if k > 0.0 && var > 1e-4 * inp.body_length * inp.body_length { (szg - sz * sg / k) / var } else { 0.0 };
    let want_pitch = -(SLOPE_PITCH_SHARE * atan(slope)).clamp(-MAX_SLOPE_PITCH, MAX_SLOPE_PITCH);
    body.slope_pitch += (want_pitch - body.slope_pitch) * inp.f_body;
    let var_x = sxx - sx * sx / k.max(1.0);
    let side =
        if k > 0.0 && var_x > 1e-4 * inp.body_length * inp.body_length { (sxg - sx * sg / k) / var_x } else { 0.0 };
    // Ground rising to the left (+x) tilts the body's up towards the right: a roll about +z.
    let want_roll = (SLOPE_PITCH_SHARE * atan(side)).clamp(-MAX_SLOPE_PITCH, MAX_SLOPE_PITCH);
    body.slope_roll += (want_roll - body.slope_roll) * inp.f_body;
    let mut bump = f32::MIN;
    let ground_y = if inp.walking && k > 0.0 {
        let feet = sum / k;
        // Level ground has no roll: a turn about `x` alone.
        let tilt = body.tilt();
        let pitch = (body.slope_roll == 0.0).then(|| Pitch::of(tilt));
        // Each probe's ground is where the bend carries it; its height, as at rest (the bend
        // turns about near-vertical axes).
        let (share, side) = (inp.bend.abs(), usize::from(inp.bend < 0.0));
        for (&p, bends) in inp.belly_probes.iter().zip(inp.belly_bends) {
            let q = pitch.map_or_else(|| tilt * p, |t| t.rotate(p));
            let b = base + rot.rotate((q + bends[side] * share).with_y(0.0));
            bump = bump.max(height(ground, b.x, b.z, feet) - q.y + BUMP_BELLY_SHARE * p.y);
        }
        feet.max(bump)
    } else if let Some((bank, extra, sides)) = inp.flight {
        let under = height(ground, base.x, base.z, body.y);
        let pitch = rotation_z(bank) * rotation_x(body.slope_pitch + extra);
        for &p in inp.belly_probes.iter().chain(&sides) {
            let q = pitch * p;
            let b = base + rot.rotate(q.with_y(0.0));
            bump = bump.max(height(ground, b.x, b.z, under) - q.y + BUMP_BELLY_SHARE * p.y);
        }
        under.max(bump)
    } else {
        height(ground, base.x, base.z, body.y)
    };
    // Smoothed, but never lagging below a bump's floor.
    body.y += (ground_y - body.y) * inp.f_body;
    body.y = body.y.max(bump);
    bump
}

/// `x.atan()`, skipping the call for level ground's zero slope (whose arc tangent is
/// itself, its sign included).
#[inline]
fn atan(x: f32) -> f32 {
    if x == 0.0 { x } else { x.atan() }
}

/// How far to lower the body so that no planted foot (nor a landing one, weighted by its
/// swing's progress squared) pulls its leg past [`REACH_SHARE`] of its length: at most
/// [`MAX_DROP_OF_HIP`] of the hip's height, [`MIN_BELLY_SHARE`] of the belly's clearance,
/// never below a bump's floor, and no further than lets every planted leg's knee stand over
/// its foot (see `knee_room`).
pub(crate) fn lowering(
    rigs: &[LegRig],
    feet: &[Foot],
    (position, body_y, rot): (Vec3, f32, Quat),
    belly_clearance: f32,
    bump: f32,
) -> f32 {
    let mut drop = 0.0f32;
    let yaw = Yaw::of(rot);
    // How far the body may surely go down with every knee over its foot: a knee stands no
    // lower than the upper bone under the hip (`knee_room` solves the legs only beyond it).
    let mut surely = f32::MAX;
    for leg in rigs {
        if leg.kind != LimbKind::Leg {
            continue;
        }
        let f = feet[leg.foot];
        let foot = if f.stepping { f.target } else { f.planted };
        let hip = Vec3::new(position.x, body_y, position.z) + yaw.rotate(leg.rest_hip);
        let reach = REACH_SHARE * (leg.l1 + leg.l2);
        let flat2 = (hip - foot).with_y(0.0).length_squared();
        let up = (reach * reach - flat2).max(0.0).sqrt();
        let weight = if f.stepping { f.progress * f.progress } else { 1.0 };
        drop = drop.max(weight * (hip.y - foot.y - up).clamp(0.0, MAX_DROP_OF_HIP * leg.rest_hip.y));
        surely = surely.min(hip.y - leg.l1 - foot.y - KNEE_ROOM * (leg.l1 + leg.l2));
    }
    drop = drop.min(MIN_BELLY_SHARE * belly_clearance);
    drop = drop.min((body_y - bump).max(0.0));
    if drop > surely.max(0.0) { drop.min(knee_room(rigs, feet, (position, body_y, rot), drop)) } else { drop }
}

/// The most the body may be lowered, up to `drop`, with every planted leg's knee (and a
/// landing one's, weighted by its swing's progress squared) still able to stand
/// [`KNEE_ROOM`] of its leg over its foot, turned out as far as [`KNEE_TURN`]: on a slope
/// or a stair, a body lowered for the hind legs' reach would fold a front leg whose foot
/// stands high ahead (a backward knee) until its knee dropped under the foot.
fn knee_room(rigs: &[LegRig], feet: &[Foot], (position, body_y, rot): (Vec3, f32, Quat), drop: f32) -> f32 {
    let mut room = drop;
    for leg in rigs {
        if leg.kind != LimbKind::Leg {
            continue;
        }
        let f = feet[leg.foot];
        let (foot, weight) = if f.stepping { (f.target, f.progress * f.progress) } else { (f.planted, 1.0) };
        if weight <= 0.0 {
            continue;
        }
        let hip = Vec3::new(position.x, body_y, position.z) + rot * leg.rest_hip;
        let margin = KNEE_ROOM * (leg.l1 + leg.l2);
        if hip.y - room - leg.l1 >= foot.y + margin {
            continue;
        }
        let pole = rot * leg.pole;
        // (A knee stands no lower than the upper bone under the hip: a foot under that needs
        // no solving.)
        let clear = |d: f32| {
            hip.y - d - leg.l1 >= foot.y + margin
                || ik::knee_clearance(hip - Vec3::Y * d, foot, leg.l1, leg.l2, pole, 0.97, KNEE_TURN) >= margin
        };
        if clear(room) {
            continue;
        }
        // The deepest lowering that keeps the knee clear (lower hips fold the leg more).
        let (mut lo, mut hi) = (0.0f32, room);
        if clear(0.0) {
            for _ in 0..6 {
                let mid = 0.5 * (lo + hi);
                if clear(mid) {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
        }
        room = room - weight * (room - lo);
    }
    room
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ground::{Flat, HeightField};
    use crate::{Genome, Kind, build};

    #[test]
    fn root_eases_in_and_moves_along_its_heading() {
        let mut r = RootMotion::default();
        let (mut p, mut yaw) = (Vec3::ZERO, 0.0);
        let c = Control { forward: 2.0, turn: 0.0 };
        let mut last = 0.0;
        for _ in 0..200 {
            let (rot, want) = r.advance(c, (1.0 / 60.0, 0.1, 0.1), &mut p, &mut yaw);
            assert_eq!(want, 2.0);
            assert!(r.speed >= last && r.speed <= 2.0, "speed rises towards the control");
            last = r.speed;
            assert!((rot * Vec3::Z - Vec3::Z).length() < 1e-6);
        }
        assert!((r.speed - 2.0).abs() < 1e-3 && last > 1.0);
        assert!(p.x.abs() < 1e-6 && p.z > 0.0, "moves along +z facing +z: {p}");
        // Turning left turns the heading counter-clockwise seen from above.
        let c = Control { forward: 0.0, turn: 1.0 };
        for _ in 0..120 {
            r.advance(c, (1.0 / 60.0, 0.1, 0.1), &mut p, &mut yaw);
        }
        assert!(yaw > 0.5, "{yaw}");
        // Negative speed is standing.
        let (_, want) = r.advance(Control { forward: -3.0, turn: 0.0 }, (1.0 / 60.0, 0.1, 0.1), &mut p, &mut yaw);
        assert_eq!(want, 0.0);
    }

    /// A walker's ground input at the origin, facing `+z`.
    fn level_walker(rig: &crate::anim::rig::MotionRig) -> GroundInput<'_> {
        GroundInput {
            base: Vec3::ZERO,
            rot: Quat::IDENTITY,
            walking: true,
            flight: None,
            body_length: rig.body_length,
            belly_probes: &rig.belly_probes,
            belly_bends: &rig.belly_bends,
            bend: 0.0,
            f_body: 0.2,
        }
    }

    fn legs_of(c: &crate::Creature) -> Vec<Leg> {
        c.motion.rig.legs.iter().map(Leg::new).collect()
    }

    #[test]
    fn body_follows_a_raised_floor_and_clears_a_bump() {
        let c = build(&Genome::sample(Kind::Walking, 7));
        let rig = &c.motion.rig;
        let mut legs = legs_of(&c);
        let inp = level_walker(rig);
        // Flat ground 0.3 m up: the body settles at 0.3, level.
        let mut body = Body::default();
        for _ in 0..300 {
            follow_ground(&mut body, &rig.legs, &mut legs, &Flat { height: 0.3 }, &inp);
        }
        assert!((body.y - 0.3).abs() < 1e-3 && body.slope_pitch.abs() < 1e-4, "{body:?}");
        for (leg, r) in legs.iter().zip(&rig.legs).filter(|(_, r)| r.kind == LimbKind::Leg) {
            assert!((leg.rest_now.y - 0.3 - r.rest_tip.y).abs() < 1e-5);
        }
        // A bump higher than the belly's clearance under the body but not under the feet: the
        // body's height rises at once (no lag) so that the belly keeps 35% of its clearance.
        // (A ridge along the middle, between the feet.)
        let clear = rig.belly_clearance;
        let foot_x = rig.legs.iter().map(|l| l.rest_tip.x.abs()).fold(f32::MAX, f32::min);
        assert!(clear > 1e-3 && foot_x > 1e-3, "{clear} {foot_x}");
        let cell = foot_x / 8.0;
        let ridge = HeightField::from_fn((-64.0 * cell, -64.0 * cell), cell, 129, 129, |x, _| {
            if x.abs() < 0.6 * foot_x { 0.9 * clear } else { 0.0 }
        })
        .unwrap();
        let mut body = Body::default();
        let bump = follow_ground(&mut body, &rig.legs, &mut legs, &ridge, &inp);
        assert!(bump > 0.2 * clear && body.y >= bump, "{body:?} {bump} {clear}");
        assert!(body.y < 0.9 * clear, "the feet's ground is lower: {body:?}");
        // A ramp rising forwards: the body pitches nose up (negative about x), at most 15°.
        let ramp = HeightField::from_fn((-3.2, -3.2), 0.05, 129, 129, |_, z| 0.5 * z).unwrap();
        let mut body = Body::default();
        for _ in 0..300 {
            follow_ground(&mut body, &rig.legs, &mut legs, &ramp, &inp);
        }
        if rig.legs.iter().filter(|l| l.kind == LimbKind::Leg).count() >= 4 {
            assert!(body.slope_pitch < -0.1 && body.slope_pitch >= -MAX_SLOPE_PITCH, "{body:?}");
        }
    }

    #[test]
    fn body_rolls_with_a_side_slope() {
        let c = build(&Genome::sample(Kind::Walking, 7));
        let rig = &c.motion.rig;
        let mut legs = legs_of(&c);
        let inp = level_walker(rig);
        // Rising to the left (+x) at 20°: the body rolls about +z (its up tilts to the right,
        // towards the slope's normal), by half the slope, level in pitch.
        let slope = 20f32.to_radians();
        let side = HeightField::from_fn((-3.2, -3.2), 0.05, 129, 129, |x, _| slope.tan() * x).unwrap();
        let mut body = Body::default();
        for _ in 0..300 {
            follow_ground(&mut body, &rig.legs, &mut legs, &side, &inp);
        }
        assert!((body.slope_roll - SLOPE_PITCH_SHARE * slope).abs() < 0.02, "{body:?}");
        assert!(body.slope_pitch.abs() < 0.02, "{body:?}");
        let up = body.tilt() * Vec3::Y;
        assert!(up.x < 0.0, "{up}");
        // Flat ground: no roll at all (so level ground's poses keep their bits).
        let mut body = Body::default();
        follow_ground(&mut body, &rig.legs, &mut legs, &Flat::default(), &inp);
        assert_eq!(body.slope_roll, 0.0);
    }

    #[test]
    fn lowering_keeps_planted_legs_in_reach() {
        let c = build(&Genome::sample(Kind::Walking, 11));
        let rig = &c.motion.rig;
        let legs = &rig.legs;
        let mut feet: Vec<Foot> =
            legs.iter().filter(|l| l.kind != LimbKind::HangingLeg).map(|l| Foot::planted_at(l.rest_tip)).collect();
        // Feet at rest: no lowering needed.
        let d0 = lowering(legs, &feet, (Vec3::ZERO, 0.0, Quat::IDENTITY), rig.belly_clearance, f32::MIN);
        assert!(d0 < 1e-3, "{d0}");
        // One foot far out: the body lowers, within its bounds.
        let leg = legs.iter().find(|l| l.kind == LimbKind::Leg).unwrap();
        feet[leg.foot].planted = leg.rest_tip + Vec3::new(0.0, 0.0, 0.9 * (leg.l1 + leg.l2));
        let d = lowering(legs, &feet, (Vec3::ZERO, 0.0, Quat::IDENTITY), rig.belly_clearance, f32::MIN);
        assert!(d > d0, "{d} {d0}");
        assert!(d <= MIN_BELLY_SHARE * rig.belly_clearance + 1e-6);
        assert!(d <= MAX_DROP_OF_HIP * leg.rest_hip.y + 1e-6);
        // Never below a bump's floor.
        let d = lowering(legs, &feet, (Vec3::ZERO, 0.0, Quat::IDENTITY), rig.belly_clearance, -0.001);
        assert!(d <= 0.001 + 1e-6);
    }
    /// Hind feet far behind ask the body down for their reach; a front foot standing high
    /// ahead of a backward knee (up a step) keeps it up as far as its knee needs: lowered
    /// for the hind legs alone, that knee would stand under its foot.
    #[test]
    fn lowering_keeps_a_front_knee_over_its_high_foot() {
        // Walker 66 (four backward knees) and the stairs of its course.
        let c = build(&Genome::sample(Kind::Walking, 66));
        let rig = &c.motion.rig;
        let legs = &rig.legs;
        assert!(legs.iter().filter(|l| l.kind == LimbKind::Leg).all(|l| l.pole.z < -0.9), "backward knees");
        let mut feet: Vec<Foot> =
            legs.iter().filter(|l| l.kind != LimbKind::HangingLeg).map(|l| Foot::planted_at(l.rest_tip)).collect();
        let front = legs.iter().map(|l| l.rest_hip.z).fold(f32::MIN, f32::max);
        for l in legs.iter().filter(|l| l.kind == LimbKind::Leg) {
            let leg = l.l1 + l.l2;
            feet[l.foot].planted += if l.rest_hip.z == front {
                Vec3::new(0.0, 0.2 * leg, 0.4 * leg)
            } else {
                Vec3::new(0.0, 0.0, -0.85 * leg)
            };
        }
        let at = (Vec3::ZERO, 0.0, Quat::IDENTITY);
        let d = lowering(legs, &feet, at, rig.belly_clearance, f32::MIN);
        // The hind legs alone: the front feet back at rest.
        let mut hind_only = feet.clone();
        for l in legs.iter().filter(|l| l.rest_hip.z == front) {
            hind_only[l.foot].planted = l.rest_tip;
        }
        let d_hind = lowering(legs, &hind_only, at, rig.belly_clearance, f32::MIN);
        assert!(d_hind > 0.05 * rig.belly_clearance && d < d_hind, "{d} {d_hind}");
        for l in legs.iter().filter(|l| l.kind == LimbKind::Leg && l.rest_hip.z == front) {
            let foot = feet[l.foot].planted;
            let knee =
                |drop: f32| ik::knee_clearance(l.rest_hip - Vec3::Y * drop, foot, l.l1, l.l2, l.pole, 0.97, KNEE_TURN);
            assert!(knee(d_hind) < 0.0, "the case needs a knee under its foot: {}", knee(d_hind));
            assert!(knee(d) >= KNEE_ROOM * (l.l1 + l.l2) - 1e-4, "{} at {d}", knee(d));
        }
    }
}
