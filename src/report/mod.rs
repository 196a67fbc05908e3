//! Reports: report.json (the machine contract), report.md and SVG plots,
//! and manifest.json listing every written file.

pub mod check;
pub mod clearance_plots;
pub mod datasheet;
pub mod json;
pub mod junit;
pub mod markdown;
pub mod planetary_json;
pub mod plots;
pub mod suspension_json;
pub mod suspension_plots;
pub mod suspension_thesis;
pub mod svg;
pub mod thesis;

use serde::Serialize;
use std::collections::BTreeMap;

/// A part listed in manifest.json.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Part {
    /// Identifier, e.g. `front-2ws-drive`.
    pub id: String,
    /// What it is, e.g. `noncircular-drive-gear`.
    pub kind: &'static str,
    /// Files by format (`dxf`, `step`, `stl`), relative to the output dir.
    pub files: BTreeMap<&'static str, String>,
    /// Key figures.
    pub properties: serde_json::Value,
}

/// manifest.json.
pub fn manifest(
    design_name: &str,
    design_file: &str,
    parts: &[Part],
    reports: &BTreeMap<String, String>,
) -> serde_json::Value {
    serde_json::json!({
        "tool": "ackerforge",
        "version": env!("CARGO_PKG_VERSION"),
        "design": {"name": design_name, "file": design_file},
        "parts": parts,
        "reports": reports,
    })
}

/// Pretty JSON text with a final newline.
pub fn to_text(value: &serde_json::Value) -> String {
    let mut text =
        serde_json::to_string_pretty(value).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    text.push('\n');
    text
}
