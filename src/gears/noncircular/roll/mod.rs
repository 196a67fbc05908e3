//! Verification by rolling: the finished outlines (closed arc-and-segment
//! contours, e.g. re-read from DXF, whatever produced them) are turned
//! through the travel; at each drive angle the driven gear is turned each
//! way from its nominal angle psi(theta) until it first touches the drive.
//! Nothing here uses how the teeth were generated.
//!
//! First contact is computed exactly for arc contours: the driven gear turns
//! about its centre c, so every contact event is an intersection of a circle
//! about c with a circle or a line:
//! - a vertex of one gear reaching an element of the other (the vertex
//!   moves on a circle about c relative to the other gear);
//! - an arc of one gear becoming tangent to an arc of the other (its centre
//!   moves on a circle about c and must reach distance r1 + r2 or |r1 - r2|);
//! - an arc becoming tangent to a segment (its centre reaching distance r
//!   from the segment's line).
//!
//! The smallest rotation over all events with the touching point inside both
//! elements is the first contact: exact up to rounding, so the measured
//! transmission error is that of the contours themselves.
//!
//! The files: `element` (segments and arcs, their meeting points and
//! distances), `index` (chunks, capsules, grid), `contact` (events and
//! first contact of one pose), and here the simulation over the travel.

mod contact;
mod element;
mod index;

pub use index::Contour;

use contact::{clearance, collect_pairs, crossings, first_contact, placed, start_limit, Scratch};

use crate::gears::transmission::Transmission;

/// Settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshSettings {
    /// Centre distance, mm (drive at the origin, driven at (a, 0)).
    pub center_distance: f64,
    /// Drive angle range, rad.
    pub theta_range: (f64, f64),
    /// Number of drive angles (>= 2).
    pub steps: usize,
    /// Half-size of the examined square around the pitch point, mm.
    pub window: f64,
    /// Largest rotation searched each way, rad.
    pub search: f64,
    /// Contacts closer than this are one contact, mm.
    pub cluster: f64,
    /// Contacts within this rotation of the first count as simultaneous, rad.
    pub contact_tolerance: f64,
}

/// Contact angles of the driven gear at one drive angle, searched from
/// psi + `start` (clockwise positive) each way.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Contact {
    /// Drive angle, rad.
    pub theta: f64,
    /// Nominal driven angle psi(theta), rad.
    pub psi: f64,
    /// Driven angle at first contact turning clockwise (drive side), rad.
    pub forward: f64,
    /// Driven angle at first contact turning counter-clockwise, rad.
    pub back: f64,
    /// Separate simultaneous contacts, drive side.
    pub contacts_forward: usize,
    /// Separate simultaneous contacts, coast side.
    pub contacts_back: usize,
    /// Crossings between the outlines at the start pose (overlap).
    pub crossings: usize,
    /// Smallest distance between the outlines at the start pose, mm (0
    /// where they cross; NaN when not measured).
    pub clearance: f64,
}

/// Roll the pair. Contours are in each gear's own frame at theta = 0
/// (driven centre at its origin); the driven gear starts each search at
/// psi(theta) + `start`, which must be a pose free of contact.
pub fn simulate(
    drive: &Contour,
    driven: &Contour,
    law: &dyn Transmission,
    s: &MeshSettings,
    start: f64,
) -> Vec<Contact> {
    simulate_sides(drive, driven, law, s, start, Sides::All)
}

/// What a simulation measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sides {
    /// Both contacts and the crossings at the start pose.
    All,
    /// The drive-side (clockwise) contact only; the rest is left NaN / 0.
    Forward,
    /// The coast-side contact only.
    Back,
}

/// `simulate`, measuring only `sides`.
pub fn simulate_sides(
    drive: &Contour,
    driven: &Contour,
    law: &dyn Transmission,
    s: &MeshSettings,
    start: f64,
    sides: Sides,
) -> Vec<Contact> {
    use rayon::prelude::*;
    let (lo, hi) = s.theta_range;
    (0..s.steps)
        .into_par_iter()
        .map_init(
            || Scratch::new(drive, driven),
            |scratch, i| {
                let theta = lo + (hi - lo) * i as f64 / (s.steps - 1) as f64;
                let (psi, c) = placed(drive, driven, law, s, (theta, start), scratch);
                // Both sides and the crossings share one pass over the grid.
                scratch.pairs_cover = -1.0;
                if sides == Sides::All {
                    let cover = start_limit(scratch.last_gap[0], s)
                        .max(start_limit(scratch.last_gap[1], s));
                    collect_pairs(driven, drive, scratch, c, cover);
                }
                let skipped = (f64::NAN, 0);
                let (gap_forward, contacts_forward) = if sides == Sides::Back {
                    skipped
                } else {
                    first_contact(driven, drive, scratch, c, true, s)
                };
                let (gap_back, contacts_back) = if sides == Sides::Forward {
                    skipped
                } else {
                    first_contact(driven, drive, scratch, c, false, s)
                };
                let (crossings, clearance) = if sides == Sides::All {
                    let crossings = crossings(driven, drive, scratch);
                    let gap = gap_forward.min(gap_back);
                    let clearance = if crossings > 0 {
                        0.0
                    } else {
                        clearance(driven, drive, scratch, c, gap)
                    };
                    (crossings, clearance)
                } else {
                    (0, f64::NAN)
                };
                Contact {
                    theta,
                    psi,
                    forward: psi + start + gap_forward,
                    back: psi + start - gap_back,
                    contacts_forward,
                    contacts_back,
                    crossings,
                    clearance,
                }
            },
        )
        .collect()
}

/// Whether the outlines cross when the driven gear is turned `extra` rad
/// beyond psi(theta) (clockwise when positive).
pub fn overlaps_at(
    drive: &Contour,
    driven: &Contour,
    law: &dyn Transmission,
    s: &MeshSettings,
    theta: f64,
    extra: f64,
) -> bool {
    let mut scratch = Scratch::new(drive, driven);
    placed(drive, driven, law, s, (theta, extra), &mut scratch);
    crossings(driven, drive, &mut scratch) > 0
}
