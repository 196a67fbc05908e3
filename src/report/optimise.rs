//! The documents of `optimise`: optimise.json, optimise.md and the
//! wheel-centre path plot (lateral against vertical, initial, optimum and
//! the thesis' Table 5.12 optimum), comparing every figure's span.

use super::svg::{render, Chart, Series};
use crate::design::Design;
use crate::export::OutputSet;
use crate::pipeline::analysis::Check;
use crate::pipeline::optimise::{OptimiseOutcome, OPTIMISED_FILE};
use crate::suspension::spatial::optimise::{spans, Evaluation, Span};
use serde_json::{json, Value};

/// Path of the path plot in the output directory.
pub const PATH_PLOT: &str = "plots/optimise-wheel-path.svg";

const AXES: [&str; 3] = ["x", "y", "z"];

fn spans_json(spans: &[Span]) -> Value {
    Value::Array(
        spans
            .iter()
            .map(|s| {
                json!({
                    "figure": s.name,
                    "unit": s.unit,
                    "min": s.min,
                    "max": s.max,
                    "range": s.max - s.min,
                })
            })
            .collect(),
    )
}

fn evaluation_json(e: &Evaluation) -> Value {
    json!({
        "objective": e.objective,
        "largest_link_change_mm": e.link_change,
        "values": e.values,
        "spans": spans_json(&spans(&e.figures)),
        "wheel_centre_path_mm": e.figures.iter().map(|f| f.wheel_centre).collect::<Vec<_>>(),
    })
}

fn checks_json(checks: &[Check]) -> Value {
    json!({
        "total": checks.len(),
        "passed": checks.iter().filter(|c| c.pass).count(),
        "failed": checks.iter().filter(|c| !c.pass).map(|c| c.id.clone()).collect::<Vec<_>>(),
    })
}

/// Percentage by which `after` is below `before`.
fn reduction(before: f64, after: f64) -> f64 {
    if before > 0.0 {
        100.0 * (before - after) / before
    } else {
        0.0
    }
}

/// optimise.json.
pub fn json(design: &Design, o: &OptimiseOutcome) -> Value {
    let spec = &o.spec;
    let variables: Vec<Value> = spec
        .variables
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let name = design
                .suspension
                .as_ref()
                .map(|s| s.mechanism.linkage.points[v.point].name.clone())
                .unwrap_or_default();
            json!({
                "name": v.name,
                "point": if v.rear { format!("{name}'") } else { name },
                "axis": AXES[v.coordinate],
                "step_mm": v.step,
                "initial": v.initial,
                "bounds": v.bounds,
                "optimum": o.run.optimum.values[k],
                "table_5_12": o.thesis.as_ref().map(|t| t.values[k]),
            })
        })
        .collect();
    json!({
        "design": design.source_file,
        "optimised_design": OPTIMISED_FILE,
        "objective": {
            "name": spec.objective.name(),
            "unit": spec.objective.unit(),
            "what": "the figure's range (largest less smallest) over the travel",
        },
        "travel_mm": spec.travel,
        "poses": spec.poses,
        "max_link_change_mm": spec.max_link_change,
        "max_range": spec.max_ranges.iter().map(|(figure, limit)| json!({
            "figure": figure.name(),
            "unit": figure.unit(),
            "limit": limit,
        })).collect::<Vec<_>>(),
        "solver": {
            "method": "Nelder-Mead (argmin)",
            "iterations": o.run.iterations,
            "max_iterations": spec.max_iterations,
            "evaluations": o.run.evaluations,
            "termination": o.run.termination,
            "simplex_step": spec.simplex_step,
            "tolerance": spec.tolerance,
        },
        "clearance_constraint": o.run.constraint.as_ref().map(|c| json!({
            "what": c.name,
            "checks": c.checks,
            "unconstrained_optimum": c.unconstrained.as_ref().map(|(e, why)| {
                let mut v = evaluation_json(e);
                v["violation"] = json!(why);
                v
            }),
        })),
        "variables": variables,
        "initial": evaluation_json(&o.run.initial),
        "optimum": evaluation_json(&o.run.optimum),
        "optimum_as_written": evaluation_json(&o.written),
        "objective_reduction_percent": reduction(o.run.initial.objective, o.written.objective),
        "table_5_12": o.thesis.as_ref().map(|t| {
            let mut v = evaluation_json(t);
            v["objective_reduction_percent"] = json!(reduction(o.run.initial.objective, t.objective));
            v
        }),
        "checks": {
            "initial": checks_json(&o.initial_checks),
            "optimum": checks_json(&o.optimum_checks),
        },
    })
}

fn num(v: f64) -> String {
    format!("{:.3}", v + 0.0)
}

/// optimise.md.
pub fn markdown(design: &Design, o: &OptimiseOutcome) -> String {
    let mut md = summary(design, o);
    md.push_str(&figures_table(o));
    md.push_str(&variables_table(design, o));
    md.push_str(&checks_section(o));
    md
}

/// The title, the objective, constraints and solver, and the objective's
/// initial, optimum and thesis values.
fn summary(design: &Design, o: &OptimiseOutcome) -> String {
    let spec = &o.spec;
    let unit = spec.objective.unit();
    let mut md = format!(
        "# Hardpoint optimisation of {}\n\nObjective: the range of `{}` over wheel-centre travel \
         {} .. {} mm ({} poses), minimised by Nelder-Mead (argmin) over {} variables; link \
         lengths within {} mm of the given ones; the linkage must assemble at every pose.\n\n",
        design.source_file,
        spec.objective.name(),
        spec.travel[0],
        spec.travel[1],
        spec.poses,
        spec.variables.len(),
        spec.max_link_change,
    );
    if !spec.max_ranges.is_empty() {
        let bounds: Vec<String> = spec
            .max_ranges
            .iter()
            .map(|(figure, limit)| format!("`{}` at most {limit} {}", figure.name(), figure.unit()))
            .collect();
        md.push_str(&format!(
            "Constraints on the ranges over the travel: {}.\n\n",
            bounds.join(", ")
        ));
    }
    if let Some(c) = &o.run.constraint {
        md.push_str(&match &c.unconstrained {
            None => format!(
                "Constraint: {}, which the optimum found without them passes ({} checks).\n\n",
                c.name, c.checks
            ),
            Some((e, why)) => format!(
                "Constraint: {}. The optimum found without them ({} {unit}) fails them ({why}), \
                 so the search ran again with them checked on every point that would become \
                 the best so far ({} checks).\n\n",
                c.name,
                num(e.objective),
                c.checks
            ),
        });
    }
    md.push_str(&format!(
        "Solver: {} iterations (at most {} a search), {} evaluations, stopped: {}.\n\n",
        o.run.iterations, spec.max_iterations, o.run.evaluations, o.run.termination
    ));
    md.push_str(&format!(
        "| | objective ({unit}) | reduction | largest link change (mm) |\n|---|---|---|---|\n\
         | initial | {} | | {} |\n| optimum (as written, 0.001 mm) | {} | {:.1} % | {} |\n",
        num(o.run.initial.objective),
        num(o.run.initial.link_change),
        num(o.written.objective),
        reduction(o.run.initial.objective, o.written.objective),
        num(o.written.link_change),
    ));
    if let Some(t) = &o.thesis {
        md.push_str(&format!(
            "| thesis Table 5.12 in this model | {} | {:.1} % | {} |\n",
            num(t.objective),
            reduction(o.run.initial.objective, t.objective),
            num(t.link_change),
        ));
    }
    md
}

/// Every figure's span over the travel, initial, optimum and (where
/// evaluated) the thesis optimum's.
fn figures_table(o: &OptimiseOutcome) -> String {
    let mut md = String::new();
    md.push_str("\n## Every figure over the travel\n\n");
    let initial = spans(&o.run.initial.figures);
    let optimum = spans(&o.written.figures);
    let thesis = o.thesis.as_ref().map(|t| spans(&t.figures));
    md.push_str("| figure | unit | initial min .. max (range) | optimum min .. max (range) |");
    md.push_str(if thesis.is_some() {
        " Table 5.12 min .. max (range) |\n|---|---|---|---|---|\n"
    } else {
        "\n|---|---|---|---|\n"
    });
    let cell = |s: &Span| format!("{} .. {} ({})", num(s.min), num(s.max), num(s.max - s.min));
    for a in &initial {
        let b = optimum.iter().find(|s| s.name == a.name);
        md.push_str(&format!(
            "| {} | {} | {} | {} |",
            a.name,
            a.unit,
            cell(a),
            b.map_or("-".into(), cell)
        ));
        if let Some(t) = &thesis {
            md.push_str(&format!(
                " {} |",
                t.iter().find(|s| s.name == a.name).map_or("-".into(), cell)
            ));
        }
        md.push('\n');
    }
    md
}

/// The design variables: their points, axes, scales, initial values,
/// bounds and optimum (and the thesis optimum).
fn variables_table(design: &Design, o: &OptimiseOutcome) -> String {
    let spec = &o.spec;
    let mut md = String::new();
    md.push_str("\n## Design variables\n\n| variable | point | axis | mm/unit | initial | bounds | optimum |");
    md.push_str(if o.thesis.is_some() {
        " Table 5.12 |\n|---|---|---|---|---|---|---|---|\n"
    } else {
        "\n|---|---|---|---|---|---|---|\n"
    });
    let points = design
        .suspension
        .as_ref()
        .map(|s| &s.mechanism.linkage.points);
    for (k, v) in spec.variables.iter().enumerate() {
        let name = points.map_or(String::new(), |p| p[v.point].name.clone());
        md.push_str(&format!(
            "| {} | {}{} | {} | {} | {} | [{}, {}] | {:.6} |",
            v.name,
            name,
            if v.rear { "'" } else { "" },
            AXES[v.coordinate],
            v.step,
            v.initial,
            v.bounds[0],
            v.bounds[1],
            o.run.optimum.values[k]
        ));
        if let Some(t) = &o.thesis {
            md.push_str(&format!(" {:.8} |", t.values[k]));
        }
        md.push('\n');
    }
    md
}

/// How many of the full pipeline's checks pass on the initial and the
/// optimised design, and the path plot's link.
fn checks_section(o: &OptimiseOutcome) -> String {
    let mut md = String::new();
    let checks = |title: &str, c: &[Check]| {
        let failed: Vec<&str> = c
            .iter()
            .filter(|c| !c.pass)
            .map(|c| c.id.as_str())
            .collect();
        format!(
            "- {title}: {} of {} checks pass{}\n",
            c.len() - failed.len(),
            c.len(),
            if failed.is_empty() {
                String::new()
            } else {
                format!("; failing: {}", failed.join(", "))
            }
        )
    };
    md.push_str("\n## Checks of the full pipeline\n\n");
    md.push_str(&checks("initial design", &o.initial_checks));
    md.push_str(&checks(
        &format!("optimised design ({OPTIMISED_FILE})"),
        &o.optimum_checks,
    ));
    md.push_str(&format!(
        "\nThe wheel-centre path: [{PATH_PLOT}]({PATH_PLOT}).\n"
    ));
    md
}

/// The wheel-centre path plot: lateral (y) against vertical (z).
pub fn path_plot(o: &OptimiseOutcome) -> String {
    let path = |name: &str, e: &Evaluation| Series {
        name: name.into(),
        points: e
            .figures
            .iter()
            .map(|f| (f.wheel_centre[1], f.wheel_centre[2]))
            .collect(),
    };
    let mut series = vec![
        path("initial design", &o.run.initial),
        path("optimal design (this model)", &o.written),
    ];
    if let Some(t) = &o.thesis {
        series.push(path("thesis Table 5.12, in this model", t));
    }
    render(&Chart {
        title: "Path of the wheel centre, initial and optimal hardpoints",
        x_label: "lateral motion of the wheel centre y (mm, ISO 8855)",
        y_label: "vertical motion of the wheel centre z (mm)",
        series,
        equal_aspect: false,
        y_clip: None,
    })
}

/// Every document of `optimise`, with the optimised design and the files
/// it names.
pub fn documents(design: &Design, o: &OptimiseOutcome) -> OutputSet {
    let mut set = OutputSet::default();
    set.add(OPTIMISED_FILE, o.text.clone().into_bytes());
    for (path, bytes) in o.references.files() {
        set.add(path.clone(), bytes.clone());
    }
    set.add(
        "optimise.json",
        crate::export::json::to_text(&json(design, o)).into_bytes(),
    );
    set.add("optimise.md", markdown(design, o).into_bytes());
    set.add(PATH_PLOT, path_plot(o).into_bytes());
    set
}
