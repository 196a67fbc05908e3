//! Smallest clearance of part groups over the whole pose rectangle (wheel
//! travel x steer), by branch and bound.
//!
//! A cell of the rectangle is evaluated at its centre: the exact distance
//! of the two groups there (parry3d, pruned by bounding boxes). Within the
//! cell the two groups' distance changes by at most
//! `per_mm * half_height + per_rad * half_steer` (their relative motion,
//! [`Quarter::relative_rates`]), so the clearance anywhere in the cell is
//! at least the centre value minus that bound. A cell is split (along the dimension with the larger bound)
//! until that lower bound proves the requirement and lies within a slack
//! of the smallest clearance found, or until the bound is below the
//! tolerance. A pass therefore means: no pose of the rectangle comes
//! closer than `required - tolerance`, and no evaluated pose closer than
//! `required`.

use super::quarter::{Frame, Quarter, QuarterError};
use super::shapes;
use rayon::prelude::*;
use std::collections::HashMap;

/// One pair of part groups to check.
#[derive(Debug, Clone)]
pub struct PairSpec {
    /// Pair id, e.g. `wheel/upper-arm`.
    pub id: String,
    /// Category of the requirement, e.g. `wheel-suspension`.
    pub category: String,
    /// Part indices of the first group.
    pub a: Vec<usize>,
    /// Part indices of the second group.
    pub b: Vec<usize>,
    /// Required clearance, mm.
    pub required: f64,
}

/// Search settings.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Motion bound (mm) below which a cell is not split further.
    pub tolerance: f64,
    /// Most cells examined per pair; beyond it the pair is unresolved.
    pub max_cells: usize,
}

/// A final cell of the search.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cell {
    /// Wheel-centre z range, mm.
    pub z: [f64; 2],
    /// Steer range, rad.
    pub steer: [f64; 2],
    /// Clearance at the centre, mm.
    pub clearance: f64,
    /// Guaranteed clearance anywhere in the cell, mm.
    pub lower: f64,
}

/// The result of one pair.
#[derive(Debug, Clone)]
pub struct PairResult {
    /// The pair's spec.
    pub spec: PairSpec,
    /// Whether steering moves either group (the rectangle is 2D).
    pub steered: bool,
    /// Bounds on how fast the groups' distance changes: mm per mm of
    /// wheel travel and mm per radian of steer.
    pub rates: [f64; 2],
    /// Smallest clearance at an evaluated pose, mm (negative: overlap).
    pub minimum: f64,
    /// Its pose: wheel-centre z (mm) and steer (rad).
    pub at: [f64; 2],
    /// The two parts closest there.
    pub parts: (String, String),
    /// Their closest points (ISO frame, mm), when computed.
    pub points: Option<([f64; 3], [f64; 3])>,
    /// Smallest guaranteed clearance over the rectangle, mm.
    pub guaranteed: f64,
    /// Part-pair distance queries made.
    pub queries: usize,
    /// Cells evaluated.
    pub evaluated: usize,
    /// The final cells (they tile the rectangle).
    pub cells: Vec<Cell>,
    /// Whether the search hit `max_cells`.
    pub capped: bool,
    /// Tolerance used, mm.
    pub tolerance: f64,
    /// Every part of both groups at the worst pose: (group 0 or 1, the
    /// world points of its hull), for drawing.
    pub worst_pose: Vec<(usize, Vec<[f64; 3]>)>,
}

impl PairResult {
    /// Pass: nothing closer than required at an evaluated pose, and nothing
    /// closer than required - tolerance anywhere. The guarantee is the
    /// lower bound over the final cells, which tile the rectangle whether
    /// or not the search hit `max_cells` (capped, the smallest clearance is
    /// only located less closely).
    pub fn pass(&self) -> bool {
        self.minimum >= self.spec.required && self.guaranteed >= self.spec.required - self.tolerance
    }
}

/// Share of the margin |found - required| within which the smallest
/// clearance is located: cells whose lower bound is that close to the
/// smallest value found are not refined further.
pub const SLACK: f64 = 0.5;

struct Pending {
    pair: usize,
    z: [f64; 2],
    steer: [f64; 2],
}

struct Eval {
    clearance: f64,
    parts: (usize, usize),
    queries: usize,
}

struct Rates {
    per_mm: f64,
    per_rad: f64,
    steered: bool,
}

fn key(z: f64) -> u64 {
    z.to_bits()
}

fn evaluate(q: &Quarter<'_>, pair: &PairSpec, frame: &Frame, steer: f64) -> Eval {
    let mut best = Eval {
        clearance: f64::INFINITY,
        parts: (pair.a[0], pair.b[0]),
        queries: 0,
    };
    for &i in &pair.a {
        let pi = q.place(frame, i, steer);
        for &j in &pair.b {
            let pj = q.place(frame, j, steer);
            let (si, sj) = (&q.parts[i].solid, &q.parts[j].solid);
            if shapes::box_gap(si, &pi, sj, &pj) >= best.clearance {
                continue;
            }
            best.queries += 1;
            let g = shapes::gap(si, &pi, sj, &pj);
            if g < best.clearance {
                best.clearance = g;
                best.parts = (i, j);
            }
        }
    }
    best
}

/// Check every pair over the quarter's travel and steer range. `progress`
/// is told the number of cells evaluated after each round.
pub fn search(
    q: &Quarter<'_>,
    pairs: &[PairSpec],
    settings: Settings,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<PairResult>, QuarterError> {
    let rates: Vec<Rates> = pairs
        .par_iter()
        .map(|p| {
            let (per_mm, per_rad) = q.relative_rates(&p.a, &p.b);
            Rates {
                per_mm,
                per_rad,
                steered: p.a.iter().chain(&p.b).any(|&i| q.parts[i].steered),
            }
        })
        .collect();
    let mut best: Vec<(f64, [f64; 2], (usize, usize))> =
        vec![(f64::INFINITY, [0.0, 0.0], (0, 0)); pairs.len()];
    let mut results: Vec<PairResult> = pairs
        .iter()
        .zip(&rates)
        .map(|(p, r)| PairResult {
            spec: p.clone(),
            steered: r.steered,
            rates: [r.per_mm, r.per_rad],
            minimum: f64::INFINITY,
            at: [0.0, 0.0],
            parts: (String::new(), String::new()),
            points: None,
            guaranteed: f64::INFINITY,
            queries: 0,
            evaluated: 0,
            cells: Vec::new(),
            capped: false,
            tolerance: settings.tolerance,
            worst_pose: Vec::new(),
        })
        .collect();
    let mut pending: Vec<Pending> = (0..pairs.len())
        .map(|pair| Pending {
            pair,
            z: q.travel,
            steer: if rates[pair].steered {
                q.steer
            } else {
                [0.0, 0.0]
            },
        })
        .collect();
    let mut frames: HashMap<u64, Frame> = HashMap::new();
    let mut evaluated = 0;
    while !pending.is_empty() {
        let mut zs: Vec<f64> = pending
            .iter()
            .map(|c| 0.5 * (c.z[0] + c.z[1]))
            .filter(|z| !frames.contains_key(&key(*z)))
            .collect();
        zs.sort_by(f64::total_cmp);
        zs.dedup();
        for f in q.frames(&zs)? {
            frames.insert(key(f.z), f);
        }
        let evals: Vec<Eval> = pending
            .par_iter()
            .map(|c| {
                let frame = &frames[&key(0.5 * (c.z[0] + c.z[1]))];
                evaluate(q, &pairs[c.pair], frame, 0.5 * (c.steer[0] + c.steer[1]))
            })
            .collect();
        evaluated += evals.len();
        progress(evaluated);
        for (c, e) in pending.iter().zip(&evals) {
            let centre = [0.5 * (c.z[0] + c.z[1]), 0.5 * (c.steer[0] + c.steer[1])];
            let r = &mut results[c.pair];
            r.queries += e.queries;
            r.evaluated += 1;
            if e.clearance < best[c.pair].0 {
                best[c.pair] = (e.clearance, centre, e.parts);
            }
        }
        let mut next = Vec::new();
        for (c, e) in pending.into_iter().zip(evals) {
            let rate = &rates[c.pair];
            let (hz, hs) = (0.5 * (c.z[1] - c.z[0]), 0.5 * (c.steer[1] - c.steer[0]));
            let (bz, bs) = (rate.per_mm * hz, rate.per_rad * hs);
            let lower = e.clearance - bz - bs;
            let required = pairs[c.pair].required;
            let found = best[c.pair].0;
            let slack = settings.tolerance.max(SLACK * (found - required).abs());
            // A failing pair only needs its worst pose located; a passing
            // one needs the proof as well.
            let settled = lower >= found - slack && (found < required || lower >= required);
            let r = &mut results[c.pair];
            let full = r.evaluated >= settings.max_cells;
            if bz + bs <= settings.tolerance || settled || full {
                r.capped |= full && !settled && bz + bs > settings.tolerance;
                r.cells.push(Cell {
                    z: c.z,
                    steer: c.steer,
                    clearance: e.clearance,
                    lower,
                });
                continue;
            }
            let (zm, sm) = (0.5 * (c.z[0] + c.z[1]), 0.5 * (c.steer[0] + c.steer[1]));
            if bz >= bs {
                next.push(Pending {
                    pair: c.pair,
                    z: [c.z[0], zm],
                    steer: c.steer,
                });
                next.push(Pending {
                    pair: c.pair,
                    z: [zm, c.z[1]],
                    steer: c.steer,
                });
            } else {
                next.push(Pending {
                    pair: c.pair,
                    z: c.z,
                    steer: [c.steer[0], sm],
                });
                next.push(Pending {
                    pair: c.pair,
                    z: c.z,
                    steer: [sm, c.steer[1]],
                });
            }
        }
        pending = next;
    }
    // The closest points at each pair's worst pose.
    let mut zs: Vec<f64> = best.iter().map(|b| b.1[0]).collect();
    zs.sort_by(f64::total_cmp);
    zs.dedup();
    let worst: HashMap<u64, Frame> = q.frames(&zs)?.into_iter().map(|f| (key(f.z), f)).collect();
    for (r, (value, at, (i, j))) in results.iter_mut().zip(best) {
        r.minimum = value;
        r.at = at;
        r.parts = (q.parts[i].id.clone(), q.parts[j].id.clone());
        let frame = &worst[&key(at[0])];
        let (pi, pj) = (q.place(frame, i, at[1]), q.place(frame, j, at[1]));
        r.points = shapes::closest_points(&q.parts[i].solid, &pi, &q.parts[j].solid, &pj);
        for (side, ids) in [&r.spec.a, &r.spec.b].into_iter().enumerate() {
            for &k in ids {
                let pose = q.place(frame, k, at[1]);
                let pts = q.parts[k].solid.hull.iter().map(|&p| {
                    let w = pose * p;
                    [w.x, w.y, w.z]
                });
                r.worst_pose.push((side, pts.collect()));
            }
        }
        r.guaranteed = r
            .cells
            .iter()
            .map(|c| c.lower)
            .fold(f64::INFINITY, f64::min);
        r.cells.sort_by(|a, b| {
            a.z[0]
                .total_cmp(&b.z[0])
                .then(a.steer[0].total_cmp(&b.steer[0]))
        });
    }
    Ok(results)
}
