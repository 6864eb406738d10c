//! The plugin's CPU cost: one fixed step of 1,000 walking creatures (animator ticks plus the
//! joint `Transform` writes: the plugin's `FixedUpdate`) against the bare core ticking the same
//! 1,000 creatures in a loop. Transform propagation and rendering are the engine's, and not
//! counted. The ratio of the medians is the plugin's overhead.
//!
//! Two settings: `thousand_walkers` runs tick after tick, so whatever stays in the caches from
//! one tick helps the next; `thousand_walkers_frame` sweeps 40 MB of other memory (untimed)
//! before each tick, as the rest of a game frame would, so every tick starts from cold caches.
//! `core` ticks creatures and animators made in a loop, as a game without Bevy would make them;
//! `core_batch` the same creatures in the core's `AnimatorBatch`, as the plugin keeps them
//! (`tick_serial`, or its runs on the compute threads).
//! `plugin` stands on the default `CreatureGround` (flat, ticked through code specialised for
//! it); `plugin_custom_ground` on a ground of the game's own type, asked through `dyn Ground`.
//! Both run with `CreatureInterpolation` off, so that each tick writes the joints as before;
//! `plugin_interpolated` with it on (the default): the tick then keeps the previous pose and
//! writes no `Transform`s, and the joints are written by the per-frame interpolation instead
//! (not measured here).
//!
//! Everything runs on one thread, or on `CREATURE_BENCH_THREADS` compute threads (Bevy's task
//! pools are process-wide, so one process measures one thread count; the core loop then runs
//! its creatures in as many chunks on the same pool). Group names carry the thread count.

use std::hint::black_box;
use std::sync::Arc;
use std::time::{Duration, Instant};

use bevy::ecs::schedule::SingleThreadedExecutor;
use bevy::prelude::*;
use bevy::tasks::{ComputeTaskPool, ParallelSliceMut, TaskPool, TaskPoolBuilder};
use bevy_creature::creature::{self, Animator, AnimatorBatch, Control, Creature, Flat, Genome, Kind, Pose};
use bevy_creature::prelude::*;
use criterion::{BenchmarkGroup, Criterion, criterion_main, measurement::WallTime};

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

/// A ground type of the game's own (here flat), which the plugin asks through `dyn Ground`.
struct Custom;

impl creature::Ground for Custom {
    fn ray_down(&self, from: Vec3) -> Option<creature::ground::Hit> {
        Flat::default().ray_down(from)
    }
}

fn app(custom: bool, interpolated: bool) -> App {
    let mut app = App::new();
    // The compute pool made in `thousand_walkers` is the one the app's `TaskPoolPlugin` keeps.
    app.add_plugins(MinimalPlugins).add_plugins((TransformPlugin, CreaturePlugin::default()));
    app.insert_resource(CreatureInterpolation { enabled: interpolated });
    if custom {
        app.insert_resource(CreatureGround::new(Custom));
    }
    app.edit_schedule(FixedUpdate, |s| {
        s.set_executor(SingleThreadedExecutor::new());
    });
    // Every run of `FixedUpdate` below is one fixed step of 1/60 s.
    let mut time = Time::<Fixed>::from_duration(step());
    time.advance_by(step());
    app.insert_resource(time.as_generic());
    for i in 0..COUNT {
        let e = app
            .world_mut()
            .spawn((CreatureGenome::sample(Kind::Walking, i), Transform::from_translation(place(i))))
            .id();
        let speed = app.world().get::<CreatureRig>(e).unwrap().creature.speed;
        app.world_mut().get_mut::<CreatureControl>(e).unwrap().forward = 0.8 * speed;
        app.world_mut().get_mut::<CreatureControl>(e).unwrap().turn = 0.2;
    }
    app.world_mut().flush();
    for _ in 0..WARM {
        app.world_mut().run_schedule(FixedUpdate);
    }
    app
}

/// A creature ticking on the core alone, warmed up into its gait.
struct Live {
    c: Arc<Creature>,
    a: Animator,
    pose: Pose,
    control: Control,
}

fn live(c: Arc<Creature>, i: u64) -> Live {
    let ground = Flat::default();
    let mut a = Animator::new(&c, &ground);
    a.position = place(i);
    a.step = step().as_secs_f32();
    a.reset(&c, &ground);
    let mut pose = Pose::rest(&c);
    for _ in 0..WARM {
        a.tick(&c, &ground, control(&c), &mut pose);
    }
    Live { control: control(&c), c, a, pose }
}

fn tick_all(set: &mut [Live]) {
    for l in set {
        l.a.tick(&l.c, &Flat::default(), l.control, &mut l.pose);
    }
}

/// The core loop over `set`, split into one chunk a thread where there are several.
fn tick_on(pool: &TaskPool, threads: usize, mut set: &mut [Live]) {
    if threads == 1 {
        tick_all(set);
    } else {
        let chunk = set.len().div_ceil(threads);
        set.par_chunk_map_mut(pool, chunk, |_, part| tick_all(part));
    }
    black_box(&set[0].pose.local[0]);
}

/// Runs `tick` as the benchmark: back to back, or (`sweep`) after evicting the caches.
fn batch_on(pool: &TaskPool, threads: usize, batch: &mut AnimatorBatch) {
    let ground = Flat::default();
    if threads == 1 {
        batch.tick_serial(&ground);
    } else {
        let runs = batch.runs();
        pool.scope(|s| {
            for run in runs {
                s.spawn(async move { run.tick(&ground) });
            }
        });
    }
    black_box(batch.len());
}

fn measure(group: &mut BenchmarkGroup<WallTime>, name: &str, sweep: Option<&mut Vec<u64>>, mut tick: impl FnMut()) {
    match sweep {
        None => {
            group.bench_function(name, |b| b.iter(&mut tick));
        }
        Some(buf) => {
            group.bench_function(name, |b| {
                b.iter_custom(|iters| {
                    let mut total = Duration::ZERO;
                    for _ in 0..iters {
                        // One write a cache line, over more memory than the last-level cache.
                        for x in buf.iter_mut().step_by(8) {
                            *x = x.wrapping_add(1);
                        }
                        black_box(&buf[0]);
                        let t0 = Instant::now();
                        tick();
                        total += t0.elapsed();
                    }
                    total
                });
            });
        }
    }
}

fn thousand_walkers(cr: &mut Criterion) {
    let threads: usize = std::env::var("CREATURE_BENCH_THREADS").ok().and_then(|t| t.parse().ok()).unwrap_or(1);
    let pool: &TaskPool = ComputeTaskPool::get_or_init(|| TaskPoolBuilder::new().num_threads(threads).build());
    let suffix = if threads == 1 { String::new() } else { format!("_{threads}_threads") };

    // The core as a game without Bevy would use it: creatures built in a loop, then an
    // animator and a pose for each.
    let built: Vec<Arc<Creature>> =
        (0..COUNT).map(|s| Arc::new(creature::build(&Genome::sample(Kind::Walking, s)))).collect();
    let mut core: Vec<Live> = built.into_iter().enumerate().map(|(i, c)| live(c, i as u64)).collect();
    // The same creatures in the core's batch, as the plugin keeps them.
    let mut batch = AnimatorBatch::new();
    for (i, l) in core.iter().enumerate() {
        let id = batch.add(l.c.clone(), &Flat::default(), place(i as u64), 0.0);
        batch.set_control(id, l.control);
        batch.set_step(id, step().as_secs_f32());
    }
    for _ in 0..WARM {
        batch.tick_serial(&Flat::default());
    }
    let mut plugin = app(false, false);
    let mut custom = app(true, false);
    let mut interpolated = app(false, true);
    let mut buf = vec![0u64; 40 << 17];

    for frame in [false, true] {
        let name = if frame { format!("thousand_walkers_frame{suffix}") } else { format!("thousand_walkers{suffix}") };
        let mut group = cr.benchmark_group(name);
        if frame {
            group.sample_size(40).measurement_time(Duration::from_secs(4));
        } else {
            group.sample_size(60).measurement_time(Duration::from_secs(10));
        }
        measure(&mut group, "core", frame.then_some(&mut buf), || tick_on(pool, threads, &mut core));
        measure(&mut group, "core_batch", frame.then_some(&mut buf), || batch_on(pool, threads, &mut batch));
        measure(&mut group, "plugin", frame.then_some(&mut buf), || plugin.world_mut().run_schedule(FixedUpdate));
        measure(&mut group, "plugin_custom_ground", frame.then_some(&mut buf), || {
            custom.world_mut().run_schedule(FixedUpdate)
        });
        measure(&mut group, "plugin_interpolated", frame.then_some(&mut buf), || {
            interpolated.world_mut().run_schedule(FixedUpdate)
        });
        group.finish();
    }
}

mod group {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::thousand_walkers);
}

criterion_main!(group::benches);
