//! A [`Function`] and its first two derivatives on lanes of arguments, one per person: the
//! same values as [`Function::value`], [`Function::derivative`] and
//! [`Function::second_derivative`] lane by lane, with a spline's segments found for all lanes
//! at once (no branch per lane) instead of three searches per lane.

use super::{Function, Spline};
use crate::lanes::Lanes;

impl Function {
    /// `[f(x), f′(x), f″(x)]` at each lane of `x`: lane `l` holds the same numbers as `value`,
    /// `derivative` and `second_derivative` at `x.0[l]` (up to the sign of a zero) for finite
    /// `x`. Linear functions and splines are evaluated on all lanes at once, other functions
    /// lane by lane.
    #[inline(always)]
    pub fn jets_lanes<const L: usize>(&self, x: &Lanes<L>) -> [Lanes<L>; 3] {
        match self {
            Function::Linear { slope, intercept } => [*x * *slope + *intercept, Lanes::splat(*slope), Lanes::ZERO],
            Function::SimmSpline(spline) => spline.jets_lanes(x),
            other => other.jets_lanes_otherwise(x),
        }
    }

    /// [`Function::jets_lanes`] for the functions other than linear ones and splines (kept out
    /// of line: a multiplier's function is evaluated through it again).
    fn jets_lanes_otherwise<const L: usize>(&self, x: &Lanes<L>) -> [Lanes<L>; 3] {
        if let Function::Multiplier { scale, function } = self {
            return function.jets_lanes(x).map(|v| *scale * v);
        }
        let mut out = [Lanes::ZERO; 3];
        for l in 0..L {
            let v = x.0[l];
            (out[0].0[l], out[1].0[l], out[2].0[l]) = (self.value(v), self.derivative(v), self.second_derivative(v));
        }
        out
    }
}

impl Spline {
    /// [`Function::jets_lanes`] for a spline. Each lane's segment is the count of knots at or
    /// below it (what [`Knots::segment`](super::Knots)'s `partition_point` finds in the
    /// increasing knots), clamped to the segments, counted for all lanes at once. Outside the
    /// knots the end segment's linear continuation is the cubic with `c = d = 0` from the end
    /// knot, which gives the same numbers as [`Spline::value`]'s `y₀ + (x − x₀)·b₀` (the extra
    /// terms are exact zeros).
    #[inline(always)]
    fn jets_lanes<const L: usize>(&self, x: &Lanes<L>) -> [Lanes<L>; 3] {
        let (xs, ys, n) = (&self.knots.x, &self.knots.y, self.knots.x.len());
        let mut count = [0usize; L];
        for knot in xs {
            for l in 0..L {
                count[l] += usize::from(*knot <= x.0[l]);
            }
        }
        let (mut start, mut y, mut b, mut c, mut d) = (Lanes::ZERO, Lanes::ZERO, Lanes::ZERO, Lanes::ZERO, Lanes::ZERO);
        for l in 0..L {
            let v = x.0[l];
            let (below, above) = (v < xs[0], v > xs[n - 1]);
            let segment = count[l].clamp(1, n - 1) - 1;
            let k = if below {
                0
            } else if above {
                n - 1
            } else {
                segment
            };
            let curved = !(below || above);
            (start.0[l], y.0[l], b.0[l]) = (xs[k], ys[k], self.b[k]);
            (c.0[l], d.0[l]) = if curved { (self.c[k], self.d[k]) } else { (0.0, 0.0) };
        }
        let dx = *x - start;
        [y + dx * (b + dx * (c + dx * d)), b + dx * (2.0 * c + 3.0 * dx * d), 2.0 * c + 6.0 * dx * d]
    }
}
