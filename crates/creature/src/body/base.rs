//! The nine base bodies (thesis 4.1.1): one pill topology, nine animal-inspired profiles.
//!
//! Every base body has the same vertices in the same order, so any of them can be blended
//! linearly. The pill runs along `z` from the tail (`z = -0.5`) to the head (`z = +0.5`), one
//! unit long. Vertex 0 is the tail pole, then [`RINGS`] rings of [`SEGMENTS`] vertices each,
//! tail to head, then the head pole. Around each ring, segment 0 points to `+x` (the
//! creature's left) and the angle grows towards `+y`.

use glam::Vec3;
use serde::{Deserialize, Serialize};

/// Rings of vertices between the two poles.
pub const RINGS: usize = 20;
/// Vertices around each ring.
pub const SEGMENTS: usize = 12;
/// Vertices of one base body.
pub const VERTEX_COUNT: usize = RINGS * SEGMENTS + 2;
/// Triangles of one base body.
pub const TRIANGLE_COUNT: usize = 2 * SEGMENTS * RINGS;

/// One of the nine base bodies.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum BaseBody {
    /// Deep chest, tucked waist, lean rump: a dog.
    Hound,
    /// Massive shoulders over a smaller rear: a wild boar.
    Boar,
    /// Long, low and flat, with a tapering tail: a monitor lizard.
    Lizard,
    /// Short, wide, domed back and flat belly: a beetle.
    Beetle,
    /// A thin even tube: a snake.
    Serpent,
    /// Squat and wide at the rear, flat underneath: a toad.
    Toad,
    /// Heavy haunches, small chest: a hare or kangaroo.
    Hare,
    /// Round breast at the front, thin tail: a pigeon.
    Bird,
    /// Tall and narrow, deepest before the middle, tapering tail: a shark.
    Shark,
}

/// A profile knot: half-width, height above and below the centre line, and the centre
/// line's height, all in units of body length.
#[derive(Clone, Copy)]
struct Knot {
    w: f32,
    top: f32,
    bottom: f32,
    y: f32,
}

const fn k(w: f32, top: f32, bottom: f32, y: f32) -> Knot {
    Knot { w, top, bottom, y }
}

/// Knots at `t = 0, 0.2, 0.4, 0.6, 0.8, 1` from tail to head.
type Profile = [Knot; 6];

impl BaseBody {
    /// All nine, in a fixed order.
    pub const ALL: [BaseBody; 9] = [
        BaseBody::Hound,
        BaseBody::Boar,
        BaseBody::Lizard,
        BaseBody::Beetle,
        BaseBody::Serpent,
        BaseBody::Toad,
        BaseBody::Hare,
        BaseBody::Bird,
        BaseBody::Shark,
    ];

    /// Lowercase name, as in JSON.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            BaseBody::Hound => "hound",
            BaseBody::Boar => "boar",
            BaseBody::Lizard => "lizard",
            BaseBody::Beetle => "beetle",
            BaseBody::Serpent => "serpent",
            BaseBody::Toad => "toad",
            BaseBody::Hare => "hare",
            BaseBody::Bird => "bird",
            BaseBody::Shark => "shark",
        }
    }

    fn profile(self) -> Profile {
        match self {
            BaseBody::Hound => [
                k(0.06, 0.06, 0.06, 0.02),
                k(0.14, 0.15, 0.13, 0.01),
                k(0.12, 0.14, 0.12, 0.01),
                k(0.15, 0.16, 0.19, 0.0),
                k(0.14, 0.15, 0.15, 0.01),
                k(0.07, 0.08, 0.06, 0.02),
            ],
            BaseBody::Boar => [
                k(0.07, 0.07, 0.07, 0.0),
                k(0.15, 0.15, 0.14, 0.0),
                k(0.19, 0.2, 0.17, 0.01),
                k(0.22, 0.25, 0.19, 0.02),
                k(0.2, 0.22, 0.17, 0.01),
                k(0.09, 0.1, 0.08, -0.01),
            ],
            BaseBody::Lizard => [
                k(0.02, 0.02, 0.02, 0.0),
                k(0.08, 0.05, 0.04, 0.0),
                k(0.16, 0.08, 0.06, 0.0),
                k(0.18, 0.09, 0.07, 0.0),
                k(0.14, 0.08, 0.06, 0.0),
                k(0.07, 0.05, 0.04, 0.0),
            ],
            BaseBody::Beetle => [
                k(0.13, 0.08, 0.05, 0.0),
                k(0.24, 0.15, 0.08, 0.0),
                k(0.28, 0.19, 0.09, 0.0),
                k(0.28, 0.19, 0.09, 0.0),
                k(0.22, 0.14, 0.08, 0.0),
                k(0.1, 0.07, 0.05, 0.0),
            ],
            BaseBody::Serpent => [
                k(0.03, 0.03, 0.03, 0.0),
                k(0.07, 0.07, 0.06, 0.0),
                k(0.08, 0.08, 0.07, 0.0),
                k(0.08, 0.08, 0.07, 0.0),
                k(0.08, 0.08, 0.07, 0.0),
                k(0.07, 0.06, 0.05, 0.0),
            ],
            BaseBody::Toad => [
                k(0.14, 0.1, 0.07, 0.0),
                k(0.26, 0.18, 0.11, 0.0),
                k(0.25, 0.17, 0.1, 0.0),
                k(0.2, 0.14, 0.09, 0.0),
                k(0.16, 0.11, 0.08, 0.0),
                k(0.1, 0.07, 0.06, 0.0),
            ],
            BaseBody::Hare => [
                k(0.09, 0.1, 0.08, 0.0),
                k(0.19, 0.21, 0.17, 0.0),
                k(0.17, 0.18, 0.15, 0.01),
                k(0.12, 0.13, 0.11, 0.02),
                k(0.08, 0.09, 0.08, 0.03),
                k(0.05, 0.06, 0.05, 0.03),
            ],
            BaseBody::Bird => [
                k(0.02, 0.015, 0.015, 0.0),
                k(0.07, 0.06, 0.06, 0.0),
                k(0.14, 0.14, 0.15, 0.0),
                k(0.18, 0.17, 0.2, 0.0),
                k(0.16, 0.15, 0.16, 0.01),
                k(0.08, 0.08, 0.07, 0.02),
            ],
            BaseBody::Shark => [
                k(0.02, 0.05, 0.04, 0.0),
                k(0.05, 0.1, 0.08, 0.0),
                k(0.09, 0.17, 0.13, 0.0),
                k(0.11, 0.2, 0.15, 0.0),
                k(0.1, 0.17, 0.13, 0.0),
                k(0.06, 0.09, 0.07, 0.0),
            ],
        }
    }

    /// The body's vertices, [`VERTEX_COUNT`] of them, in the shared order.
    #[must_use]
    pub fn positions(self) -> Vec<Vec3> {
        let profile = self.profile();
        let mut out = Vec::with_capacity(VERTEX_COUNT);
        out.push(Vec3::new(0.0, sample(&profile, 0.0).y, -0.5));
        for ring in 0..RINGS {
            let t = ring_t(ring);
            let e = envelope(t);
            let kn = sample(&profile, t);
            let z = t - 0.5;
            for seg in 0..SEGMENTS {
                let (s, c) = segment_angle(seg).sin_cos();
                let h = if s >= 0.0 { kn.top } else { kn.bottom };
                out.push(Vec3::new(e * kn.w * c, kn.y + e * h * s, z));
            }
        }
        out.push(Vec3::new(0.0, sample(&profile, 1.0).y, 0.5));
        out
    }
}

/// Angle of segment `seg` around a ring, from `+x` towards `+y`.
fn segment_angle(seg: usize) -> f32 {
    std::f32::consts::TAU * seg as f32 / SEGMENTS as f32
}

/// Position of ring `ring` along the body in `(0, 1)`: half uniform, half cosine-spaced so
/// the rounded ends get more rings.
pub(crate) fn ring_t(ring: usize) -> f32 {
    let u = (ring + 1) as f32 / (RINGS + 1) as f32;
    let c = 0.5 - 0.5 * (std::f32::consts::PI * u).cos();
    0.5 * (u + c)
}

/// Pill envelope: 1 along the middle, rounding to 0 at both poles (a superellipse).
fn envelope(t: f32) -> f32 {
    let d = (2.0 * t - 1.0).abs();
    (1.0 - d.powf(2.5)).max(0.0).powf(0.4)
}

/// Catmull–Rom through the six knots, clamped at the ends.
fn sample(p: &Profile, t: f32) -> Knot {
    let x = t.clamp(0.0, 1.0) * 5.0;
    let i = (x.floor() as usize).min(4);
    let f = x - i as f32;
    let at = |j: isize| p[j.clamp(0, 5) as usize];
    let (a, b, c, d) = (at(i as isize - 1), at(i as isize), at(i as isize + 1), at(i as isize + 2));
    let cr = |a: f32, b: f32, c: f32, d: f32| {
        let f2 = f * f;
        let f3 = f2 * f;
        0.5 * (2.0 * b + (c - a) * f + (2.0 * a - 5.0 * b + 4.0 * c - d) * f2 + (3.0 * b - a - 3.0 * c + d) * f3)
    };
    Knot {
        w: cr(a.w, b.w, c.w, d.w).max(0.005),
        top: cr(a.top, b.top, c.top, d.top).max(0.005),
        bottom: cr(a.bottom, b.bottom, c.bottom, d.bottom).max(0.005),
        y: cr(a.y, b.y, c.y, d.y),
    }
}

/// The shared triangle list, wound counter-clockwise seen from outside. Quads are split so
/// that the surface is exactly mirror-symmetric in `x`: the quad between segments `q` and
/// `q + 1` mirrors onto quad `SEGMENTS/2 - 1 - q`, which takes the other diagonal (with 12
/// segments no quad is its own mirror).
#[must_use]
pub fn triangles() -> Vec<[u32; 3]> {
    let mut tris = Vec::with_capacity(TRIANGLE_COUNT);
    let ring = |r: usize, s: usize| (1 + r * SEGMENTS + s % SEGMENTS) as u32;
    let head = (VERTEX_COUNT - 1) as u32;
    for s in 0..SEGMENTS {
        // Tail cap: the tail pole looks along -z.
        tris.push([0, ring(0, s + 1), ring(0, s)]);
    }
    for r in 0..RINGS - 1 {
        for s in 0..SEGMENTS {
            let (a, b, c, d) = (ring(r, s), ring(r, s + 1), ring(r + 1, s), ring(r + 1, s + 1));
            if s % (SEGMENTS / 2) < SEGMENTS / 4 {
                tris.push([a, b, d]);
                tris.push([a, d, c]);
            } else {
                tris.push([a, b, c]);
                tris.push([b, d, c]);
            }
        }
    }
    for s in 0..SEGMENTS {
        tris.push([head, ring(RINGS - 1, s), ring(RINGS - 1, s + 1)]);
    }
    tris
}

/// Which ring a vertex lies on: `None` for the poles.
#[must_use]
pub fn ring_of(vertex: usize) -> Option<usize> {
    (1..VERTEX_COUNT - 1).contains(&vertex).then(|| (vertex - 1) / SEGMENTS)
}

/// Blends base bodies with the given weights: `Σ wᵢ · bodyᵢ`, vertex by vertex.
#[must_use]
pub fn blend(bodies: &[BaseBody], weights: &[f32]) -> Vec<Vec3> {
    let mut out = vec![Vec3::ZERO; VERTEX_COUNT];
    for (body, w) in bodies.iter().zip(weights) {
        for (o, p) in out.iter_mut().zip(body.positions()) {
            *o += *w * p;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn signed_volume(p: &[Vec3], tris: &[[u32; 3]]) -> f32 {
        tris.iter().map(|t| p[t[0] as usize].dot(p[t[1] as usize].cross(p[t[2] as usize])) / 6.0).sum()
    }

    #[test]
    fn all_nine_share_topology_and_are_closed_and_outward() {
        let tris = triangles();
        assert_eq!(tris.len(), TRIANGLE_COUNT);
        // Closed manifold: every edge used exactly once in each direction.
        let mut edges = std::collections::HashMap::new();
        for t in &tris {
            for e in 0..3 {
                *edges.entry((t[e], t[(e + 1) % 3])).or_insert(0) += 1;
            }
        }
        for (&(a, b), &n) in &edges {
            assert_eq!(n, 1);
            assert_eq!(edges.get(&(b, a)), Some(&1), "edge {a}-{b} has no twin");
        }
        let mut distinct = std::collections::HashSet::new();
        for body in BaseBody::ALL {
            let p = body.positions();
            assert_eq!(p.len(), VERTEX_COUNT, "{}", body.name());
            assert!(signed_volume(&p, &tris) > 0.0, "{} is inside out", body.name());
            // Ring order is shared: z depends on the ring only, the same for every body.
            for (i, v) in p.iter().enumerate() {
                let z = match ring_of(i) {
                    Some(r) => ring_t(r) - 0.5,
                    None if i == 0 => -0.5,
                    None => 0.5,
                };
                assert_eq!(v.z, z);
            }
            distinct.insert(p.iter().map(|v| (v.x.to_bits(), v.y.to_bits())).collect::<Vec<_>>());
        }
        assert_eq!(distinct.len(), 9, "the nine profiles must differ");
    }

    #[test]
    fn surface_is_mirror_symmetric() {
        let p = BaseBody::Boar.positions();
        let mirror_of = |i: usize| -> usize {
            match ring_of(i) {
                Some(r) => {
                    let s = (i - 1) % SEGMENTS;
                    1 + r * SEGMENTS + (SEGMENTS + SEGMENTS / 2 - s) % SEGMENTS
                }
                None => i,
            }
        };
        for (i, v) in p.iter().enumerate() {
            let m = p[mirror_of(i)];
            assert!((m - Vec3::new(-v.x, v.y, v.z)).length() < 1e-6, "vertex {i}");
        }
        let tris: std::collections::HashSet<[u32; 3]> = triangles()
            .into_iter()
            .map(|t| {
                let mut k = t;
                k.sort();
                k
            })
            .collect();
        for t in &tris {
            // A mirrored triangle (reversed winding, so compare as sets).
            let mut m = t.map(|i| mirror_of(i as usize) as u32);
            m.sort();
            assert!(tris.contains(&m), "triangle {t:?} has no mirror");
        }
    }

    #[test]
    fn blend_of_one_body_is_that_body() {
        let p = blend(&[BaseBody::Toad, BaseBody::Bird], &[1.0, 0.0]);
        assert_eq!(p, BaseBody::Toad.positions());
    }

    #[test]
    fn blend_is_linear() {
        let bodies = [BaseBody::Hound, BaseBody::Shark, BaseBody::Beetle];
        let w = [0.2, 0.3, 0.5];
        let p = blend(&bodies, &w);
        let (a, b, c) = (bodies[0].positions(), bodies[1].positions(), bodies[2].positions());
        for i in 0..VERTEX_COUNT {
            let want = 0.2 * a[i] + 0.3 * b[i] + 0.5 * c[i];
            assert!((p[i] - want).length() < 1e-6);
        }
    }
}
