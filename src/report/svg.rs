//! SVG line charts (plotters' SVG backend, no system fonts: text is sized by
//! plotters' built-in estimate, so output is identical on every machine).

use plotters::prelude::*;

/// One named curve.
pub struct Series {
    /// Legend text.
    pub name: String,
    /// Points (x, y).
    pub points: Vec<(f64, f64)>,
}

/// A chart to draw.
pub struct Chart<'a> {
    /// Title.
    pub title: &'a str,
    /// x-axis label.
    pub x_label: &'a str,
    /// y-axis label.
    pub y_label: &'a str,
    /// Curves.
    pub series: Vec<Series>,
    /// Equal scale on both axes (for curves in a plane).
    pub equal_aspect: bool,
    /// Clip the y range to this interval, if given.
    pub y_clip: Option<(f64, f64)>,
}

const COLOURS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(148, 103, 189),
    RGBColor(255, 127, 14),
    RGBColor(23, 190, 207),
];

/// Values closer than this to each other plot as one level (the axis
/// does not zoom into rounding noise), in the axis' unit.
const FLAT_SPAN: f64 = 1e-9;

/// An axis range around `values` with 5 % margins; a flat set of values
/// (spread below [`FLAT_SPAN`]) gets +-5 % of its level, at least +-1.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values
        .filter(|v| v.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi - lo < FLAT_SPAN {
        let level = if hi.abs() < FLAT_SPAN { 0.0 } else { hi };
        let pad = (level.abs() * 0.05).max(1.0);
        return (level - pad, level + pad);
    }
    let pad = (hi - lo) * 0.05;
    (lo - pad, hi + pad)
}

/// Render a chart to SVG text.
pub fn render(chart: &Chart<'_>) -> String {
    let clip = |y: f64| chart.y_clip.map_or(y, |(lo, hi)| y.clamp(lo, hi));
    let (mut x0, mut x1) = range(
        chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| p.0)),
    );
    let (mut y0, mut y1) = range(
        chart
            .series
            .iter()
            .flat_map(|s| s.points.iter().map(|p| clip(p.1))),
    );
    let (mut width, mut height) = (800u32, 520u32);
    if chart.equal_aspect {
        let span = (x1 - x0).max(y1 - y0);
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        (x0, x1, y0, y1) = (
            cx - span / 2.0,
            cx + span / 2.0,
            cy - span / 2.0,
            cy + span / 2.0,
        );
        (width, height) = (700, 700);
    }
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (width, height)).into_drawing_area();
        let drawn = (|| -> Result<(), Box<dyn std::error::Error + '_>> {
            root.fill(&WHITE)?;
            let mut c = ChartBuilder::on(&root)
                .caption(chart.title, ("sans-serif", 20))
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(x0..x1, y0..y1)?;
            c.configure_mesh()
                .x_desc(chart.x_label)
                .y_desc(chart.y_label)
                .light_line_style(RGBColor(235, 235, 235))
                .draw()?;
            for (i, s) in chart.series.iter().enumerate() {
                let colour = COLOURS[i % COLOURS.len()];
                c.draw_series(LineSeries::new(
                    s.points
                        .iter()
                        .filter(|p| p.1.is_finite())
                        .map(|p| (p.0, clip(p.1))),
                    colour.stroke_width(2),
                ))?
                .label(s.name.clone())
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], colour.stroke_width(2))
                });
            }
            c.configure_series_labels()
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()?;
            root.present()?;
            Ok(())
        })();
        // Drawing into a String cannot fail for I/O reasons; an error here
        // is a plotting bug, reported in the SVG itself rather than hidden.
        if let Err(e) = drawn {
            drop(root);
            return format!("<svg xmlns=\"http://www.w3.org/2000/svg\"><text x=\"10\" y=\"20\">plot failed: {e}</text></svg>\n");
        }
    }
    out
}
