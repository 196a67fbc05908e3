//! Suspension plots after Figs 4.20/4.21 and 5.3-5.11: wheel path, camber
//! and lateral motion against travel, theta1/theta2/theta9 and Ls against
//! theta3.

use super::svg::{render, Chart, Series};
use crate::design::SuspensionDesign;
use crate::pipeline::analysis::SuspensionAnalysis;

/// The suspension plots as (file name, SVG text).
pub fn plots(s: &SuspensionDesign, a: &SuspensionAnalysis) -> Vec<(String, String)> {
    let m = &s.mechanism;
    let sw = &a.sweep;
    let centre = m.roles.wheel_centre;
    let zm: Vec<f64> = sw.figures.iter().map(|f| f.z).collect();
    let chart = |name: &str, title: &str, x: &str, y: &str, series: Vec<Series>, equal| {
        (
            name.to_string(),
            render(&Chart {
                title,
                x_label: x,
                y_label: y,
                series,
                equal_aspect: equal,
                y_clip: None,
            }),
        )
    };
    let mut path = vec![Series {
        name: "wheel centre".into(),
        points: sw
            .poses
            .iter()
            .map(|p| (p.points[centre][0], p.points[centre][1]))
            .collect(),
    }];
    let mut camber = vec![Series {
        name: "camber change from rest".into(),
        points: sw
            .figures
            .iter()
            .map(|f| (f.camber_change.to_degrees(), f.z))
            .collect(),
    }];
    let mut lateral = vec![
        Series {
            name: "wheel centre".into(),
            points: zm
                .iter()
                .zip(&sw.figures)
                .map(|(z, f)| (*z, f.lateral_centre))
                .collect(),
        },
        Series {
            name: "contact point".into(),
            points: zm
                .iter()
                .zip(&sw.figures)
                .map(|(z, f)| (*z, f.lateral_contact))
                .collect(),
        },
    ];
    if let (Some(b), Some(bd)) = (&a.baseline, &s.baseline) {
        let bc = bd.suspension.mechanism.roles.wheel_centre;
        path.push(Series {
            name: format!("{} (baseline)", b.name),
            points: b
                .sweep
                .poses
                .iter()
                .map(|p| (p.points[bc][0], p.points[bc][1]))
                .collect(),
        });
        camber.push(Series {
            name: format!("{} (baseline)", b.name),
            points: b
                .sweep
                .figures
                .iter()
                .map(|f| (f.camber_change.to_degrees(), f.z))
                .collect(),
        });
        lateral.push(Series {
            name: format!("{} wheel centre (baseline)", b.name),
            points: b
                .sweep
                .figures
                .iter()
                .map(|f| (f.z, f.lateral_centre))
                .collect(),
        });
    }
    let mut out = vec![
        chart(
            "suspension-wheel-path.svg",
            "Path of the wheel centre (Figs 4.13, 4.16, 4.20, 5.11)",
            "lateral position of the wheel centre YM (mm)",
            "vertical position ZM (mm)",
            path,
            false,
        ),
        chart(
            "suspension-camber.svg",
            "Camber change from rest against wheel travel (Figs 4.14, 4.17, 4.21)",
            "camber change (deg, ISO 8855: positive = top outward)",
            "wheel travel ZM (mm)",
            camber,
            false,
        ),
        chart(
            "suspension-lateral.svg",
            "Lateral wheel motion from rest against travel",
            "wheel travel ZM (mm)",
            "lateral motion, positive outward (mm)",
            lateral,
            false,
        ),
    ];
    let drive = m.roles.drive;
    let drive_name = &m.roles.angles[drive].name;
    let series: Vec<Series> = m
        .roles
        .angles
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != drive)
        .map(|(k, a)| Series {
            name: a.name.clone(),
            points: sw
                .poses
                .iter()
                .map(|p| (p.angles[drive].to_degrees(), p.angles[k].to_degrees()))
                .collect(),
        })
        .collect();
    out.push(chart(
        "suspension-angles.svg",
        &format!("Link angles against {drive_name} (Figs 5.3, 5.4, 5.7)"),
        &format!("{drive_name} (deg)"),
        "angle (deg)",
        series,
        false,
    ));
    for (axis, name, label, figure) in [(1, "zm", "ZM", "5.9"), (0, "ym", "YM", "5.10")] {
        out.push(chart(
            &format!("suspension-{name}-vs-drive.svg"),
            &format!("Wheel centre {label} against {drive_name} (Fig {figure})"),
            &format!("{drive_name} (deg)"),
            &format!("{label} (mm)"),
            vec![Series {
                name: format!("wheel centre {label}"),
                points: sw
                    .poses
                    .iter()
                    .map(|p| (p.angles[drive].to_degrees(), p.points[centre][axis]))
                    .collect(),
            }],
            false,
        ));
    }
    if m.roles.spring.is_some() {
        out.push(chart(
            "suspension-spring.svg",
            &format!("Spring-damper length against {drive_name} (Fig 5.6)"),
            &format!("{drive_name} (deg)"),
            "Ls (mm)",
            vec![Series {
                name: "Ls".into(),
                points: sw
                    .poses
                    .iter()
                    .zip(&sw.figures)
                    .filter_map(|(p, f)| f.spring_length.map(|l| (p.angles[drive].to_degrees(), l)))
                    .collect(),
            }],
            false,
        ));
    }
    out
}
