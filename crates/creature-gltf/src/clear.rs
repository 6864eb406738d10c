//! The parts-clear check over baked clips, measured on the exported file: each clip's keys
//! read back as an engine reads them ([`crate::read`]), the mesh skinned by them (linear blend
//! skinning with the file's inverse binds), and the mesh–mesh test of [`creature::clash`] run
//! on it with the creature's parts and attachments.

use creature::clash::{self, Attachment};
use creature::{Creature, quality};
use glam::{Affine3A, Vec3};

/// Keys sampled per clip by [`clips_clear`] when asked for the default.
pub const FRAMES_PER_CLIP: usize = 8;

/// The worst moment of one clip.
#[derive(Clone, Debug, PartialEq)]
pub struct ClipClear {
    /// The clip's name.
    pub name: String,
    /// The smallest [`quality::parts_margin`] over its sampled keys (at least zero passes).
    pub margin: f32,
    /// The key time it was found at, seconds.
    pub time: f32,
    /// The two parts that cross most there, if any cross beyond their attachment.
    pub parts: Option<(String, String)>,
}

/// The parts-clear margin of every clip in `glb` (the creature `c` exported), at `frames`
/// keys of each, evenly spaced from the first key to the last.
///
/// # Errors
/// If the file cannot be read, has no skinned mesh, or its mesh is not `c`'s (one corner per
/// triangle corner, joints in the skeleton's order).
pub fn clips_clear(c: &Creature, glb: &[u8], frames: usize) -> Result<Vec<ClipClear>, String> {
    let file = crate::read::read_glb(glb)?;
    let corners = file.mesh.as_ref().map_or(0, |m| m.positions.len());
    if corners != 3 * c.mesh.triangles.len() {
        return Err(format!("the file's mesh has {corners} corners, not 3 per triangle of the creature's"));
    }
    if file.nodes.len() < c.skeleton.len() || (0..c.skeleton.len()).any(|j| file.nodes[j].name != c.skeleton.names[j]) {
        return Err("the file's first nodes are not the creature's joints".into());
    }
    let atts = clash::attachments(c);
    let mut out = Vec::with_capacity(file.clips.len());
    for (ci, clip) in file.clips.iter().enumerate() {
        let keys = clip.times.len();
        let mut worst = ClipClear { name: clip.name.clone(), margin: f32::INFINITY, time: 0.0, parts: None };
        for f in 0..frames.min(keys) {
            let key = if frames <= 1 { 0 } else { f * (keys - 1) / (frames - 1) };
            let world = file.world(Some(ci), key);
            let corners = file.skin_positions(&world).ok_or("the file has no skinned mesh")?;
            let tris: Vec<[Vec3; 3]> = corners.chunks_exact(3).map(|t| [t[0], t[1], t[2]]).collect();
            let joints: Vec<Affine3A> = world[..c.skeleton.len()].iter().map(|m| Affine3A::from_mat4(*m)).collect();
            let (margin, parts) = margin_at(c, &atts, &tris, &joints);
            if margin < worst.margin {
                worst = ClipClear { name: clip.name.clone(), margin, time: clip.times[key], parts };
            }
        }
        out.push(worst);
    }
    Ok(out)
}

fn margin_at(
    c: &Creature,
    atts: &[Attachment],
    tris: &[[Vec3; 3]],
    world: &[Affine3A],
) -> (f32, Option<(String, String)>) {
    let found = clash::clashes(c, atts, tris, world);
    let worst = found.iter().max_by(|a, b| a.length.total_cmp(&b.length));
    let margin = quality::PARTS_TOLERANCE - worst.map_or(0.0, |k| k.length) / c.body_length;
    let names = worst.map(|k| (c.parts[k.parts.0].name.clone(), c.parts[k.parts.1].name.clone()));
    (margin, names)
}

#[cfg(test)]
mod tests {
    use super::*;
    use creature::{Genome, Kind};

    #[test]
    fn every_clip_is_measured_and_toes_moved_into_another_leg_fail() {
        let c = creature::build(&Genome::sample(Kind::Walking, 3));
        let glb = crate::to_glb(&c);
        let clips = clips_clear(&c, &glb, 2).unwrap();
        let names: Vec<String> = crate::bake::bake(&c).into_iter().map(|k| k.name).collect();
        assert_eq!(clips.iter().map(|k| k.name.clone()).collect::<Vec<_>>(), names);
        // Claws (or toes, or hooves) of one leg moved onto another leg's knee: no attachment
        // lets them cross it, and standing idle they stay there.
        let (feet, own) = c
            .parts
            .iter()
            .find_map(|p| if let creature::PartKind::Foot { limb } = p.kind { Some((p, limb)) } else { None })
            .unwrap();
        let other = c.limbs.iter().enumerate().find(|(i, l)| l.kind == creature::LimbKind::Leg && *i != own).unwrap().1;
        let knee = Vec3::from(c.skeleton.rest_model()[other.joints[1]].translation);
        let mut bad = c.clone();
        let v = &mut bad.mesh.positions[feet.vertices.clone()];
        let centre = v.iter().copied().sum::<Vec3>() / v.len() as f32;
        for p in v.iter_mut() {
            *p += knee - centre;
        }
        let idle = &clips_clear(&bad, &crate::to_glb(&bad), 2).unwrap()[0];
        assert!(idle.name == "idle" && idle.margin < 0.0, "{idle:?}");
        let (a, b) = idle.parts.clone().unwrap();
        assert!(a == feet.name || b == feet.name, "{a} × {b}");
    }
}
