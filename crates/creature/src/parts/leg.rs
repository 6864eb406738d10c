//! Legs and arms: a two-bone chain (upper, lower) and a foot or hand joint at its tip, with a
//! tapered prism per bone (a thick thigh, a narrower shin), a knee between them and a foot pad
//! or a hand.

use glam::{Affine3A, Vec2, Vec3};

use super::PartMesh;
use crate::anim::ik;
use crate::rig::Skeleton;
use crate::rig::autorig::Side;
use crate::rig::skeleton::joined;

/// Sides of each bone's prism.
const SIDES: usize = 6;

/// The thigh's radius at the knee, as a fraction of its radius at the hip.
pub const THIGH_TAPER: f32 = 0.62;
/// The shin's radius at the knee and at the ankle, as fractions of the lower bone's radius
/// (0.7 of the leg's).
pub const SHIN: (f32, f32) = (0.82, 0.55);
/// A digitigrade leg's metatarsus radius, as a fraction of the lower bone's radius: the
/// shin's at the ankle.
pub const META: f32 = SHIN.1;
/// How far ahead of its ankle a digitigrade leg's pad lies, as a share of the hock's height:
/// the metatarsus slopes about 19° from the vertical.
pub const HOCK_AHEAD: f32 = 0.35;

/// The knee's radius above and below the joint, as fractions of the lower bone's radius; it
/// reaches 0.45 of that radius either way.
pub const KNEE: (f32, f32) = (0.95, 0.9);

/// Volume of a hexagonal prism (circumradius `r`) of length `len` tapering to `k·r`.
#[must_use]
pub fn hex_frustum(r: f32, k: f32, len: f32) -> f32 {
    1.5 * 3f32.sqrt() * r * r * (1.0 + k + k * k) / 3.0 * len
}

/// What ends the chain.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Tip {
    /// A foot pad standing on the ground at height `ground`: an ellipse `foot_radius` wide
    /// (half-width) and `half_length` long (half-length along `z`).
    Foot {
        /// Ground height under the foot.
        ground: f32,
        /// Half-length of the pad along `z`.
        half_length: f32,
        /// Height of a digitigrade leg's metatarsus, from the top of the pad to the ankle (the
        /// chain's tip); the pad lies [`HOCK_AHEAD`] of it ahead. 0: the pad is under the
        /// ankle.
        hock: f32,
    },
    /// An arm's hand, touching nothing (its joint is `{prefix}_hand_{side}`).
    Hand,
    /// A flyer's hanging foot: shaped as a hand, touching nothing, its joint a foot
    /// (`{prefix}_foot_{side}`).
    HangingFoot,
}

/// Everything that decides one leg or arm at rest.
#[derive(Clone, Debug, PartialEq)]
pub struct LegSpec {
    /// Name prefix, e.g. `leg0` or `arm1`; joints are `{prefix}_upper_{side}` and so on.
    pub prefix: String,
    /// Side of the body.
    pub side: Side,
    /// Spine joint it hangs from.
    pub parent: usize,
    /// Hip (or shoulder) position: its socket.
    pub hip: Vec3,
    /// Rest position of the foot (or hand) joint.
    pub target: Vec3,
    /// Upper bone length.
    pub upper: f32,
    /// Lower bone length.
    pub lower: f32,
    /// Direction the knee bends towards.
    pub pole: Vec3,
    /// Radius of the upper bone's prism at the hip.
    pub radius: f32,
    /// Footprint radius (the foot pad), or hand size.
    pub foot_radius: f32,
    /// What ends the chain.
    pub tip: Tip,
}

/// The joints of a built leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LegJoints {
    /// Upper bone (at the hip).
    pub upper: usize,
    /// Lower bone (at the knee).
    pub lower: usize,
    /// Foot or hand (at the tip).
    pub tip: usize,
    /// Knee position at rest.
    pub knee: Vec3,
}

/// The top of a foot's pad, for an ankle at `tip` on a metatarsus `hock` high: under the
/// ankle for a plantigrade foot, [`HOCK_AHEAD`] of the hock ahead of it and `hock` lower for
/// a digitigrade one.
#[must_use]
pub fn sole_top(tip: Vec3, hock: f32) -> Vec3 {
    if hock > 0.0 { Vec3::new(tip.x, tip.y - hock, tip.z + HOCK_AHEAD * hock) } else { tip }
}

/// Adds the leg's joints to the skeleton and its geometry to `mesh`.
pub fn build(spec: &LegSpec, skeleton: &mut Skeleton, model: &mut Vec<Affine3A>, mesh: &mut PartMesh) -> LegJoints {
    let (knee, tip) = rest_pose(spec);
    let j = joints(spec, (knee, tip), skeleton, model);
    shape(spec, &j, tip, mesh);
    j
}

/// Where the knee and the foot (or hand) joint of leg `spec` lie at rest.
#[must_use]
pub fn rest_pose(spec: &LegSpec) -> (Vec3, Vec3) {
    ik::solve(spec.hip, spec.target, spec.upper, spec.lower, spec.pole)
}

/// The joints of leg `spec` with its knee and tip at `(knee, tip)` ([`rest_pose`]), added
/// to the skeleton after its last.
pub fn joints(
    spec: &LegSpec,
    (knee, tip): (Vec3, Vec3),
    skeleton: &mut Skeleton,
    model: &mut Vec<Affine3A>,
) -> LegJoints {
    let suffix = spec.side.suffix();
    let (upper_name, lower_name, tip_name) = match spec.tip {
        Tip::Foot { .. } | Tip::HangingFoot => ("upper", "lower", "foot"),
        Tip::Hand => ("upper", "lower", "hand"),
    };
    let upper = skeleton.push_at(model, joined(&[&spec.prefix, "_", upper_name, "_", suffix]), spec.parent, spec.hip);
    let lower = skeleton.push_at(model, joined(&[&spec.prefix, "_", lower_name, "_", suffix]), upper, knee);
    let tip_joint = skeleton.push_at(model, joined(&[&spec.prefix, "_", tip_name, "_", suffix]), lower, tip);
    LegJoints { upper, lower, tip: tip_joint, knee }
}

/// The mesh of leg `spec` on its joints `j`, its tip joint at `tip`: what [`build`] adds to
/// `mesh` (the mesh depends on the skeleton only through the joints' numbers, so a leg can
/// be shaped for a test before, or without, its joints being added).
pub fn shape(spec: &LegSpec, j: &LegJoints, tip: Vec3, mesh: &mut PartMesh) {
    let LegJoints { upper, lower, tip: tip_joint, knee } = *j;
    let r_upper = spec.radius;
    let r_lower = 0.7 * spec.radius;
    // A thick thigh tapering to the knee, a knee (or hock) a little wider than the bones it
    // joins, a narrower shin tapering to the ankle. Each prism runs a little past its far
    // joint so the knee shows no gap when it bends.
    let up_dir = (knee - spec.hip).normalize_or(Vec3::NEG_Y);
    let low_dir = (tip - knee).normalize_or(Vec3::NEG_Y);
    mesh.prism(
        spec.hip - up_dir * (0.5 * r_upper),
        knee + up_dir * (0.6 * r_lower),
        r_upper,
        THIGH_TAPER * r_upper,
        SIDES,
        upper,
    );
    mesh.prism(
        knee - up_dir * (0.45 * r_lower),
        knee + low_dir * (0.45 * r_lower),
        KNEE.0 * r_lower,
        KNEE.1 * r_lower,
        SIDES,
        lower,
    );
    mesh.prism(knee, tip, SHIN.0 * r_lower, SHIN.1 * r_lower, SIDES, lower);
    match spec.tip {
        Tip::Foot { ground, half_length, hock } => {
            let top = sole_top(tip, hock);
            if hock > 0.0 {
                // The metatarsus, from the ankle down to the pad's top, a little into it.
                let dir = (top - tip).normalize_or(Vec3::NEG_Y);
                mesh.prism(
                    tip,
                    top + dir * (0.5 * META * r_lower),
                    META * r_lower,
                    0.95 * META * r_lower,
                    SIDES,
                    tip_joint,
                );
            }
            let height = (top.y - ground).max(1e-4);
            let centre = Vec3::new(top.x, ground + 0.5 * height, top.z);
            let pad: Vec<Vec2> = (0..8)
                .map(|i| {
                    let (s, c) = (std::f32::consts::TAU * i as f32 / 8.0).sin_cos();
                    Vec2::new(c, s)
                })
                .collect();
            let (u, v) = (Vec3::X * spec.foot_radius, Vec3::Z * half_length);
            mesh.slab(centre, u, v, &super::Outline { points: pad, hub: Vec2::ZERO }, height, |_| {
                super::rigid(tip_joint)
            });
        }
        Tip::Hand | Tip::HangingFoot => {
            let reach = low_dir * (1.2 * spec.foot_radius);
            mesh.prism(tip, tip + reach, spec.foot_radius * 0.8, spec.foot_radius * 0.4, 4, tip_joint);
        }
    }
}
