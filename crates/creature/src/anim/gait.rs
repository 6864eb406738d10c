//! Gaits as data (Hecker et al. 2008, "Real-time motion retargeting to highly varied
//! user-created morphologies", the Spore gait model): a gait is a cycle frequency and, per
//! foot, a phase offset (when in the cycle the foot touches down) and a duty factor (the
//! share of the cycle it stays planted). A [`GaitSet`] is computed at build time from the leg
//! layout; at run time the Froude number picks a gait from it and speed sets its stride and
//! frequency.
//!
//! ## The curves and their sources
//!
//! - Froude number `Fr = v² / (g · h)`, `h` the mean hip height, `g = 9.81 m/s²`. Animals
//!   change gait at similar Froude numbers whatever their size (Alexander 1984, "The gaits of
//!   bipedal and quadrupedal animals", Int. J. Robotics Research 3(2); Alexander & Jayes 1983,
//!   "A dynamic similarity hypothesis for the gaits of quadrupedal mammals", J. Zool. 201):
//!   bipeds walk → run near `Fr ≈ 0.5` ([`WALK_RUN_FR`]), quadrupeds walk → trot near
//!   `Fr ≈ 0.5` and trot → gallop near `Fr ≈ 2.5` ([`TROT_GALLOP_FR`]).
//! - Relative stride length `λ / h = 2.3 · Fr^0.3` (Alexander 1976, "Estimation of speeds of
//!   dinosaurs", Nature 261), so the stride frequency is `f = v / λ = Fr^0.2 · √(g/h) / 2.3`
//!   ([`stride_frequency`]): stride grows and frequency rises slowly with speed. Below
//!   [`MIN_FR`] the frequency is held at its value there, so a standing or slowly turning
//!   creature still has a clock (its feet step only when they need to).
//! - Duty factor falling with speed: `β = 0.55 − 0.2 · log10(Fr / 0.5)` ([`duty_factor`]),
//!   a log-linear fit through the values Alexander & Jayes 1983 report (β ≈ 0.75 in a slow
//!   walk at `Fr ≈ 0.05`, ≈ 0.55 at the walk–trot change, ≈ 0.4 in a slow gallop at
//!   `Fr ≈ 3`), clamped per gait to its own range (walks above 0.5, runs below).
//! - Two limits from the legs, which give each walker its own top speed: a foot's stance
//!   travel `v · β / f` may not exceed what the leg reaches ([`stance_limit`]; the frequency
//!   rises instead), and a swing may not be shorter than [`GaitSet::shortest_swing`]:
//!   `SWING_MIN · √(h / g)` seconds, and never under [`SWING_FLOOR`] (about thirteen 60 Hz ticks, so
//!   that no leg joint turns more than 30° in a tick).
//! - Two bounds from the feet's neighbours, which raise the frequency (shorter, quicker
//!   steps) but leave every speed as it was: feet of a side that cannot pass each other whole
//!   ([`Passing::whole`]) keep their stances within the ground between them, as far as the
//!   swings keep their shortest time; and turning, every foot's stance keeps within it, and
//!   the sideways part of its stance within the room across to its pair's other foot
//!   ([`turning_limit`]), as far as the swings keep their shortest time too.

use glam::{Vec2, Vec3};

/// Gravity, m/s².
pub const G: f32 = 9.81;
/// Bipeds walk → run, quadrupeds walk → trot, near this Froude number (Alexander 1984).
pub const WALK_RUN_FR: f32 = 0.5;
/// Quadrupeds trot → gallop near this Froude number (Alexander & Jayes 1983: 2–3).
pub const TROT_GALLOP_FR: f32 = 2.5;
/// Below this Froude number the stride frequency stays at its value here.
pub const MIN_FR: f32 = 0.02;
/// Share of a foot's step length that one stance covers at least.
pub const STANCE_SHARE: f32 = 0.9;
/// Share of the leg's length the hip-to-foot distance may reach during a stance.
pub const STANCE_REACH: f32 = 0.95;
/// Shortest swing, in units of `√(h / g)` (a galloping dog swings a leg in about 0.9 of
/// that).
pub const SWING_MIN: f32 = 0.8;
/// Fastest mean turn of a swinging leg (its stance length over the swing time, over the hip
/// height), radians per second: keeps every leg joint under 30° per 60 Hz tick.
pub const MAX_LEG_TURN: f32 = 7.0;
/// The mean leg turn of the fastest comfortable gait ([`GaitSet::run_speed`]), radians per
/// second.
pub const COMFORT_LEG_TURN: f32 = 3.7;
/// Shortest swing of any leg, seconds.
pub const SWING_FLOOR: f32 = 0.21;

/// A foot's longest stance travel, metres: twice the distance along the body its foot may
/// go either way of its rest point with the hip-to-foot distance at most [`STANCE_REACH`] of
/// the leg and the body lowered by up to `drop` (`√((0.95·L)² − dx² − (dy − drop)²) − |dz|`,
/// `d` from hip to foot at rest), but the leg at most about 27° from the vertical (one hip
/// height) and at most one leg length; at least [`STANCE_SHARE`] of the step (the body
/// lowers to reach where that is more).
#[must_use]
pub fn stance_limit(step: f32, length: f32, hip_to_foot: glam::Vec3, hip_height: f32, drop: f32) -> f32 {
    let r = STANCE_REACH * length;
    let d = hip_to_foot;
    let dy = (d.y.abs() - drop.max(0.0)).max(0.0);
    let half = (r * r - d.x * d.x - dy * dy).max(0.0).sqrt() - d.z.abs();
    (2.0 * half.max(0.0)).min(length).min(hip_height).max(STANCE_SHARE * step)
}
/// Clearance kept between two neighbouring feet on one side along the body, in units of the
/// smaller foot's length there ([`LegLayout::reach`]).
pub const PASS_CLEARANCE: f32 = 0.25;
/// How far apart across the body a foot passes its neighbour: this many times both feet's
/// widths ([`LegLayout::width`]).
pub const PASS_WIDTH: f32 = 2.0;
/// A foot moves at most this share of its leg's length to pass a neighbour.
pub const PASS_MOST: f32 = 0.5;
/// A foot moves at most this share of its leg's length to make room for a neighbour that
/// cannot pass it whole on its own (more unsettles its steps: the walk does not come round to
/// where it began).
pub const PASS_HELP: f32 = 0.2;
/// Turning, a foot's stance keeps within the room to its neighbour on its side
/// ([`Passing::room`]) once this share of its rest point's speed is sideways, and
/// proportionally less below it (straight ahead not at all): see [`GaitSet::cycle_in`].
pub const TURN_ROOM_SIDEWAYS: f32 = 0.1;
/// The room bounds (a turn's, and that of feet that cannot pass whole) shorten a stance to no
/// less than this share of its [`stance_limit`], so that they at most double the frequency.
pub const TURN_ROOM_LEAST: f32 = 0.5;
/// Feet that cannot pass their neighbours whole step shorter and quicker by lowering their
/// gait's duty factor down to its lowest, but not below this (a gallop's and a bound's
/// lowest, 0.25, at the frequency a short stance takes, keeps a foot down for under three
/// keys of a 30 Hz clip).
pub const STUCK_DUTY_LEAST: f32 = 0.3;
/// A foot starts to move aside when its stance fills this share of the room along the body it
/// shares with a neighbour ([`Passing`]), and is all the way out when it fills all of it.
pub const PASS_START: f32 = 0.3;

/// A turning pair's sideways stance travel beyond the room across between its feet that they
/// do not step out for, in units of the leg's length ([`Passing::spread_for`]): about what the
/// sway of a body walking straight ahead carries its rest points sideways in a stance, far
/// below what a turn does.
pub const SPREAD_SLACK: f32 = 1e-3;

/// How a foot passes its neighbours on its side: front and hind feet of one side meet in
/// every gait but a pace (in a lateral walk, a trot, a gallop or a bound the front foot lifts
/// at the back of its stance while the hind foot swings to the front of its own), and where
/// their stances are longer than the ground between them, one of them (the odd pair's foot)
/// passes inside or outside the other, as a galloping dog's hind feet land outside its
/// front feet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Passing {
    /// The ground along the body between this foot's rest point and a neighbour's, less both
    /// feet's reach and a clearance, metres: stances longer than this meet (the smallest over
    /// its neighbours; infinite without one).
    pub room: f32,
    /// How far its rest point moves to the side (model `x`, metres, signed: + is left) when
    /// its stance fills the room, so that it stands [`PASS_WIDTH`] times both feet's widths
    /// inside or outside its neighbour (the feet and shins turn with a turning body, and a
    /// stance leans its leg); at most [`PASS_MOST`] of its leg, inward no nearer the middle
    /// or another part than its width ([`LegLayout::inward`]), outward no farther than its
    /// leg reaches its whole stance; 0 for the foot of a pair that stays.
    pub out: f32,
    /// Whether the feet of its side pass each other whole with their moves (at
    /// [`PASS_WIDTH`] times both feet's widths apart): where they do not, their stances keep
    /// within [`Passing::room`] instead, as far as the legs can step that fast
    /// ([`GaitSet::cycle_in`]).
    pub whole: bool,
    /// The ground across the body between this foot's rest point and that of the other foot
    /// of its pair, less [`PASS_WIDTH`] times both feet's widths and how far either moves
    /// inward at its longest stance ([`Passing::offset`] at its [`stance_limit`]), metres
    /// ([`f32::INFINITY`] for a foot alone on its pair). Turning, the body carries both
    /// planted feet of a pair sideways the same way, so that two feet stepping against each
    /// other come together by up to one stance's sideways travel: that keeps within this
    /// ([`turning_limit`]) as far as the stance may shorten, and the feet step out for the
    /// rest ([`Passing::spread_for`]).
    pub across: f32,
    /// How far the foot may step out to the side, model `x`, metres, signed (+ is left,
    /// outward): as far as its leg reaches its whole stance across, less what its move to
    /// pass a neighbour takes ([`Passing::out`]).
    pub spread: f32,
}

impl Passing {
    /// The sideways offset of the rest point for a stance `stance` long, model `x`, metres:
    /// none up to [`PASS_START`] of the room, all of [`Passing::out`] from the whole room on,
    /// smoothly between.
    #[must_use]
    pub fn offset(&self, stance: f32) -> f32 {
        if self.out == 0.0 || !self.room.is_finite() {
            return 0.0;
        }
        let x = ((stance / self.room.max(1e-6) - PASS_START) / (1.0 - PASS_START)).clamp(0.0, 1.0);
        self.out * x * x * (3.0 - 2.0 * x)
    }

    /// The sideways step out, model `x`, metres (signed as [`Passing::spread`]), for a stance
    /// that travels `sideways` metres across the body: each foot of a pair takes half of what
    /// the pair's sideways travels need beyond the room across ([`Passing::across`]), as far
    /// as it may ([`Passing::spread`]); none for a sideways travel within the room, or within
    /// [`SPREAD_SLACK`] of the leg's length `leg` more (so that walking straight ahead, the
    /// body's sway moves no foot out).
    #[must_use]
    pub fn spread_for(&self, sideways: f32, leg: f32) -> f32 {
        (0.5 * (sideways - self.across - SPREAD_SLACK * leg)).max(0.0).min(self.spread.abs()).copysign(self.spread)
    }
}

/// A foot's longest stance travel while its rest point moves at `velocity` (model `(x, z)`,
/// m/s), metres: its [`stance_limit`] `limit`, and once the body turns, the room to its
/// neighbour on its side ([`Passing::room`]) and across to its pair's other foot
/// ([`Passing::across`]) too, at least [`TURN_ROOM_LEAST`] of the limit. A foot passes a
/// neighbour aside only by the part of its stance that goes along the body (the sideways part
/// of a turn would carry a foot stepped aside into the other side's or the belly, see
/// `legs::solve`), so the feet on a turn's outer side, whose stances a turn lengthens and
/// turns across, would meet their neighbours: their stances shorten (the clock runs faster)
/// instead. That bound comes in with the sideways share of the speed, fully from
/// [`TURN_ROOM_SIDEWAYS`] of it on, so that speeding up a turn does not change the cycle by a
/// step, and straight ahead it is not there (but for feet that cannot pass whole:
/// [`GaitSet::cycle_in`]). The sideways part of the stance, which brings a pair's feet
/// together (the front pair's one way, the hind pair's the other), keeps within the room
/// across: a bound that grows without a step from nothing straight ahead too.
#[must_use]
pub fn turning_limit(limit: f32, pass: &Passing, velocity: Vec2) -> f32 {
    let u = velocity.length();
    if u <= 0.0 {
        return limit;
    }
    let mut l = limit;
    let sideways = velocity.x.abs();
    if pass.room.is_finite() {
        let share = (sideways / u / TURN_ROOM_SIDEWAYS).min(1.0);
        l += (room_bound(limit, pass.room) - limit) * share;
    }
    if pass.across.is_finite() && sideways > 0.0 {
        l = l.min((pass.across * u / sideways).max(TURN_ROOM_LEAST * limit));
    }
    l
}

/// A stance limit `limit` kept within `room`, but no shorter than [`TURN_ROOM_LEAST`] of it.
fn room_bound(limit: f32, room: f32) -> f32 {
    limit.min(room.max(TURN_ROOM_LEAST * limit))
}

/// Each foot's [`Passing`]: on each side, feet ordered front to back, each neighbouring two
/// share the gap between their rest points less the front foot's reach behind, the hind
/// foot's ahead and a clearance; the foot of the odd pair passes its neighbours inside them
/// (nearer under its hip, so that its leg reaches as before), or outside them where inside
/// would bring it within 1.2 of its widths of the middle or into another part ([`LegLayout::inward`]).
/// Where neither fits whole, a side's feet share the move: the odd pair's feet go as far as
/// they can one way and their neighbours the rest of it the other way, as far as they can and
/// at most [`PASS_HELP`] of their leg (a front foot in as a hind foot goes out), whichever
/// way (or none) leaves the pairs of that side farthest apart for the width they need; where
/// both ways pass whole, the one that moves the feet least.
#[must_use]
pub fn passing(legs: &[LegLayout]) -> Vec<Passing> {
    let mut out =
        vec![Passing { room: f32::INFINITY, out: 0.0, whole: true, across: f32::INFINITY, spread: 0.0 }; legs.len()];
    let stances: Vec<f32> =
        legs.iter().map(|l| stance_limit(l.step, l.length, l.hip_to_foot, l.hip_height, l.drop)).collect();
    // How far each foot may go inward and outward.
    let can: Vec<(f32, f32)> = legs
        .iter()
        .zip(&stances)
        .map(|(l, &stance)| {
            let sign = if l.left { 1.0 } else { -1.0 };
            let most = PASS_MOST * l.length;
            // Inward as far as the foot keeps clear of the middle (its mirror on the other side).
            let can_in = (sign * l.foot.x - 1.2 * l.width).min(l.inward).min(most).max(0.0);
            // Outward as far as the leg still reaches its whole stance across.
            let r = STANCE_REACH * l.length;
            let d = l.hip_to_foot;
            let across = (r * r - d.y * d.y - (0.5 * stance + d.z.abs()).powi(2)).max(0.0).sqrt();
            (can_in, (across - d.x.abs()).min(most).max(0.0))
        })
        .collect();
    for left in [true, false] {
        let mut side: Vec<usize> = (0..legs.len()).filter(|&i| legs[i].left == left).collect();
        side.sort_by(|&a, &b| legs[b].foot.y.total_cmp(&legs[a].foot.y));
        let sign = if left { 1.0 } else { -1.0 };
        // Each neighbouring two: the mover, the other, how far out of the other the mover
        // already stands and how far apart they must be.
        let mut pairs = Vec::new();
        for w in side.windows(2) {
            let (f, b) = (&legs[w[0]], &legs[w[1]]);
            let along = PASS_CLEARANCE * (f.reach.0 + f.reach.1).min(b.reach.0 + b.reach.1);
            let room = (f.foot.y - b.foot.y - f.reach.1 - b.reach.0 - along).max(0.0);
            let (mover, other) =
                if b.pair % 2 == 1 || f.pair % 2 == 0 && b.pair % 2 == 0 { (w[1], w[0]) } else { (w[0], w[1]) };
            let (m, o) = (&legs[mover], &legs[other]);
            let apart = sign * (m.foot.x - o.foot.x);
            pairs.push((mover, other, apart, PASS_WIDTH * (m.width + o.width)));
            for k in w {
                out[*k].room = out[*k].room.min(room);
            }
        }
        // The feet's outward moves passing one way (or none), and the least share of the
        // width they need that any two stand apart with them.
        let plan = |way: Option<bool>| {
            let mut off = vec![0.0f32; legs.len()];
            let Some(inward) = way else {
                let worst = pairs.iter().map(|&(_, _, a, w)| a.abs() / w).fold(f32::INFINITY, f32::min);
                return (worst, off);
            };
            let need = |apart: f32, width: f32| if inward { width + apart } else { width - apart }.max(0.0);
            for &(m, _, a, w) in &pairs {
                let go = need(a, w).min(if inward { can[m].0 } else { can[m].1 });
                off[m] = if inward { off[m].min(-go) } else { off[m].max(go) };
            }
            for &(m, o, a, w) in &pairs {
                let rest = (need(a, w) - off[m].abs()).max(0.0);
                let go = rest.min(if inward { can[o].1 } else { can[o].0 }).min(PASS_HELP * legs[o].length);
                off[o] = if inward { off[o].max(go) } else { off[o].min(-go) };
            }
            let worst = pairs.iter().map(|&(m, o, a, w)| (a + off[m] - off[o]).abs() / w).fold(f32::INFINITY, f32::min);
            (worst, off)
        };
        // The odd pair's feet alone, inside or else outside, where they pass whole.
        let whole = 1.0 - 1e-4;
        let (inside, outside) = (plan(Some(true)), plan(Some(false)));
        let alone = |p: &(f32, Vec<f32>)| p.0 >= whole && pairs.iter().all(|&(_, o, _, _)| p.1[o] == 0.0);
        let moved = |p: &(f32, Vec<f32>)| p.1.iter().map(|x| x.abs()).sum::<f32>();
        let best = if alone(&inside) {
            inside
        } else if alone(&outside) {
            outside
        } else if inside.0 >= whole && outside.0 >= whole {
            // Both pass whole with help: the one that moves the feet least.
            if moved(&inside) <= moved(&outside) { inside } else { outside }
        } else {
            [plan(None), inside, outside]
                .into_iter()
                .fold((f32::NEG_INFINITY, Vec::new()), |b, p| if p.0 > b.0 { p } else { b })
        };
        for &k in &side {
            out[k].out = sign * best.1[k];
            out[k].whole = best.0 >= whole;
        }
    }
    // The room across to each pair's other foot, less both feet's inward moves at their
    // longest stances.
    for (i, l) in legs.iter().enumerate() {
        let Some(j) = legs.iter().position(|m| m.pair == l.pair && m.left != l.left) else { continue };
        let m = &legs[j];
        let sign = if l.left { 1.0 } else { -1.0 };
        let inward = |k: usize, sign: f32| (-sign * out[k].offset(stances[k])).max(0.0);
        let gap = sign * (l.foot.x - m.foot.x) - inward(i, sign) - inward(j, -sign);
        out[i].across = (gap - PASS_WIDTH * (l.width + m.width)).max(0.0);
        out[i].spread = sign * (can[i].1 - (sign * out[i].out).max(0.0)).max(0.0);
    }
    out
}

/// Relative hysteresis around a gait threshold, so that a speed near it does not flicker
/// between gaits.
pub const HYSTERESIS: f32 = 0.1;
/// Share of bipeds whose gait gene makes them hoppers.
pub const HOP_SHARE: f32 = 0.3;
/// Froude number of a walker's cruising speed at most (its `walk` clip): below the change
/// to the next gait.
pub const CRUISE_FR: f32 = 0.35;

/// A gait's name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum GaitName {
    /// Bipeds, duty above 0.5; small legs with big ones.
    Walk,
    /// Bipeds, duty below 0.5: a flight phase.
    Run,
    /// Bipeds with both feet in phase (kangaroo style).
    Hop,
    /// Quadrupeds: lateral-sequence walk, LH, LF, RH, RF a quarter cycle apart.
    LateralWalk,
    /// Quadrupeds: diagonal pairs in phase.
    Trot,
    /// Quadrupeds: transverse gallop with a leading leg.
    Gallop,
    /// Quadrupeds: hind pair together, then the front pair.
    Bound,
    /// Six legs: alternating tripods.
    Tripod,
    /// Eight or more legs: a metachronal wave back to front on each side, sides half a
    /// cycle apart.
    Wave,
}

impl GaitName {
    /// Lower-case name, as footfall diagrams and clip names use it.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            GaitName::Walk => "walk",
            GaitName::Run => "run",
            GaitName::Hop => "hop",
            GaitName::LateralWalk => "lateral walk",
            GaitName::Trot => "trot",
            GaitName::Gallop => "gallop",
            GaitName::Bound => "bound",
            GaitName::Tripod => "tripod",
            GaitName::Wave => "wave",
        }
    }
}

/// One foot's part in a gait: it touches down at `phase` of its cycle and stays planted for
/// `duty` of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Beat {
    /// Touch-down phase in `[0, 1)`.
    pub phase: f32,
    /// Duty factor in `(0, 1)`.
    pub duty: f32,
}

/// A gait of a layout: its name, each foot's phase, the range of duty factors it uses and
/// the Froude number above which it is chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitDef {
    /// Its name.
    pub name: GaitName,
    /// Touch-down phase of each foot (leg feet in limb order), `[0, 1)`.
    pub phases: Vec<f32>,
    /// Duty factors are [`duty_factor`] clamped to this range.
    pub duty: (f32, f32),
    /// Chosen from this Froude number up (the first gait from 0).
    pub from_fr: f32,
}

/// How a creature's legs are laid out, for [`GaitSet::for_legs`]: one entry per leg, in limb
/// order (pairs front to back, left before right).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegLayout {
    /// Pair number, front to back.
    pub pair: usize,
    /// Left side.
    pub left: bool,
    /// Step length, metres.
    pub step: f32,
    /// Leg length (hip to foot joint, both bones), metres.
    pub length: f32,
    /// From the hip to the foot joint at rest, model space, metres.
    pub hip_to_foot: glam::Vec3,
    /// How far the animator may lower the body to reach, metres.
    pub drop: f32,
    /// Rest foot position relative to the root, `(x, z)`.
    pub foot: Vec2,
    /// Hip height above the ground at rest.
    pub hip_height: f32,
    /// How far the foot's own geometry (the pad, the lower shin, toes, claws or a hoof)
    /// reaches ahead of the foot joint along the body, and behind it, metres: a neighbouring
    /// foot on the same side must keep this much more room ([`passing`]).
    pub reach: (f32, f32),
    /// How far the same geometry reaches out to either side of the foot joint (at least the
    /// shin's radius), metres.
    pub width: f32,
    /// How far the foot may move towards the middle before it meets another part (the belly,
    /// a tail club), metres ([`f32::INFINITY`] where nothing is there).
    pub inward: f32,
}

/// The genome's gait genes, each in `[0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GaitChoice {
    /// Bipeds hop (both feet in phase) when this is below [`HOP_SHARE`].
    pub hop: f32,
    /// Quadrupeds bound rather than gallop above 0.5.
    pub bound: f32,
    /// The leading leg of gallops and bounds: left below 0.5.
    pub lead: f32,
}

/// How many foot offsets [`KneeTilt`] holds a tilt for.
pub const TILT_SAMPLES: usize = 6;
/// The farthest foot offset [`KneeTilt`] is found for, ahead of the rest foot towards the
/// knee's side: this share of the foot's longest stance (a foot lands about half its stance
/// ahead of its rest point, a little more at times)…
pub const TILT_STANCE: f32 = 0.75;
/// …and at most this share of its leg (a trot's or a gallop's hind foot lands about half its
/// leg ahead of its hip); beyond it the last tilt holds.
pub const TILT_REACH: f32 = 0.6;
/// The tilts tried, as tangents of the angle the pole turns out (0°, 15°, 30°, 45°, 60°): the
/// least that clears the belly is taken, the largest where none does.
pub const TILT_TANGENTS: [f32; 5] = [0.0, 0.267_949, 0.577_350_3, 1.0, 1.732_050_8];

/// The knee's way `pole` turned out towards `out` by the tangent `tan` (unit length; `pole`
/// where that has none): what [`KneeTilt::pole`] gives and the build fits.
#[inline]
#[must_use]
pub fn tilted(pole: Vec3, out: Vec3, tan: f32) -> Vec3 {
    (pole + out * tan).normalize_or(pole)
}

/// A leg's knee turned out round the body as its foot reaches towards the knee's side: a
/// hind leg's knee bends forward, and with the foot planted ahead of the hip it comes
/// forward and up under a belly that hangs lower in front of the hip, its shin through it; a
/// front leg's backward knee the same behind. The pole (the knee's way) turns out to the side
/// by the tilt, a function of how far the foot is from the hip along the pole's horizontal
/// direction. The build finds it by solving the leg over [`TILT_SAMPLES`] offsets from the
/// rest foot (moved aside as far as it passes its neighbours) on to [`TILT_STANCE`] of its
/// stance (at most [`TILT_REACH`] of the leg), at the foot's rest height, half its swing's
/// lift and the whole over it, testing the skinned leg against the body mesh beyond the
/// thigh's attachment as the clips are tested: the least of [`TILT_TANGENTS`] that clears.
/// The tilts never fall as the offset grows and interpolate between samples, so the knee
/// turns out smoothly as the foot comes forward; at rest and for most legs it is 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KneeTilt {
    /// The pole's horizontal direction, model space (zero for no tilt).
    pub along: Vec3,
    /// Outwards from the body, model space: `+x` for a left leg.
    pub out: Vec3,
    /// The rest foot's offset from the hip along `along`, metres.
    pub from: f32,
    /// Samples per metre of offset.
    pub per: f32,
    /// The tilt's tangent at each sample, never falling.
    pub tan: [f32; TILT_SAMPLES],
}

impl KneeTilt {
    /// No tilt.
    pub const NONE: KneeTilt =
        KneeTilt { along: Vec3::ZERO, out: Vec3::ZERO, from: 0.0, per: 0.0, tan: [0.0; TILT_SAMPLES] };

    /// Whether the knee ever turns out.
    #[inline]
    #[must_use]
    pub fn any(&self) -> bool {
        self.tan[TILT_SAMPLES - 1] > 0.0
    }

    /// The tilt's tangent for a foot `offset` metres from its hip along `along`.
    #[inline]
    #[must_use]
    pub fn tangent(&self, offset: f32) -> f32 {
        let x = ((offset - self.from) * self.per).max(0.0);
        let last = (TILT_SAMPLES - 1) as f32;
        if x >= last {
            return self.tan[TILT_SAMPLES - 1];
        }
        let i = x as usize;
        let f = x - i as f32;
        self.tan[i] + (self.tan[i + 1] - self.tan[i]) * f
    }

    /// The pole `pole` (model space) tilted out for a foot `offset` from its hip.
    #[inline]
    #[must_use]
    pub fn pole(&self, pole: Vec3, offset: f32) -> Vec3 {
        let t = self.tangent(offset);
        if t > 0.0 { tilted(pole, self.out, t) } else { pole }
    }
}

/// Every gait a layout has, slowest first, with what a tick needs to run them.
#[derive(Clone, Debug, PartialEq)]
pub struct GaitSet {
    /// The gaits, by rising Froude threshold.
    pub gaits: Vec<GaitDef>,
    /// Cycles each foot makes per gait cycle: 1, or 2 for a pair much smaller than the
    /// largest (it steps twice as often, as a small dog beside a big one).
    pub rates: Vec<u8>,
    /// Each foot's longest stance travel, metres ([`stance_limit`]).
    pub stance_max: Vec<f32>,
    /// How each foot passes its neighbours on its side ([`passing`]).
    pub passing: Vec<Passing>,
    /// Rest foot positions relative to the root, `(x, z)`.
    pub feet: Vec<Vec2>,
    /// Mean hip height, metres: the `h` of the Froude number.
    pub hip_height: f32,
    /// How each foot's knee turns out round the belly as the foot reaches towards the knee's
    /// side (none here: the build fits it to the body).
    pub knee_tilts: Vec<KneeTilt>,
}

/// One moment's gait figures for a speed: which gait, Froude number, frequency.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cycle {
    /// Index into [`GaitSet::gaits`].
    pub gait: usize,
    /// Froude number of the forward speed.
    pub froude: f32,
    /// Gait cycles per second.
    pub frequency: f32,
    /// The duty factor [`duty_factor`] gives at this speed (each gait clamps it).
    pub duty: f32,
}

/// Stride frequency (cycles per second) at Froude number `fr` for hip height `h`, from
/// Alexander's relative stride length `λ/h = 2.3 · Fr^0.3`: `f = Fr^0.2 · √(g/h) / 2.3`,
/// held at its [`MIN_FR`] value below that.
#[must_use]
pub fn stride_frequency(fr: f32, h: f32) -> f32 {
    fr.max(MIN_FR).powf(0.2) * (G / h.max(1e-3)).sqrt() / 2.3
}

/// Duty factor at Froude number `fr`: `0.55 − 0.2 · log10(Fr / 0.5)`, in `[0.25, 0.8]` (a fit
/// to Alexander & Jayes 1983; see the module docs).
#[must_use]
pub fn duty_factor(fr: f32) -> f32 {
    (0.55 - 0.2 * (fr.max(1e-4) / WALK_RUN_FR).log10()).clamp(0.25, 0.8)
}

/// Froude number of speed `v` at hip height `h`.
#[must_use]
pub fn froude(v: f32, h: f32) -> f32 {
    v * v / (G * h.max(1e-3))
}

/// Wraps a phase difference into `[-0.5, 0.5)`.
#[must_use]
pub fn wrap(d: f32) -> f32 {
    d - floor(d + 0.5)
}

impl GaitSet {
    /// The gaits of a leg layout: one pair (biped walk → run, or hopping); two pairs of
    /// similar steps (lateral-sequence walk → trot → gallop or bound); two pairs of very
    /// different steps (the small pair steps twice per cycle; walk → run, or walk → bound
    /// when the big pair is behind); three pairs (alternating tripod); four or more (a
    /// metachronal wave). Empty for no legs.
    #[must_use]
    pub fn for_legs(legs: &[LegLayout], choice: GaitChoice) -> GaitSet {
        let n = legs.len();
        let pairs = legs.iter().map(|l| l.pair + 1).max().unwrap_or(0);
        let hip_height = if n == 0 { 1.0 } else { legs.iter().map(|l| l.hip_height).sum::<f32>() / n as f32 };
        let pair_step = |p: usize| legs.iter().filter(|l| l.pair == p).map(|l| l.step).fold(0.0, f32::max);
        let biggest = (0..pairs).map(pair_step).fold(0.0, f32::max);
        // A pair with under 60% of the biggest pair's step steps twice per cycle.
        let small = |p: usize| pairs == 2 && pair_step(p) < 0.6 * biggest;
        let rates: Vec<u8> = legs.iter().map(|l| if small(l.pair) { 2 } else { 1 }).collect();
        let phase_of =
            |f: &dyn Fn(&LegLayout) -> f32| -> Vec<f32> { legs.iter().map(|l| f(l).rem_euclid(1.0)).collect() };
        let side = |l: &LegLayout| if l.left { 0.0 } else { 0.5 };
        let walk_duty = (0.55, 0.8);
        let run_duty = (0.3, 0.45);
        let mut gaits = Vec::new();
        match pairs {
            0 => {}
            1 => {
                if choice.hop < HOP_SHARE {
                    gaits.push(GaitDef {
                        name: GaitName::Hop,
                        phases: phase_of(&|_| 0.0),
                        duty: run_duty,
                        from_fr: 0.0,
                    });
                } else {
                    gaits.push(GaitDef {
                        name: GaitName::Walk,
                        phases: phase_of(&side),
                        duty: walk_duty,
                        from_fr: 0.0,
                    });
                    gaits.push(GaitDef {
                        name: GaitName::Run,
                        phases: phase_of(&side),
                        duty: run_duty,
                        from_fr: WALK_RUN_FR,
                    });
                }
            }
            2 if rates.contains(&2) => {
                // Pairs of very different sizes: each pair alternates; the small one twice
                // per cycle, a quarter of its cycle off the big one.
                let alternate = phase_of(&|l| side(l) + if small(l.pair) { 0.25 } else { 0.0 });
                gaits.push(GaitDef { name: GaitName::Walk, phases: alternate.clone(), duty: walk_duty, from_fr: 0.0 });
                let big_behind = pair_step(1) >= pair_step(0);
                if big_behind {
                    // The big hind legs bound together, the small front legs land between.
                    let bound = phase_of(&|l| if small(l.pair) { 0.5 } else { 0.0 });
                    gaits.push(GaitDef { name: GaitName::Bound, phases: bound, duty: run_duty, from_fr: WALK_RUN_FR });
                } else {
                    gaits.push(GaitDef {
                        name: GaitName::Run,
                        phases: alternate,
                        duty: run_duty,
                        from_fr: WALK_RUN_FR,
                    });
                }
            }
            2 => {
                // Hildebrand's conventions, touch-down phases of the hind foot of a side at 0.
                let lead_left = choice.lead < 0.5;
                let walk = phase_of(&|l| match (l.pair, l.left) {
                    (1, true) => 0.0,
                    (0, true) => 0.25,
                    (1, false) => 0.5,
                    _ => 0.75,
                });
                let trot = phase_of(&|l| if (l.pair == 0) == l.left { 0.0 } else { 0.5 });
                gaits.push(GaitDef { name: GaitName::LateralWalk, phases: walk, duty: (0.55, 0.78), from_fr: 0.0 });
                gaits.push(GaitDef { name: GaitName::Trot, phases: trot, duty: (0.36, 0.5), from_fr: WALK_RUN_FR });
                // The leading foot of a pair lands a little after the trailing one.
                let lead = |l: &LegLayout| if l.left == lead_left { 0.1 } else { 0.0 };
                let fast = if choice.bound > 0.5 {
                    GaitDef {
                        name: GaitName::Bound,
                        phases: phase_of(&|l| if l.pair == 1 { 0.0 } else { 0.5 } + 0.5 * lead(l)),
                        duty: (0.25, 0.4),
                        from_fr: TROT_GALLOP_FR,
                    }
                } else {
                    GaitDef {
                        name: GaitName::Gallop,
                        phases: phase_of(&|l| if l.pair == 1 { 0.0 } else { 0.5 } + lead(l)),
                        duty: (0.25, 0.4),
                        from_fr: TROT_GALLOP_FR,
                    }
                };
                gaits.push(fast);
            }
            3 => {
                let tripod = phase_of(&|l| side(l) + if l.pair == 1 { 0.5 } else { 0.0 });
                gaits.push(GaitDef { name: GaitName::Tripod, phases: tripod, duty: (0.5, 0.8), from_fr: 0.0 });
            }
            _ => {
                // The hind foot of a side lands first, the wave runs forward; the right side
                // half a cycle behind the left.
                let k = pairs as f32;
                let wave = phase_of(&|l| (pairs - 1 - l.pair) as f32 / k + side(l));
                // At most one foot of a side in the air at once.
                let lo = (1.0 - 1.0 / k + 0.02).clamp(0.6, 0.9);
                gaits.push(GaitDef { name: GaitName::Wave, phases: wave, duty: (lo, 0.9), from_fr: 0.0 });
            }
        }
        GaitSet {
            gaits,
            rates,
            stance_max: legs
                .iter()
                .map(|l| stance_limit(l.step, l.length, l.hip_to_foot, l.hip_height, l.drop))
                .collect(),
            passing: passing(legs),
            feet: legs.iter().map(|l| l.foot).collect(),
            hip_height,
            knee_tilts: vec![KneeTilt::NONE; legs.len()],
        }
    }

    /// Whether there are gaits (the creature has legs).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.gaits.is_empty()
    }

    /// The gait for Froude number `fr`, coming from gait `current`: a threshold is crossed
    /// only [`HYSTERESIS`] beyond it.
    #[must_use]
    pub fn pick(&self, current: usize, fr: f32) -> usize {
        let mut g = current.min(self.gaits.len().saturating_sub(1));
        while g + 1 < self.gaits.len() && fr > self.gaits[g + 1].from_fr * (1.0 + HYSTERESIS) {
            g += 1;
        }
        while g > 0 && fr < self.gaits[g].from_fr * (1.0 - HYSTERESIS) {
            g -= 1;
        }
        g
    }

    /// The gait without hysteresis, as a steady speed settles on.
    #[must_use]
    pub fn gait_at(&self, fr: f32) -> usize {
        self.gaits.iter().rposition(|g| fr >= g.from_fr).unwrap_or(0)
    }

    /// The duty factor of gait `g` at Froude number `fr`.
    #[must_use]
    pub fn duty(&self, g: usize, fr: f32) -> f32 {
        let (lo, hi) = self.gaits.get(g).map_or((0.5, 0.8), |d| d.duty);
        duty_factor(fr).clamp(lo, hi)
    }

    /// The fastest speed any foot's rest point moves at for forward speed `v` and turn rate
    /// `turn`, each foot's speed divided by its stance limit and rate: the worst foot's
    /// "stances per second needed per unit duty"; the same with a turn's bounds on the
    /// stances ([`turning_limit`]; equal to the first straight ahead); and the same for the
    /// feet that cannot pass their neighbours whole ([`Passing::whole`]) with their stances
    /// within the room between them ([`TURN_ROOM_LEAST`] of their limit at least), or 0 where
    /// none.
    fn stance_load(&self, v: f32, turn: f32) -> (f32, f32, f32) {
        let mut free = 0.0f32;
        let mut worst = 0.0f32;
        let mut stuck = 0.0f32;
        for (((p, &s), &r), pass) in self.feet.iter().zip(&self.stance_max).zip(&self.rates).zip(&self.passing) {
            // Velocity of a point at (x, z) on a body moving at v along +z and turning at
            // `turn` about +y: (turn·z, v − turn·x).
            let w = Vec2::new(turn * p.y, v - turn * p.x);
            let u = w.length();
            free = free.max(u / (s.max(1e-4) * f32::from(r)));
            worst = worst.max(u / (turning_limit(s, pass, w).max(1e-4) * f32::from(r)));
            if !pass.whole && pass.room.is_finite() {
                stuck = stuck.max(u / (room_bound(s, pass.room).max(1e-4) * f32::from(r)));
            }
        }
        (free, worst, stuck)
    }

    /// The gait cycle at forward speed `v` and turn rate `turn`, in gait `g` (from
    /// [`GaitSet::pick`] or [`GaitSet::gait_at`]): Alexander's frequency, raised where a foot's
    /// stance would exceed its limit; where that makes swings shorter than the shortest swing,
    /// the duty factor falls (to its gait's lowest) so that swings keep their time. Turning,
    /// the stances keep within the room to a neighbour and across to the other foot of a pair
    /// too ([`turning_limit`]), but only as far as every swing keeps the shortest swing's time
    /// with the duty down to the gait's lowest: where the legs cannot step that fast (a small
    /// many-legged walker turning on the spot), they step as fast as they can. Feet that cannot
    /// pass their neighbours whole ([`Passing::whole`]) keep their stances within the room
    /// between them too, but only as far as every swing keeps the shortest swing's time with
    /// the duty down to the gait's lowest (and at least [`STUCK_DUTY_LEAST`]): where the legs
    /// cannot step that fast the feet meet as before, and the bound never makes a cycle
    /// infeasible that was not, so the top speed stays.
    #[must_use]
    pub fn cycle_in(&self, g: usize, v: f32, turn: f32) -> Cycle {
        self.cycle_with(g, v, turn, true)
    }

    /// [`GaitSet::cycle_in`], with the bound for feet that cannot pass whole or without it.
    fn cycle_with(&self, g: usize, v: f32, turn: f32, stuck_bound: bool) -> Cycle {
        let h = self.hip_height;
        let fr = froude(v, h);
        let (free, turning, stuck) = self.stance_load(v, turn);
        let lo = self.gaits.get(g).map_or(0.5, |d| d.duty.0);
        let rate = f32::from(self.rates.iter().copied().max().unwrap_or(1));
        let shortest = self.shortest_swing();
        // With f = duty · load, a swing lasts (1 − duty) / (rate · duty · load): at least the
        // shortest swing for duty ≤ 1 / (1 + shortest · rate · load), so for load up to
        // (1 − duty) / (duty · rate · shortest).
        let fits = |load: f32| 1.0 / (1.0 + shortest * rate * load);
        let most = |duty: f32| (1.0 - duty) / (duty * rate * shortest);
        // A turn's bounds step no faster than the swings allow at the lowest duty (and leave a
        // cycle that was already too fast as it was).
        let load = if turning > free { turning.min(most(lo)).max(free) } else { turning };
        // And at Alexander's own frequency f0, a swing lasts (1 − duty) / (rate · f0).
        let f0 = stride_frequency(fr, h);
        let fits0 = 1.0 - shortest * rate * f0;
        let mut duty = self.duty(g, fr).min(fits(load)).min(fits0).max(lo);
        let mut load = load;
        if stuck_bound && stuck > load {
            // Feet that cannot pass whole step shorter only as far as their swings keep the
            // shortest swing's time with the duty down to its floor.
            let floor = lo.max(STUCK_DUTY_LEAST).min(duty);
            load = stuck.min(most(floor)).max(load);
            duty = duty.min(fits(load)).max(floor);
        }
        // Short-legged creatures at their gait's lowest duty slow their clock below
        // Alexander's where their swings would be too short.
        let f_swing = (1.0 - duty) / (rate * shortest);
        let f = f0.min(f_swing).max(duty * load);
        Cycle { gait: g, froude: fr, frequency: f, duty }
    }

    /// The steady cycle at speed `v` and turn rate `turn` (no hysteresis).
    #[must_use]
    pub fn cycle(&self, v: f32, turn: f32) -> Cycle {
        self.cycle_in(self.gait_at(froude(v, self.hip_height)), v, turn)
    }

    /// The shortest swing of these legs, seconds: `SWING_MIN · √(h/g)`, at least
    /// [`SWING_FLOOR`].
    #[must_use]
    pub fn shortest_swing(&self) -> f32 {
        (SWING_MIN * (self.hip_height / G).sqrt()).max(SWING_FLOOR)
    }

    /// Whether the legs can keep up at this cycle: every swing lasts at least
    /// [`GaitSet::shortest_swing`].
    #[must_use]
    pub fn feasible(&self, c: &Cycle) -> bool {
        let min_swing = self.shortest_swing();
        let rate = f32::from(self.rates.iter().copied().max().unwrap_or(1));
        let swing = (1.0 - c.duty) / (rate * c.frequency);
        swing >= 0.999 * min_swing && self.leg_turn(c) <= MAX_LEG_TURN
    }

    /// How fast a swinging leg turns on average in cycle `c`, radians per second: the foot
    /// goes back to front through its stance length in its swing time, over the hip height.
    #[must_use]
    pub fn leg_turn(&self, c: &Cycle) -> f32 {
        let rate = f32::from(self.rates.iter().copied().max().unwrap_or(1));
        let swing = (1.0 - c.duty) / (rate * c.frequency);
        let v = (c.froude * G * self.hip_height).sqrt();
        v * c.duty / c.frequency / swing.max(1e-6) / self.hip_height.max(1e-3)
    }

    /// The fastest straight speed up to which every speed is feasible, m/s (at most that of
    /// `Fr = 6`): the first infeasible speed of a scan, refined by bisection.
    #[must_use]
    pub fn top_speed(&self) -> f32 {
        let h = self.hip_height;
        let vmax = (6.0 * G * h).sqrt();
        if self.is_empty() {
            return vmax;
        }
        let steps = 120;
        let Some(k) = (1..=steps).find(|&k| !self.feasible(&self.cycle(vmax * k as f32 / steps as f32, 0.0))) else {
            return vmax;
        };
        let (mut lo, mut hi) = (vmax * (k - 1) as f32 / steps as f32, vmax * k as f32 / steps as f32);
        for _ in 0..30 {
            let mid = 0.5 * (lo + hi);
            if self.feasible(&self.cycle(mid, 0.0)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// Speed at Froude number `fr`.
    #[must_use]
    pub fn speed_at(&self, fr: f32) -> f32 {
        (fr * G * self.hip_height).sqrt()
    }

    /// The speed of the fastest comfortable gait: the last gait, at a Froude number a little
    /// above its threshold, no faster than a mean leg turn of [`COMFORT_LEG_TURN`] (trotters at 1.2, gallopers and bounders at 2.9, bipeds run or hop
    /// at 1.2, tripods at 0.8, waves at 0.4), within the top speed. The leg turn is taken
    /// without the bound for feet that cannot pass whole, which only lowers it (its shorter
    /// stances come with a lower duty), so that the bound changes how a walker steps at its
    /// speeds, not the speeds.
    #[must_use]
    pub fn run_speed(&self) -> f32 {
        let Some(last) = self.gaits.last() else {
            return 0.0;
        };
        let fr = match last.name {
            GaitName::Gallop | GaitName::Bound if self.gaits.len() == 3 => 2.9,
            GaitName::Tripod => 0.8,
            GaitName::Wave => 0.4,
            _ => 1.2,
        };
        let top = 0.85 * self.top_speed();
        let want = self.speed_at(fr).min(top);
        // Within the comfortable leg turn: the first speed of a scan beyond it.
        let steps = 100;
        (1..=steps)
            .map(|k| want * k as f32 / steps as f32)
            .take_while(|&v| {
                let c = self.cycle_with(self.gait_at(froude(v, self.hip_height)), v, 0.0, false);
                self.leg_turn(&c) <= COMFORT_LEG_TURN
            })
            .last()
            .unwrap_or(0.0)
    }

    /// The beats of gait `g` with duty factor `duty` (from [`GaitSet::cycle_in`]), written
    /// into `out` (one per foot).
    pub fn beats(&self, g: usize, duty: f32, out: &mut [Beat]) {
        if let Some(def) = self.gaits.get(g) {
            for (b, &p) in out.iter_mut().zip(&def.phases) {
                *b = Beat { phase: p, duty };
            }
        }
    }
}

/// Blends beats `from` towards `to` by `t` in `[0, 1]` into `out`: phases the short way round
/// the cycle, duties linearly.
pub fn blend(from: &[Beat], to: &[Beat], t: f32, out: &mut [Beat]) {
    for ((o, a), b) in out.iter_mut().zip(from).zip(to) {
        *o = Beat { phase: frac(a.phase + wrap(b.phase - a.phase) * t), duty: a.duty + (b.duty - a.duty) * t };
    }
}

/// The phase in its own cycle, `[0, 1)`, of a foot with `beat` making `rate` cycles per gait
/// cycle, at gait phase `phi`: 0 when it touches down.
#[must_use]
pub fn foot_phase(beat: Beat, rate: f32, phi: f32) -> f32 {
    frac(rate * phi - beat.phase)
}

/// `x`'s place in its cycle, `[0, 1)`: `x.rem_euclid(1.0)` (the same value) without the
/// software remainder it calls, and with a tiny negative, which rounds up to 1.0, taken as 0.
#[inline]
#[must_use]
pub fn frac(x: f32) -> f32 {
    let f = x - floor(x);
    if f >= 1.0 { 0.0 } else { f }
}

/// `x.floor()`, the same value for every `x` (signed zeros, infinities and NaN included),
/// inline: a baseline x86-64 build has no rounding instruction and calls a software `floorf`,
/// a few times per leg per tick.
#[inline]
#[must_use]
pub fn floor(x: f32) -> f32 {
    // Under 2²³ in size a float fits an `i32` and may have a fraction; from there on it is
    // whole (or not a number).
    if x.abs() < 8_388_608.0 {
        let t = x as i32 as f32;
        // The sign carries over for -0.0 (whose truncation is +0.0); other results already
        // have `x`'s sign.
        (if t > x { t - 1.0 } else { t }).copysign(x)
    } else {
        x
    }
}

/// `x.fract()` (`x − x.trunc()`), the same value for every `x`, without the software
/// `truncf` (see [`floor`]).
#[inline]
#[must_use]
pub fn fract(x: f32) -> f32 {
    let t = if x.abs() < 8_388_608.0 { (x as i32 as f32).copysign(x) } else { x };
    x - t
}

/// Whether a foot with `beat`, making `rate` cycles per gait cycle, is planted at gait phase
/// `phi` by the gait's definition.
#[must_use]
pub fn planted_at(beat: Beat, rate: u8, phi: f32) -> bool {
    foot_phase(beat, f32::from(rate), phi) < beat.duty
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_knee_tilt_turns_the_pole_out_smoothly_as_the_foot_reaches_on() {
        let t =
            KneeTilt { along: Vec3::Z, out: Vec3::NEG_X, from: 0.1, per: 10.0, tan: [0.0, 0.0, 0.2, 0.6, 1.0, 1.0] };
        assert!(t.any() && !KneeTilt::NONE.any());
        // Behind the rest foot and at it: none; between samples: linear; beyond: the last.
        assert_eq!(t.tangent(-1.0), 0.0);
        assert_eq!(t.tangent(0.1), 0.0);
        assert!((t.tangent(0.35) - 0.4).abs() < 1e-6, "{}", t.tangent(0.35));
        assert_eq!(t.tangent(5.0), 1.0);
        let mut last = 0.0;
        for k in 0..200 {
            let x = -0.2 + 0.005 * k as f32;
            let now = t.tangent(x);
            assert!(now >= last && now - last <= 0.4 * 0.005 * 10.0 + 1e-6, "{x}: {last} -> {now}");
            last = now;
        }
        // The pole turns out (a right leg's out is -x) by the tilt's angle, and stays a unit.
        let p = t.pole(Vec3::Z, 0.5);
        assert!((p.length() - 1.0).abs() < 1e-6 && p.x < 0.0, "{p}");
        assert!((p.x.abs().atan2(p.z) - 1.0f32.atan()).abs() < 1e-5, "{p}");
        assert_eq!(t.pole(Vec3::Z, 0.0), Vec3::Z);
    }

    #[test]
    fn frac_is_the_euclidean_remainder() {
        for k in -4000..4000 {
            let x = k as f32 * 0.01337 + 1e-3 * (k as f32).sin();
            let (a, b) = (frac(x), x.rem_euclid(1.0));
            assert!((0.0..1.0).contains(&a), "{x}: {a}");
            assert!(a == b || (b == 1.0 && a == 0.0), "{x}: {a} against {b}");
        }
        assert_eq!(frac(-1e-9), 0.0);
    }

    #[test]
    fn floor_and_fract_match_the_standard_ones_bit_for_bit() {
        let mut xs = vec![0.0f32, -0.0, 0.5, -0.5, 1.0, -1.0, 1e-45, -1e-45, 8_388_607.5, -8_388_607.5];
        xs.extend([8_388_608.0, -8_388_608.0, 1e30, -1e30, f32::MAX, f32::MIN, f32::INFINITY]);
        xs.extend([f32::NEG_INFINITY, f32::NAN, 2_147_483_648.0, -2_147_483_904.0, 0.999_999_94, -0.999_999_94]);
        xs.extend((-20000..20000).map(|k| k as f32 * 0.013_37 + 1e-3 * (k as f32).sin()));
        xs.extend((0..2000).map(|k| f32::from_bits(0x3f00_0000 + k * 0x0012_3457)));
        xs.extend((0..2000).map(|k| -f32::from_bits(0x3f00_0000 + k * 0x0012_3457)));
        for x in xs {
            assert_eq!(floor(x).to_bits(), x.floor().to_bits(), "floor {x}");
            assert_eq!(fract(x).to_bits(), x.fract().to_bits(), "fract {x}");
        }
    }

    fn layout(steps: &[f32]) -> Vec<LegLayout> {
        let n = steps.len();
        let mut v = Vec::new();
        for (p, &s) in steps.iter().enumerate() {
            for left in [true, false] {
                let x = if left { 0.3 } else { -0.3 };
                let z = 0.5 - p as f32 / n.max(1) as f32;
                v.push(LegLayout {
                    pair: p,
                    left,
                    step: s,
                    length: 0.55,
                    hip_to_foot: glam::Vec3::new(0.0, -0.5, 0.0),
                    drop: 0.0,
                    foot: Vec2::new(x, z),
                    hip_height: 0.5,
                    reach: (0.0, 0.0),
                    width: 0.0,
                    inward: f32::INFINITY,
                });
            }
        }
        v
    }

    const WALKER: GaitChoice = GaitChoice { hop: 0.9, bound: 0.2, lead: 0.2 };

    /// Whether cycle `c` steps as fast as the legs can, or faster: the duty at its gait's
    /// lowest and the swings as short as they may be, or shorter.
    fn at_fastest(set: &GaitSet, c: &Cycle) -> bool {
        let rate = f32::from(set.rates.iter().copied().max().unwrap_or(1));
        let swing = (1.0 - c.duty) / (rate * c.frequency);
        (c.duty - set.gaits[c.gait].duty.0).abs() < 1e-6 && swing <= (1.0 + 1e-3) * set.shortest_swing()
    }

    fn phases(set: &GaitSet, g: usize) -> Vec<f32> {
        set.gaits[g].phases.clone()
    }

    fn close(a: &[f32], b: &[f32]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| wrap(x - y).abs() < 1e-5)
    }

    #[test]
    fn biped_walks_then_runs_with_a_flight_phase() {
        let set = GaitSet::for_legs(&layout(&[0.3]), WALKER);
        let names: Vec<GaitName> = set.gaits.iter().map(|g| g.name).collect();
        assert_eq!(names, [GaitName::Walk, GaitName::Run]);
        assert!(close(&phases(&set, 0), &[0.0, 0.5]), "feet half a cycle apart");
        assert!(set.duty(0, 0.2) > 0.5, "walking: always a foot down");
        assert!(set.duty(1, 1.0) < 0.5, "running: both feet up between steps");
        // Both feet in the air at some phase of the run, never in the walk.
        let mut out = [Beat { phase: 0.0, duty: 0.0 }; 2];
        set.beats(1, set.duty(1, 1.0), &mut out);
        let flight = (0..100).any(|i| out.iter().all(|&b| !planted_at(b, 1, i as f32 / 100.0)));
        assert!(flight);
        set.beats(0, set.duty(0, 0.2), &mut out);
        assert!((0..100).all(|i| out.iter().any(|&b| planted_at(b, 1, i as f32 / 100.0))));
        assert_eq!(set.gait_at(0.3), 0);
        assert_eq!(set.gait_at(0.6), 1);
    }

    #[test]
    fn hopper_moves_both_feet_together() {
        let set = GaitSet::for_legs(&layout(&[0.3]), GaitChoice { hop: 0.1, ..WALKER });
        assert_eq!(set.gaits.len(), 1);
        assert_eq!(set.gaits[0].name, GaitName::Hop);
        assert!(close(&phases(&set, 0), &[0.0, 0.0]));
        assert!(set.duty(0, 1.0) < 0.5);
    }

    #[test]
    fn quadruped_walks_in_lateral_sequence_then_trots_then_gallops_or_bounds() {
        let legs = layout(&[0.3, 0.3]);
        let set = GaitSet::for_legs(&legs, WALKER);
        let names: Vec<GaitName> = set.gaits.iter().map(|g| g.name).collect();
        assert_eq!(names, [GaitName::LateralWalk, GaitName::Trot, GaitName::Gallop]);
        // Feet: LF, RF, LH, RH. Lateral sequence LH 0, LF ¼, RH ½, RF ¾.
        assert!(close(&phases(&set, 0), &[0.25, 0.75, 0.0, 0.5]));
        let d = set.duty(0, 0.1);
        assert!((0.6..=0.78).contains(&d), "walk duty {d}");
        // Trot: diagonals LF+RH, RF+LH in phase, half a cycle apart.
        let t = phases(&set, 1);
        assert!(wrap(t[0] - t[3]).abs() < 1e-6 && wrap(t[1] - t[2]).abs() < 1e-6);
        assert!((wrap(t[0] - t[1]).abs() - 0.5).abs() < 1e-6);
        // Gallop: the leading (left) legs land after the trailing ones of each pair.
        let g = phases(&set, 2);
        assert!(wrap(g[0] - g[1]) > 0.05 && wrap(g[2] - g[3]) > 0.05, "{g:?}");
        assert!(set.duty(2, 3.0) < set.duty(1, 1.0), "duty falls with speed");
        let b = GaitSet::for_legs(&legs, GaitChoice { bound: 0.9, ..WALKER });
        assert_eq!(b.gaits[2].name, GaitName::Bound);
        let p = phases(&b, 2);
        assert!(wrap(p[2] - p[3]).abs() < 0.06 && (wrap(p[0] - p[2]).abs() - 0.5).abs() < 0.1, "{p:?}");
        assert_eq!(set.gait_at(0.3), 0);
        assert_eq!(set.gait_at(1.0), 1);
        assert_eq!(set.gait_at(3.0), 2);
    }

    #[test]
    fn small_front_legs_step_twice_and_big_hind_legs_bound() {
        let set = GaitSet::for_legs(&layout(&[0.1, 0.4]), WALKER);
        assert_eq!(set.rates, [2, 2, 1, 1]);
        assert_eq!(set.gaits.last().unwrap().name, GaitName::Bound);
        let p = phases(&set, 1);
        assert!(wrap(p[2] - p[3]).abs() < 1e-6, "hind legs together");
        // Each small foot's stance covers half as much ground: the frequency need not rise.
        let slow = set.cycle(0.5, 0.0);
        let same = GaitSet::for_legs(&layout(&[0.1, 0.1]), WALKER).cycle(0.5, 0.0);
        assert!(slow.frequency < same.frequency);
    }

    #[test]
    fn hexapod_tripods_and_many_legs_wave() {
        let set = GaitSet::for_legs(&layout(&[0.3, 0.3, 0.3]), WALKER);
        assert_eq!(set.gaits.len(), 1);
        assert_eq!(set.gaits[0].name, GaitName::Tripod);
        // L0, R1, L2 together; R0, L1, R2 half a cycle later.
        assert!(close(&phases(&set, 0), &[0.0, 0.5, 0.5, 0.0, 0.0, 0.5]));
        for pairs in 4..=6 {
            let set = GaitSet::for_legs(&layout(&vec![0.3; pairs]), WALKER);
            assert_eq!(set.gaits[0].name, GaitName::Wave);
            let p = phases(&set, 0);
            for k in 0..pairs - 1 {
                // Each left foot lands 1/pairs of a cycle after the one behind it.
                let d = wrap(p[2 * k] - p[2 * (k + 1)]);
                assert!((d - 1.0 / pairs as f32).abs() < 1e-5, "{pairs} pairs: {p:?}");
                assert!((wrap(p[2 * k + 1] - p[2 * k]).abs() - 0.5).abs() < 1e-5);
            }
            // At most one foot of a side in the air at once.
            let duty = set.duty(0, 0.3);
            let beats: Vec<Beat> = p.iter().map(|&phase| Beat { phase, duty }).collect();
            for i in 0..200 {
                let phi = i as f32 / 200.0;
                let up = (0..pairs).filter(|&k| !planted_at(beats[2 * k], 1, phi)).count();
                assert!(up <= 1, "{pairs} pairs at {phi}: {up} left feet up");
            }
        }
        assert!(GaitSet::for_legs(&[], WALKER).is_empty());
    }

    #[test]
    fn stride_grows_and_duty_falls_with_speed() {
        let h = 0.5;
        let mut last = (0.0, 1.0);
        for i in 1..40 {
            let fr = 0.1 * i as f32;
            let v = (fr * G * h).sqrt();
            let f = stride_frequency(fr, h);
            let stride = v / f;
            assert!((stride / h - 2.3 * fr.powf(0.3)).abs() < 1e-3, "Alexander's stride at Fr {fr}");
            assert!(stride > last.0 && duty_factor(fr) <= last.1);
            last = (stride, duty_factor(fr));
        }
        assert!((duty_factor(0.05) - 0.75).abs() < 0.01 && (duty_factor(0.5) - 0.55).abs() < 1e-6);
    }

    #[test]
    fn stance_stays_within_the_legs_and_top_speed_is_finite() {
        let set = GaitSet::for_legs(&layout(&[0.2, 0.2]), WALKER);
        let r = 0.95f32 * 0.55;
        assert!((set.stance_max[0] - 2.0 * (r * r - 0.25).sqrt()).abs() < 1e-5);
        let down = glam::Vec3::new(0.0, -0.54, 0.0);
        assert_eq!(stance_limit(0.2, 0.55, down, 0.5, 0.0), 0.9 * 0.2, "a stretched leg: most of its step");
        let lowered = stance_limit(0.2, 0.55, down, 0.5, 0.05);
        assert!((lowered - 2.0 * (r * r - 0.49f32 * 0.49).sqrt()).abs() < 1e-5, "lowering the body helps: {lowered}");
        assert_eq!(
            stance_limit(0.2, 0.55, glam::Vec3::new(0.0, -0.3, 0.0), 0.25, 0.0),
            0.25,
            "a short hip: its height"
        );
        // A foot ahead of its hip has less room in front.
        let ahead = stance_limit(0.1, 0.55, glam::Vec3::new(0.0, -0.4, 0.1), 0.5, 0.0);
        assert!((ahead - 2.0 * ((r * r - 0.16).sqrt() - 0.1)).abs() < 1e-5, "{ahead}");
        for v in [0.0, 0.3, 1.0, 2.0] {
            for turn in [0.0, 0.9] {
                let c = set.cycle(v, turn);
                let u = Vec2::new(turn * 0.5, v + turn * 0.3).length();
                let stance = u * c.duty / c.frequency;
                assert!(stance <= set.stance_max[0] + 1e-4, "v {v} turn {turn}: stance {stance}");
            }
        }
        let top = set.top_speed();
        assert!(top > 0.3 && top.is_finite(), "{top}");
        assert!((1..=99).all(|k| set.feasible(&set.cycle(0.01 * k as f32 * top, 0.0))));
        assert!(!set.feasible(&set.cycle(1.01 * top, 0.0)));
        assert!(set.run_speed() <= top);
    }

    #[test]
    fn turning_stances_keep_within_the_room_to_a_neighbour() {
        // Two pairs 0.5 apart along the body, each foot reaching 0.15 either way: 0.125 of
        // room between neighbours, less than the legs' stance limit.
        let mut legs = layout(&[0.2, 0.2]);
        for l in &mut legs {
            l.reach = (0.15, 0.15);
            l.foot.y -= 0.25;
        }
        let set = GaitSet::for_legs(&legs, WALKER);
        let room = set.passing[0].room;
        assert!(room.is_finite() && room < set.stance_max[0], "room {room}, limit {}", set.stance_max[0]);
        // Feet without width pass each other whole.
        assert!(set.passing.iter().all(|p| p.whole), "{:?}", set.passing);
        // The same legs with nothing beside them on either side.
        let mut alone = set.clone();
        for p in &mut alone.passing {
            (p.room, p.across) = (f32::INFINITY, f32::INFINITY);
        }
        for v in [0.2, 0.4, 0.8] {
            // Straight ahead the room does not count: the feet pass aside.
            assert_eq!(set.cycle(v, 0.0), alone.cycle(v, 0.0), "v {v}");
            for turn in [0.9, -0.9] {
                let c = set.cycle(v, turn);
                assert!(c.frequency > alone.cycle(v, turn).frequency, "v {v} turn {turn}: a faster clock");
                // Every stance keeps within its bound, or else the legs step as fast as they
                // can: the duty at its gait's lowest and every swing as short as it may be.
                let fastest = at_fastest(&set, &c);
                let mut held = 0;
                for ((p, &limit), pass) in set.feet.iter().zip(&set.stance_max).zip(&set.passing) {
                    let w = Vec2::new(turn * p.y, v - turn * p.x);
                    let stance = w.length() * c.duty / c.frequency;
                    let within = stance <= turning_limit(limit, pass, w) + 1e-5
                        && (w.x.abs() < TURN_ROOM_SIDEWAYS * w.length()
                            || stance <= room.max(TURN_ROOM_LEAST * limit) + 1e-5);
                    assert!(within || fastest, "v {v} turn {turn}: stance {stance} ({c:?})");
                    held += usize::from(within);
                }
                assert!(set.feasible(&c), "v {v} turn {turn}: {c:?}");
                assert!(v > 0.2 || held == set.feet.len(), "v {v} turn {turn}: the legs can step that fast");
            }
        }
        // The bound comes in with the sideways share of the speed, without a step.
        let limit = set.stance_max[0];
        let pass = Passing { across: f32::INFINITY, ..set.passing[0] };
        assert_eq!(turning_limit(limit, &pass, Vec2::new(0.0, 1.0)), limit);
        let free = Passing { room: f32::INFINITY, ..pass };
        assert_eq!(turning_limit(limit, &free, Vec2::new(1.0, 1.0)), limit);
        let mut last = limit;
        for k in 1..=100 {
            let l = turning_limit(limit, &pass, Vec2::new(0.002 * k as f32, 1.0));
            assert!(l <= last && last - l <= 0.03 * limit, "{k}: {l} after {last}");
            last = l;
        }
        assert!((last - room.max(TURN_ROOM_LEAST * limit)).abs() < 1e-6, "{last}");
    }

    #[test]
    fn a_turning_pairs_feet_keep_the_room_across_between_them() {
        // Two pairs 0.2 apart across and 3 apart along the body, feet 0.03 wide: 0.2 less
        // twice 0.06 across between each pair's feet, and nothing along the body in the way.
        let mut legs = layout(&[0.2, 0.2]);
        for l in &mut legs {
            l.foot.x = if l.left { 0.1 } else { -0.1 };
            l.foot.y = if l.pair == 0 { 1.5 } else { -1.5 };
            l.width = 0.03;
        }
        let set = GaitSet::for_legs(&legs, WALKER);
        for p in &set.passing {
            assert!((p.across - (0.2 - PASS_WIDTH * 0.06)).abs() < 1e-6, "{p:?}");
            assert!(!p.room.is_finite() || p.room > set.stance_max[0], "{p:?}");
        }
        // The same legs far apart across.
        let mut wide = set.clone();
        for p in &mut wide.passing {
            p.across = f32::INFINITY;
        }
        for v in [0.2, 0.4, 0.8] {
            // Straight ahead nothing moves the feet sideways.
            assert_eq!(set.cycle(v, 0.0), wide.cycle(v, 0.0), "v {v}");
            for turn in [0.5, -0.5] {
                let (c, free) = (set.cycle(v, turn), wide.cycle(v, turn));
                let mut bound = false;
                for ((p, &limit), pass) in set.feet.iter().zip(&set.stance_max).zip(&set.passing) {
                    let w = Vec2::new(turn * p.y, v - turn * p.x);
                    let stance = w.length() * c.duty / c.frequency;
                    let sideways = stance * w.x.abs() / w.length();
                    // Its sideways travel keeps within the room across, as far as its stance
                    // may shorten and the legs step that fast.
                    assert!(
                        sideways <= pass.across + 1e-5
                            || stance <= TURN_ROOM_LEAST * limit + 1e-5
                            || at_fastest(&set, &c),
                        "v {v} turn {turn}: sideways {sideways} of {stance}"
                    );
                    let free_stance = w.length() * free.duty / free.frequency;
                    bound |= free_stance * w.x.abs() / w.length() > pass.across + 1e-5;
                }
                // Where the free pair would come together, the clock runs faster (unless it
                // already ran as fast as the legs can).
                assert!(
                    !bound || c.frequency > free.frequency || at_fastest(&set, &free),
                    "v {v} turn {turn}: {c:?} against {free:?}"
                );
                assert!(bound || c == free, "v {v} turn {turn}");
                assert!(set.feasible(&c) || !wide.feasible(&free), "v {v} turn {turn}");
            }
        }
        assert!(set.cycle(0.4, 0.5).frequency > wide.cycle(0.4, 0.5).frequency, "the bound is met");
        // Only how it steps in a turn changes: the speeds stay.
        assert_eq!(set.top_speed(), wide.top_speed());
        assert_eq!(set.run_speed(), wide.run_speed());
    }

    #[test]
    fn a_pair_steps_out_for_half_the_sideways_travel_beyond_the_room_across() {
        let left = Passing { room: f32::INFINITY, out: 0.0, whole: true, across: 0.1, spread: 0.04 };
        let right = Passing { spread: -0.04, ..left };
        let leg = 0.5;
        let slack = SPREAD_SLACK * leg;
        for p in [left, right] {
            // Within the room across (and its slack), the foot stays where it was.
            for sideways in [0.0, 0.05, 0.1, 0.1 + 0.9 * slack] {
                assert_eq!(p.spread_for(sideways, leg), 0.0, "{sideways}");
            }
            // Beyond it, each foot takes half of the rest, outward, as far as it may.
            let x = p.spread_for(0.15, leg);
            assert!((x.abs() - 0.5 * (0.05 - slack)).abs() < 1e-6 && x.signum() == p.spread.signum(), "{x}");
            assert_eq!(p.spread_for(1.0, leg), p.spread);
            // Smoothly: no step as the turn tightens.
            let mut last = 0.0f32;
            for k in 0..=400 {
                let x = p.spread_for(0.0005 * k as f32, leg).abs();
                assert!(x >= last && x - last <= 0.0005, "{k}: {x} after {last}");
                last = x;
            }
        }
        // A foot that cannot reach out stays.
        assert_eq!(Passing { spread: 0.0, ..left }.spread_for(1.0, leg), 0.0);
    }

    #[test]
    fn feet_that_cannot_pass_whole_step_short_at_the_same_speeds() {
        // Two pairs 0.5 apart, each foot reaching 0.15 either way and 0.04 wide, legs that
        // cannot reach out (stretched) or in (nothing inside): the hind feet cannot pass the
        // front ones, with 0.125 of room between them.
        let mut legs = layout(&[0.2, 0.2]);
        for l in &mut legs {
            (l.reach, l.width, l.inward) = ((0.15, 0.15), 0.04, 0.0);
            l.foot.y -= 0.25;
        }
        let set = GaitSet::for_legs(&legs, WALKER);
        assert!(set.passing.iter().all(|p| !p.whole), "{:?}", set.passing);
        let room = set.passing[0].room;
        let limit = set.stance_max[0];
        assert!(room < limit, "room {room}, limit {limit}");
        // The same legs if they could pass.
        let mut passing = set.clone();
        for p in &mut passing.passing {
            p.whole = true;
        }
        let shortest = set.shortest_swing();
        for k in 1..=20 {
            let v = 0.05 * k as f32;
            let (c, free) = (set.cycle(v, 0.0), passing.cycle(v, 0.0));
            assert!(c.frequency >= free.frequency && c.duty <= free.duty, "v {v}: {c:?} against {free:?}");
            let lo = set.gaits[c.gait].duty.0.max(STUCK_DUTY_LEAST).min(free.duty);
            assert!(c.duty >= lo - 1e-6, "v {v}: duty {} below {lo}", c.duty);
            // The stance keeps within the room, or else every swing takes the shortest time at
            // the lowest duty: the legs step as fast as they may.
            let stance = v * c.duty / c.frequency;
            let swing = (1.0 - c.duty) / c.frequency;
            let bound = room.max(TURN_ROOM_LEAST * limit);
            assert!(
                stance <= bound.max(free.duty * v / free.frequency).min(limit) + 1e-5
                    && (stance <= bound + 1e-5 || (c.duty - lo).abs() < 1e-6 && swing >= 0.999 * shortest),
                "v {v}: stance {stance}, swing {swing} ({c:?})"
            );
            assert!(set.feasible(&c) || !passing.feasible(&free), "v {v}");
        }
        // Only how it steps changes: the speeds stay.
        assert_eq!(set.top_speed(), passing.top_speed());
        assert_eq!(set.run_speed(), passing.run_speed());
        assert!(set.cycle(0.3, 0.0).frequency > passing.cycle(0.3, 0.0).frequency, "a quicker step");
    }

    #[test]
    fn hind_feet_pass_front_feet_aside_once_stances_fill_the_room_between() {
        // Two pairs 0.5 apart, feet 0.05 long either way and 0.04 wide, legs bent enough to
        // reach out to the side.
        let mut legs = layout(&[0.3, 0.3]);
        for l in &mut legs {
            (l.reach, l.width, l.hip_to_foot) = ((0.05, 0.05), 0.04, glam::Vec3::new(0.0, -0.4, 0.0));
        }
        let p = passing(&legs);
        let room = 0.5 - 0.1 - PASS_CLEARANCE * 0.1;
        for q in &p {
            assert!((q.room - room).abs() < 1e-6, "{q:?}");
        }
        // The front feet stay; the hind feet move inside (nearer under the hip) by the width
        // they need, the left one to -x, the right one to +x.
        assert_eq!((p[0].out, p[1].out), (0.0, 0.0));
        let need = PASS_WIDTH * 0.08;
        assert!((p[2].out + need).abs() < 1e-6 && (p[3].out - need).abs() < 1e-6, "{p:?}");
        // No move for short stances, all of it once a stance fills the room, smooth between.
        assert_eq!(p[2].offset(0.99 * PASS_START * room), 0.0);
        assert!((p[2].offset(room) - p[2].out).abs() < 1e-6 && (p[2].offset(2.0 * room) - p[2].out).abs() < 1e-6);
        let mut last = 0.0f32;
        for i in 0..=100 {
            let o = p[2].offset(room * (PASS_START + (1.0 - PASS_START) * i as f32 / 100.0)).abs();
            assert!(o >= last && o - last < 0.05 * need, "{i}: {o} after {last}");
            last = o;
        }
        // A belly in the way: they go outside instead, within the leg's reach.
        for l in &mut legs {
            l.inward = 0.0;
        }
        let p = passing(&legs);
        assert!((p[2].out - need).abs() < 1e-6 && (p[3].out + need).abs() < 1e-6, "{p:?}");
        // Neither whole: the hind feet (0.1 outside the front ones, 0.06 wide) can go 0.1 in
        // and not out (straight legs), so going in would put them on the front feet's line; the
        // front feet go in instead, by what the pair needs as far as they may help.
        let mut legs = layout(&[0.3, 0.3]);
        for l in &mut legs {
            (l.reach, l.width) = ((0.05, 0.05), 0.06);
            if l.pair == 1 {
                (l.foot.x, l.inward) = (l.foot.x * 4.0 / 3.0, 0.1);
            }
        }
        let p = passing(&legs);
        let need = (PASS_WIDTH * 0.12 - 0.1).min(PASS_HELP * 0.55);
        assert_eq!((p[2].out, p[3].out), (0.0, 0.0), "{p:?}");
        assert!((p[0].out + need).abs() < 1e-6 && (p[1].out - need).abs() < 1e-6, "{p:?}");
        // The front feet can go in only a little: as far as they can, still farther apart
        // than standing.
        for l in &mut legs {
            if l.pair == 0 {
                l.inward = 0.05;
            }
        }
        let p = passing(&legs);
        assert!((p[0].out + 0.05).abs() < 1e-6 && (p[1].out - 0.05).abs() < 1e-6 && p[2].out == 0.0, "{p:?}");
        // One pair: nothing to pass.
        let one = passing(&layout(&[0.3]));
        assert!(one.iter().all(|q| q.out == 0.0 && q.room.is_infinite()));
    }

    #[test]
    fn hysteresis_and_blends_are_continuous() {
        let set = GaitSet::for_legs(&layout(&[0.3, 0.3]), WALKER);
        assert_eq!(set.pick(0, 0.52), 0, "just above the threshold: stays");
        assert_eq!(set.pick(0, 0.6), 1);
        assert_eq!(set.pick(1, 0.48), 1, "just below: stays");
        assert_eq!(set.pick(1, 0.4), 0);
        assert_eq!(set.pick(0, 5.0), 2);
        let mut a = [Beat { phase: 0.0, duty: 0.0 }; 4];
        let mut b = a;
        set.beats(0, set.duty(0, 0.4), &mut a);
        set.beats(1, set.duty(1, 0.6), &mut b);
        let mut out = a;
        let mut prev = a;
        for i in 0..=100 {
            blend(&a, &b, i as f32 / 100.0, &mut out);
            for (o, p) in out.iter().zip(&prev) {
                assert!(wrap(o.phase - p.phase).abs() <= 0.5 / 100.0 + 1e-5, "phase jumps");
                assert!((o.duty - p.duty).abs() <= 0.01);
            }
            prev = out;
        }
        for (o, t) in out.iter().zip(&b) {
            assert!(wrap(o.phase - t.phase).abs() < 1e-5 && (o.duty - t.duty).abs() < 1e-6);
        }
    }
}
