//! Planetary stage synthesis (sun in, carrier out, ring fixed: ratio
//! 1 + Zr/Zs): tooth counts and planet number under concentricity, the
//! assembly condition, the neighbour condition, undercut, the internal
//! gear's involute and trochoid interference, and contact ratios. Pure
//! arithmetic on involute gear formulas (ISO 21771 notation); no profiles.
//!
//! Profile shift: where the sun would undercut, the S0 scheme is used:
//! x_sun = +x, x_planet = -x, x_ring = -x (both meshes keep their standard
//! centre distance, so the stage stays concentric). Every shift is a radial
//! displacement of the basic rack profile by x m, positive away from the
//! gear's axis: an external gear's tip diameter is d + 2m(1 + x), the
//! ring's (inner) tip diameter d - 2m(1 - x). Addendum 1, dedendum 1.25.
//! The sun and planet are held to the rack they are cut with: its tip
//! radius ([`tip_radius_for`]) sets the undercut limit, and their teeth,
//! thinned for the backlash, must keep the smallest tip thickness.

use super::involute::inv;
use super::rack::{tip_radius_for, BasicRack};
use crate::math::tol::{LIMIT_ROUNDING, RELATIVE_ROUNDING};
use std::f64::consts::PI;

/// What the synthesis is asked for.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanetarySpec {
    /// Target ratio (sun speed / carrier speed).
    pub target_ratio: f64,
    /// Allowed |ratio - target| / target.
    pub ratio_tolerance: f64,
    /// Module, mm.
    pub module: f64,
    /// Pressure angle, rad.
    pub pressure_angle: f64,
    /// Smallest and largest sun tooth counts searched.
    pub sun_teeth: (u32, u32),
    /// Planet numbers searched.
    pub planets: Vec<u32>,
    /// Smallest clearance between neighbouring planets' tip circles, mm.
    pub neighbour_margin: f64,
    /// Smallest contact ratio of both meshes.
    pub min_contact_ratio: f64,
    /// Whether a profile shift may be used against sun undercut.
    pub allow_shift: bool,
    /// Normal backlash jn of both meshes, mm: each gear's teeth are thinned
    /// by jn/2 normal.
    pub normal_backlash: f64,
    /// Smallest tooth thickness on the tip circle of the sun and planet,
    /// as a multiple of the module.
    pub min_tip_thickness: f64,
}

/// A rule a candidate breaks.
#[derive(Debug, Clone, PartialEq)]
pub enum Violation {
    /// Zr != Zs + 2 Zp.
    Concentricity,
    /// (Zs + Zr) / N is not whole.
    Assembly {
        /// (Zs + Zr) / N.
        quotient: f64,
    },
    /// Neighbouring planets' tips clash or come too close.
    Neighbour {
        /// Tip clearance, mm (negative: overlap).
        clearance: f64,
    },
    /// A gear undercuts.
    Undercut {
        /// Which gear.
        gear: &'static str,
        /// Its teeth.
        teeth: u32,
        /// Its profile shift.
        shift: f64,
        /// The shift it needs.
        needed: f64,
    },
    /// A gear's tooth, thinned for the backlash, is too thin at its tip.
    Pointed {
        /// Which gear.
        gear: &'static str,
        /// Its teeth.
        teeth: u32,
        /// Its tip thickness, mm.
        thickness: f64,
        /// The smallest allowed, mm.
        required: f64,
    },
    /// The ring's tip circle lies inside its base circle.
    RingInvolute,
    /// Involute interference of the internal mesh (planet tip vs ring flank).
    InternalInvolute,
    /// Trochoid interference of the internal mesh.
    InternalTrochoid,
    /// A contact ratio is too small.
    ContactRatio {
        /// Which mesh.
        mesh: &'static str,
        /// Its contact ratio.
        value: f64,
    },
    /// The ratio misses the target.
    Ratio {
        /// The ratio.
        ratio: f64,
    },
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Violation::Concentricity => write!(f, "not concentric: Zr must be Zs + 2 Zp"),
            Violation::Assembly { quotient } => write!(
                f,
                "the planets cannot be assembled equally spaced: (Zs + Zr) / N = {quotient:.3} is not a whole number"
            ),
            Violation::Neighbour { clearance } => write!(
                f,
                "neighbouring planets' tip circles clear by {clearance:.3} mm, less than the margin"
            ),
            Violation::Undercut { gear, teeth, shift, needed } => write!(
                f,
                "the {gear} ({teeth} teeth, shift {shift:.3}) undercuts: it needs a profile shift of at least {needed:.3}"
            ),
            Violation::Pointed { gear, teeth, thickness, required } => write!(
                f,
                "the {gear} ({teeth} teeth) is pointed: tip thickness {thickness:.3} mm < {required:.3} mm"
            ),
            Violation::RingInvolute => write!(f, "the ring's tip circle lies inside its base circle"),
            Violation::InternalInvolute => write!(
                f,
                "involute interference in the planet-ring mesh (z_p / z_r < 1 - tan(alpha_a,ring) / tan(alpha_w))"
            ),
            Violation::InternalTrochoid => write!(f, "trochoid interference in the planet-ring mesh"),
            Violation::ContactRatio { mesh, value } => write!(f, "contact ratio of the {mesh} mesh is {value:.3}"),
            Violation::Ratio { ratio } => write!(f, "ratio {ratio:.5} outside the tolerance"),
        }
    }
}

/// One evaluated set of tooth counts.
#[derive(Debug, Clone, PartialEq)]
pub struct Candidate {
    /// Sun, planet, ring teeth.
    pub teeth: [u32; 3],
    /// Planets.
    pub planets: u32,
    /// Profile shifts of sun, planet, ring.
    pub shifts: [f64; 3],
    /// Ratio 1 + Zr/Zs.
    pub ratio: f64,
    /// Centre distance sun-planet = planet-ring, mm.
    pub centre_distance: f64,
    /// Pitch diameters, mm (ring: of its teeth).
    pub pitch_diameters: [f64; 3],
    /// Base diameters, mm.
    pub base_diameters: [f64; 3],
    /// Tip diameters, mm (ring: inner).
    pub tip_diameters: [f64; 3],
    /// Root diameters, mm (ring: outer).
    pub root_diameters: [f64; 3],
    /// Contact ratios: sun-planet, planet-ring.
    pub contact_ratios: [f64; 2],
    /// Tip clearance between neighbouring planets, mm.
    pub neighbour_clearance: f64,
    /// Trochoid-interference margin of the internal mesh, rad (>= 0 clears).
    pub trochoid_margin: f64,
    /// Rules broken (empty: feasible).
    pub violations: Vec<Violation>,
}

impl Candidate {
    /// Whether every rule holds.
    pub fn feasible(&self) -> bool {
        self.violations.is_empty()
    }
}

/// The basic rack (module 1) the sun and planet are cut with.
pub fn cutting_rack(alpha: f64) -> BasicRack {
    BasicRack {
        module: 1.0,
        pressure_angle: alpha,
        addendum: 1.0,
        dedendum: 1.25,
        tip_radius: tip_radius_for(alpha, 1.25),
    }
}

/// Smallest shift against undercut by [`cutting_rack`]: its straight-flank
/// depth (about 1 at 20 deg, more where its tip radius is smaller) less
/// z sin^2(alpha) / 2.
pub fn min_shift(z: u32, alpha: f64) -> f64 {
    cutting_rack(alpha).straight_flank_depth() - z as f64 * alpha.sin().powi(2) / 2.0
}

/// The shift a gear that needs `needed` is given: 1e-4 more, so that the
/// cutter's fillet clears the flank by more than rounding.
const SHIFT_ALLOWANCE: f64 = 1e-4;

/// Tooth thickness on the tip circle (diameter `da`), mm, of a gear of `z`
/// teeth, module `m`, shift `x`, thinned by `backlash / 2` normal.
pub fn tip_thickness(z: u32, m: f64, alpha: f64, x: f64, da: f64, backlash: f64) -> f64 {
    let d = m * z as f64;
    let s = m * (PI / 2.0 + 2.0 * x * alpha.tan()) - backlash / (2.0 * alpha.cos());
    let alpha_a = (d * alpha.cos() / da).min(1.0).acos();
    da * (s / d + inv(alpha) - inv(alpha_a))
}

/// Interference of the internal mesh of a planet and a ring (`teeth`, tip
/// radii `tip`, base radii `base`) at centre distance `a` and working
/// pressure angle `alpha` (KHK technical reference, internal gears):
/// involute interference z_p/z_r >= 1 - tan(alpha_a2)/tan(alpha_w);
/// trochoid interference z_p (theta1 + inv alpha_a1) - z_r (theta2 + inv
/// alpha_a2) + (z_r - z_p) inv alpha_w >= 0. Adds the violations found and
/// returns the trochoid margin (NaN where the tip circles do not cross).
fn internal_interference(
    [zp, zr]: [u32; 2],
    tip: [f64; 2],
    base: [f64; 2],
    a: f64,
    alpha: f64,
    violations: &mut Vec<Violation>,
) -> f64 {
    let alpha_a1 = (base[0] / tip[0]).acos();
    let alpha_a2 = (base[1] / tip[1]).acos();
    if (zp as f64 / zr as f64) < 1.0 - alpha_a2.tan() / alpha.tan() {
        violations.push(Violation::InternalInvolute);
    }
    let c1 = (tip[1].powi(2) - tip[0].powi(2) - a * a) / (2.0 * a * tip[0]);
    let c2 = (a * a + tip[1].powi(2) - tip[0].powi(2)) / (2.0 * a * tip[1]);
    if c1.abs() <= 1.0 && c2.abs() <= 1.0 {
        let (t1, t2) = (c1.acos(), c2.acos());
        let margin = zp as f64 * (t1 + inv(alpha_a1)) - zr as f64 * (t2 + inv(alpha_a2))
            + (zr - zp) as f64 * inv(alpha);
        if margin < 0.0 {
            violations.push(Violation::InternalTrochoid);
        }
        margin
    } else {
        violations.push(Violation::InternalTrochoid);
        f64::NAN
    }
}

/// Evaluate one set of counts.
pub fn evaluate(spec: &PlanetarySpec, teeth: [u32; 3], planets: u32) -> Candidate {
    let [zs, zp, zr] = teeth;
    let (m, alpha) = (spec.module, spec.pressure_angle);
    let mut violations = Vec::new();
    if zr != zs + 2 * zp {
        violations.push(Violation::Concentricity);
    }
    let quotient = (zs + zr) as f64 / planets as f64;
    if (quotient - quotient.round()).abs() > RELATIVE_ROUNDING {
        violations.push(Violation::Assembly { quotient });
    }
    let shifts = profile_shifts(spec, [zs, zp], &mut violations);
    let [d, db, da, df] = diameters(m, alpha, teeth, shifts);
    let required = spec.min_tip_thickness * m;
    for (i, gear) in [(0, "sun"), (1, "planet")] {
        let z = teeth[i];
        let thickness = tip_thickness(z, m, alpha, shifts[i], da[i], spec.normal_backlash);
        if thickness.is_nan() || thickness < required {
            violations.push(Violation::Pointed {
                gear,
                teeth: z,
                thickness,
                required,
            });
        }
    }
    let a = 0.5 * (d[0] + d[1]);
    let (ra, rb) = (da.map(|x| 0.5 * x), db.map(|x| 0.5 * x));
    let ring_tip_ok = ra[2] > rb[2];
    if !ring_tip_ok {
        violations.push(Violation::RingInvolute);
    }
    let [eps_sp, eps_pr] = contact_ratios(m, alpha, a, ra, rb);
    for (mesh, value) in [("sun-planet", eps_sp), ("planet-ring", eps_pr)] {
        if value.is_nan() || value < spec.min_contact_ratio {
            violations.push(Violation::ContactRatio { mesh, value });
        }
    }
    let trochoid_margin = if ring_tip_ok {
        internal_interference(
            [zp, zr],
            [ra[1], ra[2]],
            [rb[1], rb[2]],
            a,
            alpha,
            &mut violations,
        )
    } else {
        f64::NAN
    };
    let neighbour_clearance = 2.0 * a * (PI / planets as f64).sin() - da[1];
    if neighbour_clearance < spec.neighbour_margin {
        violations.push(Violation::Neighbour {
            clearance: neighbour_clearance,
        });
    }
    let ratio = 1.0 + zr as f64 / zs as f64;
    if ((ratio - spec.target_ratio) / spec.target_ratio).abs() > spec.ratio_tolerance {
        violations.push(Violation::Ratio { ratio });
    }
    Candidate {
        teeth,
        planets,
        shifts,
        ratio,
        centre_distance: a,
        pitch_diameters: d,
        base_diameters: db,
        tip_diameters: da,
        root_diameters: df,
        contact_ratios: [eps_sp, eps_pr],
        neighbour_clearance,
        trochoid_margin,
        violations,
    }
}

/// The profile shifts [sun, planet, ring]: S0 shift against sun undercut
/// where the spec allows it (the sun +x, the planet and ring -x); the sun's
/// and planet's undercut checked into `violations`.
fn profile_shifts(
    spec: &PlanetarySpec,
    [zs, zp]: [u32; 2],
    violations: &mut Vec<Violation>,
) -> [f64; 3] {
    let alpha = spec.pressure_angle;
    let need = min_shift(zs, alpha);
    let x = if spec.allow_shift && need > 0.0 {
        need + SHIFT_ALLOWANCE
    } else {
        0.0
    };
    // (0.0 - x, not -x: no negative zero in the reports.)
    let shifts = [x, 0.0 - x, 0.0 - x];
    for (gear, z, shift) in [("sun", zs, shifts[0]), ("planet", zp, shifts[1])] {
        let needed = min_shift(z, alpha);
        if shift < needed - LIMIT_ROUNDING {
            violations.push(Violation::Undercut {
                gear,
                teeth: z,
                shift,
                needed,
            });
        }
    }
    shifts
}

/// [pitch, base, tip, root] diameters of [sun, planet, ring] of module
/// `m` and pressure angle `alpha` with `shifts` (addendum 1 m, dedendum
/// 1.25 m; the ring's tip and root inside out), mm.
fn diameters(m: f64, alpha: f64, teeth: [u32; 3], shifts: [f64; 3]) -> [[f64; 3]; 4] {
    let d = teeth.map(|z| m * z as f64);
    let db = d.map(|d| d * alpha.cos());
    let da = [
        d[0] + 2.0 * m * (1.0 + shifts[0]),
        d[1] + 2.0 * m * (1.0 + shifts[1]),
        d[2] - 2.0 * m * (1.0 - shifts[2]),
    ];
    let df = [
        d[0] - 2.0 * m * (1.25 - shifts[0]),
        d[1] - 2.0 * m * (1.25 - shifts[1]),
        d[2] + 2.0 * m * (1.25 + shifts[2]),
    ];
    [d, db, da, df]
}

/// Transverse contact ratios [sun-planet, planet-ring] at the standard
/// centre distance `a` (working angle = `alpha`) from the tip radii `ra`
/// and base radii `rb` of [sun, planet, ring]; the planet-ring one 0
/// where the ring's tip circle lies inside its base circle.
fn contact_ratios(m: f64, alpha: f64, a: f64, ra: [f64; 3], rb: [f64; 3]) -> [f64; 2] {
    let pb = PI * m * alpha.cos();
    let eps_sp = ((ra[0].powi(2) - rb[0].powi(2)).sqrt() + (ra[1].powi(2) - rb[1].powi(2)).sqrt()
        - a * alpha.sin())
        / pb;
    let eps_pr = if ra[2] > rb[2] {
        ((ra[1].powi(2) - rb[1].powi(2)).sqrt() - (ra[2].powi(2) - rb[2].powi(2)).sqrt()
            + a * alpha.sin())
            / pb
    } else {
        0.0
    };
    [eps_sp, eps_pr]
}

/// Every concentric candidate within the ratio tolerance, feasible or not,
/// and the index of the best feasible one by the rule: smallest ratio
/// error, then no profile shift, then the smallest ring, then the most
/// planets.
pub fn search(spec: &PlanetarySpec) -> (Vec<Candidate>, Option<usize>) {
    let mut out = Vec::new();
    for zs in spec.sun_teeth.0..=spec.sun_teeth.1 {
        let ideal = (spec.target_ratio - 1.0) * zs as f64;
        let lo = (ideal * (1.0 - 2.0 * spec.ratio_tolerance))
            .floor()
            .max(zs as f64 + 2.0) as u32;
        let hi = (ideal * (1.0 + 2.0 * spec.ratio_tolerance)).ceil() as u32;
        for zr in lo..=hi {
            if (zr - zs) % 2 != 0 {
                continue;
            }
            let zp = (zr - zs) / 2;
            for &n in &spec.planets {
                let c = evaluate(spec, [zs, zp, zr], n);
                if !c
                    .violations
                    .iter()
                    .any(|v| matches!(v, Violation::Ratio { .. }))
                {
                    out.push(c);
                }
            }
        }
    }
    let key = |c: &Candidate| {
        (
            ((c.ratio - spec.target_ratio).abs() * 1e9).round() as i64,
            (c.shifts[0] != 0.0) as u8,
            c.teeth[2],
            std::cmp::Reverse(c.planets),
        )
    };
    let best = (0..out.len())
        .filter(|&i| out[i].feasible())
        .min_by_key(|&i| key(&out[i]));
    (out, best)
}
