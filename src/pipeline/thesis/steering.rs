//! The steering comparisons with the thesis (chapter 7) and the 34 %
//! radius claim. Sign convention: the thesis takes steering angles
//! negative for a left turn, ours (ISO 8855) positive, so computed angles
//! are negated before comparing.

use super::{row, Reference, Row};
use crate::design::{Design, SteeringSystem};
use crate::pipeline::analysis::{drive_travel, Analysis, ModeAnalysis};
use crate::steering::ackermann::Radii;
use crate::steering::law::FrontLaw;
use crate::steering::law::LawSpec;
use crate::steering::Mode;

/// Radii named for the 34 % claim.
fn named_radii(r: &Radii) -> [(&'static str, f64); 7] {
    [
        ("rear-axle centre", r.rear_axle_centre),
        ("centre of gravity", r.cg),
        ("front-axle centre", r.front_axle_centre),
        ("inner front wheel", r.inner_front),
        ("outer front wheel", r.outer_front),
        ("inner rear wheel", r.inner_rear),
        ("outer rear wheel", r.outer_rear),
    ]
}

/// What the "34 % smaller radius" claim (Fig 7.8) matches.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RadiusClaim {
    /// (radius name, 2WS m, 4WS m, reduction %) for every candidate.
    pub candidates: Vec<(String, f64, f64, f64)>,
    /// Candidates within 1 percentage point of 34 %.
    pub matching: Vec<String>,
    /// Closest computed 2WS radius to the figure's 2.89 m: (name, m).
    pub nearest_to_2_89: (String, f64),
    /// Closest computed 4WS radius to the figure's 1.90 m: (name, m).
    pub nearest_to_1_90: (String, f64),
}

/// Evaluate the 34 % claim from both modes' full-lock radii.
pub fn radius_claim(two: &ModeAnalysis, four: &ModeAnalysis) -> RadiusClaim {
    let r2 = named_radii(&two.lock.radii);
    let r4 = named_radii(&four.lock.radii);
    let candidates: Vec<(String, f64, f64, f64)> = r2
        .iter()
        .zip(&r4)
        .map(|((name, a), (_, b))| {
            (
                name.to_string(),
                a / 1000.0,
                b / 1000.0,
                100.0 * (1.0 - b / a),
            )
        })
        .collect();
    let matching = candidates
        .iter()
        .filter(|c| (c.3 - 34.0).abs() <= 1.0)
        .map(|c| c.0.clone())
        .collect();
    let nearest = |values: &[(&'static str, f64)], target: f64| {
        values
            .iter()
            .map(|(n, v)| (n.to_string(), v / 1000.0))
            .min_by(|a, b| (a.1 - target).abs().total_cmp(&(b.1 - target).abs()))
            .unwrap_or_default()
    };
    RadiusClaim {
        candidates,
        matching,
        nearest_to_2_89: nearest(&r2, 2.89),
        nearest_to_1_90: nearest(&r4, 1.90),
    }
}

const RADIUS_ROUNDING: &str = "thesis rounds to 0.01 m";
const ANGLE_2WS_ROUNDING: &str = "thesis sign (negative = left turn); rounded to 0.01 deg";
const ANGLE_4WS_ROUNDING: &str = "thesis sign; the thesis rounds 4WS angles to about 0.1 deg";

/// Table 7.1 and eqs 7.20/7.21: two-wheel steering at full lock.
const TWO_WHEEL_LOCK: [Reference; 7] = [
    Reference {
        id: "t7.1-r2ws-min",
        source: "Table 7.1",
        quantity: "R2WSmin: inner rear wheel path (eq 7.4)",
        thesis: 2.5,
        tolerance: 0.005,
        unit: "m",
        note: RADIUS_ROUNDING,
    },
    Reference {
        id: "t7.1-r2ws",
        source: "Table 7.1",
        quantity: "R2WS: rear-axle centre (eq 7.3)",
        thesis: 3.55,
        tolerance: 0.005,
        unit: "m",
        note: RADIUS_ROUNDING,
    },
    Reference {
        id: "t7.1-r2ws-max",
        source: "Table 7.1",
        quantity: "R2WSmax: outer front wheel path (eq 7.5)",
        thesis: 5.39,
        tolerance: 0.005,
        unit: "m",
        note: RADIUS_ROUNDING,
    },
    Reference {
        id: "t7.1-dl-max",
        source: "Table 7.1",
        quantity: "dLmax: left (inner) wheel, left turn at full lock",
        thesis: -48.24,
        tolerance: 0.005,
        unit: "deg",
        note: ANGLE_2WS_ROUNDING,
    },
    Reference {
        id: "t7.1-dr-min",
        source: "Table 7.1",
        quantity: "dRmin: right (outer) wheel, left turn at full lock",
        thesis: -31.33,
        tolerance: 0.005,
        unit: "deg",
        note: ANGLE_2WS_ROUNDING,
    },
    Reference {
        id: "eq7.20-i-min",
        source: "eq 7.20",
        quantity: "iLeftmin = phi_max / dLmax",
        thesis: 11.20,
        tolerance: 0.01,
        unit: "",
        note: "thesis rounds to 0.01 (540/48.24 = 11.194)",
    },
    Reference {
        id: "eq7.21-i-max",
        source: "eq 7.21",
        quantity: "iLeftmax = phi_max / dLmin",
        thesis: 17.24,
        tolerance: 0.01,
        unit: "",
        note: "thesis rounds to 0.01",
    },
];

/// Table 7.3: the 2WS drive gear's travel at full lock.
const TWO_WHEEL_DRIVE_TRAVEL: Reference = Reference {
    id: "t7.3-drive-range",
    source: "Table 7.3",
    quantity: "drive gear travel delta1 at full lock",
    thesis: 31.33,
    tolerance: 0.005,
    unit: "deg",
    note: "",
};

/// Fig 7.19: the 2WS drive gear's straight-ahead pitch radius.
const TWO_WHEEL_PITCH_AT_ZERO: Reference = Reference {
    id: "fig7.19-r1-zero",
    source: "Fig 7.19",
    quantity: "pitch radius r1 at theta = 0 (straight ahead)",
    thesis: 100.0,
    tolerance: 0.05,
    unit: "mm",
    note: "",
};

/// Eq 7.29 as printed: Ackermann holds exactly, so the residual is zero.
const PRINTED_LAW_RESIDUAL: Reference = Reference {
    id: "eq7.29-printed",
    source: "eq 7.29",
    quantity: "Ackermann residual cot(dR) - cot(dL) - w/l at full lock with eq 7.29 as printed",
    thesis: 0.0,
    tolerance: 1e-9,
    unit: "",
    note: "",
};

/// Table 7.2: four-wheel steering at full lock, radii and front angles.
const FOUR_WHEEL_LOCK: [Reference; 5] = [
    Reference {
        id: "t7.2-r4ws-min",
        source: "Table 7.2",
        quantity: "R4WSmin: inner wheel paths (eq 7.13)",
        thesis: 2.5,
        tolerance: 0.005,
        unit: "m",
        note: RADIUS_ROUNDING,
    },
    Reference {
        id: "t7.2-r4ws",
        source: "Table 7.2",
        quantity: "R4WS: centre of gravity (eq 7.11)",
        thesis: 3.13,
        tolerance: 0.01,
        unit: "m",
        note: "thesis rounds to 0.01 m and derives R4WS from its rounded 34 deg",
    },
    Reference {
        id: "t7.2-r4ws-max",
        source: "Table 7.2",
        quantity: "R4WSmax: outer wheel paths (eq 7.14)",
        thesis: 4.4,
        tolerance: 0.01,
        unit: "m",
        note: "thesis rounds to 0.1 m",
    },
    Reference {
        id: "t7.2-dlf",
        source: "Table 7.2",
        quantity: "dLF: front left (inner), left turn",
        thesis: -34.0,
        tolerance: 0.1,
        unit: "deg",
        note: ANGLE_4WS_ROUNDING,
    },
    Reference {
        id: "t7.2-drf",
        source: "Table 7.2",
        quantity: "dRF: front right (outer), left turn",
        thesis: -18.5,
        tolerance: 0.1,
        unit: "deg",
        note: ANGLE_4WS_ROUNDING,
    },
];

/// Table 7.2: the rear angles at full lock (counter-steer).
const FOUR_WHEEL_REAR: [Reference; 2] = [
    Reference {
        id: "t7.2-dlr",
        source: "Table 7.2",
        quantity: "dLR: rear left (inner), left turn, counter-steer",
        thesis: 34.0,
        tolerance: 0.1,
        unit: "deg",
        note: ANGLE_4WS_ROUNDING,
    },
    Reference {
        id: "t7.2-drr",
        source: "Table 7.2",
        quantity: "dRR: rear right (outer), left turn, counter-steer",
        thesis: 18.5,
        tolerance: 0.1,
        unit: "deg",
        note: ANGLE_4WS_ROUNDING,
    },
];

/// A steering ratio phi_max / angle that the thesis computed from a wheel
/// angle it had rounded: the allowance is that rounding propagated,
/// phi_max / angle^2 * rounding.
struct RoundedAngleRatio {
    id: &'static str,
    source: &'static str,
    quantity: &'static str,
    /// As printed.
    thesis: f64,
    /// The rounded wheel angle the thesis divided by, deg.
    angle: f64,
    /// Its rounding, deg.
    rounding: f64,
    note: &'static str,
}

impl RoundedAngleRatio {
    /// The comparison row with the computed ratio, for a steering-wheel
    /// lock of `phi_max` deg.
    fn against(&self, computed: f64, phi_max: f64) -> Row {
        row(
            self.id,
            self.source,
            self.quantity,
            self.thesis,
            computed,
            phi_max / (self.angle * self.angle) * self.rounding,
            "",
            self.note,
        )
    }
}

/// Eqs 7.23/7.24: the 4WS front ratios.
const FOUR_WHEEL_RATIOS: [RoundedAngleRatio; 2] = [
    RoundedAngleRatio {
        id: "eq7.23-i-min",
        source: "eq 7.23",
        quantity: "iFmin = phi_max / dLFmax",
        thesis: 15.88,
        angle: 34.0,
        rounding: 0.1,
        note: "tolerance: 0.1 deg angle rounding propagated (thesis uses 540/34)",
    },
    RoundedAngleRatio {
        id: "eq7.24-i-max",
        source: "eq 7.24",
        quantity: "iFmax = phi_max / dLFmin",
        thesis: 29.19,
        angle: 18.5,
        rounding: 0.1,
        note: "tolerance: 0.1 deg angle rounding propagated (thesis uses 540/18.5)",
    },
];

/// Table 7.4: the 4WS front drive gear's travel at full lock.
const FOUR_WHEEL_DRIVE_TRAVEL: Reference = Reference {
    id: "t7.4-drive-range",
    source: "Table 7.4",
    quantity: "front drive gear travel delta1F at full lock",
    thesis: 18.5,
    tolerance: 0.05,
    unit: "deg",
    note: "",
};

/// The trapezoid angle of Fig 7.13's curve that the thesis quotes, deg.
const TRAPEZOID_BETA: f64 = 22.0;
/// The wheel angle at which the thesis reads the error off Fig 7.13, deg.
const TRAPEZOID_READ_AT: f64 = 28.0;

/// Fig 7.13: the trapezoid's error at 28 deg and where it returns to zero.
const TRAPEZOID: [Reference; 2] = [
    Reference {
        id: "fig7.13-e-28",
        source: "Fig 7.13",
        quantity: "trapezoid beta = 22 deg: error e at dL = 28 deg",
        thesis: 1.30,
        tolerance: 0.01,
        unit: "deg",
        note: "thesis rounds to 0.01 deg (r = 415 mm)",
    },
    Reference {
        id: "fig7.13-zero",
        source: "Fig 7.13",
        quantity: "trapezoid beta = 22 deg: dL where e returns to zero",
        thesis: 44.0,
        tolerance: 1.0,
        unit: "deg",
        note: "the thesis reads it off a plot (\"about 44 deg\")",
    },
];

/// Section 7.2.2 / Fig 7.8: the 34 % radius reduction; the quantity names
/// the best-matching radius and the note lists the others.
const RADIUS_REDUCTION: Reference = Reference {
    id: "fig7.8-34-percent",
    source: "7.2.2, Fig 7.8",
    quantity: "4WS radius reduction against 2WS, best-matching radius",
    thesis: 34.0,
    tolerance: 1.0,
    unit: "%",
    note: "",
};

/// Fig 7.8: the figure's two radii, each against the nearest computed one
/// (named in the quantity).
const FIGURE_RADII: [Reference; 2] = [
    Reference {
        id: "fig7.8-2.89",
        source: "Fig 7.8",
        quantity: "the figure's 2.89 m against the nearest 2WS radius",
        thesis: 2.89,
        tolerance: 0.01,
        unit: "m",
        note: "",
    },
    Reference {
        id: "fig7.8-1.90",
        source: "Fig 7.8",
        quantity: "the figure's 1.90 m against the nearest 4WS radius",
        thesis: 1.90,
        tolerance: 0.01,
        unit: "m",
        note: "",
    },
];

/// Why Fig 7.8's radii deviate, for each of [`FIGURE_RADII`].
const FIGURE_RADII_UNDEFINED: [&str; 2] = [
    "design notes T3: Fig 7.8 does not define 2.89 m / 1.90 m and no radius of the Ackermann geometry reproduces them (their ratio, 34.3 %, is what the text quotes)",
    "design notes T3: see the row above",
];

/// The steering comparisons (chapter 7); returns the 34 % claim.
pub(super) fn steering_rows(
    design: &Design,
    sys: &SteeringSystem,
    analysis: &Analysis,
    rows: &mut Vec<Row>,
) -> Option<RadiusClaim> {
    let find = |mode| analysis.modes.iter().find(|m| m.mode == mode);
    let two = find(Mode::TwoWheel);
    let four = find(Mode::FourWheel);
    if let Some(m) = two {
        rows.extend(two_wheel_rows(design, sys, analysis, m));
    }
    if let Some(m) = four {
        rows.extend(four_wheel_rows(sys, analysis, m));
    }
    rows.extend(trapezoid_rows(analysis));
    let (two, four) = (two?, four?);
    let claim = radius_claim(two, four);
    rows.extend(claim_rows(&claim));
    Some(claim)
}

/// Table 7.1, eqs 7.20/7.21, the 2WS drive gear (Table 7.3, Fig 7.19) and
/// eq 7.29 as printed.
fn two_wheel_rows(
    design: &Design,
    sys: &SteeringSystem,
    analysis: &Analysis,
    m: &ModeAnalysis,
) -> Vec<Row> {
    let deg = f64::to_degrees;
    let phi_max = deg(sys.requirements.wheel_lock);
    let l = &m.lock;
    let lock = [
        l.radii.inner_rear / 1000.0,
        l.radii.rear_axle_centre / 1000.0,
        l.radii.outer_front / 1000.0,
        -deg(l.front_inner),
        -deg(l.front_outer),
        l.ratio_inner,
        l.ratio_outer,
    ];
    let mut rows: Vec<Row> = TWO_WHEEL_LOCK
        .iter()
        .zip(lock)
        .map(|(r, computed)| r.against(computed))
        .collect();
    if let Some(p) = analysis.pairs.iter().find(|p| p.id == "front-2ws") {
        rows.push(TWO_WHEEL_DRIVE_TRAVEL.against(deg(p.law.theta_max())).explained(format!(
            "design notes T2: the thesis sets delta1 = dR (identity) but its chain has planetary {} x bevel {} = {}:1, so {phi_max:.0} deg at the steering wheel is {:.2} deg at the drive gear; ackerforge derives the travel from the ratios and scales the law to full lock",
            sys.gearbox.planetary_ratio,
            sys.gearbox.bevel_split_ratio,
            sys.gearbox.planetary_ratio * sys.gearbox.bevel_split_ratio,
            deg(drive_travel(sys))
        )));
        let centre = &p.pitch.samples[p.pitch.samples.len() / 2];
        rows.push(TWO_WHEEL_PITCH_AT_ZERO.against(centre.r1).explained(format!(
            "follows from design notes T2: with the drive travel {:.2} deg instead of 31.33 deg the straight-ahead ratio psi'(0) is {:.4}, not 1, so r1(0) = a psi'/(1 + psi') is not a/2",
            deg(p.law.theta_max()),
            centre.ratio
        )));
    }
    // Eq 7.29 as printed, through the same chain: parallel steer.
    let printed = FrontLaw::new(
        &LawSpec::ThesisPrinted,
        &m.geometry,
        design.vehicle.min_turning_radius,
        drive_travel(sys),
    );
    let theta = printed.theta_max;
    let left = printed.wheel(crate::math::jet::Jet::from_re(theta)).re;
    let right = -printed.wheel(crate::math::jet::Jet::from_re(-theta)).re;
    let axle = m.geometry.front();
    rows.push(PRINTED_LAW_RESIDUAL.against(axle.residual(right, left)).explained(format!(
        "design notes T1: eq 7.29 as printed is odd, so the mirrored pairs steer both wheels alike (dL = dR = {:.2} deg at full lock); ackerforge uses a non-odd psi (law `{}`) that satisfies Ackermann exactly",
        deg(left),
        sys.requirements.law.id()
    )));
    rows
}

/// Table 7.2, eqs 7.23/7.24 and the 4WS front drive gear (Table 7.4).
fn four_wheel_rows(sys: &SteeringSystem, analysis: &Analysis, m: &ModeAnalysis) -> Vec<Row> {
    let deg = f64::to_degrees;
    let phi_max = deg(sys.requirements.wheel_lock);
    let l = &m.lock;
    let lock = [
        l.radii.inner_front / 1000.0,
        l.radii.cg / 1000.0,
        l.radii.outer_front / 1000.0,
        -deg(l.front_inner),
        -deg(l.front_outer),
    ];
    let mut rows: Vec<Row> = FOUR_WHEEL_LOCK
        .iter()
        .zip(lock)
        .map(|(r, computed)| r.against(computed))
        .collect();
    if let (Some(ri), Some(ro)) = (l.rear_inner, l.rear_outer) {
        let rear = [deg(ri), deg(ro)];
        rows.extend(
            FOUR_WHEEL_REAR
                .iter()
                .zip(rear)
                .map(|(r, computed)| r.against(computed)),
        );
    }
    let ratios = [l.ratio_inner, l.ratio_outer];
    rows.extend(
        FOUR_WHEEL_RATIOS
            .iter()
            .zip(ratios)
            .map(|(r, computed)| r.against(computed, phi_max)),
    );
    if let Some(p) = analysis.pairs.iter().find(|p| p.id == "front-4ws") {
        let travel = deg(p.law.theta_max());
        rows.push(FOUR_WHEEL_DRIVE_TRAVEL.against(travel).explained(format!(
            "design notes T2: the travel follows from the chain ratios ({travel:.2} deg), not from an identity with the outer wheel"
        )));
    }
    rows
}

/// Fig 7.13: the error of the beta = 22 deg trapezoid at dL = 28 deg and
/// the angle where it crosses zero again (none without that curve).
fn trapezoid_rows(analysis: &Analysis) -> Vec<Row> {
    let deg = f64::to_degrees;
    let Some(curve) = analysis
        .trapezoid
        .iter()
        .find(|c| (deg(c.beta) - TRAPEZOID_BETA).abs() < 1e-9)
    else {
        return Vec::new();
    };
    let error_at = |target: f64| {
        curve
            .points
            .iter()
            .min_by(|a, b| {
                (deg(a.0) - target)
                    .abs()
                    .total_cmp(&(deg(b.0) - target).abs())
            })
            .map_or(f64::NAN, |p| p.2)
    };
    let crossing = curve
        .points
        .windows(2)
        .filter(|w| w[0].0 > 0.1 && w[0].2 > 0.0 && w[1].2 <= 0.0)
        .map(|w| deg(w[0].0 + (w[1].0 - w[0].0) * w[0].2 / (w[0].2 - w[1].2)))
        .next()
        .unwrap_or(f64::NAN);
    let computed = [deg(error_at(TRAPEZOID_READ_AT)), crossing];
    TRAPEZOID
        .iter()
        .zip(computed)
        .map(|(r, computed)| r.against(computed))
        .collect()
}

/// Fig 7.8: the 34 % reduction against the best-matching radius, and the
/// figure's two radii against the nearest computed ones.
fn claim_rows(claim: &RadiusClaim) -> Vec<Row> {
    let best = claim
        .candidates
        .iter()
        .min_by(|a, b| (a.3 - 34.0).abs().total_cmp(&(b.3 - 34.0).abs()))
        .cloned()
        .unwrap_or_default();
    let mut reduction = RADIUS_REDUCTION.against(best.3);
    reduction.quantity = format!("{} ({})", RADIUS_REDUCTION.quantity, best.0);
    reduction.note = format!(
        "the claim holds only for the {} radius ({:.2} m -> {:.2} m); other radii: {}",
        best.0,
        best.1,
        best.2,
        claim
            .candidates
            .iter()
            .filter(|c| c.0 != best.0)
            .map(|c| format!("{} {:.1} %", c.0, c.3))
            .collect::<Vec<_>>()
            .join(", ")
    );
    let nearest = [&claim.nearest_to_2_89, &claim.nearest_to_1_90];
    let mut rows = vec![reduction];
    for ((r, (name, radius)), why) in FIGURE_RADII.iter().zip(nearest).zip(FIGURE_RADII_UNDEFINED) {
        let mut figure = r.against(*radius).explained(why.to_string());
        figure.quantity = format!("{} ({name})", r.quantity);
        rows.push(figure);
    }
    rows
}
