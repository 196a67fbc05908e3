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
