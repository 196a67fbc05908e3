//! The planetary tooth-count synthesis: the thesis stage, forced sets that
//! must be rejected, and the contact-ratio formula on a textbook pair.

mod common;

use ackerforge::gears::planetary::{evaluate, search, Candidate, PlanetarySpec, Violation};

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
        normal_backlash: 0.05,
        min_tip_thickness: 0.25,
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

#[test]
fn sun_and_planet_are_written_and_mesh_by_an_independent_roll() {
    let dir = common::design_dir();
    let out = dir.path().join("out");
    let status = std::process::Command::new(common::binary())
        .args([
            "build",
            common::template().to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert_eq!(
        status.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&status.stdout)
    );
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    let pair = &report["spur_pairs"][0];
    assert_eq!(pair["gear1"], "planetary-sun");
    assert_eq!(pair["ratio"].as_f64().unwrap(), -0.5);
    assert!(
        pair["mesh"]["transmission_error_deg"]["drive_side"]
            .as_f64()
            .unwrap()
            < 1e-5
    );
    for d in pair["involute_deviation_mm"].as_array().unwrap() {
        assert!(d.as_f64().unwrap() < 0.5e-3);
    }
    // The free play is the backlash over the planet's base radius.
    let play = pair["mesh"]["free_play_deg"][0]
        .as_f64()
        .unwrap()
        .to_radians();
    let rb_planet = 0.5 * 1.25 * 36.0 * 20f64.to_radians().cos();
    assert!(
        (play * rb_planet - 0.05).abs() < 1e-4,
        "{}",
        play * rb_planet
    );
    // Roll the written files with mesh-check: the placement of spur_pairs
    // (phase 0, gear 2 at (a, 0)) must be in mesh under the constant ratio.
    let a = pair["center_distance_mm"].as_f64().unwrap().to_string();
    let check = std::process::Command::new(common::binary())
        .args([
            "mesh-check",
            out.join("dxf/planetary-sun.dxf").to_str().unwrap(),
            out.join("dxf/planetary-planet.dxf").to_str().unwrap(),
            "--center-distance",
            &a,
            "--law",
            "0.5*theta",
            "--theta-range",
            "-20:20",
        ])
        .output()
        .unwrap();
    assert_eq!(
        check.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&check.stdout)
    );
}

/// The OUTLINE of a written gear DXF, re-read and sampled (64 points per
/// element).
fn written_outline(build: &ackerforge::pipeline::Outcome, path: &str) -> Vec<[f64; 2]> {
    let bytes = build.files.get(path).expect("gear DXF");
    let read = ackerforge::export::dxf::read(bytes, path).unwrap();
    let outline = &read
        .polylines
        .iter()
        .find(|p| p.layer == "OUTLINE")
        .unwrap()
        .polyline;
    ackerforge::geometry::arcfit::sample(outline, 64)
}

#[test]
fn over_pins_figure_matches_a_pin_placed_in_the_written_outline() {
    let (_, build) = common::thesis_build();
    let points = written_outline(&build, "dxf/planetary-planet.dxf");
    let sheet: serde_json::Value =
        serde_json::from_slice(build.files.get("datasheets/planetary-planet.json").unwrap())
            .unwrap();
    let dp = sheet["inspection"]["pin_diameter_mm"].as_f64().unwrap();
    let want = sheet["inspection"]["over_pins_mm"].as_f64().unwrap();
    // The planet is drawn with a tooth space centred on -x: lower a pin
    // of diameter dp along -x until it touches the flanks.
    let clearance = |r: f64| {
        points
            .iter()
            .map(|p| (p[0] + r).hypot(p[1]))
            .fold(f64::INFINITY, f64::min)
            - dp / 2.0
    };
    let (mut lo, mut hi) = (15.0, 30.0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if clearance(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let measured = 2.0 * hi + dp; // 36 teeth: pins in opposite spaces
    assert!((measured - want).abs() < 2e-4, "{measured} vs {want}");
}

#[test]
fn ring_is_cut_by_a_shaper_and_meshes_with_the_planet() {
    use ackerforge::gears::internal::{generate, InternalSpec};
    use ackerforge::gears::transmission::ConstantRatio;
    use ackerforge::pipeline::mesh_check::{self, Limits};
    use std::f64::consts::PI;
    let (_, build) = common::thesis_build();
    let ring = &build.rings[0];
    assert_eq!(
        ring.gears,
        ["planetary-ring".to_string(), "planetary-planet".to_string()]
    );
    assert!((ring.ratio - 2.5).abs() < 1e-12);
    assert!(
        ring.involute_deviation < 0.5e-3,
        "{}",
        ring.involute_deviation
    );
    assert_eq!(ring.mesh.crossings, 0);
    assert!(
        ring.mesh.max_error_deg < 1e-5,
        "{}",
        ring.mesh.max_error_deg
    );
    // Free play = jn / rb of the planet, constant over the roll.
    let rbp = 22.5 * 20f64.to_radians().cos();
    let expected = (0.05 / rbp).to_degrees();
    for fp in [ring.mesh.free_play_deg.0, ring.mesh.free_play_deg.1] {
        assert!((fp - expected).abs() < 1e-4, "{fp} vs {expected}");
    }
    for f in [
        "dxf/planetary-ring.dxf",
        "step/planetary-ring.step",
        "stl/planetary-ring.stl",
        "datasheets/planetary-ring.json",
        "datasheets/planetary-ring.md",
    ] {
        assert!(build.files.get(f).is_some(), "{f}");
    }
    // The independent roll can fail: the ring with the synthesis's tip
    // (d - 2m, not raised) works on the planet's fillet, and the free play
    // shrinks there.
    let planet = mesh_check::outline_of(
        build.files.get("dxf/planetary-planet.dxf").unwrap(),
        "planet",
    )
    .unwrap();
    let (s, c) = ring.phase.sin_cos();
    let planet = ackerforge::geometry::arcfit::BulgePolyline {
        points: planet
            .points
            .iter()
            .map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1]])
            .collect(),
        bulges: planet.bulges.clone(),
    };
    let spec = |tip: f64| InternalSpec {
        teeth: 90,
        module: 1.25,
        pressure_angle: 20f64.to_radians(),
        addendum: (56.25 - tip) / 1.25,
        dedendum: 1.25,
        tip_radius: 0.25,
        cutter_teeth: 24,
        space_width: PI * 1.25 / 2.0 + 0.05 / (2.0 * 20f64.to_radians().cos()),
        shift: 0.0,
        tolerance: 2e-6,
    };
    let limits = Limits {
        theta_range: (-2.0 * PI / 90.0, 2.0 * PI / 90.0),
        steps: 501,
        max_free_play_deg: 1.0,
        max_error_deg: 1e-5,
        module: 1.25,
    };
    let roll = |tip: f64| {
        let g = generate(&spec(tip)).unwrap();
        mesh_check::check(&g.toothed, &planet, 33.75, &ConstantRatio(-2.5), &limits)
    };
    let nominal = roll(55.0);
    assert!(nominal.max_error_deg > 1e-4, "{}", nominal.max_error_deg);
    assert!(
        nominal.free_play_deg.0 < expected - 0.01,
        "{:?}",
        nominal.free_play_deg
    );
    let raised = roll(0.5 * ring.tip_diameters.1);
    assert!(raised.max_error_deg < 1e-5, "{}", raised.max_error_deg);
    assert!(ring.tip_diameters.1 > ring.tip_diameters.0);
}

#[test]
fn a_profile_shifted_set_is_cut_and_meshes() {
    // A 13-tooth sun undercuts unshifted (z < 17 at 20 deg): the S0 scheme
    // shifts it +x and the planet and ring -x, keeping a = m (zs + zp) / 2.
    let text = common::template_with(
        "allow_profile_shift = true ",
        "allow_profile_shift = true\nteeth = [13, 26, 65]\nplanets = 3 ",
    );
    let design = common::design_from(&text).unwrap();
    let build = ackerforge::pipeline::run(&design).unwrap();
    let chosen = build.analysis.planetary.as_ref().unwrap().chosen();
    let x = chosen.shifts[0];
    let need = ackerforge::gears::planetary::min_shift(13, 20f64.to_radians());
    assert!(x >= need && x > 0.23 && x < 0.25, "{x}");
    assert_eq!(chosen.shifts, [x, -x, -x]);
    let failed: Vec<_> = build.checks.iter().filter(|c| !c.pass).collect();
    assert!(failed.is_empty(), "{failed:#?}");
    // Every profile check ran on the shifted gears: flanks within 0.5 um of
    // the involute whose tooth is 2 x m tan(alpha) thicker, TE, no overlap.
    for id in [
        "involute-planetary-sun",
        "involute-planetary-planet",
        "involute-planetary-ring",
        "spur-te-drive-side-sun-planet",
        "spur-crossings-sun-planet",
        "spur-free-play-sun-planet",
    ] {
        let c = build.checks.iter().find(|c| c.id == id);
        assert!(c.is_some_and(|c| c.pass), "{id}: {c:?}");
    }
    let ring_mesh = build
        .checks
        .iter()
        .filter(|c| c.id.starts_with("ring-mesh-"));
    assert!(ring_mesh.count() >= 3);
    // The sun's tip circle is the shifted one: d + 2 m (1 + x).
    let sun = build
        .parts
        .iter()
        .find(|p| p.id == "planetary-sun")
        .unwrap();
    let tip = sun.properties["tip_diameter_mm"].as_f64().unwrap();
    assert!((tip - (16.25 + 2.5 * (1.0 + x))).abs() < 1e-9, "{tip}");
}

#[test]
fn between_pins_figure_matches_a_pin_placed_in_the_written_ring() {
    let (_, build) = common::thesis_build();
    let points = written_outline(&build, "dxf/planetary-ring.dxf");
    let sheet: serde_json::Value =
        serde_json::from_slice(build.files.get("datasheets/planetary-ring.json").unwrap()).unwrap();
    let dp = sheet["inspection"]["pin_diameter_mm"].as_f64().unwrap();
    let want = sheet["inspection"]["between_pins_mm"].as_f64().unwrap();
    // The ring is drawn with a tooth space centred on +x, narrowing
    // outwards: push a pin out along +x until it wedges between the flanks.
    let clearance = |r: f64| {
        points
            .iter()
            .map(|p| (p[0] - r).hypot(p[1]))
            .fold(f64::INFINITY, f64::min)
            - dp / 2.0
    };
    let (mut lo, mut hi) = (54.0, 58.0);
    assert!(clearance(lo) > 0.0 && clearance(hi) < 0.0);
    for _ in 0..80 {
        let mid = 0.5 * (lo + hi);
        if clearance(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let measured = 2.0 * lo - dp; // 90 teeth: pins in opposite spaces
    assert!((measured - want).abs() < 2e-4, "{measured} vs {want}");
}

/// A set the build refused, and why.
type Refusal = ([u32; 3], String);

/// Build every set `pick` selects among the feasible sets the synthesis
/// returns for `ratio` at `pressure_angle_deg`; the sets built, and the
/// refusals (set, message).
fn build_sets(
    ratio: u32,
    pressure_angle_deg: u32,
    pick: impl Fn(&Candidate, bool) -> bool,
) -> (Vec<[u32; 3]>, Vec<Refusal>) {
    use ackerforge::pipeline::analysis::planetary::PlanetaryAnalysis;
    use ackerforge::pipeline::{planetary, Solids, Stage};
    let text = common::template_with(
        "planetary_ratio = 6.0 ",
        &format!("planetary_ratio = {ratio}.0 "),
    )
    .replace("reference = \"thesis\"", "reference = \"none\"")
    .replace(
        "pressure_angle_deg = 20\n",
        &format!("pressure_angle_deg = {pressure_angle_deg}\n"),
    );
    let design = common::design_from(&text).unwrap();
    let pd = design.planetary.as_ref().unwrap();
    assert_eq!(
        pd.spec.pressure_angle,
        (pressure_angle_deg as f64).to_radians()
    );
    let (all, best) = search(&pd.spec);
    let chosen = best.map(|b| all[b].teeth);
    let (mut built, mut refused) = (Vec::new(), Vec::new());
    let mut seen = Vec::new();
    for c in all
        .iter()
        .filter(|c| c.feasible() && pick(c, Some(c.teeth) == chosen))
    {
        if seen.contains(&c.teeth) {
            continue;
        }
        seen.push(c.teeth);
        let pa = PlanetaryAnalysis {
            candidates: vec![c.clone()],
            chosen: 0,
            forced: false,
        };
        let mut stage = Stage::default();
        match planetary::build(&design, pd, &pa, Solids::Skip, &mut stage) {
            Ok((_, ring)) => {
                let failed: Vec<_> = stage.checks.iter().filter(|k| !k.pass).collect();
                assert!(failed.is_empty(), "{:?}: {failed:#?}", c.teeth);
                assert_eq!(ring.mesh.crossings, 0, "{:?}", c.teeth);
                built.push(c.teeth);
            }
            Err(e) => refused.push((c.teeth, e.to_string())),
        }
    }
    (built, refused)
}

#[test]
fn every_set_the_synthesis_returns_for_ratios_3_to_9_meshes_with_its_ring() {
    // The chosen set, and every feasible set with an odd planet (the phase
    // a space on -x gives differs from the even planets' there) or a
    // shifted sun (the undercut and tip-thickness limits of the cutter).
    let (mut built, mut refused) = (Vec::new(), Vec::new());
    for ratio in 3..=9 {
        let (b, r) = build_sets(ratio, 20, |c, chosen| {
            chosen || c.teeth[1] % 2 == 1 || c.shifts[0] > 0.0
        });
        built.extend(b);
        refused.extend(r);
    }
    eprintln!("{} sets built: {built:?}", built.len());
    assert!(refused.is_empty(), "feasible sets refused: {refused:#?}");
    assert!(built.iter().any(|t| t[1] % 2 == 1));
    assert!(built.contains(&[21, 21, 63]) && built.contains(&[18, 36, 90]));
    // The 10-tooth sun of 9:1 is shifted; thinned for the backlash it is
    // pointed (0.311 mm < 0.25 m), so the synthesis says so.
    let design = common::design_from(&common::template_with(
        "planetary_ratio = 6.0 ",
        "planetary_ratio = 9.0 ",
    ))
    .unwrap();
    let c = evaluate(&design.planetary.as_ref().unwrap().spec, [10, 35, 80], 5);
    assert!(
        c.violations
            .iter()
            .any(|v| matches!(v, Violation::Pointed { gear: "sun", .. })),
        "{:?}",
        c.violations
    );
}

#[test]
fn sets_at_high_pressure_angles_build_with_the_smaller_cutter_tip() {
    // Above about 23.2 deg the rack's tip radius is smaller than ISO 53's,
    // its straight flank reaches deeper, and the smallest suns need more
    // shift than 1 - z sin^2(alpha)/2: every shifted or chosen set builds.
    let mut built = Vec::new();
    for (ratio, alpha) in [(4, 25), (6, 25), (9, 25), (4, 30), (6, 30), (9, 30)] {
        let (b, refused) = build_sets(ratio, alpha, |c, chosen| chosen || c.shifts[0] > 0.0);
        assert!(refused.is_empty(), "{ratio}:1 at {alpha} deg: {refused:#?}");
        built.extend(b.into_iter().map(|t| (alpha, t)));
    }
    eprintln!("{} sets built: {built:?}", built.len());
    assert!(built.len() >= 6);
}

#[test]
fn closed_pairs_build_over_the_documented_pressure_angles() {
    // The rack's tip radius is ISO 53's 0.38 m up to about 23.2 deg and the
    // largest the profile allows (less a tenth) above: no cutter existed
    // at 25 or 30 deg before.
    let closed =
        std::fs::read_to_string(common::root().join("templates/closed-two-lobe.toml")).unwrap();
    for deg in [14.5, 20.0, 25.0, 30.0] {
        let text = closed.replace(
            "[[gears.closed]]\n",
            &format!("[[gears.closed]]\npressure_angle_deg = {deg}\n"),
        );
        let design = common::design_from(&text).unwrap();
        match ackerforge::pipeline::run(&design) {
            Ok(build) => {
                assert_eq!(build.closed.len(), 2);
                let failed = build.failed_checks();
                assert!(failed.is_empty(), "{deg} deg: {failed:#?}");
                assert!(deg >= 20.0);
            }
            // At 14.5 deg this law's lobes are undercut: a real limit, named.
            Err(e) => assert!(
                deg == 14.5 && e.to_string().contains("undercuts"),
                "{deg} deg: {e}"
            ),
        }
    }
}

/// The planetary gears' STEP files stay lean: at most 8 faces per tooth
/// plus 8 for the body (end planes, bore, keyway, rim), and the 90-tooth
/// ring under 1.5 MB.
#[test]
fn planetary_step_files_have_few_faces_and_the_ring_is_small() {
    let (_, build) = common::thesis_build();
    let chosen = build.analysis.planetary.as_ref().unwrap().chosen();
    for (name, teeth) in ["sun", "planet", "ring"].into_iter().zip(chosen.teeth) {
        let path = format!("step/planetary-{name}.step");
        let bytes = build.files.get(&path).expect("STEP file");
        let text = std::str::from_utf8(bytes).unwrap();
        let faces = text.matches("ADVANCED_FACE(").count();
        assert!(
            faces <= 8 * teeth as usize + 8,
            "{path}: {faces} faces for {teeth} teeth"
        );
        if name == "ring" {
            assert!(bytes.len() < 1_500_000, "{path}: {} bytes", bytes.len());
        }
    }
}
