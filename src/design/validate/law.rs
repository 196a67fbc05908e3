//! `[steering.law]`: the shape of the steering law, a named law or a
//! table of points whose spline rises monotonically from (0, 0) to (1, 1).

use super::{Ctx, I, K};
use crate::design::raw::RawLaw;
use crate::error::Result;
use crate::math::spline::CubicSpline;
use crate::steering::law::{LawSpec, WheelRef};

pub(super) fn validate(ctx: &Ctx<'_>, raw: &RawLaw) -> Result<LawSpec> {
    let lp = |k| [K("steering"), K("law"), K(k)];
    let simple = |spec: LawSpec| -> Result<LawSpec> {
        for (key, present) in [
            ("reference", raw.reference.is_some()),
            ("points", raw.points.is_some()),
        ] {
            if present {
                return Err(ctx.err(
                    &lp(key),
                    format!("`{key}` with kind {:?}", raw.kind),
                    "`reference` and `points` only with kind = \"table\"",
                ));
            }
        }
        Ok(spec)
    };
    match raw.kind.as_str() {
        "outer-linear" => simple(LawSpec::OuterLinear),
        "mean-linear" => simple(LawSpec::MeanLinear),
        "thesis-printed" => simple(LawSpec::ThesisPrinted),
        "table" => {
            let reference = match raw.reference.as_deref() {
                Some("mean") => WheelRef::Mean,
                // The natural spline makes the reference wheel linear at
                // straight-ahead; for one wheel that is `outer-linear`'s
                // corner.
                Some(wheel @ ("outer" | "inner")) => {
                    return Err(ctx.err(
                        &lp("reference"),
                        format!("{wheel:?}: the table's natural spline has v''(0) = 0, so the {wheel} wheel is linear at straight-ahead and, being the other wheel when turning the other way, psi'' jumps there: the pitch curves get a corner no rack can cut"),
                        "\"mean\" (the virtual centre wheel, smooth through straight-ahead)",
                    ))
                }
                Some(other) => {
                    return Err(ctx.err(
                        &lp("reference"),
                        format!("{other:?}"),
                        "\"outer\", \"mean\" or \"inner\"",
                    ))
                }
                None => {
                    return Err(ctx.err(
                        &lp("kind"),
                        "kind = \"table\" without `reference`",
                        "a `reference` wheel: \"outer\", \"mean\" or \"inner\"",
                    ))
                }
            };
            let Some(raw_points) = &raw.points else {
                return Err(ctx.err(
                    &lp("kind"),
                    "kind = \"table\" without `points`",
                    "`points = [[u, v], ...]` from [0, 0] to [1, 1]",
                ));
            };
            let mut points = Vec::new();
            for (i, p) in raw_points.iter().enumerate() {
                let path = [K("steering"), K("law"), K("points"), I(i)];
                if p.len() != 2 || !p.iter().all(|x| x.is_finite()) {
                    return Err(ctx.err(
                        &path,
                        format!("{p:?}"),
                        "a pair [u, v] of finite numbers",
                    ));
                }
                points.push((p[0], p[1]));
            }
            check_table(ctx, &points)?;
            Ok(LawSpec::Table { reference, points })
        }
        other => Err(ctx.err(
            &lp("kind"),
            format!("{other:?}"),
            "\"outer-linear\", \"mean-linear\", \"table\" or \"thesis-printed\"",
        )),
    }
}

/// A table law must start at (0, 0), end at (1, 1), have u strictly
/// increasing and an interpolant whose derivative is positive everywhere.
fn check_table(ctx: &Ctx<'_>, points: &[(f64, f64)]) -> Result<()> {
    let path = |i| [K("steering"), K("law"), K("points"), I(i)];
    if points.len() < 3 {
        return Err(ctx.err(
            &[K("steering"), K("law"), K("points")],
            format!("{} points", points.len()),
            "at least 3 points",
        ));
    }
    let last = points.len() - 1;
    if points[0] != (0.0, 0.0) {
        return Err(ctx.err(
            &path(0),
            format!("{:?}", points[0]),
            "the first point [0, 0]",
        ));
    }
    if points[last] != (1.0, 1.0) {
        return Err(ctx.err(
            &path(last),
            format!("{:?}", points[last]),
            "the last point [1, 1] (the shape is scaled to full lock)",
        ));
    }
    for i in 1..points.len() {
        if points[i].0 <= points[i - 1].0 {
            return Err(ctx.err(
                &path(i),
                format!("u = {} after u = {}", points[i].0, points[i - 1].0),
                "u strictly increasing",
            ));
        }
    }
    let spline = CubicSpline::natural(points);
    let (u_min, slope_min) = spline.min_derivative();
    if slope_min <= 1e-6 {
        let segment = points.iter().rposition(|p| p.0 <= u_min).unwrap_or(0);
        return Err(ctx.err(
            &path(segment),
            format!("an interpolant whose derivative is {slope_min:.4} at u = {u_min:.4}"),
            "points whose natural cubic spline is strictly increasing (derivative > 0 on [0, 1])",
        ));
    }
    Ok(())
}
