//! The single-gear commands end to end: files, figures against closed
//! forms, exit codes, refusals that write nothing.

mod common;

use common::*;
use std::path::Path;
use std::process::Command;

/// `ackerforge gear KIND OPTIONS --out OUT` (the options separated by
/// spaces): exit code, stdout, stderr.
fn gear(kind: &str, options: &str, out: &Path) -> (i32, String, String) {
    let mut args = vec!["gear", kind];
    args.extend(options.split_whitespace());
    args.extend(["--out", out.to_str().unwrap()]);
    let out = Command::new(binary()).args(&args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn sheet(dir: &Path, id: &str) -> serde_json::Value {
    let text = std::fs::read_to_string(dir.join(format!("datasheets/{id}.json"))).unwrap();
    serde_json::from_str(&text).unwrap()
}

#[test]
fn spur_90_teeth_builds_with_every_check_passing_and_closed_form_diameters() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g");
    let (code, stdout, stderr) = gear(
        "spur",
        "--module 1.5 --teeth 90 --pressure-angle 20 --face-width 20 --json",
        &out,
    );
    assert_eq!(code, 0, "{stdout}{stderr}");
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(summary["failures"].as_array().unwrap().len(), 0);
    for f in [
        "dxf/spur.dxf",
        "step/spur.step",
        "stl/spur.stl",
        "datasheets/spur.md",
        "manifest.json",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let s = sheet(&out, "spur");
    let (m, z) = (1.5, 90.0);
    let f = |k: &str| s[k].as_f64().unwrap();
    assert!((f("pitch_diameter_mm") - m * z).abs() < 1e-12);
    assert!((f("tip_diameter_mm") - (m * z + 2.0 * m)).abs() < 1e-12);
    assert!((f("root_diameter_mm") - (m * z - 2.5 * m)).abs() < 1e-12);
    assert!((f("base_diameter_mm") - m * z * 20f64.to_radians().cos()).abs() < 1e-12);
    // The checks measured on the re-read DXF: tip and root within the fit.
    let checks = s["checks"].as_array().unwrap();
    assert!(checks.len() >= 14);
    assert!(checks.iter().all(|c| c["pass"] == true));
    for id in [
        "tip-diameter-spur",
        "root-diameter-spur",
        "involute-spur",
        "mesh-te-drive-side-spur",
        "stl-volume-spur",
    ] {
        assert!(checks.iter().any(|c| c["id"] == id), "{id}");
    }
    // The STL volume check held the mesh to the exact contours' area x b.
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["files"].as_array().unwrap().len(), 5);
}

#[test]
fn seventeen_teeth_without_shift_are_refused_as_undercut_and_write_nothing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g");
    let (code, _, stderr) = gear("spur", "--module 2 --teeth 17 --face-width 10", &out);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--profile-shift") && stderr.contains("undercuts"),
        "{stderr}"
    );
    assert!(!out.exists());
    // With the shift the message names, it is cut (a larger mate for -x).
    let (code, stdout, stderr) = gear(
        "spur",
        "--module 2 --teeth 17 --face-width 10 --profile-shift 0.006 --mate-teeth 30",
        &out,
    );
    assert_eq!(code, 0, "{stdout}{stderr}");
    let s = sheet(&out, "spur");
    assert!(s["undercut"]["margin"].as_f64().unwrap() > 0.0);
}

#[test]
fn bad_options_exit_2_naming_the_flag_and_leave_the_directory_alone() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("keep.txt"), "mine").unwrap();
    for (extra, flag, allowed) in [
        (&["--module", "0.01"][..], "--module", "[0.05, 50] mm"),
        (&["--teeth", "5"][..], "--teeth", "[6, 200]"),
        (
            &["--pressure-angle", "45"][..],
            "--pressure-angle",
            "[14.5, 30] deg",
        ),
        (&["--fillet", "0.55"][..], "--fillet", "at most"),
        (
            &["--dedendum", "0.9"][..],
            "--dedendum",
            "more than the addendum",
        ),
        (&["--bore", "100"][..], "--bore", "one module of wall"),
        (&["--backlash=-1"][..], "--backlash", "[0, 2] mm"),
        // Module 2: beyond 0.6 mm the tip corners, not the flanks, set the
        // clearance at psi.
        (&["--backlash", "0.7"][..], "--backlash", "0.3 x module"),
    ] {
        let mut options = format!("--face-width 10 {}", extra.join(" "));
        for (name, value) in [("--module", "2"), ("--teeth", "30")] {
            if !extra.contains(&name) {
                options += &format!(" {name} {value}");
            }
        }
        let (code, _, stderr) = gear("spur", &options, &out);
        assert_eq!(code, 2, "{extra:?}: {stderr}");
        assert!(
            stderr.contains(flag) && stderr.contains(allowed),
            "{extra:?}: {stderr}"
        );
        let names: Vec<_> = std::fs::read_dir(&out)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(
            names,
            vec![std::ffi::OsString::from("keep.txt")],
            "{extra:?}"
        );
    }
}

#[test]
fn a_thin_addendum_fails_the_rack_contact_ratio_and_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g");
    let (code, stdout, _) = gear(
        "spur",
        "--module 2 --teeth 20 --face-width 10 --addendum 0.5",
        &out,
    );
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("FAIL  contact-ratio-rack-spur"), "{stdout}");
    assert!(out.join("step/spur.step").is_file());
}

#[test]
fn an_internal_gear_builds_and_a_full_addendum_fails_on_the_pinions_fillet() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g");
    let base = "--module 1.5 --teeth 72 --face-width 15 --mate-teeth 24";
    let (code, stdout, stderr) = gear("internal", base, &out);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let s = sheet(&out, "internal");
    let f = |k: &str| s[k].as_f64().unwrap();
    assert!((f("pitch_diameter_mm") - 108.0).abs() < 1e-12);
    // The default tip: d - 2 m (ha* - x) with ha* lowered below 1 so that
    // the ring's tip meets the pinion on its involute.
    let ha = f("addendum_coefficient");
    assert!(ha < 1.0 && ha > 0.8, "{ha}");
    assert!((f("tip_diameter_mm") - (108.0 - 2.0 * 1.5 * ha)).abs() < 1e-9);
    let checks = s["checks"].as_array().unwrap();
    for id in [
        "involute-internal",
        "tip-diameter-internal",
        "root-diameter-internal",
        "ring-mesh-outline-internal",
        "stl-volume-internal",
    ] {
        assert!(
            checks.iter().any(|c| c["id"] == id && c["pass"] == true),
            "{id}"
        );
    }
    // The standard tip d - 2 m works on the pinion's root fillet: the form
    // check and the roll (crossings) fail, exit 1, files written.
    let (code, stdout, _) = gear("internal", &format!("{base} --addendum 1"), &out);
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("FAIL  pinion-form-internal"), "{stdout}");
    assert!(
        stdout.contains("FAIL  ring-mesh-outline-internal"),
        "{stdout}"
    );
}

#[test]
fn a_bevel_pair_builds_both_members_with_their_checks() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g");
    let (code, stdout, stderr) = gear(
        "bevel",
        "--module 2 --teeth 40 --mate-teeth 16 --json",
        &out,
    );
    assert_eq!(code, 0, "{stdout}{stderr}");
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let s = &summary["sheet"];
    // Gleason, 90 deg: pitch angles atan(16/40) and its complement.
    let delta = (16.0f64 / 40.0).atan().to_degrees();
    assert!((s["pinion"]["pitch_angle_deg"].as_f64().unwrap() - delta).abs() < 1e-9);
    assert!((s["gear"]["pitch_angle_deg"].as_f64().unwrap() - (90.0 - delta)).abs() < 1e-9);
    assert!(
        (s["cone_distance_mm"].as_f64().unwrap()
            - 0.5 * 2.0 * (16.0f64.powi(2) + 40.0f64.powi(2)).sqrt())
        .abs()
            < 1e-9
    );
    for f in [
        "dxf/bevel-pinion-blank.dxf",
        "step/bevel-gear-blank.step",
        "stl/bevel-gear-toothed.stl",
        "step/bevel-gear-toothed.step",
        "datasheets/bevel-pinion-blank.md",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    // A face width beyond min(Re / 3, 10 m) is refused naming the flag.
    let (code, _, stderr) = gear(
        "bevel",
        "--module 2 --teeth 40 --mate-teeth 16 --face-width 100",
        &dir.path().join("h"),
    );
    assert_eq!(code, 2);
    assert!(stderr.contains("--face-width"), "{stderr}");
    assert!(!dir.path().join("h").exists());
    // A pinion with no room below its cone feet for the smallest bore
    // (2.5 m at module 1): refused naming the module, not drawn with a
    // section that crosses itself.
    let small = dir.path().join("s");
    let options = "--module 1 --teeth 7 --mate-teeth 7 --shaft-angle 150";
    let (code, _, stderr) = gear("bevel", options, &small);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("`--module`") && stderr.contains("room for a bore of at least 2.500 mm"),
        "{stderr}"
    );
    // Module 0.5, 20 / 40: a bore of 1.25 mm is allowed; made.
    let (code, _, stderr) = gear(
        "bevel",
        "--module 0.5 --teeth 20 --mate-teeth 40",
        &dir.path().join("m"),
    );
    assert_eq!(code, 0, "{stderr}");
    // 25 / 50 at 120 deg would make the gear a crown gear: refused with the
    // range for these teeth, as 16 / 40 at 113.57 deg (pitch cone 89.99 deg).
    for (options, range) in [
        (
            "--module 2 --teeth 25 --mate-teeth 50 --shaft-angle 120",
            "[30, 118.99] deg",
        ),
        (
            "--module 2 --teeth 16 --mate-teeth 40 --shaft-angle 113.57",
            "[30, 112.57] deg",
        ),
    ] {
        let (code, _, stderr) = gear("bevel", options, &dir.path().join("c"));
        assert_eq!(code, 2, "{stderr}");
        assert!(
            stderr.contains("--shaft-angle") && stderr.contains(range),
            "{stderr}"
        );
    }
    assert!(!small.exists());
}

/// Whether `p` lies inside the closed polygon `poly` (crossing number:
/// the test's own route, not the library's).
fn inside(p: [f64; 2], poly: &[[f64; 2]]) -> bool {
    let mut odd = false;
    for i in 0..poly.len() {
        let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]);
            if x > p[0] {
                odd = !odd;
            }
        }
    }
    odd
}

/// Points of the pinion (re-read from `pinion_dxf`, a tooth on +x) placed
/// at (a, 0) that lie in the material of the ring (re-read from
/// `ring_dxf`, a space on +x; material: outside its hole), the pair turned
/// through one pinion pitch in 40 poses, the ring turning zp / zr as far.
fn pinion_points_in_ring(
    ring_dxf: &Path,
    pinion_dxf: &Path,
    (zr, zp): (usize, usize),
    a: f64,
) -> usize {
    let read = |p: &Path| {
        let bytes = std::fs::read(p).unwrap();
        ackerforge::pipeline::mesh_check::outline_of(&bytes, "outline")
            .unwrap()
            .sample_closed(1e-4)
    };
    let (ring, pinion) = (read(ring_dxf), read(pinion_dxf));
    let turn = |p: [f64; 2], t: f64| {
        let (s, c) = t.sin_cos();
        [c * p[0] - s * p[1], s * p[0] + c * p[1]]
    };
    let mut count = 0;
    for k in 0..40 {
        let phi = k as f64 / 40.0 * 2.0 * std::f64::consts::PI / zp as f64;
        let ring_turn = phi * zp as f64 / zr as f64;
        for &q in &pinion {
            let placed = turn(q, phi);
            // Into the ring's frame.
            let at = turn([placed[0] + a, placed[1]], -ring_turn);
            if !inside(at, &ring) {
                count += 1;
            }
        }
    }
    count
}

#[test]
fn an_internal_pair_past_the_khk_trochoid_limit_fails_and_the_pinion_is_seen_in_the_ring() {
    let dir = tempfile::tempdir().unwrap();
    for (zp, interferes) in [(54, true), (53, true), (52, false)] {
        let out = dir.path().join(format!("ring-{zp}"));
        let (code, stdout, stderr) = gear(
            "internal",
            &format!("--module 2 --teeth 60 --face-width 10 --mate-teeth {zp}"),
            &out,
        );
        let s = sheet(&out, "internal");
        let margin = s["interference"]["trochoid_margin_rad"].as_f64().unwrap();
        let crossing = s["interference"]["overlap_scan"]["poses_crossing"]
            .as_u64()
            .unwrap();
        if interferes {
            assert_eq!(code, 1, "{zp}: {stdout}{stderr}");
            assert!(margin < 0.0, "{zp}: {margin}");
            assert!(crossing > 0, "{zp}");
            assert!(stdout.contains("FAIL  trochoid-interference-internal"));
            assert!(stdout.contains("FAIL  ring-overlap-internal"));
            assert!(stdout.contains("pinions of up to 52 teeth clear this ring"));
        } else {
            assert_eq!(code, 0, "{zp}: {stdout}{stderr}");
            assert!(margin > 0.0 && crossing == 0, "{zp}: {margin} {crossing}");
        }
        // The independent route: the pinion made by `gear spur` with the
        // roll's backlash (0.02 m each), placed at a = (60 - zp) m / 2,
        // has points in the ring's material only where the rules fail.
        if zp != 53 {
            let pinion = dir.path().join(format!("pinion-{zp}"));
            let options = format!("--module 2 --teeth {zp} --face-width 10 --backlash 0.08");
            let (code, stdout, stderr) = gear("spur", &options, &pinion);
            assert_eq!(code, 0, "{stdout}{stderr}");
            let found = pinion_points_in_ring(
                &out.join("dxf/internal.dxf"),
                &pinion.join("dxf/spur.dxf"),
                (60, zp),
                (60 - zp) as f64,
            );
            assert_eq!(found > 0, interferes, "{zp}: {found}");
        }
    }
    // One tooth less than the ring: the tip circles do not cross (the
    // teeth overlap all round), which the rules and the scan both say.
    let out = dir.path().join("ring-59");
    let (code, stdout, _) = gear(
        "internal",
        "--module 2 --teeth 60 --face-width 10 --mate-teeth 59",
        &out,
    );
    assert_eq!(code, 1, "{stdout}");
    for id in [
        "tip-circles-internal",
        "trochoid-interference-internal",
        "ring-overlap-internal",
    ] {
        assert!(stdout.contains(&format!("FAIL  {id}")), "{id}: {stdout}");
    }
}

#[test]
fn the_default_shaper_is_searched_so_a_large_ring_passes_where_24_teeth_fail() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("g");
    let (code, stdout, stderr) = gear("internal", "--module 1 --teeth 200 --face-width 10", &out);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let s = sheet(&out, "internal");
    let cutter = s["cutter"]["teeth"].as_u64().unwrap();
    assert!(cutter > 24 && cutter % 2 == 0, "{cutter}");
    // The 24-tooth shaper with the standard rounding ends the involute
    // before the pinion's tip: it works on the fillet, and says so.
    let (code, stdout, _) = gear(
        "internal",
        "--module 1 --teeth 200 --face-width 10 --cutter-teeth 24 --fillet 0.25",
        &out,
    );
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("FAIL  form-circle-internal"), "{stdout}");
    assert!(stdout.contains("root fillet"), "{stdout}");
}

#[test]
fn spur_rolled_and_closed_form_contact_ratios_agree_on_large_and_shifted_gears() {
    let dir = tempfile::tempdir().unwrap();
    for (options, lo, hi) in [
        ("--teeth 200", 1.91, 1.95),
        ("--teeth 40 --profile-shift 1.3", 1.43, 1.46),
        ("--teeth 40 --profile-shift 1.0", 1.55, 1.58),
    ] {
        let out = dir.path().join("g");
        let (code, stdout, stderr) = gear(
            "spur",
            &format!("--module 3 --face-width 10 {options}"),
            &out,
        );
        assert_eq!(code, 0, "{options}: {stdout}{stderr}");
        let s = sheet(&out, "spur");
        let closed = s["mate"]["contact_ratio"].as_f64().unwrap();
        let rolled = s["mate"]["contact_ratio_rolled"][0].as_f64().unwrap();
        assert!(closed > lo - 0.01 && closed < hi, "{options}: {closed}");
        assert!(
            rolled >= closed - 0.01 && rolled < hi,
            "{options}: {rolled} {closed}"
        );
        let checks = s["checks"].as_array().unwrap();
        for id in ["contact-ratio-agree-spur", "mesh-backlash-spur"] {
            assert!(
                checks.iter().any(|c| c["id"] == id && c["pass"] == true),
                "{options}: {id}"
            );
        }
    }
}

#[test]
fn a_small_module_spur_gets_a_tolerance_that_keeps_its_transmission_error() {
    // m 0.05, 30 teeth: base radius 0.705 mm; the 1e-5 mm default would
    // turn the mate by about 7e-4 deg, seven times the limit.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("small");
    let (code, _, err) = gear("spur", "--module 0.05 --teeth 30 --face-width 10", &out);
    assert_eq!(code, 0, "{err}");
    let tolerance = sheet(&out, "spur")["outline_tolerance_mm"]
        .as_f64()
        .unwrap();
    let base_radius = 0.5 * 0.05 * 30.0 * 20f64.to_radians().cos();
    let expected = 0.5 * 1e-4f64.to_radians() * base_radius;
    assert!(
        (tolerance - expected).abs() < 1e-15,
        "{tolerance} against {expected}"
    );
    // A given tolerance is kept, and fails the limit it cannot meet.
    let loose = dir.path().join("loose");
    let (code, stdout, _) = gear(
        "spur",
        "--module 0.05 --teeth 30 --face-width 10 --tolerance 0.00001",
        &loose,
    );
    assert_eq!(code, 1);
    assert!(stdout.contains("FAIL  mesh-te-drive-side-spur"), "{stdout}");
}
