//! Scalar functions of one variable, as OpenSim uses them for joint transforms, coupling
//! constraints and moving path points.
//!
//! Every function is defined on the whole real line: splines and piecewise-linear functions
//! extrapolate linearly with their end slopes, as OpenSim does.

use serde::{Deserialize, Serialize};

mod lanes;

/// A function `y = f(x)` of one variable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Function {
    /// `f(x) = value`.
    Constant {
        /// The constant value.
        value: f64,
    },
    /// `f(x) = slope·x + intercept` (OpenSim's `LinearFunction`, coefficients `[slope, intercept]`).
    Linear {
        /// Slope.
        slope: f64,
        /// Value at `x = 0`.
        intercept: f64,
    },
    /// Straight segments between knots; linear extrapolation with the end segments' slopes.
    PiecewiseLinear(Knots),
    /// OpenSim's `SimmSpline`: the cubic spline of Forsythe, Malcolm and Moler (see [`Spline`]).
    SimmSpline(Spline),
    /// `f(x) = c[0]·x^(n-1) + … + c[n-1]` (coefficients from the highest power down, as
    /// OpenSim's `PolynomialFunction`).
    Polynomial {
        /// Coefficients, highest power first.
        coefficients: Vec<f64>,
    },
    /// `f(x) = scale·g(x)` (OpenSim's `MultiplierFunction`).
    Multiplier {
        /// The factor.
        scale: f64,
        /// The function scaled.
        function: Box<Function>,
    },
}

impl Function {
    /// The identity `f(x) = x`.
    pub fn identity() -> Self {
        Function::Linear { slope: 1.0, intercept: 0.0 }
    }

    /// `f(x)`.
    pub fn value(&self, x: f64) -> f64 {
        match self {
            Function::Constant { value } => *value,
            Function::Linear { slope, intercept } => slope * x + intercept,
            Function::PiecewiseLinear(knots) => piecewise_linear(knots, x).0,
            Function::SimmSpline(spline) => spline.value(x),
            Function::Polynomial { coefficients } => coefficients.iter().fold(0.0, |acc, c| acc * x + c),
            Function::Multiplier { scale, function } => scale * function.value(x),
        }
    }

    /// `df/dx`.
    pub fn derivative(&self, x: f64) -> f64 {
        match self {
            Function::Constant { .. } => 0.0,
            Function::Linear { slope, .. } => *slope,
            Function::PiecewiseLinear(knots) => piecewise_linear(knots, x).1,
            Function::SimmSpline(spline) => spline.derivative(x),
            Function::Polynomial { coefficients } => {
                let n = coefficients.len();
                coefficients.iter().take(n.saturating_sub(1)).enumerate().fold(0.0, |acc, (i, c)| acc * x + c * (n - 1 - i) as f64)
            }
            Function::Multiplier { scale, function } => scale * function.derivative(x),
        }
    }

    /// `d²f/dx²` (0 for piecewise-linear functions and outside a spline's knots).
    pub fn second_derivative(&self, x: f64) -> f64 {
        match self {
            Function::Constant { .. } | Function::Linear { .. } | Function::PiecewiseLinear(_) => 0.0,
            Function::SimmSpline(spline) => spline.second_derivative(x),
            Function::Polynomial { coefficients } => {
                let n = coefficients.len();
                coefficients.iter().take(n.saturating_sub(2)).enumerate().fold(0.0, |acc, (i, c)| {
                    let power = (n - 1 - i) as f64;
                    acc * x + c * power * (power - 1.0)
                })
            }
            Function::Multiplier { scale, function } => scale * function.second_derivative(x),
        }
    }

    /// True when the function does not depend on its argument.
    pub fn is_constant(&self) -> bool {
        match self {
            Function::Constant { .. } => true,
            Function::Linear { slope, .. } => *slope == 0.0,
            Function::Multiplier { scale, function } => *scale == 0.0 || function.is_constant(),
            Function::Polynomial { coefficients } => coefficients.len() <= 1,
            _ => false,
        }
    }

    /// `Some((slope, intercept))` when the function is exactly affine over the whole real line.
    ///
    /// A two-knot spline or piecewise-linear function is affine: both extrapolate with the
    /// slope of their only segment.
    pub fn as_affine(&self) -> Option<(f64, f64)> {
        match self {
            Function::Constant { value } => Some((0.0, *value)),
            Function::Linear { slope, intercept } => Some((*slope, *intercept)),
            Function::PiecewiseLinear(k) | Function::SimmSpline(Spline { knots: k, .. }) if k.x.len() == 2 => {
                let slope = (k.y[1] - k.y[0]) / (k.x[1] - k.x[0]);
                Some((slope, k.y[0] - slope * k.x[0]))
            }
            Function::Polynomial { coefficients } => match coefficients.as_slice() {
                [] => Some((0.0, 0.0)),
                [c] => Some((0.0, *c)),
                [a, b] => Some((*a, *b)),
                _ => None,
            },
            Function::Multiplier { scale, function } => function.as_affine().map(|(a, b)| (scale * a, scale * b)),
            _ => None,
        }
    }

    /// Checks that every number is finite and knots are strictly increasing.
    pub fn check(&self) -> Result<(), String> {
        let finite = |v: f64, what: &str| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("{what} is {v}, not a finite number"))
            }
        };
        match self {
            Function::Constant { value } => finite(*value, "value"),
            Function::Linear { slope, intercept } => {
                finite(*slope, "slope")?;
                finite(*intercept, "intercept")
            }
            Function::PiecewiseLinear(k) | Function::SimmSpline(Spline { knots: k, .. }) => k.check(),
            Function::Polynomial { coefficients } => coefficients.iter().try_for_each(|c| finite(*c, "a coefficient")),
            Function::Multiplier { scale, function } => {
                finite(*scale, "scale")?;
                function.check()
            }
        }
    }
}

/// Knots `(x[i], y[i])` of an interpolating function, `x` strictly increasing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Knots {
    /// Abscissae, strictly increasing.
    pub x: Vec<f64>,
    /// Ordinates, one per abscissa.
    pub y: Vec<f64>,
}

impl Knots {
    /// Checks that there are at least two knots, `x` and `y` have one length, every value is
    /// finite and `x` increases strictly.
    pub fn check(&self) -> Result<(), String> {
        if self.x.len() != self.y.len() {
            return Err(format!("{} x values but {} y values", self.x.len(), self.y.len()));
        }
        if self.x.len() < 2 {
            return Err(format!("{} knots; at least 2 are needed", self.x.len()));
        }
        if let Some(v) = self.x.iter().chain(&self.y).find(|v| !v.is_finite()) {
            return Err(format!("knot value {v} is not a finite number"));
        }
        if let Some(i) = (1..self.x.len()).find(|&i| self.x[i] <= self.x[i - 1]) {
            return Err(format!("knots are not strictly increasing: x[{}] = {} follows x[{}] = {}", i, self.x[i], i - 1, self.x[i - 1]));
        }
        Ok(())
    }

    /// Index `k` of the segment `[x[k], x[k+1]]` that holds `x` (`x` inside the knot range).
    fn segment(&self, x: f64) -> usize {
        let n = self.x.len();
        // partition_point gives the first knot greater than x.
        self.x.partition_point(|&xk| xk <= x).clamp(1, n - 1) - 1
    }
}

fn piecewise_linear(knots: &Knots, x: f64) -> (f64, f64) {
    let k = knots.segment(x);
    let slope = (knots.y[k + 1] - knots.y[k]) / (knots.x[k + 1] - knots.x[k]);
    (knots.y[k] + slope * (x - knots.x[k]), slope)
}

/// OpenSim's `SimmSpline`: the interpolating cubic spline of Forsythe, Malcolm and Moler
/// (*Computer Methods for Mathematical Computations*, 1977, routine `SPLINE`).
///
/// On segment `k`, `s(x) = y[k] + b[k]·dx + c[k]·dx² + d[k]·dx³` with `dx = x - x[k]`.
/// The end conditions are not "natural": the spline's third derivative at each end equals that
/// of the cubic through the four nearest knots. With three knots both conditions reduce to a
/// constant second derivative, so the spline is the parabola through the knots; with two it is
/// the straight line. Outside the knots it continues linearly with the end slopes `b`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Knots", into = "Knots")]
pub struct Spline {
    knots: Knots,
    b: Vec<f64>,
    c: Vec<f64>,
    d: Vec<f64>,
}

impl TryFrom<Knots> for Spline {
    type Error = String;

    fn try_from(knots: Knots) -> Result<Self, String> {
        knots.check()?;
        let (b, c, d) = fmm_coefficients(&knots.x, &knots.y);
        Ok(Spline { knots, b, c, d })
    }
}

impl From<Spline> for Knots {
    fn from(spline: Spline) -> Knots {
        spline.knots
    }
}

impl Spline {
    /// The knots the spline interpolates.
    pub fn knots(&self) -> &Knots {
        &self.knots
    }

    /// `s(x)`.
    pub fn value(&self, x: f64) -> f64 {
        let (xs, ys, n) = (&self.knots.x, &self.knots.y, self.knots.x.len());
        if x < xs[0] {
            return ys[0] + (x - xs[0]) * self.b[0];
        }
        if x > xs[n - 1] {
            return ys[n - 1] + (x - xs[n - 1]) * self.b[n - 1];
        }
        let k = self.knots.segment(x);
        let dx = x - xs[k];
        ys[k] + dx * (self.b[k] + dx * (self.c[k] + dx * self.d[k]))
    }

    /// `d²s/dx²` (0 outside the knots, where the spline is linear).
    pub fn second_derivative(&self, x: f64) -> f64 {
        let (xs, n) = (&self.knots.x, self.knots.x.len());
        if x < xs[0] || x > xs[n - 1] {
            return 0.0;
        }
        let k = self.knots.segment(x);
        let dx = x - xs[k];
        2.0 * self.c[k] + 6.0 * dx * self.d[k]
    }

    /// `ds/dx`.
    pub fn derivative(&self, x: f64) -> f64 {
        let (xs, n) = (&self.knots.x, self.knots.x.len());
        if x < xs[0] {
            return self.b[0];
        }
        if x > xs[n - 1] {
            return self.b[n - 1];
        }
        let k = self.knots.segment(x);
        let dx = x - xs[k];
        self.b[k] + dx * (2.0 * self.c[k] + 3.0 * dx * self.d[k])
    }
}

/// Coefficients `(b, c, d)` of the Forsythe-Malcolm-Moler spline through `(x, y)`.
///
/// With `h[i] = x[i+1] - x[i]`, slopes `Δ[i] = (y[i+1] - y[i]) / h[i]` and unknowns
/// `σ[i] = s''(x[i]) / 6`, interior knots satisfy
/// `h[i-1]·σ[i-1] + 2(h[i-1] + h[i])·σ[i] + h[i]·σ[i+1] = Δ[i] - Δ[i-1]`; the end rows set
/// `(σ[1] - σ[0]) / h[0]` and `(σ[n-1] - σ[n-2]) / h[n-2]` to the third divided differences of
/// the first and last four knots (zero when there are only three).
fn fmm_coefficients(x: &[f64], y: &[f64]) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let n = x.len();
    let h: Vec<f64> = (0..n - 1).map(|i| x[i + 1] - x[i]).collect();
    let slope: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    if n == 2 {
        return (vec![slope[0]; 2], vec![0.0; 2], vec![0.0; 2]);
    }
    // Tridiagonal system: diagonal `diag`, symmetric off-diagonal h[i] between rows i and i+1.
    let mut diag = vec![0.0; n];
    let mut rhs = vec![0.0; n];
    diag[0] = -h[0];
    diag[n - 1] = -h[n - 2];
    for i in 1..n - 1 {
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        rhs[i] = slope[i] - slope[i - 1];
    }
    if n > 3 {
        let third_difference = |j: usize| {
            // Third divided difference of the knots j..j+3.
            let second_a = (slope[j + 1] - slope[j]) / (x[j + 2] - x[j]);
            let second_b = (slope[j + 2] - slope[j + 1]) / (x[j + 3] - x[j + 1]);
            (second_b - second_a) / (x[j + 3] - x[j])
        };
        rhs[0] = h[0] * h[0] * third_difference(0);
        rhs[n - 1] = -h[n - 2] * h[n - 2] * third_difference(n - 4);
    }
    // Gaussian elimination down the band, then back substitution.
    for i in 1..n {
        let factor = h[i - 1] / diag[i - 1];
        diag[i] -= factor * h[i - 1];
        rhs[i] -= factor * rhs[i - 1];
    }
    let mut sigma = vec![0.0; n];
    sigma[n - 1] = rhs[n - 1] / diag[n - 1];
    for i in (0..n - 1).rev() {
        sigma[i] = (rhs[i] - h[i] * sigma[i + 1]) / diag[i];
    }
    let mut b = vec![0.0; n];
    let mut c = vec![0.0; n];
    let mut d = vec![0.0; n];
    for i in 0..n - 1 {
        b[i] = slope[i] - h[i] * (sigma[i + 1] + 2.0 * sigma[i]);
        c[i] = 3.0 * sigma[i];
        d[i] = (sigma[i + 1] - sigma[i]) / h[i];
    }
    b[n - 1] = slope[n - 2] + h[n - 2] * (sigma[n - 2] + 2.0 * sigma[n - 1]);
    c[n - 1] = 3.0 * sigma[n - 1];
    d[n - 1] = d[n - 2];
    (b, c, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spline(x: &[f64], y: &[f64]) -> Spline {
        Spline::try_from(Knots { x: x.to_vec(), y: y.to_vec() }).unwrap()
    }

    #[test]
    fn spline_reproduces_a_cubic_exactly() {
        // The FMM end conditions match the third derivative of the cubic through the end
        // knots, so a cubic polynomial is reproduced to rounding error.
        let f = |x: f64| 0.5 * x * x * x - x * x + 2.0 * x - 1.0;
        let xs = [-1.0, -0.2, 0.5, 1.1, 2.0, 3.0];
        let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
        let s = spline(&xs, &ys);
        for i in 0..=60 {
            let x = -1.0 + 4.0 * i as f64 / 60.0;
            assert!((s.value(x) - f(x)).abs() < 1e-12, "x = {x}");
            let df = 1.5 * x * x - 2.0 * x + 2.0;
            assert!((s.derivative(x) - df).abs() < 1e-11, "x = {x}");
        }
    }

    #[test]
    fn three_knot_spline_is_the_parabola_through_them() {
        let f = |x: f64| 2.0 * x * x - 3.0 * x + 0.25;
        let xs = [-0.174533, 0.0, 0.436332];
        let ys: Vec<f64> = xs.iter().map(|&x| f(x)).collect();
        let s = spline(&xs, &ys);
        for x in [-0.17, -0.05, 0.1, 0.3, 0.43] {
            assert!((s.value(x) - f(x)).abs() < 1e-14);
        }
        // Linear extrapolation with the end slope beyond the last knot.
        let end = 0.436332;
        assert!((s.value(end + 0.1) - (f(end) + 0.1 * (4.0 * end - 3.0))).abs() < 1e-13);
    }

    #[test]
    fn two_knot_functions_are_affine() {
        let s = Function::SimmSpline(spline(&[0.0, 2.61799], &[0.0, -0.633555]));
        let (a, b) = s.as_affine().unwrap();
        assert!((a + 0.633555 / 2.61799).abs() < 1e-15 && b == 0.0);
        assert!((s.value(3.0) - a * 3.0).abs() < 1e-15);
    }

    #[test]
    fn unsorted_knots_are_refused() {
        let err = Spline::try_from(Knots { x: vec![0.0, 1.0, 0.5], y: vec![0.0; 3] }).unwrap_err();
        assert!(err.contains("not strictly increasing"), "{err}");
    }

    #[test]
    fn polynomial_value_and_derivatives() {
        let p = Function::Polynomial { coefficients: vec![2.0, -1.0, 3.0] }; // 2x² - x + 3
        assert_eq!(p.value(2.0), 9.0);
        assert_eq!(p.derivative(2.0), 7.0);
        assert_eq!(p.second_derivative(2.0), 4.0);
    }

    #[test]
    fn spline_second_derivative_matches_differences() {
        let s = spline(&[-1.0, -0.2, 0.5, 1.1, 2.0], &[0.3, -0.1, 0.4, 1.0, 0.2]);
        for x in [-0.9, -0.1, 0.7, 1.5] {
            let h = 1e-5;
            let fd = (s.derivative(x + h) - s.derivative(x - h)) / (2.0 * h);
            assert!((s.second_derivative(x) - fd).abs() < 1e-7, "x = {x}");
        }
    }
}
