//! The verification figures of a pair from rolling its outlines (see
//! `mesh`): free play over travel, transmission error flank by flank,
//! overlap, contact ratio, and the proof that the check can fail (turning
//! the driven gear past first contact makes the outlines cross).

use super::roll::{overlaps_at, simulate, simulate_sides, Contact, Contour, MeshSettings, Sides};
use crate::gears::transmission::Transmission;
use crate::math::jet::variable;

/// Settings of the verification beyond the simulation's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerifySettings {
    /// The simulation.
    pub mesh: MeshSettings,
    /// Circular pitch, mm (sets the contact-ratio averaging window).
    pub pitch: f64,
}

impl VerifySettings {
    /// The settings ackerforge uses for a pair of the given tooth
    /// proportions: a window around the pitch point covering the path of
    /// contact (tips meet the line of action within ha m / sin a of the
    /// pitch point) plus one module, contacts clustered by the module and
    /// counted within 1e-5 rad.
    pub fn for_pair(
        p: &crate::gears::noncircular::PairSpec,
        center_distance: f64,
        theta_range: (f64, f64),
        search: f64,
    ) -> Self {
        VerifySettings {
            mesh: MeshSettings {
                center_distance,
                theta_range,
                steps: p.mesh_steps,
                window: p.addendum * p.module / p.pressure_angle.sin() + p.module,
                search,
                cluster: p.module,
                contact_tolerance: 1e-5,
            },
            pitch: std::f64::consts::PI * p.module,
        }
    }
}

/// Verification figures.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Verification {
    /// Drive angles simulated.
    pub steps: usize,
    /// Smallest and largest angular free play of the driven gear, deg.
    pub free_play_deg: (f64, f64),
    /// Largest |driven angle - psi| on the drive side (exact-flank
    /// variant), deg.
    pub te_forward_deg: f64,
    /// The same on the coast side, deg.
    pub te_back_deg: f64,
    /// Outline crossings at the nominal pose summed over travel (must be 0).
    pub crossings: usize,
    /// Smallest distance between the outlines at the nominal pose over
    /// travel, mm (the driven gear's elements in the window), and the drive
    /// angle where it occurs, deg.
    pub min_clearance: (f64, f64),
    /// Smallest local contact ratio (teeth in contact averaged over one
    /// pitch of travel) and the mean over travel, drive side.
    pub contact_ratio: (f64, f64),
    /// Sampled poses where turning 1e-6 rad past first contact did not
    /// make the outlines cross, or turning 1e-6 rad short of it did.
    pub closing_failures: usize,
    /// Sampled poses of that test.
    pub closing_samples: usize,
    /// Every 10th pose: [theta, psi, forward contact, back contact] in deg.
    pub table_deg: Vec<[f64; 4]>,
}

/// Start offset of the exact-flank searches, rad: the exact flank touches
/// at psi, so the search starts just short of it.
const START: f64 = 1e-5;

/// Verify a pair: `real` are the outlines as made (re-read from the files),
/// `exact_forward` / `exact_back` the variants with the measured flanks
/// unthinned.
pub fn verify(
    real: &(Contour, Contour),
    exact_forward: &(Contour, Contour),
    exact_back: &(Contour, Contour),
    law: &dyn Transmission,
    settings: &VerifySettings,
) -> Verification {
    let s = &settings.mesh;
    let nominal = simulate(&real.0, &real.1, law, s, 0.0);
    let forward = simulate_sides(
        &exact_forward.0,
        &exact_forward.1,
        law,
        s,
        -START,
        Sides::Forward,
    );
    let back = simulate_sides(&exact_back.0, &exact_back.1, law, s, START, Sides::Back);
    let fold = |v: &mut dyn Iterator<Item = f64>| {
        v.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
    };
    let free_play = fold(&mut nominal.iter().map(|c| (c.forward - c.back).to_degrees()));
    let te = |v: &[Contact], pick: fn(&Contact) -> f64| {
        v.iter()
            .map(|c| (pick(c) - c.psi).abs().to_degrees())
            .fold(0.0, f64::max)
    };
    let contact_ratio = {
        let (lo, hi) = s.theta_range;
        let dtheta = (hi - lo) / (s.steps - 1) as f64;
        let j = law.psi(variable(0.5 * (lo + hi)));
        let r1 = s.center_distance * j.v1 / (1.0 + j.v1);
        let window = ((settings.pitch / r1) / dtheta).round().max(1.0) as usize;
        let counts: Vec<f64> = forward.iter().map(|c| c.contacts_forward as f64).collect();
        let mean = counts.iter().sum::<f64>() / counts.len() as f64;
        let min_local = counts
            .windows(window.min(counts.len()))
            .map(|w| w.iter().sum::<f64>() / w.len() as f64)
            .fold(f64::INFINITY, f64::min);
        (min_local, mean)
    };
    let samples = [0.1, 0.3, 0.5, 0.7, 0.9];
    let mut closing_failures = 0;
    for f in samples {
        let c = &nominal[((s.steps - 1) as f64 * f).round() as usize];
        let eps = 1e-6;
        for (edge, sign) in [(c.forward - c.psi, 1.0), (c.back - c.psi, -1.0)] {
            let past = overlaps_at(&real.0, &real.1, law, s, c.theta, edge + sign * eps);
            let short = overlaps_at(&real.0, &real.1, law, s, c.theta, edge - sign * eps);
            if !past || short {
                closing_failures += 1;
            }
        }
    }
    Verification {
        steps: s.steps,
        free_play_deg: free_play,
        te_forward_deg: te(&forward, |c| c.forward),
        te_back_deg: te(&back, |c| c.back),
        crossings: nominal.iter().map(|c| c.crossings).sum(),
        min_clearance: nominal
            .iter()
            .map(|c| (c.clearance, c.theta.to_degrees()))
            .fold(
                (f64::INFINITY, f64::NAN),
                |a, b| if b.0 < a.0 { b } else { a },
            ),
        contact_ratio,
        closing_failures,
        closing_samples: 2 * samples.len(),
        table_deg: nominal
            .iter()
            .step_by(10)
            .map(|c| {
                [
                    c.theta.to_degrees(),
                    c.psi.to_degrees(),
                    c.forward.to_degrees(),
                    c.back.to_degrees(),
                ]
            })
            .collect(),
    }
}

/// A pair rolled at a centre distance off its design value (a housing's
/// bore tolerance).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct OffsetRoll {
    /// Centre-distance offset from the design value, mm.
    pub offset_mm: f64,
    /// Smallest angular free play over the travel, deg (<= 0: the teeth jam).
    pub free_play_min_deg: f64,
    /// Outline crossings at the law's position summed over the travel.
    pub crossings: usize,
}

/// Roll the re-read outlines `real` at centre distance a + `offset` over
/// `steps` poses of the settings' travel.
pub fn roll_offset(
    real: &(Contour, Contour),
    law: &dyn Transmission,
    settings: &VerifySettings,
    offset: f64,
    steps: usize,
) -> OffsetRoll {
    let mut s = settings.mesh;
    s.center_distance += offset;
    s.steps = steps;
    let contacts = simulate(&real.0, &real.1, law, &s, 0.0);
    OffsetRoll {
        offset_mm: offset,
        free_play_min_deg: contacts
            .iter()
            .map(|c| (c.forward - c.back).to_degrees())
            .fold(f64::INFINITY, f64::min),
        crossings: contacts.iter().map(|c| c.crossings).sum(),
    }
}
