//! Helpers shared by the integration tests.
#![allow(dead_code)]

use ackerforge::design::Design;
use ackerforge::pipeline::{run, Outcome};
use std::path::{Path, PathBuf};

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The thesis template's path.
pub fn template() -> PathBuf {
    root().join("templates/terrain-vehicle.toml")
}

/// The template's text with `from` replaced by `to` (must occur).
pub fn template_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(template()).unwrap();
    assert!(text.contains(from), "template lacks {from:?}");
    text.replacen(from, to, 1)
}

/// Load a design from text.
pub fn design_from(text: &str) -> Result<Design, ackerforge::error::Error> {
    let file = root().join("templates/test.toml");
    Design::from_bytes(&file.display().to_string(), text.as_bytes())
}

/// Assemble the thesis template.
pub fn thesis_build() -> (Design, Outcome) {
    let design = Design::load(&template()).unwrap();
    let build = run(&design).unwrap();
    (design, build)
}

/// The binary under test.
pub fn binary() -> &'static Path {
    Path::new(env!("CARGO_BIN_EXE_ackerforge"))
}

/// A temporary directory holding the files the thesis template names
/// relative to itself (its suspension baseline), for edited copies of it.
pub fn design_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    let name = "concept-equal-arms.toml";
    std::fs::copy(root().join("templates").join(name), dir.path().join(name)).unwrap();
    dir
}

/// Run the binary in `dir` with `args`, killed after `limit` (a failure
/// naming `what`); the exit code (-1 when killed by a signal), stdout and
/// stderr. The output is caught in files outside `dir`, so `dir` holds only
/// what the run itself writes.
pub fn run_bounded_as(
    dir: &Path,
    args: &[&str],
    limit: std::time::Duration,
    what: &str,
) -> (i32, String, String) {
    use std::process::{Command, Stdio};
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
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > limit {
            child.kill().unwrap();
            child.wait().unwrap();
            panic!("{what}: still running after {limit:?}");
        }
        std::thread::sleep(std::time::Duration::from_millis(1));
    };
    let read = |p: &Path| String::from_utf8_lossy(&std::fs::read(p).unwrap()).into_owned();
    (
        status.code().unwrap_or(-1),
        read(&out_path),
        read(&err_path),
    )
}

/// [`run_bounded_as`], a failure naming the arguments.
pub fn run_bounded(dir: &Path, args: &[&str], limit: std::time::Duration) -> (i32, String, String) {
    run_bounded_as(dir, args, limit, &format!("{args:?}"))
}
