//! Shared by the IK tests: a seeded random source and where the synthetic person stands.
#![allow(dead_code)] // each test uses part of it

pub mod open_close;

use nalgebra::{Isometry3, Matrix3, Rotation3, Translation3, UnitQuaternion, Vector3};

/// A seeded random source (64-bit LCG; reruns give the same poses and noise).
pub struct Random(pub u64);

impl Random {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Standard normal (Box-Muller).
    pub fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
    /// A 3-D Gaussian of `rms` 3-D RMS (`rms / √3` per axis).
    pub fn vector(&mut self, rms: f64) -> Vector3<f64> {
        Vector3::new(self.normal(), self.normal(), self.normal()) * (rms / 3f64.sqrt())
    }
}

/// A person facing the camera 2 m away (thorax x to camera −z, y to −y, z to −x), tilted at
/// random by up to `tilt` rad.
pub fn camera_from_thorax(random: &mut Random, tilt: f64) -> Isometry3<f64> {
    let facing = Matrix3::new(0.0, 0.0, -1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 0.0);
    let axis = Vector3::new(random.normal(), random.normal(), random.normal()).normalize();
    let wobble = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), tilt * random.uniform());
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(facing)) * wobble;
    Isometry3::from_parts(Translation3::new(0.05, -0.2, 2.0), rotation)
}
