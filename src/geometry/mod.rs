//! Plane geometry helpers shared by the exporters.

pub mod arcfit;
