//! Debug drawing with gizmos: bones, sockets, feet (plants, swing targets and IK targets),
//! the support polygon of the planted feet and the centre of mass over it.

use bevy::color::Color;
use bevy::ecs::prelude::*;
use bevy::gizmos::config::GizmoConfigGroup;
use bevy::gizmos::gizmos::Gizmos;
use bevy::math::{Isometry3d, Quat, Vec2, Vec3};
use bevy::reflect::Reflect;
use creature::LimbKind;
use creature::geometry::{convex_hull, inside_distance};

use crate::animate::{CreatureAnimator, CreatureBatch};
use crate::spawn::CreatureRig;

/// Which debug drawings are on. Nothing is drawn while `enabled` is false (the default); the
/// layers default to on. Needs the `debug_draw` feature and the app's gizmo plugin.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct CreatureDebug {
    /// Master switch. The default is `false`.
    pub enabled: bool,
    /// Bones as lines from each joint to its parent. The default is `true`.
    pub bones: bool,
    /// Sockets as small crosses. The default is `true`.
    pub sockets: bool,
    /// Feet: planted points (green circles), swing targets (orange crosses) and the IK target
    /// each foot is solved to (white spheres). The default is `true`.
    pub feet: bool,
    /// The support polygon of the planted feet and the centre of mass over it (green when
    /// inside, red when outside). The default is `true`.
    pub balance: bool,
}

impl Default for CreatureDebug {
    fn default() -> Self {
        CreatureDebug { enabled: false, bones: true, sockets: true, feet: true, balance: true }
    }
}

/// The gizmo group the debug drawing uses: drawn over the creature (a depth bias of -1), so
/// bones and feet show through the skin. Change it through `GizmoConfigStore`.
#[derive(Clone, Copy, Debug, Default, Reflect, GizmoConfigGroup)]
pub struct CreatureGizmos;

const BONE: Color = Color::srgb(1.0, 0.85, 0.2);
const LIMB: Color = Color::srgb(0.3, 0.85, 1.0);
const SOCKET: Color = Color::srgb(0.9, 0.4, 1.0);
const PLANT: Color = Color::srgb(0.2, 1.0, 0.3);
const SWING: Color = Color::srgb(1.0, 0.55, 0.1);
const TARGET: Color = Color::WHITE;
const INSIDE: Color = Color::srgb(0.2, 1.0, 0.3);
const OUTSIDE: Color = Color::srgb(1.0, 0.2, 0.2);

pub(crate) fn draw(
    settings: Res<CreatureDebug>,
    batch: Res<CreatureBatch>,
    creatures: Query<(&CreatureAnimator, &CreatureRig)>,
    globals: Query<&bevy::transform::components::GlobalTransform>,
    mut g: Gizmos<CreatureGizmos>,
) {
    for (anim, rig) in &creatures {
        if !batch.contains(anim) {
            continue;
        }
        let c = &rig.creature;
        // Joints where they are drawn (between ticks, with interpolation on), so that the
        // bones sit in the skin; the last tick's pose where a joint has no world transform.
        let world = batch.pose(anim).world;
        let global = |j: usize| globals.get(rig.joints[j]).ok().map(|g| g.affine());
        let matrix = |j: usize| global(j).unwrap_or(world[j]);
        let at = |j: usize| Vec3::from(matrix(j).translation);
        let size = 0.03 * c.body_length;
        let flat = |p: Vec3| Isometry3d::new(p + Vec3::Y * 1e-3, Quat::from_rotation_x(std::f32::consts::FRAC_PI_2));
        if settings.bones {
            let limb_joint = |j: usize| c.limbs.iter().any(|l| l.joints.contains(&j));
            for (j, parent) in c.skeleton.parents.iter().enumerate() {
                if let Some(p) = *parent {
                    g.line(at(p), at(j), if limb_joint(j) { LIMB } else { BONE });
                }
            }
        }
        if settings.sockets {
            for s in &c.sockets {
                let p = matrix(s.joint).transform_point3(s.offset);
                g.cross(Isometry3d::from_translation(p), 0.5 * size, SOCKET);
            }
        }
        let walking = c.limbs.iter().filter(|l| matches!(l.kind, LimbKind::Leg | LimbKind::Arm));
        let feet = batch.feet(anim);
        if settings.feet {
            for (limb, foot) in walking.clone().zip(feet) {
                g.circle(flat(foot.planted), limb.foot_radius.max(size), PLANT);
                if foot.stepping {
                    g.cross(Isometry3d::from_translation(foot.target), size, SWING);
                    g.line(foot.planted, foot.target, SWING);
                }
                g.sphere(Isometry3d::from_translation(at(limb.joints[2])), 0.4 * size, TARGET);
            }
        }
        if settings.balance && c.limbs.iter().any(|l| l.kind == LimbKind::Leg) {
            let planted: Vec<Vec3> = walking
                .zip(feet)
                .filter(|(l, f)| l.kind == LimbKind::Leg && !f.stepping)
                .map(|(_, f)| f.planted)
                .collect();
            let com = matrix(0).transform_point3(anim.centre_of_mass());
            let ground = batch.animator(anim).ground_height();
            let shadow = com.with_y(ground + 1e-3);
            let hull = convex_hull(&planted.iter().map(|p| Vec2::new(p.x, p.z)).collect::<Vec<_>>());
            let inside = hull.len() >= 3 && inside_distance(&hull, Vec2::new(com.x, com.z)) > 0.0;
            let colour = if inside { INSIDE } else { OUTSIDE };
            if hull.len() >= 2 {
                let y = planted.iter().map(|p| p.y).sum::<f32>() / planted.len() as f32 + 1e-3;
                g.linestrip(hull.iter().chain(hull.first()).map(|p| Vec3::new(p.x, y, p.y)), colour);
            }
            g.sphere(Isometry3d::from_translation(com), size, colour);
            g.line(com, shadow, colour);
            g.cross(flat(shadow), size, colour);
        }
    }
}
