//! Forward kinematics against OpenSim 4.6: every body's pose at every pose of
//! `tests/data/reference/mobl_arms_poses.json`, computed from the 7 free coordinates alone (the 13
//! coupled ones follow their constraints).

mod common;

use nalgebra::{Matrix3, Vector3};
use sinew::model::{embedded, Skeleton};

/// Tolerances of the issue: 1e-6 m and 1e-6 rad. sinew's FK and OpenSim's differ by rounding
/// only (both compose the same rotations in f64), so the errors seen are ~1e-15.
const POSITION_TOLERANCE_M: f64 = 1e-6;
const ROTATION_TOLERANCE_RAD: f64 = 1e-6;
/// Coupled coordinates come from the same spline evaluations as OpenSim's (FMM coefficients).
const COUPLING_TOLERANCE_RAD: f64 = 1e-9;

#[test]
fn body_poses_match_opensim_at_every_reference_pose() {
    let poses = common::reference_json("mobl_arms_poses.json");
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).unwrap();
    let names = skeleton.coordinate_names().to_vec();
    let (mut worst_p, mut worst_r, mut worst_q) = (0.0f64, 0.0f64, 0.0f64);
    let mut bodies_checked = 0;
    for pose in poses.as_array().unwrap() {
        let reference_q = &pose["coordinates_rad"];
        let free: Vec<f64> = skeleton.free_coordinates().iter().map(|&i| reference_q[&names[i]].as_f64().unwrap()).collect();
        let q = skeleton.complete(&free);
        for (i, name) in names.iter().enumerate() {
            let error = (q[i] - reference_q[name].as_f64().unwrap()).abs();
            assert!(error < COUPLING_TOLERANCE_RAD, "pose {}: coordinate {name} off by {error}", pose["index"]);
            worst_q = worst_q.max(error);
        }
        let body_poses = skeleton.body_poses(&q);
        for (b, body) in skeleton.body_names().iter().enumerate() {
            let reference = &pose["body_transforms_in_ground"][body];
            let p = Vector3::from_vec(common::floats(&reference["p"]));
            let rows: Vec<Vec<f64>> = reference["R"].as_array().unwrap().iter().map(common::floats).collect();
            let r = Matrix3::from_fn(|i, j| rows[i][j]);
            let position_error = (body_poses[b].translation.vector - p).norm();
            // For a small rotation angle θ between them, ‖R_sinew − R_ref‖_F = √2·θ (to first
            // order); this stays accurate where acos of the trace would lose precision.
            let rotation_error = (body_poses[b].rotation.to_rotation_matrix().matrix() - r).norm() / 2f64.sqrt();
            assert!(
                position_error < POSITION_TOLERANCE_M && rotation_error < ROTATION_TOLERANCE_RAD,
                "sweep {} point {}: body {body} off by {position_error:.3e} m, {rotation_error:.3e} rad",
                pose["sweep"],
                pose["index"]
            );
            worst_p = worst_p.max(position_error);
            worst_r = worst_r.max(rotation_error);
            bodies_checked += 1;
        }
    }
    assert_eq!(bodies_checked, 28 * 11);
    println!("worst errors: position {worst_p:.2e} m, rotation {worst_r:.2e} rad, coupled coordinate {worst_q:.2e} rad");
}

#[test]
fn coupling_jacobian_matches_central_differences() {
    // G = dq_all/dq_free from the splines' analytic derivatives, against central differences
    // with h = 1e-6 (truncation error ~h² f''' ≈ 1e-12, rounding ~1e-10).
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).unwrap();
    let free: Vec<f64> = vec![1.2, 0.7, 0.3, 1.0, 0.2, 0.15, -0.4];
    let q = skeleton.complete(&free);
    let g = skeleton.coupling_jacobian(&q);
    let h = 1e-6;
    for column in 0..free.len() {
        let (mut plus, mut minus) = (free.clone(), free.clone());
        plus[column] += h;
        minus[column] -= h;
        let (qp, qm) = (skeleton.complete(&plus), skeleton.complete(&minus));
        for row in 0..q.len() {
            let fd = (qp[row] - qm[row]) / (2.0 * h);
            assert!((g[(row, column)] - fd).abs() < 1e-8, "G[{row},{column}] = {} vs {fd}", g[(row, column)]);
        }
    }
}

#[test]
fn body_jacobians_match_central_differences() {
    // Each body's twist per free coordinate against central differences of the poses
    // (h = 1e-6 rad: truncation ~h²·|x'''| ≈ 1e-12 m, rounding ~1e-16/h = 1e-10).
    let model = embedded::default_model();
    let skeleton = Skeleton::new(&model).unwrap();
    let free: Vec<f64> = vec![1.2, 0.7, 0.3, 1.0, 0.2, 0.15, -0.4];
    let mut state = skeleton.new_state();
    skeleton.update(&free, &mut state);
    let h = 1e-6;
    let mut worst = 0.0f64;
    for j in 0..free.len() {
        let (mut plus, mut minus) = (free.clone(), free.clone());
        plus[j] += h;
        minus[j] -= h;
        let (pp, pm) = (skeleton.body_poses(&skeleton.complete(&plus)), skeleton.body_poses(&skeleton.complete(&minus)));
        for b in 0..skeleton.body_names().len() {
            let twist = state.twist(b, j);
            let v_fd = (pp[b].translation.vector - pm[b].translation.vector) / (2.0 * h);
            let dr = (pp[b].rotation.to_rotation_matrix().matrix() - pm[b].rotation.to_rotation_matrix().matrix()) / (2.0 * h);
            // dR/dq = [ω]× R, so [ω]× = dR/dq · Rᵀ.
            let w = dr * state.poses[b].rotation.to_rotation_matrix().matrix().transpose();
            let w_fd = Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]);
            let error = (twist.linear - v_fd).norm().max((twist.angular - w_fd).norm());
            worst = worst.max(error);
            assert!(error < 1e-7, "body {} coordinate {j}: {error:e}", skeleton.body_names()[b]);
        }
    }
    println!("worst Jacobian error against central differences: {worst:.2e}");
}
