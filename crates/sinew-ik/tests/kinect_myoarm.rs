//! The Azure Kinect's joints on MyoArm (`KinectArmMarkers::myoarm`): frames made from MyoArm's
//! own kinematics at 40 seeded random poses (positions only, no noise, each solved from a cold
//! start) give the coordinates back.
//!
//! Figures (2026-12-24): the Kinect alone, the digits at their reference, the shoulder and the
//! elbow within 0.25° RMS, but pro_sup 4.0° and deviation 2.5°: HANDTIP and THUMB sit on the
//! digits, which the fit is free to bend, so the forearm's rotation and the wrist are not
//! determined by the Kinect's seven arm joints alone. With a Leap hand beside it every one of the
//! 27 free coordinates comes back exactly (below 0.001°).

mod common;

use common::Random;
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use sinew_ik::{IkSolver, KinectArmMarkers};
use sinew_input::SkeletonFrame;
use sinew_model::Skeleton;

/// The RMS error (degrees) per free coordinate over 40 poses drawn from `seed`: the first `drawn`
/// free coordinates at random within the middle 80% of their ranges (the rest at their
/// defaults), shoulder_elv at least 20° (away from the shoulder's gimbal, where elv_angle is
/// unobservable), each solved from a cold start from the Kinect's joints (positions only) and,
/// `with_hand`, the Leap's points too, the person 2 m in front of the camera, turned about the
/// vertical.
fn recovery(seed: u64, drawn: usize, with_hand: bool) -> Vec<(String, f64)> {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml");
    let mjcf = sinew_mjcf::import_file(file).expect("MyoArm imports");
    let model = &mjcf.model;
    let site = |name: &str| mjcf.sites.iter().find(|s| s.name == name).map(|s| (s.body, Vector3::from(s.position)));
    let markers = KinectArmMarkers::myoarm(model, site).expect("MyoArm has the bodies and marker sites");
    let hand = sinew_ik::LeapHandMarkers::myoarm(model).expect("MyoArm has the hand's bodies");
    let skeleton = Skeleton::new(model).unwrap();
    let free = skeleton.free_coordinates().to_vec();
    let mut state = skeleton.new_state();
    let mut random = Random(seed);
    let camera = Isometry3::from_parts(Translation3::new(0.1, -0.3, 2.0), UnitQuaternion::from_euler_angles(-1.5, 0.2, 0.3));
    let mut squared = vec![0.0; free.len()];
    let poses = 40;
    for _ in 0..poses {
        let mut q: Vec<f64> = free.iter().map(|&i| model.coordinates[i].default_value).collect();
        for k in 0..drawn.min(free.len()) {
            let [low, high] = model.coordinates[free[k]].range;
            let margin = 0.1 * (high - low);
            q[k] = low + margin + (high - low - 2.0 * margin) * random.uniform();
        }
        q[1] = q[1].max(20f64.to_radians());
        skeleton.update(&q, &mut state);
        let mut joints = [None; 32];
        for m in markers.trunk.iter().chain(&markers.arm) {
            let p = m.body.map_or(Point3::from(m.location), |b| state.poses[b] * Point3::from(m.location));
            joints[m.joint] = Some((camera * p).coords);
        }
        let frame = SkeletonFrame { time: 0.0, frame_id: 0, joints, orientations: [None; 32] };
        let solution = if with_hand {
            let leap = hand.hand_at(&state.poses, |p| Some(sinew_input::Landmark { position: (camera * p).coords, confidence: None }));
            let mut solver = IkSolver::new(model, markers.clone()).unwrap().with_hand_markers(hand.clone());
            solver.solve_with_hand(&frame, Some(&leap)).expect("the frame solves")
        } else {
            IkSolver::new(model, markers.clone()).unwrap().solve(&frame).expect("the frame solves")
        };
        for (s, (x, t)) in squared.iter_mut().zip(solution.free.iter().zip(&q)) {
            *s += (x - t).powi(2);
        }
    }
    free.iter().zip(&squared).map(|(&i, s)| (model.coordinates[i].name.clone(), (s / poses as f64).sqrt().to_degrees())).collect()
}

#[test]
fn myoarms_arm_comes_back_from_kinect_joints() {
    let arm = 7;
    for (k, (name, rms)) in recovery(11, arm, false).iter().take(arm).enumerate() {
        println!("{name:18} {rms:.3}° RMS");
        // The shoulder and the elbow within 1° (issue 19's bar for the arm); the forearm and
        // the wrist are not determined without the hand (module documentation).
        if k < 4 {
            assert!(*rms < 1.0, "{name}: {rms:.3}° RMS");
        }
    }
}

/// With a Leap hand beside the Kinect (`IkSolver::solve_with_hand`), the digits come too: every
/// free coordinate of MyoArm, the fingers at random poses as well.
#[test]
fn with_a_leap_hand_every_coordinate_comes_back() {
    for (name, rms) in recovery(12, usize::MAX, true) {
        println!("{name:18} {rms:.4}° RMS");
        // The points are the model's own: the fit ends at the pose.
        assert!(rms < 0.01, "{name}: {rms:.4}° RMS");
    }
}
