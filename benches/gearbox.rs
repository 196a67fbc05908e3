//! Gearbox gear sets: the planetary tooth-count search, and the
//! whole gearbox (sun, planet and ring profiles, DXF re-read, involute
//! checks, rolls, carrier, bevel blanks, data sheets) without and with
//! STEP/STL (issue target: under 200 ms without).

use ackerforge::design::Design;
use ackerforge::gears::planetary::search;
use ackerforge::pipeline::analysis::analyse;
use ackerforge::pipeline::{bevel, planetary, Solids, Stage};
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

fn gearbox(c: &mut Criterion) {
    let design =
        Design::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("templates/terrain-vehicle.toml"))
            .unwrap();
    let analysis = analyse(&design).unwrap();
    let pd = design.planetary.as_ref().unwrap();
    let pa = analysis.planetary.as_ref().unwrap();
    let mut group = c.benchmark_group("gearbox");
    group.bench_function("planetary tooth-count search (suns 8-40, N 3-6)", |b| {
        b.iter(|| search(std::hint::black_box(&pd.spec)))
    });
    group.sample_size(10);
    group.bench_function(
        "full gearbox without STEP/STL (search, sun, planet, ring, carrier, bevel blanks: profiles, DXF + re-read, checks, rolls)",
        |b| {
            b.iter(|| {
                let mut stage = Stage::default();
                search(std::hint::black_box(&pd.spec));
                planetary::build(&design, pd, pa, Solids::Skip, &mut stage).unwrap();
                bevel::build(&design, Solids::Skip, &mut stage).unwrap();
                stage
            })
        },
    );
    group.bench_function("the same with STEP/STL", |b| {
        b.iter(|| {
            let mut stage = Stage::default();
            planetary::build(&design, pd, pa, Solids::Make, &mut stage).unwrap();
            bevel::build(&design, Solids::Make, &mut stage).unwrap();
            stage
        })
    });
    group.finish();
}

criterion_group!(benches, gearbox);
criterion_main!(benches);
