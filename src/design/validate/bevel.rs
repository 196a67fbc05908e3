//! `[[gears.bevel]]`: straight bevel pairs, each tied to a gearbox ratio and
//! designed here so that a face width or an undercut is a located error.

use super::{Ctx, Range, Step, I, K};
use crate::design::raw::RawBevel;
use crate::design::{BevelDesign, Mode, SteeringSystem};
use crate::error::Result;
use crate::gears::bevel::{design, BevelSpec};

pub(super) fn validate(
    ctx: &Ctx<'_>,
    list: &[RawBevel],
    steering: Option<&SteeringSystem>,
) -> Result<Vec<BevelDesign>> {
    let mut out: Vec<BevelDesign> = Vec::new();
    for (i, r) in list.iter().enumerate() {
        let path = |k: &'static str| [K("gears"), K("bevel"), I(i), K(k)];
        let Some(sys) = steering else {
            return Err(ctx.err(
                &path("ratio_of"),
                "a bevel pair without [gearbox]",
                "[[gears.bevel]] with the steering sections",
            ));
        };
        ctx.unique_id(&path("id"), &r.id, out.iter().map(|b| b.id.as_str()))?;
        let ratio = gearbox_ratio(ctx, &path("ratio_of"), &r.ratio_of, sys)?;
        let counts = crate::design::limits::BEVEL_TEETH;
        if r.teeth.len() != 2 || r.teeth.iter().any(|&z| !counts.contains(z)) {
            return Err(ctx.err(
                &path("teeth"),
                format!("{:?}", r.teeth),
                format!("[pinion, gear] tooth counts, each {}", counts.describe()),
            ));
        }
        let teeth = [r.teeth[0] as u32, r.teeth[1] as u32];
        let got = teeth[1] as f64 / teeth[0] as f64;
        if (got - ratio).abs() > crate::math::tol::RELATIVE_ROUNDING * ratio {
            return Err(ctx.err(
                &path("teeth"),
                format!("{teeth:?}: ratio {got:.6}"),
                format!(
                    "counts whose ratio gear / pinion is gearbox.{} = {ratio}",
                    r.ratio_of
                ),
            ));
        }
        let spec = BevelSpec {
            teeth,
            module: ctx.num(
                &path("module_mm"),
                r.module_mm,
                crate::design::limits::GEAR_MODULE,
            )?,
            pressure_angle: ctx
                .num(
                    &path("pressure_angle_deg"),
                    r.pressure_angle_deg.unwrap_or(20.0),
                    crate::design::limits::PRESSURE_ANGLE,
                )?
                .to_radians(),
            shaft_angle: ctx
                .num(
                    &path("shaft_angle_deg"),
                    r.shaft_angle_deg.unwrap_or(90.0),
                    crate::design::limits::bevel_shaft_angle(teeth),
                )?
                .to_radians(),
            face_width: match r.face_width_mm {
                None => None,
                Some(b) => {
                    Some(ctx.num(&path("face_width_mm"), b, Range::open(0.0, 1000.0, "mm"))?)
                }
            },
        };
        let pair = design(&spec).map_err(|e| {
            let key = match e {
                crate::gears::bevel::BevelError::FaceWidth { .. } => "face_width_mm",
                crate::gears::bevel::BevelError::Undercut { .. } => "teeth",
            };
            ctx.err(
                &path(key),
                e.to_string(),
                "a pair within min(Re/3, 10 m) face width and without undercut",
            )
        })?;
        out.push(BevelDesign {
            id: r.id.clone(),
            ratio_of: r.ratio_of.clone(),
            spec,
            pair,
        });
    }
    Ok(out)
}

/// The gearbox ratio named `ratio_of` (at `at`) that a bevel pair realises.
fn gearbox_ratio(
    ctx: &Ctx<'_>,
    at: &[Step<'_>],
    ratio_of: &str,
    sys: &SteeringSystem,
) -> Result<f64> {
    let g = &sys.gearbox;
    match ratio_of {
        "bevel_split_ratio" => Ok(g.bevel_split_ratio),
        "kingpin_bevel_ratio" => Ok(g.kingpin_bevel_ratio),
        "rear_transfer_ratio" if !sys.requirements.modes.contains(&Mode::FourWheel) => Err(ctx
            .err(
                at,
                "\"rear_transfer_ratio\" in a design without 4WS (no rear transfer)",
                "\"bevel_split_ratio\" or \"kingpin_bevel_ratio\" (or \"4ws\" in steering.modes)",
            )),
        "rear_transfer_ratio" => Ok(g.rear_transfer_ratio),
        other => Err(ctx.err(
            at,
            format!("{other:?}"),
            "\"bevel_split_ratio\", \"kingpin_bevel_ratio\" or \"rear_transfer_ratio\"",
        )),
    }
}
