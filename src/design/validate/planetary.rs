//! The `[gears.planetary]` section: the tooth-count search request, and
//! forced counts, which must pass every rule (else exit 2 naming it).

use super::{Ctx, Range, I, K};
use crate::design::limits;
use crate::design::raw::RawPlanetary;
use crate::design::{PlanetaryDesign, SteeringSystem};
use crate::error::Result;
use crate::gears::noncircular::PairSpec;
use crate::gears::planetary::{evaluate, PlanetarySpec};

pub(super) fn validate(
    ctx: &Ctx<'_>,
    r: &RawPlanetary,
    steering: Option<&SteeringSystem>,
) -> Result<PlanetaryDesign> {
    let path = |k: &'static str| [K("gears"), K("planetary"), K(k)];
    let Some(sys) = steering else {
        return Err(ctx.err(
            &[K("gears"), K("planetary")],
            "a planetary stage without [gearbox]",
            "[gears.planetary] with the steering sections (its ratio is gearbox.planetary_ratio)",
        ));
    };
    let module = ctx.num(
        &path("module_mm"),
        r.module_mm,
        crate::design::limits::GEAR_MODULE,
    )?;
    let pressure_angle = ctx
        .num(
            &path("pressure_angle_deg"),
            r.pressure_angle_deg.unwrap_or(20.0),
            crate::design::limits::PRESSURE_ANGLE,
        )?
        .to_radians();
    let ratio_tolerance = ctx.num(
        &path("ratio_tolerance"),
        r.ratio_tolerance.unwrap_or(0.0),
        Range::closed(0.0, 0.1, "(relative)"),
    )?;
    let whole = |key: &'static str, list: &[i64], lo: i64, hi: i64| -> Result<Vec<u32>> {
        let mut out = Vec::new();
        for (i, &v) in list.iter().enumerate() {
            if !(lo..=hi).contains(&v) {
                let mut p = path(key).to_vec();
                p.push(I(i));
                return Err(ctx.err(&p, v.to_string(), format!("a whole number in [{lo}, {hi}]")));
            }
            out.push(v as u32);
        }
        Ok(out)
    };
    let range = whole(
        "sun_teeth_range",
        r.sun_teeth_range.as_deref().unwrap_or(&[8, 60]),
        4,
        400,
    )?;
    if range.len() != 2 || range[0] > range[1] {
        return Err(ctx.err(
            &path("sun_teeth_range"),
            format!("{range:?}"),
            "[smallest, largest] sun tooth counts, smallest first",
        ));
    }
    let planets = whole(
        "planet_counts",
        r.planet_counts.as_deref().unwrap_or(&[3, 4, 5, 6]),
        1,
        24,
    )?;
    if planets.is_empty() {
        return Err(ctx.err(
            &path("planet_counts"),
            "an empty list",
            "one or more planet numbers in [1, 24]",
        ));
    }
    let spec = PlanetarySpec {
        target_ratio: sys.gearbox.planetary_ratio,
        ratio_tolerance,
        module,
        pressure_angle,
        sun_teeth: (range[0], range[1]),
        planets,
        neighbour_margin: ctx.num(
            &path("neighbour_margin_mm"),
            r.neighbour_margin_mm.unwrap_or(module),
            Range::closed(0.0, 100.0, "mm"),
        )?,
        min_contact_ratio: ctx.num(
            &path("min_contact_ratio"),
            r.min_contact_ratio.unwrap_or(1.2),
            Range::closed(1.0, 3.0, ""),
        )?,
        allow_shift: r.allow_profile_shift.unwrap_or(true),
        normal_backlash: ctx.num(
            &path("normal_backlash_mm"),
            r.normal_backlash_mm
                .unwrap_or(limits::closed_pair::DEFAULT_BACKLASH),
            limits::closed_pair::BACKLASH,
        )?,
        min_tip_thickness: ctx.num(
            &path("min_tip_thickness_coefficient"),
            r.min_tip_thickness_coefficient
                .unwrap_or(PairSpec::with_defaults(1.0, 1.0).min_tip_thickness),
            Range::closed(0.0, 1.0, "(x module)"),
        )?,
    };
    let forced = match (&r.teeth, r.planets) {
        (None, None) => None,
        (Some(t), Some(n)) => {
            let t = whole("teeth", t, 4, 2000)?;
            if t.len() != 3 {
                return Err(ctx.err(
                    &path("teeth"),
                    format!("{} numbers", t.len()),
                    "[sun, planet, ring] tooth counts",
                ));
            }
            let n = whole("planets", &[n], 1, 24)?[0];
            let teeth = [t[0], t[1], t[2]];
            let c = evaluate(&spec, teeth, n);
            if !c.feasible() {
                let why: Vec<String> = c.violations.iter().map(|v| v.to_string()).collect();
                return Err(ctx.err(
                    &path("teeth"),
                    format!("{teeth:?} with {n} planets: {}", why.join("; ")),
                    "counts and planet number that pass every rule (docs/design-file.md), or leave both out to search",
                ));
            }
            Some((teeth, n))
        }
        _ => {
            return Err(ctx.err(
                &path("teeth"),
                "only one of `teeth` and `planets`",
                "both (to force the set) or neither (to search)",
            ))
        }
    };
    Ok(PlanetaryDesign { spec, forced })
}
