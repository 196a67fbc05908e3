//! The cut simulated: the tool's real outline placed at every row of the
//! program (in the work frame, from the axis values alone), and the
//! material left measured at points of the outline ackerforge writes.
//!
//! At an outline point Q the deviation is the smallest signed distance
//! from Q to the tool over the rows: positive, Q was never reached and
//! that much stock is left (the distance to the swept region, exactly);
//! negative, some row cut into the outline (a gouge, its depth at least
//! that). Points of the tip curve (the blank, not cut by the gear tool)
//! and of the body and end faces are not measured.

use super::program::{Method, Program};
use super::tool::{RackTool, ShaperCutter};
use super::{MachiningError, WorkGear};
use crate::gears::noncircular::teeth::Generator;
use crate::geometry::arcfit::{point_on_segment, BulgePolyline};
use crate::geometry::vec2::{norm, sub, Point};
use rayon::prelude::*;

/// Points within this of the tip curve (mm) are taken as the blank's tip
/// land: the outline's arc fit lies up to its tolerance (at most 0.1 um in
/// the designs) inside the tip curve, and the hob's root line is a bottom
/// clearance away from it.
const TIP_LAND: f64 = 1e-3;

/// The tool that ran the program.
#[derive(Debug, Clone, Copy)]
pub enum Cutter<'a> {
    /// The hob's generating rack.
    Hob(&'a RackTool),
    /// The shaper cutter.
    Shaper(&'a ShaperCutter),
}

/// Part of a tooth space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Zone {
    /// Working flank (above the end of the rack's straight flank).
    Flank,
    /// Root fillet and root.
    Fillet,
}

/// The deviation at one outline point.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct DeviationSample {
    /// Distance along the outline from its first vertex, mm.
    pub along_mm: f64,
    /// Arc position of the point's foot on the pitch curve, mm.
    pub arc_mm: f64,
    /// The outline point, work frame, mm.
    pub point: Point,
    /// Tooth-space index.
    pub space: i64,
    /// Flank or fillet.
    pub zone: Zone,
    /// Stock left (positive) or gouge (negative), mm.
    pub deviation_mm: f64,
}

/// The simulated cut against the outline.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CutCheck {
    /// Every measured point, in outline order.
    pub samples: Vec<DeviationSample>,
    /// Largest stock left on a flank, mm.
    pub flank_stock_mm: f64,
    /// Deepest gouge of a flank (largest -deviation, 0 if none), mm.
    pub flank_gouge_mm: f64,
    /// Largest stock left in a fillet or root, mm.
    pub fillet_stock_mm: f64,
    /// Deepest gouge of a fillet or root, mm.
    pub fillet_gouge_mm: f64,
    /// Outline points not cut by the gear tool (tip curve, body, end faces).
    pub unmeasured: usize,
    /// Depth below the pitch curve, measured as the rack's straight flank
    /// reaches it (mm), down to which the tool's own flank generates the
    /// outline's flank: the rack's straight-flank depth for the hob, the
    /// contact of the cutter's form point for the shaper (the shallower of
    /// its two flanks). Below it the tool's tip rounding generates its own
    /// fillet and the points count as fillet.
    pub form_depth_mm: f64,
}

impl CutCheck {
    /// Whether the flanks are within `tolerance` both ways and nothing is
    /// gouged deeper than `tolerance`.
    pub fn passes(&self, tolerance: f64) -> bool {
        self.flank_stock_mm <= tolerance
            && self.flank_gouge_mm <= tolerance
            && self.fillet_gouge_mm <= tolerance
    }
}

/// The tool's placement at every row: the affine map from the work frame
/// to the tool's frame (rack (u, v) or cutter-centred), z = M q + t, from
/// the axis values alone; and how far a work point's image can move over
/// a run of rows.
///
/// Between rows i and i + 1 the image of q moves by D q + d (D the
/// difference of the rows' M, d of their t). With c_i the work point that
/// D c_i + d = 0 (the motion's centre, near the pitch point) the move is
/// at most |D| |q - c_i| + e_i (e_i the residual |D c_i + d|, rounding),
/// and |q - c_i| is at most |q - c_a| plus the centres' path from row a.
/// Summed over the rows, with prefix sums, the bound of the path from row
/// a to any row costs a few operations: [`Self::path`].
struct Placements {
    /// Per row: M (row-major) and t.
    maps: Vec<([f64; 4], Point)>,
    /// Per row i: the motion's centre c_i to row i + 1 (the last row's is
    /// the one before it's).
    centres: Vec<Point>,
    /// Prefix sums over the rows before k: W_k of |D_i|, G_k of |c_{i+1} -
    /// c_i|, Q_k of |D_i| G_i, E_k of e_i.
    sums: Vec<[f64; 4]>,
}

/// Relative and absolute allowance added to a path bound for the rounding
/// of the placements and of the sums, mm.
const PATH_ROUNDING: (f64, f64) = (1e-9, 1e-9);

impl Placements {
    fn new(program: &Program, cutter: Cutter<'_>) -> Self {
        let h = program.handedness;
        let maps = program
            .rows
            .iter()
            .map(|r| {
                // Machine coordinates m = R(c) q.
                let (sc, cc) = r.c.sin_cos();
                match cutter {
                    Cutter::Hob(_) => {
                        // v = m0 - (x - r_hob); u = h (m1 - y) - lead b / 2 pi.
                        let m = [h * sc, h * cc, cc, -sc];
                        let t = [
                            -h * r.y - program.lead_mm * r.b / std::f64::consts::TAU,
                            -(r.x - program.tool_pitch_radius_mm),
                        ];
                        (m, t)
                    }
                    Cutter::Shaper(_) => {
                        // d = m - (x, 0); z = (d.e1, d.e2), e1 = (cos b,
                        // sin b), e2 = h (-sin b, cos b).
                        let (sb, cb) = r.b.sin_cos();
                        let e1 = [cb, sb];
                        let e2 = [-sb * h, cb * h];
                        // d.e = (R(c) q).e - x e[0] = q.(R(-c) e) - x e[0].
                        let back = |e: Point| [cc * e[0] + sc * e[1], -sc * e[0] + cc * e[1]];
                        let (a, b) = (back(e1), back(e2));
                        ([a[0], a[1], b[0], b[1]], [-r.x * e1[0], -r.x * e2[0]])
                    }
                }
            })
            .collect();
        Self::with_motion(maps)
    }

    /// The placements `maps` with their motion bounds.
    fn with_motion(maps: Vec<([f64; 4], Point)>) -> Self {
        let n = maps.len();
        let mut centres: Vec<Point> = Vec::with_capacity(n);
        let mut steps: Vec<(f64, f64)> = Vec::with_capacity(n);
        for i in 0..n.saturating_sub(1) {
            let ((m0, t0), (m1, t1)) = (&maps[i], &maps[i + 1]);
            let dm = [m1[0] - m0[0], m1[1] - m0[1], m1[2] - m0[2], m1[3] - m0[3]];
            let dt = sub(*t1, *t0);
            // Spectral norm of D.
            let frobenius = dm.iter().map(|x| x * x).sum::<f64>();
            let det = dm[0] * dm[3] - dm[1] * dm[2];
            let spread = (frobenius * frobenius - 4.0 * det * det).max(0.0).sqrt();
            let size = ((frobenius + spread) / 2.0).sqrt();
            let previous = centres.last().copied().unwrap_or([0.0, 0.0]);
            let centre = if det.abs() > 1e-24 {
                [
                    -(dm[3] * dt[0] - dm[1] * dt[1]) / det,
                    -(-dm[2] * dt[0] + dm[0] * dt[1]) / det,
                ]
            } else {
                previous
            };
            let residual = [
                dm[0] * centre[0] + dm[1] * centre[1] + dt[0],
                dm[2] * centre[0] + dm[3] * centre[1] + dt[1],
            ];
            centres.push(centre);
            steps.push((size, norm(residual)));
        }
        if let Some(&c) = centres.last() {
            centres.push(c);
        } else {
            centres.resize(n, [0.0, 0.0]);
        }
        let mut sums = Vec::with_capacity(n);
        let mut acc = [0.0; 4];
        for i in 0..n {
            sums.push(acc);
            if let Some(&(size, residual)) = steps.get(i) {
                acc[3] += residual;
                acc[0] += size;
                acc[2] += size * acc[1];
                acc[1] += norm(sub(centres[i + 1], centres[i]));
            }
        }
        Placements {
            maps,
            centres,
            sums,
        }
    }

    /// A bound of how far the image of work point `q` moves from row `a`
    /// to row `k` (along the rows between), `r` = |q - c_a|.
    fn path(&self, a: usize, k: usize, r: f64) -> f64 {
        let (sa, sk) = (&self.sums[a], &self.sums[k]);
        let raw = if k >= a {
            // Rows a..k: |q - c_i| <= r + G_i - G_a.
            (r - sa[1]) * (sk[0] - sa[0]) + (sk[2] - sa[2]) + (sk[3] - sa[3])
        } else {
            // Rows k..a: |q - c_i| <= r + G_a - G_i.
            (r + sa[1]) * (sa[0] - sk[0]) - (sa[2] - sk[2]) + (sa[3] - sk[3])
        };
        raw.max(0.0) * (1.0 + PATH_ROUNDING.0) + PATH_ROUNDING.1
    }

    /// Work point `q` in the tool frame of row `i`.
    fn at(&self, i: usize, q: Point) -> Point {
        let (m, t) = &self.maps[i];
        [
            m[0] * q[0] + m[1] * q[1] + t[0],
            m[2] * q[0] + m[3] * q[1] + t[1],
        ]
    }
}

/// A cheap lower bound of the tool's signed distance at `z`: the distance
/// outside the shaper's tip circle, or below the rack's tip line (the body
/// lies inside, above).
fn lower_bound(cutter: Cutter<'_>, z: Point) -> f64 {
    match cutter {
        Cutter::Hob(rack) => rack.tip_line() - z[1],
        Cutter::Shaper(shaper) => norm(z) - shaper.tip_circle,
    }
}

/// The tool's signed distance at tool-frame point `z` when it may lie
/// below `best`, else a lower bound of it not below `best`; whether the
/// value is the distance comes second.
fn distance_below(cutter: Cutter<'_>, z: Point, best: f64) -> (f64, bool) {
    match cutter {
        Cutter::Hob(rack) => rack.distance_below(z[0], z[1], best),
        Cutter::Shaper(shaper) => shaper.distance_below(z, best),
    }
}

/// Points of `outline` in order, at most `spacing` mm apart, with their
/// distance along it.
fn outline_points(outline: &BulgePolyline, spacing: f64) -> Vec<(f64, Point)> {
    let n = outline.points.len();
    let mut points = Vec::new();
    let mut along = 0.0;
    for i in 0..n {
        let (a, b) = (outline.points[i], outline.points[(i + 1) % n]);
        let pieces = (norm(sub(b, a)) / spacing).ceil().clamp(1.0, 10_000.0) as usize;
        let mut prev = a;
        for k in 0..pieces {
            let q = point_on_segment(a, b, outline.bulges[i], k as f64 / pieces as f64);
            along += norm(sub(q, prev));
            prev = q;
            points.push((along, q));
        }
    }
    points
}

/// Depth below the pitch curve (as the rack's straight flank reaches it)
/// down to which `cutter`'s own flanks generate the work's flanks, (+u,
/// -u), mm: the rack's straight flank for the hob; for the shaper the
/// contact of each flank's form point, at its reach along the line of
/// action times sin(alpha), never deeper than the rack's straight flank
/// (the outline's involute ends there).
fn form_depths(rack: &crate::gears::rack::BasicRack, cutter: Cutter<'_>) -> (f64, f64) {
    let straight = rack.straight_flank_depth();
    match cutter {
        Cutter::Hob(_) => (straight, straight),
        Cutter::Shaper(shaper) => {
            let (plus, minus) = shaper.form_reach();
            let sa = rack.pressure_angle.sin();
            ((plus * sa).min(straight), (minus * sa).min(straight))
        }
    }
}

/// Where a point's foot on the pitch curve falls: its tooth space and
/// whether it lies on the flank or in the fillet.
struct SpaceZones {
    /// Arc position of space 0's centre, mm.
    offset: f64,
    /// Pitch, mm.
    pitch: f64,
    /// First space cut.
    first: i64,
    /// Height of each space's flank/fillet junction, (+u side, -u side).
    junction: Vec<(f64, f64)>,
}

impl SpaceZones {
    /// The zones of every space cut, the flanks generated down to
    /// `depths` (+u, -u) below the pitch line (rack-equivalent, mm).
    fn new(
        work: &WorkGear<'_, '_>,
        generator: &Generator<'_, '_>,
        first_centre: f64,
        depths: (f64, f64),
    ) -> Self {
        let pitch = work.rack.pitch();
        let offset = first_centre - work.spaces.0 as f64 * pitch;
        let cutter_tooth = generator.cutter();
        // The rack profile parameter of the straight-flank point at a
        // depth: v = top - w cos(alpha), the shift carried as the
        // generator carries it.
        let top = work.rack.addendum * work.rack.module;
        let ca = work.rack.pressure_angle.cos();
        let flank = cutter_tooth.flank_length();
        let w_of = |depth: f64| ((top + depth + work.shift) / ca).min(flank);
        let (w_plus, w_minus) = (w_of(depths.0), w_of(depths.1));
        let junction = (work.spaces.0..=work.spaces.1)
            .map(|k| {
                let centre = offset + k as f64 * pitch;
                let h = |w: f64| generator.height(generator.space_point(k, w), centre).0;
                (h(w_plus), h(cutter_tooth.length() - w_minus))
            })
            .collect();
        SpaceZones {
            offset,
            pitch,
            first: work.spaces.0,
            junction,
        }
    }

    /// The space and zone of a point at `height` above the pitch curve
    /// whose foot lies at arc position `foot`.
    fn locate(&self, foot: f64, height: f64) -> (i64, Zone) {
        let k = ((foot - self.offset) / self.pitch).round() as i64;
        let index = (k - self.first).clamp(0, self.junction.len() as i64 - 1) as usize;
        let centre = self.offset + k as f64 * self.pitch;
        let (plus, minus) = self.junction[index];
        let limit = if foot >= centre { plus } else { minus };
        let zone = if height >= limit {
            Zone::Flank
        } else {
            Zone::Fillet
        };
        (k, zone)
    }
}

/// The smallest signed tool distance at work point `q` over the rows
/// within `window` mm of roll of its foot at arc position `foot`, and the
/// row where it is found.
///
/// Exact, with most rows skipped unevaluated: the signed distance is
/// 1-Lipschitz in the tool frame, so a row whose tool-frame image of `q`
/// lies z away from that of the last row evaluated in the same sweep
/// (distance d there, or a lower bound of it) is at least d - z from the
/// tool; rows whose bounded path from that row ([`Placements::path`]) is
/// at most d - best are jumped over without placing `q`; the others are
/// bounded by the tool's outer bound and then its grid bound, and
/// measured (from the pieces the grid cell lists) only when those do not
/// reach the smallest distance found so far. The walk starts at `start`
/// (a row near the contact, such as the previous outline point's: the
/// smallest distance found early lets the bounds skip the most rows) or,
/// without one, at the row of the foot, and goes outwards both ways.
fn deviation(
    program: &Program,
    placements: &Placements,
    cutter: Cutter<'_>,
    q: Point,
    (foot, window): (f64, f64),
    start: Option<usize>,
) -> (f64, usize) {
    let (roll0, step) = (program.rows[0].roll_mm, program.step_mm);
    let last = program.rows.len() - 1;
    let from = (((foot - window - roll0) / step).floor().max(0.0)) as usize;
    let to = ((((foot + window - roll0) / step).ceil()) as usize).min(last);
    let near = start
        .unwrap_or_else(|| ((foot - roll0) / step).round().max(0.0) as usize)
        .clamp(from, to);
    let mut best = f64::INFINITY;
    let mut at = near;
    // From row `first` to row `end` (inclusive) one way.
    let mut sweep = |first: usize, end: usize| {
        let forward = end >= first;
        // Row indices as i64: the backward walk steps below 0.
        let (first, end) = (first as i64, end as i64);
        let beyond = |i: i64| if forward { i > end } else { i < end };
        let next = |i: i64, k: i64| if forward { i + k } else { i - k };
        // The last row evaluated: index, its image, a lower bound of the
        // distance there (or the distance), |q - its motion centre|.
        let mut anchor: Option<(i64, Point, f64, f64)> = None;
        let mut i = first;
        while !beyond(i) {
            if let Some((a, _, da, r)) = anchor {
                // Rows whose path from the anchor is at most da - best
                // cannot be nearer than the best: jump over them
                // (galloping, then halving).
                let budget = da - best;
                let skippable = |k: i64| placements.path(a as usize, k as usize, r) <= budget;
                if skippable(i) {
                    let mut good = i;
                    let mut stride = 1;
                    let mut bad = loop {
                        let k = next(good, stride);
                        if beyond(k) {
                            break next(end, 1);
                        }
                        if !skippable(k) {
                            break k;
                        }
                        good = k;
                        stride *= 2;
                    };
                    while (bad - good).abs() > 1 {
                        let mid = next(good, (bad - good).abs() / 2);
                        if skippable(mid) {
                            good = mid;
                        } else {
                            bad = mid;
                        }
                    }
                    i = bad;
                    if beyond(i) {
                        break;
                    }
                }
            }
            let row = i as usize;
            let z = placements.at(row, q);
            let outer = lower_bound(cutter, z);
            let mut bound = outer;
            if let Some((_, za, da, _)) = anchor {
                bound = bound.max(da - norm(sub(z, za)));
            }
            if bound >= best {
                if bound == outer {
                    anchor = Some((i, z, outer, norm(sub(q, placements.centres[row]))));
                }
                i = next(i, 1);
                continue;
            }
            // The distance or a bound of it holds at z, so it anchors the
            // next rows too.
            let (d, exact) = distance_below(cutter, z, best);
            if exact && d < best {
                (best, at) = (d, row);
            }
            anchor = Some((i, z, d, norm(sub(q, placements.centres[row]))));
            i = next(i, 1);
        }
    };
    sweep(near, to);
    if near > from {
        sweep(near - 1, from);
    }
    (best, at)
}

/// One measured outline point: where it is, its foot on the pitch curve.
#[derive(Debug, Clone, Copy)]
struct OutlinePoint {
    along: f64,
    q: Point,
    foot: f64,
    height: f64,
}

/// The outline points a simulated cut measures, with their feet on the
/// pitch curve: what does not depend on the tool, made once per gear and
/// sampling and shared by all its programs.
pub struct OutlineSamples {
    points: Vec<OutlinePoint>,
    unmeasured: usize,
    spacing: f64,
}

/// Outline points handled one after the other (each walk starting at the
/// previous point's contact row); the chunks run in parallel.
const CHUNK: usize = 256;

impl OutlineSamples {
    /// The points of `outline` (the gear's written outline) at most
    /// `spacing` mm apart that the gear tool cuts: those whose foot lies
    /// on the cut part of the pitch curve, between the root and the tip
    /// land.
    pub fn new(
        work: &WorkGear<'_, '_>,
        outline: &BulgePolyline,
        spacing: f64,
    ) -> Result<Self, MachiningError> {
        if spacing.is_nan() || spacing <= 0.0 {
            return Err(MachiningError::Geometry(
                "the simulation needs a spacing > 0".into(),
            ));
        }
        let generator = work.generator().map_err(MachiningError::Geometry)?;
        let rack = work.rack;
        let p = rack.pitch();
        let (first, last) = work.space_centres();
        let (lo, hi) = (first - p / 2.0, last + p / 2.0);
        let tip = rack.addendum * rack.module + work.shift;
        let root = -rack.dedendum * rack.module + work.shift;
        let all = outline_points(outline, spacing);
        let coarse = Coarse::new(work, (lo, hi), p / 16.0);
        // Consecutive points have their nearest coarse point close
        // together: each chunk's search starts at the previous point's.
        let measured: Vec<Option<OutlinePoint>> = all
            .par_chunks(CHUNK)
            .flat_map_iter(|chunk| {
                let (coarse, generator) = (&coarse, &generator);
                let mut seed = 0;
                chunk.iter().map(move |&(along, q)| {
                    seed = coarse.nearest(q, seed);
                    let (height, foot) = generator.height(q, coarse.points[seed].0);
                    let cut = foot >= lo
                        && foot <= hi
                        && height <= tip - TIP_LAND
                        && height >= root - 1e-3;
                    cut.then_some(OutlinePoint {
                        along,
                        q,
                        foot,
                        height,
                    })
                })
            })
            .collect();
        let unmeasured = measured.iter().filter(|m| m.is_none()).count();
        Ok(OutlineSamples {
            points: measured.into_iter().flatten().collect(),
            unmeasured,
            spacing,
        })
    }
}

/// Points of the pitch curve at equal arc steps, for each outline point's
/// starting guess of its foot: the nearest of them.
struct Coarse {
    points: Vec<(f64, Point)>,
    /// At least the largest distance between consecutive points, mm.
    gap: f64,
}

impl Coarse {
    fn new(work: &WorkGear<'_, '_>, (lo, hi): (f64, f64), step: f64) -> Self {
        let m = ((hi - lo) / step).ceil() as usize;
        let points: Vec<(f64, Point)> = (0..=m)
            .map(|i| {
                let s = lo + (hi - lo) * i as f64 / m as f64;
                (s, work.curve.frame(s).p)
            })
            .collect();
        let gap = points
            .windows(2)
            .map(|w| norm(sub(w[1].1, w[0].1)))
            .fold(0.0, f64::max);
        Coarse {
            points,
            gap: gap * (1.0 + 1e-9) + 1e-12,
        }
    }

    /// Index of the first point nearest `q`. Exact, skipping points: from
    /// a point at distance d the next k points are more than d - k gap
    /// away, so none of them is nearer than the best b while k gap <= d -
    /// b. The best starts as the point `seed` (a guess: the nearer it is,
    /// the more points are skipped), which a point of lower index at the
    /// same distance replaces.
    fn nearest(&self, q: Point, seed: usize) -> usize {
        let seed = seed.min(self.points.len() - 1);
        let mut best = (norm(sub(self.points[seed].1, q)), seed);
        let mut i = 0;
        while i < self.points.len() {
            let d = norm(sub(self.points[i].1, q));
            if d < best.0 || (d == best.0 && i < best.1) {
                best = (d, i);
            }
            let skip = ((d - best.0) / self.gap).floor();
            i += if skip >= 2.0 { skip as usize } else { 1 };
        }
        best.1
    }
}

/// Simulate `program` run with `cutter` and measure it against `outline`
/// (the gear's written outline) at points `spacing` mm apart at most.
pub fn simulate(
    work: &WorkGear<'_, '_>,
    program: &Program,
    cutter: Cutter<'_>,
    outline: &BulgePolyline,
    spacing: f64,
) -> Result<CutCheck, MachiningError> {
    check_program(program, cutter)?;
    let samples = OutlineSamples::new(work, outline, spacing)?;
    simulate_at(work, program, cutter, &samples)
}

/// Whether `program` can be simulated with `cutter`.
fn check_program(program: &Program, cutter: Cutter<'_>) -> Result<(), MachiningError> {
    let matches = matches!(
        (program.method, cutter),
        (Method::Hobbing, Cutter::Hob(_)) | (Method::Shaping, Cutter::Shaper(_))
    );
    if !matches || program.rows.len() < 2 {
        return Err(MachiningError::Geometry(
            "the simulation needs the program's own tool and two rows or more".into(),
        ));
    }
    Ok(())
}

/// [`simulate`] at the outline points `samples` (made for this `work`).
pub fn simulate_at(
    work: &WorkGear<'_, '_>,
    program: &Program,
    cutter: Cutter<'_>,
    samples: &OutlineSamples,
) -> Result<CutCheck, MachiningError> {
    check_program(program, cutter)?;
    let generator = work.generator().map_err(MachiningError::Geometry)?;
    let p = work.rack.pitch();
    let (first, _) = work.space_centres();
    let depths = form_depths(&work.rack, cutter);
    let zones = SpaceZones::new(work, &generator, first, depths);
    let window = program.reach_mm + p / 2.0;
    let placements = Placements::new(program, cutter);
    // Consecutive points closer than this continue the previous walk.
    let close = 4.0 * samples.spacing;
    let measured: Vec<Vec<DeviationSample>> = samples
        .points
        .par_chunks(CHUNK)
        .map(|chunk| {
            let mut previous: Option<(Point, usize)> = None;
            chunk
                .iter()
                .map(|o| {
                    let start = previous
                        .filter(|(q, _)| norm(sub(*q, o.q)) <= close)
                        .map(|(_, row)| row);
                    let (d, row) =
                        deviation(program, &placements, cutter, o.q, (o.foot, window), start);
                    previous = Some((o.q, row));
                    let (space, zone) = zones.locate(o.foot, o.height);
                    DeviationSample {
                        along_mm: o.along,
                        point: o.q,
                        arc_mm: o.foot,
                        space,
                        zone,
                        deviation_mm: d,
                    }
                })
                .collect()
        })
        .collect();
    let samples_out: Vec<DeviationSample> = measured.into_iter().flatten().collect();
    let extreme = |zone: Zone, sign: f64| {
        samples_out
            .iter()
            .filter(|s| s.zone == zone)
            .map(|s| sign * s.deviation_mm)
            .fold(0.0, f64::max)
    };
    Ok(CutCheck {
        flank_stock_mm: extreme(Zone::Flank, 1.0),
        flank_gouge_mm: extreme(Zone::Flank, -1.0),
        fillet_stock_mm: extreme(Zone::Fillet, 1.0),
        fillet_gouge_mm: extreme(Zone::Fillet, -1.0),
        samples: samples_out,
        unmeasured: samples.unmeasured,
        form_depth_mm: depths.0.min(depths.1),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn path_bounds_hold_over_every_run_of_rows() {
        // A rolling motion: the tool frame turns 0.02 rad per row about a
        // centre moving 0.5 mm per row, with some wobble; and a few rows of
        // pure translation (no centre).
        let maps: Vec<([f64; 4], Point)> = (0..120)
            .map(|i| {
                let k = i as f64;
                let angle = if (40..45).contains(&i) {
                    0.8
                } else {
                    0.02 * k + 0.001 * (0.7 * k).sin()
                };
                let (s, c) = angle.sin_cos();
                let t = [0.5 * k + 0.1 * (0.3 * k).cos(), 50.0 - 0.02 * k];
                ([c, -s, s, c], t)
            })
            .collect();
        let placements = Placements::with_motion(maps);
        let mut worst_ratio: f64 = 0.0;
        for q in [[50.0, 3.0], [-20.0, 7.5], [49.0, -2.0], [0.0, 0.0]] {
            for a in (0..120).step_by(7) {
                let za = placements.at(a, q);
                let r = norm(sub(q, placements.centres[a]));
                let mut walked = 0.0;
                for k in a + 1..120 {
                    walked += norm(sub(placements.at(k, q), placements.at(k - 1, q)));
                    let direct = norm(sub(placements.at(k, q), za));
                    let bound = placements.path(a, k, r);
                    assert!(bound >= direct && bound >= walked - 1e-12, "{q:?} {a}->{k}");
                    worst_ratio = worst_ratio.max(bound / walked.max(1e-3));
                }
                let mut walked = 0.0;
                for k in (0..a).rev() {
                    walked += norm(sub(placements.at(k, q), placements.at(k + 1, q)));
                    let direct = norm(sub(placements.at(k, q), za));
                    let bound = placements.path(a, k, r);
                    assert!(bound >= direct && bound >= walked - 1e-12, "{q:?} {a}->{k}");
                }
            }
        }
        // Not vacuous: within a few times the walked path.
        assert!(worst_ratio < 10.0, "{worst_ratio}");
    }
}
