//! Cubic splines with exact derivatives: natural (table steering laws)
//! and periodic (table laws of closed gears).

/// A natural cubic spline (second derivative zero at both ends).
#[derive(Debug, Clone, PartialEq)]
pub struct CubicSpline {
    xs: Vec<f64>,
    ys: Vec<f64>,
    /// Second derivatives at the knots.
    ms: Vec<f64>,
    /// Period, for a periodic spline (x is reduced into the knot range).
    period: Option<f64>,
}

/// Value and first three derivatives at a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jet3 {
    /// Value.
    pub value: f64,
    /// First derivative.
    pub d1: f64,
    /// Second derivative.
    pub d2: f64,
    /// Third derivative.
    pub d3: f64,
}

impl CubicSpline {
    /// Build through `points` (x strictly increasing, at least 2 points).
    pub fn natural(points: &[(f64, f64)]) -> Self {
        let n = points.len();
        let xs: Vec<f64> = points.iter().map(|p| p.0).collect();
        let ys: Vec<f64> = points.iter().map(|p| p.1).collect();
        let mut ms = vec![0.0; n];
        if n > 2 {
            // Thomas algorithm on the interior equations.
            let m = n - 2;
            let mut diag = vec![0.0; m];
            let mut upper = vec![0.0; m];
            let mut rhs = vec![0.0; m];
            for k in 0..m {
                let i = k + 1;
                let h0 = xs[i] - xs[i - 1];
                let h1 = xs[i + 1] - xs[i];
                diag[k] = 2.0 * (h0 + h1);
                upper[k] = h1;
                rhs[k] = 6.0 * ((ys[i + 1] - ys[i]) / h1 - (ys[i] - ys[i - 1]) / h0);
                if k > 0 {
                    let lower = h0;
                    let w = lower / diag[k - 1];
                    diag[k] -= w * upper[k - 1];
                    rhs[k] -= w * rhs[k - 1];
                }
            }
            for k in (0..m).rev() {
                let next = if k + 1 < m { ms[k + 2] } else { 0.0 };
                ms[k + 1] = (rhs[k] - upper[k] * next) / diag[k];
            }
        }
        CubicSpline {
            xs,
            ys,
            ms,
            period: None,
        }
    }

    /// The periodic spline (C2 across the period) through `points` (x
    /// strictly increasing within less than one `period`, at least 3
    /// points): y(x + period) = y(x).
    pub fn periodic(points: &[(f64, f64)], period: f64) -> Self {
        let n = points.len();
        let mut xs: Vec<f64> = points.iter().map(|p| p.0).collect();
        let mut ys: Vec<f64> = points.iter().map(|p| p.1).collect();
        let h: Vec<f64> = (0..n)
            .map(|i| {
                if i + 1 < n {
                    xs[i + 1] - xs[i]
                } else {
                    xs[0] + period - xs[i]
                }
            })
            .collect();
        let y = |i: usize| ys[i % n];
        // Row i: h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = rhs, cyclic.
        let lower: Vec<f64> = (0..n).map(|i| h[(i + n - 1) % n]).collect();
        let diag: Vec<f64> = (0..n).map(|i| 2.0 * (lower[i] + h[i])).collect();
        let upper: Vec<f64> = h.clone();
        let rhs: Vec<f64> = (0..n)
            .map(|i| 6.0 * ((y(i + 1) - y(i)) / h[i] - (y(i) - y(i + n - 1)) / lower[i]))
            .collect();
        let mut ms = cyclic_tridiagonal(&lower, &diag, &upper, &rhs);
        xs.push(xs[0] + period);
        ys.push(ys[0]);
        ms.push(ms[0]);
        CubicSpline {
            xs,
            ys,
            ms,
            period: Some(period),
        }
    }

    /// The knots' x values.
    pub fn knots(&self) -> &[f64] {
        &self.xs
    }

    fn segment(&self, x: f64) -> usize {
        let last = self.xs.len() - 2;
        match self.xs.partition_point(|&k| k <= x) {
            0 => 0,
            i => (i - 1).min(last),
        }
    }

    /// Value and derivatives at `x` (the end cubics extend past the knots
    /// of a natural spline; a periodic one repeats).
    pub fn eval(&self, x: f64) -> Jet3 {
        let x = match self.period {
            Some(p) => self.xs[0] + (x - self.xs[0]).rem_euclid(p),
            None => x,
        };
        let i = self.segment(x);
        let (x0, x1) = (self.xs[i], self.xs[i + 1]);
        let (y0, y1) = (self.ys[i], self.ys[i + 1]);
        let (m0, m1) = (self.ms[i], self.ms[i + 1]);
        let h = x1 - x0;
        let a = x1 - x;
        let b = x - x0;
        let c0 = y0 / h - m0 * h / 6.0;
        let c1 = y1 / h - m1 * h / 6.0;
        Jet3 {
            value: m0 * a.powi(3) / (6.0 * h) + m1 * b.powi(3) / (6.0 * h) + c0 * a + c1 * b,
            d1: -m0 * a * a / (2.0 * h) + m1 * b * b / (2.0 * h) - c0 + c1,
            d2: (m0 * a + m1 * b) / h,
            d3: (m1 - m0) / h,
        }
    }

    /// The smallest first derivative on the knot range, exactly (it is a
    /// quadratic on each segment): returns (x, derivative).
    pub fn min_derivative(&self) -> (f64, f64) {
        let mut best = (self.xs[0], f64::INFINITY);
        for i in 0..self.xs.len() - 1 {
            let (x0, x1) = (self.xs[i], self.xs[i + 1]);
            let mut candidates = vec![x0, x1];
            let (m0, m1) = (self.ms[i], self.ms[i + 1]);
            if m0 != m1 {
                // S'' is linear: zero where m0 + (m1 - m0) t = 0.
                let t = m0 / (m0 - m1);
                if (0.0..=1.0).contains(&t) {
                    candidates.push(x0 + t * (x1 - x0));
                }
            }
            for x in candidates {
                let d = self.eval(x.clamp(x0, x1)).d1;
                if d < best.1 {
                    best = (x, d);
                }
            }
        }
        best
    }
}

/// Solve a cyclic tridiagonal system by the Thomas algorithm with a
/// Sherman-Morrison correction for the corners. Row i reads
/// lower\[i\] x\[i-1\] + diag\[i\] x\[i\] + upper\[i\] x\[i+1\] = rhs\[i\],
/// indices modulo n (n >= 3).
fn cyclic_tridiagonal(lower: &[f64], diag: &[f64], upper: &[f64], rhs: &[f64]) -> Vec<f64> {
    let n = diag.len();
    let (alpha, beta) = (lower[0], upper[n - 1]);
    let gamma = -diag[0];
    let mut b = diag.to_vec();
    b[0] -= gamma;
    b[n - 1] -= alpha * beta / gamma;
    let solve = |r: &[f64]| -> Vec<f64> {
        let (mut c, mut d) = (vec![0.0; n], vec![0.0; n]);
        c[0] = upper[0] / b[0];
        d[0] = r[0] / b[0];
        for i in 1..n {
            let w = b[i] - lower[i] * c[i - 1];
            c[i] = upper[i] / w;
            d[i] = (r[i] - lower[i] * d[i - 1]) / w;
        }
        for i in (0..n - 1).rev() {
            d[i] -= c[i] * d[i + 1];
        }
        d
    };
    let x = solve(rhs);
    let mut u = vec![0.0; n];
    u[0] = gamma;
    u[n - 1] = beta;
    let z = solve(&u);
    let fact = (x[0] + alpha * x[n - 1] / gamma) / (1.0 + z[0] + alpha * z[n - 1] / gamma);
    x.iter().zip(&z).map(|(x, z)| x - fact * z).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_free_line_and_knots() {
        let s = CubicSpline::natural(&[(0.0, 0.0), (0.5, 0.5), (1.0, 1.0)]);
        let j = s.eval(0.3);
        assert!((j.value - 0.3).abs() < 1e-15 && (j.d1 - 1.0).abs() < 1e-15);
        let s = CubicSpline::natural(&[(0.0, 0.0), (0.3, 0.5), (0.7, 0.6), (1.0, 1.0)]);
        for (x, y) in [(0.0, 0.0), (0.3, 0.5), (0.7, 0.6), (1.0, 1.0)] {
            assert!((s.eval(x).value - y).abs() < 1e-14);
        }
        assert!(s.eval(0.0).d2.abs() < 1e-14 && s.eval(1.0).d2.abs() < 1e-14);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        let s = CubicSpline::natural(&[(0.0, 0.0), (0.2, 0.1), (0.6, 0.7), (1.0, 1.0)]);
        let h = 1e-6;
        for x in [0.1, 0.35, 0.8] {
            let fd = (s.eval(x + h).value - s.eval(x - h).value) / (2.0 * h);
            assert!((fd - s.eval(x).d1).abs() < 1e-8);
            let fd2 = (s.eval(x + h).d1 - s.eval(x - h).d1) / (2.0 * h);
            assert!((fd2 - s.eval(x).d2).abs() < 1e-6);
        }
    }

    #[test]
    fn periodic_spline_is_c2_across_the_period_and_fits_a_sine() {
        let tau = 2.0 * std::f64::consts::PI;
        let n = 72;
        let points: Vec<(f64, f64)> = (0..n)
            .map(|k| {
                let x = 0.3 + tau * k as f64 / n as f64 + 0.01 * (k % 3) as f64;
                (x, (2.0 * x).sin())
            })
            .collect();
        let s = CubicSpline::periodic(&points, tau);
        for (x, y) in &points {
            assert!((s.eval(*x).value - y).abs() < 1e-14);
            assert!((s.eval(*x + tau).value - y).abs() < 1e-13);
        }
        // Across the wrap: value, slope and curvature continuous.
        let (a, b) = (s.eval(0.3 + tau - 1e-9), s.eval(0.3 + 1e-9));
        assert!((a.value - b.value).abs() < 1e-8 && (a.d1 - b.d1).abs() < 1e-7);
        assert!((a.d2 - b.d2).abs() < 1e-6);
        for k in 0..1000 {
            let x = tau * k as f64 / 1000.0;
            let j = s.eval(x);
            assert!((j.value - (2.0 * x).sin()).abs() < 2e-5, "{x}");
            assert!((j.d1 - 2.0 * (2.0 * x).cos()).abs() < 2e-3);
        }
    }

    #[test]
    fn finds_a_negative_slope() {
        let s = CubicSpline::natural(&[(0.0, 0.0), (0.4, 0.6), (0.6, 0.4), (1.0, 1.0)]);
        let (x, d) = s.min_derivative();
        assert!(d < 0.0 && x > 0.4 && x < 0.6);
    }
}
