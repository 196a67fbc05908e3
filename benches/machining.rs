//! Criterion benchmark: the hobbing program of one gear (the closed
//! two-lobe drive, 24 teeth, module 1.5) and its verification by
//! simulating the cut against the written outline.

use ackerforge::gears::noncircular::curve::{ArcLengthCurve, Member};
use ackerforge::gears::noncircular::machining::program::hobbing;
use ackerforge::gears::noncircular::machining::simulate::{simulate, Cutter};
use ackerforge::gears::noncircular::machining::WorkGear;
use ackerforge::gears::noncircular::pair::closed_pair;
use ackerforge::gears::noncircular::PairSpec;
use ackerforge::gears::transmission::ExpressionLaw;
use ackerforge::math::expr::Expr;
use criterion::{criterion_group, criterion_main, Criterion};
use std::f64::consts::PI;

fn machining(c: &mut Criterion) {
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

criterion_group!(benches, machining);
criterion_main!(benches);
