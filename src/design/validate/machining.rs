//! `[machining]`: which programs to make for every non-circular gear, the
//! hob and shaper cutter, and the tolerances of the programs and of their
//! simulated cut.

use super::{Ctx, Range, K};
use crate::design::raw::RawMachining;
use crate::design::MachiningDesign;
use crate::error::Result;

/// Shaper cutter teeth allowed.
const CUTTER_TEETH: std::ops::RangeInclusive<i64> = 8..=400;

pub(super) fn validate(ctx: &Ctx<'_>, m: &RawMachining) -> Result<MachiningDesign> {
    let d = MachiningDesign::default();
    let at = |k| [K("machining"), K(k)];
    let methods = m
        .methods
        .clone()
        .unwrap_or_else(|| vec!["hobbing".into(), "shaping".into()]);
    let known = methods.iter().all(|x| x == "hobbing" || x == "shaping");
    let mut unique = methods.clone();
    unique.sort();
    unique.dedup();
    if methods.is_empty() || !known || unique.len() != methods.len() {
        return Err(ctx.err(
            &at("methods"),
            crate::error::excerpt(&format!("{methods:?}")),
            "a non-empty list of distinct methods from \"hobbing\", \"shaping\"",
        ));
    }
    let cutter_teeth = match m.cutter_teeth {
        None => None,
        Some(z) if CUTTER_TEETH.contains(&z) => Some(z as usize),
        Some(z) => {
            return Err(ctx.err(
                &at("cutter_teeth"),
                z.to_string(),
                "a whole number in [8, 400]",
            ))
        }
    };
    let optional = |key: &'static str, v: Option<f64>, range: Range| -> Result<Option<f64>> {
        v.map(|v| ctx.num(&at(key), v, range)).transpose()
    };
    Ok(MachiningDesign {
        hobbing: methods.iter().any(|x| x == "hobbing"),
        shaping: methods.iter().any(|x| x == "shaping"),
        hob_pitch_radius: ctx.num(
            &at("hob_pitch_radius_mm"),
            m.hob_pitch_radius_mm.unwrap_or(d.hob_pitch_radius),
            Range::closed(5.0, 200.0, "mm"),
        )?,
        cutter_teeth,
        cutter_addendum: optional(
            "cutter_addendum_coefficient",
            m.cutter_addendum_coefficient,
            Range::closed(1.0, 1.6, ""),
        )?,
        cutter_tip_radius: optional(
            "cutter_tip_radius_coefficient",
            m.cutter_tip_radius_coefficient,
            Range::closed(0.0, 0.5, ""),
        )?,
        scallop_tolerance: ctx.num(
            &at("scallop_tolerance_mm"),
            m.scallop_tolerance_mm.unwrap_or(d.scallop_tolerance),
            Range::closed(1e-5, 0.01, "mm"),
        )?,
        verification_tolerance: ctx.num(
            &at("verification_tolerance_mm"),
            m.verification_tolerance_mm
                .unwrap_or(d.verification_tolerance),
            Range::closed(1e-4, 0.1, "mm"),
        )?,
    })
}
