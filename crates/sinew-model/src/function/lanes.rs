//! A [`Function`] and its first two derivatives on lanes of arguments, one per person: the
//! same values as [`Function::value`], [`Function::derivative`] and
//! [`Function::second_derivative`] lane by lane, with one segment search per lane for a spline
//! instead of three.

use super::{Function, Spline};
use crate::lanes::Lanes;

impl Function {
    /// `[f(x), f′(x), f″(x)]` at each lane of `x`: lane `l` holds the same numbers as `value`,
    /// `derivative` and `second_derivative` at `x.0[l]` (up to the sign of a zero) for finite
    /// `x`. Linear functions are evaluated on all lanes at once; a spline finds each lane's
    /// segment and evaluates its cubic on all lanes at once; other functions lane by lane.
    #[inline]
    pub fn jets_lanes<const L: usize>(&self, x: &Lanes<L>) -> [Lanes<L>; 3] {
        match self {
            Function::Linear { slope, intercept } => [*x * *slope + *intercept, Lanes::splat(*slope), Lanes::ZERO],
            Function::SimmSpline(spline) => spline.jets_lanes(x),
            Function::Multiplier { scale, function } => function.jets_lanes(x).map(|v| *scale * v),
            other => {
                let mut out = [Lanes::ZERO; 3];
                for l in 0..L {
                    let v = x.0[l];
                    (out[0].0[l], out[1].0[l], out[2].0[l]) = (other.value(v), other.derivative(v), other.second_derivative(v));
                }
                out
            }
        }
    }
}

impl Spline {
    /// [`Function::jets_lanes`] for a spline. Outside the knots the end segment's linear
    /// continuation is the cubic with `c = d = 0` from the end knot, which gives the same
    /// numbers as [`Spline::value`]'s `y₀ + (x − x₀)·b₀` (the extra terms are exact zeros).
    #[inline(always)]
    fn jets_lanes<const L: usize>(&self, x: &Lanes<L>) -> [Lanes<L>; 3] {
        let (xs, ys, n) = (&self.knots.x, &self.knots.y, self.knots.x.len());
        let (mut start, mut y, mut b, mut c, mut d) = (Lanes::ZERO, Lanes::ZERO, Lanes::ZERO, Lanes::ZERO, Lanes::ZERO);
        for l in 0..L {
            let v = x.0[l];
            let (k, curved) = if v < xs[0] {
                (0, false)
            } else if v > xs[n - 1] {
                (n - 1, false)
            } else {
                (self.knots.segment(v), true)
            };
            (start.0[l], y.0[l], b.0[l]) = (xs[k], ys[k], self.b[k]);
            if curved {
                (c.0[l], d.0[l]) = (self.c[k], self.d[k]);
            }
        }
        let dx = *x - start;
        [y + dx * (b + dx * (c + dx * d)), b + dx * (2.0 * c + 3.0 * dx * d), 2.0 * c + 6.0 * dx * d]
    }
}
