//! The command line end to end: outputs, manifest, determinism, exit codes.

mod common;

use common::*;
use std::path::Path;
use std::process::Command;

fn run(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(binary())
        .args(args)
        .current_dir(root())
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn build_into(design: &Path, out: &Path) -> (i32, String, String) {
    run(&[
        "build",
        design.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ])
}

fn files_under(dir: &Path) -> Vec<std::path::PathBuf> {
    let mut out = Vec::new();
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            out.extend(files_under(&path));
        } else {
            out.push(path);
        }
    }
    out.sort();
    out
}

#[test]
fn build_writes_what_the_manifest_lists_and_is_deterministic() {
    let dir = design_dir();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let (code, stdout, stderr) = build_into(&template(), &a);
    assert_eq!(code, 0, "{stdout}{stderr}");
    assert_eq!(build_into(&template(), &b).0, 0);
    let files_a = files_under(&a);
    assert!(files_a.len() >= 20);
    for file in &files_a {
        let rel = file.strip_prefix(&a).unwrap();
        let other = std::fs::read(b.join(rel)).unwrap();
        assert!(
            std::fs::read(file).unwrap() == other,
            "{} differs between two builds",
            rel.display()
        );
        assert!(
            !rel.to_string_lossy().contains("ackerforge-tmp"),
            "temporary file left: {}",
            rel.display()
        );
    }
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("manifest.json")).unwrap()).unwrap();
    assert_eq!(manifest["tool"], "ackerforge");
    let mut listed = vec![
        "manifest.json".to_string(),
        ".ackerforge-outputs.json".to_string(),
    ];
    for part in manifest["parts"].as_array().unwrap() {
        for (_, path) in part["files"].as_object().unwrap() {
            listed.push(path.as_str().unwrap().to_string());
        }
        assert!(
            part["id"].is_string() && part["kind"].is_string() && part["properties"].is_object()
        );
    }
    for (_, path) in manifest["reports"].as_object().unwrap() {
        listed.push(path.as_str().unwrap().to_string());
    }
    listed.sort();
    let mut present: Vec<String> = files_a
        .iter()
        .map(|f| f.strip_prefix(&a).unwrap().to_string_lossy().into_owned())
        .collect();
    present.sort();
    assert_eq!(listed, present, "manifest and directory disagree");
}

#[test]
fn report_json_carries_the_gear_pairs_contract() {
    let dir = design_dir();
    assert_eq!(build_into(&template(), dir.path()).0, 0);
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("report.json")).unwrap()).unwrap();
    let pairs = report["gear_pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 3);
    let expected_ratio = [2100.0 / 2800.0, 1.5, 1.5];
    for (pair, ratio) in pairs.iter().zip(expected_ratio) {
        for key in [
            "id",
            "drive",
            "driven",
            "center_distance_mm",
            "track_over_base",
            "psi_table_deg",
        ] {
            assert!(!pair[key].is_null(), "missing {key}");
        }
        assert_eq!(pair["center_distance_mm"], 200.0);
        assert!((pair["track_over_base"].as_f64().unwrap() - ratio).abs() < 1e-12);
        let table = pair["psi_table_deg"].as_array().unwrap();
        assert!(table.len() >= 721);
        // Increasing in both columns, zero at the centre, full travel at the ends.
        let first = table.first().unwrap()[0].as_f64().unwrap();
        assert!((first + 36.0).abs() < 1e-9, "{first}");
        for w in table.windows(2) {
            assert!(w[1][0].as_f64() > w[0][0].as_f64() && w[1][1].as_f64() > w[0][1].as_f64());
        }
    }
    // The 2WS table ends at the full-lock inner angle (kingpin ratio 1).
    let last = pairs[0]["psi_table_deg"]
        .as_array()
        .unwrap()
        .last()
        .unwrap()[1]
        .as_f64()
        .unwrap();
    assert!((last - 48.2397).abs() < 1e-3, "{last}");
}

#[test]
fn dxf_files_are_r2000_in_millimetres_with_outline_bore_and_pitch() {
    let dir = design_dir();
    assert_eq!(build_into(&template(), dir.path()).0, 0);
    let path = dir.path().join("dxf/front-2ws-drive.dxf");
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(
        text.contains("$ACADVER\r\n  1\r\nAC1015") || text.contains("$ACADVER\n  1\nAC1015"),
        "not R2000"
    );
    assert!(text.contains("$INSUNITS"), "no $INSUNITS");
    let drawing = dxf::Drawing::load_file(&path).unwrap();
    assert_eq!(
        drawing.header.default_drawing_units,
        dxf::enums::Units::Millimeters
    );
    // Closed contours are LINE and ARC entities (no closed polyline, whose
    // bulges some importers drop); the open pitch curve a polyline.
    let count = |kind: fn(&dxf::entities::EntityType) -> bool| {
        drawing.entities().filter(|e| kind(&e.specific)).count()
    };
    use dxf::entities::EntityType as E;
    assert!(count(|e| matches!(e, E::Arc(_))) > 100, "arcs expected");
    assert_eq!(count(|e| matches!(e, E::LwPolyline(p) if p.is_closed())), 0);
    assert_eq!(
        count(|e| matches!(e, E::LwPolyline(p) if !p.is_closed())),
        1
    );
    let bytes = std::fs::read(&path).unwrap();
    let read = ackerforge::export::dxf::read(&bytes, "drive").unwrap();
    let layers: Vec<(&str, bool)> = read
        .polylines
        .iter()
        .map(|p| (p.layer.as_str(), p.closed))
        .collect();
    assert_eq!(
        layers,
        [("OUTLINE", true), ("BORE", true), ("PITCH", false)]
    );
    assert_eq!(read.lines, 2, "the centre mark");
    let outline = &read.polylines[0].polyline;
    // The outline has teeth: its radius swings between root and tip.
    let radii: Vec<f64> = outline
        .points
        .iter()
        .map(|v| v[0].hypot(v[1]))
        .filter(|r| *r > 60.0)
        .collect();
    let (lo, hi) = radii
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(a, b), r| (a.min(*r), b.max(*r)));
    assert!(hi - lo > 2.25 * 3.0, "tooth depth {}", hi - lo);
    // The header's extents hold every vertex, the limits hold the extents,
    // in mm.
    let (elo, ehi) = read.extents;
    for p in &outline.points {
        assert!(p[0] >= elo[0] && p[1] >= elo[1] && p[0] <= ehi[0] && p[1] <= ehi[1]);
    }
    assert!(ehi[0] - elo[0] > 100.0, "{:?}", read.extents);
    assert!(read.limits.0[0] < elo[0] && read.limits.1[1] > ehi[1]);
    assert_eq!(read.text_size, 2.5);
    // The R12 copy carries the same contours.
    let old_bytes = std::fs::read(dir.path().join("dxf-r12/front-2ws-drive.dxf")).unwrap();
    let old = ackerforge::export::dxf::read(&old_bytes, "r12").unwrap();
    assert!(old.r12);
    let closed: Vec<(&str, usize)> = old
        .polylines
        .iter()
        .filter(|p| p.closed)
        .map(|p| (p.layer.as_str(), p.polyline.points.len()))
        .collect();
    assert_eq!(closed.len(), 2);
    assert_eq!(closed[0], ("OUTLINE", outline.points.len()));
    // The bore is centred at the origin with a 25 mm diameter.
    let bore_min = read.polylines[1]
        .polyline
        .points
        .iter()
        .map(|v| v[0].hypot(v[1]))
        .fold(f64::INFINITY, f64::min);
    assert!((bore_min - 12.5).abs() < 1e-6, "{bore_min}");
}

#[test]
fn check_exit_codes_and_json_summary() {
    let (code, stdout, _) = run(&["check", template().to_str().unwrap(), "--json"]);
    assert_eq!(code, 0, "{stdout}");
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(summary["passed"], true);
    assert_eq!(summary["comparisons"]["fail"], 0);

    // Eq 7.29 as printed: its pitch curves have a corner, no teeth: exit 2.
    let dir = design_dir();
    let file = dir.path().join("printed.toml");
    std::fs::write(
        &file,
        template_with("kind = \"mean-linear\"", "kind = \"thesis-printed\""),
    )
    .unwrap();
    let (code, _, stderr) = run(&["check", file.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("steering.law") && stderr.contains("corner"),
        "{stderr}"
    );
    // A limit the gears cannot meet (the fit it needs lies below the
    // smallest tolerance, 1e-6 mm): the check fails, exit 1, and build
    // still writes everything.
    let file = dir.path().join("tight.toml");
    std::fs::write(
        &file,
        template_with(
            "max_transmission_error_deg = 0.0001",
            "max_transmission_error_deg = 0.0000001",
        ),
    )
    .unwrap();
    let (code, stdout, _) = run(&["check", file.to_str().unwrap()]);
    assert_eq!(code, 1, "{stdout}");
    assert!(
        stdout.contains("FAIL  mesh-te-drive-side-front-2ws"),
        "{stdout}"
    );
    let out = dir.path().join("out");
    assert_eq!(build_into(&file, &out).0, 1);
    assert!(out.join("report.json").exists());
}

#[test]
fn other_laws_build_and_outer_linear_is_rejected_for_its_corner() {
    let dir = design_dir();
    let outer = dir.path().join("outer.toml");
    std::fs::write(
        &outer,
        template_with("kind = \"mean-linear\"", "kind = \"outer-linear\""),
    )
    .unwrap();
    let (code, _, stderr) = run(&["check", outer.to_str().unwrap()]);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("34.91 deg corner"), "{stderr}");
    let table = dir.path().join("table.toml");
    std::fs::write(
        &table,
        template_with(
            "kind = \"mean-linear\"",
            "kind = \"table\"\nreference = \"mean\"\npoints = [[0, 0], [0.5, 0.5], [1, 1]]",
        ),
    )
    .unwrap();
    let (code, stdout, _) = run(&["check", table.to_str().unwrap()]);
    assert_eq!(code, 0, "{stdout}");
    assert!(!stdout.contains("corner"), "{stdout}");
}

#[test]
fn an_unwritable_output_leaves_no_file_under_a_final_name() {
    let dir = design_dir();
    // A regular file where the output's `dxf` directory must go.
    let out = dir.path().join("out");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::write(out.join("dxf"), b"in the way").unwrap();
    let (code, _, stderr) = build_into(&template(), &out);
    assert_eq!(code, 2, "{stderr}");
    let left: Vec<_> = files_under(&out);
    assert_eq!(left, vec![out.join("dxf")], "{left:?}");
}

#[test]
fn help_explains_the_commands() {
    let (code, stdout, _) = run(&["--help"]);
    assert_eq!(code, 0);
    assert!(stdout.contains("build") && stdout.contains("check"));
    let (_, stdout, _) = run(&["build", "--help"]);
    assert!(stdout.contains("--out") && stdout.contains("--json"));
}

#[test]
fn mesh_check_passes_our_gears_and_fails_them_pulled_apart_or_on_the_wrong_law() {
    let dir = design_dir();
    assert_eq!(build_into(&template(), dir.path()).0, 0);
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(dir.path().join("report.json")).unwrap()).unwrap();
    let table: Vec<String> = report["gear_pairs"][0]["psi_table_deg"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| format!("{}, {}", p[0], p[1]))
        .collect();
    let law = dir.path().join("law.csv");
    std::fs::write(
        &law,
        format!("# theta_deg, psi_deg\n{}\n", table.join("\n")),
    )
    .unwrap();
    let drive = dir.path().join("dxf/front-2ws-drive.dxf");
    let driven = dir.path().join("dxf/front-2ws-driven.dxf");
    let args = |a: &str, extra: &[&str]| {
        let mut v = vec![
            "mesh-check".to_string(),
            drive.display().to_string(),
            driven.display().to_string(),
            "--center-distance".into(),
            a.to_string(),
        ];
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let call = |v: Vec<String>| run(&v.iter().map(String::as_str).collect::<Vec<_>>());
    let (code, stdout, stderr) = call(args(
        "200",
        &["--law-table", law.to_str().unwrap(), "--json"],
    ));
    assert_eq!(code, 0, "{stdout}{stderr}");
    let result: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(result["crossings"], 0);
    assert!(result["free_play_deg"][0].as_f64().unwrap() > 0.05);
    let (code, stdout, _) = call(args("200.3", &["--law-table", law.to_str().unwrap()]));
    assert_eq!(code, 1, "{stdout}");
    let (code, stdout, _) = call(args("199.7", &["--law-table", law.to_str().unwrap()]));
    assert_eq!(code, 1, "{stdout}");
    assert!(stdout.contains("overlap"), "{stdout}");
    // A constant ratio is not this pair's law.
    let (code, stdout, _) = call(args("200", &["--law", "theta", "--theta-range", "-30:30"]));
    assert_eq!(code, 1, "{stdout}");
    let (code, _, stderr) = call(args("200", &["--law", "sin(theta"]));
    assert_eq!(code, 2, "{stderr}");
    let (code, _, stderr) = call(args("-5", &["--law", "theta"]));
    assert_eq!(code, 2, "{stderr}");
}

/// Run `closed-pair` with a law (flag and value), 24 teeth of module 1.5,
/// into `out`; it must pass; its JSON summary.
fn closed_pair_summary(law: [&str; 2], out: &std::path::Path) -> serde_json::Value {
    let (code, stdout, stderr) = run(&[
        "closed-pair",
        law[0],
        law[1],
        "--teeth",
        "24",
        "--module",
        "1.5",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    serde_json::from_str(&stdout).unwrap()
}

#[test]
fn closed_pair_two_lobe_example_and_its_rejections() {
    let dir = design_dir();
    let out = dir.path().join("two-lobe");
    let summary = closed_pair_summary(["--law", "phi - 0.08*sin(2*phi)"], &out);
    let a = summary["center_distance_mm"].as_f64().unwrap();
    assert!((a - 35.8809).abs() < 1e-3, "{a}");
    assert!(summary["transmission_error_deg"][0].as_f64().unwrap() < 1e-5);
    for file in [
        "drive.dxf",
        "driven.dxf",
        "pair.dxf",
        "report.json",
        "step/drive.step",
        "stl/driven.stl",
    ] {
        assert!(out.join(file).exists(), "{file}");
    }
    // The written drive DXF meshes with the driven under mesh-check too.
    let (code, stdout, _) = run(&[
        "mesh-check",
        out.join("drive.dxf").to_str().unwrap(),
        out.join("driven.dxf").to_str().unwrap(),
        "--center-distance",
        &format!("{a}"),
        "--law",
        "phi - 0.08*sin(2*phi)",
        "--theta-range",
        "0:360",
        "--module",
        "1.5",
        "--steps",
        "400",
    ]);
    assert_eq!(code, 0, "{stdout}");
    // A law that does not close, and a broken expression: exit 2, no files.
    let other = dir.path().join("other");
    let (code, _, stderr) = run(&[
        "closed-pair",
        "--law",
        "1.1*theta",
        "--teeth",
        "24",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    // Refused as a design file's `law` is, before any gear is generated.
    assert!(
        stderr.contains("field `--law`: found \"1.1*theta\" turns the driven gear 6.911504 rad per drive turn; allowed: a law with psi(theta + 2 pi) = psi(theta) + 2 pi"),
        "{stderr}"
    );
    let (code, _, _) = run(&[
        "closed-pair",
        "--law",
        "theta +",
        "--teeth",
        "24",
        "--out",
        other.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(!other.exists());
}

#[test]
fn closed_pair_at_the_largest_tooth_count_passes_every_check() {
    // The documented maximum, 200 teeth, at a small module: every check of
    // the written files passes (the STL watertight, the rolled clearance);
    // one more tooth is refused naming the range.
    let dir = design_dir();
    let out = dir.path().join("many");
    let (code, stdout, stderr) = run(&[
        "closed-pair",
        "--law",
        "phi - 0.08*sin(2*phi)",
        "--teeth",
        "200",
        "--module",
        "0.4",
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    assert_eq!(summary["failures"], serde_json::json!([]), "{stdout}");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let checks = report["checks"].as_array().unwrap();
    assert!(checks.len() >= 15, "{report}");
    assert!(checks.iter().all(|c| c["pass"] == true), "{report}");
    for id in [
        "stl-watertight-drive",
        "stl-watertight-driven",
        "mesh-clearance",
    ] {
        assert!(checks.iter().any(|c| c["id"] == id), "{id}");
    }
    let (code, _, stderr) = run(&[
        "closed-pair",
        "--law",
        "phi - 0.08*sin(2*phi)",
        "--teeth",
        "201",
        "--out",
        dir.path().join("too-many").to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(
        stderr.contains("--teeth") && stderr.contains("[6, 200]"),
        "{stderr}"
    );
}

#[test]
fn closed_pair_from_a_table_over_one_turn() {
    let dir = design_dir();
    // The two-lobe law sampled every 2 deg (181 lines, the last closing the turn).
    let table = dir.path().join("two-lobe.csv");
    let mut text = String::from("# theta_deg, psi_deg: psi = phi - 0.08 sin 2 phi\n");
    for k in 0..=180 {
        let t = 2.0 * k as f64;
        let psi = t.to_radians() - 0.08 * (2.0 * t.to_radians()).sin();
        text.push_str(&format!("{t}, {:.12}\n", psi.to_degrees()));
    }
    std::fs::write(&table, text).unwrap();
    let out = dir.path().join("from-table");
    let summary = closed_pair_summary(["--law-table", table.to_str().unwrap()], &out);
    // The periodic spline reproduces the expression's pitch curves: the
    // same solved centre distance as the expression gives (35.880912 mm).
    let a = summary["center_distance_mm"].as_f64().unwrap();
    assert!((a - 35.880912).abs() < 2e-6, "{a}");
    assert!(summary["transmission_error_deg"][0].as_f64().unwrap() < 1e-5);
    // A table that stops short of a full turn: exit 2, the file named, no output.
    let short = dir.path().join("short.csv");
    std::fs::write(&short, "0, 0\n90, 85\n180, 180\n270, 275\n350, 350\n").unwrap();
    assert_table_refused(
        &short,
        &dir.path().join("short-out"),
        &["short.csv", "one turn"],
    );
}

/// `closed-pair --law-table table --teeth 24 --out out` exits 2 with every
/// one of `expect` in its message and writes nothing.
fn assert_table_refused(table: &std::path::Path, out: &std::path::Path, expect: &[&str]) {
    let (code, _, stderr) = run(&[
        "closed-pair",
        "--law-table",
        table.to_str().unwrap(),
        "--teeth",
        "24",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{stderr}");
    assert!(expect.iter().all(|e| stderr.contains(e)), "{stderr}");
    assert!(!out.exists());
}

#[test]
fn closed_pair_backlash_is_bounded_by_the_module() {
    // At m 0.1 a backlash of 0.05 mm is half a module: the thinned teeth's
    // tip corners would set the clearance at psi (0.0233 mm, not jn/2 =
    // 0.025), so it is refused naming the bound; at the bound (0.3 m) every
    // check passes with the clearance at jn/2.
    let dir = design_dir();
    let args = |out: &std::path::Path, extra: &[&'static str]| {
        let mut v = vec![
            "closed-pair".to_string(),
            "--law".into(),
            "phi - 0.08*sin(2*phi)".into(),
            "--teeth".into(),
            "60".into(),
            "--module".into(),
            "0.1".into(),
            "--bore".into(),
            "2".into(),
            "--keyway".into(),
            "0.5:0.2".into(),
            "--out".into(),
            out.display().to_string(),
        ];
        v.extend(extra.iter().map(|s| s.to_string()));
        v
    };
    let call = |v: Vec<String>| run(&v.iter().map(String::as_str).collect::<Vec<_>>());
    let refused = dir.path().join("refused");
    let (code, _, stderr) = call(args(&refused, &["--backlash", "0.05"]));
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("--backlash") && stderr.contains("0.3 x module"),
        "{stderr}"
    );
    assert!(!refused.exists());
    let out = dir.path().join("at-the-bound");
    let (code, stdout, stderr) = call(args(&out, &["--backlash", "0.03", "--json"]));
    assert_eq!(code, 0, "{stdout}{stderr}");
    let summary: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let clearance = summary["min_clearance_mm"].as_f64().unwrap();
    assert!((clearance - 0.015).abs() < 1e-5, "{clearance}");
}

#[test]
fn a_dense_law_table_is_fitted_and_a_scattered_one_refused() {
    let dir = design_dir();
    let write = |name: &str, rows: usize, decimals: usize| {
        let path = dir.path().join(name);
        let mut text = String::with_capacity(rows * 24);
        for k in 0..rows {
            let t = std::f64::consts::TAU * k as f64 / (rows - 1) as f64;
            let psi = t - 0.08 * (2.0 * t).sin();
            text.push_str(&format!(
                "{:.d$}, {:.d$}\n",
                t.to_degrees(),
                psi.to_degrees(),
                d = decimals
            ));
        }
        std::fs::write(&path, text).unwrap();
        path
    };
    // A million rows at 1e-6 deg: a spline through every row turns the
    // rounding into curvature (the pitch curve read as concave); the
    // least-squares fit on 720 knots gives the expression's pair.
    let dense = write("dense.csv", 1_000_001, 6);
    let out = dir.path().join("dense-out");
    let summary = closed_pair_summary(["--law-table", dense.to_str().unwrap()], &out);
    let a = summary["center_distance_mm"].as_f64().unwrap();
    assert!((a - 35.880912).abs() < 2e-6, "{a}");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let fit = &report["law_table_fit"];
    assert_eq!(fit["knots"], 720, "{fit}");
    assert!(fit["max_deviation_deg"].as_f64().unwrap() < 1e-6, "{fit}");
    // Rows at 1e-4 deg scatter 6e-5 deg about any smooth law: refused with
    // the limit named, nothing written.
    let rough = write("rough.csv", 3001, 4);
    assert_table_refused(
        &rough,
        &dir.path().join("rough-out"),
        &["rough.csv", "1e-5 deg"],
    );
}

#[test]
fn a_design_file_builds_closed_pairs_from_an_expression_and_a_table() {
    let dir = design_dir();
    let out = dir.path().join("closed");
    let design = root().join("templates/closed-two-lobe.toml");
    let (code, stdout, stderr) = build_into(&design, &out);
    assert_eq!(code, 0, "{stdout}{stderr}");
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("report.json")).unwrap()).unwrap();
    let pairs = report["closed_pairs"].as_array().unwrap();
    assert_eq!(pairs.len(), 2);
    let a: Vec<f64> = pairs
        .iter()
        .map(|p| p["center_distance_mm"].as_f64().unwrap())
        .collect();
    // The table (every 2 deg) gives the expression's centre distance.
    assert!((a[0] - a[1]).abs() < 1e-5, "{a:?}");
    for p in pairs {
        let mesh = &p["mesh"];
        assert!(mesh["te_forward_deg"].as_f64().unwrap() < 1e-5, "{mesh}");
        assert!(mesh["te_back_deg"].as_f64().unwrap() < 1e-5, "{mesh}");
        assert_eq!(mesh["crossings"], 0);
    }
    let checks = report["checks"].as_array().unwrap();
    for id in [
        "closed-two-lobe-mesh-te-drive-side",
        "closed-two-lobe-table-mesh-clearance",
        "closed-two-lobe-pitch-length-driven",
        "step-closed-two-lobe-drive",
    ] {
        let c = checks
            .iter()
            .find(|c| c["id"] == id)
            .unwrap_or_else(|| panic!("no check {id}"));
        assert_eq!(c["pass"], true, "{c}");
    }
    let manifest: serde_json::Value =
        serde_json::from_slice(&std::fs::read(out.join("manifest.json")).unwrap()).unwrap();
    let parts = manifest["parts"].as_array().unwrap();
    assert_eq!(parts.len(), 6, "two gears and an assembly per pair");
    for part in parts {
        for file in part["files"].as_object().unwrap().values() {
            assert!(out.join(file.as_str().unwrap()).is_file(), "{file}");
        }
    }
    // Each gear's DXF carries its closed pitch curve.
    let dxf = std::fs::read_to_string(out.join("dxf/closed-two-lobe-drive.dxf")).unwrap();
    assert!(dxf.contains("PITCH"));
}

#[test]
fn negative_values_are_values_not_options() {
    // A negative number after an option reaches its range check, and a law
    // may start with a minus sign.
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("spur");
    let out_str = out.to_str().unwrap();
    let (code, _, err) = run(&[
        "gear",
        "spur",
        "--module",
        "1.5",
        "--teeth",
        "30",
        "--face-width",
        "10",
        "--profile-shift",
        "-0.2",
        "--out",
        out_str,
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = run(&[
        "gear",
        "spur",
        "--module",
        "-1.5",
        "--teeth",
        "30",
        "--face-width",
        "10",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("found -1.5; allowed: a number in [0.05, 50] mm"),
        "{err}"
    );
    let (code, _, err) = run(&["closed-pair", "--law", "-theta", "--teeth", "24"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("\"-theta\" turns the driven gear"), "{err}");
}
