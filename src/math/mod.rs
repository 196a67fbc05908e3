//! Numerical building blocks: jets (dual numbers), splines, quadrature,
//! law expressions and named tolerances. Imports nothing above it.

pub mod expr;
pub mod jet;
pub mod quadrature;
pub mod spline;
pub mod spline_fit;
pub mod tol;
