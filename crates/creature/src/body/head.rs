//! The low-poly spherical head set at the neck tip (thesis 4.1.4).

use glam::{Quat, Vec3};

/// Rings of the head sphere between its poles.
pub const HEAD_RINGS: usize = 4;
/// Vertices around each ring of the head sphere.
pub const HEAD_SEGMENTS: usize = 8;

/// A UV sphere of `radius` at `centre` with its poles along `axis`: vertices and triangles
/// (indices from 0), wound counter-clockwise seen from outside.
#[must_use]
pub fn sphere(centre: Vec3, axis: Vec3, radius: f32) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let rot = Quat::from_rotation_arc(Vec3::Z, axis.normalize_or(Vec3::Z));
    let mut p = Vec::with_capacity(HEAD_RINGS * HEAD_SEGMENTS + 2);
    p.push(centre + rot * Vec3::new(0.0, 0.0, -radius));
    for r in 0..HEAD_RINGS {
        let phi = std::f32::consts::PI * (r + 1) as f32 / (HEAD_RINGS + 1) as f32;
        let (s, c) = phi.sin_cos();
        for seg in 0..HEAD_SEGMENTS {
            // Half a segment's twist on odd rings gives the faceted, low-poly look.
            let th = std::f32::consts::TAU * (seg as f32 + 0.5 * (r % 2) as f32) / HEAD_SEGMENTS as f32;
            let (st, ct) = th.sin_cos();
            p.push(centre + rot * (radius * Vec3::new(s * ct, s * st, -c)));
        }
    }
    p.push(centre + rot * Vec3::new(0.0, 0.0, radius));
    let last = (p.len() - 1) as u32;
    let ring = |r: usize, s: usize| (1 + r * HEAD_SEGMENTS + s % HEAD_SEGMENTS) as u32;
    let mut t = Vec::with_capacity(2 * HEAD_SEGMENTS * HEAD_RINGS);
    for s in 0..HEAD_SEGMENTS {
        t.push([0, ring(0, s + 1), ring(0, s)]);
    }
    for r in 0..HEAD_RINGS - 1 {
        for s in 0..HEAD_SEGMENTS {
            let (a, b) = (ring(r, s), ring(r, s + 1));
            // Odd rings are twisted forward by half a segment.
            let (c, d) = (ring(r + 1, s), ring(r + 1, s + 1));
            if r % 2 == 0 {
                t.push([a, b, c]);
                t.push([b, d, c]);
            } else {
                t.push([a, b, d]);
                t.push([a, d, c]);
            }
        }
    }
    for s in 0..HEAD_SEGMENTS {
        t.push([last, ring(HEAD_RINGS - 1, s), ring(HEAD_RINGS - 1, s + 1)]);
    }
    (p, t)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_is_closed_outward_and_on_radius() {
        let c = Vec3::new(1.0, 2.0, 3.0);
        let (p, t) = sphere(c, Vec3::new(0.0, 0.3, 1.0), 0.5);
        for v in &p {
            assert!((v.distance(c) - 0.5).abs() < 1e-5);
        }
        let vol: f32 = t
            .iter()
            .map(|f| (p[f[0] as usize] - c).dot((p[f[1] as usize] - c).cross(p[f[2] as usize] - c)) / 6.0)
            .sum();
        assert!(vol > 0.0, "inside out: {vol}");
        let mut edges = std::collections::HashSet::new();
        for f in &t {
            for e in 0..3 {
                assert!(edges.insert((f[e], f[(e + 1) % 3])), "edge used twice");
            }
        }
        for &(a, b) in &edges {
            assert!(edges.contains(&(b, a)), "open edge");
        }
    }
}
