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
    factor.clear();
    factor.resize(k * k + k, 0.0);
    let (l, y) = factor.split_at_mut(k * k);
    // L[r][c] = (A[r][c] − Σ_{s<c} L[r][s] L[c][s]) / L[c][c], L[c][c] = √(A[c][c] − Σ L[c][s]²).
    for r in 0..k {
        for c in 0..=r {
            let mut sum = matrix[(moving[r], moving[c])];
            for s in 0..c {
                sum -= l[r * k + s] * l[c * k + s];
            }
            if r == c {
                if !(sum > 0.0 && sum.is_finite()) {
                    return false;
                }
                l[r * k + r] = sum.sqrt();
            } else {
                l[r * k + c] = sum / l[c * k + c];
            }
        }
    }
    for r in 0..k {
        let mut sum = rhs[moving[r]];
        for s in 0..r {
            sum -= l[r * k + s] * y[s];
        }
        y[r] = sum / l[r * k + r];
    }
    for r in (0..k).rev() {
        let mut sum = y[r];
        for s in r + 1..k {
            sum -= l[s * k + r] * out[moving[s]];
        }
        out[moving[r]] = sum / l[r * k + r];
    }
    true
}

#[cfg(test)]
mod tests {
    use super::solve_subset;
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
}
