//! A pitch curve parametrised by arc length, with its moving frame.
//!
//! Arc length s is measured from the pitch point at theta = 0 and grows
//! with theta on both gears (the gears roll without slip, so a contact at s
//! on one curve meets s on the other).

use super::pitch::pitch_points;
use super::Transmission;
use crate::math::quadrature::gauss_legendre;

/// Point, unit tangent (direction of growing s), outward unit normal and
/// curvature (positive where convex) at one arc length.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    /// Point, mm (gear frame).
    pub p: [f64; 2],
    /// Unit tangent.
    pub t: [f64; 2],
    /// Outward unit normal.
    pub n: [f64; 2],
    /// Curvature, 1/mm, positive where convex.
    pub curvature: f64,
    /// Drive angle at this point, rad.
    pub theta: f64,
}

/// Which gear of the pair.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Member {
    /// The drive gear (traversed clockwise as theta grows).
    Drive,
    /// The driven gear (traversed counter-clockwise as theta grows).
    Driven,
}

/// One gear's pitch curve by arc length.
pub struct ArcLengthCurve<'a> {
    law: &'a dyn Transmission,
    center_distance: f64,
    member: Member,
    thetas: Vec<f64>,
    arcs: Vec<f64>,
    speeds: Vec<f64>,
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

impl<'a> ArcLengthCurve<'a> {
    /// Tabulate s(theta) on [theta_lo, theta_hi] (theta_lo < 0 < theta_hi).
    pub fn new(
        law: &'a dyn Transmission,
        center_distance: f64,
        member: Member,
        theta_lo: f64,
        theta_hi: f64,
    ) -> Self {
        let n = 4000;
        let (nodes, weights) = gauss_legendre(6);
        let mut curve = ArcLengthCurve {
            law,
            center_distance,
            member,
            thetas: Vec::new(),
            arcs: Vec::new(),
            speeds: Vec::new(),
            nodes: nodes.clone(),
            weights: weights.clone(),
        };
        let mut breaks = law.breakpoints();
        breaks.extend(law.breakpoints().iter().map(|b| -b));
        let mut grid: Vec<f64> = (0..=n)
            .map(|k| theta_lo + (theta_hi - theta_lo) * k as f64 / n as f64)
            .collect();
        grid.push(0.0);
        grid.extend(
            breaks
                .into_iter()
                .filter(|b| *b > theta_lo && *b < theta_hi),
        );
        grid.sort_by(f64::total_cmp);
        grid.dedup();
        let zero = grid.iter().position(|t| *t == 0.0).unwrap_or(0);
        let mut arcs = vec![0.0; grid.len()];
        let integrate = |a: f64, b: f64| {
            let (m, h) = (0.5 * (a + b), 0.5 * (b - a));
            nodes
                .iter()
                .zip(&weights)
                .map(|(x, w)| w * h * curve.speed(m + h * x))
                .sum::<f64>()
        };
        for i in zero + 1..grid.len() {
            arcs[i] = arcs[i - 1] + integrate(grid[i - 1], grid[i]);
        }
        for i in (0..zero).rev() {
            arcs[i] = arcs[i + 1] - integrate(grid[i], grid[i + 1]);
        }
        curve.speeds = grid.iter().map(|t| curve.speed(*t)).collect();
        curve.thetas = grid;
        curve.arcs = arcs;
        curve
    }

    fn derivatives(&self, theta: f64) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let (drive, driven) = pitch_points(self.law, self.center_distance, theta);
        match self.member {
            Member::Drive => drive,
            Member::Driven => driven,
        }
    }

    fn speed(&self, theta: f64) -> f64 {
        let d = self.derivatives(theta).1;
        d[0].hypot(d[1])
    }

    /// Arc-length range covered.
    pub fn range(&self) -> (f64, f64) {
        (self.arcs[0], self.arcs[self.arcs.len() - 1])
    }

    /// Arc length at a drive angle inside the table.
    pub fn arc_at(&self, theta: f64) -> f64 {
        let i = self
            .thetas
            .partition_point(|t| *t <= theta)
            .clamp(1, self.thetas.len() - 1);
        let a = self.thetas[i - 1];
        let (m, h) = (0.5 * (a + theta), 0.5 * (theta - a));
        self.arcs[i - 1]
            + self
                .nodes
                .iter()
                .zip(&self.weights)
                .map(|(x, w)| w * h * self.speed(m + h * x))
                .sum::<f64>()
    }

    /// Drive angle at arc length `s`: cubic Hermite interpolation of
    /// theta(s) on the table, with the exact slopes 1 / |P'| at its nodes
    /// (the table spacing makes the interpolation error ~1e-16 rad; a test
    /// checks it against Newton on the integrated arc length).
    pub fn theta_at(&self, s: f64) -> f64 {
        let i = self
            .arcs
            .partition_point(|a| *a <= s)
            .clamp(1, self.arcs.len() - 1);
        let (s0, s1) = (self.arcs[i - 1], self.arcs[i]);
        let (t0, t1) = (self.thetas[i - 1], self.thetas[i]);
        let h = s1 - s0;
        let (m0, m1) = (h / self.speeds[i - 1], h / self.speeds[i]);
        let x = (s - s0) / h;
        let (x2, x3) = (x * x, x * x * x);
        (2.0 * x3 - 3.0 * x2 + 1.0) * t0
            + (x3 - 2.0 * x2 + x) * m0
            + (-2.0 * x3 + 3.0 * x2) * t1
            + (x3 - x2) * m1
    }

    /// Drive angle at arc length `s` by Newton on the integrated arc length
    /// (the slow reference for `theta_at`).
    pub fn theta_at_newton(&self, s: f64) -> f64 {
        let mut theta = self.theta_at(s);
        for _ in 0..6 {
            let step = (self.arc_at(theta) - s) / self.speed(theta);
            theta -= step;
            if step.abs() < 1e-15 {
                break;
            }
        }
        theta
    }

    /// The frame at arc length `s`.
    pub fn frame(&self, s: f64) -> Frame {
        let theta = self.theta_at(s);
        let (p, d1, d2) = self.derivatives(theta);
        let speed = d1[0].hypot(d1[1]);
        let t = [d1[0] / speed, d1[1] / speed];
        let (n, orientation) = match self.member {
            // Drive: clockwise, interior on the right, outward on the left.
            Member::Drive => ([-t[1], t[0]], -1.0),
            Member::Driven => ([t[1], -t[0]], 1.0),
        };
        let kappa = (d1[0] * d2[1] - d1[1] * d2[0]) / speed.powi(3);
        Frame {
            p,
            t,
            n,
            curvature: orientation * kappa,
            theta,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gears::noncircular::ConstantRatio;

    #[test]
    fn hermite_inverse_matches_newton_and_circles() {
        let law = ConstantRatio(0.7);
        let curve = ArcLengthCurve::new(&law, 170.0, Member::Drive, -0.8, 0.9);
        // Drive radius a k / (1 + k) = 70 mm: s = 70 theta.
        for s in [-50.0, -3.0, 0.0, 12.5, 60.0] {
            assert!((curve.theta_at(s) - s / 70.0).abs() < 1e-13);
            assert!((curve.theta_at(s) - curve.theta_at_newton(s)).abs() < 1e-14);
            let f = curve.frame(s);
            assert!((f.curvature - 1.0 / 70.0).abs() < 1e-12);
        }
    }
}
