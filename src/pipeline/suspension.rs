//! The suspension's files: the front-view layout drawing (DXF) at rebound,
//! rest and bound, re-read and compared with the solved joints; and, with
//! `[suspension.solids]`, every part of the 3D layout as STEP and STL.

use super::solids::{extruded_part, Placement};
use crate::design::{Design, Step, SuspensionDesign};
use crate::error::{Error, Result};
use crate::export::dxf::{self, DxfDocument};
use crate::export::OutputSet;
use crate::geometry::arcfit::BulgePolyline;
use crate::math::tol;
use crate::pipeline::analysis::{Analysis, Check};
use crate::pipeline::Part;
use crate::suspension::layout::{layout, Cylinder};
use crate::suspension::{Pose, Suspension};
use std::collections::BTreeMap;

/// Path of the layout drawing.
pub const LAYOUT_DXF: &str = "dxf/suspension-layout.dxf";

/// The three poses drawn: (layer prefix, wheel-centre z).
fn drawn_poses(s: &SuspensionDesign) -> [(&'static str, f64); 3] {
    [
        ("REBOUND", s.travel[0]),
        ("REST", 0.0),
        ("BOUND", s.travel[1]),
    ]
}

fn draw_pose(
    doc: &mut DxfDocument,
    m: &Suspension,
    pose: &Pose,
    prefix: &str,
    eye_r: f64,
    tyre: [f64; 2],
) {
    let l = &m.linkage;
    for (b, body) in l.bodies.iter().enumerate() {
        if b == l.ground {
            continue;
        }
        let from = pose.points[body.points[0]];
        for &p in &body.points[1..] {
            doc.polyline(
                &format!("{prefix}-LINKS"),
                &BulgePolyline::line(from, pose.points[p]),
                false,
            );
        }
    }
    for j in &l.joints {
        doc.polyline(
            &format!("{prefix}-JOINTS"),
            &BulgePolyline::circle(pose.points[j.point], eye_r),
            true,
        );
    }
    // The tyre's front view: a rectangle about the wheel plane.
    let (c, n) = (
        pose.points[m.roles.wheel_centre],
        pose.points[m.roles.contact],
    );
    let w = [c[0] - n[0], c[1] - n[1]];
    let wl = w[0].hypot(w[1]);
    let (up, side) = ([w[0] / wl, w[1] / wl], [w[1] / wl, -w[0] / wl]);
    let (h, half) = (0.5 * tyre[0], 0.5 * tyre[1]);
    let corner = |a: f64, b: f64| {
        [
            c[0] + a * side[0] + b * up[0],
            c[1] + a * side[1] + b * up[1],
        ]
    };
    doc.polyline(
        &format!("{prefix}-TYRE"),
        &BulgePolyline {
            points: vec![
                corner(-half, -h),
                corner(half, -h),
                corner(half, h),
                corner(-half, h),
            ],
            bulges: vec![0.0; 4],
        },
        true,
    );
}

fn solve_error(design: &Design, field: &'static str, z: f64) -> Error {
    design.error_at(
        &[Step::Key("suspension"), Step::Key(field)],
        format!("a pose at wheel-centre z = {z} mm the linkage does not reach"),
        "a pose inside the travel the mechanism reaches",
    )
}

/// Write the layout drawing and the solids; push their checks and parts.
pub fn build(
    design: &Design,
    analysis: &Analysis,
    files: &mut OutputSet,
    parts: &mut Vec<Part>,
    checks: &mut Vec<Check>,
) -> Result<()> {
    let (Some(s), Some(sa)) = (&design.suspension, &analysis.suspension) else {
        return Ok(());
    };
    let m = &s.mechanism;
    let zs: Vec<f64> = drawn_poses(s).iter().map(|p| p.1).collect();
    let poses = m
        .newton_at_z(&zs)
        .map_err(|_| solve_error(design, "travel_mm", s.travel[1]))?;
    let eye_r = s
        .solids
        .as_ref()
        .map_or(25.0, |x| 0.5 * x.sizes.eye_diameter);
    let tyre = [design.vehicle.tyre_diameter, design.vehicle.tyre_width];
    let mut doc = DxfDocument::new();
    for ((prefix, _), pose) in drawn_poses(s).iter().zip(&poses) {
        draw_pose(&mut doc, m, pose, prefix, eye_r, tyre);
    }
    let bytes = doc.to_bytes()?;
    // Re-read: every joint circle's centre must be the solved joint.
    let read = dxf::read(&bytes, LAYOUT_DXF)?;
    let mut worst: f64 = 0.0;
    let mut found = 0;
    for ((prefix, _), pose) in drawn_poses(s).iter().zip(&poses) {
        let layer = format!("{prefix}-JOINTS");
        let circles: Vec<[f64; 2]> = read
            .polylines
            .iter()
            .filter(|p| p.layer == layer && p.closed && p.polyline.points.len() == 2)
            .map(|p| {
                let (a, b) = (p.polyline.points[0], p.polyline.points[1]);
                [0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1])]
            })
            .collect();
        found += circles.len();
        for (j, c) in m.linkage.joints.iter().zip(&circles) {
            let p = pose.points[j.point];
            worst = worst.max((p[0] - c[0]).hypot(p[1] - c[1]));
        }
    }
    let expected = 3 * m.linkage.joints.len();
    checks.push(Check::at_most(
        "suspension-layout-dxf".into(),
        format!("{LAYOUT_DXF}: re-read joint circles at rebound, rest and bound against the solved joints ({found} of {expected} circles)"),
        if found == expected { worst } else { f64::INFINITY },
        tol::ROUTES_AGREE,
        "mm",
    ));
    files.add(LAYOUT_DXF, bytes);
    parts.push(Part {
        id: "suspension-layout".into(),
        kind: "suspension-layout",
        files: BTreeMap::from([("dxf", LAYOUT_DXF.to_string())]),
        properties: serde_json::json!({
            "frame": "hardpoint frame (thesis front view): y lateral, z up, mm",
            "poses_mm": zs,
            "joints": m.linkage.joints.len(),
        }),
    });
    let Some(solids) = &s.solids else {
        return Ok(());
    };
    let pose = m
        .newton_at_z(&[solids.pose])
        .map_err(|_| solve_error(design, "solids", solids.pose))?
        .remove(0);
    let range = sa.spring_range();
    let cylinders = layout(m, &pose, &solids.sizes, range)
        .map_err(|e| crate::pipeline::analysis::suspension::layout_error(design, &e))?;
    for c in &cylinders {
        solid_part(c, files, parts, checks)?;
    }
    Ok(())
}

/// One cylinder's STEP and STL, placed along its axis.
fn solid_part(
    c: &Cylinder,
    files: &mut OutputSet,
    parts: &mut Vec<Part>,
    checks: &mut Vec<Check>,
) -> Result<()> {
    let length = c.length();
    let d = [
        c.end[0] - c.start[0],
        c.end[1] - c.start[1],
        c.end[2] - c.start[2],
    ];
    let z = [d[0] / length, d[1] / length, d[2] / length];
    let helper = if z[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let x = {
        let dot = helper[0] * z[0] + helper[1] * z[1] + helper[2] * z[2];
        let v = [
            helper[0] - dot * z[0],
            helper[1] - dot * z[1],
            helper[2] - dot * z[2],
        ];
        let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
        [v[0] / n, v[1] / n, v[2] / n]
    };
    let y = [
        z[1] * x[2] - z[2] * x[1],
        z[2] * x[0] - z[0] * x[2],
        z[0] * x[1] - z[1] * x[0],
    ];
    let placement = Placement {
        axes: [x, y, z],
        origin: c.start,
    };
    let outline = BulgePolyline::circle([0.0, 0.0], c.outer_radius);
    let hole = BulgePolyline::circle([0.0, 0.0], c.inner_radius).reversed();
    let holes: Vec<&BulgePolyline> = if c.inner_radius > 0.0 {
        vec![&hole]
    } else {
        Vec::new()
    };
    let (step, stl) = extruded_part(
        &c.id,
        &outline,
        &holes,
        length,
        Some(&placement),
        files,
        checks,
    )?;
    parts.push(Part {
        id: c.id.clone(),
        kind: c.kind.id(),
        files: BTreeMap::from([("step", step), ("stl", stl)]),
        properties: serde_json::json!({
            "frame": "ISO 8855: x forward, y left, z up (y = -y of the hardpoint frame), mm",
            "axis_start_mm": c.start,
            "axis_end_mm": c.end,
            "length_mm": length,
            "outer_diameter_mm": 2.0 * c.outer_radius,
            "inner_diameter_mm": 2.0 * c.inner_radius,
        }),
    });
    Ok(())
}
