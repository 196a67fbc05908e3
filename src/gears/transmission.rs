//! Transmission laws: the driven angle psi as a function of the drive
//! angle theta, the one input every gear pair kernel takes.

use crate::math::jet::{compose, Jet};
use crate::math::spline::CubicSpline;

/// A transmission law: driven angle psi as a function of the drive angle.
pub trait Transmission: Sync {
    /// psi(theta) with derivatives.
    fn psi(&self, theta: Jet) -> Jet;
    /// Drive angles (>= 0; mirrored for < 0) where a derivative may jump.
    fn breakpoints(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// psi = ratio * theta: a pair of circular gears (the exact involute case).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConstantRatio(pub f64);

impl Transmission for ConstantRatio {
    fn psi(&self, theta: Jet) -> Jet {
        theta * self.0
    }
}

/// A law given as an expression of the drive angle (radians).
#[derive(Debug, Clone, PartialEq)]
pub struct ExpressionLaw(pub crate::math::expr::Expr);

impl Transmission for ExpressionLaw {
    fn psi(&self, theta: Jet) -> Jet {
        self.0.eval(theta)
    }
}

/// A law given as points (theta, psi) in radians, interpolated by a
/// natural cubic spline (C2).
#[derive(Debug, Clone, PartialEq)]
pub struct TableLaw(pub CubicSpline);

impl Transmission for TableLaw {
    fn psi(&self, theta: Jet) -> Jet {
        compose(self.0.eval(theta.re), theta)
    }
}

/// A closed pair's law given as points (theta, psi) in radians over one
/// turn: psi - theta interpolated by a periodic cubic spline (C2 all round),
/// so psi(theta + 2 pi) = psi(theta) + 2 pi exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicTableLaw(pub CubicSpline);

impl Transmission for PeriodicTableLaw {
    fn psi(&self, theta: Jet) -> Jet {
        theta + compose(self.0.eval(theta.re), theta)
    }
}
