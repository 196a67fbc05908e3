//! Named tolerances: the slack a comparison allows for floating-point
//! rounding, apart from any tolerance a design or a check declares.
//!
//! Part coordinates are at most a few metres, where f64 rounding is about
//! 1e-13 mm; these slacks sit well above rounding and far below any
//! manufacturing figure (the finest arc-fit tolerance allowed is 1e-6 mm).

/// Rounding slack on a length, mm (an end point on an element, a bound
/// that must contain what it bounds).
pub const LENGTH_ROUNDING: f64 = 1e-12;

/// Rounding slack on an angle (rad) or a curve parameter in [0, 1].
pub const ANGLE_ROUNDING: f64 = 1e-12;

/// Margin added to a pruning bound, mm: a pair rejected by the bound can
/// never be one that the exact test, with its rounding, would accept.
pub const BOUND_MARGIN: f64 = 1e-9;

/// Relative slack between two quantities that are equal in exact
/// arithmetic (a tangency distance against a radius sum, a tan limit).
pub const RELATIVE_ROUNDING: f64 = 1e-9;

/// A point this close to an element's end point is that end point, mm.
pub const SAME_POINT: f64 = 1e-9;
