//! The limbs' phase of a tick: each leg's foot steps on the gait clock ([`super::feet`]),
//! arms swing with it, hanging legs trail the body; then every chain is solved by two-bone
//! IK, its knee kept above its foot, and aimed without turning a joint more than
//! [`MAX_TICK_TURN`] in a tick. Inputs: the gait clock's beats, this tick's hips (from the
//! forward pass) and the ground; outputs: the chains' local and world transforms, the feet.

use glam::{Quat, Vec3};

use super::animator::{BREATH_HZ, MAX_TICK_TURN, PoseMut};
use super::feet::{Foot, FootInput};
use super::gait::{self, Beat};
use super::ik;
use super::pass::{self, Joint};
use super::rig::{LegRig, STAND_FOOT};
use crate::creature::LimbKind;
use crate::ground::Ground;

/// The most a leg's knee is planned to turn out to the side to keep above its foot, radians
/// (45°): landing points ([`super::feet`]) and the body's lowering ([`super::root`]) are
/// fitted to it, and a knee may turn further, up to [`KNEE_TURN_MOST`], where the plan falls
/// short.
pub const KNEE_TURN: f32 = std::f32::consts::FRAC_PI_4;
/// The most a leg's knee turns out to the side, radians (69°): beyond the planned
/// [`KNEE_TURN`], for a foot that lands or stands higher up a slope or a step than planned (a
/// long body's front legs on the course's ramp, their hips sunk as the body pitches half the
/// slope about its middle). With the floor ramp of `knee_over_foot`, it took the course's
/// knees below their feet from 23 walkers of 300 to 20 (by more than 1% of the body length
/// from 10 to 4; the deepest 0.068 of the body length to 0.044); at 90° no fewer and no
/// shallower.
pub const KNEE_TURN_MOST: f32 = 1.2;
/// The most that turn changes in a tick, radians (40°): enough for a knee that drops fast at
/// speed over rough ground to turn clear in the tick it would go under its foot (at 23°, the
/// hind knees of ten walkers in 10,000 dipped under their feet, by up to 1.5% of the body
/// length, speeding up to a run over the motion audit's rough ground). The chain's own turn
/// limit ([`MAX_TICK_TURN`]) still holds each joint.
pub const KNEE_TICK: f32 = 0.7;
/// How far a foot lands from a step's edge, per unit of leg length: about a foot's radius
/// (0.085–0.12 of the leg over walkers 0–11), so the sole lands on the tread.
pub const FOOTING: f32 = 0.1;
/// How far under its hip a swinging foot stays at least, per unit of leg length (more for a
/// leg whose upper bone is the longer: [`crate::anim::rig::swing_under`]). It holds down
/// swings up a slope or a step, where a folded leg's knee would drop below its foot. On flat
/// ground it touches only the highest swings of a few fast gaits (5 `run`s of walkers 0–999,
/// by at most 0.018 of the leg; no walk or turn); the longer-upper-bone rule touches 7 more
/// `run`s (by at most 0.021 of the leg) and one turn, by nothing to speak of.
pub const SWING_UNDER_HIP: f32 = 0.4;

/// How far along the way on to its landing point the ground holds up a swinging foot held low
/// for its knee, per unit of leg length ([`FLOOR_SAMPLES`] points over it, see
/// `knee_over_foot`)…
pub const FLOOR_AHEAD: f32 = 1.0;
/// …each point's ground lowered by this much per unit of its distance ahead: the floor rises
/// towards a step's edge at a slope of 1 in 2.
pub const FLOOR_SLOPE: f32 = 0.5;
/// How far a swinging foot held on its floor for its knee moves towards the knee's side at
/// most, per unit of leg length (see `knee_over_foot`).
pub const SWING_SHIFT: f32 = 0.05;
/// How many points along the way ahead hold up a swinging foot held low for its knee.
pub const FLOOR_SAMPLES: u32 = 8;

/// The ground's height under `(x, z)`, or `fallback` where it has none: a miss, or a height
/// that is not finite (also from a [`Ground::height_or`] of the ground's own).
#[inline]
pub(crate) fn height<G: Ground + ?Sized>(ground: &G, x: f32, z: f32, fallback: f32) -> f32 {
    let y = ground.height_or(x, z, fallback);
    if y.is_finite() { y } else { fallback }
}

/// One limb's state (its constants are the creature's [`LegRig`], shared by every animator
/// of that creature).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Leg {
    /// Rest point on the previous tick, for its velocity.
    pub rest_prev: Vec3,
    /// Rest point this tick (set by the body-height phase).
    pub rest_now: Vec3,
    /// Hanging legs: the damped foot target (world).
    pub hang: Vec3,
    /// The chain's local rotations on the previous tick (none after a reset).
    pub last: Option<[Quat; 3]>,
    /// The knee's turn out of its plane on the previous tick (see [`ik::knee_above`]).
    pub knee_turn: f32,
}

impl Leg {
    pub fn new(rig: &LegRig) -> Leg {
        Leg {
            rest_prev: Vec3::ZERO,
            rest_now: Vec3::ZERO,
            hang: if rig.kind == LimbKind::HangingLeg { rig.rest_tip } else { Vec3::ZERO },
            last: None,
            knee_turn: 0.0,
        }
    }
}

/// What the limbs' phase reads besides the limbs.
#[derive(Clone, Copy, Debug)]
pub(crate) struct LegsInput<'a> {
    /// The tick's length and the time at its end, seconds.
    pub h: f32,
    pub t: f32,
    /// Heading.
    pub rot: Quat,
    /// The body's ground height (the fallback where the ground has none).
    pub body_y: f32,
    /// Speed over cruise speed, at most 2; and cruise speed.
    pub pace: f32,
    pub pace_speed: f32,
    /// The gait clock: each leg's beat, the phase and cycles per second.
    pub beats: &'a [Beat],
    pub phase: f32,
    pub frequency: f32,
    /// Each foot's longest stance travel.
    pub stance_max: &'a [f32],
    /// How each foot passes its neighbours on its side.
    pub passing: &'a [gait::Passing],
    /// Fastest swing progress per second.
    pub max_rate: f32,
    /// Follow factor of hanging feet for this step.
    pub f_hang: f32,
}

/// What the limbs' phase tells the body.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub(crate) struct LegsOutput {
    /// The first leg's swing progress (a hop's flight).
    pub flight: f32,
    /// Legs' feet over their rest heights, left minus right, summed; and how many legs.
    pub lift_sum: f32,
    pub count: f32,
}

/// Steps and solves every limb; `joints` holds this tick's world rotations from the forward
/// pass (the chains' parents').
pub(crate) fn solve<G: Ground + ?Sized>(
    rigs: &[LegRig],
    legs: &mut [Leg],
    feet: &mut [Foot],
    joints: &[Joint],
    pose: &mut PoseMut<'_>,
    ground: &G,
    inp: &LegsInput,
) -> LegsOutput {
    let mut out = LegsOutput::default();
    let h = inp.h;
    let yaw = pass::Yaw::of(inp.rot);
    // The rotation the body carries hanging feet at this tick (see below).
    let mut carried_feet: Option<Quat> = None;
    for (k, (state, leg)) in legs.iter_mut().zip(rigs).enumerate() {
        // Borrowed field by field.
        let Leg { rest_now, rest_prev: prev_slot, hang, last, knee_turn } = state;
        let rest_prev = *prev_slot;
        let hip = pose.world[leg.parent].transform_point3(pose.local[leg.upper].translation);
        let rest = match leg.kind {
            LimbKind::Leg => *rest_now,
            // Carried by the body part the hip is on, as the thigh is: a rest point kept level
            // under a body that banks into a turn, pitches up to hover, bobs with its wings or
            // bends its spine pulls the leg into the belly.
            LimbKind::HangingLeg => pose.world[leg.parent].transform_point3(leg.carried.0),
            _ => rest_now.with_y(inp.body_y + leg.rest_tip.y),
        };
        *prev_slot = rest;
        // A swinging foot's landing point (see `knee_over_foot`).
        let mut ahead = None;
        let target = match leg.kind {
            LimbKind::HangingLeg => {
                // The damped foot rides along with the body (a flyer cruises at tens of body
                // lengths a second; a landing lowers the body and the feet with it) and lags
                // only on its way back from the ground, where it stood.
                let p = *hang + (rest - rest_prev);
                let mut next = p + (rest - p) * inp.f_hang;
                // Never into the ground: a standing flyer's feet rest on it.
                let floor = height(ground, next.x, next.z, inp.body_y) + STAND_FOOT * (leg.l1 + leg.l2);
                next.y = next.y.max(floor);
                *hang = next;
                next
            }
            LimbKind::Leg => {
                let b = inp.beats[leg.beat];
                let phase = gait::foot_phase(b, leg.rate, inp.phase);
                // Each foot goes by its own rest point's speed: turning on the spot moves the
                // outer feet while the body stands.
                let velocity = ((rest - rest_prev) / h).with_y(0.0);
                let rate = leg.rate * inp.frequency;
                // A stance that fills the room to a neighbour on its side steps aside. Turning,
                // the body carries its planted feet sideways, the front and hind ones opposite
                // ways, and a foot stepped aside meets the other side's or the belly: the
                // sideways part of its rest point's speed counts against its stance there.
                let sideways = yaw.unrotate_x(velocity).abs();
                let speed = velocity.length();
                let stance = (speed - sideways).max(0.0) * b.duty / rate.max(1e-3);
                // A turn's sideways part brings a pair's feet together: what the stance's
                // shortening leaves of it beyond the room across, they step out.
                let wide = inp.passing.get(leg.beat).map_or(0.0, |p| {
                    p.offset(stance) + p.spread_for(sideways * b.duty / rate.max(1e-3), leg.l1 + leg.l2)
                });
                let input = FootInput {
                    phase,
                    duty: b.duty,
                    rate,
                    rest: rest + yaw.rotate(Vec3::X) * wide,
                    velocity,
                    // A walking body steps every foot on its clock, also one that its turn
                    // hardly moves (near the turn's centre): one that stood would drift round
                    // its rest point once a turn, not once a cycle.
                    moving: speed > 0.03 * inp.pace_speed || inp.pace > 0.03,
                    settle: 0.1 * leg.step,
                    search: 0.3 * leg.step,
                    tip_y: leg.rest_tip.y,
                    max_rate: inp.max_rate,
                    dt: h,
                    stance_max: inp.stance_max[leg.beat],
                    hip,
                    reach: 0.98 * (leg.l1 + leg.l2),
                    footing: FOOTING * (leg.l1 + leg.l2),
                    chain: Some((leg.l1, leg.l2, leg.pole, inp.rot)),
                };
                let body_y = inp.body_y;
                // Updated in place (a copy in and out costs more than the borrow).
                let f = &mut feet[leg.foot];
                f.update(&input, &mut |x, z| height(ground, x, z, body_y));
                let mut p = f.position(leg.lift);
                if f.stepping {
                    // A swinging foot rises no higher than `swing_under` under its hip (higher, a
                    // folded leg's knee drops below it: a swing up a ramp or a step), and never
                    // dips into the ground (a step's edge).
                    p.y = p.y.min(hip.y - leg.swing_under);
                    p.y = p.y.max(height(ground, p.x, p.z, body_y) + leg.rest_tip.y);
                    ahead = Some(f.target);
                    if leg.beat == 0 {
                        out.flight = f.progress;
                    }
                }
                p
            }
            LimbKind::Arm => {
                // Arms keep off the ground and swing with the gait clock, the two half a cycle
                // apart, more the faster the creature goes; standing, they sway.
                let side = if leg.beat == 0 { 0.0 } else { 0.5 };
                let (s, co) = (std::f32::consts::TAU * (inp.phase + side)).sin_cos();
                let amount = inp.pace.min(1.0);
                let mut p = rest
                    + yaw.rotate(Vec3::new(0.0, 0.25 * leg.lift * amount * (1.0 - co), 0.3 * leg.step * amount * s));
                // The sway is on the breath, not the gait clock: it fades out as the creature
                // starts to walk (as the breath does), so a walk or a turn stays periodic in
                // its gait.
                let still = (1.0 - 4.0 * inp.pace).clamp(0.0, 1.0);
                p.y += still * 0.04 * leg.l1 * (std::f32::consts::TAU * BREATH_HZ * inp.t + k as f32).sin();
                feet[leg.foot] = Foot::planted_at(p);
                p
            }
            _ => rest,
        };
        // Hanging legs bend as they do at rest, in the plane the body carries, and the body
        // carries their feet too: held to the heading, a foot under a body banked into a turn
        // or pitched up to hover turned against its shin by the whole bank, its toes into the
        // belly. The tick turns no joint between a flyer's hanging legs (its spine bends only
        // beyond its legs and wings), so every foot takes the first's turn.
        let (pole, heading) = if leg.kind == LimbKind::HangingLeg {
            let feet = *carried_feet.get_or_insert_with(|| joints[leg.parent].rot * leg.carried.2);
            (pose.world[leg.parent].transform_vector3(leg.carried.1), feet)
        } else if leg.knee_tilt.any() {
            // Turned out round the belly as the foot reaches towards the knee's side.
            let offset = (target - hip).dot(yaw.rotate(leg.knee_tilt.along));
            (yaw.rotate(leg.knee_tilt.pole(leg.pole, offset)), inp.rot)
        } else {
            (yaw.rotate(leg.pole), inp.rot)
        };
        let (mut knee, tip) = ik::solve_soft(hip, target, leg.l1, leg.l2, pole, 0.97);
        let mut tip = tip;
        if leg.kind == LimbKind::Leg {
            (knee, tip) = knee_over_foot(hip, target, knee, tip, pole, leg, ground, inp.body_y, ahead);
            // Where holding the foot lower is not enough (the foot held on the ground), the knee
            // turns out to the side about the hip–foot line (at most 69°, at most 40° more a
            // tick, the same way while it must) rather than under its foot: a swinging foot far
            // ahead of a backward knee, a planted one far up a slope. The turn carries on from
            // the swing into the stance, where the foot stays put, and goes back into the
            // knee's plane at most 40° a tick once the knee is clear without it, so a foot that
            // lands ahead of a backward knee at speed lands with its knee still out.
            let prefer = *knee_turn;
            let floor = tip.y + 0.01 * (leg.l1 + leg.l2);
            let turns = (
                (prefer - KNEE_TICK).clamp(-KNEE_TURN_MOST, KNEE_TURN_MOST),
                (prefer + KNEE_TICK).clamp(-KNEE_TURN_MOST, KNEE_TURN_MOST),
            );
            // (A knee already above its floor, the usual case, without the call.) A knee turned
            // out beyond the planned 45° whose plane stands over its foot goes back: the foot
            // swinging on under the hip sweeps the low side of the knee's circle past it
            // (sideways knees over feet that pass inside the hip).
            let clear = knee.y >= floor || (prefer.abs() > KNEE_TURN && knee.y >= tip.y);
            let (turned, turn) = if clear { (knee, 0.0) } else { ik::knee_above(hip, knee, tip, floor, turns, prefer) };
            *knee_turn = if turn == 0.0 && prefer != 0.0 {
                // Clear in its plane: back towards it, as far as the knee stays clear.
                let back = prefer - prefer.signum() * prefer.abs().min(KNEE_TICK);
                let eased = ik::turn_knee(hip, knee, tip, back);
                if eased.y >= floor || back == 0.0 {
                    knee = eased;
                    back
                } else {
                    // Not clear eased back: whichever of that and the last turn stands higher
                    // (keeping the last turn kept a knee that the foot's sweep had taken
                    // under its foot there).
                    let held = ik::turn_knee(hip, knee, tip, prefer);
                    if eased.y >= held.y {
                        knee = eased;
                        back
                    } else {
                        knee = held;
                        prefer
                    }
                }
            } else {
                knee = turned;
                turn
            };
        }
        let now = aim(pose, joints, leg, hip, knee, tip, heading, *last);
        *last = Some(now);
        if leg.kind == LimbKind::Leg {
            let sign = if leg.foot.is_multiple_of(2) { 1.0 } else { -1.0 };
            out.lift_sum += sign * (tip.y - rest.y);
            out.count += 1.0;
        }
    }
    out
}

/// A swinging foot far ahead of a backward knee (or behind a forward one, or inside a sideways
/// one) would lift above its knee: holds the target lower (three times at most), never below
/// the ground under it nor below a floor that rises ahead of a step's edge: the ground at
/// [`FLOOR_SAMPLES`] points along its way on to `ahead`, its landing point, up to
/// [`FLOOR_AHEAD`] of its leg on, each lowered by [`FLOOR_SLOPE`] of its distance ahead. A
/// foot held low just before a step's edge would meet the riser, as the chain cannot rise over
/// it in a tick; held over the ground a quarter of its way on, as before, it rose onto the
/// step in the one tick that quarter passed the edge (by up to a fifth of its leg), its knee
/// turning out by up to 40° in that tick, more than the chain follows (the drawn knee lagged
/// below the foot), and the course's knees went below their feet for 35 walkers of 300 (23
/// with the ramp; by more than 1% of the body length for 16, 10 with it). Held over the ground
/// all the way to its landing point, a foot rising to a landing high up a slope or a step
/// stayed high as it passed its hip, its knee under it. Where the floor holds it, the swinging
/// foot moves instead towards its knee's side (the level part of the pole), by at most
/// [`SWING_SHIFT`] of its leg, so its knee needs less of a turn out in the tick it would drop
/// (a turn the chain, at most 28° a tick, lagged behind): a backward knee whose foot rises
/// onto a step ahead of it, a sideways one whose foot swings inside the hip. It took the
/// course's knees below their feet from 18 walkers of 300 to 7 (with the knee's easing back
/// below), and the uniform genomes' from 5 runs of 200 to 3; at 0.03, 0.07, 0.1, 0.14 and 0.2
/// of the leg, 13, 8, 8, 13 and 22 of 300 (the foot springs back by the shift the tick its
/// knee clears). Returns the knee and tip solved for the lowered (or moved) target.
#[allow(clippy::too_many_arguments)]
fn knee_over_foot<G: Ground + ?Sized>(
    hip: Vec3,
    target: Vec3,
    mut knee: Vec3,
    mut tip: Vec3,
    pole: Vec3,
    leg: &LegRig,
    ground: &G,
    body_y: f32,
    ahead: Option<Vec3>,
) -> (Vec3, Vec3) {
    let mut t = target;
    let mut floor = None;
    let mut shifted = 0.0f32;
    // Aimed at a knee 1% of the leg over its foot (the chain lags its solution by up to a
    // tick's turn).
    let margin = 0.01 * (leg.l1 + leg.l2);
    for _ in 0..3 {
        let under = tip.y - knee.y + margin;
        if under <= 0.0 {
            break;
        }
        let floor = *floor.get_or_insert_with(|| {
            let mut g = height(ground, target.x, target.z, body_y);
            if let Some(to) = ahead {
                let way = (to - target).with_y(0.0);
                let len = way.length();
                if len > 1e-6 {
                    let d = len.min(FLOOR_AHEAD * (leg.l1 + leg.l2)) / FLOOR_SAMPLES as f32;
                    for i in 1..=FLOOR_SAMPLES {
                        let q = target + way * (d * i as f32 / len);
                        g = g.max(height(ground, q.x, q.z, body_y) - FLOOR_SLOPE * d * i as f32);
                    }
                }
            }
            g + leg.rest_tip.y
        });
        if t.y <= floor {
            // Held on its floor: a swinging foot moves towards its knee's side instead.
            if ahead.is_none() || shifted >= SWING_SHIFT * (leg.l1 + leg.l2) {
                break;
            }
            let side = pole.with_y(0.0).normalize_or_zero();
            let step = (1.5 * under).min(SWING_SHIFT * (leg.l1 + leg.l2) - shifted);
            shifted += step;
            t += side * step;
        } else {
            t.y = (t.y - 1.5 * under).max(floor);
        }
        (knee, tip) = ik::solve_soft(hip, t, leg.l1, leg.l2, pole, 0.97);
    }
    (knee, tip)
}

/// The least rotation taking unit vector `from` to unit vector `to`. Unlike
/// `Quat::from_rotation_arc`, which returns the identity for vectors under 7e-4 rad apart (a
/// step of 0.7 mm at the end of a metre-long bone), it turns by however little they differ:
/// a standing leg that breathes follows its solution exactly.
#[inline]
fn arc(from: Vec3, to: Vec3) -> Quat {
    let d = from.dot(to);
    if d < -0.9999 {
        // Near half a turn the axis is ill-defined: glam picks one.
        return Quat::from_rotation_arc(from, to);
    }
    let c = from.cross(to);
    Quat::from_xyzw(c.x, c.y, c.z, 1.0 + d).normalize()
}

/// Rotates a two-bone chain so its knee and tip land where IK put them, and keeps the foot
/// (or hand) level with the body's heading. With `last` (the chain's local rotations on the
/// previous tick), no joint turns more than [`MAX_TICK_TURN`] from it: the chain lags its
/// target by the rest for a tick (a landing near full stretch, where two-bone IK swings the
/// knee fast). Returns the local rotations written.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(crate) fn aim(
    pose: &mut PoseMut<'_>,
    joints: &[Joint],
    leg: &LegRig,
    hip: Vec3,
    knee: Vec3,
    tip: Vec3,
    heading: Quat,
    last: Option<[Quat; 3]>,
) -> [Quat; 3] {
    // |dot| of unit quaternions is cos(angle / 2): compared first, so the usual tick takes no
    // arc cosine. Returns the rotation and whether the limit held it back.
    let cos_half = (0.5 * MAX_TICK_TURN).cos();
    let limit = |i: usize, q: Quat| match last {
        Some(l) if l[i].dot(q).abs() < cos_half => {
            let a = l[i].angle_between(q);
            (l[i].slerp(q, MAX_TICK_TURN / a).normalize(), true)
        }
        _ => (q, false),
    };
    // World rotations and positions are known here, so each joint's world matrix is built
    // directly rather than composed from its parent's (unit quaternions multiplied a few times
    // per tick, from rest each tick, need no renormalising).
    let prot = joints[leg.parent].rot;
    let w_upper_rest = prot * pose.local[leg.upper].rotation;
    // IK keeps bone lengths exactly, so dividing by them normalises.
    let d_rest = w_upper_rest * leg.dir_upper;
    let q_upper = arc(d_rest, (knee - hip) / leg.l1) * w_upper_rest;
    // A joint the limit held back is placed by forward kinematics from its (limited) local
    // rotation, so the world matrices always agree with the locals that clips and engines
    // replay; one it did not is where IK put it.
    let (l_upper, held) = limit(0, prot.inverse() * q_upper);
    let (q_upper, knee) = if held {
        let q = prot * l_upper;
        (q, hip + q * pose.local[leg.lower].translation)
    } else {
        (q_upper, knee)
    };
    pose.local[leg.upper].rotation = l_upper;
    pose.world[leg.upper] = pass::rigid(q_upper, hip);

    let w_lower_rest = q_upper * pose.local[leg.lower].rotation;
    let d_rest = w_lower_rest * leg.dir_lower;
    let q_lower = arc(d_rest, (tip - knee).normalize_or(d_rest)) * w_lower_rest;
    let (l_lower, lower_held) = limit(1, q_upper.inverse() * q_lower);
    let (q_lower, tip) = if held || lower_held {
        let q = q_upper * l_lower;
        (q, knee + q * pose.local[leg.tip].translation)
    } else {
        (q_lower, tip)
    };
    pose.local[leg.lower].rotation = l_lower;
    pose.world[leg.lower] = pass::rigid(q_lower, knee);

    let (l_tip, tip_held) = limit(2, q_lower.inverse() * heading);
    pose.local[leg.tip].rotation = l_tip;
    let q_tip = if tip_held { q_lower * l_tip } else { heading };
    pose.world[leg.tip] = pass::rigid(q_tip, tip);
    [l_upper, l_lower, l_tip]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::Pose;
    use crate::anim::clock::Clock;
    use crate::anim::pass::{self, Motions};
    use crate::ground::Flat;
    use crate::{Creature, Genome, Kind, build};

    /// A creature's joints after the forward pass at rest, its limbs and planted feet.
    fn at_rest(c: &Creature) -> (Vec<Joint>, Pose, Vec<Leg>, Vec<Foot>) {
        let mut joints = Joint::all(&c.motion.rig);
        let mut pose = Pose::rest(c);
        let m = Motions::still(c.skeleton.rest[0]);
        pass::forward(&c.motion.rig.joints, &mut joints, &m, &mut pose.as_mut());
        let rigs = &c.motion.rig.legs;
        let mut legs: Vec<Leg> = rigs.iter().map(Leg::new).collect();
        for (l, r) in legs.iter_mut().zip(rigs) {
            l.rest_now = r.rest_tip;
            l.rest_prev = r.rest_tip;
        }
        let feet =
            rigs.iter().filter(|l| l.kind != LimbKind::HangingLeg).map(|l| Foot::planted_at(l.rest_tip)).collect();
        (joints, pose, legs, feet)
    }

    #[test]
    fn standing_feet_stay_planted_under_their_knees() {
        for seed in 0..20 {
            let c = build(&Genome::sample(Kind::Walking, seed));
            let (joints, mut pose, mut legs, mut feet) = at_rest(&c);
            let clock = Clock::new(&c.motion.gaits);
            let inp = LegsInput {
                h: 1.0 / 60.0,
                t: 0.0,
                rot: Quat::IDENTITY,
                body_y: 0.0,
                pace: 0.0,
                pace_speed: c.motion.rig.pace_speed,
                beats: clock.beats(),
                phase: 0.0,
                frequency: 0.0,
                stance_max: &c.motion.gaits.stance_max,
                passing: &c.motion.gaits.passing,
                max_rate: 10.0,
                f_hang: 0.1,
            };
            let out =
                solve(&c.motion.rig.legs, &mut legs, &mut feet, &joints, &mut pose.as_mut(), &Flat::default(), &inp);
            let rigs = &c.motion.rig.legs;
            assert_eq!(legs.len(), rigs.len());
            assert_eq!(out.count as usize, rigs.iter().filter(|l| l.kind == LimbKind::Leg).count());
            for l in rigs.iter().filter(|l| l.kind == LimbKind::Leg) {
                let f = feet[l.foot];
                assert!(!f.stepping, "seed {seed}: a standing foot lifted");
                let tip = pose.world[l.tip].translation;
                let knee = pose.world[l.lower].translation;
                assert!((Vec3::from(tip) - l.rest_tip).length() < 1e-3, "seed {seed}: the foot left its rest");
                assert!(knee.y >= tip.y, "seed {seed}: knee under its foot");
            }
        }
    }

    #[test]
    fn aim_reaches_the_solution_and_limits_a_tick() {
        let c = build(&Genome::sample(Kind::Walking, 5));
        let (joints, mut pose, _, _) = at_rest(&c);
        let leg = *c.motion.rig.legs.iter().find(|l| l.kind == LimbKind::Leg).unwrap();
        let hip = Vec3::from(pose.world[leg.upper].translation);
        let pole = leg.pole;
        // A reachable target ahead: with no last tick, the chain lands exactly on IK's knee
        // and tip.
        let target = leg.rest_tip + Vec3::new(0.0, 0.2 * leg.l2, 0.4 * leg.l1);
        let (knee, tip) = ik::solve_soft(hip, target, leg.l1, leg.l2, pole, 0.97);
        let rest = aim(&mut pose.as_mut(), &joints, &leg, hip, knee, tip, Quat::IDENTITY, None);
        assert!((Vec3::from(pose.world[leg.lower].translation) - knee).length() < 1e-4);
        assert!((Vec3::from(pose.world[leg.tip].translation) - tip).length() < 1e-4);
        // From there, a target far behind: no joint turns more than the tick's limit.
        let target = leg.rest_tip + Vec3::new(0.0, 0.0, -0.9 * (leg.l1 + leg.l2));
        let (knee, tip) = ik::solve_soft(hip, target, leg.l1, leg.l2, pole, 0.97);
        let now = aim(&mut pose.as_mut(), &joints, &leg, hip, knee, tip, Quat::IDENTITY, Some(rest));
        for (a, b) in rest.iter().zip(&now) {
            assert!(a.angle_between(*b) <= MAX_TICK_TURN + 1e-3, "{}", a.angle_between(*b));
        }
        assert!(rest.iter().zip(&now).any(|(a, b)| a.angle_between(*b) > 0.5 * MAX_TICK_TURN), "it moved");
    }
}
