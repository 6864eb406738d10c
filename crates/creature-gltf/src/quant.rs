//! Float to integer conversions for [`crate::Encoding::Compact`] and
//! [`crate::Encoding::Quantized`], by the equations of `KHR_mesh_quantization` (normalized
//! signed values decode as `max(c / 127, -1)` or `max(c / 32767, -1)`, unsigned ones as
//! `c / 255`).

use glam::{Mat4, Quat, Vec3};

/// The angle between two rotations, radians: `2 atan2(|v|, |w|)` of the rotation between
/// them, accurate near zero (`Quat::angle_between` takes the `acos` of a dot product, which
/// in `f32` cannot tell apart rotations less than about 0.04° apart).
pub(crate) fn angle(a: Quat, b: Quat) -> f32 {
    let d = a.inverse() * b;
    2.0 * d.xyz().length().atan2(d.w.abs())
}

/// Largest magnitude of a signed 16-bit code (−32767 keeps the range symmetric).
const I16_MAX: f32 = 32767.0;

/// A unit quaternion as four normalized `i16`: of the codes within one step of the rounded
/// one (81 of them), the one whose rotation is nearest `q`.
pub(crate) fn quat_snorm16(q: Quat) -> [i16; 4] {
    let q = q.normalize().to_array().map(f64::from);
    let base = q.map(|x| (x.clamp(-1.0, 1.0) * 32767.0).round());
    // 1 − |cos(half angle)|: smaller is nearer.
    let miss = |c: [f64; 4]| {
        let len = c.iter().map(|x| x * x).sum::<f64>().sqrt();
        1.0 - (c.iter().zip(&q).map(|(a, b)| a * b).sum::<f64>() / len).abs()
    };
    let mut best = (base, miss(base));
    for d in 0..81 {
        let step = [d % 3, d / 3 % 3, d / 9 % 3, d / 27].map(|k| k as f64 - 1.0);
        let c: [f64; 4] = std::array::from_fn(|i| (base[i] + step[i]).clamp(-32767.0, 32767.0));
        let m = miss(c);
        if m < best.1 {
            best = (c, m);
        }
    }
    best.0.map(|x| x as i16)
}

/// What a reader makes of a code from [`quat_snorm16`].
pub(crate) fn quat_from_snorm16(c: [i16; 4]) -> Quat {
    Quat::from_array(c.map(|x| (f32::from(x) / I16_MAX).max(-1.0))).normalize()
}

/// `x` in `[0, 1]` as a normalized `u8`.
pub(crate) fn unorm8(x: f32) -> u8 {
    (x.clamp(0.0, 1.0) * 255.0).round() as u8
}

/// A unit normal as three normalized `i8`: of the codes around the rounded one, the one
/// whose direction is nearest `n`, among those within 0.5% of unit length (what a validator
/// takes for a unit vector) where there are any.
pub(crate) fn normal_snorm8(n: Vec3) -> [i8; 3] {
    let base = (n.clamp(Vec3::splat(-1.0), Vec3::splat(1.0)) * 127.0).round();
    let mut best: Option<([i8; 3], bool, f32)> = None;
    for dx in -1..=1 {
        for dy in -1..=1 {
            for dz in -1..=1 {
                let c =
                    (base + Vec3::new(dx as f32, dy as f32, dz as f32)).clamp(Vec3::splat(-127.0), Vec3::splat(127.0));
                let len = c.length() / 127.0;
                if len == 0.0 {
                    continue;
                }
                let unit = (len - 1.0).abs() <= 0.005;
                let dot = c.dot(n) / (127.0 * len);
                let better = match best {
                    None => true,
                    Some((_, u, d)) => (unit && !u) || (unit == u && dot > d),
                };
                if better {
                    best = Some(([c.x as i8, c.y as i8, c.z as i8], unit, dot));
                }
            }
        }
    }
    best.map_or([0, 127, 0], |b| b.0)
}

/// Skin weights as four normalized `u16` that sum to exactly 65535: each rounded down, the
/// remainder given to the largest fractions (ties to the first slot). (Eight bits plainly
/// rounded are not enough: a bending swimmer's vertices, weighted over four bones, move up to
/// a millimetre from where float weights put them; [`weights_unorm8_for`] chooses 8-bit codes
/// for the poses instead.)
pub(crate) fn weights_unorm16(w: [f32; 4]) -> [u16; 4] {
    weights_unorm(w, 65535).map(|x| x as u16)
}

/// Skin weights as four normalized `u8` that sum to exactly 255, rounded as
/// [`weights_unorm16`] rounds.
pub(crate) fn weights_unorm8(w: [f32; 4]) -> [u8; 4] {
    weights_unorm(w, 255).map(|x| x as u8)
}

/// A vertex that plain rounding of its 8-bit weights leaves within this distance (metres) of
/// where the float weights put it, in every pose, keeps the rounded codes.
const GOOD_ENOUGH_M: f32 = 1e-4;

/// Skin weights as four normalized `u8` summing to 255, chosen for the poses the mesh will be
/// drawn in: the rounded codes where they stray less than [`GOOD_ENOUGH_M`], else of the
/// codes within a step and a half of each used slot's `w × 255` (unused slots stay 0), the one
/// whose skinned position strays least, at worst over `poses`, from where the float weights
/// put it. `skinned[pose][slot]` is the vertex moved by that slot's
/// joint alone. (Plain rounding leaves a swimmer's vertex weighted over bones that bend far
/// apart up to a millimetre off; the choice takes that below half of one.)
/// Also returns how far, at worst over `poses`, the chosen codes put the vertex, metres.
pub(crate) fn weights_unorm8_for(w: [f32; 4], skinned: &[[Vec3; 4]]) -> ([u8; 4], f32) {
    let round = weights_unorm8(w);
    let total: f32 = w.iter().map(|x| x.max(0.0)).sum();
    if total.is_nan() || total <= 0.0 || skinned.is_empty() {
        return (round, 0.0);
    }
    let exact = w.map(|x| x.max(0.0) / total * 255.0);
    let err = |c: [i32; 4]| {
        skinned
            .iter()
            .map(|q| (0..4).map(|i| (c[i] as f32 - exact[i]) / 255.0 * q[i]).sum::<Vec3>().length_squared())
            .fold(0.0f32, f32::max)
    };
    let options = |i: usize| -> Vec<i32> {
        if exact[i] <= 0.0 {
            return vec![0];
        }
        let f = exact[i].floor() as i32;
        (f - 1..=f + 2).filter(|&x| (0..=255).contains(&x) && (x as f32 - exact[i]).abs() < 1.5).collect()
    };
    let mut best = (round.map(i32::from), err(round.map(i32::from)));
    if best.1 <= GOOD_ENOUGH_M * GOOD_ENOUGH_M {
        return (round, best.1.sqrt());
    }
    let [o0, o1, o2, o3] = [0, 1, 2, 3].map(options);
    for &a in &o0 {
        for &b in &o1 {
            for &c in &o2 {
                let d = 255 - a - b - c;
                if !o3.contains(&d) {
                    continue;
                }
                let cand = [a, b, c, d];
                let e = err(cand);
                if e < best.1 {
                    best = (cand, e);
                }
            }
        }
    }
    (best.0.map(|x| x as u8), best.1.sqrt())
}

/// Skin weights as four integers that sum to exactly `full`: each rounded down, the
/// remainder given to the largest fractions (ties to the first slot).
fn weights_unorm(w: [f32; 4], full: u32) -> [u32; 4] {
    let w = w.map(|x| if x.is_finite() { f64::from(x.max(0.0)) } else { 0.0 });
    let total: f64 = w.iter().sum();
    if total <= 0.0 {
        return [full, 0, 0, 0];
    }
    let scaled = w.map(|x| x / total * f64::from(full));
    let mut out = scaled.map(|x| (x.floor() as u32).min(full));
    let mut left = full.saturating_sub(out.iter().sum::<u32>());
    let mut order = [0usize, 1, 2, 3];
    order.sort_by(|&a, &b| (scaled[b] - scaled[b].floor()).total_cmp(&(scaled[a] - scaled[a].floor())).then(a.cmp(&b)));
    for &i in order.iter().cycle() {
        if left == 0 {
            break;
        }
        if out[i] < full {
            out[i] += 1;
            left -= 1;
        }
    }
    out
}

/// Positions as normalized `u16` codes on a uniform grid over the cube around the box
/// `lo..hi` (uniform, so that normals keep their direction), and the transform that takes a
/// decoded code (`c / 65535`, in `[0, 1]`) back to model space: an offset and a scale of the
/// box's largest extent. (Integer codes with a scale of one grid step would do as well on
/// paper, but Blender 3.4 imports inverse bind matrices that scale by 30,000 with centimetres
/// of error; unsigned normalized codes also decode alike everywhere, which signed ones do not
/// on WebGL 1.)
pub(crate) fn positions(points: impl Iterator<Item = Vec3>, lo: Vec3, hi: Vec3) -> (Vec<[u16; 3]>, Mat4) {
    let extent = (hi - lo).max_element().max(1e-6);
    let origin = 0.5 * (lo + hi) - Vec3::splat(0.5 * extent);
    let codes = points
        .map(|p| {
            ((p - origin) / extent * 65535.0)
                .round()
                .clamp(Vec3::ZERO, Vec3::splat(65535.0))
                .to_array()
                .map(|x| x as u16)
        })
        .collect();
    (codes, Mat4::from_translation(origin) * Mat4::from_scale(Vec3::splat(extent)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_codes_come_back_within_three_thousandths_of_a_degree() {
        let mut worst = 0.0f32;
        for i in 0..5000 {
            let t = i as f32 * 0.618_034;
            let q = Quat::from_euler(glam::EulerRot::YXZ, t * 3.1, (t * 1.3).sin(), (t * 0.7).cos() * 2.0);
            let back = quat_from_snorm16(quat_snorm16(q));
            let d = back.inverse() * q;
            worst = worst.max(2.0 * d.xyz().length().atan2(d.w.abs()));
        }
        assert!(worst.to_degrees() < 0.003, "worst {}°", worst.to_degrees());
    }

    #[test]
    fn weights_sum_to_one_exactly_and_stay_within_a_code() {
        for w in
            [[1.0, 0.0, 0.0, 0.0], [0.5, 0.5, 0.0, 0.0], [0.333, 0.333, 0.334, 0.0], [0.4, 0.3, 0.2, 0.1], [0.0; 4]]
        {
            let q = weights_unorm16(w);
            assert_eq!(q.iter().map(|&x| u32::from(x)).sum::<u32>(), 65535, "{w:?} → {q:?}");
            for i in 0..4 {
                assert!(
                    (f32::from(q[i]) / 65535.0 - w[i]).abs() <= 1.0 / 65535.0 + 1e-6 || w == [0.0; 4],
                    "{w:?} → {q:?}"
                );
            }
        }
    }

    #[test]
    fn byte_weights_sum_to_255_and_stray_no_further_than_plain_rounding() {
        // Three bones pulling a vertex far apart in two poses.
        let poses = [
            [Vec3::new(0.0, 0.0, 0.0), Vec3::new(0.4, 0.0, 0.0), Vec3::new(0.0, 0.5, 0.0), Vec3::ZERO],
            [Vec3::new(0.0, 0.0, 0.0), Vec3::new(-0.3, 0.2, 0.0), Vec3::new(0.1, -0.4, 0.3), Vec3::ZERO],
        ];
        let stray = |w: [f32; 4], c: [u8; 4]| {
            poses
                .iter()
                .map(|q| (0..4).map(|i| (f32::from(c[i]) / 255.0 - w[i]) * q[i]).sum::<Vec3>().length())
                .fold(0.0f32, f32::max)
        };
        let mut better = 0;
        for k in 0..200 {
            let t = k as f32 * 0.618_034;
            let a = 0.2 + 0.5 * (t * 3.7).sin().abs();
            let b = (1.0 - a) * (0.3 + 0.6 * (t * 1.9).cos().abs());
            let w = [a, b, 1.0 - a - b, 0.0];
            let plain = weights_unorm8(w);
            let (chosen, off) = weights_unorm8_for(w, &poses);
            assert!((off - stray(w, chosen)).abs() < 1e-6, "{w:?}: reports {off}, strays {}", stray(w, chosen));
            assert_eq!(chosen.iter().map(|&x| u32::from(x)).sum::<u32>(), 255, "{w:?} → {chosen:?}");
            assert_eq!(chosen[3], 0, "an unused slot stays unused");
            assert!(stray(w, chosen) <= stray(w, plain) + 1e-7, "{w:?}: {chosen:?} vs {plain:?}");
            better += usize::from(stray(w, chosen) < 0.9 * stray(w, plain));
        }
        assert!(better > 20, "the choice beats rounding in only {better} of 200");
        // No poses: plain rounding.
        assert_eq!(weights_unorm8_for([0.5, 0.25, 0.25, 0.0], &[]).0, weights_unorm8([0.5, 0.25, 0.25, 0.0]));
    }

    #[test]
    fn normals_decode_near_their_direction_and_unit_length() {
        let mut worst = 0.0f32;
        for i in 0..2000 {
            let t = i as f32 * 0.618_034;
            let n = Vec3::new((t * 7.1).sin(), (t * 3.3).cos(), (t * 1.7).sin() * 0.5).normalize();
            let c = normal_snorm8(n);
            let d = Vec3::new(f32::from(c[0]), f32::from(c[1]), f32::from(c[2])) / 127.0;
            assert!((d.length() - 1.0).abs() <= 0.005, "{n} → {c:?}");
            worst = worst.max(d.normalize().angle_between(n).to_degrees());
        }
        assert!(worst < 1.0, "worst normal error {worst}°");
    }

    #[test]
    fn position_codes_come_back_within_half_a_step() {
        let pts = [Vec3::new(-0.4, 0.0, -1.2), Vec3::new(0.3, 0.9, 1.1), Vec3::new(0.01, 0.5, 0.0)];
        let (codes, back) = positions(pts.iter().copied(), Vec3::new(-0.4, 0.0, -1.2), Vec3::new(0.3, 0.9, 1.1));
        let step = 2.3 / 65535.0;
        for (p, c) in pts.iter().zip(&codes) {
            let q = back.transform_point3(Vec3::new(f32::from(c[0]), f32::from(c[1]), f32::from(c[2])) / 65535.0);
            assert!(q.distance(*p) <= 0.87 * step + 1e-6, "{p} → {q}");
        }
    }
}
