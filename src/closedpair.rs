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
use crate::gears::noncircular::{ExpressionLaw, Transmission};
use crate::geometry::arcfit::BulgePolyline;
use crate::math::expr::Expr;
use crate::meshcheck::outline_of;

/// A generated, written and verified closed pair.
pub struct ClosedPairBuild {
    /// The pair.
    pub pair: ClosedPair,
    /// Rolling verification of the re-read outlines.
    pub verification: Verification,
    /// Largest distance between a written outline and the generated one, mm.
    pub dxf_deviation: f64,
    /// Checks of the written STEP and STL files.
    pub file_checks: Vec<crate::analysis::Check>,
    /// Files: drive.dxf, driven.dxf, pair.dxf, step/, stl/, report.json.
    pub files: OutputSet,
}

fn moved(poly: &BulgePolyline, dx: f64) -> BulgePolyline {
    BulgePolyline {
        points: poly.points.iter().map(|p| [p[0] + dx, p[1]]).collect(),
        bulges: poly.bulges.clone(),
    }
}

/// Build a closed pair for the law text (radians, variable theta/phi).
pub fn build(law_text: &str, teeth: usize, p: &Noncircular) -> Result<ClosedPairBuild> {
    let expr = Expr::parse(law_text).map_err(|m| {
        Error::input(
            "--law",
            (0, 0),
            "--law",
            format!("{law_text:?}: {m}"),
            "an expression in theta (radians)",
        )
    })?;
    if !(6..=1000).contains(&teeth) {
        return Err(Error::input(
            "--teeth",
            (0, 0),
            "--teeth",
            teeth.to_string(),
            "a whole number in [6, 1000]",
        ));
    }
    let law = ExpressionLaw(expr);
    let pair = closed_pair(&law, p, teeth).map_err(|e| {
        Error::input(
            "--law",
            (0, 0),
            "--law",
            format!("{law_text:?}: {e}"),
            "a law that gives two convex closed gears with these teeth",
        )
    })?;
    let a = pair.center_distance;
    let mut files = OutputSet::default();
    let mut assembly = DxfDocument::new();
    let mut reread = Vec::new();
    let mut dxf_deviation: f64 = 0.0;
    let mut file_checks = Vec::new();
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
            &mut file_checks,
        )?;
    }
    files.add("pair.dxf", assembly.to_bytes()?);
    let settings = VerifySettings::for_pair(p, a, (0.0, 2.0 * std::f64::consts::PI), 0.1);
    let real = (reread.remove(0), reread.remove(0));
    let verification = verify(
        &real,
        &Contour::pair(&pair.exact_forward.0, &pair.exact_forward.1),
        &Contour::pair(&pair.exact_back.0, &pair.exact_back.1),
        &law as &dyn Transmission,
        &settings,
    );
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
        "file_checks": file_checks,
    });
    files.add("report.json", crate::report::to_text(&report).into_bytes());
    Ok(ClosedPairBuild {
        pair,
        verification,
        dxf_deviation,
        file_checks,
        files,
    })
}
