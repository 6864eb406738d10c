//! Fins of swimmers: dorsal, pectoral and tail, two styles each. Bones run from the root on
//! the body to the far tip; fins have more, smaller bones than wings.

use glam::{Affine3A, Vec2, Vec3};

use super::{Outline, PartMesh, along_chain};
use crate::rig::Skeleton;

/// Bones of a dorsal or pectoral fin.
pub const FIN_BONES: usize = 3;
/// Bones of a tail fin.
pub const TAIL_FIN_BONES: usize = 4;

fn p(u: f32, v: f32) -> Vec2 {
    Vec2::new(u, v)
}

/// Dorsal: a tall swept triangle (`shark`) or a long low sail.
#[must_use]
pub fn dorsal(shark: bool) -> Outline {
    if shark {
        Outline {
            points: vec![p(-0.15, -0.5), p(0.5, -0.05), p(1.0, 0.55), p(0.85, 0.62), p(0.4, 0.45), p(-0.15, 0.5)],
            hub: p(0.2, 0.1),
        }
    } else {
        Outline {
            points: vec![
                p(-0.15, -0.5),
                p(0.5, -0.45),
                p(0.9, -0.2),
                p(1.0, 0.1),
                p(0.8, 0.4),
                p(0.4, 0.55),
                p(-0.15, 0.5),
            ],
            hub: p(0.3, 0.0),
        }
    }
}

/// Pectoral: a narrow swept blade or a broad rounded paddle.
#[must_use]
pub fn pectoral(blade: bool) -> Outline {
    if blade {
        Outline {
            points: vec![p(-0.1, -0.3), p(0.6, 0.1), p(1.0, 0.55), p(0.9, 0.7), p(0.4, 0.55), p(-0.1, 0.35)],
            hub: p(0.3, 0.2),
        }
    } else {
        Outline {
            points: vec![
                p(-0.1, -0.35),
                p(0.5, -0.45),
                p(0.9, -0.2),
                p(1.0, 0.15),
                p(0.8, 0.45),
                p(0.4, 0.5),
                p(-0.1, 0.35),
            ],
            hub: p(0.35, 0.0),
        }
    }
}

/// Tail fin: two lobes (`forked`) or a rounded fan; span runs back from the tail tip, chord up.
#[must_use]
pub fn tail(forked: bool) -> Outline {
    if forked {
        Outline {
            points: vec![
                p(-0.1, 0.15),
                p(0.55, 0.5),
                p(1.0, 0.95),
                p(0.78, 0.35),
                p(0.6, 0.0),
                p(0.78, -0.35),
                p(1.0, -0.95),
                p(0.55, -0.5),
                p(-0.1, -0.15),
            ],
            hub: p(0.2, 0.0),
        }
    } else {
        Outline {
            points: vec![
                p(-0.1, 0.15),
                p(0.5, 0.45),
                p(0.9, 0.55),
                p(1.0, 0.0),
                p(0.9, -0.55),
                p(0.5, -0.45),
                p(-0.1, -0.15),
            ],
            hub: p(0.3, 0.0),
        }
    }
}

/// One fin at rest.
#[derive(Clone, Debug, PartialEq)]
pub struct FinSpec {
    /// Joint names are `{prefix}_{NN}{suffix}`, e.g. `fin_dorsal0_01` or `fin_pectoral0_00_L`.
    pub prefix: String,
    /// Name suffix after the bone number: `""`, `"_L"` or `"_R"`.
    pub suffix: String,
    /// Spine joint it hangs from.
    pub parent: usize,
    /// Root, on the body.
    pub root: Vec3,
    /// Span direction times span length (root to tip).
    pub span: Vec3,
    /// Chord direction times chord length.
    pub chord: Vec3,
    /// Thickness.
    pub thickness: f32,
    /// Shape.
    pub outline: Outline,
    /// Number of bones.
    pub bones: usize,
}

/// Adds a fin's joints and geometry; returns its joints, root first.
pub fn build(spec: &FinSpec, skeleton: &mut Skeleton, model: &mut Vec<Affine3A>, mesh: &mut PartMesh) -> Vec<usize> {
    let mut chain = Vec::with_capacity(spec.bones);
    let mut parent = spec.parent;
    for b in 0..spec.bones {
        let at = spec.root + spec.span * (b as f32 / spec.bones as f32);
        let j = skeleton.push_at(model, format!("{}_{b:02}{}", spec.prefix, spec.suffix), parent, at);
        chain.push(j);
        parent = j;
    }
    mesh.slab(spec.root, spec.span, spec.chord, &spec.outline, spec.thickness, |q| along_chain(&chain, q.x));
    chain
}
