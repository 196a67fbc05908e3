//! `[suspension.spatial]` in a design file: the thesis template's section
//! (every axis along x) gives the planar sweep to 1e-9 mm, a copy with its
//! pivot axes tilted a few degrees gives a different wheel path on which the
//! body and natural-coordinate formulations agree, and bad sections are
//! refused naming their field (exit 2, nothing written).

mod common;

use ackerforge::design::Design;
use ackerforge::pipeline::analysis::{analyse_before_clearance, Analysis};

/// The template's pivot axes, each rear point raised and moved inboard so
/// the axes tilt 3 degrees in side view and 2 in plan view.
fn tilted_text() -> String {
    let mut text = std::fs::read_to_string(common::template()).unwrap();
    let axes = [
        ("A", [273.0, 317.0]),
        ("B", [273.0, 147.0]),
        ("C", [351.0, 111.0]),
        ("D", [351.0, -59.0]),
    ];
    let (side, plan) = (3f64.to_radians().tan(), 2f64.to_radians().tan());
    for (name, [y, z]) in axes {
        let from = format!(
            "{name} = {{ front = [1515.0, {y:.1}, {z:.1}], rear = [945.0, {y:.1}, {z:.1}] }}"
        );
        let to = format!(
            "{name} = {{ front = [1515.0, {y:.1}, {z:.1}], rear = [945.0, {}, {}] }}",
            y - 570.0 * plan,
            z + 570.0 * side
        );
        assert!(text.contains(&from), "template lacks {from}");
        text = text.replacen(&from, &to, 1);
    }
    text
}

fn analysis(text: &str) -> (Design, Analysis) {
    let d = common::design_from(text).unwrap();
    let a = analyse_before_clearance(&d).unwrap();
    (d, a)
}

fn check(a: &Analysis, id: &str) -> Option<f64> {
    a.checks.iter().find(|c| c.id == id).map(|c| {
        assert!(c.pass, "{id}: {c:?}");
        c.value
    })
}

#[test]
fn template_equals_the_planar_sweep_and_a_tilted_copy_does_not() {
    let (_, a) = analysis(&std::fs::read_to_string(common::template()).unwrap());
    let sa = a.suspension.as_ref().unwrap();
    let planar = check(&a, "suspension-spatial-equals-planar").expect("a planar check");
    assert!(planar <= 1e-9, "{planar}");
    assert!(check(&a, "suspension-spatial-formulations-agree").unwrap() <= 1e-6);
    for (f, p) in sa.spatial.figures.iter().zip(&sa.sweep.figures) {
        assert!((f.camber - p.camber).abs() < 1e-10);
        assert!(f.toe_change.abs() < 1e-10 && f.caster.unwrap().abs() < 1e-10);
        assert!((f.wheel_centre_lateral - p.lateral_centre).abs() < 1e-9);
    }
    let (d, t) = analysis(&tilted_text());
    assert!(d.suspension.as_ref().unwrap().spatial.given);
    assert!(check(&t, "suspension-spatial-equals-planar").is_none());
    let agree = check(&t, "suspension-spatial-formulations-agree").unwrap();
    assert!(agree <= 1e-6, "{agree}");
    let ts = &t.suspension.as_ref().unwrap().spatial;
    let x_travel = ts
        .figures
        .iter()
        .map(|f| (f.wheel_centre[0] - 1230.0).abs())
        .fold(0.0, f64::max);
    let toe = ts
        .figures
        .iter()
        .map(|f| f.toe_change.abs())
        .fold(0.0, f64::max);
    assert!(
        x_travel > 1.0,
        "tilted axes move the wheel centre in x: {x_travel}"
    );
    assert!(
        toe > 1e-4,
        "tilted axes steer the wheel over the travel: {toe}"
    );
}

fn refusal(text: &str) -> String {
    let Err(err) = common::design_from(text) else {
        panic!("a refusal expected")
    };
    assert_eq!(err.exit_code(), 2);
    err.to_string()
}

#[test]
fn bad_spatial_sections_name_their_field() {
    let g = "G = { at = [1326.0, 708.0, 107.0] }";
    let cases = [
        (
            g,
            "G = { at = [1326.0, 708.0] }",
            "suspension.spatial.hardpoints.G.at",
            "three numbers",
        ),
        (
            g,
            "G = { at = [1326.0, 708.0, 1e9] }",
            "suspension.spatial.hardpoints.G.at[2]",
            "[-20000, 20000]",
        ),
        (
            g,
            "Q = { at = [1326.0, 708.0, 107.0] }",
            "suspension.spatial.hardpoints.Q",
            "hardpoint",
        ),
        (g, "G = { }", "suspension.spatial.hardpoints.G", "front"),
        (
            g,
            "G = { front = [1326.0, 708.0, 107.0], rear = [1326.0, 708.0, 107.5] }",
            "suspension.spatial.hardpoints.G.rear",
            "at least 1 mm",
        ),
        (
            "F = { at = [1286.0, 554.0, 501.0] }",
            "F = { front = [1286.0, 554.0, 501.0], rear = [1200.0, 554.0, 501.0] }",
            "suspension.spatial.hardpoints.F",
            "only for a pin",
        ),
        (
            "x_mm = 1230.0\n\n[suspension.spatial.hardpoints]",
            "x_mm = -3e4\n\n[suspension.spatial.hardpoints]",
            "suspension.spatial.x_mm",
            "[-20000, 20000]",
        ),
        (
            g,
            "G = { at = [1326.0, 708.0, 107.0] }\nJ = { at = [1230.0, 913.0, -400.0] }",
            "suspension.spatial.hardpoints",
            "kingpin",
        ),
    ];
    for (from, to, field, words) in cases {
        let err = refusal(&common::template_with(from, to));
        assert!(err.contains(field) && err.contains(words), "{to}: {err}");
    }
}

#[test]
fn a_refused_spatial_section_exits_2_and_writes_nothing() {
    let dir = common::design_dir();
    let text = common::template_with(
        "G = { at = [1326.0, 708.0, 107.0] }",
        "G = { at = [1326.0, 708.0] }",
    );
    std::fs::write(dir.path().join("bad.toml"), text).unwrap();
    let (code, _, stderr) = common::run_bounded(
        dir.path(),
        &["build", "bad.toml", "--out", "out"],
        std::time::Duration::from_secs(60),
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("suspension.spatial.hardpoints.G.at"),
        "{stderr}"
    );
    assert!(!dir.path().join("out").exists());
}

fn check_of<'a>(a: &'a Analysis, id: &str) -> &'a ackerforge::pipeline::analysis::Check {
    a.checks.iter().find(|c| c.id == id).expect(id)
}

#[test]
fn joint_loads_balance_and_a_thin_wall_fails_the_stress_check() {
    let lateral = common::template_with(
        "vertical_n = 8461.0",
        "vertical_n = 8461.0\nlateral_n = -3000.0\nlongitudinal_n = 1500.0",
    );
    for text in [
        std::fs::read_to_string(common::template()).unwrap(),
        lateral,
        tilted_text(),
    ] {
        let (_, a) = analysis(&text);
        for id in [
            "suspension-loads-free-bodies",
            "suspension-loads-spring-power",
            "suspension-tube-stress",
            "suspension-tube-buckling",
        ] {
            let c = check_of(&a, id);
            assert!(c.pass, "{id}: {c:?}");
        }
        assert!(check_of(&a, "suspension-loads-free-bodies").value <= 1e-6);
        let loads = a.suspension.as_ref().unwrap().loads.as_ref().unwrap();
        assert_eq!(loads.links.len(), 5);
        assert!(loads
            .links
            .iter()
            .all(|k| k.tension + k.compression > 100.0));
        assert!(
            loads.poses.iter().all(|p| p.spring_tension < 0.0),
            "the spring is compressed in bound"
        );
    }
    let (_, thin) = analysis(&common::template_with(
        "tube_wall_mm = 3.0",
        "tube_wall_mm = 0.2",
    ));
    let stress = check_of(&thin, "suspension-tube-stress");
    assert!(!stress.pass && stress.value > stress.limit, "{stress:?}");
    let (_, slender) = analysis(&common::template_with(
        "youngs_modulus_mpa = 210000.0",
        "youngs_modulus_mpa = 1000.0",
    ));
    let buckling = check_of(&slender, "suspension-tube-buckling");
    assert!(!buckling.pass && buckling.value < 1.0, "{buckling:?}");
    let err = refusal(&common::template_with(
        "safety_factor = 1.5",
        "safety_factor = 0.5",
    ));
    assert!(
        err.contains("suspension.loads.safety_factor") && err.contains("[1, 20]"),
        "{err}"
    );
}
