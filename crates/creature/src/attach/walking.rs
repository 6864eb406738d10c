//! Leg and arm placement for walkers (thesis 4.2.3), with the three failures the thesis names
//! fixed:
//!
//! 1. *A first pair so large it blocks every other socket and leaves the creature unbalanced*:
//!    after the rules run, balance is measured (centre of mass inside the support polygon by a
//!    margin); an unbalanced plan gets the pair that balances it best, and where no socket is
//!    free, a single pair under the centre of mass with feet long enough to stand on.
//! 2. *A spine bend that puts the widest point near the ground and yields tiny legs*: sockets
//!    lower than [`MIN_SOCKET_HEIGHT`] of the centre bone's are not used for legs.
//! 3. *Overlap checks that ignore leg size*: each leg claims its real swept footprint along the
//!    body — half a step plus its foot, or its knee's reach if that is more — and no two legs'
//!    footprints on one side may overlap.

use glam::{Vec2, Vec3};

use super::Station;
use crate::limb_genes::{Knee, LegGenes, WalkGenes};
use crate::rig::autorig::Side;

/// Step length per unit of leg length (multiplied by the speed factor above 1).
pub const STEP_FACTOR: f32 = 0.45;
/// Balance margin the audit requires: the centre of mass lies this far (fraction of body
/// length) inside the support polygon.
pub const BALANCE_MARGIN: f32 = 0.05;
/// Margin the planner aims for, a little above [`BALANCE_MARGIN`] so the limbs' own mass
/// cannot tip a plan over.
pub const PLAN_MARGIN: f32 = 0.065;
/// Sockets lower than this fraction of the centre bone's socket height take no legs (fix 2).
pub const MIN_SOCKET_HEIGHT: f32 = 0.6;
/// Extra clearance between two legs' footprints, a fraction of body length, so that float
/// noise between the left and right sockets never makes them touch.
pub const GAP_SLACK: f32 = 1e-3;
/// Least height of a leg's knee joint above the ground, in hip radii: the knee's prisms reach
/// about 1.2 radii below the joint, and the mesh must stay above the ground.
pub const KNEE_CLEARANCE: f32 = 1.3;

/// Farthest down the hip–foot line that a standing leg's knee may project at rest. Nearer
/// its foot, a long thigh over a short reach leaves the knee about level with the foot, and a
/// swing's lift or the body lowering over a bump puts it below. Sampled legs (the sampling
/// ranges of [`crate::gene_spec::LEG_UPPER`] and [`crate::gene_spec::LEG_REACH`]) project at
/// most 0.69 of the way, so only genomes drawn beyond them get a shorter thigh.
pub const MAX_KNEE_ALONG: f32 = 0.8;
/// Widths within this fraction of the widest count as "a second wide point" or "a tube".
pub const WIDE_RATIO: f32 = 0.75;

/// Which of the thesis' fixes to apply (all by default). Turning one off reproduces the
/// thesis' behaviour, for regression tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fixes {
    /// Fix 1: repair unbalanced plans.
    pub balance: bool,
    /// Fix 2: skip sockets near the ground.
    pub low_sockets: bool,
    /// Fix 3: size-aware stride footprints (off: a fixed 1.5 bones either side).
    pub sized_overlap: bool,
}

impl Default for Fixes {
    fn default() -> Self {
        Fixes { balance: true, low_sockets: true, sized_overlap: true }
    }
}

/// The body as the planner sees it.
#[derive(Clone, Debug)]
pub struct WalkInput<'a> {
    /// Inner spine bones, front to back.
    pub stations: &'a [Station],
    /// Spine index of the centre bone.
    pub centre: usize,
    /// Body length.
    pub body_length: f32,
    /// Height of the body centre above the ground.
    pub ride_height: f32,
    /// Centre of mass of body and head, projected on the ground as `(x, z)`.
    pub com: Vec2,
    /// Volume of body and head (their mass, at unit density).
    pub volume: f32,
    /// Limb genes.
    pub genes: &'a WalkGenes,
    /// The genome's speed factor (steps lengthen above 1).
    pub speed_factor: f32,
}

/// Sizes of one leg, derived from its socket.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegDims {
    /// Full length, upper plus lower.
    pub length: f32,
    /// Upper bone length.
    pub upper: f32,
    /// Lower bone length.
    pub lower: f32,
    /// Radius at the hip.
    pub radius: f32,
    /// Footprint half-width (across the body).
    pub foot_radius: f32,
    /// Footprint half-length (along the body).
    pub foot_length: f32,
    /// Foot height: the foot joint (the ankle) stands this high above the ground, the pad's
    /// height plus the hock's.
    pub pad: f32,
    /// Height of a digitigrade leg's metatarsus, from the top of the pad to the ankle (0 for
    /// a plantigrade leg).
    pub hock: f32,
    /// `x` of the foot centre (left side; the right is mirrored).
    pub foot_x: f32,
    /// Step length.
    pub step: f32,
    /// Half the swept footprint along the body: no other leg on this side may come closer.
    pub half_extent: f32,
    /// Volume of one leg (bones and pad), for the centre of mass.
    pub volume: f32,
    /// Offset along `z` of one leg's centre of mass from its hip (the knee's side).
    pub com_dz: f32,
}

impl LegDims {
    /// Every length multiplied by `s`.
    #[must_use]
    pub fn scaled(self, s: f32) -> LegDims {
        LegDims {
            length: self.length * s,
            upper: self.upper * s,
            lower: self.lower * s,
            radius: self.radius * s,
            foot_radius: self.foot_radius * s,
            foot_length: self.foot_length * s,
            pad: self.pad * s,
            hock: self.hock * s,
            foot_x: self.foot_x * s,
            step: self.step * s,
            half_extent: self.half_extent * s,
            volume: self.volume * s * s * s,
            com_dz: self.com_dz * s,
        }
    }
}

/// The straightest a digitigrade leg's hip-to-ankle chain stands at rest, as a share of its
/// length ([`LegGenes::reach`] above it counts as this).
pub const DIGITIGRADE_REACH: f32 = 0.86;

/// Leg sizes for a socket `height` above the ground.
#[must_use]
pub fn leg_dims(st: &Station, g: &LegGenes, speed_factor: f32, body_length: f32) -> LegDims {
    let h = st.height.max(1e-4);
    let splay = g.splay * h;
    // A digitigrade leg's ankle stands on a metatarsus this high over its pad. Only legs with
    // forward knees stand on their toes, as a dog's or a horse's hind legs: a backward knee
    // already makes the hock (a bird's leg), and sideways knees sprawl, as a lizard's or an
    // insect's. Its thigh is no longer than its shin (a thigh the longer folds its knee under
    // the raised ankle as the foot swings under the hip), and it stands a little bent (nearly
    // straight, the shorter chain leaves its stance no room).
    let hock = if g.knee == Knee::Forward { g.digitigrade * h } else { 0.0 };
    let (share, reach) =
        if hock > 0.0 { (g.upper.min(0.5), g.reach.min(DIGITIGRADE_REACH)) } else { (g.upper, g.reach) };
    let mut pad = 0.0;
    let mut dims = None;
    // The pad height depends on the leg's thickness, which depends on its length: two passes.
    for _ in 0..2 {
        let drop = (h - pad).max(1e-4);
        let d = (splay * splay + drop * drop).sqrt();
        let length = d / reach;
        let radius = (g.thickness * 0.09 * length).min(0.3 * st.width).max(0.004 * body_length);
        let r_lower = 0.7 * radius;
        let sole = 0.8 * r_lower;
        pad = sole + hock;
        // The knee stands `h - t·drop` above the ground when it projects `t` of the way down
        // the hip–foot line; keep it KNEE_CLEARANCE radii up (the knee's prisms reach about
        // 1.2 radii below it), and never past the foot (a leg folded back through itself).
        let highest_along = ((h - KNEE_CLEARANCE * radius) / drop).min(MAX_KNEE_ALONG);
        let upper = super::unfolded_share(share, reach, super::MIN_KNEE_ALONG, highest_along) * length;
        let lower = length - upper;
        let foot_x = st.hip_x + splay;
        let foot_radius = (g.foot * (r_lower + 0.035 * length)).min(0.8 * foot_x).max(0.5 * r_lower);
        let foot_length = 1.3 * foot_radius;
        // A digitigrade leg steps as far as a plantigrade one as tall: its metatarsus is leg.
        let step = STEP_FACTOR * (length + hock) * speed_factor.max(1.0);
        // How far the knee swings off the hip–foot line, and to which side along the body.
        let a = (upper * upper - lower * lower + d * d) / (2.0 * d);
        let knee_off = (upper * upper - a * a).max(0.0).sqrt();
        let (knee_reach, knee_sign) = match g.knee {
            Knee::Forward => (knee_off + radius, 1.0),
            Knee::Backward => (knee_off + radius, -1.0),
            Knee::Sideways => (radius, 0.0),
        };
        let half_extent = (0.5 * step + foot_length).max(knee_reach);
        // Hexagonal prisms: the tapering thigh, the knee, the tapering shin; an elliptic pad.
        use crate::parts::leg::{KNEE, META, SHIN, THIGH_TAPER, hex_frustum};
        let v_upper = hex_frustum(radius, THIGH_TAPER, upper + 0.5 * radius);
        let v_lower = hex_frustum(SHIN.0 * r_lower, SHIN.1 / SHIN.0, lower)
            + hex_frustum(KNEE.0 * r_lower, KNEE.1 / KNEE.0, 0.9 * r_lower);
        let v_pad = std::f32::consts::PI * foot_radius * foot_length * sole;
        let v_hock = hex_frustum(META * r_lower, 1.0, hock);
        let volume = v_upper + v_lower + v_pad + v_hock;
        let com_dz = knee_sign * 0.5 * knee_off * (v_upper + v_lower) / volume;
        dims = Some(LegDims {
            length,
            upper,
            lower,
            radius,
            foot_radius,
            foot_length,
            pad,
            hock,
            foot_x,
            step,
            half_extent,
            volume,
            com_dz,
        });
    }
    dims.expect("two passes ran")
}

/// The direction a knee of `knee` bends towards on `side`.
#[must_use]
pub fn knee_pole(knee: Knee, side: Side) -> Vec3 {
    let sx = if side == Side::Right { -1.0 } else { 1.0 };
    match knee {
        Knee::Forward => Vec3::Z,
        Knee::Backward => Vec3::NEG_Z,
        Knee::Sideways => Vec3::new(sx, 0.3, 0.0).normalize(),
    }
}

/// Which rule placed the legs.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// A tube, or long and low: as many legs as fit.
    ManyLegs,
    /// Legs at the widest point and a second wide point.
    TwoWidePoints,
    /// One pair at a wide point near the centre ("t-rex").
    CentredPair,
    /// Legs at the widest point and a balancing pair opposite.
    BalancingPair,
    /// No usable socket.
    Legless,
}

/// A repair the planner made to reach balance (fix 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Repair {
    /// Added a pair at this spine index.
    AddedPair(usize),
    /// Moved the legs to the two spine indices that balance best without overlapping (the
    /// first pair blocked every socket that could have balanced it).
    MovedPairs(usize, usize),
    /// Replaced the legs with one pair at this spine index, under the centre of mass, with
    /// lengthened feet.
    SinglePairUnderMass(usize),
}

/// A planned leg pair (or the arm pair).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannedPair {
    /// Index into the stations.
    pub station: usize,
    /// Spine index of its bone.
    pub spine_index: usize,
    /// Sizes.
    pub dims: LegDims,
}

/// The outcome of placement.
#[derive(Clone, Debug, PartialEq)]
pub struct WalkPlan {
    /// Leg pairs, front to back.
    pub legs: Vec<PlannedPair>,
    /// The arm pair, if any.
    pub arms: Option<PlannedPair>,
    /// The rule that placed the legs.
    pub rule: Rule,
    /// Repairs made for balance.
    pub repairs: Vec<Repair>,
    /// Balance margin of the plan: how far the centre of mass lies inside the support
    /// polygon, as a fraction of body length (negative: outside).
    pub margin: f32,
    /// The centre of mass the plan balanced, `(x, z)`.
    pub com: Vec2,
}

/// The support polygon of leg pairs: the convex hull of both feet's footprints, as `(x, z)`.
#[must_use]
pub fn support_polygon(feet: impl IntoIterator<Item = (Vec2, f32, f32)>) -> Vec<Vec2> {
    let mut pts = Vec::new();
    for (c, rx, rz) in feet {
        for i in 0..16 {
            let (s, co) = (std::f32::consts::TAU * i as f32 / 16.0).sin_cos();
            pts.push(c + Vec2::new(rx * co, rz * s));
        }
    }
    crate::geometry::convex_hull(&pts)
}

fn pair_feet(stations: &[Station], p: &PlannedPair) -> [(Vec2, f32, f32); 2] {
    let z = stations[p.station].z;
    let d = p.dims;
    [(Vec2::new(d.foot_x, z), d.foot_radius, d.foot_length), (Vec2::new(-d.foot_x, z), d.foot_radius, d.foot_length)]
}

/// Centre of mass `(x, z)` of the body with these pairs' legs added.
#[must_use]
pub fn com_with(inp: &WalkInput, pairs: &[PlannedPair]) -> Vec2 {
    let mut mass = inp.volume;
    let mut sum = inp.com * inp.volume;
    for p in pairs {
        let m = 2.0 * p.dims.volume;
        mass += m;
        sum += m * Vec2::new(0.0, inp.stations[p.station].z + p.dims.com_dz);
    }
    if mass > 0.0 { sum / mass } else { inp.com }
}

/// Balance margin of some pairs, as a fraction of body length: the centre of mass of body
/// and legs against the legs' support polygon.
#[must_use]
pub fn margin_of(inp: &WalkInput, pairs: &[PlannedPair]) -> f32 {
    let hull = support_polygon(pairs.iter().flat_map(|p| pair_feet(inp.stations, p)));
    crate::geometry::inside_distance(&hull, com_with(inp, pairs)) / inp.body_length
}

/// Places legs and arms.
#[must_use]
pub fn plan(inp: &WalkInput, fixes: Fixes) -> WalkPlan {
    let st = inp.stations;
    let n = st.len();
    let genes = &inp.genes.legs;
    let dims: Vec<LegDims> = st.iter().map(|s| leg_dims(s, genes, inp.speed_factor, inp.body_length)).collect();
    let spacing = if n > 1 { (st[0].z - st[n - 1].z).abs() / (n - 1) as f32 } else { inp.body_length };
    let half = |i: usize| {
        if fixes.sized_overlap { dims[i].half_extent } else { 1.5 * spacing }
    };
    let centre_height = st
        .iter()
        .min_by(|a, b| a.spine_index.abs_diff(inp.centre).cmp(&b.spine_index.abs_diff(inp.centre)))
        .map_or(0.0, |s| s.height);
    let usable: Vec<bool> = st
        .iter()
        .map(|s| {
            s.width > 0.0 && s.height > 0.0 && (!fixes.low_sockets || s.height >= MIN_SOCKET_HEIGHT * centre_height)
        })
        .collect();
    let fits = |i: usize, chosen: &[usize]| {
        usable[i]
            && chosen
                .iter()
                .all(|&j| j != i && (st[i].z - st[j].z).abs() > half(i) + half(j) + GAP_SLACK * inp.body_length)
    };
    let pair = |i: usize| PlannedPair { station: i, spine_index: st[i].spine_index, dims: dims[i] };

    let candidates: Vec<usize> = (0..n).filter(|&i| usable[i]).collect();
    let mut repairs = Vec::new();
    if candidates.is_empty() {
        return WalkPlan {
            legs: Vec::new(),
            arms: None,
            rule: Rule::Legless,
            repairs,
            margin: f32::NEG_INFINITY,
            com: inp.com,
        };
    }
    let by_width = |a: &usize, b: &usize| st[*b].width.total_cmp(&st[*a].width).then(a.cmp(b));
    let mut sorted = candidates.clone();
    sorted.sort_by(by_width);
    let widest = sorted[0];
    let narrowest = *sorted.last().expect("candidates are not empty");

    let mut chosen = vec![widest];
    let rule = if inp.body_length > 3.0 * inp.ride_height || st[narrowest].width >= WIDE_RATIO * st[widest].width {
        for &i in &sorted[1..] {
            if fits(i, &chosen) {
                chosen.push(i);
            }
        }
        Rule::ManyLegs
    } else {
        let next = sorted[1..].iter().copied().find(|&i| fits(i, &chosen));
        match next {
            Some(i) if st[i].width >= WIDE_RATIO * st[widest].width => {
                chosen.push(i);
                Rule::TwoWidePoints
            }
            _ if st[widest].spine_index.abs_diff(inp.centre) <= 2 => Rule::CentredPair,
            _ => {
                let mirror = (2 * inp.centre) as isize - st[widest].spine_index as isize;
                let opposite = candidates
                    .iter()
                    .copied()
                    .filter(|&i| fits(i, &chosen))
                    .min_by_key(|&i| ((st[i].spine_index as isize - mirror).abs(), i));
                if let Some(i) = opposite {
                    chosen.push(i);
                }
                Rule::BalancingPair
            }
        }
    };

    let as_pairs = |c: &[usize]| c.iter().map(|&i| pair(i)).collect::<Vec<_>>();
    let mut legs = as_pairs(&chosen);
    let mut margin = margin_of(inp, &legs);
    if fixes.balance {
        // Add the pair that balances best while it helps and there is room.
        while margin < PLAN_MARGIN {
            let best = candidates
                .iter()
                .copied()
                .filter(|&i| fits(i, &chosen))
                .map(|i| {
                    let mut c = legs.clone();
                    c.push(pair(i));
                    (margin_of(inp, &c), i)
                })
                .max_by(|a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
            match best {
                Some((m, i)) if m > margin + 1e-6 => {
                    chosen.push(i);
                    legs.push(pair(i));
                    margin = m;
                    repairs.push(Repair::AddedPair(st[i].spine_index));
                }
                _ => break,
            }
        }
        if margin < PLAN_MARGIN {
            // Move: of the non-overlapping two-pair layouts that balance, the one on the widest
            // sockets (where a real body would carry its legs).
            let mut best: Option<(f32, f32, usize, usize)> = None;
            for (a, &i) in candidates.iter().enumerate() {
                for &j in &candidates[a + 1..] {
                    if !fits(j, &[i]) {
                        continue;
                    }
                    let m = margin_of(inp, &[pair(i), pair(j)]);
                    if m < PLAN_MARGIN {
                        continue;
                    }
                    let w = st[i].width + st[j].width;
                    if best.is_none_or(|(bw, bm, _, _)| w > bw || (w == bw && m > bm)) {
                        best = Some((w, m, i, j));
                    }
                }
            }
            if let Some((_, m, i, j)) = best {
                legs = vec![pair(i), pair(j)];
                margin = m;
                repairs.push(Repair::MovedPairs(st[i].spine_index, st[j].spine_index));
            }
        }
        if margin < PLAN_MARGIN {
            // Last resort: one pair under the centre of mass, feet long and wide enough to
            // stand on with the margin to spare.
            let i = candidates
                .iter()
                .copied()
                .min_by(|&a, &b| (st[a].z - inp.com.y).abs().total_cmp(&(st[b].z - inp.com.y).abs()))
                .expect("candidates are not empty");
            let mut p = pair(i);
            let need = (PLAN_MARGIN + 0.01) * inp.body_length;
            let com = com_with(inp, &[p]);
            p.dims.foot_length = p.dims.foot_length.max((st[i].z - com.y).abs() + need);
            p.dims.half_extent = p.dims.half_extent.max(0.5 * p.dims.step + p.dims.foot_length);
            if p.dims.foot_x + p.dims.foot_radius - inp.com.x.abs() < need {
                p.dims.foot_radius = (need + inp.com.x.abs() - p.dims.foot_x).max(p.dims.foot_radius);
                p.dims.foot_x = p.dims.foot_x.max(1.25 * p.dims.foot_radius);
            }
            legs = vec![p];
            margin = margin_of(inp, &legs);
            repairs.push(Repair::SinglePairUnderMass(st[i].spine_index));
        }
    }
    legs.sort_by_key(|p| p.spine_index);

    // Arms: halfway between the head and the first socket a leg claims, more likely the
    // more room there is.
    let claimed = |i: usize| !usable[i] || legs.iter().any(|p| (st[i].z - st[p.station].z).abs() <= p.dims.half_extent);
    let room = (0..n).take_while(|&i| !claimed(i)).count();
    let chance = (room as f32 / 2.0).min(0.9);
    let mut arms = None;
    if room >= 1 && inp.genes.arms < chance {
        let i = room / 2;
        let a = arm_dims(&st[i], inp.genes, inp.speed_factor, inp.body_length);
        let clear = legs.iter().all(|p| {
            (st[i].z - st[p.station].z).abs() > a.half_extent + p.dims.half_extent + GAP_SLACK * inp.body_length
        });
        let with_arms: Vec<PlannedPair> =
            legs.iter().copied().chain([PlannedPair { station: i, spine_index: st[i].spine_index, dims: a }]).collect();
        let hull = support_polygon(legs.iter().flat_map(|p| pair_feet(st, p)));
        let balanced =
            crate::geometry::inside_distance(&hull, com_with(inp, &with_arms)) >= PLAN_MARGIN * inp.body_length;
        if clear && (balanced || !fixes.balance) {
            arms = with_arms.last().copied();
        }
    }
    let all: Vec<PlannedPair> = legs.iter().copied().chain(arms).collect();
    let com = com_with(inp, &all);
    WalkPlan { legs, arms, rule, repairs, margin, com }
}

/// Arm sizes at a socket: as long as the genome's share of the socket height.
#[must_use]
pub fn arm_dims(st: &Station, g: &WalkGenes, speed_factor: f32, body_length: f32) -> LegDims {
    let length = g.arm_length * st.height;
    let upper = g.legs.upper * length;
    let radius = (0.6 * g.legs.thickness * 0.075 * length).min(0.25 * st.width).max(0.003 * body_length);
    let hand = 1.2 * radius;
    let step = STEP_FACTOR * length * speed_factor.max(1.0);
    let volume = 1.5 * 3f32.sqrt() * radius * radius * 0.7 * length;
    LegDims {
        length,
        upper,
        lower: length - upper,
        radius,
        foot_radius: hand,
        foot_length: hand,
        pad: 0.0,
        hock: 0.0,
        foot_x: st.hip_x + 0.15 * length,
        step,
        half_extent: 0.5 * step + hand,
        volume,
        com_dz: 0.15 * length,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limb_genes::{Knee, LegGenes};

    fn genes() -> WalkGenes {
        WalkGenes {
            legs: LegGenes {
                knee: Knee::Backward,
                reach: 0.85,
                upper: 0.5,
                thickness: 1.0,
                foot: 1.0,
                splay: 0.15,
                digitigrade: 0.0,
            },
            arms: 0.99,
            arm_length: 0.6,
        }
    }

    /// A constructed body of 11 spine bones (9 inner stations), 1 m long.
    fn stations(widths: &[f32], height: f32) -> Vec<Station> {
        let n = widths.len();
        widths
            .iter()
            .enumerate()
            .map(|(i, &w)| Station {
                spine_index: i + 1,
                z: 0.4 - 0.8 * i as f32 / (n - 1) as f32,
                width: w,
                height,
                hip_x: 0.5 * w,
            })
            .collect()
    }

    fn input<'a>(st: &'a [Station], g: &'a WalkGenes, ride: f32, com_z: f32) -> WalkInput<'a> {
        WalkInput {
            stations: st,
            centre: 5,
            body_length: 1.0,
            ride_height: ride,
            com: Vec2::new(0.0, com_z),
            volume: 0.05,
            genes: g,
            speed_factor: 1.0,
        }
    }

    fn no_overlap(plan: &WalkPlan, st: &[Station]) {
        for (a, p) in plan.legs.iter().enumerate() {
            for q in &plan.legs[a + 1..] {
                let gap = (st[p.station].z - st[q.station].z).abs();
                assert!(gap > p.dims.half_extent + q.dims.half_extent, "stride ranges overlap: {plan:?}");
            }
        }
    }

    #[test]
    fn tube_takes_as_many_legs_as_fit() {
        let g = genes();
        let st = stations(&[0.3; 9], 0.3);
        let p = plan(&input(&st, &g, 0.45, 0.0), Fixes::default());
        assert_eq!(p.rule, Rule::ManyLegs);
        assert!(p.legs.len() >= 3, "{p:?}");
        no_overlap(&p, &st);
        assert!(p.margin >= PLAN_MARGIN);
    }

    #[test]
    fn long_and_low_takes_many_small_legs() {
        let g = genes();
        // Uneven widths, but the body is more than three times longer than it rides high.
        let st = stations(&[0.1, 0.15, 0.3, 0.2, 0.12, 0.25, 0.1, 0.15, 0.1], 0.1);
        let p = plan(&input(&st, &g, 0.15, 0.0), Fixes::default());
        assert_eq!(p.rule, Rule::ManyLegs);
        assert!(p.legs.len() >= 4, "a centipede: {p:?}");
        no_overlap(&p, &st);
    }

    #[test]
    fn one_wide_point_gets_a_balancing_pair_opposite() {
        let g = genes();
        let st = stations(&[0.15, 0.4, 0.2, 0.18, 0.16, 0.17, 0.15, 0.14, 0.12], 0.5);
        let p = plan(&input(&st, &g, 0.5, 0.0), Fixes::default());
        assert_eq!(p.rule, Rule::BalancingPair);
        assert_eq!(p.legs.len(), 2);
        assert_eq!(p.legs[0].spine_index, 2, "the widest point");
        assert!(p.legs[1].spine_index > 5, "the balancing pair is behind the centre: {p:?}");
        assert!(p.margin >= PLAN_MARGIN);
    }

    #[test]
    fn two_wide_points_each_get_legs() {
        let g = genes();
        let st = stations(&[0.2, 0.4, 0.25, 0.2, 0.15, 0.2, 0.25, 0.36, 0.2], 0.5);
        let p = plan(&input(&st, &g, 0.5, 0.0), Fixes::default());
        assert_eq!(p.rule, Rule::TwoWidePoints);
        let idx: Vec<usize> = p.legs.iter().map(|l| l.spine_index).collect();
        assert_eq!(idx, vec![2, 8]);
    }

    #[test]
    fn wide_centre_gets_one_centred_pair() {
        let g = genes();
        let st = stations(&[0.1, 0.12, 0.15, 0.2, 0.4, 0.2, 0.15, 0.12, 0.1], 0.6);
        // Centre of mass right over the centre bone.
        let com_z = st[4].z;
        let p = plan(&input(&st, &g, 0.6, com_z), Fixes::default());
        assert_eq!(p.rule, Rule::CentredPair);
        assert_eq!(p.legs.len(), 1);
        assert_eq!(p.legs[0].spine_index, 5);
        assert!(p.margin >= PLAN_MARGIN, "{p:?}");
    }

    #[test]
    fn arms_go_halfway_to_the_first_claimed_socket() {
        let mut g = genes();
        g.arms = 0.0;
        let st = stations(&[0.1, 0.12, 0.15, 0.2, 0.2, 0.4, 0.2, 0.2, 0.36], 0.3);
        let p = plan(&input(&st, &g, 0.5, -0.25), Fixes::default());
        assert_eq!(p.rule, Rule::TwoWidePoints);
        let arms = p.arms.unwrap_or_else(|| panic!("room in front and a zero roll give arms: {p:#?}"));
        let first_leg = p.legs.iter().map(|l| l.station).min().unwrap();
        assert!(arms.station < first_leg);
        for l in &p.legs {
            assert!((st[arms.station].z - st[l.station].z).abs() > arms.dims.half_extent + l.dims.half_extent);
        }
    }

    #[test]
    fn leg_length_follows_socket_height_and_feet_land_within_reach() {
        let g = genes();
        let st = stations(&[0.3; 9], 0.3);
        let lo = leg_dims(&Station { height: 0.2, ..st[0] }, &g.legs, 1.0, 1.0);
        let hi = leg_dims(&Station { height: 0.6, ..st[0] }, &g.legs, 1.0, 1.0);
        assert!(hi.length > 2.5 * lo.length);
        for d in [lo, hi] {
            assert!((d.upper + d.lower - d.length).abs() < 1e-6);
            assert!(d.step > 0.0 && d.half_extent >= 0.5 * d.step);
        }
    }

    /// A long thigh over a short reach (genes a designer may ask for, beyond the sampled
    /// ones) stands its knee no nearer its foot than [`MAX_KNEE_ALONG`] of the way down; the
    /// sampled extremes keep the thigh they ask for.
    #[test]
    fn long_thighs_keep_their_knees_clear_of_their_feet() {
        let mut g = genes();
        let st = stations(&[0.3; 9], 0.4);
        for (upper, reach, kept) in [(0.7, 0.6, false), (0.69, 0.62, false), (0.6, 0.72, true), (0.4, 0.92, true)] {
            g.legs.upper = upper;
            g.legs.reach = reach;
            let d = leg_dims(&st[0], &g.legs, 1.0, 1.0);
            let (l1, l2, dist) = (d.upper, d.lower, reach * d.length);
            // Where the knee projects on the hip–foot line, as a share of the way down.
            let along = (l1 * l1 - l2 * l2 + dist * dist) / (2.0 * dist * dist);
            assert!(along <= MAX_KNEE_ALONG + 1e-4, "upper {upper} reach {reach}: knee {along} of the way");
            assert_eq!((d.upper / d.length - upper).abs() < 1e-5, kept, "upper {upper} reach {reach}: {d:?}");
        }
    }
}
