//! Property tests: any valid design either builds with every check passing
//! or is rejected with an input error; never a panic.

mod common;

use ackerforge::pipeline::run;
use common::*;
use proptest::prelude::*;

fn design_text(
    track: f64,
    wheelbase: f64,
    c_fraction: f64,
    rmin: f64,
    points: &[(f64, f64)],
    reference: &str,
) -> String {
    let mut text = template_with("track_mm = 2100", &format!("track_mm = {track}"));
    let lf = wheelbase / 2.0;
    text = text
        .replace(
            "wheelbase_mm = 2800",
            &format!("wheelbase_mm = {wheelbase}"),
        )
        .replace(
            "front_axle_to_cg_mm = 1400",
            &format!("front_axle_to_cg_mm = {lf}"),
        )
        .replace(
            "rear_axle_to_cg_mm = 1400",
            &format!("rear_axle_to_cg_mm = {lf}"),
        )
        .replace(
            "turn_centre_behind_front_axle_mm = 1400",
            &format!(
                "turn_centre_behind_front_axle_mm = {}",
                wheelbase * c_fraction
            ),
        )
        .replace(
            "min_turning_radius_mm = 2500",
            &format!("min_turning_radius_mm = {rmin}"),
        )
        .replace("reference = \"thesis\"", "reference = \"none\"")
        .replace("table_samples = 1441", "table_samples = 721");
    let pts: Vec<String> = points.iter().map(|(u, v)| format!("[{u}, {v}]")).collect();
    text.replace(
        "kind = \"mean-linear\"",
        &format!(
            "kind = \"table\"\nreference = \"{reference}\"\npoints = [{}]",
            pts.join(", ")
        ),
    )
}

/// A monotone shape from positive increments, normalised to (0,0)-(1,1).
fn shape(du: Vec<f64>, dv: Vec<f64>) -> Vec<(f64, f64)> {
    let (su, sv): (f64, f64) = (du.iter().sum(), dv.iter().sum());
    let mut points = vec![(0.0, 0.0)];
    let (mut u, mut v) = (0.0, 0.0);
    for (a, b) in du.iter().zip(&dv) {
        u += a / su;
        v += b / sv;
        points.push((u, v));
    }
    let last = points.len() - 1;
    points[last] = (1.0, 1.0);
    points
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 10, ..ProptestConfig::default() })]

    #[test]
    fn valid_designs_pass_every_check(
        track in 1200.0f64..2500.0,
        wheelbase in 1800.0f64..4000.0,
        c_fraction in 0.3f64..0.7,
        rmin_factor in 1.0f64..2.0,
        du in prop::collection::vec(1.0f64..2.0, 3..6),
        dv in prop::collection::vec(1.0f64..1.3, 6),
        reference in prop::sample::select(vec!["mean", "mean", "outer"]),
    ) {
        let n = du.len();
        let points = shape(du, dv[..n].to_vec());
        let rmin = wheelbase * rmin_factor;
        let text = design_text(track, wheelbase, c_fraction, rmin, &points, reference);
        match design_from(&text) {
            Err(e) => prop_assert!(matches!(e, ackerforge::error::Error::Input(_))),
            Ok(design) => match run(&design) {
                Err(e) => prop_assert!(matches!(e, ackerforge::error::Error::Input(_)), "{e}"),
                Ok(build) => {
                    let failed: Vec<_> = build.failed_checks().iter().map(|c| format!("{} = {}", c.id, c.value)).collect();
                    prop_assert!(failed.is_empty(), "{:?}", failed);
                }
            },
        }
    }

    #[test]
    fn arbitrary_bytes_never_panic(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let _ = ackerforge::design::Design::from_bytes("fuzz.toml", &bytes);
    }

    #[test]
    fn arbitrary_edits_of_the_template_never_panic(position in 0usize..2000, junk in "[a-z0-9=\\[\\]\". -]{1,12}") {
        let text = std::fs::read_to_string(template()).unwrap();
        let cut = position.min(text.len());
        let cut = (0..=cut).rev().find(|i| text.is_char_boundary(*i)).unwrap_or(0);
        let edited = format!("{}{}{}", &text[..cut], junk, &text[cut..]);
        if let Ok(design) = design_from(&edited) {
            let _ = run(&design);
        }
    }
}

/// The template with its gear trains changed: the non-circular pairs'
/// module, pressure angle and backlash, the planetary ratio and module, and
/// the kingpin bevels' ratio (with their tooth counts). The sector body is
/// made smaller (a module below the roots of the smallest module's teeth).
/// The template's 0.1 um arc fit stays: kingpin bevels of 2:1 behind a
/// planetary 7:1 or 8:1 shrink the driven pitch radii until it would give
/// up to 1.05e-4 deg against the 1e-4 deg limit, and the pipeline tightens
/// those pairs' fit.
fn gearbox_text(
    module: f64,
    pressure_angle: f64,
    backlash: f64,
    planetary: (f64, f64),
    kingpin_ratio: f64,
) -> String {
    let text = std::fs::read_to_string(template()).unwrap();
    let edits = [
        ("module_mm = 3 ", format!("module_mm = {module} ")),
        ("body_radius_mm = 35", "body_radius_mm = 26".to_string()),
        (
            "pressure_angle_deg = 20        # basic rack",
            format!("pressure_angle_deg = {pressure_angle} # basic rack"),
        ),
        (
            "normal_backlash_mm = 0.10",
            format!("normal_backlash_mm = {backlash}"),
        ),
        (
            "planetary_ratio = 6.0",
            format!("planetary_ratio = {}", planetary.0),
        ),
        ("module_mm = 1.25", format!("module_mm = {}", planetary.1)),
        (
            "kingpin_bevel_ratio = 1.0",
            format!("kingpin_bevel_ratio = {kingpin_ratio}"),
        ),
        (
            "ratio_of = \"kingpin_bevel_ratio\"\nteeth = [20, 20]",
            format!(
                "ratio_of = \"kingpin_bevel_ratio\"\nteeth = [20, {}]",
                (20.0 * kingpin_ratio).round()
            ),
        ),
    ];
    let mut text = text.replace("reference = \"thesis\"", "reference = \"none\"");
    for (from, to) in edits {
        assert!(text.contains(from), "template lacks {from:?}");
        text = text.replacen(from, &to, 1);
    }
    text
}

proptest! {
    // A fixed seed: CI runs the cases run here.
    #![proptest_config(ProptestConfig {
        cases: 16,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_217),
        ..ProptestConfig::default()
    })]

    /// Gear trains other than the thesis' (modules 2-4 mm, pressure angles
    /// 17.5-22.5 deg, backlash 0.06-0.2 mm, planetary 4:1 to 8:1, kingpin
    /// bevels 1:1 to 2:1): accepted, built, every check passing; or, for
    /// 8:1 behind 1:1 kingpin bevels, refused because the front-2ws drive
    /// pitch curve turns concave, as it must be. (Also refused, and left
    /// out of the ranges: 25 deg, where the rack's 0.38 m tip radius no
    /// longer fits its tooth; backlash below about 0.05 mm, which the
    /// spec's centre-distance tolerance closes.)
    #[test]
    fn gearbox_variants_pass_every_check(
        module in prop::sample::select(vec![2.0, 2.5, 3.0, 4.0]),
        pressure_angle in 17.5f64..22.5,
        backlash in 0.06f64..0.2,
        planetary in prop::sample::select(vec![(4.0, 1.25), (5.0, 1.0), (6.0, 1.5), (7.0, 1.25), (8.0, 1.0)]),
        kingpin_ratio in prop::sample::select(vec![1.0, 1.5, 2.0]),
    ) {
        let text = gearbox_text(module, pressure_angle, backlash, planetary, kingpin_ratio);
        let design = design_from(&text);
        if planetary.0 == 8.0 && kingpin_ratio == 1.0 {
            let refused = match &design {
                Err(e) => e.to_string(),
                Ok(d) => run(d).err().map(|e| e.to_string()).unwrap_or_default(),
            };
            prop_assert!(refused.contains("concave"), "{refused}");
            return Ok(());
        }
        prop_assert!(design.is_ok(), "refused: {:?}", design.err());
        let build = run(&design.unwrap());
        prop_assert!(build.is_ok(), "{:?}", build.err());
        let build = build.unwrap();
        let failed: Vec<_> = build.failed_checks().iter().map(|c| format!("{} = {}", c.id, c.value)).collect();
        prop_assert!(failed.is_empty(), "{:?}", failed);
    }
}

/// The template with its planar hardpoints A..G each moved by `moves`
/// (mm, y and z), the 3D section dropped (so the linkage is the front
/// view's, every pivot axis along x), the thesis comparisons and the
/// closed-form route (which needs the thesis' parallelograms) off.
fn hardpoint_text(moves: &[(f64, f64)]) -> String {
    let text = std::fs::read_to_string(template()).unwrap();
    let mut kept = Vec::new();
    let mut in_spatial = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_spatial = line.starts_with("[suspension.spatial");
        }
        if !in_spatial {
            kept.push(line.to_string());
        }
    }
    let mut text = kept.join("\n");
    for (from, to) in [
        ("reference = \"thesis\"", "reference = \"none\""),
        ("closed_form = \"thesis\"", "closed_form = \"none\""),
    ] {
        assert!(text.contains(from), "template lacks {from:?}");
        text = text.replacen(from, to, 1);
    }
    for (name, (dy, dz)) in "ABCDEFG".chars().zip(moves) {
        let start = text
            .find(&format!("\n{name} = ["))
            .unwrap_or_else(|| panic!("no hardpoint {name}"))
            + 1;
        let end = start + text[start..].find(']').unwrap() + 1;
        let (y, z) = text[start + 5..end - 1].split_once(',').unwrap();
        let (y, z): (f64, f64) = (y.trim().parse().unwrap(), z.trim().parse().unwrap());
        text.replace_range(
            start..end,
            &format!("{name} = [{:.2}, {:.2}]", y + dy, z + dz),
        );
    }
    text
}

/// Checks of what the design asks of the vehicle (its limits, clearances
/// and tube strength): a moved hardpoint may honestly miss them. Every
/// other check verifies our own geometry, files and cross-checks.
fn is_requirement(id: &str) -> bool {
    ["limits.", "clearance.", "suspension-tube-"]
        .iter()
        .any(|p| id.starts_with(p))
}

proptest! {
    // A fixed seed: CI runs the cases run here.
    #![proptest_config(ProptestConfig {
        cases: 6,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_218),
        ..ProptestConfig::default()
    })]

    /// Hardpoints A..G moved up to 10 mm each in y and z: refused with a
    /// located input error, or built with every verification check
    /// passing (the design's own requirements may fail).
    #[test]
    fn moved_hardpoints_pass_every_verification(
        moves in prop::collection::vec((-10.0f64..10.0, -10.0f64..10.0), 7),
    ) {
        let text = hardpoint_text(&moves);
        match design_from(&text) {
            Err(e) => prop_assert!(matches!(e, ackerforge::error::Error::Input(_)), "{e}"),
            Ok(design) => match run(&design) {
                Err(e) => prop_assert!(matches!(e, ackerforge::error::Error::Input(_)), "{e}"),
                Ok(build) => {
                    let failed: Vec<_> = build
                        .failed_checks()
                        .iter()
                        .filter(|c| !is_requirement(&c.id))
                        .map(|c| format!("{} = {}", c.id, c.value))
                        .collect();
                    prop_assert!(failed.is_empty(), "{:?}", failed);
                }
            },
        }
    }
}
