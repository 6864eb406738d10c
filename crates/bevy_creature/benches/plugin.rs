//! The plugin's CPU cost: one fixed step of 1,000 walking creatures (animator ticks plus the
//! joint `Transform` writes, the plugin's two `FixedUpdate` systems) against the bare core
//! ticking the same 1,000 creatures in a loop. Transform propagation and rendering are the
//! engine's, and not counted.
//!
//! `plugin_1_thread` runs the schedule on one thread, as the core loop does: the ratio of the
//! two medians is the plugin's overhead. `plugin_all_threads` is what a game with the
//! `multi_threaded` feature gets on this machine.

use std::hint::black_box;
use std::sync::Arc;
use std::time::Duration;

use bevy::app::{TaskPoolOptions, TaskPoolPlugin};
use bevy::ecs::schedule::SingleThreadedExecutor;
use bevy::prelude::*;
use bevy_creature::creature::{self, Animator, Control, Creature, Flat, Genome, Kind, Pose};
use bevy_creature::prelude::*;
use criterion::{Criterion, criterion_main};

const COUNT: u64 = 1000;
const WARM: usize = 120;

fn step() -> Duration {
    Duration::from_secs_f64(1.0 / 60.0)
}

fn control(c: &Creature) -> Control {
    Control { forward: 0.8 * c.speed, turn: 0.2 }
}

fn place(i: u64) -> Vec3 {
    Vec3::new(4.0 * (i % 32) as f32, 0.0, 4.0 * (i / 32) as f32)
}

fn creatures() -> Vec<Arc<Creature>> {
    (0..COUNT).map(|s| Arc::new(creature::build(&Genome::sample(Kind::Walking, s)))).collect()
}

fn app(threads: Option<usize>, creatures: &[Arc<Creature>]) -> App {
    let mut app = App::new();
    let pool = match threads {
        Some(n) => TaskPoolPlugin { task_pool_options: TaskPoolOptions::with_num_threads(n) },
        None => TaskPoolPlugin::default(),
    };
    app.add_plugins(MinimalPlugins.set(pool)).add_plugins((TransformPlugin, CreaturePlugin::default()));
    if threads == Some(1) {
        app.edit_schedule(FixedUpdate, |s| {
            s.set_executor(SingleThreadedExecutor::new());
        });
    }
    // Every run of `FixedUpdate` below is one fixed step of 1/60 s.
    let mut time = Time::<Fixed>::from_duration(step());
    time.advance_by(step());
    app.insert_resource(time.as_generic());
    for (i, c) in creatures.iter().enumerate() {
        let e = app
            .world_mut()
            .spawn((CreatureGenome(c.genome.clone()), Transform::from_translation(place(i as u64))))
            .id();
        let speed = c.speed;
        app.world_mut().get_mut::<CreatureControl>(e).unwrap().forward = 0.8 * speed;
        app.world_mut().get_mut::<CreatureControl>(e).unwrap().turn = 0.2;
    }
    app.world_mut().flush();
    for _ in 0..WARM {
        app.world_mut().run_schedule(FixedUpdate);
    }
    app
}

fn thousand_walkers(cr: &mut Criterion) {
    let all = creatures();
    let mut group = cr.benchmark_group("thousand_walkers");
    group.sample_size(60).measurement_time(Duration::from_secs(10));

    let ground = Flat::default();
    let mut bare: Vec<(Arc<Creature>, Animator, Pose)> = all
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mut a = Animator::new(c, &ground);
            a.position = place(i as u64);
            a.step = step().as_secs_f32();
            a.reset(c, &ground);
            let mut pose = Pose::rest(c);
            for _ in 0..WARM {
                a.tick(c, &ground, control(c), &mut pose);
            }
            (c.clone(), a, pose)
        })
        .collect();
    group.bench_function("core", |b| {
        b.iter(|| {
            for (c, a, pose) in &mut bare {
                a.tick(c, &ground, control(c), pose);
            }
            black_box(&bare[0].2.local[0]);
        });
    });

    for (name, threads) in [("plugin_1_thread", Some(1)), ("plugin_all_threads", None)] {
        let mut app = app(threads, &all);
        group.bench_function(name, |b| {
            b.iter(|| app.world_mut().run_schedule(FixedUpdate));
        });
    }
    group.finish();
}

mod group {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::thousand_walkers);
}

criterion_main!(group::benches);
