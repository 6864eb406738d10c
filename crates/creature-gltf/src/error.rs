//! How far a written file is from what it encodes: the `.glb` read back (see [`crate::read`])
//! and compared with the creature's float geometry and the baked clips' float samples.
//!
//! ```
//! use creature::{Genome, Kind};
//! use creature_gltf::{ExportOptions, bake, error};
//! let c = creature::build(&Genome::sample(Kind::Swimming, 1));
//! let clips = bake::bake(&c);
//! let glb = creature_gltf::glb_from_clips(&c, &clips, ExportOptions::default());
//! let e = error::measure(&c, &clips, creature::Style::Lowpoly, &glb).unwrap();
//! assert!(e.rotation_deg <= 0.1 && e.position_mm <= 0.5, "{e:?}");
//! ```

use creature::{Creature, Style};
use glam::{Mat4, Vec3};

use crate::bake::Clip;
use crate::read::read_glb;

/// The worst errors of a file against its source.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Report {
    /// Largest angle between a joint's local rotation read from the file and the clip's float
    /// sample, over every joint, key and clip, degrees.
    pub rotation_deg: f32,
    /// Where `rotation_deg` was: clip, joint, key.
    pub rotation_at: String,
    /// Largest distance between a vertex skinned from the file and the same vertex skinned
    /// from the float mesh and clips, over the rest pose and every key of every clip,
    /// millimetres.
    pub position_mm: f32,
    /// Where `position_mm` was: clip (or `rest`) and key.
    pub position_at: String,
}

/// Model-space world matrices of the skeleton for a clip key (or the rest pose), from the
/// float clip.
fn reference_world(c: &Creature, clip: Option<(&Clip, usize)>) -> Vec<Mat4> {
    let mut w = vec![Mat4::IDENTITY; c.skeleton.len()];
    for j in 0..c.skeleton.len() {
        let rest = c.skeleton.rest[j];
        let (t, r) = match clip {
            Some((k, i)) => (if j == 0 { k.root_translation[i] } else { rest.translation }, k.rotations[j][i]),
            None => (rest.translation, rest.rotation),
        };
        let m = Mat4::from_rotation_translation(r.normalize(), t);
        w[j] = c.skeleton.parents[j].map_or(m, |p| w[p] * m);
    }
    w
}

/// Reads `glb` back and measures it against the creature `c` (its mesh in `style`) and the
/// `clips` it was written with: every clip in the file must be one of `clips`, by name and
/// key count.
///
/// # Errors
/// If the file does not read back, lacks a joint or a mesh, or holds a clip that is not in
/// `clips`.
pub fn measure(c: &Creature, clips: &[Clip], style: Style, glb: &[u8]) -> Result<Report, String> {
    let file = read_glb(glb)?;
    let mesh = file.mesh.as_ref().ok_or("no skinned mesh")?;
    let joint_node: Vec<usize> = c
        .skeleton
        .names
        .iter()
        .map(|n| file.node(n).ok_or_else(|| format!("no node `{n}`")))
        .collect::<Result<_, _>>()?;
    let corners = c.mesh.styled_corners(style);
    if corners.len() != mesh.positions.len() {
        return Err(format!("{} vertices in the file, {} in the creature", mesh.positions.len(), corners.len()));
    }
    // Every corner of one mesh vertex carries the same position and skin: one per vertex is
    // enough.
    let mut seen = vec![false; c.mesh.positions.len()];
    let mut probe = Vec::new();
    for (i, &v) in c.mesh.triangles.iter().flatten().enumerate() {
        if !std::mem::replace(&mut seen[v as usize], true) {
            probe.push(i);
        }
    }
    let rest_inv: Vec<Mat4> = c.skeleton.rest_model().iter().map(|a| Mat4::from(a.inverse())).collect();
    let mut report = Report::default();
    let mut compare = |reference: Vec<Mat4>, world: Vec<Mat4>, at: String| {
        let skin_ref: Vec<Mat4> = reference.iter().zip(&rest_inv).map(|(w, i)| *w * *i).collect();
        let skin_file: Vec<Mat4> =
            mesh.joint_nodes.iter().zip(&mesh.inverse_binds).map(|(&n, ibm)| world[n] * *ibm).collect();
        for &i in &probe {
            let k = &corners[i];
            let want: Vec3 =
                (0..4).map(|s| k.weights[s] * skin_ref[k.joints[s] as usize].transform_point3(k.position)).sum();
            let (j, w, p) = (mesh.joints[i], mesh.weights[i], mesh.positions[i]);
            let got: Vec3 = (0..4)
                .filter(|&s| w[s] != 0.0)
                .map(|s| w[s] * skin_file.get(j[s] as usize).map_or(p, |m| m.transform_point3(p)))
                .sum();
            let d = 1000.0 * got.distance(want);
            if d > report.position_mm {
                report.position_mm = d;
                report.position_at = at.clone();
            }
        }
    };
    compare(reference_world(c, None), file.world(None, 0), "rest".into());
    for (ci, keys) in file.clips.iter().enumerate() {
        let clip =
            clips.iter().find(|k| k.name == keys.name && k.times.len() == keys.times.len()).ok_or_else(|| {
                format!("clip `{}` with {} keys is not among the baked clips", keys.name, keys.times.len())
            })?;
        for k in 0..keys.times.len() {
            let rot = file.local_rotations(Some(ci), k);
            for (j, &n) in joint_node.iter().enumerate() {
                let e = crate::quant::angle(rot[n], clip.rotations[j][k].normalize()).to_degrees();
                if e > report.rotation_deg {
                    report.rotation_deg = e;
                    report.rotation_at = format!("{} {} key {k}", clip.name, c.skeleton.names[j]);
                }
            }
            compare(reference_world(c, Some((clip, k))), file.world(Some(ci), k), format!("{} key {k}", clip.name));
        }
    }
    Ok(report)
}
