//! Third-order jets (dual numbers): a value with its first three
//! derivatives, so laws, pitch radii and curvatures need no finite
//! differences.

use super::spline::Jet3;
use num_dual::Dual3_64;

/// Third-order jet: value and three derivatives.
pub type Jet = Dual3_64;

/// A jet for the independent variable `x`.
pub fn variable(x: f64) -> Jet {
    Jet::from_re(x).derivative()
}

/// f(u(x)) as a jet in x, from f's value and derivatives at u and u's jet
/// (the chain rule to third order).
pub fn compose(f: Jet3, u: Jet) -> Jet {
    Jet::new(
        f.value,
        f.d1 * u.v1,
        f.d2 * u.v1 * u.v1 + f.d1 * u.v2,
        f.d3 * u.v1.powi(3) + 3.0 * f.d2 * u.v1 * u.v2 + f.d1 * u.v3,
    )
}
