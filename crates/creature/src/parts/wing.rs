//! Wings: rigid buzzing insect wings (butterfly-like, fly-like) on a top socket, and
//! four-boned flapping bird wings on the side sockets.

use glam::{Affine3A, Vec2, Vec3};

use super::{PartMesh, along_chain, rigid};
use crate::limb_genes::WingStyle;
use crate::rig::Skeleton;
use crate::rig::autorig::Side;
use crate::rig::skeleton::{Digits, joined};

/// Bones of a flapping wing.
pub const BIRD_BONES: usize = 4;

/// Outline in (span, chord) units; chord runs towards the tail. With its fan hub.
fn outline(style: WingStyle) -> (Vec<Vec2>, Vec2) {
    let p = |u: f32, v: f32| Vec2::new(u, v);
    match style {
        WingStyle::Butterfly => (
            vec![
                p(0.0, -0.12),
                p(0.3, -0.45),
                p(0.7, -0.6),
                p(1.0, -0.4),
                p(0.95, -0.05),
                p(0.7, 0.15),
                p(0.8, 0.5),
                p(0.55, 0.8),
                p(0.25, 0.6),
                p(0.0, 0.25),
            ],
            p(0.35, 0.05),
        ),
        WingStyle::Fly => {
            // An ellipse swept back along the span.
            let pts = (0..10)
                .map(|i| {
                    let a = std::f32::consts::TAU * i as f32 / 10.0;
                    let u = 0.5 - 0.5 * a.cos();
                    p(u, 0.16 * a.sin() + 0.35 * u)
                })
                .collect();
            (pts, p(0.5, 0.17))
        }
        WingStyle::Bird => (
            vec![
                p(0.0, -0.15),
                p(0.35, -0.2),
                p(0.7, -0.12),
                p(1.0, 0.05),
                p(0.92, 0.3),
                p(0.78, 0.42),
                p(0.62, 0.55),
                p(0.45, 0.62),
                p(0.25, 0.7),
                p(0.0, 0.6),
            ],
            p(0.3, 0.2),
        ),
    }
}

/// One wing at rest: its joints and geometry.
#[derive(Clone, Debug, PartialEq)]
pub struct WingSpec {
    /// Joint names are `{prefix}_{NN}_{side}`.
    pub prefix: String,
    /// Style.
    pub style: WingStyle,
    /// Side: the wing spans towards it.
    pub side: Side,
    /// Spine joint it hangs from.
    pub parent: usize,
    /// Root, on its socket.
    pub root: Vec3,
    /// Span (root to tip), chord and thickness, in metres of body space.
    pub span: f32,
    /// Chord (front to back).
    pub chord: f32,
    /// Thickness.
    pub thickness: f32,
    /// How far the span rises from the horizontal, radians ([`DIHEDRAL`] unless the body
    /// is in the way).
    pub dihedral: f32,
}

/// A wing's rest dihedral, radians (12°).
pub const DIHEDRAL: f32 = 12.0 * std::f32::consts::PI / 180.0;

/// Adds a wing's joints and geometry; returns its joints, root first.
pub fn build(spec: &WingSpec, skeleton: &mut Skeleton, model: &mut Vec<Affine3A>, mesh: &mut PartMesh) -> Vec<usize> {
    let sx = if spec.side == Side::Right { -1.0 } else { 1.0 };
    // Span out to the side, raised by the dihedral; chord towards the tail.
    let dihedral = spec.dihedral;
    let u = Vec3::new(sx * dihedral.cos(), dihedral.sin(), 0.0) * spec.span;
    let v = Vec3::NEG_Z * spec.chord;
    let bones = if spec.style.buzzing() { 1 } else { BIRD_BONES };
    let suffix = spec.side.suffix();
    let mut chain = Vec::with_capacity(bones);
    let mut parent = spec.parent;
    for b in 0..bones {
        let at = spec.root + u * (b as f32 / bones as f32);
        let j =
            skeleton.push_at(model, joined(&[&spec.prefix, "_", Digits::new(b, 2).as_str(), "_", suffix]), parent, at);
        chain.push(j);
        parent = j;
    }
    let (points, hub) = outline(spec.style);
    let outline = super::Outline { points, hub };
    if spec.style.buzzing() {
        mesh.slab(spec.root, u, v, &outline, spec.thickness, |_| rigid(chain[0]));
    } else {
        mesh.slab(spec.root, u, v, &outline, spec.thickness, |q| along_chain(&chain, q.x));
    }
    chain
}
