//! Wrapping a straight segment over a sphere, reproducing OpenSim 4.x's `WrapSphere`.
//!
//! Closed form: the tangent points lie on the great circle in the plane through both path
//! points and the centre. The segment must cross the sphere to wrap, quadrant or not.
//! OpenSim measures a wrap forced the long way round by a quadrant as a *negative* arc
//! (`−R(2π − θ)`); that is kept so that lengths match OpenSim's, and flagged in
//! [`SphereWrap::far_side`].

use super::geometry::{project_on_line, sign, unit};
use super::real::{Real, V3};
use std::f64::consts::PI;

/// Outcome of wrapping one segment over a sphere, in the sphere's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SphereOutcome<T> {
    /// An endpoint is inside the sphere.
    Inside,
    /// The segment does not wrap.
    NoWrap,
    /// OpenSim reports a wrap but its tangent points are undefined (the path points and the
    /// centre are nearly collinear); OpenSim never chooses it.
    Unusable,
    /// The path wraps.
    Wrapped(SphereWrap<T>),
}

/// A wrap over a sphere.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SphereWrap<T> {
    /// Tangent point on the path from `p1`.
    pub r1: V3<T>,
    /// Tangent point on the path to `p2`.
    pub r2: V3<T>,
    /// Arc length (negative for a far-side wrap, as OpenSim measures it).
    pub arc: T,
    /// Whether OpenSim calls it mandatory.
    pub mandatory: bool,
    /// Whether the wrap goes the long way round.
    pub far_side: bool,
}

/// Wraps `p1`–`p2` over the sphere of `radius` centred at the origin; `constraint` is the
/// quadrant as (axis, sign), sign 0 for none.
pub fn wrap<T: Real>(radius: f64, constraint: (usize, f64), p1: &V3<T>, p2: &V3<T>) -> SphereOutcome<T> {
    if p1.norm().v() < radius || p2.norm().v() < radius {
        return SphereOutcome::Inside;
    }
    let d = *p1 - *p2;
    let (qa, qb, qc) = (d.dot(&d), p2.dot(&d) * 2.0, p2.dot(p2) - radius * radius);
    let disc = qb * qb - qa * qc * 4.0;
    if disc.v() < 0.0 {
        return SphereOutcome::NoWrap;
    }
    let t1 = (-qb + disc.sqrt()) / (qa * 2.0);
    let t2 = (-qb - disc.sqrt()) / (qa * 2.0);
    let (t1v, t2v) = (t1.v(), t2.v());
    if !(t1v > 0.0 && t1v < 1.0 && t2v > 0.0 && t2v < 1.0) || t1v < t2v {
        return SphereOutcome::NoWrap;
    }
    let along = unit(*p1 - *p2);
    let h = along.cross(&unit(*p2));
    if h.norm().v() < 1e-5 {
        return SphereOutcome::Unusable;
    }
    let n = unit(h);
    let candidates = |p: &V3<T>| {
        let y = unit(-*p);
        let z = n.cross(&y);
        let alpha = (T::c(radius) / p.norm()).asin();
        let tangent = p.norm() * alpha.cos();
        (*p + (y * alpha.cos() - z * alpha.sin()) * tangent, *p + (y * alpha.cos() + z * alpha.sin()) * tangent)
    };
    let (r1a, r1b) = candidates(p1);
    let (r2a, r2b) = candidates(p2);
    let (a1, b1, a2, b2) = (unit(r1a), unit(r1b), unit(r2a), unit(r2b));
    let (j1, j2, j3, j4) = (a1.dot(&a2).v(), a1.dot(&b2).v(), b1.dot(&a2).v(), b1.dot(&b2).v());
    let (mut r1, mut r2) = if j1 > j2 && j1 > j3 && j1 > j4 {
        (r1a, r2a)
    } else if j2 > j3 && j2 > j4 {
        (r1a, r2b)
    } else if j3 > j4 {
        (r1b, r2a)
    } else {
        (r1b, r2b)
    };
    let mut mandatory = false;
    let mut far_side = false;
    let (axis, side) = constraint;
    if side != 0.0 {
        let (s1, s2) = (sign(p1[axis]), sign(p2[axis]));
        if s1 == side || s2 == side {
            let closest = project_on_line(&V3::zeros(), p1, &along);
            // Distance from p1 towards p2 (`along` points to p1), compared, as OpenSim does,
            // with the literal 1.0 (model units).
            let distance_from_p1 = (*p1 - closest).dot(&along).v();
            if closest.norm_squared().v() < radius * radius && distance_from_p1 > 0.0 && distance_from_p1 < 1.0 {
                mandatory = true;
            } else if !(s1 != s2 && sign(closest[axis]) != side) {
                return SphereOutcome::NoWrap;
            }
        }
        if s1 != side || s2 != side {
            let mut w = V3::<T>::zeros();
            w[axis] = T::c(side);
            let m = unit(-*p1 - *p2);
            let (c1, c2);
            (r1, c1) = if a1.dot(&m).v() > b1.dot(&m).v() { (r1a, r1b) } else { (r1b, r1a) };
            (r2, c2) = if a2.dot(&m).v() > b2.dot(&m).v() { (r2a, r2b) } else { (r2b, r2a) };
            let g = unit((r1 - *p1) + (r2 - *p2));
            if g.dot(&w).v() < 0.0 {
                r1 = c1;
                r2 = c2;
            }
            far_side = (r1 + r2).dot(&((r1 - *p1) + (r2 - *p2))).v() < 0.0;
        }
    }
    let mut theta = unit(r1).dot(&unit(r2)).acos();
    if far_side {
        theta = -(T::c(2.0 * PI) - theta);
    }
    SphereOutcome::Wrapped(SphereWrap { r1, r2, arc: theta * radius, mandatory, far_side })
}
