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

/// Limit of a check that two exact routes to one figure agree (a closed
/// form against Newton, a formula against its geometry, a re-read file
/// against what was written), in the figure's unit (mm, deg, rad or none).
pub const ROUTES_AGREE: f64 = 1e-9;

/// Limit of a check that two routes agree where one integrates or
/// differentiates numerically (arc lengths, central differences), in the
/// figure's unit.
pub const NUMERIC_ROUTES_AGREE: f64 = 1e-6;

/// Slack added to a tolerance a written file declares when the re-read
/// file is checked against it, mm: the file's decimal coordinates and the
/// re-reading round far below it.
pub const FILE_ROUNDING: f64 = 1e-9;

/// Slack on a check of a figure against a limit it may equal in exact
/// arithmetic (a contact ratio, a margin, a ratio), in the figure's unit.
pub const LIMIT_ROUNDING: f64 = 1e-12;
