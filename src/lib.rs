//! ackerforge: the steering and suspension design formulas of a doctoral
//! thesis on a 4x4 terrain vehicle, turned into checked parts and reports.
//!
//! Layers import only downward (ARCHITECTURE.md): `math` and `geometry` at
//! the bottom; the kernels `gears`, `steering`, `suspension`,
//! `clearance`; `design` (TOML -> validated model); `export` (file
//! formats); `pipeline` (a design -> an in-memory outcome); `report`
//! (documents from the outcome); the CLI in the binary joins them and the
//! disk.

pub mod clearance;
pub mod cli;
pub mod design;
pub mod error;
pub mod export;
pub mod gears;
pub mod geometry;
pub mod io;
pub mod math;
pub mod pipeline;
pub mod report;
pub mod steering;
pub mod suspension;
