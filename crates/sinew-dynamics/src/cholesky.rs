//! Small symmetric positive-definite solves without allocation: `A = L Lᵀ` row by row into a
//! reused buffer, then `L y = b`, `Lᵀ x = y`.

use nalgebra::DMatrix;
use std::ops::{AddAssign, Mul, Sub, SubAssign};

/// What the factorization and the substitutions need of a number: `f64` for one person, or
/// lanes of `f64` for several (`sinew_model::lanes::Lanes`, one person a lane), so that one
/// piece of code does both with the same operations in the same order.
pub(crate) trait Entry: Copy + Sub<Output = Self> + Mul<Output = Self> + AddAssign + SubAssign {
    /// Which lanes are still positive definite: `bool`, or one per lane.
    type Positive: Copy;
    /// `−0`, where a sum of products starts (as `Iterator::sum` of `f64` does).
    const NEG_ZERO: Self;
    /// Every lane positive definite.
    const ALL_POSITIVE: Self::Positive;
    /// `√x`.
    fn sqrt(self) -> Self;
    /// `1 / x`.
    fn reciprocal(self) -> Self;
    /// `positive` with the lanes whose pivot `self` is `≤ 0` or not finite cleared.
    fn keep_positive(self, positive: &mut Self::Positive);
}

impl Entry for f64 {
    type Positive = bool;
    const NEG_ZERO: f64 = -0.0;
    const ALL_POSITIVE: bool = true;
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn reciprocal(self) -> f64 {
        1.0 / self
    }
    #[inline(always)]
    fn keep_positive(self, positive: &mut bool) {
        *positive &= self > 0.0 && self.is_finite();
    }
}

/// `A[moving, moving] = L Lᵀ` in place: `l` (row-major `k × k`, `k = moving.len()`) is filled
/// with the lower triangle of `A` (`entry(i, j)` for `i ≥ j`), then factored column by column:
/// `L[c][c] = √(A[c][c] − Σ_{s<c} L[c][s]²)`, then every row below,
/// `L[r][c] = (A[r][c] − Σ_{s<c} L[r][s] L[c][s]) / L[c][c]` (independent rows, one reciprocal
/// into `inverse[c]`). Which lanes had every pivot positive and finite; the others' `L` is
/// unspecified.
#[inline(always)]
pub(crate) fn factor_lower<T: Entry>(entry: impl Fn(usize, usize) -> T, moving: &[usize], l: &mut [T], inverse: &mut [T]) -> T::Positive {
    let k = moving.len();
    let l = &mut l[..k * k];
    for (r, &i) in moving.iter().enumerate() {
        for (c, &j) in moving[..=r].iter().enumerate() {
            l[r * k + c] = entry(i, j);
        }
    }
    let mut positive = T::ALL_POSITIVE;
    for c in 0..k {
        let (above, below) = l.split_at_mut((c + 1) * k);
        let row_c = &mut above[c * k..c * k + c + 1];
        let pivot = row_c[c] - dot(&row_c[..c], &row_c[..c]);
        pivot.keep_positive(&mut positive);
        row_c[c] = pivot.sqrt();
        inverse[c] = row_c[c].reciprocal();
        for row_r in below.chunks_exact_mut(k) {
            row_r[c] = (row_r[c] - dot(&row_r[..c], &row_c[..c])) * inverse[c];
        }
    }
    positive
}

/// `L y = b[moving]`, `Lᵀ x = y` with the factor of [`factor_lower`], `x` into `out[moving]`
/// (`out`'s other entries untouched); `y` is scratch of `k` entries.
#[inline(always)]
pub(crate) fn substitute<T: Entry>(l: &[T], inverse: &[T], moving: &[usize], rhs: &[T], y: &mut [T], out: &mut [T]) {
    let k = moving.len();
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
}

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
    substitute(l, inverse, moving, rhs, y, out);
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

/// `A[moving, moving] = L Lᵀ` into `factor` (resized; `L` row-major `k × k`, [`factor_lower`]),
/// returning `L`, the pivots' reciprocals and a `k`-long scratch; `None` when a pivot is `≤ 0`
/// or not finite.
fn factorize<'f>(matrix: &DMatrix<f64>, moving: &[usize], factor: &'f mut Vec<f64>) -> Option<(&'f [f64], &'f [f64], &'f mut [f64])> {
    let k = moving.len();
    factor.clear();
    factor.resize(k * k + 2 * k, 0.0);
    let (l, rest) = factor.split_at_mut(k * k);
    let (inverse, y) = rest.split_at_mut(k);
    factor_lower(|i, j| matrix[(i, j)], moving, l, inverse).then_some((l, inverse, y))
}

/// `Σ a_s b_s` over equal-length slices, in order from `−0` (as `Iterator::sum` of `f64`).
#[inline(always)]
pub(crate) fn dot<T: Entry>(a: &[T], b: &[T]) -> T {
    let mut sum = T::NEG_ZERO;
    for (&x, &y) in a.iter().zip(b) {
        sum += x * y;
    }
    sum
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
