//! Mesh–mesh intersection between a creature's parts: an exact triangle–triangle test
//! (Möller's interval overlap, 1997), per-part bounds and a uniform grid per pair of parts,
//! and the rule for where two parts may meet.
//!
//! # Where parts may meet
//!
//! Every part but the body hangs from a *parent* part ([`attachments`]):
//! - legs, arms, hanging legs, wings and fins from the body, at their root;
//! - the head from the body, at its anchor (the neck's tip);
//! - eyes, ears, horns and antennae from the head (a fish's eyes from the body);
//! - the jaw and the beak from the head (a fish's jaw and gill lines from the body), back and
//!   tail accessories from the body, toes, claws and hooves from their leg.
//!
//! A part and its parent may cross only inside the part's *attachment zone*:
//! - a ball about its root ([`Zone::Ball`]). For a leg, an arm or a hanging leg it reaches
//!   the knee (the upper bone's length plus the thigh's radius): a thigh lies in the flank,
//!   as an animal's does, and only the knee, shin and foot must keep out of the body. For
//!   the rest it is [`ATTACH_REACH`] times the part's own radius at its root: a wing's or
//!   fin's root section (the farthest of its vertices within a tenth of its span of the
//!   root), half the head's width, an eye's radius, and for ears, horns and antennae their
//!   root section from their vertex nearest the cranium's centre towards their farthest
//!   vertex. The ball is carried by the joint that moves its root (the main joint of the
//!   part's vertex nearest it);
//! - nowhere limited for *seated* parts ([`Zone::Seated`]), which lie on their parent along
//!   their whole base by design: the jaw and the beak (one mouth in three meshes, so that it
//!   can open), gill lines, back and tail accessories, toes, claws and hooves.
//!
//! A part and its parent's parent (the jaw and the body, a toe and the body) may cross only
//! where the part in between meets that ancestor: inside its zone, or anywhere if it is
//! seated. Two parts on the same parent may cross only where both their zones hold it
//! (a seated part's zone holds everything): an insect's two wings on one socket near it, a
//! gill line under a fin's root, the jaw and the beak anywhere. Any two other parts (a leg
//! and the head, a wing and a tail club, a toe and another leg) may not cross at all.
//!
//! # What counts as crossing
//!
//! Two triangles *cross* when their interiors pass through each other: their intersection is
//! a segment of positive length (longer than [`EPS`] of the body length). Triangles that only
//! touch (at a vertex, along an edge, or lying in one plane) do not cross. A pair of parts
//! fails by the total length of the segments where they cross outside the zone that allows
//! it: the length of their intersection curves, in body lengths. A part that lies inside
//! another without crossing it (its vertex farthest from the zone, outside it, inside the
//! other) fails by its own size (the diagonal of its bounds). [`crate::quality`] allows
//! [`crate::quality::PARTS_TOLERANCE`] of it.

use glam::{Affine3A, Vec3};

use crate::creature::{Creature, LimbKind, PartKind};

/// A part's attachment zone reaches this many times the part's own radius from its root
/// (legs and arms excepted: theirs reaches the knee).
pub const ATTACH_REACH: f32 = 2.0;

/// Distances below this fraction of the body length count as zero in the triangle test: a
/// vertex this near a plane lies in it, and intersections shorter than this are touches.
pub const EPS: f32 = 1e-5;

/// How two triangles meet.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Contact {
    /// They share no point.
    Disjoint,
    /// They share points but do not pass through each other: a vertex or an edge on the
    /// other, or both in one plane and overlapping.
    Touching,
    /// They pass through each other along this segment.
    Crossing(Vec3, Vec3),
}

/// How triangles `a` and `b` meet, with distances below `eps` counted as zero (Möller's test:
/// each triangle's vertices against the other's plane, then the overlap of the two
/// triangles' intervals on the line where the planes meet). Degenerate triangles (no area)
/// are [`Contact::Disjoint`].
#[must_use]
pub fn triangle_contact(a: [Vec3; 3], b: [Vec3; 3], eps: f32) -> Contact {
    match (unit_normal(&a), unit_normal(&b)) {
        (Some(na), Some(nb)) => contact_of(a, na, b, nb, eps),
        _ => Contact::Disjoint,
    }
}

/// A triangle's unit normal; `None` for one without area.
fn unit_normal(t: &[Vec3; 3]) -> Option<Vec3> {
    (t[1] - t[0]).cross(t[2] - t[0]).try_normalize()
}

/// [`triangle_contact`] of triangles with unit normals `na` and `nb` (made once per triangle
/// where one is tested against many).
fn contact_of(a: [Vec3; 3], na: Vec3, b: [Vec3; 3], nb: Vec3, eps: f32) -> Contact {
    let snap = |d: f32| if d.abs() <= eps { 0.0 } else { d };
    let da = a.map(|p| snap(nb.dot(p - b[0])));
    if da.iter().all(|d| *d > 0.0) || da.iter().all(|d| *d < 0.0) {
        return Contact::Disjoint;
    }
    let db = b.map(|p| snap(na.dot(p - a[0])));
    if db.iter().all(|d| *d > 0.0) || db.iter().all(|d| *d < 0.0) {
        return Contact::Disjoint;
    }
    if da.iter().all(|d| *d == 0.0) || db.iter().all(|d| *d == 0.0) {
        return if coplanar_overlap(a, b, na) { Contact::Touching } else { Contact::Disjoint };
    }
    let dir = na.cross(nb);
    let Some(dir) = dir.try_normalize() else {
        // Nearly parallel planes that still straddle each other: treat as one plane.
        return if coplanar_overlap(a, b, na) { Contact::Touching } else { Contact::Disjoint };
    };
    let (Some((a0, a1)), Some((b0, b1))) = (interval(a, da, dir), interval(b, db, dir)) else {
        return Contact::Disjoint;
    };
    let (ta0, ta1, tb0, tb1) = (dir.dot(a0), dir.dot(a1), dir.dot(b0), dir.dot(b1));
    let (lo, hi) = (ta0.max(tb0), ta1.min(tb1));
    if hi < lo - eps {
        return Contact::Disjoint;
    }
    // A triangle that only reaches the other's plane (no vertex strictly on each side of it)
    // touches it; so do intervals that meet at a point.
    let straddles = |d: [f32; 3]| d.iter().any(|x| *x > 0.0) && d.iter().any(|x| *x < 0.0);
    if hi - lo <= eps || !straddles(da) || !straddles(db) {
        return Contact::Touching;
    }
    // The overlap, as points on a's interval (both lie on the same line).
    let at = |t: f32| if ta1 - ta0 > 0.0 { a0.lerp(a1, (t - ta0) / (ta1 - ta0)) } else { a0 };
    Contact::Crossing(at(lo), at(hi))
}

/// The segment where triangle `t` (its vertices' signed distances `d` from the other plane)
/// meets that plane: vertices on it and edges crossing it, ordered along `dir`.
fn interval(t: [Vec3; 3], d: [f32; 3], dir: Vec3) -> Option<(Vec3, Vec3)> {
    let mut pts = [Vec3::ZERO; 3];
    let mut n = 0;
    for i in 0..3 {
        if d[i] == 0.0 {
            pts[n] = t[i];
            n += 1;
        }
    }
    for (i, j) in [(0, 1), (1, 2), (2, 0)] {
        if d[i] * d[j] < 0.0 && n < 3 {
            pts[n] = t[i] + (t[j] - t[i]) * (d[i] / (d[i] - d[j]));
            n += 1;
        }
    }
    if n == 0 {
        return None;
    }
    let (mut lo, mut hi) = (pts[0], pts[0]);
    for p in &pts[1..n] {
        if dir.dot(*p) < dir.dot(lo) {
            lo = *p;
        }
        if dir.dot(*p) > dir.dot(hi) {
            hi = *p;
        }
    }
    Some((lo, hi))
}

/// Whether two triangles in (nearly) one plane with unit normal `n` share a point: an edge
/// of one crosses an edge of the other, or a vertex of one lies inside the other.
fn coplanar_overlap(a: [Vec3; 3], b: [Vec3; 3], n: Vec3) -> bool {
    // Drop the normal's largest axis.
    let m = n.abs();
    let flat = |p: Vec3| {
        if m.x >= m.y && m.x >= m.z {
            glam::Vec2::new(p.y, p.z)
        } else if m.y >= m.z {
            glam::Vec2::new(p.x, p.z)
        } else {
            glam::Vec2::new(p.x, p.y)
        }
    };
    let (a, b) = (a.map(flat), b.map(flat));
    let cross = |o: glam::Vec2, p: glam::Vec2, q: glam::Vec2| (p - o).perp_dot(q - o);
    let segments_meet = |p1: glam::Vec2, p2: glam::Vec2, q1: glam::Vec2, q2: glam::Vec2| {
        let (d1, d2) = (cross(q1, q2, p1), cross(q1, q2, p2));
        let (d3, d4) = (cross(p1, p2, q1), cross(p1, p2, q2));
        d1 * d2 <= 0.0 && d3 * d4 <= 0.0
    };
    let inside = |p: glam::Vec2, t: [glam::Vec2; 3]| {
        let s = [cross(t[0], t[1], p), cross(t[1], t[2], p), cross(t[2], t[0], p)];
        s.iter().all(|x| *x >= 0.0) || s.iter().all(|x| *x <= 0.0)
    };
    for i in 0..3 {
        for j in 0..3 {
            if segments_meet(a[i], a[(i + 1) % 3], b[j], b[(j + 1) % 3]) {
                return true;
            }
        }
    }
    inside(a[0], b) || inside(b[0], a)
}

/// Where a part may cross its parent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Zone {
    /// Anywhere: the part lies on its parent along its whole base.
    Seated,
    /// Within `radius` of a point that joint `joint` carries (`offset` in the joint's rest
    /// frame).
    Ball {
        /// The joint that moves the part's root.
        joint: usize,
        /// The root, in the joint's rest frame.
        offset: Vec3,
        /// Metres.
        radius: f32,
    },
}

/// A part's parent part and where it may cross it (see the [module docs](self)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Attachment {
    /// Index in [`Creature::parts`] of the part it hangs from; `None` for the body (and any
    /// part the rule does not know, which then may cross nothing).
    pub parent: Option<usize>,
    /// Where it may cross its parent.
    pub zone: Zone,
}

impl Zone {
    /// The ball's centre under the joints' world transforms `world`.
    fn centre(&self, world: &[Affine3A]) -> Option<(Vec3, f32)> {
        match *self {
            Zone::Seated => None,
            Zone::Ball { joint, offset, radius } => Some((world[joint].transform_point3(offset), radius)),
        }
    }
}

/// Every part's attachment, in [`Creature::parts`] order.
#[must_use]
pub fn attachments(c: &Creature) -> Vec<Attachment> {
    let m = &c.mesh;
    let model = c.skeleton.rest_model();
    let index = |kind: PartKind| c.parts.iter().position(|p| p.kind == kind);
    let body = index(PartKind::Body);
    let head = index(PartKind::Head);
    // A ball about `root`, carried by the main joint of part `k`'s vertex nearest it.
    let ball = |k: usize, root: Vec3, own: f32| {
        let part = &c.parts[k];
        let near = part
            .vertices
            .clone()
            .min_by(|&i, &j| m.positions[i].distance_squared(root).total_cmp(&m.positions[j].distance_squared(root)));
        let joint = near.map_or(0, |v| {
            let (j, w) = (m.joints[v], m.weights[v]);
            let best = (0..4).max_by(|&x, &y| w[x].total_cmp(&w[y])).unwrap_or(0);
            j[best] as usize
        });
        Zone::Ball { joint, offset: model[joint].inverse().transform_point3(root), radius: own }
    };
    let floor = 1e-3 * c.body_length;
    c.parts
        .iter()
        .enumerate()
        .map(|(k, part)| {
            let seated = |parent: Option<usize>| Attachment { parent, zone: Zone::Seated };
            if let Some(limb) = c.limbs.iter().find(|l| l.part == k) {
                let reach = match limb.kind {
                    // The thigh lies in the flank: the zone reaches the knee.
                    LimbKind::Leg | LimbKind::Arm | LimbKind::HangingLeg => {
                        limb.lengths.first().copied().unwrap_or(0.0) + limb.radius
                    }
                    _ => {
                        let verts = &m.positions[part.vertices.clone()];
                        ATTACH_REACH * root_section(verts, limb.root, limb.tip - limb.root)
                    }
                };
                return Attachment { parent: body, zone: ball(k, limb.root, reach.max(floor)) };
            }
            let on_head = head.or(body);
            match part.kind {
                PartKind::Body | PartKind::Limb(_) => seated(None),
                PartKind::Head => match (&part.anchor, &c.head) {
                    (Some(a), Some(h)) => {
                        Attachment { parent: body, zone: ball(k, *a, ATTACH_REACH * (0.5 * h.width).max(floor)) }
                    }
                    _ => seated(body),
                },
                PartKind::Jaw | PartKind::Beak => seated(on_head),
                // Gills and accessories sit on the body along their whole base; so do a
                // fish's ridge, anal and pelvic fins; its sword on the head (the body's front).
                PartKind::Gill | PartKind::Back(_) | PartKind::Mane | PartKind::TailTip | PartKind::FishFin => {
                    seated(body)
                }
                PartKind::Sword => seated(on_head),
                PartKind::Foot { limb } => seated(c.limbs.get(limb).map(|l| l.part)),
                PartKind::Eye(e) => match c.eyes.get(e) {
                    Some(e) => {
                        Attachment { parent: on_head, zone: ball(k, e.centre, ATTACH_REACH * e.radius.max(floor)) }
                    }
                    None => seated(None),
                },
                PartKind::Ear | PartKind::Horn | PartKind::Antenna => {
                    let (Some(h), Some(hk)) = (&c.head, head) else {
                        return seated(None);
                    };
                    // The base: the vertex nearest the cranium's centre; its radius, the root
                    // section's towards the farthest vertex.
                    let verts = &m.positions[part.vertices.clone()];
                    let root = verts
                        .iter()
                        .copied()
                        .min_by(|a, b| a.distance_squared(h.centre).total_cmp(&b.distance_squared(h.centre)));
                    match root {
                        Some(root) => {
                            let tip = verts
                                .iter()
                                .copied()
                                .fold(root, |f, p| if p.distance(root) > f.distance(root) { p } else { f });
                            let own = root_section(verts, root, tip - root).max(floor);
                            Attachment { parent: Some(hk), zone: ball(k, root, ATTACH_REACH * own) }
                        }
                        None => seated(None),
                    }
                }
            }
        })
        .collect()
}

/// The radius of a part's root section: the farthest of its vertices `verts` from `root`
/// among those within a tenth of `span` (root to tip) of the root, along it.
pub(crate) fn root_section(verts: &[Vec3], root: Vec3, span: Vec3) -> f32 {
    let u = span.normalize_or_zero();
    let reach = 0.1 * span.length();
    verts.iter().filter(|p| (**p - root).dot(u) <= reach).map(|p| p.distance(root)).fold(0.0, f32::max)
}

/// One pair of parts that cross where they may not.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clash {
    /// The two parts, indices in [`Creature::parts`], the lower first.
    pub parts: (usize, usize),
    /// Total length of their intersection curves outside the zone that allows it, metres.
    pub length: f32,
    /// A point on the longest such segment.
    pub at: Vec3,
}

/// Where parts `p` and `q` may cross: `None` nowhere, else inside every zone of the list
/// (an empty list: anywhere).
fn allowed(atts: &[Attachment], p: usize, q: usize) -> Option<Vec<Zone>> {
    // Walk up from `from`: the link whose parent is `to`, if `to` is an ancestor.
    let link = |from: usize, to: usize| {
        let mut x = from;
        for _ in 0..atts.len() {
            match atts[x].parent {
                Some(up) if up == to => return Some(x),
                Some(up) => x = up,
                None => return None,
            }
        }
        None
    };
    let ball = |x: usize| match atts[x].zone {
        Zone::Seated => Vec::new(),
        z @ Zone::Ball { .. } => vec![z],
    };
    if let Some(x) = link(p, q).or_else(|| link(q, p)) {
        return Some(ball(x));
    }
    // Siblings: inside both zones.
    if atts[p].parent.is_some() && atts[p].parent == atts[q].parent {
        return Some([ball(p), ball(q)].concat());
    }
    None
}

/// The pairs of parts whose triangles cross outside what [`attachments`] allows, in the pose
/// where triangle `t` of the mesh has corners `tris[t]` and the joints' world transforms are
/// `world` (the rest pose: [`crate::Skeleton::rest_model`] and the rest mesh). Segments
/// shorter than [`EPS`] of the body length are touches.
#[must_use]
pub fn clashes(c: &Creature, atts: &[Attachment], tris: &[[Vec3; 3]], world: &[Affine3A]) -> Vec<Clash> {
    let eps = EPS * c.body_length;
    let bounds = |range: std::ops::Range<usize>| {
        tris[range].iter().flatten().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
    };
    let boxes: Vec<(Vec3, Vec3)> = c.parts.iter().map(|p| bounds(p.triangles.clone())).collect();
    let mut out = Vec::new();
    for p in 0..c.parts.len() {
        for q in p + 1..c.parts.len() {
            let (lo, hi) = (boxes[p].0.max(boxes[q].0) - eps, boxes[p].1.min(boxes[q].1) + eps);
            if lo.cmpgt(hi).any() {
                continue;
            }
            let zones: Vec<(Vec3, f32)> = match allowed(atts, p, q) {
                Some(z) if z.is_empty() => continue,
                Some(z) => z.iter().filter_map(|z| z.centre(world)).collect(),
                None => Vec::new(),
            };
            let (tp, tq) = (&tris[c.parts[p].triangles.clone()], &tris[c.parts[q].triangles.clone()]);
            if let Some(clash) = pair(tp, tq, (lo, hi), &zones, eps) {
                out.push(Clash { parts: (p, q), ..clash });
            } else if let Some(at) = inside(tp, tq, boxes[q], &zones).or_else(|| inside(tq, tp, boxes[p], &zones)) {
                // One inside the other without crossing it: as much as the inner one is long.
                let inner = if inside(tp, tq, boxes[q], &zones).is_some() { boxes[p] } else { boxes[q] };
                out.push(Clash { parts: (p, q), length: inner.0.distance(inner.1), at });
            }
        }
    }
    out
}

/// A corner of `a` outside the balls `zones` (the one farthest from their first centre) that
/// lies inside the closed triangles `b` (bounds `b_box`): `a` is then inside `b` where it may
/// not be, if it does not cross it.
fn inside(a: &[[Vec3; 3]], b: &[[Vec3; 3]], b_box: (Vec3, Vec3), zones: &[(Vec3, f32)]) -> Option<Vec3> {
    let p = farthest_free(a, zones)?;
    if p.cmplt(b_box.0).any() || p.cmpgt(b_box.1).any() {
        return None;
    }
    // Parity of crossings of a ray in a fixed, slightly skewed direction.
    let dir = inside_dir();
    let hits = b.iter().filter(|t| crate::geometry::ray_triangle(p, dir, t[0], t[1], t[2]).is_some()).count();
    (hits % 2 == 1).then_some(p)
}

/// The corner of `a` outside the balls `zones` farthest from their first centre.
fn farthest_free(a: &[[Vec3; 3]], zones: &[(Vec3, f32)]) -> Option<Vec3> {
    // The first ball's test uses the distance from its centre, which is also the distance
    // the corners are ranked by (made once).
    let (from, first) = zones.first().map_or((Vec3::ZERO, None), |&(c, r)| (c, Some(r * r)));
    let rest = zones.get(1..).unwrap_or_default();
    // The last of the farthest, as `Iterator::max_by` keeps, in `total_cmp`'s order.
    let mut best: Option<(i32, Vec3)> = None;
    for p in a.iter().flatten() {
        let d = p.distance_squared(from);
        let free = first.is_none_or(|r2| d > r2) && rest.iter().all(|(c, r)| p.distance_squared(*c) > r * r);
        if !free {
            continue;
        }
        let key = total_key(d);
        if best.is_none_or(|(b, _)| key >= b) {
            best = Some((key, *p));
        }
    }
    best.map(|(_, p)| p)
}

/// `x`'s place in `f32::total_cmp`'s order, as an integer.
fn total_key(x: f32) -> i32 {
    let bits = x.to_bits() as i32;
    bits ^ ((((bits >> 31) as u32) >> 1) as i32)
}

/// The inside test's ray: a fixed direction, slightly skewed so that it does not graze the
/// mesh's edges, every component positive.
fn inside_dir() -> Vec3 {
    Vec3::new(0.8732, 0.3123, 0.3746).normalize()
}

fn tri_box(t: &[Vec3; 3]) -> (Vec3, Vec3) {
    (t[0].min(t[1]).min(t[2]), t[0].max(t[1]).max(t[2]))
}

/// The crossing of two parts' triangles inside the box `within`, outside where every ball of
/// `zones` holds it (everywhere without a ball).
fn pair(a: &[[Vec3; 3]], b: &[[Vec3; 3]], within: (Vec3, Vec3), zones: &[(Vec3, f32)], eps: f32) -> Option<Clash> {
    let (lo, hi) = within;
    let touches = |t: &[Vec3; 3]| {
        let (l, h) = tri_box(t);
        l.cmple(hi).all() && h.cmpge(lo).all()
    };
    let ta: Vec<&[Vec3; 3]> = a.iter().filter(|t| touches(t) && !held(t, zones)).collect();
    let tb: Vec<&[Vec3; 3]> = b.iter().filter(|t| touches(t) && !held(t, zones)).collect();
    let a_boxes: Vec<(Vec3, Vec3)> = ta.iter().map(|t| tri_box(t)).collect();
    let boxes: Vec<(Vec3, Vec3)> = tb.iter().map(|t| tri_box(t)).collect();
    crossings((&ta, &a_boxes), (&tb, &boxes), within, zones, eps, f32::INFINITY)
}

/// A triangle inside every ball of `zones` crosses nothing outside them (balls are convex).
fn held(t: &[Vec3; 3], zones: &[(Vec3, f32)]) -> bool {
    !zones.is_empty() && zones.iter().all(|(c, r)| t.iter().all(|p| p.distance_squared(*c) <= r * r))
}

/// Whether every triangle in the box `lo`–`hi` is [`held`]: the box's farthest corner from
/// each ball's centre lies in it. Each corner's rounded distance is no larger than that
/// corner's (the same sum of squares of differences at least as large, and rounding keeps
/// order), so the answer holds for the triangles' own tests.
fn box_held((lo, hi): (Vec3, Vec3), zones: &[(Vec3, f32)]) -> bool {
    !zones.is_empty()
        && zones.iter().all(|(c, r)| {
            let m = (lo - *c).abs().max((hi - *c).abs());
            m.dot(m) <= r * r
        })
}

/// The crossing of triangles `ta` and `tb`, each with its triangles' boxes, both already
/// kept to the box `within` and to what the balls `zones` do not hold, outside where every
/// ball holds it; once its length passes `limit`, what it has found so far (the rest could
/// only add to it).
fn crossings(
    (ta, a_boxes): (&[&[Vec3; 3]], &[(Vec3, Vec3)]),
    (tb, boxes): (&[&[Vec3; 3]], &[(Vec3, Vec3)]),
    within: (Vec3, Vec3),
    zones: &[(Vec3, f32)],
    eps: f32,
    limit: f32,
) -> Option<Clash> {
    let (lo, hi) = within;
    if ta.is_empty() || tb.is_empty() {
        return None;
    }
    // A uniform grid over the box holds b's triangles; a's visit the cells they overlap.
    let n = ((tb.len() as f32).cbrt().ceil() as usize).clamp(1, 16);
    let size = (hi - lo).max(Vec3::splat(1e-9));
    // The cell of a point: its place in the box over the cell size, rounded down and held to
    // the grid (a cast to an unsigned integer rounds towards zero and takes what is below zero
    // to zero, which for a place held to the grid is the same as the floor).
    let top = (n - 1) as u32;
    let cell = |p: Vec3| {
        let r = (p - lo) / size * n as f32;
        glam::UVec3::new((r.x as u32).min(top), (r.y as u32).min(top), (r.z as u32).min(top))
    };
    let at = |x: u32, y: u32, z: u32| (x as usize * n + y as usize) * n + z as usize;
    // The grid as one list: each cell's triangles at `items[start[c]..start[c + 1]]`.
    let spans: Vec<(glam::UVec3, glam::UVec3)> = boxes.iter().map(|(l, h)| (cell(*l), cell(*h))).collect();
    let mut start = vec![0u32; n * n * n + 1];
    for (c0, c1) in &spans {
        for x in c0.x..=c1.x {
            for y in c0.y..=c1.y {
                for z in c0.z..=c1.z {
                    start[at(x, y, z) + 1] += 1;
                }
            }
        }
    }
    for i in 1..start.len() {
        start[i] += start[i - 1];
    }
    let mut fill = start.clone();
    let mut items = vec![0u32; start[n * n * n] as usize];
    for (k, (c0, c1)) in spans.iter().enumerate() {
        for x in c0.x..=c1.x {
            for y in c0.y..=c1.y {
                for z in c0.z..=c1.z {
                    let c = at(x, y, z);
                    items[fill[c] as usize] = k as u32;
                    fill[c] += 1;
                }
            }
        }
    }
    // An `a` triangle beyond the box of all of `b`'s meets none of their boxes.
    let (ul, uh) = boxes.iter().fold((Vec3::MAX, Vec3::MIN), |(l, h), b| (l.min(b.0), h.max(b.1)));
    let mut seen = vec![usize::MAX; tb.len()];
    // Each triangle's normal, made when first needed (`None` until then).
    let mut normals: Vec<Option<Option<Vec3>>> = vec![None; tb.len()];
    let mut length = 0.0f32;
    let mut best = (0.0f32, Vec3::ZERO);
    'a: for (ka, (t, &(l, h))) in ta.iter().zip(a_boxes).enumerate() {
        if ul.cmpgt(h + eps).any() || uh.cmplt(l - eps).any() {
            continue;
        }
        let mut na = None;
        let (c0, c1) = (cell(l), cell(h));
        for x in c0.x..=c1.x {
            for y in c0.y..=c1.y {
                for z in c0.z..=c1.z {
                    let c = at(x, y, z);
                    for &kb in &items[start[c] as usize..start[c + 1] as usize] {
                        let kb = kb as usize;
                        if seen[kb] == ka {
                            continue;
                        }
                        seen[kb] = ka;
                        let (bl, bh) = boxes[kb];
                        if bl.cmpgt(h + eps).any() || bh.cmplt(l - eps).any() {
                            continue;
                        }
                        // A triangle without area meets nothing.
                        let Some(na) = *na.get_or_insert_with(|| unit_normal(t)) else { continue 'a };
                        let Some(nb) = *normals[kb].get_or_insert_with(|| unit_normal(tb[kb])) else { continue };
                        if let Contact::Crossing(s, e) = contact_of(**t, na, *tb[kb], nb, eps) {
                            let out = outside_length(s, e, zones);
                            length += out;
                            if out > best.0 {
                                best = (out, 0.5 * (s + e));
                            }
                            if length > limit {
                                break 'a;
                            }
                        }
                    }
                }
            }
        }
    }
    (length > 0.0).then_some(Clash { parts: (0, 0), length, at: best.1 })
}

/// The length of [`crossings`] (0 for none), found without its grid's lists: the `b`
/// triangles that grid would test against each `a` triangle are tested in the order it
/// would test them, so the crossings add up in the same order to the same length. The grid
/// (the same cells, made the same way) holds a `b` triangle in each cell that its box's
/// corners' cells span, and an `a` triangle visits the cells its own box's spans, in order
/// of `x`, then `y`, then `z`, each cell's triangles in order: it meets a `b` triangle in the
/// cells where their spans overlap on every axis, first in the lowest corner of that
/// overlap, and meets the triangles first met in one cell in their order. Here each axis'
/// cells hold the set of the `b` triangles whose spans reach them (bits, 64 to a word): an
/// `a` triangle's candidates are the triangles in the union of its cells on each axis, on
/// all three.
fn crossing_sum(
    (ta, a_boxes): (&[&[Vec3; 3]], &[(Vec3, Vec3)]),
    (tb, boxes): (&[&[Vec3; 3]], &[(Vec3, Vec3)]),
    within: (Vec3, Vec3),
    zones: &[(Vec3, f32)],
    eps: f32,
    limit: f32,
) -> f32 {
    if ta.is_empty() || tb.is_empty() {
        return 0.0;
    }
    // `crossings`' grid, cell for cell.
    let (lo, hi) = within;
    let n = ((tb.len() as f32).cbrt().ceil() as usize).clamp(1, 16);
    let size = (hi - lo).max(Vec3::splat(1e-9));
    let top = (n - 1) as u32;
    let cell = |p: Vec3| {
        let r = (p - lo) / size * n as f32;
        glam::UVec3::new((r.x as u32).min(top), (r.y as u32).min(top), (r.z as u32).min(top))
    };
    let at = |c: glam::UVec3| (c.x as usize * n + c.y as usize) * n + c.z as usize;
    // Per axis and cell, the `b` triangles whose span reaches it: `words` words from
    // `sets[(axis * n + cell) * words]`.
    let words = tb.len().div_ceil(64);
    let mut sets = vec![0u64; 3 * n * words];
    let spans: Vec<(glam::UVec3, glam::UVec3)> = boxes.iter().map(|(l, h)| (cell(*l), cell(*h))).collect();
    for (kb, (s0, s1)) in spans.iter().enumerate() {
        let (w, bit) = (kb / 64, 1u64 << (kb % 64));
        for axis in 0..3 {
            for c in s0[axis]..=s1[axis] {
                sets[(axis * n + c as usize) * words + w] |= bit;
            }
        }
    }
    let (ul, uh) = boxes.iter().fold((Vec3::MAX, Vec3::MIN), |(l, h), b| (l.min(b.0), h.max(b.1)));
    let mut normals: Vec<Option<Option<Vec3>>> = vec![None; tb.len()];
    let mut union = vec![0u64; 3 * words];
    // The `b` triangles one `a` triangle tests: (the cell where it meets each first, its index).
    let mut met: Vec<(usize, usize)> = Vec::new();
    let mut length = 0.0f32;
    for (t, &(l, h)) in ta.iter().zip(a_boxes) {
        let (wl, wh) = (l - eps, h + eps);
        if ul.cmpgt(wh).any() || uh.cmplt(wl).any() {
            continue;
        }
        let (c0, c1) = (cell(l), cell(h));
        union.fill(0);
        for axis in 0..3 {
            let u = &mut union[axis * words..(axis + 1) * words];
            for c in c0[axis]..=c1[axis] {
                let from = (axis * n + c as usize) * words;
                for (x, y) in u.iter_mut().zip(&sets[from..from + words]) {
                    *x |= y;
                }
            }
        }
        met.clear();
        for w in 0..words {
            let mut bits = union[w] & union[words + w] & union[2 * words + w];
            while bits != 0 {
                let kb = w * 64 + bits.trailing_zeros() as usize;
                bits &= bits - 1;
                let (bl, bh) = boxes[kb];
                if bl.cmpgt(wh).any() || bh.cmplt(wl).any() {
                    continue;
                }
                met.push((at(c0.max(spans[kb].0)), kb));
            }
        }
        if met.is_empty() {
            continue;
        }
        // A triangle without area meets nothing.
        let Some(na) = unit_normal(t) else { continue };
        met.sort_unstable();
        for &(_, kb) in &met {
            let Some(nb) = *normals[kb].get_or_insert_with(|| unit_normal(tb[kb])) else { continue };
            if let Contact::Crossing(s, e) = contact_of(**t, na, *tb[kb], nb, eps) {
                length += outside_length(s, e, zones);
                if length > limit {
                    return length;
                }
            }
        }
    }
    length
}

/// How many consecutive triangles of a [`Soup`] share one box.
const CHUNK: usize = 8;

/// Each triangle's box, the box of each run of [`CHUNK`] of them and the box of all (inverted
/// where there are none): what a [`Soup`] and a [`Probe`] keep.
#[allow(clippy::type_complexity)]
fn boxes_of(tris: &[[Vec3; 3]]) -> (Vec<(Vec3, Vec3)>, Vec<(Vec3, Vec3)>, (Vec3, Vec3)) {
    let boxes: Vec<(Vec3, Vec3)> = tris.iter().map(tri_box).collect();
    let join = |(l, h): (Vec3, Vec3), b: &(Vec3, Vec3)| (l.min(b.0), h.max(b.1));
    let chunks: Vec<(Vec3, Vec3)> = boxes.chunks(CHUNK).map(|c| c.iter().fold((Vec3::MAX, Vec3::MIN), join)).collect();
    let bound = chunks.iter().fold((Vec3::MAX, Vec3::MIN), join);
    (boxes, chunks, bound)
}

/// A part's triangles as corners, with each triangle's box, the box of each run of
/// [`CHUNK`] consecutive triangles (a part's triangles are built strip by strip, so
/// neighbours in the list are neighbours on the surface) and the box of all: tested against
/// many times (a body against each try of a moving limb), the boxes are made once, and a
/// run's box keeps a query from looking at its triangles one by one.
#[derive(Clone)]
pub(crate) struct Soup {
    tris: Vec<[Vec3; 3]>,
    boxes: Vec<(Vec3, Vec3)>,
    chunks: Vec<(Vec3, Vec3)>,
    bound: (Vec3, Vec3),
}

impl Soup {
    /// The boxes of triangles `tris`.
    pub(crate) fn new(tris: Vec<[Vec3; 3]>) -> Soup {
        let (boxes, chunks, bound) = boxes_of(&tris);
        Soup { tris, boxes, chunks, bound }
    }

    /// The triangles of mesh `positions`, `triangles`.
    pub(crate) fn of_mesh(positions: &[Vec3], triangles: &[[u32; 3]]) -> Soup {
        Soup::new(triangles.iter().map(|t| t.map(|i| positions[i as usize])).collect())
    }

    /// The box of all the triangles (inverted when there are none).
    pub(crate) fn bound(&self) -> (Vec3, Vec3) {
        self.bound
    }

    /// The triangles whose boxes meet the box `lo`–`hi` and that the balls `zones` do not
    /// hold, in order, with their boxes; a run wholly beyond the box or held is passed over.
    fn select(&self, lo: Vec3, hi: Vec3, zones: &[(Vec3, f32)]) -> (Vec<&[Vec3; 3]>, Vec<(Vec3, Vec3)>) {
        let (mut tris, mut boxes) = (Vec::with_capacity(self.tris.len()), Vec::with_capacity(self.tris.len()));
        let meets = |(l, h): &(Vec3, Vec3)| l.cmple(hi).all() && h.cmpge(lo).all();
        for (k, chunk) in self.chunks.iter().enumerate() {
            if !meets(chunk) || box_held(*chunk, zones) {
                continue;
            }
            let range = k * CHUNK..((k + 1) * CHUNK).min(self.tris.len());
            for (t, b) in self.tris[range.clone()].iter().zip(&self.boxes[range]) {
                if meets(b) && !held(t, zones) {
                    tris.push(t);
                    boxes.push(*b);
                }
            }
        }
        (tris, boxes)
    }

    /// How many of the triangles the ray from `p` along `dir` (every component positive)
    /// passes through; runs wholly behind `p` on some axis, by more than `margin`, are skipped
    /// (the ray only climbs on each axis, so it cannot reach them).
    fn ray_hits(&self, p: Vec3, dir: Vec3, margin: f32) -> usize {
        let behind = p - Vec3::splat(margin);
        let mut hits = 0;
        for (k, chunk) in self.chunks.iter().enumerate() {
            if chunk.1.cmplt(behind).any() {
                continue;
            }
            let range = k * CHUNK..((k + 1) * CHUNK).min(self.tris.len());
            for (t, b) in self.tris[range.clone()].iter().zip(&self.boxes[range]) {
                if b.1.cmplt(behind).any() {
                    continue;
                }
                if crate::geometry::ray_triangle(p, dir, t[0], t[1], t[2]).is_some() {
                    hits += 1;
                }
            }
        }
        hits
    }
}

impl From<Vec<[Vec3; 3]>> for Soup {
    fn from(tris: Vec<[Vec3; 3]>) -> Soup {
        Soup::new(tris)
    }
}

/// The length of segment `s`–`e` outside the common part of the balls `zones` (all of it
/// without a ball).
pub(crate) fn outside_length(s: Vec3, e: Vec3, zones: &[(Vec3, f32)]) -> f32 {
    let len = s.distance(e);
    if zones.is_empty() {
        return len;
    }
    if len <= 0.0 {
        return 0.0;
    }
    // Inside each ball: |s + u (e - s) - c|² ≤ r², u in [0, 1]; the segment's inside part is
    // where every ball holds it.
    let d = e - s;
    let (mut lo, mut hi) = (0.0f32, 1.0f32);
    for (c, r) in zones {
        let f = s - *c;
        let (qa, qb, qc) = (d.dot(d), 2.0 * f.dot(d), f.dot(f) - r * r);
        let disc = qb * qb - 4.0 * qa * qc;
        if disc <= 0.0 {
            return len;
        }
        let root = disc.sqrt();
        lo = lo.max((-qb - root) / (2.0 * qa));
        hi = hi.min((-qb + root) / (2.0 * qa));
    }
    len * (1.0 - (hi - lo).max(0.0))
}

/// Whether the crossing of triangles `a` and `b` outside where every ball of `zones` holds it
/// (everywhere without a ball; two siblings: both their zones), intersections shorter than
/// `eps` counted as touches, is longer than `limit`; or if there is none, whether `a` lies
/// inside `b` there and is longer than `limit` itself: for the build's own repairs. It stops
/// looking once the crossings found pass `limit` (the length only grows as more are added).
pub(crate) fn crosses_beyond(a: &[[Vec3; 3]], b: &Soup, zones: &[(Vec3, f32)], eps: f32, limit: f32) -> bool {
    Probe::new(a).crosses_beyond(b, zones, eps, limit)
}

/// Triangles tested against several [`Soup`]s (a limb at one try against the body, the
/// legs, its mirror), with their boxes made once, as a [`Soup`]'s are: each triangle's, each
/// run of [`CHUNK`]'s and all of them. A run whose box lies beyond the `b` triangles that a
/// test keeps or wholly in its zones, or no farther from the first zone's centre than the
/// farthest corner found so far, is passed over whole.
#[derive(Clone)]
pub(crate) struct Probe<'a> {
    tris: &'a [[Vec3; 3]],
    boxes: Vec<(Vec3, Vec3)>,
    chunks: Vec<(Vec3, Vec3)>,
    bound: (Vec3, Vec3),
}

impl<'a> Probe<'a> {
    /// Triangles `tris` and their boxes (the box of all inverted when there are none).
    pub(crate) fn new(tris: &'a [[Vec3; 3]]) -> Probe<'a> {
        let (boxes, chunks, bound) = boxes_of(tris);
        Probe { tris, boxes, chunks, bound }
    }

    /// The box of the triangles' corners.
    pub(crate) fn bound(&self) -> (Vec3, Vec3) {
        self.bound
    }

    /// [`crosses_beyond`] of these triangles.
    pub(crate) fn crosses_beyond(&self, b: &Soup, zones: &[(Vec3, f32)], eps: f32, limit: f32) -> bool {
        crossing_length_upto(self, b, zones, eps, limit) > limit
    }

    /// The triangles of run `k`, with their boxes.
    fn run(&self, k: usize) -> impl DoubleEndedIterator<Item = (&'a [Vec3; 3], &(Vec3, Vec3))> {
        let range = k * CHUNK..((k + 1) * CHUNK).min(self.tris.len());
        self.tris[range.clone()].iter().zip(&self.boxes[range])
    }

    /// [`farthest_free`] of these triangles where it may lie in the box `lo`–`hi`; `None`
    /// also where it surely lies beyond it. The corners are looked at from the last, a
    /// run at a time: where a limb's far end is built, the farthest is met early, and a run
    /// whose box lies no farther than it from the first zone's centre is passed over (a
    /// distance is a sum of squares: not negative, so `<=` ranks it as `total_cmp` does,
    /// except for NaN, which goes the full way). Once a corner lies farther than the box's
    /// farthest corner, the farthest one cannot lie in the box. Both bounds hold for the
    /// rounded distances too: each is the same sum of squares of differences at least as
    /// large, and rounding keeps order.
    fn farthest_free_in(&self, zones: &[(Vec3, f32)], (lo, hi): (Vec3, Vec3)) -> Option<Vec3> {
        let (from, first) = zones.first().map_or((Vec3::ZERO, None), |&(c, r)| (c, Some(r * r)));
        let rest = zones.get(1..).unwrap_or_default();
        let reach = |(l, h): (Vec3, Vec3)| {
            let m = (l - from).abs().max((h - from).abs());
            m.dot(m)
        };
        let beyond = reach((lo, hi));
        // The last of the farthest in `total_cmp`'s order: from the end, the first of them,
        // replaced only by one strictly farther.
        let mut best: Option<(i32, Vec3)> = None;
        let mut far = f32::NEG_INFINITY;
        for k in (0..self.chunks.len()).rev() {
            if reach(self.chunks[k]) <= far {
                continue;
            }
            for p in self.run(k).rev().flat_map(|(t, _)| t.iter().rev()) {
                let d = p.distance_squared(from);
                if d <= far {
                    continue;
                }
                let free = first.is_none_or(|r2| d > r2) && rest.iter().all(|(c, r)| p.distance_squared(*c) > r * r);
                if !free {
                    continue;
                }
                let key = total_key(d);
                if best.is_none_or(|(b, _)| key > b) {
                    best = Some((key, *p));
                    far = d;
                    if far > beyond {
                        return None;
                    }
                }
            }
        }
        best.map(|(_, p)| p)
    }
}

/// The length [`crosses_beyond`] measures, or once the crossings found pass `limit`, their
/// length so far.
fn crossing_length_upto(probe: &Probe<'_>, b: &Soup, zones: &[(Vec3, f32)], eps: f32, limit: f32) -> f32 {
    // The box of `a` (the smaller, a limb or a head part): only `b`'s triangles in it count.
    let (lo, hi) = probe.bound;
    let within = (lo - eps, hi + eps);
    // Boxes apart: nothing crosses, and no corner of `a` lies in `b`'s box.
    let (bl, bh) = b.bound();
    if within.0.cmpgt(bh).any() || within.1.cmplt(bl).any() {
        return 0.0;
    }
    let (tb, boxes) = b.select(within.0, within.1, zones);
    if !tb.is_empty() {
        // Every triangle of `a` lies in `within` (its own box, widened). One beyond the box
        // of the `b` triangles kept meets none of them (`crossings` would pass over it), nor
        // does a run of them beyond it.
        let (ul, uh) = boxes.iter().fold((Vec3::MAX, Vec3::MIN), |(l, h), b| (l.min(b.0), h.max(b.1)));
        let apart = |(l, h): (Vec3, Vec3)| ul.cmpgt(h + eps).any() || uh.cmplt(l - eps).any();
        let n = probe.tris.len();
        let (mut ta, mut a_boxes) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for k in 0..probe.chunks.len() {
            if apart(probe.chunks[k]) || box_held(probe.chunks[k], zones) {
                continue;
            }
            for (t, &b) in probe.run(k) {
                if apart(b) || held(t, zones) {
                    continue;
                }
                ta.push(t);
                a_boxes.push(b);
            }
        }
        let length = crossing_sum((&ta, &a_boxes), (&tb, &boxes), within, zones, eps, limit);
        if length > 0.0 {
            return length;
        }
    }
    // Inside `b` without crossing it (a leg buried in the belly): as long as `a` is.
    if inside_soup(probe, b, zones).is_some() { lo.distance(hi) } else { 0.0 }
}

/// [`inside`] against a [`Soup`]: its runs wholly behind the tested corner are not looked at.
fn inside_soup(a: &Probe<'_>, b: &Soup, zones: &[(Vec3, f32)]) -> Option<Vec3> {
    let b_box = b.bound();
    let p = a.farthest_free_in(zones, b_box)?;
    if p.cmplt(b_box.0).any() || p.cmpgt(b_box.1).any() {
        return None;
    }
    // Far enough behind that no rounding of the ray test could reach: a thousandth of the
    // box's size.
    let margin = 1e-3 * b_box.0.distance(b_box.1);
    (b.ray_hits(p, inside_dir(), margin) % 2 == 1).then_some(p)
}

/// The rest mesh as corners per triangle, for [`clashes`].
#[must_use]
pub fn rest_triangles(c: &Creature) -> Vec<[Vec3; 3]> {
    c.mesh.triangles.iter().map(|t| t.map(|i| c.mesh.positions[i as usize])).collect()
}

/// The mesh skinned by the joints' world transforms `world` (linear blend skinning with the
/// rest pose's inverse binds), as corners per triangle, for [`clashes`].
#[must_use]
pub fn posed_triangles(c: &Creature, world: &[Affine3A]) -> Vec<[Vec3; 3]> {
    let m = &c.mesh;
    let skin: Vec<Affine3A> = world.iter().zip(c.skeleton.rest_model()).map(|(w, r)| *w * r.inverse()).collect();
    let posed: Vec<Vec3> = m
        .positions
        .iter()
        .zip(m.joints.iter().zip(&m.weights))
        .map(|(p, (j, w))| {
            (0..4).filter(|&i| w[i] > 0.0).map(|i| w[i] * skin[j[i] as usize].transform_point3(*p)).sum()
        })
        .collect();
    m.triangles.iter().map(|t| t.map(|i| posed[i as usize])).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tri(a: [f32; 3], b: [f32; 3], c: [f32; 3]) -> [Vec3; 3] {
        [Vec3::from(a), Vec3::from(b), Vec3::from(c)]
    }

    const E: f32 = 1e-6;

    #[test]
    fn crossing_triangles_meet_along_their_common_segment() {
        // A horizontal triangle and a vertical one through it.
        let a = tri([-1.0, 0.0, -1.0], [1.0, 0.0, -1.0], [0.0, 0.0, 1.0]);
        let b = tri([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 3.0]);
        let Contact::Crossing(s, e) = triangle_contact(a, b, E) else { panic!("they cross") };
        // Both ends on the line x = 0, y = 0, within both triangles: z from 0 to 1 (a's tip).
        for p in [s, e] {
            assert!(p.x.abs() < 1e-6 && p.y.abs() < 1e-6, "{p}");
        }
        let (z0, z1) = (s.z.min(e.z), s.z.max(e.z));
        assert!((z0 - 0.0).abs() < 1e-5 && (z1 - 1.0).abs() < 1e-5, "{z0} {z1}");
        assert!(matches!(triangle_contact(b, a, E), Contact::Crossing(..)));
    }

    #[test]
    fn touching_triangles_do_not_cross() {
        let a = tri([-1.0, 0.0, -1.0], [1.0, 0.0, -1.0], [0.0, 0.0, 1.0]);
        // A vertex resting on a's face.
        let b = tri([0.0, 0.0, 0.0], [0.0, 1.0, 0.5], [0.5, 1.0, -0.5]);
        assert_eq!(triangle_contact(a, b, E), Contact::Touching);
        // An edge lying on a's face.
        let c = tri([-0.2, 0.0, 0.0], [0.2, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert_eq!(triangle_contact(a, c, E), Contact::Touching);
        // Sharing an edge, folded up.
        let d = tri([-1.0, 0.0, -1.0], [1.0, 0.0, -1.0], [0.0, 1.0, -2.0]);
        assert_eq!(triangle_contact(a, d, E), Contact::Touching);
    }

    #[test]
    fn disjoint_triangles_are_disjoint() {
        let a = tri([-1.0, 0.0, -1.0], [1.0, 0.0, -1.0], [0.0, 0.0, 1.0]);
        // Above the plane.
        let b = tri([0.0, 0.5, 0.0], [0.0, 1.0, 0.5], [0.5, 1.0, -0.5]);
        assert_eq!(triangle_contact(a, b, E), Contact::Disjoint);
        // Through a's plane but beside the triangle.
        let c = tri([5.0, -1.0, 0.0], [5.0, 1.0, 0.0], [5.0, 0.0, 3.0]);
        assert_eq!(triangle_contact(a, c, E), Contact::Disjoint);
        // Its line through a's plane crosses the plane's line outside a.
        let d = tri([0.0, -1.0, 1.5], [0.0, 1.0, 1.5], [0.0, 0.0, 3.0]);
        assert_eq!(triangle_contact(a, d, E), Contact::Disjoint);
    }

    #[test]
    fn coplanar_triangles_touch_or_not() {
        let a = tri([-1.0, 0.0, -1.0], [1.0, 0.0, -1.0], [0.0, 0.0, 1.0]);
        let over = tri([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 0.0, 2.0]);
        assert_eq!(triangle_contact(a, over, E), Contact::Touching);
        // One inside the other, no edges crossing.
        let inner = tri([-0.1, 0.0, -0.5], [0.1, 0.0, -0.5], [0.0, 0.0, -0.3]);
        assert_eq!(triangle_contact(a, inner, E), Contact::Touching);
        let apart = tri([3.0, 0.0, 0.0], [4.0, 0.0, 0.0], [3.5, 0.0, 1.0]);
        assert_eq!(triangle_contact(a, apart, E), Contact::Disjoint);
        // Nearly coplanar within the tolerance: still a touch.
        let tilted = tri([0.0, 1e-7, 0.0], [2.0, -1e-7, 0.0], [1.0, 0.0, 2.0]);
        assert_eq!(triangle_contact(a, tilted, E), Contact::Touching);
        // Degenerate triangles have no interior.
        let line = tri([0.0, -1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]);
        assert_eq!(triangle_contact(a, line, E), Contact::Disjoint);
    }

    #[test]
    fn pairwise_sum_matches_the_grid() {
        // Clusters of small random triangles, some crossing, against each other with and
        // without a ball: `crossing_sum` adds up what `crossings` finds, bit for bit, and stops
        // where it stops.
        let mut rnd = crate::test_stream(0x2545_f491_4f6c_dd1d);
        let mut crossed = 0;
        for case in 0..60 {
            let mut soup = |n: usize, spread: f32| -> Vec<[Vec3; 3]> {
                (0..n)
                    .map(|_| {
                        let c = Vec3::new(rnd(), rnd(), rnd()) * spread;
                        [(); 3].map(|_| c + 0.3 * Vec3::new(rnd() - 0.5, rnd() - 0.5, rnd() - 0.5))
                    })
                    .collect()
            };
            let (a, b) = (soup(5 + case % 40, 1.0 + (case % 3) as f32), soup(3 + 7 * case % 150, 1.5));
            let zones: Vec<(Vec3, f32)> = if case % 2 == 0 { vec![(Vec3::splat(0.5), 0.4)] } else { Vec::new() };
            let ta: Vec<&[Vec3; 3]> = a.iter().filter(|t| !held(t, &zones)).collect();
            let tb: Vec<&[Vec3; 3]> = b.iter().filter(|t| !held(t, &zones)).collect();
            let a_boxes: Vec<(Vec3, Vec3)> = ta.iter().map(|t| tri_box(t)).collect();
            let boxes: Vec<(Vec3, Vec3)> = tb.iter().map(|t| tri_box(t)).collect();
            let (lo, hi) = a.iter().flatten().fold((Vec3::MAX, Vec3::MIN), |(l, h), p| (l.min(*p), h.max(*p)));
            let eps = 1e-5;
            let within = (lo - eps, hi + eps);
            for limit in [f32::INFINITY, 0.5, 0.05] {
                let grid =
                    crossings((&ta, &a_boxes), (&tb, &boxes), within, &zones, eps, limit).map_or(0.0, |k| k.length);
                let sum = crossing_sum((&ta, &a_boxes), (&tb, &boxes), within, &zones, eps, limit);
                assert_eq!(grid.to_bits(), sum.to_bits(), "case {case}, limit {limit}");
                crossed += usize::from(sum > 0.0);
            }
        }
        // Not a vacuous match: most cases cross.
        assert!(crossed > 60, "{crossed} of 180 cross");
    }

    #[test]
    fn length_outside_a_ball() {
        let (s, e) = (Vec3::new(-2.0, 0.0, 0.0), Vec3::new(2.0, 0.0, 0.0));
        assert!((outside_length(s, e, &[]) - 4.0).abs() < 1e-6);
        assert!((outside_length(s, e, &[(Vec3::ZERO, 1.0)]) - 2.0).abs() < 1e-5);
        assert!(outside_length(s, e, &[(Vec3::ZERO, 3.0)]).abs() < 1e-6);
        assert!((outside_length(s, e, &[(Vec3::new(0.0, 5.0, 0.0), 1.0)]) - 4.0).abs() < 1e-6);
        // Two balls: only where both hold it (x in [0, 1]).
        let two = [(Vec3::ZERO, 1.0), (Vec3::X, 1.0)];
        assert!((outside_length(s, e, &two) - 3.0).abs() < 1e-5);
    }
}
