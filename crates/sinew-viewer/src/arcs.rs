//! The drawn course of a muscle over its wrap surfaces: between the two tangent points where
//! a path meets and leaves a surface, sample points along the surface instead of the chord
//! (which would cut through the bone).
//!
//! The arcs are drawn, not measured: on a sphere or ellipsoid the direction from the centre
//! is interpolated on the great circle of the surface scaled to a unit sphere, the distance
//! from the centre linearly; on a cylinder the angle about its axis, the radius and the height
//! are interpolated. Torus wraps (OpenSim wraps them as a cylinder tangent to the centre
//! circle) are drawn as their chord.

use nalgebra::{Isometry3, Vector3};
use sinew_model::{Model, WrapShape};
use sinew_path::PathNode;

/// Points drawn per wrapped arc.
pub const ARC_SAMPLES: usize = 8;

/// The model's wrap surfaces, placed on their bodies.
#[derive(Clone, Debug)]
pub struct WrapArcs {
    surfaces: Vec<(Option<usize>, Isometry3<f64>, WrapShape)>,
}

impl WrapArcs {
    /// The wrap surfaces of `model`.
    pub fn new(model: &Model) -> WrapArcs {
        let surfaces =
            model.wrap_surfaces.iter().map(|s| (model.bodies.iter().position(|b| b.name == s.body), s.placement.isometry(), s.shape.clone())).collect();
        WrapArcs { surfaces }
    }

    /// The points drawn for a path through `nodes` with the bodies at `poses` (model frame).
    pub fn points(&self, poses: &[Isometry3<f64>], nodes: &[PathNode]) -> Vec<Vector3<f64>> {
        let mut points = Vec::with_capacity(nodes.len() + 2 * ARC_SAMPLES);
        for (k, node) in nodes.iter().enumerate() {
            points.push(node.position);
            let (Some(s), Some(next)) = (node.wraps_to_next, nodes.get(k + 1)) else { continue };
            let Some((body, placement, shape)) = self.surfaces.get(s) else { continue };
            let frame = match body {
                Some(b) => match poses.get(*b) {
                    Some(pose) => pose * placement,
                    None => continue,
                },
                None => *placement,
            };
            let a = frame.inverse_transform_vector(&(node.position - frame.translation.vector));
            let b = frame.inverse_transform_vector(&(next.position - frame.translation.vector));
            for t in (1..ARC_SAMPLES).map(|i| i as f64 / ARC_SAMPLES as f64) {
                if let Some(local) = arc_point(shape, &a, &b, t) {
                    points.push(frame.translation.vector + frame.rotation * local);
                }
            }
        }
        points
    }
}

/// The point a fraction `t` along the drawn arc from `a` to `b` (surface frame), if the
/// shape has one.
fn arc_point(shape: &WrapShape, a: &Vector3<f64>, b: &Vector3<f64>, t: f64) -> Option<Vector3<f64>> {
    match shape {
        WrapShape::Sphere { radius } => scaled_slerp(&Vector3::repeat(*radius), a, b, t),
        WrapShape::Ellipsoid { radii } => scaled_slerp(&Vector3::from(*radii), a, b, t),
        WrapShape::Cylinder { .. } => {
            let (ra, rb) = (a.xy().norm(), b.xy().norm());
            if ra < 1e-9 || rb < 1e-9 {
                return None;
            }
            let (fa, fb) = (a.y.atan2(a.x), b.y.atan2(b.x));
            let mut turn = fb - fa;
            if turn > std::f64::consts::PI {
                turn -= 2.0 * std::f64::consts::PI;
            } else if turn < -std::f64::consts::PI {
                turn += 2.0 * std::f64::consts::PI;
            }
            let angle = fa + turn * t;
            let r = ra + (rb - ra) * t;
            Some(Vector3::new(r * angle.cos(), r * angle.sin(), a.z + (b.z - a.z) * t))
        }
        WrapShape::Torus { .. } => None,
    }
}

/// Interpolation on the unit sphere after scaling by `1/radii`, scaled back.
fn scaled_slerp(radii: &Vector3<f64>, a: &Vector3<f64>, b: &Vector3<f64>, t: f64) -> Option<Vector3<f64>> {
    if radii.iter().any(|r| *r <= 0.0) {
        return None;
    }
    let (ua, ub) = (a.component_div(radii), b.component_div(radii));
    let (na, nb) = (ua.norm(), ub.norm());
    if na < 1e-9 || nb < 1e-9 {
        return None;
    }
    let (da, db) = (ua / na, ub / nb);
    let angle = da.dot(&db).clamp(-1.0, 1.0).acos();
    if !(1e-6..=std::f64::consts::PI - 1e-6).contains(&angle) {
        return None;
    }
    let direction = (da * ((1.0 - t) * angle).sin() + db * (t * angle).sin()) / angle.sin();
    Some((direction * (na + (nb - na) * t)).component_mul(radii))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_sphere_arc_stays_on_the_sphere() {
        let shape = WrapShape::Sphere { radius: 0.02 };
        let (a, b) = (Vector3::new(0.02, 0.0, 0.0), Vector3::new(0.0, 0.02, 0.0));
        let mid = arc_point(&shape, &a, &b, 0.5).expect("an arc");
        assert!((mid.norm() - 0.02).abs() < 1e-12);
        assert!((mid.x - mid.y).abs() < 1e-12);
    }

    #[test]
    fn a_cylinder_arc_keeps_its_radius_and_climbs() {
        let shape = WrapShape::Cylinder { radius: 0.01, length: 0.1 };
        let (a, b) = (Vector3::new(0.01, 0.0, -0.01), Vector3::new(0.01 * 3.0f64.cos(), 0.01 * 3.0f64.sin(), 0.01));
        let mid = arc_point(&shape, &a, &b, 0.5).expect("an arc");
        assert!((mid.xy().norm() - 0.01).abs() < 1e-9);
        assert!(mid.z.abs() < 1e-12);
        assert!((mid.y.atan2(mid.x) - 1.5).abs() < 1e-12, "halfway round the shorter way");
    }
}
