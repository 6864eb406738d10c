//! Measurable checks of a generated creature at rest. Each returns what it measured, so
//! tests and `creature audit` can report worst offenders, not only pass or fail.

use glam::Vec3;

use crate::creature::{Creature, Part};
use crate::geometry;

/// The lowest `y` of any mesh vertex (the ground is `y = 0`).
#[must_use]
pub fn lowest_point(c: &Creature) -> f32 {
    c.mesh
        .positions
        .iter()
        .map(|p| p.y)
        .fold(f32::MAX, f32::min)
}

/// Whether every number in the mesh, skeleton and sockets is finite.
#[must_use]
pub fn all_finite(c: &Creature) -> bool {
    let m = &c.mesh;
    m.positions.iter().all(|p| p.is_finite())
        && m.weights.iter().flatten().all(|w| w.is_finite())
        && m.face_colors.iter().flatten().all(|x| x.is_finite())
        && c.skeleton
            .rest
            .iter()
            .all(|t| t.translation.is_finite() && t.rotation.is_finite())
        && c.sockets
            .iter()
            .all(|s| s.position.is_finite() && s.offset.is_finite())
        && [c.body_length, c.ride_height, c.scale, c.speed]
            .iter()
            .all(|x| x.is_finite())
}

fn part_geometry<'a>(c: &'a Creature, part: &Part) -> (&'a [Vec3], Vec<[u32; 3]>) {
    let v0 = part.vertices.start as u32;
    let tris = c.mesh.triangles[part.triangles.clone()]
        .iter()
        .map(|t| t.map(|i| i - v0))
        .collect();
    (&c.mesh.positions[part.vertices.clone()], tris)
}

/// Spine joints and the midpoints between consecutive ones that lie outside the body, as
/// `(spine index, point)`. Empty when every bone lies inside.
#[must_use]
pub fn bones_outside_body(c: &Creature) -> Vec<(usize, Vec3)> {
    let Some(body) = c.part("body") else {
        return Vec::new();
    };
    let (pos, tris) = part_geometry(c, body);
    let model = c.skeleton.rest_model();
    let at = |k: usize| Vec3::from(model[c.spine[k]].translation);
    let mut out = Vec::new();
    for k in 0..c.spine.len() {
        let mut probes = vec![at(k)];
        if k + 1 < c.spine.len() {
            probes.push(0.5 * (at(k) + at(k + 1)));
        }
        for p in probes {
            if !geometry::contains(p, pos, &tris) {
                out.push((k, p));
            }
        }
    }
    out
}

/// The largest distance of a socket from the body surface, as a fraction of body length.
#[must_use]
pub fn worst_socket_offset(c: &Creature) -> f32 {
    let Some(body) = c.part("body") else {
        return 0.0;
    };
    let (pos, tris) = part_geometry(c, body);
    c.sockets
        .iter()
        .map(|s| geometry::distance_to_mesh(s.position, pos, &tris) / c.body_length)
        .fold(0.0, f32::max)
}

/// The first vertex whose skin weights break the rules (negative, more than four, not
/// summing to 1 within `1e-5`, or a zero weight on a joint other than 0), with the reason.
#[must_use]
pub fn bad_skin_weight(c: &Creature) -> Option<(usize, String)> {
    let joints = c.skeleton.len();
    for (i, (w, j)) in c.mesh.weights.iter().zip(&c.mesh.joints).enumerate() {
        if w.iter().any(|x| *x < 0.0) {
            return Some((i, format!("negative weight {w:?}")));
        }
        let sum: f32 = w.iter().sum();
        if (sum - 1.0).abs() > 1e-5 {
            return Some((i, format!("weights sum to {sum}")));
        }
        for k in 0..4 {
            if j[k] as usize >= joints {
                return Some((i, format!("joint {} does not exist", j[k])));
            }
            if w[k] == 0.0 && j[k] != 0 {
                return Some((i, format!("zero weight on joint {}", j[k])));
            }
        }
    }
    if c.mesh.weights.len() != c.mesh.positions.len()
        || c.mesh.joints.len() != c.mesh.positions.len()
    {
        return Some((0, "weights and vertices differ in count".into()));
    }
    None
}
