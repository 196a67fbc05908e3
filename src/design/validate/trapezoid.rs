//! `[trapezoid]`: the steering trapezoid to compare the gears with.

use super::{Ctx, Range, I, K};
use crate::design::raw::RawTrapezoid;
use crate::design::{Trapezoid, Vehicle};
use crate::error::Result;

pub(super) fn validate(ctx: &Ctx<'_>, t: &RawTrapezoid, vehicle: &Vehicle) -> Result<Trapezoid> {
    let tp = |k| [K("trapezoid"), K(k)];
    let arm_length = ctx.num(
        &tp("arm_length_mm"),
        t.arm_length_mm,
        Range::between(0.0, vehicle.track / 2.0, "mm (less than half the track)"),
    )?;
    if t.base_angles_deg.is_empty() {
        return Err(ctx.err(
            &tp("base_angles_deg"),
            "an empty list",
            "one or more angles in (0, 90) deg",
        ));
    }
    let mut base_angles = Vec::new();
    for (i, b) in t.base_angles_deg.iter().enumerate() {
        let path = [K("trapezoid"), K("base_angles_deg"), I(i)];
        let b = ctx.num(&path, *b, Range::between(0.0, 90.0, "deg"))?;
        let tie_rod = vehicle.track - 2.0 * arm_length * b.to_radians().sin();
        if tie_rod <= 0.0 {
            return Err(ctx.err(
                &path,
                format!("{b} deg (tie rod w - 2 r sin(beta) = {tie_rod:.1} mm)"),
                "an angle that leaves a positive tie-rod length",
            ));
        }
        base_angles.push(b.to_radians());
    }
    Ok(Trapezoid {
        arm_length,
        base_angles,
    })
}
