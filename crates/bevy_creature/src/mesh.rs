//! A creature's skin as a Bevy [`Mesh`]: one skinned mesh per creature, flat (low poly) or
//! smooth shaded.

use bevy::asset::RenderAssetUsages;
use bevy::math::Mat4;
use bevy::mesh::skinning::SkinnedMeshInverseBindposes;
use bevy::mesh::{Indices, Mesh, PrimitiveTopology, VertexAttributeValues};
use creature::{Creature, Style};

/// The creature's skin, flat shaded: three vertices a triangle (unwelded) with the face's
/// normal and palette colour (`ATTRIBUTE_COLOR`, linear RGB, alpha 1), and four joint
/// influences a vertex (`ATTRIBUTE_JOINT_INDEX`, `ATTRIBUTE_JOINT_WEIGHT`) indexing the
/// creature's skeleton. Positions are in model space at rest.
#[must_use]
pub fn creature_mesh(c: &Creature) -> Mesh {
    creature_mesh_styled(c, Style::Lowpoly)
}

/// [`creature_mesh`] shaded in `style`: [`Style::Lowpoly`] gives every corner its face's
/// normal, [`Style::Smooth`] the vertex's smooth normal except across creases (the normals a
/// `.glb` exported with the same style has, see `Mesh::styled_corners`). Colours, skin and
/// vertex order are the same in both.
#[must_use]
pub fn creature_mesh_styled(c: &Creature, style: Style) -> Mesh {
    let n = c.mesh.triangles.len() * 3;
    let mut positions = Vec::with_capacity(n);
    let mut normals = Vec::with_capacity(n);
    let mut colours = Vec::with_capacity(n);
    let mut joints = Vec::with_capacity(n);
    let mut weights = Vec::with_capacity(n);
    for k in c.mesh.styled_corners(style) {
        positions.push(k.position.to_array());
        normals.push(k.normal.to_array());
        colours.push([k.colour[0], k.colour[1], k.colour[2], 1.0]);
        joints.push(k.joints);
        weights.push(k.weights);
    }
    Mesh::new(PrimitiveTopology::TriangleList, RenderAssetUsages::default())
        .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
        .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, normals)
        .with_inserted_attribute(Mesh::ATTRIBUTE_COLOR, colours)
        .with_inserted_attribute(Mesh::ATTRIBUTE_JOINT_INDEX, VertexAttributeValues::Uint16x4(joints))
        .with_inserted_attribute(Mesh::ATTRIBUTE_JOINT_WEIGHT, weights)
        .with_inserted_indices(Indices::U32((0..n as u32).collect()))
}

/// The skeleton's inverse bind matrices (model space at rest), in joint order.
#[must_use]
pub fn inverse_bindposes(c: &Creature) -> SkinnedMeshInverseBindposes {
    SkinnedMeshInverseBindposes::from(c.inverse_binds().into_iter().map(Mat4::from).collect::<Vec<_>>())
}

#[cfg(test)]
mod tests {
    use super::*;
    use creature::{Genome, Kind, build};

    #[test]
    fn one_vertex_per_corner_with_valid_influences() {
        for kind in [Kind::Walking, Kind::Flying, Kind::Swimming] {
            let c = build(&Genome::sample(kind, 7));
            let mesh = creature_mesh(&c);
            assert_eq!(mesh.count_vertices(), c.mesh.triangles.len() * 3);
            let Some(VertexAttributeValues::Uint16x4(j)) = mesh.attribute(Mesh::ATTRIBUTE_JOINT_INDEX) else {
                panic!("joint indices missing");
            };
            assert!(j.iter().flatten().all(|&i| (i as usize) < c.skeleton.len()));
            let Some(VertexAttributeValues::Float32x4(w)) = mesh.attribute(Mesh::ATTRIBUTE_JOINT_WEIGHT) else {
                panic!("joint weights missing");
            };
            assert!(w.iter().all(|w| (w.iter().sum::<f32>() - 1.0).abs() < 1e-4));
            assert_eq!(inverse_bindposes(&c).len(), c.skeleton.len());
        }
    }
}
