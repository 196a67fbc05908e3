//! STEP (ISO 10303-21) conventions shared by the writer
//! ([`super::step_brep`]) and the checks that re-read its files.

/// The schema we declare: AP214 (AUTOMOTIVE_DESIGN).
pub const SCHEMA: &str = "AUTOMOTIVE_DESIGN { 1 0 10303 214 1 1 1 1 }";
