//! Auto-rig (thesis 4.1.3): head and tail vertices, a straight spine between them with a bone
//! count driven by body length, joint names, and sockets on each inner bone.

use glam::Vec3;
use serde::{Deserialize, Serialize};

use super::skeleton::{Digits, Skeleton, Transform, joined};
use super::skin::SkinBone;
use crate::genome::Kind;

/// Rest length of one spine bone, in body lengths before scaling; the bone count is the body
/// length divided by this, rounded, clamped to [`MIN_BONES`]`..=`[`MAX_BONES`].
pub const BONE_LENGTH: f32 = 0.09;
/// Fewest spine bones.
pub const MIN_BONES: usize = 7;
/// Most spine bones.
pub const MAX_BONES: usize = 17;
/// The spine's ends stop this fraction of the body length short of the head and tail
/// vertices, so that every bone lies inside the body.
pub const SPINE_INSET: f32 = 0.04;

/// The head and tail vertices: of the vertices within a small threshold of the mesh centre's
/// `x` and `y`, the two farthest apart; the head is the one further along `+z`. The threshold
/// starts at 10% of the body's width and height and widens until the pair spans at least half
/// the body's longest extent (so two neighbours at one end never pass for head and tail).
///
/// # Panics
/// If `positions` has fewer than two vertices.
#[must_use]
pub fn head_and_tail(positions: &[Vec3]) -> (usize, usize) {
    assert!(positions.len() >= 2, "a body needs at least two vertices");
    let centre = positions.iter().copied().sum::<Vec3>() / positions.len() as f32;
    let (lo, hi) = crate::body::ffd::bounds(positions);
    let size = hi - lo;
    let farthest = |candidates: &[usize]| {
        let mut best = (-1.0f32, candidates[0], candidates[candidates.len().min(2) - 1]);
        for (n, &a) in candidates.iter().enumerate() {
            for &b in &candidates[n + 1..] {
                let d = positions[a].distance_squared(positions[b]);
                if d > best.0 {
                    best = (d, a, b);
                }
            }
        }
        best
    };
    let mut frac = 0.1;
    let (_, a, b) = loop {
        let c: Vec<usize> = (0..positions.len())
            .filter(|&i| {
                let d = positions[i] - centre;
                d.x.abs() <= frac * size.x && d.y.abs() <= frac * size.y
            })
            .collect();
        if c.len() >= 2 {
            let best = farthest(&c);
            if best.0.sqrt() >= 0.5 * size.max_element() {
                break best;
            }
        }
        if frac >= 1.0 {
            let all: Vec<usize> = (0..positions.len()).collect();
            break farthest(&all);
        }
        frac *= 1.5;
    };
    if positions[a].z >= positions[b].z { (a, b) } else { (b, a) }
}

/// Spine bone count for a body `length` long: `length / BONE_LENGTH`, clamped, and odd for
/// centre-rooted kinds so the centre bone has as many bones before it as after it.
#[must_use]
pub fn bone_count(kind: Kind, length: f32) -> usize {
    let n = ((length / BONE_LENGTH).round() as usize).clamp(MIN_BONES, MAX_BONES);
    if kind.centre_rooted() && n.is_multiple_of(2) { n + 1 } else { n }
}

/// Which side of its bone a socket is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Side {
    /// `+x`, the creature's left.
    Left,
    /// `-x`, the creature's right.
    Right,
    /// `+y`, the back.
    Top,
}

impl Side {
    /// The name suffix: `L`, `R` or `top`.
    #[must_use]
    pub fn suffix(self) -> &'static str {
        match self {
            Side::Left => "L",
            Side::Right => "R",
            Side::Top => "top",
        }
    }

    /// The direction the socket is found in from its bone.
    #[must_use]
    pub fn direction(self) -> Vec3 {
        match self {
            Side::Left => Vec3::X,
            Side::Right => Vec3::NEG_X,
            Side::Top => Vec3::Y,
        }
    }
}

/// An attachment point on the body surface, parented to a spine bone.
#[derive(Clone, Debug, PartialEq)]
pub struct Socket {
    /// Node name, e.g. `socket_05_L`.
    pub name: String,
    /// Spine position of its bone, counted from the front (`0` is the front-most bone).
    pub spine_index: usize,
    /// Side of the bone.
    pub side: Side,
    /// Joint it is parented to.
    pub joint: usize,
    /// Offset from the joint, in the joint's frame.
    pub offset: Vec3,
    /// Position in model space at rest.
    pub position: Vec3,
}

/// The straight rig of a body, before bending, in body space (the root at the origin).
#[derive(Clone, Debug)]
pub struct BodyRig {
    /// Joints: `root`, then the spine bones; all rest rotations are identity.
    pub skeleton: Skeleton,
    /// Joint of each spine bone, front (`0`) to back.
    pub spine: Vec<usize>,
    /// The segment each spine bone occupies, front to back, as skinning bones.
    pub bones: Vec<SkinBone>,
    /// Neck joints, from the body out (centre-rooted kinds only).
    pub neck: Vec<usize>,
    /// Tail joints, from the body out (centre-rooted kinds only).
    pub tail: Vec<usize>,
    /// Points `q_0..=q_N` dividing the spine into its bones, front to back.
    pub points: Vec<Vec3>,
}

/// Rigs a straight spine from `front` to `back` (already inset) with `n` bones.
///
/// Walkers and flyers (thesis: centre-rooted): `root → spine_00` at the middle of the centre
/// bone, `neck_00…` towards the head and `tail_00…` towards the tail, each joint at its bone's
/// inner end. Swimmers: `root → spine_00` at the head end, one chain `spine_00…spine_{n-1}`
/// to the tail.
#[must_use]
pub fn rig(kind: Kind, front: Vec3, back: Vec3, n: usize) -> BodyRig {
    let points: Vec<Vec3> = (0..=n).map(|i| front.lerp(back, i as f32 / n as f32)).collect();
    let mut sk = Skeleton::default();
    let root = sk.push("root", None, Transform::IDENTITY);
    let mut spine = vec![usize::MAX; n];
    let mut bones = vec![SkinBone { joint: 0, start: Vec3::ZERO, end: Vec3::ZERO }; n];
    let mut neck = Vec::new();
    let mut tail = Vec::new();
    let add = |sk: &mut Skeleton, name: String, parent: usize, at: Vec3| {
        let ppos = model_position(sk, parent);
        sk.push(name, Some(parent), Transform::from_translation(at - ppos))
    };
    if kind.centre_rooted() {
        let c = n / 2;
        let centre = 0.5 * (points[c] + points[c + 1]);
        let s = add(&mut sk, "spine_00".into(), root, centre);
        spine[c] = s;
        bones[c] = SkinBone { joint: s, start: points[c], end: points[c + 1] };
        let mut parent = s;
        for j in 0..c {
            let k = c - 1 - j;
            let joint = add(&mut sk, joined(&["neck_", Digits::new(j, 2).as_str()]), parent, points[k + 1]);
            spine[k] = joint;
            bones[k] = SkinBone { joint, start: points[k + 1], end: points[k] };
            neck.push(joint);
            parent = joint;
        }
        let mut parent = s;
        for j in 0..n - c - 1 {
            let k = c + 1 + j;
            let joint = add(&mut sk, joined(&["tail_", Digits::new(j, 2).as_str()]), parent, points[k]);
            spine[k] = joint;
            bones[k] = SkinBone { joint, start: points[k], end: points[k + 1] };
            tail.push(joint);
            parent = joint;
        }
    } else {
        let mut parent = root;
        for k in 0..n {
            let joint = add(&mut sk, joined(&["spine_", Digits::new(k, 2).as_str()]), parent, points[k]);
            spine[k] = joint;
            bones[k] = SkinBone { joint, start: points[k], end: points[k + 1] };
            parent = joint;
        }
    }
    BodyRig { skeleton: sk, spine, bones, neck, tail, points }
}

fn model_position(sk: &Skeleton, joint: usize) -> Vec3 {
    // Straight rig: all rotations are identity, so positions are sums of translations.
    let mut p = Vec3::ZERO;
    let mut j = Some(joint);
    while let Some(i) = j {
        p += sk.rest[i].translation;
        j = sk.parents[i];
    }
    p
}

/// Sockets at every spine bone but the first and last: from the middle of the bone, the
/// nearest surface point to the left, right and top (a ray cast against the body). Also
/// returns each spine bone's hip width (left–right socket distance; 0 at the ends), and for
/// each socket the triangle it lies on with its barycentric coordinates there.
#[must_use]
pub fn sockets(
    rig: &BodyRig,
    positions: &[Vec3],
    triangles: &[[u32; 3]],
) -> (Vec<Socket>, Vec<f32>, Vec<SurfacePoint>) {
    let n = rig.spine.len();
    let mut out = Vec::with_capacity(3 * n.saturating_sub(2));
    let mut widths = vec![0.0; n];
    let mut surface = Vec::with_capacity(out.capacity());
    let mesh = crate::geometry::RayMesh::new(positions, triangles);
    for k in 1..n.saturating_sub(1) {
        let bone = rig.bones[k];
        let from = 0.5 * (bone.start + bone.end);
        let joint_pos = model_position(&rig.skeleton, rig.spine[k]);
        let mut lr = [Vec3::ZERO; 2];
        for side in [Side::Left, Side::Right, Side::Top] {
            let dir = side.direction();
            let (hit, on) = match mesh.cast(from, dir) {
                Some((d, tri)) => {
                    let hit = from + dir * d;
                    let [a, b, c] = triangles[tri].map(|i| positions[i as usize]);
                    (hit, SurfacePoint::Triangle(tri, barycentric(hit, a, b, c)))
                }
                // The bone is inside the body, so the ray always hits; fall back to the
                // farthest vertex that way should the mesh be open.
                None => {
                    let v = (0..positions.len())
                        .max_by(|&a, &b| positions[a].dot(dir).total_cmp(&positions[b].dot(dir)))
                        .unwrap_or(0);
                    (positions[v], SurfacePoint::Vertex(v))
                }
            };
            surface.push(on);
            match side {
                Side::Left => lr[0] = hit,
                Side::Right => lr[1] = hit,
                Side::Top => {}
            }
            out.push(Socket {
                name: joined(&["socket_", Digits::new(k, 2).as_str(), "_", side.suffix()]),
                spine_index: k,
                side,
                joint: rig.spine[k],
                offset: hit - joint_pos,
                position: hit,
            });
        }
        widths[k] = lr[0].distance(lr[1]);
    }
    (out, widths, surface)
}

/// Where on a mesh a point lies: inside a triangle (with barycentric weights of its three
/// corners) or at a vertex.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SurfacePoint {
    /// Triangle index and barycentric coordinates.
    Triangle(usize, Vec3),
    /// Vertex index.
    Vertex(usize),
}

impl SurfacePoint {
    /// The point on a mesh with these `positions` (for example after the mesh is deformed).
    #[must_use]
    pub fn resolve(self, positions: &[Vec3], triangles: &[[u32; 3]]) -> Vec3 {
        match self {
            SurfacePoint::Triangle(t, w) => {
                let [a, b, c] = triangles[t].map(|i| positions[i as usize]);
                a * w.x + b * w.y + c * w.z
            }
            SurfacePoint::Vertex(v) => positions[v],
        }
    }
}

fn barycentric(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let (v0, v1, v2) = (b - a, c - a, p - a);
    let (d00, d01, d11) = (v0.dot(v0), v0.dot(v1), v1.dot(v1));
    let (d20, d21) = (v2.dot(v0), v2.dot(v1));
    let denom = d00 * d11 - d01 * d01;
    if denom.abs() < 1e-20 {
        return Vec3::new(1.0, 0.0, 0.0);
    }
    let v = (d11 * d20 - d01 * d21) / denom;
    let w = (d00 * d21 - d01 * d20) / denom;
    Vec3::new(1.0 - v - w, v, w)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_and_parent_order() {
        let r = rig(Kind::Walking, Vec3::Z, -Vec3::Z, 9);
        let names = &r.skeleton.names;
        assert_eq!(names[0], "root");
        assert_eq!(names[1], "spine_00");
        assert!(names.contains(&"neck_03".to_string()) && names.contains(&"tail_03".to_string()));
        assert_eq!(r.neck.len(), 4);
        assert_eq!(r.tail.len(), 4);
        for (i, p) in r.skeleton.parents.iter().enumerate() {
            assert!(p.is_none_or(|p| p < i));
        }
        // Spine order is front to back.
        let m = r.skeleton.rest_model();
        for w in r.spine.windows(2) {
            assert!(m[w[0]].translation.z > m[w[1]].translation.z);
        }
        let s = rig(Kind::Swimming, Vec3::Z, -Vec3::Z, 8);
        assert_eq!(s.skeleton.names[1], "spine_00");
        assert_eq!(s.skeleton.parents[2], Some(1));
        assert!(s.neck.is_empty());
    }

    #[test]
    fn bone_count_grows_with_length_and_is_odd_when_centre_rooted() {
        assert_eq!(bone_count(Kind::Swimming, 0.1), MIN_BONES);
        assert_eq!(bone_count(Kind::Swimming, 10.0), MAX_BONES);
        assert!(bone_count(Kind::Walking, 1.4) > bone_count(Kind::Walking, 0.8));
        for l in [0.5, 0.8, 1.0, 1.2, 1.5] {
            assert_eq!(bone_count(Kind::Flying, l) % 2, 1);
        }
    }
}
