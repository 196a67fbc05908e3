//! The steering sections together: `[steering]` (the requirements and the
//! law), `[gearbox]`, `[noncircular]` and the optional `[trapezoid]`, all
//! present or all absent.

use super::{gearbox, law, noncircular, trapezoid, Ctx, Range, I, K};
use crate::design::raw::{RawDesign, RawSteering};
use crate::design::{Steering, SteeringSystem, Vehicle};
use crate::error::Result;
use crate::steering::Mode;

/// The steering system, or none when the design has no steering sections
/// (then it must have a suspension or a closed pair).
/// Steering-wheel lock each way, deg: from a tenth of a turn (below it the
/// drive gear's pitch curve over the travel is shorter than a tooth) to
/// ten turns.
const STEERING_WHEEL_LOCK: Range = Range::closed(36.0, 3600.0, "deg");

pub(super) fn validate(
    ctx: &Ctx<'_>,
    raw: &RawDesign,
    vehicle: &Vehicle,
) -> Result<Option<SteeringSystem>> {
    match (&raw.steering, &raw.gearbox, &raw.noncircular) {
        (None, None, None) => {
            if raw.trapezoid.is_some() {
                return Err(ctx.err(
                    &[K("trapezoid")],
                    "a [trapezoid] without [steering]",
                    "[trapezoid] only with the steering sections",
                ));
            }
            let closed = raw.gears.as_ref().is_some_and(|g| g.closed.is_some());
            if raw.suspension.is_none() && !closed {
                return Err(ctx.err(
                    &[K("vehicle")],
                    "neither steering nor suspension sections nor closed gear pairs",
                    "[steering], [gearbox] and [noncircular] together, or [suspension], or [[gears.closed]], or any of them together",
                ));
            }
            Ok(None)
        }
        (Some(s), Some(g), Some(n)) => {
            let requirements = requirements(ctx, vehicle, s)?;
            let four_wheel = requirements.modes.contains(&Mode::FourWheel);
            Ok(Some(SteeringSystem {
                gearbox: gearbox::validate(ctx, g, four_wheel)?,
                requirements,
                noncircular: noncircular::validate(ctx, n)?,
                trapezoid: match &raw.trapezoid {
                    None => None,
                    Some(t) => Some(trapezoid::validate(ctx, t, vehicle)?),
                },
            }))
        }
        (s, g, _) => {
            let missing = if s.is_none() {
                "steering"
            } else if g.is_none() {
                "gearbox"
            } else {
                "noncircular"
            };
            Err(ctx.err(
                &[K(missing)],
                format!("no [{missing}] section while other steering sections are present"),
                "[steering], [gearbox] and [noncircular] together, or none of them",
            ))
        }
    }
}

/// `[steering]`: the wheel lock, the modes, the 4WS turning centre (which
/// the smallest turning radius must clear) and the law.
fn requirements(ctx: &Ctx<'_>, vehicle: &Vehicle, s: &RawSteering) -> Result<Steering> {
    let sp = |k| [K("steering"), K(k)];
    let wheel_lock = ctx
        .num(&sp("wheel_lock_deg"), s.wheel_lock_deg, STEERING_WHEEL_LOCK)?
        .to_radians();
    let modes = modes(ctx, &s.modes)?;
    let c = ctx.num(
        &sp("turn_centre_behind_front_axle_mm"),
        s.turn_centre_behind_front_axle_mm
            .unwrap_or(vehicle.front_axle_to_cg),
        Range::between(0.0, vehicle.wheelbase, "mm (0 < c < wheelbase)"),
    )?;
    let min_offset = c.min(vehicle.wheelbase - c);
    if modes.contains(&Mode::FourWheel) && vehicle.min_turning_radius <= min_offset {
        return Err(ctx.err(
            &[K("vehicle"), K("min_turning_radius_mm")],
            format!("{} mm", vehicle.min_turning_radius),
            format!("more than min(c, d) = {min_offset} mm, the nearest axle's distance from the turning centre's line in 4WS"),
        ));
    }
    Ok(Steering {
        wheel_lock,
        modes,
        turn_centre_behind_front_axle: c,
        law: law::validate(ctx, &s.law)?,
    })
}

/// `steering.modes`: one or both of "2ws", "4ws", each once; sorted.
fn modes(ctx: &Ctx<'_>, names: &[String]) -> Result<Vec<Mode>> {
    let mut modes = Vec::new();
    for (i, m) in names.iter().enumerate() {
        let mode = match m.as_str() {
            "2ws" => Mode::TwoWheel,
            "4ws" => Mode::FourWheel,
            other => {
                return Err(ctx.err(
                    &[K("steering"), K("modes"), I(i)],
                    format!("{other:?}"),
                    "\"2ws\" or \"4ws\"",
                ))
            }
        };
        if modes.contains(&mode) {
            return Err(ctx.err(
                &[K("steering"), K("modes"), I(i)],
                format!("{m:?} twice"),
                "each mode once",
            ));
        }
        modes.push(mode);
    }
    if modes.is_empty() {
        return Err(ctx.err(
            &[K("steering"), K("modes")],
            "an empty list",
            "one or both of \"2ws\", \"4ws\"",
        ));
    }
    modes.sort();
    Ok(modes)
}
