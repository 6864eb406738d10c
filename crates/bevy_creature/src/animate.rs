//! Driving: the core's [`Animator`] ticks in `FixedUpdate`; its pose is written to the joint
//! entities' `Transform`s, each frame between the last two ticks ([`CreatureInterpolation`]),
//! before transform propagation.

use std::sync::Arc;

use bevy::ecs::prelude::*;
use bevy::ecs::system::SystemParam;
use bevy::math::{Quat, Vec3};
use bevy::time::{Fixed, Time};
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
    /// Flyers: land (wings fold once down) while `true`, take off again when it turns `false`
    /// (see [`Animator::land`]). Other kinds ignore it. The default is `false`: flying.
    pub land: bool,
    /// A point (world) for the head to turn towards, as far as a neck allows (see
    /// [`Animator::look_at`]); `None` (the default) looks ahead, and around while standing.
    pub look_at: Option<Vec3>,
}

/// A control that is not a finite number (NaN, infinite) counts as 0.
impl From<CreatureControl> for Control {
    fn from(c: CreatureControl) -> Control {
        let finite = |x: f32| if x.is_finite() { x } else { 0.0 };
        Control { forward: finite(c.forward), turn: finite(c.turn) }
    }
}

/// Whether creatures are drawn between fixed ticks: on by default (the plugin adds it), a
/// resource you can change at any time.
///
/// The animator ticks on the fixed timestep (60 Hz by default), so on a faster display each
/// pose would stay on screen for two or three frames, and a walking creature would judder.
/// With interpolation on, every frame writes the creature entity's `Transform` and its
/// joints' `Transform`s between the poses of the last two ticks, by how far the frame is into
/// the next tick ([`Time<Fixed>::overstep_fraction`]), as Bevy's fixed-timestep examples do:
/// positions are lerped and rotations nlerped (normalised lerp; ticks are close together).
/// What is drawn is then up to one tick behind the simulation, which keeps moving exactly as
/// without interpolation.
///
/// The interpolation runs in the `RunFixedMainLoop` schedule, right after the fixed loop
/// ([`CreatureSystems::Interpolate`]), so `Update` sees the drawn transforms and `PostUpdate`
/// propagates them. Its cost is per frame: one lerp per joint (the ticks themselves only
/// copy the previous pose, a few hundred bytes per creature, and write no `Transform`s). A
/// frame that repeats the last one (the game paused) writes nothing.
///
/// With interpolation on, the `Transform`s of creatures and joints are what is drawn: read
/// the simulation from [`CreatureAnimator`] ([`CreatureAnimator::pose`],
/// [`CreatureAnimator::entity_transform`]). With it off (or where the resource is missing, as
/// in a bare `World`), each tick writes its pose to the `Transform`s itself, in
/// [`CreatureSystems::Tick`], exactly as the core computes it.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct CreatureInterpolation {
    /// The switch. The default is `true`.
    pub enabled: bool,
}

impl Default for CreatureInterpolation {
    fn default() -> Self {
        CreatureInterpolation { enabled: true }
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
    /// The creature entity's transform (root motion) as of the last tick.
    entity: Transform,
    /// What the joints (as [`CreatureAnimator::joint_local`] gives them) and the entity were
    /// before the last tick, for interpolation; valid where `prev_ok`.
    prev: Vec<creature::Transform>,
    prev_entity: Transform,
    prev_ok: bool,
    /// Set by a teleport: the next tick starts afresh (not interpolated from before).
    jumped: bool,
    /// Centre of mass at rest in the `root` joint's frame.
    com: Vec3,
    /// Whether this state was made by [`CreatureTicks::gather_new`] (next to other creatures').
    gathered: bool,
}

impl CreatureAnimator {
    /// State for `creature`, with `animator` placed where it starts and `pose` made for it.
    #[must_use]
    pub fn new(creature: Arc<Creature>, animator: Animator, pose: Pose) -> CreatureAnimator {
        let root_rest = creature.skeleton.rest_model()[0];
        let com = root_rest.inverse().transform_point3(creature::quality::centre_of_mass(&creature));
        let root_local = pose.local[0];
        let entity = entity_transform(&animator);
        let prev = pose.local.clone();
        CreatureAnimator {
            creature,
            animator,
            pose,
            root_local,
            entity,
            prev,
            prev_entity: entity,
            prev_ok: false,
            jumped: false,
            com,
            gathered: false,
        }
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

    /// The creature entity's transform as of the last tick (the root motion): on the ground
    /// under the creature, facing its heading. With [`CreatureInterpolation`] on, the entity's
    /// `Transform` is drawn between this and the one before.
    #[must_use]
    pub fn entity_transform(&self) -> Transform {
        self.entity
    }

    /// Moves the creature to `position` (its `y` is ignored) facing `yaw` (radians about
    /// `+y`, 0 facing `+z`), at rest with its feet planted on `ground`. The entity's
    /// `Transform` follows on the next tick; setting that `Transform` yourself does not move
    /// the creature.
    ///
    /// The jump is not interpolated: from that tick on the creature is drawn at its new place.
    pub fn teleport<G: Ground + ?Sized>(&mut self, ground: &G, position: Vec3, yaw: f32) {
        self.animator.position = position.with_y(0.0);
        self.animator.yaw = yaw;
        self.animator.reset(&self.creature, ground);
        self.jumped = true;
    }

    /// The local transform of joint `i` as its entity takes it (the `root` joint relative to
    /// the creature entity, the others relative to their parent joint).
    fn joint_local(&self, i: usize) -> creature::Transform {
        if i == 0 { self.root_local } else { self.pose.local[i] }
    }

    /// The entity's and the joints' transforms `alpha` of the way from before the last tick to
    /// after it (all after it where there is no valid before).
    fn drawn_entity(&self, alpha: f32) -> Transform {
        if self.prev_ok { lerp(self.prev_entity, self.entity, alpha) } else { self.entity }
    }

    fn drawn_joint(&self, i: usize, alpha: f32) -> creature::Transform {
        let now = self.joint_local(i);
        if self.prev_ok {
            let was = self.prev[i];
            creature::Transform {
                translation: was.translation.lerp(now.translation, alpha),
                rotation: was.rotation.lerp(now.rotation, alpha),
            }
        } else {
            now
        }
    }

    /// One fixed step of `step` seconds: ticks the animator and computes the entity's root
    /// motion; with `record`, first keeps the current state for interpolation.
    pub(crate) fn tick<G: Ground + ?Sized>(&mut self, ground: &G, control: Control, step: f32, record: bool) {
        if step.is_nan() || step <= 0.0 {
            return;
        }
        let record = record && !self.jumped;
        self.jumped = false;
        if record {
            self.prev.copy_from_slice(&self.pose.local);
            self.prev[0] = self.root_local;
            self.prev_entity = self.entity;
        }
        self.prev_ok = record;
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
        self.entity.translation = at;
        self.entity.rotation = l0.rotation;
    }
}

/// The transform of a creature entity standing where `a` has it.
fn entity_transform(a: &Animator) -> Transform {
    Transform::from_translation(a.position.with_y(a.ground_height())).with_rotation(Quat::from_rotation_y(a.yaw))
}

fn lerp(a: Transform, b: Transform, s: f32) -> Transform {
    Transform {
        translation: a.translation.lerp(b.translation, s),
        rotation: a.rotation.lerp(b.rotation, s),
        scale: b.scale,
    }
}

/// The plugin's system sets.
#[derive(SystemSet, Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CreatureSystems {
    /// In `FixedUpdate`: animators tick. Order your systems that set [`CreatureControl`]
    /// before it, and those that read [`CreatureAnimator`] after it. With
    /// [`CreatureInterpolation`] off, it also writes the root motion to the creature
    /// entities' `Transform`s and the poses to their joints'.
    Tick,
    /// In `RunFixedMainLoop`, after the fixed loop
    /// (`RunFixedMainLoopSystems::AfterFixedMainLoop`), with [`CreatureInterpolation`] on:
    /// the creature entities' and joints' `Transform`s drawn between the last two ticks.
    /// Order a camera that follows a creature after it.
    Interpolate,
}

/// What [`tick_creatures`] reads and writes: the creatures (animator, control, root-motion
/// `Transform`), their joint entities' `Transform`s, and [`CreatureInterpolation`].
#[derive(SystemParam)]
pub struct CreatureTicks<'w, 's> {
    interpolation: Option<Res<'w, CreatureInterpolation>>,
    creatures: Query<
        'w,
        's,
        (&'static mut CreatureAnimator, &'static CreatureControl, &'static mut Transform),
        Without<CreatureJoint>,
    >,
    joints: Query<'w, 's, (&'static CreatureJoint, &'static mut Transform)>,
}

/// Ticks every creature once by `step` seconds on `ground` and writes its pose to its joint
/// entities. The plugin's own `FixedUpdate` system calls this with the [`CreatureGround`]
/// resource; call it from your own system to use a ground that needs the ECS, after adding
/// [`CreaturePlugin::without_tick`](crate::CreaturePlugin::without_tick):
///
/// ```
/// use bevy::prelude::*;
/// use bevy_creature::creature::{ground::Hit, Ground};
/// use bevy_creature::{CreatureSystems, CreatureTicks, tick_creatures};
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
/// fn tick_on_physics(time: Res<Time>, mut creatures: CreatureTicks) {
///     let platforms = [(Vec3::new(3.0, 0.2, 0.0), 1.0)];
///     tick_creatures(&Raycast(&platforms), time.delta_secs(), &mut creatures);
/// }
///
/// App::new().add_systems(FixedUpdate, tick_on_physics.in_set(CreatureSystems::Tick));
/// ```
///
/// Creatures tick in parallel (where Bevy's compute task pool has threads). With
/// [`CreatureInterpolation`] on, that is all (each frame draws them); with it off, their
/// joints are then written in a second parallel pass over the joint entities: a tick cannot
/// reach other entities' components from a parallel task, and the joints of a creature sit
/// together in their table, so the pass looks a creature up once a run of its joints, not
/// once a joint.
pub fn tick_creatures<G: Ground + Sync + ?Sized>(ground: &G, step: f32, ticks: &mut CreatureTicks) {
    ticks.gather_new();
    let interpolate = ticks.interpolation.as_ref().is_some_and(|i| i.enabled);
    ticks.creatures.par_iter_mut().for_each(|(mut anim, control, mut transform)| {
        if control.land {
            anim.animator.land();
        } else {
            anim.animator.take_off();
        }
        anim.animator.look_at(control.look_at);
        anim.tick(ground, (*control).into(), step, interpolate);
        if !interpolate
            && (transform.translation != anim.entity.translation || transform.rotation != anim.entity.rotation)
        {
            transform.translation = anim.entity.translation;
            transform.rotation = anim.entity.rotation;
        }
    });
    if interpolate {
        return;
    }
    let creatures = &ticks.creatures;
    write_joints(&mut ticks.joints, |e| creatures.get(e).ok().map(|(a, ..)| a), |a, i| a.joint_local(i));
}

/// Writes every joint entity's `Transform` from its creature's animator (`local` of the
/// animator and the joint's index), in one parallel pass over the joint entities: the joints
/// of a creature sit together in their table, so `animator` is asked once a run of them.
fn write_joints<'a>(
    joints: &mut Query<(&CreatureJoint, &mut Transform)>,
    animator: impl Fn(Entity) -> Option<&'a CreatureAnimator> + Sync,
    local: impl Fn(&CreatureAnimator, usize) -> creature::Transform + Sync,
) {
    joints.par_iter_mut().for_each_init(
        || (Entity::PLACEHOLDER, None),
        |cache: &mut (Entity, Option<&'a CreatureAnimator>), (joint, mut t)| {
            if cache.0 != joint.creature {
                *cache = (joint.creature, animator(joint.creature));
            }
            if let Some(a) = cache.1
                && usize::from(joint.index) < a.prev.len()
            {
                write(&mut t, local(a, usize::from(joint.index)));
            }
        },
    );
}

impl CreatureTicks<'_, '_> {
    /// Moves the runtime state of creatures spawned since the last tick next to each other.
    ///
    /// Spawning makes a creature's animator and pose among the allocations of its build, mesh
    /// and entities, so the state of creatures spawned together ends up pages apart, and a
    /// tick of many creatures pays cache and TLB misses for the scatter (about a third more
    /// time for 1,000 walkers, measured). Copied here in one go (all copies made
    /// before any original is freed, so no copy takes an original's place) they lie side by
    /// side, as they would in a game loop that made them together. Nothing changes but where
    /// the state lives.
    fn gather_new(&mut self) {
        let fresh: Vec<CreatureAnimator> = self
            .creatures
            .iter()
            .filter(|(a, ..)| !a.gathered)
            .map(|(a, ..)| CreatureAnimator { gathered: true, ..a.clone() })
            .collect();
        if fresh.is_empty() {
            return;
        }
        let mut fresh = fresh.into_iter();
        for (mut anim, ..) in &mut self.creatures {
            if !anim.gathered
                && let Some(copy) = fresh.next()
            {
                *anim = copy;
            }
        }
    }
}

/// Writes `l` into `t`, without comparing first: the first spine joint moves every tick
/// (breathing, flapping, swimming) and nearly every joint hangs below it, so nearly the whole
/// hierarchy propagates each tick anyway, and a blind write does not wait for the old value.
fn write(t: &mut Mut<Transform>, l: creature::Transform) {
    t.translation = l.translation;
    t.rotation = l.rotation;
}

/// The creature entities and their joints as the interpolation writes them.
type Drawn<'w, 's> = Query<'w, 's, (&'static CreatureAnimator, &'static mut Transform), Without<CreatureJoint>>;

/// The plugin's interpolation ([`CreatureInterpolation`]): every creature entity and joint
/// drawn `overstep_fraction` of the way from before the last tick to after it.
pub(crate) fn interpolate(
    time: Res<Time<Fixed>>,
    mut last: Local<Option<(std::time::Duration, std::time::Duration)>>,
    mut creatures: Drawn,
    mut joints: Query<(&CreatureJoint, &mut Transform)>,
) {
    // A frame with no tick and no time gone by (a paused game) would write what is there.
    let now = (time.elapsed(), time.overstep());
    if last.replace(now) == Some(now) {
        return;
    }
    let alpha = time.overstep_fraction().clamp(0.0, 1.0);
    creatures.par_iter_mut().for_each(|(anim, mut t)| {
        let d = anim.drawn_entity(alpha);
        t.translation = d.translation;
        t.rotation = d.rotation;
    });
    let creatures = &creatures;
    write_joints(&mut joints, |e| creatures.get(e).ok().map(|(a, _)| a), |a, i| a.drawn_joint(i, alpha));
}

/// The plugin's tick: every creature on the [`CreatureGround`].
pub(crate) fn tick(time: Res<Time>, ground: Res<CreatureGround>, mut ticks: CreatureTicks) {
    use crate::ground::Source;
    let step = time.delta_secs();
    // Specialised for the built-in grounds, so their rays inline into the animator.
    match &ground.0 {
        Source::Flat(g) => tick_creatures(g, step, &mut ticks),
        Source::Field(g) => tick_creatures(&**g, step, &mut ticks),
        Source::Custom(g) => tick_creatures(&**g, step, &mut ticks),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spawn::{CreatureGenome, CreatureRig, build_creature};
    use bevy::ecs::system::RunSystemOnce;
    use creature::{Flat, Kind};

    /// A world of creatures of every kind, walking and turning, on a two-thread pool (so the
    /// parallel passes really split).
    fn world() -> (World, Vec<Entity>) {
        bevy::tasks::ComputeTaskPool::get_or_init(|| bevy::tasks::TaskPoolBuilder::new().num_threads(2).build());
        let mut world = World::new();
        world.init_resource::<CreatureGround>();
        world.add_observer(build_creature);
        let mut spawned = Vec::new();
        for (k, kind) in Kind::ALL.into_iter().enumerate() {
            for seed in 0..4 {
                let at = Transform::from_xyz(3.0 * seed as f32, 0.0, 3.0 * k as f32);
                let e = world.spawn((CreatureGenome::sample(kind, seed), at)).id();
                let speed = world.get::<CreatureRig>(e).unwrap().creature.speed;
                *world.get_mut::<CreatureControl>(e).unwrap() =
                    CreatureControl { forward: 0.7 * speed, turn: 0.3, land: false, look_at: None };
                spawned.push(e);
            }
        }
        world.flush();
        (world, spawned)
    }

    fn tick(world: &mut World) {
        world.run_system_once(|mut t: CreatureTicks| tick_creatures(&Flat::default(), 1.0 / 60.0, &mut t)).unwrap();
    }

    #[test]
    fn every_joint_takes_its_creatures_pose() {
        let (mut world, spawned) = world();
        for _ in 0..60 {
            tick(&mut world);
        }
        for &e in &spawned {
            let a = world.get::<CreatureAnimator>(e).unwrap();
            assert_eq!(a.animator().ticks(), 60);
            let joints = &world.get::<CreatureRig>(e).unwrap().joints;
            for (i, &j) in joints.iter().enumerate() {
                let t = world.get::<Transform>(j).unwrap();
                let want = a.joint_local(i);
                assert_eq!((t.translation, t.rotation), (want.translation, want.rotation), "joint {i}");
            }
            assert_eq!(*world.get::<Transform>(e).unwrap(), a.entity_transform());
        }
    }

    #[test]
    fn non_finite_controls_count_as_zero() {
        let c: Control =
            CreatureControl { forward: f32::NAN, turn: f32::NEG_INFINITY, land: false, look_at: None }.into();
        assert_eq!(c, Control::default());
        let c: Control = CreatureControl { forward: 1.5, turn: -0.5, land: false, look_at: None }.into();
        assert_eq!(c, Control { forward: 1.5, turn: -0.5 });
    }

    #[test]
    fn new_creatures_state_is_gathered_once() {
        let (mut world, spawned) = world();
        let at = |world: &World| -> Vec<usize> {
            let a = |e| world.get::<CreatureAnimator>(e).unwrap();
            spawned.iter().map(|&e| a(e).pose().local.as_ptr() as usize).collect()
        };
        let spawned_at = at(&world);
        tick(&mut world);
        let first = at(&world);
        // Every creature's state moved on its first tick, and stays put afterwards.
        assert!(spawned_at.iter().zip(&first).all(|(a, b)| a != b));
        for _ in 0..5 {
            tick(&mut world);
        }
        assert_eq!(at(&world), first);
    }
}
