//! The planetary tooth-count synthesis: the thesis stage, forced sets that
//! must be rejected, and the contact-ratio formula on a textbook pair.

mod common;

use ackerforge::gears::planetary::{evaluate, search, PlanetarySpec, Violation};

fn spec() -> PlanetarySpec {
    PlanetarySpec {
        target_ratio: 6.0,
        ratio_tolerance: 0.0,
        module: 1.25,
        pressure_angle: 20f64.to_radians(),
        sun_teeth: (8, 40),
        planets: vec![3, 4, 5, 6],
        neighbour_margin: 1.25,
        min_contact_ratio: 1.2,
        allow_shift: true,
    }
}

#[test]
fn the_thesis_stage_is_18_36_90_with_three_planets() {
    let (all, best) = search(&spec());
    let c = &all[best.unwrap()];
    assert_eq!((c.teeth, c.planets), ([18, 36, 90], 3));
    assert_eq!(c.ratio, 6.0);
    assert_eq!(c.shifts, [0.0, -0.0, -0.0]);
    // Every candidate is concentric and within the ratio tolerance.
    for c in &all {
        assert_eq!(c.teeth[2], c.teeth[0] + 2 * c.teeth[1]);
        assert_eq!(c.ratio, 6.0);
    }
    // Four planets of 18/36/90 touch within a margin of one module: the
    // neighbour rule holds the choice to three.
    let four = evaluate(&spec(), [18, 36, 90], 4);
    assert!(
        four.violations
            .iter()
            .any(|v| matches!(v, Violation::Neighbour { .. })),
        "{four:?}"
    );
    let (_, build) = common::thesis_build();
    let chosen = build.analysis.planetary.as_ref().unwrap().chosen();
    assert_eq!(chosen.teeth, [18, 36, 90]);
    for id in [
        "planetary-contact-ratio-route-sun-planet",
        "planetary-contact-ratio-route-planet-ring",
    ] {
        let c = build.checks.iter().find(|c| c.id == id).unwrap();
        assert!(c.pass && c.value < 1e-9, "{c:?}");
    }
}

#[test]
fn forced_sets_that_break_a_rule_are_rejected() {
    let forced = |teeth: &str, planets: u32, shift: bool| {
        let text = common::template_with(
            "allow_profile_shift = true ",
            &format!("allow_profile_shift = {shift}\nteeth = {teeth}\nplanets = {planets} "),
        );
        common::design_from(&text).err().map(|e| {
            assert_eq!(e.exit_code(), 2);
            e.to_string()
        })
    };
    let err = forced("[18, 36, 90]", 5, true).expect("N = 5 must be rejected");
    assert!(
        err.contains("gears.planetary.teeth")
            && err.contains("cannot be assembled")
            && err.contains("21.600"),
        "{err}"
    );
    let err =
        forced("[9, 18, 45]", 3, false).expect("a 9-tooth sun without shift must be rejected");
    assert!(
        err.contains("the sun (9 teeth, shift 0.000) undercuts"),
        "{err}"
    );
    let err = forced("[18, 36, 91]", 3, true).expect("not concentric");
    assert!(err.contains("not concentric"), "{err}");
    assert!(forced("[18, 36, 90]", 3, true).is_none());
}

#[test]
fn contact_ratio_matches_the_textbook_20_20_pair() {
    // z = 20 / 20, alpha = 20 deg, full depth: epsilon = 1.557.
    let mut s = spec();
    s.module = 1.0;
    s.target_ratio = 4.0;
    let c = evaluate(&s, [20, 20, 60], 4);
    assert!(
        (c.contact_ratios[0] - 1.557).abs() < 5e-4,
        "{}",
        c.contact_ratios[0]
    );
    // The undercut limit: 17 teeth need a shift, 18 do not (20 deg).
    assert!(ackerforge::gears::planetary::min_shift(17, s.pressure_angle) > 0.0);
    assert!(ackerforge::gears::planetary::min_shift(18, s.pressure_angle) < 0.0);
}
