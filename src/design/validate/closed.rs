//! `[[gears.closed]]`: closed non-circular pairs from a transmission law,
//! each with a whole number of teeth (the centre distance is solved when the
//! pair is built). The law is checked here: it must parse (or its table
//! file exist) and, for an expression, turn the driven gear exactly once per
//! drive turn.

use super::{Ctx, Range, I, K};
use crate::design::raw::RawClosed;
use crate::design::{ClosedLaw, ClosedPairDesign, Noncircular};
use crate::error::Result;
use crate::gears::noncircular::{ExpressionLaw, Transmission};
use crate::math::expr::parse_law;
use crate::steering::law::variable;

pub(super) fn validate(ctx: &Ctx<'_>, list: &[RawClosed]) -> Result<Vec<ClosedPairDesign>> {
    let mut out: Vec<ClosedPairDesign> = Vec::new();
    for (i, r) in list.iter().enumerate() {
        let path = |k: &'static str| [K("gears"), K("closed"), I(i), K(k)];
        ctx.unique_id(&path("id"), &r.id, out.iter().map(|b| b.id.as_str()))?;
        let law = match (&r.law, &r.law_table) {
            (Some(text), None) => {
                let expr = parse_law(text, (0.0, std::f64::consts::TAU)).map_err(|m| {
                    ctx.err(
                        &path("law"),
                        m,
                        "an expression psi(theta) in radians (theta, phi or t)",
                    )
                })?;
                let law = ExpressionLaw(expr);
                let turn = law.psi(variable(std::f64::consts::TAU)).re - law.psi(variable(0.0)).re;
                if (turn - std::f64::consts::TAU).abs() > 1e-9 || !turn.is_finite() {
                    return Err(ctx.err(
                        &path("law"),
                        format!(
                            "{} turns the driven gear {turn:.6} rad per drive turn",
                            crate::error::excerpt(text)
                        ),
                        "a law with psi(theta + 2 pi) = psi(theta) + 2 pi",
                    ));
                }
                ClosedLaw::Expression(text.clone())
            }
            (None, Some(name)) => {
                let file = ctx.reference(&path("law_table"), name)?;
                if !file.is_file() {
                    return Err(ctx.err(
                        &path("law_table"),
                        format!("{}: no file {}", crate::error::excerpt(name), file.display()),
                        "a CSV of theta_deg, psi_deg lines over one turn, named relative to this file",
                    ));
                }
                ClosedLaw::Table(file)
            }
            _ => {
                return Err(ctx.err(
                    &path("law"),
                    "both or neither of law and law_table",
                    "exactly one of law (an expression) and law_table (a file)",
                ))
            }
        };
        if !(6..=1000).contains(&r.teeth) {
            return Err(ctx.err(
                &path("teeth"),
                r.teeth.to_string(),
                "a whole number in [6, 1000]",
            ));
        }
        let module = ctx.num(
            &path("module_mm"),
            r.module_mm,
            Range::open(0.0, 50.0, "mm"),
        )?;
        let mut gear = Noncircular::with_defaults(0.0, module);
        // The optional numbers: each its default, checked against its range.
        let (mm, deg) = ("mm", "deg");
        let numbers: Vec<f64> = [
            (
                "pressure_angle_deg",
                r.pressure_angle_deg,
                20.0,
                Range::closed(14.5, 30.0, deg),
            ),
            (
                "normal_backlash_mm",
                r.normal_backlash_mm,
                0.05,
                Range::closed(0.0, 2.0, mm),
            ),
            (
                "bore_diameter_mm",
                r.bore_diameter_mm,
                8.0,
                Range::open(0.0, 5000.0, mm),
            ),
            (
                "face_width_mm",
                r.face_width_mm,
                20.0,
                Range::open(0.0, 1000.0, mm),
            ),
            (
                "outline_tolerance_mm",
                r.outline_tolerance_mm,
                2e-6,
                Range::closed(1e-9, 0.01, mm),
            ),
            (
                "max_transmission_error_deg",
                r.max_transmission_error_deg,
                1e-4,
                Range::open(0.0, 1.0, deg),
            ),
        ]
        .into_iter()
        .map(|(key, v, default, range)| ctx.num(&path(key), v.unwrap_or(default), range))
        .collect::<Result<_>>()?;
        let [pressure_deg, backlash, bore, face, tolerance, max_te] = numbers[..] else {
            unreachable!("six numbers")
        };
        gear.pressure_angle = pressure_deg.to_radians();
        (gear.normal_backlash, gear.bore_diameter, gear.face_width) = (backlash, bore, face);
        (gear.outline_tolerance, gear.max_transmission_error_deg) = (tolerance, max_te);
        let keyway = r.keyway_mm.clone().unwrap_or_else(|| vec![3.0, 1.4]);
        if keyway.len() != 2
            || !(keyway[0] > 0.0 && keyway[0] < bore)
            || !(keyway[1] > 0.0 && keyway[1] <= 500.0)
        {
            return Err(ctx.err(
                &path("keyway_mm"),
                format!("{keyway:?}"),
                format!("[width, depth] in mm, width in (0, {bore}) (the bore), depth in (0, 500]"),
            ));
        }
        (gear.keyway_width, gear.keyway_depth) = (keyway[0], keyway[1]);
        out.push(ClosedPairDesign {
            id: r.id.clone(),
            law,
            teeth: r.teeth as usize,
            gear,
        });
    }
    Ok(out)
}
