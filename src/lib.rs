//! ackerforge: the steering and suspension design formulas of a doctoral
//! thesis on a 4x4 terrain vehicle, turned into checked parts and reports.
//!
//! Data flows one way: `design` (TOML -> validated model) -> pure math
//! (`steering`, `gears`) -> `export` (DXF) and `report` (JSON, Markdown,
//! SVG), orchestrated by `analysis` and `build`.

pub mod analysis;
pub mod build;
pub mod clearance;
pub mod closedpair;
pub mod design;
pub mod error;
pub mod export;
pub mod gears;
pub mod geometry;
pub mod io;
pub mod math;
pub mod meshcheck;
pub mod report;
pub mod solid;
pub mod steering;
pub mod suspension;
