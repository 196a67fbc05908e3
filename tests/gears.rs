//! Non-circular gears: the exact involute case, rolling checks that fail
//! when they must, and the per-tooth figures.

mod common;

use ackerforge::design::Design;
use ackerforge::gears::noncircular::pair::generate;
use ackerforge::gears::noncircular::roll::{Contour, MeshSettings};
use ackerforge::gears::noncircular::verify::{verify, VerifySettings};
use ackerforge::gears::transmission::ConstantRatio;
use common::*;

fn involute(x: f64) -> f64 {
    x.tan() - x
}

fn settings(a: f64, travel: f64, steps: usize) -> VerifySettings {
    VerifySettings {
        mesh: MeshSettings {
            center_distance: a,
            theta_range: (-travel, travel),
            steps,
            window: 15.0,
            search: 0.05,
            cluster: 3.0,
            contact_tolerance: 1e-5,
        },
        pitch: 3.0 * std::f64::consts::PI,
    }
}

#[test]
fn a_circular_pair_has_involute_flanks_within_half_a_micrometre() {
    let design = Design::load(&template()).unwrap();
    let p = &design.steering.as_ref().unwrap().noncircular;
    let law = ConstantRatio(1.0);
    let pair = generate(&law, p, -0.3, 0.3).unwrap();
    let (m, alpha) = (p.module, p.pressure_angle);
    let r = p.center_distance / 2.0;
    let pitch = std::f64::consts::PI * m;
    let thickness = pitch / 2.0 - p.normal_backlash / (2.0 * alpha.cos());
    // Drive teeth are centred at angles -k p / r (a tooth on +x); driven
    // teeth at pi + (k + 1/2) p / r (a space on -x).
    for (outline, base) in [
        (&pair.drive.outline, 0.0),
        (
            &pair.driven.outline,
            std::f64::consts::PI + pitch / (2.0 * r),
        ),
    ] {
        let mut checked = 0;
        let mut worst: f64 = 0.0;
        for q in outline.sample_closed(1e-6) {
            let rho = q[0].hypot(q[1]);
            if rho < r - 0.8 * m || rho > r + 0.95 * m {
                continue;
            }
            let step = pitch / r;
            let phi = (q[1].atan2(q[0]) - base + std::f64::consts::PI)
                .rem_euclid(2.0 * std::f64::consts::PI)
                - std::f64::consts::PI;
            // Keep clear of the sector's end faces.
            if phi.abs() > 0.25 {
                continue;
            }
            let offset = phi - (phi / step).round() * step;
            let alpha_rho = (r * alpha.cos() / rho).acos();
            let flank = thickness / (2.0 * r) + involute(alpha) - involute(alpha_rho);
            let normal_error = (offset.abs() - flank) * rho * alpha_rho.cos();
            worst = worst.max(normal_error.abs());
            checked += 1;
        }
        eprintln!("involute check: {checked} points, worst {worst:e} mm");
        assert!(checked > 1000, "{checked}");
        assert!(worst < 0.5e-3, "deviation from the involute {worst} mm");
    }
}

#[test]
fn rolling_catches_a_pair_pulled_apart_or_a_wrong_law() {
    let design = Design::load(&template()).unwrap();
    let p = &design.steering.as_ref().unwrap().noncircular;
    let law = ConstantRatio(1.0);
    let pair = generate(&law, p, -0.3, 0.3).unwrap();
    let real = Contour::pair(&pair.drive.outline, &pair.driven.outline);
    let (forward, back) = (
        Contour::pair(&pair.exact_forward.0, &pair.exact_forward.1),
        Contour::pair(&pair.exact_back.0, &pair.exact_back.1),
    );
    let good = verify(&real, &forward, &back, &law, &settings(200.0, 0.3, 400));
    assert!(
        good.te_forward_deg < 1e-4 && good.te_back_deg < 1e-4,
        "{good:?}"
    );
    assert_eq!(good.crossings, 0);
    assert_eq!(good.closing_failures, 0);
    assert!(good.contact_ratio.0 > 1.5, "{:?}", good.contact_ratio);
    // Circular gears: the free play is the same everywhere, jn / (r cos a)
    // to first order.
    let expected = (p.normal_backlash / (100.0 * p.pressure_angle.cos())).to_degrees();
    assert!(
        (good.free_play_deg.0 - expected).abs() < 0.02 * expected,
        "{:?} vs {expected}",
        good.free_play_deg
    );
    assert!(
        good.free_play_deg.1 - good.free_play_deg.0 < 2e-4,
        "{:?}",
        good.free_play_deg
    );

    eprintln!(
        "circular: free play {:?} expected {expected}, te {} {}",
        good.free_play_deg, good.te_forward_deg, good.te_back_deg
    );
    // Thinning each flank of both gears by jn / 4 leaves jn / 2 between
    // the flanks along the line of contact: the smallest clearance at psi.
    let half = p.normal_backlash / 2.0;
    assert!(
        (good.min_clearance.0 - half).abs() < 2.0 * p.outline_tolerance + 1e-9,
        "{:?} vs {half}",
        good.min_clearance
    );
    let apart = verify(&real, &forward, &back, &law, &settings(200.3, 0.3, 400));
    assert!(apart.te_forward_deg > 0.01, "{apart:?}");
    assert!(apart.free_play_deg.0 > 2.0 * good.free_play_deg.0);
    // 0.3 mm apart opens each flank gap by about 0.3 sin(alpha) mm.
    let opened = apart.min_clearance.0 - half;
    assert!(
        (opened - 0.3 * p.pressure_angle.sin()).abs() < 0.01,
        "{:?}",
        apart.min_clearance
    );

    let closer = verify(&real, &forward, &back, &law, &settings(199.7, 0.3, 400));
    assert!(closer.crossings > 0, "0.3 mm closer must interfere");
    assert_eq!(closer.min_clearance.0, 0.0);

    let wrong_law = ConstantRatio(1.002);
    let wrong = verify(
        &real,
        &forward,
        &back,
        &wrong_law,
        &settings(200.0, 0.3, 400),
    );
    assert!(
        wrong.crossings > 0 || wrong.te_forward_deg > 0.01,
        "{wrong:?}"
    );
}

#[test]
fn thesis_pairs_report_teeth_and_verification() {
    let (_, build) = thesis_build();
    assert_eq!(build.gears.len(), 3);
    for g in &build.gears {
        let v = &g.verification;
        assert!(v.steps >= 2000);
        assert!(
            v.te_forward_deg < 1e-4 && v.te_back_deg < 1e-4,
            "{}: {v:?}",
            g.id
        );
        assert_eq!(v.crossings, 0);
        assert!(v.free_play_deg.0 > 0.0);
        assert!(v.contact_ratio.0 >= 1.1);
        // The free play's middle against psi, recomputed from the table of
        // every 10th pose [theta, psi, forward, back]: the table is a subset
        // of the poses, so its largest offset and share are at most the
        // figures', and close to them. The offset grows with the tilt of
        // the pitch tangent: the 4WS pairs' is larger.
        let (mut offset, mut share) = (0.0f64, 0.0f64);
        for [_, psi, forward, back] in &v.table_deg {
            let off = (0.5 * (forward + back) - psi).abs();
            offset = offset.max(off);
            share = share.max(off / (forward - back));
        }
        assert!(offset <= v.play_centre_offset_deg + 1e-12, "{}", g.id);
        assert!(
            offset >= 0.9 * v.play_centre_offset_deg,
            "{}: {offset}",
            g.id
        );
        assert!(share <= v.play_centre_share + 1e-12 && share >= 0.9 * v.play_centre_share);
        assert!(
            v.play_centre_offset_deg > 1e-3 && v.play_centre_share < 0.25,
            "{v:?}"
        );
        let check = build
            .checks
            .iter()
            .find(|c| c.id == format!("mesh-free-play-centre-{}", g.id))
            .unwrap();
        assert!(check.pass && check.value == v.play_centre_share);
        for gear in [&g.gears.drive, &g.gears.driven] {
            assert!(gear.teeth.len() >= 15);
            for t in &gear.teeth {
                assert!(
                    t.undercut_margin_mm > 0.0 && t.tip_thickness_mm > 0.75,
                    "{t:?}"
                );
            }
            assert!(gear.outline.signed_area() > 0.0 && gear.bore.signed_area() < 0.0);
        }
    }
}

/// The two-lobe example: psi = phi - 0.08 sin(2 phi), 24 teeth, module 1.5.
pub fn two_lobe() -> (
    ackerforge::gears::transmission::ExpressionLaw,
    ackerforge::gears::noncircular::PairSpec,
) {
    let design = Design::load(&template()).unwrap();
    let mut p = design.steering.as_ref().unwrap().noncircular.clone();
    p.module = 1.5;
    p.bore_diameter = 8.0;
    p.keyway_width = 3.0;
    p.keyway_depth = 1.4;
    p.normal_backlash = 0.05;
    p.outline_tolerance = 2e-6;
    let law = ackerforge::gears::transmission::ExpressionLaw(
        ackerforge::math::expr::Expr::parse("phi - 0.08*sin(2*phi)").unwrap(),
    );
    (law, p)
}

#[test]
fn a_closed_two_lobe_pair_meshes_all_round() {
    use ackerforge::gears::noncircular::pair::closed_pair;
    let (law, p) = two_lobe();
    let pair = closed_pair(&law, &p, 24).unwrap();
    // 24 pitches of 1.5 pi mm around, so a is solved from the law alone.
    assert!(
        pair.center_distance > 30.0 && pair.center_distance < 40.0,
        "{}",
        pair.center_distance
    );
    assert_eq!(pair.drive.teeth.len(), 24);
    assert_eq!(pair.driven.teeth.len(), 24);
    let real = Contour::pair(&pair.drive.outline, &pair.driven.outline);
    let mut s = settings(pair.center_distance, std::f64::consts::PI, 2001);
    s.mesh.theta_range = (0.0, 2.0 * std::f64::consts::PI);
    s.mesh.window = 8.0;
    s.mesh.cluster = 1.5;
    s.pitch = 1.5 * std::f64::consts::PI;
    let v = verify(
        &real,
        &Contour::pair(&pair.exact_forward.0, &pair.exact_forward.1),
        &Contour::pair(&pair.exact_back.0, &pair.exact_back.1),
        &law,
        &s,
    );
    eprintln!("two-lobe: a = {:.6} mm, {v:?}", pair.center_distance);
    assert_eq!(v.crossings, 0);
    assert_eq!(v.closing_failures, 0);
    assert!(v.te_forward_deg < 1e-4 && v.te_back_deg < 1e-4, "{v:?}");
    assert!(v.free_play_deg.0 > 0.0);
    assert!(v.contact_ratio.0 > 1.1, "{:?}", v.contact_ratio);
}

#[test]
fn a_sector_past_half_a_turn_keeps_its_body_behind_the_teeth() {
    // 1000 deg of steering-wheel lock: the 4WS drive sector spans 185 deg,
    // leaving 175 deg for the body arc.
    let text = template_with("wheel_lock_deg = 540 ", "wheel_lock_deg = 1000 ")
        .replace("modes = [\"2ws\", \"4ws\"]", "modes = [\"4ws\"]")
        .replace("reference = \"thesis\"", "reference = \"none\"")
        .replace("body_radius_mm = 35 ", "body_radius_mm = 22 ")
        .replace("bore_diameter_mm = 25", "bore_diameter_mm = 20")
        .replace("keyway_width_mm = 8 ", "keyway_width_mm = 6 ")
        .replace("keyway_depth_mm = 3.3", "keyway_depth_mm = 2.8");
    let design = design_from(&text).unwrap();
    let build = ackerforge::pipeline::run(&design).unwrap();
    let failed = build.failed_checks();
    assert!(failed.is_empty(), "{failed:#?}");
    let part = build
        .parts
        .iter()
        .find(|p| p.id == "front-4ws-drive")
        .unwrap();
    let faces = &part.properties["end_faces_deg"];
    let span = (faces[0].as_f64().unwrap() - faces[1].as_f64().unwrap()).rem_euclid(360.0);
    assert!(span > 184.0 && span < 186.0, "{span}");
    // From the written DXF alone: the bore's centre (the gear's axis) lies
    // inside the outline, and the region and area checks ran on it.
    let outline = ackerforge::pipeline::mesh_check::outline_of(
        build.files.get("dxf/front-4ws-drive.dxf").unwrap(),
        "drive",
    )
    .unwrap();
    let points = outline.sample_closed(1e-3);
    assert_eq!(
        ackerforge::geometry::region::winding(&points, [0.0, 0.0]).abs(),
        1
    );
    for id in ["dxf-region-front-4ws-drive", "dxf-area-front-4ws-drive"] {
        let c = build.checks.iter().find(|c| c.id == id).unwrap();
        assert!(c.pass, "{c:?}");
    }
}
