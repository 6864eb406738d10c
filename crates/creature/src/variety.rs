//! Variety: how different the creatures of one kind look, measured on their silhouettes.
//!
//! Each creature's rest mesh is drawn as two binary silhouettes of [`GRID`]×[`GRID`] cells:
//! from the **side** (looking along `x`, so the picture is the `z`–`y` plane: length across,
//! height up) and from the **top** (looking down `y`, the `z`–`x` plane: length across, width
//! up). Triangles are filled, not just their corners: a cell is set when its centre lies
//! inside (or on the edge of) any projected triangle, so the picture is what a renderer draws at
//! that resolution; a feature thinner than a cell (an antenna, a wing seen edge-on) may vanish,
//! as it would in a thumbnail of that size.
//!
//! The difference between two silhouettes is `1 − IoU` (one minus the area they share over the
//! area either covers): 0 for the same picture, 1 for pictures that do not overlap. The
//! difference between two creatures is the mean of their side and top differences, and the
//! [`Variety`] of a set is the mean difference over all its pairs (500 creatures: 124,750
//! pairs). Silhouettes are bitsets of `u64` words, so a pair costs a few hundred `AND`, `OR`
//! and popcount operations.
//!
//! ## Framing: shape, and optionally size
//! [`Framing::Fit`] (the headline figure) scales each silhouette so its bounding box fills the
//! grid along its longer side, keeping its aspect ratio, and centres it. The measure then sees
//! shape only — proportions, head, limbs, accessories, outline — not where the creature stands
//! or how big it is: a creature drawn twice as large, or moved, gives the same silhouette, so a
//! rise in variety means the creatures look more different, not that their scale gene spreads
//! wider. [`Framing::MetresPerCell`] draws every creature at one common scale about its
//! bounding box's centre ([`sized_framing`] picks the scale that fits the largest of a set), so
//! size differences count too; [`measure`] reports both.
//!
//! ## Example
//! ```
//! use creature::{Genome, Kind, variety};
//!
//! let creatures: Vec<_> = (0..8).map(|s| creature::build(&Genome::sample(Kind::Walking, s))).collect();
//! let meshes: Vec<&creature::Mesh> = creatures.iter().map(|c| &c.mesh).collect();
//! let m = variety::measure(&meshes);
//! assert_eq!(m.shape.pairs, 8 * 7 / 2);
//! assert!(m.shape.mean > 0.0 && m.shape.mean < 1.0);
//! // A creature does not differ from itself.
//! let same = variety::views(&creatures[0].mesh, variety::Framing::Fit);
//! assert_eq!(same.difference(&same), 0.0);
//! ```

use glam::{Vec2, Vec3};

use crate::creature::Mesh;

/// Cells along each side of a silhouette.
pub const GRID: usize = 128;

/// `u64` words in one row of a silhouette.
const ROW_WORDS: usize = GRID / 64;

/// `u64` words in one silhouette.
const WORDS: usize = GRID * ROW_WORDS;

/// Which way a silhouette is seen from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum View {
    /// From the creature's side, looking along `x`: `z` (forward) across, `y` (up) up.
    Side,
    /// From above, looking down `y`: `z` (forward) across, `x` (the creature's left) up.
    Top,
}

impl View {
    /// Both views, side first.
    pub const ALL: [View; 2] = [View::Side, View::Top];

    /// A point of model space as `(across, up)` in this view, in metres.
    #[must_use]
    pub fn project(self, p: Vec3) -> Vec2 {
        match self {
            View::Side => Vec2::new(p.z, p.y),
            View::Top => Vec2::new(p.z, p.x),
        }
    }
}

/// How a mesh is placed on the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Framing {
    /// Scale and centre each silhouette so its bounding box fills the grid along its longer
    /// side, keeping its aspect ratio: shape only, whatever the size and position.
    Fit,
    /// One fixed scale for every creature, centred on the bounding box's centre: shape and
    /// size. Anything beyond the grid is cut off.
    MetresPerCell(f32),
}

/// A binary picture of [`GRID`]×[`GRID`] cells, row by row, 64 cells a word.
#[derive(Clone, PartialEq, Eq)]
pub struct Silhouette {
    bits: Box<[u64; WORDS]>,
}

impl std::fmt::Debug for Silhouette {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Silhouette {{ area: {} of {} cells }}", self.area(), GRID * GRID)
    }
}

impl Default for Silhouette {
    fn default() -> Self {
        Self::empty()
    }
}

impl Silhouette {
    /// A picture with no cell set.
    #[must_use]
    pub fn empty() -> Self {
        Silhouette { bits: Box::new([0; WORDS]) }
    }

    /// Whether the cell in column `x` and row `y` is set (false outside the grid).
    #[must_use]
    pub fn get(&self, x: usize, y: usize) -> bool {
        x < GRID && y < GRID && self.bits[y * ROW_WORDS + x / 64] >> (x % 64) & 1 == 1
    }

    fn set(&mut self, x: usize, y: usize) {
        self.bits[y * ROW_WORDS + x / 64] |= 1 << (x % 64);
    }

    /// Cells set.
    #[must_use]
    pub fn area(&self) -> u32 {
        self.bits.iter().map(|w| w.count_ones()).sum()
    }

    /// `1 − IoU`: 0 for the same picture, 1 for pictures that share no cell; 0 for two empty
    /// pictures.
    #[must_use]
    pub fn difference(&self, other: &Silhouette) -> f64 {
        let (mut both, mut either) = (0u32, 0u32);
        for (a, b) in self.bits.iter().zip(other.bits.iter()) {
            both += (a & b).count_ones();
            either += (a | b).count_ones();
        }
        if either == 0 { 0.0 } else { 1.0 - f64::from(both) / f64::from(either) }
    }

    /// Fills triangles given in grid units (`x` across, `y` up, the grid spanning `[0, GRID]`
    /// both ways): every cell whose centre lies inside or on the edge of a triangle is set.
    /// Triangles of either winding are filled; triangles without area and parts outside the
    /// grid are skipped.
    pub fn fill(&mut self, triangles: impl IntoIterator<Item = [Vec2; 3]>) {
        for [a, b, c] in triangles {
            let twice_area = (b - a).perp_dot(c - a);
            if !twice_area.is_finite() || twice_area.abs() < 1e-9 {
                continue;
            }
            // Edge functions, signed so that inside is non-negative whatever the winding.
            let sign = twice_area.signum();
            let edge = |p: Vec2, q: Vec2, x: Vec2| sign * (q - p).perp_dot(x - p);
            let lo = a.min(b).min(c);
            let hi = a.max(b).max(c);
            // Cells whose centres (i + 0.5) can lie in [lo, hi].
            let range = |lo: f32, hi: f32| {
                let first = (lo - 0.5).ceil().max(0.0);
                let last = (hi - 0.5).floor().min(GRID as f32 - 1.0);
                (first as usize)..=(last as usize)
            };
            if hi.x < 0.5 || hi.y < 0.5 || lo.x > GRID as f32 - 0.5 || lo.y > GRID as f32 - 0.5 {
                continue;
            }
            for y in range(lo.y, hi.y) {
                for x in range(lo.x, hi.x) {
                    let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                    if edge(a, b, p) >= 0.0 && edge(b, c, p) >= 0.0 && edge(c, a, p) >= 0.0 {
                        self.set(x, y);
                    }
                }
            }
        }
    }

    /// The picture as a binary PBM (`P4`) image, top row first, for looking at.
    #[must_use]
    pub fn to_pbm(&self) -> Vec<u8> {
        let mut out = format!("P4\n{GRID} {GRID}\n").into_bytes();
        for y in (0..GRID).rev() {
            for byte in 0..GRID / 8 {
                let mut v = 0u8;
                for bit in 0..8 {
                    if self.get(byte * 8 + bit, y) {
                        v |= 0x80 >> bit;
                    }
                }
                out.push(v);
            }
        }
        out
    }
}

/// The bounding box `(min, max)` of a mesh's triangle corners in `view`, in metres; `None` for
/// a mesh without triangles.
fn projected_bounds(mesh: &Mesh, view: View) -> Option<(Vec2, Vec2)> {
    let mut corners = mesh.triangles.iter().flatten().filter_map(|&i| mesh.positions.get(i as usize));
    let first = view.project(*corners.next()?);
    Some(corners.fold((first, first), |(lo, hi), &p| {
        let q = view.project(p);
        (lo.min(q), hi.max(q))
    }))
}

/// A mesh's silhouette seen from `view`, placed on the grid by `framing`. Triangles indexing
/// past the mesh's positions are skipped.
#[must_use]
pub fn silhouette(mesh: &Mesh, view: View, framing: Framing) -> Silhouette {
    let mut s = Silhouette::empty();
    let Some((lo, hi)) = projected_bounds(mesh, view) else {
        return s;
    };
    let size = hi - lo;
    let grid = GRID as f32;
    let cells_per_metre = match framing {
        Framing::Fit => grid / size.max_element(),
        Framing::MetresPerCell(m) => 1.0 / m,
    };
    if !cells_per_metre.is_finite() || cells_per_metre <= 0.0 {
        return s;
    }
    // The bounding box's centre goes to the grid's centre.
    let centre = 0.5 * (lo + hi);
    let to_grid = |p: Vec3| (view.project(p) - centre) * cells_per_metre + Vec2::splat(0.5 * grid);
    s.fill(mesh.triangles.iter().filter_map(|t| {
        let [a, b, c] = t.map(|i| mesh.positions.get(i as usize).copied());
        Some([to_grid(a?), to_grid(b?), to_grid(c?)])
    }));
    s
}

/// One creature's side and top silhouettes.
#[derive(Clone, Debug, PartialEq, Eq, Default)]
pub struct Views {
    /// Seen from the side ([`View::Side`]).
    pub side: Silhouette,
    /// Seen from above ([`View::Top`]).
    pub top: Silhouette,
}

impl Views {
    /// The mean of the side and top differences ([`Silhouette::difference`]), in `[0, 1]`.
    #[must_use]
    pub fn difference(&self, other: &Views) -> f64 {
        0.5 * (self.side.difference(&other.side) + self.top.difference(&other.top))
    }
}

/// A mesh's side and top silhouettes, both placed by `framing`.
#[must_use]
pub fn views(mesh: &Mesh, framing: Framing) -> Views {
    Views { side: silhouette(mesh, View::Side, framing), top: silhouette(mesh, View::Top, framing) }
}

/// The common scale that fits the largest extent, in either view, of any of `meshes` into the
/// grid: the [`Framing::MetresPerCell`] under which nothing is cut off. [`Framing::Fit`] when
/// there is nothing to draw.
#[must_use]
pub fn sized_framing<'a>(meshes: impl IntoIterator<Item = &'a Mesh>) -> Framing {
    let largest = meshes
        .into_iter()
        .flat_map(|m| View::ALL.map(|v| projected_bounds(m, v)))
        .flatten()
        .map(|(lo, hi)| (hi - lo).max_element())
        .fold(0.0f32, f32::max);
    if largest.is_finite() && largest > 0.0 { Framing::MetresPerCell(largest / GRID as f32) } else { Framing::Fit }
}

/// The mean pairwise difference of a set of creatures, per view and overall.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Variety {
    /// Mean `1 − IoU` of the side silhouettes over all pairs.
    pub side: f64,
    /// Mean `1 − IoU` of the top silhouettes over all pairs.
    pub top: f64,
    /// Mean of `side` and `top`: the headline figure, in `[0, 1]`.
    pub mean: f64,
    /// Pairs measured: `n(n − 1)/2` for `n` creatures.
    pub pairs: u64,
}

/// The mean difference over every pair of `set` (all zero for fewer than two).
#[must_use]
pub fn variety(set: &[Views]) -> Variety {
    let (mut side, mut top, mut pairs) = (0.0, 0.0, 0u64);
    for (i, a) in set.iter().enumerate() {
        for b in &set[i + 1..] {
            side += a.side.difference(&b.side);
            top += a.top.difference(&b.top);
            pairs += 1;
        }
    }
    if pairs == 0 {
        return Variety::default();
    }
    let n = pairs as f64;
    let (side, top) = (side / n, top / n);
    Variety { side, top, mean: 0.5 * (side + top), pairs }
}

/// Both figures for a set of meshes.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Measures {
    /// Shape variety: each silhouette fitted to the grid ([`Framing::Fit`]). The headline.
    pub shape: Variety,
    /// Shape and size variety: every silhouette at one scale ([`sized_framing`]).
    pub sized: Variety,
}

/// Shape variety and size-inclusive variety of `meshes` (say, the rest meshes of 500 seeds of
/// one kind).
#[must_use]
pub fn measure(meshes: &[&Mesh]) -> Measures {
    let fit: Vec<Views> = meshes.iter().map(|m| views(m, Framing::Fit)).collect();
    let common = sized_framing(meshes.iter().copied());
    let sized: Vec<Views> = meshes.iter().map(|m| views(m, common)).collect();
    Measures { shape: variety(&fit), sized: variety(&sized) }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Genome, Kind};

    /// An axis-aligned box from `lo` to `hi`, 12 triangles.
    fn cuboid(lo: Vec3, hi: Vec3) -> Mesh {
        let positions: Vec<Vec3> = (0..8)
            .map(|i| {
                Vec3::new(
                    if i & 1 == 0 { lo.x } else { hi.x },
                    if i & 2 == 0 { lo.y } else { hi.y },
                    if i & 4 == 0 { lo.z } else { hi.z },
                )
            })
            .collect();
        let faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]];
        let triangles = faces.iter().flat_map(|&[a, b, c, d]| [[a, b, c], [a, c, d]]).collect();
        Mesh { positions, triangles, ..Mesh::default() }
    }

    fn transformed(mesh: &Mesh, f: impl Fn(Vec3) -> Vec3) -> Mesh {
        Mesh { positions: mesh.positions.iter().map(|&p| f(p)).collect(), ..mesh.clone() }
    }

    fn walker(seed: u64) -> Mesh {
        crate::build(&Genome::sample(Kind::Walking, seed)).mesh
    }

    #[test]
    fn a_filled_triangle_covers_its_area() {
        // Areas in cells, from the corners; fills of either winding, and of a thin sliver.
        let cases = [
            [Vec2::new(10.0, 10.0), Vec2::new(110.0, 20.0), Vec2::new(40.0, 100.0)],
            [Vec2::new(3.3, 120.7), Vec2::new(7.9, 2.2), Vec2::new(125.1, 64.4)],
            [Vec2::new(0.0, 0.0), Vec2::new(128.0, 128.0), Vec2::new(0.0, 128.0)],
            [Vec2::new(5.0, 60.0), Vec2::new(120.0, 63.0), Vec2::new(60.0, 68.0)],
        ];
        for tri in cases {
            let want = 0.5 * (tri[1] - tri[0]).perp_dot(tri[2] - tri[0]).abs();
            for t in [tri, [tri[0], tri[2], tri[1]]] {
                let mut s = Silhouette::empty();
                s.fill([t]);
                let got = s.area() as f32;
                // Cell-centre sampling misses or adds at most about half the boundary's cells.
                let perimeter = (t[1] - t[0]).length() + (t[2] - t[1]).length() + (t[0] - t[2]).length();
                assert!((got - want).abs() <= 0.5 * perimeter, "{t:?}: {got} cells, area {want}");
                assert!((got - want).abs() / want < 0.03, "{t:?}: {got} cells, area {want}");
            }
        }
        // Two triangles sharing a diagonal fill a square without gaps: 40 × 30 cells exactly.
        let [a, b, c, d] = [Vec2::new(20.0, 50.0), Vec2::new(60.0, 50.0), Vec2::new(60.0, 80.0), Vec2::new(20.0, 80.0)];
        let mut s = Silhouette::empty();
        s.fill([[a, b, c], [a, c, d]]);
        assert_eq!(s.area(), 40 * 30);
        assert!(s.get(20, 50) && s.get(59, 79) && !s.get(19, 50) && !s.get(60, 79));
        // Nothing outside the grid, and degenerate triangles draw nothing.
        let mut s = Silhouette::empty();
        s.fill([[Vec2::new(-50.0, -50.0), Vec2::new(-1.0, -50.0), Vec2::new(-1.0, -1.0)]]);
        s.fill([[Vec2::new(1.0, 1.0), Vec2::new(50.0, 50.0), Vec2::new(100.0, 100.0)]]);
        s.fill([[Vec2::NAN, Vec2::ONE, Vec2::X]]);
        assert_eq!(s.area(), 0);
    }

    #[test]
    fn a_box_fills_its_views_and_stretching_it_halves_them() {
        let cube = cuboid(Vec3::ZERO, Vec3::ONE);
        let v = views(&cube, Framing::Fit);
        assert_eq!(v.side.area() as usize, GRID * GRID);
        assert_eq!(v.top.area() as usize, GRID * GRID);
        // Twice as long: both views become a centred half-height band, IoU 1/2.
        let long = transformed(&cube, |p| p * Vec3::new(1.0, 1.0, 2.0));
        let w = views(&long, Framing::Fit);
        assert_eq!(w.side.area() as usize, GRID * GRID / 2);
        assert!(w.side.get(0, GRID / 2) && !w.side.get(0, GRID / 8) && !w.side.get(0, GRID - GRID / 8));
        assert!((v.side.difference(&w.side) - 0.5).abs() < 1e-9);
        assert!((v.difference(&w) - 0.5).abs() < 1e-9);
        // Twice as tall: the side view changes, the top view does not.
        let tall = transformed(&cube, |p| p * Vec3::new(1.0, 2.0, 1.0));
        let t = views(&tall, Framing::Fit);
        assert!((v.side.difference(&t.side) - 0.5).abs() < 1e-9);
        assert_eq!(v.top.difference(&t.top), 0.0);
    }

    #[test]
    fn the_same_creature_differs_by_nothing_and_a_stretched_one_clearly() {
        let m = walker(42);
        let a = views(&m, Framing::Fit);
        assert!(a.side.area() > 1000 && a.top.area() > 1000, "{a:?}");
        assert_eq!(a.difference(&views(&walker(42), Framing::Fit)), 0.0);
        // Twice as tall (legs, head and all): the side view changes a great deal.
        let tall = views(&transformed(&m, |p| p * Vec3::new(1.0, 2.0, 1.0)), Framing::Fit);
        assert!(a.side.difference(&tall.side) > 0.25, "{}", a.side.difference(&tall.side));
        assert!(a.top.difference(&tall.top) < 0.02, "{}", a.top.difference(&tall.top));
        // Twice as wide: the top view.
        let wide = views(&transformed(&m, |p| p * Vec3::new(2.0, 1.0, 1.0)), Framing::Fit);
        assert!(a.top.difference(&wide.top) > 0.25, "{}", a.top.difference(&wide.top));
        assert!(a.difference(&wide) > 0.1, "{}", a.difference(&wide));
    }

    #[test]
    fn fitted_silhouettes_ignore_size_and_position_and_sized_ones_do_not() {
        let m = walker(7);
        let a = views(&m, Framing::Fit);
        for k in [0.5, 1.7, 3.0] {
            let b = views(&transformed(&m, |p| p * k + Vec3::new(3.0, 1.0, -2.0)), Framing::Fit);
            // Only cells whose centres sit on an edge, to rounding, may differ.
            assert!(a.difference(&b) < 0.01, "×{k}: {}", a.difference(&b));
        }
        let big = transformed(&m, |p| p * 2.0);
        let common = sized_framing([&m, &big]);
        let (s, t) = (views(&m, common), views(&big, common));
        // At one scale the small one covers about a quarter of the big one.
        let ratio = f64::from(s.side.area()) / f64::from(t.side.area());
        assert!((ratio - 0.25).abs() < 0.02, "{ratio}");
        assert!(s.difference(&t) > 0.6, "{}", s.difference(&t));
    }

    #[test]
    fn variety_is_zero_for_copies_and_counts_every_pair() {
        let m = walker(3);
        let copies = vec![views(&m, Framing::Fit); 5];
        let v = variety(&copies);
        assert_eq!((v.side, v.top, v.mean, v.pairs), (0.0, 0.0, 0.0, 10));
        // One odd one out among five: it differs in 4 of the 10 pairs.
        let mut set = copies;
        set[2] = views(&transformed(&m, |p| p * Vec3::new(1.0, 1.0, 2.0)), Framing::Fit);
        let d = set[0].difference(&set[2]);
        let v = variety(&set);
        assert!(d > 0.1 && (v.mean - 0.4 * d).abs() < 1e-12, "{v:?}, {d}");
        assert_eq!(variety(&set[..1]), Variety::default());
    }

    #[test]
    fn different_seeds_differ_and_the_measure_is_repeatable() {
        for kind in Kind::ALL {
            let meshes: Vec<Mesh> = (0..12).map(|s| crate::build(&Genome::sample(kind, s)).mesh).collect();
            let refs: Vec<&Mesh> = meshes.iter().collect();
            let m = measure(&refs);
            assert_eq!(m, measure(&refs));
            assert!(m.shape.mean > 0.05 && m.shape.mean < 0.9, "{kind}: {m:?}");
            assert!(m.sized.mean > 0.05 && m.sized.mean < 1.0, "{kind}: {m:?}");
        }
    }

    #[test]
    fn pbm_has_a_header_and_one_bit_a_cell() {
        let mut s = Silhouette::empty();
        s.fill([[Vec2::ZERO, Vec2::new(GRID as f32, 0.0), Vec2::new(0.0, GRID as f32)]]);
        let pbm = s.to_pbm();
        let header = format!("P4\n{GRID} {GRID}\n");
        assert_eq!(pbm.len(), header.len() + GRID * GRID / 8);
        let ones: u32 = pbm[header.len()..].iter().map(|b| b.count_ones()).sum();
        assert_eq!(ones, s.area());
        // Row 0 (the bottom, full) is written last; the top row holds one cell.
        assert_eq!(pbm[pbm.len() - 1], 0xff);
        assert_eq!(pbm[header.len()], 0x80);
    }
}
