//! Plane regions bounded by sampled closed curves: whether a curve is
//! simple (no two non-adjacent edges meet), whether points lie inside it,
//! and the unwrapped polar angle a chain of points turns through.

/// z component of a x b.
fn cross(a: [f64; 2], b: [f64; 2]) -> f64 {
    a[0] * b[1] - a[1] * b[0]
}

fn sub(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    [a[0] - b[0], a[1] - b[1]]
}

/// Whether the closed segments p0-p1 and q0-q1 meet (touching included).
fn segments_meet(p0: [f64; 2], p1: [f64; 2], q0: [f64; 2], q1: [f64; 2]) -> bool {
    let d = sub(p1, p0);
    let e = sub(q1, q0);
    let (a, b) = (cross(d, sub(q0, p0)), cross(d, sub(q1, p0)));
    let (c, f) = (cross(e, sub(p0, q0)), cross(e, sub(p1, q0)));
    if a * b > 0.0 || c * f > 0.0 {
        return false;
    }
    if a == 0.0 && b == 0.0 {
        // Collinear: meet when the projections overlap.
        let t = |p: [f64; 2]| p[0] * d[0] + p[1] * d[1];
        let (lo, hi) = (t(p0).min(t(p1)), t(p0).max(t(p1)));
        let (qlo, qhi) = (t(q0).min(t(q1)), t(q0).max(t(q1)));
        return qlo <= hi && lo <= qhi;
    }
    true
}

/// Edges of the closed polygon `points` (edge i runs from point i to
/// point i + 1, the last back to the first).
fn edge(points: &[[f64; 2]], i: usize) -> ([f64; 2], [f64; 2]) {
    (points[i], points[(i + 1) % points.len()])
}

/// Pairs of edges that meet although they are not neighbours along the
/// loop, of the closed polygons `loops` together (a loop against itself
/// and against every other): 0 when each loop is a simple closed curve and
/// no two loops meet. Edges are swept in order of their smallest x.
pub fn crossings(loops: &[&[[f64; 2]]]) -> usize {
    // (loop, edge, x range)
    let mut edges: Vec<(usize, usize, f64, f64)> = Vec::new();
    for (l, points) in loops.iter().enumerate() {
        for i in 0..points.len() {
            let (a, b) = edge(points, i);
            edges.push((l, i, a[0].min(b[0]), a[0].max(b[0])));
        }
    }
    edges.sort_by(|a, b| a.2.total_cmp(&b.2));
    let neighbours = |l: usize, i: usize, j: usize| {
        let n = loops[l].len();
        i == j || (i + 1) % n == j || (j + 1) % n == i
    };
    let mut count = 0;
    for (k, &(l, i, _, hi)) in edges.iter().enumerate() {
        let (p0, p1) = edge(loops[l], i);
        for &(m, j, lo, _) in &edges[k + 1..] {
            if lo > hi {
                break;
            }
            if l == m && neighbours(l, i, j) {
                continue;
            }
            let (q0, q1) = edge(loops[m], j);
            if segments_meet(p0, p1, q0, q1) {
                count += 1;
            }
        }
    }
    count
}

/// Winding number of the closed polygon `points` about `p`.
pub fn winding(points: &[[f64; 2]], p: [f64; 2]) -> i32 {
    let mut w = 0;
    for i in 0..points.len() {
        let (a, b) = edge(points, i);
        let side = cross(sub(b, a), sub(p, a));
        if a[1] <= p[1] {
            if b[1] > p[1] && side > 0.0 {
                w += 1;
            }
        } else if b[1] <= p[1] && side < 0.0 {
            w -= 1;
        }
    }
    w
}

/// Polar angle (about the origin) turned through along the chain of
/// `points`, rad, unwrapped: each step is taken as the shorter way round,
/// so the points must be dense enough that no step turns half a turn.
pub fn polar_turn(points: &[[f64; 2]]) -> f64 {
    let tau = 2.0 * std::f64::consts::PI;
    points
        .windows(2)
        .map(|w| {
            let step = w[1][1].atan2(w[1][0]) - w[0][1].atan2(w[0][0]);
            (step + std::f64::consts::PI).rem_euclid(tau) - std::f64::consts::PI
        })
        .sum()
}

/// Signed area of the closed polygon `points`, positive counter-clockwise.
pub fn polygon_area(points: &[[f64; 2]]) -> f64 {
    (0..points.len())
        .map(|i| {
            let (a, b) = edge(points, i);
            0.5 * cross(a, b)
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(c: [f64; 2], h: f64) -> Vec<[f64; 2]> {
        vec![
            [c[0] - h, c[1] - h],
            [c[0] + h, c[1] - h],
            [c[0] + h, c[1] + h],
            [c[0] - h, c[1] + h],
        ]
    }

    #[test]
    fn a_square_is_simple_and_a_bow_tie_is_not() {
        let s = square([0.0, 0.0], 1.0);
        assert_eq!(crossings(&[&s]), 0);
        assert!((polygon_area(&s) - 4.0).abs() < 1e-12);
        let bow = vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]];
        assert_eq!(crossings(&[&bow]), 1);
        // Two squares: apart, nested, overlapping.
        let far = square([5.0, 0.0], 1.0);
        let inner = square([0.0, 0.0], 0.5);
        let over = square([1.0, 0.0], 1.0);
        assert_eq!(crossings(&[&s, &far]), 0);
        assert_eq!(crossings(&[&s, &inner]), 0);
        assert!(crossings(&[&s, &over]) > 0);
    }

    #[test]
    fn winding_and_polar_turn_count_whole_turns() {
        let s = square([0.0, 0.0], 1.0);
        assert_eq!(winding(&s, [0.0, 0.0]), 1);
        assert_eq!(winding(&s, [3.0, 0.0]), 0);
        let mut reversed = s.clone();
        reversed.reverse();
        assert_eq!(winding(&reversed, [0.2, 0.1]), -1);
        let arc: Vec<[f64; 2]> = (0..=100)
            .map(|k| {
                let t = 1.5 * std::f64::consts::PI * k as f64 / 100.0;
                [t.cos(), t.sin()]
            })
            .collect();
        assert!((polar_turn(&arc) - 1.5 * std::f64::consts::PI).abs() < 1e-12);
    }
}
