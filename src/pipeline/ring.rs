//! The planetary ring: the internal gear a shaper cutter generates
//! (`gears::internal`), written as DXF (OUTLINE: the toothed contour, the
//! ring's hole, so `mesh-check` finds it; RIM: the outside), re-read, compared point by point with
//! the analytic involute, rolled against the re-read planet by
//! `mesh_check` (the same roller `mesh-check` uses on any tool's files), and
//! extruded to STEP/STL with a data sheet.

use super::mesh_check::{self, Limits, MeshCheck};
use super::planetary::{involute_deviation, round_gear_dxf, ExactTooth, FACE_WIDTH};
use crate::design::{Design, Step};
use crate::error::Result;
use crate::export::OutputSet;
use crate::gears::internal::{
    generate, largest_cutter_tip_radius, InternalError, InternalGear, InternalSpec,
};
use crate::gears::noncircular::verify::OffsetRoll;
use crate::gears::planetary::{cutting_rack, PlanetarySpec};
use crate::gears::transmission::ConstantRatio;
use crate::geometry::arcfit::BulgePolyline;
use crate::geometry::round_teeth::tooth_centre_angle;
use crate::pipeline::analysis::Check;
use crate::pipeline::Part;
use std::f64::consts::PI;

/// Teeth of the shaper cutter (an assumption; the thesis gives none).
pub const CUTTER_TEETH: usize = 24;
/// Tip rounding of the shaper cutter, in modules (0.38 would leave a
/// 24-tooth cutter's tip pointed), or [`CUTTER_TIP_SHARE`] of the largest
/// its tooth carries where that is smaller (high pressure angles).
pub const CUTTER_TIP_RADIUS: f64 = 0.25;
/// The cutter tip roundings tried, in modules, standard first.
const CUTTER_TIP_STEPS: [f64; 4] = [CUTTER_TIP_RADIUS, 0.2, 0.15, 0.1];
/// Share of the largest tip rounding a cutter tooth carries that is used
/// where [`CUTTER_TIP_RADIUS`] does not fit (as for the rack cutters).
const CUTTER_TIP_SHARE: f64 = 0.9;
/// Pin diameter for the measurement between pins, in modules (1.44 m, a
/// common choice for internal gears at 20 deg: the pins touch mid-flank).
pub const PIN_MODULES: f64 = 1.44;
/// Rim outside the root circle, in modules (an assumption).
pub const RIM_MODULES: f64 = 5.0;
/// Radial margin of the ring's tip over the radius whose contact meets the
/// planet's form circle, in modules.
const TIP_MARGIN: f64 = 0.01;
/// Arc-fit tolerance of the ring's contour, mm (4 nm: a profile-shifted
/// 65-tooth ring measured 1.2e-5 deg of transmission error at 10 nm,
/// 3 nm / 16 mm of planet radius; the 4 nm fit keeps it below 1e-5 deg).
pub const RING_TOLERANCE: f64 = 4e-6;
/// Poses of the planet-ring roll.
const STEPS: usize = 501;
/// Largest transmission error allowed, deg.
const MAX_TE_DEG: f64 = 1e-5;

/// The ring and its mesh with a planet, for the report.
#[derive(Debug, Clone, PartialEq)]
pub struct RingMesh {
    /// Pair id.
    pub id: String,
    /// Part ids: the ring (gear 1) and the planet (gear 2).
    pub gears: [String; 2],
    /// Centre distance, mm.
    pub center_distance: f64,
    /// omega2 / omega1 (positive: internal mesh).
    pub ratio: f64,
    /// Planet turn that meshes it with the ring as drawn, rad.
    pub phase: f64,
    /// The ring's geometry.
    pub ring: InternalGear,
    /// Largest normal deviation of the re-read ring flanks from the involute, mm.
    pub involute_deviation: f64,
    /// The roll of the re-read outlines.
    pub mesh: MeshCheck,
    /// The same at the housing's centre-distance limits.
    pub offset_rolls: Vec<OffsetRoll>,
    /// Tooth tip thickness of the ring, mm.
    pub tip_thickness: f64,
    /// Module, mm.
    pub module: f64,
    /// Ring tip diameter of the synthesis, and as cut (raised so the ring's
    /// tip meets the planet's involute only), mm.
    pub tip_diameters: (f64, f64),
    /// Contact ratio with the ring as cut.
    pub contact_ratio: f64,
}

fn rotated(poly: &BulgePolyline, angle: f64) -> BulgePolyline {
    let (s, c) = angle.sin_cos();
    BulgePolyline {
        points: poly
            .points
            .iter()
            .map(|p| [c * p[0] - s * p[1], s * p[0] + c * p[1]])
            .collect(),
        bulges: poly.bulges.clone(),
    }
}

/// The turn that brings a tooth of the drawn `planet` (of `zp` teeth) to
/// +x, rad, in [0, 2 pi / zp): from the tooth centre found on the outline,
/// rounded to the nearest half pitch when within 1e-6 rad of it (the
/// drawings put a tooth or a space on the x axis; the rounding only removes
/// the sampling's noise).
fn planet_phase(planet: &BulgePolyline, zp: usize) -> f64 {
    let half = PI / zp as f64;
    let phase = (-tooth_centre_angle(planet, zp)).rem_euclid(2.0 * half);
    let halves = (phase / half).round();
    if (phase - halves * half).abs() < 1e-6 {
        (halves as i64 % 2) as f64 * half
    } else {
        phase
    }
}

/// Roll `pinion` (drawn with a tooth or a space on +x, `zp` teeth) at
/// (a, 0) inside the re-read ring `ring` (`zr` teeth, a space on +x) over
/// two ring pitches, turned so that one of its teeth faces that space, and
/// add the roll's checks (crossings, contact on both sides, transmission
/// error, free play) named after `id`, the pinion called `mate`; returns the placed pinion, the law,
/// the roll's limits and the roll.
pub(crate) fn roll_in_ring(
    ring: &BulgePolyline,
    pinion: &BulgePolyline,
    (zr, zp): (usize, usize),
    a: f64,
    module: f64,
    (id, mate): (&str, &str),
    checks: &mut Vec<Check>,
) -> (BulgePolyline, ConstantRatio, Limits, MeshCheck) {
    // Roll: the ring as drawn at the origin (a space on +x), the planet at
    // (a, 0) turned so that one of its teeth, found on its drawn outline,
    // faces that space.
    let planet_placed = rotated(pinion, planet_phase(pinion, zp));
    let law = ConstantRatio(-(zr as f64) / zp as f64);
    let limits = Limits {
        theta_range: (-2.0 * PI / zr as f64, 2.0 * PI / zr as f64),
        steps: STEPS,
        max_free_play_deg: 1.0,
        max_error_deg: MAX_TE_DEG,
        module,
    };
    let mesh = mesh_check::check(ring, &planet_placed, a, &law, &limits);
    for (what, value, limit, pass) in [
        (
            "outline crossings at the law's position",
            mesh.crossings as f64,
            0.0,
            mesh.crossings == 0,
        ),
        (
            "pose sides without a contact",
            mesh.sides_without_contact as f64,
            0.0,
            mesh.sides_without_contact == 0,
        ),
        (
            "transmission error (free-play centre against the ratio)",
            mesh.max_error_deg,
            MAX_TE_DEG,
            mesh.max_error_deg <= MAX_TE_DEG,
        ),
        (
            "smallest free play",
            mesh.free_play_deg.0,
            0.0,
            mesh.free_play_deg.0 > 0.0,
        ),
    ] {
        let mut c = Check::at_most(
            format!("ring-mesh-{}-{id}", what.split(' ').next().unwrap_or("mesh")),
            format!("{mate} in ring rolled over two ring pitches ({STEPS} poses, re-read outlines): {what}"),
            value,
            limit,
            if what.contains("error") || what.contains("play") { "deg" } else { "" },
        );
        c.relation = if what == "smallest free play" {
            ">"
        } else {
            "<="
        };
        c.pass = pass;
        checks.push(c);
    }
    (planet_placed, law, limits, mesh)
}

/// Build the ring of `teeth` = [ring, planet] of the stage `stage`
/// (profile shifts `shifts`, tip diameter `tip_diameter`) meshing with the
/// re-read `planet` outline at centre distance `a`.
#[allow(clippy::too_many_arguments)]
pub fn build(
    design: &Design,
    stage: &PlanetarySpec,
    teeth: [usize; 2],
    shifts: [f64; 2],
    tip_diameter: f64,
    a: f64,
    planet: &BulgePolyline,
    solids: super::Solids,
    files: &mut OutputSet,
    parts: &mut Vec<Part>,
    checks: &mut Vec<Check>,
) -> Result<RingMesh> {
    let (zr, zp) = (teeth[0], teeth[1]);
    let (module, pressure_angle) = (stage.module, stage.pressure_angle);
    let r = 0.5 * module * zr as f64;
    let alpha = pressure_angle;
    let rb = r * alpha.cos();
    let (rp, rbp) = (
        0.5 * module * zp as f64,
        0.5 * module * zp as f64 * alpha.cos(),
    );
    // The planet's involute starts at its form circle (where the rack's
    // straight flank stops generating). The ring's tip must
    // meet the planet on or above it, else it works on the planet's fillet
    // (the free play shrinks there): its contact on the line of action
    // lies a sin(alpha) beyond the planet's.
    let form_depth = (cutting_rack(alpha).straight_flank_depth() - shifts[1]) * module;
    let planet_form = (rbp * rbp + (rp * alpha.sin() - form_depth / alpha.sin()).powi(2)).sqrt();
    let tip_needed = (rb * rb
        + ((planet_form * planet_form - rbp * rbp).sqrt() + a * alpha.sin()).powi(2))
    .sqrt();
    let nominal_tip = 0.5 * tip_diameter;
    let ring_tip = nominal_tip.max(tip_needed + TIP_MARGIN * module);
    let space_width = PI * module / 2.0 + stage.normal_backlash / (2.0 * pressure_angle.cos());
    let spec = InternalSpec {
        teeth: zr,
        module,
        pressure_angle,
        addendum: (r - ring_tip) / module,
        dedendum: 1.25,
        tip_radius: CUTTER_TIP_RADIUS,
        cutter_teeth: CUTTER_TEETH,
        space_width,
        shift: shifts[0],
        tolerance: RING_TOLERANCE,
    };
    // The planet's tip must meet the ring on its involute: the ring radius
    // where the planet's tip circle crosses the line of action.
    let planet_tip = planet
        .points
        .iter()
        .map(|p| p[0].hypot(p[1]))
        .fold(0.0, f64::max);
    let active = {
        let along = (planet_tip * planet_tip - rbp * rbp).sqrt() + a * alpha.sin();
        (rb * rb + along * along).sqrt()
    };
    // A shaper with fewer teeth than the planet ends the ring's involute
    // lower (the more so with a negative ring shift), and at high pressure
    // angles a small cutter's tooth is pointed: take the smallest cutter
    // from CUTTER_TEETH up, in steps of 2, that cuts the ring with its form
    // circle beyond `active`; where none does with the standard tip
    // rounding, the same with smaller roundings (CUTTER_TIP_STEPS); else
    // the largest tried (the form-circle check then fails and says so).
    let largest = (zr.saturating_sub(12)).max(CUTTER_TEETH);
    let cutter_spec = |cutter_teeth: usize, tip_cap: f64| {
        let sharp = InternalSpec {
            cutter_teeth,
            ..spec
        };
        let tip_radius = tip_cap.min(CUTTER_TIP_SHARE * largest_cutter_tip_radius(&sharp));
        InternalSpec {
            tip_radius,
            ..sharp
        }
    };
    // The ring cut, or the closest miss: the reachable ring with the
    // highest form circle, else the first refusal.
    let mut best: Option<(
        std::result::Result<InternalGear, InternalError>,
        InternalSpec,
    )> = None;
    'search: for tip_cap in CUTTER_TIP_STEPS {
        for cutter_teeth in (CUTTER_TEETH..=largest).step_by(2) {
            let cutter = cutter_spec(cutter_teeth, tip_cap);
            let cut = generate(&cutter);
            let form = cut.as_ref().map_or(f64::NEG_INFINITY, |g| g.form_radius);
            let better = match &best {
                None => true,
                Some((Ok(g), _)) => form > g.form_radius,
                Some((Err(_), _)) => cut.is_ok(),
            };
            if better {
                best = Some((cut, cutter));
            }
            if form >= active {
                break 'search;
            }
        }
    }
    let Some((cut, cutter)) = best else {
        unreachable!("CUTTER_TIP_STEPS and the cutter teeth are not empty")
    };
    let (cutter_teeth, cutter_tip_radius) = (cutter.cutter_teeth, cutter.tip_radius);
    let ring = cut.map_err(|e| {
        design.error_at(
            &[Step::Key("gears"), Step::Key("planetary")],
            format!("ring of {zr} teeth, shaper of {cutter_teeth} teeth: {e}"),
            "a ring a shaper cutter can generate",
        )
    })?;
    let id = "planetary-ring";
    let path = format!("dxf/{id}.dxf");
    // The ring's space on its pitch circle (the cutter's tooth, shifted).
    let ring_space = ring.space_width;
    let rim = BulgePolyline::circle([0.0, 0.0], ring.root_radius + RIM_MODULES * module);
    let (bytes, teeth_read) = round_gear_dxf(&path, &ring.toothed, ("RIM", &rim), r, 0.1 * a)?;
    let exact = ExactTooth {
        z: zr,
        first: 0.0,
        thickness: ring_space,
        r,
        rb: ring.base_radius,
    };
    let zone = (
        ring.tip_radius + 0.05 * module,
        ring.form_radius - 0.05 * module,
    );
    let deviation = involute_deviation(&teeth_read, &exact, zone);
    checks.push(Check::at_most(
        format!("involute-{id}"),
        format!("{path}: re-read flanks of the tooth spaces against the analytic involute (base radius {:.4} mm), from the tip to the form circle ({:.4} mm)", ring.base_radius, ring.form_radius),
        deviation,
        0.5e-3,
        "mm",
    ));
    // The planet's tip must work on the involute only: its tip circle
    // reaches ring radius a + r_tip at most along the line of action.
    checks.push(Check::at_most(
        format!("form-circle-{id}"),
        format!("{id}: ring radius where the planet's tip meets it ({active:.4} mm) inside the ring's form circle"),
        active,
        ring.form_radius,
        "mm",
    ));
    // Contact ratio as cut: the path of contact from the ring's tip to the
    // planet's tip along the line of action, over the base pitch.
    let u_ring_tip = (ring.tip_radius.powi(2) - rb * rb).sqrt();
    let u_planet_tip = (planet_tip * planet_tip - rbp * rbp).sqrt() + a * alpha.sin();
    let contact_ratio = (u_planet_tip - u_ring_tip) / (PI * module * alpha.cos());
    let on_planet = ((u_ring_tip - a * alpha.sin()).powi(2) + rbp * rbp).sqrt();
    checks.push(Check::at_least(
        format!("planet-form-{id}"),
        format!("{id}: planet radius where the ring's tip meets it, at or above the planet's form circle ({planet_form:.4} mm)"),
        on_planet,
        planet_form,
        "mm",
    ));
    let (planet_placed, law, limits, mesh) = roll_in_ring(
        &teeth_read,
        planet,
        (zr, zp),
        a,
        module,
        (id, "planet"),
        checks,
    );
    let phase = planet_phase(planet, zp);
    let offsets = design
        .clearance
        .as_ref()
        .map_or([0.0, 0.0], |c| c.center_distance_tolerance);
    let offset_rolls = offsets
        .iter()
        .filter(|e| **e != 0.0)
        .map(|&e| {
            let m = mesh_check::check(
                &teeth_read,
                &planet_placed,
                a + e,
                &law,
                &Limits {
                    steps: 401,
                    ..limits
                },
            );
            OffsetRoll {
                offset_mm: e,
                free_play_min_deg: m.free_play_deg.0,
                crossings: m.crossings,
            }
        })
        .collect();
    let solid_files = solids.extruded(
        id,
        &rim,
        &[&ring.toothed.reversed()],
        FACE_WIDTH,
        files,
        checks,
    )?;
    files.add(&path, bytes);
    let h_tip = crate::gears::involute::half_angle(
        ring_space,
        r,
        pressure_angle,
        ring.base_radius,
        ring.tip_radius,
    );
    let tip_thickness = ring.tip_radius * (2.0 * PI / zr as f64 - 2.0 * h_tip);
    // Inspection between two pins of 1.44 m (they must touch the involute).
    let pin = PIN_MODULES * module;
    let (pin_centre, between, pin_contact) =
        crate::gears::internal::between_pins(zr, module, alpha, ring_space, pin);
    checks.push(Check::at_least(
        format!("pin-contact-{id}"),
        format!("{id}: pins of {pin:.4} mm touch the flanks between the tip and form circles (smaller margin, mm; contact radius {pin_contact:.4} mm)"),
        (pin_contact - ring.tip_radius).min(ring.form_radius - pin_contact),
        0.0,
        "mm",
    ));
    let sheet = serde_json::json!({
        "id": id,
        "kind": "internal spur gear, shaper cut",
        "teeth": zr,
        "module_mm": module,
        "pressure_angle_deg": pressure_angle.to_degrees(),
        "pitch_diameter_mm": 2.0 * r,
        "base_diameter_mm": 2.0 * ring.base_radius,
        "tip_diameter_mm": 2.0 * ring.tip_radius,
        "tip_diameter_of_synthesis_mm": tip_diameter,
        "contact_ratio_with_planet": contact_ratio,
        "root_diameter_mm": 2.0 * ring.root_radius,
        "form_diameter_mm": 2.0 * ring.form_radius,
        "space_width_at_pitch_mm": ring_space,
        "profile_shift": shifts[0],
        "tooth_tip_thickness_mm": tip_thickness,
        "rim_diameter_mm": 2.0 * (ring.root_radius + RIM_MODULES * module),
        "face_width_mm": FACE_WIDTH,
        "inspection": {
            "pin_diameter_mm": pin,
            "between_pins_mm": between,
            "pin_centre_radius_mm": pin_centre,
            "pin_contact_diameter_mm": 2.0 * pin_contact,
        },
        "cutter": {"teeth": cutter_teeth, "tip_radius_mm": cutter_tip_radius * module, "addendum_mm": 1.25 * module},
        "drawn": "tooth space centred on +x",
        "checks": checks.iter().filter(|c| c.id.ends_with(id)).collect::<Vec<_>>(),
    });
    let (sheet_json, sheet_md) = (
        format!("datasheets/{id}.json"),
        format!("datasheets/{id}.md"),
    );
    let mut md = format!(
        "# Data sheet: {id}\n\nInternal spur gear, {zr} teeth, m = {module} mm.\n\n| figure | value |\n|---|---:|\n"
    );
    md.push_str(&crate::pipeline::datasheet::figure_rows(
        &sheet,
        &crate::pipeline::datasheet::INTERNAL_GEAR_FIGURES,
    ));
    md.push_str(&format!(
        "| between two pins of {pin:.4} mm | {between:.4} |\n"
    ));
    md.push_str(&format!("\nCut by a shaper of {cutter_teeth} teeth, tip rounding {:.4} mm.\n\n| check | value | limit | result |\n|---|---:|---:|---|\n", cutter_tip_radius * module));
    for c in checks.iter().filter(|c| c.id.ends_with(id)) {
        md.push_str(&format!(
            "| {} | {:.3e} | {} {:.3e} | {} |\n",
            c.id,
            c.value,
            c.relation,
            c.limit,
            if c.pass { "pass" } else { "FAIL" }
        ));
    }
    files.add(
        &sheet_json,
        crate::export::json::to_text(&sheet).into_bytes(),
    );
    files.add(&sheet_md, md.into_bytes());
    parts.push(Part {
        id: id.into(),
        kind: "internal-gear",
        files: crate::pipeline::gear_files(path, (sheet_json, sheet_md), solid_files),
        properties: sheet,
    });
    let tip_as_cut = 2.0 * ring.tip_radius;
    Ok(RingMesh {
        id: "ring-planet".into(),
        gears: [id.into(), "planetary-planet".into()],
        center_distance: a,
        ratio: zr as f64 / zp as f64,
        phase,
        ring,
        involute_deviation: deviation,
        mesh,
        offset_rolls,
        tip_thickness,
        module,
        tip_diameters: (tip_diameter, tip_as_cut),
        contact_ratio,
    })
}
