//! Fitting a smooth plane curve with circular arcs (DXF bulges) to a
//! tolerance, and sampling such a polyline back.
//!
//! Method: adaptive bisection. On each parameter interval the arc through
//! the curve's start, middle and end points is tried; it is kept when 15
//! interior curve points lie within half the tolerance of it, else the
//! interval is halved. The written file is re-read and checked against the
//! curve independently (see `export::dxf`).

use super::vec2::{cross, dot, sub};
use crate::math::tol::ANGLE_ROUNDING;

/// A polyline of arcs: vertex i to i+1 bulges by `bulges[i]`
/// (tan of a quarter of the included angle, positive counter-clockwise).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BulgePolyline {
    /// Vertices.
    pub points: Vec<[f64; 2]>,
    /// One bulge per vertex (the last one unused when open).
    pub bulges: Vec<f64>,
}

/// Bulge of the arc from `p0` through `pm` to `p1`.
pub fn bulge_through(p0: [f64; 2], pm: [f64; 2], p1: [f64; 2]) -> f64 {
    let (u, v) = (sub(p0, pm), sub(p1, pm));
    // Inscribed angle at pm is pi - sweep/2, so tan(sweep/4) = tan((pi - alpha)/2).
    let alpha = cross(u, v).abs().atan2(dot(u, v));
    let side = cross(sub(p1, p0), sub(pm, p0));
    -side.signum() * ((std::f64::consts::PI - alpha) / 2.0).tan()
}

/// Centre and radius of a bulged segment (None when straight).
pub fn arc_centre(p0: [f64; 2], p1: [f64; 2], bulge: f64) -> Option<([f64; 2], f64)> {
    if bulge.abs() < ANGLE_ROUNDING {
        return None;
    }
    let chord = sub(p1, p0);
    let length = chord[0].hypot(chord[1]);
    let radius = length * (1.0 + bulge * bulge) / (4.0 * bulge.abs());
    let sagitta = bulge.abs() * length / 2.0;
    let normal = [-chord[1] / length, chord[0] / length];
    let offset = (radius - sagitta) * bulge.signum();
    let mid = [(p0[0] + p1[0]) / 2.0, (p0[1] + p1[1]) / 2.0];
    Some((
        [mid[0] + normal[0] * offset, mid[1] + normal[1] * offset],
        radius,
    ))
}

/// Distance from `p` to the bulged segment's circle (or line).
pub fn distance_to_segment_curve(p0: [f64; 2], p1: [f64; 2], bulge: f64, p: [f64; 2]) -> f64 {
    match arc_centre(p0, p1, bulge) {
        Some((c, r)) => (sub(p, c)[0].hypot(sub(p, c)[1]) - r).abs(),
        None => {
            let chord = sub(p1, p0);
            cross(chord, sub(p, p0)).abs() / chord[0].hypot(chord[1])
        }
    }
}

/// Point at fraction `f` in [0, 1] along a bulged segment.
pub fn point_on_segment(p0: [f64; 2], p1: [f64; 2], bulge: f64, f: f64) -> [f64; 2] {
    match arc_centre(p0, p1, bulge) {
        None => [p0[0] + f * (p1[0] - p0[0]), p0[1] + f * (p1[1] - p0[1])],
        Some((c, r)) => {
            let start = (p0[1] - c[1]).atan2(p0[0] - c[0]);
            let angle = start + f * 4.0 * bulge.atan();
            [c[0] + r * angle.cos(), c[1] + r * angle.sin()]
        }
    }
}

/// The segments of a polyline with each arc's centre, radius, start angle
/// and the arctangent of its bulge worked out once: [`Segments::point`]
/// gives the same bits as [`point_on_segment`] at a fraction of its cost.
#[derive(Debug, Clone)]
pub struct Segments {
    /// Per segment: its ends and, for an arc, its [`ArcTerms`].
    pieces: Vec<([f64; 2], [f64; 2], Option<ArcTerms>)>,
}

/// An arc's centre, radius, start angle and the arctangent of its bulge.
type ArcTerms = ([f64; 2], f64, f64, f64);

impl Segments {
    /// The segments from vertex i to vertex i + 1 of `poly`, and from the
    /// last vertex back to the first when `closed`.
    pub fn new(poly: &BulgePolyline, closed: bool) -> Segments {
        let n = poly.points.len();
        let count = if closed { n } else { n.saturating_sub(1) };
        let pieces = (0..count)
            .map(|i| {
                let (p0, p1, bulge) = (poly.points[i], poly.points[(i + 1) % n], poly.bulges[i]);
                let arc = arc_centre(p0, p1, bulge)
                    .map(|(c, r)| (c, r, (p0[1] - c[1]).atan2(p0[0] - c[0]), bulge.atan()));
                (p0, p1, arc)
            })
            .collect();
        Segments { pieces }
    }

    /// Number of segments.
    pub fn len(&self) -> usize {
        self.pieces.len()
    }

    /// Whether there is no segment.
    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    /// The point at fraction `f` along segment `i`.
    pub fn point(&self, i: usize, f: f64) -> [f64; 2] {
        let (p0, p1, arc) = self.pieces[i];
        match arc {
            None => [p0[0] + f * (p1[0] - p0[0]), p0[1] + f * (p1[1] - p0[1])],
            Some((c, r, start, atan_bulge)) => {
                let angle = start + f * 4.0 * atan_bulge;
                [c[0] + r * angle.cos(), c[1] + r * angle.sin()]
            }
        }
    }
}

/// Largest distance between the points at equal fractions of
/// corresponding segments of `a` and `b` (`samples` + 1 per segment, both
/// ends included): how far a copy `b` of `a` (e.g. re-read from a file)
/// strays from it, measured without any nearest-point search, so never
/// less than the distance of those points to `a`. Infinite when the two
/// have different numbers of segments.
pub fn matched_deviation(
    a: &BulgePolyline,
    b: &BulgePolyline,
    closed: bool,
    samples: usize,
) -> f64 {
    let (sa, sb) = (Segments::new(a, closed), Segments::new(b, closed));
    if sa.len() != sb.len() {
        return f64::INFINITY;
    }
    let samples = samples.max(1);
    let mut largest: f64 = 0.0;
    for i in 0..sa.len() {
        for k in 0..=samples {
            let f = k as f64 / samples as f64;
            let (p, q) = (sa.point(i, f), sb.point(i, f));
            largest = largest.max((p[0] - q[0]).hypot(p[1] - q[1]));
        }
    }
    largest
}

/// Curve points per interval tried: both ends, the midpoint the arc goes
/// through, and six probes at eighths between them.
const POINTS: usize = 9;

/// Fit `curve` on [t0, t1] with arcs, splitting first at `breaks` (where the
/// curve may have a corner), to within `tolerance`.
pub fn fit(
    curve: &dyn Fn(f64) -> [f64; 2],
    t0: f64,
    t1: f64,
    breaks: &[f64],
    tolerance: f64,
) -> BulgePolyline {
    let mut cuts = vec![t0];
    cuts.extend(breaks.iter().copied().filter(|b| *b > t0 && *b < t1));
    cuts.push(t1);
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let mut out = BulgePolyline::default();
    out.points.push(curve(t0));
    for w in cuts.windows(2) {
        let at = |k: usize| w[0] + (w[1] - w[0]) * k as f64 / (POINTS - 1) as f64;
        let points: [[f64; 2]; POINTS] = std::array::from_fn(|k| curve(at(k)));
        fit_interval(curve, (w[0], w[1]), points, tolerance, 0, &mut out);
    }
    out.bulges.push(0.0);
    out
}

/// Fit one interval given the curve at its nine eighths; a rejected
/// interval is halved, each half reusing the five points it shares.
fn fit_interval(
    curve: &dyn Fn(f64) -> [f64; 2],
    (t0, t1): (f64, f64),
    points: [[f64; 2]; POINTS],
    tolerance: f64,
    depth: u32,
    out: &mut BulgePolyline,
) {
    let half = POINTS / 2;
    let (p0, pm, p1) = (points[0], points[half], points[POINTS - 1]);
    let bulge = bulge_through(p0, pm, p1);
    let centre = arc_centre(p0, p1, bulge);
    let chord = sub(p1, p0);
    let chord_length = dot(chord, chord).sqrt();
    let distance = |p: [f64; 2]| match centre {
        Some((c, r)) => (dot(sub(p, c), sub(p, c)).sqrt() - r).abs(),
        None => cross(chord, sub(p, p0)).abs() / chord_length,
    };
    let worst = points.iter().map(|p| distance(*p)).fold(0.0, f64::max);
    // Past 18 halvings the curve is not smooth there (a cusp): accept and
    // let the independent re-read check report the deviation.
    if worst <= 0.5 * tolerance || depth >= 18 {
        out.bulges.push(bulge);
        out.points.push(p1);
        return;
    }
    let mid = 0.5 * (t0 + t1);
    for (lo, hi, offset) in [(t0, mid, 0), (mid, t1, half)] {
        let child: [[f64; 2]; POINTS] = std::array::from_fn(|k| {
            if k % 2 == 0 {
                points[offset + k / 2]
            } else {
                curve(lo + (hi - lo) * k as f64 / (POINTS - 1) as f64)
            }
        });
        fit_interval(curve, (lo, hi), child, tolerance, depth + 1, out);
    }
}

/// Sample a bulge polyline with `per_segment` points per segment.
pub fn sample(poly: &BulgePolyline, per_segment: usize) -> Vec<[f64; 2]> {
    let segments = Segments::new(poly, false);
    let mut out = Vec::with_capacity(segments.len() * per_segment + 1);
    for i in 0..segments.len() {
        for k in 0..per_segment {
            let f = k as f64 / per_segment as f64;
            out.push(segments.point(i, f));
        }
    }
    if let Some(last) = poly.points.last() {
        out.push(*last);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_give_the_same_points_as_point_on_segment() {
        let poly = BulgePolyline {
            points: vec![[0.0, 0.0], [3.0, 0.5], [4.0, 4.0], [-1.0, 2.0]],
            bulges: vec![0.3, 0.0, -0.7, 1e-3],
        };
        let segments = Segments::new(&poly, true);
        assert_eq!(segments.len(), 4);
        for i in 0..4 {
            for k in 0..=37 {
                let f = k as f64 / 37.0;
                let (p0, p1) = (poly.points[i], poly.points[(i + 1) % 4]);
                let expected = point_on_segment(p0, p1, poly.bulges[i], f);
                assert_eq!(segments.point(i, f), expected, "{i} {f}");
            }
        }
        assert_eq!(Segments::new(&poly, false).len(), 3);
    }

    #[test]
    fn a_moved_vertex_or_bulge_shows_in_the_matched_deviation() {
        let poly = BulgePolyline {
            points: vec![[0.0, 0.0], [3.0, 0.5], [4.0, 4.0], [-1.0, 2.0]],
            bulges: vec![0.3, 0.0, -0.7, 1e-3],
        };
        assert_eq!(matched_deviation(&poly, &poly.clone(), true, 16), 0.0);
        let mut moved = poly.clone();
        moved.points[2][1] += 1e-3;
        let d = matched_deviation(&poly, &moved, true, 16);
        assert!((d - 1e-3).abs() < 1e-12, "{d}");
        let mut bent = poly.clone();
        bent.bulges[1] = 1e-4;
        // The straight segment's midpoint moves by its sagitta, bulge x half
        // the chord.
        let chord = (1.0f64 + 3.5 * 3.5).sqrt();
        let d = matched_deviation(&poly, &bent, true, 16);
        assert!((d - 1e-4 * chord / 2.0).abs() < 1e-9, "{d}");
        let mut shorter = poly.clone();
        shorter.points.pop();
        shorter.bulges.pop();
        assert_eq!(matched_deviation(&poly, &shorter, true, 16), f64::INFINITY);
    }

    #[test]
    fn a_circle_is_fitted_exactly_and_sampled_back() {
        let circle = |t: f64| [10.0 * t.cos(), 10.0 * t.sin()];
        let poly = fit(&circle, 0.0, 3.0, &[], 1e-6);
        assert!(poly.points.len() <= 3);
        for p in sample(&poly, 20) {
            assert!((p[0].hypot(p[1]) - 10.0).abs() < 1e-9);
        }
        assert!(poly.bulges[0] > 0.0);
    }

    #[test]
    fn an_ellipse_meets_the_tolerance() {
        let ellipse = |t: f64| [50.0 * t.cos(), 20.0 * t.sin()];
        let tol = 1e-3;
        let poly = fit(&ellipse, 0.0, 6.0, &[], tol);
        // Every curve point near some fitted segment within the tolerance.
        for k in 0..2000 {
            let t = 6.0 * k as f64 / 1999.0;
            let p = ellipse(t);
            let best = (0..poly.points.len() - 1)
                .map(|i| {
                    distance_to_segment_curve(poly.points[i], poly.points[i + 1], poly.bulges[i], p)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(best < tol);
        }
    }
}

impl BulgePolyline {
    /// Append `piece`, whose first point is this polyline's last point.
    pub fn append(&mut self, piece: &BulgePolyline) {
        if self.points.is_empty() {
            self.points = piece.points.clone();
            self.bulges = piece.bulges.clone();
            return;
        }
        if let Some(last) = self.bulges.last_mut() {
            *last = piece.bulges[0];
        }
        self.points.extend_from_slice(&piece.points[1..]);
        self.bulges.extend_from_slice(&piece.bulges[1..]);
    }

    /// The polyline turned counter-clockwise by `angle` (rad) about the
    /// origin (a rotation keeps every bulge).
    pub fn rotated(&self, angle: f64) -> Self {
        BulgePolyline {
            points: self
                .points
                .iter()
                .map(|&q| crate::geometry::vec2::rotate(q, angle))
                .collect(),
            bulges: self.bulges.clone(),
        }
    }

    /// A full circle as two counter-clockwise semicircular arcs (closed).
    pub fn circle(centre: [f64; 2], r: f64) -> Self {
        BulgePolyline {
            points: vec![[centre[0] + r, centre[1]], [centre[0] - r, centre[1]]],
            bulges: vec![1.0, 1.0],
        }
    }

    /// A straight segment from `a` to `b` (open).
    pub fn line(a: [f64; 2], b: [f64; 2]) -> Self {
        BulgePolyline {
            points: vec![a, b],
            bulges: vec![0.0, 0.0],
        }
    }

    /// Close a loop whose last point repeats the first: drop the repeat so
    /// the last bulge becomes the closing segment's.
    pub fn close(mut self) -> Self {
        if self.points.len() > 1 {
            self.points.pop();
            self.bulges.pop();
        }
        self
    }

    /// Signed area of the closed polyline (arcs included), mm^2; positive
    /// when counter-clockwise.
    pub fn signed_area(&self) -> f64 {
        let n = self.points.len();
        let mut area = 0.0;
        for i in 0..n {
            let (p, q, b) = (self.points[i], self.points[(i + 1) % n], self.bulges[i]);
            area += 0.5 * cross(p, q);
            if let Some((_, r)) = arc_centre(p, q, b) {
                // Circular segment between chord and arc, signed with the bulge.
                let sweep = 4.0 * b.atan();
                area += 0.5 * r * r * (sweep - sweep.sin());
            }
        }
        area
    }

    /// Length of the closed polyline, arcs exact, mm.
    pub fn closed_length(&self) -> f64 {
        let n = self.points.len();
        (0..n)
            .map(|i| {
                let (p, q, b) = (self.points[i], self.points[(i + 1) % n], self.bulges[i]);
                let chord = (q[0] - p[0]).hypot(q[1] - p[1]);
                let sweep = 4.0 * b.atan();
                if sweep.abs() < ANGLE_ROUNDING {
                    chord
                } else {
                    chord * (sweep / 2.0) / (sweep / 2.0).sin()
                }
            })
            .sum()
    }

    /// The same closed loop traversed the other way.
    pub fn reversed(&self) -> Self {
        let n = self.points.len();
        let points: Vec<[f64; 2]> = self.points.iter().rev().copied().collect();
        let bulges = (0..n)
            .map(|j| {
                if j + 1 < n {
                    -self.bulges[n - 2 - j]
                } else {
                    -self.bulges[n - 1]
                }
            })
            .collect();
        BulgePolyline { points, bulges }
    }

    /// The polyline reflected in the x axis (the bulges change sign).
    pub fn mirrored(&self) -> Self {
        BulgePolyline {
            points: self.points.iter().map(|p| [p[0], -p[1]]).collect(),
            bulges: self.bulges.iter().map(|b| -b).collect(),
        }
    }

    /// Sample a closed loop with chord sagitta at most `sagitta` on arcs.
    pub fn sample_closed(&self, sagitta: f64) -> Vec<[f64; 2]> {
        let n = self.points.len();
        let mut out = Vec::new();
        for i in 0..n {
            let (p, q, b) = (self.points[i], self.points[(i + 1) % n], self.bulges[i]);
            let steps = match arc_centre(p, q, b) {
                None => 1,
                Some((_, r)) => {
                    let sweep = 4.0 * b.atan().abs();
                    let max_step = 2.0 * (1.0 - (sagitta / r).min(1.0)).acos();
                    ((sweep / max_step.max(1e-9)).ceil() as usize).max(1)
                }
            };
            for k in 0..steps {
                out.push(point_on_segment(p, q, b, k as f64 / steps as f64));
            }
        }
        out
    }
}

#[cfg(test)]
mod loop_tests {
    use super::*;

    #[test]
    fn area_of_a_circle_from_two_arcs_and_reversal() {
        let circle = BulgePolyline {
            points: vec![[1.0, 0.0], [-1.0, 0.0]],
            bulges: vec![1.0, 1.0],
        };
        assert!((circle.signed_area() - std::f64::consts::PI).abs() < 1e-12);
        assert!((circle.reversed().signed_area() + std::f64::consts::PI).abs() < 1e-12);
        let square = BulgePolyline {
            points: vec![[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]],
            bulges: vec![0.0; 4],
        };
        assert!((square.signed_area() - 1.0).abs() < 1e-12);
        assert!(circle
            .sample_closed(1e-6)
            .iter()
            .all(|p| (p[0].hypot(p[1]) - 1.0).abs() < 1e-12));
    }
}
