//! Animation speed: one animator tick (root motion, gait, IK, damped chains, the pose written
//! as world-space joint matrices) per kind, and for walkers by leg-pair count; and batches of
//! 10,000 creatures ([`AnimatorBatch`]) per kind on one thread, walkers on one and two.

use std::hint::black_box;

use std::sync::Arc;

use creature::{Animator, AnimatorBatch, Control, Creature, Flat, Genome, Kind, LimbKind, Pose};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_main};
use glam::Vec3;

struct Live {
    c: Creature,
    a: Animator,
    pose: Pose,
}

fn live(c: Creature) -> Live {
    let g = Flat::default();
    let mut a = Animator::new(&c, &g);
    let mut pose = Pose::rest(&c);
    // Warm up into a steady gait.
    for _ in 0..120 {
        a.tick(&c, &g, Control { forward: c.speed, turn: 0.2 }, &mut pose);
    }
    Live { c, a, pose }
}

fn bench_set(
    group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    id: BenchmarkId,
    set: &mut [Live],
) {
    let g = Flat::default();
    let mut i = 0;
    group.bench_function(id, |b| {
        b.iter(|| {
            i = (i + 1) % set.len();
            let l = &mut set[i];
            let control = Control { forward: l.c.speed, turn: 0.2 };
            l.a.tick(&l.c, &g, control, &mut l.pose);
            black_box(&l.pose.world[0]);
        });
    });
}

fn animate(c: &mut Criterion) {
    let mut group = c.benchmark_group("tick");
    for kind in Kind::ALL {
        let mut set: Vec<Live> = (0..32).map(|s| live(creature::build(&Genome::sample(kind, s)))).collect();
        bench_set(&mut group, BenchmarkId::new("kind", kind.name()), &mut set);
    }
    // Walkers by number of leg pairs.
    for pairs in 1..=4usize {
        let mut set: Vec<Live> = (0..4000)
            .map(|s| creature::build(&Genome::sample(Kind::Walking, s)))
            .filter(|c| c.limbs.iter().filter(|l| l.kind == LimbKind::Leg).count() == 2 * pairs)
            .take(16)
            .map(live)
            .collect();
        if !set.is_empty() {
            bench_set(&mut group, BenchmarkId::new("walker_pairs", pairs), &mut set);
        }
    }
    group.finish();
    batched(c);
}

/// Instances in a batch.
const BATCH: usize = 10_000;

/// A batch of [`BATCH`] creatures of `kind`: 100 designs (seeds 0–99), 100 of each, spread
/// over the ground and warmed up into their gaits.
fn batch_of(kind: Kind) -> AnimatorBatch {
    let g = Flat::default();
    let designs: Vec<Arc<Creature>> = (0..100).map(|s| Arc::new(creature::build(&Genome::sample(kind, s)))).collect();
    let mut b = AnimatorBatch::new();
    for i in 0..BATCH {
        let c = &designs[i % designs.len()];
        let id = b.add(c.clone(), &g, Vec3::new((i % 100) as f32 * 4.0, 0.0, (i / 100) as f32 * 4.0), 0.0);
        b.set_control(id, Control { forward: c.speed, turn: 0.2 });
    }
    for _ in 0..120 {
        b.tick(&g);
    }
    b
}

/// Batches of 10,000: per kind on one thread, beside the same creatures as 10,000 single
/// [`Animator`]s, and walkers on one and two threads. Each iteration ticks all 10,000 once;
/// the throughput is per creature.
fn batched(c: &mut Criterion) {
    let g = Flat::default();
    let mut group = c.benchmark_group("batch");
    group.sample_size(20).throughput(Throughput::Elements(BATCH as u64));
    for kind in Kind::ALL {
        // The same 10,000 creatures as single animators, each with its own arrays and pose.
        let designs: Vec<Creature> = (0..100).map(|s| creature::build(&Genome::sample(kind, s))).collect();
        let mut singles: Vec<(usize, Animator, Pose)> = (0..BATCH)
            .map(|i| {
                let c = &designs[i % designs.len()];
                let mut a = Animator::new(c, &g);
                a.position = Vec3::new((i % 100) as f32 * 4.0, 0.0, (i / 100) as f32 * 4.0);
                a.reset(c, &g);
                (i % designs.len(), a, Pose::rest(c))
            })
            .collect();
        let tick_all = |singles: &mut [(usize, Animator, Pose)]| {
            for (d, a, pose) in singles.iter_mut() {
                let c = &designs[*d];
                a.tick(c, &g, Control { forward: c.speed, turn: 0.2 }, pose);
            }
        };
        for _ in 0..120 {
            tick_all(&mut singles);
        }
        group.bench_function(BenchmarkId::new("single", kind.name()), |it| {
            it.iter(|| {
                tick_all(&mut singles);
                black_box(&singles);
            });
        });
        drop(singles);
        let mut b = batch_of(kind);
        group.bench_function(BenchmarkId::new("serial", kind.name()), |it| {
            it.iter(|| {
                b.tick_serial(&g);
                black_box(&b);
            });
        });
        if kind == Kind::Walking {
            for threads in [1, 2] {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("a thread pool");
                group.bench_function(BenchmarkId::new("threads/walking", threads), |it| {
                    it.iter(|| {
                        pool.install(|| b.tick(&g));
                        black_box(&b);
                    });
                });
            }
        }
    }
    group.finish();
}

mod group {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::animate);
}

criterion_main!(group::benches);
