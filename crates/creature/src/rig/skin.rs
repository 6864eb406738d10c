//! Skin weights: each vertex follows its four nearest bones, weighted by inverse squared
//! distance, normalised to sum to 1 (thesis 4.1.3).

use glam::Vec3;

use crate::geometry::point_segment_distance;

/// Influences per vertex.
pub const INFLUENCES: usize = 4;

/// A bone for skinning: the joint it moves with and the segment it occupies at rest.
#[derive(Clone, Copy, Debug)]
pub struct SkinBone {
    /// Joint index in the skeleton.
    pub joint: usize,
    /// Segment start (the joint end).
    pub start: Vec3,
    /// Segment end (the tip).
    pub end: Vec3,
}

/// Joints and weights of one vertex: the 4 nearest bones, nearest first; unused slots have
/// joint 0 and weight 0. Weights are `1 / (d² + falloff²)`, normalised.
#[must_use]
pub fn weigh(p: Vec3, bones: &[SkinBone], falloff: f32) -> ([u16; INFLUENCES], [f32; INFLUENCES]) {
    let mut best = [(f32::MAX, usize::MAX); INFLUENCES];
    for (i, b) in bones.iter().enumerate() {
        let d = point_segment_distance(p, b.start, b.end);
        if d < best[INFLUENCES - 1].0 {
            let mut k = INFLUENCES - 1;
            while k > 0 && best[k - 1].0 > d {
                best[k] = best[k - 1];
                k -= 1;
            }
            best[k] = (d, i);
        }
    }
    let mut joints = [0u16; INFLUENCES];
    let mut weights = [0f32; INFLUENCES];
    for (slot, (d, i)) in best.iter().enumerate() {
        if *i != usize::MAX {
            joints[slot] = bones[*i].joint as u16;
            weights[slot] = 1.0 / (d * d + falloff * falloff);
        }
    }
    (joints, normalise(weights))
}

/// Scales weights to sum to 1 and puts the rounding residue on the largest weight, so the sum
/// is as close to 1 as `f32` allows.
#[must_use]
pub fn normalise(mut w: [f32; INFLUENCES]) -> [f32; INFLUENCES] {
    let sum: f32 = w.iter().sum();
    for v in &mut w {
        *v /= sum;
    }
    let rest: f32 = w[1..].iter().sum();
    w[0] = 1.0 - rest;
    w
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_bone_dominates_and_weights_sum_to_one() {
        let bones: Vec<SkinBone> = (0..6)
            .map(|i| SkinBone { joint: i + 1, start: Vec3::Z * i as f32, end: Vec3::Z * (i + 1) as f32 })
            .collect();
        let (j, w) = weigh(Vec3::new(0.1, 0.0, 2.5), &bones, 0.05);
        assert_eq!(j[0], 3);
        assert!(w[0] > 0.9);
        assert!(w.iter().all(|v| *v >= 0.0));
        assert!((w.iter().sum::<f32>() - 1.0).abs() < 1e-7);
        assert!(w.windows(2).all(|p| p[0] >= p[1]));
    }

    #[test]
    fn fewer_bones_than_slots_leaves_zero_slots_on_joint_zero() {
        let bones = [SkinBone { joint: 5, start: Vec3::ZERO, end: Vec3::Z }];
        let (j, w) = weigh(Vec3::X, &bones, 0.1);
        assert_eq!(j, [5, 0, 0, 0]);
        assert_eq!(w, [1.0, 0.0, 0.0, 0.0]);
    }
}
