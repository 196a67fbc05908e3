//! `[noncircular]`: the steering pairs' rack, sizes and limits, each
//! optional number defaulting to [`PairSpec::with_defaults`].

use super::{Ctx, Range, K};
use crate::design::raw::RawNoncircular;
use crate::error::Result;
use crate::gears::noncircular::PairSpec;

pub(super) fn validate(ctx: &Ctx<'_>, n: &RawNoncircular) -> Result<PairSpec> {
    let np = |k| [K("noncircular"), K(k)];
    let module = ctx.num(
        &np("module_mm"),
        n.module_mm,
        crate::design::limits::GEAR_MODULE,
    )?;
    let opt = |key: &'static str, value: Option<f64>, default: f64, range: Range| {
        ctx.num(&np(key), value.unwrap_or(default), range)
    };
    let d = PairSpec::with_defaults(0.0, module);
    let mesh_steps = n.mesh_steps.unwrap_or(d.mesh_steps as i64);
    if !(2000..=200_000).contains(&mesh_steps) {
        return Err(ctx.err(
            &np("mesh_steps"),
            mesh_steps.to_string(),
            "a whole number in [2000, 200000]",
        ));
    }
    let spec = PairSpec {
        center_distance: ctx.num(
            &np("center_distance_mm"),
            n.center_distance_mm,
            Range::open(0.0, 5000.0, "mm"),
        )?,
        module,
        pressure_angle: opt(
            "pressure_angle_deg",
            n.pressure_angle_deg,
            d.pressure_angle.to_degrees(),
            crate::design::limits::PRESSURE_ANGLE,
        )?
        .to_radians(),
        addendum: opt(
            "addendum_coefficient",
            n.addendum_coefficient,
            d.addendum,
            Range::closed(0.5, 1.5, ""),
        )?,
        dedendum: opt(
            "dedendum_coefficient",
            n.dedendum_coefficient,
            d.dedendum,
            Range::closed(1.0, 1.6, ""),
        )?,
        tip_radius: opt(
            "tip_radius_coefficient",
            n.tip_radius_coefficient,
            d.tip_radius,
            Range::closed(0.0, 0.5, ""),
        )?,
        normal_backlash: opt(
            "normal_backlash_mm",
            n.normal_backlash_mm,
            d.normal_backlash,
            crate::design::limits::closed_pair::backlash(module),
        )?,
        face_width: opt(
            "face_width_mm",
            n.face_width_mm,
            d.face_width,
            Range::open(0.0, 1000.0, "mm"),
        )?,
        body_radius: opt(
            "body_radius_mm",
            n.body_radius_mm,
            d.body_radius,
            Range::open(0.0, 5000.0, "mm"),
        )?,
        bore_diameter: opt(
            "bore_diameter_mm",
            n.bore_diameter_mm,
            d.bore_diameter,
            Range::open(0.0, 5000.0, "mm"),
        )?,
        keyway_width: opt(
            "keyway_width_mm",
            n.keyway_width_mm,
            d.keyway_width,
            Range::open(0.0, 500.0, "mm"),
        )?,
        keyway_depth: opt(
            "keyway_depth_mm",
            n.keyway_depth_mm,
            d.keyway_depth,
            Range::open(0.0, 500.0, "mm"),
        )?,
        extension_pitches: opt(
            "extension_pitches",
            n.extension_pitches,
            d.extension_pitches,
            Range::closed(2.5, 10.0, "pitches"),
        )?,
        outline_tolerance: opt(
            "outline_tolerance_mm",
            n.outline_tolerance_mm,
            d.outline_tolerance,
            crate::design::limits::SECTOR_FIT_TOLERANCE,
        )?,
        mesh_steps: mesh_steps as usize,
        max_transmission_error_deg: opt(
            "max_transmission_error_deg",
            n.max_transmission_error_deg,
            d.max_transmission_error_deg,
            Range::open(0.0, 1.0, "deg"),
        )?,
        max_pressure_angle: opt(
            "max_pressure_angle_deg",
            n.max_pressure_angle_deg,
            d.max_pressure_angle.to_degrees(),
            Range::open(0.0, 60.0, "deg"),
        )?
        .to_radians(),
        min_contact_ratio: opt(
            "min_contact_ratio",
            n.min_contact_ratio,
            d.min_contact_ratio,
            Range::closed(1.0, 3.0, ""),
        )?,
        min_tip_thickness: opt(
            "min_tip_thickness_coefficient",
            n.min_tip_thickness_coefficient,
            d.min_tip_thickness,
            Range::closed(0.0, 1.0, "(x module)"),
        )?,
    };
    let spec = with_tip_radius(ctx, n.tip_radius_coefficient, spec)?;
    if spec.keyway_width >= spec.bore_diameter {
        return Err(ctx.err(
            &np("keyway_width_mm"),
            format!("{} mm", spec.keyway_width),
            format!("less than the bore diameter {} mm", spec.bore_diameter),
        ));
    }
    Ok(spec)
}

/// `spec` with its rack's tip radius: the `given` coefficient if its tooth
/// carries it, else 90 % of the largest where that is below 0.38
/// ([`crate::gears::rack::tip_radius_for`]).
fn with_tip_radius(ctx: &Ctx<'_>, given: Option<f64>, mut spec: PairSpec) -> Result<PairSpec> {
    let largest_tip_radius =
        crate::gears::rack::largest_tip_radius(spec.pressure_angle, spec.dedendum);
    match given {
        None => {
            spec.tip_radius = crate::gears::rack::tip_radius_for(spec.pressure_angle, spec.dedendum)
        }
        Some(given) if given > largest_tip_radius => {
            return Err(ctx.err(
                &[K("noncircular"), K("tip_radius_coefficient")],
                crate::error::number(given),
                format!(
                    "at most {largest_tip_radius:.4} for a {} deg rack of dedendum {} \
                     (the fillets of the cutter tooth's two flanks meet there)",
                    crate::error::number(spec.pressure_angle.to_degrees()),
                    crate::error::number(spec.dedendum)
                ),
            ))
        }
        Some(_) => {}
    }
    Ok(spec)
}
