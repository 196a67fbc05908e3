//! Criterion benchmark: one non-circular sector pair of the thesis template
//! (front-2ws), generation of all three outline variants plus the rolling
//! verification over 2001 drive angles (issue target: under 50 ms).

use ackerforge::design::Design;
use ackerforge::gears::noncircular::pair::{closed_pair, generate};
use ackerforge::gears::noncircular::roll::Contour;
use ackerforge::gears::noncircular::verify::{verify, VerifySettings};
use ackerforge::pipeline::analysis::analyse;
use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

fn pair(c: &mut Criterion) {
    let design =
        Design::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("templates/terrain-vehicle.toml"))
            .unwrap();
    let analysis = analyse(&design).unwrap();
    let law = &analysis.pairs[0].law;
    let p = &design.steering.as_ref().unwrap().noncircular;
    let t = law.theta_max();
    let settings = VerifySettings::for_pair(p, p.center_distance, (-t, t), 0.05);
    let mut group = c.benchmark_group("noncircular");
    group.sample_size(10);
    group.bench_function("generate front-2ws pair (3 variants)", |b| {
        b.iter(|| generate(law, p, -t, t).unwrap())
    });
    let gears = generate(law, p, -t, t).unwrap();
    let real = Contour::pair(&gears.drive.outline, &gears.driven.outline);
    let (forward, back) = (
        Contour::pair(&gears.exact_forward.0, &gears.exact_forward.1),
        Contour::pair(&gears.exact_back.0, &gears.exact_back.1),
    );
    group.bench_function("verify front-2ws pair (3 x 2001 poses)", |b| {
        b.iter(|| verify(&real, &forward, &back, law, &settings))
    });
    // The closed two-lobe example (issue target: under 80 ms; ncgears 0.3.1
    // takes about 8 s): generation and rolling, then the whole job.
    let mut closed = ackerforge::gears::noncircular::PairSpec::with_defaults(0.0, 1.5);
    (
        closed.normal_backlash,
        closed.bore_diameter,
        closed.keyway_width,
        closed.keyway_depth,
        closed.outline_tolerance,
    ) = (0.05, 8.0, 3.0, 1.4, 2e-6);
    let two_lobe = ackerforge::gears::transmission::ExpressionLaw(
        ackerforge::math::expr::Expr::parse("phi - 0.08*sin(2*phi)").unwrap(),
    );
    group.bench_function(
        "closed two-lobe pair, 24 teeth, m 1.5 (generate 3 variants + verify 3 x 2001 poses)",
        |b| {
            b.iter(|| {
                let pair = closed_pair(&two_lobe, &closed, 24).unwrap();
                let settings = VerifySettings::for_pair(
                    &closed,
                    pair.center_distance,
                    (0.0, 2.0 * std::f64::consts::PI),
                    0.1,
                );
                verify(
                    &Contour::pair(&pair.drive.outline, &pair.driven.outline),
                    &Contour::pair(&pair.exact_forward.0, &pair.exact_forward.1),
                    &Contour::pair(&pair.exact_back.0, &pair.exact_back.1),
                    &two_lobe,
                    &settings,
                )
            })
        },
    );
    let law_text = ackerforge::pipeline::closed_pair::ClosedLaw::Expression(
        ackerforge::design::LawExpression::closing("phi - 0.08*sin(2*phi)").unwrap(),
    );
    group.bench_function(
        "closed two-lobe pair, the whole closed-pair job (generate, DXF write + re-read, STEP, STL, verify)",
        |b| {
            b.iter(|| {
                ackerforge::pipeline::closed_pair::build(
                    &law_text,
                    24,
                    &closed,
                    ackerforge::pipeline::closed_pair::Naming::ALONE,
                    &|found, allowed| {
                        ackerforge::error::Error::input("--law", (0, 0), "--law", found, allowed)
                    },
                )
                .unwrap()
            })
        },
    );
    group.finish();
}

criterion_group!(benches, pair);
criterion_main!(benches);
