//! A pitch curve parametrised by arc length, with its moving frame.
//!
//! Arc length s is measured from the pitch point at theta = 0 and grows
//! with theta on both gears (the gears roll without slip, so a contact at s
//! on one curve meets s on the other).

use super::pitch::pitch_points;
use crate::gears::transmission::Transmission;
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
    /// Arc length of each table interval (entry i: nodes i - 1 to i),
    /// integrated on its own so frames do not difference large arcs.
    gaps: Vec<f64>,
    /// Uniform buckets over the arc range: the first node of each bucket
    /// (finds a frame's interval without a binary search).
    buckets: Vec<usize>,
    jets: Vec<NodeJet>,
    nodes: Vec<f64>,
    weights: Vec<f64>,
}

/// Exact values at one table node, derivatives in arc length: point, dp/ds,
/// d2p/ds2, dtheta/ds, d2theta/ds2.
#[derive(Debug, Clone, Copy, PartialEq)]
struct NodeJet {
    p: [f64; 2],
    ps: [f64; 2],
    pss: [f64; 2],
    theta_s: f64,
    theta_ss: f64,
}

/// Quintic Hermite basis on [0, 1] for f0, f0', f0'', f1, f1', f1''.
fn quintic_basis(x: f64) -> [f64; 6] {
    let (x2, x3) = (x * x, x * x * x);
    let (x4, x5) = (x3 * x, x3 * x2);
    [
        1.0 - 10.0 * x3 + 15.0 * x4 - 6.0 * x5,
        x - 6.0 * x3 + 8.0 * x4 - 3.0 * x5,
        0.5 * (x2 - 3.0 * x3 + 3.0 * x4 - x5),
        10.0 * x3 - 15.0 * x4 + 6.0 * x5,
        -4.0 * x3 + 7.0 * x4 - 3.0 * x5,
        0.5 * (x3 - 2.0 * x4 + x5),
    ]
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
        // Three Gauss points per table interval: the error, ~h^7 |s^(6)|,
        // is below rounding at 4000 intervals.
        let (nodes, weights) = gauss_legendre(3);
        let mut curve = ArcLengthCurve {
            law,
            center_distance,
            member,
            thetas: Vec::new(),
            arcs: Vec::new(),
            speeds: Vec::new(),
            gaps: Vec::new(),
            buckets: Vec::new(),
            jets: Vec::new(),
            nodes: nodes.clone(),
            weights: weights.clone(),
        };
        let mut breaks = law.breakpoints();
        breaks.extend(law.breakpoints().iter().map(|b| -b));
        let mut fixed: Vec<f64> = breaks
            .into_iter()
            .filter(|b| *b > theta_lo && *b < theta_hi)
            .collect();
        fixed.push(0.0);
        // Uniform nodes, less those crowding a fixed one (a tiny interval
        // would amplify rounding in the interpolated derivatives).
        let spacing = (theta_hi - theta_lo) / n as f64;
        let mut grid: Vec<f64> = (0..=n)
            .map(|k| theta_lo + spacing * k as f64)
            .filter(|t| fixed.iter().all(|f| (t - f).abs() > 0.25 * spacing))
            .collect();
        grid.extend(fixed);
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
        let mut gaps = vec![0.0; grid.len()];
        for i in 1..grid.len() {
            gaps[i] = integrate(grid[i - 1], grid[i]);
        }
        for i in zero + 1..grid.len() {
            arcs[i] = arcs[i - 1] + gaps[i];
        }
        for i in (0..zero).rev() {
            arcs[i] = arcs[i + 1] - gaps[i + 1];
        }
        curve.gaps = gaps;
        curve.jets = grid.iter().map(|t| curve.node_jet(*t)).collect();
        curve.speeds = curve.jets.iter().map(|j| 1.0 / j.theta_s).collect();
        curve.thetas = grid;
        let (first, span) = (arcs[0], arcs[arcs.len() - 1] - arcs[0]);
        curve.buckets = (0..arcs.len())
            .map(|k| {
                let at = first + span * k as f64 / arcs.len() as f64;
                arcs.partition_point(|a| *a <= at).max(1)
            })
            .collect();
        curve.arcs = arcs;
        curve
    }

    /// The table interval [i - 1, i] holding arc length `s` (clamped to
    /// the table).
    fn interval(&self, s: f64) -> usize {
        let last = self.arcs.len() - 1;
        let (first, span) = (self.arcs[0], self.arcs[last] - self.arcs[0]);
        let k = ((s - first) / span * self.buckets.len() as f64).floor();
        if !(k >= 0.0 && k < self.buckets.len() as f64) {
            return if s < first { 1 } else { last };
        }
        let mut i = self.buckets[k as usize];
        while i < last && self.arcs[i] <= s {
            i += 1;
        }
        i
    }

    fn derivatives(&self, theta: f64) -> ([f64; 2], [f64; 2], [f64; 2]) {
        let (drive, driven) = pitch_points(self.law, self.center_distance, theta);
        match self.member {
            Member::Drive => drive,
            Member::Driven => driven,
        }
    }

    fn node_jet(&self, theta: f64) -> NodeJet {
        let (p, d1, d2) = self.derivatives(theta);
        let speed = (d1[0] * d1[0] + d1[1] * d1[1]).sqrt();
        let t = [d1[0] / speed, d1[1] / speed];
        // d/ds = (1 / speed) d/dtheta; d(speed)/dtheta = t . d2.
        let speed_dot = t[0] * d2[0] + t[1] * d2[1];
        let s2 = speed * speed;
        NodeJet {
            p,
            ps: t,
            pss: [
                (d2[0] - t[0] * speed_dot) / s2,
                (d2[1] - t[1] * speed_dot) / s2,
            ],
            theta_s: 1.0 / speed,
            theta_ss: -speed_dot / (s2 * speed),
        }
    }

    fn speed(&self, theta: f64) -> f64 {
        let d = self.derivatives(theta).1;
        (d[0] * d[0] + d[1] * d[1]).sqrt()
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

    /// The frame at arc length `s`: quintic Hermite interpolation of the
    /// point (and of theta) on the table, from the exact point, tangent and
    /// d2p/ds2 at its nodes. The nodes include every breakpoint of the law,
    /// so each interval is smooth; a test bounds the deviation from
    /// [`Self::frame_exact`] (1e-11 mm, curvature 1e-8 relative).
    pub fn frame(&self, s: f64) -> Frame {
        let i = self.interval(s);
        let (s0, h) = (self.arcs[i - 1], self.gaps[i]);
        let (j0, j1) = (&self.jets[i - 1], &self.jets[i]);
        let x = (s - s0) / h;
        let b = quintic_basis(x);
        // The point: quintic Hermite, in differences from node 0 (the
        // basis' H0 + H3 = 1).
        let p = [0, 1].map(|c| {
            j0.p[c]
                + b[1] * h * j0.ps[c]
                + b[2] * h * h * j0.pss[c]
                + b[3] * (j1.p[c] - j0.p[c])
                + b[4] * h * j1.ps[c]
                + b[5] * h * h * j1.pss[c]
        });
        // Tangent and its derivative: cubic Hermite of dp/ds from dp/ds and
        // d2p/ds2 (no point differences, whose rounding the quintic's
        // second derivative would amplify by 1 / h^2).
        let (x2, x3) = (x * x, x * x * x);
        let (h01, h10, h11) = (-2.0 * x3 + 3.0 * x2, x3 - 2.0 * x2 + x, x3 - x2);
        let (d01, d10, d11) = (
            6.0 * x - 6.0 * x2,
            3.0 * x2 - 4.0 * x + 1.0,
            3.0 * x2 - 2.0 * x,
        );
        let d1 = [0, 1].map(|c| {
            j0.ps[c] + h01 * (j1.ps[c] - j0.ps[c]) + h * (h10 * j0.pss[c] + h11 * j1.pss[c])
        });
        let d2 =
            [0, 1].map(|c| d01 * (j1.ps[c] - j0.ps[c]) / h + d10 * j0.pss[c] + d11 * j1.pss[c]);
        let (t0, t1) = (self.thetas[i - 1], self.thetas[i]);
        let theta = t0
            + b[1] * h * j0.theta_s
            + b[2] * h * h * j0.theta_ss
            + b[3] * (t1 - t0)
            + b[4] * h * j1.theta_s
            + b[5] * h * h * j1.theta_ss;
        self.frame_from(p, d1, d2, theta)
    }

    /// The frame at arc length `s` from the law itself (theta by the
    /// Hermite inverse, then the pitch point's derivatives): the slow
    /// reference for [`Self::frame`], and the independent route of the
    /// pitch-curve file checks.
    pub fn frame_exact(&self, s: f64) -> Frame {
        let theta = self.theta_at(s);
        let (p, d1, d2) = self.derivatives(theta);
        self.frame_from(p, d1, d2, theta)
    }

    fn frame_from(&self, p: [f64; 2], d1: [f64; 2], d2: [f64; 2], theta: f64) -> Frame {
        let speed = (d1[0] * d1[0] + d1[1] * d1[1]).sqrt();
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
    use crate::gears::transmission::ConstantRatio;

    #[test]
    fn hermite_inverse_matches_newton_and_circles() {
        let law = ConstantRatio(0.7);
        let curve = ArcLengthCurve::new(&law, 170.0, Member::Drive, -0.8, 0.9);
        // Drive radius a k / (1 + k) = 70 mm: s = 70 theta.
        for s in [-50.0, -3.0, 0.0, 12.5, 60.0] {
            assert!((curve.theta_at(s) - s / 70.0).abs() < 1e-13);
            assert!((curve.theta_at(s) - curve.theta_at_newton(s)).abs() < 1e-14);
            let f = curve.frame(s);
            assert!(
                (f.curvature - 1.0 / 70.0).abs() < 1e-12,
                "{:e}",
                f.curvature - 1.0 / 70.0
            );
        }
    }

    #[test]
    fn tabulated_frame_matches_the_law() {
        let law = crate::gears::transmission::ExpressionLaw(
            crate::math::expr::Expr::parse("theta - 0.08*sin(2*theta)").unwrap(),
        );
        for member in [Member::Drive, Member::Driven] {
            let curve = ArcLengthCurve::new(&law, 36.0, member, -4.0, 4.0);
            let (lo, hi) = curve.range();
            for k in 0..=5000 {
                let s = lo + (hi - lo) * (k as f64 + 0.37) / 5001.0;
                let (a, b) = (curve.frame(s), curve.frame_exact(s));
                let d = (a.p[0] - b.p[0]).hypot(a.p[1] - b.p[1]);
                let dt = (a.t[0] - b.t[0]).hypot(a.t[1] - b.t[1]);
                assert!(d < 1e-11 && dt < 1e-11, "s {s}: {d:e} {dt:e}");
                assert!((a.curvature / b.curvature - 1.0).abs() < 1e-8);
                assert!((a.theta - b.theta).abs() < 1e-12);
            }
        }
    }
}
