//! `gear internal`: one internal spur gear cut by a pinion-type shaper
//! (the planetary ring's route, `gears::internal`), written as DXF
//! (OUTLINE: the toothed hole; RIM: the outside), re-read and compared
//! with the analytic involute, its tip and root circles measured on the
//! re-read outline, rolled with a pinion cut by the rack (the ring's roll,
//! `ring::roll_in_ring`), and extruded to STEP/STL with a data sheet.

use super::spur::{self, SpurParams};
use super::{gear_drawing, own_checks, radius_range, GearBuild, Refusal};
use crate::error::Result;
use crate::export::OutputSet;
use crate::gears::internal::{
    generate, largest_cutter_tip_radius, InternalGear, InternalSpec, LineOfAction,
};
use crate::gears::noncircular::pair::SpurMember;
use crate::geometry::arcfit::BulgePolyline;
use crate::math::tol;
use crate::pipeline::analysis::Check;
use crate::pipeline::datasheet::{check_rows, figure_rows, INTERNAL_GEAR_FIGURES};
use crate::pipeline::mesh_check::MeshCheck;
use crate::pipeline::planetary::{involute_deviation, ExactTooth};
use crate::pipeline::ring::{pins_check, roll_in_ring, Pins, RIM_MODULES};
use crate::pipeline::Solids;
use std::f64::consts::PI;

/// The gear's part id (file names, check ids).
pub const ID: &str = "internal";
/// Radial margin of the default tip over the lowest that meets the pinion
/// on its involute, in modules.
const TIP_MARGIN: f64 = 0.01;

/// What `gear internal` is asked for (mm, radians, coefficients in
/// modules).
#[derive(Debug, Clone, PartialEq)]
pub struct InternalParams {
    /// Teeth z.
    pub teeth: usize,
    /// Module m, mm.
    pub module: f64,
    /// Pressure angle, rad.
    pub pressure_angle: f64,
    /// Profile shift coefficient x (positive: away from the axis, the
    /// tooth spaces widen); the pinion takes the same shift.
    pub profile_shift: f64,
    /// Addendum coefficient ha*: tip circle d - 2 m (ha* - x); None: 1,
    /// or less where the ring's tip would meet the pinion below its form
    /// circle (as the gearbox's ring is cut).
    pub addendum: Option<f64>,
    /// Dedendum coefficient hf* (the cutter's addendum).
    pub dedendum: f64,
    /// Cutter tip rounding (the root fillet) coefficient, None: the ring's
    /// default.
    pub fillet: Option<f64>,
    /// Face width, mm.
    pub face_width: f64,
    /// Rim outside diameter, mm (None: the root circle plus 5 m each side).
    pub rim_diameter: Option<f64>,
    /// Normal backlash jn with the pinion, mm: the spaces widen by jn / 2
    /// normal.
    pub backlash: f64,
    /// Teeth of the shaper cutter.
    pub cutter_teeth: usize,
    /// Teeth of the pinion it is rolled with.
    pub mate_teeth: usize,
    /// Arc-fit tolerance, mm.
    pub tolerance: f64,
}

/// The pinion's parameters: the rack of the same proportions and the
/// ring's shift, thinned by what the ring leaves of the roll's backlash.
fn pinion(p: &InternalParams) -> SpurParams {
    let roll_backlash = p.backlash.max(spur::ROLL_BACKLASH * p.module);
    SpurParams {
        teeth: p.mate_teeth,
        module: p.module,
        pressure_angle: p.pressure_angle,
        profile_shift: p.profile_shift,
        addendum: 1.0,
        dedendum: 1.25,
        fillet: crate::gears::rack::tip_radius_for(p.pressure_angle, 1.25),
        face_width: p.face_width,
        bore: 0.0,
        backlash: 2.0 * roll_backlash - p.backlash,
        mate_teeth: p.mate_teeth,
        tolerance: p.tolerance,
    }
}

/// The ring as cut and what it is rolled with.
struct Cut {
    ring: InternalGear,
    /// Addendum coefficient used.
    addendum: f64,
    /// Cutter tip rounding coefficient used.
    tip_radius: f64,
    /// Rim radius, mm.
    rim_radius: f64,
    /// The pinion's closed-form figures.
    pinion: spur::Figures,
    /// The pinion cut by the rack.
    pair: SpurMember,
    /// The mesh's line of action.
    line: LineOfAction,
}

/// The ring's tip radius where it is not given: the lowest that meets the
/// pinion (form radius `pinion_form`) on or above its form circle, plus a
/// margin, and at most one module inside the pitch circle.
fn default_addendum(p: &InternalParams, line: &LineOfAction, pinion_form: f64) -> f64 {
    let (m, x) = (p.module, p.profile_shift);
    let r = 0.5 * m * p.teeth as f64;
    ((r - line.ring_radius_meeting(pinion_form)) / m - TIP_MARGIN + x).min(1.0)
}

/// The cutter's tip rounding: `fillet` where the cutter carries it, else
/// the ring's default or 90 % of the largest it carries.
fn cutter_tip_radius(
    p: &InternalParams,
    sharp: &InternalSpec,
) -> std::result::Result<f64, Refusal> {
    let largest = largest_cutter_tip_radius(sharp);
    match p.fillet {
        Some(f) if f > largest => Err((
            "--fillet",
            f.to_string(),
            format!(
                "at most {largest:.4} (larger, the {}-tooth cutter's tip roundings overlap)",
                p.cutter_teeth
            ),
        )),
        Some(f) => Ok(f),
        None => Ok(crate::pipeline::ring::CUTTER_TIP_RADIUS.min(0.9 * largest)),
    }
}

/// Cut the ring and its pinion, or the option they cannot be made with.
fn cut(p: &InternalParams) -> std::result::Result<Cut, Refusal> {
    let (z, m, alpha, x) = (p.teeth, p.module, p.pressure_angle, p.profile_shift);
    let r = 0.5 * m * z as f64;
    let pin_params = pinion(p);
    let pinion_figures = spur::figures(&pin_params, p.mate_teeth, x);
    let line = LineOfAction {
        ring_base: r * alpha.cos(),
        pinion_base: pinion_figures.rb,
        centre_distance: 0.5 * m * (z as f64 - p.mate_teeth as f64),
        pressure_angle: alpha,
    };
    let addendum = p
        .addendum
        .unwrap_or_else(|| default_addendum(p, &line, pinion_figures.form));
    let sharp = InternalSpec {
        teeth: z,
        module: m,
        pressure_angle: alpha,
        addendum: addendum - x,
        dedendum: p.dedendum,
        tip_radius: 0.0,
        cutter_teeth: p.cutter_teeth,
        space_width: PI * m / 2.0 + p.backlash / (2.0 * alpha.cos()),
        shift: x,
        tolerance: p.tolerance,
    };
    let tip_radius = cutter_tip_radius(p, &sharp)?;
    let ring = generate(&InternalSpec {
        tip_radius,
        ..sharp
    })
    .map_err(|e| {
        (
            "--addendum",
            format!("{addendum} with x = {x}: {e}"),
            "a ring a shaper cutter can generate (tip circle outside the base circle, a cutter tooth that is not pointed)".to_string(),
        )
    })?;
    let rim_radius = 0.5
        * p.rim_diameter
            .unwrap_or(2.0 * (ring.root_radius + RIM_MODULES * m));
    if rim_radius < ring.root_radius + m {
        return Err((
            "--rim-diameter",
            format!("{} mm", 2.0 * rim_radius),
            format!(
                "at least {:.4} mm (one module of wall outside the root circle)",
                2.0 * (ring.root_radius + m)
            ),
        ));
    }
    if x < pinion_figures.x_min || pinion_figures.tip_thickness < spur::MIN_TIP_THICKNESS * m {
        return Err((
            "--mate-teeth",
            format!(
                "{}: the pinion (shift {x:+}) undercuts or is pointed",
                p.mate_teeth
            ),
            format!(
                "at least {} teeth for a pinion with shift {x:+}",
                spur::smallest_teeth(&pin_params, x).map_or("none".to_string(), |n| n.to_string())
            ),
        ));
    }
    let pair = spur::cut_alone(&pin_params).map_err(|e| {
        (
            "--mate-teeth",
            format!("{}: {e}", p.mate_teeth),
            "a pinion the rack can cut".to_string(),
        )
    })?;
    Ok(Cut {
        ring,
        addendum,
        tip_radius,
        rim_radius,
        pinion: pinion_figures,
        pair,
        line,
    })
}

/// Checks of the re-read outline `read` of `path`: its flanks against the
/// analytic involute, its tip and root diameters against the closed forms.
fn outline_checks(
    p: &InternalParams,
    c: &Cut,
    path: &str,
    read: &BulgePolyline,
    checks: &mut Vec<Check>,
) {
    let (ring, m) = (&c.ring, p.module);
    let r = 0.5 * m * p.teeth as f64;
    let exact = ExactTooth {
        z: p.teeth,
        first: 0.0,
        thickness: ring.space_width,
        r,
        rb: ring.base_radius,
    };
    let zone = (ring.tip_radius + 0.05 * m, ring.form_radius - 0.05 * m);
    let tip_closed = r - (c.addendum - p.profile_shift) * m;
    let (lo, hi) = radius_range(read);
    checks.push(Check::at_most(
        format!("involute-{ID}"),
        format!("{path}: re-read flanks of the tooth spaces against the analytic involute (base diameter {:.4} mm) from the tip to the form circle ({:.4} mm), within the declared arc-fit tolerance", 2.0 * ring.base_radius, 2.0 * ring.form_radius),
        involute_deviation(read, &exact, zone),
        p.tolerance + tol::FILE_ROUNDING,
        "mm",
    ));
    checks.push(Check::at_most(
        format!("tip-diameter-{ID}"),
        format!("{path}: smallest diameter of the re-read outline against d - 2 m (ha* - x) = {:.6} mm (|difference|)", 2.0 * tip_closed),
        (2.0 * lo - 2.0 * tip_closed).abs(),
        2.0 * p.tolerance + tol::FILE_ROUNDING,
        "mm",
    ));
    checks.push(Check::at_most(
        format!("root-diameter-{ID}"),
        format!("{path}: largest diameter of the re-read outline against the shaper's tip circle at its generating centre distance, {:.6} mm (|difference|)", 2.0 * ring.root_radius),
        (2.0 * hi - 2.0 * ring.root_radius).abs(),
        2.0 * p.tolerance + tol::FILE_ROUNDING,
        "mm",
    ));
}

/// Checks along the line of action: the pinion's tip meets the ring on
/// its involute (inside its form circle), the ring's tip meets the pinion
/// on its involute (at or above its form circle), and the contact ratio;
/// returns the contact ratio.
fn line_of_action_checks(p: &InternalParams, c: &Cut, checks: &mut Vec<Check>) -> f64 {
    let active = c.line.ring_radius_meeting(c.pinion.ra);
    checks.push(Check::at_most(
        format!("form-circle-{ID}"),
        format!("{ID}: ring radius where the pinion's tip meets it ({active:.4} mm) inside the ring's form circle"),
        active,
        c.ring.form_radius,
        "mm",
    ));
    checks.push(Check::at_least(
        format!("pinion-form-{ID}"),
        format!("{ID}: pinion radius where the ring's tip meets it, at or above the pinion's form circle ({:.4} mm)", c.pinion.form),
        c.line.pinion_radius_meeting(c.ring.tip_radius),
        c.pinion.form,
        "mm",
    ));
    let contact_ratio = c
        .line
        .contact_ratio(c.ring.tip_radius, c.pinion.ra, p.module);
    checks.push(Check::at_least(
        format!("contact-ratio-{ID}"),
        format!("{ID}: contact ratio with the pinion (closed form: the path of contact from the ring's tip to the pinion's over the base pitch)"),
        contact_ratio,
        spur::MIN_CONTACT_RATIO,
        "",
    ));
    contact_ratio
}

/// The data sheet's figures (JSON) and its Markdown.
fn data_sheet(
    p: &InternalParams,
    c: &Cut,
    (contact_ratio, mesh): (f64, &MeshCheck),
    pins: &Pins,
    own: &[&Check],
) -> (serde_json::Value, String) {
    let (z, m, alpha, x) = (p.teeth, p.module, p.pressure_angle, p.profile_shift);
    let ring = &c.ring;
    let a = c.line.centre_distance;
    let volume = (PI * c.rim_radius * c.rim_radius - ring.toothed.signed_area()) * p.face_width;
    let sheet = serde_json::json!({
        "id": ID,
        "kind": "internal spur gear, shaper cut",
        "teeth": z,
        "module_mm": m,
        "pressure_angle_deg": alpha.to_degrees(),
        "profile_shift": x,
        "addendum_coefficient": c.addendum,
        "dedendum_coefficient": p.dedendum,
        "pitch_diameter_mm": 2.0 * (0.5 * m * z as f64),
        "base_diameter_mm": 2.0 * c.line.ring_base,
        "tip_diameter_mm": 2.0 * ring.tip_radius,
        "root_diameter_mm": 2.0 * ring.root_radius,
        "form_diameter_mm": 2.0 * ring.form_radius,
        "space_width_at_pitch_mm": ring.space_width,
        "tooth_tip_thickness_mm": ring.tip_thickness(z, alpha),
        "rim_diameter_mm": 2.0 * c.rim_radius,
        "face_width_mm": p.face_width,
        "normal_backlash_mm": p.backlash,
        "outline_tolerance_mm": p.tolerance,
        "volume_mm3": volume,
        "inspection": {
            "pin_diameter_mm": pins.diameter,
            "between_pins_mm": pins.between,
            "pin_centre_radius_mm": pins.centre_radius,
            "pin_contact_diameter_mm": 2.0 * pins.contact_radius,
        },
        "cutter": {"teeth": p.cutter_teeth, "tip_radius_coefficient": c.tip_radius, "tip_radius_mm": c.tip_radius * m, "addendum_mm": p.dedendum * m},
        "mate": {"teeth": p.mate_teeth, "profile_shift": x, "center_distance_mm": a, "pitch_diameter_mm": 2.0 * c.pinion.r, "contact_ratio": contact_ratio,
                 "transmission_error_deg": mesh.max_error_deg, "free_play_deg": [mesh.free_play_deg.0, mesh.free_play_deg.1], "crossings": mesh.crossings},
        "drawn": "tooth space centred on +x",
        "checks": own,
    });
    let mut md = format!(
        "# Data sheet: {ID}\n\nInternal spur gear, {z} teeth, m = {m} mm, cut by a shaper of {} teeth (tip rounding {:.4} mm).\n\n| figure | value |\n|---|---:|\n",
        p.cutter_teeth,
        c.tip_radius * m
    );
    md.push_str(&figure_rows(&sheet, &INTERNAL_GEAR_FIGURES));
    md.push_str(&figure_rows(&sheet, &["volume_mm3"]));
    md.push_str(&format!(
        "| between two pins of {:.4} mm | {:.4} |\n",
        pins.diameter, pins.between
    ));
    md.push_str(&format!(
        "| pinion | {} teeth, x = {x:+.4}, a = {a:.4} mm, contact ratio {contact_ratio:.4} |\n\n## Checks\n\n",
        p.mate_teeth
    ));
    md.push_str(&check_rows(own));
    (sheet, md)
}

/// Build the ring: `Err(Ok(refusal))` when it cannot be made with these
/// options, `Err(Err(e))` when writing or re-reading a file failed.
pub fn build(p: &InternalParams) -> std::result::Result<GearBuild, Result<Refusal>> {
    let c = cut(p).map_err(Ok)?;
    let (z, m, alpha) = (p.teeth, p.module, p.pressure_angle);
    let mut files = OutputSet::default();
    let mut checks = Vec::new();
    let path = format!("dxf/{ID}.dxf");
    let rim = BulgePolyline::circle([0.0, 0.0], c.rim_radius);
    let (bytes, read) = gear_drawing(
        &path,
        &c.ring.toothed,
        &[("RIM", &rim)],
        0.5 * m * z as f64,
        p.tolerance,
    )
    .map_err(Err)?;
    outline_checks(p, &c, &path, &read, &mut checks);
    let contact_ratio = line_of_action_checks(p, &c, &mut checks);
    let (_, _, _, mesh) = roll_in_ring(
        &read,
        &c.pair.gear.outline,
        (z, p.mate_teeth),
        c.line.centre_distance,
        m,
        (ID, "pinion"),
        &mut checks,
    );
    let pins = pins_check(ID, &c.ring, (z, m, alpha), &mut checks);
    let solid_files = Solids::Make
        .extruded(
            ID,
            &rim,
            &[&c.ring.toothed.reversed()],
            p.face_width,
            &mut files,
            &mut checks,
        )
        .map_err(Err)?;
    files.add(&path, bytes);
    let own = own_checks(&checks, ID);
    let (sheet, md) = data_sheet(p, &c, (contact_ratio, &mesh), &pins, &own);
    let part = super::sheet_part(
        &mut files,
        (ID, "internal-gear"),
        path,
        sheet.clone(),
        md,
        solid_files,
    );
    Ok(GearBuild {
        files,
        parts: vec![part],
        checks,
        sheet,
    })
}
