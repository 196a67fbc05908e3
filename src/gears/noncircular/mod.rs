//! Non-circular gear pairs (thesis 7.3.2, 7.3.3).

pub mod pitch;
