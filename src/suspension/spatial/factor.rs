//! LU factorisation of one linkage's Jacobians, which share a sparsity
//! pattern (each joint's rows touch only its two bodies' columns): a pivot
//! order is chosen once from one matrix (Markowitz: the fewest fill-ins,
//! among pivots of at least [`CHOSEN_PIVOT`] times the largest remaining
//! entry of their column), its fill computed once, and every later
//! factorisation eliminates only the entries of that fill, without
//! searching. A matrix on which the order meets a pivot below
//! [`KEPT_PIVOT`] times its column's largest is refused, and the caller
//! orders it afresh, so the factorisation stays threshold-pivoted.
//! Matrices are dense, row-major, `n * n`.

use std::sync::Arc;

/// Smallest pivot, relative to the largest remaining entry of its column,
/// an order may choose.
pub const CHOSEN_PIVOT: f64 = 0.1;
/// Smallest pivot, relative to the largest remaining entry of its column,
/// with which a later matrix is factorised in an existing order.
pub const KEPT_PIVOT: f64 = 0.01;

/// A pivot order and the fill it makes.
#[derive(Debug, Clone, PartialEq)]
pub struct Order {
    n: usize,
    /// Original row and column of pivot step k.
    rows: Vec<usize>,
    cols: Vec<usize>,
    /// For pivot step k, `lower[lower_at[k]..lower_at[k + 1]]`: the later
    /// steps whose row has an entry in column k (after fill); `upper`
    /// likewise the later columns of row k.
    lower_at: Vec<usize>,
    lower: Vec<usize>,
    upper_at: Vec<usize>,
    upper: Vec<usize>,
    /// Where L's and U's entries (aligned with `lower`, `upper`) are in a
    /// dense matrix of pivot-step indices.
    lower_in_dense: Vec<usize>,
    upper_in_dense: Vec<usize>,
    /// The pattern's entries: (pivot-step row * n + pivot-step column,
    /// original row * n + original column).
    entries: Vec<(usize, usize)>,
    /// Sign of the row and column permutations together.
    sign: f64,
}

impl Order {
    /// The order for `matrix`, whose entries can be nonzero only where
    /// `pattern` is true; None when the matrix is singular.
    pub fn choose(matrix: &[f64], pattern: &[bool], n: usize) -> Option<Order> {
        let mut a = matrix.to_vec();
        let mut s = pattern.to_vec();
        let mut row_free = vec![true; n];
        let mut col_free = vec![true; n];
        let (mut rows, mut cols) = (Vec::with_capacity(n), Vec::with_capacity(n));
        for _ in 0..n {
            let count = |i: usize, j: usize| s[i * n + j] && row_free[i] && col_free[j];
            let row_count: Vec<usize> = (0..n)
                .map(|i| (0..n).filter(|&j| count(i, j)).count())
                .collect();
            let col_count: Vec<usize> = (0..n)
                .map(|j| (0..n).filter(|&i| count(i, j)).count())
                .collect();
            let mut best: Option<(usize, f64, usize, usize)> = None;
            for j in (0..n).filter(|&j| col_free[j]) {
                let largest = (0..n)
                    .filter(|&i| row_free[i])
                    .map(|i| a[i * n + j].abs())
                    .fold(0.0, f64::max);
                if !(largest > 0.0 && largest.is_finite()) {
                    continue;
                }
                for i in (0..n).filter(|&i| count(i, j)) {
                    let size = a[i * n + j].abs() / largest;
                    if size.is_nan() || size < CHOSEN_PIVOT {
                        continue;
                    }
                    let cost = (row_count[i] - 1) * (col_count[j] - 1);
                    if best.is_none_or(|(c, v, _, _)| cost < c || (cost == c && size > v)) {
                        best = Some((cost, size, i, j));
                    }
                }
            }
            let (_, _, pi, pj) = best?;
            row_free[pi] = false;
            col_free[pj] = false;
            rows.push(pi);
            cols.push(pj);
            let pivot = a[pi * n + pj];
            let below: Vec<usize> = (0..n).filter(|&i| row_free[i] && s[i * n + pj]).collect();
            let right: Vec<usize> = (0..n).filter(|&j| col_free[j] && s[pi * n + j]).collect();
            for i in below {
                let l = a[i * n + pj] / pivot;
                for &j in &right {
                    a[i * n + j] -= l * a[pi * n + j];
                    s[i * n + j] = true;
                }
            }
        }
        let entries = (0..n * n)
            .map(|e| (e / n, e % n))
            .filter(|&(k, m)| pattern[rows[k] * n + cols[m]])
            .map(|(k, m)| (k * n + m, rows[k] * n + cols[m]))
            .collect();
        let filled = |k: usize, m: usize| s[rows[k] * n + cols[m]];
        let (mut lower_at, mut lower, mut upper_at, mut upper) =
            (vec![0], Vec::new(), vec![0], Vec::new());
        for k in 0..n {
            lower.extend((k + 1..n).filter(|&i| filled(i, k)));
            lower_at.push(lower.len());
            upper.extend((k + 1..n).filter(|&j| filled(k, j)));
            upper_at.push(upper.len());
        }
        let sign = parity(&rows) * parity(&cols);
        let (lower_in_dense, upper_in_dense) = in_dense(n, &lower_at, &lower, &upper_at, &upper);
        Some(Order {
            n,
            rows,
            cols,
            lower_at,
            lower,
            upper_at,
            upper,
            lower_in_dense,
            upper_in_dense,
            entries,
            sign,
        })
    }

    /// The natural order of a dense `n * n` matrix (no pivoting, every
    /// entry filled).
    pub fn natural(n: usize) -> Order {
        let later = |k: usize| k + 1..n;
        let at: Vec<usize> = (0..=n).map(|k| (0..k).map(|m| n - 1 - m).sum()).collect();
        let after: Vec<usize> = (0..n).flat_map(later).collect();
        let (lower_in_dense, upper_in_dense) = in_dense(n, &at, &after, &at, &after);
        Order {
            n,
            rows: (0..n).collect(),
            cols: (0..n).collect(),
            lower_at: at.clone(),
            lower: after.clone(),
            upper_at: at,
            upper: after,
            lower_in_dense,
            upper_in_dense,
            entries: (0..n * n).map(|e| (e, e)).collect(),
            sign: 1.0,
        }
    }

    fn lower_span(&self, k: usize) -> std::ops::Range<usize> {
        self.lower_at[k]..self.lower_at[k + 1]
    }

    fn upper_span(&self, k: usize) -> std::ops::Range<usize> {
        self.upper_at[k]..self.upper_at[k + 1]
    }
}

/// Where the entries of L (step k's `lower` rows in column k) and of U
/// (row k's `upper` columns) are in a dense `n * n` matrix.
fn in_dense(
    n: usize,
    lower_at: &[usize],
    lower: &[usize],
    upper_at: &[usize],
    upper: &[usize],
) -> (Vec<usize>, Vec<usize>) {
    let mut l = Vec::with_capacity(lower.len());
    let mut u = Vec::with_capacity(upper.len());
    for k in 0..n {
        l.extend(
            lower[lower_at[k]..lower_at[k + 1]]
                .iter()
                .map(|&i| i * n + k),
        );
        u.extend(
            upper[upper_at[k]..upper_at[k + 1]]
                .iter()
                .map(|&j| k * n + j),
        );
    }
    (l, u)
}

/// +1 for an even permutation, -1 for an odd one.
fn parity(p: &[usize]) -> f64 {
    let mut seen = vec![false; p.len()];
    let mut sign = 1.0;
    for start in 0..p.len() {
        let mut k = start;
        let mut length = 0;
        while !seen[k] {
            seen[k] = true;
            k = p[k];
            length += 1;
        }
        if length > 0 && length % 2 == 0 {
            sign = -sign;
        }
    }
    sign
}

/// A matrix factorised in an order: `P A Q = L U`, L unit lower.
#[derive(Debug, Clone, PartialEq)]
pub struct Factor {
    order: Arc<Order>,
    /// L's entries, aligned with the order's `lower`.
    lower: Vec<f64>,
    /// U's entries above the diagonal, aligned with the order's `upper`.
    upper: Vec<f64>,
    /// U's diagonal.
    diagonal: Vec<f64>,
}

impl Factor {
    /// `matrix` factorised in `order`; None when a pivot falls below
    /// [`KEPT_PIVOT`] of its column (or is zero or not finite).
    pub fn new(order: &Arc<Order>, matrix: &[f64]) -> Option<Factor> {
        let n = order.n;
        let mut lu = vec![0.0; n * n];
        for &(to, from) in &order.entries {
            lu[to] = matrix[from];
        }
        for k in 0..n {
            let pivot = lu[k * n + k];
            let lower = &order.lower[order.lower_span(k)];
            let largest = lower
                .iter()
                .map(|&i| lu[i * n + k].abs())
                .fold(pivot.abs(), f64::max);
            if !(pivot != 0.0 && pivot.abs() >= KEPT_PIVOT * largest && largest.is_finite()) {
                return None;
            }
            let upper = &order.upper[order.upper_span(k)];
            let (done, rest) = lu.split_at_mut((k + 1) * n);
            let row_k = &done[k * n..];
            for &i in lower {
                let row = &mut rest[(i - k - 1) * n..(i - k) * n];
                let l = row[k] / pivot;
                row[k] = l;
                for &j in upper {
                    row[j] -= l * row_k[j];
                }
            }
        }
        let lower = order.lower_in_dense.iter().map(|&e| lu[e]).collect();
        let upper = order.upper_in_dense.iter().map(|&e| lu[e]).collect();
        let diagonal = (0..n).map(|k| lu[k * n + k]).collect();
        Some(Factor {
            order: Arc::clone(order),
            lower,
            upper,
            diagonal,
        })
    }

    /// `matrix` factorised in `order`, or in an order chosen for it when
    /// `order` refuses it; None when it is singular.
    pub fn new_or_reordered(
        order: &Arc<Order>,
        matrix: &[f64],
        pattern: &[bool],
    ) -> Option<Factor> {
        Factor::new(order, matrix).or_else(|| {
            let fresh = Arc::new(Order::choose(matrix, pattern, order.n)?);
            Factor::new(&fresh, matrix)
        })
    }

    /// The order it was factorised in.
    pub fn order(&self) -> &Arc<Order> {
        &self.order
    }

    /// Sign of the determinant.
    pub fn determinant_sign(&self) -> f64 {
        self.diagonal
            .iter()
            .fold(self.order.sign, |s, d| s * d.signum())
    }

    /// The solution x of `A x = b`.
    pub fn solve(&self, b: &[f64]) -> Vec<f64> {
        let o = &*self.order;
        let mut y: Vec<f64> = o.rows.iter().map(|&r| b[r]).collect();
        for k in 0..o.n {
            let yk = y[k];
            if yk != 0.0 {
                let span = o.lower_span(k);
                for (&i, &l) in o.lower[span.clone()].iter().zip(&self.lower[span]) {
                    y[i] -= l * yk;
                }
            }
        }
        for k in (0..o.n).rev() {
            let span = o.upper_span(k);
            let mut v = y[k];
            for (&j, &u) in o.upper[span.clone()].iter().zip(&self.upper[span]) {
                v -= u * y[j];
            }
            y[k] = v / self.diagonal[k];
        }
        let mut x = vec![0.0; o.n];
        for (&c, &v) in o.cols.iter().zip(&y) {
            x[c] = v;
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn product(a: &[f64], x: &[f64], n: usize) -> Vec<f64> {
        (0..n)
            .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
            .collect()
    }

    /// A sparse matrix whose natural order has a zero pivot.
    fn sample(n: usize, t: f64) -> (Vec<f64>, Vec<bool>) {
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            a[i * n + (i + 1) % n] = 2.0 + t * i as f64;
            a[i * n + (i + 3) % n] = -1.0 + 0.1 * i as f64;
            if i % 2 == 0 {
                a[i * n + i] = 0.5 * t;
            }
        }
        let pattern = (0..n * n)
            .map(|k| {
                let (i, j) = (k / n, k % n);
                j == (i + 1) % n || j == (i + 3) % n || (i % 2 == 0 && j == i)
            })
            .collect();
        (a, pattern)
    }

    #[test]
    fn solves_and_signs_agree_with_dense_lu() {
        let n = 9;
        let (a, pattern) = sample(n, 0.3);
        let order = Arc::new(Order::choose(&a, &pattern, n).unwrap());
        for t in [0.3, 0.35, 1.0] {
            let (m, _) = sample(n, t);
            let f = Factor::new_or_reordered(&order, &m, &pattern).unwrap();
            let b: Vec<f64> = (0..n).map(|i| (i as f64).sin() + 1.0).collect();
            let x = f.solve(&b);
            let back = product(&m, &x, n);
            for (u, v) in back.iter().zip(&b) {
                assert!((u - v).abs() < 1e-12, "{u} vs {v}");
            }
            let dense = nalgebra::DMatrix::from_row_slice(n, n, &m);
            assert_eq!(f.determinant_sign(), dense.determinant().signum());
        }
    }

    #[test]
    fn a_pivot_grown_too_small_refuses_the_order() {
        let n = 2;
        let order = Arc::new(Order::choose(&[1.0, 1.0, 0.5, 3.0], &[true; 4], n).unwrap());
        assert!(Factor::new(&order, &[1e-5, 1.0, 1.0, 3.0]).is_none());
        let f = Factor::new_or_reordered(&order, &[1e-5, 1.0, 1.0, 3.0], &[true; 4]).unwrap();
        let x = f.solve(&[1.0, 0.0]);
        let back = product(&[1e-5, 1.0, 1.0, 3.0], &x, n);
        assert!((back[0] - 1.0).abs() < 1e-12 && back[1].abs() < 1e-12);
        assert!(Order::choose(&[1.0, 2.0, 2.0, 4.0], &[true; 4], n).is_none());
    }
}
