//! Cutter interference from the pitch curve's curvature: a cutter whose
//! pitch circle (radius r0; a hob's rack: infinite) rolls on the pitch
//! curve turns relative to the work at 1 / r0 + kappa per mm of roll. Where
//! the curve is concave (kappa < 0) and the cutter's pitch circle is larger
//! than the curve's osculating circle (r0 >= 1 / |kappa|) that rate is no
//! longer positive: the cutter cannot roll there and its tip cuts into the
//! flanks on both sides. A rack cannot cut any concave part.

use super::WorkGear;

/// Curvature under one tooth space, with the margin of a cutter there.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ToothCurvature {
    /// Tooth-space index.
    pub space: i64,
    /// Arc position of the space centre, mm.
    pub arc_mm: f64,
    /// Smallest signed radius of curvature over the space's pitch
    /// (negative: concave), mm; infinite where straight.
    pub curvature_radius_mm: f64,
    /// |radius of curvature| minus the cutter's pitch radius where
    /// concave, mm (negative: the cutter interferes); infinite where convex.
    pub margin_mm: f64,
}

/// Samples of curvature per pitch.
const SAMPLES: usize = 16;

/// The curvature under every space cut (one pitch either side too, where
/// the tool still engages), with the margin of a cutter of pitch radius
/// `cutter_radius` (f64::INFINITY for a hob).
pub fn survey(work: &WorkGear<'_, '_>, cutter_radius: f64) -> Vec<ToothCurvature> {
    let p = work.rack.pitch();
    let (first, _) = work.space_centres();
    (work.spaces.0 - 1..=work.spaces.1 + 1)
        .map(|k| {
            let centre = first + (k - work.spaces.0) as f64 * p;
            let kappa = (0..=SAMPLES)
                .map(|i| {
                    let s = centre + p * (i as f64 / SAMPLES as f64 - 0.5);
                    work.curve.frame(s).curvature
                })
                .fold(f64::INFINITY, f64::min);
            let margin = if kappa < 0.0 {
                1.0 / -kappa - cutter_radius
            } else {
                f64::INFINITY
            };
            ToothCurvature {
                space: k,
                arc_mm: centre,
                curvature_radius_mm: 1.0 / kappa,
                margin_mm: margin,
            }
        })
        .collect()
}

/// The spaces where a cutter of pitch radius `cutter_radius` interferes.
pub fn interfering(work: &WorkGear<'_, '_>, cutter_radius: f64) -> Vec<ToothCurvature> {
    survey(work, cutter_radius)
        .into_iter()
        .filter(|t| t.margin_mm <= 0.0)
        .collect()
}

/// The largest cutter pitch radius that rolls on every concave part, mm
/// (infinite for a convex curve).
pub fn largest_cutter_radius(work: &WorkGear<'_, '_>) -> f64 {
    survey(work, 0.0)
        .iter()
        .map(|t| t.margin_mm)
        .fold(f64::INFINITY, f64::min)
}
