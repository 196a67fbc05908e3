//! The suspension's comparisons with the thesis: Table 5.4 (rebound, rest,
//! bound), Tables 5.7-5.10 (the road input at t = 0, pi/2, pi), eqs 5.32-5.34
//! and the lateral-motion claim of section 4.4.
//!
//! Our figures come from the Table 4.5 hardpoints, which the thesis rounded
//! to 1 mm while it computed with the rounded link lengths of Tables 5.1-5.3
//! (220, 190, 210, 483.04, 423.03): |AC| is 220.27 from the hardpoints. The
//! tolerances are set for that rounding (largest differences it causes on
//! the template: 0.18 deg, 1.12 mm); the thesis' own arithmetic is checked
//! separately, with its printed lengths, to its printed digits.

use super::{row, Row};
use crate::design::{SuspensionDesign, ThesisTable};
use crate::pipeline::analysis::SuspensionAnalysis;
use crate::suspension::closed_form::CarriageRocker;

const ANGLE_TOL: f64 = 0.2;
const POSITION_TOL: f64 = 1.5;
const LENGTH_TOL: f64 = 0.5;
const ROUNDING: &str =
    "Table 4.5 hardpoints are rounded to 1 mm; the thesis computed with its rounded link lengths";

/// Table 5.4, theory rows: per pose theta1, theta2, theta9, YM, ZM, YE, ZE, s.
const TABLE_5_4: [(&str, [f64; 8]); 3] = [
    (
        "rebound",
        [
            249.09, 209.18, 274.34, -1017.50, -250.05, -517.40, 18.85, 483.54,
        ],
    ),
    (
        "rest",
        [
            260.60, 182.96, 277.67, -1050.00, 0.00, -498.68, 90.153, 414.56,
        ],
    ),
    (
        "bound",
        [
            254.71, 159.08, 277.89, -1033.00, 250.05, -508.52, 172.64, 331.49,
        ],
    ),
];

/// Table 5.7 (developed program): links 1, 2, 3 at t = 0, pi/2, pi:
/// (theta deg, omega deg/s, epsilon deg/s^2).
const TABLE_5_7: [(&str, [[f64; 3]; 3]); 3] = [
    (
        "A-C",
        [
            [249.097, 0.0, 21.390],
            [260.600, 2.744, -16.495],
            [254.704, 0.0, 15.645],
        ],
    ),
    (
        "C-E-H",
        [
            [209.174, 0.0, -30.547],
            [182.957, -24.070, 1.559],
            [159.083, 0.0, 23.937],
        ],
    ),
    (
        "G-E",
        [
            [335.184, 0.0, 17.778],
            [355.398, 21.348, 1.388],
            [378.210, 0.0, -25.849],
        ],
    ),
];

/// Table 5.8: Ls (mm), vLs (mm/s), aLs (mm/s^2) at t = 0, pi/2, pi.
const TABLE_5_8: [[f64; 3]; 3] = [
    [483.527, 0.0, -56.902],
    [414.556, -76.455, -10.499],
    [331.509, 0.0, 93.207],
];

/// Tables 5.9 / 5.10: mass-centre velocity at t = pi/2 and acceleration at
/// t = 0, pi/2, pi of bodies C1 (A-C), C2 (C-E-H), C3 (G-E), C4 (C-D), C7
/// (knuckle), mm/s and mm/s^2 (y, z).
/// (label, body points, velocity at pi/2, accelerations at 0, pi/2, pi).
type CentreRow = (&'static str, &'static str, [f64; 2], [[f64; 2]; 3]);

const TABLE_5_9_10: [CentreRow; 5] = [
    (
        "C1",
        "A-C",
        [5.198, -0.860],
        [[38.363, -14.652], [-31.202, 5.421], [28.973, -7.924]],
    ),
    (
        "C2",
        "C-E-H",
        [3.893, 124.140],
        [[-1.240, 110.348], [-9.109, 5.421], [13.200, -132.924]],
    ),
    (
        "C3",
        "G-E",
        [3.139, 38.995],
        [[13.674, 29.571], [-14.325, 3.704], [14.803, -44.998]],
    ),
    (
        "C4",
        "C-D",
        [10.395, -1.721],
        [[76.726, -29.304], [-62.403, 10.842], [57.946, -15.848]],
    ),
    (
        "C7",
        "knuckle",
        [-2.608, 250.000],
        [[-79.206, 250.000], [44.185, 0.000], [-31.546, -250.000]],
    ),
];

fn body_by_points(s: &SuspensionDesign, key: &str) -> Option<usize> {
    let l = &s.mechanism.linkage;
    if key == "knuckle" {
        return Some(s.mechanism.roles.knuckle);
    }
    let want: Vec<&str> = key.split('-').collect();
    l.bodies.iter().position(|b| {
        b.points.len() == want.len()
            && b.points
                .iter()
                .all(|&p| want.contains(&l.points[p].name.as_str()))
    })
}

/// Rows for the thesis table the design names (none without one).
pub(super) fn rows(s: &SuspensionDesign, a: &SuspensionAnalysis) -> Vec<Row> {
    let mut rows = match s.thesis_table {
        Some(ThesisTable::Final) => final_rows(s, a),
        Some(t) => concept_rows(s, a, t),
        None => Vec::new(),
    };
    rows.extend(claim_rows(s, a));
    rows
}

/// The "main lengths" row of Tables 4.2-4.4 against the hardpoints, and
/// the second concept's lateral motion (section 4.3.2: "around 58 mm").
fn concept_rows(s: &SuspensionDesign, a: &SuspensionAnalysis, table: ThesisTable) -> Vec<Row> {
    let l = &s.mechanism.linkage;
    let printed = match table {
        ThesisTable::LongerUnequal => [500.0, 650.0, 270.0, 325.0],
        ThesisTable::ShorterUnequal => [350.0, 500.0, 270.0, 250.0],
        ThesisTable::Equal => [600.0, 600.0, 175.0, 300.0],
        ThesisTable::Final => return Vec::new(),
    };
    let mut rows = Vec::new();
    for ((from, to), want) in [("A", "C"), ("B", "D"), ("C", "D"), ("B", "E")]
        .into_iter()
        .zip(printed)
    {
        let (Some(p), Some(q)) = (l.point(from), l.point(to)) else {
            continue;
        };
        let (p, q) = (l.points[p].at, l.points[q].at);
        let got = (p[0] - q[0]).hypot(p[1] - q[1]);
        let mut r = row(
            &format!(
                "t{}-length-{}{}",
                table.id(),
                from.to_lowercase(),
                to.to_lowercase()
            ),
            match table {
                ThesisTable::LongerUnequal => "Table 4.2",
                ThesisTable::ShorterUnequal => "Table 4.3",
                _ => "Table 4.4",
            },
            &format!("main length {from}{to} against the hardpoints"),
            want,
            got,
            1.0,
            "mm",
            "hardpoints rounded to 1 mm",
        );
        if table == ThesisTable::LongerUnequal && from == "C" {
            r.explained = Some(format!(
                "Table 4.2 prints C at y = -767, which makes AC 491.6 and CD 272.6 mm ({from}{to} = {got:.1}); y = -776.3 would give AC = 500.0 and CD = 270.0 mm, both as printed, so -767 looks like transposed digits. The design keeps the printed point"
            ));
        }
        if table == ThesisTable::LongerUnequal && from == "A" && to == "C" {
            r.explained = Some(format!(
                "Table 4.2 prints C at y = -767, which makes AC {got:.1} mm; y = -776.3 would give AC = 500.0 and CD = 270.0 mm (both printed), so -767 looks like transposed digits. The design keeps the printed point"
            ));
        }
        rows.push(r);
    }
    if table == ThesisTable::Equal {
        for (side, got) in [("rebound", a.lateral.0), ("bound", a.lateral.1)] {
            let mut r = row(
                &format!("s4.3.2-lateral-{side}"),
                "section 4.3.2",
                &format!("largest lateral wheel-centre motion, rest to {side} (\"around 58 mm\")"),
                58.0,
                got,
                3.0,
                "mm",
                "read by the thesis from Fig 4.16",
            );
            r.explained = Some(format!(
                "Table 4.4 puts the arms below level at rest (C rises 250 mm from z = -171 to 79, A is at 85), so the wheel moves {:.1} mm out in rebound but {:.1} mm in bound; the thesis quotes one rounded figure for both",
                a.lateral.0, a.lateral.1
            ));
            rows.push(r);
        }
    }
    rows
}

/// Section 4.4: the final design's lateral motion against the equal-arm
/// concept's (45 % less in rebound, 72.6 % less in bound).
fn claim_rows(s: &SuspensionDesign, a: &SuspensionAnalysis) -> Vec<Row> {
    let (Some(b), Some(bd)) = (&a.baseline, &s.baseline) else {
        return Vec::new();
    };
    if s.thesis_table != Some(ThesisTable::Final)
        || bd.suspension.thesis_table != Some(ThesisTable::Equal)
    {
        return Vec::new();
    }
    [("rebound", 45.0, a.lateral.0, b.lateral.0), ("bound", 72.6, a.lateral.1, b.lateral.1)]
        .into_iter()
        .map(|(side, want, ours, theirs)| {
            let mut r = row(
                &format!("s4.4-less-lateral-{side}"),
                "section 4.4",
                &format!("lateral wheel-centre motion, rest to {side}: reduction against the equal-arm concept ({ours:.1} mm against {theirs:.1} mm)"),
                want,
                100.0 * (1.0 - ours / theirs),
                2.0,
                "%",
                "the thesis read both curves from Fig 4.20",
            );
            r.explained = Some(format!(
                "the thesis' {want} % implies {:.1} mm for the equal-arm concept; its Table 4.4 hardpoints give {theirs:.1} mm (our final design: {ours:.1} mm)",
                ours / (1.0 - want / 100.0)
            ));
            r
        })
        .collect()
}

/// Rows for the final design (Table 4.5 hardpoints).
fn final_rows(s: &SuspensionDesign, a: &SuspensionAnalysis) -> Vec<Row> {
    let m = &s.mechanism;
    let mut rows = Vec::new();
    let Some(mech) = &m.closed else { return rows };
    let angle = |name: &str| m.roles.angles.iter().position(|x| x.name == name);
    let (Some(t1), Some(t2), Some(t9)) = (angle("theta1"), angle("theta2"), angle("theta9")) else {
        return rows;
    };
    let centre = m.roles.wheel_centre;
    let spring_end = m.roles.spring.map(|[e, _]| e);
    for ((pose_name, want), (pose, fig)) in TABLE_5_4.iter().zip(&a.drive) {
        let deg = |k: usize| pose.angles[k].to_degrees();
        let mut got = vec![
            deg(t1),
            deg(t2),
            deg(t9),
            pose.points[centre][0],
            pose.points[centre][1],
        ];
        if let Some(e) = spring_end {
            got.extend([pose.points[e][0], pose.points[e][1]]);
        }
        got.push(fig.spring_length.unwrap_or(f64::NAN));
        let names = ["theta1", "theta2", "theta9", "YM", "ZM", "YE", "ZE", "s"];
        for (k, (&w, &g)) in want.iter().zip(&got).enumerate() {
            let (tol, unit) = if k < 3 {
                (ANGLE_TOL, "deg")
            } else if k == 7 {
                (LENGTH_TOL, "mm")
            } else {
                (POSITION_TOL, "mm")
            };
            rows.push(row(
                &format!("t5.4-{pose_name}-{}", names[k].to_lowercase()),
                "Table 5.4",
                &format!(
                    "{} at {pose_name} (theta3 = {:.2} deg)",
                    names[k],
                    pose.angles[m.roles.drive].to_degrees()
                ),
                w,
                g,
                tol,
                unit,
                ROUNDING,
            ));
        }
        rows.push(row(
            &format!("t5.4-{pose_name}-camber"),
            "Table 5.4",
            &format!("camber at {pose_name}"),
            0.0,
            fig.camber.to_degrees(),
            1e-9,
            "deg",
            "both parallelograms keep the knuckle upright",
        ));
    }
    rows.extend(printed_length_rows(s, mech));
    if let (Some(inst), Some(closed)) = (a.instants.get(..3), &a.closed_instants) {
        let times = ["t=0", "t=pi/2", "t=pi"];
        for (key, per_t) in TABLE_5_7 {
            let Some(b) = body_by_points(s, key) else {
                continue;
            };
            let Some(slot) = m.linkage.slot[b] else {
                continue;
            };
            for (k, want) in per_t.iter().enumerate() {
                let got = &inst[k].bodies[slot];
                for (q, (w, g, unit, tol)) in [
                    (want[0], got.angle.to_degrees(), "deg", ANGLE_TOL),
                    (
                        want[1],
                        got.omega.to_degrees(),
                        "deg/s",
                        0.03 * want[1].abs().max(1.0),
                    ),
                    (
                        want[2],
                        got.epsilon.to_degrees(),
                        "deg/s^2",
                        0.06 * want[2].abs().max(1.0),
                    ),
                ]
                .into_iter()
                .enumerate()
                {
                    rows.push(row(
                        &format!("t5.7-{}-{}-{}", key.to_lowercase(), ["theta", "omega", "epsilon"][q], k),
                        "Table 5.7",
                        &format!("{} of link {key} at {}", ["angle", "angular velocity", "angular acceleration"][q], times[k]),
                        w,
                        g,
                        tol,
                        unit,
                        "road input eq 5.62; tolerance: hardpoint rounding (rates scale with the link-length ratios)",
                    ));
                }
            }
        }
        for (k, want) in TABLE_5_8.iter().enumerate() {
            let Some([l, v, acc]) = inst[k].spring else {
                continue;
            };
            for (q, (w, g, unit, tol)) in [
                (want[0], l, "mm", LENGTH_TOL),
                (want[1], v, "mm/s", 0.03 * want[1].abs().max(1.0)),
                (want[2], acc, "mm/s^2", 0.06 * want[2].abs().max(1.0)),
            ]
            .into_iter()
            .enumerate()
            {
                rows.push(row(
                    &format!("t5.8-{}-{k}", ["ls", "vls", "als"][q]),
                    "Table 5.8",
                    &format!("spring-damper {} at {}", ["Ls", "vLs", "aLs"][q], times[k]),
                    w,
                    g,
                    tol,
                    unit,
                    "road input eq 5.62; tolerance: hardpoint rounding",
                ));
            }
            let c = &closed[k];
            rows.push(row(
                &format!("routes-spring-rate-{k}"),
                "eqs 5.38, 5.45",
                &format!(
                    "vLs by eq 5.38 minus vLs by the Newton velocity equations at {}",
                    times[k]
                ),
                0.0,
                c.spring[1] - v,
                1e-6,
                "mm/s",
                "the two routes must agree",
            ));
        }
        for (label, key, v_rest, accs) in TABLE_5_9_10 {
            let Some(b) = body_by_points(s, key) else {
                continue;
            };
            let Some(slot) = m.linkage.slot[b] else {
                continue;
            };
            let got = &inst[1].bodies[slot].velocity;
            let speed = v_rest[0].hypot(v_rest[1]);
            for (axis, (w, g)) in v_rest.iter().zip(got).enumerate() {
                rows.push(row(
                    &format!("t5.9-{}-v{}", label.to_lowercase(), ["y", "z"][axis]),
                    "Table 5.9",
                    &format!("mass-centre velocity v{} of {label} ({key}) at t=pi/2", ["y", "z"][axis]),
                    *w,
                    *g,
                    0.03 * w.abs() + 0.002 * speed,
                    "mm/s",
                    "mass centres at the midpoint of each body's farthest points; tolerance: 3 % of the component plus 0.2 % of the speed (a 0.1 deg turn of the path, from hardpoint rounding)",
                ));
            }
            for (k, acc) in accs.iter().enumerate() {
                let got = &inst[k].bodies[slot].acceleration;
                for (axis, (w, g)) in acc.iter().zip(got).enumerate() {
                    rows.push(row(
                        &format!("t5.10-{}-a{}-{k}", label.to_lowercase(), ["y", "z"][axis]),
                        "Table 5.10",
                        &format!(
                            "mass-centre acceleration a{} of {label} ({key}) at {}",
                            ["y", "z"][axis],
                            times[k]
                        ),
                        *w,
                        *g,
                        0.06 * w.abs().max(10.0),
                        "mm/s^2",
                        "tolerance: hardpoint rounding",
                    ));
                }
            }
        }
    }
    rows.extend(kingpin_rows(s, a));
    rows.push(row(
        "s4.4-lateral-bound",
        "section 4.4",
        "largest lateral wheel-centre motion, rest to bound (\"up to 17 mm\")",
        17.0,
        a.lateral.1,
        0.5,
        "mm",
        "the thesis rounds up",
    ));
    rows
}

/// Table 5.4 by the thesis' own route: eqs 5.17, 5.23, 5.28-5.30 with the
/// printed lengths of Tables 5.1/5.2 (r1 = 220, r2 = 190, r3 = 210,
/// r4 = 483.04, r8 = 423.03, theta8 = 68.65 deg; theta4 from the hardpoints).
fn printed_length_rows(s: &SuspensionDesign, mech: &CarriageRocker) -> Vec<Row> {
    let m = &s.mechanism;
    let printed = mech.with_lengths(
        [220.0, 190.0, 210.0, 483.04],
        423.03,
        68.65f64.to_radians(),
        600.0,
    );
    let mut rows = Vec::new();
    let e = m.linkage.point("E");
    for ((pose_name, want), &theta3) in TABLE_5_4.iter().zip(&s.drive_poses) {
        let Some(p) = printed.pose(&m.linkage, theta3) else {
            continue;
        };
        let deg = |x: f64| x.to_degrees().rem_euclid(360.0);
        let mut got = vec![
            (0, deg(p.theta[0])),
            (1, deg(p.theta[1])),
            (2, deg(p.theta[3])),
            (7, p.spring_length),
        ];
        if let Some(e) = e {
            got.extend([(5, p.points[e][0]), (6, p.points[e][1])]);
        }
        for (k, g) in got {
            let name = ["theta1", "theta2", "theta9", "YM", "ZM", "YE", "ZE", "s"][k];
            let tol = if k < 3 { 0.015 } else { 0.025 };
            rows.push(row(
                &format!("t5.4-printed-{pose_name}-{}", name.to_lowercase()),
                "Table 5.4",
                &format!("{name} at {pose_name}, thesis route with its printed link lengths"),
                want[k],
                g,
                tol,
                if k < 3 { "deg" } else { "mm" },
                "reproduces the thesis' arithmetic to its printed digits",
            ));
        }
    }
    rows
}

/// Eqs 5.32, 5.33 and the kingpin axis J-K.
fn kingpin_rows(s: &SuspensionDesign, a: &SuspensionAnalysis) -> Vec<Row> {
    let m = &s.mechanism;
    let l = &m.linkage;
    let mut rows = Vec::new();
    let (Some(h), Some(i), Some([j, k])) = (l.point("H"), l.point("I"), m.roles.kingpin) else {
        return rows;
    };
    let p = |x: usize| l.points[x].at;
    let printed = (((p(k)[0] - p(i)[0]) - (p(j)[0] - p(h)[0])) / (p(i)[1] - p(h)[1]))
        .atan()
        .to_degrees();
    rows.push(row(
        "eq5.32-sigma-printed",
        "eq 5.32",
        "kingpin inclination by eq 5.32 as printed (uses zI - zH as the axis height)",
        12.28,
        printed,
        0.005,
        "deg",
        "eq 5.32 evaluated on the Table 4.5 hardpoints",
    ));
    let rest = &a.sweep.rest;
    let true_sigma = m.kingpin_inclination(rest).unwrap_or(f64::NAN).to_degrees();
    let mut r = row(
        "eq5.32-sigma-axis",
        "eq 5.32",
        "kingpin inclination of the axis J-K",
        12.28,
        true_sigma,
        0.005,
        "deg",
        "",
    );
    r.explained = Some(format!(
        "eq 5.32 divides by zI - zH = {:.0} mm, but J-K spans {:.0} mm in z; the axis through J and K is inclined {true_sigma:.2} deg",
        p(i)[1] - p(h)[1],
        p(j)[1] - p(k)[1]
    ));
    rows.push(r);
    let offset = m.kingpin_offset(rest).unwrap_or(f64::NAN);
    let mut r = row(
        "eq5.33-kingpin-offset",
        "eq 5.33",
        "kingpin offset at the ground (contact point outboard of the axis: positive)",
        0.9,
        offset,
        0.05,
        "mm",
        "",
    );
    r.explained = Some(format!(
        "the thesis' 0.9 mm follows from sigma = 12.28 deg (eq 5.32); the axis through J and K meets the ground {offset:.2} mm inboard of the contact point (eq 5.33 as printed gives -0.9 with its signs)"
    ));
    rows.push(r);
    rows
}
