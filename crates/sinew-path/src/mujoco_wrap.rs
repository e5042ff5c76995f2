//! MuJoCo's tendon wrapping over spheres and infinite cylinders (the semantics of `mju_wrap`,
//! MuJoCo 4.0), for MJCF spatial tendons: one straight segment from `x0` to `x1` meets a
//! wrapping geom; where it wraps, it is replaced by `x0 → t0`, an arc (a helix on a cylinder)
//! `t0 → t1`, and `t1 → x1`.
//!
//! The problem is solved in a plane: for a sphere, the plane through its centre, `x0` and `x1`;
//! for a cylinder, the plane normal to its axis (local z), the axial coordinate being set
//! afterwards by unrolling the cylinder (the path's height grows in proportion to the length
//! travelled in the plane). In the plane, with both ends outside the circle of radius `r` at
//! distances `d0`, `d1`:
//! - without a side site: no wrap when the straight segment misses the circle; otherwise the
//!   tangent lines and the shorter arc, on the side the segment passes the centre;
//! - with a side site `s` outside the geom (MuJoCo 4.0's rule): the path is the shortest one
//!   with the winding angle `Θ` of the polyline `x0 → s → x1` around the centre,
//!   `Θ = ∠(x0, s) + ∠(s, x1)` (signed angles in `(−π, π]`): it wraps, turning the way `Θ` turns,
//!   over the arc `|Θ| − acos(r/d0) − acos(r/d1)` when that is positive, and is straight
//!   otherwise (the straight segment already passes the geom that way). The tangent points are
//!   `r·x̂0` turned by `±acos(r/d0)` and `r·x̂1` turned back by `acos(r/d1)`. The path snaps off
//!   where an end crosses the ray opposite the side site (where `Θ` jumps by `2π`);
//! - a side site inside the geom: the path touches the circle once, where the angles of
//!   incidence and departure are equal ([`inside_contact`]).
//!
//! Written from the algorithm of MuJoCo's 3.12 source (`mju_wrap`, the last one at hand) and,
//! where 4.0 differs (the side-site rule, the inside contact's iteration), from 4.0's
//! documentation and changelog and its own wrap points at MyoArm's reference poses; the code
//! is sinew's own.

use nalgebra::{Matrix3, Vector2, Vector3};

/// MuJoCo's `mjMINVAL`.
const MIN_VALUE: f64 = 1e-15;

/// The wrapping shape of a geom.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum WrapKind {
    /// A sphere about the geom's centre.
    Sphere,
    /// An infinite cylinder along the geom's local z axis.
    Cylinder,
}

/// A wrap found: the two points where the path meets and leaves the geom (ground) and the
/// length over the geom between them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Wrap {
    /// The point where the path from `x0` meets the geom.
    pub first: Vector3<f64>,
    /// The point where the path leaves the geom towards `x1`.
    pub second: Vector3<f64>,
    /// Length of the arc (or helix) between them (m); zero for a contact from inside.
    pub length: f64,
}

/// The geom a segment may wrap over, placed in ground.
#[derive(Clone, Copy, Debug)]
pub struct WrapGeom {
    /// Shape.
    pub kind: WrapKind,
    /// Centre in ground (m).
    pub centre: Vector3<f64>,
    /// Orientation: columns are the geom's axes in ground.
    pub rotation: Matrix3<f64>,
    /// Radius (m).
    pub radius: f64,
}

/// The wrap of the segment `x0 → x1` over `geom`, with the optional side site at `side`
/// (ground); `None` when the segment does not wrap.
pub fn wrap(x0: &Vector3<f64>, x1: &Vector3<f64>, geom: &WrapGeom, side: Option<&Vector3<f64>>) -> Option<Wrap> {
    let to_local = |x: &Vector3<f64>| geom.rotation.transpose() * (x - geom.centre);
    let p0 = to_local(x0);
    let p1 = to_local(x1);
    if p0.norm() < MIN_VALUE || p1.norm() < MIN_VALUE {
        return None;
    }
    let (u, v) = match geom.kind {
        WrapKind::Sphere => sphere_plane(&p0, &p1),
        WrapKind::Cylinder => (Vector3::x(), Vector3::y()),
    };
    let planar = |p: &Vector3<f64>| Vector2::new(p.dot(&u), p.dot(&v));
    let ends = [planar(&p0), planar(&p1)];
    let side_local = side.map(to_local);
    let (points, mut length) = match &side_local {
        Some(s) if s.norm() < geom.radius => (inside_contact(&ends, geom.radius)?, 0.0),
        Some(s) => homotopic_tangents(&ends, &planar(s), geom.radius)?,
        None => shorter_tangents(&ends, geom.radius)?,
    };
    let mut local = points.map(|p| u * p.x + v * p.y);
    if geom.kind == WrapKind::Cylinder {
        let in_plane = |p: &Vector3<f64>, t: &Vector3<f64>| ((p.x - t.x).powi(2) + (p.y - t.y).powi(2)).sqrt();
        let before = in_plane(&p0, &local[0]);
        let after = in_plane(&p1, &local[1]);
        let total = before + length + after;
        local[0].z = p0.z + (p1.z - p0.z) * before / total;
        local[1].z = p0.z + (p1.z - p0.z) * (before + length) / total;
        let height = (local[1].z - local[0].z).abs();
        length = (length * length + height * height).sqrt();
    }
    let to_ground = |p: &Vector3<f64>| geom.rotation * p + geom.centre;
    Some(Wrap { first: to_ground(&local[0]), second: to_ground(&local[1]), length })
}

/// The plane of a sphere wrap: `u` along `p0`, `v` in the plane of the centre, `p0` and `p1`
/// (when `p0` and `p1` are parallel, a plane through `p0` chosen as MuJoCo chooses it).
fn sphere_plane(p0: &Vector3<f64>, p1: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let u = p0.normalize();
    let cross = p0.cross(p1);
    let normal = if cross.norm() < MIN_VALUE {
        let largest = if u.y.abs() > u.x.abs() && u.y.abs() > u.z.abs() {
            1
        } else if u.z.abs() > u.x.abs() && u.z.abs() > u.y.abs() {
            2
        } else {
            0
        };
        let mut other = Vector3::repeat(1.0);
        other[largest] = 0.0;
        u.cross(&other).normalize()
    } else {
        cross.normalize()
    };
    (u, normal.cross(&u).normalize())
}

/// Whether the segments `a0 → a1` and `b0 → b1` intersect (MuJoCo's test: parameters of the
/// lines' crossing both in `[0, 1]`; parallel lines never do).
fn segments_cross(a0: &Vector2<f64>, a1: &Vector2<f64>, b0: &Vector2<f64>, b1: &Vector2<f64>) -> bool {
    let da = a1 - a0;
    let db = b1 - b0;
    let det = db.y * da.x - db.x * da.y;
    if det.abs() < MIN_VALUE {
        return false;
    }
    let offset = a0 - b0;
    let s = (db.x * offset.y - db.y * offset.x) / det;
    let t = (da.x * offset.y - da.y * offset.x) / det;
    (0.0..=1.0).contains(&s) && (0.0..=1.0).contains(&t)
}

/// No side site: the tangent points and arc on the shorter side, or `None` when the segment
/// misses the circle (or an end is inside it).
fn shorter_tangents(ends: &[Vector2<f64>; 2], radius: f64) -> Option<([Vector2<f64>; 2], f64)> {
    let r2 = radius * radius;
    let squared = [ends[0].norm_squared(), ends[1].norm_squared()];
    if squared[0] < r2 || squared[1] < r2 || radius < MIN_VALUE {
        return None;
    }
    let chord = ends[1] - ends[0];
    let chord_squared = chord.norm_squared();
    if chord_squared < MIN_VALUE {
        return None;
    }
    let along = (-chord.dot(&ends[0]) / chord_squared).clamp(0.0, 1.0);
    if (ends[0] + chord * along).norm_squared() > r2 {
        return None;
    }
    let roots = [(squared[0] - r2).sqrt(), (squared[1] - r2).sqrt()];
    // The tangent point from an end `e` at distance² `d`: `(e r² ± r e⊥ √(d − r²)) / d`, with
    // `e⊥ = (e.y, −e.x)`; the two ends turn opposite ways for one solution.
    let tangent =
        |e: &Vector2<f64>, d: f64, root: f64, sign: f64| Vector2::new(e.x * r2 + sign * radius * e.y * root, e.y * r2 - sign * radius * e.x * root) / d;
    let solutions: [[Vector2<f64>; 2]; 2] =
        [1.0, -1.0].map(|sign| [tangent(&ends[0], squared[0], roots[0], sign), tangent(&ends[1], squared[1], roots[1], -sign)]);
    let goodness = solutions.map(|[t0, t1]| if segments_cross(&ends[0], &t0, &ends[1], &t1) { -10000.0 } else { -(t0 - t1).norm_squared() });
    let index = if goodness[0] > goodness[1] { 0 } else { 1 };
    let [t0, t1] = solutions[index];
    if segments_cross(&ends[0], &t0, &ends[1], &t1) {
        return None;
    }
    Some(([t0, t1], arc_length(&t0, &t1, index == 1, radius)))
}

/// A side site outside the circle (planar position `side`): the shortest path with the
/// polyline's winding angle (module docs), or `None` when it is the straight segment.
fn homotopic_tangents(ends: &[Vector2<f64>; 2], side: &Vector2<f64>, radius: f64) -> Option<([Vector2<f64>; 2], f64)> {
    let distances = [ends[0].norm(), ends[1].norm()];
    if distances[0] < radius || distances[1] < radius || radius < MIN_VALUE {
        return None;
    }
    let signed_angle = |a: &Vector2<f64>, b: &Vector2<f64>| (a.x * b.y - a.y * b.x).atan2(a.dot(b));
    let winding = signed_angle(&ends[0], side) + signed_angle(side, &ends[1]);
    let [a0, a1] = distances.map(|d| (radius / d).acos());
    let arc = winding.abs() - a0 - a1;
    if arc <= 0.0 {
        return None;
    }
    let turn = winding.signum();
    let rotated = |v: &Vector2<f64>, angle: f64| Vector2::new(angle.cos() * v.x - angle.sin() * v.y, angle.sin() * v.x + angle.cos() * v.y);
    let t0 = rotated(&(ends[0] * (radius / distances[0])), turn * a0);
    let t1 = rotated(&(ends[1] * (radius / distances[1])), -turn * a1);
    Some(([t0, t1], radius * arc))
}

/// The length of the arc from `t0` to `t1` on the circle of `radius`, going the way the chosen
/// solution turns (`second`: the solution with the opposite turning sign).
fn arc_length(t0: &Vector2<f64>, t1: &Vector2<f64>, second: bool, radius: f64) -> f64 {
    let mut angle = t0.normalize().dot(&t1.normalize()).clamp(-1.0, 1.0).acos();
    let turn = t0.y * t1.x - t0.x * t1.y;
    if (turn > 0.0 && second) || (turn < 0.0 && !second) {
        angle = 2.0 * std::f64::consts::PI - angle;
    }
    radius * angle
}

/// A side site inside the geom: the single contact point from inside (returned twice), or
/// `None` when the straight segment already passes inside the circle (or an end is inside it).
///
/// The path `e0 → q → e1` touching the circle at `q` is shortest where the angles of incidence
/// `β` at `q` are equal. In the triangle centre–`q`–`e_i` the angle at the centre is
/// `γ_i = β − asin(A_i sin β)`, `A_i = r/|e_i|`, and the two add up to the angle `G` between the
/// ends: `h(β) = asin(A_0 sin β) + asin(A_1 sin β) − 2β + G = 0`. `h` falls strictly from
/// `h(0) = G` to `h(π/2) = G − acos A_0 − acos A_1`, negative when the segment misses the circle.
/// It is solved by Newton's method in `β` from `π/2` until `|h| ≤ 1e-6` (at most 20 steps),
/// and `q` is `e0` turned towards `e1` by `γ_0` when `e0 × e1 > 0`, else `e1` turned towards
/// `e0` by `γ_1`: this reproduces MuJoCo 4.0's contact points at MyoArm's 200 reference poses
/// to 1e-13 (MuJoCo 3.x iterated in `z = sin β` from `z = 1 − 1e-7`, and fell back to the
/// ends' mid-direction for paths that nearly graze the circle; 4.0's differ). Because of the
/// tolerance the point is not the exact minimiser, so MuJoCo's Jacobian formula is, here, its
/// approximation of the derivative. Ends in the same direction give that direction.
pub fn inside_contact(ends: &[Vector2<f64>; 2], radius: f64) -> Option<[Vector2<f64>; 2]> {
    const MAX_ITERATIONS: usize = 20;
    const TOLERANCE: f64 = 1e-6;
    let lengths = [ends[0].norm(), ends[1].norm()];
    let chord = ends[1] - ends[0];
    let chord_squared = chord.norm_squared();
    if lengths[0] <= radius || lengths[1] <= radius || radius < MIN_VALUE || lengths[0] < MIN_VALUE || lengths[1] < MIN_VALUE {
        return None;
    }
    if chord_squared > MIN_VALUE {
        let along = -chord.dot(&ends[0]) / chord_squared;
        if along > 0.0 && along < 1.0 && (ends[0] + chord * along).norm() <= radius {
            return None;
        }
    }
    let cos_g = (lengths[0] * lengths[0] + lengths[1] * lengths[1] - chord_squared) / (2.0 * lengths[0] * lengths[1]);
    if cos_g < -1.0 + MIN_VALUE {
        return None;
    }
    if cos_g > 1.0 - MIN_VALUE {
        return Some([((ends[0] + ends[1]) * 0.5).normalize() * radius; 2]);
    }
    let g = cos_g.acos();
    let (a, b) = (radius / lengths[0], radius / lengths[1]);
    let h = |beta: f64| (a * beta.sin()).asin() + (b * beta.sin()).asin() - 2.0 * beta + g;
    let slope = |beta: f64| {
        let (sin, cos) = beta.sin_cos();
        a * cos / (1.0 - a * a * sin * sin).sqrt() + b * cos / (1.0 - b * b * sin * sin).sqrt() - 2.0
    };
    let mut beta = std::f64::consts::FRAC_PI_2;
    for _ in 0..MAX_ITERATIONS {
        let value = h(beta);
        if value.abs() <= TOLERANCE {
            break;
        }
        beta -= value / slope(beta);
    }
    let (from, angle) =
        if ends[0].x * ends[1].y - ends[0].y * ends[1].x > 0.0 { (ends[0], beta - (a * beta.sin()).asin()) } else { (ends[1], beta - (b * beta.sin()).asin()) };
    let d = from.normalize();
    let point = Vector2::new(angle.cos() * d.x - angle.sin() * d.y, angle.sin() * d.x + angle.cos() * d.y) * radius;
    Some([point; 2])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_sphere() -> WrapGeom {
        WrapGeom { kind: WrapKind::Sphere, centre: Vector3::zeros(), rotation: Matrix3::identity(), radius: 1.0 }
    }

    #[test]
    fn a_segment_through_a_sphere_wraps_with_tangent_lines_and_the_shorter_arc() {
        // Ends at (±2, 0.1, 0): tangent lines from each end touch the unit circle; the length is
        // the two tangent lengths √(d² − 1) plus the arc between the tangent points.
        let x0 = Vector3::new(-2.0, 0.1, 0.0);
        let x1 = Vector3::new(2.0, 0.1, 0.0);
        let w = wrap(&x0, &x1, &unit_sphere(), None).expect("wraps");
        for (end, t) in [(x0, w.first), (x1, w.second)] {
            assert!((t.norm() - 1.0).abs() < 1e-14);
            assert!((end - t).dot(&t).abs() < 1e-14, "tangent at the contact");
        }
        assert!(w.first.y > 0.0 && w.second.y > 0.0, "the side the segment is on");
        let angle = w.first.dot(&w.second).acos();
        assert!((w.length - angle).abs() < 1e-14);
    }

    #[test]
    fn a_segment_missing_the_sphere_does_not_wrap_unless_the_side_site_is_beyond_it() {
        let x0 = Vector3::new(-2.0, 1.5, 0.0);
        let x1 = Vector3::new(2.0, 1.5, 0.0);
        assert!(wrap(&x0, &x1, &unit_sphere(), None).is_none());
        let side = Vector3::new(0.0, -3.0, 0.0);
        let w = wrap(&x0, &x1, &unit_sphere(), Some(&side)).expect("the side site pulls it round");
        assert!(w.first.y < 0.5 && w.second.y < 0.5);
    }

    #[test]
    fn a_cylinder_wrap_is_a_helix_whose_height_grows_with_the_unrolled_length() {
        let geom = WrapGeom { kind: WrapKind::Cylinder, centre: Vector3::zeros(), rotation: Matrix3::identity(), radius: 1.0 };
        let x0 = Vector3::new(-2.0, 0.1, -1.0);
        let x1 = Vector3::new(2.0, 0.1, 1.0);
        let w = wrap(&x0, &x1, &geom, None).expect("wraps");
        let flat = |p: Vector3<f64>| Vector3::new(p.x, p.y, 0.0);
        let before = (flat(x0) - flat(w.first)).norm();
        let after = (flat(x1) - flat(w.second)).norm();
        let arc = (w.length.powi(2) - (w.second.z - w.first.z).powi(2)).sqrt();
        let slope = 2.0 / (before + arc + after);
        assert!((w.first.z - (-1.0 + slope * before)).abs() < 1e-14);
        assert!((w.second.z - (1.0 - slope * after)).abs() < 1e-14);
    }

    #[test]
    fn a_side_site_takes_the_path_its_way_round_even_past_half_a_turn() {
        // Ends right of the unit circle, the segment clear of it, the side site on the left:
        // the polyline winds −331.9° (clockwise), so the path goes round the left, over an arc of
        // 331.9° − 2 acos(1/√4.25).
        let x0 = Vector3::new(2.0, -0.5, 0.0);
        let x1 = Vector3::new(2.0, 0.5, 0.0);
        let side = Vector3::new(-3.0, 0.0, 0.0);
        let w = wrap(&x0, &x1, &unit_sphere(), Some(&side)).expect("wraps round the far side");
        let polyline = 2.0 * (std::f64::consts::PI - 0.25f64.atan2(1.0));
        let arc = polyline - 2.0 * (1.0 / 4.25f64.sqrt()).acos();
        assert!(arc > std::f64::consts::PI);
        assert!((w.length - arc).abs() < 1e-14, "{} vs {arc}", w.length);
        assert!(w.first.y < 0.0 && w.second.y > 0.0 && w.first.x > 0.0 && w.second.x > 0.0);
        assert!(((x0 - w.first).dot(&w.first)).abs() < 1e-14 && ((x1 - w.second).dot(&w.second)).abs() < 1e-14);
        assert!(wrap(&x0, &x1, &unit_sphere(), Some(&Vector3::new(3.0, 0.0, 0.0))).is_none(), "a side site beyond the segment: straight");
    }

    #[test]
    fn a_side_site_inside_the_geom_makes_the_path_touch_it_at_equal_angles() {
        let ends = [Vector2::new(3.0, 0.4), Vector2::new(-2.0, 1.6)];
        let [q, q2] = inside_contact(&ends, 1.0).expect("touches");
        assert_eq!(q, q2);
        assert!((q.norm() - 1.0).abs() < 1e-15);
        let incidence = |e: &Vector2<f64>| (e - q).normalize().dot(&q).acos();
        // Newton's tolerance on the angle equation (1e-6 rad) bounds the mismatch.
        assert!((incidence(&ends[0]) - incidence(&ends[1])).abs() < 1e-6);
    }
}
