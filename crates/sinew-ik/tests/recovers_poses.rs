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
//!
//! With the joints' orientations as well (SHOULDER, ELBOW, WRIST, HAND on the arm, SPINE_NAVEL
//! and SPINE_CHEST on the thorax, each turned by a random rotation of 5° RMS, besides the 10 mm
//! RMS on the positions) and the thorax fitted together with the arm, 300 poses give 2.5° RMS
//! over the seven coordinates, elv_angle and shoulder_rot counted only where shoulder_elv is at
//! least 10° from 0 or 180° (the gimbal, where each alone turns the humerus about nearly the
//! same axis: there the humerus's orientation is the measure, 2.8° RMS over all poses).

mod common;

use common::{camera_from_thorax, Random};
use nalgebra::{Point3, UnitQuaternion, Vector3};
use sinew_ik::{IkSolver, KinectArmMarkers};
use sinew_input::SkeletonFrame;
use sinew_model::{embedded, Skeleton};

/// The synthetic frames' noise: on each joint position a Gaussian of `position` 3-D RMS (m;
/// `position / √3` per axis), on each joint orientation a random rotation whose rotation vector
/// is Gaussian with `orientation` RMS angle (rad; `orientation / √3` per axis). Independent
/// between joints and frames, unbiased.
#[derive(Clone, Copy, Debug)]
pub struct Noise {
    /// 3-D RMS position noise (m).
    pub position: f64,
    /// RMS orientation noise angle (rad).
    pub orientation: f64,
}

/// Below this shoulder elevation (or within it of 180°) elv_angle and shoulder_rot turn the
/// humerus about nearly one axis (gimbal lock): each alone means little there, so their errors
/// are also given without those poses, and the humerus's orientation error over all poses.
pub const GIMBAL: f64 = 10.0;

/// How well a solver recovered random poses.
#[derive(Clone, Debug)]
pub struct Recovery {
    /// The free coordinates' names.
    pub names: Vec<String>,
    /// RMS error per coordinate over all poses (deg).
    pub rms: Vec<f64>,
    /// RMS error per coordinate, elv_angle and shoulder_rot over poses outside the gimbal
    /// (shoulder_elv within [GIMBAL, 180 − GIMBAL] deg) only, the others over all (deg).
    pub rms_regular: Vec<f64>,
    /// Poses left out of elv_angle's and shoulder_rot's `rms_regular`.
    pub gimbal_poses: usize,
    /// RMS angle between the recovered and the true humerus orientations (deg), all poses.
    pub humerus_rms: f64,
    /// RMS angle between the recovered and the true thorax orientations (deg), all poses.
    pub thorax_rms: f64,
    /// The worst coordinate error away from singular poses (shoulder_elv within 5° of 0 or
    /// 180°, elbow within 5° of straight) (deg).
    pub worst_regular: f64,
    /// The worst frame's RMS residual (m).
    pub worst_residual: f64,
}

impl Recovery {
    /// RMS over the coordinates of `rms_regular` (deg).
    pub fn overall_regular(&self) -> f64 {
        (self.rms_regular.iter().map(|r| r * r).sum::<f64>() / self.rms_regular.len() as f64).sqrt()
    }
    /// RMS over the coordinates of `rms` (deg).
    pub fn overall(&self) -> f64 {
        (self.rms.iter().map(|r| r * r).sum::<f64>() / self.rms.len() as f64).sqrt()
    }
}

/// A rotation whose rotation vector has i.i.d. Gaussian components of RMS angle `angle`.
fn random_rotation(random: &mut Random, angle: f64) -> UnitQuaternion<f64> {
    let v = Vector3::new(random.normal(), random.normal(), random.normal()) * (angle / 3f64.sqrt());
    UnitQuaternion::from_scaled_axis(v)
}

/// What the solver is given and does.
#[derive(Clone, Copy, Debug)]
pub struct Setup {
    /// Give it the joint orientations too.
    pub orientations: bool,
    /// Let it end with the thorax and the coordinates fitted together.
    pub fit_thorax: bool,
}

/// Solves `poses` random poses with `noise` (the frames, noise draws included, are the same
/// whatever `setup`).
pub fn recover(poses: usize, noise: Noise, setup: Setup, seed: u64) -> Recovery {
    let orientations = setup.orientations;
    let model = embedded::default_model();
    let markers = KinectArmMarkers::mobl_arms(&model).unwrap();
    let skeleton = Skeleton::new(&model).unwrap();
    let humerus = model.body_index("humerus").unwrap();
    let mut solver = IkSolver::new(&model, markers.clone()).unwrap();
    solver.fit_thorax = setup.fit_thorax;
    // Restart a fit that leaves more than twice the noise (or 0.1 mm without noise).
    solver.restart_residual = (2.0 * noise.position).max(1e-4);
    if !orientations {
        solver.orientation_scale = 0.0;
    } else if noise.orientation > 0.0 && noise.position > 0.0 {
        solver.orientation_scale = noise.position / noise.orientation;
    }
    let ranges: Vec<[f64; 2]> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].range).collect();
    let names: Vec<String> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let defaults: Vec<f64> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
    let mut random = Random(seed);
    let mut state = skeleton.new_state();
    let mut solved = skeleton.new_state();
    let (mut squared, mut squared_regular) = (vec![0.0; names.len()], vec![0.0; names.len()]);
    let (mut regular_count, mut humerus_squared, mut thorax_squared) = (0usize, 0.0, 0.0);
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
            let n = Vector3::new(random.normal(), random.normal(), random.normal()) * (noise.position / 3f64.sqrt());
            joints[marker.joint] = Some((camera * ground).coords + n);
        }
        // Joint frames as the markers define them: R_camera_joint = R_camera_thorax ·
        // R_thorax_body · body_from_joint, then turned by the noise (in the camera frame).
        let mut frames = [None; 32];
        for m in &markers.orientations {
            let thorax_from_body = m.body.map_or(UnitQuaternion::identity(), |b| state.poses[b].rotation);
            let exact = camera.rotation * thorax_from_body * m.body_from_joint;
            frames[m.joint] = Some(random_rotation(&mut random, noise.orientation) * exact);
        }
        if !orientations {
            frames = [None; 32];
        }
        solver.reset(&defaults);
        let frame = SkeletonFrame { time: pose as f64 / 30.0, frame_id: pose as i64, joints, orientations: frames };
        let solution = solver.solve(&frame).unwrap();
        worst_residual = worst_residual.max(solution.rms_residual);
        let elevation = truth[1].to_degrees();
        let singular = !(5.0..=175.0).contains(&elevation) || truth[3].to_degrees() < 5.0;
        let gimbal = !(GIMBAL..=180.0 - GIMBAL).contains(&elevation);
        regular_count += usize::from(!gimbal);
        for (j, (a, b)) in solution.free.iter().zip(&truth).enumerate() {
            let error = (a - b).to_degrees();
            squared[j] += error * error;
            if !gimbal || !(j == 0 || j == 2) {
                squared_regular[j] += error * error;
            }
            if !singular {
                worst_regular = worst_regular.max(error.abs());
            }
        }
        thorax_squared += solution.camera_from_thorax.rotation.angle_to(&camera.rotation).to_degrees().powi(2);
        skeleton.update(&solution.free, &mut solved);
        humerus_squared += solved.poses[humerus].rotation.angle_to(&state.poses[humerus].rotation).to_degrees().powi(2);
    }
    let rms = squared.iter().map(|s| (s / poses as f64).sqrt()).collect();
    let rms_regular = squared_regular.iter().enumerate().map(|(j, s)| (s / if j == 0 || j == 2 { regular_count } else { poses } as f64).sqrt()).collect();
    Recovery {
        names,
        rms,
        rms_regular,
        gimbal_poses: poses - regular_count,
        humerus_rms: (humerus_squared / poses as f64).sqrt(),
        thorax_rms: (thorax_squared / poses as f64).sqrt(),
        worst_regular,
        worst_residual,
    }
}

/// Prints a recovery's table.
pub fn print(label: &str, r: &Recovery) {
    println!("{label}");
    for (j, name) in r.names.iter().enumerate() {
        println!("{name:>14}: RMS {:6.2} deg (outside the gimbal {:6.2})", r.rms[j], r.rms_regular[j]);
    }
    println!(
        "all: RMS {:.2} deg (outside the gimbal {:.2}; {} gimbal poses); humerus orientation RMS {:.2} deg; thorax {:.2} deg; worst residual {:.2} mm",
        r.overall(),
        r.overall_regular(),
        r.gimbal_poses,
        r.humerus_rms,
        r.thorax_rms,
        r.worst_residual * 1e3
    );
}

fn exact() -> Noise {
    Noise { position: 0.0, orientation: 0.0 }
}

#[test]
fn exact_frames_give_the_pose_back() {
    let r = recover(200, exact(), Setup { orientations: false, fit_thorax: true }, 2026);
    print("positions only, no noise", &r);
    assert!(r.worst_residual < 1e-6, "a frame was not fitted: {} m", r.worst_residual);
    assert!(r.worst_regular < 0.01, "worst {} deg", r.worst_regular);
}

#[test]
fn exact_frames_with_orientations_give_the_pose_back() {
    let r = recover(200, exact(), Setup { orientations: true, fit_thorax: true }, 2026);
    print("positions and orientations, no noise", &r);
    assert!(r.worst_residual < 1e-6, "a frame was not fitted: {} m", r.worst_residual);
    assert!(r.worst_regular < 0.01, "worst {} deg", r.worst_regular);
}

/// The criterion with orientations: 10 mm RMS on positions and 5° RMS on orientations,
/// 300 cold-started poses (seed 2026; the figures are deterministic). Measured: 2.51° RMS over
/// the coordinates outside the gimbal, the humerus 2.79°, every coordinate under 3° except
/// shoulder_rot at 3.9° (its error grows as 1/sin(shoulder_elv) towards the gimbal, 10-20° and
/// 160-170° give most of it). Tolerances: the criterion's 3° for the overall figure, the
/// humerus and the five coordinates away from the gimbal, 4.5° for shoulder_rot (the measured
/// value plus 15%, so a regression shows).
#[test]
fn orientations_recover_noisy_poses_to_three_degrees() {
    let noise = Noise { position: 0.010, orientation: 5f64.to_radians() };
    let r = recover(300, noise, Setup { orientations: true, fit_thorax: true }, 2026);
    print("positions and orientations, 10 mm / 5 deg", &r);
    assert!(r.overall_regular() < 3.0, "overall {} deg", r.overall_regular());
    assert!(r.humerus_rms < 3.0, "humerus {} deg", r.humerus_rms);
    for (j, name) in r.names.iter().enumerate() {
        let tolerance = if name == "shoulder_rot" { 4.5 } else { 3.0 };
        assert!(r.rms_regular[j] < tolerance, "{name}: {} deg", r.rms_regular[j]);
    }
}
