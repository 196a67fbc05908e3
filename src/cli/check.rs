//! `ackerforge check`: run every validation, write only the results asked
//! for (JUnit, JSON).

use super::paths::check_out_file;
use super::text::print_summary;
use crate::design::Design;
use crate::error::Error;
use crate::pipeline;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

/// The options of `check`.
#[derive(clap::Args)]
pub struct Args {
    /// The design file (TOML).
    pub design: PathBuf,
    /// Spec file replacing the design's `[clearance.spec]`.
    #[arg(long, value_name = "FILE")]
    pub spec: Option<PathBuf>,
    /// Also write the results as JUnit XML (one test case per check).
    #[arg(long, value_name = "FILE")]
    pub junit: Option<PathBuf>,
    /// Also write the results as JSON.
    #[arg(long, value_name = "FILE")]
    pub report: Option<PathBuf>,
    /// Print the results as JSON instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Let files the design names (law_table, baseline, stl) lie
    /// outside the design file's directory tree.
    #[arg(long)]
    pub allow_outside_refs: bool,
}

/// Run `check`: true when every check passed.
pub fn run(args: Args) -> Result<bool, Error> {
    let Args {
        design,
        spec,
        junit,
        report,
        json,
        allow_outside_refs,
    } = args;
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
    let outcome = pipeline::run_with_progress(&design, &progress)?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let results = crate::report::check::results(&design, &outcome);
    let mut files = crate::export::OutputSet::default();
    if let Some(path) = &junit {
        let xml = crate::report::junit::document(&design.name, &outcome.checks);
        files.add(path, xml.into_bytes());
    }
    if let Some(path) = &report {
        files.add(path, crate::export::json::to_text(&results).into_bytes());
    }
    files.commit(Path::new(""))?;
    if json {
        println!("{}", crate::export::json::to_text(&results).trim_end());
    } else {
        print!("{}", crate::report::check::table(&outcome));
        print_summary(&outcome, &design, None);
    }
    Ok(outcome.passed())
}
