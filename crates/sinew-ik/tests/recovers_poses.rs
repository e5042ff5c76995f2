//! IK recovers known poses: skeleton frames synthesised from MoBL-ARMS's own forward kinematics
//! at random poses within the coordinates' ranges, placed in the Azure Kinect's camera frame (a
//! person facing the camera 2 m away, tilted at random by up to 10°), solved from the default
//! pose each time (a cold start: the hardest case; tracking warm-starts from the last frame).
//!
//! Without noise the fit must be exact: every frame's joints matched to 1e-6 m, and the
//! coordinates recovered to 0.01° wherever they are determined — away from the shoulder's gimbal
//! lock (shoulder_elv within 5° of 0 or 180°, where elv_angle and shoulder_rot turn about one
//! axis) and from a straight elbow (within 5°, where shoulder_rot and pro_sup do). With the
//! issue's 10 mm noise the positions of these seven joints do not determine the rotations about
//! the arm's long axis and the wrist to 3° (see `examples/ik_noise.rs` and the notes).

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use sinew_ik::{IkSolver, KinectArmMarkers};
use sinew_input::SkeletonFrame;
use sinew_model::{embedded, Skeleton};

struct Random(u64);

impl Random {
    fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Standard normal (Box-Muller).
    fn normal(&mut self) -> f64 {
        let (u, v) = (self.uniform().max(1e-300), self.uniform());
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos()
    }
}

/// A person facing the camera: model x (forward) towards the camera (−z), y (up) to −y,
/// z (right) to the camera's −x; tilted by up to `tilt` rad; 2 m away.
fn camera_from_thorax(random: &mut Random, tilt: f64) -> Isometry3<f64> {
    let facing = Matrix3::new(0.0, 0.0, -1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 0.0);
    let axis = Vector3::new(random.normal(), random.normal(), random.normal()).normalize();
    let wobble = UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), tilt * random.uniform());
    let rotation = UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(facing)) * wobble;
    Isometry3::from_parts(Translation3::new(0.05, -0.2, 2.0), rotation)
}

/// Per-coordinate RMS errors (deg) over `poses` random poses with noise `sigma` (m per axis),
/// the worst error outside singular poses, and the worst joint residual (m).
pub fn recover(poses: usize, sigma: f64, seed: u64) -> (Vec<(String, f64)>, f64, f64) {
    let model = embedded::default_model();
    let markers = KinectArmMarkers::mobl_arms(&model).unwrap();
    let skeleton = Skeleton::new(&model).unwrap();
    let mut solver = IkSolver::new(&model, markers.clone()).unwrap();
    // Restart a fit that leaves more than twice the noise (or 0.1 mm without noise).
    solver.restart_residual = (2.0 * sigma * 3f64.sqrt()).max(1e-4);
    let ranges: Vec<[f64; 2]> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].range).collect();
    let names: Vec<String> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let defaults: Vec<f64> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
    let mut random = Random(seed);
    let mut state = skeleton.new_state();
    let mut squared = vec![0.0; names.len()];
    let (mut worst_regular, mut worst_residual) = (0.0f64, 0.0f64);
    for pose in 0..poses {
        let truth: Vec<f64> = ranges.iter().map(|r| r[0] + (r[1] - r[0]) * random.uniform()).collect();
        skeleton.update(&truth, &mut state);
        let camera = camera_from_thorax(&mut random, 10f64.to_radians());
        let mut joints = [None; 32];
        for marker in markers.trunk.iter().chain(&markers.arm) {
            let ground = match marker.body {
                Some(b) => state.poses[b] * Point3::from(marker.location),
                None => Point3::from(marker.location),
            };
            let noise = Vector3::new(random.normal(), random.normal(), random.normal()) * sigma;
            joints[marker.joint] = Some((camera * ground).coords + noise);
        }
        solver.reset(&defaults);
        let solution = solver.solve(&SkeletonFrame { time: pose as f64 / 30.0, frame_id: pose as i64, joints, orientations: [None; 32] }).unwrap();
        worst_residual = worst_residual.max(solution.rms_residual);
        let singular = truth[1].to_degrees() < 5.0 || truth[1].to_degrees() > 175.0 || truth[3].to_degrees() < 5.0;
        for (j, (a, b)) in solution.free.iter().zip(&truth).enumerate() {
            let error = (a - b).to_degrees();
            squared[j] += error * error;
            if !singular {
                worst_regular = worst_regular.max(error.abs());
            }
        }
    }
    let rms = names.into_iter().zip(squared).map(|(n, s)| (n, (s / poses as f64).sqrt())).collect();
    (rms, worst_regular, worst_residual)
}

#[test]
fn exact_frames_give_the_pose_back() {
    let (rms, worst_regular, worst_residual) = recover(200, 0.0, 2026);
    for (name, r) in &rms {
        println!("{name:>14}: RMS {r:.4} deg");
    }
    println!("worst error away from singular poses {worst_regular:.2e} deg; worst joint residual {worst_residual:.2e} m");
    assert!(worst_residual < 1e-6, "a frame was not fitted: {worst_residual} m");
    assert!(worst_regular < 0.01, "worst {worst_regular} deg");
}
