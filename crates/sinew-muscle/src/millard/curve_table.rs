//! A Bézier section's `y(x)` as piecewise polynomials in `x`, so that a curve value needs no
//! inversion of `x(u)`.
//!
//! OpenSim evaluates a smooth segmented function by finding the `u` where `x(u) = x` (Newton on
//! a quintic) and then `y(u)`: three to five quintic evaluations, about 100 ns a value on this
//! project's machines, and the bulk of an elastic-tendon muscle's cost (docs/millard.md). Within
//! a section `x(u)` is strictly increasing, so `y(x)` is analytic there, and a Chebyshev
//! interpolant on a few cells of the section reproduces it to round-off. [`SectionTable::fit`]
//! interpolates the exact evaluation at Chebyshev nodes, checks the interpolant against it
//! between every pair of nodes, and doubles the cells until value and slope both agree within
//! [`VALUE_TOLERANCE`] and [`SLOPE_TOLERANCE`] (relative to the section's largest value and
//! slope, or 1); a value is then one Horner chain of degree [`DEGREE`].

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// The degree of each cell's polynomial.
pub const DEGREE: usize = 9;
const COEFFICIENTS: usize = DEGREE + 1;

/// The largest difference from the exact value allowed anywhere in a section, as a fraction of
/// the larger of 1 and the section's largest |y|: ten times the exact evaluation's own
/// round-off (its `u` is found to about 1e-15).
pub const VALUE_TOLERANCE: f64 = 1e-13;
/// The same for the slope `dy/dx`, as a fraction of the larger of 1 and the section's largest
/// |dy/dx|: the exact evaluation's slope is itself noisy to about 1e-10 (its `dy/du` over
/// `dx/du` at a `u` found to `|x(u) − x| ≤ 4ε`), and OpenSim's own slopes agree with sinew's
/// to 6e-10 (tests/millard_opensim.rs).
pub const SLOPE_TOLERANCE: f64 = 1e-9;
/// The most cells a section may take before the fit is given up (the section is then
/// evaluated exactly).
const MAX_CELLS: usize = 1024;
/// The cells a fit tries first (MoBL-ARMS's curves' sections take 8 to 128).
const FIRST_CELLS: usize = 4;

/// Tables already fitted, by their section's control points (bit patterns): every muscle of
/// MoBL-ARMS has the same curves, so a model's 50 muscles fit each section once.
static FITTED: OnceLock<Mutex<FittedTables>> = OnceLock::new();

/// Each section's table (or `None`: no table met the tolerances) by its control points' bits.
type FittedTables = HashMap<[u64; 12], Option<Arc<SectionTable>>>;

/// [`SectionTable::fit`], remembered by the section's control points `points` (`x` then `y`,
/// which determine `exact` and `range`).
pub fn fit_once(points: [f64; 12], range: [f64; 2], exact: impl Fn(f64) -> (f64, f64)) -> Option<Arc<SectionTable>> {
    let key = points.map(f64::to_bits);
    let fitted = FITTED.get_or_init(Default::default);
    if let Some(table) = fitted.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).get(&key) {
        return table.clone();
    }
    let table = SectionTable::fit(range, exact).map(Arc::new);
    fitted.lock().unwrap_or_else(|poisoned| poisoned.into_inner()).insert(key, table.clone());
    table
}

/// One section's `y(x)`: `cells` equal cells in `x`, on each a polynomial in the cell's local
/// coordinate `t ∈ [−1, 1]` (monomial coefficients, lowest first).
#[derive(Clone, Debug, PartialEq)]
pub struct SectionTable {
    start: f64,
    cells_per_x: f64,
    cells: Vec<[f64; COEFFICIENTS]>,
}

impl SectionTable {
    /// The table of the function `exact` (`x ↦ (y, dy/dx)`) over `range`, with as few cells
    /// (a power of two) as meet the tolerances; `None` when even `MAX_CELLS` do not.
    pub fn fit(range: [f64; 2], exact: impl Fn(f64) -> (f64, f64)) -> Option<SectionTable> {
        let mut count = FIRST_CELLS;
        while count <= MAX_CELLS {
            let table = Self::with_cells(range, count, &exact);
            if table.agrees_with(range, &exact) {
                return Some(table);
            }
            count *= 2;
        }
        None
    }

    /// The number of cells the table took.
    pub fn cell_count(&self) -> usize {
        self.cells.len()
    }

    fn with_cells(range: [f64; 2], count: usize, exact: &impl Fn(f64) -> (f64, f64)) -> SectionTable {
        let width = (range[1] - range[0]) / count as f64;
        let nodes: [f64; COEFFICIENTS] = std::array::from_fn(|k| (std::f64::consts::PI * (k as f64 + 0.5) / COEFFICIENTS as f64).cos());
        let cells = (0..count)
            .map(|cell| {
                let left = range[0] + cell as f64 * width;
                let values: [f64; COEFFICIENTS] = std::array::from_fn(|k| exact(left + 0.5 * (nodes[k] + 1.0) * width).0);
                monomial_from_chebyshev(&chebyshev_coefficients(&values))
            })
            .collect();
        SectionTable { start: range[0], cells_per_x: count as f64 / (range[1] - range[0]), cells }
    }

    /// Whether the table meets the tolerances at the cells' ends and midway between every two
    /// neighbouring nodes (where an interpolant's error peaks).
    fn agrees_with(&self, range: [f64; 2], exact: &impl Fn(f64) -> (f64, f64)) -> bool {
        let count = self.cells.len();
        let width = (range[1] - range[0]) / count as f64;
        let per_cell = 2 * COEFFICIENTS;
        let samples: Vec<(f64, (f64, f64))> = (0..=count * per_cell)
            .map(|i| {
                let x = if i == count * per_cell { range[1] } else { range[0] + width * i as f64 / per_cell as f64 };
                (x, exact(x))
            })
            .collect();
        let value_scale = samples.iter().fold(1.0_f64, |m, (_, (y, _))| m.max(y.abs()));
        let slope_scale = samples.iter().fold(1.0_f64, |m, (_, (_, s))| m.max(s.abs()));
        samples.iter().all(|&(x, (y, slope))| {
            let (value, table_slope) = self.value_and_slope(x);
            (value - y).abs() <= VALUE_TOLERANCE * value_scale && (table_slope - slope).abs() <= SLOPE_TOLERANCE * slope_scale
        })
    }

    /// The cell holding `x` (the last for the section's right end) and `x`'s local `t` there.
    #[inline]
    fn locate(&self, x: f64) -> (&[f64; COEFFICIENTS], f64) {
        let scaled = (x - self.start) * self.cells_per_x;
        // `as` saturates: below the section (which the caller excludes) it gives cell 0.
        let cell = (scaled as usize).min(self.cells.len() - 1);
        (&self.cells[cell], 2.0 * (scaled - cell as f64) - 1.0)
    }

    /// `y(x)`.
    #[inline]
    pub fn value(&self, x: f64) -> f64 {
        let (c, t) = self.locate(x);
        c.iter().rev().fold(0.0, |acc, &coefficient| acc * t + coefficient)
    }

    /// `(y(x), dy/dx)`.
    #[inline]
    pub fn value_and_slope(&self, x: f64) -> (f64, f64) {
        let (c, t) = self.locate(x);
        let mut value = c[DEGREE];
        let mut slope = 0.0;
        for &coefficient in c[..DEGREE].iter().rev() {
            slope = slope * t + value;
            value = value * t + coefficient;
        }
        (value, slope * 2.0 * self.cells_per_x)
    }
}

/// The Chebyshev coefficients `c_j` of the interpolant through `values` at the first-kind nodes
/// `cos(π(k + ½)/N)`: `Σ_j c_j·T_j(t)`.
fn chebyshev_coefficients(values: &[f64; COEFFICIENTS]) -> [f64; COEFFICIENTS] {
    let n = COEFFICIENTS as f64;
    std::array::from_fn(|j| {
        let sum: f64 = values.iter().enumerate().map(|(k, v)| v * (std::f64::consts::PI * j as f64 * (k as f64 + 0.5) / n).cos()).sum();
        if j == 0 {
            sum / n
        } else {
            2.0 * sum / n
        }
    })
}

/// `Σ_j c_j·T_j(t)` in the monomial basis, by `T_{j+1} = 2t·T_j − T_{j−1}`.
fn monomial_from_chebyshev(chebyshev: &[f64; COEFFICIENTS]) -> [f64; COEFFICIENTS] {
    let mut result = [0.0; COEFFICIENTS];
    let mut previous = [0.0; COEFFICIENTS];
    let mut current = [0.0; COEFFICIENTS];
    previous[0] = 1.0; // T_0
    current[1] = 1.0; // T_1
    result[0] = chebyshev[0];
    for (i, r) in result.iter_mut().enumerate() {
        *r += chebyshev[1] * current[i];
    }
    for &coefficient in &chebyshev[2..] {
        let mut next = [0.0; COEFFICIENTS];
        for i in 0..COEFFICIENTS {
            next[i] = if i > 0 { 2.0 * current[i - 1] } else { 0.0 } - previous[i];
        }
        for (r, n) in result.iter_mut().zip(&next) {
            *r += coefficient * n;
        }
        previous = current;
        current = next;
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A polynomial of the table's degree is reproduced by the fewest cells tried, value and
    /// slope.
    #[test]
    fn a_polynomial_of_the_degree_takes_the_fewest_cells() {
        let p = |x: f64| (0..=DEGREE).fold((0.0, 0.0), |(v, s), k| (v * x + 1.0 / (k + 1) as f64, s * x + v));
        let table = SectionTable::fit([0.5, 2.0], p).unwrap();
        assert_eq!(table.cell_count(), FIRST_CELLS);
        for i in 0..=40 {
            let x = 0.5 + 1.5 * i as f64 / 40.0;
            let ((v, s), (tv, ts)) = (p(x), table.value_and_slope(x));
            assert!((v - tv).abs() < 1e-13 * v.abs().max(1.0), "x {x}: {v} vs {tv}");
            assert!((s - ts).abs() < 1e-11 * s.abs().max(1.0), "x {x}: slope {s} vs {ts}");
            assert_eq!(table.value(x), tv);
        }
    }

    /// A function with a pole near the range needs more cells, and still meets the tolerance.
    #[test]
    fn a_sharper_function_takes_more_cells() {
        let f = |x: f64| (1.0 / (x + 0.05), -1.0 / ((x + 0.05) * (x + 0.05)));
        let table = SectionTable::fit([0.0, 1.0], f).unwrap();
        assert!(table.cell_count() > FIRST_CELLS, "{} cells", table.cell_count());
        for i in 0..=1000 {
            let x = i as f64 / 1000.0;
            let ((v, s), (tv, ts)) = (f(x), table.value_and_slope(x));
            assert!((v - tv).abs() <= VALUE_TOLERANCE * 20.0 && (s - ts).abs() <= SLOPE_TOLERANCE * 400.0, "x {x}");
        }
    }
}
