//! Steering kinematics (thesis 7.1-7.3): Ackermann geometry of both modes,
//! the steering law of the non-circular pairs, the gearbox chain and the
//! trapezoid linkage it replaces. Pure math: no I/O.
//!
//! Angles: radians. Steer angles follow ISO 8855 (positive = turning left,
//! counter-clockwise seen from above); the thesis uses the opposite sign.

pub mod ackermann;
pub mod chain;
pub mod law;
pub mod trapezoid;

/// Steering mode of the vehicle.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Mode {
    /// Front wheels steer, rear wheels locked.
    TwoWheel,
    /// All four wheels steer, rear counter-steering.
    FourWheel,
}

impl Mode {
    /// Short identifier used in files (`2ws`, `4ws`).
    pub fn id(self) -> &'static str {
        match self {
            Mode::TwoWheel => "2ws",
            Mode::FourWheel => "4ws",
        }
    }
}
