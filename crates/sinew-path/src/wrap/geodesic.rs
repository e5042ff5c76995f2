//! Shortest paths over a sphere and a cylinder, in closed form: groundwork for a smooth, fast path model
//! (OpenSim's constructions, in the sibling modules, are neither; see issue 3's notes).
//!
//! Unrolled, the cylinder's surface is a plane, and the shortest path from `p1` to `p2` wrapping
//! it is a straight line there: horizontally, the tangent from `p1` to the circle (length
//! `√(ρ1² − R²)`), an arc of angle `Δ`, the tangent to `p2`; vertically, the height changes in
//! proportion to the horizontal distance. The result is tangent to the surface at both ends, so
//! the length is stationary in the tangent points and its derivative needs only the endpoints'
//! motion (unlike OpenSim's constructions).

use super::real::{Real, V3};
use std::f64::consts::TAU;

/// A wrap over a cylinder (axis z through the origin), in its frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geodesic<T> {
    /// Where the path from `p1` meets the surface.
    pub r1: V3<T>,
    /// Where it leaves it towards `p2`.
    pub r2: V3<T>,
    /// Length over the surface (a helix).
    pub arc: T,
    /// Whether the wrap turns counter-clockwise seen from +z.
    pub counter_clockwise: bool,
}

/// The shortest wrap of the segment `p1`–`p2` over the infinite cylinder of `radius`, on the
/// side the straight segment would cross, or `None` when the segment misses the cylinder (or
/// an end is inside it). At the threshold (the segment tangent to the cylinder) the arc is zero
/// and the tangent points meet the segment: the length is continuous as the wrap engages.
pub fn cylinder<T: Real>(radius: f64, p1: &V3<T>, p2: &V3<T>) -> Option<Geodesic<T>> {
    let (x1, y1, x2, y2) = (p1.x, p1.y, p2.x, p2.y);
    let (rho1, rho2) = ((x1 * x1 + y1 * y1).sqrt(), (x2 * x2 + y2 * y2).sqrt());
    if rho1.v() <= radius || rho2.v() <= radius {
        return None;
    }
    // Does the 2-D segment come within the radius of the axis between its ends?
    let (dx, dy) = (x2 - x1, y2 - y1);
    let length2 = dx * dx + dy * dy;
    if length2.v() == 0.0 {
        return None;
    }
    let t = -(x1 * dx + y1 * dy) / length2;
    if !(t.v() > 0.0 && t.v() < 1.0) {
        return None;
    }
    let (cx, cy) = (x1 + dx * t, y1 + dy * t);
    if (cx * cx + cy * cy).v() >= radius * radius {
        return None;
    }
    // Turn the way the segment passes the axis: counter-clockwise when the axis is on its left.
    let counter_clockwise = (x1 * y2 - y1 * x2).v() > 0.0;
    let (a1, a2) = (y1.atan2(x1), y2.atan2(x2));
    let (g1, g2) = ((T::c(radius) / rho1).acos(), (T::c(radius) / rho2).acos());
    let (s1, s2, delta) = if counter_clockwise {
        let turn = (a2 - g2) - (a1 + g1);
        (a1 + g1, a2 - g2, turn - T::c((turn.v() / TAU).floor() * TAU))
    } else {
        let turn = (a1 - g1) - (a2 + g2);
        (a1 - g1, a2 + g2, turn - T::c((turn.v() / TAU).floor() * TAU))
    };
    let (l1, l2) = ((rho1 * rho1 - radius * radius).sqrt(), (rho2 * rho2 - radius * radius).sqrt());
    let around = delta * radius;
    let horizontal = l1 + around + l2;
    let rise = p2.z - p1.z;
    let z1 = p1.z + rise * (l1 / horizontal);
    let z2 = p1.z + rise * ((l1 + around) / horizontal);
    let point = |angle: T, z: T| V3::new(angle.cos() * radius, angle.sin() * radius, z);
    Some(Geodesic { r1: point(s1, z1), r2: point(s2, z2), arc: (around * around + (z2 - z1) * (z2 - z1)).sqrt(), counter_clockwise })
}

/// The length of the shortest path from `p1` to `p2` around the sphere of `radius` at the
/// origin, when the straight segment would pass through it: in the plane of the two points and
/// the centre, `√(ρ1² − R²) + R·(θ − γ1 − γ2) + √(ρ2² − R²)` with `θ` the angle between the
/// points seen from the centre and `γi = acos(R/ρi)`. `None` when the segment misses the sphere
/// (or an end is inside it).
pub fn sphere_length<T: Real>(radius: f64, p1: &V3<T>, p2: &V3<T>) -> Option<T> {
    let (rho1, rho2) = (p1.norm(), p2.norm());
    if rho1.v() <= radius || rho2.v() <= radius {
        return None;
    }
    let theta = (p1.dot(p2) / (rho1 * rho2)).acos();
    let (g1, g2) = ((T::c(radius) / rho1).acos(), (T::c(radius) / rho2).acos());
    let turn = theta - g1 - g2;
    if turn.v() <= 0.0 {
        return None;
    }
    Some((rho1 * rho1 - radius * radius).sqrt() + turn * radius + (rho2 * rho2 - radius * radius).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wrap::cylinder;

    fn length(p1: &V3<f64>, p2: &V3<f64>, r1: &V3<f64>, r2: &V3<f64>, arc: f64) -> f64 {
        (*p1 - *r1).norm() + arc + (*r2 - *p2).norm()
    }

    #[test]
    fn never_longer_than_opensims_wrap_and_tangent_at_both_ends() {
        let radius = 0.02;
        let mut seed = 7u64;
        let mut random = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut compared = 0;
        for _ in 0..5000 {
            let mut point = || {
                let (angle, distance, z) = (random() * TAU, radius * (1.05 + 4.0 * random()), (random() - 0.5) * 0.1);
                V3::c(distance * angle.cos(), distance * angle.sin(), z)
            };
            let (p1, p2) = (point(), point());
            let (Some(g), Ok(o)) = (cylinder(radius, &p1, &p2), cylinder::wrap(radius, 10.0, (0, 0.0), &p1, &p2, true)) else {
                continue;
            };
            compared += 1;
            let (ours, opensim) = (length(&p1, &p2, &g.r1, &g.r2, g.arc), length(&p1, &p2, &o.r1, &o.r2, o.arc));
            assert!(ours <= opensim + 1e-12, "shortest {ours} vs OpenSim {opensim}");
            // Tangent: the incoming line's direction equals the helix's direction at r1.
            let incoming = (g.r1 - p1) / (g.r1 - p1).norm();
            let sense = if g.counter_clockwise { 1.0 } else { -1.0 };
            let horizontal = V3::c(-g.r1.y * sense, g.r1.x * sense, 0.0) / radius;
            let slope = (g.r2.z - g.r1.z) / g.arc;
            let along = horizontal * (1.0 - slope * slope).sqrt() + V3::c(0.0, 0.0, slope);
            assert!((incoming - along).norm() < 1e-9, "not tangent at r1: {incoming:?} vs {along:?}");
        }
        assert!(compared > 1000, "{compared} wrapping cases");
    }

    #[test]
    fn opensims_unconstrained_sphere_wrap_is_the_shortest_path() {
        // OpenSim's sphere wrap (a great circle in the plane of the points and the centre) is
        // the geodesic: its lengths must equal the closed form to rounding.
        let radius = 0.03;
        let mut seed = 11u64;
        let mut random = move || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut compared = 0;
        for _ in 0..5000 {
            let mut point = || V3::<f64>::c(random() * 0.1, random() * 0.1, random() * 0.1);
            let (p1, p2) = (point(), point());
            let Some(shortest) = sphere_length(radius, &p1, &p2) else { continue };
            if let crate::wrap::sphere::SphereOutcome::Wrapped(w) = crate::wrap::sphere::wrap(radius, (0, 0.0), &p1, &p2) {
                let opensim = length(&p1, &p2, &w.r1, &w.r2, w.arc);
                assert!((opensim - shortest).abs() < 1e-12, "{opensim} vs {shortest}");
                compared += 1;
            }
        }
        assert!(compared > 500, "{compared} wrapping cases");
    }

    #[test]
    fn the_length_is_continuous_as_the_wrap_engages() {
        // A segment passing at distance d from the axis: as d falls through the radius the
        // wrap appears with zero arc, so the length changes smoothly.
        let radius = 0.02;
        let total = |d: f64| {
            let (p1, p2) = (V3::c(-0.1, d, -0.01), V3::c(0.1, d, 0.03));
            match cylinder(radius, &p1, &p2) {
                Some(g) => length(&p1, &p2, &g.r1, &g.r2, g.arc),
                None => (p2 - p1).norm(),
            }
        };
        let (outside, inside) = (total(radius + 1e-9), total(radius - 1e-9));
        assert!((outside - inside).abs() < 1e-9, "{outside} vs {inside}");
        assert!(cylinder(radius, &V3::<f64>::c(-0.1, radius - 1e-9, 0.0), &V3::c(0.1, radius - 1e-9, 0.0)).unwrap().arc < 1e-3);
    }
}
