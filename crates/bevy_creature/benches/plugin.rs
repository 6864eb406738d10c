//! The plugin's CPU cost: one fixed step of 1,000 walking creatures (animator ticks plus the
//! joint `Transform` writes, the plugin's two `FixedUpdate` systems) against the bare core
//! ticking the same 1,000 creatures in a loop. Transform propagation and rendering are the
//! engine's, and not counted.
//!
//! Everything runs on one thread (Bevy's task pools are process-wide, so one process cannot
//! measure two thread counts): the ratio of the medians is the plugin's overhead.
//! `plugin` stands on the default `CreatureGround` (flat, ticked through code specialised for
//! it); `plugin_custom_ground` on a ground of the game's own type, asked through `dyn Ground`;
//! `core_scattered` is the core loop with each animator made right after its creature is built,
//! as spawning in the plugin does.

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

/// A ground type of the game's own (here flat), which the plugin asks through `dyn Ground`.
struct Custom;

impl creature::Ground for Custom {
    fn ray_down(&self, from: Vec3) -> Option<creature::ground::Hit> {
        Flat::default().ray_down(from)
    }
}

fn app(custom: bool, creatures: &[Arc<Creature>]) -> App {
    let mut app = App::new();
    let pool = TaskPoolPlugin { task_pool_options: TaskPoolOptions::with_num_threads(1) };
    app.add_plugins(MinimalPlugins.set(pool)).add_plugins((TransformPlugin, CreaturePlugin::default()));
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

/// A creature ticking on the core alone, warmed up into its gait.
struct Live {
    c: Arc<Creature>,
    a: Animator,
    pose: Pose,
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
    Live { c, a, pose }
}

fn thousand_walkers(cr: &mut Criterion) {
    let all = creatures();
    let mut group = cr.benchmark_group("thousand_walkers");
    group.sample_size(60).measurement_time(Duration::from_secs(10));

    // The core loop over the creatures as built above, then over creatures each built right
    // before its animator is made, as the plugin's spawning does: the animator's buffers land
    // wherever the build's freed temporaries left room, not side by side.
    for (name, scattered) in [("core", false), ("core_scattered", true)] {
        let make = |s: u64| {
            if scattered {
                Arc::new(creature::build(&Genome::sample(Kind::Walking, s)))
            } else {
                all[s as usize].clone()
            }
        };
        let mut set: Vec<Live> = (0..COUNT).map(|s| live(make(s), s)).collect();
        group.bench_function(name, |b| {
            b.iter(|| {
                for l in &mut set {
                    l.a.tick(&l.c, &Flat::default(), control(&l.c), &mut l.pose);
                }
                black_box(&set[0].pose.local[0]);
            });
        });
    }

    for (name, custom) in [("plugin", false), ("plugin_custom_ground", true)] {
        let mut app = app(custom, &all);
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
