//! Bending: a point moved by the skin's bone matrices.

use glam::{Affine3A, Vec3};

use crate::rig::skin::INFLUENCES;

pub(super) fn blend_point(mats: &[Affine3A], j: &[u16; INFLUENCES], w: &[f32; INFLUENCES], v: Vec3) -> Vec3 {
    let mut out = Vec3::ZERO;
    for k in 0..INFLUENCES {
        if w[k] > 0.0 {
            out += w[k] * mats[j[k] as usize].transform_point3(v);
        }
    }
    out
}
