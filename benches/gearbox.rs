//! Gearbox gear sets of issue 4: the planetary tooth-count search, and the
//! sun and planet (profiles at 2 nm, DXF re-read, involute check, rolling
//! over two pitches, data sheets; STEP/STL included).

use ackerforge::analysis::analyse;
use ackerforge::design::Design;
use ackerforge::export::OutputSet;
use ackerforge::gears::planetary::search;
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
    group.bench_function("sun and planet: profiles, files, checks, rolling", |b| {
        b.iter(|| {
            let (mut files, mut parts, mut checks, mut warnings) =
                (OutputSet::default(), Vec::new(), Vec::new(), Vec::new());
            ackerforge::build::planetary::build(
                &design,
                pd,
                pa,
                &mut files,
                &mut parts,
                &mut checks,
                &mut warnings,
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, gearbox);
criterion_main!(benches);
