//! Pitch curves of a non-circular pair from its law psi (eqs 7.30-7.36).
//!
//! r1 = a psi' / (1 + psi'), r2 = a / (1 + psi'). Frames (issue-3 DXF
//! convention): each gear's rotation centre at its origin, drawn at theta = 0,
//! the driven centre at (a, 0) in the assembly; the drive turns
//! counter-clockwise by theta and the driven clockwise by psi(theta). The
//! contact point then sits at (r1, 0) of the assembly, so in the gears' own
//! frames
//!   drive:  P1(theta) = r1 (cos theta, -sin theta)
//!   driven: P2(theta) = -r2 (cos psi, sin psi).
//! The thesis (eqs 7.35/7.36) measures the polar angle from its y axis
//! instead: x1 = r1 sin(d1), y1 = r1 cos(d1); the curves are the same up to
//! that rotation and the driven gear's sense.

use crate::gears::transmission::Transmission;
use crate::math::jet::variable;
use crate::math::quadrature::gauss_legendre;
use num_dual::{Dual2_64, DualNum};

/// One sample of a pair's pitch curves.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct PitchSample {
    /// Drive angle theta, rad.
    pub theta: f64,
    /// Driven angle psi, rad.
    pub psi: f64,
    /// Speed ratio psi' = omega2 / omega1 (= 1 / i12 of eq 7.30).
    pub ratio: f64,
    /// Drive pitch radius r1, mm.
    pub r1: f64,
    /// Driven pitch radius r2, mm.
    pub r2: f64,
    /// Arc length along the drive pitch curve from theta = 0, mm.
    pub arc_drive: f64,
    /// Arc length along the driven pitch curve from theta = 0, mm.
    pub arc_driven: f64,
    /// Radius of curvature of the drive pitch curve, mm; positive convex.
    pub rho_drive: f64,
    /// Radius of curvature of the driven pitch curve, mm; positive convex.
    pub rho_driven: f64,
    /// psi from integrating r1 / (a - r1) (eq 7.34), rad.
    pub psi_integrated: f64,
}

/// Position and the first two derivatives of a plane curve at a parameter.
type Curve2 = ([f64; 2], [f64; 2], [f64; 2]);

/// Drive and driven pitch-curve points with derivatives in theta.
pub fn pitch_points(law: &dyn Transmission, a: f64, theta: f64) -> (Curve2, Curve2) {
    let psi = law.psi(variable(theta));
    // psi' as a second-order jet in theta: (psi', psi'', psi''').
    let slope = Dual2_64::new(psi.v1, psi.v2, psi.v3);
    let r1 = slope / (slope + 1.0) * a;
    let r2 = (slope + 1.0).recip() * a;
    let t = Dual2_64::from_re(theta).derivative();
    let p = Dual2_64::new(psi.re, psi.v1, psi.v2);
    let drive = [r1 * t.cos(), -(r1 * t.sin())];
    let driven = [-(r2 * p.cos()), -(r2 * p.sin())];
    let split = |c: [Dual2_64; 2]| ([c[0].re, c[1].re], [c[0].v1, c[1].v1], [c[0].v2, c[1].v2]);
    (split(drive), split(driven))
}

/// Radius of curvature relative to the traversal `orientation` (+1 for a
/// counter-clockwise curve about its centre): positive where convex.
fn relative_rho(c: &Curve2, orientation: f64) -> f64 {
    let (_, d1, d2) = c;
    let speed = d1[0].hypot(d1[1]);
    let kappa = (d1[0] * d2[1] - d1[1] * d2[0]) / speed.powi(3);
    orientation / kappa
}

fn speed(c: &Curve2) -> f64 {
    c.1[0].hypot(c.1[1])
}

/// The sampled pitch curves and their checks.
#[derive(Debug, Clone, PartialEq)]
pub struct PitchCurves {
    /// Centre distance a, mm.
    pub center_distance: f64,
    /// Samples from -theta_max to +theta_max.
    pub samples: Vec<PitchSample>,
    /// Largest |psi_integrated - psi| (eq 7.34 check), rad.
    pub max_integration_error: f64,
    /// Largest |arc_drive - arc_driven| (rolling without slip), mm.
    pub max_arc_mismatch: f64,
    /// Angle between the drive curve's tangents either side of theta = 0, deg.
    pub tangent_jump_at_zero_deg: f64,
    /// Smallest radius of curvature (either gear, positive = convex), mm.
    pub min_rho: f64,
}

impl PitchCurves {
    /// Whether both curves are convex everywhere.
    pub fn convex(&self) -> bool {
        self.samples
            .iter()
            .all(|s| s.rho_drive > 0.0 && s.rho_driven > 0.0)
    }

    /// Total drive-curve arc length over the travel, mm.
    pub fn arc_length(&self) -> f64 {
        let first = self.samples.first().map_or(0.0, |s| s.arc_drive);
        let last = self.samples.last().map_or(0.0, |s| s.arc_drive);
        last - first
    }
}

/// Sample the pitch curves over +-theta_max with `samples` points (odd).
pub fn pitch_curves(law: &dyn Transmission, a: f64, t_max: f64, samples: usize) -> PitchCurves {
    let thetas: Vec<f64> = (0..samples)
        .map(|i| -t_max + 2.0 * t_max * i as f64 / (samples - 1) as f64)
        .collect();
    let zero = samples / 2;
    let mut breaks: Vec<f64> = law.breakpoints();
    breaks.extend(law.breakpoints().iter().map(|b| -b));
    breaks.sort_by(f64::total_cmp);
    let (nodes, weights) = gauss_legendre(4);
    // Integrands at one drive angle: [r1 / (a - r1) (eq 7.34), |P1'|, |P2'|].
    let integrands = |t: f64| -> [f64; 3] {
        let slope = law.psi(variable(t)).v1;
        let r1 = a * slope / (1.0 + slope);
        let (drive, driven) = pitch_points(law, a, t);
        [r1 / (a - r1), speed(&drive), speed(&driven)]
    };
    // Integrate over [t0, t1], split at the law's breakpoints.
    let integrate = |t0: f64, t1: f64| -> [f64; 3] {
        let (lo, hi) = (t0.min(t1), t0.max(t1));
        let mut cuts = vec![lo];
        cuts.extend(breaks.iter().copied().filter(|b| *b > lo && *b < hi));
        cuts.push(hi);
        let mut sum = [0.0; 3];
        for w in cuts.windows(2) {
            let (m, h) = (0.5 * (w[0] + w[1]), 0.5 * (w[1] - w[0]));
            for (x, wt) in nodes.iter().zip(&weights) {
                let f = integrands(m + h * x);
                for k in 0..3 {
                    sum[k] += wt * h * f[k];
                }
            }
        }
        let sign = if t1 >= t0 { 1.0 } else { -1.0 };
        sum.map(|v| sign * v)
    };

    // Cumulative integrals outward from theta = 0 in both directions.
    let n = thetas.len();
    let mut cumulative = vec![[0.0; 3]; n];
    let mut accumulate = |i: usize, j: usize| {
        let step = integrate(thetas[j], thetas[i]);
        cumulative[i] = [0, 1, 2].map(|k| cumulative[j][k] + step[k]);
    };
    for i in zero + 1..n {
        accumulate(i, i - 1);
    }
    for i in (0..zero).rev() {
        accumulate(i, i + 1);
    }

    let mut out = Vec::with_capacity(n);
    let mut max_integration_error: f64 = 0.0;
    let mut max_arc_mismatch: f64 = 0.0;
    let mut min_rho = f64::INFINITY;
    for (i, &theta) in thetas.iter().enumerate() {
        let psi = law.psi(variable(theta));
        let (drive, driven) = pitch_points(law, a, theta);
        let sample = PitchSample {
            theta,
            psi: psi.re,
            ratio: psi.v1,
            r1: a * psi.v1 / (1.0 + psi.v1),
            r2: a / (1.0 + psi.v1),
            arc_drive: cumulative[i][1],
            arc_driven: cumulative[i][2],
            rho_drive: relative_rho(&drive, -1.0),
            rho_driven: relative_rho(&driven, 1.0),
            psi_integrated: cumulative[i][0],
        };
        max_integration_error =
            max_integration_error.max((sample.psi_integrated - sample.psi).abs());
        max_arc_mismatch = max_arc_mismatch.max((sample.arc_drive - sample.arc_driven).abs());
        min_rho = min_rho.min(sample.rho_drive.min(sample.rho_driven));
        out.push(sample);
    }
    let eps = 1e-9;
    let tangent = |t: f64| {
        let d = pitch_points(law, a, t).0 .1;
        d[1].atan2(d[0])
    };
    let jump = (tangent(eps) - tangent(-eps)).abs().to_degrees();
    PitchCurves {
        center_distance: a,
        samples: out,
        max_integration_error,
        max_arc_mismatch,
        tangent_jump_at_zero_deg: jump,
        min_rho,
    }
}
