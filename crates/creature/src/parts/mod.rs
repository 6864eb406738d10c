//! Procedural low-poly part meshes (legs, arms, wings, fins), each with its own bones,
//! skinned into the creature's one mesh. The thesis attached artist-made parts; here every
//! part is built from two primitives: tapered prisms and thin slabs.

pub mod fin;
pub mod leg;
pub mod wing;

use glam::{Vec2, Vec3};

use crate::rig::skin::INFLUENCES;

/// A slab outline in (u, v) units, with its fan hub.
#[derive(Clone, Debug, PartialEq)]
pub struct Outline {
    /// Points, star-shaped around `hub`.
    pub points: Vec<Vec2>,
    /// Fan hub.
    pub hub: Vec2,
}

/// Geometry and skin of one part, before it is appended to the creature's mesh.
#[derive(Clone, Debug, Default)]
pub struct PartMesh {
    /// Vertices.
    pub positions: Vec<Vec3>,
    /// Triangles, indexing this part's own vertices, counter-clockwise from outside.
    pub triangles: Vec<[u32; 3]>,
    /// Joints per vertex.
    pub joints: Vec<[u16; INFLUENCES]>,
    /// Weights per vertex.
    pub weights: Vec<[f32; INFLUENCES]>,
    /// One linear RGB colour per triangle, or empty for the part's default colouring.
    pub colours: Vec<[f32; 3]>,
}

/// A rigid influence: all weight on one joint.
#[must_use]
pub fn rigid(joint: usize) -> ([u16; INFLUENCES], [f32; INFLUENCES]) {
    ([joint as u16, 0, 0, 0], [1.0, 0.0, 0.0, 0.0])
}

/// Influence spread along a chain of joints by a parameter `s` in `[0, 1]` from root to tip:
/// linear between the two joints whose span `s` falls in.
#[must_use]
pub fn along_chain(chain: &[usize], s: f32) -> ([u16; INFLUENCES], [f32; INFLUENCES]) {
    let n = chain.len();
    if n == 1 {
        return rigid(chain[0]);
    }
    let x = s.clamp(0.0, 1.0) * n as f32;
    let i = (x.floor() as usize).min(n - 1);
    let f = x - i as f32;
    if i + 1 >= n || f < 0.5 {
        // First half of a bone's span: that bone with some of its parent near the joint.
        let prev = i.checked_sub(1);
        match prev {
            Some(p) if f < 0.25 => {
                let w = 0.5 + 2.0 * f;
                ([chain[i] as u16, chain[p] as u16, 0, 0], [w, 1.0 - w, 0.0, 0.0])
            }
            _ => rigid(chain[i]),
        }
    } else if f > 0.75 {
        let w = 0.5 + 2.0 * (1.0 - f);
        ([chain[i] as u16, chain[i + 1] as u16, 0, 0], [w, 1.0 - w, 0.0, 0.0])
    } else {
        rigid(chain[i])
    }
}

impl PartMesh {
    /// Gives every triangle from `from` on the colour `c` (filling earlier ones with `fill`).
    pub fn paint_from(&mut self, from: usize, c: [f32; 3], fill: [f32; 3]) {
        self.colours.resize(from, fill);
        self.colours.resize(self.triangles.len(), c);
    }

    /// A closed tube through `rings` (each the same number of points, in order around the
    /// tube) capped by fans to `start` and `end`, every vertex with influences `skin`. The
    /// triangles are wound outward whichever way the rings turn.
    pub fn loft(&mut self, start: Vec3, rings: &[Vec<Vec3>], end: Vec3, skin: ([u16; INFLUENCES], [f32; INFLUENCES])) {
        let t0 = self.triangles.len();
        let m = rings[0].len();
        self.reserve(2 + rings.len() * m, 2 * m * rings.len());
        let s = self.push(start, skin);
        let ids: Vec<Vec<u32>> = rings.iter().map(|r| r.iter().map(|p| self.push(*p, skin)).collect()).collect();
        let e = self.push(end, skin);
        for i in 0..m {
            let j = (i + 1) % m;
            self.triangles.push([s, ids[0][j], ids[0][i]]);
            for k in 0..rings.len() - 1 {
                let (a, b) = (&ids[k], &ids[k + 1]);
                self.triangles.push([a[i], a[j], b[j]]);
                self.triangles.push([a[i], b[j], b[i]]);
            }
            self.triangles.push([e, ids[rings.len() - 1][i], ids[rings.len() - 1][j]]);
        }
        self.orient_from(t0);
    }

    /// Flips the triangles from `t0` on if they enclose a negative volume (wound inward).
    pub fn orient_from(&mut self, t0: usize) {
        let tris = &self.triangles[t0..];
        let n = tris.len() as f32 * 3.0;
        let c = tris.iter().flatten().map(|&i| self.positions[i as usize]).sum::<Vec3>() / n.max(1.0);
        let vol: f32 = tris
            .iter()
            .map(|t| {
                let [a, b, d] = t.map(|i| self.positions[i as usize] - c);
                a.dot(b.cross(d))
            })
            .sum();
        if vol < 0.0 {
            for t in &mut self.triangles[t0..] {
                t.swap(1, 2);
            }
        }
    }

    /// Room for `vertices` more vertices and `triangles` more triangles, so that a part
    /// built vertex by vertex grows its lists once.
    fn reserve(&mut self, vertices: usize, triangles: usize) {
        self.positions.reserve(vertices);
        self.joints.reserve(vertices);
        self.weights.reserve(vertices);
        self.triangles.reserve(triangles);
    }

    fn push(&mut self, p: Vec3, skin: ([u16; INFLUENCES], [f32; INFLUENCES])) -> u32 {
        self.positions.push(p);
        self.joints.push(skin.0);
        self.weights.push(skin.1);
        (self.positions.len() - 1) as u32
    }

    /// A closed tapered prism from `a` (radius `ra`) to `b` (radius `rb`) with `sides` sides,
    /// rigidly on `joint`; `roll` turns the cross-section about the axis.
    pub fn prism(&mut self, a: Vec3, b: Vec3, ra: f32, rb: f32, sides: usize, joint: usize) {
        let axis = (b - a).normalize_or(Vec3::Y);
        let x = axis.any_orthonormal_vector();
        let y = axis.cross(x);
        let skin = rigid(joint);
        self.positions.reserve(2 * sides + 2);
        self.joints.reserve(2 * sides + 2);
        self.weights.reserve(2 * sides + 2);
        self.triangles.reserve(4 * sides);
        // Each side's sine and cosine, made once for both rings (on the stack for the few
        // sides every caller asks for).
        let turn = |i: usize| (std::f32::consts::TAU * i as f32 / sides as f32).sin_cos();
        let mut few = [(0.0, 0.0); 8];
        let many: Vec<(f32, f32)>;
        let turns: &[(f32, f32)] = if sides <= few.len() {
            for (i, t) in few[..sides].iter_mut().enumerate() {
                *t = turn(i);
            }
            &few[..sides]
        } else {
            many = (0..sides).map(turn).collect();
            &many
        };
        let ca = self.push(a, skin);
        for &(s, c) in turns {
            self.push(a + ra * (c * x + s * y), skin);
        }
        for &(s, c) in turns {
            self.push(b + rb * (c * x + s * y), skin);
        }
        let cb = self.push(b, skin);
        // The rings' vertices follow the first centre's, in order.
        let ring_a = |i: usize| ca + 1 + i as u32;
        let ring_b = |i: usize| ca + 1 + (sides + i) as u32;
        for i in 0..sides {
            let j = (i + 1) % sides;
            // x, y, axis is right-handed, so increasing angle runs counter-clockwise seen from b.
            self.triangles.push([ca, ring_a(j), ring_a(i)]);
            self.triangles.push([ring_a(i), ring_a(j), ring_b(j)]);
            self.triangles.push([ring_a(i), ring_b(j), ring_b(i)]);
            self.triangles.push([cb, ring_b(i), ring_b(j)]);
        }
    }

    /// A closed thin slab: the star-shaped `outline` (seen from `hub`) in the plane spanned by
    /// `u` and `v` at `origin`, `thickness` thick along `u × v`. `skin` gives each vertex's
    /// influences from its outline coordinates.
    pub fn slab(
        &mut self,
        origin: Vec3,
        u: Vec3,
        v: Vec3,
        outline: &Outline,
        thickness: f32,
        skin: impl Fn(Vec2) -> ([u16; INFLUENCES], [f32; INFLUENCES]),
    ) {
        let n = u.cross(v).normalize_or(Vec3::Y) * (0.5 * thickness);
        // Orient the outline counter-clockwise in (u, v).
        let (outline, hub) = (&outline.points, outline.hub);
        let area: f32 = (0..outline.len())
            .map(|i| {
                let (a, b) = (outline[i], outline[(i + 1) % outline.len()]);
                a.x * b.y - b.x * a.y
            })
            .sum();
        let pts: Vec<Vec2> = if area >= 0.0 { outline.to_vec() } else { outline.iter().rev().copied().collect() };
        let at = |q: Vec2| origin + u * q.x + v * q.y;
        self.reserve(2 + 2 * pts.len(), 4 * pts.len());
        let top_hub = self.push(at(hub) + n, skin(hub));
        let bot_hub = self.push(at(hub) - n, skin(hub));
        let top: Vec<u32> = pts.iter().map(|q| self.push(at(*q) + n, skin(*q))).collect();
        let bot: Vec<u32> = pts.iter().map(|q| self.push(at(*q) - n, skin(*q))).collect();
        let m = pts.len();
        for i in 0..m {
            let j = (i + 1) % m;
            self.triangles.push([top_hub, top[i], top[j]]);
            self.triangles.push([bot_hub, bot[j], bot[i]]);
            self.triangles.push([bot[i], bot[j], top[j]]);
            self.triangles.push([bot[i], top[j], top[i]]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn closed_and_outward(m: &PartMesh) {
        let mut edges = std::collections::HashSet::new();
        for t in &m.triangles {
            for e in 0..3 {
                assert!(edges.insert((t[e], t[(e + 1) % 3])), "edge used twice");
            }
        }
        for &(a, b) in &edges {
            assert!(edges.contains(&(b, a)), "open edge");
        }
        let c = m.positions.iter().copied().sum::<Vec3>() / m.positions.len() as f32;
        let vol: f32 = m
            .triangles
            .iter()
            .map(|t| {
                let [a, b, d] = t.map(|i| m.positions[i as usize] - c);
                a.dot(b.cross(d)) / 6.0
            })
            .sum();
        assert!(vol > 0.0, "inside out: {vol}");
    }

    #[test]
    fn prism_and_slab_are_closed_and_outward() {
        let mut m = PartMesh::default();
        m.prism(Vec3::ZERO, Vec3::new(0.1, -1.0, 0.2), 0.1, 0.05, 6, 3);
        closed_and_outward(&m);
        let mut s = PartMesh::default();
        let outline = [Vec2::new(0.0, -0.5), Vec2::new(1.0, 0.0), Vec2::new(0.0, 0.5), Vec2::new(-0.2, 0.0)];
        s.slab(
            Vec3::ONE,
            Vec3::X,
            Vec3::NEG_Z,
            &Outline { points: outline.to_vec(), hub: Vec2::new(0.2, 0.0) },
            0.02,
            |_| rigid(1),
        );
        closed_and_outward(&s);
        let rev: Vec<Vec2> = outline.iter().rev().copied().collect();
        let mut r = PartMesh::default();
        r.slab(Vec3::ONE, Vec3::Y, Vec3::Z, &Outline { points: rev, hub: Vec2::new(0.2, 0.0) }, 0.02, |_| rigid(1));
        closed_and_outward(&r);
    }

    #[test]
    fn chain_weights_sum_to_one_and_follow_the_span() {
        let chain = [4, 5, 6, 7];
        for i in 0..=20 {
            let s = i as f32 / 20.0;
            let (j, w) = along_chain(&chain, s);
            assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-6);
            assert!(w.iter().all(|x| *x >= 0.0));
            for k in 0..4 {
                assert!(w[k] > 0.0 || j[k] == 0);
            }
        }
        assert_eq!(along_chain(&chain, 0.0).0[0], 4);
        assert_eq!(along_chain(&chain, 1.0).0[0], 7);
        assert_eq!(along_chain(&chain, 0.6).0[0], 6);
    }
}
