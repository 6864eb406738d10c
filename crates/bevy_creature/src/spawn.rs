//! Spawning: a [`CreatureGenome`] component added to an entity turns it into a creature.

use std::sync::Arc;

use bevy::asset::Assets;
use bevy::ecs::prelude::*;
use bevy::ecs::system::SystemParam;
use bevy::math::{Quat, Vec3};
use bevy::mesh::skinning::{SkinnedMesh, SkinnedMeshInverseBindposes};
use bevy::mesh::{Mesh, Mesh3d};
use bevy::transform::components::Transform;
use creature::{Animator, Creature, Genome, GenomeError, Kind, Style};

use crate::animate::{CreatureAnimator, CreatureBatch, CreatureControl};
use crate::ground::CreatureGround;
use crate::mesh::{creature_mesh_styled, inverse_bindposes};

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
/// the `pbr` feature when the app has materials and the entity has no material yet), a
/// [`CreatureRig`] naming its joint and socket entities, a [`CreatureAnimator`] and a
/// [`CreatureControl`]. A genome that does not build gets a [`CreatureBuildError`] instead.
///
/// A creature should be a top-level entity: its `Transform` is world space, written by the
/// plugin (the root motion).
///
/// **Changing the genome** (inserting a different one, or changing it in place through
/// `Mut<CreatureGenome>`) rebuilds the creature where it stands: the same entity, position
/// and heading (the simulation's: where its animator has it) and [`CreatureControl`]; a new
/// mesh, skin, joint and socket entities, [`CreatureRig`] and [`CreatureAnimator`] (at rest,
/// feet planted); the old joint and socket entities are despawned. Entities you attached
/// under a joint or socket move to the new joint or socket of the same name, or to the
/// creature entity where the new creature has none. The material, and a `Name` you gave the
/// entity, are kept. An insert is rebuilt at once (an observer); a change in place in
/// `PostUpdate`, before transform propagation. Inserting the genome the creature already
/// has does nothing.
///
/// A new genome that does not build takes the creature apart (as a removal does, but for
/// [`CreatureControl`]) and gives it a [`CreatureBuildError`].
///
/// **Removing the genome** despawns the joint and socket entities (and what you attached to
/// them) and removes [`CreatureRig`], [`CreatureAnimator`], [`CreatureControl`],
/// [`CreatureBuildError`] and the mesh, skin and material components; the entity keeps its
/// `Transform`, `Name` and the rest of what you gave it.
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

/// How a creature's mesh is shaded: add it beside the [`CreatureGenome`] (the default, and a
/// creature without one, is [`Style::Lowpoly`], flat facets). Changing it, or adding it to a
/// creature that is there already, re-meshes the creature in `PostUpdate` (a new `Mesh3d`,
/// the same skin, joints and animator); removing it leaves the mesh as it is.
///
/// ```
/// # use bevy::prelude::*;
/// # use bevy_creature::prelude::*;
/// fn setup(mut commands: Commands) {
///     commands.spawn((CreatureGenome::sample(Kind::Flying, 7), CreatureStyle(creature::Style::Smooth)));
/// }
/// # use bevy_creature::creature;
/// ```
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CreatureStyle(pub Style);

/// The style a creature's current mesh was made in.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct MeshedStyle(Style);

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

/// The name the plugin gives a creature entity of `kind` that has none.
fn default_name(kind: Kind) -> String {
    format!("creature_{kind}")
}

/// A creature entity as building reads it: genome, where it stands, what it has already.
type Built = (
    &'static CreatureGenome,
    &'static Transform,
    Option<&'static CreatureRig>,
    Option<&'static CreatureAnimator>,
    Option<&'static Name>,
    Option<&'static CreatureStyle>,
);

/// The creature's own entities below its joints.
type Part = Or<(With<CreatureJoint>, With<CreatureSocket>)>;

/// What building (and rebuilding) a creature reads and writes.
#[derive(SystemParam)]
pub(crate) struct Builder<'w, 's> {
    genomes: Query<'w, 's, Built>,
    children: Query<'w, 's, &'static Children>,
    parts: Query<'w, 's, (), Part>,
    names: Query<'w, 's, &'static Name>,
    ground: Res<'w, CreatureGround>,
    batch: Option<Res<'w, CreatureBatch>>,
    meshes: Option<ResMut<'w, Assets<Mesh>>>,
    binds: Option<ResMut<'w, Assets<SkinnedMeshInverseBindposes>>>,
    #[cfg(feature = "pbr")]
    materials: Option<ResMut<'w, Assets<bevy::pbr::StandardMaterial>>>,
    #[cfg(feature = "pbr")]
    has_material: Query<'w, 's, (), With<bevy::pbr::MeshMaterial3d<bevy::pbr::StandardMaterial>>>,
    commands: Commands<'w, 's>,
}

/// Observer: builds the creature when a [`CreatureGenome`] is inserted (added, or replaced by
/// another genome).
pub(crate) fn build_creature(insert: On<Insert, CreatureGenome>, mut builder: Builder) {
    builder.build(insert.entity);
}

/// `PostUpdate`: rebuilds creatures whose genome was changed in place.
pub(crate) fn rebuild_changed(changed: Query<Entity, Changed<CreatureGenome>>, mut builder: Builder) {
    for e in &changed {
        builder.build(e);
    }
}

/// `PostUpdate`: re-meshes creatures whose [`CreatureStyle`] differs from their mesh's.
pub(crate) fn restyle(
    mut styled: Query<(&CreatureStyle, &CreatureRig, &mut Mesh3d, &mut MeshedStyle), Changed<CreatureStyle>>,
    meshes: Option<ResMut<Assets<Mesh>>>,
) {
    let Some(mut meshes) = meshes else { return };
    for (style, rig, mut mesh, mut meshed) in &mut styled {
        if meshed.0 != style.0 {
            mesh.0 = meshes.add(creature_mesh_styled(&rig.creature, style.0));
            meshed.0 = style.0;
        }
    }
}

/// Observer: takes the creature apart when its [`CreatureGenome`] is removed.
pub(crate) fn remove_creature(remove: On<Remove, CreatureGenome>, mut commands: Commands) {
    let e = remove.entity;
    // Run once the removal is done, and only if no genome came back meanwhile (a genome
    // removed and inserted again is a rebuild) and the entity is still there (not despawned).
    commands.queue(move |world: &mut World| {
        if world.get_entity(e).is_ok_and(|entity| !entity.contains::<CreatureGenome>()) {
            take_apart(world, e);
            if let Ok(mut entity) = world.get_entity_mut(e) {
                entity.remove::<(CreatureControl, CreatureBuildError)>();
            }
        }
    });
}

/// Despawns creature `e`'s joints and sockets (and what hangs below them) and removes its
/// rig, animator, mesh, skin and material.
fn take_apart(world: &mut World, e: Entity) {
    let Ok(entity) = world.get_entity(e) else { return };
    let root = entity.get::<CreatureRig>().and_then(|r| r.joints.first().copied());
    if let Some(root) = root
        && let Ok(root) = world.get_entity_mut(root)
    {
        // Recursively: every joint and socket hangs below the root joint.
        root.despawn();
    }
    if let Ok(mut entity) = world.get_entity_mut(e) {
        entity.remove::<(CreatureRig, CreatureAnimator, Mesh3d, SkinnedMesh, MeshedStyle)>();
        #[cfg(feature = "pbr")]
        entity.remove::<(
            bevy::pbr::MeshMaterial3d<bevy::pbr::StandardMaterial>,
            bevy::camera::visibility::DynamicSkinnedMeshBounds,
        )>();
    }
}

impl Builder<'_, '_> {
    /// Builds the creature of entity `e` from its genome, or rebuilds it if it has a creature
    /// of another genome.
    fn build(&mut self, e: Entity) {
        let Ok((genome, start, old_rig, old_anim, name, style)) = self.genomes.get(e) else { return };
        let style = style.map_or(Style::default(), |s| s.0);
        if old_rig.is_some_and(|r| r.creature.genome == genome.0) {
            return;
        }
        let c = match creature::try_build(&genome.0) {
            Ok(c) => Arc::new(c),
            Err(err) => {
                // A creature whose new genome does not build is taken apart.
                if old_rig.is_some() {
                    self.commands.queue(move |world: &mut World| take_apart(world, e));
                }
                self.commands.entity(e).insert(CreatureBuildError(err));
                return;
            }
        };
        // Where it stands: the simulation's place for a creature that is there already.
        let old = old_anim.zip(self.batch.as_deref()).filter(|(a, b)| b.contains(a)).map(|(a, b)| b.animator(a));
        let (position, yaw) = match old {
            Some(a) => (a.position, a.yaw),
            None => (start.translation, yaw_of(start.rotation)),
        };
        let old_kind = old_rig.map(|r| r.creature.kind());
        let old_parts: Vec<Entity> =
            old_rig.map(|r| r.joints.iter().chain(&r.sockets).copied().collect()).unwrap_or_default();
        let old_root = old_rig.and_then(|r| r.joints.first().copied());
        let keep_name = name.is_some_and(|n| old_kind.is_none_or(|k| n.as_str() != default_name(k)));
        spawn_creature(self, e, c, position, yaw, keep_name, style);
        // Carry what the game attached under the old joints and sockets over to the new ones.
        for part in old_parts {
            let Ok(children) = self.children.get(part) else { continue };
            for &child in children {
                if self.parts.contains(child) {
                    continue;
                }
                let name = self.names.get(part).ok().map(|n| n.as_str().to_owned());
                self.commands.queue(move |world: &mut World| reattach(world, e, child, name.as_deref()));
            }
        }
        if let Some(root) = old_root {
            self.commands.entity(root).try_despawn();
        }
        self.commands.entity(e).remove::<CreatureBuildError>();
    }
}

/// Puts `child` under the joint or socket of creature `e` named `name`, or under `e`.
fn reattach(world: &mut World, e: Entity, child: Entity, name: Option<&str>) {
    let rig = world.get::<CreatureRig>(e);
    let to = rig.zip(name).and_then(|(r, n)| r.joint(n).or_else(|| r.socket(n))).unwrap_or(e);
    if let Ok(mut child) = world.get_entity_mut(child) {
        child.insert(ChildOf(to));
    }
}

/// Spawns creature `c`'s joints and sockets for entity `e` and gives `e` the creature's
/// components, standing at `position` facing `yaw`.
fn spawn_creature(
    b: &mut Builder,
    e: Entity,
    c: Arc<Creature>,
    position: Vec3,
    yaw: f32,
    keep_name: bool,
    style: Style,
) {
    let ground: &CreatureGround = &b.ground;
    let mut animator = Animator::new(&c, ground);
    animator.position = position.with_y(0.0);
    animator.yaw = yaw;
    animator.reset(&c, ground);
    let commands = &mut b.commands;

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
    if !keep_name {
        entity.insert(Name::new(default_name(c.kind())));
    }
    if let (Some(meshes), Some(binds)) = (b.meshes.as_mut(), b.binds.as_mut()) {
        let mesh = meshes.add(creature_mesh_styled(&c, style));
        let skin = SkinnedMesh { inverse_bindposes: binds.add(inverse_bindposes(&c)), joints: joints.clone() };
        entity.insert((Mesh3d(mesh), skin, MeshedStyle(style)));
        #[cfg(feature = "pbr")]
        {
            entity.insert(bevy::camera::visibility::DynamicSkinnedMeshBounds);
            if let Some(materials) = b.materials.as_mut()
                && !b.has_material.contains(e)
            {
                let material = materials.add(bevy::pbr::StandardMaterial {
                    perceptual_roughness: 0.85,
                    reflectance: 0.3,
                    ..Default::default()
                });
                entity.insert(bevy::pbr::MeshMaterial3d(material));
            }
        }
    }
    let anim = CreatureAnimator::new(c.clone(), animator);
    entity.insert((anim.entity_transform(), anim, CreatureRig { creature: c, joints, sockets }));
}
