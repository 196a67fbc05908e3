//! Delaunay edge flips for the planar caps of extruded meshes.
//!
//! Ear clipping (earcut) triangulates a cap correctly but leaves needles:
//! a contour of fine chords next to a long straight edge gets fans of
//! triangles a few nanometres thin. Lawson's flips turn any triangulation
//! of a polygon with holes into its constrained Delaunay triangulation
//! (the one that maximises the smallest angle), keeping the contour edges
//! fixed, without adding points: every interior edge whose opposite vertex
//! lies inside the neighbour's circumcircle is flipped until none does.

use rustc_hash::FxHashMap as HashMap;

/// Twice the signed area of (a, b, c): positive when counter-clockwise.
pub fn orient(a: [f64; 2], b: [f64; 2], c: [f64; 2]) -> f64 {
    (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
}

/// The in-circle determinant of `d` against the counter-clockwise triangle
/// (a, b, c), divided by the scale of its terms: positive when `d` lies
/// strictly inside the circumcircle.
fn in_circle(a: [f64; 2], b: [f64; 2], c: [f64; 2], d: [f64; 2]) -> f64 {
    let rows = [a, b, c].map(|p| {
        let (x, y) = (p[0] - d[0], p[1] - d[1]);
        [x, y, x * x + y * y]
    });
    let [r0, r1, r2] = rows;
    let det = r0[0] * (r1[1] * r2[2] - r1[2] * r2[1]) - r0[1] * (r1[0] * r2[2] - r1[2] * r2[0])
        + r0[2] * (r1[0] * r2[1] - r1[1] * r2[0]);
    let scale = r0[2].max(r1[2]).max(r2[2]);
    det / (scale * scale).max(1e-300)
}

/// Flip the interior edges of the counter-clockwise triangulation
/// `triangles` of `points` until it is constrained Delaunay; edges between
/// consecutive points of a ring (`ring_starts`: the first index of each
/// ring, the rings laid end to end up to `points.len()`) stay. Flips are
/// capped at 50 times the triangle count, so that rounding on cocircular
/// points cannot make them cycle.
pub fn delaunay_flips(points: &[[f64; 2]], ring_starts: &[usize], triangles: &mut [[usize; 3]]) {
    let ring_of = |i: usize| ring_starts.partition_point(|&s| s <= i) - 1;
    let ring_end = |r: usize| ring_starts.get(r + 1).copied().unwrap_or(points.len());
    let on_contour = |p: usize, q: usize| {
        let r = ring_of(p);
        if ring_of(q) != r {
            return false;
        }
        let (start, end) = (ring_starts[r], ring_end(r));
        let next = |i: usize| if i + 1 == end { start } else { i + 1 };
        next(p) == q || next(q) == p
    };
    let key = |p: usize, q: usize| (p.min(q), p.max(q));
    // Undirected interior edge -> the (up to two) triangles holding it.
    let mut edges: HashMap<(usize, usize), Vec<usize>> = HashMap::default();
    for (k, t) in triangles.iter().enumerate() {
        for e in 0..3 {
            let (p, q) = (t[e], t[(e + 1) % 3]);
            if !on_contour(p, q) {
                edges.entry(key(p, q)).or_default().push(k);
            }
        }
    }
    let mut stack: Vec<(usize, usize)> = edges.keys().copied().collect();
    stack.sort_unstable();
    let mut budget = 50 * triangles.len();
    while let Some(e) = stack.pop() {
        let Some(pair) = edges.get(&e) else { continue };
        let &[t1, t2] = pair.as_slice() else {
            continue;
        };
        // t1 = (a, b, c) with edge a -> b; t2 holds b -> a and vertex d.
        let rotate = |t: [usize; 3], from: usize, to: usize| -> Option<[usize; 3]> {
            (0..3)
                .map(|s| [t[s], t[(s + 1) % 3], t[(s + 2) % 3]])
                .find(|r| r[0] == from && r[1] == to)
        };
        let (a, b) = (e.0, e.1);
        let (first, second) = match (rotate(triangles[t1], a, b), rotate(triangles[t2], b, a)) {
            (Some(x), Some(y)) => ((x, t1), (y, t2)),
            _ => match (rotate(triangles[t2], a, b), rotate(triangles[t1], b, a)) {
                (Some(x), Some(y)) => ((x, t2), (y, t1)),
                _ => continue,
            },
        };
        let ([_, _, c], ta) = first;
        let ([_, _, d], tb) = second;
        let [pa, pb, pc, pd] = [a, b, c, d].map(|i| points[i]);
        // Flip only a strictly convex quadrilateral whose edge is illegal.
        if in_circle(pa, pb, pc, pd) <= 1e-12
            || orient(pc, pd, pb) <= 0.0
            || orient(pd, pc, pa) <= 0.0
        {
            continue;
        }
        if budget == 0 {
            break;
        }
        budget -= 1;
        triangles[ta] = [c, d, b];
        triangles[tb] = [d, c, a];
        edges.remove(&e);
        edges.insert(key(c, d), vec![ta, tb]);
        // The outer edges c-a and d-b changed triangles.
        for (p, q, from, to) in [(c, a, ta, tb), (d, b, tb, ta)] {
            if let Some(list) = edges.get_mut(&key(p, q)) {
                for t in list.iter_mut().filter(|t| **t == from) {
                    *t = to;
                }
            }
        }
        for (p, q) in [(b, c), (c, a), (a, d), (d, b)] {
            if edges.contains_key(&key(p, q)) {
                stack.push(key(p, q));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn min_ratio(points: &[[f64; 2]], triangles: &[[usize; 3]]) -> f64 {
        triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| points[i]);
                let l = |p: [f64; 2], q: [f64; 2]| (p[0] - q[0]).hypot(p[1] - q[1]);
                let longest = l(a, b).max(l(b, c)).max(l(c, a));
                orient(a, b, c) / (longest * longest)
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn flips_the_needles_of_a_fan_and_keeps_the_contour() {
        // A 10 x 0.25 rectangle with points every 0.25 round it (counter-
        // clockwise), fanned from one corner: needles until flipped.
        let mut points: Vec<[f64; 2]> = (0..40).map(|k| [k as f64 * 0.25, 0.0]).collect();
        points.push([10.0, 0.0]);
        points.extend((0..=40).rev().map(|k| [k as f64 * 0.25, 0.25]));
        let n = points.len();
        let mut triangles: Vec<[usize; 3]> = (1..n - 1).map(|i| [0, i, i + 1]).collect();
        let area = |t: &[[usize; 3]]| -> f64 {
            t.iter()
                .map(|t| orient(points[t[0]], points[t[1]], points[t[2]]))
                .sum()
        };
        let before = (min_ratio(&points, &triangles), area(&triangles));
        delaunay_flips(&points, &[0], &mut triangles);
        let after = (min_ratio(&points, &triangles), area(&triangles));
        assert!(before.0 < 1e-3, "{before:?}");
        assert!(after.0 > 0.4, "{after:?}");
        assert!((after.1 - before.1).abs() < 1e-12);
        // Every contour edge still in exactly one triangle, in its direction.
        for i in 0..n {
            let (p, q) = (i, (i + 1) % n);
            let uses = triangles
                .iter()
                .filter(|t| (0..3).any(|s| t[s] == p && t[(s + 1) % 3] == q))
                .count();
            assert_eq!(uses, 1, "edge {p}-{q}");
        }
    }
}
