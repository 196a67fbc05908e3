//! The involute function and the tooth half-angles that follow from it,
//! shared by every involute gear.

/// The involute function inv(a) = tan(a) - a.
pub fn inv(a: f64) -> f64 {
    a.tan() - a
}

/// The angle whose involute is `v` (Newton from a cube-root start).
pub fn inv_inverse(v: f64) -> f64 {
    let mut a = (3.0 * v).cbrt();
    for _ in 0..50 {
        let f = inv(a) - v;
        a -= f / a.tan().powi(2);
    }
    a
}

/// Half-angle at radius `rho` of an involute tooth (or space) of width `s`
/// on the pitch radius `r` of pressure angle `alpha` and base radius `rb`:
/// s / 2r + inv(alpha) - inv(alpha at rho).
pub fn half_angle(s: f64, r: f64, alpha: f64, rb: f64, rho: f64) -> f64 {
    s / (2.0 * r) + inv(alpha) - inv((rb / rho).min(1.0).acos())
}
