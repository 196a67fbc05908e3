//! Small numerical building blocks: splines, quadrature, dual-number helpers.

pub mod expr;
pub mod quadrature;
pub mod spline;
