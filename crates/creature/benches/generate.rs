//! Generation speed: building one creature of each kind from its genome, and sampling plus
//! building together. The thesis asked for 0.5 s per creature; we ask for 0.5 ms.
//!
//! And the paint's two ways (`paint/`): the body's pattern at each of its faces, as the build
//! colours them, against the same pattern sampled as a texture of three sizes
//! ([`creature::paint::cylinder_texture`]; the bytes each way are `creature-gltf`'s
//! `texture_study` example).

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

fn paint(c: &mut Criterion) {
    let mut group = c.benchmark_group("paint");
    let genomes: Vec<Genome> = (0..16).map(|s| Genome::sample(Kind::Walking, s)).collect();
    // Each walker's body faces' centroids and the body's bounds, at rest.
    let bodies: Vec<(Vec<glam::Vec3>, (glam::Vec3, glam::Vec3))> = genomes
        .iter()
        .map(|g| {
            let c = creature::build(g);
            let body = c.part("body").expect("a body");
            let m = &c.mesh;
            let centroids = m.triangles[body.triangles.clone()]
                .iter()
                .map(|t| t.iter().map(|&k| m.positions[k as usize]).sum::<glam::Vec3>() / 3.0)
                .collect();
            let bounds = m.positions[body.vertices.clone()]
                .iter()
                .fold((glam::Vec3::MAX, glam::Vec3::MIN), |(l, h), p| (l.min(*p), h.max(*p)));
            (centroids, bounds)
        })
        .collect();
    let mut i = 0;
    group.bench_function("faces", |b| {
        b.iter(|| {
            i = (i + 1) % genomes.len();
            let (g, (centroids, (lo, hi))) = (&genomes[i], &bodies[i]);
            let size = (*hi - *lo).max(glam::Vec3::splat(1e-6));
            let colours: Vec<[f32; 3]> = centroids
                .iter()
                .map(|p| {
                    let rel = ((*p - *lo) / size).clamp(glam::Vec3::ZERO, glam::Vec3::ONE);
                    creature::paint::body_colour(&g.paint, &g.palette, g.stripes, rel, *p, size.z)
                })
                .collect();
            black_box(colours)
        });
    });
    for (w, h) in [(64, 32), (128, 64), (256, 128)] {
        let mut i = 0;
        group.bench_function(BenchmarkId::new("texture", format!("{w}x{h}")), |b| {
            b.iter(|| {
                i = (i + 1) % genomes.len();
                let g = &genomes[i];
                black_box(creature::paint::cylinder_texture(&g.paint, &g.palette, g.stripes, bodies[i].1, w, h))
            });
        });
    }
    group.finish();
}

mod group {
    #![allow(missing_docs)]
    criterion::criterion_group!(benches, super::generate, super::paint);
}

criterion_main!(group::benches);
