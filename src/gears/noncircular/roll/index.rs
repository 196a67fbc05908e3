//! The neighbour index of a rolled contour: elements grouped into chunks of
//! consecutive elements inside capsules, a uniform grid of the chunks, and
//! the contour's radial profile.

use super::element::Element;
use crate::geometry::arcfit::BulgePolyline;
use crate::geometry::intersect::{point_segment2, Capsule};
use crate::geometry::vec2::{norm, sub, Point as P};
use crate::math::tol::LENGTH_ROUNDING;
use std::f64::consts::PI;

/// A closed contour as elements in its own frame, grouped into chunks of
/// consecutive elements each with a capsule around it, and a uniform grid
/// of the chunks' bounding boxes for neighbour queries: a query tests
/// chunks first and looks at the elements only of chunks that pass.
pub struct Contour {
    pub(super) elements: Vec<Element>,
    pub(super) chunks: Vec<Chunk>,
    pub(super) grid: Grid,
    /// Smallest and largest radius about the origin reached by the
    /// elements over each of `RADIAL_BINS` equal sectors.
    pub(super) radial: Vec<(f64, f64)>,
}

/// Consecutive elements `first..end` of a contour inside one capsule.
#[derive(Debug, Clone, Copy)]
pub(super) struct Chunk {
    pub(super) first: u32,
    pub(super) end: u32,
    pub(super) capsule: Capsule,
    pub(super) bound: (P, f64),
}

/// Most elements in a chunk.
pub(super) const CHUNK_ELEMENTS: usize = 16;

/// A chunk stays at most this thick relative to its chord, so it hugs a
/// nearly straight run of flank.
pub(super) const CHUNK_FLATNESS: f64 = 0.1;

/// The capsule of elements[first..end] on the chord from the first
/// element's start to the last one's end: no element point is farther from
/// that chord than an end of the element's own capsule plus its thickness
/// (the distance to a segment is convex).
pub(super) fn capsule_of(elements: &[Element]) -> Capsule {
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
        thick: thick + LENGTH_ROUNDING,
    }
}

/// Split a contour's elements greedily into chunks of at most
/// `CHUNK_ELEMENTS` elements no thicker than `CHUNK_FLATNESS` times their
/// chord.
pub(super) fn chunks_of(elements: &[Element]) -> Vec<Chunk> {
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
pub(super) const RADIAL_BINS: usize = 720;

pub(super) fn bin_of(angle: f64) -> i64 {
    (angle / (2.0 * PI) * RADIAL_BINS as f64).floor() as i64
}

/// The radial profile: the smallest and largest radius of any element
/// over each sector.
pub(super) fn radial_profile(elements: &[Element]) -> Vec<(f64, f64)> {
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
pub(super) struct Grid {
    pub(super) origin: P,
    pub(super) cell: f64,
    pub(super) nx: usize,
    pub(super) ny: usize,
    pub(super) start: Vec<u32>,
    pub(super) items: Vec<u32>,
    pub(super) large: Vec<u32>,
}

/// An item covering more cells than this is a large one.
pub(super) const LARGE_CELLS: usize = 64;

impl Grid {
    pub(super) fn new(bounds: &[(P, f64)]) -> Self {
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
    pub(super) fn cells(&self, centre: P, radius: f64) -> Option<[usize; 4]> {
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
pub(super) struct Seen {
    pub(super) stamp: Vec<u32>,
    pub(super) generation: u32,
}

impl Seen {
    pub(super) fn new(n: usize) -> Self {
        Seen {
            stamp: vec![0; n],
            generation: 0,
        }
    }

    pub(super) fn next(&mut self) {
        if self.generation == u32::MAX {
            self.stamp.fill(0);
            self.generation = 0;
        }
        self.generation += 1;
    }

    pub(super) fn first_visit(&mut self, i: u32) -> bool {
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
    pub(super) fn radii_within(&self, centre: P, radius: f64) -> (f64, f64) {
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
    pub(super) fn visit(
        &self,
        centre: P,
        radius: f64,
        seen: &mut Seen,
        mut f: impl FnMut(u32, &Chunk),
    ) {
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
