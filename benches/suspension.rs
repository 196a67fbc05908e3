//! Suspension figures: a closed-form pose, a Newton pose, and a
//! 10 001-pose sweep with every figure (closed-form route).

use ackerforge::design::Design;
use ackerforge::suspension::sweep::closed_sweep;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use std::path::Path;

fn benches(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("templates/terrain-vehicle.toml");
    let design = Design::load(&path).unwrap();
    let s = design.suspension.as_ref().unwrap();
    let m = &s.mechanism;
    let mech = m.closed.as_ref().unwrap();
    let theta = 355.4f64.to_radians();
    c.bench_function("suspension closed-form pose", |b| {
        b.iter(|| mech.pose(&m.linkage, black_box(theta)))
    });
    let solver = m.solver_angle();
    let design_state = solver.design_state();
    let near = solver
        .track(&design_state, (355.0f64 - 335.26).to_radians(), 0.01)
        .unwrap();
    let target = (355.4f64.to_radians()) - m.design_drive_angle();
    c.bench_function("suspension Newton pose (from a pose 0.4 deg away)", |b| {
        b.iter(|| solver.newton(black_box(&near.q), black_box(target)))
    });
    c.bench_function(
        "suspension sweep 10001 poses, all figures (closed form)",
        |b| b.iter(|| closed_sweep(m, black_box(s.travel), 10_001)),
    );
}

criterion_group!(group, benches);
criterion_main!(group);
