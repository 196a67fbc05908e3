//! `[[gears.closed]]`: closed non-circular pairs from a transmission law,
//! each with a whole number of teeth (the centre distance is solved when the
//! pair is built). The law is checked here: an expression must parse and
//! turn the driven gear exactly once per drive turn, a table file must
//! exist. The ranges are [`crate::design::limits::closed_pair`], shared
//! with the `closed-pair` command.

use super::{Ctx, I, K};
use crate::design::limits::closed_pair as limits;
use crate::design::raw::RawClosed;
use crate::design::{ClosedLaw, ClosedPairDesign, LawExpression, Step};
use crate::error::Result;
use crate::gears::noncircular::PairSpec;

pub(super) fn validate(ctx: &Ctx<'_>, list: &[RawClosed]) -> Result<Vec<ClosedPairDesign>> {
    let mut out: Vec<ClosedPairDesign> = Vec::new();
    for (i, r) in list.iter().enumerate() {
        let path = |k: &'static str| [K("gears"), K("closed"), I(i), K(k)];
        ctx.unique_id(&path("id"), &r.id, out.iter().map(|b| b.id.as_str()))?;
        let law = law(ctx, r, &path)?;
        if !limits::TEETH.contains(r.teeth) {
            return Err(ctx.err(
                &path("teeth"),
                r.teeth.to_string(),
                limits::TEETH.describe(),
            ));
        }
        out.push(ClosedPairDesign {
            id: r.id.clone(),
            law,
            teeth: r.teeth as usize,
            gear: gear(ctx, r, &path)?,
        });
    }
    Ok(out)
}

/// Exactly one of `law` (an expression, parsed here) and `law_table` (a
/// file next to the design).
fn law<'p>(
    ctx: &Ctx<'_>,
    r: &RawClosed,
    path: &dyn Fn(&'static str) -> [Step<'p>; 4],
) -> Result<ClosedLaw> {
    match (&r.law, &r.law_table) {
        (Some(text), None) => LawExpression::closing(text)
            .map(ClosedLaw::Expression)
            .map_err(|e| ctx.err(&path("law"), e.found, e.allowed)),
        (None, Some(name)) => {
            let file = ctx.reference(&path("law_table"), name)?;
            if !file.is_file() {
                return Err(ctx.err(
                    &path("law_table"),
                    format!(
                        "{}: no file {}",
                        crate::error::excerpt(name),
                        file.display()
                    ),
                    "a CSV of theta_deg, psi_deg lines over one turn, named relative to this file",
                ));
            }
            Ok(ClosedLaw::Table(file))
        }
        _ => Err(ctx.err(
            &path("law"),
            "both or neither of law and law_table",
            "exactly one of law (an expression) and law_table (a file)",
        )),
    }
}

/// The rack, sizes and limit of one pair: each optional number its
/// default, checked against its range.
fn gear<'p>(
    ctx: &Ctx<'_>,
    r: &RawClosed,
    path: &dyn Fn(&'static str) -> [Step<'p>; 4],
) -> Result<PairSpec> {
    let opt = |key: &'static str, v: Option<f64>, default: f64, range| {
        ctx.num(&path(key), v.unwrap_or(default), range)
    };
    let module = ctx.num(&path("module_mm"), r.module_mm, limits::MODULE)?;
    let mut gear = PairSpec::with_defaults(0.0, module);
    gear.pressure_angle = opt(
        "pressure_angle_deg",
        r.pressure_angle_deg,
        limits::DEFAULT_PRESSURE_ANGLE_DEG,
        limits::PRESSURE_ANGLE,
    )?
    .to_radians();
    gear.tip_radius = crate::gears::rack::tip_radius_for(gear.pressure_angle, gear.dedendum);
    gear.normal_backlash = opt(
        "normal_backlash_mm",
        r.normal_backlash_mm,
        limits::default_backlash(module),
        limits::backlash(module),
    )?;
    gear.bore_diameter = opt(
        "bore_diameter_mm",
        r.bore_diameter_mm,
        limits::DEFAULT_BORE,
        limits::BORE,
    )?;
    gear.face_width = opt(
        "face_width_mm",
        r.face_width_mm,
        limits::DEFAULT_FACE_WIDTH,
        limits::FACE_WIDTH,
    )?;
    gear.outline_tolerance = opt(
        "outline_tolerance_mm",
        r.outline_tolerance_mm,
        limits::DEFAULT_OUTLINE_TOLERANCE,
        limits::OUTLINE_TOLERANCE,
    )?;
    gear.max_transmission_error_deg = opt(
        "max_transmission_error_deg",
        r.max_transmission_error_deg,
        limits::DEFAULT_MAX_TRANSMISSION_ERROR_DEG,
        limits::MAX_TRANSMISSION_ERROR,
    )?;
    let keyway = r
        .keyway_mm
        .clone()
        .unwrap_or(limits::DEFAULT_KEYWAY.to_vec());
    let bore = gear.bore_diameter;
    let (width, depth) = (limits::keyway_width(bore), limits::KEYWAY_DEPTH);
    if keyway.len() != 2 || !width.contains(keyway[0]) || !depth.contains(keyway[1]) {
        return Err(ctx.err(
            &path("keyway_mm"),
            format!("{keyway:?}"),
            format!(
                "[width, depth] in mm, width in {} (the bore), depth in {}",
                width.interval(),
                depth.interval()
            ),
        ));
    }
    (gear.keyway_width, gear.keyway_depth) = (keyway[0], keyway[1]);
    Ok(gear)
}
