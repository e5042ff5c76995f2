//! Small vector helpers shared by the wrap algorithms, with OpenSim's degenerate-case rules.

use super::real::{Real, V3};

/// `v/|v|`, or zero for a vector shorter than machine epsilon (OpenSim's `NormalizeOrZero`;
/// a NaN vector also gives zero).
pub fn unit<T: Real>(v: V3<T>) -> V3<T> {
    let norm = v.norm();
    if norm.v() >= f64::EPSILON {
        v / norm
    } else {
        V3::zeros()
    }
}

/// `+1` for `x ≥ 0`, else `−1` (zero counts as positive, NaN as negative).
pub fn sign<T: Real>(x: T) -> f64 {
    if x.v() >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// The point of the line through `line_point` along `direction` closest to `point`
/// (`line_point` itself when the direction is zero).
pub fn project_on_line<T: Real>(point: &V3<T>, line_point: &V3<T>, direction: &V3<T>) -> V3<T> {
    let offset = *point - *line_point;
    let along = unit(*direction);
    *line_point + along * (unit(offset).dot(&along) * offset.norm())
}

/// Closest points of the infinite lines `a`–`b` and `c`–`d`: `(on ab, parameter on ab,
/// on cd, parameter on cd)`, parameters scaled so that 0..1 spans each segment; `None` when
/// the lines are parallel (`|u1 × u2|² ≤ 2e-13`).
pub fn line_line<T: Real>(a: &V3<T>, b: &V3<T>, c: &V3<T>, d: &V3<T>) -> Option<(V3<T>, T, V3<T>, T)> {
    let (u1, u2) = (unit(*b - *a), unit(*d - *c));
    let cross = u1.cross(&u2);
    let denominator = cross.norm_squared();
    if denominator.v().abs() <= 2e-13 {
        return None;
    }
    let ca = *c - *a;
    let det = |r1: &V3<T>, r2: &V3<T>, r3: &V3<T>| r1.dot(&r2.cross(r3));
    let t = det(&ca, &u1, &cross) / denominator;
    let s = det(&ca, &u2, &cross) / denominator;
    Some((*a + u1 * s, s / (*b - *a).norm(), *c + u2 * t, t / (*d - *c).norm()))
}

/// The point on the line `c`–`d` closest to the line `a`–`b`: [`line_line`]'s third output,
/// computed by the same operations without the others.
pub fn line_line_on_second<T: Real>(a: &V3<T>, b: &V3<T>, c: &V3<T>, d: &V3<T>) -> Option<V3<T>> {
    let (u1, u2) = (unit(*b - *a), unit(*d - *c));
    let cross = u1.cross(&u2);
    let denominator = cross.norm_squared();
    if denominator.v().abs() <= 2e-13 {
        return None;
    }
    let ca = *c - *a;
    let t = ca.dot(&u1.cross(&cross)) / denominator;
    Some(*c + u2 * t)
}

/// Where the segment `a`–`b` crosses the plane `n·x + offset = 0` (with a 1e-5 margin on the
/// segment parameter), or `None` when it is (nearly) parallel or misses.
pub fn segment_plane<T: Real>(a: &V3<T>, b: &V3<T>, n: &V3<T>, offset: T) -> Option<V3<T>> {
    let v = *b - *a;
    let along = v.dot(n);
    if along.v().abs() < 1e-5 {
        return None;
    }
    let t = (-offset - n.dot(a)) / along;
    if !(-1e-5..=1.0 + 1e-5).contains(&t.v()) {
        return None;
    }
    Some(*a + v * t)
}
