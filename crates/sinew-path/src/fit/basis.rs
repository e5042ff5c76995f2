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
    /// For a basis in the nested order ([`ChebyshevBasis::nested`]), from 2 coordinates: the
    /// products that make the basis in the first `k` coordinates from the one in the first
    /// `k − 1`, for `k = 2..=dims` ([`ChebyshevBasis::values_by_levels`]).
    levels: Vec<Vec<Fours>>,
}

/// Where [`ChebyshevBasis::values_by_levels`] keeps the first coordinate's Chebyshev values
/// `T_0..T_degree` and, from `REVERSED(degree)`, the second's in reverse order, each followed by
/// [`LEVEL_PADDING`] values: the basis in two coordinates is, degree `d` by degree, the
/// element-wise product `T_s(x_1) · T_{d−s}(x_2)` over `s = 0..=d` of two contiguous ranges.
const fn reversed(degree: usize) -> usize {
    degree + 1 + LEVEL_PADDING
}

/// `to[at..at + 4] = from[start..start + 4] · table[entry]` from one level of a nested basis to
/// the next (`from` the basis in one coordinate fewer): a run of products with one factor is
/// cut into fours, the last reaching up to three values past the run (so that the loop has no
/// inner loop whose length would change from run to run).
#[derive(Clone, Copy, Debug)]
struct Fours {
    at: u32,
    start: u32,
    entry: u32,
}

/// Consecutive products with one factor: `to[at + i] = from[start + i] · table[entry]`.
#[derive(Clone, Copy, Debug)]
struct Run {
    at: u32,
    start: u32,
    len: u32,
    entry: u32,
}

impl ChebyshevBasis {
    /// All terms in `dims` coordinates of total degree up to `degree`, each degree's in
    /// lexicographic order (the order of a [`super::MuscleFit`]'s coefficients).
    pub fn new(dims: usize, degree: usize) -> ChebyshevBasis {
        assert!(dims <= MAX_DIMS && degree < 64, "a basis of {dims} coordinates and degree {degree} is out of range");
        let mut exponents = Vec::new();
        for total in 0..=degree {
            let mut current = [0u8; MAX_DIMS];
            push_with_sum(dims, 0, total, &mut current, &mut exponents);
        }
        ChebyshevBasis::with_order(dims, degree, exponents, Vec::new())
    }

    /// The same terms as [`ChebyshevBasis::new`], each degree's in the nested order: degree
    /// `d`'s terms are, for `s = 0..=d`, the terms of degree `s` in the first `dims − 1`
    /// coordinates (in their own nested order) times `T_{d−s}(x_last)`. So the basis in `k`
    /// coordinates is, block by block, the basis in `k − 1` times one Chebyshev value: runs of
    /// `C(s + k − 2, k − 2)` products of one factor ([`ChebyshevBasis::values_by_levels`]).
    pub fn nested(dims: usize, degree: usize) -> ChebyshevBasis {
        assert!(dims <= MAX_DIMS && degree < 64, "a basis of {dims} coordinates and degree {degree} is out of range");
        let in_order = |k: usize| (0..=degree).flat_map(|total| nested_of_degree(k, total)).collect::<Vec<[u8; MAX_DIMS]>>();
        let mut levels: Vec<Vec<Fours>> = Vec::new();
        for k in 2..=dims {
            let (lower, upper) = (in_order(k - 1), in_order(k));
            let index: HashMap<[u8; MAX_DIMS], usize> = lower.iter().enumerate().map(|(i, e)| (*e, i)).collect();
            let mut runs: Vec<Run> = Vec::new();
            for (at, e) in upper.iter().enumerate() {
                let mut prefix = *e;
                prefix[k - 1] = 0;
                let (at, start, entry) = (at as u32, index[&prefix] as u32, ((k - 1) * (degree + 1) + e[k - 1] as usize) as u32);
                match runs.last_mut() {
                    Some(run) if run.entry == entry && run.at + run.len == at && run.start + run.len == start => run.len += 1,
                    _ => runs.push(Run { at, start, len: 1, entry }),
                }
            }
            if k == 2 {
                // `start` into the first row, `entry` into the reversed second (`reversed`).
                let mut at = 0;
                let mut pairs = Vec::new();
                for d in 0..=degree {
                    pairs.extend((0..=d).step_by(4).map(|i| Fours { at: (at + i) as u32, start: i as u32, entry: (reversed(degree) + degree - d + i) as u32 }));
                    at += d + 1;
                }
                levels.push(pairs);
            } else {
                levels.push(runs.iter().flat_map(|r| (0..r.len).step_by(4).map(move |i| Fours { at: r.at + i, start: r.start + i, entry: r.entry })).collect());
            }
        }
        ChebyshevBasis::with_order(dims, degree, in_order(dims), levels)
    }

    /// The basis of `exponents` (every exponent vector of total degree at most `degree`, in
    /// increasing total degree).
    fn with_order(dims: usize, degree: usize, exponents: Vec<[u8; MAX_DIMS]>, levels: Vec<Vec<Fours>>) -> ChebyshevBasis {
        let degree_of = |e: &[u8; MAX_DIMS]| e.iter().map(|&x| x as usize).sum::<usize>();
        assert!(exponents.windows(2).all(|w| degree_of(&w[0]) <= degree_of(&w[1])), "terms out of degree order");
        let prefix = (0..=degree).map(|d| exponents.partition_point(|e| degree_of(e) <= d)).collect();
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
        ChebyshevBasis { dims, degree, exponents, steps, prefix, levels }
    }

    /// `coefficients` over this basis's first terms (a whole number of degrees) in the order
    /// of `other`, a basis of the same coordinates (the same terms degree by degree).
    pub fn reordered_as(&self, other: &ChebyshevBasis, coefficients: &[f64]) -> Vec<f64> {
        let index: HashMap<[u8; MAX_DIMS], usize> = self.exponents[..coefficients.len()].iter().enumerate().map(|(i, e)| (*e, i)).collect();
        other.exponents[..coefficients.len()].iter().map(|e| coefficients[index[e]]).collect()
    }

    /// Scratch values for [`ChebyshevBasis::values_by_levels`].
    pub fn level_scratch(&self) -> usize {
        let below = (2..self.dims).map(|k| ChebyshevBasis::count(k, self.degree)).max().unwrap_or(0);
        (below + LEVEL_PADDING).max(reversed(self.degree) + self.degree + 1 + LEVEL_PADDING)
    }

    /// Number of terms of total degree at most `degree` in `dims` coordinates, `C(dims + degree, dims)`.
    fn count(dims: usize, degree: usize) -> usize {
        (1..=dims).fold(1, |c, k| c * (degree + k) / k)
    }

    /// The values of a nested basis ([`ChebyshevBasis::nested`]) at the scaled coordinates
    /// whose Chebyshev table is `table`, level by level: the basis in the first coordinate is
    /// the table's first row, and each next one is runs of the last times one table entry,
    /// never reading what the same level writes (so the products go four to a 256-bit
    /// register). Each term is the same product in the same order as in
    /// [`ChebyshevBasis::values`] (the factors from the first coordinate to the last, a factor
    /// `T_0 = 1` exact), so the values equal its bit for bit. `values` and the two scratch
    /// buffers need [`LEVEL_PADDING`] values beyond the terms (written over, the ones of
    /// `values` zeroed again); without AVX2, or for a basis not nested, this is
    /// [`ChebyshevBasis::values`].
    pub fn values_by_levels(&self, table: &[f64], values: &mut [f64], scratch: &mut [f64], other: &mut [f64]) {
        let terms = self.exponents.len();
        let stride = self.degree + 1;
        #[cfg(target_arch = "x86_64")]
        {
            static WIDE: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
            let room = values.len() >= terms + LEVEL_PADDING && scratch.len().min(other.len()) >= self.level_scratch() && table.len() >= self.dims * stride;
            if !self.levels.is_empty() && room && *WIDE.get_or_init(|| is_x86_feature_detected!("avx2")) {
                let (mut from, mut to) = (scratch, other);
                let second = reversed(self.degree);
                from[..stride].copy_from_slice(&table[..stride]);
                for (reversed, &value) in from[second..second + stride].iter_mut().zip(table[stride..2 * stride].iter().rev()) {
                    *reversed = value;
                }
                for (k, fours) in self.levels.iter().enumerate() {
                    let last = k + 1 == self.levels.len();
                    let out: &mut [f64] = if last { &mut *values } else { &mut *to };
                    // SAFETY: the processor has AVX2 (checked above); every product lies within
                    // its level's terms (and the padding) in `from` and `out`, and its entry
                    // within the table, or for the second coordinate within `from`'s reversed
                    // row (by construction, `nested`; the room checked above).
                    unsafe {
                        if k == 0 {
                            pair_products_in_fours(fours, from, out);
                        } else {
                            products_in_fours(fours, table, from, out);
                        }
                    }
                    std::mem::swap(&mut from, &mut to);
                }
                values[terms..terms + LEVEL_PADDING].fill(0.0);
                return;
            }
        }
        self.values(table, values)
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
        self.values_lanes_with_singles(table, values, &mut [], usize::MAX);
    }

    /// [`ChebyshevBasis::values_lanes`], and each value from term `from` on in single precision
    /// too (`singles[t − from]`, rounded from the double one), in the same pass (none with
    /// `from` past the last term).
    #[inline(always)]
    pub fn values_lanes_with_singles<const L: usize>(&self, table: &[[f64; L]], values: &mut [[f64; L]], singles: &mut [[f32; L]], from: usize) {
        let values = &mut values[..self.steps.len()];
        let from = from.min(values.len());
        let singles = &mut singles[..values.len() - from];
        assert!(
            table.len() >= self.dims * (self.degree + 1),
            "a Chebyshev table of {} entries for {} coordinates of degree {}",
            table.len(),
            self.dims,
            self.degree
        );
        values[0] = [1.0; L];
        if from == 0 {
            singles[0] = [1.0; L];
        }
        for t in 1..values.len() {
            // SAFETY: `t < steps.len() = values.len()`; by construction (`new`) every step's
            // parent is an earlier term (`parent < t`) and its entry is within the table of
            // `dims · (degree + 1)` entries, checked above; `t − from < singles.len()` where
            // `t ≥ from`. The hot loop of the fitted paths: without the bounds checks it takes
            // 0.7 of the time.
            unsafe {
                let (parent, entry) = *self.steps.get_unchecked(t);
                let parent = *values.get_unchecked(parent as usize);
                let factor = *table.get_unchecked(entry as usize);
                let mut out = [0.0; L];
                for l in 0..L {
                    out[l] = parent[l] * factor[l];
                }
                *values.get_unchecked_mut(t) = out;
                if t >= from {
                    let single = singles.get_unchecked_mut(t - from);
                    for l in 0..L {
                        single[l] = out[l] as f32;
                    }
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

/// Values past the terms that [`ChebyshevBasis::values_by_levels`] may write over (its last
/// four products of a run may reach three past it).
pub(crate) const LEVEL_PADDING: usize = 3;

/// `out[at..at + 4] = from[start..start + 4] · table[entry]` for each of `fours`, in order.
///
/// # Safety
/// The processor must have AVX2; each one's `start + 4` must be within `from`, its `at + 4`
/// within `out` and its `entry` within `table`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn products_in_fours(fours: &[Fours], table: &[f64], from: &[f64], out: &mut [f64]) {
    use std::arch::x86_64::{_mm256_loadu_pd, _mm256_mul_pd, _mm256_set1_pd, _mm256_storeu_pd};
    let (table, from, out) = (table.as_ptr(), from.as_ptr(), out.as_mut_ptr());
    for &Fours { at, start, entry } in fours {
        // SAFETY: in bounds by the function's contract.
        unsafe {
            let factor = _mm256_set1_pd(*table.add(entry as usize));
            _mm256_storeu_pd(out.add(at as usize), _mm256_mul_pd(_mm256_loadu_pd(from.add(start as usize)), factor));
        }
    }
}

/// `out[at..at + 4] = from[start..start + 4] · from[entry..entry + 4]` for each of `fours`.
///
/// # Safety
/// The processor must have AVX2; each one's `start + 4` and `entry + 4` must be within
/// `from`, its `at + 4` within `out`.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn pair_products_in_fours(fours: &[Fours], from: &[f64], out: &mut [f64]) {
    use std::arch::x86_64::{_mm256_loadu_pd, _mm256_mul_pd, _mm256_storeu_pd};
    let (from, out) = (from.as_ptr(), out.as_mut_ptr());
    for &Fours { at, start, entry } in fours {
        // SAFETY: in bounds by the function's contract.
        unsafe {
            let product = _mm256_mul_pd(_mm256_loadu_pd(from.add(start as usize)), _mm256_loadu_pd(from.add(entry as usize)));
            _mm256_storeu_pd(out.add(at as usize), product);
        }
    }
}

/// The exponent vectors in `dims` coordinates of total degree exactly `total`, in the nested
/// order of [`ChebyshevBasis::nested`].
fn nested_of_degree(dims: usize, total: usize) -> Vec<[u8; MAX_DIMS]> {
    match dims {
        0 => {
            if total == 0 {
                vec![[0; MAX_DIMS]]
            } else {
                Vec::new()
            }
        }
        1 => {
            let mut e = [0; MAX_DIMS];
            e[0] = total as u8;
            vec![e]
        }
        _ => (0..=total)
            .flat_map(|s| {
                nested_of_degree(dims - 1, s).into_iter().map(move |mut e| {
                    e[dims - 1] = (total - s) as u8;
                    e
                })
            })
            .collect(),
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
    fn the_nested_order_has_the_same_terms_and_values_level_by_level() {
        for (dims, degree) in [(1, 13), (2, 12), (3, 10), (4, 8), (5, 7), (7, 4), (3, 1), (2, 0)] {
            let (lexicographic, nested) = (ChebyshevBasis::new(dims, degree), ChebyshevBasis::nested(dims, degree));
            let x: Vec<f64> = (0..dims).map(|k| 0.9 - 0.37 * k as f64).collect();
            let mut table = vec![0.0; dims * (degree + 1)];
            lexicographic.chebyshev_table(&x, &mut table);
            let terms = lexicographic.terms(degree);
            let mut by_lexicographic = vec![0.0; terms];
            lexicographic.values(&table, &mut by_lexicographic);
            let mut by_steps = vec![0.0; terms];
            nested.values(&table, &mut by_steps);
            let mut by_levels = vec![f64::NAN; terms + LEVEL_PADDING];
            let mut scratch = [vec![f64::NAN; nested.level_scratch()], vec![f64::NAN; nested.level_scratch()]];
            let [lower, upper] = &mut scratch;
            nested.values_by_levels(&table, &mut by_levels, lower, upper);
            for d in 0..=degree {
                assert_eq!(nested.terms(d), lexicographic.terms(d), "{dims} coordinates: the terms of degree ≤ {d}");
            }
            // The same products in the same order for every term: equal bit for bit.
            let expected = lexicographic.reordered_as(&nested, &by_lexicographic);
            assert_eq!(by_steps, expected, "{dims} coordinates, degree {degree}, by steps");
            assert_eq!(by_levels[..terms], expected[..], "{dims} coordinates, degree {degree}, by levels");
            if dims >= 2 {
                assert_eq!(by_levels[terms..], [0.0; LEVEL_PADDING], "the padding zeroed");
            }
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
