//! Plane geometry: vectors, arc fitting of curves, intersections and
//! distances. Imports only `math`.

pub mod arcfit;
pub mod intersect;
pub mod region;
pub mod round_teeth;
pub mod vec2;
