//! Wrapping a straight segment over an ellipsoid, reproducing OpenSim 4.x's `WrapEllipsoid`.
//!
//! OpenSim's ellipsoid wrap is not a geodesic: it chooses a plane through both path points and
//! a point `c1` on the surface (by one of three methods), finds the tangent points in that plane
//! by a damped Gauss-Newton solve, and measures the path as a polyline over the ellipse where the
//! plane cuts the ellipsoid. sinew reproduces those steps, constants included, so that lengths
//! agree with OpenSim's to rounding; the comments say what each step does and why it matters.
//!
//! All work happens in normalised units (scaled so that the mean radius is 1).

pub use super::closest::closest_point;
use super::closest::fan_direction_sum;
use super::geometry::unit;
use super::real::{Real, V3};
use sinew_model::{Quadrant, WrapMethod};
use std::f64::consts::PI;

/// A point counts as inside when `Σ(p_i/a_i)² − 1` is below this.
const INSIDE_TOLERANCE: f64 = -1e-4;
/// Hybrid method: at or below this axis alignment the fan solution is used alone...
const BLEND_MIN: f64 = 0.7073;
/// ...and at or above this the axial solution alone.
const BLEND_MAX: f64 = 0.9;
/// Hybrid method: the axial solution fades out when its plane crossing nears the chord's ends.
const BOUNDARY_BLEND: f64 = 0.3;
/// Fan samples along the chord (samples `k/300` for `k = 1..=298`).
const FAN_SAMPLES: usize = 300;
/// Target length of one surface segment (m, model units).
const SEGMENT_LENGTH: f64 = 0.001;
/// Most surface segments.
const MAX_SEGMENTS: usize = 499;

/// Result of wrapping one segment over an ellipsoid, in the ellipsoid's frame (model units).
#[derive(Clone, Debug, PartialEq)]
pub enum EllipsoidWrap<T> {
    /// The straight segment does not pass through the ellipsoid.
    NoWrap,
    /// A path point is inside the ellipsoid: OpenSim keeps the straight segment.
    Inside,
    /// The path wraps: tangent points (first near `p1`), and the length over the surface.
    Wrapped {
        /// Tangent point where the path from `p1` meets the surface.
        r1: V3<T>,
        /// Tangent point where the path leaves the surface towards `p2`.
        r2: V3<T>,
        /// Length of the path over the surface from `r1` to `r2`.
        length: T,
    },
}

/// `Σ(p_i/a_i)² − 1`.
fn level<T: Real>(a: &V3<T>, p: &V3<T>) -> T {
    p.component_div(a).norm_squared() - 1.0
}

/// Wraps the segment `p1`–`p2` (ellipsoid frame, m) over the ellipsoid of semi-axes `radii`.
pub fn wrap<T: Real>(radii: [f64; 3], method: WrapMethod, quadrant: Quadrant, p1: V3<T>, p2: V3<T>) -> EllipsoidWrap<T> {
    let factor = 3.0 / (radii[0] + radii[1] + radii[2]);
    let a = V3::c(radii[0], radii[1], radii[2]).s(factor);
    let p1 = p1.s(factor);
    let p2 = p2.s(factor);
    let p1e = level(&a, &p1);
    let p2e = level(&a, &p2);
    if p1e.v() < INSIDE_TOLERANCE || p2e.v() < INSIDE_TOLERANCE {
        return EllipsoidWrap::Inside;
    }
    let d12 = p1 - p2;
    if (unit(p1).dot(&unit(p2)).v() - 1.0).abs() < 1e-4 {
        return EllipsoidWrap::NoWrap; // both points on one ray from the centre
    }
    // The segment must pierce the ellipsoid twice: x(λ) = p2 + λ·d12, 0 < λ < 1.
    let f1 = d12.component_div(&a);
    let f2 = p2.component_div(&a);
    let (qa, qb, qc) = (f1.dot(&f1), f1.dot(&f2) * 2.0, f2.dot(&f2) - 1.0);
    let disc = qb * qb - qa * qc * 4.0;
    if disc.v() < 0.0 {
        return EllipsoidWrap::NoWrap;
    }
    let l1 = (-qb + disc.sqrt()) / (qa * 2.0);
    let l2 = (-qb - disc.sqrt()) / (qa * 2.0);
    let (l1v, l2v) = (l1.v(), l2.v());
    if !(l1v > 0.0 && l1v < 1.0 && l2v > 0.0 && l2v < 1.0) {
        return EllipsoidWrap::NoWrap;
    }
    let mut r1 = p2 + d12 * l1;
    let mut r2 = p2 + d12 * l2;
    let chord = r2 - r1;

    // Axial candidates: where the chord crosses each coordinate plane, and the closest point
    // on that plane's ellipse. (A zero chord component gives ±inf or NaN; its alignment is then
    // 0 and it is never chosen.)
    let u = unit(d12);
    let mut alignment = [u.x.abs(), u.y.abs(), u.z.abs()];
    let mut crossing = [T::c(0.0); 3];
    let mut axial = [V3::zeros(); 3];
    for i in 0..3 {
        crossing[i] = -r1[i] / chord[i];
        let sv = r1 + chord * crossing[i];
        axial[i] = closest_point(&a, &sv, Some(i), sv);
    }
    let mut best = 0;
    for i in 1..3 {
        if alignment[i].v() > alignment[best].v() {
            best = i;
        }
    }

    let mut fan_weight = T::c(f64::NEG_INFINITY);
    let mut c1;
    match method {
        WrapMethod::Axial => c1 = axial[best],
        WrapMethod::Hybrid => {
            if alignment[best].v() > BLEND_MIN {
                let t = crossing[best];
                let s = if !(0.0..=1.0).contains(&t.v()) {
                    T::c(0.0)
                } else if t.v() < BOUNDARY_BLEND {
                    t / BOUNDARY_BLEND
                } else if t.v() > 1.0 - BOUNDARY_BLEND {
                    (-t + 1.0) / BOUNDARY_BLEND
                } else {
                    T::c(1.0)
                };
                if s.v() < 1.0 {
                    alignment[best] = s * (alignment[best] - BLEND_MIN) + BLEND_MIN;
                }
            }
            c1 = axial[best];
            if alignment[best].v() < BLEND_MAX {
                let midpoint = r1 + chord.s(0.5);
                let fan_point = midpoint + unit(fan_direction_sum(&a, &r1, &chord, FAN_SAMPLES, axial[0]));
                if alignment[best].v() <= BLEND_MIN {
                    c1 = closest_point(&a, &fan_point, None, c1);
                    fan_weight = T::c(1.0);
                } else {
                    let tau = (alignment[best] - BLEND_MIN) / (BLEND_MAX - BLEND_MIN);
                    let fan_on_surface = closest_point(&a, &fan_point, None, axial[1]);
                    let blend = axial[best] * tau + fan_on_surface * (-tau + 1.0);
                    c1 = closest_point(&a, &blend, None, c1);
                    fan_weight = -tau + 1.0;
                }
            }
        }
        WrapMethod::Midpoint => {
            let midpoint = r1 + chord.s(0.5);
            c1 = closest_point(&a, &midpoint, None, axial[best]);
        }
    }
    // Starting guesses for the tangent points.
    let use_c1 = match method {
        WrapMethod::Axial => crossing[best].v() > 0.0 && crossing[best].v() < 1.0,
        _ => true,
    };
    if use_c1 {
        r1 = c1;
        r2 = c1;
    }
    // Quadrant: mirror c1 onto the allowed side. (OpenSim also means to recompute the fan
    // weight here, but its test compares −∞ with −∞ through a difference, which is NaN, so it
    // never does; matching OpenSim means not doing it either.)
    let (axis, sign) = super::quadrant_constraint(quadrant);
    if sign != 0.0 && (if c1[axis].v() >= 0.0 { 1.0 } else { -1.0 }) != sign {
        let original = c1[axis];
        c1[axis] = -c1[axis];
        r1 = c1;
        r2 = c1;
        if fan_weight.v() > 0.0 {
            let mid = (original + c1[axis]) * 0.5;
            let current = c1[axis];
            c1[axis] = current + (mid - current) * fan_weight;
            let blended = c1;
            c1 = closest_point(&a, &blended, None, blended);
        }
    }
    // The wrap plane holds p1, p2 and c1.
    let normal = unit(d12.cross(&(p1 - c1)));
    let offset = -normal.dot(&c1);
    r1 = tangent_point(&a, &normal, offset, p1e, r1, &p1);
    r2 = tangent_point(&a, &normal, offset, p2e, r2, &p2);

    let (mut length, ends) = surface_length(&a, factor, &normal, offset, &r1, &r2, false);
    if let (true, Some((q1, q2))) = (sign != 0.0, ends) {
        // The short way round doubles back towards a straight part: go the far way.
        if unit(p1 - r1).dot(&unit(q1 - r1)).v() > 0.0 || unit(p2 - r2).dot(&unit(q2 - r2)).v() > 0.0 {
            length = surface_length(&a, factor, &normal, offset, &r1, &r2, true).0;
        }
    }
    EllipsoidWrap::Wrapped { r1: r1.s(1.0 / factor), r2: r2.s(1.0 / factor), length: length / factor }
}

/// The tangent point from `p` to the ellipsoid within the plane `n·x + δ = 0`, from the guess
/// `r`: OpenSim's damped Gauss-Newton iteration on four residuals (in the plane, on the surface,
/// and the tangent plane at `r` holding both `r` and `p`), in the unknowns `r` and the tangent
/// plane's offset `d`. Its trial steps accumulate and its last increment is undone at the end;
/// the result depends on that, so it is kept.
fn tangent_point<T: Real>(a: &V3<T>, n: &V3<T>, delta: T, level_p: T, mut r: V3<T>, p: &V3<T>) -> V3<T> {
    if level_p.v().abs() < 1e-4 {
        return *p;
    }
    let a2 = a.component_mul(a);
    let residuals = |r: &V3<T>, d: T| {
        let g = r.s(2.0).component_div(&a2);
        [n.dot(r) + delta, level(a, r), g.dot(r) + d, g.dot(p) + d]
    };
    let squared = |e: &[T; 4]| e[0] * e[0] + e[1] * e[1] + e[2] * e[2] + e[3] * e[3];
    let mut alpha = 0.01;
    let mut d = -(r.s(2.0).component_div(&a2)).dot(&r);
    let mut e = residuals(&r, d);
    let mut s = squared(&e);
    let mut s_old = s;
    let mut iterations = 0;
    while s.v() > 1e-8 && iterations < 50 {
        iterations += 1;
        // m[k][j]: derivative of residual j with respect to unknown k (r_x, r_y, r_z, d).
        let mut m = [[T::c(0.0); 4]; 4];
        for k in 0..3 {
            m[k][0] = n[k];
            m[k][1] = r[k] * 2.0 / a2[k];
            m[k][2] = r[k] * 2.0 * 2.0 / a2[k];
            m[k][3] = p[k] * 2.0 / a2[k];
        }
        m[3][2] = T::c(1.0);
        m[3][3] = T::c(1.0);
        let pc = unit(*p - r).dot(&unit(*p));
        let damp = if pc.v() > 0.1 { -pc.powi(100) + 1.0 } else { T::c(1.0) };
        let mut gradient = [T::c(0.0); 4];
        let mut h = [[T::c(0.0); 4]; 4];
        for i in 0..4 {
            for j in 0..4 {
                gradient[i] -= m[i][j] * e[j];
                for (a, b) in m[i].iter().zip(&m[j]) {
                    h[i][j] += *a * *b;
                }
            }
        }
        let diagonal = [h[0][0], h[1][1], h[2][2], h[3][3]];
        let mut step = [T::c(0.0); 4];
        let mut j = 0;
        while s.v() >= s_old.v() && j < 1000 {
            for i in 0..4 {
                h[i][i] = diagonal[i] * (1.0 + alpha);
            }
            step = match solve4(h, gradient) {
                Some(x) => x.map(|v| v * damp / 16.0),
                None => [T::c(0.0); 4],
            };
            r += V3::new(step[0], step[1], step[2]);
            d += step[3];
            e = residuals(&r, d);
            s_old = s;
            s = squared(&e);
            alpha *= 4.0;
            j += 1;
        }
        alpha /= 8.0;
        let mut f = 0.5;
        j = 0;
        while s.v() <= s_old.v() && j < 1000 {
            f *= 2.0;
            r += V3::new(step[0], step[1], step[2]).s(f);
            d += step[3] * f;
            e = residuals(&r, d);
            s_old = s;
            s = squared(&e);
            j += 1;
        }
        r -= V3::new(step[0], step[1], step[2]).s(f);
        d -= step[3] * f;
        e = residuals(&r, d);
        s = squared(&e);
        s_old = s;
    }
    r
}

/// Solves the 4×4 system `h·x = b` by Gaussian elimination with partial pivoting.
fn solve4<T: Real>(mut h: [[T; 4]; 4], mut b: [T; 4]) -> Option<[T; 4]> {
    for col in 0..4 {
        let pivot = (col..4).max_by(|&i, &j| h[i][col].v().abs().total_cmp(&h[j][col].v().abs()))?;
        if h[pivot][col].v() == 0.0 || !h[pivot][col].v().is_finite() {
            return None;
        }
        h.swap(col, pivot);
        b.swap(col, pivot);
        for row in col + 1..4 {
            let factor = h[row][col] / h[col][col];
            let (above, below) = h.split_at_mut(row);
            for (target, &value) in below[0][col..].iter_mut().zip(&above[col][col..]) {
                *target -= factor * value;
            }
            let value = b[col];
            b[row] -= factor * value;
        }
    }
    let mut x = [T::c(0.0); 4];
    for row in (0..4).rev() {
        let mut sum = b[row];
        for k in row + 1..4 {
            sum -= h[row][k] * x[k];
        }
        x[row] = sum / h[row][row];
    }
    Some(x)
}

/// What [`surface_length`] returns: the length and the first and last interior points.
type SurfaceLength<T> = (T, Option<(V3<T>, V3<T>)>);

/// Length (normalised) of the polyline over the ellipse cut by the plane from `r1` to `r2`,
/// the short way or (`far`) the long way, and its first and last interior points (`None`
/// when it has none). Segments are about 1 mm in
/// model units, at most 499: their number decides the polyline's length to ~1e-6 m, so it is
/// computed exactly as OpenSim does.
fn surface_length<T: Real>(a: &V3<T>, factor: f64, n: &V3<T>, delta: T, r1: &V3<T>, r2: &V3<T>, far: bool) -> SurfaceLength<T> {
    let chord = (*r1 - *r2).norm().v() / factor;
    if chord < SEGMENT_LENGTH {
        return ((*r1 - *r2).norm(), None);
    }
    let segments = ((chord / SEGMENT_LENGTH) as usize).min(MAX_SEGMENTS);
    let mut k_axis = 0;
    for i in 1..3 {
        if n[i].v().abs() > n[k_axis].v().abs() {
            k_axis = i;
        }
    }
    // Fan centre: where coordinate axis k meets the plane.
    let mut centre = V3::zeros();
    centre[k_axis] = -delta / n[k_axis];
    let w1 = unit(*r1 - centre);
    let w2 = unit(*r2 - centre);
    let angle = w1.dot(&w2).acos();
    let step = if far { -(T::c(2.0 * PI) - angle) / segments as f64 } else { angle / segments as f64 };
    let z = unit(w1.cross(&w2));
    let y = z.cross(&w1);
    let mut first = None;
    let mut previous = *r1;
    let mut length = T::c(0.0);
    let f2 = centre.component_div(a);
    for k in 1..segments {
        let phi = step * k as f64;
        let direction = w1 * phi.cos() + y * phi.sin();
        let f1 = direction.component_div(a);
        let (qa, qb, qc) = (f1.dot(&f1), f1.dot(&f2) * 2.0, f2.dot(&f2) - 1.0);
        let s = (-qb + (qb * qb - qa * qc * 4.0).sqrt()) / (qa * 2.0);
        let point = centre + direction * s;
        length += (point - previous).norm();
        previous = point;
        first.get_or_insert(point);
    }
    length += (*r2 - previous).norm();
    (length, first.map(|first| (first, previous)))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(radii: [f64; 3], method: WrapMethod, quadrant: Quadrant, p1: [f64; 3], p2: [f64; 3], total: f64, surface: f64) {
        let (p1, p2) = (V3::<f64>::c(p1[0], p1[1], p1[2]), V3::c(p2[0], p2[1], p2[2]));
        let EllipsoidWrap::Wrapped { r1, r2, length } = wrap(radii, method, quadrant, p1, p2) else {
            panic!("expected a wrap");
        };
        let computed = (p1 - r1).norm() + length + (r2 - p2).norm();
        // OpenSim 4.6's lengths for these cases (PathSpring over a WrapEllipsoid in ground);
        // the algorithm is reproduced step by step, so only rounding separates them.
        assert!((length - surface).abs() < 1e-12, "surface {length} vs {surface}");
        assert!((computed - total).abs() < 1e-12, "total {computed} vs {total}");
    }

    #[test]
    fn matches_opensim_test_vectors() {
        use Quadrant::*;
        use WrapMethod::*;
        let r = [0.03, 0.05, 0.04];
        let (p1, p2) = ([-0.1, 0.01, 0.0], [0.1, 0.0, 0.005]);
        check(r, Hybrid, All, p1, p2, 0.2138896870749583, 0.016907006416420418);
        check(r, Midpoint, All, p1, p2, 0.21706401611584591, 0.01642489155922474);
        check(r, Axial, All, p1, p2, 0.2138896870749583, 0.016907006416420418);
        check(r, Hybrid, NegY, p1, p2, 0.21627181718660615, 0.017859280091424373);
        check(r, Axial, PosZ, p1, p2, 0.2138896870749583, 0.016907006416420418);
        let r = [0.04, 0.02, 0.06];
        let (p1, p2) = ([-0.05, 0.06, 0.09], [0.03, -0.05, -0.08]);
        check(r, Hybrid, All, p1, p2, 0.23200473680062655, 0.01785110872090734);
        check(r, Hybrid, NegX, p1, p2, 0.23200473680062655, 0.01785110872090734);
        check(r, Midpoint, All, p1, p2, 0.22605402286577136, 0.019987065008797777);
        check([0.05; 3], Midpoint, PosY, [-0.08, -0.01, 0.0], [0.08, -0.01, 0.0], 0.20582136253919725, 0.07932983038249457);
    }
}
