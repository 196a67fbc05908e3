//! Plane geometry: vectors, arc fitting of curves, intersections and
//! distances. Imports only `math`.

pub mod arcfit;
pub mod intersect;
pub mod vec2;
