//! The report's plots, after the thesis figures they reproduce.

use super::svg::{render, Chart, Series};
use crate::design::{Design, SteeringSystem};
use crate::gears::noncircular::pitch::pitch_points;
use crate::pipeline::analysis::{ModeAnalysis, PairAnalysis, TrapezoidCurve};
use crate::pipeline::Outcome;
use crate::steering::Mode;

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

/// Every plot as (file name, SVG text).
pub fn all(design: &Design, outcome: &Outcome) -> Vec<(String, String)> {
    let mut out = match &design.steering {
        Some(sys) => steering_plots(sys, outcome),
        None => Vec::new(),
    };
    if let (Some(s), Some(sa)) = (&design.suspension, &outcome.analysis.suspension) {
        out.extend(super::suspension_plots::plots(s, sa));
        out.extend(super::spatial_plots::plots(
            &sa.spatial,
            s.spatial.roles.wheel_centre,
        ));
    }
    if let Some(ca) = &outcome.analysis.clearance {
        out.extend(super::clearance_plots::plots(ca));
    }
    out.extend(outcome.machining.iter().map(machining_plot));
    out
}

/// The steering plots (Figs 7.5-7.21).
fn steering_plots(sys: &SteeringSystem, outcome: &Outcome) -> Vec<(String, String)> {
    let a = &outcome.analysis;
    let mut out: Vec<(String, String)> = a.modes.iter().map(wheel_angle_plot).collect();
    out.push(turning_radius_plot(&a.modes));
    if !a.trapezoid.is_empty() {
        out.push(trapezoid_plot(&a.trapezoid));
    }
    out.push(pitch_radii_plot(&a.pairs));
    let a12 = sys.noncircular.center_distance;
    out.extend(a.pairs.iter().map(|p| pitch_curve_plot(p, a12)));
    out
}

/// The wheel angles of one steering mode against the steering-wheel
/// angle (Fig 7.5, 7.7).
fn wheel_angle_plot(m: &ModeAnalysis) -> (String, String) {
    let mut series = Vec::new();
    for (k, member) in m.chain.members.iter().enumerate() {
        if member.id.ends_with("_wheel") && member.id != "steering_wheel" {
            series.push(Series {
                name: member.id.replace('_', " "),
                points: m
                    .phi
                    .iter()
                    .zip(&m.angles)
                    .map(|(p, v)| (deg(*p), deg(v[k])))
                    .collect(),
            });
        }
    }
    let figure = if m.mode == Mode::TwoWheel {
        "7.5"
    } else {
        "7.7"
    };
    (
        format!("wheel-angles-{}.svg", m.mode.id()),
        render(&Chart {
            title: &format!("Wheel angles, {} (Fig {figure})", m.mode.id()),
            x_label: "steering wheel angle (deg, positive = left)",
            y_label: "steer angle (deg, ISO 8855)",
            series,
            equal_aspect: false,
            y_clip: None,
        }),
    )
}

/// The outer front wheel's turning radius of every mode against the
/// steering-wheel angle (Fig 7.9).
fn turning_radius_plot(modes: &[ModeAnalysis]) -> (String, String) {
    let series: Vec<Series> = modes
        .iter()
        .map(|m| Series {
            name: format!("R{}max (outer front wheel)", m.mode.id().to_uppercase()),
            points: m
                .radii_curve
                .iter()
                .map(|(p, r)| (deg(*p), r.outer_front / 1000.0))
                .collect(),
        })
        .collect();
    (
        "turning-radius.svg".into(),
        render(&Chart {
            title: "Largest turning radius against steering-wheel angle (Fig 7.9)",
            x_label: "steering wheel angle (deg)",
            y_label: "radius (m), clipped at 90",
            series,
            equal_aspect: false,
            y_clip: Some((0.0, 90.0)),
        }),
    )
}

/// The trapezoid linkage's error against Ackermann, one curve per base
/// angle (Fig 7.13).
fn trapezoid_plot(curves: &[TrapezoidCurve]) -> (String, String) {
    let series = curves
        .iter()
        .map(|c| Series {
            name: format!("beta = {:.0} deg", deg(c.beta)),
            points: c
                .points
                .iter()
                .filter(|p| p.0 >= 0.0)
                .map(|p| (deg(p.0), deg(p.2).abs()))
                .collect(),
        })
        .collect();
    (
        "trapezoid-error.svg".into(),
        render(&Chart {
            title: "Trapezoid linkage: |e| against the left wheel angle (Fig 7.13)",
            x_label: "left (inner) wheel angle (deg)",
            y_label: "|e| = |dR trapezoid - dR Ackermann| (deg)",
            series,
            equal_aspect: false,
            y_clip: None,
        }),
    )
}

/// Both pitch radii of every non-circular pair against the drive angle
/// (Fig 7.17).
fn pitch_radii_plot(pairs: &[PairAnalysis]) -> (String, String) {
    let mut radii = Vec::new();
    for p in pairs {
        radii.push(Series {
            name: format!("{} r1 (drive)", p.id),
            points: p
                .pitch
                .samples
                .iter()
                .map(|s| (deg(s.theta), s.r1))
                .collect(),
        });
        radii.push(Series {
            name: format!("{} r2 (driven)", p.id),
            points: p
                .pitch
                .samples
                .iter()
                .map(|s| (deg(s.theta), s.r2))
                .collect(),
        });
    }
    (
        "pitch-radii.svg".into(),
        render(&Chart {
            title: "Pitch radii against drive angle (Fig 7.17)",
            x_label: "drive gear angle theta (deg)",
            y_label: "pitch radius (mm)",
            series: radii,
            equal_aspect: false,
            y_clip: None,
        }),
    )
}

/// One pair's pitch curves at theta = 0, the driven centre at
/// (`a12`, 0) (Fig 7.19, 7.21).
fn pitch_curve_plot(p: &PairAnalysis, a12: f64) -> (String, String) {
    let drive: Vec<(f64, f64)> = p
        .pitch
        .samples
        .iter()
        .map(|s| {
            let q = pitch_points(&p.law, a12, s.theta).0 .0;
            (q[0], q[1])
        })
        .collect();
    let driven: Vec<(f64, f64)> = p
        .pitch
        .samples
        .iter()
        .map(|s| {
            let q = pitch_points(&p.law, a12, s.theta).1 .0;
            (q[0] + a12, q[1])
        })
        .collect();
    let figure = if p.mode == Mode::TwoWheel {
        "7.19"
    } else {
        "7.21"
    };
    (
        format!("pitch-curves-{}.svg", p.id),
        render(&Chart {
            title: &format!("Pitch curves {} at theta = 0 (Fig {figure})", p.id),
            x_label: "x (mm), drive centre (0, 0), driven centre (a, 0)",
            y_label: "y (mm)",
            series: vec![
                Series {
                    name: "drive L1".into(),
                    points: drive,
                },
                Series {
                    name: "driven L2".into(),
                    points: driven,
                },
                Series {
                    name: "centres".into(),
                    points: vec![(0.0, 0.0), (a12, 0.0)],
                },
            ],
            equal_aspect: true,
            y_clip: None,
        }),
    )
}

/// The simulated cut's deviation along the outline of one gear, one
/// series per method (um; positive stock left, negative gouge).
fn machining_plot(g: &crate::pipeline::machining::GearMachining) -> (String, String) {
    let series = g
        .methods
        .iter()
        .filter(|o| !o.deviation.is_empty())
        .map(|o| Series {
            name: format!("{:?}", o.method).to_lowercase(),
            points: o
                .deviation
                .iter()
                .map(|&(along, d)| (along, d * 1000.0))
                .collect(),
        })
        .collect();
    (
        format!("machining-{}.svg", g.gear),
        render(&Chart {
            title: &format!("{}: simulated cut against the DXF outline", g.gear),
            x_label: "distance along the outline (mm)",
            y_label: "stock left (+) / gouge (-), um",
            series,
            equal_aspect: false,
            y_clip: None,
        }),
    )
}
