//! Clearance plots, one SVG per pair: the clearance over the pose
//! rectangle (a heat map of the search's final cells for pairs that
//! steering moves, a curve over the travel otherwise) beside the front
//! view (y-z, ISO) of both groups at the worst pose with the closest
//! points joined.

use crate::clearance::PairResult;
use crate::pipeline::analysis::clearance::ClearanceAnalysis;
use plotters::coord::Shift;
use plotters::prelude::*;

/// Colour of a clearance relative to the requirement: red at or below it,
/// through yellow, to green at `required + span` and above.
fn colour(clearance: f64, required: f64, span: f64) -> RGBColor {
    let t = ((clearance - required) / span).clamp(0.0, 1.0);
    if clearance < required {
        return RGBColor(180, 0, 0);
    }
    let (r, g) = if t < 0.5 {
        (255.0, 510.0 * t)
    } else {
        (255.0 * (2.0 - 2.0 * t), 255.0)
    };
    RGBColor(r as u8, g as u8, 60)
}

/// 2D convex hull (monotone chain) of points.
fn hull(mut pts: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    pts.dedup();
    if pts.len() < 3 {
        return pts;
    }
    let cross = |o: (f64, f64), a: (f64, f64), b: (f64, f64)| {
        (a.0 - o.0) * (b.1 - o.1) - (a.1 - o.1) * (b.0 - o.0)
    };
    let mut lower: Vec<(f64, f64)> = Vec::new();
    for &p in &pts {
        while lower.len() >= 2 && cross(lower[lower.len() - 2], lower[lower.len() - 1], p) <= 0.0 {
            lower.pop();
        }
        lower.push(p);
    }
    let mut upper: Vec<(f64, f64)> = Vec::new();
    for &p in pts.iter().rev() {
        while upper.len() >= 2 && cross(upper[upper.len() - 2], upper[upper.len() - 1], p) <= 0.0 {
            upper.pop();
        }
        upper.push(p);
    }
    lower.pop();
    upper.pop();
    lower.extend(upper);
    lower
}

/// A plot panel.
type Panel<'a> = DrawingArea<SVGBackend<'a>, Shift>;

/// The result of drawing.
type Drawn = Result<(), Box<dyn std::error::Error>>;

fn draw(p: &PairResult, ca: &ClearanceAnalysis, out: &mut String) -> Drawn {
    let root = SVGBackend::with_string(out, (1100, 480)).into_drawing_area();
    root.fill(&WHITE)?;
    let (left, right) = root.split_horizontally(620);
    let title = format!(
        "{}: min {:.2} mm at z {:.1} mm, steer {:.2} deg (required {:.1}, guaranteed {:.2})",
        p.spec.id,
        p.minimum,
        p.at[0],
        p.at[1].to_degrees(),
        p.spec.required,
        p.guaranteed
    );
    if p.steered {
        heat_map(&left, p, ca, &title)?;
    } else {
        travel_curve(&left, p, ca, &title)?;
    }
    worst_pose(&right, p)?;
    root.present()?;
    Ok(())
}

/// The final cells over travel x steer coloured by their clearance, the
/// worst pose crossed.
fn heat_map(panel: &Panel<'_>, p: &PairResult, ca: &ClearanceAnalysis, title: &str) -> Drawn {
    let span = (p
        .cells
        .iter()
        .map(|c| c.clearance)
        .fold(f64::NEG_INFINITY, f64::max)
        - p.spec.required)
        .max(1.0);
    let (z0, z1) = (ca.travel[0], ca.travel[1]);
    let (s0, s1) = (ca.steer[0].to_degrees(), ca.steer[1].to_degrees());
    let mut c = ChartBuilder::on(panel)
        .caption(title, ("sans-serif", 13))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(z0..z1, s0..s1)?;
    c.configure_mesh()
        .x_desc("wheel-centre z, mm")
        .y_desc("steer, deg (+ left)")
        .disable_mesh()
        .draw()?;
    c.draw_series(p.cells.iter().map(|cell| {
        Rectangle::new(
            [
                (cell.z[0], cell.steer[0].to_degrees()),
                (cell.z[1], cell.steer[1].to_degrees()),
            ],
            colour(cell.clearance, p.spec.required, span).filled(),
        )
    }))?;
    c.draw_series(std::iter::once(Cross::new(
        (p.at[0], p.at[1].to_degrees()),
        6,
        BLACK.stroke_width(2),
    )))?;
    Ok(())
}

/// Clearance at the cell centres and guaranteed within each cell over
/// travel, against the requirement.
fn travel_curve(panel: &Panel<'_>, p: &PairResult, ca: &ClearanceAnalysis, title: &str) -> Drawn {
    let (z0, z1) = (ca.travel[0], ca.travel[1]);
    let mut pts: Vec<(f64, f64, f64)> = p
        .cells
        .iter()
        .map(|c| (0.5 * (c.z[0] + c.z[1]), c.clearance, c.lower))
        .collect();
    pts.sort_by(|a, b| a.0.total_cmp(&b.0));
    let lo = pts.iter().map(|x| x.2).fold(p.spec.required, f64::min);
    let hi = pts.iter().map(|x| x.1).fold(p.spec.required, f64::max);
    let pad = 0.05 * (hi - lo).max(1.0);
    let mut c = ChartBuilder::on(panel)
        .caption(title, ("sans-serif", 13))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(z0..z1, (lo - pad)..(hi + pad))?;
    c.configure_mesh()
        .x_desc("wheel-centre z, mm")
        .y_desc("clearance, mm")
        .draw()?;
    c.draw_series(LineSeries::new(
        pts.iter().map(|x| (x.0, x.1)),
        BLUE.stroke_width(2),
    ))?
    .label("at cell centres")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
    c.draw_series(LineSeries::new(pts.iter().map(|x| (x.0, x.2)), RED))?
        .label("guaranteed within the cell")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    c.draw_series(LineSeries::new(
        [(z0, p.spec.required), (z1, p.spec.required)],
        BLACK,
    ))?
    .label("required")
    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
    c.configure_series_labels()
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()?;
    Ok(())
}

/// Both groups' hulls at the worst pose, front view (y horizontal, z up),
/// and the segment joining their closest points.
fn worst_pose(panel: &Panel<'_>, p: &PairResult) -> Drawn {
    let shapes: Vec<(usize, Vec<(f64, f64)>)> = p
        .worst_pose
        .iter()
        .map(|(side, pts)| (*side, hull(pts.iter().map(|q| (q[1], q[2])).collect())))
        .collect();
    let all = shapes.iter().flat_map(|s| s.1.iter());
    let (mut y0, mut y1, mut v0, mut v1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(y, z) in all {
        (y0, y1, v0, v1) = (y0.min(y), y1.max(y), v0.min(z), v1.max(z));
    }
    let span = (y1 - y0).max(v1 - v0) * 1.05 + 1.0;
    let (cy, cz) = (0.5 * (y0 + y1), 0.5 * (v0 + v1));
    let mut c = ChartBuilder::on(panel)
        .caption(
            "worst pose, front view from ahead (ISO y to the right, z up; mm)",
            ("sans-serif", 13),
        )
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(50)
        .build_cartesian_2d(
            (cy - span / 2.0)..(cy + span / 2.0),
            (cz - span / 2.0)..(cz + span / 2.0),
        )?;
    c.configure_mesh().disable_mesh().draw()?;
    for (side, poly) in &shapes {
        let colour = if *side == 0 {
            RGBColor(31, 119, 180)
        } else {
            RGBColor(214, 39, 40)
        };
        let mut ring = poly.clone();
        if let Some(&first) = poly.first() {
            ring.push(first);
        }
        c.draw_series(std::iter::once(PathElement::new(
            ring,
            colour.stroke_width(1),
        )))?;
    }
    if let Some((a, b)) = p.points {
        c.draw_series(std::iter::once(PathElement::new(
            vec![(a[1], a[2]), (b[1], b[2])],
            BLACK.stroke_width(2),
        )))?;
    }
    Ok(())
}

/// One SVG per pair: (file name, text).
pub fn plots(ca: &ClearanceAnalysis) -> Vec<(String, String)> {
    ca.pairs
        .iter()
        .map(|p| {
            let mut svg = String::new();
            let drawn = draw(p, ca, &mut svg);
            if let Err(e) = drawn {
                svg = format!("<svg xmlns=\"http://www.w3.org/2000/svg\"><text x=\"10\" y=\"20\">plot failed: {e}</text></svg>\n");
            }
            let name = p.spec.id.replace(['/', ':'], "_");
            (format!("clearance-{name}.svg"), svg)
        })
        .collect()
}
