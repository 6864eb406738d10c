//! Placing on the ground, in three steps of the build: [`ride_height`] sets the belly's gap
//! over the ground before the limbs go on (they are placed from it), [`over_hanging_limbs`]
//! lifts a flyer or a swimmer over the legs and fins that hang below it once they are on, and
//! [`on_ground`] scales everything and lifts it by the ride height, last but for the motion
//! data ([`super::motion`]); [`Placed::creature`] then makes the [`Creature`].
//! Model space = scale × (body space + ride height).

use glam::Vec3;

use super::body::Body;
use super::clearance_range;
use super::head::Grown;
use crate::assemble::Assembly;
use crate::attach::walking::WalkPlan;
use crate::creature::{Creature, Eye, HeadInfo, Limb, Mesh, Motion, Part};
use crate::genome::{Genome, Kind};
use crate::rig::Skeleton;
use crate::rig::autorig::Socket;
use crate::rig::skin::INFLUENCES;

/// Ride height: the belly clears the ground by the genome's gap, raised if the bend or the
/// head would reach below the ground.
pub(super) fn ride_height(g: &Genome, body: &Body, asm: &Assembly) -> f32 {
    let (kind, length) = (g.kind, body.length);
    let bottom = -body.positions.iter().map(|v| v.y).fold(f32::MAX, f32::min);
    let (lo, hi) = clearance_range(kind);
    let lowest = asm.positions.iter().map(|v| v.y).fold(f32::MAX, f32::min);
    // Walkers keep a little more: a bent tail or head resting on the ground would dip into it
    // as the body breathes and rolls.
    let floor = if kind == Kind::Walking { 0.04 } else { 0.002 };
    (bottom + (lo + (hi - lo) * g.ride_height) * length).max(-lowest + floor * length)
}

/// Hanging legs and fins may reach lower than the body: the ride height that lifts the
/// creature over them.
pub(super) fn over_hanging_limbs(asm: &Assembly, ride: f32, length: f32) -> f32 {
    let lowest = asm.positions.iter().map(|v| v.y).fold(f32::MAX, f32::min);
    ride.max(-lowest + 0.002 * length)
}

/// Body space to model space: scale, then the lift by the ride height.
pub(super) struct Place {
    scale: f32,
    lift: Vec3,
}

impl Place {
    /// A point in model space.
    pub(super) fn point(&self, v: Vec3) -> Vec3 {
        self.scale * (v + self.lift)
    }
}

/// The creature scaled and on the ground but for its mesh, whose vertices are still in body
/// space ([`Placed::place`] takes them to model space).
pub(super) struct Placed {
    pub skeleton: Skeleton,
    pub sockets: Vec<Socket>,
    pub parts: Vec<Part>,
    pub limbs: Vec<Limb>,
    pub placement: Option<WalkPlan>,
    pub positions: Vec<Vec3>,
    pub triangles: Vec<[u32; 3]>,
    pub joints: Vec<[u16; INFLUENCES]>,
    pub weights: Vec<[f32; INFLUENCES]>,
    pub place: Place,
    pub ride: f32,
}

/// Scales the assembly, its sockets and its walking plan by `scale` and lifts them by `ride`.
pub(super) fn on_ground(
    asm: Assembly,
    mut sockets: Vec<Socket>,
    placement: Option<WalkPlan>,
    scale: f32,
    ride: f32,
) -> Placed {
    let s = scale;
    let lift = Vec3::Y * ride;
    let place = Place { scale: s, lift };
    let mut skeleton = asm.skeleton;
    for (i, t) in skeleton.rest.iter_mut().enumerate() {
        t.translation *= s;
        if skeleton.parents[i] == Some(0) {
            t.translation += s * lift;
        }
    }
    for sock in &mut sockets {
        sock.offset *= s;
        sock.position = place.point(sock.position);
    }
    let mut parts = asm.parts;
    for part in &mut parts {
        part.anchor = part.anchor.map(|v| place.point(v));
    }
    let mut limbs = asm.limbs;
    for l in &mut limbs {
        l.root = place.point(l.root);
        l.tip = place.point(l.tip);
        for x in l.lengths.iter_mut() {
            *x *= s;
        }
        l.radius *= s;
        l.foot_radius *= s;
        l.foot_length *= s;
        l.step *= s;
        l.half_extent *= s;
        l.hock *= s;
    }
    let placement = placement.map(|mut p| {
        for pair in p.legs.iter_mut().chain(p.arms.iter_mut()) {
            pair.dims = pair.dims.scaled(s);
        }
        p.com *= s;
        p
    });
    Placed {
        skeleton,
        sockets,
        parts,
        limbs,
        placement,
        positions: asm.positions,
        triangles: asm.triangles,
        joints: asm.joints,
        weights: asm.weights,
        place,
        ride,
    }
}

impl Placed {
    /// The creature of genome `g`: its mesh placed, coloured `face_colors`, its `body`'s
    /// measures and its `head` scaled, cruising at `speed` with `motion`.
    pub(super) fn creature(
        self,
        g: &Genome,
        body: &Body,
        head: Grown,
        face_colors: Vec<[f32; 3]>,
        speed: f32,
        motion: Motion,
    ) -> Creature {
        let (place, ride) = (self.place, self.ride);
        let s = place.scale;
        Creature {
            genome: g.clone(),
            mesh: Mesh {
                positions: self.positions.into_iter().map(|v| place.point(v)).collect(),
                triangles: self.triangles,
                face_colors,
                joints: self.joints,
                weights: self.weights,
            },
            parts: self.parts,
            skeleton: self.skeleton,
            spine: body.rig.spine.clone(),
            hip_widths: body.hip_widths.iter().map(|w| w * s).collect(),
            sockets: self.sockets,
            limbs: self.limbs,
            placement: self.placement,
            head_vertex: body.head_vertex,
            tail_vertex: body.tail_vertex,
            body_length: body.length * s,
            ride_height: ride * s,
            scale: s,
            speed,
            motion,
            head: head.info.map(|h| HeadInfo {
                length: h.length * s,
                width: h.width * s,
                neck_width: h.neck_width * s,
                centre: place.point(h.centre),
                shoulder: s * (h.shoulder + ride),
                ..h
            }),
            eyes: head
                .eyes
                .into_iter()
                .map(|e| Eye { centre: place.point(e.centre), radius: e.radius * s, ..e })
                .collect(),
        }
    }
}
