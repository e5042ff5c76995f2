//! Chebyshev polynomials of bounded total degree in a few coordinates.
//!
//! A term is a product `T_{e_1}(x_1)·…·T_{e_n}(x_n)` of Chebyshev polynomials of the first kind
//! in coordinates scaled to `[−1, 1]`, with `e_1 + … + e_n ≤ degree`. Terms are ordered by total
//! degree, so the terms of any lower degree are a prefix of the list: one basis evaluation serves
//! every polynomial of the group, whatever its own degree.

use std::collections::HashMap;

/// The most coordinates one basis spans.
pub(crate) const MAX_DIMS: usize = 7;

/// The terms of total degree at most `degree` in `dims` coordinates.
#[derive(Clone, Debug)]
pub(crate) struct ChebyshevBasis {
    dims: usize,
    degree: usize,
    exponents: Vec<[u8; MAX_DIMS]>,
    /// `term = terms[parent] · table[entry]`, the table's entry `T_exponent(x_dim)` at
    /// `dim · (degree + 1) + exponent`: every term after the first is one product away from a
    /// term of lower total degree.
    steps: Vec<(u32, u32)>,
    /// `prefix[d]`: how many terms have total degree at most `d`.
    prefix: Vec<usize>,
}

impl ChebyshevBasis {
    /// All terms in `dims` coordinates of total degree up to `degree`.
    pub fn new(dims: usize, degree: usize) -> ChebyshevBasis {
        assert!(dims <= MAX_DIMS && degree < 64, "a basis of {dims} coordinates and degree {degree} is out of range");
        let mut exponents = Vec::new();
        let mut prefix = Vec::with_capacity(degree + 1);
        for total in 0..=degree {
            let mut current = [0u8; MAX_DIMS];
            push_with_sum(dims, 0, total, &mut current, &mut exponents);
            prefix.push(exponents.len());
        }
        let index: HashMap<[u8; MAX_DIMS], usize> = exponents.iter().enumerate().map(|(i, e)| (*e, i)).collect();
        let steps = exponents
            .iter()
            .map(|e| match (0..dims).rev().find(|&k| e[k] > 0) {
                None => (0, 0),
                Some(k) => {
                    let mut parent = *e;
                    parent[k] = 0;
                    (index[&parent] as u32, (k * (degree + 1) + e[k] as usize) as u32)
                }
            })
            .collect::<Vec<(u32, u32)>>();
        // What `values` relies on: a parent before its term, an entry within the table.
        for (t, &(parent, entry)) in steps.iter().enumerate().skip(1) {
            assert!((parent as usize) < t && (entry as usize) < dims * (degree + 1), "term {t}: parent {parent}, entry {entry}");
        }
        ChebyshevBasis { dims, degree, exponents, steps, prefix }
    }

    /// Number of coordinates.
    pub fn dims(&self) -> usize {
        self.dims
    }

    /// Highest total degree.
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// Total degree of term `t`.
    pub fn term_degree(&self, t: usize) -> usize {
        self.exponents[t].iter().map(|&e| e as usize).sum()
    }

    /// Number of terms of total degree at most `degree`.
    pub fn terms(&self, degree: usize) -> usize {
        self.prefix[degree.min(self.degree)]
    }

    /// `T_0(x) … T_degree(x)` for every coordinate into `table[k * (degree + 1) + n]`.
    pub fn chebyshev_table(&self, x: &[f64], table: &mut [f64]) {
        self.chebyshev_table_lanes::<1>(x.as_chunks().0, table.as_chunks_mut().0)
    }

    /// The value of every term at the scaled coordinates whose Chebyshev table is `table`: the
    /// recursion of [`ChebyshevBasis::values_lanes`] on one lane (the fitted paths' hot loop).
    pub fn values(&self, table: &[f64], values: &mut [f64]) {
        self.values_lanes::<1>(table.as_chunks().0, values.as_chunks_mut().0)
    }

    /// [`ChebyshevBasis::chebyshev_table`] for `L` people at once, one lane each:
    /// `table[k · (degree + 1) + n][l] = T_n(x[k][l])`, by the same operations in the same order
    /// (so each lane equals the single evaluation bit for bit).
    #[inline(always)]
    pub fn chebyshev_table_lanes<const L: usize>(&self, x: &[[f64; L]], table: &mut [[f64; L]]) {
        let stride = self.degree + 1;
        for k in 0..self.dims {
            let row = &mut table[k * stride..(k + 1) * stride];
            row[0] = [1.0; L];
            if stride > 1 {
                row[1] = x[k];
            }
            for n in 2..stride {
                for l in 0..L {
                    row[n][l] = 2.0 * x[k][l] * row[n - 1][l] - row[n - 2][l];
                }
            }
        }
    }

    /// [`ChebyshevBasis::values`] for `L` people at once, one lane each: the recursion
    /// `values[t] = values[parent] · table[entry]` is the same for every person, so each step is
    /// one product of lanes (bit for bit the single evaluation's).
    #[inline(always)]
    pub fn values_lanes<const L: usize>(&self, table: &[[f64; L]], values: &mut [[f64; L]]) {
        let values = &mut values[..self.steps.len()];
        assert!(
            table.len() >= self.dims * (self.degree + 1),
            "a Chebyshev table of {} entries for {} coordinates of degree {}",
            table.len(),
            self.dims,
            self.degree
        );
        values[0] = [1.0; L];
        for t in 1..values.len() {
            // SAFETY: `t < steps.len() = values.len()`; by construction (`new`) every step's
            // parent is an earlier term (`parent < t`) and its entry is within the table of
            // `dims · (degree + 1)` entries, checked above. The hot loop of the fitted paths:
            // without the three bounds checks it takes 0.7 of the time.
            unsafe {
                let (parent, entry) = *self.steps.get_unchecked(t);
                let parent = *values.get_unchecked(parent as usize);
                let factor = *table.get_unchecked(entry as usize);
                let out = values.get_unchecked_mut(t);
                for l in 0..L {
                    out[l] = parent[l] * factor[l];
                }
            }
        }
    }

    /// `∂term/∂x_k` of every term at `x` (for fitting; the fast path differentiates coefficients
    /// instead, [`ChebyshevBasis::derivative_coefficients`]).
    pub fn derivatives(&self, x: &[f64], k: usize, out: &mut [f64]) {
        let stride = self.degree + 1;
        let mut table = vec![0.0; self.dims * stride];
        self.chebyshev_table(x, &mut table);
        // T'_n by T'_{n+1} = 2 T_n + 2x T'_n − T'_{n−1}.
        let mut slope = vec![0.0; stride];
        if stride > 1 {
            slope[1] = 1.0;
        }
        for n in 2..stride {
            slope[n] = 2.0 * table[k * stride + n - 1] + 2.0 * x[k] * slope[n - 1] - slope[n - 2];
        }
        for (t, e) in self.exponents.iter().enumerate() {
            let mut product = slope[e[k] as usize];
            for i in (0..self.dims).filter(|&i| i != k) {
                product *= table[i * stride + e[i] as usize];
            }
            out[t] = product;
        }
    }

    /// The coefficients, over the terms of degree `degree − 1`, of `∂p/∂x_k` for the polynomial
    /// `p` with `coefficients` over the terms of degree `degree`, from
    /// `T'_n = 2n Σ T_j` over `j < n` with `n − j` odd (`T_0` counted half).
    pub fn derivative_coefficients(&self, coefficients: &[f64], degree: usize, k: usize) -> Vec<f64> {
        let index: HashMap<[u8; MAX_DIMS], usize> = self.exponents.iter().enumerate().map(|(i, e)| (*e, i)).collect();
        let mut out = vec![0.0; self.terms(degree.saturating_sub(1))];
        if degree == 0 {
            return out;
        }
        for (t, &c) in coefficients.iter().enumerate() {
            let n = self.exponents[t][k] as usize;
            if n == 0 || c == 0.0 {
                continue;
            }
            let mut lower = self.exponents[t];
            let mut j = n as i64 - 1;
            while j >= 0 {
                lower[k] = j as u8;
                let weight = if j == 0 { n as f64 } else { 2.0 * n as f64 };
                out[index[&lower]] += c * weight;
                j -= 2;
            }
        }
        out
    }
}

/// Appends, in lexicographic order, every exponent vector over coordinates `from..dims` summing
/// to `remaining`.
fn push_with_sum(dims: usize, from: usize, remaining: usize, current: &mut [u8; MAX_DIMS], out: &mut Vec<[u8; MAX_DIMS]>) {
    if from + 1 == dims || dims == 0 {
        if dims > 0 {
            current[from] = remaining as u8;
            out.push(*current);
            current[from] = 0;
        } else if remaining == 0 {
            out.push(*current);
        }
        return;
    }
    for e in (0..=remaining).rev() {
        current[from] = e as u8;
        push_with_sum(dims, from + 1, remaining - e, current, out);
    }
    current[from] = 0;
}

#[cfg(test)]
mod tests {
    use super::*;

    fn value(basis: &ChebyshevBasis, coefficients: &[f64], x: &[f64]) -> f64 {
        let mut table = vec![0.0; basis.dims() * (basis.degree() + 1)];
        basis.chebyshev_table(x, &mut table);
        let mut values = vec![0.0; basis.terms(basis.degree())];
        basis.values(&table, &mut values);
        coefficients.iter().zip(&values).map(|(c, v)| c * v).sum()
    }

    #[test]
    fn counts_terms_as_binomials() {
        // C(n + d, d) terms of total degree ≤ d in n coordinates.
        assert_eq!(ChebyshevBasis::new(3, 10).terms(10), 286);
        assert_eq!(ChebyshevBasis::new(4, 8).terms(8), 495);
        assert_eq!(ChebyshevBasis::new(4, 8).terms(5), 126);
        assert_eq!(ChebyshevBasis::new(1, 6).terms(6), 7);
    }

    #[test]
    fn values_are_products_of_chebyshev_polynomials() {
        let basis = ChebyshevBasis::new(3, 5);
        let x = [0.3, -0.7, 0.55];
        let mut table = vec![0.0; 3 * 6];
        basis.chebyshev_table(&x, &mut table);
        let mut values = vec![0.0; basis.terms(5)];
        basis.values(&table, &mut values);
        for (t, e) in basis.exponents.iter().enumerate() {
            // T_n(cos θ) = cos nθ.
            let expected: f64 = (0..3).map(|k| (e[k] as f64 * x[k].acos()).cos()).product();
            assert!((values[t] - expected).abs() < 1e-12, "term {e:?}: {} vs {expected}", values[t]);
        }
    }

    #[test]
    fn derivative_coefficients_differentiate_the_polynomial() {
        let basis = ChebyshevBasis::new(3, 6);
        let coefficients: Vec<f64> = (0..basis.terms(6)).map(|t| ((t * 37 % 11) as f64 - 5.0) / (1.0 + t as f64)).collect();
        let x = [0.2, -0.4, 0.9];
        for k in 0..3 {
            let slope = basis.derivative_coefficients(&coefficients, 6, k);
            let mut padded = slope.clone();
            padded.resize(basis.terms(6), 0.0);
            let h = 1e-6;
            let (mut up, mut down) = (x, x);
            up[k] += h;
            down[k] -= h;
            let numeric = (value(&basis, &coefficients, &up) - value(&basis, &coefficients, &down)) / (2.0 * h);
            let analytic = value(&basis, &padded, &x);
            assert!((numeric - analytic).abs() < 1e-6 * (1.0 + analytic.abs()), "∂/∂x{k}: {analytic} vs {numeric}");
            // And the term-wise derivatives used for fitting agree.
            let mut rows = vec![0.0; basis.terms(6)];
            basis.derivatives(&x, k, &mut rows);
            let termwise: f64 = coefficients.iter().zip(&rows).map(|(c, r)| c * r).sum();
            assert!((termwise - analytic).abs() < 1e-9 * (1.0 + analytic.abs()));
        }
    }
}
