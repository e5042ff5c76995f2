//! Closest points on an ellipsoid (Eberly's method, as OpenSim's `findClosestPoint`), one at a
//! time or, for the hybrid method's fan of samples, four at a time in lockstep.
//!
//! The general case is a Newton iteration on a polynomial whose tolerance (`|F| < 1e-9`) leaves
//! the root start-dependent where `F` is flat, so every sample runs exactly OpenSim's iteration
//! from OpenSim's start; the lockstep runs four such independent iterations side by side (the
//! same operations on each, hence the same bits), which only lets the processor overlap them.

use super::real::{Real, V3};

/// OpenSim's `ROUNDOFF_ERROR`, used for "is zero" tests.
const ROUNDOFF: f64 = 2e-13;
/// Newton's iterations before OpenSim gives up.
const MAX_ITERATIONS: usize = 64;

fn near_zero<T: Real>(x: T) -> bool {
    x.v().abs() <= ROUNDOFF
}

/// The closest point to `p` on the ellipsoid of semi-axes `a` (Eberly's method, as OpenSim's
/// `findClosestPoint`). With `forced_axis`, coordinate `i` of `p` is kept and the problem is
/// solved on that plane's ellipse; otherwise a coordinate of `p` that is zero selects that
/// planar case (the one whose other two radii sum smallest), else the general 3-D case, whose
/// Newton iteration returns `fallback` if it does not converge in 64 steps, as OpenSim leaves
/// its output untouched then.
pub fn closest_point<T: Real>(a: &V3<T>, p: &V3<T>, forced_axis: Option<usize>, fallback: V3<T>) -> V3<T> {
    match planar_axis(a, p, forced_axis) {
        Some(axis) => closest_planar(a, p, axis),
        None => {
            let problem = Problem::new(a, p);
            match problem.root(problem.start()) {
                Some((t, df)) => point_at_root(a, p, t, df),
                None => fallback,
            }
        }
    }
}

/// The sum of the unit vectors from the hybrid method's fan samples `r1 + chord·k/samples`
/// (`k = 1..samples−1`) to their closest points on the ellipsoid; a sample whose iteration
/// does not converge takes the previous sample's point (`first_fallback` for the first), as
/// OpenSim's sequential loop leaves it. The same result as [`closest_point`] one sample at a
/// time, bit for bit.
pub fn fan_direction_sum<T: Real>(a: &V3<T>, r1: &V3<T>, chord: &V3<T>, samples: usize, first_fallback: V3<T>) -> V3<T> {
    const LANES: usize = 4;
    let mut sum = V3::zeros();
    let mut previous = first_fallback;
    let mut k = 1;
    while k < samples - 1 {
        let count = (samples - 1 - k).min(LANES);
        let sample: [V3<T>; LANES] = std::array::from_fn(|i| *r1 + chord.s((k + i.min(count - 1)) as f64 / samples as f64));
        let axes: [Option<usize>; LANES] = std::array::from_fn(|i| planar_axis(a, &sample[i], None));
        let problems: [Problem; LANES] = std::array::from_fn(|i| Problem::new(a, &sample[i]));
        let roots = Problem::roots(&problems, std::array::from_fn(|i| problems[i].start()));
        for i in 0..count {
            let on_surface = match (axes[i], roots[i]) {
                (Some(axis), _) => closest_planar(a, &sample[i], axis),
                (None, Some((t, df))) => point_at_root(a, &sample[i], t, df),
                (None, None) => previous,
            };
            previous = on_surface;
            sum += super::geometry::unit(on_surface - sample[i]);
        }
        k += count;
    }
    sum
}

/// The planar case `p` falls in: `forced_axis`, else a coordinate of `p` that is zero (the one
/// whose other two radii sum smallest), else `None` (the general case).
fn planar_axis<T: Real>(a: &V3<T>, p: &V3<T>, forced_axis: Option<usize>) -> Option<usize> {
    forced_axis.or_else(|| {
        let mut chosen: Option<(usize, f64)> = None;
        for i in 0..3 {
            if near_zero(p[i]) {
                let sum = a[(i + 1) % 3].v() + a[(i + 2) % 3].v();
                if chosen.is_none_or(|(_, best)| sum < best) {
                    chosen = Some((i, sum));
                }
            }
        }
        chosen.map(|(i, _)| i)
    })
}

/// The closest point with coordinate `axis` of `p` kept, on that plane's ellipse.
fn closest_planar<T: Real>(a: &V3<T>, p: &V3<T>, axis: usize) -> V3<T> {
    match axis {
        0 => {
            let (y, z) = closest_on_ellipse(a[1], a[2], p.y, p.z);
            V3::new(p.x, y, z)
        }
        1 => {
            let (z, x) = closest_on_ellipse(a[2], a[0], p.z, p.x);
            V3::new(x, p.y, z)
        }
        _ => {
            let (x, y) = closest_on_ellipse(a[0], a[1], p.x, p.y);
            V3::new(x, y, p.z)
        }
    }
}

/// The general case's polynomial, on values: squared semi-axes, semi-axes and the point.
#[derive(Clone, Copy)]
struct Problem {
    squared: [f64; 3],
    radii: [f64; 3],
    point: [f64; 3],
}

impl Problem {
    fn new<T: Real>(a: &V3<T>, p: &V3<T>) -> Problem {
        let (av, pv) = (a.value(), p.value());
        Problem { squared: [av.x * av.x, av.y * av.y, av.z * av.z], radii: [av.x, av.y, av.z], point: [pv.x, pv.y, pv.z] }
    }

    /// OpenSim's start: 0 inside the ellipsoid, else the largest radius times `|p|`.
    fn start(&self) -> f64 {
        let ([ax, ay, az], [u, v, w]) = (self.radii, self.point);
        let inside = (u / ax).powi(2) + (v / ay).powi(2) + (w / az).powi(2) < 1.0;
        if inside {
            0.0
        } else {
            ax.max(ay).max(az) * nalgebra::Vector3::new(u, v, w).norm()
        }
    }

    /// `F(t)` and `F'(t)`.
    #[inline(always)]
    fn residual(&self, t: f64) -> (f64, f64) {
        let ([a0, a1, a2], [u, v, w]) = (self.squared, self.point);
        let (pp, qq, rr) = (t + a0, t + a1, t + a2);
        let f = (pp * qq * rr).powi(2) - a0 * u * u * (qq * rr).powi(2) - a1 * v * v * (pp * rr).powi(2) - a2 * w * w * (pp * qq).powi(2);
        let df = 2.0
            * (pp * qq * rr * (qq * rr + pp * rr + pp * qq)
                - a0 * u * u * qq * rr * (qq + rr)
                - a1 * v * v * pp * rr * (pp + rr)
                - a2 * w * w * pp * qq * (pp + qq));
        (f, df)
    }

    /// Newton's iteration from `t` to `|F| < 1e-9`: the root and `F'` there, or `None` after
    /// 64 steps.
    fn root(&self, mut t: f64) -> Option<(f64, f64)> {
        for _ in 0..MAX_ITERATIONS {
            let (f, df) = self.residual(t);
            if f.abs() < 1e-9 {
                return Some((t, df));
            }
            t -= f / df;
        }
        None
    }

    /// [`Problem::root`] for several problems side by side, each on its own iterates.
    fn roots<const N: usize>(problems: &[Problem; N], mut t: [f64; N]) -> [Option<(f64, f64)>; N] {
        let mut found = [None; N];
        for _ in 0..MAX_ITERATIONS {
            let mut pending = false;
            for i in 0..N {
                if found[i].is_none() {
                    let (f, df) = problems[i].residual(t[i]);
                    if f.abs() < 1e-9 {
                        found[i] = Some((t[i], df));
                    } else {
                        t[i] -= f / df;
                        pending = true;
                    }
                }
            }
            if !pending {
                break;
            }
        }
        found
    }
}

/// The closest point for Newton's root `t` (with `F'(t)`, `df`): Newton's iteration runs on the
/// values; the derivatives of the root then follow from the implicit function theorem,
/// `dt = −(∂F/∂p · dp) / F'(t)`, which is exact at the root and costs one evaluation of `F`
/// instead of an iteration in duals.
fn point_at_root<T: Real>(a: &V3<T>, p: &V3<T>, t: f64, df: f64) -> V3<T> {
    let (u, v, w) = (p.x, p.y, p.z);
    let (a0, a1, a2) = (a.x * a.x, a.y * a.y, a.z * a.z);
    let tc = T::c(t);
    let (pp, qq, rr) = (tc + a0, tc + a1, tc + a2);
    let fd = (pp * qq * rr).powi(2) - a0 * u * u * (qq * rr).powi(2) - a1 * v * v * (pp * rr).powi(2) - a2 * w * w * (pp * qq).powi(2);
    let t = tc - (fd - T::c(fd.v())) / df;
    let (pp, qq, rr) = (t + a0, t + a1, t + a2);
    V3::new(a0 * u / pp, a1 * v / qq, a2 * w / rr)
}

/// Closest point to `(u, v)` on the ellipse `(x/α)² + (y/β)² = 1`.
fn closest_on_ellipse<T: Real>(alpha: T, beta: T, u: T, v: T) -> (T, T) {
    let (zero_u, zero_v) = (near_zero(u), near_zero(v));
    let (al, be) = (alpha.v(), beta.v());
    if zero_u && zero_v {
        return if al < be { (if u.v() < 0.0 { -alpha } else { alpha }, v) } else { (u, if v.v() < 0.0 { -beta } else { beta }) };
    }
    if zero_u {
        if al >= be || v.v().abs() >= be - al * al / be {
            return (u, if v.v() >= 0.0 { beta } else { -beta });
        }
        let y = beta * beta * v / (beta * beta - alpha * alpha);
        return (alpha * (-(y / beta).powi(2) + 1.0).abs().sqrt(), y);
    }
    if zero_v {
        if be >= al || u.v().abs() >= al - be * be / al {
            return (if u.v() >= 0.0 { alpha } else { -alpha }, v);
        }
        let x = alpha * alpha * u / (alpha * alpha - beta * beta);
        return (x, beta * (-(x / alpha).powi(2) + 1.0).abs().sqrt());
    }
    // Newton on the values, then the implicit-function derivative of the root (see
    // `closest_point`).
    let (uv, vv) = (u.v(), v.v());
    let (a2, b2) = (al * al, be * be);
    let inside = (uv / al).powi(2) + (vv / be).powi(2) < 1.0;
    let mut t = if inside { 0.0 } else { al.max(be) * (uv * uv + vv * vv).sqrt() };
    let mut df = 1.0;
    for _ in 0..64 {
        let (pp, qq) = (t + a2, t + b2);
        let f = (pp * qq).powi(2) - a2 * uv * uv * qq * qq - b2 * vv * vv * pp * pp;
        df = 2.0 * (pp * qq * (pp + qq) - a2 * uv * uv * qq - b2 * vv * vv * pp);
        if f.abs() < 1e-9 {
            break;
        }
        t -= f / df;
    }
    let (a2, b2) = (alpha * alpha, beta * beta);
    let tc = T::c(t);
    let (pp, qq) = (tc + a2, tc + b2);
    let f = (pp * qq).powi(2) - a2 * u * u * qq * qq - b2 * v * v * pp * pp;
    let t = tc - (f - T::c(f.v())) / df;
    let (pp, qq) = (t + a2, t + b2);
    (a2 * u / pp, b2 * v / qq)
}
