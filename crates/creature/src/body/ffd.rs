//! Free-form deformation after Sederberg and Parry (1986), as in thesis 3.1 and 4.1.2.
//!
//! A lattice of `(l+1)×(m+1)×(n+1)` control points spans a parallelepiped `P0 + sS + tT + uU`.
//! A point's local `(s, t, u)` comes from the cross-product formulas; its deformed position is
//! the trivariate Bernstein polynomial of the (moved) control points. The creature lattice is
//! 3×3×11 (`l = m = 2`, `n = 10`), with `U` along the body.

use glam::Vec3;

/// A Sederberg–Parry lattice.
#[derive(Clone, Debug)]
pub struct Lattice {
    /// The lattice origin `P0`.
    pub origin: Vec3,
    /// The three edge vectors `S`, `T`, `U`.
    pub axes: [Vec3; 3],
    /// Degrees `(l, m, n)`: there are `l+1` points along `S`, and so on.
    pub degree: [usize; 3],
    /// Control points, index `i + (l+1)·(j + (m+1)·k)`.
    pub points: Vec<Vec3>,
}

impl Lattice {
    /// The rest lattice: control points at `P0 + i/l·S + j/m·T + k/n·U`.
    #[must_use]
    pub fn new(origin: Vec3, axes: [Vec3; 3], degree: [usize; 3]) -> Lattice {
        let [l, m, n] = degree;
        let mut points = Vec::with_capacity((l + 1) * (m + 1) * (n + 1));
        for k in 0..=n {
            for j in 0..=m {
                for i in 0..=l {
                    points.push(
                        origin
                            + axes[0] * (i as f32 / l as f32)
                            + axes[1] * (j as f32 / m as f32)
                            + axes[2] * (k as f32 / n as f32),
                    );
                }
            }
        }
        Lattice { origin, axes, degree, points }
    }

    /// An axis-aligned lattice around the bounding box of `points`.
    #[must_use]
    pub fn around(points: &[Vec3], degree: [usize; 3]) -> Lattice {
        let (lo, hi) = bounds(points);
        let size = (hi - lo).max(Vec3::splat(1e-6));
        Lattice::new(lo, [Vec3::X * size.x, Vec3::Y * size.y, Vec3::Z * size.z], degree)
    }

    /// Control point `(i, j, k)`.
    #[must_use]
    pub fn point(&self, i: usize, j: usize, k: usize) -> Vec3 {
        self.points[self.index(i, j, k)]
    }

    /// Mutable control point `(i, j, k)`.
    pub fn point_mut(&mut self, i: usize, j: usize, k: usize) -> &mut Vec3 {
        let idx = self.index(i, j, k);
        &mut self.points[idx]
    }

    fn index(&self, i: usize, j: usize, k: usize) -> usize {
        let [l, m, _] = self.degree;
        i + (l + 1) * (j + (m + 1) * k)
    }

    /// The local `(s, t, u)` of `p`:
    /// `s = (T×U)·(P−P0) / ((T×U)·S)` and cyclically.
    #[must_use]
    pub fn local(&self, p: Vec3) -> Vec3 {
        self.frame().local(p)
    }

    /// The cross products and their denominators [`Lattice::local`] uses, made once for many
    /// points.
    fn frame(&self) -> Frame {
        let [s, t, u] = self.axes;
        let (tu, us, st) = (t.cross(u), u.cross(s), s.cross(t));
        Frame { origin: self.origin, normals: [tu, us, st], dots: Vec3::new(tu.dot(s), us.dot(t), st.dot(u)) }
    }

    /// The deformed position of `p`: `Σᵢ Σⱼ Σₖ Bᵢˡ(s) Bⱼᵐ(t) Bₖⁿ(u) Pᵢⱼₖ`.
    #[must_use]
    pub fn deform(&self, p: Vec3) -> Vec3 {
        let stu = self.local(p);
        let [l, m, n] = self.degree;
        let mut bs = [0.0; MAX_DEGREE + 1];
        let mut bt = [0.0; MAX_DEGREE + 1];
        let mut bu = [0.0; MAX_DEGREE + 1];
        bernstein(l, stu.x, &mut bs);
        bernstein(m, stu.y, &mut bt);
        bernstein(n, stu.z, &mut bu);
        let mut out = Vec3::ZERO;
        // The points row by row (`i` fastest), as `index` orders them.
        let mut rows = self.points.chunks_exact(l + 1);
        for wk in &bu[..=n] {
            let mut slice = Vec3::ZERO;
            for wj in &bt[..=m] {
                let mut row = Vec3::ZERO;
                for (wi, p) in bs[..=l].iter().zip(rows.next().unwrap_or_default()) {
                    row += *wi * *p;
                }
                slice += *wj * row;
            }
            out += *wk * slice;
        }
        out
    }
}

/// A lattice's `T×U`, `U×S` and `S×T`, and their dot products with `S`, `T` and `U`.
struct Frame {
    origin: Vec3,
    normals: [Vec3; 3],
    dots: Vec3,
}

impl Frame {
    /// [`Lattice::local`].
    fn local(&self, p: Vec3) -> Vec3 {
        let d = p - self.origin;
        let [tu, us, st] = self.normals;
        Vec3::new(tu.dot(d) / self.dots.x, us.dot(d) / self.dots.y, st.dot(d) / self.dots.z)
    }
}

impl Lattice {
    /// [`Lattice::deform`] of every point of `ps`, in place: the same sums in the same order,
    /// on the control points copied once into SIMD vectors (each lane's product and sum is
    /// the scalar one, so the results are the same to the bit).
    pub fn deform_all(&self, ps: &mut [Vec3]) {
        let [l, m, n] = self.degree;
        let points: Vec<glam::Vec3A> = self.points.iter().map(|p| glam::Vec3A::from(*p)).collect();
        let mut bs = [0.0; MAX_DEGREE + 1];
        let mut bt = [0.0; MAX_DEGREE + 1];
        let mut bu = [0.0; MAX_DEGREE + 1];
        let frame = self.frame();
        let (cs, ct, cu) = (binomials(l), binomials(m), binomials(n));
        for p in ps {
            let stu = frame.local(*p);
            bernstein_with(&cs, l, stu.x, &mut bs);
            bernstein_with(&ct, m, stu.y, &mut bt);
            bernstein_with(&cu, n, stu.z, &mut bu);
            let mut out = glam::Vec3A::ZERO;
            if l == 2 && m == 2 {
                // The creature lattice's rows of three, unrolled (the same sums in the same order).
                for (wk, layer) in bu[..=n].iter().zip(points.chunks_exact(9)) {
                    let mut slice = glam::Vec3A::ZERO;
                    for (wj, q) in bt[..3].iter().zip(layer.chunks_exact(3)) {
                        let mut row = glam::Vec3A::ZERO;
                        row += bs[0] * q[0];
                        row += bs[1] * q[1];
                        row += bs[2] * q[2];
                        slice += *wj * row;
                    }
                    out += *wk * slice;
                }
            } else {
                let mut rows = points.chunks_exact(l + 1);
                for wk in &bu[..=n] {
                    let mut slice = glam::Vec3A::ZERO;
                    for wj in &bt[..=m] {
                        let mut row = glam::Vec3A::ZERO;
                        for (wi, q) in bs[..=l].iter().zip(rows.next().unwrap_or_default()) {
                            row += *wi * *q;
                        }
                        slice += *wj * row;
                    }
                    out += *wk * slice;
                }
            }
            *p = Vec3::from(out);
        }
    }
}

/// Highest lattice degree supported along one axis.
pub const MAX_DEGREE: usize = 16;

/// Bernstein basis of degree `n` at `x`: `C(n,i) (1−x)^(n−i) x^i` for `i = 0..=n`.
///
/// # Panics
/// If `n` exceeds [`MAX_DEGREE`].
pub fn bernstein(n: usize, x: f32, out: &mut [f32; MAX_DEGREE + 1]) {
    bernstein_with(&binomials(n), n, x, out);
}

/// The binomial coefficients `C(n, i)` for `i = 0..=n`, row by row (each exact: they and the
/// products on the way stay far below 2²⁴).
///
/// # Panics
/// If `n` exceeds [`MAX_DEGREE`].
fn binomials(n: usize) -> [f32; MAX_DEGREE + 1] {
    assert!(n <= MAX_DEGREE, "lattice degree {n} exceeds {MAX_DEGREE}");
    let mut out = [0.0f32; MAX_DEGREE + 1];
    let mut c = 1.0f32;
    for i in 0..=n {
        out[i] = c;
        c = c * (n - i) as f32 / (i + 1) as f32;
    }
    out
}

/// [`bernstein`] with the coefficients `c` of [`binomials`] made once for many points.
fn bernstein_with(c: &[f32; MAX_DEGREE + 1], n: usize, x: f32, out: &mut [f32; MAX_DEGREE + 1]) {
    let y = 1.0 - x;
    // Powers of x and (1-x).
    let mut px = [1.0f32; MAX_DEGREE + 1];
    let mut py = [1.0f32; MAX_DEGREE + 1];
    for i in 1..=n {
        px[i] = px[i - 1] * x;
        py[i] = py[i - 1] * y;
    }
    for i in 0..=n {
        out[i] = c[i] * px[i] * py[n - i];
    }
}

/// Axis-aligned bounds `(min, max)` of `points`.
#[must_use]
pub fn bounds(points: &[Vec3]) -> (Vec3, Vec3) {
    points.iter().fold((Vec3::splat(f32::MAX), Vec3::splat(f32::MIN)), |(lo, hi), p| (lo.min(*p), hi.max(*p)))
}

/// The creature lattice's degrees: 3×3×11 control points.
pub const CREATURE_DEGREE: [usize; 3] = [2, 2, 10];

/// Moves a rest 3×3×11 lattice as thesis 4.1.2 describes: slice `k` is scaled by
/// `(sx[k], sy[k])` about the lattice's centre line, and its `z` is the previous slice's `z`
/// plus `dz[k-1]` times the rest spacing, so slices never cross while every `dz > 0`.
///
/// # Panics
/// If the lattice is not 3×3×11 along `x`, `y`, `z`, or a slice array has the wrong length.
pub fn shape_slices(lattice: &mut Lattice, sx: &[f32], sy: &[f32], dz: &[f32]) {
    let [l, m, n] = lattice.degree;
    assert_eq!([l, m, n], CREATURE_DEGREE);
    assert!(sx.len() == n + 1 && sy.len() == n + 1 && dz.len() == n);
    let centre = lattice.origin + 0.5 * (lattice.axes[0] + lattice.axes[1]);
    let spacing = lattice.axes[2].z / n as f32;
    let mut z = lattice.origin.z;
    for k in 0..=n {
        if k > 0 {
            z += spacing * dz[k - 1];
        }
        for j in 0..=m {
            for i in 0..=l {
                let p = lattice.point_mut(i, j, k);
                p.x = centre.x + (p.x - centre.x) * sx[k];
                p.y = centre.y + (p.y - centre.y) * sy[k];
                p.z = z;
            }
        }
    }
}

/// Slice `z` positions of a lattice, `k = 0..=n`.
#[must_use]
pub fn slice_z(lattice: &Lattice) -> Vec<f32> {
    (0..=lattice.degree[2]).map(|k| lattice.point(0, 0, k).z).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::body::base::BaseBody;

    #[test]
    fn bernstein_partition_of_unity() {
        let mut b = [0.0; MAX_DEGREE + 1];
        for n in [1, 2, 10] {
            for x in [0.0, 0.13, 0.5, 0.99, 1.0] {
                bernstein(n, x, &mut b);
                let s: f32 = b[..=n].iter().sum();
                assert!((s - 1.0).abs() < 1e-6, "n {n} x {x}: {s}");
                assert!(b[..=n].iter().all(|v| *v >= 0.0));
            }
        }
        bernstein(10, 0.0, &mut b);
        assert_eq!(b[0], 1.0);
        bernstein(10, 1.0, &mut b);
        assert_eq!(b[10], 1.0);
    }

    #[test]
    fn rest_lattice_reproduces_its_input() {
        for body in BaseBody::ALL {
            let p = body.positions();
            let lat = Lattice::around(&p, CREATURE_DEGREE);
            for v in &p {
                let d = lat.deform(*v);
                assert!((d - *v).length() < 1e-5, "{}: {v} -> {d}", body.name());
            }
        }
        // A skewed, non-axis-aligned lattice too.
        let lat = Lattice::new(
            Vec3::new(-1.0, -2.0, 0.5),
            [Vec3::new(2.0, 0.3, 0.0), Vec3::new(0.1, 3.0, 0.2), Vec3::new(0.0, -0.4, 4.0)],
            [3, 2, 5],
        );
        for v in [Vec3::new(0.0, 0.0, 2.0), Vec3::new(0.7, -0.5, 1.1), Vec3::new(-0.3, 0.9, 3.9)] {
            assert!((lat.deform(v) - v).length() < 1e-5);
        }
    }

    #[test]
    fn local_coordinates_invert_the_parametrisation() {
        let lat = Lattice::new(Vec3::ONE, [Vec3::new(2.0, 0.5, 0.0), Vec3::Y, Vec3::new(0.0, 0.3, 3.0)], [2, 2, 10]);
        let stu = Vec3::new(0.25, 0.5, 0.75);
        let p = lat.origin + lat.axes[0] * stu.x + lat.axes[1] * stu.y + lat.axes[2] * stu.z;
        assert!((lat.local(p) - stu).length() < 1e-5);
    }

    #[test]
    fn slice_z_never_inverts() {
        let p = BaseBody::Hound.positions();
        for dz0 in [0.3f32, 0.5, 1.0, 2.0] {
            let mut lat = Lattice::around(&p, CREATURE_DEGREE);
            let dz: Vec<f32> = (0..10).map(|i| dz0 + 0.1 * (i % 3) as f32).collect();
            shape_slices(&mut lat, &[1.0; 11], &[1.0; 11], &dz);
            let z = slice_z(&lat);
            assert!(z.windows(2).all(|w| w[1] > w[0]), "{z:?}");
            // The deformed body keeps its ring order along z.
            let d: Vec<Vec3> = p.iter().map(|v| lat.deform(*v)).collect();
            for r in 1..crate::body::base::RINGS {
                let a = d[1 + (r - 1) * crate::body::base::SEGMENTS].z;
                let b = d[1 + r * crate::body::base::SEGMENTS].z;
                assert!(b > a);
            }
        }
    }

    #[test]
    fn slice_scale_widens_the_body() {
        let p = BaseBody::Serpent.positions();
        let mut lat = Lattice::around(&p, CREATURE_DEGREE);
        shape_slices(&mut lat, &[1.5; 11], &[0.5; 11], &[1.0; 10]);
        let (lo0, hi0) = bounds(&p);
        let d: Vec<Vec3> = p.iter().map(|v| lat.deform(*v)).collect();
        let (lo1, hi1) = bounds(&d);
        assert!(((hi1.x - lo1.x) / (hi0.x - lo0.x) - 1.5).abs() < 1e-3);
        assert!(((hi1.y - lo1.y) / (hi0.y - lo0.y) - 0.5).abs() < 1e-3);
    }

    #[test]
    fn deforming_all_at_once_gives_each_point_s_deform_to_the_bit() {
        for body in BaseBody::ALL {
            let p = body.positions();
            let mut lat = Lattice::around(&p, CREATURE_DEGREE);
            let sx: Vec<f32> = (0..11).map(|k| 0.6 + 0.09 * k as f32).collect();
            let sy: Vec<f32> = (0..11).map(|k| 1.4 - 0.07 * k as f32).collect();
            let dz: Vec<f32> = (0..10).map(|k| 0.7 + 0.05 * (k % 4) as f32).collect();
            shape_slices(&mut lat, &sx, &sy, &dz);
            let one_by_one: Vec<Vec3> = p.iter().map(|v| lat.deform(*v)).collect();
            let mut all = p.clone();
            lat.deform_all(&mut all);
            assert!(
                one_by_one
                    .iter()
                    .zip(&all)
                    .all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits))
            );
            assert!(one_by_one.iter().zip(&p).any(|(a, b)| a != b), "the lattice moved nothing");
        }
        // Another degree takes the general path.
        let p = BaseBody::Hound.positions();
        let mut lat = Lattice::around(&p, [3, 1, 4]);
        for (k, q) in lat.points.iter_mut().enumerate() {
            *q += Vec3::new(0.01 * (k % 5) as f32, -0.02 * (k % 3) as f32, 0.015 * (k % 7) as f32);
        }
        let one_by_one: Vec<Vec3> = p.iter().map(|v| lat.deform(*v)).collect();
        let mut all = p.clone();
        lat.deform_all(&mut all);
        assert!(
            one_by_one.iter().zip(&all).all(|(a, b)| a.to_array().map(f32::to_bits) == b.to_array().map(f32::to_bits))
        );
    }
}
