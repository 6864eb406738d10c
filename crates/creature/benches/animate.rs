//! Animation speed: one animator tick (root motion, gait, IK, damped chains, the pose written
//! as world-space joint matrices) per kind, and for walkers by leg-pair count.

use std::hint::black_box;

use creature::{Animator, Control, Creature, Flat, Genome, Kind, LimbKind, Pose};
use criterion::{BenchmarkId, Criterion, criterion_main};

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
}

mod group {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::animate);
}

criterion_main!(group::benches);
