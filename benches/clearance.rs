//! Clearance benchmarks: one pose-pair distance query, the thesis
//! quarter's whole search, and the same quarter built and searched on the
//! spatial solver (the route a spatial linkage and the optimiser's
//! clearance constraint take).

use ackerforge::clearance::{pairs, search, shapes, Quarter, Settings};
use ackerforge::design::Design;
use ackerforge::pipeline::analysis::analyse;
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

fn bench(c: &mut Criterion) {
    let mut design = Design::load(Path::new("templates/terrain-vehicle.toml")).unwrap();
    let clearance = design.clearance.take().unwrap();
    let analysis = analyse(&design).unwrap();
    let s = design.suspension.as_ref().unwrap();
    let sa = analysis.suspension.as_ref().unwrap();
    let range = sa.spring_range();
    let steer = ackerforge::pipeline::analysis::clearance::lock_range(&analysis.modes);
    let sizes = &s.solids.as_ref().unwrap().sizes;
    let q = Quarter::new(
        &s.mechanism,
        sizes,
        range,
        (s.travel, steer),
        Vec::new(),
        None,
    )
    .unwrap();
    let frames = q.frames(&[100.0]).unwrap();
    let wheel = q.parts.iter().position(|p| p.id == "wheel").unwrap();
    let tube = q
        .parts
        .iter()
        .position(|p| p.id == "lower-arm-tube-x1515")
        .unwrap();
    c.bench_function(
        "clearance/pose-pair distance (wheel vs lower-arm tube)",
        |b| {
            b.iter(|| {
                let (pa, pb) = (
                    q.place(&frames[0], wheel, -0.5),
                    q.place(&frames[0], tube, -0.5),
                );
                shapes::gap(&q.parts[wheel].solid, &pa, &q.parts[tube].solid, &pb)
            })
        },
    );
    let required = |_: &str, _: &str| 5.0;
    let list = pairs(
        &q,
        &["upper-arm".into(), "rocker".into(), "vehicle-body".into()],
        &required,
    );
    let settings = Settings {
        tolerance: clearance.tolerance,
        max_cells: clearance.max_cells,
    };
    let mut group = c.benchmark_group("clearance");
    group.sample_size(10);
    group.bench_function("thesis quarter search (all pairs, no keep-outs)", |b| {
        b.iter(|| search(&q, &list, settings, &|_| {}).unwrap())
    });
    let spatial = Some((&s.spatial.model, &s.spatial.roles));
    let build = || {
        Quarter::new(
            &s.mechanism,
            sizes,
            range,
            (s.travel, steer),
            Vec::new(),
            spatial,
        )
        .unwrap()
    };
    group.bench_function("thesis quarter on the spatial solver: built", |b| {
        b.iter(build)
    });
    let q3 = build();
    group.bench_function("thesis quarter on the spatial solver: search", |b| {
        b.iter(|| search(&q3, &list, settings, &|_| {}).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
