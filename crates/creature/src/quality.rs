//! Measurable checks of a generated creature at rest. Each returns what it measured, so
//! tests and `creature audit` can report worst offenders, not only pass or fail.

use glam::Vec3;

use crate::creature::{Creature, Part};
use crate::geometry;

/// The lowest `y` of any mesh vertex (the ground is `y = 0`).
#[must_use]
pub fn lowest_point(c: &Creature) -> f32 {
    c.mesh.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min)
}

/// Whether every number in the mesh, skeleton and sockets is finite.
#[must_use]
pub fn all_finite(c: &Creature) -> bool {
    let m = &c.mesh;
    m.positions.iter().all(|p| p.is_finite())
        && m.weights.iter().flatten().all(|w| w.is_finite())
        && m.face_colors.iter().flatten().all(|x| x.is_finite())
        && c.skeleton.rest.iter().all(|t| t.translation.is_finite() && t.rotation.is_finite())
        && c.sockets.iter().all(|s| s.position.is_finite() && s.offset.is_finite())
        && [c.body_length, c.ride_height, c.scale, c.speed].iter().all(|x| x.is_finite())
}

fn part_geometry<'a>(c: &'a Creature, part: &Part) -> (&'a [Vec3], Vec<[u32; 3]>) {
    let v0 = part.vertices.start as u32;
    let tris = c.mesh.triangles[part.triangles.clone()].iter().map(|t| t.map(|i| i - v0)).collect();
    (&c.mesh.positions[part.vertices.clone()], tris)
}

/// Spine joints and the midpoints between consecutive ones that lie outside the body, as
/// `(spine index, point)`. Empty when every bone lies inside.
#[must_use]
pub fn bones_outside_body(c: &Creature) -> Vec<(usize, Vec3)> {
    let Some(body) = c.body_part() else {
        return Vec::new();
    };
    let (pos, tris) = part_geometry(c, body);
    let model = c.skeleton.rest_model();
    let at = |k: usize| Vec3::from(model[c.spine[k]].translation);
    let mut out = Vec::new();
    for k in 0..c.spine.len() {
        let mut probes = vec![at(k)];
        if k + 1 < c.spine.len() {
            probes.push(0.5 * (at(k) + at(k + 1)));
        }
        for p in probes {
            if !geometry::contains(p, pos, &tris) {
                out.push((k, p));
            }
        }
    }
    out
}

/// The farthest any of `points` lies from the body surface, as a fraction of body length.
fn worst_surface_offset(c: &Creature, points: impl Iterator<Item = Vec3>) -> f32 {
    let Some(body) = c.body_part() else {
        return 0.0;
    };
    let (pos, tris) = part_geometry(c, body);
    points.map(|p| geometry::distance_to_mesh(p, pos, &tris) / c.body_length).fold(0.0, f32::max)
}

/// The largest distance of a socket from the body surface, as a fraction of body length.
#[must_use]
pub fn worst_socket_offset(c: &Creature) -> f32 {
    worst_surface_offset(c, c.sockets.iter().map(|s| s.position))
}

/// The first vertex whose skin weights break the rules (negative, more than four, not
/// summing to 1 within `1e-5`, or a zero weight on a joint other than 0), with the reason.
#[must_use]
pub fn bad_skin_weight(c: &Creature) -> Option<(usize, String)> {
    let joints = c.skeleton.len();
    for (i, (w, j)) in c.mesh.weights.iter().zip(&c.mesh.joints).enumerate() {
        if w.iter().any(|x| *x < 0.0) {
            return Some((i, format!("negative weight {w:?}")));
        }
        let sum: f32 = w.iter().sum();
        if (sum - 1.0).abs() > 1e-5 {
            return Some((i, format!("weights sum to {sum}")));
        }
        for k in 0..4 {
            if j[k] as usize >= joints {
                return Some((i, format!("joint {} does not exist", j[k])));
            }
            if w[k] == 0.0 && j[k] != 0 {
                return Some((i, format!("zero weight on joint {}", j[k])));
            }
        }
    }
    if c.mesh.weights.len() != c.mesh.positions.len() || c.mesh.joints.len() != c.mesh.positions.len() {
        return Some((0, "weights and vertices differ in count".into()));
    }
    None
}

/// One measured check of one creature: its name, whether it passed, and the measured margin
/// (larger is better; the check passes when it is at least zero).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Check {
    /// Name, as the audit prints it.
    pub name: &'static str,
    /// The margin: how far inside its limit the creature is (negative: by how much it fails).
    pub margin: f32,
}

impl Check {
    /// Whether the check passed.
    #[must_use]
    pub fn passed(&self) -> bool {
        self.margin >= 0.0
    }
}

/// Names of the checks [`audit`] runs, in its order.
pub const CHECKS: [&str; 14] = [
    "finite",
    "ground",
    "part_roots",
    "balance",
    "stride_overlap",
    "limb_clearance",
    "reach",
    "knee_height",
    "limb_fold",
    "head_size",
    "head_height",
    "eyes_visible",
    "accessories_clear",
    "parts_clear",
];

/// How far a head is inside its allometric bounds: length within
/// [`crate::head::LENGTH_RANGE`] of the body length, width at most
/// [`crate::head::WIDTH_FACTOR`] times the neck's base, as a fraction of body length
/// (infinite for fish, whose head is the body's front).
#[must_use]
pub fn head_size_margin(c: &Creature) -> f32 {
    let Some(h) = &c.head else { return f32::INFINITY };
    let (lo, hi) = crate::head::LENGTH_RANGE;
    let l = c.body_length;
    (h.length / l - lo).min(hi - h.length / l).min((crate::head::WIDTH_FACTOR * h.neck_width - h.width) / l)
}

/// How far a standing walker's cranium centre is above its shoulders (the highest side socket
/// of the body's front half, where front legs hang), as a fraction of body length; infinite
/// for other kinds.
#[must_use]
pub fn head_height_margin(c: &Creature) -> f32 {
    let Some(h) = &c.head else { return f32::INFINITY };
    if c.kind() != crate::Kind::Walking {
        return f32::INFINITY;
    }
    let centre = c.spine.len() / 2;
    let shoulder = c
        .sockets
        .iter()
        .filter(|s| s.side != crate::Side::Top && s.spine_index <= centre)
        .map(|s| s.position.y)
        .fold(f32::MIN, f32::max);
    (h.centre.y - shoulder) / c.body_length
}

/// Whether every eye can be seen: a ray from a camera at the eye's side or from one in front
/// (looking along the body's axis) reaches the front of its pupil without meeting any other
/// part. Returns the number of eyes hidden from both (0 passes).
#[must_use]
pub fn hidden_eyes(c: &Creature) -> usize {
    let m = &c.mesh;
    let own: Vec<std::ops::Range<usize>> =
        c.parts.iter().filter(|p| matches!(p.kind, crate::PartKind::Eye(_))).map(|p| p.triangles.clone()).collect();
    let far = 4.0 * c.body_length;
    let blocked = |q: Vec3, cam: Vec3| {
        let from = q + cam * far;
        m.triangles.iter().enumerate().any(|(i, t)| {
            if own.iter().any(|r| r.contains(&i)) {
                return false;
            }
            let [a, b, d] = t.map(|k| m.positions[k as usize]);
            geometry::ray_triangle(from, -cam, a, b, d).is_some_and(|t| t < far - 1e-4 * c.body_length)
        })
    };
    c.eyes
        .iter()
        .filter(|e| {
            let q = e.centre + e.direction * (1.1 * e.radius);
            blocked(q, Vec3::X * e.direction.x.signum()) && blocked(q, Vec3::Z)
        })
        .count()
}

/// How far the swing of a leg (or arm, or hanging leg) is from its rest pose, radians: its
/// rest chain turned about the hip's `x` axis by this much either way covers its stride.
pub(crate) fn swing_angle(l: &crate::Limb) -> f32 {
    let drop = (l.root.y - l.tip.y).abs().max(1e-4);
    if l.half_extent > 0.0 { (l.half_extent / drop).atan().clamp(0.2, 1.0) } else { 0.6 }
}

/// The volumes the limbs sweep, that accessories keep out of: each leg's, arm's and hanging
/// leg's two bones as capsules, turned about the hip's `x` axis through its stride's angle
/// either way (every tenth of it), and each wing's sweep, a half cylinder about the body's
/// axis through its root as long as the wing's chord and as wide as its reach.
pub(crate) struct Sweeps {
    capsules: Vec<(Vec3, Vec3, f32)>,
    /// Bounds of each limb's capsules and their range in `capsules`.
    bounds: Vec<(Vec3, Vec3, std::ops::Range<usize>)>,
    /// z range, root, reach and side of each wing.
    wings: Vec<(f32, f32, Vec3, f32, f32)>,
}

impl Sweeps {
    /// The sweeps of `limbs` in the rest pose `model`, with the mesh they are part of.
    pub(crate) fn new(limbs: &[crate::Limb], model: &[glam::Affine3A], positions: &[Vec3], parts: &[Part]) -> Sweeps {
        let at = |j: usize| Vec3::from(model[j].translation);
        let mut capsules = Vec::new();
        let mut bounds = Vec::new();
        for limb in limbs.iter().filter(|l| {
            matches!(l.kind, crate::LimbKind::Leg | crate::LimbKind::Arm | crate::LimbKind::HangingLeg)
                && l.joints.len() == 3
        }) {
            let (hip, knee, foot) = (at(limb.joints[0]), at(limb.joints[1]), at(limb.joints[2]));
            let a = swing_angle(limb);
            let first = capsules.len();
            let (mut lo, mut hi) = (hip, hip);
            for k in -10..=10 {
                let q = glam::Quat::from_rotation_x(a * k as f32 / 10.0);
                let (k2, f2) = (hip + q * (knee - hip), hip + q * (foot - hip));
                capsules.push((hip, k2, limb.radius));
                capsules.push((k2, f2, 0.7 * limb.radius));
                (lo, hi) = (lo.min(k2).min(f2), hi.max(k2).max(f2));
            }
            let r = Vec3::splat(limb.radius);
            bounds.push((lo - r, hi + r, first..capsules.len()));
        }
        let wings = limbs
            .iter()
            .filter(|w| w.kind == crate::LimbKind::Wing)
            .map(|w| {
                let v = &positions[parts[w.part].vertices.clone()];
                let (z0, z1) = v.iter().fold((f32::MAX, f32::MIN), |(a, b), p| (a.min(p.z), b.max(p.z)));
                let reach = v.iter().map(|p| (*p - w.root).truncate().length()).fold(0.0, f32::max);
                (z0, z1, w.root, reach, (w.tip.x - w.root.x).signum())
            })
            .collect();
        Sweeps { capsules, bounds, wings }
    }

    /// How far `p` lies outside the legs' and the wings' sweeps (negative: inside). A leg's
    /// clearance is measured exactly within `near` of its bounds and counts as `near` beyond.
    pub(crate) fn clearance(&self, p: Vec3, near: f32) -> (f32, f32) {
        let mut swing = f32::INFINITY;
        for (lo, hi, range) in &self.bounds {
            let out = (*lo - p).max(p - *hi).max_element();
            if out > near {
                swing = swing.min(near);
                continue;
            }
            for (a, b, r) in &self.capsules[range.clone()] {
                swing = swing.min(geometry::point_segment_distance(p, *a, *b) - r);
            }
        }
        let wing = self
            .wings
            .iter()
            .map(|(z0, z1, root, reach, side)| {
                (z0 - p.z).max(p.z - z1).max((p - *root).truncate().length() - reach).max(-side * (p.x - root.x))
            })
            .fold(f32::INFINITY, f32::min);
        (swing, wing)
    }
}

/// Farthest an accessory may lie from the body at its attachment, in body lengths.
pub const ACCESSORY_TOUCH: f32 = 0.01;

/// How well the back, neck and tail accessories ([`crate::PartKind::is_accessory`]) sit, as a
/// fraction of body length; the smallest of three margins:
/// - leg swing: the distance of every accessory vertex from every leg's, arm's and hanging
///   leg's swept volume (its two bones as capsules of their radii, turned about the hip's
///   `x` axis through the stride's angle either way, sampled every tenth of it);
/// - wing sweep: how far every accessory vertex lies outside each wing's sweep, the half
///   cylinder about the body's axis through the wing root that holds the wing's whole flap
///   (as long as the wing's chord, as wide as its reach from the root);
/// - attachment: [`ACCESSORY_TOUCH`] minus the gap between the body and each connected piece
///   of an accessory (a plate, a spike, a club), at its nearest vertex; a vertex of either
///   inside the other touches, and so does a piece with a vertex inside a piece that touches
///   (a club's knob).
///
/// Infinite when the creature has no accessory.
#[must_use]
pub fn accessories_margin(c: &Creature) -> f32 {
    let m = accessory_margins(c);
    m.swing.min(m.wing).min(m.touch)
}

/// The three margins of [`accessories_margin`], each infinite where nothing is measured.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccessoryMargins {
    /// Clearance from the legs' swept volumes.
    pub swing: f32,
    /// Clearance from the wings' sweeps.
    pub wing: f32,
    /// [`ACCESSORY_TOUCH`] minus the widest gap between a piece and the body.
    pub touch: f32,
}

/// The three margins of [`accessories_margin`] one by one.
#[must_use]
pub fn accessory_margins(c: &Creature) -> AccessoryMargins {
    let mut out = AccessoryMargins { swing: f32::INFINITY, wing: f32::INFINITY, touch: f32::INFINITY };
    let parts: Vec<&Part> = c.parts.iter().filter(|p| p.kind.is_accessory()).collect();
    if parts.is_empty() {
        return out;
    }
    let l = c.body_length;
    let m = &c.mesh;
    let model = c.skeleton.rest_model();
    let sweeps = Sweeps::new(&c.limbs, &model, &m.positions, &c.parts);
    let body = c.body_part();
    for part in parts {
        for p in &m.positions[part.vertices.clone()] {
            let (swing, wing) = sweeps.clearance(*p, f32::INFINITY);
            out.swing = out.swing.min(swing / l);
            out.wing = out.wing.min(wing / l);
        }
        if let Some(body) = body {
            let (bp, bt) = part_geometry(c, body);
            let pieces = pieces(c, part);
            let gaps: Vec<f32> = pieces.iter().map(|piece| piece_gap(piece, bp, &bt) / l).collect();
            for (piece, gap) in pieces.iter().zip(&gaps) {
                // A piece on another piece that sits on the body (a club's knob) is attached.
                let carried = *gap > ACCESSORY_TOUCH
                    && pieces.iter().zip(&gaps).any(|((qv, qt), g)| {
                        *g <= ACCESSORY_TOUCH && piece.0.iter().any(|p| geometry::contains(*p, qv, qt))
                    });
                out.touch = out.touch.min(if carried { ACCESSORY_TOUCH } else { ACCESSORY_TOUCH - gap });
            }
        }
    }
    out
}

/// The connected piece of each vertex `v0..v0 + n` of the triangles `tris` (which index only
/// those vertices), numbered from 0 in the order of their first vertex, and the number of
/// pieces.
pub(crate) fn piece_ids(tris: &[[u32; 3]], v0: usize, n: usize) -> (Vec<usize>, usize) {
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    let mut parent: Vec<usize> = (0..n).collect();
    for t in tris {
        let [a, b, d] = t.map(|i| i as usize - v0);
        let ra = root(&mut parent, a);
        for x in [b, d] {
            let rx = root(&mut parent, x);
            parent[rx] = ra;
        }
    }
    let mut number = vec![usize::MAX; n];
    let mut count = 0;
    let ids = (0..n)
        .map(|i| {
            let r = root(&mut parent, i);
            if number[r] == usize::MAX {
                number[r] = count;
                count += 1;
            }
            number[r]
        })
        .collect();
    (ids, count)
}

/// Each connected piece of a part (pieces share no vertex): its vertices and its triangles,
/// indexing them.
fn pieces(c: &Creature, part: &Part) -> Vec<(Vec<Vec3>, Vec<[u32; 3]>)> {
    let v0 = part.vertices.start;
    let tris = &c.mesh.triangles[part.triangles.clone()];
    let (ids, count) = piece_ids(tris, v0, part.vertices.len());
    let mut out: Vec<(Vec<Vec3>, Vec<[u32; 3]>)> = vec![(Vec::new(), Vec::new()); count];
    let mut local = vec![0u32; ids.len()];
    for (i, &k) in ids.iter().enumerate() {
        local[i] = out[k].0.len() as u32;
        out[k].0.push(c.mesh.positions[v0 + i]);
    }
    for t in tris {
        let [a, b, d] = t.map(|i| i as usize - v0);
        out[ids[a]].1.push([local[a], local[b], local[d]]);
    }
    out
}

/// The gap between a closed piece and the body: zero when they overlap (a vertex of either
/// inside the other), else the distance from the body's surface of the piece's vertex
/// nearest it (of the three nearest the body's vertices).
fn piece_gap(piece: &(Vec<Vec3>, Vec<[u32; 3]>), bp: &[Vec3], bt: &[[u32; 3]]) -> f32 {
    let (pv, pt) = piece;
    let (lo, hi) = pv.iter().fold((Vec3::MAX, Vec3::MIN), |(a, b), p| (a.min(*p), b.max(*p)));
    // Body vertices within the piece's bounds inside it (a club around the tail's end).
    if bp.iter().any(|q| q.cmpge(lo).all() && q.cmple(hi).all() && geometry::contains(*q, pv, pt)) {
        return 0.0;
    }
    let mut near: Vec<(f32, Vec3)> =
        pv.iter().map(|p| (bp.iter().map(|q| q.distance_squared(*p)).fold(f32::MAX, f32::min), *p)).collect();
    near.sort_by(|a, b| a.0.total_cmp(&b.0));
    near.iter()
        .take(3)
        .map(|(_, p)| if geometry::contains(*p, bp, bt) { 0.0 } else { geometry::distance_to_mesh(*p, bp, bt) })
        .fold(f32::MAX, f32::min)
}

/// Centre of mass of the whole mesh, from the volume of its closed parts.
#[must_use]
pub fn centre_of_mass(c: &Creature) -> Vec3 {
    geometry::volume_centroid(&c.mesh.positions, &c.mesh.triangles).1
}

fn legs(c: &Creature) -> impl Iterator<Item = &crate::Limb> {
    c.limbs.iter().filter(|l| l.kind == crate::LimbKind::Leg)
}

/// Balance margin of a walker, as a fraction of body length: how far the rest centre of mass,
/// projected on the ground, lies inside the support polygon (the convex hull of the feet's
/// footprints). The audit asks for at least [`crate::attach::walking::BALANCE_MARGIN`].
#[must_use]
pub fn balance_margin(c: &Creature) -> f32 {
    let com = centre_of_mass(c);
    let hull = crate::attach::walking::support_polygon(
        legs(c).map(|l| (glam::Vec2::new(l.tip.x, l.tip.z), l.foot_radius, l.foot_length)),
    );
    geometry::inside_distance(&hull, glam::Vec2::new(com.x, com.z)) / c.body_length
}

/// The smallest gap between two same-side legs' (and arms') swept footprints along the body,
/// minus the footprints, as a fraction of body length (negative: they overlap).
#[must_use]
pub fn stride_gap(c: &Creature) -> f32 {
    let walkers: Vec<&crate::Limb> =
        c.limbs.iter().filter(|l| matches!(l.kind, crate::LimbKind::Leg | crate::LimbKind::Arm)).collect();
    let mut worst = f32::MAX;
    for (i, a) in walkers.iter().enumerate() {
        for b in &walkers[i + 1..] {
            if a.side == b.side {
                let gap = (a.root.z - b.root.z).abs() - a.half_extent - b.half_extent;
                worst = worst.min(gap / c.body_length);
            }
        }
    }
    worst
}

/// The smallest clearance between the bones of two different legs or arms at rest (capsules
/// of their bone radii), as a fraction of body length (negative: they intersect).
#[must_use]
pub fn limb_clearance(c: &Creature) -> f32 {
    let model = c.skeleton.rest_model();
    let at = |j: usize| Vec3::from(model[j].translation);
    let capsules: Vec<(usize, Capsule)> = c
        .limbs
        .iter()
        .enumerate()
        .filter(|(_, l)| matches!(l.kind, crate::LimbKind::Leg | crate::LimbKind::Arm | crate::LimbKind::HangingLeg))
        .flat_map(|(i, l)| bone_capsules([at(l.joints[0]), at(l.joints[1]), at(l.joints[2])], l.radius).map(|b| (i, b)))
        .collect();
    let mut worst = f32::MAX;
    for (n, a) in capsules.iter().enumerate() {
        for b in &capsules[n + 1..] {
            if a.0 != b.0 {
                worst = worst.min(capsule_gap(a.1, b.1) / c.body_length);
            }
        }
    }
    worst
}

/// A bone as a capsule: its two ends and its radius.
pub(crate) type Capsule = (Vec3, Vec3, f32);

/// A two-bone limb's bones, from its hip, knee and tip, as [`limb_clearance`] measures them:
/// the upper bone of the limb's radius, the lower of 0.7 of it.
pub(crate) fn bone_capsules([hip, knee, tip]: [Vec3; 3], radius: f32) -> [Capsule; 2] {
    [(hip, knee, radius), (knee, tip, 0.7 * radius)]
}

/// The gap between two capsules (negative: they intersect).
pub(crate) fn capsule_gap(a: Capsule, b: Capsule) -> f32 {
    geometry::segment_distance(a.0, a.1, b.0, b.1) - a.2 - b.2
}

/// The worst resting reach of a leg: how far inside `[0.5, 0.98]` of its full length each
/// foot lies from its hip (negative: outside).
#[must_use]
pub fn reach_margin(c: &Creature) -> f32 {
    let model = c.skeleton.rest_model();
    legs(c)
        .map(|l| {
            let d = Vec3::from(model[l.joints[0]].translation).distance(Vec3::from(model[l.joints[2]].translation));
            let r = d / l.length();
            (r - 0.5).min(0.98 - r)
        })
        .fold(f32::MAX, f32::min)
}

/// Hip, knee and tip joints of each two-bone limb of `kinds` at rest, with the limb.
fn chains<'a>(
    c: &'a Creature,
    model: &'a [glam::Affine3A],
    kinds: &'a [crate::LimbKind],
) -> impl Iterator<Item = (&'a crate::Limb, [Vec3; 3])> + 'a {
    c.limbs
        .iter()
        .filter(|l| kinds.contains(&l.kind) && l.joints.len() == 3)
        .map(|l| (l, [l.joints[0], l.joints[1], l.joints[2]].map(|j| Vec3::from(model[j].translation))))
}

/// The worst fold of a leg, hanging leg or arm at rest: how far inside the hip–tip segment
/// each knee projects on the hip–tip line, as a fraction of body length (negative: the limb
/// folds back through itself past its tip, or behind its hip). Infinite when there are none.
#[must_use]
pub fn fold_margin(c: &Creature) -> f32 {
    use crate::LimbKind::{Arm, HangingLeg, Leg};
    let model = c.skeleton.rest_model();
    chains(c, &model, &[Leg, HangingLeg, Arm])
        .map(|(_, [hip, knee, tip])| {
            let d = hip.distance(tip);
            let a = (knee - hip).dot((tip - hip).normalize_or_zero());
            a.min(d - a) / c.body_length
        })
        .fold(f32::INFINITY, f32::min)
}

/// The lowest knee of a walker's standing legs above its foot joint, as a fraction of body
/// length (negative: a knee below its foot, folded under it into the ground). Infinite when
/// there are none.
#[must_use]
pub fn knee_margin(c: &Creature) -> f32 {
    let model = c.skeleton.rest_model();
    chains(c, &model, &[crate::LimbKind::Leg])
        .map(|(_, [_, knee, tip])| (knee.y - tip.y) / c.body_length)
        .fold(f32::INFINITY, f32::min)
}

/// The most intersection curve two parts may share beyond their attachment, in body lengths
/// (see [`crate::clash`]): a crossing shorter than this does not show.
pub const PARTS_TOLERANCE: f32 = 1e-3;

/// How clear of each other the parts are at rest: [`PARTS_TOLERANCE`] minus the longest
/// intersection curve of two parts outside what their attachment allows (the mesh–mesh test
/// of [`crate::clash::clashes`]), in body lengths.
#[must_use]
pub fn parts_clear_margin(c: &Creature) -> f32 {
    let atts = crate::clash::attachments(c);
    parts_margin(c, &atts, &crate::clash::rest_triangles(c), &c.skeleton.rest_model())
}

/// [`parts_clear_margin`] in any pose: the mesh's triangles as `tris` (corners per
/// triangle, in mesh order) with the joints' world transforms `world`.
#[must_use]
pub fn parts_margin(
    c: &Creature,
    atts: &[crate::clash::Attachment],
    tris: &[[Vec3; 3]],
    world: &[glam::Affine3A],
) -> f32 {
    let worst = crate::clash::clashes(c, atts, tris, world).iter().map(|k| k.length).fold(0.0, f32::max);
    PARTS_TOLERANCE - worst / c.body_length
}

/// The farthest a limb's root lies from the body surface, as a fraction of body length.
#[must_use]
pub fn worst_root_offset(c: &Creature) -> f32 {
    worst_surface_offset(c, c.limbs.iter().map(|l| l.root))
}

/// Every believability check of one creature at rest. Checks that do not apply to its kind
/// (balance for a fish) pass with an infinite margin.
#[must_use]
pub fn audit(c: &Creature) -> [Check; 14] {
    let walker = c.kind() == crate::Kind::Walking;
    let na = f32::INFINITY;
    let finite = if all_finite(c) { na } else { -1.0 };
    let or_na = |x: f32| if x == f32::MAX { na } else { x };
    [
        Check { name: CHECKS[0], margin: finite },
        Check { name: CHECKS[1], margin: lowest_point(c) / c.body_length },
        Check { name: CHECKS[2], margin: 0.02 - worst_root_offset(c) },
        Check {
            name: CHECKS[3],
            margin: if walker { balance_margin(c) - crate::attach::walking::BALANCE_MARGIN } else { na },
        },
        Check { name: CHECKS[4], margin: or_na(stride_gap(c)) },
        Check { name: CHECKS[5], margin: or_na(limb_clearance(c)) },
        Check { name: CHECKS[6], margin: if walker { or_na(reach_margin(c)) } else { na } },
        Check { name: CHECKS[7], margin: knee_margin(c) },
        Check { name: CHECKS[8], margin: fold_margin(c) },
        Check { name: CHECKS[9], margin: head_size_margin(c) },
        Check { name: CHECKS[10], margin: head_height_margin(c) },
        Check { name: CHECKS[11], margin: if hidden_eyes(c) == 0 { na } else { -(hidden_eyes(c) as f32) } },
        Check { name: CHECKS[12], margin: accessories_margin(c) },
        Check { name: CHECKS[13], margin: parts_clear_margin(c) },
    ]
}

/// Pass counts and worst offenders of one check over many seeds.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckStats {
    /// Check name.
    pub name: &'static str,
    /// Creatures that passed.
    pub passed: u64,
    /// Creatures checked.
    pub total: u64,
    /// The smallest margins seen, `(seed, margin)`, smallest first (at most five).
    pub worst: Vec<(u64, f32)>,
}

/// Aggregates [`audit`] results over seeds.
#[derive(Clone, Debug, PartialEq)]
pub struct AuditReport {
    /// One entry per check, in [`CHECKS`] order.
    pub checks: Vec<CheckStats>,
}

impl Default for AuditReport {
    /// A report of the rest checks, [`CHECKS`].
    fn default() -> Self {
        AuditReport::new(&CHECKS)
    }
}

impl AuditReport {
    /// An empty report of the checks named `names`, in that order.
    #[must_use]
    pub fn new(names: &[&'static str]) -> AuditReport {
        AuditReport {
            checks: names.iter().map(|n| CheckStats { name: n, passed: 0, total: 0, worst: Vec::new() }).collect(),
        }
    }

    /// Adds one creature's checks.
    pub fn add(&mut self, seed: u64, checks: &[Check]) {
        for (s, c) in self.checks.iter_mut().zip(checks) {
            s.total += 1;
            if c.passed() {
                s.passed += 1;
            }
            if c.margin.is_finite() || c.margin.is_nan() {
                s.worst.push((seed, c.margin));
                s.worst.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
                s.worst.truncate(5);
            }
        }
    }

    /// Whether every check passed for every creature.
    #[must_use]
    pub fn all_passed(&self) -> bool {
        self.checks.iter().all(|c| c.passed == c.total)
    }
}

/// The rough ground of the motion audit for `c`: rolling bumps a quarter of its ride height
/// high, cells a tenth of its body length, 60 body lengths across.
#[must_use]
pub fn rough_ground(c: &Creature) -> crate::HeightField {
    let l = c.body_length;
    crate::HeightField::rolling(60.0 * l.max(0.5), 0.1 * l, 0.25 * c.ride_height)
}

/// Names of the checks [`motion`] runs, in its order.
pub const MOTION_CHECKS: [&str; 10] = [
    "motion_finite",
    "slide_straight",
    "slide_turning",
    "slide_gait_change",
    "footfall",
    "joint_turn",
    "knee_above_foot",
    "feet_on_ground",
    "body_above_ground",
    "foot_reach",
];

/// Largest turn of a limb joint's local rotation in one tick that the motion audit allows,
/// radians (30°); buzzing wings are exempt.
pub const MAX_JOINT_TURN: f32 = std::f32::consts::PI / 6.0;

/// What the motion audit's schedule is doing at a moment, for measuring foot slide
/// separately.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Segment {
    /// Walking straight, slowing, stopping.
    Straight,
    /// Speeding up to the fastest gait, running, slowing back to a walk.
    GaitChange,
    /// Turning while walking, and on the spot.
    Turning,
}

/// The segment of the [`audit_control`] schedule at time `t`, and whether the gait is steady
/// there (the footfall check's windows: the last two seconds of the walk, the last 1.5 s of
/// the run).
#[must_use]
pub fn audit_segment(t: f32) -> (Segment, bool) {
    match t {
        t if t < 5.0 => (Segment::Straight, t >= 3.0),
        t if t < 10.0 => (Segment::GaitChange, (6.5..8.0).contains(&t)),
        t if t < 16.0 => (Segment::Turning, false),
        t if t < 18.0 => (Segment::Straight, false),
        _ => (Segment::Turning, false),
    }
}

/// The control schedule of the motion audit at time `t` (20 s): walk; speed up to the
/// fastest comfortable gait ([`crate::Motion::run_speed`]) and back; turn left, turn right
/// while walking; slow down; stop; turn on the spot.
#[must_use]
pub fn audit_control(c: &Creature, t: f32) -> crate::anim::Control {
    let v = c.speed;
    let (forward, turn) = match t {
        t if t < 5.0 => (v, 0.0),
        t if t < 8.0 => (c.motion.run_speed, 0.0),
        t if t < 10.0 => (v, 0.0),
        t if t < 13.0 => (v, 0.7),
        t if t < 16.0 => (v, -0.7),
        t if t < 17.0 => (0.5 * v, 0.0),
        t if t < 18.0 => (0.0, 0.0),
        _ => (0.0, 0.8),
    };
    crate::anim::Control { forward, turn }
}

/// Runs a creature for `seconds` of the [`audit_control`] schedule on `ground` and measures
/// its motion: no NaN; planted feet slide at most 2% of the distance their rest points
/// travel, measured separately for walking straight, turning and changing gait (margin
/// `0.02 - slide / travel`); in steady gaits each foot is planted when its gait says (margin
/// `0.08 - share of foot-ticks that differ`: a foot pulled beyond its reach lifts early); no
/// limb joint turns more than [`MAX_JOINT_TURN`] in a tick (margin `1 - turn / limit`); no
/// knee below its foot; planted feet on the ground and swinging feet not below it (within 2%
/// of body length); no body
/// vertex below the ground (checked every 6th tick); no foot farther from its hip than its
/// leg is long.
#[must_use]
pub fn motion<G: crate::Ground + ?Sized>(c: &Creature, ground: &G, seconds: f32) -> [Check; 10] {
    use crate::LimbKind;
    use crate::anim::{Animator, Pose, gait};
    let mut anim = Animator::new(c, ground);
    let mut pose = Pose::rest(c);
    let ib = c.inverse_binds();
    let mut skin = vec![glam::Affine3A::IDENTITY; c.skeleton.len()];
    let feet: Vec<usize> = (0..c.limbs.len()).filter(|&i| c.limbs[i].kind == LimbKind::Leg).collect();
    let mut last_tip: Vec<Option<Vec3>> = vec![None; feet.len()];
    let mut last_rest: Vec<Option<Vec3>> = vec![None; feet.len()];
    // Slide and rest-point travel per segment: straight, gait change, turning.
    let mut slide = vec![[0.0f32; 3]; feet.len()];
    let mut travel = [0.0f32; 3];
    let mut finite = true;
    let (mut footfall_bad, mut footfall_n) = (0u32, 0u32);
    let mut turn = 0.0f32;
    let mut knee = f32::MAX;
    let mut on_ground = 0.0f32;
    let mut below = f32::MAX;
    let mut reach = f32::MAX;
    let body = c.body_part().cloned();
    // Limb joints whose per-tick turn is measured (buzzing wings are exempt).
    let turning: Vec<usize> = c
        .limbs
        .iter()
        .filter(|l| !(l.kind == LimbKind::Wing && c.motion.buzzing))
        .flat_map(|l| l.joints.iter().copied())
        .collect();
    let mut last_rot: Vec<glam::Quat> = turning.iter().map(|&j| pose.local[j].rotation).collect();
    let ticks = (seconds / anim.step).round() as u32;
    let bl = c.body_length;
    for k in 0..ticks {
        let t = anim.time() as f32;
        let control = audit_control(c, t);
        let (segment, steady) = audit_segment(t);
        anim.tick(c, ground, control, &mut pose);
        if !pose.world.iter().all(|m| m.is_finite()) {
            finite = false;
            break;
        }
        let seg = match segment {
            Segment::Straight => 0,
            Segment::GaitChange => 1,
            Segment::Turning => 2,
        };
        for (n, &j) in turning.iter().enumerate() {
            let r = pose.local[j].rotation;
            if k > 0 {
                turn = turn.max(r.angle_between(last_rot[n]));
            }
            last_rot[n] = r;
        }
        let root = pose.world[0];
        let gaits = &c.motion.gaits;
        let steady_gait = steady && anim.gait_name(c).is_some() && !anim.blending();
        let mut ground_err = 0.0f32;
        let mut rest_travel = 0.0;
        for (n, &li) in feet.iter().enumerate() {
            let l = &c.limbs[li];
            let tip = Vec3::from(pose.world[l.joints[2]].translation);
            let hip = Vec3::from(pose.world[l.joints[0]].translation);
            let knee_at = Vec3::from(pose.world[l.joints[1]].translation);
            reach = reach.min((l.length() - hip.distance(tip)) / bl + 1e-4);
            knee = knee.min((knee_at.y - tip.y) / bl + 1e-4);
            let rest = root.transform_point3(l.tip.with_y(0.0)).with_y(0.0);
            if let Some(p) = last_rest[n] {
                rest_travel += rest.distance(p) / feet.len() as f32;
            }
            last_rest[n] = Some(rest);
            let stepping = anim.foot_stepping(c, li).unwrap_or(false);
            let g = ground.height_or(tip.x, tip.z, f32::MIN) + l.tip.y;
            if stepping {
                last_tip[n] = None;
                ground_err = ground_err.max(g - tip.y);
            } else {
                if let Some(p) = last_tip[n] {
                    slide[n][seg] += (tip - p).with_y(0.0).length();
                }
                last_tip[n] = Some(tip);
                ground_err = ground_err.max((tip.y - g).abs());
            }
            if steady_gait {
                // The measured footfall against the gait's definition.
                let beat = anim.beats()[n];
                let planted = gait::planted_at(beat, gaits.rates[n], anim.clock());
                footfall_n += 1;
                if planted == stepping {
                    footfall_bad += 1;
                }
            }
        }
        travel[seg] += rest_travel;
        on_ground = on_ground.max(ground_err / bl);
        if k % 6 == 0
            && let Some(b) = &body
        {
            pose.skinning(&ib, &mut skin);
            for v in b.vertices.clone() {
                let (j, w) = (c.mesh.joints[v], c.mesh.weights[v]);
                let p = c.mesh.positions[v];
                let mut q = Vec3::ZERO;
                for i in 0..4 {
                    if w[i] > 0.0 {
                        q += w[i] * skin[j[i] as usize].transform_point3(p);
                    }
                }
                let g = ground.height_or(q.x, q.z, f32::MIN);
                below = below.min((q.y - g) / bl);
            }
        }
    }
    let slide_margin = |seg: usize| {
        let worst = slide.iter().map(|s| s[seg]).fold(0.0, f32::max);
        if feet.is_empty() || travel[seg] < 1e-3 { f32::INFINITY } else { 0.02 - worst / travel[seg] }
    };
    let na = f32::INFINITY;
    let or_na = |x: f32| if x == f32::MAX { na } else { x };
    [
        Check { name: MOTION_CHECKS[0], margin: if finite { na } else { -1.0 } },
        Check { name: MOTION_CHECKS[1], margin: slide_margin(0) },
        Check { name: MOTION_CHECKS[2], margin: slide_margin(2) },
        Check { name: MOTION_CHECKS[3], margin: slide_margin(1) },
        Check {
            name: MOTION_CHECKS[4],
            margin: if footfall_n == 0 { na } else { 0.08 - footfall_bad as f32 / footfall_n as f32 },
        },
        Check { name: MOTION_CHECKS[5], margin: 1.0 - turn / MAX_JOINT_TURN },
        Check { name: MOTION_CHECKS[6], margin: or_na(knee) },
        Check { name: MOTION_CHECKS[7], margin: if feet.is_empty() { na } else { 0.02 - on_ground } },
        Check { name: MOTION_CHECKS[8], margin: if below == f32::MAX { na } else { below + 1e-4 } },
        Check { name: MOTION_CHECKS[9], margin: or_na(reach) },
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::accessories::{BackStyle, TailTip};
    use crate::{Genome, Kind};

    /// A creature of `kind` with the given back and tail accessories.
    fn with(kind: Kind, seed: u64, back: BackStyle, tail: TailTip) -> Creature {
        let mut g = Genome::sample(kind, seed);
        g.accessories.back = back;
        g.accessories.tail = tail;
        crate::build(&g)
    }

    fn moved(c: &Creature, name: &str, by: impl Fn(Vec3) -> Vec3) -> Creature {
        let mut bad = c.clone();
        let part = bad.part(name).expect("the part is there").clone();
        for p in &mut bad.mesh.positions[part.vertices] {
            *p = by(*p);
        }
        bad
    }

    #[test]
    fn accessories_clear_passes_and_can_fail() {
        let c = with(Kind::Walking, 3, BackStyle::Plates, TailTip::Club);
        assert!(c.part("plates").is_some() && c.part("tail_club").is_some());
        let ok = accessories_margin(&c);
        assert!(ok >= 0.0 && ok.is_finite(), "{:?}", accessory_margins(&c));
        // Plates lifted off the back float.
        let up = 0.2 * c.body_length;
        let floating = moved(&c, "plates", |p| p + Vec3::Y * up);
        assert!(accessories_margin(&floating) < 0.0);
        // A club dropped onto the first leg's knee is in its swing.
        let knee = Vec3::from(c.skeleton.rest_model()[c.limbs[0].joints[1]].translation);
        let club = c.part("tail_club").unwrap();
        let centre = c.mesh.positions[club.vertices.clone()].iter().sum::<Vec3>() / club.vertices.len() as f32;
        let in_swing = moved(&c, "tail_club", |p| p - centre + knee);
        assert!(accessories_margin(&in_swing) < 0.0);
        // Without accessories there is nothing to check.
        assert_eq!(accessories_margin(&with(Kind::Walking, 3, BackStyle::None, TailTip::None)), f32::INFINITY);
    }

    #[test]
    fn a_dorsal_fin_that_clears_the_one_before_it_at_no_size_is_left_out() {
        // Swimmer 7469's genes ask for two dorsal fins; the second's root lies under the
        // first's trailing edge, so at no size does it clear it. Left out, the rest is clear
        // and the fin kept is numbered from 0.
        let g = Genome::sample(Kind::Swimming, 7469);
        let crate::Limbs::Swimming(s) = &g.limbs else { panic!("a swimmer") };
        assert!(s.dorsal.len() >= 2, "{:?}", s.dorsal);
        let c = crate::build(&g);
        let m = parts_clear_margin(&c);
        assert!(m >= 0.0, "{m}");
        let dorsals: Vec<&str> = c
            .parts
            .iter()
            .filter(|p| p.kind == crate::PartKind::Limb(crate::LimbKind::DorsalFin))
            .map(|p| p.name.as_str())
            .collect();
        assert_eq!(dorsals, ["fin_dorsal0"]);
    }

    #[test]
    fn parts_clear_passes_at_rest_and_fails_for_a_part_moved_into_another() {
        for kind in Kind::ALL {
            for seed in 0..6 {
                let c = crate::build(&Genome::sample(kind, seed));
                let m = parts_clear_margin(&c);
                assert!(m >= 0.0, "{kind} {seed}: {m}");
            }
        }
        // A walker's front left leg moved onto its front right leg crosses it.
        let c = crate::build(&Genome::sample(Kind::Walking, 4));
        let (l, r) = (c.part("leg0_L").unwrap(), c.part("leg0_R").unwrap());
        let shift = c.mesh.positions[r.vertices.start] - c.mesh.positions[l.vertices.start];
        let crossed = moved(&c, "leg0_L", |p| p + 0.95 * shift);
        let atts = crate::clash::attachments(&crossed);
        let found = crate::clash::clashes(
            &crossed,
            &atts,
            &crate::clash::rest_triangles(&crossed),
            &crossed.skeleton.rest_model(),
        );
        let names: Vec<(&str, &str)> = found
            .iter()
            .map(|k| (crossed.parts[k.parts.0].name.as_str(), crossed.parts[k.parts.1].name.as_str()))
            .collect();
        assert!(names.contains(&("leg0_L", "leg0_R")), "{names:?}");
        assert!(parts_clear_margin(&crossed) < 0.0);
        // The head pushed back into the body, its centre on the body's middle bone: inside
        // the body (crossing it, or wholly inside), far from the neck's tip.
        let model = c.skeleton.rest_model();
        let middle = Vec3::from(model[c.spine[c.spine.len() / 2]].translation);
        let to = middle - c.head.as_ref().unwrap().centre;
        let sunk = moved(&c, "head", |p| p + to);
        assert!(parts_clear_margin(&sunk) < 0.0, "{}", parts_clear_margin(&sunk));
        // Shrunk to a tenth about that centre, it lies wholly inside without crossing.
        let small = moved(&sunk, "head", |p| middle + 0.1 * (p - middle));
        let atts = crate::clash::attachments(&small);
        let found = crate::clash::clashes(&small, &atts, &crate::clash::rest_triangles(&small), &model);
        assert!(found.iter().any(|k| small.parts[k.parts.0].name == "body" && small.parts[k.parts.1].name == "head"));
    }

    #[test]
    fn a_thigh_in_its_flank_is_its_attachment_but_a_leg_moved_along_the_body_is_not() {
        let c = crate::build(&Genome::sample(Kind::Walking, 4));
        let atts = crate::clash::attachments(&c);
        let leg = &c.limbs[0];
        let crate::clash::Zone::Ball { radius, .. } = atts[leg.part].zone else { panic!("a leg has a ball") };
        assert!((radius - (leg.lengths[0] + leg.radius)).abs() < 1e-5);
        // The front leg moved back along the flank, past its zone: its thigh crosses the body
        // away from its hip.
        let back = Vec3::NEG_Z * (radius + 0.05 * c.body_length);
        let name = leg.name.clone();
        let along = moved(&c, &name, |p| p + back);
        assert!(parts_clear_margin(&along) < 0.0, "{}", parts_clear_margin(&along));
    }

    #[test]
    fn a_tuft_in_a_wing_sweep_fails() {
        let c = with(Kind::Flying, 5, BackStyle::None, TailTip::Tuft);
        assert!(accessories_margin(&c) >= 0.0);
        let wing = c.limbs.iter().find(|l| l.kind == crate::LimbKind::Wing).unwrap();
        let tuft = c.part("tail_tuft").unwrap();
        let from = c.mesh.positions[tuft.vertices.start];
        let to = 0.5 * (wing.root + wing.tip);
        assert!(accessories_margin(&moved(&c, "tail_tuft", |p| p - from + to)) < 0.0);
    }
}
