//! Straight bevel formulas against a worked example: KHK's Gleason straight
//! bevel table (m = 3, 20 deg, z = 20 / 40, shaft angle 90 deg, b = 22).

use ackerforge::gears::bevel::{design, BevelError, BevelSpec};

fn spec(teeth: [u32; 2]) -> BevelSpec {
    BevelSpec {
        teeth,
        module: 3.0,
        pressure_angle: 20f64.to_radians(),
        shaft_angle: 90f64.to_radians(),
        face_width: Some(22.0),
    }
}

#[test]
fn the_worked_example_reproduces() {
    let p = design(&spec([20, 40])).unwrap();
    let [g1, g2] = &p.gears;
    let close = |a: f64, b: f64, tol: f64| assert!((a - b).abs() < tol, "{a} vs {b}");
    close(g1.pitch_angle.to_degrees(), 26.56505, 1e-5);
    close(g2.pitch_angle.to_degrees(), 63.43495, 1e-5);
    close(p.cone_distance, 67.08204, 1e-5);
    close(g1.addendum, 4.035, 1e-9);
    close(g2.addendum, 1.965, 1e-9);
    close(g1.dedendum, 2.529, 1e-9);
    close(g2.dedendum, 4.599, 1e-9);
    close(g1.dedendum_angle.to_degrees(), 2.15903, 1e-5);
    close(g2.dedendum_angle.to_degrees(), 3.92194, 1e-5);
    close(g1.face_angle.to_degrees(), 30.48699, 1e-5);
    close(g2.face_angle.to_degrees(), 65.59398, 1e-5);
    close(g1.root_angle.to_degrees(), 24.40602, 1e-5);
    close(g2.root_angle.to_degrees(), 59.51301, 1e-5);
    close(g1.outside_diameter, 67.2180, 1e-4);
    close(g2.outside_diameter, 121.7575, 1e-4);
    close(
        g1.virtual_teeth,
        20.0 / 26.56505f64.to_radians().cos(),
        1e-5,
    );
    assert!(p.contact_ratio > 1.2 && p.contact_ratio < 2.0);
}

#[test]
fn ratio_one_has_equal_addenda_and_limits_are_enforced() {
    let mut s = spec([20, 20]);
    s.face_width = None;
    let p = design(&s).unwrap();
    assert!((p.face_width - p.cone_distance / 3.0).abs() < 1e-12);
    assert!((p.gears[0].addendum - p.gears[1].addendum).abs() < 1e-12);
    assert!((p.gears[0].pitch_angle.to_degrees() - 45.0).abs() < 1e-12);
    let mut s = spec([20, 40]);
    s.face_width = Some(30.0);
    assert!(matches!(design(&s), Err(BevelError::FaceWidth { .. })));
    let mut s = spec([8, 8]);
    s.face_width = None;
    assert!(matches!(design(&s), Err(BevelError::Undercut { .. })));
}

#[path = "common.rs"]
mod common;

#[test]
fn template_pairs_follow_the_gearbox_and_bad_pairs_are_located() {
    let (design, build) = common::thesis_build();
    assert_eq!(design.bevels.len(), 3);
    let split = &design.bevels[0];
    assert_eq!(split.pair.ratio, 2.5);
    for id in [
        "bevel-split-pinion-blank",
        "bevel-split-gear-blank",
        "kingpin-bevel-gear-blank",
    ] {
        assert!(build.parts.iter().any(|p| p.id == id), "{id}");
    }
    for c in build
        .checks
        .iter()
        .filter(|c| c.id.starts_with("bevel-section-"))
    {
        assert!(c.pass, "{c:?}");
    }
    let cases = [
        (
            "teeth = [16, 40]",
            "teeth = [16, 41]",
            "gears.bevel[0].teeth",
            "bevel_split_ratio = 2.5",
        ),
        (
            "teeth = [16, 40]\nmodule_mm = 2.0",
            "teeth = [16, 40]\nmodule_mm = 2.0\nface_width_mm = 40",
            "gears.bevel[0].face_width_mm",
            "min(Re / 3, 10 m)",
        ),
        (
            "ratio_of = \"bevel_split_ratio\"",
            "ratio_of = \"split\"",
            "gears.bevel[0].ratio_of",
            "kingpin_bevel_ratio",
        ),
        (
            "teeth = [16, 40]",
            "teeth = [6, 15]",
            "gears.bevel[0].teeth",
            "undercuts",
        ),
    ];
    for (from, to, field, words) in cases {
        let err = common::design_from(&common::template_with(from, to))
            .unwrap_err()
            .to_string();
        assert!(
            err.contains(field) && err.contains(words),
            "{from} -> {to}: {err}"
        );
    }
}

#[test]
fn toothed_gears_are_closed_meshes_with_every_tooth_in_place() {
    let (design, build) = common::thesis_build();
    for b in &design.bevels {
        for (k, g) in b.pair.gears.iter().enumerate() {
            let id = format!("{}-{}-toothed", b.id, ["pinion", "gear"][k]);
            for check in [
                "stl-watertight-",
                "stl-volume-",
                "stl-envelope-",
                "stl-clearance-",
                "step-",
                "step-flanks-",
                "step-envelope-",
                "step-clearance-",
            ] {
                let c = build
                    .checks
                    .iter()
                    .find(|c| c.id == format!("{check}{id}"))
                    .unwrap();
                assert!(c.pass, "{c:?}");
            }
            let bytes = build.files.get(&format!("stl/{id}.stl")).unwrap();
            let read = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).unwrap();
            // Tip-land vertices (on the face cone through the crown) fall
            // into one cluster per tooth, a pitch apart.
            let (sa, ca) = g.face_angle.sin_cos();
            let mut tips: Vec<f64> = read
                .vertices
                .iter()
                .map(|v| [v[0] as f64, v[1] as f64, v[2] as f64])
                .filter(|p| {
                    let r = p[0].hypot(p[1]);
                    ((r - 0.5 * g.outside_diameter) * ca + p[2] * sa).abs() < 1e-5
                })
                .map(|p| p[1].atan2(p[0]).rem_euclid(2.0 * std::f64::consts::PI))
                .collect();
            tips.sort_by(f64::total_cmp);
            let pitch = 2.0 * std::f64::consts::PI / g.teeth as f64;
            // Gaps between clusters, counted round the circle.
            let wrap = tips[0] + 2.0 * std::f64::consts::PI - tips[tips.len() - 1];
            let gaps = tips
                .windows(2)
                .filter(|w| w[1] - w[0] > 0.3 * pitch)
                .count()
                + usize::from(wrap > 0.3 * pitch);
            assert_eq!(gaps, g.teeth as usize, "{id}: {} tip vertices", tips.len());
        }
    }
}

/// The Gleason outside diameters of a pair in closed form (KHK's table:
/// long/short addendum, d + 2 ha cos(delta)), for a shaft angle of 90 deg.
fn gleason_outside_diameters(m: f64, [z1, z2]: [f64; 2]) -> [f64; 2] {
    let delta1 = (z1 / z2).atan();
    let delta2 = std::f64::consts::FRAC_PI_2 - delta1;
    let ha2 = 0.54 * m + 0.46 * m / ((z2 * delta1.cos()) / (z1 * delta2.cos()));
    let ha1 = 2.0 * m - ha2;
    [
        m * z1 + 2.0 * ha1 * delta1.cos(),
        m * z2 + 2.0 * ha2 * delta2.cos(),
    ]
}

#[test]
fn toothed_gears_stay_inside_the_blank_at_the_clearance() {
    // Re-read toothed STLs of the thesis' pairs (module 2): the largest
    // radius is the closed-form Gleason outside diameter's half, the axial
    // extent the blank's, and the tip stands the clearance 0.188 m below
    // the mate's root cone at heel and toe.
    let (design, build) = common::thesis_build();
    for b in &design.bevels {
        let teeth = b.pair.gears.each_ref().map(|g| g.teeth as f64);
        let od = gleason_outside_diameters(2.0, teeth);
        for (k, g) in b.pair.gears.iter().enumerate() {
            let mate = &b.pair.gears[1 - k];
            let id = format!("{}-{}-toothed", b.id, ["pinion", "gear"][k]);
            let bytes = build.files.get(&format!("stl/{id}.stl")).unwrap();
            let read = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).unwrap();
            let points: Vec<[f64; 3]> = read
                .vertices
                .iter()
                .map(|v| [v[0] as f64, v[1] as f64, v[2] as f64])
                .collect();
            let radius = points.iter().map(|p| p[0].hypot(p[1])).fold(0.0, f64::max);
            assert!(
                (2.0 * radius - od[k]).abs() < 1e-5,
                "{id}: {radius} vs {}",
                od[k] / 2.0
            );
            let blank = build
                .files
                .get(&format!("stl/{}-{}-blank.stl", b.id, ["pinion", "gear"][k]))
                .unwrap();
            let blank = stl_io::read_stl(&mut std::io::Cursor::new(blank)).unwrap();
            let z_range = |v: &mut dyn Iterator<Item = f64>| {
                v.fold([f64::INFINITY, f64::NEG_INFINITY], |a, z| {
                    [a[0].min(z), a[1].max(z)]
                })
            };
            let solid = z_range(&mut points.iter().map(|p| p[2]));
            let whole = z_range(&mut blank.vertices.iter().map(|v| v[2] as f64));
            assert!(
                (solid[0] - whole[0]).abs() < 1e-5 && (solid[1] - whole[1]).abs() < 1e-5,
                "{id}: {solid:?} vs {whole:?}"
            );
            // Heights above the pitch element and cone distances, from the
            // pitch apex; the mate's root depth there.
            let (s, c) = g.pitch_angle.sin_cos();
            let depth = (mate.pitch_angle - mate.root_angle).tan();
            let re = b.pair.cone_distance;
            let mut least = [f64::INFINITY; 2];
            for p in &points {
                let w = [p[2] - g.apex_to_crown, p[0].hypot(p[1])];
                let (rho, height) = (-w[0] * c + w[1] * s, w[0] * s + w[1] * c);
                let end = usize::from(rho < re - 0.5 * b.pair.face_width);
                least[end] = least[end].min(rho * depth - height);
            }
            for clearance in least {
                assert!((clearance - 0.188 * 2.0).abs() < 1e-5, "{id}: {least:?}");
            }
        }
    }
}
