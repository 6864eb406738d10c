//! Spawning: a [`CreatureGenome`] component added to an entity turns it into a creature.

use std::sync::Arc;

use bevy::asset::Assets;
use bevy::ecs::prelude::*;
use bevy::math::{Quat, Vec3};
use bevy::mesh::skinning::{SkinnedMesh, SkinnedMeshInverseBindposes};
use bevy::mesh::{Mesh, Mesh3d};
use bevy::transform::components::Transform;
use creature::{Animator, Creature, Genome, GenomeError, Kind, Pose};

use crate::animate::{CreatureAnimator, CreatureControl};
use crate::ground::CreatureGround;
use crate::mesh::{creature_mesh, inverse_bindposes};

/// The input of a creature: add it to an entity (with a [`Transform`] for where it starts and
/// which way it faces) and the plugin builds the creature there, at once:
///
/// ```
/// # use bevy::prelude::*;
/// # use bevy_creature::prelude::*;
/// fn setup(mut commands: Commands) {
///     commands.spawn((CreatureGenome::sample(Kind::Walking, 42), Transform::from_xyz(2.0, 0.0, 0.0)));
/// }
/// ```
///
/// The entity gets the skinned [`Mesh3d`] (with a vertex-coloured `StandardMaterial` under
/// the `pbr` feature when the app has materials), a [`CreatureRig`] naming its joint and
/// socket entities, a [`CreatureAnimator`] and a [`CreatureControl`]. A genome that does
/// not build gets a [`CreatureBuildError`] instead.
///
/// A creature should be a top-level entity: its `Transform` is world space, written by the
/// animator (root motion) on every fixed tick.
#[derive(Component, Clone, Debug, PartialEq)]
#[cfg_attr(feature = "pbr", require(CreatureControl, Transform, bevy::camera::visibility::Visibility))]
#[cfg_attr(not(feature = "pbr"), require(CreatureControl, Transform))]
pub struct CreatureGenome(pub Genome);

impl CreatureGenome {
    /// The genome the core samples for `kind` and `seed`.
    #[must_use]
    pub fn sample(kind: Kind, seed: u64) -> CreatureGenome {
        CreatureGenome(Genome::sample(kind, seed))
    }

    /// A genome of your own (edited, bred or loaded), checked first.
    ///
    /// # Errors
    /// The first field out of its range, as [`Genome::validate`] names it.
    pub fn new(genome: Genome) -> Result<CreatureGenome, GenomeError> {
        genome.validate()?;
        Ok(CreatureGenome(genome))
    }
}

/// Why a [`CreatureGenome`] built no creature (an out-of-range genome inserted directly).
#[derive(Component, Clone, Debug, PartialEq)]
pub struct CreatureBuildError(pub GenomeError);

/// The built creature and its entities: joints in skeleton order (named as the skeleton
/// names them: `root`, `spine_00`, `leg0_upper_L`, …, each the child of its parent joint;
/// `root` is the creature entity's child) and sockets (`socket_05_L`, …, children of their
/// joints), in [`Creature::sockets`] order.
#[derive(Component, Clone, Debug)]
pub struct CreatureRig {
    /// What the core built.
    pub creature: Arc<Creature>,
    /// Joint entities, indexed as [`Creature::skeleton`].
    pub joints: Vec<Entity>,
    /// Socket entities, indexed as [`Creature::sockets`].
    pub sockets: Vec<Entity>,
}

impl CreatureRig {
    /// The joint entity named `name`.
    #[must_use]
    pub fn joint(&self, name: &str) -> Option<Entity> {
        self.creature.skeleton.find(name).map(|i| self.joints[i])
    }

    /// The socket entity named `name` (attach props as its children).
    #[must_use]
    pub fn socket(&self, name: &str) -> Option<Entity> {
        self.creature.sockets.iter().position(|s| s.name == name).map(|i| self.sockets[i])
    }
}

/// Marks a joint entity: which creature and which skeleton joint it is.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct CreatureJoint {
    /// The creature entity.
    pub creature: Entity,
    /// Index into the creature's skeleton.
    pub index: u16,
}

/// Marks a socket entity.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub struct CreatureSocket {
    /// The creature entity.
    pub creature: Entity,
    /// Index into [`Creature::sockets`].
    pub index: u16,
}

/// Heading of a rotation: the angle about `+y` that turns `+z` towards its forward.
pub(crate) fn yaw_of(rotation: Quat) -> f32 {
    let f = rotation * Vec3::Z;
    f.x.atan2(f.z)
}

/// Observer: builds the creature when a [`CreatureGenome`] is added.
#[allow(clippy::too_many_arguments)]
pub(crate) fn build_creature(
    add: On<Add, CreatureGenome>,
    genomes: Query<(&CreatureGenome, &Transform)>,
    ground: Res<CreatureGround>,
    meshes: Option<ResMut<Assets<Mesh>>>,
    binds: Option<ResMut<Assets<SkinnedMeshInverseBindposes>>>,
    #[cfg(feature = "pbr")] materials: Option<ResMut<Assets<bevy::pbr::StandardMaterial>>>,
    mut commands: Commands,
) {
    let e = add.entity;
    let Ok((genome, start)) = genomes.get(e) else { return };
    let c = match creature::try_build(&genome.0) {
        Ok(c) => Arc::new(c),
        Err(err) => {
            commands.entity(e).insert(CreatureBuildError(err));
            return;
        }
    };
    let ground: &CreatureGround = &ground;
    let mut animator = Animator::new(&c, ground);
    animator.position = start.translation.with_y(0.0);
    animator.yaw = yaw_of(start.rotation);
    animator.reset(&c, ground);
    let pose = Pose::rest(&c);

    // Joints: each spawned under its parent (parents come first in the skeleton).
    let sk = &c.skeleton;
    let mut joints: Vec<Entity> = Vec::with_capacity(sk.len());
    for i in 0..sk.len() {
        let parent = sk.parents[i].map_or(e, |p| joints[p]);
        let rest = sk.rest[i];
        let id = commands
            .spawn((
                Name::new(sk.names[i].clone()),
                Transform::from_translation(rest.translation).with_rotation(rest.rotation),
                CreatureJoint { creature: e, index: i as u16 },
                ChildOf(parent),
            ))
            .id();
        joints.push(id);
    }
    let sockets: Vec<Entity> = c
        .sockets
        .iter()
        .enumerate()
        .map(|(k, s)| {
            commands
                .spawn((
                    Name::new(s.name.clone()),
                    Transform::from_translation(s.offset),
                    CreatureSocket { creature: e, index: k as u16 },
                    ChildOf(joints[s.joint]),
                ))
                .id()
        })
        .collect();
    #[cfg(feature = "pbr")]
    for &j in joints.iter().chain(&sockets) {
        commands.entity(j).insert(bevy::camera::visibility::Visibility::default());
    }

    let mut entity = commands.entity(e);
    entity.insert_if_new(Name::new(format!("creature_{}", c.kind())));
    if let (Some(mut meshes), Some(mut binds)) = (meshes, binds) {
        let mesh = meshes.add(creature_mesh(&c));
        let skin = SkinnedMesh { inverse_bindposes: binds.add(inverse_bindposes(&c)), joints: joints.clone() };
        entity.insert((Mesh3d(mesh), skin));
        #[cfg(feature = "pbr")]
        {
            entity.insert(bevy::camera::visibility::DynamicSkinnedMeshBounds);
            if let Some(mut materials) = materials {
                let material = materials.add(bevy::pbr::StandardMaterial {
                    perceptual_roughness: 0.85,
                    reflectance: 0.3,
                    ..Default::default()
                });
                entity.insert(bevy::pbr::MeshMaterial3d(material));
            }
        }
    }
    let anim = CreatureAnimator::new(c.clone(), animator, pose);
    entity.insert((anim.entity_transform(), anim, CreatureRig { creature: c, joints, sockets }));
}
