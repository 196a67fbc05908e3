//! Numerical building blocks: jets (dual numbers), splines and B-spline
//! bases, quadrature,
//! law expressions and named tolerances. Imports nothing above it.

pub mod bspline;
pub mod expr;
pub mod jet;
pub mod quadrature;
pub mod spline;
pub mod spline_fit;
pub mod tol;
