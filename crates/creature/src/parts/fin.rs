//! Fins of swimmers: dorsal and pectoral, two styles each, and the tail in five. Bones run from the root on
//! the body to the far tip; fins have more, smaller bones than wings.

use glam::{Affine3A, Vec2, Vec3};

use super::{Outline, PartMesh, along_chain};
use crate::limb_genes::TailStyle;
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

/// Tail fin of a style; span runs back from the tail tip, chord up (`v` in `[-1, 1]` of the
/// chord each way).
#[must_use]
pub fn tail(style: TailStyle) -> Outline {
    let (points, hub) = match style {
        TailStyle::Forked => (
            vec![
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
            p(0.2, 0.0),
        ),
        TailStyle::Fan => (
            vec![p(-0.1, 0.15), p(0.5, 0.45), p(0.9, 0.55), p(1.0, 0.0), p(0.9, -0.55), p(0.5, -0.45), p(-0.1, -0.15)],
            p(0.3, 0.0),
        ),
        // Thin horns swept back from a narrow stalk.
        TailStyle::Lunate => (
            vec![
                p(-0.1, 0.12),
                p(0.45, 0.45),
                p(0.85, 0.95),
                p(1.0, 1.0),
                p(0.72, 0.45),
                p(0.52, 0.0),
                p(0.72, -0.45),
                p(1.0, -1.0),
                p(0.85, -0.95),
                p(0.45, -0.45),
                p(-0.1, -0.12),
            ],
            p(0.2, 0.0),
        ),
        TailStyle::Truncate => (
            vec![p(-0.1, 0.15), p(0.45, 0.45), p(1.0, 0.6), p(0.95, 0.0), p(1.0, -0.6), p(0.45, -0.45), p(-0.1, -0.15)],
            p(0.3, 0.0),
        ),
        // A long spearhead that narrows the body's line to a point.
        TailStyle::Pointed => (
            vec![
                p(-0.1, 0.22),
                p(0.35, 0.38),
                p(0.75, 0.22),
                p(1.0, 0.0),
                p(0.75, -0.22),
                p(0.35, -0.38),
                p(-0.1, -0.22),
            ],
            p(0.3, 0.0),
        ),
    };
    Outline { points, hub }
}

/// Tail fin `(span, chord)` per body length for a style, before the fin's scale genes.
#[must_use]
pub fn tail_size(style: TailStyle) -> (f32, f32) {
    match style {
        TailStyle::Forked | TailStyle::Fan => (0.26, 0.14),
        TailStyle::Lunate => (0.22, 0.2),
        TailStyle::Truncate => (0.22, 0.15),
        TailStyle::Pointed => (0.34, 0.16),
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
