//! Criterion benchmarks of the machining programs: every program of the
//! thesis template's non-circular gears plus their verification (the
//! `[machining]` stage of a build: 6 sector gears x hobbing and shaping,
//! each program written, re-read, its cut simulated and the X + 0.05 mm
//! program simulated too), and the hobbing program of one closed gear
//! with its simulated cut.

use ackerforge::design::{Design, MachiningDesign};
use ackerforge::gears::noncircular::curve::{ArcLengthCurve, Member};
use ackerforge::gears::noncircular::machining::program::hobbing;
use ackerforge::gears::noncircular::machining::simulate::{simulate, Cutter};
use ackerforge::gears::noncircular::machining::WorkGear;
use ackerforge::gears::noncircular::pair::closed_pair;
use ackerforge::gears::noncircular::PairSpec;
use ackerforge::gears::transmission::ExpressionLaw;
use ackerforge::math::expr::Expr;
use ackerforge::pipeline::{machining, Stage};
use criterion::{criterion_group, criterion_main, Criterion};
use std::f64::consts::PI;
use std::path::Path;

fn template(c: &mut Criterion) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("templates/terrain-vehicle.toml");
    let mut design = Design::load(&path).unwrap();
    design.machining = None;
    let outcome = ackerforge::pipeline::run(&design).unwrap();
    let m = MachiningDesign::default();
    // The stage holds only what the machining reads: the gears' DXFs.
    let dxfs: Vec<(String, Vec<u8>)> = outcome
        .files
        .files()
        .iter()
        .filter(|(p, _)| p.starts_with("dxf"))
        .map(|(p, b)| (p.to_string_lossy().into_owned(), b.clone()))
        .collect();
    let mut group = c.benchmark_group("machining");
    group.sample_size(10);
    group.bench_function(
        "thesis template: all programs (6 gears x hobbing, shaping) + their verification",
        |b| {
            b.iter(|| {
                let mut stage = Stage::default();
                for (p, bytes) in &dxfs {
                    stage.files.add(p, bytes.clone());
                }
                machining::run(
                    &m,
                    &design,
                    &outcome.analysis,
                    &outcome.gears,
                    &outcome.closed,
                    &mut stage,
                )
                .unwrap()
            })
        },
    );
    group.finish();
}

fn one_gear(c: &mut Criterion) {
    let mut p = PairSpec::with_defaults(0.0, 1.5);
    (
        p.normal_backlash,
        p.bore_diameter,
        p.keyway_width,
        p.keyway_depth,
        p.outline_tolerance,
    ) = (0.05, 8.0, 3.0, 1.4, 2e-6);
    let law = ExpressionLaw(Expr::parse("phi - 0.08*sin(2*phi)").unwrap());
    let pair = closed_pair(&law, &p, 24).unwrap();
    let curve = ArcLengthCurve::new(
        &law,
        pair.center_distance,
        Member::Drive,
        -PI - 1.0,
        PI + 1.0,
    );
    let work = WorkGear::of_pair(&curve, &p, Member::Drive, pair.drive.spaces);
    let mut group = c.benchmark_group("machining");
    group.sample_size(10);
    group.bench_function(
        "two-lobe drive: hobbing program (0.5 um scallop) + simulated cut at 10 um spacing",
        |b| {
            b.iter(|| {
                let (program, rack) = hobbing(&work, 30.0, 0.5e-3).unwrap();
                simulate(
                    &work,
                    &program,
                    Cutter::Hob(&rack),
                    &pair.drive.outline,
                    0.01,
                )
                .unwrap()
            })
        },
    );
    group.finish();
}

criterion_group!(benches, template, one_gear);
criterion_main!(benches);
