//! Suspension plots after Figs 4.20/4.21 and 5.3-5.11: wheel path, camber
//! and lateral motion against travel, theta1/theta2/theta9 and Ls against
//! theta3.

use super::svg::{render, Chart, Series};
use crate::design::SuspensionDesign;
use crate::pipeline::analysis::SuspensionAnalysis;
use crate::suspension::sweep::Sweep;
use crate::suspension::Suspension;

/// One chart as (file name, SVG text).
fn chart(
    name: &str,
    title: &str,
    (x_label, y_label): (&str, &str),
    series: Vec<Series>,
) -> (String, String) {
    (
        name.to_string(),
        render(&Chart {
            title,
            x_label,
            y_label,
            series,
            equal_aspect: false,
            y_clip: None,
        }),
    )
}

/// The wheel centre's path (y, z) over a sweep.
fn wheel_path(name: String, sweep: &Sweep, centre: usize) -> Series {
    Series {
        name,
        points: sweep
            .poses
            .iter()
            .map(|p| (p.points[centre][0], p.points[centre][1]))
            .collect(),
    }
}

/// The camber change (deg) against the wheel travel over a sweep.
fn camber_change(name: String, sweep: &Sweep) -> Series {
    Series {
        name,
        points: sweep
            .figures
            .iter()
            .map(|f| (f.camber_change.to_degrees(), f.z))
            .collect(),
    }
}

/// Lateral motion of the wheel centre (or, with `contact`, the contact
/// point) against the wheel travel over a sweep.
fn lateral_motion(name: String, sweep: &Sweep, contact: bool) -> Series {
    Series {
        name,
        points: sweep
            .figures
            .iter()
            .map(|f| {
                let lateral = if contact {
                    f.lateral_contact
                } else {
                    f.lateral_centre
                };
                (f.z, lateral)
            })
            .collect(),
    }
}

/// The suspension plots as (file name, SVG text).
pub fn plots(s: &SuspensionDesign, a: &SuspensionAnalysis) -> Vec<(String, String)> {
    let mut out = travel_plots(s, a);
    out.extend(drive_angle_plots(&s.mechanism, &a.sweep));
    out
}

/// Wheel path, camber change and lateral motion against travel, with the
/// baseline design's where there is one.
fn travel_plots(s: &SuspensionDesign, a: &SuspensionAnalysis) -> Vec<(String, String)> {
    let (sw, centre) = (&a.sweep, s.mechanism.roles.wheel_centre);
    let mut path = vec![wheel_path("wheel centre".into(), sw, centre)];
    let mut camber = vec![camber_change("camber change from rest".into(), sw)];
    let mut lateral = vec![
        lateral_motion("wheel centre".into(), sw, false),
        lateral_motion("contact point".into(), sw, true),
    ];
    if let (Some(b), Some(bd)) = (&a.baseline, &s.baseline) {
        let bc = bd.suspension.mechanism.roles.wheel_centre;
        path.push(wheel_path(format!("{} (baseline)", b.name), &b.sweep, bc));
        camber.push(camber_change(format!("{} (baseline)", b.name), &b.sweep));
        lateral.push(lateral_motion(
            format!("{} wheel centre (baseline)", b.name),
            &b.sweep,
            false,
        ));
    }
    vec![
        chart(
            "suspension-wheel-path.svg",
            "Path of the wheel centre (Figs 4.13, 4.16, 4.20, 5.11)",
            (
                "lateral position of the wheel centre YM (mm)",
                "vertical position ZM (mm)",
            ),
            path,
        ),
        chart(
            "suspension-camber.svg",
            "Camber change from rest against wheel travel (Figs 4.14, 4.17, 4.21)",
            (
                "camber change (deg, ISO 8855: positive = top outward)",
                "wheel travel ZM (mm)",
            ),
            camber,
        ),
        chart(
            "suspension-lateral.svg",
            "Lateral wheel motion from rest against travel",
            (
                "wheel travel ZM (mm)",
                "lateral motion, positive outward (mm)",
            ),
            lateral,
        ),
    ]
}

/// The other link angles, the wheel centre's ZM and YM and the spring
/// length against the drive link's angle.
fn drive_angle_plots(m: &Suspension, sw: &Sweep) -> Vec<(String, String)> {
    let centre = m.roles.wheel_centre;
    let drive = m.roles.drive;
    let drive_name = &m.roles.angles[drive].name;
    let drive_label = format!("{drive_name} (deg)");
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
    let mut out = vec![chart(
        "suspension-angles.svg",
        &format!("Link angles against {drive_name} (Figs 5.3, 5.4, 5.7)"),
        (&drive_label, "angle (deg)"),
        series,
    )];
    for (axis, name, label, figure) in [(1, "zm", "ZM", "5.9"), (0, "ym", "YM", "5.10")] {
        out.push(chart(
            &format!("suspension-{name}-vs-drive.svg"),
            &format!("Wheel centre {label} against {drive_name} (Fig {figure})"),
            (&drive_label, &format!("{label} (mm)")),
            vec![Series {
                name: format!("wheel centre {label}"),
                points: sw
                    .poses
                    .iter()
                    .map(|p| (p.angles[drive].to_degrees(), p.points[centre][axis]))
                    .collect(),
            }],
        ));
    }
    if m.roles.spring.is_some() {
        out.push(chart(
            "suspension-spring.svg",
            &format!("Spring-damper length against {drive_name} (Fig 5.6)"),
            (&drive_label, "Ls (mm)"),
            vec![Series {
                name: "Ls".into(),
                points: sw
                    .poses
                    .iter()
                    .zip(&sw.figures)
                    .filter_map(|(p, f)| f.spring_length.map(|l| (p.angles[drive].to_degrees(), l)))
                    .collect(),
            }],
        ));
    }
    out
}
