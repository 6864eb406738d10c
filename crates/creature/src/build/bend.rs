//! Stage 3, the bend (thesis 4.1.4): takes the straight body ([`super::body`]) and the head's
//! size ([`super::head::plan`]); bends the neck and the tail through the rig and bakes the
//! bent pose as the rest pose. Gives the assembly the later stages add parts to, holding the
//! bent skeleton and the bent body as part 0, and the sockets as they sit on the bent skin.
//! A standing walker's neck bends up as far as it must to carry the head's centre no lower
//! than its shoulders; a grazing head is a pose for the animator, not the rest shape.

use glam::{Affine3A, Quat, Vec3};

use super::body::{Body, Skin};
use super::head::{self, HEAD_ABOVE};
use super::{MAX_CHAIN_BEND_DEG, NECK_DOWN};
use crate::assemble::Assembly;
use crate::creature::PartKind;
use crate::genome::{Genome, Kind};
use crate::parts::PartMesh;
use crate::rig::autorig::Socket;
use crate::rig::skin::INFLUENCES;

/// Room for a large creature's mesh from the start (the body subdivided, head, limbs and
/// accessories), so that adding parts does not copy the arrays as they grow.
const VERTICES: usize = 4096;

/// Bends the neck and the tail of `body` (the neck of a standing walker up until its head,
/// of size `plan`, clears the shoulders), skins the body to the bent pose and starts the
/// assembly with it and its `skin`; gives the assembly and the sockets on the bent skin.
pub(super) fn neck_and_tail(g: &Genome, body: &Body, skin: Skin, plan: &head::Plan) -> (Assembly, Vec<Socket>) {
    let (kind, rig, n, length) = (g.kind, &body.rig, body.bones, body.length);
    let head_size = &plan.size;
    let mut p = body.positions.clone();
    let mut sockets = body.sockets.clone();
    let mut skeleton = rig.skeleton.clone();
    let per_bone = (2.0 * MAX_CHAIN_BEND_DEG / n as f32).to_radians();
    let straight = &body.straight;
    // A neck bends down no further than [`NECK_DOWN`] of the limit, so that even a grazer's
    // head stays ahead of its front legs.
    let mut neck_bend = g.neck_bend.max(-NECK_DOWN);
    for &j in &rig.neck {
        skeleton.rest[j].rotation = Quat::from_rotation_x(-neck_bend * per_bone);
    }
    if kind == Kind::Walking {
        loop {
            let (frame, shoulder) = head::neck_tip(body, &skeleton);
            if frame.at(head_size.cranium_centre()).y >= shoulder + HEAD_ABOVE * length || neck_bend >= 1.0 {
                break;
            }
            neck_bend = (neck_bend + 0.05).min(1.0);
            for &j in &rig.neck {
                skeleton.rest[j].rotation = Quat::from_rotation_x(-neck_bend * per_bone);
            }
        }
    }
    for &j in &rig.tail {
        skeleton.rest[j].rotation = Quat::from_rotation_x(g.tail_bend * per_bone);
    }
    let bent = skeleton.rest_model();
    let skin_mats: Vec<Affine3A> = bent.iter().zip(straight).map(|(b, s)| *b * s.inverse()).collect();
    for (v, (j, w)) in p.iter_mut().zip(skin.joints.iter().zip(&skin.weights)) {
        *v = blend_point(&skin_mats, j, w, *v);
    }
    // Sockets stay on the skin they sit on, and hang from their bone at that offset.
    for (s, on) in sockets.iter_mut().zip(&body.socket_surface) {
        s.position = on.resolve(&p, &skin.triangles);
        s.offset = bent[s.joint].inverse().transform_point3(s.position);
    }

    let mut asm = Assembly {
        skeleton,
        model: bent,
        positions: Vec::with_capacity(VERTICES),
        triangles: Vec::with_capacity(VERTICES),
        joints: Vec::with_capacity(VERTICES),
        weights: Vec::with_capacity(VERTICES),
        parts: Vec::with_capacity(64),
        limbs: Vec::new(),
        paint: Vec::with_capacity(VERTICES),
    };
    let mesh = PartMesh {
        positions: p,
        triangles: skin.triangles,
        joints: skin.joints,
        weights: skin.weights,
        colours: Vec::new(),
    };
    asm.add_part("body".into(), PartKind::Body, mesh, None);
    (asm, sockets)
}

pub(super) fn blend_point(mats: &[Affine3A], j: &[u16; INFLUENCES], w: &[f32; INFLUENCES], v: Vec3) -> Vec3 {
    let mut out = Vec3::ZERO;
    for k in 0..INFLUENCES {
        if w[k] > 0.0 {
            out += w[k] * mats[j[k] as usize].transform_point3(v);
        }
    }
    out
}
