//! The `planetary` object of report.json: the chosen set and every
//! candidate the search examined, with the rules each breaks.

use crate::design::PlanetaryDesign;
use crate::gears::planetary::Candidate;
use crate::pipeline::analysis::planetary::PlanetaryAnalysis;
use serde_json::{json, Value};

fn candidate_json(c: &Candidate) -> Value {
    json!({
        "teeth": {"sun": c.teeth[0], "planet": c.teeth[1], "ring": c.teeth[2]},
        "planets": c.planets,
        "ratio": c.ratio,
        "profile_shift": {"sun": c.shifts[0], "planet": c.shifts[1], "ring": c.shifts[2]},
        "centre_distance_mm": c.centre_distance,
        "pitch_diameter_mm": c.pitch_diameters,
        "base_diameter_mm": c.base_diameters,
        "tip_diameter_mm": c.tip_diameters,
        "root_diameter_mm": c.root_diameters,
        "contact_ratio": {"sun_planet": c.contact_ratios[0], "planet_ring": c.contact_ratios[1]},
        "neighbour_clearance_mm": c.neighbour_clearance,
        "trochoid_margin_rad": c.trochoid_margin,
        "feasible": c.feasible(),
        "violations": c.violations.iter().map(|v| v.to_string()).collect::<Vec<_>>(),
    })
}

/// The planetary object.
pub fn planetary_json(p: &PlanetaryDesign, a: &PlanetaryAnalysis) -> Value {
    let s = &p.spec;
    json!({
        "target_ratio": s.target_ratio,
        "module_mm": s.module,
        "pressure_angle_deg": s.pressure_angle.to_degrees(),
        "forced": a.forced,
        "rule": "smallest ratio error, then no profile shift, then the smallest ring, then the most planets",
        "diameter_order": "[sun, planet, ring]; ring tip = inner, ring root = outer",
        "chosen": candidate_json(a.chosen()),
        "candidates_examined": a.candidates.len(),
        "candidates_feasible": a.candidates.iter().filter(|c| c.feasible()).count(),
        "candidates": a.candidates.iter().map(candidate_json).collect::<Vec<_>>(),
    })
}
