//! Criterion benchmarks of the steering part of `build` on the thesis
//! template (issue: under 20 ms), and of the whole in-memory assembly.

use ackerforge::design::Design;
use ackerforge::pipeline::analysis::analyse;
use ackerforge::pipeline::run;
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

fn thesis() -> Design {
    Design::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("templates/terrain-vehicle.toml"))
        .unwrap()
}

fn steering(c: &mut Criterion) {
    let design = thesis();
    c.bench_function("steering analysis (thesis template)", |b| {
        b.iter(|| analyse(std::hint::black_box(&design)).unwrap())
    });
    let mut group = c.benchmark_group("build");
    group.sample_size(20);
    group.bench_function("assemble all files in memory (thesis template)", |b| {
        b.iter(|| run(std::hint::black_box(&design)).unwrap())
    });
    group.finish();
}

criterion_group!(benches, steering);
criterion_main!(benches);
