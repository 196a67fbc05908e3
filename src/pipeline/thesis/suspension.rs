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

use super::{row, Reference, Row};
use crate::design::{SuspensionDesign, ThesisTable};
use crate::pipeline::analysis::SuspensionAnalysis;
use crate::suspension::carriage_rocker::CarriageRocker;
use crate::suspension::motion::{ClosedInstant, Instant};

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

/// How closely a computed value must match a printed one.
#[derive(Clone, Copy)]
enum Allowance {
    /// A fixed allowance in the column's unit.
    Fixed(f64),
    /// `fraction` of the printed value's magnitude, but of at least `floor`.
    Relative { fraction: f64, floor: f64 },
}

impl Allowance {
    /// The allowed |deviation| from the printed value `thesis`.
    fn of(self, thesis: f64) -> f64 {
        match self {
            Allowance::Fixed(t) => t,
            Allowance::Relative { fraction, floor } => fraction * thesis.abs().max(floor),
        }
    }
}

/// One column of a thesis table: its key in row ids, its name in the
/// quantity, unit and allowance.
struct Column {
    key: &'static str,
    name: &'static str,
    unit: &'static str,
    allowance: Allowance,
}

/// Rates scale with the link-length ratios, so their hardpoint-rounding
/// allowance is relative: velocities 3 %, accelerations 6 % (of at least 1).
const RATE_ALLOWANCE: Allowance = Allowance::Relative {
    fraction: 0.03,
    floor: 1.0,
};
const ACCELERATION_ALLOWANCE: Allowance = Allowance::Relative {
    fraction: 0.06,
    floor: 1.0,
};

/// Table 5.4's columns, in [`TABLE_5_4`]'s order.
const TABLE_5_4_COLUMNS: [Column; 8] = [
    Column {
        key: "theta1",
        name: "theta1",
        unit: "deg",
        allowance: Allowance::Fixed(ANGLE_TOL),
    },
    Column {
        key: "theta2",
        name: "theta2",
        unit: "deg",
        allowance: Allowance::Fixed(ANGLE_TOL),
    },
    Column {
        key: "theta9",
        name: "theta9",
        unit: "deg",
        allowance: Allowance::Fixed(ANGLE_TOL),
    },
    Column {
        key: "ym",
        name: "YM",
        unit: "mm",
        allowance: Allowance::Fixed(POSITION_TOL),
    },
    Column {
        key: "zm",
        name: "ZM",
        unit: "mm",
        allowance: Allowance::Fixed(POSITION_TOL),
    },
    Column {
        key: "ye",
        name: "YE",
        unit: "mm",
        allowance: Allowance::Fixed(POSITION_TOL),
    },
    Column {
        key: "ze",
        name: "ZE",
        unit: "mm",
        allowance: Allowance::Fixed(POSITION_TOL),
    },
    Column {
        key: "s",
        name: "s",
        unit: "mm",
        allowance: Allowance::Fixed(LENGTH_TOL),
    },
];

/// Allowance of Table 5.4 by the thesis' own route (its printed lengths):
/// its printed digits, angles then lengths.
const PRINTED_ROUTE_TOL: (f64, f64) = (0.015, 0.025);

/// Table 5.4: the knuckle stays upright, so camber is zero at every pose.
const CAMBER_TOL: f64 = 1e-9;

/// Table 5.7's columns, in [`TABLE_5_7`]'s order.
const TABLE_5_7_COLUMNS: [Column; 3] = [
    Column {
        key: "theta",
        name: "angle",
        unit: "deg",
        allowance: Allowance::Fixed(ANGLE_TOL),
    },
    Column {
        key: "omega",
        name: "angular velocity",
        unit: "deg/s",
        allowance: RATE_ALLOWANCE,
    },
    Column {
        key: "epsilon",
        name: "angular acceleration",
        unit: "deg/s^2",
        allowance: ACCELERATION_ALLOWANCE,
    },
];

/// Table 5.8's columns, in [`TABLE_5_8`]'s order.
const TABLE_5_8_COLUMNS: [Column; 3] = [
    Column {
        key: "ls",
        name: "Ls",
        unit: "mm",
        allowance: Allowance::Fixed(LENGTH_TOL),
    },
    Column {
        key: "vls",
        name: "vLs",
        unit: "mm/s",
        allowance: RATE_ALLOWANCE,
    },
    Column {
        key: "als",
        name: "aLs",
        unit: "mm/s^2",
        allowance: ACCELERATION_ALLOWANCE,
    },
];

/// Table 5.10's allowance: 6 % of the component, of at least 10 mm/s^2.
const TABLE_5_10_ALLOWANCE: Allowance = Allowance::Relative {
    fraction: 0.06,
    floor: 10.0,
};

/// The times of Tables 5.7-5.10's columns.
const ROAD_TIMES: [&str; 3] = ["t=0", "t=pi/2", "t=pi"];

const TABLE_5_7_NOTE: &str =
    "road input eq 5.62; tolerance: hardpoint rounding (rates scale with the link-length ratios)";
const TABLE_5_8_NOTE: &str = "road input eq 5.62; tolerance: hardpoint rounding";
const TABLE_5_9_NOTE: &str = "mass centres at the midpoint of each body's farthest points; tolerance: 3 % of the component plus 0.2 % of the speed (a 0.1 deg turn of the path, from hardpoint rounding)";

/// The Newton route's spring rate must equal eq 5.38's.
const ROUTES_TOL: f64 = 1e-6;

/// Tables 4.2-4.4: each concept's printed main lengths AC, BD, CD, BE, mm.
struct ConceptLengths {
    table: ThesisTable,
    source: &'static str,
    lengths: [f64; 4],
}

const CONCEPT_LENGTHS: [ConceptLengths; 3] = [
    ConceptLengths {
        table: ThesisTable::LongerUnequal,
        source: "Table 4.2",
        lengths: [500.0, 650.0, 270.0, 325.0],
    },
    ConceptLengths {
        table: ThesisTable::ShorterUnequal,
        source: "Table 4.3",
        lengths: [350.0, 500.0, 270.0, 250.0],
    },
    ConceptLengths {
        table: ThesisTable::Equal,
        source: "Table 4.4",
        lengths: [600.0, 600.0, 175.0, 300.0],
    },
];

/// The main lengths' end points, in [`ConceptLengths::lengths`]' order.
const MAIN_LENGTHS: [(&str, &str); 4] = [("A", "C"), ("B", "D"), ("C", "D"), ("B", "E")];

/// The concepts' hardpoints are rounded to 1 mm.
const MAIN_LENGTH_TOL: f64 = 1.0;

/// Section 4.3.2: the equal-arm concept's lateral wheel-centre motion,
/// rebound then bound.
const EQUAL_ARM_LATERAL: [Reference; 2] = [
    Reference {
        id: "s4.3.2-lateral-rebound",
        source: "section 4.3.2",
        quantity: "largest lateral wheel-centre motion, rest to rebound (\"around 58 mm\")",
        thesis: 58.0,
        tolerance: 3.0,
        unit: "mm",
        note: "read by the thesis from Fig 4.16",
    },
    Reference {
        id: "s4.3.2-lateral-bound",
        source: "section 4.3.2",
        quantity: "largest lateral wheel-centre motion, rest to bound (\"around 58 mm\")",
        thesis: 58.0,
        tolerance: 3.0,
        unit: "mm",
        note: "read by the thesis from Fig 4.16",
    },
];

/// Section 4.4: the final design's lateral motion against the equal-arm
/// concept's, rebound then bound (the quantity gets both motions).
const LATERAL_REDUCTION: [Reference; 2] = [
    Reference {
        id: "s4.4-less-lateral-rebound",
        source: "section 4.4",
        quantity:
            "lateral wheel-centre motion, rest to rebound: reduction against the equal-arm concept",
        thesis: 45.0,
        tolerance: 2.0,
        unit: "%",
        note: "the thesis read both curves from Fig 4.20",
    },
    Reference {
        id: "s4.4-less-lateral-bound",
        source: "section 4.4",
        quantity:
            "lateral wheel-centre motion, rest to bound: reduction against the equal-arm concept",
        thesis: 72.6,
        tolerance: 2.0,
        unit: "%",
        note: "the thesis read both curves from Fig 4.20",
    },
];

/// Section 4.4: the final design's lateral motion in bound.
const FINAL_LATERAL_BOUND: Reference = Reference {
    id: "s4.4-lateral-bound",
    source: "section 4.4",
    quantity: "largest lateral wheel-centre motion, rest to bound (\"up to 17 mm\")",
    thesis: 17.0,
    tolerance: 0.5,
    unit: "mm",
    note: "the thesis rounds up",
};

/// Eqs 5.32/5.33: kingpin inclination as printed, of the axis J-K, and the
/// kingpin offset at the ground.
const KINGPIN: [Reference; 3] = [
    Reference {
        id: "eq5.32-sigma-printed",
        source: "eq 5.32",
        quantity: "kingpin inclination by eq 5.32 as printed (uses zI - zH as the axis height)",
        thesis: 12.28,
        tolerance: 0.005,
        unit: "deg",
        note: "eq 5.32 evaluated on the Table 4.5 hardpoints",
    },
    Reference {
        id: "eq5.32-sigma-axis",
        source: "eq 5.32",
        quantity: "kingpin inclination of the axis J-K",
        thesis: 12.28,
        tolerance: 0.005,
        unit: "deg",
        note: "",
    },
    Reference {
        id: "eq5.33-kingpin-offset",
        source: "eq 5.33",
        quantity: "kingpin offset at the ground (contact point outboard of the axis: positive)",
        thesis: 0.9,
        tolerance: 0.05,
        unit: "mm",
        note: "",
    },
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
    let Some(concept) = CONCEPT_LENGTHS.iter().find(|c| c.table == table) else {
        return Vec::new();
    };
    let mut rows = Vec::new();
    for ((from, to), want) in MAIN_LENGTHS.into_iter().zip(concept.lengths) {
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
            concept.source,
            &format!("main length {from}{to} against the hardpoints"),
            want,
            got,
            MAIN_LENGTH_TOL,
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
        let why = format!(
            "Table 4.4 puts the arms below level at rest (C rises 250 mm from z = -171 to 79, A is at 85), so the wheel moves {:.1} mm out in rebound but {:.1} mm in bound; the thesis quotes one rounded figure for both",
            a.lateral.0, a.lateral.1
        );
        for (r, got) in EQUAL_ARM_LATERAL.iter().zip([a.lateral.0, a.lateral.1]) {
            rows.push(r.against(got).explained(why.clone()));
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
    let sides = [(a.lateral.0, b.lateral.0), (a.lateral.1, b.lateral.1)];
    LATERAL_REDUCTION
        .iter()
        .zip(sides)
        .map(|(r, (ours, theirs))| {
            let want = r.thesis;
            let mut row = r.against(100.0 * (1.0 - ours / theirs)).explained(format!(
                "the thesis' {want} % implies {:.1} mm for the equal-arm concept; its Table 4.4 hardpoints give {theirs:.1} mm (our final design: {ours:.1} mm)",
                ours / (1.0 - want / 100.0)
            ));
            row.quantity = format!("{} ({ours:.1} mm against {theirs:.1} mm)", r.quantity);
            row
        })
        .collect()
}

/// Rows for the final design (Table 4.5 hardpoints).
fn final_rows(s: &SuspensionDesign, a: &SuspensionAnalysis) -> Vec<Row> {
    let Some(mech) = &s.mechanism.closed else {
        return Vec::new();
    };
    let angle = |name: &str| s.mechanism.roles.angles.iter().position(|x| x.name == name);
    let (Some(t1), Some(t2), Some(t9)) = (angle("theta1"), angle("theta2"), angle("theta9")) else {
        return Vec::new();
    };
    let mut rows = table_5_4_rows(s, a, [t1, t2, t9]);
    rows.extend(printed_length_rows(s, mech));
    if let (Some(inst), Some(closed)) = (a.instants.get(..3), &a.closed_instants) {
        rows.extend(table_5_7_rows(s, inst));
        rows.extend(table_5_8_rows(inst, closed));
        rows.extend(table_5_9_10_rows(s, inst));
    }
    rows.extend(kingpin_rows(s, a));
    rows.push(FINAL_LATERAL_BOUND.against(a.lateral.1));
    rows
}

/// Table 5.4 at rebound, rest and bound from the hardpoints, and the
/// camber at each; `[t1, t2, t9]` index the angles theta1, theta2, theta9.
fn table_5_4_rows(
    s: &SuspensionDesign,
    a: &SuspensionAnalysis,
    [t1, t2, t9]: [usize; 3],
) -> Vec<Row> {
    let m = &s.mechanism;
    let mut rows = Vec::new();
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
        for ((&w, &g), col) in want.iter().zip(&got).zip(&TABLE_5_4_COLUMNS) {
            rows.push(row(
                &format!("t5.4-{pose_name}-{}", col.key),
                "Table 5.4",
                &format!(
                    "{} at {pose_name} (theta3 = {:.2} deg)",
                    col.name,
                    pose.angles[m.roles.drive].to_degrees()
                ),
                w,
                g,
                col.allowance.of(w),
                col.unit,
                ROUNDING,
            ));
        }
        rows.push(row(
            &format!("t5.4-{pose_name}-camber"),
            "Table 5.4",
            &format!("camber at {pose_name}"),
            0.0,
            fig.camber.to_degrees(),
            CAMBER_TOL,
            "deg",
            "both parallelograms keep the knuckle upright",
        ));
    }
    rows
}

/// The slot of the moving body whose points Tables 5.7-5.10 name by `key`.
fn slot_by_points(s: &SuspensionDesign, key: &str) -> Option<usize> {
    s.mechanism.linkage.slot[body_by_points(s, key)?]
}

/// Table 5.7: angle, angular velocity and acceleration of links A-C,
/// C-E-H and G-E at t = 0, pi/2, pi.
fn table_5_7_rows(s: &SuspensionDesign, inst: &[Instant]) -> Vec<Row> {
    let mut rows = Vec::new();
    for (key, per_t) in TABLE_5_7 {
        let Some(slot) = slot_by_points(s, key) else {
            continue;
        };
        for (k, want) in per_t.iter().enumerate() {
            let got = &inst[k].bodies[slot];
            let got = [
                got.angle.to_degrees(),
                got.omega.to_degrees(),
                got.epsilon.to_degrees(),
            ];
            for ((&w, g), col) in want.iter().zip(got).zip(&TABLE_5_7_COLUMNS) {
                rows.push(row(
                    &format!("t5.7-{}-{}-{}", key.to_lowercase(), col.key, k),
                    "Table 5.7",
                    &format!("{} of link {key} at {}", col.name, ROAD_TIMES[k]),
                    w,
                    g,
                    col.allowance.of(w),
                    col.unit,
                    TABLE_5_7_NOTE,
                ));
            }
        }
    }
    rows
}

/// Table 5.8: the spring-damper's length, rate and acceleration at t = 0,
/// pi/2, pi, and its rate by both routes (eq 5.38 and the Newton velocity
/// equations) against each other.
fn table_5_8_rows(inst: &[Instant], closed: &[ClosedInstant]) -> Vec<Row> {
    let mut rows = Vec::new();
    for (k, want) in TABLE_5_8.iter().enumerate() {
        let Some(got) = inst[k].spring else {
            continue;
        };
        for ((&w, g), col) in want.iter().zip(got).zip(&TABLE_5_8_COLUMNS) {
            rows.push(row(
                &format!("t5.8-{}-{k}", col.key),
                "Table 5.8",
                &format!("spring-damper {} at {}", col.name, ROAD_TIMES[k]),
                w,
                g,
                col.allowance.of(w),
                col.unit,
                TABLE_5_8_NOTE,
            ));
        }
        rows.push(row(
            &format!("routes-spring-rate-{k}"),
            "eqs 5.38, 5.45",
            &format!(
                "vLs by eq 5.38 minus vLs by the Newton velocity equations at {}",
                ROAD_TIMES[k]
            ),
            0.0,
            closed[k].spring[1] - got[1],
            ROUTES_TOL,
            "mm/s",
            "the two routes must agree",
        ));
    }
    rows
}

/// Tables 5.9/5.10: mass-centre velocities at t = pi/2 and accelerations
/// at t = 0, pi/2, pi.
fn table_5_9_10_rows(s: &SuspensionDesign, inst: &[Instant]) -> Vec<Row> {
    let mut rows = Vec::new();
    for (label, key, v_rest, accs) in TABLE_5_9_10 {
        let Some(slot) = slot_by_points(s, key) else {
            continue;
        };
        let got = &inst[1].bodies[slot].velocity;
        let speed = v_rest[0].hypot(v_rest[1]);
        for (axis, (w, g)) in v_rest.iter().zip(got).enumerate() {
            rows.push(row(
                &format!("t5.9-{}-v{}", label.to_lowercase(), ["y", "z"][axis]),
                "Table 5.9",
                &format!(
                    "mass-centre velocity v{} of {label} ({key}) at t=pi/2",
                    ["y", "z"][axis]
                ),
                *w,
                *g,
                0.03 * w.abs() + 0.002 * speed,
                "mm/s",
                TABLE_5_9_NOTE,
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
                        ROAD_TIMES[k]
                    ),
                    *w,
                    *g,
                    TABLE_5_10_ALLOWANCE.of(*w),
                    "mm/s^2",
                    "tolerance: hardpoint rounding",
                ));
            }
        }
    }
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
            let col = &TABLE_5_4_COLUMNS[k];
            let tol = if k < 3 {
                PRINTED_ROUTE_TOL.0
            } else {
                PRINTED_ROUTE_TOL.1
            };
            rows.push(row(
                &format!("t5.4-printed-{pose_name}-{}", col.key),
                "Table 5.4",
                &format!(
                    "{} at {pose_name}, thesis route with its printed link lengths",
                    col.name
                ),
                want[k],
                g,
                tol,
                col.unit,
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
    let (Some(h), Some(i), Some([j, k])) = (l.point("H"), l.point("I"), m.roles.kingpin) else {
        return Vec::new();
    };
    let p = |x: usize| l.points[x].at;
    let [as_printed, of_axis, offset_row] = &KINGPIN;
    let printed = (((p(k)[0] - p(i)[0]) - (p(j)[0] - p(h)[0])) / (p(i)[1] - p(h)[1]))
        .atan()
        .to_degrees();
    let rest = &a.sweep.rest;
    let true_sigma = m.kingpin_inclination(rest).unwrap_or(f64::NAN).to_degrees();
    let offset = m.kingpin_offset(rest).unwrap_or(f64::NAN);
    vec![
        as_printed.against(printed),
        of_axis.against(true_sigma).explained(format!(
            "eq 5.32 divides by zI - zH = {:.0} mm, but J-K spans {:.0} mm in z; the axis through J and K is inclined {true_sigma:.2} deg",
            p(i)[1] - p(h)[1],
            p(j)[1] - p(k)[1]
        )),
        offset_row.against(offset).explained(format!(
            "the thesis' 0.9 mm follows from sigma = 12.28 deg (eq 5.32); the axis through J and K meets the ground {offset:.2} mm inboard of the contact point (eq 5.33 as printed gives -0.9 with its signs)"
        )),
    ]
}
