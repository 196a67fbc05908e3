//! The thesis figures of chapter 7, each with its stated tolerance, computed
//! through the library (not read from the report).

mod common;

use ackerforge::pipeline::thesis::Status;
use ackerforge::steering::Mode;
use common::*;

fn close(value: f64, expected: f64, tolerance: f64, what: &str) {
    assert!(
        (value - expected).abs() <= tolerance,
        "{what}: {value} vs {expected} (tolerance {tolerance})"
    );
}

#[test]
fn table_7_1_two_wheel_steering() {
    let (_, build) = thesis_build();
    let m = build
        .analysis
        .modes
        .iter()
        .find(|m| m.mode == Mode::TwoWheel)
        .unwrap();
    let l = &m.lock;
    close(l.radii.inner_rear / 1000.0, 2.5, 0.005, "R2WSmin");
    close(l.radii.rear_axle_centre / 1000.0, 3.55, 0.005, "R2WS");
    close(l.radii.outer_front / 1000.0, 5.39, 0.005, "R2WSmax");
    close(l.front_inner.to_degrees(), 48.24, 0.005, "dLmax");
    close(l.front_outer.to_degrees(), 31.33, 0.005, "dRmin");
    close(l.ratio_inner, 11.20, 0.01, "iLeftmin");
    close(l.ratio_outer, 17.24, 0.01, "iLeftmax");
}

#[test]
fn table_7_2_four_wheel_steering() {
    let (_, build) = thesis_build();
    let m = build
        .analysis
        .modes
        .iter()
        .find(|m| m.mode == Mode::FourWheel)
        .unwrap();
    let l = &m.lock;
    close(l.radii.min / 1000.0, 2.5, 0.005, "R4WSmin");
    close(l.radii.cg / 1000.0, 3.13, 0.01, "R4WS");
    close(l.radii.max / 1000.0, 4.4, 0.01, "R4WSmax");
    close(l.front_inner.to_degrees(), 34.0, 0.1, "dLF");
    close(l.front_outer.to_degrees(), 18.5, 0.1, "dRF");
    close(l.rear_inner.unwrap().to_degrees(), 34.0, 0.1, "dLR");
    close(l.rear_outer.unwrap().to_degrees(), 18.5, 0.1, "dRR");
    close(l.ratio_inner, 15.88, 0.05, "iFmin");
    close(l.ratio_outer, 29.19, 0.16, "iFmax");
}

#[test]
fn trapezoid_fig_7_13() {
    let (_, build) = thesis_build();
    let curve = build
        .analysis
        .trapezoid
        .iter()
        .find(|c| (c.beta.to_degrees() - 22.0).abs() < 1e-9)
        .unwrap();
    let near = |deg: f64| {
        curve
            .points
            .iter()
            .min_by(|a, b| {
                (a.0.to_degrees() - deg)
                    .abs()
                    .total_cmp(&(b.0.to_degrees() - deg).abs())
            })
            .unwrap()
    };
    close(near(28.0).2.to_degrees(), 1.30, 0.01, "e at 28 deg");
    let at_44 = near(44.0).2.to_degrees();
    assert!(
        at_44.abs() < 0.2,
        "e near 44 deg should be close to zero: {at_44}"
    );
    // Other base angles are worse at full lock (Fig 7.13 ordering).
    let at_lock = |beta: f64| {
        let c = build
            .analysis
            .trapezoid
            .iter()
            .find(|c| (c.beta.to_degrees() - beta).abs() < 1e-9)
            .unwrap();
        c.points.last().unwrap().2.to_degrees().abs()
    };
    assert!(at_lock(30.0) > at_lock(26.0) && at_lock(26.0) > at_lock(22.0));
}

#[test]
fn the_34_percent_claim_matches_only_the_inner_front_wheel() {
    let (_, build) = thesis_build();
    let claim = build.radius_claim.as_ref().unwrap();
    assert_eq!(claim.matching, vec!["inner front wheel".to_string()]);
    let row = build
        .comparisons
        .iter()
        .find(|c| c.id == "fig7.8-34-percent")
        .unwrap();
    assert_eq!(row.status, Status::Pass);
    // The figure's 2.89 m / 1.90 m match no radius.
    for id in ["fig7.8-2.89", "fig7.8-1.90"] {
        let row = build.comparisons.iter().find(|c| c.id == id).unwrap();
        assert_eq!(row.status, Status::Deviation, "{id}");
    }
}

#[test]
fn no_comparison_fails_and_deviations_are_the_known_ones() {
    let (_, build) = thesis_build();
    assert!(
        build.failed_comparisons().is_empty(),
        "{:?}",
        build.failed_comparisons()
    );
    let mut deviations: Vec<&str> = build
        .comparisons
        .iter()
        .filter(|c| c.status == Status::Deviation)
        .map(|c| c.id.as_str())
        .collect();
    deviations.sort();
    assert_eq!(
        deviations,
        [
            "eq5.32-sigma-axis",
            "eq5.33-kingpin-offset",
            "eq7.29-printed",
            "fig7.19-r1-zero",
            "fig7.8-1.90",
            "fig7.8-2.89",
            "s4.4-less-lateral-bound",
            "s4.4-less-lateral-rebound",
            "t7.3-drive-range",
            "t7.4-drive-range"
        ]
    );
}

#[test]
fn chain_satisfies_ackermann_in_both_modes() {
    let (design, build) = thesis_build();
    assert!(build.passed(), "{:?}", build.failed_checks());
    for m in &build.analysis.modes {
        for a in &m.ackermann {
            assert!(a.max_inner_error_deg < 1e-9, "{} {}", m.mode.id(), a.axle);
            assert!(a.max_residual < 1e-9);
        }
        // Steering wheel at full lock gives the full-lock angles (both sides).
        let fl = m.chain.member_index("front_left_wheel").unwrap();
        let fr = m.chain.member_index("front_right_wheel").unwrap();
        let left_turn = m
            .chain
            .evaluate(design.steering.as_ref().unwrap().requirements.wheel_lock);
        close(left_turn[fl], m.lock.front_inner, 1e-12, "left inner");
        close(left_turn[fr], m.lock.front_outer, 1e-12, "right outer");
        let right_turn = m
            .chain
            .evaluate(-design.steering.as_ref().unwrap().requirements.wheel_lock);
        close(right_turn[fl], -m.lock.front_outer, 1e-12, "left outer");
        close(right_turn[fr], -m.lock.front_inner, 1e-12, "right inner");
        if let Some(rl) = m.chain.member_index("rear_left_wheel") {
            // Counter-steer: rear wheels turn against the front ones.
            assert!(left_turn[rl] < 0.0);
            close(
                -left_turn[rl],
                m.lock.rear_inner.unwrap(),
                1e-12,
                "rear inner",
            );
        }
    }
}

#[test]
fn a_wrong_stage_sense_breaks_ackermann() {
    // The check must be able to fail: flip the right bevel's sense and the
    // mirrored pairs steer in parallel.
    let (design, build) = thesis_build();
    let m = &build.analysis.modes[0];
    let mut chain = m.chain.clone();
    let stage = chain
        .stages
        .iter_mut()
        .find(|s| s.id == "front_right_bevel_split")
        .unwrap();
    if let ackerforge::steering::chain::StageKind::Gear { sense, .. } = &mut stage.kind {
        *sense = -*sense;
    }
    let a = chain.evaluate(design.steering.as_ref().unwrap().requirements.wheel_lock);
    let (fl, fr) = (
        chain.member_index("front_left_wheel").unwrap(),
        chain.member_index("front_right_wheel").unwrap(),
    );
    let axle = m.geometry.front();
    assert!(
        axle.residual(a[fr], a[fl]).abs() > 0.1,
        "{} {}",
        a[fl],
        a[fr]
    );
}

#[test]
fn gear_pairs_contract_and_eq_7_34() {
    let (design, build) = thesis_build();
    let ids: Vec<&str> = build.analysis.pairs.iter().map(|p| p.id).collect();
    assert_eq!(ids, ["front-2ws", "front-4ws", "rear-4ws"]);
    for p in &build.analysis.pairs {
        assert!(p.pitch.samples.len() >= 721);
        assert!(p.pitch.max_integration_error < 1e-9);
        assert!(p.pitch.convex(), "{}", p.id);
        assert!(
            p.pitch.tangent_jump_at_zero_deg < 1e-6,
            "mean-linear is smooth at 0"
        );
        for s in &p.pitch.samples {
            close(
                s.r1 + s.r2,
                design
                    .steering
                    .as_ref()
                    .unwrap()
                    .noncircular
                    .center_distance,
                1e-9,
                "r1 + r2 = a (eq 7.31)",
            );
            close(s.r1 / s.r2, s.ratio, 1e-9, "psi' = r1 / r2 (eq 7.30)");
        }
    }
    // The left wheel psi(theta), right -psi(-theta) contract, re-checked with
    // the Ackermann relation straight from the psi table.
    let p = &build.analysis.pairs[0];
    let w_over_l = design.vehicle.track / design.vehicle.wheelbase;
    for s in p.pitch.samples.iter().filter(|s| s.theta > 0.0) {
        let outer = p.law.psi_at(-s.theta);
        let residual = 1.0 / (-outer).tan() - 1.0 / s.psi.tan() - w_over_l;
        assert!(residual.abs() < 1e-9, "{residual}");
    }
}

#[test]
fn pitch_arc_length_matches_an_independent_polyline() {
    let (design, build) = thesis_build();
    let a = design
        .steering
        .as_ref()
        .unwrap()
        .noncircular
        .center_distance;
    for p in &build.analysis.pairs {
        let t = p.law.theta_max();
        let n = 200_000;
        let mut length = [0.0; 2];
        let mut prev: Option<([f64; 2], [f64; 2])> = None;
        for k in 0..=n {
            let theta = -t + 2.0 * t * k as f64 / n as f64;
            let (d, dn) = ackerforge::gears::noncircular::pitch::pitch_points(&p.law, a, theta);
            if let Some((q, qn)) = prev {
                length[0] += (d.0[0] - q[0]).hypot(d.0[1] - q[1]);
                length[1] += (dn.0[0] - qn[0]).hypot(dn.0[1] - qn[1]);
            }
            prev = Some((d.0, dn.0));
        }
        close(length[0], p.pitch.arc_length(), 1e-5, "drive arc length");
        close(length[1], p.pitch.arc_length(), 1e-5, "driven arc length");
    }
}
