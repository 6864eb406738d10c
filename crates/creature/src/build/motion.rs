//! Stage 7, motion data, last: [`gaits`] takes the placed creature ([`super::place`]) and
//! gives a walker's gaits from its legs and feet and the speed it cruises at; [`rigs`] takes
//! the finished [`Creature`] and adds a swimmer's body wave, a flyer's wings and wingbeat
//! (its cruise speed with them) and the joints' motions the animator reads
//! ([`crate::anim::rig::MotionRig`]).

use glam::Vec3;

use super::place::Placed;
use super::{BASE_SPEED, RUN_OVER_CRUISE};
use crate::anim::gait::{
    GaitChoice, GaitSet, KneeTilt, LegLayout, TILT_REACH, TILT_SAMPLES, TILT_STANCE, TILT_TANGENTS, tilted,
};
use crate::clash::{Probe, Soup};
use crate::creature::{Creature, LimbKind, Motion, PartKind};
use crate::genome::{Genome, Kind};
use crate::limb_genes::Limbs;

/// A walker's gaits and the speed it cruises at (in its slowest gait and within what its
/// legs can do); the speed of genome `g` and no gaits for other kinds. `body_length` is the
/// body's length in model space.
pub(super) fn gaits(g: &Genome, placed: &Placed, body_length: f32) -> (f32, Motion) {
    let (kind, s) = (g.kind, g.scale);
    let (limbs, parts, skeleton) = (&placed.limbs, &placed.parts, &placed.skeleton);
    let place = |v: Vec3| placed.place.point(v);
    // A walker cruises in its slowest gait and within what its legs can do.
    let mut speed = BASE_SPEED * s * g.speed_factor;
    let reach = foot_reach(limbs, parts, &placed.positions, &place);
    let mut inward = inward_room(limbs, parts, &placed.positions, &place, &reach);
    let mut gaits = gait_set(g, limbs, skeleton, &reach, &inward);
    // A foot that passes its neighbour inside leans its leg in under the body: where the
    // shin or knee would cross the belly at the stance's ends or in the swing, the foot may
    // move in only as far as keeps it clear, and the feet pass again with that room.
    if kind == Kind::Walking {
        let lift = 0.22 * g.speed_factor.max(1.0);
        let mut fit: Option<LegFit> = None;
        let legs: Vec<usize> = (0..limbs.len()).filter(|&k| limbs[k].kind == LimbKind::Leg).collect();
        for _ in 0..PASS_FITS {
            let mut changed = false;
            for (i, &k) in legs.iter().enumerate() {
                let l = &limbs[k];
                let sign = if l.side == Some(crate::Side::Left) { 1.0 } else { -1.0 };
                let d = -sign * gaits.passing.get(i).map_or(0.0, |p| p.out);
                // Left legs only: the right one is its mirror, as is the body.
                if sign < 0.0 || d <= 1e-4 * body_length {
                    continue;
                }
                let fit = fit.get_or_insert_with(|| LegFit::new(placed, body_length));
                let share = fit.clear_share(placed, k, l, d, gaits.stance_max[i], lift);
                if share < 1.0 {
                    let room = share * d;
                    for (m, other) in limbs.iter().enumerate() {
                        if other.kind == LimbKind::Leg && other.pair == l.pair {
                            inward[m] = inward[m].min(room);
                        }
                    }
                    changed = true;
                }
            }
            if !changed {
                break;
            }
            gaits = gait_set(g, limbs, skeleton, &reach, &inward);
        }
        // A leg that crosses the belly at its stance's ends or in its swing even so takes
        // shorter stances, as short as keeps it clear, down to the least a stance may be
        // ([`crate::anim::gait::STANCE_SHARE`] of its step).
        for (i, &k) in legs.iter().enumerate() {
            let l = &limbs[k];
            if l.side != Some(crate::Side::Left) {
                continue;
            }
            let d = -gaits.passing.get(i).map_or(0.0, |p| p.out);
            let full = gaits.stance_max[i];
            let fit = fit.get_or_insert_with(|| LegFit::new(placed, body_length));
            if fit.clears_over(placed, k, l, d, full, lift) {
                continue;
            }
            let least = (crate::anim::gait::STANCE_SHARE * l.step).min(full);
            let lo = deepest_clear(least, full, |mid| fit.clears_over(placed, k, l, d, mid, lift));
            for (j, &m) in legs.iter().enumerate() {
                if limbs[m].pair == l.pair {
                    gaits.stance_max[j] = lo;
                }
            }
        }
        // A knee that its foot, reaching towards the knee's side, brings into the belly (a
        // forward knee raised ahead of a hind hip, a backward one folded up behind a front
        // hip) turns out round it, as far as keeps it clear ([`KneeTilt`]).
        let fit = fit.get_or_insert_with(|| LegFit::new(placed, body_length));
        for (i, &k) in legs.iter().enumerate() {
            let l = &limbs[k];
            if l.side != Some(crate::Side::Left) {
                continue;
            }
            let d = -gaits.passing.get(i).map_or(0.0, |p| p.out);
            let tilt = fit.tilt(placed, k, l, d, gaits.stance_max[i], lift);
            if !tilt.any() {
                continue;
            }
            for (j, &m) in legs.iter().enumerate() {
                if limbs[m].pair == l.pair {
                    let mirror = |v: Vec3| if limbs[m].side == l.side { v } else { v * Vec3::new(-1.0, 1.0, 1.0) };
                    gaits.knee_tilts[j] = KneeTilt { along: mirror(tilt.along), out: mirror(tilt.out), ..tilt };
                }
            }
        }
    }
    let (run_speed, top_speed) = if gaits.is_empty() {
        (speed, speed)
    } else {
        let top = gaits.top_speed();
        speed = speed.min(gaits.speed_at(crate::anim::gait::CRUISE_FR)).min(0.8 * top);
        // Its fastest comfortable gait at least 1.3 times its cruise, so every walker has a
        // `run` of its own.
        let run = gaits.run_speed();
        if run > 0.0 {
            speed = speed.min(run / RUN_OVER_CRUISE);
        }
        (run.max(speed), top)
    };
    let motion = Motion {
        gaits,
        run_speed,
        top_speed,
        lift: 0.22 * g.speed_factor.max(1.0),
        buzzing: matches!(&g.limbs, Limbs::Flying(f) if f.wing.buzzing()),
        swim: None,
        fly: None,
        rig: crate::anim::rig::MotionRig::empty(kind),
    };
    (speed, motion)
}

/// The creature with a swimmer's body wave or a flyer's wings and wingbeat (a flapping
/// flyer cruises at the speed its wing loading gives), and the joints' motions.
pub(super) fn rigs(mut c: Creature) -> Creature {
    match c.kind() {
        Kind::Swimming => c.motion.swim = Some(swim_rig(&c)),
        Kind::Flying => {
            let rig = fly_rig(&c);
            // A flapping flyer cruises at the speed its wing loading gives.
            c.speed = rig.cruise_speed;
            c.motion.run_speed = rig.cruise_speed;
            c.motion.top_speed = rig.cruise_speed;
            c.motion.fly = Some(rig);
        }
        Kind::Walking => {}
    }
    c.motion.rig = crate::anim::rig::MotionRig::of(&c);
    c
}

/// A swimmer's body wave: its mode from the body's fineness (length over depth) and tail,
/// each spine joint's distance from the head, cruise at [`Creature::speed`].
fn swim_rig(c: &Creature) -> crate::anim::swim::SwimRig {
    let rest = c.skeleton.rest_model();
    let head_z = c.mesh.positions[c.head_vertex].z;
    let mut stations: Vec<f32> = c.spine.iter().map(|&j| head_z - rest[j].translation.z).collect();
    // The last bone ends at the tail's end of the spine: as far behind the last joint as the
    // bones are long.
    let n = stations.len();
    let last = if n >= 2 { 2.0 * stations[n - 1] - stations[n - 2] } else { c.body_length };
    stations.push(last.min(c.body_length));
    let depth = c.body_part().map_or(c.body_length, |b| {
        let v = &c.mesh.positions[b.vertices.clone()];
        let (lo, hi) = v.iter().fold((f32::MAX, f32::MIN), |(l, h), p| (l.min(p.y), h.max(p.y)));
        hi - lo
    });
    let forked = matches!(&c.genome.limbs, Limbs::Swimming(s) if s.tail.style.forked());
    let mode = crate::anim::swim::SwimRig::mode_for(c.body_length, depth, forked);
    crate::anim::swim::SwimRig::new(mode, c.body_length, c.speed, &stations)
}

/// A flyer's wings and wingbeat: span between the wing tips, wing area from the wings' top
/// view, the tip's reach from the shoulder, mass from the wing area
/// ([`crate::anim::fly::isometric_mass`]). Buzzers keep the speed they were built with.
fn fly_rig(c: &Creature) -> crate::anim::fly::FlyRig {
    let wings: Vec<&crate::Limb> = c.limbs.iter().filter(|l| l.kind == LimbKind::Wing).collect();
    let (lo, hi) = wings.iter().fold((0.0f32, 0.0f32), |(l, h), w| (l.min(w.tip.x), h.max(w.tip.x)));
    let span = hi - lo;
    let mut area = 0.0;
    for w in &wings {
        for t in &c.mesh.triangles[c.parts[w.part].triangles.clone()] {
            let [a, b, p] = t.map(|i| c.mesh.positions[i as usize]);
            // Both faces of a thin wing: half of the top view's area.
            area += 0.25 * (b - a).cross(p - a).y.abs();
        }
    }
    let reach = wings.iter().map(|w| (w.tip.x - w.root.x).abs()).fold(0.0, f32::max);
    let mass = crate::anim::fly::isometric_mass(area);
    let mut rig = if c.motion.buzzing {
        crate::anim::fly::FlyRig::buzzing(mass, span, area, reach, c.speed, c.body_length)
    } else {
        crate::anim::fly::FlyRig::flapping(mass, span, area, reach, c.body_length)
    };
    // Folded where the left wing keeps clear of the body and of the right wing (its mirror),
    // and beating within the room it has.
    if let Some(w) = wings.iter().find(|w| w.side == Some(crate::Side::Left)) {
        let test = WingTest::new(c, w);
        rig.fold = test.fold();
        rig.fit(test.room(rig.stroke(0.0).1, rig.sweep_amp(0.0)));
    }
    rig
}

/// The box of triangles `t` (empty: inverted).
fn bounds(t: &[[Vec3; 3]]) -> (Vec3, Vec3) {
    t.iter().flatten().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// Folds tried after ([`crate::anim::fly::FOLD_SWEEP`], [`crate::anim::fly::FOLD_FLAP`]):
/// swept back less, or raised more over the back, in this order.
const FOLDS: [(f32, f32); 7] =
    [(-1.35, 0.35), (-1.0, 0.1), (-1.0, 0.35), (-0.6, 0.2), (-0.3, 0.2), (-0.3, 0.0), (0.0, 0.0)];

/// A ball: centre and radius.
type Ball = (Vec3, f32);

/// A flyer's left wing turned about its root joint, tested against the body and against its
/// own mirror (the right wing) with the clash test's root zone and the build's tolerance.
struct WingTest<'c> {
    /// The root joint's rest rotation and position.
    r: glam::Quat,
    t: Vec3,
    /// The wing's vertices, and its triangles over them (each vertex turned once).
    wing_points: Vec<Vec3>,
    wing: Vec<[u32; 3]>,
    body: Soup,
    /// Its side's hanging legs (they hang at rest in flight), each with its zone (the wing
    /// and a thigh may meet within both parts' zones).
    legs: Vec<(Soup, Ball)>,
    /// The head and what it carries (eyes, ears, horns, antennae, jaw, beak): the box of
    /// their vertices, and their triangles with the box of their corners, made the first time
    /// the wing's box meets the vertices' (most wings' never does). A part's triangles are
    /// over its own vertices, so the corners' box lies in the vertices': a wing apart from
    /// the first is apart from the second.
    head_reach: (Vec3, Vec3),
    head: std::cell::OnceCell<(Soup, (Vec3, Vec3))>,
    creature: &'c Creature,
    /// The root and its zone's radius.
    zone: Ball,
    eps: f32,
    tolerance: f32,
}

impl<'c> WingTest<'c> {
    fn new(c: &'c Creature, w: &crate::Limb) -> WingTest<'c> {
        let (_, r, t) = c.skeleton.rest_model()[w.joints[0]].to_scale_rotation_translation();
        let part = &c.parts[w.part];
        let corners = |tris: std::ops::Range<usize>| -> Vec<[Vec3; 3]> {
            c.mesh.triangles[tris].iter().map(|t| t.map(|i| c.mesh.positions[i as usize])).collect()
        };
        let verts = &c.mesh.positions[part.vertices.clone()];
        let zone = crate::clash::ATTACH_REACH * crate::clash::root_section(verts, w.root, w.tip - w.root);
        let head_reach = c
            .parts
            .iter()
            .filter(|p| p.kind.on_head())
            .flat_map(|p| &c.mesh.positions[p.vertices.clone()])
            .fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)));
        WingTest {
            r,
            t,
            wing_points: verts.to_vec(),
            wing: c.mesh.triangles[part.triangles.clone()]
                .iter()
                .map(|t| t.map(|i| i - part.vertices.start as u32))
                .collect(),
            // The body as it was before the paint subdivided it: the same surface, a quarter
            // of the triangles to test.
            body: Soup::new(
                c.parts
                    .iter()
                    .find(|p| p.kind == PartKind::Body)
                    .map(|p| {
                        crate::paint::coarse(&c.mesh.triangles[p.triangles.clone()])
                            .map(|t| t.map(|i| c.mesh.positions[i as usize]))
                            .collect()
                    })
                    .unwrap_or_default(),
            ),
            legs: c
                .limbs
                .iter()
                .filter(|l| l.kind == LimbKind::HangingLeg && l.side == w.side)
                .map(|l| {
                    let reach = l.lengths.first().copied().unwrap_or(0.0) + l.radius;
                    (Soup::new(corners(c.parts[l.part].triangles.clone())), (l.root, reach))
                })
                .collect(),
            head_reach,
            head: std::cell::OnceCell::new(),
            creature: c,
            zone: (w.root, zone),
            eps: crate::clash::EPS * c.body_length,
            tolerance: 0.5 * crate::quality::PARTS_TOLERANCE * c.body_length,
        }
    }

    /// The wing swept by `sweep` and flapped by `flap` (the runtime's turns of a left wing).
    fn turned(&self, sweep: f32, flap: f32) -> Vec<[Vec3; 3]> {
        let q = self.r * glam::Quat::from_rotation_y(-sweep) * glam::Quat::from_rotation_z(flap) * self.r.inverse();
        let moved: Vec<Vec3> = self.wing_points.iter().map(|&p| self.t + q * (p - self.t)).collect();
        self.wing.iter().map(|tri| tri.map(|i| moved[i as usize])).collect()
    }

    /// Clear of the body (beyond the root zone) and of its side's hanging legs.
    fn clears_body(&self, wing: &Probe<'_>) -> bool {
        !wing.crosses_beyond(&self.body, &[self.zone], self.eps, self.tolerance) && self.clears_legs(wing)
    }

    /// Clear of its side's hanging legs (beyond both parts' zones).
    fn clears_legs(&self, wing: &Probe<'_>) -> bool {
        self.legs.iter().all(|(leg, zone)| !wing.crosses_beyond(leg, &[self.zone, *zone], self.eps, self.tolerance))
    }

    /// Clear of its mirror: the two meet on the midline, where a point is as far from either
    /// root, so one zone holds for both.
    fn clears_mirror(&self, wing: &Probe<'_>, tris: &[[Vec3; 3]]) -> bool {
        // Wholly on its own side (its lowest corner's `x` above 0), it cannot meet its mirror.
        if wing.bound().0.x > 0.0 {
            return true;
        }
        // Nor beyond the zone where all of it at the midline or past it lies in the zone and
        // so does its mirror image: a point where the two meet is on the wing with its mirror
        // image, one of the two at `x ≤ 0`, so both in the zone; the wing's inside past the
        // midline is held by its surface there, in the zone and its mirror (two balls), so no
        // corner outside the zone lies inside its mirror. A triangle's part at `x ≤ 0` is the
        // hull of its corners there and of where its edges cross the midline; they are tested
        // against balls a little smaller than the zone, for the roundings of the full test.
        let (c, r) = self.zone;
        let r2 = 0.998 * r * r;
        let in_zone = |p: Vec3| p.distance_squared(c) <= r2 && Vec3::new(-p.x, p.y, p.z).distance_squared(c) <= r2;
        let held = |t: &[Vec3; 3]| {
            (0..3).all(|i| {
                let (p, q) = (t[i], t[(i + 1) % 3]);
                let crosses = (p.x < 0.0 && q.x > 0.0) || (p.x > 0.0 && q.x < 0.0);
                (p.x > 0.0 || in_zone(p)) && (!crosses || in_zone(p + (q - p) * (p.x / (p.x - q.x))))
            })
        };
        if tris.iter().all(held) {
            return true;
        }
        if self.mirror_section(tris) > 1.01 * self.tolerance + 10.0 * self.eps {
            return false;
        }
        let mirror = Soup::new(tris.iter().map(|tri| tri.map(|p| Vec3::new(-p.x, p.y, p.z))).collect());
        !wing.crosses_beyond(&mirror, &[self.zone], self.eps, self.tolerance)
    }

    /// As long a crossing with its mirror beyond the zone as the full test surely finds: a
    /// triangle that passes through the midline (each corner clearly off it, its plane
    /// clearly not square to it nor along it) crosses its own mirror image along its section
    /// there, and the full test adds that pair's crossing to others, none negative.
    fn mirror_section(&self, tris: &[[Vec3; 3]]) -> f32 {
        let clear = 4.0 * self.eps;
        let mut length = 0.0;
        for t in tris {
            let Some(n) = (t[1] - t[0]).cross(t[2] - t[0]).try_normalize() else { continue };
            let nx = n.x.abs();
            if !(0.05..=0.998).contains(&nx) || t.iter().any(|p| 2.0 * nx * p.x.abs() <= clear) {
                continue;
            }
            let mut cut = [Vec3::ZERO; 2];
            let mut cuts = 0;
            for (p, q) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                if (p.x < 0.0) != (q.x < 0.0) && cuts < 2 {
                    cut[cuts] = p + (q - p) * (p.x / (p.x - q.x));
                    cuts += 1;
                }
            }
            if cuts == 2 && cut[0].distance(cut[1]) > clear {
                length += crate::clash::outside_length(cut[0], cut[1], &[self.zone]);
            }
        }
        length
    }

    /// The head's triangles and the box of their corners.
    fn head(&self) -> &(Soup, (Vec3, Vec3)) {
        self.head.get_or_init(|| {
            let c = self.creature;
            let mut head: Vec<[Vec3; 3]> = Vec::new();
            for p in c.parts.iter().filter(|p| p.kind.on_head()) {
                head.extend(
                    c.mesh.triangles[p.triangles.clone()].iter().map(|t| t.map(|i| c.mesh.positions[i as usize])),
                );
            }
            let bound = bounds(&head);
            (Soup::new(head), bound)
        })
    }

    /// Clear of its mirror and of the head.
    fn clears_above(&self, tris: &[[Vec3; 3]]) -> bool {
        let wing = Probe::new(tris);
        let (lo, hi) = wing.bound();
        let meets = |(l, h): (Vec3, Vec3)| lo.cmple(h).all() && l.cmple(hi).all();
        self.clears_mirror(&wing, tris)
            && !(meets(self.head_reach)
                && meets(self.head().1)
                && wing.crosses_beyond(&self.head().0, &[], self.eps, self.tolerance))
    }

    /// The first fold of the default and [`FOLDS`] that clears both; else the default. The
    /// mirror goes first: most folds that fail cross it, and its test is the cheaper.
    fn fold(&self) -> (f32, f32) {
        let first = (crate::anim::fly::FOLD_SWEEP, crate::anim::fly::FOLD_FLAP);
        std::iter::once(first)
            .chain(FOLDS)
            .find(|&(sweep, flap)| {
                let w = self.turned(sweep, flap);
                let probe = Probe::new(&w);
                self.clears_mirror(&probe, &w) && self.clears_body(&probe)
            })
            .unwrap_or(first)
    }

    /// How far the wing may turn down from its rest pose about its flap axis before it
    /// crosses the body or its legs, and up before it crosses its mirror, the head or the
    /// body: for a stroke as wide as `amp` that sweeps `sweep` forward and back. Down, the
    /// whole stroke where it clears (the body at the stroke's lowest, the legs there and at
    /// [`crate::anim::fly::STROKE_SIDES`] below it), else the deepest of eighths found by
    /// halving (a wing goes only deeper into the body); up, in eighths of as high as the
    /// stroke would go raised over that room, the steps until the first that does not clear
    /// (a wing rooted by the midline crosses its mirror on the way up and may clear it again
    /// once past it).
    fn room(&self, amp: f32, sweep: f32) -> (f32, f32) {
        let step = |k: usize, widest: f32| widest * k as f32 / 4.0;
        // Down: the whole stroke where it fits, else halving the interval three times; then
        // the same for the legs as the wing sweeps past them low (a stroke `a` below its
        // centre passes each of these points or above them), from that depth.
        let below = |a: f32| self.clears_body(&Probe::new(&self.turned(0.0, -a)));
        let mut down = if below(amp) { amp } else { deepest_clear(0.0, amp, below) };
        let swept = |a: f32| {
            crate::anim::fly::stroke_sides(sweep)
                .all(|(c, s)| self.clears_legs(&Probe::new(&self.turned(sweep * c, -a * s))))
        };
        if !self.legs.is_empty() && !swept(down) {
            down = deepest_clear(0.0, down, swept);
        }
        let top = amp.max(2.0 * amp - down);
        let raised = |k: usize| self.turned(0.0, step(k, 0.5 * top));
        let up = (1..=8).find(|&k| !self.clears_above(&raised(k))).map_or(8, |k| k - 1);
        // The body, from the highest step that clears the mirror and the head down: raised,
        // a wing whose inner edge reaches past its root (a butterfly's hind lobe) turns that
        // edge down into the back. Where no raised step clears it, the wing crosses the back
        // however little it beats, and keeps its stroke.
        let back =
            |k: usize| !Probe::new(&raised(k)).crosses_beyond(&self.body, &[self.zone], self.eps, self.tolerance);
        let up = (1..=up).rev().find(|&k| back(k)).unwrap_or(up);
        (down, step(up, 0.5 * top))
    }
}

/// The deepest of `lo..hi` that `clear` passes, found by halving the interval three times
/// (eighths of it; `lo` where none of the midpoints passes): for a search that clears up
/// to some point and not beyond.
fn deepest_clear(mut lo: f32, mut hi: f32, mut clear: impl FnMut(f32) -> bool) -> f32 {
    for _ in 0..3 {
        let mid = 0.5 * (lo + hi);
        if clear(mid) { lo = mid } else { hi = mid }
    }
    lo
}

/// Rounds of fitting the feet that pass inside to the body ([`LegFit`]): a foot held back
/// may leave its neighbour to move in instead.
const PASS_FITS: usize = 3;

/// The points of a swing (its progress, 0 at the stance's back end, 1 at its front end) at
/// which a leg is tested against the body ([`LegFit`]): the stance's ends first, then the
/// first and last eighths and quarters. Of the 3,326 tests of walkers 0-1499's legs at every
/// eighth, the 247 that crossed all crossed at one of these (most near the front end, some
/// near the back; none at the middle three eighths alone).
const SWING_POSES: [f32; 6] = [0.0, 1.0, 0.125, 0.875, 0.25, 0.75];

/// A walker's leg posed with its foot moved in towards the middle, tested against the body
/// beyond the leg's attachment zone (the clash test's ball about the hip reaching the knee)
/// with half the build's tolerance, as the clips are checked.
struct LegFit {
    body: Soup,
    /// The body's coarse triangles over its vertices (model space).
    corners: Vec<[u32; 3]>,
    points: Vec<Vec3>,
    /// The rest pose's joints, model space.
    model: Vec<glam::Affine3A>,
    /// Each leg tested so far (by limb index), as [`LegShape`] holds it.
    shapes: std::cell::RefCell<Vec<(usize, std::rc::Rc<LegShape>)>>,
    /// The answers of [`LegFit::clears_over`] so far: limb, move, stance (their bits), clear.
    answers: std::cell::RefCell<Vec<(usize, u32, u32, bool)>>,
    eps: f32,
    tolerance: f32,
}

/// A leg's rest joints and how far its mesh reaches from its bones, and the corners of the
/// body's triangles it might meet (those not wholly in its zone, the ball about the hip
/// reaching the knee, and within its whole length and reach of the hip) with the longest of
/// those triangles' edges.
struct LegShape {
    hip: Vec3,
    knee: Vec3,
    foot: Vec3,
    /// The farthest of its vertices from the thigh (hip to knee) among those nearer it than
    /// the shin, and from the shin and foot (knee to foot joint) among the others.
    reach: (f32, f32),
    near: Vec<Vec3>,
    edge: f32,
    /// The rest points of the mesh's corners that the shin or the foot moves and of their
    /// triangles' other corners, each with its weights on the thigh, the shin, the foot and
    /// the rest of the skeleton; and those triangles over them.
    skin: Vec<(Vec3, [f32; 4])>,
    tris: Vec<[u32; 3]>,
}

/// The distance from `p` to the segment `a`–`b`.
fn segment_distance(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let t = ((p - a).dot(ab) / ab.length_squared().max(1e-12)).clamp(0.0, 1.0);
    p.distance(a + ab * t)
}

impl LegFit {
    fn new(placed: &Placed, length: f32) -> LegFit {
        // The body as it was before the paint subdivided it: the same surface, a quarter of
        // the triangles; only its own vertices placed, counted from its first.
        let body = placed.parts.iter().find(|p| p.kind == PartKind::Body);
        let points: Vec<Vec3> = body
            .map_or(&[][..], |p| &placed.positions[p.vertices.clone()])
            .iter()
            .map(|v| placed.place.point(*v))
            .collect();
        let corners: Vec<[u32; 3]> = body
            .map(|p| {
                let first = p.vertices.start as u32;
                crate::paint::coarse(&placed.triangles[p.triangles.clone()]).map(|t| t.map(|i| i - first)).collect()
            })
            .unwrap_or_default();
        LegFit {
            body: Soup::new(corners.iter().map(|t| t.map(|i| points[i as usize])).collect()),
            corners,
            points,
            model: placed.skeleton.rest_model(),
            shapes: std::cell::RefCell::new(Vec::new()),
            answers: std::cell::RefCell::new(Vec::new()),
            eps: crate::clash::EPS * length,
            tolerance: 0.5 * crate::quality::PARTS_TOLERANCE * length,
        }
    }

    /// Leg `l`'s [`LegShape`], made the first time it is asked for.
    fn shape(&self, placed: &Placed, k: usize, l: &crate::Limb) -> std::rc::Rc<LegShape> {
        if let Some((_, s)) = self.shapes.borrow().iter().find(|(m, _)| *m == k) {
            return s.clone();
        }
        let at = |j: usize| Vec3::from(self.model[j].translation);
        let (hip, knee, foot) = (at(l.joints[0]), at(l.joints[1]), at(l.joints[2]));
        let reach =
            placed.positions[placed.parts[l.part].vertices.clone()].iter().fold((0.0f32, 0.0f32), |(a, b), v| {
                let p = placed.place.point(*v);
                let (du, dl) = (segment_distance(p, hip, knee), segment_distance(p, knee, foot));
                if du <= dl { (a.max(du), b) } else { (a, b.max(dl)) }
            });
        let (zone, far) = (l.lengths[0] + l.radius, l.length() + reach.0.max(reach.1));
        // The corners of the triangles not wholly in the zone with a corner within the leg's
        // length and reach of the hip, and their longest edge.
        let mut edge = 0.0f32;
        let mut taken = vec![false; self.points.len()];
        for t in &self.corners {
            let p = t.map(|i| self.points[i as usize]);
            if p.iter().all(|q| q.distance_squared(l.root) <= zone * zone) {
                continue;
            }
            let e = p[0].distance(p[1]).max(p[1].distance(p[2])).max(p[2].distance(p[0]));
            if p.iter().any(|q| q.distance(hip) <= far + e) {
                edge = edge.max(e);
                for &i in t {
                    taken[i as usize] = true;
                }
            }
        }
        // A point of the body beyond the zone lies within an edge of a corner: corners
        // deeper in the zone than that cannot be the nearest to one.
        let inner = (zone - edge).max(0.0);
        let near = self
            .points
            .iter()
            .zip(&taken)
            .filter(|&(p, &t)| t && p.distance_squared(l.root) > inner * inner)
            .map(|(p, _)| *p)
            .collect();
        // The mesh's triangles with a corner the shin or the foot moves (the others turn
        // with the thigh about the hip, in the zone), and their corners' rest points with
        // their weights on the thigh, the shin, the foot and the rest.
        let part = &placed.parts[l.part];
        let weights = |v: usize| {
            let mut w = [0.0f32; 4];
            for (&j, &x) in placed.joints[v].iter().zip(&placed.weights[v]) {
                let j = usize::from(j);
                let slot = l.joints.iter().position(|&m| m == j).unwrap_or(3).min(3);
                w[slot] += x;
            }
            w
        };
        // Each of the part's vertices weighed once, not at each of its triangles.
        let weighed: Vec<[f32; 4]> = part.vertices.clone().map(weights).collect();
        let moves = |v: u32| {
            let w = weighed[v as usize - part.vertices.start];
            w[1] > 0.0 || w[2] > 0.0
        };
        let mut index = vec![u32::MAX; part.vertices.len()];
        let mut skin = Vec::new();
        let mut tris = Vec::new();
        for t in &placed.triangles[part.triangles.clone()] {
            if !t.iter().any(|&v| moves(v)) {
                continue;
            }
            tris.push(t.map(|v| {
                let i = v as usize - part.vertices.start;
                if index[i] == u32::MAX {
                    index[i] = skin.len() as u32;
                    skin.push((placed.place.point(placed.positions[v as usize]), weighed[i]));
                }
                index[i]
            }));
        }
        let s = std::rc::Rc::new(LegShape { hip, knee, foot, reach, near, edge, skin, tris });
        self.shapes.borrow_mut().push((k, s.clone()));
        s
    }

    /// Whether leg `l` (limb `k`) clears the body with its foot at `target` (model space):
    /// the chain solved as the runtime solves it, each bone turned by the least arc from
    /// rest, the foot level, the mesh skinned by its weights (only its triangles that the shin
    /// or the foot moves: the rest stay in the zone). Where no corner of the body's triangles
    /// near it lies within the mesh's reach of the shin and those triangles' longest edge, it
    /// clears without the mesh test. The knee keeps its rest plane: the stances are fitted
    /// before the knee's tilt ([`LegFit::tilt`]), which then only adds to what clears.
    fn clears(&self, placed: &Placed, k: usize, l: &crate::Limb, target: Vec3) -> bool {
        self.clears_with(placed, k, l, target, l.pole)
    }

    /// [`LegFit::clears`] with the knee's way `pole`.
    fn clears_with(&self, placed: &Placed, k: usize, l: &crate::Limb, target: Vec3, pole: Vec3) -> bool {
        let shape = self.shape(placed, k, l);
        let (hip, knee0, foot0) = (shape.hip, shape.knee, shape.foot);
        let (knee, tip) = crate::anim::ik::solve_soft(hip, target, l.lengths[0], l.lengths[1], pole, 0.97);
        // The mesh beyond the zone (the thigh's far end, the knee, the shin and the foot) lies
        // within its reach of the shin (knee to foot joint), the skin's blend at the knee a
        // little more: a body triangle that meets it there has a point within that reach and
        // so a corner within it and its edge.
        let r = shape.reach.0.max(shape.reach.1) * 1.25 + shape.edge;
        let (lo, hi) = (knee.min(tip) - Vec3::splat(r), knee.max(tip) + Vec3::splat(r));
        let near =
            shape.near.iter().any(|&p| p.cmpge(lo).all() && p.cmple(hi).all() && segment_distance(p, knee, tip) <= r);
        if !near {
            return true;
        }
        let q1 = glam::Quat::from_rotation_arc((knee0 - hip).normalize(), (knee - hip).normalize());
        let q2 = glam::Quat::from_rotation_arc(q1 * (foot0 - knee0).normalize(), (tip - knee).normalize()) * q1;
        let moved: Vec<Vec3> = shape
            .skin
            .iter()
            .map(|&(p, [wu, wl, wt, wo])| {
                let mut q = p * wo;
                if wu > 0.0 {
                    q += (hip + q1 * (p - hip)) * wu;
                }
                if wl > 0.0 {
                    q += (knee + q2 * (p - knee0)) * wl;
                }
                if wt > 0.0 {
                    q += (tip + (p - foot0)) * wt;
                }
                q
            })
            .collect();
        let tris: Vec<[Vec3; 3]> = shape.tris.iter().map(|t| t.map(|i| moved[i as usize])).collect();
        let zone = (l.root, l.lengths[0] + l.radius);
        !Probe::new(&tris).crosses_beyond(&self.body, &[zone], self.eps, self.tolerance)
    }

    /// Whether left leg `l` with its foot moved `d` in towards the middle (out for `d < 0`)
    /// clears the body through a stance `stance` long (and a tenth more: a foot lands a
    /// little beyond its planned stance at times) and the swing over it, lifting the foot
    /// `lift` of its leg (at most [`crate::anim::rig::MAX_LIFT_OF_HIP`] of its hip's height)
    /// on the runtime's arc ([`crate::anim::feet`]: along by the smoothstep of its progress,
    /// up by the squared sine), at its [`SWING_POSES`].
    fn clears_over(&self, placed: &Placed, k: usize, l: &crate::Limb, d: f32, stance: f32, lift: f32) -> bool {
        // The same leg, move and stance are asked again when the feet pass again and when the
        // stances are fitted (`lift` is the walker's own): answer as before.
        let key = (k, d.to_bits(), stance.to_bits());
        if let Some(&(.., clear)) = self.answers.borrow().iter().find(|a| (a.0, a.1, a.2) == key) {
            return clear;
        }
        let clear = self.poses_clear(placed, k, l, d, stance, lift);
        self.answers.borrow_mut().push((key.0, key.1, key.2, clear));
        clear
    }

    /// [`LegFit::clears_over`] worked out.
    fn poses_clear(&self, placed: &Placed, k: usize, l: &crate::Limb, d: f32, stance: f32, lift: f32) -> bool {
        let hip_y = self.model[l.joints[0]].translation.y;
        let up = (lift * l.length()).min(crate::anim::rig::MAX_LIFT_OF_HIP * hip_y);
        let half = 0.55 * stance;
        // The stance's ends first: where most legs that cross do.
        SWING_POSES.iter().all(|&s| {
            let along = s * s * (3.0 - 2.0 * s);
            let (dz, dy) = (half * (2.0 * along - 1.0), up * (std::f32::consts::PI * s).sin().powi(2));
            self.clears(placed, k, l, l.tip + Vec3::new(-d, dy, dz))
        })
    }

    /// Left leg `l`'s [`KneeTilt`], its foot moved `d` in towards the middle, its longest
    /// stance `stance`, lifting `lift` of its leg in its swings: at each of [`TILT_SAMPLES`]
    /// offsets from the foot on along the pole's horizontal direction, up to [`TILT_STANCE`]
    /// of the stance and [`TILT_REACH`] of the leg, with the foot on the ground, half its
    /// swing's height over it and the whole (a foot landing far ahead under a body that bobs
    /// and pitches in a trot stands that much nearer its hip: 408's hind feet), the least of
    /// [`TILT_TANGENTS`] that clears ([`LegFit::clears_with`]), the largest where none does;
    /// never less than at the offset before.
    fn tilt(&self, placed: &Placed, k: usize, l: &crate::Limb, d: f32, stance: f32, lift: f32) -> KneeTilt {
        let along = l.pole.with_y(0.0).normalize_or_zero();
        let length = l.length();
        if along == Vec3::ZERO || length <= 0.0 || stance <= 0.0 {
            return KneeTilt::NONE;
        }
        let hip = Vec3::from(self.model[l.joints[0]].translation);
        let up = (lift * length).min(crate::anim::rig::MAX_LIFT_OF_HIP * hip.y);
        let foot = l.tip - Vec3::X * d;
        let reach = (TILT_STANCE * stance).min(TILT_REACH * length);
        let per = (TILT_SAMPLES - 1) as f32 / reach;
        // A knee that clears with the foot farthest on and lifted is taken to clear nearer and
        // lower too (it comes up and on as the foot does): most legs, which are fitted no
        // further (the test costs; the tilt of a leg that crosses there is found at every
        // offset and height, as some cross only with the foot on the ground or half lifted).
        let far = foot + along * reach + Vec3::Y * up;
        if self.clears_with(placed, k, l, far, l.pole) {
            return KneeTilt::NONE;
        }
        let mut tan = [0.0; TILT_SAMPLES];
        let mut most = 0.0f32;
        for (i, slot) in tan.iter_mut().enumerate() {
            let ahead = foot + along * (i as f32 / per);
            for h in [0.0, 0.5 * up, up] {
                let target = ahead + Vec3::Y * h;
                let from = TILT_TANGENTS.iter().position(|&t| t >= most).unwrap_or(0);
                let need = TILT_TANGENTS[from..]
                    .iter()
                    .copied()
                    .find(|&t| self.clears_with(placed, k, l, target, tilted(l.pole, Vec3::X, t)))
                    .unwrap_or(TILT_TANGENTS[TILT_TANGENTS.len() - 1]);
                most = most.max(need);
            }
            *slot = most;
        }
        KneeTilt { along, out: Vec3::X, from: (foot - hip).dot(along), per, tan }
    }

    /// The share of a move `d` in towards the middle that left leg `l` may make (eighths,
    /// found by halving; 1 where the whole move clears, 0 where none does) and stay clear of
    /// the body over its stance and swing ([`LegFit::clears_over`]).
    fn clear_share(&self, placed: &Placed, k: usize, l: &crate::Limb, d: f32, stance: f32, lift: f32) -> f32 {
        let clear = |share: f32| self.clears_over(placed, k, l, share * d, stance, lift);
        if clear(1.0) {
            return 1.0;
        }
        deepest_clear(0.0, 1.0, clear)
    }
}

/// How far each leg's foot reaches ahead of its foot joint along the body, behind it and out
/// to either side (model space, metres): the vertices of the leg's part and its toes, claws or hoof that lie
/// less than the leg's radius above the foot joint (the pad, the shin's end, the foot's
/// accessory), `positions` in the assembly's space and `place` taking them to the model's.
/// Zeros for other limbs.
fn foot_reach(
    limbs: &[crate::Limb],
    parts: &[crate::Part],
    positions: &[Vec3],
    place: &impl Fn(Vec3) -> Vec3,
) -> Vec<(f32, f32, f32)> {
    limbs
        .iter()
        .enumerate()
        .map(|(i, l)| {
            if l.kind != LimbKind::Leg {
                return (0.0, 0.0, 0.0);
            }
            // Up to a radius over the pad (a digitigrade leg's pad lies a hock under its
            // ankle: over it, the shin and a low knee would count as the foot).
            let top = l.tip.y - l.hock + l.radius;
            let own = parts.get(l.part).into_iter();
            let foot = parts.iter().filter(|p| matches!(p.kind, PartKind::Foot { limb } if limb == i));
            own.chain(foot)
                .flat_map(|p| positions[p.vertices.clone()].iter().map(|v| place(*v)))
                .filter(|v| v.y <= top)
                .fold((0.0f32, 0.0f32, 0.0f32), |(ahead, behind, side), v| {
                    (ahead.max(v.z - l.tip.z), behind.max(l.tip.z - v.z), side.max((v.x - l.tip.x).abs()))
                })
        })
        .collect()
}

/// How far each leg's foot may move towards the middle before it meets another part than a
/// leg or a foot (the belly, a tail club or tuft hanging low; model space, metres): over the
/// ground its stance may sweep (half a leg's length either way, and its `reach`), the
/// nearest such vertex inside it lower than half the hip's height, less the foot's width and
/// a quarter of it again. Infinite where nothing is there; 0 for other limbs.
fn inward_room(
    limbs: &[crate::Limb],
    parts: &[crate::Part],
    positions: &[Vec3],
    place: &impl Fn(Vec3) -> Vec3,
    reach: &[(f32, f32, f32)],
) -> Vec<f32> {
    let legs: Vec<usize> = limbs.iter().filter(|l| l.kind == LimbKind::Leg).map(|l| l.part).collect();
    let others: Vec<Vec3> = parts
        .iter()
        .enumerate()
        .filter(|(k, p)| !legs.contains(k) && !p.kind.is_foot())
        .flat_map(|(_, p)| positions[p.vertices.clone()].iter().map(|v| place(*v)))
        .collect();
    limbs
        .iter()
        .zip(reach)
        .map(|(l, &(ahead, behind, width))| {
            if l.kind != LimbKind::Leg {
                return 0.0;
            }
            let sign = if l.side == Some(crate::Side::Left) { 1.0 } else { -1.0 };
            let half = 0.5 * l.length();
            let (lo, hi) = (l.tip.z - half - behind, l.tip.z + half + ahead);
            let nearest = others
                .iter()
                .filter(|v| v.y <= 0.5 * l.root.y && (lo..=hi).contains(&v.z) && sign * v.x <= sign * l.tip.x)
                .map(|v| sign * v.x)
                .fold(f32::NEG_INFINITY, f32::max);
            (sign * l.tip.x - nearest - 1.25 * width).max(0.0)
        })
        .collect()
}

/// The gaits of a walker's legs (none for other kinds); `reach` is each limb's foot reach
/// ([`foot_reach`]) and `inward` how far its foot may move in ([`inward_room`]).
fn gait_set(
    g: &Genome,
    limbs: &[crate::Limb],
    skeleton: &crate::Skeleton,
    reach: &[(f32, f32, f32)],
    inward: &[f32],
) -> GaitSet {
    let legs: Vec<LegLayout> = if g.kind == Kind::Walking {
        let model = skeleton.rest_model();
        limbs
            .iter()
            .enumerate()
            .filter(|(_, l)| l.kind == LimbKind::Leg)
            .map(|(k, l)| LegLayout {
                pair: l.pair,
                left: l.side == Some(crate::Side::Left),
                step: l.step,
                length: l.length(),
                hip_to_foot: l.tip - Vec3::from(model[l.joints[0]].translation),
                // Stances are planned without lowering the body (it lowers only to absorb
                // what the ground and blends add).
                drop: 0.0,
                foot: glam::Vec2::new(l.tip.x, l.tip.z),
                hip_height: model[l.joints[0]].translation.y,
                reach: (reach[k].0, reach[k].1),
                width: reach[k].2,
                inward: inward[k],
            })
            .collect()
    } else {
        Vec::new()
    };
    GaitSet::for_legs(&legs, GaitChoice { hop: g.gait.hop, bound: g.gait.bound, lead: g.gait.lead })
}
