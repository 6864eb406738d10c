//! The comparison a game developer makes: 1,000 walkers animated live by the plugin
//! (procedural: gait, ray-cast feet, IK) against the same 1,000 walkers' baked `walk` clips
//! played by Bevy's own `AnimationPlayer`, the clips the exported `.glb` holds
//! (`creature_gltf::bake`, one key a tick), on the same joint and socket entities.
//!
//! One frame in both is what a game pays each 60 Hz frame for its creatures' motion, on one
//! thread: `procedural` runs the plugin's `FixedUpdate` (one tick) and `PostUpdate`
//! (transform propagation); `clips` runs `PostUpdate`, where Bevy advances the players,
//! evaluates the clips into the joints' `Transform`s and propagates them. The ratio of the
//! medians, procedural over clips, is the figure (issue 13 asks for at most 1).
//!
//! The clips are built from the baked keys as Bevy's glTF loader builds them from a file's
//! channels (a linear keyframe curve per moved joint's rotation, and the root joint's
//! translation); joints the `walk` clip does not move get no curve, as the exporter writes
//! none for them.

use std::time::Duration;

use bevy::animation::{AnimatedBy, AnimationTargetId, animated_field, prelude::*};
use bevy::ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};
use bevy::prelude::*;
use bevy::tasks::{ComputeTaskPool, TaskPoolBuilder};
use bevy_creature::creature::{self, Creature, Genome, Kind};
use bevy_creature::prelude::*;
use criterion::{Criterion, criterion_main};

const COUNT: u64 = 1000;

fn step() -> Duration {
    Duration::from_secs_f64(1.0 / 60.0)
}

fn place(i: u64) -> Vec3 {
    Vec3::new(4.0 * (i % 32) as f32, 0.0, 4.0 * (i / 32) as f32)
}

/// Both apps: minimal, one thread, a `Time` whose every frame is 1/60 s.
fn base() -> App {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins).add_plugins(TransformPlugin);
    for s in [FixedUpdate.intern(), PostUpdate.intern()] {
        app.edit_schedule(s, |s| {
            s.set_executor(SingleThreadedExecutor::new());
        });
    }
    let mut time = Time::<Fixed>::from_duration(step());
    time.advance_by(step());
    app.insert_resource(time.as_generic());
    app
}

/// The plugin animating the walkers live, at the speed their `walk` clip was baked at.
fn procedural() -> App {
    let mut app = base();
    app.add_plugins(CreaturePlugin::default());
    app.insert_resource(CreatureInterpolation { enabled: false });
    for i in 0..COUNT {
        let e = app
            .world_mut()
            .spawn((CreatureGenome::sample(Kind::Walking, i), Transform::from_translation(place(i))))
            .id();
        let speed = app.world().get::<CreatureRig>(e).unwrap().creature.speed;
        app.world_mut().get_mut::<CreatureControl>(e).unwrap().forward = speed;
    }
    app.world_mut().flush();
    app
}

/// The same walkers' joints and sockets, with an `AnimationPlayer` playing each one's baked
/// `walk` clip on a loop.
fn clips() -> App {
    let mut app = base();
    app.add_plugins((AssetPlugin::default(), AnimationPlugin));
    for i in 0..COUNT {
        let c = creature::build(&Genome::sample(Kind::Walking, i));
        let walk = creature_gltf::bake::bake(&c).into_iter().find(|k| k.name == "walk").expect("walkers walk");
        spawn_played(app.world_mut(), &c, &walk, place(i));
    }
    app.world_mut().flush();
    app
}

fn spawn_played(world: &mut World, c: &Creature, walk: &creature_gltf::bake::Clip, at: Vec3) {
    let sk = &c.skeleton;
    let player = world.spawn((Transform::from_translation(at), Name::new("walker"))).id();
    // Targets named by their path from the player, as a glTF loader names them.
    let mut paths: Vec<Vec<Name>> = Vec::with_capacity(sk.len());
    let mut joints: Vec<Entity> = Vec::with_capacity(sk.len());
    let mut clip = AnimationClip::default();
    for j in 0..sk.len() {
        let mut path = sk.parents[j].map_or_else(Vec::new, |p| paths[p].clone());
        path.push(Name::new(sk.names[j].clone()));
        let id = AnimationTargetId::from_names(path.iter());
        let parent = sk.parents[j].map_or(player, |p| joints[p]);
        let rest = sk.rest[j];
        let e = world
            .spawn((
                Name::new(sk.names[j].clone()),
                Transform::from_translation(rest.translation).with_rotation(rest.rotation),
                id,
                AnimatedBy(player),
                ChildOf(parent),
            ))
            .id();
        joints.push(e);
        paths.push(path);
        let keys = &walk.rotations[j];
        if keys.iter().any(|q| *q != keys[0]) {
            let curve = AnimatableKeyframeCurve::new(walk.times.iter().copied().zip(keys.iter().copied()))
                .expect("keys at rising times");
            clip.add_curve_to_target(id, AnimatableCurve::new(animated_field!(Transform::rotation), curve));
        }
        if j == 0 {
            let curve =
                AnimatableKeyframeCurve::new(walk.times.iter().copied().zip(walk.root_translation.iter().copied()))
                    .expect("keys at rising times");
            clip.add_curve_to_target(id, AnimatableCurve::new(animated_field!(Transform::translation), curve));
        }
    }
    for s in &c.sockets {
        world.spawn((Name::new(s.name.clone()), Transform::from_translation(s.offset), ChildOf(joints[s.joint])));
    }
    let clip = world.resource_mut::<Assets<AnimationClip>>().add(clip);
    let (graph, node) = AnimationGraph::from_clip(clip);
    let graph = world.resource_mut::<Assets<AnimationGraph>>().add(graph);
    let mut p = AnimationPlayer::default();
    p.play(node).repeat();
    world.entity_mut(player).insert((p, AnimationGraphHandle(graph)));
}

/// Every leg joint's rotation, in a fixed order.
fn joint_rotations(world: &mut World) -> Vec<Quat> {
    let mut q = world.query::<(Entity, &Name, &Transform)>();
    let mut v: Vec<(Entity, Quat)> =
        q.iter(world).filter(|(_, n, _)| n.as_str().starts_with("leg")).map(|(e, _, t)| (e, t.rotation)).collect();
    v.sort_by_key(|(e, _)| *e);
    v.into_iter().map(|(_, r)| r).collect()
}

fn peer(cr: &mut Criterion) {
    ComputeTaskPool::get_or_init(|| TaskPoolBuilder::new().num_threads(1).build());
    let mut live = procedural();
    let mut played = clips();
    // Settle both (the players start; the walkers get into their gait).
    for _ in 0..120 {
        live.world_mut().run_schedule(FixedUpdate);
        live.world_mut().run_schedule(PostUpdate);
        played.world_mut().run_schedule(PostUpdate);
    }
    // Both really move their joints each frame.
    for app in [&mut live, &mut played] {
        let before = joint_rotations(app.world_mut());
        app.world_mut().run_schedule(FixedUpdate);
        app.world_mut().run_schedule(PostUpdate);
        let after = joint_rotations(app.world_mut());
        let moved = before.iter().zip(&after).filter(|(a, b)| a != b).count();
        assert!(moved > before.len() / 4, "{moved} of {} joints moved", before.len());
    }
    let mut group = cr.benchmark_group("thousand_walkers_frame");
    group.sample_size(40).measurement_time(Duration::from_secs(6));
    group.bench_function("procedural", |b| {
        b.iter(|| {
            live.world_mut().run_schedule(FixedUpdate);
            live.world_mut().run_schedule(PostUpdate);
        });
    });
    group.bench_function("clips", |b| b.iter(|| played.world_mut().run_schedule(PostUpdate)));
    group.finish();
}

mod group {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::peer);
}

criterion_main!(group::benches);
