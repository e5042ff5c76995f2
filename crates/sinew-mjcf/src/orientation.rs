//! Positions and orientations of MJCF frames: `pos` with one of `quat`, `euler` (in the
//! compiler's `eulerseq` and angle unit) or `axisangle`, and their conversion to sinew's
//! [`Placement`] (body-fixed X-Y-Z angles).

use crate::bodies::Compiler;
use crate::xml::{Element, Result};
use nalgebra::{Isometry3, Quaternion, Rotation3, Translation3, Unit, UnitQuaternion, Vector3};
use sinew_model::Placement;

/// The frame an element's `pos` and orientation attributes give, in its parent's frame.
pub(crate) fn read_pose(element: &Element, compiler: &Compiler) -> Result<Isometry3<f64>> {
    let position = Vector3::from(element.array("pos", [0.0; 3])?);
    let given: Vec<&str> = ["quat", "euler", "axisangle", "xyaxes", "zaxis"].into_iter().filter(|a| element.has(a)).collect();
    if given.len() > 1 {
        return Err(element.error(format!("the orientation is given twice ({})", given.join(", "))));
    }
    let rotation = match given.first().copied() {
        None => UnitQuaternion::identity(),
        Some("quat") => {
            let [w, x, y, z] = element.array("quat", [1.0, 0.0, 0.0, 0.0])?;
            let q = Quaternion::new(w, x, y, z);
            if q.norm() < 1e-15 {
                return Err(element.error("quat has zero norm"));
            }
            UnitQuaternion::from_quaternion(q)
        }
        Some("euler") => {
            let angles = element.array("euler", [0.0; 3])?;
            euler_rotation(angles.map(|a| compiler.angle(a)), &compiler.euler_sequence)
        }
        Some("axisangle") => {
            let [x, y, z, angle] = element.array("axisangle", [0.0, 0.0, 1.0, 0.0])?;
            let axis = Unit::try_new(Vector3::new(x, y, z), 1e-15).ok_or_else(|| element.error("axisangle has a zero axis"))?;
            UnitQuaternion::from_axis_angle(&axis, compiler.angle(angle))
        }
        Some(other) => return Err(element.error(format!("orientation by {other} is outside the supported subset"))),
    };
    Ok(Isometry3::from_parts(Translation3::from(position), rotation))
}

/// MuJoCo's Euler rotation: each lower-case axis turns with the frame (`q = q · r`), each
/// upper-case one is fixed (`q = r · q`).
pub(crate) fn euler_rotation(angles: [f64; 3], sequence: &[u8; 3]) -> UnitQuaternion<f64> {
    let mut q = UnitQuaternion::identity();
    for (angle, axis) in angles.iter().zip(sequence) {
        let direction = match axis.to_ascii_lowercase() {
            b'x' => Vector3::x_axis(),
            b'y' => Vector3::y_axis(),
            _ => Vector3::z_axis(),
        };
        let r = UnitQuaternion::from_axis_angle(&direction, *angle);
        q = if axis.is_ascii_lowercase() { q * r } else { r * q };
    }
    q
}

/// The frame as sinew's placement: `R = Rx(a)·Ry(b)·Rz(c)`, so `R[0,2] = sin b`,
/// `R[1,2] = −sin a cos b`, `R[2,2] = cos a cos b`, `R[0,1] = −cos b sin c`,
/// `R[0,0] = cos b cos c` (at `cos b = 0`, `c = 0` and `a` takes the whole turn; near it the angles lose
/// precision, which MJCF frames of real models do not come close to).
pub(crate) fn placement(pose: &Isometry3<f64>) -> Placement {
    let r: Rotation3<f64> = pose.rotation.to_rotation_matrix();
    let m = r.matrix();
    let cos_b = (m[(1, 2)].powi(2) + m[(2, 2)].powi(2)).sqrt();
    let b = m[(0, 2)].atan2(cos_b);
    let (a, c) = if cos_b > 1e-12 {
        ((-m[(1, 2)]).atan2(m[(2, 2)]), (-m[(0, 1)]).atan2(m[(0, 0)]))
    } else {
        // Rx(a)·Ry(±π/2): R[1,0] = ±sin a, R[1,1] = cos a.
        ((b.signum() * m[(1, 0)]).atan2(m[(1, 1)]), 0.0)
    };
    let t = pose.translation.vector;
    Placement { translation: [t.x, t.y, t.z], rotation_xyz: [a, b, c] }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn placements_give_the_rotation_back() {
        for q in [
            [1.0, 0.0, 0.0, 0.0],
            [0.3, -0.5, 0.7, 0.2],
            [0.5, 0.5, 0.5, 0.5],
            // Ry(±π/2) and Rx(π/2)·Ry(π/2): the middle angle at ±π/2.
            [1.0, 0.0, 1.0, 0.0],
            [1.0, 0.0, -1.0, 0.0],
            [0.5, 0.5, 0.5, -0.5],
        ] {
            let rotation = UnitQuaternion::from_quaternion(Quaternion::new(q[0], q[1], q[2], q[3]));
            let pose = Isometry3::from_parts(Translation3::new(0.1, -0.2, 0.3), rotation);
            let back = placement(&pose).isometry();
            assert!((back.rotation.to_rotation_matrix().matrix() - rotation.to_rotation_matrix().matrix()).abs().max() < 1e-14, "{q:?}");
            assert_eq!(back.translation, pose.translation);
        }
    }

    #[test]
    fn euler_sequences_follow_mujoco_intrinsic_and_extrinsic_rules() {
        let intrinsic = euler_rotation([0.3, 0.4, 0.5], b"xyz");
        let expected = UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.3)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.4)
            * UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.5);
        assert!(intrinsic.angle_to(&expected) < 1e-15);
        let extrinsic = euler_rotation([0.3, 0.4, 0.5], b"XYZ");
        let expected = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), 0.5)
            * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), 0.4)
            * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), 0.3);
        assert!(extrinsic.angle_to(&expected) < 1e-15);
    }
}
