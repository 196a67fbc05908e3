//! The steering comparisons with the thesis (chapter 7) and the 34 %
//! radius claim. Sign convention: the thesis takes steering angles
//! negative for a left turn, ours (ISO 8855) positive, so computed angles
//! are negated before comparing.

use super::{row, Row};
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

/// The steering comparisons (chapter 7); returns the 34 % claim.
pub(super) fn steering_rows(
    design: &Design,
    sys: &SteeringSystem,
    analysis: &Analysis,
    rows: &mut Vec<Row>,
) -> Option<RadiusClaim> {
    let deg = f64::to_degrees;
    let find = |mode| analysis.modes.iter().find(|m| m.mode == mode);
    let phi_max = deg(sys.requirements.wheel_lock);
    let angle_tol = 0.005;
    if let Some(m) = find(Mode::TwoWheel) {
        let l = &m.lock;
        let note = "thesis rounds to 0.01 m";
        rows.push(row(
            "t7.1-r2ws-min",
            "Table 7.1",
            "R2WSmin: inner rear wheel path (eq 7.4)",
            2.5,
            l.radii.inner_rear / 1000.0,
            0.005,
            "m",
            note,
        ));
        rows.push(row(
            "t7.1-r2ws",
            "Table 7.1",
            "R2WS: rear-axle centre (eq 7.3)",
            3.55,
            l.radii.rear_axle_centre / 1000.0,
            0.005,
            "m",
            note,
        ));
        rows.push(row(
            "t7.1-r2ws-max",
            "Table 7.1",
            "R2WSmax: outer front wheel path (eq 7.5)",
            5.39,
            l.radii.outer_front / 1000.0,
            0.005,
            "m",
            note,
        ));
        let note = "thesis sign (negative = left turn); rounded to 0.01 deg";
        rows.push(row(
            "t7.1-dl-max",
            "Table 7.1",
            "dLmax: left (inner) wheel, left turn at full lock",
            -48.24,
            -deg(l.front_inner),
            angle_tol,
            "deg",
            note,
        ));
        rows.push(row(
            "t7.1-dr-min",
            "Table 7.1",
            "dRmin: right (outer) wheel, left turn at full lock",
            -31.33,
            -deg(l.front_outer),
            angle_tol,
            "deg",
            note,
        ));
        rows.push(row(
            "eq7.20-i-min",
            "eq 7.20",
            "iLeftmin = phi_max / dLmax",
            11.20,
            l.ratio_inner,
            0.01,
            "",
            "thesis rounds to 0.01 (540/48.24 = 11.194)",
        ));
        rows.push(row(
            "eq7.21-i-max",
            "eq 7.21",
            "iLeftmax = phi_max / dLmin",
            17.24,
            l.ratio_outer,
            0.01,
            "",
            "thesis rounds to 0.01",
        ));
        if let Some(p) = analysis.pairs.iter().find(|p| p.id == "front-2ws") {
            let mut r = row(
                "t7.3-drive-range",
                "Table 7.3",
                "drive gear travel delta1 at full lock",
                31.33,
                deg(p.law.theta_max()),
                0.005,
                "deg",
                "",
            );
            r.explained = Some(format!(
                "design notes T2: the thesis sets delta1 = dR (identity) but its chain has planetary {} x bevel {} = {}:1, so {phi_max:.0} deg at the steering wheel is {:.2} deg at the drive gear; ackerforge derives the travel from the ratios and scales the law to full lock",
                sys.gearbox.planetary_ratio,
                sys.gearbox.bevel_split_ratio,
                sys.gearbox.planetary_ratio * sys.gearbox.bevel_split_ratio,
                deg(drive_travel(sys))
            ));
            rows.push(r);
            let centre = &p.pitch.samples[p.pitch.samples.len() / 2];
            let mut r = row(
                "fig7.19-r1-zero",
                "Fig 7.19",
                "pitch radius r1 at theta = 0 (straight ahead)",
                100.0,
                centre.r1,
                0.05,
                "mm",
                "",
            );
            r.explained = Some(format!(
                "follows from design notes T2: with the drive travel {:.2} deg instead of 31.33 deg the straight-ahead ratio psi'(0) is {:.4}, not 1, so r1(0) = a psi'/(1 + psi') is not a/2",
                deg(p.law.theta_max()),
                centre.ratio
            ));
            rows.push(r);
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
        let mut r = row(
            "eq7.29-printed",
            "eq 7.29",
            "Ackermann residual cot(dR) - cot(dL) - w/l at full lock with eq 7.29 as printed",
            0.0,
            axle.residual(right, left),
            1e-9,
            "",
            "",
        );
        r.explained = Some(format!(
            "design notes T1: eq 7.29 as printed is odd, so the mirrored pairs steer both wheels alike (dL = dR = {:.2} deg at full lock); ackerforge uses a non-odd psi (law `{}`) that satisfies Ackermann exactly",
            deg(left),
            sys.requirements.law.id()
        ));
        rows.push(r);
    }
    if let Some(m) = find(Mode::FourWheel) {
        let l = &m.lock;
        let note = "thesis rounds to 0.01 m and derives R4WS from its rounded 34 deg";
        rows.push(row(
            "t7.2-r4ws-min",
            "Table 7.2",
            "R4WSmin: inner wheel paths (eq 7.13)",
            2.5,
            l.radii.inner_front / 1000.0,
            0.005,
            "m",
            "thesis rounds to 0.01 m",
        ));
        rows.push(row(
            "t7.2-r4ws",
            "Table 7.2",
            "R4WS: centre of gravity (eq 7.11)",
            3.13,
            l.radii.cg / 1000.0,
            0.01,
            "m",
            note,
        ));
        rows.push(row(
            "t7.2-r4ws-max",
            "Table 7.2",
            "R4WSmax: outer wheel paths (eq 7.14)",
            4.4,
            l.radii.outer_front / 1000.0,
            0.01,
            "m",
            "thesis rounds to 0.1 m",
        ));
        let note = "thesis sign; the thesis rounds 4WS angles to about 0.1 deg";
        rows.push(row(
            "t7.2-dlf",
            "Table 7.2",
            "dLF: front left (inner), left turn",
            -34.0,
            -deg(l.front_inner),
            0.1,
            "deg",
            note,
        ));
        rows.push(row(
            "t7.2-drf",
            "Table 7.2",
            "dRF: front right (outer), left turn",
            -18.5,
            -deg(l.front_outer),
            0.1,
            "deg",
            note,
        ));
        if let (Some(ri), Some(ro)) = (l.rear_inner, l.rear_outer) {
            rows.push(row(
                "t7.2-dlr",
                "Table 7.2",
                "dLR: rear left (inner), left turn, counter-steer",
                34.0,
                deg(ri),
                0.1,
                "deg",
                note,
            ));
            rows.push(row(
                "t7.2-drr",
                "Table 7.2",
                "dRR: rear right (outer), left turn, counter-steer",
                18.5,
                deg(ro),
                0.1,
                "deg",
                note,
            ));
        }
        let ratio_tol = |a: f64| phi_max / (a * a) * 0.1;
        rows.push(row(
            "eq7.23-i-min",
            "eq 7.23",
            "iFmin = phi_max / dLFmax",
            15.88,
            l.ratio_inner,
            ratio_tol(34.0),
            "",
            "tolerance: 0.1 deg angle rounding propagated (thesis uses 540/34)",
        ));
        rows.push(row(
            "eq7.24-i-max",
            "eq 7.24",
            "iFmax = phi_max / dLFmin",
            29.19,
            l.ratio_outer,
            ratio_tol(18.5),
            "",
            "tolerance: 0.1 deg angle rounding propagated (thesis uses 540/18.5)",
        ));
        if let Some(p) = analysis.pairs.iter().find(|p| p.id == "front-4ws") {
            let mut r = row(
                "t7.4-drive-range",
                "Table 7.4",
                "front drive gear travel delta1F at full lock",
                18.5,
                deg(p.law.theta_max()),
                0.05,
                "deg",
                "",
            );
            r.explained = Some(format!(
                "design notes T2: the travel follows from the chain ratios ({:.2} deg), not from an identity with the outer wheel",
                deg(p.law.theta_max())
            ));
            rows.push(r);
        }
    }
    if let Some(curve) = analysis
        .trapezoid
        .iter()
        .find(|c| (deg(c.beta) - 22.0).abs() < 1e-9)
    {
        let at = |target: f64| {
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
        rows.push(row(
            "fig7.13-e-28",
            "Fig 7.13",
            "trapezoid beta = 22 deg: error e at dL = 28 deg",
            1.30,
            deg(at(28.0)),
            0.01,
            "deg",
            "thesis rounds to 0.01 deg (r = 415 mm)",
        ));
        let crossing = curve
            .points
            .windows(2)
            .filter(|w| w[0].0 > 0.1 && w[0].2 > 0.0 && w[1].2 <= 0.0)
            .map(|w| deg(w[0].0 + (w[1].0 - w[0].0) * w[0].2 / (w[0].2 - w[1].2)))
            .next()
            .unwrap_or(f64::NAN);
        rows.push(row(
            "fig7.13-zero",
            "Fig 7.13",
            "trapezoid beta = 22 deg: dL where e returns to zero",
            44.0,
            crossing,
            1.0,
            "deg",
            "the thesis reads it off a plot (\"about 44 deg\")",
        ));
    }
    let claim = match (find(Mode::TwoWheel), find(Mode::FourWheel)) {
        (Some(two), Some(four)) => {
            let claim = radius_claim(two, four);
            let best = claim
                .candidates
                .iter()
                .min_by(|a, b| (a.3 - 34.0).abs().total_cmp(&(b.3 - 34.0).abs()))
                .cloned()
                .unwrap_or_default();
            rows.push(row(
                "fig7.8-34-percent",
                "7.2.2, Fig 7.8",
                &format!(
                    "4WS radius reduction against 2WS, best-matching radius ({})",
                    best.0
                ),
                34.0,
                best.3,
                1.0,
                "%",
                &format!(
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
                ),
            ));
            let mut r = row(
                "fig7.8-2.89",
                "Fig 7.8",
                &format!(
                    "the figure's 2.89 m against the nearest 2WS radius ({})",
                    claim.nearest_to_2_89.0
                ),
                2.89,
                claim.nearest_to_2_89.1,
                0.01,
                "m",
                "",
            );
            r.explained = Some("design notes T3: Fig 7.8 does not define 2.89 m / 1.90 m and no radius of the Ackermann geometry reproduces them (their ratio, 34.3 %, is what the text quotes)".into());
            rows.push(r);
            let mut r = row(
                "fig7.8-1.90",
                "Fig 7.8",
                &format!(
                    "the figure's 1.90 m against the nearest 4WS radius ({})",
                    claim.nearest_to_1_90.0
                ),
                1.90,
                claim.nearest_to_1_90.1,
                0.01,
                "m",
                "",
            );
            r.explained = Some("design notes T3: see the row above".into());
            rows.push(r);
            Some(claim)
        }
        _ => None,
    };
    claim
}
