//! B-spline basis functions by the Cox-de Boor recurrence (Piegl and
//! Tiller, "The NURBS Book", algorithm A2.2).

/// Largest order (degree + 1) [`basis_in_span`] evaluates.
pub const MAX_ORDER: usize = 16;

/// The `n.len()` basis functions of degree `n.len() - 1` that are not zero
/// at `u` in knot span `span` (basis indices `span - degree ..= span`), the
/// knots given by `knot(index)`; written to `n`. `n.len()` is in
/// 1..=[`MAX_ORDER`].
pub fn basis_in_span(knot: impl Fn(isize) -> f64, span: isize, u: f64, n: &mut [f64]) {
    let degree = n.len() - 1;
    let (mut left, mut right) = ([0.0; MAX_ORDER], [0.0; MAX_ORDER]);
    n.fill(0.0);
    n[0] = 1.0;
    for j in 1..=degree {
        left[j] = u - knot(span + 1 - j as isize);
        right[j] = knot(span + j as isize) - u;
        let mut saved = 0.0;
        for r in 0..j {
            let temp = n[r] / (right[r + 1] + left[j - r]);
            n[r] = saved + right[r + 1] * temp;
            saved = left[j - r] * temp;
        }
        n[j] = saved;
    }
}

/// The knot span of `u` in the full (clamped) knot vector `t` of a curve
/// of degree `degree` (below [`MAX_ORDER`]) with `count` control points,
/// and the `degree + 1` basis functions not zero there.
pub fn basis(t: &[f64], degree: usize, count: usize, u: f64) -> (usize, Vec<f64>) {
    let mut span = degree;
    while span + 1 < count && u >= t[span + 1] {
        span += 1;
    }
    let mut n = vec![0.0; degree + 1];
    basis_in_span(|k| t[k as usize], span as isize, u, &mut n);
    (span, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_basis_sums_to_one_and_reproduces_a_line() {
        // Quintic, clamped, uneven interior knots; control points on a
        // line x = i give x(u) linear in u between the clamped ends' values
        // only through the Greville abscissae: check the partition of unity
        // and that the Greville points reproduce u itself.
        let degree = 5;
        let mut t = vec![0.0; degree + 1];
        t.extend([0.7, 1.5, 2.0, 3.1]);
        t.extend(vec![4.0; degree + 1]);
        let count = t.len() - degree - 1;
        let greville: Vec<f64> = (0..count)
            .map(|i| t[i + 1..=i + degree].iter().sum::<f64>() / degree as f64)
            .collect();
        for k in 0..=400 {
            let u = 4.0 * k as f64 / 400.0;
            let (span, n) = basis(&t, degree, count, u);
            assert!((n.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            assert!(n.iter().all(|&b| b >= -1e-15));
            let x: f64 = n
                .iter()
                .enumerate()
                .map(|(j, b)| b * greville[span - degree + j])
                .sum();
            assert!((x - u).abs() < 1e-13, "{u}: {x}");
        }
    }
}
