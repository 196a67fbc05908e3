//! The results of `check`: the clearance section (also in report.json),
//! the JSON of every check, and the printed table.

use crate::design::Design;
use crate::pipeline::analysis::clearance::ClearanceAnalysis;
use crate::pipeline::Outcome;
use serde_json::{json, Value};
use std::fmt::Write;

/// How every clearance figure is obtained, for the report.
pub const METHOD: &str = "branch and bound over wheel travel x steer: parry3d distance (GJK/EPA) of the two part groups at each cell centre, minus the bound per_mm*half_height + per_rad*half_steer on how fast the groups' distance changes (each part's hull moving in the other part's frame); cells split until the bound proves the requirement or falls below the tolerance";

/// The `clearance` section of report.json and of `check --report`.
pub fn clearance_json(ca: &ClearanceAnalysis) -> Value {
    json!({
        "frame": "ISO 8855 of the suspension solids: x forward, y left, z up from the wheel centre at rest, mm",
        "method": METHOD,
        "travel_mm": ca.travel,
        "steer_deg": [ca.steer[0].to_degrees(), ca.steer[1].to_degrees()],
        "steer_source": ca.steer_source,
        "tolerance_mm": ca.tolerance,
        "wheel_model": format!("tyre and rim as one annulus, {} convex sectors enclosing it (clearances to the wheel are under-stated by at most {:.3} mm)", crate::clearance::shapes::WHEEL_SECTORS, ca.wheel_oversize),
        "queries": ca.queries(),
        "parts": ca.parts.iter().map(|p| json!({
            "id": p.id, "group": p.group, "steered": p.steered,
            "speed_mm_per_mm": p.per_mm, "speed_mm_per_rad": p.per_rad,
        })).collect::<Vec<_>>(),
        "pairs": ca.pairs.iter().map(|p| json!({
            "id": p.spec.id,
            "category": p.spec.category,
            "required_mm": p.spec.required,
            "minimum_mm": p.minimum,
            "at": {"z_mm": p.at[0], "steer_deg": p.at[1].to_degrees()},
            "closest_parts": [p.parts.0, p.parts.1],
            "closest_points_mm": p.points.map(|(a, b)| [a, b]),
            "guaranteed_mm": p.guaranteed,
            "steered": p.steered,
            "distance_rate_mm_per_mm": p.rates[0],
            "distance_rate_mm_per_rad": p.rates[1],
            "cells_evaluated": p.evaluated,
            "cells_final": p.cells.len(),
            "queries": p.queries,
            "capped": p.capped,
            "pass": p.pass(),
            "method": if p.steered { "2D branch and bound (travel x steer)" } else { "1D branch and bound (travel; steering moves neither group)" },
        })).collect::<Vec<_>>(),
    })
}

/// Every check's result, with the clearance section: the `--json`
/// summary of `outcome` plus `spec`, `checks` and `clearance`.
pub fn results(design: &Design, outcome: &Outcome) -> Value {
    let mut out = outcome.summary(design, None);
    if let Some(map) = out.as_object_mut() {
        map.insert("design_file".into(), json!(design.source_file));
        map.insert(
            "spec".into(),
            json!(design.clearance.as_ref().map(|c| c.spec.source.clone())),
        );
        map.insert("checks_detail".into(), json!(outcome.checks));
        map.insert(
            "failed_checks".into(),
            json!(outcome
                .failed_checks()
                .iter()
                .map(|c| &c.id)
                .collect::<Vec<_>>()),
        );
        map.insert(
            "clearance".into(),
            json!(outcome.analysis.clearance.as_ref().map(clearance_json)),
        );
    }
    out
}

fn point(p: [f64; 3]) -> String {
    format!("({:.1}, {:.1}, {:.1})", p[0], p[1], p[2])
}

/// The printed table: every clearance pair, then every spec limit and
/// mesh roll.
pub fn table(outcome: &Outcome) -> String {
    let mut t = String::new();
    if let Some(ca) = &outcome.analysis.clearance {
        let _ = writeln!(
            t,
            "{:<34} {:>9} {:>8} {:>9} {:>9} {:>9}  {:<4}  closest parts and points (ISO, mm)",
            "clearance pair", "min mm", "z mm", "steer deg", "required", "bound mm", ""
        );
        for p in &ca.pairs {
            let points = p
                .points
                .map(|(a, b)| format!(" {} - {}", point(a), point(b)))
                .unwrap_or_default();
            let _ = writeln!(
                t,
                "{:<34} {:>9.3} {:>8.2} {:>9.2} {:>9.3} {:>9.3}  {:<4}  {} ~ {}{}",
                p.spec.id,
                p.minimum,
                p.at[0],
                p.at[1].to_degrees(),
                p.spec.required,
                p.guaranteed,
                if p.pass() { "pass" } else { "FAIL" },
                p.parts.0,
                p.parts.1,
                points
            );
        }
    }
    let spec_rows: Vec<_> = outcome
        .checks
        .iter()
        .filter(|c| c.id.starts_with("limits.") || c.id.starts_with("mesh."))
        .collect();
    if !spec_rows.is_empty() {
        let _ = writeln!(
            t,
            "{:<52} {:>13} {:>4} {:>11}  {:<4}",
            "limit", "value", "", "limit", ""
        );
        for c in spec_rows {
            let _ = writeln!(
                t,
                "{:<52} {:>13.6} {:>4} {:>11.6}  {:<4}  {}",
                c.id,
                c.value,
                c.relation,
                c.limit,
                if c.pass { "pass" } else { "FAIL" },
                c.unit
            );
        }
    }
    t
}
