//! The planetary stage: the tooth-count search (or the forced set), the
//! chosen set's checks, and an independent route to its contact ratios:
//! the path of contact intersected with the tip circles as geometry.

use super::Check;
use crate::design::{Design, PlanetaryDesign, Step};
use crate::error::Result;
use crate::gears::planetary::{evaluate, search, Candidate};
use crate::math::tol;

/// The planetary stage's analysis.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanetaryAnalysis {
    /// Every candidate found (the forced set alone when counts are forced).
    pub candidates: Vec<Candidate>,
    /// Index of the chosen set.
    pub chosen: usize,
    /// Whether the design forced the counts.
    pub forced: bool,
}

impl PlanetaryAnalysis {
    /// The chosen set.
    pub fn chosen(&self) -> &Candidate {
        &self.candidates[self.chosen]
    }
}

/// Length of the path of contact, by geometry: the line of action through
/// the pitch point P = (r1, 0) at the pressure angle, gear 1 centred at the
/// origin, gear 2 at (a, 0) (external) or (r1 - r2, 0) (internal, r2 the
/// ring's pitch radius); contact is the stretch of that line around P that
/// lies inside gear 1's tip circle and inside gear 2's (external) or
/// outside the ring's inner tip circle (internal), and not beyond the
/// tangency points of the base circles.
fn action_length(r1: f64, r2: f64, alpha: f64, ra1: f64, ra2: f64, internal: bool) -> f64 {
    let p = [r1, 0.0];
    let u = [alpha.sin(), alpha.cos()];
    let o2 = if internal {
        [r1 - r2, 0.0]
    } else {
        [r1 + r2, 0.0]
    };
    // s where |P + s u - c| = r, sorted.
    let meet = |c: [f64; 2], r: f64| -> Option<(f64, f64)> {
        let d = [p[0] - c[0], p[1] - c[1]];
        let b = d[0] * u[0] + d[1] * u[1];
        let disc = b * b - (d[0] * d[0] + d[1] * d[1] - r * r);
        (disc >= 0.0).then(|| (-b - disc.sqrt(), -b + disc.sqrt()))
    };
    let foot = |c: [f64; 2]| -((p[0] - c[0]) * u[0] + (p[1] - c[1]) * u[1]);
    let Some((lo1, hi1)) = meet([0.0, 0.0], ra1) else {
        return f64::NAN;
    };
    let Some((lo2, hi2)) = meet(o2, ra2) else {
        return f64::NAN;
    };
    let (t1, t2) = (foot([0.0, 0.0]), foot(o2));
    let (mut lo, mut hi) = (lo1, hi1);
    if internal {
        // Outside the ring's tip circle, on P's side of it.
        if 0.0 >= hi2 {
            lo = lo.max(hi2);
        } else {
            hi = hi.min(lo2);
        }
    } else {
        lo = lo.max(lo2);
        hi = hi.min(hi2);
    }
    if internal {
        // Both tangency points lie on one side of P; the nearer one (gear
        // 1's) bounds the contact there.
        lo = lo.max(t1.max(t2));
    } else {
        lo = lo.max(t1.min(t2));
        hi = hi.min(t1.max(t2));
    }
    (hi - lo).max(0.0)
}

/// Analyse `[gears.planetary]`.
pub fn analyse(
    design: &Design,
    p: &PlanetaryDesign,
    checks: &mut Vec<Check>,
) -> Result<PlanetaryAnalysis> {
    let (candidates, chosen, forced) = match p.forced {
        Some((teeth, n)) => (vec![evaluate(&p.spec, teeth, n)], 0, true),
        None => {
            let (all, best) = search(&p.spec);
            let Some(best) = best else {
                return Err(design.error_at(
                    &[Step::Key("gears"), Step::Key("planetary")],
                    format!(
                        "no sun / planet / ring counts with suns of {} to {} teeth pass every rule ({} concentric sets within the ratio tolerance examined)",
                        p.spec.sun_teeth.0,
                        p.spec.sun_teeth.1,
                        all.len()
                    ),
                    "a wider sun_teeth_range, a ratio_tolerance, other planet_counts or allow_profile_shift = true",
                ));
            };
            (all, best, false)
        }
    };
    let c = &candidates[chosen];
    let s = &p.spec;
    let (ra, r) = (
        c.tip_diameters.map(|d| 0.5 * d),
        c.pitch_diameters.map(|d| 0.5 * d),
    );
    let alpha = s.pressure_angle;
    let pb = std::f64::consts::PI * s.module * alpha.cos();
    let geometric = [
        action_length(r[0], r[1], alpha, ra[0], ra[1], false) / pb,
        action_length(r[1], r[2], alpha, ra[1], ra[2], true) / pb,
    ];
    for (k, mesh) in ["sun-planet", "planet-ring"].iter().enumerate() {
        checks.push(Check::above(
            format!("planetary-contact-ratio-{mesh}"),
            format!(
                "planetary {mesh} mesh: contact ratio (at least {})",
                s.min_contact_ratio
            ),
            c.contact_ratios[k],
            s.min_contact_ratio - tol::LIMIT_ROUNDING,
            "",
        ));
        checks.push(Check::at_most(
            format!("planetary-contact-ratio-route-{mesh}"),
            format!("planetary {mesh} mesh: contact ratio by formula against the path of contact cut by the tip circles as geometry"),
            (c.contact_ratios[k] - geometric[k]).abs(),
            tol::ROUTES_AGREE,
            "",
        ));
    }
    checks.push(Check::above(
        "planetary-neighbour".into(),
        format!(
            "planetary: tip clearance between neighbouring planets (margin {} mm)",
            s.neighbour_margin
        ),
        c.neighbour_clearance,
        s.neighbour_margin - tol::LIMIT_ROUNDING,
        "mm",
    ));
    let quotient = (c.teeth[0] + c.teeth[2]) as f64 / c.planets as f64;
    checks.push(Check::at_most(
        "planetary-assembly".into(),
        format!("planetary: (Zs + Zr) / N = {quotient} is whole (distance from the nearest whole number)"),
        (quotient - quotient.round()).abs(),
        tol::ROUTES_AGREE,
        "",
    ));
    checks.push(Check::at_most(
        "planetary-ratio".into(),
        format!(
            "planetary: ratio 1 + Zr/Zs = {:.6} against gearbox.planetary_ratio {} (relative)",
            c.ratio, s.target_ratio
        ),
        ((c.ratio - s.target_ratio) / s.target_ratio).abs(),
        s.ratio_tolerance + tol::LIMIT_ROUNDING,
        "",
    ));
    Ok(PlanetaryAnalysis {
        candidates,
        chosen,
        forced,
    })
}
