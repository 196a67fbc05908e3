//! Spatial suspension kinematics: one Newton pose and 101-pose sweeps of an
//! inclined-axis double wishbone (body and natural-coordinate
//! formulations) and of the thesis' front-view linkage mapped to space.

#[allow(dead_code)] // the sign-test corners are for tests/spatial.rs
#[path = "../tests/fixtures/spatial_designs.rs"]
mod designs;

use ackerforge::design::Design;
use ackerforge::suspension::spatial::body::BodySolver;
use ackerforge::suspension::spatial::loads::{sweep_loads, LoadCase};
use ackerforge::suspension::spatial::model::Driver;
use ackerforge::suspension::spatial::natural::NaturalSolver;
use ackerforge::suspension::spatial::planar::from_planar;
use ackerforge::suspension::spatial::{march, Formulation};
use ackerforge::suspension::sweep::travel_points;
use criterion::{black_box, criterion_group, criterion_main, Criterion};
use std::path::Path;

fn benches(c: &mut Criterion) {
    let (model, roles) = designs::corner(&designs::inclined());
    let driver = Driver::PointZ {
        point: roles.wheel_centre,
    };
    let solver = BodySolver::new(&model, driver).unwrap();
    let near = solver.track(&solver.design_state(), 349.0, 2.0).unwrap();
    c.bench_function(
        "spatial pose, double wishbone (Newton from a pose 1 mm away)",
        |b| b.iter(|| solver.newton(black_box(&near), black_box(350.0))),
    );
    c.bench_function(
        "spatial pose, double wishbone (tangent predictor + Newton, 1 mm)",
        |b| b.iter(|| solver.track(black_box(&near), black_box(350.0), 2.0)),
    );
    let zs = travel_points([240.0, 400.0], 101);
    c.bench_function("spatial sweep 101 poses, double wishbone (body)", |b| {
        b.iter(|| march(&solver, black_box(&zs), 2.0))
    });
    let natural = NaturalSolver::new(&model, roles.wheel_centre).unwrap();
    c.bench_function(
        "spatial sweep 101 poses, double wishbone (natural coordinates)",
        |b| b.iter(|| march(&natural, black_box(&zs), 2.0)),
    );
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("templates/terrain-vehicle.toml");
    let design = Design::load(&path).unwrap();
    let sd = design.suspension.as_ref().unwrap();
    let (thesis, thesis_roles) = from_planar(&sd.mechanism, 0.0).unwrap();
    let thesis_solver = BodySolver::new(
        &thesis,
        Driver::PointZ {
            point: thesis_roles.wheel_centre,
        },
    )
    .unwrap();
    let thesis_zs = travel_points(sd.travel, 101);
    c.bench_function(
        "spatial sweep 101 poses over -250..250 mm, thesis linkage (7 bodies)",
        |b| b.iter(|| march(&thesis_solver, black_box(&thesis_zs), 5.0)),
    );
    // The template as the pipeline solves it: [suspension.spatial]'s model,
    // steps of at most 2 mm, with the tyre-force loads at every pose.
    let sp = &sd.spatial;
    let driver = Driver::PointZ {
        point: sp.roles.wheel_centre,
    };
    let designed = BodySolver::new(&sp.model, driver).unwrap();
    let near = designed.track(&designed.design_state(), -1.0, 2.0).unwrap();
    c.bench_function(
        "spatial pose, thesis template as designed (tangent predictor + Newton, 1 mm)",
        |b| b.iter(|| designed.track(black_box(&near), black_box(0.0), 2.0)),
    );
    c.bench_function(
        "spatial sweep 101 poses, thesis template as designed (the pipeline's sweep)",
        |b| b.iter(|| march(&designed, black_box(&thesis_zs), 2.0)),
    );
    let case = LoadCase {
        contact: (sp.model.owner(sp.roles.contact), sp.roles.contact),
        tyre_force: sd.loads.tyre_force,
        spring: sp.roles.spring.unwrap(),
    };
    c.bench_function(
        "spatial joint loads 101 poses, thesis template as designed",
        |b| b.iter(|| sweep_loads(&designed, black_box(&thesis_zs), 2.0, &case)),
    );
}

criterion_group!(group, benches);
criterion_main!(group);
