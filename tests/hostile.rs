//! Hostile input: expressions that would recurse without bound, files that
//! never end, references that escape the design's directory, output paths
//! that are inputs, killed builds, and mutations of every template. Each
//! must be a clear refusal (exit 2, the file and field named, nothing
//! echoed, the output directory unchanged) or a documented success.

mod common;

use common::*;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Run the binary in `dir` with `args`, killed after `limit`; the exit
/// code (-1 when killed by a signal), stdout and stderr.
fn run_bounded(dir: &Path, args: &[&str], limit: Duration) -> (i32, String, String) {
    let logs = tempfile::tempdir().unwrap();
    let (out_path, err_path) = (logs.path().join("out"), logs.path().join("err"));
    let mut child = Command::new(binary())
        .args(args)
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).unwrap())
        .stderr(std::fs::File::create(&err_path).unwrap())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > limit {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("{args:?} still running after {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    let read = |p: &Path| String::from_utf8_lossy(&std::fs::read(p).unwrap()).into_owned();
    (
        status.code().unwrap_or(-1),
        read(&out_path),
        read(&err_path),
    )
}

const LIMIT: Duration = Duration::from_secs(60);

/// Expressions that a recursive parser or evaluator cannot survive.
fn deep_expressions() -> Vec<(&'static str, String)> {
    vec![
        (
            "3000 nested parentheses",
            format!("{}phi{}", "(".repeat(3000), ")".repeat(3000)),
        ),
        (
            "10 000 `+0*phi` terms",
            format!("phi{}", "+0*phi".repeat(10_000)),
        ),
        (
            "10 000 unary minus signs",
            format!("{}phi", "-".repeat(10_000)),
        ),
        (
            "1000 terms (under the length limit)",
            format!("phi{}", "+0".repeat(1000)),
        ),
        (
            "70 nested parentheses",
            format!("{}phi{}", "(".repeat(70), ")".repeat(70)),
        ),
        ("70 unary minus signs", format!("{}phi", "-".repeat(70))),
        ("a power tower", format!("phi{}", "^1".repeat(100))),
        (
            "nested calls",
            format!("{}phi{}", "sin(".repeat(100), ")".repeat(100)),
        ),
    ]
}

fn assert_refused(what: &str, (code, stdout, stderr): (i32, String, String), field: &str) {
    assert_eq!(code, 2, "{what}: exit {code}\n{stdout}\n{stderr}");
    assert!(
        stderr.contains(field),
        "{what}: field {field} not named: {stderr}"
    );
    assert!(
        stderr.len() < 1000,
        "{what}: {} bytes of stderr",
        stderr.len()
    );
    assert!(!stderr.contains("overflow"), "{what}: {stderr}");
}

#[test]
fn deep_and_long_expressions_are_refused_with_a_located_error() {
    let dir = tempfile::tempdir().unwrap();
    let closed = std::fs::read_to_string(root().join("templates/closed-two-lobe.toml")).unwrap();
    let thesis = std::fs::read_to_string(template()).unwrap();
    for (what, e) in deep_expressions() {
        let out = dir.path().join("out");
        let r = run_bounded(
            dir.path(),
            &[
                "closed-pair",
                &format!("--law={e}"),
                "--teeth",
                "20",
                "--out",
                "out",
            ],
            LIMIT,
        );
        assert_refused(what, r, "--law");
        assert!(!out.exists(), "{what}: closed-pair wrote {}", out.display());
        let r = run_bounded(
            dir.path(),
            &[
                "mesh-check",
                "a.dxf",
                "b.dxf",
                "--center-distance",
                "50",
                &format!("--law={e}"),
            ],
            LIMIT,
        );
        assert_refused(what, r, "--law");
        let design = dir.path().join("closed.toml");
        let text = closed.replacen("\"phi - 0.08*sin(2*phi)\"", &format!("{e:?}"), 1);
        std::fs::write(&design, text).unwrap();
        let r = run_bounded(dir.path(), &["check", "closed.toml"], LIMIT);
        assert_refused(what, r, "gears.closed[0].law");
        let e_t = e.replace("phi", "t");
        let text = thesis.replacen("\"-400 - 250*cos(t)\"", &format!("{e_t:?}"), 1);
        let r = design_from(&text);
        let message = r.expect_err(what).to_string();
        assert!(
            message.contains("suspension.excitation.road_mm"),
            "{what}: {message}"
        );
        assert!(message.len() < 1000, "{what}: {message}");
    }
}

#[test]
fn a_law_not_finite_over_its_range_is_bad_input() {
    let dir = tempfile::tempdir().unwrap();
    for law in ["phi/0", "sqrt(phi)", "ln(phi - 1)"] {
        let r = run_bounded(
            dir.path(),
            &["closed-pair", "--law", law, "--teeth", "20", "--out", "out"],
            LIMIT,
        );
        assert_refused(law, r.clone(), "--law");
        assert!(r.2.contains("not finite"), "{law}: {}", r.2);
        assert!(!r.2.contains("pointed"), "{law}: {}", r.2);
        let r = run_bounded(
            dir.path(),
            &[
                "mesh-check",
                "a.dxf",
                "b.dxf",
                "--center-distance",
                "50",
                "--law",
                law,
            ],
            LIMIT,
        );
        assert_refused(law, r.clone(), "--law");
        assert!(r.2.contains("not finite"), "{law}: {}", r.2);
    }
    let thesis = std::fs::read_to_string(template()).unwrap();
    let text = thesis.replacen("\"-400 - 250*cos(t)\"", "\"1/0\"", 1);
    let message = design_from(&text).expect_err("1/0").to_string();
    assert!(
        message.contains("suspension.excitation.road_mm"),
        "{message}"
    );
    assert!(message.contains("not finite"), "{message}");
}

/// Every file argument of every command, pointed at `path`: each run must
/// end within the time bound with exit 2 and the limit or file type named.
fn every_read_of(dir: &Path, path: &str, expect: &str) {
    let design = dir.join("d.toml");
    std::fs::copy(template(), &design).unwrap();
    std::fs::copy(
        root().join("templates/concept-equal-arms.toml"),
        dir.join("concept-equal-arms.toml"),
    )
    .unwrap();
    let d = design.to_str().unwrap();
    let runs: Vec<Vec<&str>> = vec![
        vec!["check", path],
        vec!["build", path, "--out", "out"],
        vec!["check", d, "--spec", path],
        vec![
            "closed-pair",
            "--law-table",
            path,
            "--teeth",
            "20",
            "--out",
            "out",
        ],
        vec![
            "mesh-check",
            path,
            path,
            "--center-distance",
            "50",
            "--law",
            "phi",
        ],
        vec![
            "mesh-check",
            "a.dxf",
            "b.dxf",
            "--center-distance",
            "50",
            "--law-table",
            path,
        ],
    ];
    for args in runs {
        let (code, stdout, stderr) = run_bounded(dir, &args, LIMIT);
        assert_eq!(code, 2, "{args:?}: exit {code}\n{stdout}\n{stderr}");
        assert!(stderr.contains(expect), "{args:?}: {stderr}");
        assert!(stderr.len() < 1000, "{args:?}: {stderr}");
        assert!(!dir.join("out").exists(), "{args:?} wrote out/");
    }
}

#[test]
fn devices_fifos_directories_and_oversized_files_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    every_read_of(dir.path(), "/dev/zero", "a device, not a regular file");
    every_read_of(dir.path(), "/dev/urandom", "a device, not a regular file");
    every_read_of(dir.path(), "/tmp", "a directory, not a regular file");
    let fifo = dir.path().join("fifo");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    every_read_of(dir.path(), "fifo", "a FIFO, not a regular file");
    std::os::unix::fs::symlink("/dev/zero", dir.path().join("link")).unwrap();
    every_read_of(dir.path(), "link", "a device, not a regular file");
    let big = std::fs::File::create(dir.path().join("big")).unwrap();
    big.set_len(65 * 1024 * 1024).unwrap();
    every_read_of(dir.path(), "big", "MiB limit for a");
}

#[test]
fn references_inside_a_design_are_read_within_bounds() {
    let d = design_dir();
    let text = std::fs::read_to_string(template()).unwrap();
    let fifo = d.path().join("fifo.toml");
    assert!(Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap()
        .success());
    let design = d.path().join("d.toml");
    std::fs::write(
        &design,
        text.replacen("\"concept-equal-arms.toml\"", "\"fifo.toml\"", 1),
    )
    .unwrap();
    let (code, _, stderr) = run_bounded(d.path(), &["check", "d.toml"], LIMIT);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("suspension.baseline") && stderr.contains("a FIFO"),
        "{stderr}"
    );
}

/// A design directory holding the thesis template as d.toml, its baseline,
/// and a secret file one level up.
fn confined_case(edit: &dyn Fn(&str) -> String) -> (tempfile::TempDir, std::path::PathBuf) {
    let top = tempfile::tempdir().unwrap();
    std::fs::write(top.path().join("secret.toml"), "SECRET-CONTENT = 1\n").unwrap();
    let d = top.path().join("design");
    std::fs::create_dir(&d).unwrap();
    std::fs::copy(
        root().join("templates/concept-equal-arms.toml"),
        d.join("concept-equal-arms.toml"),
    )
    .unwrap();
    let text = std::fs::read_to_string(template()).unwrap();
    std::fs::write(d.join("d.toml"), edit(&text)).unwrap();
    (top, d)
}

#[test]
fn references_outside_the_design_directory_are_refused_unless_allowed() {
    let baseline =
        |to: &'static str| move |t: &str| t.replacen("\"concept-equal-arms.toml\"", to, 1);
    for (to, rule) in [
        ("\"/etc/passwd\"", "an absolute path"),
        (
            "\"../secret.toml\"",
            "leaves the design file's directory tree",
        ),
        (
            "\"./../design/../secret.toml\"",
            "leaves the design file's directory tree",
        ),
    ] {
        let (_top, d) = confined_case(&baseline(to));
        let (code, stdout, stderr) = run_bounded(&d, &["check", "d.toml"], LIMIT);
        assert_eq!(code, 2, "{to}: {stdout}{stderr}");
        assert!(
            stderr.contains("suspension.baseline") && stderr.contains(rule),
            "{to}: {stderr}"
        );
        assert!(stderr.contains("--allow-outside-refs"), "{to}: {stderr}");
        assert!(
            !stderr.contains("root:") && !stderr.contains("SECRET"),
            "{to}: {stderr}"
        );
        let (code, _, stderr) = run_bounded(&d, &["build", "d.toml", "--out", "out"], LIMIT);
        assert_eq!(code, 2, "{to}: {stderr}");
        assert!(!d.join("out").exists());
    }
    let (_top, d) = confined_case(&baseline("\"../secret.toml\""));
    let (code, _, stderr) = run_bounded(&d, &["check", "d.toml", "--allow-outside-refs"], LIMIT);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("secret.toml"), "{stderr}");
    assert!(!stderr.contains("leaves the design"), "{stderr}");
    std::os::unix::fs::symlink(_top.path().join("secret.toml"), d.join("link.toml")).unwrap();
    let (_t2, d2) = confined_case(&baseline("\"link.toml\""));
    std::os::unix::fs::symlink(_t2.path().join("secret.toml"), d2.join("link.toml")).unwrap();
    let (code, _, stderr) = run_bounded(&d2, &["check", "d.toml"], LIMIT);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("leaves the design"), "{stderr}");
}

#[test]
fn a_closed_law_table_outside_is_refused_and_table_lines_are_not_echoed() {
    let dir = tempfile::tempdir().unwrap();
    let closed = std::fs::read_to_string(root().join("templates/closed-two-lobe.toml")).unwrap();
    let d = dir.path().join("c.toml");
    std::fs::write(
        &d,
        closed.replacen("\"two-lobe.csv\"", "\"/etc/passwd\"", 1),
    )
    .unwrap();
    let (code, _, stderr) = run_bounded(dir.path(), &["check", "c.toml"], LIMIT);
    assert_eq!(code, 2, "{stderr}");
    assert!(
        stderr.contains("gears.closed[1].law_table") && stderr.contains("absolute"),
        "{stderr}"
    );
    let secret = format!("{}\n", "x".repeat(500));
    std::fs::write(dir.path().join("t.csv"), &secret).unwrap();
    let (code, _, stderr) = run_bounded(
        dir.path(),
        &[
            "closed-pair",
            "--law-table",
            "t.csv",
            "--teeth",
            "20",
            "--out",
            "out",
        ],
        LIMIT,
    );
    assert_eq!(code, 2, "{stderr}");
    assert!(!stderr.contains(&"x".repeat(41)), "{stderr}");
}

#[test]
fn a_huge_unknown_key_or_value_is_not_echoed() {
    let key = "k".repeat(10_000_000);
    let text = std::fs::read_to_string(template()).unwrap().replacen(
        "[vehicle]",
        &format!("[vehicle]\n{key} = 1\n#"),
        1,
    );
    let m = design_from(&text).expect_err("unknown key").to_string();
    assert!(
        m.len() < 2000 && m.contains("vehicle"),
        "{} bytes: {}",
        m.len(),
        &m[..200]
    );
    let value = "v".repeat(1_000_000);
    let text = std::fs::read_to_string(template()).unwrap().replacen(
        "name = \"",
        &format!("name = \"{value}"),
        1,
    );
    let m = design_from(&text).expect_err("long name").to_string();
    assert!(m.len() < 2000, "{} bytes", m.len());
    let text = std::fs::read_to_string(template()).unwrap().replacen(
        "track_mm = ",
        &format!("track_mm = \"{value}\" #"),
        1,
    );
    let m = design_from(&text)
        .expect_err("string for a number")
        .to_string();
    assert!(m.len() < 2000, "{} bytes", m.len());
}

#[test]
fn an_output_path_that_is_an_input_root_home_or_a_file_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let design = dir.path().join("d.toml");
    std::fs::copy(root().join("templates/closed-two-lobe.toml"), &design).unwrap();
    std::fs::copy(
        root().join("templates/two-lobe.csv"),
        dir.path().join("two-lobe.csv"),
    )
    .unwrap();
    let before = std::fs::read(&design).unwrap();
    for args in [
        vec!["check", "d.toml", "--report", "d.toml"],
        vec!["check", "d.toml", "--junit", "./d.toml"],
        vec!["build", "d.toml", "--out", "/"],
        vec!["build", "d.toml", "--out", "d.toml"],
        vec![
            "closed-pair",
            "--law",
            "phi",
            "--teeth",
            "20",
            "--out",
            "d.toml",
        ],
    ] {
        let (code, _, stderr) = run_bounded(dir.path(), &args, LIMIT);
        assert_eq!(code, 2, "{args:?}: {stderr}");
        assert!(
            stderr.contains("--report") || stderr.contains("--junit") || stderr.contains("--out"),
            "{stderr}"
        );
        assert_eq!(
            std::fs::read(&design).unwrap(),
            before,
            "{args:?} changed the design"
        );
    }
    let home = std::env::var("HOME").unwrap();
    let (code, _, stderr) = run_bounded(dir.path(), &["build", "d.toml", "--out", &home], LIMIT);
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("the home directory"), "{stderr}");
}
