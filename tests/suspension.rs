//! Suspension kinematics: the thesis tables, the two solution routes
//! against each other and against finite differences, and bad designs.

mod common;

use ackerforge::design::Design;
use ackerforge::suspension::sweep;

fn thesis() -> Design {
    Design::load(&common::template()).unwrap()
}

#[test]
fn thesis_tables_reproduce() {
    let (_, build) = common::thesis_build();
    let rows: Vec<_> = build
        .comparisons
        .iter()
        .filter(|c| c.source.starts_with("Table 5."))
        .collect();
    assert!(rows.len() >= 120, "{} suspension rows", rows.len());
    for c in &rows {
        assert_eq!(
            c.status,
            ackerforge::pipeline::thesis::Status::Pass,
            "{c:?}"
        );
    }
    for id in [
        "t5.4-rest-theta1",
        "t5.7-g-e-omega-1",
        "t5.8-vls-1",
        "t5.10-c7-ay-0",
    ] {
        assert!(rows.iter().any(|c| c.id == id), "missing {id}");
    }
    let sigma = build
        .comparisons
        .iter()
        .find(|c| c.id == "eq5.32-sigma-printed")
        .unwrap();
    assert!((sigma.computed - 12.28).abs() < 0.005);
}

#[test]
fn newton_and_closed_form_agree_everywhere() {
    let d = thesis();
    let s = d.suspension.as_ref().unwrap();
    let m = &s.mechanism;
    let thetas: Vec<f64> = (0..=400)
        .map(|k| (335.3 + 42.9 * k as f64 / 400.0).to_radians())
        .collect();
    let newton = m.newton_at_angle(&thetas).unwrap();
    let mut worst: f64 = 0.0;
    for (t, n) in thetas.iter().zip(&newton) {
        let c = m.closed_at_angle(*t).unwrap();
        for (p, q) in n.points.iter().zip(&c.points) {
            worst = worst.max((p[0] - q[0]).hypot(p[1] - q[1]));
        }
        assert!((n.spring_rate - c.spring_rate).abs() < 1e-9);
        assert!((n.centre_rate[0] - c.centre_rate[0]).abs() < 1e-9);
    }
    assert!(worst < 1e-9, "routes differ by {worst} mm");
}

#[test]
fn rates_match_finite_differences() {
    let d = thesis();
    let s = d.suspension.as_ref().unwrap();
    let m = &s.mechanism;
    let h = 1e-3;
    let zs = [
        -200.0,
        -200.0 - h,
        -200.0 + h,
        0.0,
        -h,
        h,
        180.0,
        180.0 - h,
        180.0 + h,
    ];
    let p = m.newton_at_z(&zs).unwrap();
    for k in [0, 3, 6] {
        let (lo, hi) = (&p[k + 1], &p[k + 2]);
        let c = m.roles.wheel_centre;
        let dy = (hi.points[c][0] - lo.points[c][0]) / (2.0 * h);
        assert!(
            (dy - p[k].centre_rate[0]).abs() < 1e-6,
            "{dy} vs {}",
            p[k].centre_rate[0]
        );
        let ls = |x: &ackerforge::suspension::Pose| m.spring_length(x).unwrap();
        let dl = (ls(hi) - ls(lo)) / (2.0 * h);
        assert!((dl - p[k].spring_rate).abs() < 1e-6);
    }
    // Accelerations: the Newton acceleration equations against the closed
    // form's eqs 5.42-5.45 over the road input.
    let x = s.excitation.as_ref().unwrap();
    let times: Vec<f64> = (0..=20).map(|k| k as f64 * 0.3).collect();
    let newton = ackerforge::suspension::motion::newton_motion(m, &x.road, &times).unwrap();
    let closed = ackerforge::suspension::motion::closed_motion(m, &x.road, &times).unwrap();
    let rocker = m.linkage.slot[m.drive_body].unwrap();
    for (n, c) in newton.iter().zip(&closed) {
        let r = &n.bodies[rocker];
        assert!(
            (r.omega - c.omega[2]).abs() < 1e-9,
            "omega3 {} vs {}",
            r.omega,
            c.omega[2]
        );
        assert!(
            (r.epsilon - c.epsilon[2]).abs() < 1e-8,
            "eps3 {} vs {}",
            r.epsilon,
            c.epsilon[2]
        );
        let [_, v, a] = n.spring.unwrap();
        assert!((v - c.spring[1]).abs() < 1e-8 && (a - c.spring[2]).abs() < 1e-7);
    }
}

#[test]
fn thesis_camber_is_zero_and_a_broken_parallelogram_is_not() {
    let d = thesis();
    let s = d.suspension.as_ref().unwrap();
    let sw = sweep::sweep(&s.mechanism, s.travel, 101).unwrap();
    let worst = sw
        .figures
        .iter()
        .map(|f| f.camber.abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-12, "camber {worst}");
    assert_eq!(sw.figures.len(), 101);
    // Raise I by 10 mm: C-D-I-H is no longer a parallelogram, the knuckle
    // turns, and the closed form must be refused.
    let text = common::template_with("I = [-876.0, -351.0]", "I = [-876.0, -341.0]");
    let err = common::design_from(&text).unwrap_err().to_string();
    assert!(err.contains("suspension.closed_form"), "{err}");
    let text = text.replace("closed_form = \"thesis\"", "closed_form = \"none\"");
    let d = common::design_from(&text).unwrap();
    let s = d.suspension.as_ref().unwrap();
    let sw = sweep::sweep(&s.mechanism, s.travel, 101).unwrap();
    let worst = sw
        .figures
        .iter()
        .map(|f| f.camber.abs())
        .fold(0.0, f64::max);
    assert!(worst.to_degrees() > 0.1, "camber {}", worst.to_degrees());
}

fn input_error(text: &str) -> String {
    let d = common::design_from(text);
    let err = match d {
        Err(e) => e,
        Ok(d) => ackerforge::pipeline::run(&d).err().expect("an error"),
    };
    assert_eq!(err.exit_code(), 2);
    err.to_string()
}

#[test]
fn bad_suspensions_are_rejected_with_their_field() {
    let cases = [
        (
            "rocker = { points = [\"G\", \"E\"] }",
            "rocker = { points = [\"G\", \"Q\"] }",
            "suspension.bodies.rocker.points",
        ),
        (
            "rocker = { points = [\"G\", \"E\"] }",
            "",
            "suspension.bodies",
        ),
        (
            "travel_mm = [-250.0, 250.0]",
            "travel_mm = [-250.0, 900.0]",
            "suspension.travel_mm",
        ),
        (
            "angle = \"theta3\"",
            "angle = \"theta9\"",
            "suspension.drive.angle",
        ),
        (
            "angle = \"theta3\"",
            "angle = \"theta4\"",
            "suspension.drive.angle",
        ),
        (
            "wheel_centre = \"M\"",
            "wheel_centre = \"E\"",
            "suspension.roles.wheel_centre",
        ),
        (
            "kingpin = [\"J\", \"K\"]",
            "kingpin = [\"K\", \"J\"]",
            "suspension.roles.kingpin",
        ),
        (
            "ground = \"vehicle-body\"",
            "ground = \"chassis\"",
            "suspension.ground",
        ),
        (
            "M = [-1017.5, -250.0]",
            "M = [-1017.5]",
            "suspension.hardpoints.M",
        ),
        (
            "road_mm = \"-400 - 250*cos(t)\"",
            "road_mm = \"-400 - 250*cosh(t)\"",
            "suspension.excitation.road_mm",
        ),
        ("sweep_poses = 101", "sweep_pose = 101", "sweep_pose"),
    ];
    for (from, to, field) in cases {
        let err = input_error(&common::template_with(from, to));
        assert!(err.contains(field), "{from} -> {to}: {err}");
    }
}

#[test]
fn report_carries_the_sweep_contract() {
    let (design, build) = common::thesis_build();
    let json = ackerforge::report::json::report(&design, &build);
    let sweep = json["suspension"]["sweep"].as_array().unwrap();
    assert!(sweep.len() >= 104);
    let travel: Vec<_> = sweep.iter().filter(|p| p["source"] == "travel").collect();
    assert!(travel.len() >= 101);
    assert!((travel[0]["ZM"].as_f64().unwrap() + 250.0).abs() < 1e-9);
    assert!((travel.last().unwrap()["ZM"].as_f64().unwrap() - 250.0).abs() < 1e-9);
    for p in sweep {
        for key in [
            "theta1", "theta2", "theta3", "theta9", "Ls", "YM", "ZM", "YE", "ZE", "camber",
        ] {
            assert!(p[key].is_number(), "{key} in {p}");
        }
        assert_eq!(p["joints"].as_object().unwrap().len(), 14);
    }
    let drive: Vec<f64> = sweep
        .iter()
        .filter(|p| p["source"] == "drive-angle")
        .map(|p| p["theta3"].as_f64().unwrap())
        .collect();
    assert_eq!(drive.len(), 3);
    for (got, want) in drive.iter().zip([335.18, 355.40, 378.22]) {
        assert!((got - want).abs() < 1e-9);
    }
}

fn concept(name: &str) -> (Design, ackerforge::pipeline::Outcome) {
    let d = Design::load(&common::root().join(format!("templates/{name}.toml"))).unwrap();
    let b = ackerforge::pipeline::run(&d).unwrap();
    (d, b)
}

fn camber_change_range(b: &ackerforge::pipeline::Outcome) -> (f64, f64) {
    let f = &b.analysis.suspension.as_ref().unwrap().sweep.figures;
    f.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            let c = x.camber_change.to_degrees();
            (lo.min(c), hi.max(c))
        })
}

#[test]
fn concepts_reproduce_the_camber_and_lateral_curves() {
    // Figs 4.14 / 4.17 / 4.21: the unequal arms gain negative camber in
    // bound, more with the shorter arms; the equal arms stay within
    // +-0.5 deg (Fig 4.21's axis); the final design stays upright.
    let (_, longer) = concept("concept-longer-unequal-arms");
    let (_, shorter) = concept("concept-shorter-unequal-arms");
    let (_, equal) = concept("concept-equal-arms");
    let (lo_l, hi_l) = camber_change_range(&longer);
    let (lo_s, hi_s) = camber_change_range(&shorter);
    let (lo_e, hi_e) = camber_change_range(&equal);
    assert!(lo_l < -8.0 && hi_l > 5.0, "longer {lo_l} {hi_l}");
    assert!(lo_s < lo_l - 3.0 && hi_s > hi_l, "shorter {lo_s} {hi_s}");
    assert!(lo_s > -14.0 && hi_s < 8.0, "Fig 4.14 axis: {lo_s} {hi_s}");
    assert!(
        lo_e > -0.5 && hi_e < 0.5 && hi_e - lo_e > 0.1,
        "equal {lo_e} {hi_e}"
    );
    // Fig 4.20 and section 4.4: the final design moves the wheel less.
    let (_, fin) = common::thesis_build();
    let lat = |b: &ackerforge::pipeline::Outcome| b.analysis.suspension.as_ref().unwrap().lateral;
    let (f, e) = (lat(&fin), lat(&equal));
    assert!(f.0 < 0.6 * e.0 && f.1 < 0.35 * e.1, "{f:?} vs {e:?}");
    assert!((e.0 - 57.5).abs() < 0.5 && (f.1 - 16.6).abs() < 0.1);
    for b in [&longer, &shorter, &equal] {
        assert!(
            b.passed(),
            "{:?} {:?}",
            b.failed_checks(),
            b.failed_comparisons()
        );
        // Suspension only: no gears, only the layout drawing (no solids asked).
        assert!(b.gears.is_empty());
        let kinds: Vec<&str> = b.parts.iter().map(|p| p.kind).collect();
        assert_eq!(kinds, ["suspension-layout"]);
    }
    let claim = fin
        .comparisons
        .iter()
        .find(|c| c.id == "s4.4-less-lateral-bound")
        .unwrap();
    assert!((claim.computed - 100.0 * (1.0 - f.1 / e.1)).abs() < 1e-9);
}

#[test]
fn baseline_and_section_errors_are_located() {
    let err = input_error(&common::template_with(
        "baseline = \"concept-equal-arms.toml\"",
        "baseline = \"no-such-file.toml\"",
    ));
    assert!(
        err.contains("suspension.baseline") && err.contains("no-such-file.toml"),
        "{err}"
    );
    let err = input_error(&common::template_with(
        "thesis_table = \"4.5\"",
        "thesis_table = \"4.6\"",
    ));
    assert!(err.contains("suspension.thesis_table"), "{err}");
    // A design with some steering sections but not all.
    let text = std::fs::read_to_string(common::root().join("templates/concept-equal-arms.toml"))
        .unwrap()
        .replace("[suspension]\n", "[gearbox]\nplanetary_ratio = 6\nbevel_split_ratio = 2.5\nkingpin_bevel_ratio = 1\nrear_transfer_ratio = 1\n\n[suspension]\n")
        .replace("baseline = \"concept-longer-unequal-arms.toml\"", "");
    let err = input_error(&text);
    assert!(err.contains("steering"), "{err}");
}

#[test]
fn solids_are_placed_on_the_solved_pose_and_checked() {
    let (_, build) = common::thesis_build();
    let part = |id: &str| {
        build
            .parts
            .iter()
            .find(|p| p.id == id)
            .unwrap_or_else(|| panic!("{id}"))
    };
    // The tyre at rest: its axis through the wheel centre M (ISO y = -y).
    let tyre = part("tyre");
    let s = &tyre.properties;
    let (a, b) = (&s["axis_start_mm"], &s["axis_end_mm"]);
    let mid: Vec<f64> = (0..3)
        .map(|i| 0.5 * (a[i].as_f64().unwrap() + b[i].as_f64().unwrap()))
        .collect();
    let design = thesis();
    let mech = &design.suspension.as_ref().unwrap().mechanism;
    let sweep = &build.analysis.suspension.as_ref().unwrap().sweep;
    let m = sweep.rest.points[mech.linkage.point("M").unwrap()];
    assert!(
        (mid[0] - 1230.0).abs() < 1e-9
            && (mid[1] + m[0]).abs() < 1e-9
            && (mid[2] - m[1]).abs() < 1e-9,
        "{mid:?} {m:?}"
    );
    assert!((s["outer_diameter_mm"].as_f64().unwrap() - 800.0).abs() < 1e-12);
    // Every STEP and STL of the suspension was re-read and passed.
    for p in build
        .parts
        .iter()
        .filter(|p| p.kind.starts_with("suspension-") && p.kind != "suspension-layout")
    {
        for prefix in ["step-", "stl-watertight-", "stl-volume-"] {
            let id = format!("{prefix}{}", p.id);
            let c = build
                .checks
                .iter()
                .find(|c| c.id == id)
                .unwrap_or_else(|| panic!("{id}"));
            assert!(c.pass, "{c:?}");
        }
    }
    assert!(
        build
            .parts
            .iter()
            .filter(|p| p.kind == "suspension-tube")
            .count()
            >= 12
    );
    let layout = build
        .checks
        .iter()
        .find(|c| c.id == "suspension-layout-dxf")
        .unwrap();
    assert!(layout.pass && layout.value < 1e-9, "{layout:?}");
    // A tube ends inside its eye: the upper link's tube starts within the
    // eye at A (radius 28 about the x axis through A).
    let tube = &part("carriage-link-upper-tube-x1515").properties["axis_start_mm"];
    let (y, z) = (tube[1].as_f64().unwrap(), tube[2].as_f64().unwrap());
    let dist = (y - 273.0).hypot(z - 317.0);
    assert!(dist < 28.0 && dist > 10.0, "{dist}");
}

#[test]
fn solids_at_a_requested_pose_and_sizes_that_do_not_fit() {
    let text = common::template_with("pose_mm = 0.0 ", "pose_mm = 250.0 ");
    let d = common::design_from(&text).unwrap();
    let b = ackerforge::pipeline::run(&d).unwrap();
    let tyre = b.parts.iter().find(|p| p.id == "tyre").unwrap();
    let z = tyre.properties["axis_start_mm"][2].as_f64().unwrap();
    assert!((z - 250.0).abs() < 1e-6, "{z}");
    let cases = [
        (
            "eye_diameter_mm = 56.0",
            "eye_diameter_mm = 150.0",
            "suspension.solids.tube_diameter_mm",
            "shorter than one tube diameter",
        ),
        (
            "eye_length_mm = 60.0",
            "eye_length_mm = 50.0",
            "suspension.solids.eye_length_mm",
            "overhangs its eye",
        ),
        (
            "damper_body_length_mm = 250.0",
            "damper_body_length_mm = 100.0",
            "suspension.solids.damper_body_length_mm",
            "must be",
        ),
        (
            "pose_mm = 0.0 ",
            "pose_mm = 300.0 ",
            "suspension.solids.pose_mm",
            "inside suspension.travel_mm",
        ),
        (
            "tube_wall_mm = 3.0",
            "tube_wall_mm = 20.0",
            "suspension.solids.tube_wall_mm",
            "half the tube diameter",
        ),
        (
            "E = [1326.0]",
            "Q = [1326.0]",
            "suspension.solids.x_mm.Q",
            "hardpoint",
        ),
    ];
    for (from, to, field, words) in cases {
        let err = input_error(&common::template_with(from, to));
        assert!(
            err.contains(field) && err.contains(words),
            "{from} -> {to}: {err}"
        );
    }
}

#[test]
fn a_design_pose_at_a_toggle_is_rejected() {
    // A and B moved (keeping the parallelogram) so that A, C and E are
    // collinear: the rocker theta3 cannot drive the four-bar there.
    let text = common::template_with(
        "A = [-273.0, 317.0]",
        "A = [-158.3377491032567, 217.77666917168906]",
    )
    .replace(
        "B = [-273.0, 147.0]",
        "B = [-158.3377491032567, 47.776669171689065]",
    );
    let err = input_error(&text);
    assert!(
        err.contains("suspension.hardpoints") && err.contains("toggle"),
        "{err}"
    );
    // The template itself is far from the limit.
    let d = thesis();
    let m = &d.suspension.as_ref().unwrap().mechanism;
    for solver in [m.solver_z(), m.solver_angle()] {
        let c = solver.conditioning(&solver.design_state().q);
        assert!(
            c > 100.0 * ackerforge::suspension::TOGGLE_CONDITIONING,
            "{c}"
        );
    }
}

#[test]
fn a_knuckle_that_cambers_carries_its_stub_axle_rigidly() {
    use ackerforge::suspension::layout::{layout, PartKind};
    // I 10 mm outboard: the arms no longer form a parallelogram, so the
    // knuckle turns with the travel.
    let text = common::template_with("I = [-876.0, -351.0]", "I = [-886.0, -351.0]")
        .replace("closed_form = \"thesis\"", "closed_form = \"none\"")
        .replace("reference = \"thesis\"", "reference = \"none\"");
    let design = common::design_from(&text).unwrap();
    let analysis = ackerforge::pipeline::analysis::analyse_before_clearance(&design).unwrap();
    let spring_range = analysis.suspension.as_ref().unwrap().spring_range();
    let s = design.suspension.as_ref().unwrap();
    let (m, sizes) = (&s.mechanism, &s.solids.as_ref().unwrap().sizes);
    let zs = [-250.0, -120.0, 0.0, 130.0, 250.0];
    let poses = m.newton_at_z(&zs).unwrap();
    let [j, k] = m.roles.kingpin.unwrap();
    let tilt: Vec<f64> = poses
        .iter()
        .map(|p| {
            let d = [
                p.points[j][0] - p.points[k][0],
                p.points[j][1] - p.points[k][1],
            ];
            d[0].atan2(d[1]).to_degrees()
        })
        .collect();
    let turn = tilt.iter().cloned().fold(f64::MIN, f64::max)
        - tilt.iter().cloned().fold(f64::MAX, f64::min);
    assert!(turn > 0.3, "the knuckle turns only {turn} deg");
    let stub = |p| {
        let parts = layout(m, p, sizes, spring_range).unwrap();
        let c = parts
            .into_iter()
            .find(|c| c.kind == PartKind::StubAxle)
            .unwrap();
        (c.start, c.end)
    };
    let dist = |a: [f64; 3], b: [f64; 3]| {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    };
    let rest = stub(&poses[2]);
    // Rigid on the knuckle: its length, and the distance of its inner end
    // from the kingpin's lower end K, stay as at rest.
    let iso_k = |p: &ackerforge::suspension::Pose| [sizes.wheel_x, -p.points[k][0], p.points[k][1]];
    for p in &poses {
        let (a, b) = stub(p);
        assert!((dist(a, b) - dist(rest.0, rest.1)).abs() < 1e-9);
        assert!((dist(a, iso_k(p)) - dist(rest.0, iso_k(&poses[2]))).abs() < 1e-9);
    }
    // The clearance model, which checks every part for rigidity over the
    // travel, can be made (this failed with a stub axle kept horizontal).
    if let Err(e) = ackerforge::clearance::Quarter::new(
        m,
        sizes,
        spring_range,
        (s.travel, [-0.5, 0.5]),
        Vec::new(),
        None,
    ) {
        panic!("{e}");
    }
}
