//! Small geometric queries on triangle meshes: ray casts, point–segment and point–triangle
//! distances, inside tests. Used by the auto-rig (sockets) and by [`crate::quality`].

use glam::Vec3;

/// Distance along `dir` from `origin` to triangle `(a, b, c)` (Möller–Trumbore), if the ray
/// hits its front or back at a positive distance.
#[must_use]
pub fn ray_triangle(origin: Vec3, dir: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Option<f32> {
    let e1 = b - a;
    let e2 = c - a;
    let p = dir.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-12 {
        return None;
    }
    let inv = 1.0 / det;
    let s = origin - a;
    let u = s.dot(p) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = dir.dot(q) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(q) * inv;
    (t > 1e-7).then_some(t)
}

/// The nearest hit of a ray against a mesh: `(distance, triangle index)`.
#[must_use]
pub fn ray_mesh(origin: Vec3, dir: Vec3, positions: &[Vec3], triangles: &[[u32; 3]]) -> Option<(f32, usize)> {
    let mut best: Option<(f32, usize)> = None;
    ray_triangles(origin, dir, positions, triangles, 0..triangles.len(), &mut best);
    best
}

/// [`ray_mesh`] over triangles `range`, keeping the nearest hit in `best`.
fn ray_triangles(
    origin: Vec3,
    dir: Vec3,
    positions: &[Vec3],
    triangles: &[[u32; 3]],
    range: std::ops::Range<usize>,
    best: &mut Option<(f32, usize)>,
) {
    for i in range {
        let t = &triangles[i];
        let (a, b, c) = (positions[t[0] as usize], positions[t[1] as usize], positions[t[2] as usize]);
        // Cheap rejection: the ray's line must pass within the triangle's bounds on the two
        // axes the ray does not move along (exact for axis-aligned rays, conservative otherwise).
        if dir.x == 0.0 && (origin.x < a.x.min(b.x).min(c.x) || origin.x > a.x.max(b.x).max(c.x)) {
            continue;
        }
        if dir.y == 0.0 && (origin.y < a.y.min(b.y).min(c.y) || origin.y > a.y.max(b.y).max(c.y)) {
            continue;
        }
        if dir.z == 0.0 && (origin.z < a.z.min(b.z).min(c.z) || origin.z > a.z.max(b.z).max(c.z)) {
            continue;
        }
        if let Some(d) = ray_triangle(origin, dir, a, b, c)
            && best.is_none_or(|(bd, _)| d < bd)
        {
            *best = Some((d, i));
        }
    }
}

/// How many consecutive triangles of a [`RayMesh`] share one box.
const RAY_CHUNK: usize = 16;

/// A mesh made ready for many ray casts: the box of each run of consecutive triangles, so
/// that a ray along an axis passes over every run its line misses without looking at its
/// triangles. [`RayMesh::cast`] gives what [`ray_mesh`] gives.
pub struct RayMesh<'a> {
    positions: &'a [Vec3],
    triangles: &'a [[u32; 3]],
    chunks: Vec<(Vec3, Vec3)>,
    /// The box of all the runs.
    bound: (Vec3, Vec3),
}

impl<'a> RayMesh<'a> {
    /// The runs' boxes of mesh `positions`, `triangles`.
    #[must_use]
    pub fn new(positions: &'a [Vec3], triangles: &'a [[u32; 3]]) -> RayMesh<'a> {
        let chunks: Vec<(Vec3, Vec3)> = triangles
            .chunks(RAY_CHUNK)
            .map(|run| {
                run.iter().flatten().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), &i| {
                    let p = positions[i as usize];
                    (lo.min(p), hi.max(p))
                })
            })
            .collect();
        let bound = chunks.iter().fold((Vec3::MAX, Vec3::MIN), |(l, h): (Vec3, Vec3), b| (l.min(b.0), h.max(b.1)));
        RayMesh { positions, triangles, chunks, bound }
    }

    /// Whether `p` is inside the closed mesh: what [`contains`] gives, passing over the runs
    /// wholly behind `p` on some axis by more than a thousandth of the mesh's size (the ray's
    /// direction is positive on every axis, so it only climbs: it cannot reach them, and no
    /// rounding of the ray test comes near that margin).
    #[must_use]
    pub fn contains(&self, p: Vec3) -> bool {
        let margin = 1e-3 * self.bound.0.distance(self.bound.1);
        let behind = p - Vec3::splat(margin);
        let dir = inside_dir();
        let mut crossings = 0;
        for (k, (_, hi)) in self.chunks.iter().enumerate() {
            if hi.cmplt(behind).any() {
                continue;
            }
            let range = k * RAY_CHUNK..((k + 1) * RAY_CHUNK).min(self.triangles.len());
            for t in &self.triangles[range] {
                let (a, b, c) =
                    (self.positions[t[0] as usize], self.positions[t[1] as usize], self.positions[t[2] as usize]);
                if ray_triangle(p, dir, a, b, c).is_some() {
                    crossings += 1;
                }
            }
        }
        crossings % 2 == 1
    }

    /// The nearest hit of a ray: `(distance, triangle index)`, as [`ray_mesh`].
    #[must_use]
    pub fn cast(&self, origin: Vec3, dir: Vec3) -> Option<(f32, usize)> {
        let mut best: Option<(f32, usize)> = None;
        for (k, (lo, hi)) in self.chunks.iter().enumerate() {
            // A run whose box the ray's line misses on an axis the ray does not move along
            // has no triangle that [`ray_mesh`]'s own rejection would keep.
            if dir.x == 0.0 && (origin.x < lo.x || origin.x > hi.x)
                || dir.y == 0.0 && (origin.y < lo.y || origin.y > hi.y)
                || dir.z == 0.0 && (origin.z < lo.z || origin.z > hi.z)
            {
                continue;
            }
            let range = k * RAY_CHUNK..((k + 1) * RAY_CHUNK).min(self.triangles.len());
            ray_triangles(origin, dir, self.positions, self.triangles, range, &mut best);
        }
        best
    }
}

/// Whether `p` is inside the closed mesh, by the parity of crossings of a ray in a fixed,
/// slightly skewed direction (so it does not graze the mesh's edges).
#[must_use]
pub fn contains(p: Vec3, positions: &[Vec3], triangles: &[[u32; 3]]) -> bool {
    let dir = inside_dir();
    let mut crossings = 0;
    for t in triangles {
        let (a, b, c) = (positions[t[0] as usize], positions[t[1] as usize], positions[t[2] as usize]);
        if ray_triangle(p, dir, a, b, c).is_some() {
            crossings += 1;
        }
    }
    crossings % 2 == 1
}

/// [`contains`]' ray: a fixed direction, slightly skewed, every component positive.
fn inside_dir() -> Vec3 {
    Vec3::new(0.8732, 0.3123, 0.3746).normalize()
}

/// Distance from `p` to the segment `[a, b]`.
#[must_use]
pub fn point_segment_distance(p: Vec3, a: Vec3, b: Vec3) -> f32 {
    let ab = b - a;
    let len2 = ab.length_squared();
    let t = if len2 > 0.0 { ((p - a).dot(ab) / len2).clamp(0.0, 1.0) } else { 0.0 };
    p.distance(a + ab * t)
}

/// The point of triangle `(a, b, c)` nearest `p` (Ericson, Real-Time Collision Detection 5.1.5).
#[must_use]
pub fn closest_point_triangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3) -> Vec3 {
    let ab = b - a;
    let ac = c - a;
    let ap = p - a;
    let d1 = ab.dot(ap);
    let d2 = ac.dot(ap);
    if d1 <= 0.0 && d2 <= 0.0 {
        return a;
    }
    let bp = p - b;
    let d3 = ab.dot(bp);
    let d4 = ac.dot(bp);
    if d3 >= 0.0 && d4 <= d3 {
        return b;
    }
    let vc = d1 * d4 - d3 * d2;
    if vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0 {
        return a + ab * (d1 / (d1 - d3));
    }
    let cp = p - c;
    let d5 = ab.dot(cp);
    let d6 = ac.dot(cp);
    if d6 >= 0.0 && d5 <= d6 {
        return c;
    }
    let vb = d5 * d2 - d1 * d6;
    if vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0 {
        return a + ac * (d2 / (d2 - d6));
    }
    let va = d3 * d6 - d5 * d4;
    if va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0 {
        return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
    }
    let denom = 1.0 / (va + vb + vc);
    a + ab * (vb * denom) + ac * (vc * denom)
}

/// Distance from `p` to the surface of the mesh.
#[must_use]
pub fn distance_to_mesh(p: Vec3, positions: &[Vec3], triangles: &[[u32; 3]]) -> f32 {
    triangles
        .iter()
        .map(|t| {
            let q =
                closest_point_triangle(p, positions[t[0] as usize], positions[t[1] as usize], positions[t[2] as usize]);
            p.distance(q)
        })
        .fold(f32::MAX, f32::min)
}

/// Convex hull of 2D points (Andrew's monotone chain), counter-clockwise, no repeated point.
#[must_use]
pub fn convex_hull(points: &[glam::Vec2]) -> Vec<glam::Vec2> {
    let mut p: Vec<glam::Vec2> = points.to_vec();
    p.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    p.dedup();
    if p.len() < 3 {
        return p;
    }
    let cross = |o: glam::Vec2, a: glam::Vec2, b: glam::Vec2| (a - o).perp_dot(b - o);
    let mut hull: Vec<glam::Vec2> = Vec::with_capacity(2 * p.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &glam::Vec2>> =
            if pass == 0 { Box::new(p.iter()) } else { Box::new(p.iter().rev()) };
        for &q in iter {
            while hull.len() >= start + 2 && cross(hull[hull.len() - 2], hull[hull.len() - 1], q) <= 0.0 {
                hull.pop();
            }
            hull.push(q);
        }
        hull.pop();
    }
    hull
}

/// Signed distance from `q` to the boundary of the convex polygon `hull` (counter-clockwise):
/// positive inside, negative outside. A polygon of fewer than three points has no inside.
#[must_use]
pub fn inside_distance(hull: &[glam::Vec2], q: glam::Vec2) -> f32 {
    if hull.len() < 3 {
        return -hull.iter().map(|p| p.distance(q)).fold(f32::MAX, f32::min);
    }
    let mut inside = f32::MAX;
    let mut outside = false;
    let mut nearest_edge = f32::MAX;
    for i in 0..hull.len() {
        let (a, b) = (hull[i], hull[(i + 1) % hull.len()]);
        let e = b - a;
        let n = glam::Vec2::new(e.y, -e.x).normalize_or_zero(); // outward for CCW
        let d = (q - a).dot(n);
        if d > 0.0 {
            outside = true;
        }
        inside = inside.min(-d);
        let t = ((q - a).dot(e) / e.length_squared().max(1e-20)).clamp(0.0, 1.0);
        nearest_edge = nearest_edge.min(q.distance(a + e * t));
    }
    if outside { -nearest_edge } else { inside }
}

/// Volume and centre of mass of a closed mesh (signed tetrahedra from the origin).
#[must_use]
pub fn volume_centroid(positions: &[Vec3], triangles: &[[u32; 3]]) -> (f32, Vec3) {
    let mut vol = 0.0;
    let mut c = Vec3::ZERO;
    for t in triangles {
        let [a, b, d] = t.map(|i| positions[i as usize]);
        let v = a.dot(b.cross(d)) / 6.0;
        vol += v;
        c += v * (a + b + d) / 4.0;
    }
    if vol.abs() > 1e-20 { (vol, c / vol) } else { (0.0, Vec3::ZERO) }
}

/// Shortest distance between segments `[p1, q1]` and `[p2, q2]` (Ericson 5.1.9).
#[must_use]
pub fn segment_distance(p1: Vec3, q1: Vec3, p2: Vec3, q2: Vec3) -> f32 {
    let d1 = q1 - p1;
    let d2 = q2 - p2;
    let r = p1 - p2;
    let a = d1.length_squared();
    let e = d2.length_squared();
    let f = d2.dot(r);
    let (s, t);
    if a <= 1e-12 && e <= 1e-12 {
        return p1.distance(p2);
    }
    if a <= 1e-12 {
        s = 0.0;
        t = (f / e).clamp(0.0, 1.0);
    } else {
        let c = d1.dot(r);
        if e <= 1e-12 {
            t = 0.0;
            s = (-c / a).clamp(0.0, 1.0);
        } else {
            let b = d1.dot(d2);
            let denom = a * e - b * b;
            let mut s0 = if denom > 1e-12 { ((b * f - c * e) / denom).clamp(0.0, 1.0) } else { 0.0 };
            let mut t0 = (b * s0 + f) / e;
            if t0 < 0.0 {
                t0 = 0.0;
                s0 = (-c / a).clamp(0.0, 1.0);
            } else if t0 > 1.0 {
                t0 = 1.0;
                s0 = ((b - c) / a).clamp(0.0, 1.0);
            }
            s = s0;
            t = t0;
        }
    }
    (p1 + d1 * s).distance(p2 + d2 * t)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    fn cube() -> (Vec<Vec3>, Vec<[u32; 3]>) {
        let p = (0..8).map(|i| Vec3::new((i & 1) as f32, ((i >> 1) & 1) as f32, ((i >> 2) & 1) as f32)).collect();
        let t = vec![
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        (p, t)
    }

    #[test]
    fn ray_mesh_inside_test_is_the_plain_one() {
        // Two spheres in one mesh (one inside the other's reach), and points inside, outside,
        // on and a rounding off the surface: the runs passed over change no parity.
        let (mut p, mut t) = crate::body::head::sphere(Vec3::ZERO, Vec3::Z, 1.0);
        let (q, u) = crate::body::head::sphere(Vec3::new(0.6, 0.2, 0.1), Vec3::X, 0.5);
        let n = p.len() as u32;
        p.extend(q);
        t.extend(u.iter().map(|tri| tri.map(|i| i + n)));
        let mesh = RayMesh::new(&p, &t);
        let mut rnd = crate::test_stream(0x5eed_1234_abcd_0001);
        let mut points: Vec<Vec3> =
            (0..4000).map(|_| Vec3::new(rnd(), rnd(), rnd()) * 3.0 - Vec3::splat(1.5)).collect();
        for v in &p {
            points.extend([*v, *v * 1.0001, *v * 0.9999, *v + Vec3::splat(1e-6)]);
        }
        let mut inside = 0;
        for q in points {
            let want = contains(q, &p, &t);
            assert_eq!(mesh.contains(q), want, "{q}");
            inside += usize::from(want);
        }
        assert!(inside > 500, "{inside} inside");
    }

    #[test]
    fn inside_outside_and_distance() {
        let (p, t) = cube();
        assert!(contains(Vec3::splat(0.5), &p, &t));
        assert!(contains(Vec3::new(0.1, 0.9, 0.2), &p, &t));
        assert!(!contains(Vec3::new(1.5, 0.5, 0.5), &p, &t));
        assert!(!contains(Vec3::new(-0.1, 0.5, 0.5), &p, &t));
        assert!((distance_to_mesh(Vec3::new(0.5, 0.5, 0.2), &p, &t) - 0.2).abs() < 1e-6);
        assert!((distance_to_mesh(Vec3::new(2.0, 0.5, 0.5), &p, &t) - 1.0).abs() < 1e-6);
    }

    #[test]
    fn ray_hits_nearest_face() {
        let (p, t) = cube();
        let (d, _) = ray_mesh(Vec3::new(0.5, 0.3, 0.5), Vec3::X, &p, &t).unwrap();
        assert!((d - 0.5).abs() < 1e-6);
        let (d, _) = ray_mesh(Vec3::new(0.5, 0.3, 0.5), Vec3::Y, &p, &t).unwrap();
        assert!((d - 0.7).abs() < 1e-6);
        assert!(ray_mesh(Vec3::new(0.5, 3.0, 0.5), Vec3::Y, &p, &t).is_none());
    }

    #[test]
    fn point_to_segment_distances() {
        assert_eq!(point_segment_distance(Vec3::new(0.0, 1.0, 0.0), Vec3::ZERO, Vec3::X), 1.0);
        assert_eq!(point_segment_distance(Vec3::new(3.0, 0.0, 0.0), Vec3::ZERO, Vec3::X), 2.0);
        assert_eq!(point_segment_distance(Vec3::ONE, Vec3::ONE, Vec3::ONE), 0.0);
    }

    #[test]
    fn hull_and_inside_distance() {
        let pts = [Vec2::ZERO, Vec2::new(2.0, 0.0), Vec2::new(2.0, 2.0), Vec2::new(0.0, 2.0), Vec2::new(1.0, 1.0)];
        let h = convex_hull(&pts);
        assert_eq!(h.len(), 4);
        assert!((inside_distance(&h, Vec2::new(1.0, 1.0)) - 1.0).abs() < 1e-6);
        assert!((inside_distance(&h, Vec2::new(1.0, 0.25)) - 0.25).abs() < 1e-6);
        assert!((inside_distance(&h, Vec2::new(3.0, 1.0)) + 1.0).abs() < 1e-6);
    }

    #[test]
    fn segment_distances() {
        assert!(
            (segment_distance(Vec3::ZERO, Vec3::X, Vec3::new(0.5, 1.0, 0.0), Vec3::new(0.5, 2.0, 0.0)) - 1.0).abs()
                < 1e-6
        );
        assert!(
            (segment_distance(Vec3::ZERO, Vec3::X, Vec3::new(0.5, -1.0, 1.0), Vec3::new(0.5, 1.0, 1.0)) - 1.0).abs()
                < 1e-6
        );
        assert!(
            (segment_distance(Vec3::ZERO, Vec3::X, Vec3::new(3.0, 0.0, 0.0), Vec3::new(4.0, 0.0, 0.0)) - 2.0).abs()
                < 1e-6
        );
    }

    #[test]
    fn unit_cube_volume_and_centroid() {
        let (p, t) = cube();
        let (v, c) = volume_centroid(&p, &t);
        assert!((v - 1.0).abs() < 1e-6 && (c - Vec3::splat(0.5)).length() < 1e-6);
    }
}
