//! Small symmetric positive-definite solves without allocation: `A = L Lᵀ` row by row into a
//! reused buffer, then `L y = b`, `Lᵀ x = y`.

use nalgebra::DMatrix;

/// Solves `A[moving, moving] x = b[moving]` for the rows and columns `moving` of the symmetric
/// `matrix` (its lower triangle is read), writing `x` into `out[moving]` and zero elsewhere.
/// `factor` is scratch (resized as needed, so a reused one never allocates). `false` when the
/// submatrix is not positive definite (a pivot `≤ 0` or not finite); `out` is then unspecified.
pub fn solve_subset(matrix: &DMatrix<f64>, moving: &[usize], rhs: &[f64], out: &mut [f64], factor: &mut Vec<f64>) -> bool {
    out.fill(0.0);
    let k = moving.len();
    if k == 0 {
        return true;
    }
    let Some((l, inverse, y)) = factorize(matrix, moving, factor) else {
        return false;
    };
    for r in 0..k {
        y[r] = (rhs[moving[r]] - dot(&l[r * k..r * k + r], &y[..r])) * inverse[r];
    }
    for r in (0..k).rev() {
        let mut sum = y[r];
        for s in r + 1..k {
            sum -= l[s * k + r] * y[s];
        }
        y[r] = sum * inverse[r];
        out[moving[r]] = y[r];
    }
    true
}

/// The diagonal of `A[moving, moving]⁻¹` for the symmetric `matrix` (its lower triangle is
/// read) into `out[moving]`, zero elsewhere: `(A⁻¹)ᵢᵢ = ‖L⁻¹ eᵢ‖²` with `A = L Lᵀ`, one
/// factorization and a forward substitution per row. `factor` is scratch as for
/// [`solve_subset`]; `false` when the submatrix is not positive definite.
pub fn inverse_diagonal_subset(matrix: &DMatrix<f64>, moving: &[usize], out: &mut [f64], factor: &mut Vec<f64>) -> bool {
    out.fill(0.0);
    let k = moving.len();
    if k == 0 {
        return true;
    }
    let Some((l, inverse, y)) = factorize(matrix, moving, factor) else {
        return false;
    };
    for i in 0..k {
        // L y = e_i: y is zero above row i.
        let mut norm = 0.0;
        for r in i..k {
            let e = if r == i { 1.0 } else { 0.0 };
            y[r] = (e - dot(&l[r * k + i..r * k + r], &y[i..r])) * inverse[r];
            norm += y[r] * y[r];
        }
        out[moving[i]] = norm;
    }
    true
}

/// `A[moving, moving] = L Lᵀ` into `factor` (resized; `L` row-major `k × k`), returning `L`,
/// the pivots' reciprocals and a `k`-long scratch; `None` when a pivot is `≤ 0` or not finite.
fn factorize<'f>(matrix: &DMatrix<f64>, moving: &[usize], factor: &'f mut Vec<f64>) -> Option<(&'f [f64], &'f [f64], &'f mut [f64])> {
    let k = moving.len();
    factor.clear();
    factor.resize(k * k + 2 * k, 0.0);
    let (l, rest) = factor.split_at_mut(k * k);
    let (inverse, y) = rest.split_at_mut(k);
    for (r, &i) in moving.iter().enumerate() {
        for (c, &j) in moving[..=r].iter().enumerate() {
            l[r * k + c] = matrix[(i, j)];
        }
    }
    // Column by column: L[c][c] = √(A[c][c] − Σ_{s<c} L[c][s]²), then every row below,
    // L[r][c] = (A[r][c] − Σ_{s<c} L[r][s] L[c][s]) / L[c][c] (independent rows, one reciprocal).
    for c in 0..k {
        let (above, below) = l.split_at_mut((c + 1) * k);
        let row_c = &mut above[c * k..c * k + c + 1];
        let pivot = row_c[c] - dot(&row_c[..c], &row_c[..c]);
        if !(pivot > 0.0 && pivot.is_finite()) {
            return None;
        }
        row_c[c] = pivot.sqrt();
        inverse[c] = 1.0 / row_c[c];
        for row_r in below.chunks_exact_mut(k) {
            row_r[c] = (row_r[c] - dot(&row_r[..c], &row_c[..c])) * inverse[c];
        }
    }
    Some((l, inverse, y))
}

/// `Σ a_i b_i` over equal-length slices.
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

#[cfg(test)]
mod tests {
    use super::{inverse_diagonal_subset, solve_subset};
    use nalgebra::{DMatrix, DVector};

    /// Against nalgebra's Cholesky on a 4×4 SPD matrix, with one coordinate held out.
    #[test]
    fn agrees_with_nalgebra() {
        let b = DMatrix::from_fn(4, 4, |r, c| ((r * 7 + c * 3) % 5) as f64 * 0.3 + if r == c { 1.0 } else { 0.0 });
        let a = &b * b.transpose();
        let rhs = [1.0, -2.0, 0.5, 3.0];
        let moving = [0, 2, 3];
        let mut out = [9.0; 4];
        let mut factor = Vec::new();
        assert!(solve_subset(&a, &moving, &rhs, &mut out, &mut factor));
        let reduced = DMatrix::from_fn(3, 3, |r, c| a[(moving[r], moving[c])]);
        let x = reduced.cholesky().unwrap().solve(&DVector::from_iterator(3, moving.iter().map(|&i| rhs[i])));
        for (k, &i) in moving.iter().enumerate() {
            assert!((out[i] - x[k]).abs() < 1e-12 * (1.0 + x[k].abs()));
        }
        assert_eq!(out[1], 0.0);
        assert!(!solve_subset(&(-a), &moving, &rhs, &mut out, &mut factor));
    }

    /// The inverse's diagonal against nalgebra's inverse, one coordinate held out.
    #[test]
    fn inverse_diagonal_agrees_with_nalgebra() {
        let b = DMatrix::from_fn(4, 4, |r, c| ((r * 5 + c * 2) % 7) as f64 * 0.2 + if r == c { 0.5 } else { 0.0 });
        let a = &b * b.transpose();
        let moving = [0, 1, 3];
        let mut out = [9.0; 4];
        let mut factor = Vec::new();
        assert!(inverse_diagonal_subset(&a, &moving, &mut out, &mut factor));
        let inverse = DMatrix::from_fn(3, 3, |r, c| a[(moving[r], moving[c])]).try_inverse().unwrap();
        for (k, &i) in moving.iter().enumerate() {
            assert!((out[i] - inverse[(k, k)]).abs() < 1e-10 * inverse[(k, k)].abs(), "{} vs {}", out[i], inverse[(k, k)]);
        }
        assert_eq!(out[2], 0.0);
        assert!(!inverse_diagonal_subset(&(-a), &moving, &mut out, &mut factor));
    }
}
