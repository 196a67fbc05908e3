//! Contact events between the placed driven contour and the fixed one:
//! candidate pairs, the exact rotation to first contact, crossings and the
//! smallest clearance.

use super::element::{element_distance, meeting_points, Element};
use super::index::{Contour, Seen};
use super::MeshSettings;
use crate::gears::transmission::Transmission;
use crate::geometry::intersect::{circle_circle, circle_line, Capsule};
use crate::geometry::vec2::{cross, dot, norm, rotate_about, sub, Point as P};
use crate::math::jet::variable;
use crate::math::tol::{
    ANGLE_ROUNDING, BOUND_MARGIN, LENGTH_ROUNDING, RELATIVE_ROUNDING, SAME_POINT,
};

/// Where the moving (driven) contour is placed for one pose: turned by
/// `angle` about its origin and moved by `shift`; only its elements within
/// `size` of `at` (own frame) take part.
#[derive(Debug, Clone, Copy)]
pub(super) struct Pose {
    pub(super) at: P,
    pub(super) size: f64,
    pub(super) angle: f64,
    pub(super) sin_cos: (f64, f64),
    pub(super) shift: P,
}

impl Pose {
    pub(super) fn place(&self, p: P) -> P {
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
pub(super) struct PlacedChunk {
    pub(super) source: u32,
    pub(super) capsule: Capsule,
    pub(super) bound: (P, f64),
    /// Range of its placed elements in `Moving::elements`, once placed.
    pub(super) placed: Option<(u32, u32)>,
}

/// The moving contour's part near the window, for one pose.
pub(super) struct Moving {
    pub(super) pose: Pose,
    pub(super) chunks: Vec<PlacedChunk>,
    pub(super) elements: Vec<Element>,
}

impl Moving {
    pub(super) fn new() -> Self {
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
    pub(super) fn place(&mut self, contour: &Contour, pose: Pose, seen: &mut Seen) {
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
    pub(super) fn elements_of(&mut self, k: usize, contour: &Contour) -> (u32, u32) {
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
pub(super) struct Scratch {
    pub(super) seen_drive: Seen,
    pub(super) seen_driven: Seen,
    pub(super) moving: Moving,
    /// Fixed chunks near the moving chunk being examined.
    pub(super) hits: Vec<u32>,
    pub(super) found: Vec<(f64, P)>,
    /// The (moving, fixed) element pair of each event in `found`.
    pub(super) found_pairs: Vec<(u32, u32)>,
    /// The last first-contact rotation found each way (forward, back): the
    /// next pose's search starts just beyond it (poses of one thread are
    /// consecutive; the result does not depend on where a search starts).
    pub(super) last_gap: [f64; 2],
    /// Per side, the (moving, fixed) element pair of the first contact.
    pub(super) contact_pair: [Option<(u32, u32)>; 2],
    /// Smallest and largest radius of the drive gear near this pose's
    /// window.
    pub(super) drive_reach: (f64, f64),
    /// Candidate (moving, fixed) element pairs of this pose, complete for
    /// searches up to `pairs_cover` rad (negative: none collected).
    pub(super) pairs: Vec<(u32, u32)>,
    pub(super) pairs_cover: f64,
}

impl Scratch {
    pub(super) fn new(drive: &Contour, driven: &Contour) -> Self {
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
pub(super) fn rotation(c: P, from: P, to: P, sense: f64) -> f64 {
    let (u, v) = (sub(from, c), sub(to, c));
    sense * cross(u, v).atan2(dot(u, v))
}

/// [`rotation`], or None when it certainly lies outside [-1e-11, limit]
/// (`tan_limit` = tan(limit), infinite for no pre-test): a cheap test on
/// the cross and dot products before the arctangent. The caller still
/// applies its exact window to what is returned.
pub(super) fn rotation_within(c: P, from: P, to: P, sense: f64, tan_limit: f64) -> Option<f64> {
    let (u, v) = (sub(from, c), sub(to, c));
    let (y, x) = (sense * cross(u, v), dot(u, v));
    if tan_limit.is_finite()
        && (x <= 0.0 || y > x * tan_limit * (1.0 + RELATIVE_ROUNDING) + 1e-300 || y < -x * 1e-11)
    {
        return None;
    }
    Some(rotation(c, from, to, sense))
}

/// All contact events as the moving elements turn about c with `sense`
/// against the `fixed` ones: (rotation, contact point).
pub(super) fn events(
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
pub(super) fn beyond(bound: (P, f64), reach: f64, (inner, outer): (f64, f64)) -> bool {
    let d = norm(bound.0);
    d - bound.1 - reach > outer || d + bound.1 + reach < inner
}

/// How far anything inside a bounding circle moves when turned by `limit`
/// about c (its farthest point's arc, plus rounding).
pub(super) fn turning_reach(c: P, limit: f64) -> impl Fn((P, f64)) -> f64 {
    move |bound: (P, f64)| (norm(sub(bound.0, c)) + bound.1) * limit + BOUND_MARGIN
}

/// Call `each` with every (moving, fixed) element pair that comes within
/// `reach_of(bound)` of each other, for the moving element's or chunk's
/// bounding circle: from `pairs` when given (collected for at least this
/// reach), else chunk by chunk: a moving chunk's fixed
/// neighbours from the grid, kept when the capsules come within reach, then
/// the chunk's elements against the kept chunks' elements.
pub(super) fn candidates(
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
pub(super) fn collect_pairs(
    driven: &Contour,
    fixed: &Contour,
    scratch: &mut Scratch,
    c: P,
    limit: f64,
) {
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
pub(super) fn pair_events(
    m: &Element,
    f: &Element,
    (c, sense, limit, tan_limit): (P, f64, f64, f64),
    out: &mut Vec<(f64, P)>,
) {
    let accept = |delta: f64| (-ANGLE_ROUNDING..=limit).contains(&delta);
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
                        if (norm(sub(t, y)) - mr).abs() > RELATIVE_ROUNDING * (1.0 + mr) {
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
pub(super) fn arc_line(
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
pub(super) fn start_limit(last: f64, s: &MeshSettings) -> f64 {
    let floor = (s.search / 2500.0).max(4.0 * s.contact_tolerance);
    if last.is_finite() {
        (1.5 * last + 2.0 * s.contact_tolerance).clamp(floor, s.search)
    } else {
        floor
    }
}

pub(super) fn first_contact(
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
pub(super) fn crossings(driven: &Contour, b: &Contour, scratch: &mut Scratch) -> usize {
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
                el.contains(x)
                    && norm(sub(x, el.p0)) > SAME_POINT
                    && norm(sub(x, el.p1)) > SAME_POINT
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
pub(super) fn clearance(
    driven: &Contour,
    fixed: &Contour,
    scratch: &mut Scratch,
    c: P,
    gap: f64,
) -> f64 {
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
    let within = std::cell::Cell::new(bound + BOUND_MARGIN);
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
                within.set(within.get().min(d + LENGTH_ROUNDING));
            }
        },
    );
    nearest
}

/// The driven gear's elements near the pitch point at drive angle theta,
/// turned `extra` (clockwise) beyond psi, placed in the drive gear's own
/// frame (all that matters is the relative pose), as `scratch.moving`;
/// returns psi and the driven centre in that frame.
pub(super) fn placed(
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
