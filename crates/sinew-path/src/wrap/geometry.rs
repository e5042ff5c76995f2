//! Small vector helpers shared by the wrap algorithms, with OpenSim's degenerate-case rules.

use nalgebra::Vector3;

/// `v/|v|`, or zero for a vector shorter than machine epsilon (OpenSim's `NormalizeOrZero`).
pub fn unit(v: Vector3<f64>) -> Vector3<f64> {
    let norm = v.norm();
    if norm >= f64::EPSILON {
        v / norm
    } else {
        Vector3::zeros()
    }
}

/// `+1` for `x ≥ 0`, else `−1` (zero counts as positive, NaN as negative).
pub fn sign(x: f64) -> f64 {
    if x >= 0.0 {
        1.0
    } else {
        -1.0
    }
}

/// The point of the line through `line_point` along `direction` closest to `point`
/// (`line_point` itself when the direction is zero).
pub fn project_on_line(point: &Vector3<f64>, line_point: &Vector3<f64>, direction: &Vector3<f64>) -> Vector3<f64> {
    let offset = point - line_point;
    let along = unit(*direction);
    line_point + along * (unit(offset).dot(&along) * offset.norm())
}

/// Closest points of the infinite lines `a`–`b` and `c`–`d`: `(on ab, parameter on ab,
/// on cd, parameter on cd)`, parameters scaled so that 0..1 spans each segment; `None` when
/// the lines are parallel (`|u1 × u2|² ≤ 2e-13`).
pub fn line_line(a: &Vector3<f64>, b: &Vector3<f64>, c: &Vector3<f64>, d: &Vector3<f64>) -> Option<(Vector3<f64>, f64, Vector3<f64>, f64)> {
    let (u1, u2) = (unit(b - a), unit(d - c));
    let cross = u1.cross(&u2);
    let denominator = cross.norm_squared();
    if denominator.abs() <= 2e-13 {
        return None;
    }
    let ca = c - a;
    let det = |r1: &Vector3<f64>, r2: &Vector3<f64>, r3: &Vector3<f64>| r1.dot(&r2.cross(r3));
    let t = det(&ca, &u1, &cross) / denominator;
    let s = det(&ca, &u2, &cross) / denominator;
    Some((a + u1 * s, s / (b - a).norm(), c + u2 * t, t / (d - c).norm()))
}

/// Where the segment `a`–`b` crosses the plane `n·x + offset = 0` (with a 1e-5 margin on the
/// segment parameter), or `None` when it is (nearly) parallel or misses.
pub fn segment_plane(a: &Vector3<f64>, b: &Vector3<f64>, n: &Vector3<f64>, offset: f64) -> Option<Vector3<f64>> {
    let v = b - a;
    let along = v.dot(n);
    if along.abs() < 1e-5 {
        return None;
    }
    let t = (-offset - n.dot(a)) / along;
    if !(-1e-5..=1.0 + 1e-5).contains(&t) {
        return None;
    }
    Some(a + v * t)
}
