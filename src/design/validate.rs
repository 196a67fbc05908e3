//! Raw design file -> validated model, with every range checked.

use super::locate::{render, Locator, Step};
use super::raw::{RawDesign, RawGearbox, RawLaw, RawNoncircular, RawSteering, RawTrapezoid};
use super::*;
use crate::math::spline::CubicSpline;

mod bevel;
mod clearance;
mod closed;
mod planetary;
mod suspension;

/// Checks values against ranges and builds located errors.
pub(super) struct Ctx<'a> {
    file: &'a str,
    loc: Locator<'a>,
    follow_baseline: bool,
    allow_outside_refs: bool,
}

/// An interval of allowed values; bounds are open unless marked closed.
#[derive(Clone, Copy)]
pub(super) struct Range {
    lo: f64,
    lo_closed: bool,
    hi: f64,
    hi_closed: bool,
    unit: &'static str,
}

impl Range {
    pub(super) const fn open(lo: f64, hi: f64, unit: &'static str) -> Self {
        Range {
            lo,
            lo_closed: false,
            hi,
            hi_closed: true,
            unit,
        }
    }
    /// Both bounds open.
    pub(super) const fn between(lo: f64, hi: f64, unit: &'static str) -> Self {
        Range {
            lo,
            lo_closed: false,
            hi,
            hi_closed: false,
            unit,
        }
    }
    pub(super) const fn closed(lo: f64, hi: f64, unit: &'static str) -> Self {
        Range {
            lo,
            lo_closed: true,
            hi,
            hi_closed: true,
            unit,
        }
    }
    fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && (if self.lo_closed {
                v >= self.lo
            } else {
                v > self.lo
            })
            && (if self.hi_closed {
                v <= self.hi
            } else {
                v < self.hi
            })
    }
    fn describe(&self) -> String {
        format!(
            "a number in {}{}, {}{} {}",
            if self.lo_closed { "[" } else { "(" },
            self.lo,
            self.hi,
            if self.hi_closed { "]" } else { ")" },
            self.unit
        )
        .trim_end()
        .to_string()
    }
}

impl<'a> Ctx<'a> {
    /// The file `name` at `path` refers to, resolved by
    /// [`crate::io::reference::resolve`]; else an error naming the field
    /// and the rule.
    pub(super) fn reference(&self, path: &[Step<'_>], name: &str) -> Result<std::path::PathBuf> {
        crate::io::reference::resolve(
            std::path::Path::new(self.file),
            name,
            self.allow_outside_refs,
        )
        .map_err(|why| self.err(path, why, crate::io::reference::RULE))
    }

    pub(super) fn err(
        &self,
        path: &[Step<'_>],
        found: impl Into<String>,
        allowed: impl Into<String>,
    ) -> Error {
        Error::input(
            self.file,
            self.loc.position(path),
            &render(path),
            found,
            allowed,
        )
    }

    /// Check an `id`: 1-40 of a-z, A-Z, 0-9, '-', and not one of `taken`.
    pub(super) fn unique_id<'i>(
        &self,
        path: &[Step<'_>],
        id: &str,
        mut taken: impl Iterator<Item = &'i str>,
    ) -> Result<()> {
        let ok = !id.is_empty()
            && id.len() <= 40
            && id.chars().all(|c| c.is_ascii_alphanumeric() || c == '-');
        if !ok || taken.any(|t| t == id) {
            return Err(self.err(
                path,
                format!("{id:?}"),
                "a unique name of 1-40 characters from a-z, A-Z, 0-9, '-'",
            ));
        }
        Ok(())
    }

    pub(super) fn num(&self, path: &[Step<'_>], v: f64, range: Range) -> Result<f64> {
        if range.contains(v) {
            Ok(v)
        } else {
            Err(self.err(path, format!("{v}"), range.describe()))
        }
    }
}

pub(super) use Step::{Index as I, Key as K};

const LENGTH: Range = Range::open(0.0, 20_000.0, "mm");
const RATIO: Range = Range::open(0.0, 100.0, "(input/output speed)");

pub(super) fn from_bytes(file: &str, bytes: &[u8], allow_outside_refs: bool) -> Result<Design> {
    from_bytes_following(file, bytes, true, allow_outside_refs)
}

/// The bytes of a TOML file as text: UTF-8 without NUL bytes, else an
/// input error naming `file` and what was `expected`.
fn text_of<'b>(file: &str, bytes: &'b [u8], expected: &str) -> Result<&'b str> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        Error::input(
            file,
            (0, 0),
            "(file)",
            format!(
                "bytes that are not UTF-8 text (at byte {})",
                e.valid_up_to()
            ),
            expected,
        )
    })?;
    if text.contains('\0') {
        return Err(Error::input(
            file,
            (0, 0),
            "(file)",
            "binary data (NUL bytes)",
            expected,
        ));
    }
    Ok(text)
}

/// Validate; `follow_baseline` false leaves a suspension baseline unread
/// (a baseline's own baseline is never followed, so files cannot cycle).
pub(super) fn from_bytes_following(
    file: &str,
    bytes: &[u8],
    follow_baseline: bool,
    allow_outside_refs: bool,
) -> Result<Design> {
    let text = text_of(file, bytes, "a UTF-8 TOML design file")?;
    if text.trim().is_empty() {
        return Err(Error::input(
            file,
            (1, 1),
            "(file)",
            "an empty file",
            "a design file with the sections schema_version, name, [vehicle], [steering], [gearbox], [noncircular]",
        ));
    }
    let ctx = Ctx {
        file,
        loc: Locator::new(text),
        follow_baseline,
        allow_outside_refs,
    };
    let raw: RawDesign = toml::from_str(text).map_err(|e| toml_error(&ctx, &e))?;
    build(&ctx, raw, text)
}

/// Validate a spec file (`--spec`): the keys of `[clearance.spec]` at the
/// top level, `schema_version = 1` first.
pub(super) fn spec_from_bytes(file: &str, bytes: &[u8]) -> Result<Spec> {
    let text = text_of(file, bytes, "a UTF-8 TOML spec file")?;
    let ctx = Ctx {
        file,
        loc: Locator::new(text),
        follow_baseline: false,
        allow_outside_refs: false,
    };
    let raw: super::raw::RawSpec = toml::from_str(text).map_err(|e| toml_error(&ctx, &e))?;
    if raw.schema_version.is_none() {
        return Err(ctx.err(
            &[K("schema_version")],
            "no schema_version",
            "schema_version = 1 at the top of the spec file",
        ));
    }
    clearance::spec(&ctx, &[], &raw, file.to_string())
}

/// Turn a toml/serde error into a located input error.
fn toml_error(ctx: &Ctx<'_>, e: &toml::de::Error) -> Error {
    let offset = e.span().map_or(0, |s| s.start);
    let position = ctx.loc.line_col(offset);
    let message = e.message().trim().to_string();
    let field = ctx
        .loc
        .path_at(offset)
        .unwrap_or_else(|| "(document)".to_string());
    let field = if field.chars().count() > 3 * crate::error::EXCERPT_CHARS {
        crate::error::excerpt(&field)
    } else {
        field
    };
    let (found, allowed) = split_serde_message(&shorten_quoted(&message));
    let found = if found.chars().count() > 3 * crate::error::EXCERPT_CHARS {
        crate::error::excerpt(&found)
    } else {
        found
    };
    Error::input(ctx.file, position, &field, found, allowed)
}

/// `message` with every backtick-quoted token longer than
/// [`crate::error::EXCERPT_CHARS`] cut, and control characters escaped, so
/// a huge or binary key is not echoed.
fn shorten_quoted(message: &str) -> String {
    message
        .split('`')
        .enumerate()
        .map(|(i, part)| {
            let quoted = i % 2 == 1;
            let long = part.chars().count() > crate::error::EXCERPT_CHARS;
            if quoted && (long || part.chars().any(char::is_control)) {
                let e = crate::error::excerpt(part);
                e.trim_start_matches('"').replacen('"', "", 1)
            } else {
                part.to_string()
            }
        })
        .collect::<Vec<_>>()
        .join("`")
}

/// Split serde's "invalid type: X, expected Y" style messages.
fn split_serde_message(message: &str) -> (String, String) {
    if let Some((found, expected)) = message.split_once(", expected ") {
        return (found.to_string(), expected.to_string());
    }
    if let Some(rest) = message.strip_prefix("missing field ") {
        return (
            format!("no field {rest}"),
            format!("the required field {rest}"),
        );
    }
    (
        message.to_string(),
        "valid TOML matching docs/design-file.md".to_string(),
    )
}

fn build(ctx: &Ctx<'_>, raw: RawDesign, text: &str) -> Result<Design> {
    if raw.schema_version != 1 {
        return Err(ctx.err(
            &[K("schema_version")],
            raw.schema_version.to_string(),
            "1 (the only schema this version reads)",
        ));
    }
    let name_ok = !raw.name.is_empty()
        && raw.name.len() <= 64
        && raw
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_');
    if !name_ok {
        return Err(ctx.err(
            &[K("name")],
            crate::error::excerpt(&raw.name),
            "1 to 64 characters from a-z, A-Z, 0-9, '-', '_' (it names the output directory)",
        ));
    }
    let reference = match raw.reference.as_deref() {
        None | Some("none") => Reference::None,
        Some("thesis") => Reference::Thesis,
        Some(other) => {
            return Err(ctx.err(
                &[K("reference")],
                format!("{other:?}"),
                "\"thesis\" or \"none\"",
            ))
        }
    };

    let v = &raw.vehicle;
    let p = |k| [K("vehicle"), K(k)];
    let vehicle = Vehicle {
        track: ctx.num(&p("track_mm"), v.track_mm, LENGTH)?,
        wheelbase: ctx.num(&p("wheelbase_mm"), v.wheelbase_mm, LENGTH)?,
        front_axle_to_cg: ctx.num(&p("front_axle_to_cg_mm"), v.front_axle_to_cg_mm, LENGTH)?,
        rear_axle_to_cg: ctx.num(&p("rear_axle_to_cg_mm"), v.rear_axle_to_cg_mm, LENGTH)?,
        tyre_diameter: ctx.num(&p("tyre_diameter_mm"), v.tyre_diameter_mm, LENGTH)?,
        tyre_width: ctx.num(&p("tyre_width_mm"), v.tyre_width_mm, LENGTH)?,
        wheel_travel: ctx.num(&p("wheel_travel_mm"), v.wheel_travel_mm, LENGTH)?,
        min_turning_radius: ctx.num(
            &p("min_turning_radius_mm"),
            v.min_turning_radius_mm,
            LENGTH,
        )?,
    };
    let axle_sum = vehicle.front_axle_to_cg + vehicle.rear_axle_to_cg;
    if (axle_sum - vehicle.wheelbase).abs() > 0.5 {
        return Err(ctx.err(
            &p("rear_axle_to_cg_mm"),
            format!("lF + lR = {axle_sum} mm"),
            format!(
                "lF + lR = wheelbase = {} mm (within 0.5 mm)",
                vehicle.wheelbase
            ),
        ));
    }

    let steering = match (&raw.steering, &raw.gearbox, &raw.noncircular) {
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
            None
        }
        (Some(s), Some(g), Some(n)) => {
            Some(steering_system(ctx, &vehicle, s, g, n, &raw.trapezoid)?)
        }
        (s, g, _) => {
            let missing = if s.is_none() {
                "steering"
            } else if g.is_none() {
                "gearbox"
            } else {
                "noncircular"
            };
            return Err(ctx.err(
                &[K(missing)],
                format!("no [{missing}] section while other steering sections are present"),
                "[steering], [gearbox] and [noncircular] together, or none of them",
            ));
        }
    };

    let o = &raw.output;
    let table_samples = o.table_samples.unwrap_or(1441);
    if !(721..=100_001).contains(&table_samples) || table_samples % 2 == 0 {
        return Err(ctx.err(
            &[K("output"), K("table_samples")],
            table_samples.to_string(),
            "an odd whole number in [721, 100001] (odd so that zero is a sample)",
        ));
    }
    let dxf_tolerance = ctx.num(
        &[K("output"), K("dxf_tolerance_mm")],
        o.dxf_tolerance_mm.unwrap_or(0.001),
        Range::closed(1e-5, 1.0, "mm"),
    )?;

    let suspension = match &raw.suspension {
        None => None,
        Some(r) => Some(suspension::validate(ctx, r, &vehicle)?),
    };

    let planetary = match raw.gears.as_ref().and_then(|g| g.planetary.as_ref()) {
        None => None,
        Some(p) => Some(planetary::validate(ctx, p, steering.as_ref())?),
    };

    let bevels = match raw.gears.as_ref().and_then(|g| g.bevel.as_ref()) {
        None => Vec::new(),
        Some(list) => bevel::validate(ctx, list, steering.as_ref())?,
    };

    let closed_pairs = match raw.gears.as_ref().and_then(|g| g.closed.as_ref()) {
        None => Vec::new(),
        Some(list) => closed::validate(ctx, list)?,
    };

    let clearance = match &raw.clearance {
        None => None,
        Some(c) => {
            let solids = suspension.as_ref().is_some_and(|s| s.solids.is_some());
            Some(clearance::validate(ctx, c, solids)?)
        }
    };

    Ok(Design {
        clearance,
        bevels,
        closed_pairs,
        planetary,
        suspension,
        source_file: ctx.file.to_string(),
        source_text: text.to_string(),
        name: raw.name,
        description: raw.description,
        reference,
        vehicle,
        steering,
        output: Output {
            table_samples: table_samples as usize,
            dxf_tolerance,
            dxf_r12: o.dxf_r12.unwrap_or(false),
        },
    })
}

fn law(ctx: &Ctx<'_>, raw: &RawLaw) -> Result<LawSpec> {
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
                Some("outer") => WheelRef::Outer,
                Some("mean") => WheelRef::Mean,
                Some("inner") => WheelRef::Inner,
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

/// The steering sections: `[steering]`, `[gearbox]`, `[noncircular]` and
/// the optional `[trapezoid]`.
fn steering_system(
    ctx: &Ctx<'_>,
    vehicle: &Vehicle,
    steering: &RawSteering,
    gearbox: &RawGearbox,
    noncircular: &RawNoncircular,
    trapezoid: &Option<RawTrapezoid>,
) -> Result<SteeringSystem> {
    let p = |k| [K("vehicle"), K(k)];
    let s = steering;
    let sp = |k| [K("steering"), K(k)];
    let wheel_lock = ctx
        .num(
            &sp("wheel_lock_deg"),
            s.wheel_lock_deg,
            Range::open(0.0, 3600.0, "deg"),
        )?
        .to_radians();
    let mut modes = Vec::new();
    for (i, m) in s.modes.iter().enumerate() {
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
            &sp("modes"),
            "an empty list",
            "one or both of \"2ws\", \"4ws\"",
        ));
    }
    modes.sort();
    let c = s
        .turn_centre_behind_front_axle_mm
        .unwrap_or(vehicle.front_axle_to_cg);
    let c = ctx.num(
        &sp("turn_centre_behind_front_axle_mm"),
        c,
        Range {
            lo: 0.0,
            lo_closed: false,
            hi: vehicle.wheelbase,
            hi_closed: false,
            unit: "mm (0 < c < wheelbase)",
        },
    )?;
    let min_offset = c.min(vehicle.wheelbase - c);
    if modes.contains(&Mode::FourWheel) && vehicle.min_turning_radius <= min_offset {
        return Err(ctx.err(
            &p("min_turning_radius_mm"),
            format!("{} mm", vehicle.min_turning_radius),
            format!("more than min(c, d) = {min_offset} mm, the nearest axle's distance from the turning centre's line in 4WS"),
        ));
    }
    let law = law(ctx, &s.law)?;

    let g = gearbox;
    let gp = |k| [K("gearbox"), K(k)];
    let gearbox = Gearbox {
        planetary_ratio: ctx.num(
            &gp("planetary_ratio"),
            g.planetary_ratio,
            Range {
                lo: 2.0,
                lo_closed: false,
                hi: 20.0,
                hi_closed: true,
                unit: "(sun in, carrier out, ring fixed: 1 + Zr/Zs > 2)",
            },
        )?,
        bevel_split_ratio: ctx.num(&gp("bevel_split_ratio"), g.bevel_split_ratio, RATIO)?,
        kingpin_bevel_ratio: ctx.num(&gp("kingpin_bevel_ratio"), g.kingpin_bevel_ratio, RATIO)?,
        rear_transfer_ratio: ctx.num(&gp("rear_transfer_ratio"), g.rear_transfer_ratio, RATIO)?,
    };

    let n = noncircular;
    let np = |k| [K("noncircular"), K(k)];
    let module = ctx.num(&np("module_mm"), n.module_mm, Range::open(0.0, 50.0, "mm"))?;
    let opt = |key: &'static str, value: Option<f64>, default: f64, range: Range| {
        ctx.num(&np(key), value.unwrap_or(default), range)
    };
    let d = Noncircular::with_defaults(0.0, module);
    let mesh_steps = n.mesh_steps.unwrap_or(d.mesh_steps as i64);
    if !(2000..=200_000).contains(&mesh_steps) {
        return Err(ctx.err(
            &np("mesh_steps"),
            mesh_steps.to_string(),
            "a whole number in [2000, 200000]",
        ));
    }
    let noncircular = Noncircular {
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
            Range::closed(14.5, 30.0, "deg"),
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
            Range::closed(0.0, 2.0, "mm"),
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
            Range::closed(1e-6, 0.01, "mm"),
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
    if noncircular.keyway_width >= noncircular.bore_diameter {
        return Err(ctx.err(
            &np("keyway_width_mm"),
            format!("{} mm", noncircular.keyway_width),
            format!(
                "less than the bore diameter {} mm",
                noncircular.bore_diameter
            ),
        ));
    }

    let trapezoid = match trapezoid {
        None => None,
        Some(t) => {
            let tp = |k| [K("trapezoid"), K(k)];
            let arm_length = ctx.num(
                &tp("arm_length_mm"),
                t.arm_length_mm,
                Range {
                    lo: 0.0,
                    lo_closed: false,
                    hi: vehicle.track / 2.0,
                    hi_closed: false,
                    unit: "mm (less than half the track)",
                },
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
                let b = ctx.num(
                    &path,
                    *b,
                    Range {
                        lo: 0.0,
                        lo_closed: false,
                        hi: 90.0,
                        hi_closed: false,
                        unit: "deg",
                    },
                )?;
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
            Some(Trapezoid {
                arm_length,
                base_angles,
            })
        }
    };

    Ok(SteeringSystem {
        requirements: Steering {
            wheel_lock,
            modes,
            turn_centre_behind_front_axle: c,
            law,
        },
        gearbox,
        noncircular,
        trapezoid,
    })
}
