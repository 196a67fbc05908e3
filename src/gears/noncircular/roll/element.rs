//! The elements of a rolled contour (segments and arcs) and their exact
//! meeting points and distances.

use crate::geometry::arcfit::arc_centre;
use crate::geometry::intersect::{
    circle_circle, circle_line, point_segment2, segments_within, Capsule, Points,
};
use crate::geometry::vec2::{cross, dot, norm, sub, Point as P};
use crate::math::tol::{ANGLE_ROUNDING, LENGTH_ROUNDING};
use std::f64::consts::PI;

/// A segment or arc of a contour.
#[derive(Debug, Clone, Copy)]
pub(super) struct Element {
    pub(super) p0: P,
    pub(super) p1: P,
    /// (centre, radius, start angle, signed sweep) for arcs.
    pub(super) arc: Option<(P, f64, f64, f64)>,
    /// Bounding circle (centre, radius).
    pub(super) bound: (P, f64),
    /// For a line or an arc of at most half a turn, its sagitta: the
    /// element lies within this distance of its chord (a capsule, far
    /// tighter than the circle for the short, flat arcs of a flank).
    pub(super) sagitta: Option<f64>,
}

impl Element {
    pub(super) fn new(p0: P, p1: P, bulge: f64) -> Self {
        let arc = arc_centre(p0, p1, bulge)
            .map(|(c, r)| (c, r, (p0[1] - c[1]).atan2(p0[0] - c[0]), 4.0 * bulge.atan()));
        let mid = [(p0[0] + p1[0]) / 2.0, (p0[1] + p1[1]) / 2.0];
        let half_chord = norm(sub(p1, p0)) / 2.0;
        // The arc lies within its chord's half-length plus sagitta of the
        // chord midpoint.
        let bound = (mid, half_chord * (1.0 + bulge.abs()) + LENGTH_ROUNDING);
        let sagitta = (bulge.abs() <= 1.0).then(|| bulge.abs() * half_chord + LENGTH_ROUNDING);
        Element {
            p0,
            p1,
            arc,
            bound,
            sagitta,
        }
    }

    /// The element turned by `angle` (given with its sine and cosine) about
    /// the origin and moved by `shift`.
    pub(super) fn placed(&self, angle: f64, (s, c): (f64, f64), shift: P) -> Element {
        let place = |p: P| {
            [
                shift[0] + c * p[0] - s * p[1],
                shift[1] + s * p[0] + c * p[1],
            ]
        };
        Element {
            p0: place(self.p0),
            p1: place(self.p1),
            arc: self
                .arc
                .map(|(ac, r, a0, sweep)| (place(ac), r, a0 + angle, sweep)),
            bound: (place(self.bound.0), self.bound.1),
            sagitta: self.sagitta,
        }
    }

    /// A capsule around the element: its chord thickened by the sagitta,
    /// or by what reaches the bounding circle for a major arc.
    pub(super) fn capsule(&self) -> Capsule {
        Capsule {
            a: self.p0,
            b: self.p1,
            thick: self.sagitta.unwrap_or_else(|| {
                point_segment2(self.bound.0, self.p0, self.p1).sqrt() + self.bound.1
            }),
        }
    }

    /// Whether the two elements come within `margin` of each other
    /// (conservative: bounding circles, then capsules where both have one).
    #[inline]
    pub(super) fn near(&self, other: &Element, margin: f64) -> bool {
        let d = sub(self.bound.0, other.bound.0);
        let reach = self.bound.1 + other.bound.1 + margin;
        if dot(d, d) > reach * reach {
            return false;
        }
        match (self.sagitta, other.sagitta) {
            (Some(a), Some(b)) => {
                segments_within(self.p0, self.p1, other.p0, other.p1, a + b + margin)
            }
            _ => true,
        }
    }

    pub(super) fn on_arc_of(&self, x: P) -> bool {
        let Some((_, _, _, sweep)) = self.arc else {
            return false;
        };
        if sweep.abs() < PI - 1e-6 {
            // A minor arc is the part of its circle on the bulge side of
            // the chord.
            let chord = sub(self.p1, self.p0);
            return cross(chord, sub(x, self.p0)) * -sweep.signum()
                >= -LENGTH_ROUNDING * dot(chord, chord).sqrt();
        }
        Self::on_arc(self.arc, x)
    }

    pub(super) fn on_arc(arc: Option<(P, f64, f64, f64)>, x: P) -> bool {
        let Some((c, _, start, sweep)) = arc else {
            return false;
        };
        let a = (x[1] - c[1]).atan2(x[0] - c[0]);
        let rel = if sweep >= 0.0 {
            (a - start).rem_euclid(2.0 * PI)
        } else {
            (start - a).rem_euclid(2.0 * PI)
        };
        rel <= sweep.abs() + ANGLE_ROUNDING || rel >= 2.0 * PI - ANGLE_ROUNDING
    }

    /// Whether a point known to be on the element's circle or line lies
    /// within the element.
    pub(super) fn contains(&self, x: P) -> bool {
        match self.arc {
            Some(_) => self.on_arc_of(x),
            None => {
                let d = sub(self.p1, self.p0);
                let t = dot(sub(x, self.p0), d) / dot(d, d);
                (-ANGLE_ROUNDING..=1.0 + ANGLE_ROUNDING).contains(&t)
            }
        }
    }

    /// Intersections of the element with the circle (centre, radius).
    pub(super) fn meet_circle(&self, centre: P, radius: f64) -> Points {
        let points = match self.arc {
            Some((c, r, _, _)) => circle_circle(centre, radius, c, r),
            None => circle_line(centre, radius, self.p0, sub(self.p1, self.p0)),
        };
        points.filter(|x| self.contains(x))
    }

    /// Distance from x to the element.
    pub(super) fn distance_to(&self, x: P) -> f64 {
        let Some((c, r, _, _)) = self.arc else {
            return point_segment2(x, self.p0, self.p1).sqrt();
        };
        let d = norm(sub(x, c));
        if d == 0.0 {
            return r;
        }
        let nearest = [c[0] + r * (x[0] - c[0]) / d, c[1] + r * (x[1] - c[1]) / d];
        if self.contains(nearest) {
            (d - r).abs()
        } else {
            norm(sub(x, self.p0)).min(norm(sub(x, self.p1)))
        }
    }
}

/// Where the circles or lines of two elements meet (not yet restricted to
/// the elements).
pub(super) fn meeting_points(e: &Element, f: &Element) -> Points {
    match (e.arc, f.arc) {
        (Some((c0, r0, _, _)), Some((c1, r1, _, _))) => circle_circle(c0, r0, c1, r1),
        (Some((c0, r0, _, _)), None) => circle_line(c0, r0, f.p0, sub(f.p1, f.p0)),
        (None, Some((c1, r1, _, _))) => circle_line(c1, r1, e.p0, sub(e.p1, e.p0)),
        (None, None) => {
            let (d1, d2) = (sub(e.p1, e.p0), sub(f.p1, f.p0));
            let den = cross(d1, d2);
            if den == 0.0 {
                Points::NONE
            } else {
                let t = cross(sub(f.p0, e.p0), d2) / den;
                Points::one([e.p0[0] + t * d1[0], e.p0[1] + t * d1[1]])
            }
        }
    }
}

/// The distance between two elements, exact: zero where they meet; else
/// the closest points are an end of one and the other element, or inside
/// both, where the line joining them is normal to both (the line of
/// centres of two arcs; an arc's radius normal to a segment).
pub(super) fn element_distance(e: &Element, f: &Element) -> f64 {
    if meeting_points(e, f)
        .iter()
        .any(|x| e.contains(x) && f.contains(x))
    {
        return 0.0;
    }
    let mut d = e
        .distance_to(f.p0)
        .min(e.distance_to(f.p1))
        .min(f.distance_to(e.p0))
        .min(f.distance_to(e.p1));
    let mut inside = |arc: &Element, other: &Element, dir: P| {
        let Some((c, r, _, _)) = arc.arc else {
            return;
        };
        for side in [1.0, -1.0] {
            let q = [c[0] + side * r * dir[0], c[1] + side * r * dir[1]];
            if arc.contains(q) {
                d = d.min(other.distance_to(q));
            }
        }
    };
    let unit = |v: P| {
        let l = norm(v);
        (l > 0.0).then(|| [v[0] / l, v[1] / l])
    };
    let normal = |el: &Element| unit(sub(el.p1, el.p0)).map(|t| [-t[1], t[0]]);
    match (e.arc, f.arc) {
        (Some((ce, _, _, _)), Some((cf, _, _, _))) => {
            if let Some(u) = unit(sub(cf, ce)) {
                inside(e, f, u);
                inside(f, e, u);
            }
        }
        (Some(_), None) => {
            if let Some(n) = normal(f) {
                inside(e, f, n);
            }
        }
        (None, Some(_)) => {
            if let Some(n) = normal(e) {
                inside(f, e, n);
            }
        }
        (None, None) => {}
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::arcfit::point_on_segment;

    /// Points along an element, densely.
    fn samples(e: &Element, bulge: f64, n: usize) -> Vec<P> {
        (0..=n)
            .map(|i| point_on_segment(e.p0, e.p1, bulge, i as f64 / n as f64))
            .collect()
    }

    #[test]
    fn element_distance_matches_dense_sampling() {
        // A small deterministic generator: random arcs (some major) and
        // segments, near each other, some crossing.
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut zero = 0;
        for _ in 0..3000 {
            let element = |next: &mut dyn FnMut() -> f64| {
                let p0 = [4.0 * next() - 2.0, 4.0 * next() - 2.0];
                let p1 = [4.0 * next() - 2.0, 4.0 * next() - 2.0];
                let bulge = match (3.0 * next()) as usize {
                    0 => 0.0,
                    1 => 2.0 * next() - 1.0,
                    _ => 6.0 * next() - 3.0,
                };
                (Element::new(p0, p1, bulge), bulge)
            };
            let (e, be) = element(&mut next);
            let (f, bf) = element(&mut next);
            let exact = element_distance(&e, &f);
            let (se, sf) = (samples(&e, be, 1500), samples(&f, bf, 1500));
            // Sampled distance: each point against the other element exactly
            // (distance_to), and by points only as a cross-check.
            let by_points = se
                .iter()
                .map(|x| f.distance_to(*x))
                .chain(sf.iter().map(|x| e.distance_to(*x)))
                .fold(f64::INFINITY, f64::min);
            assert!(exact <= by_points + 1e-12, "{exact} > {by_points}");
            let spacing = 0.02;
            assert!(
                by_points - exact <= spacing,
                "{exact} vs sampled {by_points}: {e:?} {f:?}"
            );
            if exact == 0.0 {
                zero += 1;
            }
        }
        assert!(zero > 100, "crossing pairs tested: {zero}");
    }

    #[test]
    fn point_distance_to_an_arc() {
        // Quarter circle of radius 1 about the origin from (1, 0) to (0, 1).
        let bulge = (std::f64::consts::PI / 8.0).tan();
        let arc = Element::new([1.0, 0.0], [0.0, 1.0], bulge);
        assert!((arc.distance_to([2.0, 2.0]) - (8f64.sqrt() - 1.0)).abs() < 1e-12);
        assert!((arc.distance_to([0.0, 0.0]) - 1.0).abs() < 1e-12);
        // Outside the arc's angular range: the nearer end.
        assert!((arc.distance_to([0.0, -1.0]) - 2f64.sqrt()).abs() < 1e-12);
    }
}
