//! `ackerforge closed-pair`: one closed non-circular pair from a law.

use crate::error::Error;
use std::path::{Path, PathBuf};

/// The options of `closed-pair`.
#[derive(clap::Args)]
pub struct Args {
    /// The law psi(theta), radians, with psi(theta + 2 pi) = psi(theta)
    /// + 2 pi, e.g. "phi - 0.08*sin(2*phi)".
    #[arg(
        long,
        conflicts_with = "law_table",
        required_unless_present = "law_table"
    )]
    pub law: Option<String>,
    /// The law as a CSV file of `theta_deg, psi_deg` lines over exactly
    /// one turn (the last line 360 deg after the first in both), psi -
    /// theta interpolated by a periodic cubic spline.
    #[arg(long)]
    pub law_table: Option<PathBuf>,
    /// Teeth on each gear.
    #[arg(long)]
    pub teeth: usize,
    /// Module, mm.
    #[arg(long, default_value_t = 1.5)]
    pub module: f64,
    /// Normal backlash of the pair, mm.
    #[arg(long, default_value_t = 0.05)]
    pub backlash: f64,
    /// Bore diameter, mm.
    #[arg(long, default_value_t = 8.0)]
    pub bore: f64,
    /// Keyway width and depth, mm ("W:D").
    #[arg(long, default_value = "3:1.4")]
    pub keyway: String,
    /// Arc-fit tolerance of the outlines, mm.
    #[arg(long, default_value_t = 2e-6)]
    pub tolerance: f64,
    /// Largest transmission error allowed, deg.
    #[arg(long, default_value_t = 1e-4)]
    pub max_te_deg: f64,
    /// Output directory [default: outputs/closed-pair].
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print the summary as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Run `closed-pair`: true when every check passed.
pub fn run(args: Args) -> Result<bool, Error> {
    let Args {
        law,
        law_table,
        teeth,
        module,
        backlash,
        bore,
        keyway,
        tolerance,
        max_te_deg,
        out,
        json,
    } = args;
    let bad =
        |field: &str, v: String, allowed: &str| Error::input(field, (0, 0), field, v, allowed);
    let (kw, kd) = keyway
        .split_once(':')
        .and_then(|(w, d)| Some((w.trim().parse::<f64>().ok()?, d.trim().parse::<f64>().ok()?)))
        .ok_or_else(|| bad("--keyway", keyway.clone(), "\"W:D\" in mm"))?;
    for (field, v, lo, hi) in [
        ("--module", module, 0.0, 50.0),
        ("--backlash", backlash, -1e-12, 2.0),
        ("--bore", bore, 0.0, 5000.0),
        ("--tolerance", tolerance, 1e-9, 0.01),
        ("--max-te-deg", max_te_deg, 0.0, 1.0),
        ("--keyway", kw, 0.0, bore),
        ("--keyway", kd, 0.0, 500.0),
    ] {
        if !(v.is_finite() && v > lo && v <= hi) {
            return Err(bad(
                field,
                v.to_string(),
                &format!("a number in ({lo}, {hi}]"),
            ));
        }
    }
    let mut p = crate::gears::noncircular::PairSpec::with_defaults(0.0, module);
    (
        p.normal_backlash,
        p.bore_diameter,
        p.keyway_width,
        p.keyway_depth,
        p.outline_tolerance,
        p.max_transmission_error_deg,
    ) = (backlash.max(0.0), bore, kw, kd, tolerance, max_te_deg);
    let law_given = law.is_some();
    let source = match (law, law_table) {
        (Some(text), _) => crate::pipeline::closed_pair::ClosedLaw::Expression(text),
        (None, Some(path)) => crate::pipeline::closed_pair::ClosedLaw::Table(path),
        (None, None) => {
            return Err(bad(
                "--law",
                String::new(),
                "--law EXPR or --law-table FILE",
            ))
        }
    };
    if !(6..=1000).contains(&teeth) {
        return Err(bad(
            "--teeth",
            teeth.to_string(),
            "a whole number in [6, 1000]",
        ));
    }
    let field = if law_given { "--law" } else { "--law-table" };
    let built = crate::pipeline::closed_pair::build(
        &source,
        teeth,
        &p,
        crate::pipeline::closed_pair::Naming::ALONE,
        &|found, allowed| Error::input(field, (0, 0), field, found, allowed),
    )?;
    let dir = out.unwrap_or_else(|| Path::new("outputs").join("closed-pair"));
    let mut files = built.files;
    let mut report = built.report.clone();
    if let serde_json::Value::Object(map) = &mut report {
        map.insert("tool".into(), "ackerforge".into());
        map.insert("version".into(), env!("CARGO_PKG_VERSION").into());
        map.insert("checks".into(), serde_json::json!(built.checks));
    }
    files.add(
        "report.json",
        crate::export::json::to_text(&report).into_bytes(),
    );
    files.commit(&dir)?;
    let v = &built.verification;
    let failures: Vec<String> = built
        .checks
        .iter()
        .filter(|c| !c.pass)
        .map(|c| {
            format!(
                "{}: {} = {} (limit {} {})",
                c.id, c.description, c.value, c.relation, c.limit
            )
        })
        .collect();
    let summary = serde_json::json!({
        "center_distance_mm": built.pair.center_distance, "teeth": teeth, "module_mm": module,
        "transmission_error_deg": [v.te_forward_deg, v.te_back_deg], "free_play_deg": [v.free_play_deg.0, v.free_play_deg.1],
        "contact_ratio_min": v.contact_ratio.0, "crossings": v.crossings, "min_clearance_mm": v.min_clearance.0, "dxf_max_deviation_mm": built.dxf_deviation,
        "failures": failures, "output_dir": dir.display().to_string(),
    });
    if json {
        println!("{}", crate::export::json::to_text(&summary).trim_end());
    } else {
        println!(
            "closed pair: a = {:.6} mm, {teeth} + {teeth} teeth, m = {module}; transmission error {:.2e} / {:.2e} deg; free play {:.4}..{:.4} deg; clearance at psi >= {:.6} mm; contact ratio >= {:.3}; written to {}",
            built.pair.center_distance, v.te_forward_deg, v.te_back_deg, v.free_play_deg.0, v.free_play_deg.1, v.min_clearance.0, v.contact_ratio.0, dir.display()
        );
        for f in &failures {
            println!("FAIL  {f}");
        }
    }
    Ok(failures.is_empty())
}
