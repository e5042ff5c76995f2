//! Wrapping a straight segment over a cylinder, reproducing OpenSim 4.x's `WrapCylinder`.
//!
//! The cylinder's axis is the local z axis through the origin. The tangent points are those of
//! the lines from each path point that touch the circle at that point's height, slid along z
//! onto a common plane, and joined by a helix. A quadrant restricts the wrap to one side and
//! forces it round that side when neither end is there.

use super::geometry::{line_line, line_line_on_second, project_on_line, segment_plane, sign, unit};
use super::real::{Real, V3};
use std::f64::consts::PI;

/// A wrap over a cylinder, in the cylinder's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CylinderWrap<T> {
    /// Tangent point where the path from `p1` meets the surface.
    pub r1: V3<T>,
    /// Tangent point where the path leaves the surface towards `p2`.
    pub r2: V3<T>,
    /// Length of the helix from `r1` to `r2`.
    pub arc: T,
    /// Whether OpenSim calls the wrap mandatory (the straight segment crosses the cylinder).
    pub mandatory: bool,
}

/// Why a segment does not wrap.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum NoWrap {
    /// An endpoint is inside the cylinder's radius.
    Inside,
    /// The path does not reach the cylinder on the active side.
    Clear,
}

/// OpenSim's cylinder wrap. With `constraint` `(axis, side)`, side ±1, the path may only wrap
/// where coordinate `axis` has that sign (and is forced round that side when neither end is
/// there); side 0 is unconstrained: the straight segment must cross the cylinder.
/// `half_length` bounds the cylinder along z. With `single_wrap` false (the path has more than
/// one wrap assignment) OpenSim runs an extra adjustment of the tangent heights, and so does this.
pub fn wrap<T: Real>(radius: f64, half_length: f64, constraint: (usize, f64), p1: &V3<T>, p2: &V3<T>, single_wrap: bool) -> Result<CylinderWrap<T>, NoWrap> {
    let (axis, side) = constraint;
    let radius2 = radius * radius;
    if (p1.x * p1.x + p1.y * p1.y).v() < radius2 || (p2.x * p2.x + p2.y * p2.y).v() < radius2 {
        return Err(NoWrap::Inside);
    }
    let (near_path, t_path, near_axis) = match line_line(p1, p2, &V3::c(0.0, 0.0, -half_length), &V3::c(0.0, 0.0, half_length)) {
        Some((on_path, t, on_axis, _)) => (on_path, t.v(), on_axis),
        None => (V3::c(f64::NAN, f64::NAN, f64::NAN), f64::NAN, V3::c(f64::NAN, f64::NAN, f64::NAN)),
    };
    let foot1 = V3::new(T::c(0.0), T::c(0.0), p1.z);
    let foot2 = V3::new(T::c(0.0), T::c(0.0), p2.z);
    let (r1a, r1b, d1) = tangent_candidates(p1, &foot1, radius);
    let (r2a, r2b, d2) = tangent_candidates(p2, &foot2, radius);
    let hit = (near_path - near_axis).norm_squared().v() < radius2 && t_path > 0.0 && t_path < 1.0;
    if side == 0.0 {
        if !hit {
            return Err(NoWrap::Clear);
        }
        // Unconstrained: the pair of tangent points with the shortest arc.
        let (a1, b1) = (unit(r1a - foot1), unit(r1b - foot1));
        let (a2, b2) = (unit(r2a - foot2), unit(r2b - foot2));
        let (j1, j2, j3, j4) = (a1.dot(&a2).v(), a1.dot(&b2).v(), b1.dot(&a2).v(), b1.dot(&b2).v());
        let pair = if j1 > j2 && j1 > j3 && j1 > j4 {
            (r1a, r2a)
        } else if j2 > j3 && j2 > j4 {
            (r1a, r2b)
        } else if j3 > j4 {
            (r1b, r2a)
        } else {
            (r1b, r2b)
        };
        return finish(radius, half_length, pair, false, false, true, p1, p2, d1, d2, single_wrap);
    }
    let active = |p: &V3<T>| sign(p[axis]) == side;
    let mut mandatory = false;
    if active(p1) || active(p2) {
        if hit {
            mandatory = true;
        } else if !(sign(p1[axis]) != sign(p2[axis]) && sign(near_path[axis]) != side) {
            return Err(NoWrap::Clear);
        }
    }
    // Both ends on the inactive side: OpenSim makes no test and wraps.
    let angle = |u: V3<T>, v: V3<T>| (u.dot(&v) / (u.norm() * v.norm())).acos().v();
    let alpha = angle(r1a - foot1, r2b - foot2);
    let beta = angle(r1b - foot1, r2a - foot2);
    let (a1, b1, a2, b2) = (active(&r1a), active(&r1b), active(&r2a), active(&r2b));
    let alpha_wins = alpha > beta;
    let (pair, far_side) = match (a1, b1) {
        (true, true) if a2 => ((r1b, r2a), !alpha_wins),
        (true, true) => ((r1a, r2b), alpha_wins),
        (true, false) => ((r1a, r2b), alpha_wins),
        (false, true) => ((r1b, r2a), !alpha_wins),
        (false, false) if a2 => ((r1b, r2a), !alpha_wins),
        (false, false) if b2 => ((r1a, r2b), alpha_wins),
        (false, false) => (if alpha_wins { (r1a, r2b) } else { (r1b, r2a) }, true),
    };
    let (r1, r2) = pair;
    let long_wrap = ((r1 - foot1) + (r2 - foot2)).dot(&((r1 - *p1) + (r2 - *p2))).v() < 0.0;
    finish(radius, half_length, pair, far_side, long_wrap, mandatory, p1, p2, d1, d2, single_wrap)
}

/// The common end of both cases: the apex, the tangent points slid along z onto the plane
/// through the path points and the apex, the end test and the helix.
#[allow(clippy::too_many_arguments)]
fn finish<T: Real>(
    radius: f64,
    half_length: f64,
    (mut r1, mut r2): (V3<T>, V3<T>),
    far_side: bool,
    long_wrap: bool,
    mandatory: bool,
    p1: &V3<T>,
    p2: &V3<T>,
    d1: T,
    d2: T,
    single_wrap: bool,
) -> Result<CylinderWrap<T>, NoWrap> {
    let z = V3::<T>::z_axis();
    let foot1 = V3::new(T::c(0.0), T::c(0.0), p1.z);
    let foot2 = V3::new(T::c(0.0), T::c(0.0), p2.z);
    // The apex: the point of the circle at the height of the path's weighted midpoint, on the
    // side the wrap goes.
    let t = d1 / (d1 + d2);
    let midpoint = *p1 + (*p2 - *p1) * t;
    let axis_point = V3::new(T::c(0.0), T::c(0.0), midpoint.z);
    let normal = unit(unit(*p1 - axis_point).cross(&unit(*p2 - axis_point)));
    let apex1 = axis_point + unit(z.cross(&normal)).s(radius);
    let apex2 = axis_point + unit(normal.cross(&z)).s(radius);
    let (e1, e2) = ((midpoint - apex1).norm_squared().v(), (midpoint - apex2).norm_squared().v());
    let apex = if far_side == (e1 < e2) { apex2 } else { apex1 };
    // Slide the tangent points along z onto the plane through p1, p2 and the apex.
    let plane_normal = unit(unit(*p1 - apex).cross(&unit(*p2 - apex)));
    let plane_offset = -p1.dot(&plane_normal);
    if let Some(hit) = segment_plane(&(r1 - z.s(10.0)), &(r1 + z.s(10.0)), &plane_normal, plane_offset) {
        let q = project_on_line(&hit, &foot1, &foot2);
        if (q - foot2).norm_squared().v() < (foot1 - foot2).norm_squared().v() {
            r1 = hit;
        }
    }
    if let Some(hit) = segment_plane(&(r2 - z.s(10.0)), &(r2 + z.s(10.0)), &plane_normal, plane_offset) {
        let q = project_on_line(&hit, &foot2, &foot1);
        if (q - foot1).norm_squared().v() < (foot2 - foot1).norm_squared().v() {
            r2 = hit;
        }
    }
    if r1.z.v().abs() > half_length && r2.z.v().abs() > half_length {
        return Err(NoWrap::Clear);
    }
    let arc = helix(radius, long_wrap, &mut r1, &mut r2, p1, p2, single_wrap);
    Ok(CylinderWrap { r1, r2, arc, mandatory })
}

/// The two points where lines from `p` touch the circle of `radius` at `p`'s height, and `p`'s
/// distance from the axis.
fn tangent_candidates<T: Real>(p: &V3<T>, foot: &V3<T>, radius: f64) -> (V3<T>, V3<T>, T) {
    let radial = *p - *foot;
    let distance = radial.norm();
    let v = unit(radial);
    let inward = T::c(radius) * (T::c(radius) / distance);
    let base = *foot + v * inward;
    let h = (T::c(radius * radius) - inward * inward).sqrt();
    let u = V3::new(-v.y, v.x, T::c(0.0));
    (base + u * h, base - u * h, distance)
}

/// `r` turned by `angle` about z.
fn rotate_z<T: Real>(r: &V3<T>, angle: T) -> V3<T> {
    let (s, c) = (angle.sin(), angle.cos());
    V3::new(r.x * c - r.y * s, r.x * s + r.y * c, r.z)
}

/// Length of the helix from `r1` to `r2` (the long way round with `long_wrap`); with
/// `single_wrap` false, OpenSim's adjustment of the tangent heights first (up to 100 rounds:
/// a tangent point whose incoming line and first helix step differ in slope by more than 0.1°
/// moves 1.5 times the way to where they would meet).
fn helix<T: Real>(radius: f64, long_wrap: bool, r1: &mut V3<T>, r2: &mut V3<T>, p1: &V3<T>, p2: &V3<T>, single_wrap: bool) -> T {
    let sense = if long_wrap { -1.0 } else { 1.0 };
    let mut rounds = 0;
    loop {
        let dz = r2.z - r1.z;
        let (u, v) = (V3::new(r1.x, r1.y, T::c(0.0)), V3::new(r2.x, r2.y, T::c(0.0)));
        let mut theta = u.cross(&v).z.atan2(u.dot(&v));
        if long_wrap {
            theta = T::c(2.0 * PI) - theta;
        }
        let arc = ((theta * radius).powi(2) + dz * dz).sqrt();
        let samples = ((arc.v() / 0.002) as usize).max(1);
        if single_wrap || samples < 2 || rounds >= 100 {
            return arc;
        }
        let before = (*r1, *r2);
        let point = |r1: &V3<T>, t: f64| rotate_z(r1, theta * (sense * t)) + V3::z_axis() * (dz * t);
        let step = 1.0 / samples as f64;
        let first = point(r1, step);
        let moved1 = adjust(p1, r1, &first);
        let last = point(r1, 1.0 - step);
        let moved2 = adjust(p2, r2, &last);
        // A round is a function of the tangent points alone: one that leaves them as they were
        // (bit for bit) would be repeated unchanged until the cap, so the arc is final.
        if !(moved1 || moved2) || (r1.identical(&before.0) && r2.identical(&before.1)) {
            return arc;
        }
        rounds += 1;
    }
}

/// Moves `r` along z when the line from `p` and the step to `w` are not tangent to within 0.1°.
fn adjust<T: Real>(p: &V3<T>, r: &mut V3<T>, w: &V3<T>) -> bool {
    let z = V3::<T>::z_axis();
    // The test decides a branch only, so it runs on the values. `|acos a − acos b| ≥ |a − b|`,
    // so a cosine gap clearly above the threshold settles it without the arc cosines.
    let threshold = 0.1f64.to_radians();
    let cos_in = unit((*r - *p).values()).dot(&V3::z_axis());
    let cos_out = unit((*w - *r).values()).dot(&V3::z_axis());
    if (cos_in - cos_out).abs() <= threshold + 1e-12 && (cos_in.acos() - cos_out.acos()).abs() <= threshold {
        return false;
    }
    let p_axis = project_on_line(p, r, &z);
    let w_axis = project_on_line(w, r, &z);
    match line_line_on_second(p, w, &p_axis, &w_axis) {
        Some(meeting) => {
            *r += (meeting - *r).s(1.5);
            true
        }
        None => false,
    }
}
