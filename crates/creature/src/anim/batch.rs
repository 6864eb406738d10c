//! Many creatures at once: [`AnimatorBatch`] keeps the runtime state of every creature it
//! animates in a few long arrays, one set per skeleton layout, and ticks them together, on
//! all cores for large batches.
//!
//! The single-creature [`Animator`] stays the simple API; a batch runs the very same tick
//! on its arrays, so the two give bit-identical poses (tested). What the batch changes is
//! where the state lives:
//!
//! - creatures are grouped by layout (numbers of joints, limbs, walking feet and swimming
//!   segments); within a group, every per-joint, per-limb and per-foot array, and the poses'
//!   local and world transforms, are one contiguous array each, creature after creature, so
//!   a tick streams through memory and a creature costs no heap block of its own (its
//!   [`Creature`] is shared, behind an [`Arc`]);
//! - [`AnimatorBatch::tick`] splits each group into runs of [`CHUNK`] creatures and ticks the
//!   runs in parallel with rayon. Each creature's tick reads only its own state, its creature
//!   and the ground, so the result is the same bits whatever the number of threads.

use std::sync::Arc;

use glam::{Affine3A, Vec3};
use rayon::prelude::*;

use super::animator::{Animator, Arrays, Control, PoseMut, Store};
use super::feet::Foot;
use super::legs::Leg;
use super::pass::Joint;
use crate::creature::Creature;
use crate::ground::Ground;
use crate::rig::Transform;

/// Creatures per parallel task: runs shorter than this tick on one thread.
pub const CHUNK: usize = 64;

/// A creature in an [`AnimatorBatch`]: the handle [`AnimatorBatch::add`] returns. It stays
/// valid until [`AnimatorBatch::remove`] removes that creature.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Instance(u32);

/// The lengths of a creature's runtime arrays: creatures with the same layout share a group.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Layout {
    joints: usize,
    legs: usize,
    feet: usize,
    /// Swimming spine segments (each has an angle and a heading).
    swim: usize,
}

impl Layout {
    fn of(store: &Store) -> Layout {
        Layout {
            joints: store.joints.len(),
            legs: store.legs.len(),
            feet: store.feet.len(),
            swim: store.swim_angles.len(),
        }
    }
}

/// The creatures of one layout, their state side by side.
#[derive(Clone, Debug)]
struct Group {
    layout: Layout,
    /// Which instance each row holds.
    owners: Vec<u32>,
    creatures: Vec<Arc<Creature>>,
    /// Each creature's scalar state (its own arrays are empty: they live below).
    animators: Vec<Animator>,
    controls: Vec<Control>,
    joints: Vec<Joint>,
    legs: Vec<Leg>,
    feet: Vec<Foot>,
    /// Per creature: `swim` angles, then `swim` headings.
    swim: Vec<f32>,
    local: Vec<Transform>,
    world: Vec<Affine3A>,
}

/// A run of rows of one group, borrowed: what one task ticks.
struct Rows<'a> {
    layout: Layout,
    creatures: &'a [Arc<Creature>],
    animators: &'a mut [Animator],
    controls: &'a [Control],
    joints: &'a mut [Joint],
    legs: &'a mut [Leg],
    feet: &'a mut [Foot],
    swim: &'a mut [f32],
    local: &'a mut [Transform],
    world: &'a mut [Affine3A],
}

impl<'a> Rows<'a> {
    /// The first `mid` rows and the rest.
    fn split(self, mid: usize) -> (Rows<'a>, Rows<'a>) {
        let l = self.layout;
        let (c0, c1) = self.creatures.split_at(mid);
        let (a0, a1) = self.animators.split_at_mut(mid);
        let (k0, k1) = self.controls.split_at(mid);
        let (j0, j1) = self.joints.split_at_mut(mid * l.joints);
        let (g0, g1) = self.legs.split_at_mut(mid * l.legs);
        let (f0, f1) = self.feet.split_at_mut(mid * l.feet);
        let (s0, s1) = self.swim.split_at_mut(mid * 2 * l.swim);
        let (o0, o1) = self.local.split_at_mut(mid * l.joints);
        let (w0, w1) = self.world.split_at_mut(mid * l.joints);
        (
            Rows {
                layout: l,
                creatures: c0,
                animators: a0,
                controls: k0,
                joints: j0,
                legs: g0,
                feet: f0,
                swim: s0,
                local: o0,
                world: w0,
            },
            Rows {
                layout: l,
                creatures: c1,
                animators: a1,
                controls: k1,
                joints: j1,
                legs: g1,
                feet: f1,
                swim: s1,
                local: o1,
                world: w1,
            },
        )
    }

    /// Runs `f` on every row, one after another.
    fn each(self, f: &impl Fn(&mut Animator, &mut Arrays<'_>, &Creature, Control, &mut PoseMut<'_>)) {
        let l = self.layout;
        for (i, a) in self.animators.iter_mut().enumerate() {
            let (sa, sh) = self.swim[i * 2 * l.swim..(i + 1) * 2 * l.swim].split_at_mut(l.swim);
            let mut arr = Arrays {
                joints: &mut self.joints[i * l.joints..(i + 1) * l.joints],
                legs: &mut self.legs[i * l.legs..(i + 1) * l.legs],
                feet: &mut self.feet[i * l.feet..(i + 1) * l.feet],
                swim_angles: sa,
                swim_headings: sh,
            };
            let mut pose = PoseMut {
                local: &mut self.local[i * l.joints..(i + 1) * l.joints],
                world: &mut self.world[i * l.joints..(i + 1) * l.joints],
            };
            f(a, &mut arr, &self.creatures[i], self.controls[i], &mut pose);
        }
    }

    /// Runs `f` on every row, runs of more than [`CHUNK`] split in halves across threads.
    fn each_parallel(self, f: &(impl Fn(&mut Animator, &mut Arrays<'_>, &Creature, Control, &mut PoseMut<'_>) + Sync)) {
        let n = self.animators.len();
        if n <= CHUNK {
            self.each(f);
        } else {
            // Split on a multiple of the chunk, so the runs are the same whatever the threads.
            let mid = n.div_ceil(2).div_ceil(CHUNK) * CHUNK;
            let (a, b) = self.split(mid.min(n));
            rayon::join(|| a.each_parallel(f), || b.each_parallel(f));
        }
    }
}

/// A run of at most [`CHUNK`] creatures of one layout, borrowed from an [`AnimatorBatch`]
/// ([`AnimatorBatch::runs`]): one piece of a tick, for a task pool of your own.
pub struct Run<'a>(Rows<'a>);

impl Run<'_> {
    /// Creatures in the run.
    #[must_use]
    pub fn len(&self) -> usize {
        self.0.animators.len()
    }

    /// Whether the run has no creatures.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// One fixed step of the run's creatures, as [`AnimatorBatch::tick`] does for them.
    pub fn tick<G: Ground + ?Sized>(self, ground: &G) {
        self.0.each(&|a: &mut Animator, arr: &mut Arrays<'_>, c: &Creature, k: Control, p: &mut PoseMut<'_>| {
            a.tick_in(arr, c, ground, k, p);
        });
    }
}

impl Group {
    fn rows(&mut self) -> Rows<'_> {
        Rows {
            layout: self.layout,
            creatures: &self.creatures,
            animators: &mut self.animators,
            controls: &self.controls,
            joints: &mut self.joints,
            legs: &mut self.legs,
            feet: &mut self.feet,
            swim: &mut self.swim,
            local: &mut self.local,
            world: &mut self.world,
        }
    }

    /// Row `i` alone.
    fn row(&mut self, i: usize) -> Rows<'_> {
        let (_, rest) = self.rows().split(i);
        rest.split(1).0
    }
}

/// Many creatures animated together: the batched form of [`Animator`], with the same poses.
///
/// ```
/// use std::sync::Arc;
/// use creature::anim::batch::AnimatorBatch;
/// use creature::{Control, Flat, Genome, Kind, build};
///
/// let ground = Flat::default();
/// let mut batch = AnimatorBatch::new();
/// let walker = Arc::new(build(&Genome::sample(Kind::Walking, 1)));
/// let herd: Vec<_> = (0..100)
///     .map(|i| batch.add(walker.clone(), &ground, glam::Vec3::new(3.0 * i as f32, 0.0, 0.0), 0.0))
///     .collect();
/// for &id in &herd {
///     batch.set_control(id, Control { forward: walker.speed, turn: 0.0 });
/// }
/// for _ in 0..60 {
///     batch.tick(&ground); // one fixed step for all, on every core
/// }
/// let world = batch.world(herd[7]); // the pose: world transforms, one per joint
/// assert_eq!(world.len(), walker.skeleton.len());
/// assert!(batch.animator(herd[7]).position.z > 0.5);
/// ```
#[derive(Clone, Debug, Default)]
pub struct AnimatorBatch {
    groups: Vec<Group>,
    /// Instance → (group, row); `None` once removed.
    slots: Vec<Option<(u32, u32)>>,
    /// Removed instances' slots, for reuse.
    free: Vec<u32>,
    len: usize,
}

impl AnimatorBatch {
    /// An empty batch.
    #[must_use]
    pub fn new() -> AnimatorBatch {
        AnimatorBatch::default()
    }

    /// Creatures in the batch.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the batch has no creatures.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Skeleton layouts in the batch (each is one set of arrays).
    #[must_use]
    pub fn groups(&self) -> usize {
        self.groups.iter().filter(|g| !g.owners.is_empty()).count()
    }

    /// Adds `creature` at `position` (its `y` is ignored) facing `yaw` (radians about `+y`, 0
    /// facing `+z`), at rest with its feet planted on `ground`, standing still (a zero
    /// [`Control`]): as [`Animator::new`] then [`Animator::reset`] there. Its pose is the rest
    /// pose until the first tick.
    pub fn add<G: Ground + ?Sized>(
        &mut self,
        creature: Arc<Creature>,
        ground: &G,
        position: Vec3,
        yaw: f32,
    ) -> Instance {
        let mut a = Animator::new(&creature, ground);
        a.position = position.with_y(0.0);
        a.yaw = yaw;
        a.reset(&creature, ground);
        self.add_animator(creature, a)
    }

    /// Adds a creature with an animator of its own (made by [`Animator::new`] for it, in any
    /// state): the batch goes on from that state exactly as the animator would.
    ///
    /// # Panics
    /// If `animator` was made for a creature with another skeleton.
    pub fn add_animator(&mut self, creature: Arc<Creature>, mut animator: Animator) -> Instance {
        let store = std::mem::take(animator.store_mut());
        let layout = Layout::of(&store);
        assert_eq!(layout.joints, creature.skeleton.len(), "animator made for another creature");
        let id = match self.free.pop() {
            Some(id) => id,
            None => {
                self.slots.push(None);
                u32::try_from(self.slots.len() - 1).expect("fewer than 2^32 creatures")
            }
        };
        let gi = match self.groups.iter().position(|g| g.layout == layout) {
            Some(gi) => gi,
            None => {
                self.groups.push(Group {
                    layout,
                    owners: Vec::new(),
                    creatures: Vec::new(),
                    animators: Vec::new(),
                    controls: Vec::new(),
                    joints: Vec::new(),
                    legs: Vec::new(),
                    feet: Vec::new(),
                    swim: Vec::new(),
                    local: Vec::new(),
                    world: Vec::new(),
                });
                self.groups.len() - 1
            }
        };
        let g = &mut self.groups[gi];
        let row = g.owners.len();
        g.owners.push(id);
        g.joints.extend_from_slice(&store.joints);
        g.legs.extend_from_slice(&store.legs);
        g.feet.extend_from_slice(&store.feet);
        g.swim.extend_from_slice(&store.swim_angles);
        g.swim.extend_from_slice(&store.swim_headings);
        g.local.extend_from_slice(&creature.skeleton.rest);
        g.world.extend(creature.skeleton.rest_model());
        g.creatures.push(creature);
        g.animators.push(animator);
        g.controls.push(Control::default());
        self.slots[id as usize] = Some((gi as u32, row as u32));
        self.len += 1;
        Instance(id)
    }

    /// Removes a creature; other instances stay valid. Returns whether it was there.
    pub fn remove(&mut self, id: Instance) -> bool {
        let Some(Some((gi, row))) = self.slots.get(id.0 as usize).copied() else {
            return false;
        };
        let (gi, row) = (gi as usize, row as usize);
        let g = &mut self.groups[gi];
        let l = g.layout;
        let last = g.owners.len() - 1;
        // The last row takes the removed one's place.
        fn swap_out<T: Copy>(v: &mut Vec<T>, stride: usize, row: usize, last: usize) {
            if stride > 0 {
                if row != last {
                    v.copy_within(last * stride..(last + 1) * stride, row * stride);
                }
                v.truncate(last * stride);
            }
        }
        swap_out(&mut g.joints, l.joints, row, last);
        swap_out(&mut g.legs, l.legs, row, last);
        swap_out(&mut g.feet, l.feet, row, last);
        swap_out(&mut g.swim, 2 * l.swim, row, last);
        swap_out(&mut g.local, l.joints, row, last);
        swap_out(&mut g.world, l.joints, row, last);
        g.owners.swap_remove(row);
        g.creatures.swap_remove(row);
        g.animators.swap_remove(row);
        g.controls.swap_remove(row);
        if row != last {
            self.slots[g.owners[row] as usize] = Some((gi as u32, row as u32));
        }
        self.slots[id.0 as usize] = None;
        self.free.push(id.0);
        self.len -= 1;
        true
    }

    fn at(&self, id: Instance) -> (usize, usize) {
        match self.slots.get(id.0 as usize) {
            Some(&Some((g, r))) => (g as usize, r as usize),
            _ => panic!("no creature {id:?} in this batch (removed, or from another batch)"),
        }
    }

    /// Every creature in the batch, in the order of their instance numbers.
    pub fn instances(&self) -> impl Iterator<Item = Instance> + '_ {
        self.slots.iter().enumerate().filter(|(_, s)| s.is_some()).map(|(i, _)| Instance(i as u32))
    }

    /// Whether `id` is in the batch.
    #[must_use]
    pub fn contains(&self, id: Instance) -> bool {
        matches!(self.slots.get(id.0 as usize), Some(Some(_)))
    }

    /// Sets what creature `id` is asked to do from the next tick on.
    ///
    /// # Panics
    /// If `id` is not in the batch (so for the accessors below).
    pub fn set_control(&mut self, id: Instance, control: Control) {
        let (g, r) = self.at(id);
        self.groups[g].controls[r] = control;
    }

    /// What creature `id` is asked to do.
    #[must_use]
    pub fn control(&self, id: Instance) -> Control {
        let (g, r) = self.at(id);
        self.groups[g].controls[r]
    }

    /// The creature `id` animates.
    #[must_use]
    pub fn creature(&self, id: Instance) -> &Arc<Creature> {
        let (g, r) = self.at(id);
        &self.groups[g].creatures[r]
    }

    /// Creature `id`'s animator: position, heading, gait, ticks and the rest of its scalar
    /// state. Its arrays live in the batch: its [`Animator::feet`] is empty here, read
    /// [`AnimatorBatch::feet`].
    #[must_use]
    pub fn animator(&self, id: Instance) -> &Animator {
        let (g, r) = self.at(id);
        &self.groups[g].animators[r]
    }

    /// Creature `id`'s pose of the last tick: local (parent-relative) transforms.
    #[must_use]
    pub fn local(&self, id: Instance) -> &[Transform] {
        let (g, r) = self.at(id);
        let (g, n) = (&self.groups[g], self.groups[g].layout.joints);
        &g.local[r * n..(r + 1) * n]
    }

    /// Creature `id`'s pose of the last tick: world transforms.
    #[must_use]
    pub fn world(&self, id: Instance) -> &[Affine3A] {
        let (g, r) = self.at(id);
        let (g, n) = (&self.groups[g], self.groups[g].layout.joints);
        &g.world[r * n..(r + 1) * n]
    }

    /// Creature `id`'s walking feet, as [`Animator::feet`].
    #[must_use]
    pub fn feet(&self, id: Instance) -> &[Foot] {
        let (g, r) = self.at(id);
        let (g, n) = (&self.groups[g], self.groups[g].layout.feet);
        &g.feet[r * n..(r + 1) * n]
    }

    /// Runs `f` on creature `id`'s animator and arrays.
    fn with(&mut self, id: Instance, f: impl Fn(&mut Animator, &mut Arrays<'_>, &Creature, Control, &mut PoseMut<'_>)) {
        let (g, r) = self.at(id);
        self.groups[g].row(r).each(&f);
    }

    /// As [`Animator::look_at`], for creature `id`.
    pub fn look_at(&mut self, id: Instance, target: Option<Vec3>) {
        let (g, r) = self.at(id);
        self.groups[g].animators[r].look_at(target);
    }

    /// As [`Animator::land`], for creature `id`.
    pub fn land(&mut self, id: Instance) {
        let (g, r) = self.at(id);
        self.groups[g].animators[r].land();
    }

    /// As [`Animator::take_off`], for creature `id`.
    pub fn take_off(&mut self, id: Instance) {
        let (g, r) = self.at(id);
        self.groups[g].animators[r].take_off();
    }

    /// As [`Animator::land_now`], for creature `id`.
    pub fn land_now<G: Ground + ?Sized>(&mut self, id: Instance, ground: &G) {
        self.with(id, |a, arr, c, _, _| a.land_now_in(arr, c, ground));
    }

    /// Moves creature `id` to `position` (its `y` ignored) facing `yaw`, at rest with its
    /// feet planted on `ground` (as setting [`Animator::position`] and [`Animator::yaw`], then
    /// [`Animator::reset`]).
    pub fn teleport<G: Ground + ?Sized>(&mut self, id: Instance, ground: &G, position: Vec3, yaw: f32) {
        self.with(id, |a, arr, c, _, _| {
            a.position = position.with_y(0.0);
            a.yaw = yaw;
            a.reset_in(arr, c, ground);
        });
    }

    /// Sets creature `id`'s fixed time step ([`Animator::step`]).
    pub fn set_step(&mut self, id: Instance, step: f32) {
        let (g, r) = self.at(id);
        self.groups[g].animators[r].step = step;
    }

    /// One fixed step of every creature (each by its own [`Animator::step`]) under its
    /// control, on `ground`: as [`Animator::tick`] on each, in parallel across the threads of
    /// rayon's pool (runs of [`CHUNK`] creatures). The poses are the same whatever the
    /// number of threads.
    pub fn tick<G: Ground + Sync + ?Sized>(&mut self, ground: &G) {
        let f = |a: &mut Animator, arr: &mut Arrays<'_>, c: &Creature, k: Control, p: &mut PoseMut<'_>| {
            a.tick_in(arr, c, ground, k, p);
        };
        self.groups.par_iter_mut().for_each(|g| g.rows().each_parallel(&f));
    }

    /// The batch cut into runs of at most [`CHUNK`] creatures of one layout, for ticking on a
    /// task pool other than rayon's (a game engine's): [`Run::tick`] every run, in any order
    /// and on any threads, and the batch has ticked once, with the same bits as
    /// [`AnimatorBatch::tick`].
    ///
    /// ```
    /// # use std::sync::Arc;
    /// # use creature::{AnimatorBatch, Flat, Genome, Kind, build};
    /// let ground = Flat::default();
    /// let mut batch = AnimatorBatch::new();
    /// let walker = Arc::new(build(&Genome::sample(Kind::Walking, 3)));
    /// for i in 0..200 {
    ///     batch.add(walker.clone(), &ground, glam::Vec3::new(i as f32, 0.0, 0.0), 0.0);
    /// }
    /// std::thread::scope(|s| {
    ///     for run in batch.runs() {
    ///         s.spawn(|| run.tick(&ground));
    ///     }
    /// });
    /// assert!(batch.instances().all(|id| batch.animator(id).ticks() == 1));
    /// ```
    pub fn runs(&mut self) -> Vec<Run<'_>> {
        let mut runs = Vec::new();
        for g in &mut self.groups {
            let mut rows = g.rows();
            while rows.animators.len() > CHUNK {
                let (run, rest) = rows.split(CHUNK);
                runs.push(Run(run));
                rows = rest;
            }
            if !rows.animators.is_empty() {
                runs.push(Run(rows));
            }
        }
        runs
    }

    /// [`AnimatorBatch::tick`] on the calling thread alone.
    pub fn tick_serial<G: Ground + ?Sized>(&mut self, ground: &G) {
        for g in &mut self.groups {
            g.rows().each(&|a: &mut Animator, arr: &mut Arrays<'_>, c: &Creature, k: Control, p: &mut PoseMut<'_>| {
                a.tick_in(arr, c, ground, k, p);
            });
        }
    }

    /// Advances every creature by `dt` seconds of real time (as [`Animator::advance`]: each
    /// runs as many fixed ticks as fit), in parallel as [`AnimatorBatch::tick`].
    pub fn advance<G: Ground + Sync + ?Sized>(&mut self, ground: &G, dt: f32) {
        let f = |a: &mut Animator, arr: &mut Arrays<'_>, c: &Creature, k: Control, p: &mut PoseMut<'_>| {
            a.advance_in(arr, c, ground, k, dt, p);
        };
        self.groups.par_iter_mut().for_each(|g| g.rows().each_parallel(&f));
    }
}
