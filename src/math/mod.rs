//! Small numerical building blocks: splines, quadrature, dual-number helpers.

pub mod quadrature;
pub mod spline;
