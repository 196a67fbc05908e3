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
            for check in ["stl-watertight-", "stl-volume-", "step-", "step-flanks-"] {
                let c = build
                    .checks
                    .iter()
                    .find(|c| c.id == format!("{check}{id}"))
                    .unwrap();
                assert!(c.pass, "{c:?}");
            }
            let bytes = build.files.get(&format!("stl/{id}.stl")).unwrap();
            let read = stl_io::read_stl(&mut std::io::Cursor::new(bytes)).unwrap();
            // Tip-land vertices (on the face cone seen from the pitch apex)
            // fall into one cluster per tooth, a pitch apart.
            let apex = g.apex_to_crown;
            let mut tips: Vec<f64> = read
                .vertices
                .iter()
                .map(|v| [v[0] as f64, v[1] as f64, v[2] as f64])
                .filter(|p| {
                    let r = p[0].hypot(p[1]);
                    ((apex - p[2]).atan2(r) - (std::f64::consts::FRAC_PI_2 - g.face_angle)).abs()
                        < 1e-5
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
