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
