//! The area a gear's outline encloses, from exact points of the generated
//! curves (tip lands and tooth spaces) rather than their arc fit, closed by
//! the end faces and the body arc whose sweep is found again here from the
//! polar angle the toothed run turns through. The written outline is
//! checked against it.

use super::teeth::Generator;
use crate::geometry::region::{polar_turn, polygon_area};

/// Points of the toothed run (as the outline's: tip land from `s_start`,
/// spaces first..=last with their lands, tip land to `s_end`), each smooth
/// piece sampled at `per_piece` equal steps of its parameter.
fn run_points(
    generator: &Generator<'_, '_>,
    (first, last): (i64, i64),
    (s_start, s_end): (f64, f64),
    per_piece: usize,
) -> Vec<[f64; 2]> {
    let mut points = Vec::new();
    let mut piece = |f: &dyn Fn(f64) -> [f64; 2], from: f64, to: f64| {
        for i in 0..per_piece {
            points.push(f(from + (to - from) * i as f64 / per_piece as f64));
        }
    };
    let tip = |s: f64| generator.tip_point(s);
    // The cutter profile's joints (flank, tip rounding, tip land), where
    // the space's curvature jumps: each space is sampled in smooth pieces
    // between them, so that the extrapolation's error expansion holds.
    let breaks = generator.cutter().breaks();
    let mut s_prev = s_start;
    for k in first..=last {
        let (w_left, s_left) = generator.flank_top(k, false);
        let (w_right, s_right) = generator.flank_top(k, true);
        piece(&tip, s_prev, s_left);
        let mut joints = vec![w_left];
        joints.extend(breaks.iter().rev().filter(|&&b| b < w_left && b > w_right));
        joints.push(w_right);
        for pair in joints.windows(2) {
            piece(&|t: f64| generator.space_point(k, -t), -pair[0], -pair[1]);
        }
        s_prev = s_right;
    }
    piece(&tip, s_prev, s_end);
    points.push(tip(s_end));
    points
}

/// Area of a sector gear's outline, mm^2: the toothed run, the end faces
/// from the run's ends to `below` (the points under the root) and radially
/// to the body arc of radius `body_radius`, which closes the loop round
/// the side away from the teeth.
pub fn sector_area(
    generator: &Generator<'_, '_>,
    spaces: (i64, i64),
    run: (f64, f64),
    below: ([f64; 2], [f64; 2]),
    body_radius: f64,
) -> f64 {
    let area = |per_piece: usize| {
        let mut chain = vec![below.0];
        chain.extend(run_points(generator, spaces, run, per_piece));
        chain.push(below.1);
        let turn = polar_turn(&chain);
        let sweep = turn.signum() * 2.0 * std::f64::consts::PI - turn;
        let polar = |angle: f64| [body_radius * angle.cos(), body_radius * angle.sin()];
        let (a, b) = (below.0[1].atan2(below.0[0]), below.1[1].atan2(below.1[0]));
        chain.push(polar(b));
        chain.push(polar(a));
        // The chord from the arc's start to its end, plus the segment the
        // arc adds beyond it.
        polygon_area(&chain) + 0.5 * body_radius * body_radius * (sweep - sweep.sin())
    };
    richardson(area).abs()
}

/// Area of a closed gear's outline (the toothed run all round), mm^2.
pub fn closed_area(generator: &Generator<'_, '_>, spaces: (i64, i64), run: (f64, f64)) -> f64 {
    richardson(|per_piece| {
        let mut chain = run_points(generator, spaces, run, per_piece);
        chain.pop();
        polygon_area(&chain)
    })
    .abs()
}

/// Area of a round gear's outline, mm^2: `teeth` times the fan from the
/// centre over one period (space `space` and the land after it, the run
/// from its left flank top to the next space's).
pub fn round_area(generator: &Generator<'_, '_>, space: i64, run: (f64, f64), teeth: usize) -> f64 {
    richardson(|per_piece| {
        let mut fan = vec![[0.0, 0.0]];
        fan.extend(run_points(generator, (space, space), run, per_piece));
        teeth as f64 * polygon_area(&fan)
    })
    .abs()
}

/// Steps per piece of the coarser sampling.
const PER_PIECE: usize = 16;

/// Chord areas fall short by O(h^2): extrapolate from two samplings.
fn richardson(area: impl Fn(usize) -> f64) -> f64 {
    let (coarse, fine) = (area(PER_PIECE), area(2 * PER_PIECE));
    (4.0 * fine - coarse) / 3.0
}
