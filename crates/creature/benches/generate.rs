//! Generation speed: building one creature of each kind from its genome, and sampling plus
//! building together. The thesis asked for 0.5 s per creature; we ask for 0.5 ms.

use creature::{Genome, Kind};
use criterion::{BenchmarkId, Criterion, criterion_main};
use std::hint::black_box;

/// Seeds cycled through so the measurement averages over body shapes and bone counts.
const SEEDS: u64 = 64;

fn generate(c: &mut Criterion) {
    let mut group = c.benchmark_group("generate");
    for kind in Kind::ALL {
        let genomes: Vec<Genome> = (0..SEEDS).map(|s| Genome::sample(kind, s)).collect();
        let mut i = 0;
        group.bench_function(BenchmarkId::new("build", kind.name()), |b| {
            b.iter(|| {
                i = (i + 1) % genomes.len();
                black_box(creature::build(black_box(&genomes[i])))
            });
        });
        let mut seed = 0u64;
        group.bench_function(BenchmarkId::new("sample_and_build", kind.name()), |b| {
            b.iter(|| {
                seed = (seed + 1) % SEEDS;
                black_box(creature::build(&Genome::sample(kind, black_box(seed))))
            });
        });
    }
    group.finish();
}

mod group {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::generate);
}

criterion_main!(group::benches);
