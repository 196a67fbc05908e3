//! Plane geometry helpers shared by the exporters.

pub mod arcfit;
pub mod region;
pub mod round_teeth;
