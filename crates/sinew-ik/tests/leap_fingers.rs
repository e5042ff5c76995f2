//! A Leap recording of a hand opening and closing moves MyoArm's fingers: Leap frames made from
//! MyoArm's own kinematics at known poses (`common/open_close.rs`: 4 s at 60 Hz, the fist
//! closing and opening twice while the forearm and wrist turn), written in the Leap JSON-lines
//! format, read back by `sinew_input::LeapRecording`, solved frame by frame by
//! `IkSolver::solve_hand` from the previous frame (the first from the body placed where it is,
//! as a session starts), and compared with the poses that made them.
//!
//! Noise: none (the points come back to their poses), then 1 mm 3-D RMS on every point
//! (Weichert et al. 2013, Sensors 13: 6380, measured the Leap's dynamic accuracy at 1.2 mm;
//! Guna et al. 2014 found its static jitter below 0.5 mm near the device), isotropic Gaussian,
//! independent between points and frames.

mod common;

use common::open_close::{myoarm, recording};
use sinew_ik::{IkSolver, LeapHandMarkers};
use sinew_input::{LeapOptions, LeapRecording};
use sinew_model::Skeleton;
use std::time::Instant;

/// Solves the recording; per digit coordinate the RMS error (rad) over the frames, and the
/// slowest frame's solve time (s).
fn solve(noise: f64, seed: u64) -> (Vec<(String, f64)>, f64) {
    let model = myoarm();
    let (text, poses, model_from_leap) = recording(noise, seed);
    let recorded = LeapRecording::parse(&text, "open_close.leap.jsonl", &LeapOptions::default()).expect("the recording parses");
    assert_eq!(recorded.frames.len(), poses.len());
    let hand = LeapHandMarkers::myoarm(model).unwrap();
    let mut solver = IkSolver::for_hand(model, hand.clone()).unwrap();
    // The session starts with the arm where it is and the hand open.
    solver.place_body(model_from_leap.inverse(), &poses[0]);
    let skeleton = Skeleton::new(model).unwrap();
    let free = skeleton.free_coordinates();
    let mut squared = vec![0.0; hand.hand_only.len()];
    let mut times = Vec::new();
    for (frame, truth) in recorded.frames.iter().zip(&poses) {
        let right = frame.hands.iter().find(|h| h.side == sinew_input::Side::Right).expect("a right hand");
        let start = Instant::now();
        let solution = solver.solve_hand(right).expect("the frame solves");
        times.push((start.elapsed().as_secs_f64(), solution.iterations));
        for (s, &k) in squared.iter_mut().zip(&hand.hand_only) {
            *s += (solution.free[k] - truth[k]).powi(2);
        }
    }
    let errors = hand.hand_only.iter().zip(&squared).map(|(&k, s)| (model.coordinates[free[k]].name.clone(), (s / poses.len() as f64).sqrt())).collect();
    times.sort_by(|a, b| a.0.total_cmp(&b.0));
    println!(
        "solve times: median {:.3} ms, 90% {:.3} ms, slowest {:.3} ms ({} iterations)",
        times[times.len() / 2].0 * 1e3,
        times[times.len() * 9 / 10].0 * 1e3,
        times[times.len() - 1].0 * 1e3,
        times[times.len() - 1].1
    );
    (errors, times[times.len() - 1].0)
}

fn report(label: &str, errors: &[(String, f64)], slowest: f64) {
    let all = (errors.iter().map(|(_, e)| e * e).sum::<f64>() / errors.len() as f64).sqrt();
    println!("{label}: RMS over the hand's {} coordinates {:.4}°, slowest frame {:.3} ms", errors.len(), all.to_degrees(), slowest * 1e3);
    for (name, e) in errors {
        println!("  {name:18} {:.4}°", e.to_degrees());
    }
}

#[test]
fn noise_free_frames_give_the_poses_back() {
    let (errors, slowest) = solve(0.0, 1);
    report("noise-free", &errors, slowest);
    // The points are the model's own: the fit ends at the pose, to the solver's convergence
    // tolerance (0.01° is far below any use and above LM's stopping step).
    for (name, e) in &errors {
        assert!(e.to_degrees() < 0.01, "{name}: {:.5}° RMS", e.to_degrees());
    }
}

#[test]
fn fingers_follow_within_five_degrees_with_the_leaps_noise() {
    let (errors, slowest) = solve(0.001, 7);
    report("1 mm noise", &errors, slowest);
    // Issue 19's bar: the finger coordinates within 5° RMS.
    let model = myoarm();
    let hand = LeapHandMarkers::myoarm(model).unwrap();
    let fingers = &errors[hand.hand_only.len() - hand.fingers.len()..];
    let all = (fingers.iter().map(|(_, e)| e * e).sum::<f64>() / fingers.len() as f64).sqrt();
    assert!(all.to_degrees() < 5.0, "the digits' coordinates {:.2}° RMS", all.to_degrees());
    for (name, e) in fingers {
        assert!(e.to_degrees() < 5.0, "{name}: {:.2}° RMS", e.to_degrees());
    }
}
