//! Driving: the core's [`AnimatorBatch`] ticks every creature in `FixedUpdate`; the poses are
//! written to the joint entities' `Transform`s, each frame between the last two ticks ([`CreatureInterpolation`]),
//! before transform propagation.

use std::sync::Arc;

use bevy::ecs::lifecycle::HookContext;
use bevy::ecs::prelude::*;
use bevy::ecs::system::SystemParam;
use bevy::ecs::world::DeferredWorld;
use bevy::math::{Affine3A, Quat, Vec3};
use bevy::tasks::ComputeTaskPool;
use bevy::time::{Fixed, Time};
use bevy::transform::components::Transform;
use creature::anim::Instance;
use creature::anim::feet::Foot;
use creature::{Animator, AnimatorBatch, Control, Creature, Ground};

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
/// the simulation from [`CreatureBatch::pose`] and [`CreatureAnimator::entity_transform`].
/// With it off (or where the resource is missing, as in a bare `World`), each tick writes its
/// pose to the `Transform`s itself, in [`CreatureSystems::Tick`], exactly as the core
/// computes it.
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

/// Every creature's animator state, side by side: the core's [`AnimatorBatch`], a resource
/// (the plugin adds it). Each creature entity's [`CreatureAnimator`] names its place in it.
///
/// The batch keeps the state of creatures of one skeleton layout in a few contiguous arrays,
/// so a tick of many creatures streams through memory, and it ticks them in runs of
/// [`creature::anim::batch::CHUNK`] on Bevy's compute task pool. The poses are the bits a
/// single [`Animator`] gives (tested in the core).
///
/// Read a creature's state through it:
///
/// ```
/// # use bevy::prelude::*;
/// # use bevy_creature::prelude::*;
/// fn report(batch: Res<CreatureBatch>, creatures: Query<&CreatureAnimator>) {
///     for anim in &creatures {
///         let animator = batch.animator(anim); // position, heading, ticks, gait
///         let head = batch.pose(anim).world.last(); // world transforms, one per joint
///         let planted = batch.feet(anim).iter().filter(|f| !f.stepping).count();
///         info!("at {} with {planted} feet down", animator.position);
///     }
/// }
/// ```
///
/// A creature enters the batch when its [`CreatureAnimator`] is inserted and leaves it when
/// that is removed or replaced (the entity despawned, the genome removed or changed).
#[derive(Resource, Debug, Default)]
pub struct CreatureBatch {
    batch: AnimatorBatch,
}

/// A creature's pose of the last tick, borrowed from the [`CreatureBatch`]: one transform per
/// joint, indexed as [`Creature::skeleton`].
#[derive(Clone, Copy, Debug)]
pub struct CreaturePose<'a> {
    /// Parent-relative transforms (the `root` joint's is the root motion: world position and
    /// heading, raised by the body's height).
    pub local: &'a [creature::Transform],
    /// World transforms (in Bevy's world space).
    pub world: &'a [Affine3A],
}

impl CreatureBatch {
    /// The core batch, for reading (creatures by their [`CreatureAnimator::instance`]).
    #[must_use]
    pub fn batch(&self) -> &AnimatorBatch {
        &self.batch
    }

    /// Creatures in the batch.
    #[must_use]
    pub fn len(&self) -> usize {
        self.batch.len()
    }

    /// Whether the batch has no creatures.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.batch.is_empty()
    }

    /// Whether `anim`'s creature is in this batch (it is, for a creature entity of the world
    /// this resource belongs to).
    #[must_use]
    pub fn contains(&self, anim: &CreatureAnimator) -> bool {
        anim.id_in(&self.batch).is_some()
    }

    fn id(&self, anim: &CreatureAnimator) -> Instance {
        anim.id_in(&self.batch).unwrap_or_else(|| {
            panic!("this CreatureAnimator is not in this CreatureBatch (not inserted yet, or of another world)")
        })
    }

    /// The core animator of `anim`'s creature: position, heading, ticks, gait. Its arrays live
    /// in the batch: read the feet with [`CreatureBatch::feet`].
    ///
    /// # Panics
    /// If the creature is not in this batch (see [`CreatureBatch::contains`]); so for the
    /// other accessors.
    #[must_use]
    pub fn animator(&self, anim: &CreatureAnimator) -> &Animator {
        self.batch.animator(self.id(anim))
    }

    /// The pose of `anim`'s creature as of the last tick (world transforms in Bevy's world
    /// space). With [`CreatureInterpolation`] on, the joints' `Transform`s are drawn between
    /// this pose and the one before.
    #[must_use]
    pub fn pose(&self, anim: &CreatureAnimator) -> CreaturePose<'_> {
        let id = self.id(anim);
        CreaturePose { local: self.batch.local(id), world: self.batch.world(id) }
    }

    /// The walking feet of `anim`'s creature, as [`Animator::feet`].
    #[must_use]
    pub fn feet(&self, anim: &CreatureAnimator) -> &[Foot] {
        self.batch.feet(self.id(anim))
    }

    /// Moves `anim`'s creature to `position` (its `y` is ignored) facing `yaw` (radians about
    /// `+y`, 0 facing `+z`), at rest with its feet planted on `ground`. The entity's
    /// `Transform` follows on the next tick; setting that `Transform` yourself does not move
    /// the creature.
    ///
    /// The jump is not interpolated: from that tick on the creature is drawn at its new place.
    pub fn teleport<G: Ground + ?Sized>(&mut self, anim: &mut CreatureAnimator, ground: &G, position: Vec3, yaw: f32) {
        let id = self.id(anim);
        self.batch.teleport(id, ground, position, yaw);
        anim.jumped = true;
    }
}

/// A creature entity's place in the [`CreatureBatch`], and what the plugin keeps beside it:
/// the root motion and, for interpolation, the pose before the last tick.
///
/// It is made by spawning (a [`CreatureGenome`](crate::CreatureGenome)); inserting it puts
/// its animator into the batch, removing or replacing it takes it out.
#[derive(Component, Debug)]
#[component(on_insert = enter_batch, on_discard = leave_batch)]
pub struct CreatureAnimator {
    creature: Arc<Creature>,
    /// Where the creature is in the batch, once inserted.
    instance: Option<Instance>,
    /// The animator, until the component is inserted and it moves into the batch.
    pending: Option<Box<Animator>>,
    /// The `root` joint relative to the creature entity (whose transform is the root motion).
    root_local: creature::Transform,
    /// The creature entity's transform (root motion) as of the last tick.
    entity: Transform,
    /// What the joints (as their entities take them) and the entity were before the last
    /// tick, for interpolation; valid where `prev_ok`.
    prev: Vec<creature::Transform>,
    prev_entity: Transform,
    prev_ok: bool,
    /// Set by a teleport: the next tick starts afresh (not interpolated from before).
    jumped: bool,
    /// Centre of mass at rest in the `root` joint's frame.
    com: Vec3,
}

/// Hook: a [`CreatureAnimator`] inserted moves its animator into the [`CreatureBatch`].
fn enter_batch(mut world: DeferredWorld, ctx: HookContext) {
    let Some(mut anim) = world.get_mut::<CreatureAnimator>(ctx.entity) else { return };
    let Some(animator) = anim.pending.take() else { return };
    let creature = anim.creature.clone();
    let Some(mut batch) = world.get_resource_mut::<CreatureBatch>() else {
        panic!("no CreatureBatch resource: add CreaturePlugin (or init_resource::<CreatureBatch>()) first");
    };
    let id = batch.batch.add_animator(creature, *animator);
    if let Some(mut anim) = world.get_mut::<CreatureAnimator>(ctx.entity) {
        anim.instance = Some(id);
    }
}

/// Hook: a [`CreatureAnimator`] removed or replaced takes its creature out of the batch.
fn leave_batch(mut world: DeferredWorld, ctx: HookContext) {
    let Some(id) = world.get::<CreatureAnimator>(ctx.entity).and_then(|a| a.instance) else { return };
    if let Some(mut batch) = world.get_resource_mut::<CreatureBatch>() {
        batch.batch.remove(id);
    }
}

impl CreatureAnimator {
    /// State for `creature`, whose `animator` is placed where it starts (at rest, feet
    /// planted): it joins the batch when inserted.
    pub(crate) fn new(creature: Arc<Creature>, animator: Animator) -> CreatureAnimator {
        let root_rest = creature.skeleton.rest_model()[0];
        let com = root_rest.inverse().transform_point3(creature::quality::centre_of_mass(&creature));
        let prev = creature.skeleton.rest.clone();
        let root_local = prev[0];
        let entity = entity_transform(&animator);
        CreatureAnimator {
            creature,
            instance: None,
            pending: Some(Box::new(animator)),
            root_local,
            entity,
            prev,
            prev_entity: entity,
            prev_ok: false,
            jumped: false,
            com,
        }
    }

    /// The creature it animates.
    #[must_use]
    pub fn creature(&self) -> &Arc<Creature> {
        &self.creature
    }

    /// The creature's handle in the [`CreatureBatch`]'s [`AnimatorBatch`] (`None` only before
    /// the component is inserted).
    #[must_use]
    pub fn instance(&self) -> Option<Instance> {
        self.instance
    }

    /// Its handle, where its creature is in `batch`.
    fn id_in(&self, batch: &AnimatorBatch) -> Option<Instance> {
        self.instance.filter(|&id| batch.contains(id))
    }

    /// The `root` joint relative to the creature entity, as written to the `root` entity.
    #[must_use]
    pub fn root_local(&self) -> creature::Transform {
        self.root_local
    }

    /// The centre of mass of the body at rest, in the `root` joint's frame: the pose's
    /// `world[0]` takes it to world space.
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

    /// The local transform of joint `i` as its entity takes it (the `root` joint relative to
    /// the creature entity, the others relative to their parent joint), from the pose's
    /// `local`.
    fn joint_local(&self, local: &[creature::Transform], i: usize) -> creature::Transform {
        if i == 0 { self.root_local } else { local[i] }
    }

    /// The entity's and the joints' transforms `alpha` of the way from before the last tick to
    /// after it (all after it where there is no valid before).
    fn drawn_entity(&self, alpha: f32) -> Transform {
        if self.prev_ok { lerp(self.prev_entity, self.entity, alpha) } else { self.entity }
    }

    fn drawn_joint(&self, local: &[creature::Transform], i: usize, alpha: f32) -> creature::Transform {
        let now = self.joint_local(local, i);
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

    /// Before a tick: keeps the current state for interpolation where `record` (and the
    /// creature did not jump).
    fn before_tick(&mut self, local: &[creature::Transform], record: bool) {
        let record = record && !self.jumped;
        self.jumped = false;
        if record {
            self.prev.copy_from_slice(local);
            self.prev[0] = self.root_local;
            self.prev_entity = self.entity;
        }
        self.prev_ok = record;
    }

    /// After a tick: the entity's root motion from the new pose and ground height.
    fn after_tick(&mut self, local: &[creature::Transform], ground_height: f32) {
        // The root joint's pose is the root motion (position, heading) raised by the body's
        // height and bob: the entity takes the first, the `root` joint keeps the rest.
        let l0 = local[0];
        let at = l0.translation.with_y(ground_height);
        self.root_local = creature::Transform {
            translation: l0.rotation.inverse() * (l0.translation - at),
            rotation: Quat::IDENTITY,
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

/// What [`tick_creatures`] reads and writes: the [`CreatureBatch`], the creatures (animator,
/// control, root-motion `Transform`), their joint entities' `Transform`s, and
/// [`CreatureInterpolation`].
#[derive(SystemParam)]
pub struct CreatureTicks<'w, 's> {
    interpolation: Option<Res<'w, CreatureInterpolation>>,
    batch: ResMut<'w, CreatureBatch>,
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
/// The [`CreatureBatch`] ticks in runs of creatures of one layout, in parallel on Bevy's
/// compute task pool (where it has threads); the poses are the same bits whatever the
/// threads. The entities' root motion is then computed in a parallel pass over the creature
/// entities. With [`CreatureInterpolation`] on, that is all (each frame draws them); with it
/// off, their joints are then written in a parallel pass over the joint entities: the joints
/// of a creature sit together in their table, so the pass looks a creature up once a run of
/// its joints, not once a joint.
///
/// A `step` that is not a positive number ticks nothing; the controls are taken all the same.
pub fn tick_creatures<G: Ground + Sync + ?Sized>(ground: &G, step: f32, ticks: &mut CreatureTicks) {
    let interpolate = ticks.interpolation.as_ref().is_some_and(|i| i.enabled);
    let ticking = step > 0.0;
    // What each creature is asked to do, into the batch.
    let batch = &mut ticks.batch.batch;
    for (anim, control, _) in &ticks.creatures {
        let Some(id) = anim.id_in(batch) else { continue };
        batch.set_control(id, (*control).into());
        if control.land {
            batch.land(id);
        } else {
            batch.take_off(id);
        }
        batch.look_at(id, control.look_at);
        if ticking {
            batch.set_step(id, step);
        }
    }
    if ticking {
        {
            let batch = &ticks.batch.batch;
            ticks.creatures.par_iter_mut().for_each(|(mut anim, ..)| {
                if let Some(id) = anim.id_in(batch) {
                    anim.before_tick(batch.local(id), interpolate);
                }
            });
        }
        tick_batch(&mut ticks.batch.batch, ground);
    }
    let batch = &ticks.batch.batch;
    ticks.creatures.par_iter_mut().for_each(|(mut anim, _, mut transform)| {
        let Some(id) = anim.id_in(batch) else { return };
        if ticking {
            anim.after_tick(batch.local(id), batch.animator(id).ground_height());
        }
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
    write_joints(
        &mut ticks.joints,
        |e| in_batch(batch, creatures.get(e).ok().map(|(a, ..)| a)),
        |(a, local), i| a.joint_local(local, i),
    );
}

/// One tick of the whole batch: its runs as tasks on Bevy's compute pool (on this thread
/// where there is no pool, or one run).
fn tick_batch<G: Ground + Sync + ?Sized>(batch: &mut AnimatorBatch, ground: &G) {
    let runs = batch.runs();
    match ComputeTaskPool::try_get() {
        Some(pool) if runs.len() > 1 && pool.thread_num() > 1 => {
            pool.scope(|s| {
                for run in runs {
                    s.spawn(async move { run.tick(ground) });
                }
            });
        }
        _ => runs.into_iter().for_each(|run| run.tick(ground)),
    }
}

/// `anim` with its pose's local transforms, where its creature is in `batch`.
fn in_batch<'a>(batch: &'a AnimatorBatch, anim: Option<&'a CreatureAnimator>) -> Option<Posed<'a>> {
    let a = anim?;
    let id = a.id_in(batch)?;
    Some((a, batch.local(id)))
}

/// A creature as the joint pass reads it: its animator and its pose's local transforms.
type Posed<'a> = (&'a CreatureAnimator, &'a [creature::Transform]);

/// Writes every joint entity's `Transform` from its creature (`local` of the creature and the
/// joint's index), in one parallel pass over the joint entities: the joints of a creature sit
/// together in their table, so `creature` is asked once a run of them.
fn write_joints<'a>(
    joints: &mut Query<(&CreatureJoint, &mut Transform)>,
    creature: impl Fn(Entity) -> Option<Posed<'a>> + Sync,
    local: impl Fn(Posed<'a>, usize) -> creature::Transform + Sync,
) {
    joints.par_iter_mut().for_each_init(
        || (Entity::PLACEHOLDER, None),
        |cache: &mut (Entity, Option<Posed<'a>>), (joint, mut t)| {
            if cache.0 != joint.creature {
                *cache = (joint.creature, creature(joint.creature));
            }
            if let Some(posed) = cache.1
                && usize::from(joint.index) < posed.1.len()
            {
                write(&mut t, local(posed, usize::from(joint.index)));
            }
        },
    );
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
    batch: Res<CreatureBatch>,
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
    let (creatures, batch) = (&creatures, &batch.batch);
    write_joints(
        &mut joints,
        |e| in_batch(batch, creatures.get(e).ok().map(|(a, _)| a)),
        |(a, local), i| a.drawn_joint(local, i, alpha),
    );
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
    use crate::spawn::{CreatureGenome, CreatureRig, build_creature, remove_creature};
    use bevy::ecs::system::RunSystemOnce;
    use creature::{Flat, Kind, Pose};

    /// A world of creatures of every kind, walking and turning, on a two-thread pool (so the
    /// parallel passes really split).
    fn world() -> (World, Vec<Entity>) {
        bevy::tasks::ComputeTaskPool::get_or_init(|| bevy::tasks::TaskPoolBuilder::new().num_threads(2).build());
        let mut world = World::new();
        world.init_resource::<CreatureGround>();
        world.init_resource::<CreatureBatch>();
        world.add_observer(build_creature);
        world.add_observer(remove_creature);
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
        let batch = world.resource::<CreatureBatch>();
        for &e in &spawned {
            let a = world.get::<CreatureAnimator>(e).unwrap();
            assert_eq!(batch.animator(a).ticks(), 60);
            let joints = &world.get::<CreatureRig>(e).unwrap().joints;
            for (i, &j) in joints.iter().enumerate() {
                let t = world.get::<Transform>(j).unwrap();
                let want = a.joint_local(batch.pose(a).local, i);
                assert_eq!((t.translation, t.rotation), (want.translation, want.rotation), "joint {i}");
            }
            assert_eq!(*world.get::<Transform>(e).unwrap(), a.entity_transform());
        }
    }

    #[test]
    fn the_batch_moves_creatures_as_single_animators_do() {
        let (mut world, spawned) = world();
        for _ in 0..90 {
            tick(&mut world);
        }
        let batch = world.resource::<CreatureBatch>();
        let ground = Flat::default();
        for (n, &e) in spawned.iter().enumerate() {
            let c = &world.get::<CreatureRig>(e).unwrap().creature;
            let control = *world.get::<CreatureControl>(e).unwrap();
            // The same creature alone, from where `world` spawned it (facing +z).
            let mut single = Animator::new(c, &ground);
            single.position = Vec3::new(3.0 * (n % 4) as f32, 0.0, 3.0 * (n / 4) as f32);
            single.yaw = 0.0;
            single.reset(c, &ground);
            single.step = 1.0 / 60.0;
            let mut pose = Pose::rest(c);
            for _ in 0..90 {
                single.take_off();
                single.look_at(None);
                single.tick(c, &ground, control.into(), &mut pose);
            }
            let a = world.get::<CreatureAnimator>(e).unwrap();
            let got = batch.pose(a);
            assert_eq!(got.world, &pose.world[..], "creature {n}: world pose");
            assert_eq!(got.local, &pose.local[..], "creature {n}: local pose");
            assert_eq!(batch.animator(a).position, single.position, "creature {n}");
            assert_eq!(batch.feet(a).len(), single.feet().len());
            for (f, g) in batch.feet(a).iter().zip(single.feet()) {
                assert_eq!((f.planted, f.stepping), (g.planted, g.stepping), "creature {n}: feet");
            }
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
    fn creatures_enter_and_leave_the_batch_with_their_animator() {
        let (mut world, spawned) = world();
        tick(&mut world);
        assert_eq!(world.resource::<CreatureBatch>().len(), spawned.len());
        // Despawned: out of the batch; the others go on ticking.
        world.despawn(spawned[0]);
        assert_eq!(world.resource::<CreatureBatch>().len(), spawned.len() - 1);
        // Rebuilt with another genome: the old creature leaves, the new one enters.
        let old = world.get::<CreatureAnimator>(spawned[1]).unwrap().instance();
        world.entity_mut(spawned[1]).insert(CreatureGenome::sample(Kind::Flying, 9));
        world.flush();
        let new = world.get::<CreatureAnimator>(spawned[1]).unwrap();
        assert!(world.resource::<CreatureBatch>().contains(new));
        assert_eq!(world.resource::<CreatureBatch>().len(), spawned.len() - 1);
        assert_eq!(world.resource::<CreatureBatch>().animator(new).ticks(), 0);
        assert!(old.is_some() && new.instance().is_some());
        // The genome removed: out of the batch.
        world.entity_mut(spawned[2]).remove::<CreatureGenome>();
        world.flush();
        assert_eq!(world.resource::<CreatureBatch>().len(), spawned.len() - 2);
        tick(&mut world);
        let batch = world.resource::<CreatureBatch>();
        for &e in &spawned[3..] {
            assert_eq!(batch.animator(world.get::<CreatureAnimator>(e).unwrap()).ticks(), 2);
        }
        assert_eq!(batch.animator(world.get::<CreatureAnimator>(spawned[1]).unwrap()).ticks(), 1);
    }
}
