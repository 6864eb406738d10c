//! Stage 5, paint: takes the finished assembly (body, head, limbs, accessories) and the
//! straight body; subdivides the body (part 0) so that patterns show and gives every face's
//! colour, from the straight body's pattern (it moves with the skin) and each part's kind.
//! [`crate::paint`] holds the patterns; the assembly's own paint (eyes, horns, claws ...)
//! wins over them.

use glam::Vec3;

use crate::assemble::Assembly;
use crate::body::ffd;
use crate::creature::{LimbKind, Part, PartKind};
use crate::genome::Genome;

/// 4× the body's triangles, so that patterns show, then the colour of every face of `asm`;
/// `straight` is the body's vertices before bending.
pub(super) fn faces(asm: &mut Assembly, g: &Genome, straight: &[Vec3]) -> Vec<[f32; 3]> {
    let straight_body = refine_body(asm, straight);
    colour_faces(g, &straight_body, &asm.positions, &asm.triangles, &asm.parts, &asm.paint)
}

/// Replaces the body (part 0) with its midpoint subdivision, moving the other parts' indices
/// along; returns the subdivided straight body.
fn refine_body(asm: &mut Assembly, straight: &[Vec3]) -> Vec<Vec3> {
    let body = asm.parts[0].clone();
    let (nv, nt) = (body.vertices.end, body.triangles.end);
    let fine = crate::paint::subdivide(&crate::paint::Fine {
        positions: asm.positions[..nv].to_vec(),
        straight: straight.to_vec(),
        triangles: asm.triangles[..nt].to_vec(),
        joints: asm.joints[..nv].to_vec(),
        weights: asm.weights[..nv].to_vec(),
    });
    let dv = fine.positions.len() - nv;
    let dt = fine.triangles.len() - nt;
    let shift = dv as u32;
    asm.positions.splice(..nv, fine.positions);
    asm.joints.splice(..nv, fine.joints);
    asm.weights.splice(..nv, fine.weights);
    let rest: Vec<[u32; 3]> = asm.triangles[nt..].iter().map(|t| t.map(|i| i + shift)).collect();
    asm.triangles = fine.triangles;
    asm.triangles.extend(rest);
    asm.paint.splice(..nt, std::iter::repeat_n(None, nt + dt));
    for (k, part) in asm.parts.iter_mut().enumerate() {
        if k == 0 {
            part.vertices = 0..nv + dv;
            part.triangles = 0..nt + dt;
        } else {
            part.vertices = part.vertices.start + dv..part.vertices.end + dv;
            part.triangles = part.triangles.start + dt..part.triangles.end + dt;
        }
    }
    fine.straight
}

pub(super) fn lerp3(a: [f32; 3], b: [f32; 3], t: f32) -> [f32; 3] {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t)
}

/// Flat colours: belly colour underneath shading into the back colour, accent stripes across
/// the back, a little per-face variation for the faceted look. The head shades the same way,
/// tinted towards the accent; legs and arms are a darker back colour, wings a pale accent,
/// fins the accent.
fn colour_faces(
    g: &Genome,
    straight: &[Vec3],
    bent: &[Vec3],
    tris: &[[u32; 3]],
    parts: &[Part],
    paint: &[Option<[f32; 3]>],
) -> Vec<[f32; 3]> {
    let pal = g.palette;
    let centroid = |p: &[Vec3], t: &[u32; 3]| (p[t[0] as usize] + p[t[1] as usize] + p[t[2] as usize]) / 3.0;
    let mut out = vec![[0.0; 3]; tris.len()];
    let mut cells = crate::paint::NoiseCells::default();
    for part in parts {
        let (lo, hi) = if part.kind == PartKind::Body {
            ffd::bounds(&straight[part.vertices.clone()])
        } else {
            ffd::bounds(&bent[part.vertices.clone()])
        };
        let size = (hi - lo).max(Vec3::splat(1e-6));
        // The body's mottling, four faces at a time, at the centroids of the faces the
        // pattern paints (each kept for its face's colour).
        let (mut at, mut mottles) = (Vec::new(), Vec::new());
        if part.kind == PartKind::Body && g.paint.mottle > 0.0 {
            at = part.triangles.clone().filter(|&i| paint[i].is_none()).map(|i| centroid(straight, &tris[i])).collect();
            mottles = crate::paint::mottles(&mut cells, &g.paint, &at, size.z);
        }
        let (mut at, mut mottles) = (at.into_iter(), mottles.into_iter());
        for i in part.triangles.clone() {
            let t = &tris[i];
            let c = if let Some(c) = paint[i] {
                c
            } else {
                match part.kind {
                    PartKind::Body => {
                        let cs = at.next().unwrap_or_else(|| centroid(straight, t));
                        let rel = ((cs - lo) / size).clamp(Vec3::ZERO, Vec3::ONE);
                        let mottle = mottles.next();
                        crate::paint::body_colour_with(&g.paint, &pal, g.stripes, rel, cs, size.z, mottle)
                    }
                    PartKind::Head => {
                        let up = ((centroid(bent, t).y - lo.y) / size.y).clamp(0.0, 1.0);
                        lerp3(lerp3(pal.belly, pal.back, smoothstep(0.15, 0.55, up)), pal.accent, 0.15)
                    }
                    PartKind::Limb(LimbKind::Leg | LimbKind::Arm | LimbKind::HangingLeg) => {
                        let up = ((centroid(bent, t).y - lo.y) / size.y).clamp(0.0, 1.0);
                        pal.back.map(|x| x * (0.55 + 0.25 * up))
                    }
                    PartKind::Limb(LimbKind::Wing) => lerp3(pal.accent, pal.belly, 0.45),
                    _ => lerp3(pal.accent, pal.back, 0.25),
                }
            };
            // A deterministic hash of the face index gives ±4% shade.
            let h = ((i as u32).wrapping_mul(2_654_435_761) >> 16) as f32 / 65_536.0;
            let shade = 0.96 + 0.08 * h;
            out[i] = c.map(|x| (x * shade).clamp(0.0, 1.0));
        }
    }
    out
}

fn smoothstep(a: f32, b: f32, x: f32) -> f32 {
    let t = ((x - a) / (b - a)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}
