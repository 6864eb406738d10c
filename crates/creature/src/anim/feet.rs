//! The phase-clocked foot controller: each leg's foot follows its beat on the gait clock. In
//! the stance part of its cycle a foot stays where it landed (its height found by a ray
//! cast); when its phase passes the duty factor it lifts and swings on an arc to a target
//! predicted for the middle of its next stance, so that the body passes over it then. A foot
//! that is already where it would step to (a standing creature) skips the swing.

use glam::{Quat, Vec3};

use super::gait::wrap;
use super::ik;
use super::legs::KNEE_TURN;
use super::root::KNEE_ROOM;

/// The share of a swing over which a foot rises to the height it must clear (and, at its end,
/// comes down from it).
pub const CLIMB_SHARE: f32 = 0.4;

/// One foot's state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Foot {
    /// Where the foot is planted (or was, when the swing began).
    pub planted: Vec3,
    /// Where the current swing goes.
    pub target: Vec3,
    /// Progress of the current swing in `[0, 1]`.
    pub progress: f32,
    /// Whether the foot is in the air.
    pub stepping: bool,
    /// The foot's phase in its own cycle on the last tick, `[0, 1)`; it touches down at 0.
    pub phase: f32,
    /// Whether `phase` was in the stance part of the cycle on the last tick.
    pub in_stance: bool,
    /// The height the current swing must clear: the ground along its way (the foot's rest
    /// height over it) and both its ends. A swing rises to it early and comes down from it
    /// late, so that a foot stepping up or down a step clears the edge.
    pub top: f32,
    /// How far the ground on the current swing's way rises above the straight line between
    /// its ends (a step's edge; about 0 on a ramp).
    pub bulge: f32,
}

/// What a foot needs each tick.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FootInput {
    /// The foot's phase this tick, `[0, 1)`.
    pub phase: f32,
    /// Its duty factor.
    pub duty: f32,
    /// Its own cycles per second.
    pub rate: f32,
    /// Its rest point this tick (world, at its rest height over the ground).
    pub rest: Vec3,
    /// Horizontal velocity of its rest point, m/s.
    pub velocity: Vec3,
    /// Whether the body moves (then every swing is taken).
    pub moving: bool,
    /// A standing foot closer than this to its target skips its swing.
    pub settle: f32,
    /// How far from its predicted landing point a foot may land instead where that point is
    /// out of reach, metres.
    pub search: f32,
    /// Height of the foot joint over the ground when planted.
    pub tip_y: f32,
    /// Fastest swing progress, per second (the shortest swing's inverse): blends of phases
    /// and sudden changes of speed never swing a foot faster.
    pub max_rate: f32,
    /// The tick's length, seconds.
    pub dt: f32,
    /// The foot's longest stance travel: a planted foot left farther than 0.6 of this
    /// behind its rest point lifts early, so no leg overstretches when the gait changes.
    pub stance_max: f32,
    /// The hip this tick, and the farthest its planted foot may be from it: a foot pulled
    /// farther (a blend, the ground) lifts early.
    pub hip: Vec3,
    /// See `hip`.
    pub reach: f32,
    /// How far a landing point keeps from a step's edge along the foot's travel (about the
    /// foot's radius), metres: a landing point within it of an edge moves back onto the lower
    /// tread or on onto the upper one.
    pub footing: f32,
    /// The leg's upper and lower bones, its knee's pole in the heading's frame and the
    /// heading, where a landing point is to be one that the leg can stand on with its knee
    /// over the foot (see `Foot::knee_fit`); `None` to take landing points by reach alone.
    pub chain: Option<(f32, f32, Vec3, Quat)>,
}

impl Foot {
    /// A foot planted at `at`, in the stance part of its cycle.
    #[must_use]
    pub fn planted_at(at: Vec3) -> Foot {
        Foot {
            planted: at,
            target: at,
            progress: 0.0,
            stepping: false,
            phase: 0.0,
            in_stance: true,
            top: at.y,
            bulge: 0.0,
        }
    }

    /// Where the foot is now: planted, or on its swing arc `lift` high, eased in and out
    /// (smoothstep along, `sin²` up) so it leaves and lands at rest, higher by half the climb
    /// where its ends differ. Where the ground on its way rises well above the line between
    /// its ends ([`Foot::bulge`], by more than half the lift: a step, not a bump or a ramp),
    /// the arc rides on [`Foot::top`] instead: the
    /// foot rises to it over the first [`CLIMB_SHARE`] of the swing and comes down from it
    /// over the last, and its travel along the ground waits for the rise and ends before the
    /// descent (by up to a quarter of the swing each), so that it clears a step's edge going
    /// up or down.
    #[must_use]
    #[inline]
    pub fn position(&self, lift: f32) -> Vec3 {
        // A planted foot, most feet most ticks, without the call.
        if self.stepping { self.swing_position(lift) } else { self.planted }
    }

    /// [`Foot::position`] of a stepping foot.
    fn swing_position(&self, lift: f32) -> Vec3 {
        let s = self.progress;
        let smooth = |x: f32| {
            let x = x.clamp(0.0, 1.0);
            x * x * (3.0 - 2.0 * x)
        };
        let arc = (std::f32::consts::PI * s).sin();
        let (up, down) = ((self.top - self.planted.y).max(0.0), (self.top - self.target.y).max(0.0));
        // Ground that rises above the line between the ends by less than half the lift (rough
        // ground, a ramp) keeps the plain arc; from there to one and a half lifts the arc
        // turns into the step's.
        let k = smooth((self.bulge - 0.5 * lift) / lift.max(1e-6));
        if k <= 0.0 {
            let e = smooth(s);
            let climb = (self.target.y - self.planted.y).abs();
            return self.planted.lerp(self.target, e) + Vec3::Y * ((lift + 0.5 * climb) * arc * arc);
        }
        let wait = |rise: f32| k * 0.25 * rise / (rise + lift.max(1e-6));
        let (w0, w1) = (wait(up), wait(down));
        let along = ((s - w0) / (1.0 - w0 - w1)).clamp(0.0, 1.0);
        let e = smooth(along);
        let plain = self.planted.y
            + (self.target.y - self.planted.y) * e
            + (lift + 0.5 * (self.target.y - self.planted.y).abs()) * arc * arc;
        let step = (self.planted.y + up * smooth(s / CLIMB_SHARE))
            .min(self.target.y + down * smooth((1.0 - s) / CLIMB_SHARE))
            + lift * arc * arc;
        self.planted.lerp(self.target, e).with_y(plain + (step - plain) * k)
    }

    /// The height a swing from `from` to `to` must clear (the ground at three points between,
    /// plus `tip_y`, and both ends) and how far that ground rises above the line between the
    /// ends: `(top, bulge)`.
    fn path_top(from: Vec3, to: Vec3, tip_y: f32, height: &mut impl FnMut(f32, f32) -> f32) -> (f32, f32) {
        let (mut top, mut bulge) = (from.y.max(to.y), 0.0f32);
        for s in [0.25, 0.5, 0.75] {
            let p = from.lerp(to, s);
            let g = height(p.x, p.z) + tip_y;
            top = top.max(g);
            bulge = bulge.max(g - p.y);
        }
        (top, bulge)
    }

    /// Where this foot would land with `progress` of its swing done: its rest point carried
    /// on by the rest point's velocity over the rest of the swing and half the next stance.
    /// `height(x, z)` is the ground under a point.
    ///
    /// A point the hip will not reach when the foot lands, with the stance's margin (a dip,
    /// legs nearly straight at rest), is pulled back towards the hip's landing position; where
    /// that is not enough, the nearest reachable point within [`FootInput::search`] of it is
    /// taken (sixteen tries on two rings), keeping `keep` (the swing's current target) while
    /// it stays reachable and near, so that the aim does not flicker between tries. Out of
    /// reach everywhere (a hole under the hip), the foot aims where asked and waits over it.
    fn predict(inp: &FootInput, progress: f32, keep: Option<Vec3>, height: &mut impl FnMut(f32, f32) -> f32) -> Vec3 {
        let rate = inp.rate.max(1e-3);
        let v = inp.velocity.with_y(0.0);
        let swing_left = (1.0 - progress) * (1.0 - inp.duty) / rate;
        let hip = inp.hip + v * swing_left;
        let p = Foot::predict_in_reach(inp, progress, keep, height);
        Foot::knee_fit(inp, p, hip, height)
    }

    /// Where a landing point `p` that the leg would stand on with its knee under its foot
    /// (turned out as far as it may, [`KNEE_TURN`]) moves instead: towards the point under
    /// the `hip` it lands under, as little as brings the knee [`KNEE_ROOM`] of the leg over
    /// the foot (five halvings). A foot far up a slope or a step ahead of a backward knee
    /// lands nearer. Where even the point under the hip leaves the knee low, or the way there
    /// leaves the hip's reach, `p` stays.
    fn knee_fit(inp: &FootInput, p: Vec3, hip: Vec3, height: &mut impl FnMut(f32, f32) -> f32) -> Vec3 {
        let Some((l1, l2, pole, heading)) = inp.chain else { return p };
        let margin = KNEE_ROOM * (l1 + l2);
        // A knee can stand no lower than the upper bone under the hip: a foot under that
        // (most landing points) needs no solving.
        if hip.y - l1 >= p.y + margin {
            return p;
        }
        let pole = heading * pole;
        let r2 = inp.reach * inp.reach;
        let mut fits = |q: Vec3| {
            let q = q.with_y(height(q.x, q.z) + inp.tip_y);
            let ok = q.distance_squared(hip) <= r2
                && (hip.y - l1 >= q.y + margin || ik::knee_clearance(hip, q, l1, l2, pole, 0.97, KNEE_TURN) >= margin);
            (ok, q)
        };
        if ik::knee_clearance(hip, p, l1, l2, pole, 0.97, KNEE_TURN) >= margin {
            return p;
        }
        let under = hip.with_y(p.y);
        let (ok, mut best) = fits(under);
        if !ok {
            return p;
        }
        let (mut lo, mut hi) = (0.0f32, 1.0f32);
        for _ in 0..5 {
            let mid = 0.5 * (lo + hi);
            let (ok, q) = fits(p.lerp(under, mid));
            if ok {
                (hi, best) = (mid, q);
            } else {
                lo = mid;
            }
        }
        best
    }

    /// [`Foot::predict`] by reach alone.
    fn predict_in_reach(
        inp: &FootInput,
        progress: f32,
        keep: Option<Vec3>,
        height: &mut impl FnMut(f32, f32) -> f32,
    ) -> Vec3 {
        let rate = inp.rate.max(1e-3);
        let v = inp.velocity.with_y(0.0);
        let swing_left = (1.0 - progress) * (1.0 - inp.duty) / rate;
        let ahead = swing_left + 0.5 * inp.duty / rate;
        let p = inp.rest + v * ahead;
        let p = Foot::footing(p, v, inp, height);
        let hip = inp.hip + v * swing_left;
        // The stance's own margin (0.95 of the leg for a reach of 0.98): it lands where the
        // rest of its stance stays within reach too.
        let r = 0.97 * inp.reach;
        let reachable = |q: Vec3| q.distance_squared(hip) <= r * r;
        if reachable(p) {
            return p;
        }
        // Pulled back horizontally towards the hip.
        let mut q = p;
        for _ in 0..2 {
            let dy = hip.y - q.y;
            let room = r * r - dy * dy;
            let flat = (q - hip).with_y(0.0);
            let d = flat.length();
            if room <= 0.0 || d <= room.sqrt() {
                break;
            }
            let c = hip + flat * (room.sqrt() / d.max(1e-9));
            q = c.with_y(height(c.x, c.z) + inp.tip_y);
            if reachable(q) {
                return q;
            }
        }
        let near = |a: Vec3| (a - p).with_y(0.0).length_squared() <= 1.01 * inp.search * inp.search;
        if let Some(k) = keep
            && reachable(k)
            && near(k)
        {
            return k;
        }
        let mut best: Option<(f32, Vec3)> = None;
        for ring in [0.5, 1.0] {
            for i in 0..8 {
                let a = std::f32::consts::TAU * (i as f32 + 0.5 * ring) / 8.0;
                let c = p + Vec3::new(a.cos(), 0.0, a.sin()) * (ring * inp.search);
                let c = c.with_y(height(c.x, c.z) + inp.tip_y);
                let d = (c - p).with_y(0.0).length_squared();
                if reachable(c) && best.is_none_or(|(b, _)| d < b) {
                    best = Some((d, c));
                }
            }
            if let Some((_, c)) = best {
                return c;
            }
        }
        if q.distance_squared(hip) < p.distance_squared(hip) { q } else { p }
    }

    /// `p` (ground under it) on footing clear of a step's edge: a point within
    /// [`FootInput::footing`] of an edge along the travel `v` (the ground one footing ahead
    /// and behind does not continue its slope: it bends by more than half the footing, a
    /// riser, not a ramp or a bump) moves a footing away from it, back where the edge is
    /// ahead and on where it is behind, so the foot lands on the tread rather than against
    /// the riser or over the nosing. Where that does not clear it either (treads shorter
    /// than two footings), `p` stays. Flat ground costs two ray casts more than the ground
    /// under `p` and changes nothing.
    fn footing(p: Vec3, v: Vec3, inp: &FootInput, height: &mut impl FnMut(f32, f32) -> f32) -> Vec3 {
        let b = height(p.x, p.z);
        let here = p.with_y(b + inp.tip_y);
        let speed = v.length();
        if inp.footing <= 0.0 || speed < 1e-6 {
            return here;
        }
        let d = v * (inp.footing / speed);
        let bend = 0.5 * inp.footing;
        // Whether the ground at `q` (of height `b`) is within a footing of an edge, and if so
        // whether the edge is ahead.
        let edge = |q: Vec3, b: f32, height: &mut dyn FnMut(f32, f32) -> f32| {
            let (a, c) = (height(q.x - d.x, q.z - d.z), height(q.x + d.x, q.z + d.z));
            if (a - 2.0 * b + c).abs() <= bend {
                None
            } else {
                // The larger rise is on the side of the edge.
                Some((c - b).abs() > (b - a).abs())
            }
        };
        let Some(ahead) = edge(p, b, height) else { return here };
        let moved = if ahead { p - d } else { p + d };
        let b = height(moved.x, moved.z);
        if edge(moved, b, height).is_none() { moved.with_y(b + inp.tip_y) } else { here }
    }

    /// Advances the foot by one tick: lifts it when its phase leaves the stance (unless it is
    /// standing where it would step), moves a swinging foot on by the share of the remaining
    /// swing phase that passed (so it lands exactly when its phase wraps, whatever the
    /// blending of phases does), re-aims it at its predicted landing point, and plants it.
    pub fn update(&mut self, inp: &FootInput, height: &mut impl FnMut(f32, f32) -> f32) {
        let d = wrap(inp.phase - self.phase);
        let stance_now = inp.phase < inp.duty;
        if self.stepping {
            // Off its clock: the phase is in the stance part (the foot lifted early, or the
            // phase wrapped or a blend moved it before the swing ended): the swing goes on at
            // its nominal pace, `rate / (1 − duty)` per second.
            let off_clock = (d > 0.0 && self.phase + d >= 1.0) || inp.phase < inp.duty;
            let next = if off_clock {
                self.progress + inp.dt * inp.rate / (1.0 - inp.duty).max(0.05)
            } else if d > 0.0 {
                self.progress + (1.0 - self.progress) * (d / (1.0 - self.phase).max(1e-4)).min(1.0)
            } else {
                self.progress
            };
            self.progress = next.min(self.progress + inp.max_rate * inp.dt).min(1.0);
            if next >= 1.0 - 1e-5 && self.progress > 1.0 - 1e-4 {
                self.progress = 1.0;
            }
            // Aim at where the body will be: the rest of the swing plus half a stance ahead.
            let to = Foot::predict(inp, self.progress, Some(self.target), height);
            // Coming down (the last quarter of the swing), the aim no longer moves onto ground
            // of another height (over a step's edge): the foot would land low and be lifted
            // onto the step in one tick, through the riser.
            let to =
                if self.progress > 0.75 && (to.y - self.target.y).abs() > 0.5 * inp.footing { self.target } else { to };
            // The aim moves at most a quarter of the search radius a tick along the ground
            // (a landing point that jumps, from a dip to the nearest reachable point and
            // back, would drag the foot with it).
            let shift = (to - self.target).with_y(0.0);
            let most = inp.search / 4.0;
            self.target = if shift.length_squared() > most * most {
                let c = self.target + shift * (most / shift.length());
                c.with_y(height(c.x, c.z) + inp.tip_y)
            } else {
                to
            };
            (self.top, self.bulge) = Foot::path_top(self.planted, self.target, inp.tip_y, height);
            // A landing point out of the hip's reach (a dip) waits, the foot held over it,
            // until the body comes over it.
            if self.progress >= 1.0 - 1e-5 && self.target.distance_squared(inp.hip) <= inp.reach * inp.reach {
                self.planted = self.target;
                self.stepping = false;
                self.progress = 0.0;
            }
        } else if (self.in_stance && !stance_now && d > 0.0) || self.overstretched(inp) {
            let to = Foot::predict(inp, 0.0, None, height);
            if inp.moving || to.with_y(0.0).distance(self.planted.with_y(0.0)) > inp.settle {
                self.target = to;
                (self.top, self.bulge) = Foot::path_top(self.planted, to, inp.tip_y, height);
                self.progress = 0.0;
                self.stepping = true;
            }
        }
        self.phase = inp.phase;
        self.in_stance = stance_now;
    }

    /// Whether a planted foot lies more than 0.6 of its longest stance behind its rest point
    /// (along the rest point's travel, or in any direction while it stands), or beyond its
    /// hip's reach.
    fn overstretched(&self, inp: &FootInput) -> bool {
        let off = (inp.rest - self.planted).with_y(0.0);
        let u = inp.velocity.with_y(0.0);
        let behind = if u.length_squared() > 1e-8 { off.dot(u) / u.length() } else { off.length() };
        behind > 0.6 * inp.stance_max || self.planted.distance_squared(inp.hip) > inp.reach * inp.reach
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const H: f32 = 1.0 / 60.0;

    /// Walks a body along +z at `v`; one foot with rest point under the body, frequency `f`.
    fn walk(v: f32, f: f32, duty: f32, ticks: u32) -> (Vec<(bool, Vec3)>, Vec<Vec3>) {
        let mut foot = Foot::planted_at(Vec3::ZERO);
        let mut out = Vec::new();
        let mut rests = Vec::new();
        let mut phi = 0.0f32;
        for k in 0..ticks {
            phi = (phi + f * H).fract();
            let rest = Vec3::new(0.0, 0.0, v * H * (k + 1) as f32);
            let inp = FootInput {
                phase: phi,
                duty,
                rate: f,
                rest,
                velocity: Vec3::new(0.0, 0.0, v),
                moving: v > 0.0,
                settle: 0.01,
                search: 0.05,
                tip_y: 0.0,
                max_rate: 1.0 / 0.05,
                dt: H,
                stance_max: 10.0,
                hip: rest + Vec3::Y,
                reach: 10.0,
                footing: 0.0,
                chain: None,
            };
            foot.update(&inp, &mut |_, _| 0.0);
            out.push((foot.stepping, foot.position(0.1)));
            rests.push(rest);
        }
        (out, rests)
    }

    /// A swing up a step whose edge lies early on its way, and down one whose edge lies
    /// late, stays above the ground all the way (the plain arc would cut the edge).
    #[test]
    fn swings_clear_a_step_edge() {
        let (lift, riser, tread) = (0.1f32, 0.2f32, 1.0f32);
        for (up, edge, cuts) in [(true, 0.12f32, true), (true, 0.3, false), (false, 0.88, true), (false, 0.7, false)] {
            let ground = |z: f32| if (z >= edge) == up { riser } else { 0.0 };
            let from = Vec3::new(0.0, ground(0.0), 0.0);
            let to = Vec3::new(0.0, ground(tread), tread);
            let mut foot = Foot::planted_at(from);
            (foot.top, foot.bulge) = Foot::path_top(from, to, 0.0, &mut |_, z| ground(z));
            assert!(foot.bulge > 0.0, "{up} {edge}: {}", foot.bulge);
            foot.target = to;
            foot.stepping = true;
            let mut plain_cuts = false;
            for i in 0..=100 {
                foot.progress = i as f32 / 100.0;
                let p = foot.position(lift);
                assert!(p.y >= ground(p.z) - 1e-5, "{up} {edge}: at {} the foot is at {p}", foot.progress);
                // The plain arc (no bulge) for comparison.
                let plain = Foot { bulge: 0.0, ..foot }.position(lift);
                plain_cuts |= plain.y < ground(plain.z) - 1e-3;
            }
            assert!(plain_cuts || !cuts, "{up} {edge}: the plain arc would have cleared it too");
            foot.progress = 1.0;
            assert!((foot.position(lift) - to).length() < 1e-5, "it lands on its target");
        }
    }

    #[test]
    fn stance_feet_stay_planted_and_swings_follow_the_duty() {
        let (v, f, duty) = (1.0, 2.0, 0.6);
        let (out, rests) = walk(v, f, duty, 600);
        // Planted feet never move.
        for w in out.windows(2) {
            if !w[0].0 && !w[1].0 {
                assert_eq!(w[0].1, w[1].1);
            }
        }
        // The measured duty factor is the gait's.
        let planted = out[60..].iter().filter(|o| !o.0).count() as f32 / (out.len() - 60) as f32;
        assert!((planted - duty).abs() < 0.03, "duty {planted}");
        // No jump within a tick bigger than a swing's share of a stride.
        let stride = v / f;
        let bound = 3.0 * stride / ((1.0 - duty) / (f * H));
        for w in out.windows(2) {
            assert!(w[0].1.distance(w[1].1) < bound, "{} vs {}", w[0].1, w[1].1);
        }
        // Mid-stance the foot is under its rest point.
        let landings: Vec<usize> = (1..out.len()).filter(|&k| out[k - 1].0 && !out[k].0).collect();
        assert!(landings.len() > 15);
        for &k in &landings[2..] {
            let mid = k + ((duty / 2.0) / (f * H)) as usize;
            if mid < out.len() {
                let off = out[k].1.z - rests[mid].z;
                assert!(off.abs() < 0.05 * stride, "mid-stance offset {off}");
            }
        }
    }

    #[test]
    fn a_landing_point_out_of_reach_gives_a_shorter_step_on_time() {
        // Legs nearly straight (hip 0.95 of the reach over the ground) and a ditch 0.2 deep
        // wherever the foot would land: each foot lands when its phase wraps, within reach,
        // on the ditch's rim or the near ground, never in the air.
        let ditch = |_x: f32, z: f32| if z.rem_euclid(0.5) > 0.3 { -0.2 } else { 0.0 };
        let (v, f, duty, reach) = (1.0, 2.0, 0.6, 1.0);
        let mut foot = Foot::planted_at(Vec3::ZERO);
        let mut phi = 0.0f32;
        let mut landings = 0;
        for k in 0..600 {
            phi = (phi + f * H).fract();
            let rest = Vec3::new(0.0, 0.0, v * H * (k + 1) as f32);
            let inp = FootInput {
                phase: phi,
                duty,
                rate: f,
                rest,
                velocity: Vec3::new(0.0, 0.0, v),
                moving: true,
                settle: 0.01,
                search: 0.1,
                tip_y: 0.0,
                max_rate: 1.0 / 0.05,
                dt: H,
                stance_max: 10.0,
                hip: rest + 0.95 * Vec3::Y,
                reach,
                footing: 0.0,
                chain: None,
            };
            let was = foot.stepping;
            foot.update(&inp, &mut |x, z| ditch(x, z));
            if was && !foot.stepping {
                landings += 1;
                assert!(phi < 2.0 * f * H, "landed late, at phase {phi}");
                assert!(foot.planted.distance(inp.hip) <= reach, "landed out of reach");
                assert_eq!(foot.planted.y, ditch(foot.planted.x, foot.planted.z), "on the ground");
            }
        }
        assert!(landings > 15);
    }

    /// A landing point within a footing of a step's edge moves a footing off it, back where
    /// the edge is ahead and on where it is behind; ramps and flat ground leave it where it is.
    #[test]
    fn landing_points_keep_clear_of_step_edges() {
        let inp = FootInput {
            phase: 0.0,
            duty: 0.6,
            rate: 1.0,
            rest: Vec3::ZERO,
            velocity: Vec3::new(0.0, 0.0, 1.0),
            moving: true,
            settle: 0.01,
            search: 0.1,
            tip_y: 0.05,
            max_rate: 20.0,
            dt: H,
            stance_max: 1.0,
            hip: Vec3::Y,
            reach: 2.0,
            footing: 0.1,
            chain: None,
        };
        let v = inp.velocity;
        let mut step = |_: f32, z: f32| if z >= 1.0 { 0.3 } else { 0.0 };
        // Before the edge: back onto the lower tread, clear of the riser.
        let p = Foot::footing(Vec3::new(0.0, 0.0, 0.95), v, &inp, &mut step);
        assert!((p.z - 0.85).abs() < 1e-6 && (p.y - 0.05).abs() < 1e-6, "{p}");
        // Just past it: on onto the upper tread.
        let p = Foot::footing(Vec3::new(0.0, 0.0, 1.04), v, &inp, &mut step);
        assert!((p.z - 1.14).abs() < 1e-6 && (p.y - 0.35).abs() < 1e-6, "{p}");
        // Clear of it, on a ramp, or on flat ground: where it was, on the ground.
        let p = Foot::footing(Vec3::new(0.0, 0.0, 1.3), v, &inp, &mut step);
        assert!(p.distance(Vec3::new(0.0, 0.35, 1.3)) < 1e-6, "{p}");
        let mut ramp = |_: f32, z: f32| 0.577 * z;
        let p = Foot::footing(Vec3::new(0.0, 0.0, 1.0), v, &inp, &mut ramp);
        assert_eq!(p.z, 1.0);
        let p = Foot::footing(Vec3::new(0.3, 9.0, 0.5), v, &inp, &mut |_, _| 0.0);
        assert_eq!(p, Vec3::new(0.3, 0.05, 0.5));
    }

    /// A foot stepping up a 30° slope far ahead of a backward knee (a leg with the longer
    /// upper bone) lands where its knee can stand over it, nearer its hip; with landing
    /// points taken by reach alone, the knee of that leg would stand under the foot.
    #[test]
    fn a_foot_up_a_slope_lands_where_its_backward_knee_stands_over_it() {
        let (l1, l2) = (0.56f32, 0.44f32);
        let pole = Vec3::NEG_Z;
        let slope = 30f32.to_radians().tan();
        let mut ramp = |_: f32, z: f32| slope * z.max(0.0);
        let hip = Vec3::new(0.0, 0.62, 0.0);
        let inp = |chain| FootInput {
            phase: 0.7,
            duty: 0.6,
            rate: 1.0,
            rest: Vec3::ZERO,
            velocity: Vec3::new(0.0, 0.0, 0.9),
            moving: true,
            settle: 0.01,
            search: 0.1,
            tip_y: 0.0,
            max_rate: 1.0 / 0.05,
            dt: H,
            stance_max: 10.0,
            hip,
            reach: 0.98 * (l1 + l2),
            footing: 0.0,
            chain,
        };
        let margin = KNEE_ROOM * (l1 + l2);
        let by_reach = Foot::predict(&inp(None), 0.0, None, &mut ramp);
        // Where the hip is when the foot lands.
        let landing_hip = hip + Vec3::new(0.0, 0.0, 0.9 * 0.4);
        let low = ik::knee_clearance(landing_hip, by_reach, l1, l2, pole, 0.97, KNEE_TURN);
        assert!(low < 0.0, "the case needs a knee under its foot: {low} at {by_reach}");
        let fitted = Foot::predict(&inp(Some((l1, l2, pole, Quat::IDENTITY))), 0.0, None, &mut ramp);
        let clear = ik::knee_clearance(landing_hip, fitted, l1, l2, pole, 0.97, KNEE_TURN);
        assert!(clear >= margin - 1e-5, "the knee stands {clear} over the foot at {fitted}");
        assert!(fitted.z < by_reach.z && fitted.z > landing_hip.z, "nearer, still ahead: {fitted} {by_reach}");
        assert!((fitted.y - ramp(0.0, fitted.z)).abs() < 1e-6, "on the ground");
        // Flat ground, where the knee stands over the foot anyway: the same point.
        let flat = Foot::predict(&inp(Some((l1, l2, pole, Quat::IDENTITY))), 0.0, None, &mut |_, _| 0.0);
        assert_eq!(flat, Foot::predict(&inp(None), 0.0, None, &mut |_, _| 0.0));
    }

    #[test]
    fn standing_feet_skip_their_swings() {
        let (out, _) = walk(0.0, 1.0, 0.6, 300);
        assert!(out.iter().all(|o| !o.0 && o.1 == Vec3::ZERO));
    }

    #[test]
    fn swings_land_at_the_phase_wrap_under_blended_phases() {
        let mut foot = Foot::planted_at(Vec3::ZERO);
        let mut phase = 0.0f32;
        let mut landed = 0;
        for k in 0..400 {
            // A clock whose speed wobbles, as a blend of offsets makes it.
            let step = 0.02 + 0.015 * (k as f32 * 0.1).sin();
            phase = (phase + step).fract();
            let inp = FootInput {
                phase,
                duty: 0.5,
                rate: 1.0,
                rest: Vec3::new(0.0, 0.0, 0.01 * k as f32),
                velocity: Vec3::new(0.0, 0.0, 0.6),
                moving: true,
                settle: 0.01,
                search: 0.05,
                tip_y: 0.0,
                max_rate: 1.0 / 0.05,
                dt: H,
                stance_max: 10.0,
                hip: Vec3::new(0.0, 1.0, 0.01 * k as f32),
                reach: 10.0,
                footing: 0.0,
                chain: None,
            };
            let was = foot.stepping;
            foot.update(&inp, &mut |_, _| 0.0);
            if was && !foot.stepping {
                landed += 1;
                assert!(phase < 0.1, "landed at phase {phase}");
            }
            assert!((0.0..=1.0).contains(&foot.progress));
        }
        assert!(landed > 5);
    }
}
