//! The ackerforge command line: parses, calls the library, maps outcomes to
//! exit codes (0 pass, 1 a check failed, 2 bad input or I/O).

use ackerforge::build::{assemble, assemble_with};
use ackerforge::design::Design;
use ackerforge::error::Error;
use clap::{Parser, Subcommand};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Parser)]
#[command(
    name = "ackerforge",
    version,
    about = "Steering kinematics and non-circular steering gears of the thesis 4x4 terrain vehicle: design file in, checked parts and reports out."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Build everything the design asks for: report.json, report.md, SVG
    /// plots, DXF files and manifest.json. Exits 1 if a check fails (all
    /// files are still written), 2 on bad input (nothing is written).
    Build {
        /// The design file (TOML), e.g. templates/terrain-vehicle.toml.
        design: PathBuf,
        /// Output directory [default: outputs/<design name>/].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Build the suspension solids at this wheel-centre z, mm, instead
        /// of `suspension.solids.pose_mm` (must lie inside the travel).
        #[arg(long, value_name = "MM", allow_negative_numbers = true)]
        solids_pose: Option<f64>,
        /// Print a machine-readable JSON summary instead of text.
        #[arg(long)]
        json: bool,
        /// Let files the design names (law_table, baseline, stl) lie
        /// outside the design file's directory tree.
        #[arg(long)]
        allow_outside_refs: bool,
    },
    /// Run every validation (clearance over travel x steer, the spec's
    /// limits, gear meshes, the design's consistency) and print a table;
    /// no design outputs are written. Exits 0 when all pass, 1 when one
    /// fails, 2 on bad input.
    Check {
        /// The design file (TOML).
        design: PathBuf,
        /// Spec file replacing the design's `[clearance.spec]`.
        #[arg(long, value_name = "FILE")]
        spec: Option<PathBuf>,
        /// Also write the results as JUnit XML (one test case per check).
        #[arg(long, value_name = "FILE")]
        junit: Option<PathBuf>,
        /// Also write the results as JSON.
        #[arg(long, value_name = "FILE")]
        report: Option<PathBuf>,
        /// Print the results as JSON instead of the table.
        #[arg(long)]
        json: bool,
        /// Let files the design names (law_table, baseline, stl) lie
        /// outside the design file's directory tree.
        #[arg(long)]
        allow_outside_refs: bool,
    },
    /// Generate a closed non-circular pair from a transmission law with a
    /// whole number of teeth (centre distance solved), write drive.dxf,
    /// driven.dxf, pair.dxf, step/*.step, stl/*.stl and report.json, and
    /// verify by rolling the re-read outlines over a full turn. Exits 1
    /// when a check fails.
    ClosedPair {
        /// The law psi(theta), radians, with psi(theta + 2 pi) = psi(theta)
        /// + 2 pi, e.g. "phi - 0.08*sin(2*phi)".
        #[arg(
            long,
            conflicts_with = "law_table",
            required_unless_present = "law_table"
        )]
        law: Option<String>,
        /// The law as a CSV file of `theta_deg, psi_deg` lines over exactly
        /// one turn (the last line 360 deg after the first in both), psi -
        /// theta interpolated by a periodic cubic spline.
        #[arg(long)]
        law_table: Option<PathBuf>,
        /// Teeth on each gear.
        #[arg(long)]
        teeth: usize,
        /// Module, mm.
        #[arg(long, default_value_t = 1.5)]
        module: f64,
        /// Normal backlash of the pair, mm.
        #[arg(long, default_value_t = 0.05)]
        backlash: f64,
        /// Bore diameter, mm.
        #[arg(long, default_value_t = 8.0)]
        bore: f64,
        /// Keyway width and depth, mm ("W:D").
        #[arg(long, default_value = "3:1.4")]
        keyway: String,
        /// Arc-fit tolerance of the outlines, mm.
        #[arg(long, default_value_t = 2e-6)]
        tolerance: f64,
        /// Largest transmission error allowed, deg.
        #[arg(long, default_value_t = 1e-4)]
        max_te_deg: f64,
        /// Output directory [default: outputs/closed-pair].
        #[arg(long)]
        out: Option<PathBuf>,
        /// Print the summary as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Roll two gear outlines from DXF files (any tool's: the closed
    /// polyline on layer OUTLINE, else the largest closed polyline) against
    /// a transmission law. Drive centred at its origin, driven at (A, 0),
    /// both drawn at theta = 0; positive theta turns the drive
    /// counter-clockwise and the driven clockwise by psi(theta). Exits 1
    /// when the pair interferes, loses contact, or misses the law.
    MeshCheck {
        /// Drive gear DXF.
        drive: PathBuf,
        /// Driven gear DXF.
        driven: PathBuf,
        /// Centre distance A, mm.
        #[arg(long)]
        center_distance: f64,
        /// The law psi(theta) as an expression in radians, e.g.
        /// "phi - 0.08*sin(2*phi)" (theta, phi or t; sin cos tan atan exp ln sqrt; pi).
        #[arg(
            long,
            conflicts_with = "law_table",
            required_unless_present = "law_table"
        )]
        law: Option<String>,
        /// The law as a CSV file of `theta_deg, psi_deg` lines ('#' starts a
        /// comment), interpolated by a natural cubic spline.
        #[arg(long)]
        law_table: Option<PathBuf>,
        /// Drive angle range "LO:HI" in degrees [default: the table's range,
        /// or -180:180 for an expression].
        #[arg(long, allow_hyphen_values = true)]
        theta_range: Option<String>,
        /// Poses to simulate.
        #[arg(long, default_value_t = 2001)]
        steps: usize,
        /// Largest free play allowed, deg.
        #[arg(long, default_value_t = 0.5)]
        max_free_play_deg: f64,
        /// Largest deviation of the free play's middle from psi, deg.
        #[arg(long, default_value_t = 0.05)]
        max_error_deg: f64,
        /// Module, mm (sets the examined window and contact clustering).
        #[arg(long, default_value_t = 3.0)]
        module: f64,
        /// Print the result as JSON.
        #[arg(long)]
        json: bool,
    },
}

#[allow(clippy::too_many_arguments)] // one argument per command-line option
fn mesh_check(
    drive: &Path,
    driven: &Path,
    center_distance: f64,
    law: Option<String>,
    table: Option<PathBuf>,
    range: Option<String>,
    steps: usize,
    limits: (f64, f64, f64),
    json: bool,
) -> Result<bool, Error> {
    use ackerforge::gears::noncircular::{ExpressionLaw, Transmission};
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(Error::input(
                name,
                (0, 0),
                name,
                v.to_string(),
                "a positive number",
            ))
        }
    };
    let center_distance = positive("--center-distance", center_distance)?;
    let (max_free_play_deg, max_error_deg, module) = (
        positive("--max-free-play-deg", limits.0)?,
        positive("--max-error-deg", limits.1)?,
        positive("--module", limits.2)?,
    );
    if !(2..=1_000_000).contains(&steps) {
        return Err(Error::input(
            "--steps",
            (0, 0),
            "--steps",
            steps.to_string(),
            "a whole number in [2, 1000000]",
        ));
    }
    let (law, default_range): (Box<dyn Transmission>, (f64, f64)) = match (law, table) {
        (Some(text), _) => {
            let default_range = (-std::f64::consts::PI, std::f64::consts::PI);
            let checked_range = match &range {
                Some(text) => ackerforge::meshcheck::theta_range(text)?,
                None => default_range,
            };
            let e = ackerforge::math::expr::parse_law(&text, checked_range).map_err(|m| {
                Error::input(
                    "--law",
                    (0, 0),
                    "--law",
                    m,
                    "an expression in theta, finite over --theta-range",
                )
            })?;
            (Box::new(ExpressionLaw(e)), default_range)
        }
        (None, Some(path)) => {
            let t = ackerforge::meshcheck::law_table(&path)?;
            let knots = t.0.knots();
            let range = (knots[0], knots[knots.len() - 1]);
            (Box::new(t), range)
        }
        (None, None) => {
            return Err(Error::input(
                "mesh-check",
                (0, 0),
                "--law",
                "no law",
                "--law EXPR or --law-table FILE",
            ))
        }
    };
    let theta_range = match range {
        Some(text) => ackerforge::meshcheck::theta_range(&text)?,
        None => default_range,
    };
    let read = |p: &Path| -> Result<_, Error> {
        let bytes = ackerforge::io::read::read_file(p, ackerforge::io::read::Kind::Dxf)?;
        ackerforge::meshcheck::outline_of(&bytes, &p.display().to_string())
    };
    let (a, b) = (read(drive)?, read(driven)?);
    let limits = ackerforge::meshcheck::Limits {
        theta_range,
        steps,
        max_free_play_deg,
        max_error_deg,
        module,
    };
    let result = ackerforge::meshcheck::check(&a, &b, center_distance, law.as_ref(), &limits);
    if json {
        let value = serde_json::to_value(&result).unwrap_or_default();
        println!("{}", ackerforge::report::to_text(&value).trim_end());
    } else {
        println!(
            "mesh-check: {} poses over {:.2}..{:.2} deg; free play {:.5}..{:.5} deg; drive side {:+.6}..{:+.6} deg, coast side {:+.6}..{:+.6} deg from psi; crossings {}; clearance at psi >= {:.6} mm",
            result.steps, result.theta_range_deg.0, result.theta_range_deg.1, result.free_play_deg.0, result.free_play_deg.1,
            result.drive_side_deg.0, result.drive_side_deg.1, result.coast_side_deg.0, result.coast_side_deg.1, result.crossings, result.min_clearance_mm
        );
        for f in &result.failures {
            println!("FAIL  {f}");
        }
        println!(
            "{}",
            if result.failures.is_empty() {
                "pass"
            } else {
                "fail"
            }
        );
    }
    Ok(result.failures.is_empty())
}

fn print_text(build: &ackerforge::build::Build, design: &Design, out: Option<&Path>) {
    for c in &build.checks {
        if !c.pass {
            println!(
                "FAIL  {}: {} = {:e} {} (limit {} {:e})",
                c.id, c.description, c.value, c.unit, c.relation, c.limit
            );
        }
    }
    for c in build.failed_comparisons() {
        println!(
            "FAIL  {}: {} thesis {} computed {} {} (tolerance {})",
            c.id, c.quantity, c.thesis, c.computed, c.unit, c.tolerance
        );
    }
    for warning in &build.analysis.warnings {
        println!("warning: {warning}");
    }
    let deviations = build
        .comparisons
        .iter()
        .filter(|c| c.status == ackerforge::report::thesis::Status::Deviation)
        .count();
    println!(
        "{}: {} checks, {} failed; {} thesis comparisons, {} explained deviations, {} failed{}",
        design.name,
        build.checks.len(),
        build.failed_checks().len(),
        build.comparisons.len(),
        deviations,
        build.failed_comparisons().len(),
        out.map(|o| format!("; written to {}", o.display()))
            .unwrap_or_default()
    );
}

/// Refuse `dir` as an output directory (`--out`) if it is `/`, the home
/// directory or an existing non-directory.
fn check_out_dir(dir: &Path) -> Result<(), Error> {
    match ackerforge::io::output::output_dir_refusal(dir) {
        None => Ok(()),
        Some(why) => Err(Error::input(
            "(command line)",
            (0, 0),
            "--out",
            format!(
                "{}, {why}",
                ackerforge::error::excerpt(&dir.display().to_string())
            ),
            "a directory that is not /, the home directory or an existing file",
        )),
    }
}

/// Refuse `file` as the output of `option` if it is one of `inputs` or a
/// directory.
fn check_out_file(option: &str, file: &Path, inputs: &[&Path]) -> Result<(), Error> {
    match ackerforge::io::output::output_file_refusal(file, inputs) {
        None => Ok(()),
        Some(why) => Err(Error::input(
            "(command line)",
            (0, 0),
            option,
            format!(
                "{}, {why}",
                ackerforge::error::excerpt(&file.display().to_string())
            ),
            "a file that is none of the command's inputs",
        )),
    }
}

fn run(cli: Cli) -> Result<bool, Error> {
    match cli.command {
        Command::Build {
            design,
            out,
            solids_pose,
            json,
            allow_outside_refs,
        } => {
            let mut design = Design::load_with(&design, allow_outside_refs)?;
            if let Some(z) = solids_pose {
                design.set_solids_pose(z)?;
            }
            let dir = out.unwrap_or_else(|| Path::new("outputs").join(&design.name));
            check_out_dir(&dir)?;
            let build = assemble(&design)?;
            build.files.commit(&dir)?;
            if json {
                println!(
                    "{}",
                    ackerforge::report::to_text(
                        &build.summary(&design, Some(&dir.display().to_string()))
                    )
                    .trim_end()
                );
            } else {
                print_text(&build, &design, Some(&dir));
            }
            Ok(build.passed())
        }
        Command::MeshCheck {
            drive,
            driven,
            center_distance,
            law,
            law_table,
            theta_range,
            steps,
            max_free_play_deg,
            max_error_deg,
            module,
            json,
        } => mesh_check(
            &drive,
            &driven,
            center_distance,
            law,
            law_table,
            theta_range,
            steps,
            (max_free_play_deg, max_error_deg, module),
            json,
        ),
        Command::ClosedPair {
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
        } => {
            let bad = |field: &str, v: String, allowed: &str| {
                Error::input(field, (0, 0), field, v, allowed)
            };
            let (kw, kd) = keyway
                .split_once(':')
                .and_then(|(w, d)| {
                    Some((w.trim().parse::<f64>().ok()?, d.trim().parse::<f64>().ok()?))
                })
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
            let mut p = ackerforge::design::Noncircular::with_defaults(0.0, module);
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
                (Some(text), _) => ackerforge::closedpair::ClosedLaw::Expression(text),
                (None, Some(path)) => ackerforge::closedpair::ClosedLaw::Table(path),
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
            let built = ackerforge::closedpair::build(
                &source,
                teeth,
                &p,
                ackerforge::closedpair::Naming::ALONE,
                &|found, allowed| Error::input(field, (0, 0), field, found, allowed),
            )?;
            let dir = out.unwrap_or_else(|| Path::new("outputs").join("closed-pair"));
            check_out_dir(&dir)?;
            let mut files = built.files;
            let mut report = built.report.clone();
            if let serde_json::Value::Object(map) = &mut report {
                map.insert("tool".into(), "ackerforge".into());
                map.insert("version".into(), env!("CARGO_PKG_VERSION").into());
                map.insert("checks".into(), serde_json::json!(built.checks));
            }
            files.add(
                "report.json",
                ackerforge::report::to_text(&report).into_bytes(),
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
                println!("{}", ackerforge::report::to_text(&summary).trim_end());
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
        Command::Check {
            design,
            spec,
            junit,
            report,
            json,
            allow_outside_refs,
        } => {
            let inputs: Vec<&Path> = [Some(design.as_path()), spec.as_deref()]
                .into_iter()
                .flatten()
                .collect();
            if let Some(path) = &junit {
                check_out_file("--junit", path, &inputs)?;
            }
            if let Some(path) = &report {
                check_out_file("--report", path, &inputs)?;
            }
            if junit.is_some() && junit == report {
                return Err(Error::input(
                    "(command line)",
                    (0, 0),
                    "--report",
                    "the same file as --junit",
                    "two different files",
                ));
            }
            let mut design = Design::load_with(&design, allow_outside_refs)?;
            if let Some(path) = spec {
                design.set_spec_file(&path)?;
            }
            let bar = std::io::stdout().is_terminal().then(|| {
                let bar = indicatif::ProgressBar::new_spinner();
                bar.set_message("clearance search: cells evaluated");
                bar
            });
            let progress = |n: usize| {
                if let Some(b) = &bar {
                    b.set_position(n as u64);
                }
            };
            let build = assemble_with(&design, &progress)?;
            if let Some(b) = bar {
                b.finish_and_clear();
            }
            let results = ackerforge::report::check::results(&design, &build);
            let mut files = ackerforge::export::OutputSet::default();
            if let Some(path) = &junit {
                let xml = ackerforge::report::junit::document(&design.name, &build.checks);
                files.add(path, xml.into_bytes());
            }
            if let Some(path) = &report {
                files.add(path, ackerforge::report::to_text(&results).into_bytes());
            }
            files.commit(Path::new(""))?;
            if json {
                println!("{}", ackerforge::report::to_text(&results).trim_end());
            } else {
                print!("{}", ackerforge::report::check::table(&build));
                print_text(&build, &design, None);
            }
            Ok(build.passed())
        }
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(true) => ExitCode::SUCCESS,
        Ok(false) => ExitCode::from(1),
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::from(e.exit_code() as u8)
        }
    }
}
