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
    /// For a line or an arc of at most half a turn, its sagitta: the
    /// element lies within this distance of its chord (a capsule, far
    /// tighter than the circle for the short, flat arcs of a flank).
    sagitta: Option<f64>,
}

/// Squared distance from p to the segment a-b.
fn point_segment2(p: P, a: P, b: P) -> f64 {
    let d = sub(b, a);
    let len2 = dot(d, d);
    let t = if len2 > 0.0 {
        (dot(sub(p, a), d) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    let e = sub(p, [a[0] + t * d[0], a[1] + t * d[1]]);
    dot(e, e)
}

/// Whether the segments a0-a1 and b0-b1 come within `r` of each other.
fn segments_within(a0: P, a1: P, b0: P, b1: P, r: f64) -> bool {
    let (da, db) = (sub(a1, a0), sub(b1, b0));
    let side = |d: P, o: P, p: P| cross(d, sub(p, o));
    let (s0, s1) = (side(da, a0, b0), side(da, a0, b1));
    let (t0, t1) = (side(db, b0, a0), side(db, b0, a1));
    if s0 * s1 < 0.0 && t0 * t1 < 0.0 {
        return true;
    }
    let r2 = r * r;
    point_segment2(a0, b0, b1) <= r2
        || point_segment2(a1, b0, b1) <= r2
        || point_segment2(b0, a0, a1) <= r2
        || point_segment2(b1, a0, a1) <= r2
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
        let sagitta = (bulge.abs() <= 1.0).then(|| bulge.abs() * half_chord + 1e-12);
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
            sagitta: self.sagitta,
        }
    }

    /// A capsule around the element: its chord thickened by the sagitta,
    /// or by what reaches the bounding circle for a major arc.
    fn capsule(&self) -> Capsule {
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
    fn near(&self, other: &Element, margin: f64) -> bool {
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
    fn meet_circle(&self, centre: P, radius: f64) -> Points {
        let points = match self.arc {
            Some((c, r, _, _)) => circle_circle(centre, radius, c, r),
            None => circle_line(centre, radius, self.p0, sub(self.p1, self.p0)),
        };
        points.filter(|x| self.contains(x))
    }

    /// Distance from x to the element.
    fn distance_to(&self, x: P) -> f64 {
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
fn meeting_points(e: &Element, f: &Element) -> Points {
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
fn element_distance(e: &Element, f: &Element) -> f64 {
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

/// Up to two intersection points (no allocation: this is the inner loop).
#[derive(Debug, Clone, Copy)]
struct Points {
    p: [P; 2],
    n: usize,
}

impl Points {
    const NONE: Points = Points {
        p: [[0.0; 2]; 2],
        n: 0,
    };

    fn two(a: P, b: P) -> Points {
        Points { p: [a, b], n: 2 }
    }

    fn one(a: P) -> Points {
        Points { p: [a, a], n: 1 }
    }

    fn iter(&self) -> impl Iterator<Item = P> + '_ {
        self.p[..self.n].iter().copied()
    }

    fn filter(self, keep: impl Fn(P) -> bool) -> Points {
        let mut out = Points::NONE;
        for x in self.iter() {
            if keep(x) {
                out.p[out.n] = x;
                out.n += 1;
            }
        }
        out
    }
}

fn circle_circle(c0: P, r0: f64, c1: P, r1: f64) -> Points {
    let d = sub(c1, c0);
    let dist = norm(d);
    if dist == 0.0 || dist > r0 + r1 || dist < (r0 - r1).abs() {
        return Points::NONE;
    }
    let a = (r0 * r0 - r1 * r1 + dist * dist) / (2.0 * dist);
    let h = (r0 * r0 - a * a).max(0.0).sqrt();
    let (ux, uy) = (d[0] / dist, d[1] / dist);
    let base = [c0[0] + a * ux, c0[1] + a * uy];
    Points::two(
        [base[0] - h * uy, base[1] + h * ux],
        [base[0] + h * uy, base[1] - h * ux],
    )
}

fn circle_line(c: P, r: f64, p: P, dir: P) -> Points {
    let o = sub(p, c);
    let (a, b, cc) = (dot(dir, dir), 2.0 * dot(o, dir), dot(o, o) - r * r);
    let disc = b * b - 4.0 * a * cc;
    if a == 0.0 || disc < 0.0 {
        return Points::NONE;
    }
    let s = disc.sqrt();
    let at = |t: f64| [p[0] + t * dir[0], p[1] + t * dir[1]];
    Points::two(at((-b - s) / (2.0 * a)), at((-b + s) / (2.0 * a)))
}

/// A closed contour as elements in its own frame, grouped into chunks of
/// consecutive elements each with a capsule around it, and a uniform grid
/// of the chunks' bounding boxes for neighbour queries: a query tests
/// chunks first and looks at the elements only of chunks that pass.
pub struct Contour {
    elements: Vec<Element>,
    chunks: Vec<Chunk>,
    grid: Grid,
    /// Smallest and largest radius about the origin reached by the
    /// elements over each of `RADIAL_BINS` equal sectors.
    radial: Vec<(f64, f64)>,
}

/// A capsule: the points within `thick` of the segment a-b.
#[derive(Debug, Clone, Copy)]
struct Capsule {
    a: P,
    b: P,
    thick: f64,
}

impl Capsule {
    /// Whether two capsules, inside the circles `bound` and `other_bound`,
    /// come within `margin` of each other (the circles tested first).
    #[inline]
    fn near(&self, bound: (P, f64), other: &Capsule, other_bound: (P, f64), margin: f64) -> bool {
        let d = sub(bound.0, other_bound.0);
        let reach = bound.1 + other_bound.1 + margin;
        if dot(d, d) > reach * reach {
            return false;
        }
        segments_within(
            self.a,
            self.b,
            other.a,
            other.b,
            self.thick + other.thick + margin,
        )
    }

    /// The smallest circle around the capsule that is centred on its chord.
    fn bound(&self) -> (P, f64) {
        let mid = [(self.a[0] + self.b[0]) / 2.0, (self.a[1] + self.b[1]) / 2.0];
        (mid, norm(sub(self.b, self.a)) / 2.0 + self.thick)
    }
}

/// Consecutive elements `first..end` of a contour inside one capsule.
#[derive(Debug, Clone, Copy)]
struct Chunk {
    first: u32,
    end: u32,
    capsule: Capsule,
    bound: (P, f64),
}

/// Most elements in a chunk.
const CHUNK_ELEMENTS: usize = 16;

/// A chunk stays at most this thick relative to its chord, so it hugs a
/// nearly straight run of flank.
const CHUNK_FLATNESS: f64 = 0.1;

/// The capsule of elements[first..end] on the chord from the first
/// element's start to the last one's end: no element point is farther from
/// that chord than an end of the element's own capsule plus its thickness
/// (the distance to a segment is convex).
fn capsule_of(elements: &[Element]) -> Capsule {
    let (a, b) = (elements[0].p0, elements[elements.len() - 1].p1);
    let thick = elements
        .iter()
        .map(|e| {
            let own = e.capsule();
            point_segment2(own.a, a, b)
                .max(point_segment2(own.b, a, b))
                .sqrt()
                + own.thick
        })
        .fold(0.0, f64::max);
    Capsule {
        a,
        b,
        thick: thick + 1e-12,
    }
}

/// Split a contour's elements greedily into chunks of at most
/// `CHUNK_ELEMENTS` elements no thicker than `CHUNK_FLATNESS` times their
/// chord.
fn chunks_of(elements: &[Element]) -> Vec<Chunk> {
    let mut chunks = Vec::new();
    let mut first = 0;
    while first < elements.len() {
        let mut end = first + 1;
        let mut capsule = capsule_of(&elements[first..end]);
        while end < elements.len() && end - first < CHUNK_ELEMENTS {
            let wider = capsule_of(&elements[first..=end]);
            if wider.thick > CHUNK_FLATNESS * norm(sub(wider.b, wider.a)) {
                break;
            }
            (capsule, end) = (wider, end + 1);
        }
        chunks.push(Chunk {
            first: first as u32,
            end: end as u32,
            capsule,
            bound: capsule.bound(),
        });
        first = end;
    }
    chunks
}

/// Sectors of the radial profile of a contour.
const RADIAL_BINS: usize = 720;

fn bin_of(angle: f64) -> i64 {
    (angle / (2.0 * PI) * RADIAL_BINS as f64).floor() as i64
}

/// The radial profile: the smallest and largest radius of any element
/// over each sector.
fn radial_profile(elements: &[Element]) -> Vec<(f64, f64)> {
    let mut radial = vec![(f64::INFINITY, 0.0f64); RADIAL_BINS];
    let widen = |m: &mut (f64, f64), inner: f64, outer: f64| {
        *m = (m.0.min(inner), m.1.max(outer));
    };
    for e in elements {
        let (d, r) = (norm(e.bound.0), e.bound.1);
        let (inner, outer) = ((d - r).max(0.0), d + r);
        if d <= r {
            radial.iter_mut().for_each(|m| widen(m, inner, outer));
            continue;
        }
        let (mid, half) = (e.bound.0[1].atan2(e.bound.0[0]), (r / d).asin());
        for k in bin_of(mid - half)..=bin_of(mid + half) {
            widen(
                &mut radial[k.rem_euclid(RADIAL_BINS as i64) as usize],
                inner,
                outer,
            );
        }
    }
    radial
}

/// Items (bounding circles) by grid cell (compressed rows); items spanning
/// many cells (body arcs, bores) are kept apart and always visited.
struct Grid {
    origin: P,
    cell: f64,
    nx: usize,
    ny: usize,
    start: Vec<u32>,
    items: Vec<u32>,
    large: Vec<u32>,
}

/// An item covering more cells than this is a large one.
const LARGE_CELLS: usize = 64;

impl Grid {
    fn new(bounds: &[(P, f64)]) -> Self {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (centre, radius) in bounds {
            for k in 0..2 {
                lo[k] = lo[k].min(centre[k] - radius);
                hi[k] = hi[k].max(centre[k] + radius);
            }
        }
        let mut radii: Vec<f64> = bounds.iter().map(|b| b.1).collect();
        radii.sort_by(f64::total_cmp);
        let median = radii.get(radii.len() / 2).copied().unwrap_or(1.0);
        let extent = (hi[0] - lo[0]).max(hi[1] - lo[1]).max(1e-9);
        let cell = (2.0 * median).max(extent / 1024.0);
        let mut grid = Grid {
            origin: lo,
            cell,
            nx: ((hi[0] - lo[0]) / cell) as usize + 1,
            ny: ((hi[1] - lo[1]) / cell) as usize + 1,
            start: Vec::new(),
            items: Vec::new(),
            large: Vec::new(),
        };
        let ranges: Vec<Option<[usize; 4]>> = bounds.iter().map(|b| grid.cells(b.0, b.1)).collect();
        let mut counts = vec![0u32; grid.nx * grid.ny + 1];
        let cells_of = |r: &[usize; 4]| (r[1] - r[0] + 1) * (r[3] - r[2] + 1);
        for (i, r) in ranges.iter().enumerate() {
            match r {
                Some(r) if cells_of(r) <= LARGE_CELLS => {
                    for y in r[2]..=r[3] {
                        for x in r[0]..=r[1] {
                            counts[y * grid.nx + x + 1] += 1;
                        }
                    }
                }
                _ => grid.large.push(i as u32),
            }
        }
        for k in 1..counts.len() {
            counts[k] += counts[k - 1];
        }
        let mut fill = counts.clone();
        grid.items = vec![0; counts[counts.len() - 1] as usize];
        for (i, r) in ranges.iter().enumerate() {
            if let Some(r) = r.filter(|r| cells_of(r) <= LARGE_CELLS) {
                for y in r[2]..=r[3] {
                    for x in r[0]..=r[1] {
                        let at = &mut fill[y * grid.nx + x];
                        grid.items[*at as usize] = i as u32;
                        *at += 1;
                    }
                }
            }
        }
        grid.start = counts;
        grid
    }

    /// Cell range [x0, x1, y0, y1] of the box around a circle, clamped to
    /// the grid; None when the box misses the grid.
    fn cells(&self, centre: P, radius: f64) -> Option<[usize; 4]> {
        // Truncation is the floor for the non-negative values kept.
        let index = |v: f64, k: usize, n: usize| -> Option<(usize, usize)> {
            let lo = (v - radius - self.origin[k]) / self.cell;
            let hi = (v + radius - self.origin[k]) / self.cell;
            if !(hi >= 0.0 && lo < n as f64) {
                return None;
            }
            Some((lo.max(0.0) as usize, (hi as usize).min(n - 1)))
        };
        let (x0, x1) = index(centre[0], 0, self.nx)?;
        let (y0, y1) = index(centre[1], 1, self.ny)?;
        Some([x0, x1, y0, y1])
    }
}

/// Which items a query has visited (stamps, so an item in several cells
/// is visited once).
struct Seen {
    stamp: Vec<u32>,
    generation: u32,
}

impl Seen {
    fn new(n: usize) -> Self {
        Seen {
            stamp: vec![0; n],
            generation: 0,
        }
    }

    fn next(&mut self) {
        if self.generation == u32::MAX {
            self.stamp.fill(0);
            self.generation = 0;
        }
        self.generation += 1;
    }

    fn first_visit(&mut self, i: u32) -> bool {
        let s = &mut self.stamp[i as usize];
        let first = *s != self.generation;
        *s = self.generation;
        first
    }
}

impl Contour {
    /// The drive and driven contours of a pair.
    pub fn pair(drive: &BulgePolyline, driven: &BulgePolyline) -> (Contour, Contour) {
        (Contour::new(drive), Contour::new(driven))
    }

    /// From a closed bulge polyline.
    pub fn new(contour: &BulgePolyline) -> Self {
        let n = contour.points.len();
        let elements: Vec<Element> = (0..n)
            .map(|i| {
                Element::new(
                    contour.points[i],
                    contour.points[(i + 1) % n],
                    contour.bulges[i],
                )
            })
            .collect();
        let chunks = chunks_of(&elements);
        let grid = Grid::new(&chunks.iter().map(|c| c.bound).collect::<Vec<_>>());
        let radial = radial_profile(&elements);
        Contour {
            elements,
            chunks,
            grid,
            radial,
        }
    }

    /// The smallest and largest radius about the origin of any element
    /// point inside the circle (centre, radius) (bounds).
    fn radii_within(&self, centre: P, radius: f64) -> (f64, f64) {
        let d = norm(centre);
        let bins: Box<dyn Iterator<Item = &(f64, f64)>> = if d <= radius {
            Box::new(self.radial.iter())
        } else {
            let (mid, half) = (centre[1].atan2(centre[0]), (radius / d).asin());
            Box::new(
                (bin_of(mid - half)..=bin_of(mid + half))
                    .map(|k| &self.radial[k.rem_euclid(RADIAL_BINS as i64) as usize]),
            )
        };
        bins.fold((f64::INFINITY, 0.0f64), |(lo, hi), m| {
            (lo.min(m.0), hi.max(m.1))
        })
    }

    /// Visit (once each) every chunk whose bounding box meets the box
    /// around the circle (centre, radius), own frame.
    fn visit(&self, centre: P, radius: f64, seen: &mut Seen, mut f: impl FnMut(u32, &Chunk)) {
        seen.next();
        for &i in &self.grid.large {
            if seen.first_visit(i) {
                f(i, &self.chunks[i as usize]);
            }
        }
        let Some([x0, x1, y0, y1]) = self.grid.cells(centre, radius) else {
            return;
        };
        let g = &self.grid;
        for y in y0..=y1 {
            let row = y * g.nx;
            let items = &g.items[g.start[row + x0] as usize..g.start[row + x1 + 1] as usize];
            for &i in items {
                if seen.first_visit(i) {
                    f(i, &self.chunks[i as usize]);
                }
            }
        }
    }
}

/// Where the moving (driven) contour is placed for one pose: turned by
/// `angle` about its origin and moved by `shift`; only its elements within
/// `size` of `at` (own frame) take part.
#[derive(Debug, Clone, Copy)]
struct Pose {
    at: P,
    size: f64,
    angle: f64,
    sin_cos: (f64, f64),
    shift: P,
}

impl Pose {
    fn place(&self, p: P) -> P {
        let (s, c) = self.sin_cos;
        [
            self.shift[0] + c * p[0] - s * p[1],
            self.shift[1] + s * p[0] + c * p[1],
        ]
    }
}

/// A chunk of the moving contour placed for the pose; its elements are
/// placed only when a query first needs them.
#[derive(Debug, Clone, Copy)]
struct PlacedChunk {
    source: u32,
    capsule: Capsule,
    bound: (P, f64),
    /// Range of its placed elements in `Moving::elements`, once placed.
    placed: Option<(u32, u32)>,
}

/// The moving contour's part near the window, for one pose.
struct Moving {
    pose: Pose,
    chunks: Vec<PlacedChunk>,
    elements: Vec<Element>,
}

impl Moving {
    fn new() -> Self {
        Moving {
            pose: Pose {
                at: [0.0; 2],
                size: 0.0,
                angle: 0.0,
                sin_cos: (0.0, 1.0),
                shift: [0.0; 2],
            },
            chunks: Vec::new(),
            elements: Vec::new(),
        }
    }

    /// Place the chunks of `contour` that can hold elements within the
    /// pose's window.
    fn place(&mut self, contour: &Contour, pose: Pose, seen: &mut Seen) {
        self.pose = pose;
        self.chunks.clear();
        self.elements.clear();
        let chunks = &mut self.chunks;
        contour.visit(pose.at, pose.size, seen, |i, chunk| {
            if norm(sub(chunk.bound.0, pose.at)) <= pose.size + chunk.bound.1 {
                let capsule = Capsule {
                    a: pose.place(chunk.capsule.a),
                    b: pose.place(chunk.capsule.b),
                    thick: chunk.capsule.thick,
                };
                chunks.push(PlacedChunk {
                    source: i,
                    capsule,
                    bound: (pose.place(chunk.bound.0), chunk.bound.1),
                    placed: None,
                });
            }
        });
    }

    /// The placed elements of chunk k (those within the window), placing
    /// them on first use.
    fn elements_of(&mut self, k: usize, contour: &Contour) -> (u32, u32) {
        if let Some(range) = self.chunks[k].placed {
            return range;
        }
        let pose = self.pose;
        let chunk = &contour.chunks[self.chunks[k].source as usize];
        let from = self.elements.len() as u32;
        for e in &contour.elements[chunk.first as usize..chunk.end as usize] {
            if norm(sub(e.bound.0, pose.at)) <= pose.size + e.bound.1 {
                self.elements
                    .push(e.placed(pose.angle, pose.sin_cos, pose.shift));
            }
        }
        let range = (from, self.elements.len() as u32);
        self.chunks[k].placed = Some(range);
        range
    }
}

/// Per-thread buffers of a simulation.
struct Scratch {
    seen_drive: Seen,
    seen_driven: Seen,
    moving: Moving,
    /// Fixed chunks near the moving chunk being examined.
    hits: Vec<u32>,
    found: Vec<(f64, P)>,
    /// The (moving, fixed) element pair of each event in `found`.
    found_pairs: Vec<(u32, u32)>,
    /// The last first-contact rotation found each way (forward, back): the
    /// next pose's search starts just beyond it (poses of one thread are
    /// consecutive; the result does not depend on where a search starts).
    last_gap: [f64; 2],
    /// Per side, the (moving, fixed) element pair of the first contact.
    contact_pair: [Option<(u32, u32)>; 2],
    /// Smallest and largest radius of the drive gear near this pose's
    /// window.
    drive_reach: (f64, f64),
    /// Candidate (moving, fixed) element pairs of this pose, complete for
    /// searches up to `pairs_cover` rad (negative: none collected).
    pairs: Vec<(u32, u32)>,
    pairs_cover: f64,
}

impl Scratch {
    fn new(drive: &Contour, driven: &Contour) -> Self {
        Scratch {
            seen_drive: Seen::new(drive.chunks.len()),
            seen_driven: Seen::new(driven.chunks.len()),
            moving: Moving::new(),
            hits: Vec::new(),
            found: Vec::new(),
            found_pairs: Vec::new(),
            last_gap: [f64::NAN; 2],
            contact_pair: [None; 2],
            drive_reach: (0.0, f64::INFINITY),
            pairs: Vec::new(),
            pairs_cover: -1.0,
        }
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

/// All contact events as the moving elements turn about c with `sense`
/// against the `fixed` ones: (rotation, contact point).
fn events(
    driven: &Contour,
    fixed: &Contour,
    scratch: &mut Scratch,
    (c, sense, limit): (P, f64, f64),
) {
    let tan_limit = if limit < 1.0 {
        limit.tan()
    } else {
        f64::INFINITY
    };
    let (found, found_pairs) = (&mut scratch.found, &mut scratch.found_pairs);
    found.clear();
    found_pairs.clear();
    let pairs = (limit <= scratch.pairs_cover).then_some(scratch.pairs.as_slice());
    candidates(
        (&mut scratch.moving, driven),
        fixed,
        (&mut scratch.seen_drive, &mut scratch.hits),
        pairs,
        (turning_reach(c, limit), scratch.drive_reach),
        |(mi, m), (fi, f)| {
            let before = found.len();
            pair_events(m, f, (c, sense, limit, tan_limit), found);
            found_pairs.extend(std::iter::repeat_n((mi, fi), found.len() - before));
        },
    );
}

/// Whether something in the circle `bound`, moving at most `reach`, stays
/// outside the band of radii `fixed` (about the origin, the fixed gear's
/// centre) where the fixed elements lie: then it can touch none of them.
fn beyond(bound: (P, f64), reach: f64, (inner, outer): (f64, f64)) -> bool {
    let d = norm(bound.0);
    d - bound.1 - reach > outer || d + bound.1 + reach < inner
}

/// How far anything inside a bounding circle moves when turned by `limit`
/// about c (its farthest point's arc, plus rounding).
fn turning_reach(c: P, limit: f64) -> impl Fn((P, f64)) -> f64 {
    move |bound: (P, f64)| (norm(sub(bound.0, c)) + bound.1) * limit + 1e-9
}

/// Call `each` with every (moving, fixed) element pair that comes within
/// `reach_of(bound)` of each other, for the moving element's or chunk's
/// bounding circle: from `pairs` when given (collected for at least this
/// reach), else chunk by chunk: a moving chunk's fixed
/// neighbours from the grid, kept when the capsules come within reach, then
/// the chunk's elements against the kept chunks' elements.
fn candidates(
    (moving, source): (&mut Moving, &Contour),
    fixed: &Contour,
    (seen, hits): (&mut Seen, &mut Vec<u32>),
    pairs: Option<&[(u32, u32)]>,
    (reach_of, fixed_reach): (impl Fn((P, f64)) -> f64, (f64, f64)),
    mut each: impl FnMut((u32, &Element), (u32, &Element)),
) {
    if let Some(pairs) = pairs {
        for &(mi, fi) in pairs {
            let (m, f) = (&moving.elements[mi as usize], &fixed.elements[fi as usize]);
            if m.near(f, reach_of(m.bound)) {
                each((mi, m), (fi, f));
            }
        }
        return;
    }
    for k in 0..moving.chunks.len() {
        let chunk = moving.chunks[k];
        let reach = reach_of(chunk.bound);
        if beyond(chunk.bound, reach, fixed_reach) {
            continue;
        }
        hits.clear();
        fixed.visit(chunk.bound.0, chunk.bound.1 + reach, seen, |fi, f| {
            if chunk.capsule.near(chunk.bound, &f.capsule, f.bound, reach) {
                hits.push(fi);
            }
        });
        if hits.is_empty() {
            continue;
        }
        let (from, to) = moving.elements_of(k, source);
        for mi in from..to {
            let m = &moving.elements[mi as usize];
            let reach = reach_of(m.bound);
            let own = m.capsule();
            for &h in hits.iter() {
                let f = &fixed.chunks[h as usize];
                if !own.near(m.bound, &f.capsule, f.bound, reach) {
                    continue;
                }
                for fi in f.first..f.end {
                    let e = &fixed.elements[fi as usize];
                    if m.near(e, reach) {
                        each((mi, m), (fi, e));
                    }
                }
            }
        }
    }
}

/// Collect the candidate pairs within a rotation `limit` into the scratch,
/// for the searches and the crossing count of one pose to share.
fn collect_pairs(driven: &Contour, fixed: &Contour, scratch: &mut Scratch, c: P, limit: f64) {
    let mut pairs = std::mem::take(&mut scratch.pairs);
    pairs.clear();
    candidates(
        (&mut scratch.moving, driven),
        fixed,
        (&mut scratch.seen_drive, &mut scratch.hits),
        None,
        (turning_reach(c, limit), scratch.drive_reach),
        |(mi, _), (fi, _)| pairs.push((mi, fi)),
    );
    scratch.pairs = pairs;
    scratch.pairs_cover = limit;
}

/// The contact events of one moving element against one fixed element
/// (kept out of line: the visit loop calling it must stay small).
#[inline(never)]
fn pair_events(
    m: &Element,
    f: &Element,
    (c, sense, limit, tan_limit): (P, f64, f64, f64),
    out: &mut Vec<(f64, P)>,
) {
    let accept = |delta: f64| (-1e-12..=limit).contains(&delta);
    // Vertex p0 of the moving element reaching the fixed element
    // (p1 is the next element's p0).
    for x in f.meet_circle(c, norm(sub(m.p0, c))).iter() {
        if let Some(d) = rotation_within(c, m.p0, x, sense, tan_limit) {
            if accept(d) {
                out.push((d, x));
            }
        }
    }
    // Vertex p0 of the fixed element reached by the moving element
    // (relative motion: the vertex turns the other way).
    for x in m.meet_circle(c, norm(sub(f.p0, c))).iter() {
        if let Some(d) = rotation_within(c, x, f.p0, sense, tan_limit) {
            if accept(d) {
                out.push((d, f.p0));
            }
        }
    }
    match (m.arc, f.arc) {
        (Some((mc, mr, _, _)), Some((fc, fr, _, _))) => {
            for target in [mr + fr, (mr - fr).abs()] {
                for y in circle_circle(c, norm(sub(mc, c)), fc, target).iter() {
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
        for y in circle_line(c, norm(sub(ac, c)), p, dir).iter() {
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

/// Where a side's search starts: a little beyond the last pose's contact
/// `last` (NaN or infinite: none), never below a small floor.
fn start_limit(last: f64, s: &MeshSettings) -> f64 {
    let floor = (s.search / 2500.0).max(4.0 * s.contact_tolerance);
    if last.is_finite() {
        (1.5 * last + 2.0 * s.contact_tolerance).clamp(floor, s.search)
    } else {
        floor
    }
}

fn first_contact(
    driven: &Contour,
    fixed: &Contour,
    scratch: &mut Scratch,
    c: P,
    forward: bool,
    s: &MeshSettings,
) -> (f64, usize) {
    // Forward: the driven gear turns clockwise (sense -1).
    let sense = if forward { -1.0 } else { 1.0 };
    let side = usize::from(!forward);
    // Start a little beyond the last pose's contact and widen the search
    // tenfold until a contact is found (a small limit keeps the candidate
    // pairs few), up to the full search; then make sure every contact
    // within the tolerance of the first is inside the searched rotation.
    let mut limit = start_limit(scratch.last_gap[side], s);
    let mut best;
    loop {
        events(driven, fixed, scratch, (c, sense, limit));
        best = scratch
            .found
            .iter()
            .map(|e| e.0)
            .fold(f64::INFINITY, f64::min);
        if best.is_finite() || limit >= s.search {
            break;
        }
        limit = (limit * 10.0).min(s.search);
    }
    scratch.last_gap[side] = best;
    scratch.contact_pair[side] = None;
    if !best.is_finite() {
        return (s.search, 0);
    }
    if best + s.contact_tolerance > limit {
        events(
            driven,
            fixed,
            scratch,
            (c, sense, best + s.contact_tolerance),
        );
    }
    let found = &scratch.found;
    scratch.contact_pair[side] = found
        .iter()
        .position(|e| e.0 == best)
        .map(|i| scratch.found_pairs[i]);
    let mut clusters: Vec<P> = Vec::new();
    for (d, x) in found.iter() {
        if *d <= best + s.contact_tolerance
            && clusters.iter().all(|q| norm(sub(*q, *x)) > s.cluster)
        {
            clusters.push(*x);
        }
    }
    (best, clusters.len())
}

/// Proper crossings between the placed moving elements of `driven` and
/// the contour `b`.
fn crossings(driven: &Contour, b: &Contour, scratch: &mut Scratch) -> usize {
    let mut count = 0;
    let pairs = (scratch.pairs_cover >= 0.0).then_some(scratch.pairs.as_slice());
    candidates(
        (&mut scratch.moving, driven),
        b,
        (&mut scratch.seen_drive, &mut scratch.hits),
        pairs,
        (turning_reach([0.0; 2], 0.0), scratch.drive_reach),
        |(_, e), (_, f)| {
            let points = meeting_points(e, f);
            let interior = |el: &Element, x: P| {
                el.contains(x) && norm(sub(x, el.p0)) > 1e-9 && norm(sub(x, el.p1)) > 1e-9
            };
            count += points
                .iter()
                .filter(|x| interior(e, *x) && interior(f, *x))
                .count();
        },
    );
    count
}

/// The smallest distance between the placed moving elements of `driven`
/// and the contour `fixed`, turned `gap` (rad, either way) short of their
/// first contact: a point moving on an arc of radius R through `gap` ends
/// at most gap R from where it started, so the clearance is at most gap
/// times the farthest moving point's radius, and at most the distance of
/// either side's first-contact pair; pairs farther apart than the bound
/// (shrunk to the best distance found) cannot hold the minimum and are
/// skipped.
fn clearance(driven: &Contour, fixed: &Contour, scratch: &mut Scratch, c: P, gap: f64) -> f64 {
    let farthest = scratch
        .moving
        .chunks
        .iter()
        .map(|k| norm(sub(k.bound.0, c)) + k.bound.1)
        .fold(0.0, f64::max);
    // The bound shrinks to the smallest distance found so far, so later
    // pairs farther apart than that are skipped.
    let bound = scratch
        .contact_pair
        .iter()
        .flatten()
        .map(|&(mi, fi)| {
            element_distance(
                &scratch.moving.elements[mi as usize],
                &fixed.elements[fi as usize],
            )
        })
        .fold(gap * farthest, f64::min);
    let within = std::cell::Cell::new(bound + 1e-9);
    let mut nearest = f64::INFINITY;
    candidates(
        (&mut scratch.moving, driven),
        fixed,
        (&mut scratch.seen_drive, &mut scratch.hits),
        None,
        (|_| within.get(), scratch.drive_reach),
        |(_, m), (_, f)| {
            let d = element_distance(m, f);
            if d < nearest {
                nearest = d;
                within.set(within.get().min(d + 1e-12));
            }
        },
    );
    nearest
}

/// The driven gear's elements near the pitch point at drive angle theta,
/// turned `extra` (clockwise) beyond psi, placed in the drive gear's own
/// frame (all that matters is the relative pose), as `scratch.moving`;
/// returns psi and the driven centre in that frame.
fn placed(
    drive: &Contour,
    driven: &Contour,
    law: &dyn Transmission,
    s: &MeshSettings,
    (theta, extra): (f64, f64),
    scratch: &mut Scratch,
) -> (f64, P) {
    let a = s.center_distance;
    let jet = law.psi(variable(theta));
    let r1 = a * jet.v1 / (1.0 + jet.v1);
    let turn = -(jet.re + extra);
    // The pitch point (r1, 0) of the assembly in the driven gear's frame.
    let driven_at = [-(a - r1) * turn.cos(), (a - r1) * turn.sin()];
    // Assembly to drive frame: turn by -theta.
    let centre = [a * theta.cos(), -a * theta.sin()];
    let angle = turn - theta;
    let pose = Pose {
        at: driven_at,
        size: s.window,
        angle,
        sin_cos: angle.sin_cos(),
        shift: centre,
    };
    scratch.moving.place(driven, pose, &mut scratch.seen_driven);
    // Drive material a moving element can reach lies within twice the
    // window plus the largest sweep of the pitch point's surroundings.
    let drive_at = [r1 * theta.cos(), -r1 * theta.sin()];
    let around = 2.0 * s.window + (a + s.window) * s.search;
    scratch.drive_reach = drive.radii_within(drive_at, around);
    (jet.re, centre)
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
    /// Smallest distance between the outlines at the start pose, mm (0
    /// where they cross; NaN when not measured).
    pub clearance: f64,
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
    let (lo, hi) = s.theta_range;
    (0..s.steps)
        .into_par_iter()
        .map_init(
            || Scratch::new(drive, driven),
            |scratch, i| {
                let theta = lo + (hi - lo) * i as f64 / (s.steps - 1) as f64;
                let (psi, c) = placed(drive, driven, law, s, (theta, start), scratch);
                // Both sides and the crossings share one pass over the grid.
                scratch.pairs_cover = -1.0;
                if sides == Sides::All {
                    let cover = start_limit(scratch.last_gap[0], s)
                        .max(start_limit(scratch.last_gap[1], s));
                    collect_pairs(driven, drive, scratch, c, cover);
                }
                let skipped = (f64::NAN, 0);
                let (gap_forward, contacts_forward) = if sides == Sides::Back {
                    skipped
                } else {
                    first_contact(driven, drive, scratch, c, true, s)
                };
                let (gap_back, contacts_back) = if sides == Sides::Forward {
                    skipped
                } else {
                    first_contact(driven, drive, scratch, c, false, s)
                };
                let (crossings, clearance) = if sides == Sides::All {
                    let crossings = crossings(driven, drive, scratch);
                    let gap = gap_forward.min(gap_back);
                    let clearance = if crossings > 0 {
                        0.0
                    } else {
                        clearance(driven, drive, scratch, c, gap)
                    };
                    (crossings, clearance)
                } else {
                    (0, f64::NAN)
                };
                Contact {
                    theta,
                    psi,
                    forward: psi + start + gap_forward,
                    back: psi + start - gap_back,
                    contacts_forward,
                    contacts_back,
                    crossings,
                    clearance,
                }
            },
        )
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
    let mut scratch = Scratch::new(drive, driven);
    placed(drive, driven, law, s, (theta, extra), &mut scratch);
    crossings(driven, drive, &mut scratch) > 0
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
