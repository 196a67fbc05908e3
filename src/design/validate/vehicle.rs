//! `[vehicle]`: the dimensions, each a length, with lF + lR = l.

use super::{Ctx, Range, K};
use crate::design::raw::RawVehicle;
use crate::design::Vehicle;
use crate::error::Result;

/// Any length of the vehicle.
const LENGTH: Range = Range::open(0.0, 20_000.0, "mm");

/// Track and wheelbase, mm: from 100 mm (a 1:10 model of a small car),
/// below which the fixed absolute tolerances of the gear and file checks
/// (1e-6 mm and finer) are no longer small against the parts.
const TRACK_OR_WHEELBASE: Range = Range::closed(100.0, 20_000.0, "mm");

/// Tyre diameter and width, mm: from 10 mm, for the same reason.
const TYRE: Range = Range::closed(10.0, 20_000.0, "mm");

/// How far lF + lR may be from the wheelbase, mm.
const AXLE_SUM_TOLERANCE: f64 = 0.5;

pub(super) fn validate(ctx: &Ctx<'_>, v: &RawVehicle) -> Result<Vehicle> {
    let p = |k| [K("vehicle"), K(k)];
    let vehicle = Vehicle {
        track: ctx.num(&p("track_mm"), v.track_mm, TRACK_OR_WHEELBASE)?,
        wheelbase: ctx.num(&p("wheelbase_mm"), v.wheelbase_mm, TRACK_OR_WHEELBASE)?,
        front_axle_to_cg: ctx.num(&p("front_axle_to_cg_mm"), v.front_axle_to_cg_mm, LENGTH)?,
        rear_axle_to_cg: ctx.num(&p("rear_axle_to_cg_mm"), v.rear_axle_to_cg_mm, LENGTH)?,
        tyre_diameter: ctx.num(&p("tyre_diameter_mm"), v.tyre_diameter_mm, TYRE)?,
        tyre_width: ctx.num(&p("tyre_width_mm"), v.tyre_width_mm, TYRE)?,
        wheel_travel: ctx.num(&p("wheel_travel_mm"), v.wheel_travel_mm, LENGTH)?,
        min_turning_radius: ctx.num(
            &p("min_turning_radius_mm"),
            v.min_turning_radius_mm,
            LENGTH,
        )?,
    };
    let axle_sum = vehicle.front_axle_to_cg + vehicle.rear_axle_to_cg;
    if (axle_sum - vehicle.wheelbase).abs() > AXLE_SUM_TOLERANCE {
        return Err(ctx.err(
            &p("rear_axle_to_cg_mm"),
            format!("lF + lR = {axle_sum} mm"),
            format!(
                "lF + lR = wheelbase = {} mm (within 0.5 mm)",
                vehicle.wheelbase
            ),
        ));
    }
    Ok(vehicle)
}
