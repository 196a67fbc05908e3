//! Least-squares periodic cubic splines for dense tables.
//!
//! A spline through every row of a dense table follows the rows' rounding:
//! its second and third derivatives grow like the rounding over the cube of
//! the row spacing, and a curvature computed from them is noise. Above
//! [`MAX_KNOTS`] rows per period the table is instead fitted by least
//! squares with a knot on every `stride`-th row, so that each knot interval
//! averages `stride` rows.

use super::bspline::basis_in_span;
use super::spline::CubicSpline;
use nalgebra::{DMatrix, DVector};

/// Most knots per period; tables with more rows are fitted, not interpolated.
pub const MAX_KNOTS: usize = 720;

/// A periodic table as a cubic spline, with how closely it follows the rows.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicFit {
    /// The spline (interpolating, or least-squares on the knots).
    pub spline: CubicSpline,
    /// Rows per knot interval (1: the spline passes through every row).
    pub stride: usize,
    /// Knots per period.
    pub knots: usize,
    /// Root-mean-square distance of the spline from the rows (in y).
    pub rms_deviation: f64,
    /// Largest distance of the spline from a row (in y).
    pub max_deviation: f64,
}

/// Fit `points` (x strictly increasing within one `period`, the closing
/// row excluded): interpolated when there are at most [`MAX_KNOTS`] rows,
/// else fitted by least squares with a knot on every `ceil(rows /
/// MAX_KNOTS)`-th row. None when fewer than 4 rows are given or the
/// least-squares system is singular.
pub fn fit_periodic(points: &[(f64, f64)], period: f64) -> Option<PeriodicFit> {
    let rows = points.len();
    if rows < 4 {
        return None;
    }
    let stride = rows.div_ceil(MAX_KNOTS);
    let spline = if stride == 1 {
        CubicSpline::periodic(points, period)
    } else {
        least_squares(points, period, stride)?
    };
    let (mut sum, mut max) = (0.0_f64, 0.0_f64);
    for &(x, y) in points {
        let d = (spline.eval(x).value - y).abs();
        sum += d * d;
        max = max.max(d);
    }
    Some(PeriodicFit {
        knots: rows.div_ceil(stride),
        stride,
        rms_deviation: (sum / rows as f64).sqrt(),
        max_deviation: max,
        spline,
    })
}

/// The least-squares periodic cubic spline with knots on rows 0, stride,
/// 2 stride, ...: a periodic cubic B-spline fitted by the normal equations,
/// then written as the spline through its own values at the knots (a
/// periodic C2 cubic is fixed by its knot values).
fn least_squares(points: &[(f64, f64)], period: f64, stride: usize) -> Option<CubicSpline> {
    let knots: Vec<f64> = points.iter().step_by(stride).map(|p| p.0).collect();
    let count = knots.len();
    if count < 4 {
        return None;
    }
    let mut normal = DMatrix::<f64>::zeros(count, count);
    let mut rhs = DVector::<f64>::zeros(count);
    for (row, &(x, y)) in points.iter().enumerate() {
        let span = row / stride;
        let basis = basis_at(&knots, period, span, x);
        for (a, &na) in basis.iter().enumerate() {
            let ia = (span + count + a - 3) % count;
            rhs[ia] += na * y;
            for (b, &nb) in basis.iter().enumerate() {
                let ib = (span + count + b - 3) % count;
                normal[(ia, ib)] += na * nb;
            }
        }
    }
    let coefficients = normal.cholesky()?.solve(&rhs);
    let values: Vec<(f64, f64)> = knots
        .iter()
        .enumerate()
        .map(|(span, &x)| {
            let basis = basis_at(&knots, period, span, x);
            let value = basis
                .iter()
                .enumerate()
                .map(|(a, n)| n * coefficients[(span + count + a - 3) % count])
                .sum();
            (x, value)
        })
        .collect();
    Some(CubicSpline::periodic(&values, period))
}

/// The four cubic B-spline basis values that are not zero at `x` in knot
/// span `span` ([knot span, knot span + 1), the knots repeated one period
/// on either side), for basis indices span - 3 ..= span (Cox-de Boor).
fn basis_at(knots: &[f64], period: f64, span: usize, x: f64) -> [f64; 4] {
    let count = knots.len() as isize;
    let knot = |k: isize| {
        let turns = k.div_euclid(count);
        knots[k.rem_euclid(count) as usize] + turns as f64 * period
    };
    let mut n = [0.0; 4];
    basis_in_span(knot, span as isize, x, &mut n);
    n
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    fn table(rows: usize, round: f64) -> Vec<(f64, f64)> {
        (0..rows)
            .map(|i| {
                let x = TAU * i as f64 / rows as f64;
                let y = -0.08 * (2.0 * x).sin();
                (x, (y / round).round() * round)
            })
            .collect()
    }

    #[test]
    fn small_tables_are_interpolated() {
        let points = table(180, 1e-12);
        let fit = fit_periodic(&points, TAU).unwrap();
        assert_eq!((fit.stride, fit.knots), (1, 180));
        assert!(fit.max_deviation < 1e-15);
        assert_eq!(fit.spline, CubicSpline::periodic(&points, TAU));
    }

    #[test]
    fn a_dense_rounded_table_is_fitted_with_smooth_derivatives() {
        // One turn in 100 000 rows rounded to 1e-8 rad: interpolated, the
        // third derivative is rounding noise; fitted, it is the law's.
        let points = table(100_000, 1e-8);
        let fit = fit_periodic(&points, TAU).unwrap();
        assert_eq!((fit.stride, fit.knots), (139, 720));
        assert!(fit.max_deviation < 2e-8, "{}", fit.max_deviation);
        let interpolated = CubicSpline::periodic(&points, TAU);
        let worst = |s: &CubicSpline| {
            (0..5000)
                .map(|k| {
                    let x = TAU * (k as f64 + 0.37) / 5000.0;
                    (s.eval(x).d2 - 0.32 * (2.0 * x).sin()).abs()
                })
                .fold(0.0_f64, f64::max)
        };
        assert!(worst(&fit.spline) < 1e-4, "{}", worst(&fit.spline));
        assert!(worst(&interpolated) > 1e-1, "{}", worst(&interpolated));
    }

    #[test]
    fn the_fit_reproduces_a_spline_on_its_own_knots() {
        // 2400 rows give a knot on every 4th row (600 knots): rows sampled
        // from any periodic spline on exactly those knots are fitted back
        // to it, which a wrong basis or wrong normal equations would miss.
        let knots: Vec<(f64, f64)> = (0..600)
            .map(|k| {
                let x = TAU * k as f64 / 600.0;
                (x, (3.0 * x).cos() + 0.01 * ((k * 7919) % 13) as f64)
            })
            .collect();
        let truth = CubicSpline::periodic(&knots, TAU);
        let points: Vec<(f64, f64)> = (0..2400)
            .map(|i| {
                let x = TAU * i as f64 / 2400.0;
                (x, truth.eval(x).value)
            })
            .collect();
        let fit = fit_periodic(&points, TAU).unwrap();
        assert_eq!((fit.stride, fit.knots), (4, 600));
        assert!(fit.max_deviation < 1e-12, "{}", fit.max_deviation);
        for k in 0..1000 {
            let x = TAU * (k as f64 + 0.5) / 1000.0;
            let (a, b) = (fit.spline.eval(x), truth.eval(x));
            assert!((a.value - b.value).abs() < 1e-12);
            assert!((a.d2 - b.d2).abs() < 1e-6);
        }
    }
}
