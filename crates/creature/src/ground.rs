//! What creatures stand on: a [`Ground`] answers one question, "straight down from here, where
//! is the surface and which way does it face?". [`Flat`] and [`HeightField`] ship with the
//! crate; a game plugs in its own (a physics ray cast, a voxel world) by implementing the trait.

use glam::Vec3;

/// A hit of a downward ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hit {
    /// Where the ray meets the surface.
    pub point: Vec3,
    /// Unit surface normal there, pointing up-ish.
    pub normal: Vec3,
}

/// A surface that can be ray-cast straight down.
///
/// # Where there is no answer
///
/// A ground may have no answer somewhere: a hole, a ray past the edge of a finite world
/// (`ray_down` returns `None`), or a hit whose point is not finite (NaN or infinite, as a
/// broken physics query can give). The animator never takes such an answer: it keeps the
/// last ground height it knows there (see [`Animator`](crate::Animator)): planted feet stay
/// where they are, a foot that steps onto such a spot lands at the body's last ground height,
/// and the body keeps its height over them. So a creature that walks off the edge of the
/// world walks on at the height it had, and nothing in its pose becomes NaN or infinite.
pub trait Ground {
    /// Casts a ray from `from` straight down (`-y`); `None` if it misses (a hole, the edge of
    /// the world). Implementations should be cheap: walkers call this a few times per leg
    /// per tick.
    fn ray_down(&self, from: Vec3) -> Option<Hit>;

    /// Height of the surface under `(x, z)`, or `fallback` where the ray misses or hits at a
    /// point whose height is not finite.
    fn height_or(&self, x: f32, z: f32, fallback: f32) -> f32 {
        match self.ray_down(Vec3::new(x, 1.0e6, z)) {
            Some(h) if h.point.y.is_finite() => h.point.y,
            _ => fallback,
        }
    }
}

/// A horizontal plane at `height`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Flat {
    /// Its `y`. The default is 0.
    pub height: f32,
}

impl Ground for Flat {
    fn ray_down(&self, from: Vec3) -> Option<Hit> {
        (from.y >= self.height).then(|| Hit { point: from.with_y(self.height), normal: Vec3::Y })
    }
}

/// A regular grid of heights over `x`/`z`, bilinear between samples. Outside the grid the
/// edge heights continue (each point outside takes the height of the nearest point on the
/// grid's border), so a height field answers every ray from above it: it has no edge to walk
/// off.
#[derive(Clone, Debug, PartialEq)]
pub struct HeightField {
    /// World `(x, z)` of sample `(0, 0)`.
    pub origin: (f32, f32),
    /// Distance between neighbouring samples.
    pub cell: f32,
    /// Samples along `x`.
    pub nx: usize,
    /// Samples along `z`.
    pub nz: usize,
    /// Heights, row-major: sample `(i, j)` (x index `i`, z index `j`) is `heights[j * nx + i]`.
    pub heights: Vec<f32>,
}

/// Why a height field cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeightFieldError {
    /// Fewer than 2×2 samples, or a heights array of the wrong length.
    #[error("a height field needs at least 2x2 samples and nx*nz heights; got {nx}x{nz} and {len} heights")]
    Shape {
        /// Samples along x.
        nx: usize,
        /// Samples along z.
        nz: usize,
        /// Heights given.
        len: usize,
    },
    /// A cell size that is not a positive finite number, or a height that is not finite.
    #[error("height field cell size and heights must be finite, and the cell positive")]
    NotFinite,
}

impl HeightField {
    /// A height field from its samples.
    pub fn new(
        origin: (f32, f32),
        cell: f32,
        nx: usize,
        nz: usize,
        heights: Vec<f32>,
    ) -> Result<Self, HeightFieldError> {
        if nx < 2 || nz < 2 || heights.len() != nx * nz {
            return Err(HeightFieldError::Shape { nx, nz, len: heights.len() });
        }
        if !(cell.is_finite() && cell > 0.0) || heights.iter().any(|h| !h.is_finite()) {
            return Err(HeightFieldError::NotFinite);
        }
        Ok(HeightField { origin, cell, nx, nz, heights })
    }

    /// A height field of `nx × nz` samples `cell` apart from `origin`, sample `(i, j)` at
    /// `f(x, z)` for its world `(x, z)`: a ramp, a staircase, any terrain given as a function.
    ///
    /// # Errors
    /// As [`HeightField::new`]: too few samples, a cell size that is not positive, or a
    /// height that is not finite.
    pub fn from_fn(
        origin: (f32, f32),
        cell: f32,
        nx: usize,
        nz: usize,
        f: impl Fn(f32, f32) -> f32,
    ) -> Result<Self, HeightFieldError> {
        let heights =
            (0..nx * nz).map(|k| f(origin.0 + (k % nx) as f32 * cell, origin.1 + (k / nx) as f32 * cell)).collect();
        HeightField::new(origin, cell, nx, nz, heights)
    }

    /// Rolling terrain made of a few sine waves, `size` metres square, centred on the origin,
    /// with bumps up to `amplitude` high. Deterministic.
    #[must_use]
    pub fn rolling(size: f32, cell: f32, amplitude: f32) -> HeightField {
        let n = ((size / cell).ceil() as usize + 1).max(2);
        let half = 0.5 * (n - 1) as f32 * cell;
        let heights = (0..n * n)
            .map(|k| {
                let (i, j) = (k % n, k / n);
                let (x, z) = (i as f32 * cell - half, j as f32 * cell - half);
                amplitude
                    * (0.45 * (0.9 * x + 0.3).sin() * (0.7 * z).cos()
                        + 0.3 * (2.1 * x - 1.3 * z + 1.0).sin()
                        + 0.25 * (3.7 * z + 0.5 * x).sin())
            })
            .collect();
        HeightField { origin: (-half, -half), cell, nx: n, nz: n, heights }
    }

    fn at(&self, i: usize, j: usize) -> f32 {
        self.heights[j.min(self.nz - 1) * self.nx + i.min(self.nx - 1)]
    }

    /// Height and unit normal at `(x, z)`.
    #[must_use]
    pub fn sample(&self, x: f32, z: f32) -> (f32, Vec3) {
        let fx = ((x - self.origin.0) / self.cell).clamp(0.0, (self.nx - 1) as f32);
        let fz = ((z - self.origin.1) / self.cell).clamp(0.0, (self.nz - 1) as f32);
        let (i, j) = ((fx as usize).min(self.nx - 2), (fz as usize).min(self.nz - 2));
        let (u, v) = (fx - i as f32, fz - j as f32);
        let (h00, h10, h01, h11) = (self.at(i, j), self.at(i + 1, j), self.at(i, j + 1), self.at(i + 1, j + 1));
        let h = h00 * (1.0 - u) * (1.0 - v) + h10 * u * (1.0 - v) + h01 * (1.0 - u) * v + h11 * u * v;
        let dhdx = ((h10 - h00) * (1.0 - v) + (h11 - h01) * v) / self.cell;
        let dhdz = ((h01 - h00) * (1.0 - u) + (h11 - h10) * u) / self.cell;
        (h, Vec3::new(-dhdx, 1.0, -dhdz).normalize())
    }
}

impl Ground for HeightField {
    fn ray_down(&self, from: Vec3) -> Option<Hit> {
        let (h, normal) = self.sample(from.x, from.z);
        (from.y >= h).then(|| Hit { point: from.with_y(h), normal })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_hits_below_and_misses_above() {
        let g = Flat { height: 0.5 };
        assert_eq!(g.ray_down(Vec3::new(1.0, 2.0, 3.0)).unwrap().point, Vec3::new(1.0, 0.5, 3.0));
        assert!(g.ray_down(Vec3::new(0.0, 0.0, 0.0)).is_none());
    }

    #[test]
    fn height_field_is_bilinear_with_a_consistent_normal() {
        let f = HeightField::new((0.0, 0.0), 1.0, 2, 2, vec![0.0, 1.0, 0.0, 1.0]).unwrap();
        let (h, n) = f.sample(0.25, 0.5);
        assert!((h - 0.25).abs() < 1e-6);
        assert!((n - Vec3::new(-1.0, 1.0, 0.0).normalize()).length() < 1e-6);
        assert!(HeightField::new((0.0, 0.0), 1.0, 1, 2, vec![0.0, 0.0]).is_err());
        assert!(HeightField::new((0.0, 0.0), 0.0, 2, 2, vec![0.0; 4]).is_err());
        let r = HeightField::rolling(20.0, 0.5, 0.3);
        let hit = r.ray_down(Vec3::new(1.3, 5.0, -2.2)).unwrap();
        assert!(hit.point.y.abs() <= 0.3 + 1e-6);
    }

    #[test]
    fn height_field_edges_continue() {
        let r = HeightField::rolling(10.0, 0.5, 0.3);
        let (x1, z) = (r.origin.0 + (r.nx - 1) as f32 * r.cell, 1.3);
        let edge = r.sample(x1, z);
        for far in [0.1, 3.0, 1.0e4] {
            let hit = r.ray_down(Vec3::new(x1 + far, 100.0, z)).expect("a height field answers off its edge");
            assert_eq!(hit.point.y, edge.0);
        }
    }

    #[test]
    fn height_or_falls_back_on_misses_and_non_finite_hits() {
        struct Odd(f32);
        impl Ground for Odd {
            fn ray_down(&self, from: Vec3) -> Option<Hit> {
                (from.x < 0.0).then(|| Hit { point: from.with_y(self.0), normal: Vec3::Y })
            }
        }
        assert_eq!(Odd(0.5).height_or(-1.0, 0.0, 7.0), 0.5);
        assert_eq!(Odd(0.5).height_or(1.0, 0.0, 7.0), 7.0);
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            assert_eq!(Odd(bad).height_or(-1.0, 0.0, 7.0), 7.0);
        }
    }
}
