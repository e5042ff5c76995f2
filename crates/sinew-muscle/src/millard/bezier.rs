//! OpenSim's "smooth segmented functions": a chain of quintic Bézier corners `(x(u), y(u))`,
//! `u ∈ [0, 1]`, joined end to end and extended by straight lines beyond both ends
//! (`SmoothSegmentedFunction`, `SegmentedQuinticBezierToolkit`).
//!
//! A value at `x` needs the `u` where `x(u) = x`. OpenSim starts from a cubic spline fitted to
//! `u(x)` and runs Newton until `|x(u) − x| ≤ 100 ε`; here a table of `u` at evenly spaced `x`
//! gives the start and a bracketed Newton iteration runs to round-off, so both evaluate the
//! same point of the same curve (they differ by about 1e-14 in `u`).
//!
//! That inversion is the exact evaluation ([`SegmentedCurve::exact_value_and_slope`]). What a
//! muscle evaluates per tick is each section's `y(x)` tabulated from it as piecewise
//! polynomials in `x` ([`super::curve_table`]), equal to it within 1e-13 of the section's
//! scale in value and 1e-9 in slope (checked as each table is built), one Horner chain instead of
//! three to five quintic evaluations.

use super::curve_table::{fit_once, SectionTable};
use super::MillardError;
use std::sync::Arc;

/// Samples of `u(x)` and `du/dx` per section, evenly spaced in `x`, for Newton's starting
/// point (cubic Hermite interpolation between them: the start is within ~1e-8 of the root).
const U_TABLE_SIZE: usize = 33;

/// Newton's iteration cap; from the table's start it needs 1 or 2 steps.
const MAX_NEWTON_STEPS: usize = 40;

/// The six control points of a quintic Bézier corner, in `x` and in `y`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlPoints {
    /// `x` of the six points.
    pub x: [f64; 6],
    /// `y` of the six points.
    pub y: [f64; 6],
}

/// OpenSim's `calcQuinticBezierCornerControlPoints`: the corner that leaves `(x0, y0)` along
/// slope `dydx0` and arrives at `(x1, y1)` along slope `dydx1`. The two tangent lines meet at
/// `C`; the inner control points sit at `curviness` of the way from each end towards `C`
/// (doubled, so the corner is C² at its ends). Fails when the lines do not make a C-shaped
/// corner (the end points farther apart than either is from `C`).
pub fn corner(start: [f64; 3], end: [f64; 3], curviness: f64) -> Result<ControlPoints, MillardError> {
    let [x0, y0, dydx0] = start;
    let [x1, y1, dydx1] = end;
    if !(0.0..=1.0).contains(&curviness) {
        return Err(MillardError::curve(format!("a corner's curviness {curviness} is not in [0, 1]")));
    }
    let xc = if (dydx0 - dydx1).abs() > f64::EPSILON.sqrt() { (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1) } else { 0.5 * (x1 + x0) };
    let yc = (xc - x1) * dydx1 + y1;
    let to_start = (xc - x0).powi(2) + (yc - y0).powi(2);
    let to_end = (xc - x1).powi(2) + (yc - y1).powi(2);
    let across = (x1 - x0).powi(2) + (y1 - y0).powi(2);
    if !(across > to_start && across > to_end) {
        return Err(MillardError::curve(format!("the corner from ({x0}, {y0}) slope {dydx0} to ({x1}, {y1}) slope {dydx1} is not C-shaped")));
    }
    let x0_mid = x0 + curviness * (xc - x0);
    let y0_mid = y0 + curviness * (yc - y0);
    let x1_mid = x1 + curviness * (xc - x1);
    let y1_mid = y1 + curviness * (yc - y1);
    Ok(ControlPoints { x: [x0, x0_mid, x0_mid, x1_mid, x1_mid, x1], y: [y0, y0_mid, y0_mid, y1_mid, y1_mid, y1] })
}

/// A quintic in the power basis, `Σ c_k u^k`, from Bézier control points.
fn power_basis(p: &[f64; 6]) -> [f64; 6] {
    [
        p[0],
        5.0 * (p[1] - p[0]),
        10.0 * (p[2] - 2.0 * p[1] + p[0]),
        10.0 * (p[3] - 3.0 * p[2] + 3.0 * p[1] - p[0]),
        5.0 * (p[4] - 4.0 * p[3] + 6.0 * p[2] - 4.0 * p[1] + p[0]),
        p[5] - 5.0 * p[4] + 10.0 * p[3] - 10.0 * p[2] + 5.0 * p[1] - p[0],
    ]
}

/// `(value, d/du)` of a power-basis quintic at `u` (Horner).
fn quintic(c: &[f64; 6], u: f64) -> (f64, f64) {
    let value = ((((c[5] * u + c[4]) * u + c[3]) * u + c[2]) * u + c[1]) * u + c[0];
    let slope = (((5.0 * c[5] * u + 4.0 * c[4]) * u + 3.0 * c[3]) * u + 2.0 * c[2]) * u + c[1];
    (value, slope)
}

/// One Bézier corner of a curve, ready to evaluate.
#[derive(Clone, Debug, PartialEq)]
struct Section {
    /// `x(u)` in the power basis.
    x: [f64; 6],
    /// `y(u)` in the power basis.
    y: [f64; 6],
    /// `x` at `u = 0` and `u = 1`.
    x_range: [f64; 2],
    /// `u` at `U_TABLE_SIZE` evenly spaced `x` over `x_range`.
    u_at_x: [f64; U_TABLE_SIZE],
    /// `du/dx` there, times the spacing of the samples.
    scaled_slope_at_x: [f64; U_TABLE_SIZE],
    /// `(U_TABLE_SIZE − 1) / (x5 − x0)`: table cells per unit of `x`.
    cells_per_x: f64,
    /// `y(x)` tabulated from the exact evaluation (`None` if no table met the tolerances: the
    /// section is then evaluated exactly).
    table: Option<Arc<SectionTable>>,
}

impl Section {
    fn new(points: &ControlPoints) -> Result<Self, MillardError> {
        if !points.x.windows(2).all(|w| w[0] <= w[1]) || points.x[0] >= points.x[5] {
            return Err(MillardError::curve(format!("a section's x control points {:?} do not increase", points.x)));
        }
        let mut section = Section {
            x: power_basis(&points.x),
            y: power_basis(&points.y),
            x_range: [points.x[0], points.x[5]],
            u_at_x: [0.0; U_TABLE_SIZE],
            scaled_slope_at_x: [0.0; U_TABLE_SIZE],
            cells_per_x: (U_TABLE_SIZE - 1) as f64 / (points.x[5] - points.x[0]),
            table: None,
        };
        let spacing = (points.x[5] - points.x[0]) / (U_TABLE_SIZE - 1) as f64;
        // x(u) is monotone (its control points increase), so bisection finds each table entry.
        for i in 0..U_TABLE_SIZE {
            let target = section.x_at_fraction(i as f64 / (U_TABLE_SIZE - 1) as f64);
            let (mut lo, mut hi) = (0.0, 1.0);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if quintic(&section.x, mid).0 < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let u = 0.5 * (lo + hi);
            section.u_at_x[i] = u;
            section.scaled_slope_at_x[i] = spacing / quintic(&section.x, u).1;
        }
        let key = std::array::from_fn(|i| if i < 6 { points.x[i] } else { points.y[i - 6] });
        section.table = fit_once(key, section.x_range, |x| section.exact_value_and_slope(x));
        Ok(section)
    }

    /// `(y, dy/dx)` at `x` by inverting `x(u)` (OpenSim's evaluation).
    fn exact_value_and_slope(&self, x: f64) -> (f64, f64) {
        let u = self.parameter_at(x);
        let (y, dy_du) = quintic(&self.y, u);
        (y, dy_du / quintic(&self.x, u).1)
    }

    /// `(y, dy/dx)` at `x`: the table's, or the exact evaluation without one.
    #[inline]
    fn value_and_slope(&self, x: f64) -> (f64, f64) {
        match &self.table {
            Some(table) => table.value_and_slope(x),
            None => self.exact_value_and_slope(x),
        }
    }

    /// `y` at `x`: the table's, or the exact evaluation without one.
    #[inline]
    fn value(&self, x: f64) -> f64 {
        match &self.table {
            Some(table) => table.value(x),
            None => quintic(&self.y, self.parameter_at(x)).0,
        }
    }

    fn x_at_fraction(&self, fraction: f64) -> f64 {
        self.x_range[0] + fraction * (self.x_range[1] - self.x_range[0])
    }

    /// The `u ∈ [0, 1]` where `x(u) = x`: the table's cubic Hermite interpolation, then Newton
    /// kept inside a shrinking bracket (bisecting when a step would leave it), to round-off.
    fn parameter_at(&self, x: f64) -> f64 {
        // x ≥ x0 here, so truncation is the floor (and `as` saturates below at 0).
        let scaled = (x - self.x_range[0]) * self.cells_per_x;
        let cell = (scaled as usize).min(U_TABLE_SIZE - 2);
        let t = scaled - cell as f64;
        let (t2, t3) = (t * t, t * t * t);
        let guess = (2.0 * t3 - 3.0 * t2 + 1.0) * self.u_at_x[cell]
            + (t3 - 2.0 * t2 + t) * self.scaled_slope_at_x[cell]
            + (3.0 * t2 - 2.0 * t3) * self.u_at_x[cell + 1]
            + (t3 - t2) * self.scaled_slope_at_x[cell + 1];
        let mut u = guess.clamp(0.0, 1.0);
        let (mut lo, mut hi) = (0.0, 1.0);
        let scale = self.x_range[0].abs().max(self.x_range[1].abs());
        let tolerance = 4.0 * f64::EPSILON * scale;
        // A Newton step from within this of the root lands within ~1e-17 of it (the error
        // squares, times |x''/2x'| = O(10)): take it without checking.
        let last_step = 1e-9 * scale;
        for _ in 0..MAX_NEWTON_STEPS {
            let (value, slope) = quintic(&self.x, u);
            let error = value - x;
            if error.abs() <= tolerance {
                break;
            }
            if error < 0.0 {
                lo = u;
            } else {
                hi = u;
            }
            let step = if slope > 0.0 { u - error / slope } else { f64::NAN };
            if step > lo && step < hi && error.abs() < last_step {
                return step;
            }
            u = if step > lo && step < hi { step } else { 0.5 * (lo + hi) };
            if hi - lo <= f64::EPSILON {
                break;
            }
        }
        u
    }
}

/// A smooth segmented function: Bézier sections over `[x0, x1]`, straight lines outside.
#[derive(Clone, Debug, PartialEq)]
pub struct SegmentedCurve {
    sections: Vec<Section>,
    /// `(x, y, dy/dx)` at the left end, continued as a line to the left.
    start: [f64; 3],
    /// `(x, y, dy/dx)` at the right end, continued as a line to the right.
    end: [f64; 3],
}

impl SegmentedCurve {
    /// The curve through `corners` (each one's last point is the next one's first), extended
    /// left of the first by the line through `start = (x0, y0)` of slope `start_slope`, and right
    /// of the last by the line through `end` of slope `end_slope` (OpenSim's
    /// `SmoothSegmentedFunction(ctrlPtsX, ctrlPtsY, x0, x1, y0, y1, dydx0, dydx1, ...)`).
    pub fn new(corners: &[ControlPoints], start: [f64; 2], end: [f64; 2], slopes: [f64; 2]) -> Result<Self, MillardError> {
        let sections = corners.iter().map(Section::new).collect::<Result<Vec<_>, _>>()?;
        if sections.is_empty() {
            return Err(MillardError::curve("a curve needs at least one section"));
        }
        Ok(SegmentedCurve { sections, start: [start[0], start[1], slopes[0]], end: [end[0], end[1], slopes[1]] })
    }

    /// The curve's value at `x` (the sections' tables).
    #[inline]
    pub fn value(&self, x: f64) -> f64 {
        match self.locate(x) {
            Ok(section) => section.value(x),
            Err((value, _)) => value,
        }
    }

    /// The curve's value and first derivative `dy/dx` at `x` (the sections' tables).
    #[inline]
    pub fn value_and_slope(&self, x: f64) -> (f64, f64) {
        match self.locate(x) {
            Ok(section) => section.value_and_slope(x),
            Err(line) => line,
        }
    }

    /// The curve's value and slope at `x` as OpenSim evaluates it: `x(u) = x` solved for `u`,
    /// then `y(u)` (the reference the tables are checked against).
    pub fn exact_value_and_slope(&self, x: f64) -> (f64, f64) {
        match self.locate(x) {
            Ok(section) => section.exact_value_and_slope(x),
            Err(line) => line,
        }
    }

    /// The number of table cells of each section (0 for a section evaluated exactly).
    pub fn table_cells(&self) -> Vec<usize> {
        self.sections.iter().map(|s| s.table.as_ref().map_or(0, |t| t.cell_count())).collect()
    }

    /// The section holding `x`, or, outside the sections, the extension line's
    /// `(value, slope)`.
    #[inline]
    fn locate(&self, x: f64) -> Result<&Section, (f64, f64)> {
        let [x0, y0, slope0] = self.start;
        let [x1, y1, slope1] = self.end;
        if x < x0 {
            return Err((y0 + slope0 * (x - x0), slope0));
        }
        if x > x1 {
            return Err((y1 + slope1 * (x - x1), slope1));
        }
        // OpenSim's calcIndex: the first section with x0 ≤ x < x5, or the last at its very end.
        Ok(self.sections.iter().find(|s| x >= s.x_range[0] && x < s.x_range[1]).unwrap_or(&self.sections[self.sections.len() - 1]))
    }

    /// The domain of the Bézier sections, `[x0, x1]`.
    pub fn domain(&self) -> [f64; 2] {
        [self.start[0], self.end[0]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A corner between two lines: its ends and end slopes are the given ones to round-off,
    /// and its slope by central differences matches `value_and_slope` (h = 1e-6: truncation
    /// error ~1e-12 times the curve's third derivative).
    #[test]
    fn corner_meets_its_end_conditions() {
        let points = corner([1.0, 0.0, 0.0], [1.5, 1.0, 4.0], 0.6).unwrap();
        let curve = SegmentedCurve::new(&[points], [1.0, 0.0], [1.5, 1.0], [0.0, 4.0]).unwrap();
        let exact = |x: f64| curve.exact_value_and_slope(x);
        assert!(exact(1.0).0.abs() < 1e-15);
        assert!((exact(1.5).0 - 1.0).abs() < 1e-15);
        assert!(exact(1.0).1.abs() < 1e-12);
        assert!((exact(1.5).1 - 4.0).abs() < 1e-9);
        // The table: within its tolerances of the exact evaluation (scale 1 in value, 4 in slope).
        for i in 0..=1000 {
            let x = 1.0 + 0.5 * i as f64 / 1000.0;
            let ((v, s), (tv, ts)) = (exact(x), curve.value_and_slope(x));
            assert!((v - tv).abs() <= 1e-13 && (s - ts).abs() <= 4e-9, "x = {x}: {v} {s} vs table {tv} {ts}");
        }
        for i in 1..50 {
            let x = 1.0 + 0.5 * i as f64 / 50.0;
            let h = 1e-6;
            let numeric = (curve.value(x + h) - curve.value(x - h)) / (2.0 * h);
            assert!((numeric - curve.value_and_slope(x).1).abs() < 1e-7, "x = {x}");
        }
        // The straight extensions.
        assert_eq!(curve.value_and_slope(0.5), (0.0, 0.0));
        assert_eq!(curve.value_and_slope(2.0), (3.0, 4.0));
    }

    /// Tangent lines that meet far beyond the end points (slopes 10 and −10 between (0, 0) and
    /// (1, 1): they cross at (0.55, 5.5)) make no corner.
    #[test]
    fn corner_beyond_its_ends_is_refused() {
        assert!(corner([0.0, 0.0, 10.0], [1.0, 1.0, -10.0], 0.5).is_err());
    }
}
