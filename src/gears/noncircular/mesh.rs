//! Verification by rolling: the finished outlines (closed arc-and-segment
//! contours, e.g. re-read from DXF, whatever produced them) are turned
//! through the travel; at each drive angle the driven gear is turned each
//! way from its nominal angle psi(theta) until it first touches the drive.
//! Nothing here uses how the teeth were generated.
//!
//! First contact is computed exactly for arc contours: the driven gear turns
//! about its centre c, so every contact event is an intersection of a circle
//! about c with a circle or a line:
//! - a vertex of one gear reaching an element of the other (the vertex
//!   moves on a circle about c relative to the other gear);
//! - an arc of one gear becoming tangent to an arc of the other (its centre
//!   moves on a circle about c and must reach distance r1 + r2 or |r1 - r2|);
//! - an arc becoming tangent to a segment (its centre reaching distance r
//!   from the segment's line).
//!
//! The smallest rotation over all events with the touching point inside both
//! elements is the first contact: exact up to rounding, so the measured
//! transmission error is that of the contours themselves.

use super::Transmission;
use crate::geometry::arcfit::{arc_centre, BulgePolyline};
use crate::steering::law::variable;
use std::f64::consts::PI;

/// Settings of a simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshSettings {
    /// Centre distance, mm (drive at the origin, driven at (a, 0)).
    pub center_distance: f64,
    /// Drive angle range, rad.
    pub theta_range: (f64, f64),
    /// Number of drive angles (>= 2).
    pub steps: usize,
    /// Half-size of the examined square around the pitch point, mm.
    pub window: f64,
    /// Largest rotation searched each way, rad.
    pub search: f64,
    /// Contacts closer than this are one contact, mm.
    pub cluster: f64,
    /// Contacts within this rotation of the first count as simultaneous, rad.
    pub contact_tolerance: f64,
}

type P = [f64; 2];

fn sub(a: P, b: P) -> P {
    [a[0] - b[0], a[1] - b[1]]
}
fn dot(a: P, b: P) -> f64 {
    a[0] * b[0] + a[1] * b[1]
}
fn cross(a: P, b: P) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}
fn norm(a: P) -> f64 {
    (a[0] * a[0] + a[1] * a[1]).sqrt()
}
fn rotate_about(p: P, c: P, angle: f64) -> P {
    let (s, co) = angle.sin_cos();
    let d = sub(p, c);
    [c[0] + co * d[0] - s * d[1], c[1] + s * d[0] + co * d[1]]
}

/// A segment or arc of a contour.
#[derive(Debug, Clone, Copy)]
struct Element {
    p0: P,
    p1: P,
    /// (centre, radius, start angle, signed sweep) for arcs.
    arc: Option<(P, f64, f64, f64)>,
    /// Bounding circle (centre, radius).
    bound: (P, f64),
}

impl Element {
    fn new(p0: P, p1: P, bulge: f64) -> Self {
        let arc = arc_centre(p0, p1, bulge)
            .map(|(c, r)| (c, r, (p0[1] - c[1]).atan2(p0[0] - c[0]), 4.0 * bulge.atan()));
        let mid = [(p0[0] + p1[0]) / 2.0, (p0[1] + p1[1]) / 2.0];
        let half_chord = norm(sub(p1, p0)) / 2.0;
        // The arc lies within its chord's half-length plus sagitta of the
        // chord midpoint.
        let bound = (mid, half_chord * (1.0 + bulge.abs()) + 1e-12);
        Element { p0, p1, arc, bound }
    }

    /// The element turned by `angle` (given with its sine and cosine) about
    /// the origin and moved by `shift`.
    fn placed(&self, angle: f64, (s, c): (f64, f64), shift: P) -> Element {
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
        }
    }

    fn near(&self, other: &Element, margin: f64) -> bool {
        norm(sub(self.bound.0, other.bound.0)) <= self.bound.1 + other.bound.1 + margin
    }

    fn on_arc_of(&self, x: P) -> bool {
        let Some((_, _, _, sweep)) = self.arc else {
            return false;
        };
        if sweep.abs() < PI - 1e-6 {
            // A minor arc is the part of its circle on the bulge side of
            // the chord.
            let chord = sub(self.p1, self.p0);
            return cross(chord, sub(x, self.p0)) * -sweep.signum()
                >= -1e-12 * dot(chord, chord).sqrt();
        }
        Self::on_arc(self.arc, x)
    }

    fn on_arc(arc: Option<(P, f64, f64, f64)>, x: P) -> bool {
        let Some((c, _, start, sweep)) = arc else {
            return false;
        };
        let a = (x[1] - c[1]).atan2(x[0] - c[0]);
        let rel = if sweep >= 0.0 {
            (a - start).rem_euclid(2.0 * PI)
        } else {
            (start - a).rem_euclid(2.0 * PI)
        };
        rel <= sweep.abs() + 1e-12 || rel >= 2.0 * PI - 1e-12
    }

    /// Whether a point known to be on the element's circle or line lies
    /// within the element.
    fn contains(&self, x: P) -> bool {
        match self.arc {
            Some(_) => self.on_arc_of(x),
            None => {
                let d = sub(self.p1, self.p0);
                let t = dot(sub(x, self.p0), d) / dot(d, d);
                (-1e-12..=1.0 + 1e-12).contains(&t)
            }
        }
    }

    /// Intersections of the element with the circle (centre, radius).
    fn meet_circle(&self, centre: P, radius: f64) -> Vec<P> {
        let points = match self.arc {
            Some((c, r, _, _)) => circle_circle(centre, radius, c, r),
            None => circle_line(centre, radius, self.p0, sub(self.p1, self.p0)),
        };
        points.into_iter().filter(|x| self.contains(*x)).collect()
    }
}

fn circle_circle(c0: P, r0: f64, c1: P, r1: f64) -> Vec<P> {
    let d = sub(c1, c0);
    let dist = norm(d);
    if dist == 0.0 || dist > r0 + r1 || dist < (r0 - r1).abs() {
        return Vec::new();
    }
    let a = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
    let h = (r0 * r0 - a * a).max(0.0).sqrt();
    let (ux, uy) = (d[0] / dist, d[1] / dist);
    let base = [c0[0] + a * ux, c0[1] + a * uy];
    vec![
        [base[0] - h * uy, base[1] + h * ux],
        [base[0] + h * uy, base[1] - h * ux],
    ]
}

fn circle_line(c: P, r: f64, p: P, dir: P) -> Vec<P> {
    let o = sub(p, c);
    let (a, b, cc) = (dot(dir, dir), 2.0 * dot(o, dir), dot(o, o) - r * r);
    let disc = b * b - 4.0 * a * cc;
    if a == 0.0 || disc < 0.0 {
        return Vec::new();
    }
    let s = disc.sqrt();
    [(-b - s) / (2.0 * a), (-b + s) / (2.0 * a)]
        .iter()
        .map(|t| [p[0] + t * dir[0], p[1] + t * dir[1]])
        .collect()
}

/// A closed contour as elements in its own frame.
pub struct Contour {
    elements: Vec<Element>,
}

impl Contour {
    /// The drive and driven contours of a pair.
    pub fn pair(drive: &BulgePolyline, driven: &BulgePolyline) -> (Contour, Contour) {
        (Contour::new(drive), Contour::new(driven))
    }

    /// From a closed bulge polyline.
    pub fn new(contour: &BulgePolyline) -> Self {
        let n = contour.points.len();
        Contour {
            elements: (0..n)
                .map(|i| {
                    Element::new(
                        contour.points[i],
                        contour.points[(i + 1) % n],
                        contour.bulges[i],
                    )
                })
                .collect(),
        }
    }

    /// Elements whose box meets the square of half-size `size` at `at`
    /// (own frame), rotated by `angle` about the origin and moved by `shift`.
    fn placed(&self, at: P, size: f64, angle: f64, shift: P) -> Vec<Element> {
        let sin_cos = angle.sin_cos();
        self.elements
            .iter()
            .filter(|e| norm(sub(e.bound.0, at)) <= size + e.bound.1)
            .map(|e| e.placed(angle, sin_cos, shift))
            .collect()
    }
}

/// Rotation (sense +1 counter-clockwise) of a point on the circle about c
/// through `radius` from `from` to `to`.
fn rotation(c: P, from: P, to: P, sense: f64) -> f64 {
    let (u, v) = (sub(from, c), sub(to, c));
    sense * cross(u, v).atan2(dot(u, v))
}

/// [`rotation`], or None when it certainly lies outside [-1e-11, limit]
/// (`tan_limit` = tan(limit), infinite for no pre-test): a cheap test on
/// the cross and dot products before the arctangent. The caller still
/// applies its exact window to what is returned.
fn rotation_within(c: P, from: P, to: P, sense: f64, tan_limit: f64) -> Option<f64> {
    let (u, v) = (sub(from, c), sub(to, c));
    let (y, x) = (sense * cross(u, v), dot(u, v));
    if tan_limit.is_finite()
        && (x <= 0.0 || y > x * tan_limit * (1.0 + 1e-9) + 1e-300 || y < -x * 1e-11)
    {
        return None;
    }
    Some(rotation(c, from, to, sense))
}

/// All contact events as the `moving` elements turn about c with `sense`
/// against the `fixed` ones: (rotation, contact point).
fn events(
    moving: &[Element],
    fixed: &RadialIndex<'_>,
    c: P,
    sense: f64,
    limit: f64,
    out: &mut Vec<(f64, P)>,
) {
    let accept = |delta: f64| (-1e-12..=limit).contains(&delta);
    let tan_limit = if limit < 1.0 {
        limit.tan()
    } else {
        f64::INFINITY
    };
    for m in moving {
        let reach = (norm(sub(m.bound.0, c)) + m.bound.1) * limit + 1e-9;
        let (lo, hi) = radial_range(m, c);
        for f in fixed.overlapping(lo, hi) {
            if !m.near(f, reach) {
                continue;
            }
            // Vertex p0 of the moving element reaching the fixed element
            // (p1 is the next element's p0).
            for x in f.meet_circle(c, norm(sub(m.p0, c))) {
                if let Some(d) = rotation_within(c, m.p0, x, sense, tan_limit) {
                    if accept(d) {
                        out.push((d, x));
                    }
                }
            }
            // Vertex p0 of the fixed element reached by the moving element
            // (relative motion: the vertex turns the other way).
            for x in m.meet_circle(c, norm(sub(f.p0, c))) {
                if let Some(d) = rotation_within(c, x, f.p0, sense, tan_limit) {
                    if accept(d) {
                        out.push((d, f.p0));
                    }
                }
            }
            match (m.arc, f.arc) {
                (Some((mc, mr, _, _)), Some((fc, fr, _, _))) => {
                    for target in [mr + fr, (mr - fr).abs()] {
                        for y in circle_circle(c, norm(sub(mc, c)), fc, target) {
                            let Some(d) = rotation_within(c, mc, y, sense, tan_limit) else {
                                continue;
                            };
                            if !accept(d) {
                                continue;
                            }
                            let u = sub(y, fc);
                            let len = norm(u);
                            if len == 0.0 {
                                continue;
                            }
                            for side in [1.0, -1.0] {
                                let t = [
                                    fc[0] + side * fr * u[0] / len,
                                    fc[1] + side * fr * u[1] / len,
                                ];
                                if (norm(sub(t, y)) - mr).abs() > 1e-9 * (1.0 + mr) {
                                    continue;
                                }
                                let back = rotate_about(t, c, -sense * d);
                                if f.contains(t) && m.contains(back) {
                                    out.push((d, t));
                                }
                            }
                        }
                    }
                }
                (Some((mc, mr, _, _)), None) => {
                    arc_line(mc, mr, m, f, c, sense, false, (&accept, tan_limit), out)
                }
                (None, Some((fc, fr, _, _))) => {
                    arc_line(fc, fr, f, m, c, -sense, true, (&accept, tan_limit), out)
                }
                (None, None) => {}
            }
        }
    }
}

/// An arc (centre ac, radius r, element `arc`) becoming tangent to the line
/// of element `line`, the arc's centre turning about c with `sense`. When
/// `swapped`, the arc is the fixed one and the rotation is reported for the
/// moving line's gear.
#[allow(clippy::too_many_arguments)]
fn arc_line(
    ac: P,
    r: f64,
    arc: &Element,
    line: &Element,
    c: P,
    sense: f64,
    swapped: bool,
    (accept, tan_limit): (&dyn Fn(f64) -> bool, f64),
    out: &mut Vec<(f64, P)>,
) {
    let dir = sub(line.p1, line.p0);
    let len = norm(dir);
    let normal = [-dir[1] / len, dir[0] / len];
    for side in [1.0, -1.0] {
        let p = [
            line.p0[0] + side * r * normal[0],
            line.p0[1] + side * r * normal[1],
        ];
        for y in circle_line(c, norm(sub(ac, c)), p, dir) {
            let Some(d) = rotation_within(c, ac, y, sense, tan_limit) else {
                continue;
            };
            if !accept(d) {
                continue;
            }
            let t = [y[0] - side * r * normal[0], y[1] - side * r * normal[1]];
            let back = rotate_about(t, c, -sense * d);
            if line.contains(t) && arc.contains(back) {
                out.push((d, if swapped { back } else { t }));
            }
        }
    }
}

/// Radii about c spanned by an element (from its bounding circle).
fn radial_range(e: &Element, c: P) -> (f64, f64) {
    let d = norm(sub(e.bound.0, c));
    ((d - e.bound.1).max(0.0), d + e.bound.1)
}

/// Elements sorted by the smallest radius they reach about c: a rotation
/// about c keeps radii, so only elements with overlapping radial ranges can
/// ever touch.
struct RadialIndex<'a> {
    sorted: Vec<(f64, f64, &'a Element)>,
    widest: f64,
}

impl<'a> RadialIndex<'a> {
    fn new(elements: &'a [Element], c: P) -> Self {
        let mut sorted: Vec<(f64, f64, &Element)> = elements
            .iter()
            .map(|e| {
                let (lo, hi) = radial_range(e, c);
                (lo, hi, e)
            })
            .collect();
        sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
        let widest = sorted.iter().map(|s| s.1 - s.0).fold(0.0, f64::max);
        RadialIndex { sorted, widest }
    }

    fn overlapping(&self, lo: f64, hi: f64) -> impl Iterator<Item = &'a Element> + '_ {
        let from = self.sorted.partition_point(|s| s.0 < lo - self.widest);
        self.sorted[from..]
            .iter()
            .take_while(move |s| s.0 <= hi)
            .filter(move |s| s.1 >= lo)
            .map(|s| s.2)
    }
}

fn first_contact(
    moving: &[Element],
    fixed: &RadialIndex<'_>,
    c: P,
    forward: bool,
    s: &MeshSettings,
) -> (f64, usize) {
    // Forward: the driven gear turns clockwise (sense -1).
    let sense = if forward { -1.0 } else { 1.0 };
    let mut found = Vec::new();
    // Widen the search tenfold until a contact is found.
    let mut limit = s.search / 25.0;
    let mut best = f64::INFINITY;
    while limit <= s.search * (1.0 + 1e-9) {
        found.clear();
        events(moving, fixed, c, sense, limit, &mut found);
        best = found.iter().map(|e| e.0).fold(f64::INFINITY, f64::min);
        if best.is_finite() {
            break;
        }
        limit *= 10.0;
    }
    if !best.is_finite() {
        return (s.search, 0);
    }
    let mut clusters: Vec<P> = Vec::new();
    for (d, x) in &found {
        if *d <= best + s.contact_tolerance
            && clusters.iter().all(|q| norm(sub(*q, *x)) > s.cluster)
        {
            clusters.push(*x);
        }
    }
    (best, clusters.len())
}

/// Proper crossings between two element sets (crossing points have equal
/// radii about c, so the radial index prunes).
fn crossings(a: &[Element], b: &RadialIndex<'_>, c: P) -> usize {
    let mut count = 0;
    for e in a {
        let (lo, hi) = radial_range(e, c);
        for f in b.overlapping(lo, hi) {
            if !e.near(f, 0.0) {
                continue;
            }
            let points = match (e.arc, f.arc) {
                (Some((c0, r0, _, _)), Some((c1, r1, _, _))) => circle_circle(c0, r0, c1, r1),
                (Some((c0, r0, _, _)), None) => circle_line(c0, r0, f.p0, sub(f.p1, f.p0)),
                (None, Some((c1, r1, _, _))) => circle_line(c1, r1, e.p0, sub(e.p1, e.p0)),
                (None, None) => {
                    let (d1, d2) = (sub(e.p1, e.p0), sub(f.p1, f.p0));
                    let den = cross(d1, d2);
                    if den == 0.0 {
                        Vec::new()
                    } else {
                        let t = cross(sub(f.p0, e.p0), d2) / den;
                        vec![[e.p0[0] + t * d1[0], e.p0[1] + t * d1[1]]]
                    }
                }
            };
            let interior = |el: &Element, x: P| {
                el.contains(x) && norm(sub(x, el.p0)) > 1e-9 && norm(sub(x, el.p1)) > 1e-9
            };
            count += points
                .iter()
                .filter(|x| interior(e, **x) && interior(f, **x))
                .count();
        }
    }
    count
}

/// The two contours' elements near the pitch point at drive angle theta,
/// with the driven gear turned `extra` (clockwise) beyond psi.
fn placed(
    drive: &Contour,
    driven: &Contour,
    law: &dyn Transmission,
    s: &MeshSettings,
    theta: f64,
    extra: f64,
) -> (f64, Vec<Element>, Vec<Element>) {
    let a = s.center_distance;
    let jet = law.psi(variable(theta));
    let r1 = a * jet.v1 / (1.0 + jet.v1);
    let turn = -(jet.re + extra);
    // The pitch point (r1, 0) in each gear's own frame; the window is
    // padded by the search rotation's sweep.
    let drive_at = [r1 * theta.cos(), -r1 * theta.sin()];
    let driven_at = [-(a - r1) * turn.cos(), (a - r1) * turn.sin()];
    let size = s.window;
    (
        jet.re,
        drive.placed(drive_at, size, theta, [0.0, 0.0]),
        driven.placed(driven_at, size, turn, [a, 0.0]),
    )
}

/// Contact angles of the driven gear at one drive angle, searched from
/// psi + `start` (clockwise positive) each way.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct Contact {
    /// Drive angle, rad.
    pub theta: f64,
    /// Nominal driven angle psi(theta), rad.
    pub psi: f64,
    /// Driven angle at first contact turning clockwise (drive side), rad.
    pub forward: f64,
    /// Driven angle at first contact turning counter-clockwise, rad.
    pub back: f64,
    /// Separate simultaneous contacts, drive side.
    pub contacts_forward: usize,
    /// Separate simultaneous contacts, coast side.
    pub contacts_back: usize,
    /// Crossings between the outlines at the start pose (overlap).
    pub crossings: usize,
}

/// Roll the pair. Contours are in each gear's own frame at theta = 0
/// (driven centre at its origin); the driven gear starts each search at
/// psi(theta) + `start`, which must be a pose free of contact.
pub fn simulate(
    drive: &Contour,
    driven: &Contour,
    law: &dyn Transmission,
    s: &MeshSettings,
    start: f64,
) -> Vec<Contact> {
    simulate_sides(drive, driven, law, s, start, Sides::All)
}

/// What a simulation measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sides {
    /// Both contacts and the crossings at the start pose.
    All,
    /// The drive-side (clockwise) contact only; the rest is left NaN / 0.
    Forward,
    /// The coast-side contact only.
    Back,
}

/// `simulate`, measuring only `sides`.
pub fn simulate_sides(
    drive: &Contour,
    driven: &Contour,
    law: &dyn Transmission,
    s: &MeshSettings,
    start: f64,
    sides: Sides,
) -> Vec<Contact> {
    use rayon::prelude::*;
    let c = [s.center_distance, 0.0];
    let (lo, hi) = s.theta_range;
    (0..s.steps)
        .into_par_iter()
        .map(|i| {
            let theta = lo + (hi - lo) * i as f64 / (s.steps - 1) as f64;
            let (psi, d, n) = placed(drive, driven, law, s, theta, start);
            let index = RadialIndex::new(&d, c);
            let skipped = (f64::NAN, 0);
            let (gap_forward, contacts_forward) = if sides == Sides::Back {
                skipped
            } else {
                first_contact(&n, &index, c, true, s)
            };
            let (gap_back, contacts_back) = if sides == Sides::Forward {
                skipped
            } else {
                first_contact(&n, &index, c, false, s)
            };
            Contact {
                theta,
                psi,
                forward: psi + start + gap_forward,
                back: psi + start - gap_back,
                contacts_forward,
                contacts_back,
                crossings: if sides == Sides::All {
                    crossings(&n, &index, c)
                } else {
                    0
                },
            }
        })
        .collect()
}

/// Whether the outlines cross when the driven gear is turned `extra` rad
/// beyond psi(theta) (clockwise when positive).
pub fn overlaps_at(
    drive: &Contour,
    driven: &Contour,
    law: &dyn Transmission,
    s: &MeshSettings,
    theta: f64,
    extra: f64,
) -> bool {
    let (_, d, n) = placed(drive, driven, law, s, theta, extra);
    let c = [s.center_distance, 0.0];
    crossings(&n, &RadialIndex::new(&d, c), c) > 0
}
