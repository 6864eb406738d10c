//! Driving: the core's [`Animator`] ticks in `FixedUpdate` and its pose is written to the
//! joint entities' `Transform`s, before transform propagation.

use std::sync::Arc;

use bevy::ecs::prelude::*;
use bevy::math::{Quat, Vec3};
use bevy::time::Time;
use bevy::transform::components::Transform;
use creature::{Animator, Control, Creature, Ground, Pose};

use crate::ground::CreatureGround;
use crate::spawn::CreatureJoint;

/// What a creature is asked to do, the only input: set it from your game's controls or AI.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct CreatureControl {
    /// Forward speed in metres per second (negative counts as 0). A creature's natural top
    /// speed is [`Creature::speed`]. The default is 0.
    pub forward: f32,
    /// Turn rate in radians per second, positive to the left (counter-clockwise seen from
    /// above). The default is 0.
    pub turn: f32,
}

impl From<CreatureControl> for Control {
    fn from(c: CreatureControl) -> Control {
        Control { forward: c.forward, turn: c.turn }
    }
}

/// The runtime state of one creature: the core [`Animator`] and the [`Pose`] it writes.
#[derive(Component, Clone, Debug)]
pub struct CreatureAnimator {
    creature: Arc<Creature>,
    animator: Animator,
    pose: Pose,
    /// The `root` joint relative to the creature entity (whose transform is the root motion).
    root_local: creature::Transform,
    /// Centre of mass at rest in the `root` joint's frame.
    com: Vec3,
}

impl CreatureAnimator {
    /// State for `creature`, with `animator` placed where it starts and `pose` made for it.
    #[must_use]
    pub fn new(creature: Arc<Creature>, animator: Animator, pose: Pose) -> CreatureAnimator {
        let root_rest = creature.skeleton.rest_model()[0];
        let com = root_rest.inverse().transform_point3(creature::quality::centre_of_mass(&creature));
        let root_local = pose.local[0];
        CreatureAnimator { creature, animator, pose, root_local, com }
    }

    /// The creature it animates.
    #[must_use]
    pub fn creature(&self) -> &Arc<Creature> {
        &self.creature
    }

    /// The core animator: position, heading, ticks, foot states.
    #[must_use]
    pub fn animator(&self) -> &Animator {
        &self.animator
    }

    /// The pose of the last tick (world transforms are in Bevy's world space).
    #[must_use]
    pub fn pose(&self) -> &Pose {
        &self.pose
    }

    /// The `root` joint relative to the creature entity, as written to the `root` entity.
    #[must_use]
    pub fn root_local(&self) -> creature::Transform {
        self.root_local
    }

    /// The centre of mass of the body at rest, in the `root` joint's frame: `pose().world[0]`
    /// takes it to world space.
    #[must_use]
    pub fn centre_of_mass(&self) -> Vec3 {
        self.com
    }

    /// The creature entity's transform: on the ground under the creature, facing its heading.
    #[must_use]
    pub fn entity_transform(&self) -> Transform {
        Transform::from_translation(self.animator.position.with_y(self.animator.ground_height()))
            .with_rotation(Quat::from_rotation_y(self.animator.yaw))
    }

    /// Moves the creature to `position` (its `y` is ignored) facing `yaw` (radians about
    /// `+y`, 0 facing `+z`), at rest with its feet planted on `ground`. The entity's
    /// `Transform` follows on the next tick; setting that `Transform` yourself does not move
    /// the creature.
    pub fn teleport<G: Ground + ?Sized>(&mut self, ground: &G, position: Vec3, yaw: f32) {
        self.animator.position = position.with_y(0.0);
        self.animator.yaw = yaw;
        self.animator.reset(&self.creature, ground);
    }

    /// One fixed step of `step` seconds: ticks the animator and writes the entity's root motion
    /// into `transform`.
    pub fn tick<G: Ground + ?Sized>(&mut self, ground: &G, control: Control, step: f32, transform: &mut Transform) {
        if step.is_nan() || step <= 0.0 {
            return;
        }
        self.animator.step = step;
        self.animator.tick(&self.creature, ground, control, &mut self.pose);
        // The root joint's pose is the root motion (position, heading) raised by the body's
        // height and bob: the entity takes the first, the `root` joint keeps the rest.
        let l0 = self.pose.local[0];
        let at = l0.translation.with_y(self.animator.ground_height());
        self.root_local = creature::Transform {
            translation: l0.rotation.inverse() * (l0.translation - at),
            rotation: bevy::math::Quat::IDENTITY,
        };
        if transform.translation != at || transform.rotation != l0.rotation {
            transform.translation = at;
            transform.rotation = l0.rotation;
        }
    }
}

/// The plugin's system sets, in `FixedUpdate`, in this order.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CreatureSystems {
    /// Animators tick (root motion written to the creature entities).
    Tick,
    /// Poses written to the joint entities.
    WriteJoints,
}

/// The creatures [`tick_creatures`] drives.
pub type CreatureTickQuery<'w, 's> =
    Query<'w, 's, (&'static mut CreatureAnimator, &'static CreatureControl, &'static mut Transform)>;

/// Ticks every creature once by `step` seconds on `ground` (in parallel where the app has the
/// `multi_threaded` feature). The plugin's own `FixedUpdate` system calls this with the
/// [`CreatureGround`] resource; call it from your own system to use a ground that needs the
/// ECS, after adding [`CreaturePlugin::without_tick`](crate::CreaturePlugin::without_tick):
///
/// ```
/// use bevy::prelude::*;
/// use bevy_creature::creature::{ground::Hit, Ground};
/// use bevy_creature::{CreatureSystems, CreatureTickQuery, tick_creatures};
///
/// /// Stand-in for a physics engine's ray cast (e.g. a `SpatialQuery` system parameter).
/// struct Raycast<'a>(&'a [(Vec3, f32)]);
/// impl Ground for Raycast<'_> {
///     fn ray_down(&self, from: Vec3) -> Option<Hit> {
///         // Highest platform under the ray, as a physics query would answer.
///         let y = self.0.iter().filter(|(c, r)| c.xz().distance(from.xz()) < *r).map(|(c, _)| c.y).fold(0.0, f32::max);
///         (from.y >= y).then(|| Hit { point: from.with_y(y), normal: Vec3::Y })
///     }
/// }
///
/// fn tick_on_physics(time: Res<Time>, mut creatures: CreatureTickQuery) {
///     let platforms = [(Vec3::new(3.0, 0.2, 0.0), 1.0)];
///     tick_creatures(&Raycast(&platforms), time.delta_secs(), &mut creatures);
/// }
///
/// App::new().add_systems(FixedUpdate, tick_on_physics.in_set(CreatureSystems::Tick));
/// ```
pub fn tick_creatures<G: Ground + Sync + ?Sized>(ground: &G, step: f32, creatures: &mut CreatureTickQuery) {
    creatures.par_iter_mut().for_each(|(mut anim, control, mut transform)| {
        anim.tick(ground, (*control).into(), step, &mut transform);
    });
}

/// The plugin's tick: every creature on the [`CreatureGround`].
pub(crate) fn tick(time: Res<Time>, ground: Res<CreatureGround>, mut creatures: CreatureTickQuery) {
    use crate::ground::Source;
    let step = time.delta_secs();
    // Specialised for the built-in grounds, so their rays inline into the animator.
    match &ground.0 {
        Source::Flat(g) => tick_creatures(g, step, &mut creatures),
        Source::Field(g) => tick_creatures(&**g, step, &mut creatures),
        Source::Custom(g) => tick_creatures(&**g, step, &mut creatures),
    }
}

/// Writes each joint entity's `Transform` from its creature's pose. Joints of a creature are
/// spawned together, so they sit together in the table: the creature is looked up once a run
/// of joints, not once a joint. Unchanged joints are not touched, so they do not propagate.
pub(crate) fn write_joints(anims: Query<&CreatureAnimator>, mut joints: Query<(&CreatureJoint, &mut Transform)>) {
    joints.par_iter_mut().for_each_init(
        || (Entity::PLACEHOLDER, None),
        |cache: &mut (Entity, Option<&CreatureAnimator>), (joint, mut t)| {
            if cache.0 != joint.creature {
                *cache = (joint.creature, anims.get(joint.creature).ok());
            }
            let Some(a) = cache.1 else { return };
            let i = usize::from(joint.index);
            let l = if i == 0 { a.root_local } else { a.pose.local[i] };
            if t.translation != l.translation || t.rotation != l.rotation {
                t.translation = l.translation;
                t.rotation = l.rotation;
            }
        },
    );
}
