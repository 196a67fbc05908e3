//! `closed-pair`: a closed non-circular pair from a transmission law with
//! a whole number of teeth and the centre distance solved; DXF, STEP and
//! STL written and re-read, the outlines rolled over a full turn.

use crate::build::max_deviation;
use crate::design::Noncircular;
use crate::error::{Error, Result};
use crate::export::dxf::DxfDocument;
use crate::export::OutputSet;
use crate::gears::noncircular::mesh::Contour;
use crate::gears::noncircular::pair::{closed_pair, ClosedPair};
use crate::gears::noncircular::verify::{verify, Verification, VerifySettings};
use crate::gears::noncircular::{ExpressionLaw, PeriodicTableLaw, Transmission};
use crate::geometry::arcfit::BulgePolyline;
use crate::math::expr::Expr;
use crate::math::spline::CubicSpline;
use crate::meshcheck::outline_of;

/// A generated, written and verified closed pair.
pub struct ClosedPairBuild {
    /// The pair.
    pub pair: ClosedPair,
    /// Rolling verification of the re-read outlines.
    pub verification: Verification,
    /// Largest distance between a written outline and the generated one, mm.
    pub dxf_deviation: f64,
    /// Checks of the written STEP and STL files and of the rolled
    /// outlines' clearance against the backlash.
    pub checks: Vec<crate::analysis::Check>,
    /// Files: drive.dxf, driven.dxf, pair.dxf, step/, stl/, report.json.
    pub files: OutputSet,
}

fn moved(poly: &BulgePolyline, dx: f64) -> BulgePolyline {
    BulgePolyline {
        points: poly.points.iter().map(|p| [p[0] + dx, p[1]]).collect(),
        bulges: poly.bulges.clone(),
    }
}

/// Where a closed pair's law comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum ClosedLaw {
    /// An expression psi(theta), radians, variable theta or phi.
    Expression(String),
    /// A table file of "theta_deg, psi_deg" lines covering exactly one turn
    /// (the last line one turn after the first, psi one turn on too).
    Table(std::path::PathBuf),
}

impl ClosedLaw {
    /// The law, checked.
    fn law(&self) -> Result<Box<dyn Transmission>> {
        match self {
            ClosedLaw::Expression(text) => {
                let expr = Expr::parse(text).map_err(|m| {
                    Error::input(
                        "--law",
                        (0, 0),
                        "--law",
                        format!("{text:?}: {m}"),
                        "an expression in theta (radians)",
                    )
                })?;
                Ok(Box::new(ExpressionLaw(expr)))
            }
            ClosedLaw::Table(path) => Ok(Box::new(periodic_table(path)?)),
        }
    }

    /// How the report names the law.
    fn describe(&self) -> String {
        match self {
            ClosedLaw::Expression(text) => text.clone(),
            ClosedLaw::Table(path) => format!("table {}", path.display()),
        }
    }

    fn field(&self) -> &'static str {
        match self {
            ClosedLaw::Expression(_) => "--law",
            ClosedLaw::Table(_) => "--law-table",
        }
    }
}

/// A table over one turn as a periodic law: psi - theta through the points
/// but the last (which must be the first one turn on), by a periodic spline.
pub fn periodic_table(path: &std::path::Path) -> Result<PeriodicTableLaw> {
    use std::f64::consts::TAU;
    let points = crate::meshcheck::table_points(path)?;
    let file = path.display().to_string();
    let (first, last) = (points[0], points[points.len() - 1]);
    let turn = |d: f64| (d - TAU).abs() < 1e-9_f64.to_radians();
    if !turn(last.0 - first.0) || !turn(last.1 - first.1) {
        return Err(Error::input(
            &file,
            (0, 0),
            "law table",
            format!(
                "theta {:.6}..{:.6} deg, psi {:.6}..{:.6} deg",
                first.0.to_degrees(),
                last.0.to_degrees(),
                first.1.to_degrees(),
                last.1.to_degrees()
            ),
            "one turn: the last line 360 deg after the first in both theta and psi",
        ));
    }
    if points.len() < 5 {
        return Err(Error::input(
            &file,
            (0, 0),
            "law table",
            format!("{} points", points.len()),
            "at least 4 points in the turn plus the closing one",
        ));
    }
    let residual: Vec<(f64, f64)> = points[..points.len() - 1]
        .iter()
        .map(|(t, p)| (*t, p - t))
        .collect();
    Ok(PeriodicTableLaw(CubicSpline::periodic(&residual, TAU)))
}

/// Build a closed pair from its law.
pub fn build(source: &ClosedLaw, teeth: usize, p: &Noncircular) -> Result<ClosedPairBuild> {
    let law = source.law()?;
    if !(6..=1000).contains(&teeth) {
        return Err(Error::input(
            "--teeth",
            (0, 0),
            "--teeth",
            teeth.to_string(),
            "a whole number in [6, 1000]",
        ));
    }
    let law_text = source.describe();
    let pair = closed_pair(law.as_ref(), p, teeth).map_err(|e| {
        Error::input(
            source.field(),
            (0, 0),
            source.field(),
            format!("{law_text:?}: {e}"),
            "a law that gives two convex closed gears with these teeth",
        )
    })?;
    let a = pair.center_distance;
    let mut files = OutputSet::default();
    let mut assembly = DxfDocument::new();
    let mut reread = Vec::new();
    let mut dxf_deviation: f64 = 0.0;
    let mut checks = Vec::new();
    for (name, gear, dx) in [("drive", &pair.drive, 0.0), ("driven", &pair.driven, a)] {
        let mut doc = DxfDocument::new();
        doc.polyline("OUTLINE", &gear.outline, true);
        doc.polyline("BORE", &gear.bore, true);
        doc.centre_mark("CENTER", [0.0, 0.0], 0.1 * a);
        assembly.polyline("OUTLINE", &moved(&gear.outline, dx), true);
        assembly.polyline("BORE", &moved(&gear.bore, dx), true);
        assembly.centre_mark("CENTER", [dx, 0.0], 0.1 * a);
        let bytes = doc.to_bytes()?;
        let path = format!("{name}.dxf");
        let outline = outline_of(&bytes, &path)?;
        // The written outline against the generated one, vertex by vertex.
        let exact = |t: f64| {
            let n = gear.outline.points.len();
            let i = (t.floor() as usize).min(n - 1);
            crate::geometry::arcfit::point_on_segment(
                gear.outline.points[i],
                gear.outline.points[(i + 1) % n],
                gear.outline.bulges[i],
                t - i as f64,
            )
        };
        let open = BulgePolyline {
            points: outline
                .points
                .iter()
                .copied()
                .chain(outline.points.first().copied())
                .collect(),
            bulges: outline.bulges.iter().copied().chain([0.0]).collect(),
        };
        dxf_deviation = dxf_deviation.max(max_deviation(
            &open,
            &exact,
            0.0,
            gear.outline.points.len() as f64,
        ));
        reread.push(Contour::new(&outline));
        files.add(path, bytes);
        crate::build::solids::extruded_part(
            name,
            &gear.outline,
            &[&gear.bore],
            p.face_width,
            None,
            &mut files,
            &mut checks,
        )?;
    }
    files.add("pair.dxf", assembly.to_bytes()?);
    let settings = VerifySettings::for_pair(p, a, (0.0, 2.0 * std::f64::consts::PI), 0.1);
    let real = (reread.remove(0), reread.remove(0));
    let verification = verify(
        &real,
        &Contour::pair(&pair.exact_forward.0, &pair.exact_forward.1),
        &Contour::pair(&pair.exact_back.0, &pair.exact_back.1),
        law.as_ref(),
        &settings,
    );
    checks.push(crate::build::clearance_check(
        "mesh-clearance",
        "closed pair",
        &verification,
        p.normal_backlash,
        p.outline_tolerance,
    ));
    let report = serde_json::json!({
        "tool": "ackerforge",
        "version": env!("CARGO_PKG_VERSION"),
        "law": law_text,
        "teeth": teeth,
        "module_mm": p.module,
        "center_distance_mm": a,
        "normal_backlash_mm": p.normal_backlash,
        "outline_tolerance_mm": p.outline_tolerance,
        "dxf_max_deviation_mm": dxf_deviation,
        "drive_teeth": pair.drive.teeth,
        "driven_teeth": pair.driven.teeth,
        "mesh": verification,
        "checks": checks,
    });
    files.add("report.json", crate::report::to_text(&report).into_bytes());
    Ok(ClosedPairBuild {
        pair,
        verification,
        dxf_deviation,
        checks,
        files,
    })
}
