//! The ackerforge command line: parses, calls the library, maps outcomes to
//! exit codes (0 pass, 1 a check failed, 2 bad input or I/O).

use ackerforge::build::assemble;
use ackerforge::design::Design;
use ackerforge::error::Error;
use clap::{Parser, Subcommand};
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
        /// Print a machine-readable JSON summary instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Run every validation without writing files. Exits 0 when all pass,
    /// 1 when one fails, 2 on bad input.
    Check {
        /// The design file (TOML).
        design: PathBuf,
        /// Print a machine-readable JSON summary instead of text.
        #[arg(long)]
        json: bool,
    },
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

fn run(cli: Cli) -> Result<bool, Error> {
    match cli.command {
        Command::Build { design, out, json } => {
            let design = Design::load(&design)?;
            let build = assemble(&design)?;
            let dir = out.unwrap_or_else(|| Path::new("outputs").join(&design.name));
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
        Command::Check { design, json } => {
            let design = Design::load(&design)?;
            let build = assemble(&design)?;
            if json {
                println!(
                    "{}",
                    ackerforge::report::to_text(&build.summary(&design, None)).trim_end()
                );
            } else {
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
