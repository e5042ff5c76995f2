//! A Leap hand beside the Kinect recovers the forearm's rotation and the wrist: frames
//! synthesised from MoBL-ARMS's own kinematics at random poses within the coordinates' ranges
//! (the Kinect's joints where `KinectArmMarkers` puts them, the Leap's points where
//! `LeapHandMarkers` does), in the Kinect's camera frame (a person 2 m away facing it, tilted
//! by up to 10°), solved from the default pose each time (a cold start, as
//! `recovers_poses.rs` does).
//!
//! Noise: the Kinect's joints 10 mm 3-D RMS (as `recovers_poses.rs`), the Leap's points 2.5 mm
//! 3-D RMS (the middle of the 2-3 mm the brief names; Leap's own accuracy at the hand is of
//! that order at 20-40 cm from the device, and a Leap-to-camera calibration adds its error on
//! top: the figures below are for a perfect calibration). Isotropic Gaussian, independent
//! between points and frames. The Leap's finger points beyond the knuckles and its thumb are
//! filled with a random curl of the fingers, which the fit must ignore.

mod common;

use common::{camera_from_thorax, Random};
use nalgebra::{Isometry3, Point3, UnitQuaternion, Vector3};
use sinew_ik::{IkError, IkSolver, KinectArmMarkers, LeapHandMarkers, LeapPoint};
use sinew_input::{Landmark, LeapHand, Side, SkeletonFrame};
use sinew_model::{embedded, KinematicState, Model, Skeleton};

struct Scene {
    model: Model,
    skeleton: Skeleton,
    kinect: KinectArmMarkers,
    hand: LeapHandMarkers,
    ranges: Vec<[f64; 2]>,
    names: Vec<String>,
    defaults: Vec<f64>,
}

impl Scene {
    fn new() -> Scene {
        let model = embedded::default_model();
        let skeleton = Skeleton::new(&model).unwrap();
        let kinect = KinectArmMarkers::mobl_arms(&model).unwrap();
        let hand = LeapHandMarkers::mobl_arms(&model).unwrap();
        let free = skeleton.free_coordinates().to_vec();
        let ranges = free.iter().map(|&i| model.coordinates[i].range).collect();
        let names = free.iter().map(|&i| model.coordinates[i].name.clone()).collect();
        let defaults = free.iter().map(|&i| model.coordinates[i].default_value).collect();
        Scene { model, skeleton, kinect, hand, ranges, names, defaults }
    }

    fn solver(&self) -> IkSolver {
        let mut solver = IkSolver::new(&self.model, self.kinect.clone()).unwrap().with_hand_markers(self.hand.clone());
        solver.restart_residual = 0.02; // twice the Kinect's noise, as recovers_poses.rs
        solver
    }

    /// The Kinect's joints (positions only) at the pose in `state`, with `noise` (m RMS).
    fn kinect_frame(&self, state: &KinematicState, camera: &Isometry3<f64>, noise: f64, random: &mut Random) -> SkeletonFrame {
        let mut joints = [None; 32];
        for m in self.kinect.trunk.iter().chain(&self.kinect.arm) {
            let p = m.body.map_or(Point3::from(m.location), |b| state.poses[b] * Point3::from(m.location));
            joints[m.joint] = Some((camera * p).coords + random.vector(noise));
        }
        SkeletonFrame { time: 0.0, frame_id: 0, joints, orientations: [None; 32] }
    }

    /// The Leap's right hand at the pose in `state` (camera frame), the mapped points with
    /// `noise` (m RMS); the fingers beyond the knuckles and the thumb curled at random (not on
    /// the model: the fit must leave them out).
    fn leap_hand(&self, state: &KinematicState, camera: &Isometry3<f64>, noise: f64, random: &mut Random) -> LeapHand {
        let mut hand = LeapHand { id: 1, side: Side::Right, palm: None, wrist: None, joints: [None; 25] };
        let hand_body = self.model.body_index("hand").unwrap();
        for j in 0..25 {
            // A curl: 2-6 cm from the hand's origin towards the palm, at random.
            let curl = Vector3::new(0.02 * random.normal(), -0.06 - 0.04 * random.uniform(), -0.03 * random.uniform());
            let p = camera * (state.poses[hand_body] * Point3::from(curl));
            hand.joints[j] = Some(Landmark { position: p.coords, confidence: Some(0.9) });
        }
        let fitted = self.hand.hand_at(&state.poses, |p| Some(Landmark { position: (camera * p).coords + random.vector(noise), confidence: Some(0.9) }));
        for (joint, point) in hand.joints.iter_mut().zip(fitted.joints) {
            if point.is_some() {
                *joint = point;
            }
        }
        hand.wrist = fitted.wrist;
        hand
    }
}

/// What the solver is given.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Setup {
    /// The Kinect's joint orientations (5° RMS noise) besides its positions.
    orientations: bool,
    /// The Leap hand.
    leap: bool,
}

const SETUPS: [Setup; 4] = [
    Setup { orientations: false, leap: false },
    Setup { orientations: false, leap: true },
    Setup { orientations: true, leap: false },
    Setup { orientations: true, leap: true },
];

/// One setup's recovery errors (deg).
#[derive(Clone, Debug, Default)]
struct Recovery {
    /// RMS per coordinate over all poses.
    rms: Vec<f64>,
    /// RMS per coordinate over the regular poses: shoulder_elv within [10°, 170°] (away from
    /// the shoulder's gimbal, where elv_angle and shoulder_rot turn about one axis) and the
    /// elbow bent at least 20° (a straight elbow lines shoulder_rot up with pro_sup: the hand's
    /// orientation fixes their sum, and only the elbow's and wrist's Kinect joints split it).
    rms_regular: Vec<f64>,
    /// RMS angle of the hand's orientation in the thorax frame, all poses.
    hand: f64,
    /// RMS angle of the humerus's orientation in the thorax frame, all poses (the measure at
    /// the gimbal, where elv_angle and shoulder_rot alone mean little).
    humerus: f64,
    /// How many poses were regular.
    regular: usize,
}

/// Recovery over `poses` random cold-started poses, every setup on the same frames (noise
/// draws included).
fn recover(poses: usize, seed: u64) -> Vec<Recovery> {
    let scene = Scene::new();
    let hand_body = scene.model.body_index("hand").unwrap();
    let humerus = scene.model.body_index("humerus").unwrap();
    let mut random = Random(seed);
    let (mut state, mut solved) = (scene.skeleton.new_state(), scene.skeleton.new_state());
    let mut solvers: Vec<IkSolver> = SETUPS.iter().map(|_| scene.solver()).collect();
    let n = scene.names.len();
    let mut sums = vec![(vec![0.0; n], vec![0.0; n], 0.0, 0.0); SETUPS.len()];
    let mut regular = 0;
    for _ in 0..poses {
        let truth: Vec<f64> = scene.ranges.iter().map(|r| r[0] + (r[1] - r[0]) * random.uniform()).collect();
        scene.skeleton.update(&truth, &mut state);
        let camera = camera_from_thorax(&mut random, 10f64.to_radians());
        let mut frame = scene.kinect_frame(&state, &camera, 0.010, &mut random);
        let hand = scene.leap_hand(&state, &camera, 0.0025, &mut random);
        let mut orientations = [None; 32];
        for m in &scene.kinect.orientations {
            let body = m.body.map_or(UnitQuaternion::identity(), |b| state.poses[b].rotation);
            let turn = UnitQuaternion::from_scaled_axis(random.vector(5f64.to_radians()));
            orientations[m.joint] = Some(turn * camera.rotation * body * m.body_from_joint);
        }
        let is_regular = (10.0..=170.0).contains(&truth[1].to_degrees()) && truth[3].to_degrees() >= 20.0;
        regular += usize::from(is_regular);
        for (k, setup) in SETUPS.iter().enumerate() {
            frame.orientations = if setup.orientations { orientations } else { [None; 32] };
            solvers[k].reset(&scene.defaults);
            let s = solvers[k].solve_with_hand(&frame, setup.leap.then_some(&hand)).unwrap();
            assert_eq!(s.hand_points_used, if setup.leap { 9 } else { 0 });
            for (j, &t) in truth.iter().enumerate().take(n) {
                let e = (s.free[j] - t).to_degrees().powi(2);
                sums[k].0[j] += e;
                if is_regular {
                    sums[k].1[j] += e;
                }
            }
            scene.skeleton.update(&s.free, &mut solved);
            sums[k].2 += solved.poses[hand_body].rotation.angle_to(&state.poses[hand_body].rotation).to_degrees().powi(2);
            sums[k].3 += solved.poses[humerus].rotation.angle_to(&state.poses[humerus].rotation).to_degrees().powi(2);
        }
    }
    sums.into_iter()
        .map(|(all, reg, hand, hum)| Recovery {
            rms: all.iter().map(|x| (x / poses as f64).sqrt()).collect(),
            rms_regular: reg.iter().map(|x| (x / regular as f64).sqrt()).collect(),
            hand: (hand / poses as f64).sqrt(),
            humerus: (hum / poses as f64).sqrt(),
            regular,
        })
        .collect()
}

/// 300 random poses, seed 2026 (deterministic); every figure printed (the README quotes
/// them). The brief's criterion, 3° RMS, for the forearm's and the wrist's coordinates
/// (elbow_flexion, pro_sup, deviation, flexion) over the regular poses with the Leap and the
/// Kinect's positions and orientations; and the Leap must make deviation and flexion at least
/// twice as good as the Kinect alone (positions), whose joints barely see the wrist, over all
/// poses. pro_sup is measured from the humerus, so where the elbow is nearly straight it
/// shares shoulder_rot's error however well the hand is seen (the hand's own orientation is
/// asserted instead: within 3° over all poses with the Leap).
#[test]
fn a_leap_hand_recovers_the_forearm_and_wrist_to_three_degrees() {
    let r = recover(300, 2026);
    let names = Scene::new().names;
    println!("RMS error (deg), 300 poses; regular poses ({} of them) in brackets", r[0].regular);
    println!("{:>14}  {:>18}  {:>18}  {:>18}  {:>18}", "", "Kinect pos.", "Kinect pos. + Leap", "Kinect pos.+or.", "Kinect pos.+or. + Leap");
    for (j, name) in names.iter().enumerate() {
        let cells: Vec<String> = r.iter().map(|x| format!("{:7.2} ({:7.2})", x.rms[j], x.rms_regular[j])).collect();
        println!("{name:>14}  {}", cells.join("  "));
    }
    let hands: Vec<String> = r.iter().map(|x| format!("{:18.2}", x.hand)).collect();
    println!("{:>14}  {}", "hand orient.", hands.join("  "));
    let humeri: Vec<String> = r.iter().map(|x| format!("{:18.2}", x.humerus)).collect();
    println!("{:>14}  {}", "humerus orient.", humeri.join("  "));
    let (alone, leap, best) = (&r[0], &r[1], &r[3]);
    for name in ["elbow_flexion", "pro_sup", "deviation", "flexion"] {
        let j = names.iter().position(|n| n == name).unwrap();
        assert!(best.rms_regular[j] < 3.0, "{name}: {} deg RMS over regular poses", best.rms_regular[j]);
        if name == "deviation" || name == "flexion" {
            assert!(leap.rms[j] < 3.0, "{name}: {} deg RMS with the Leap", leap.rms[j]);
            assert!(leap.rms[j] < alone.rms[j] / 2.0, "{name}: {} deg with the Leap, {} alone", leap.rms[j], alone.rms[j]);
        }
    }
    assert!(leap.hand < 3.0 && best.hand < 3.0, "hand orientation {} / {} deg", leap.hand, best.hand);
}

/// A hand alone after a body frame: the wrist follows the hand, the shoulder and elbow stay.
/// 100 poses, each first solved from its Kinect frame and Leap hand, then the forearm's
/// rotation and the wrist moved to new random values (within their ranges) and solved from a
/// new Leap hand alone. Noise as above. Measured RMS (seed 7): pro_sup 1.99°, deviation 1.52°,
/// flexion 1.07°: the 9 points' 2.5 mm over lever arms of 1.5-2.5 cm across the hand (about
/// the forearm's axis) and 3-6 cm along it (the wrist's axes). Tolerance 2.5° (the worst
/// measured plus 25%), and the held coordinates exactly unchanged.
#[test]
fn a_hand_alone_refits_the_wrist_and_holds_the_arm() {
    let scene = Scene::new();
    let mut random = Random(7);
    let mut state = scene.skeleton.new_state();
    let mut solver = scene.solver();
    let hand_only = scene.hand.hand_only.clone();
    let mut squared = [0.0; 3];
    for _ in 0..100 {
        let mut truth: Vec<f64> = scene.ranges.iter().map(|r| r[0] + (r[1] - r[0]) * random.uniform()).collect();
        scene.skeleton.update(&truth, &mut state);
        let camera = camera_from_thorax(&mut random, 10f64.to_radians());
        let frame = scene.kinect_frame(&state, &camera, 0.010, &mut random);
        let hand = scene.leap_hand(&state, &camera, 0.0025, &mut random);
        let body = solver.solve_with_hand(&frame, Some(&hand)).unwrap();
        for &j in &hand_only {
            truth[j] = scene.ranges[j][0] + (scene.ranges[j][1] - scene.ranges[j][0]) * random.uniform();
        }
        // The new hand with the arm where the body frame's solution put it (shoulder, elbow and
        // thorax as held), so only the hand's coordinates differ from what the solver holds.
        let mut arm = body.free.clone();
        for &j in &hand_only {
            arm[j] = truth[j];
        }
        scene.skeleton.update(&arm, &mut state);
        let hand = scene.leap_hand(&state, &body.camera_from_thorax, 0.0025, &mut random);
        let alone = solver.solve_hand(&hand).unwrap();
        assert_eq!((alone.joints_used, alone.hand_points_used), (0, 9));
        for (j, &t) in truth.iter().enumerate() {
            if hand_only.contains(&j) {
                let k = hand_only.iter().position(|&h| h == j).unwrap();
                squared[k] += (alone.free[j] - t).to_degrees().powi(2);
            } else {
                assert_eq!(alone.free[j], body.free[j], "{} moved", scene.names[j]);
            }
        }
    }
    for (k, &j) in hand_only.iter().enumerate() {
        let rms = (squared[k] / 100.0).sqrt();
        println!("hand alone: {} RMS {rms:.2} deg", scene.names[j]);
        assert!(rms < 2.5, "{}: {rms} deg", scene.names[j]);
    }
}

/// Bad hand points are left out, never zeroed: NaN and low-confidence points give the same
/// solution as the hand without them; a hand with no usable point, a left hand, and a hand
/// before any body frame are refused with their reasons; nothing panics.
#[test]
fn bad_hand_points_are_left_out() {
    let scene = Scene::new();
    let mut random = Random(11);
    let mut state = scene.skeleton.new_state();
    let truth = [1.2, 0.8, 0.2, 1.0, 0.3, 0.05, -0.2];
    scene.skeleton.update(&truth, &mut state);
    let camera = camera_from_thorax(&mut random, 0.1);
    let frame = scene.kinect_frame(&state, &camera, 0.0, &mut random);
    let hand = scene.leap_hand(&state, &camera, 0.0, &mut random);

    let mut fresh = scene.solver();
    assert_eq!(fresh.solve_hand(&hand), Err(IkError::NoBodyPose));

    let index_knuckle = scene.hand.points.iter().find_map(|m| match m.point {
        LeapPoint::Joint(j) if sinew_input::LEAP_JOINTS[j] == "INDEX_PROXIMAL" => Some(j),
        _ => None,
    });
    let index_knuckle = index_knuckle.unwrap();
    let mut without = hand.clone();
    without.joints[index_knuckle] = None;
    let mut nan = hand.clone();
    nan.joints[index_knuckle] = Some(Landmark { position: Vector3::new(f64::NAN, 0.0, 1.0), confidence: Some(0.9) });
    let mut doubtful = hand.clone();
    doubtful.joints[index_knuckle] = Some(Landmark { position: Vector3::new(5.0, 5.0, 5.0), confidence: Some(0.1) });
    let solve = |h: &LeapHand| {
        let mut s = scene.solver();
        s.reset(&scene.defaults);
        s.solve_with_hand(&frame, Some(h)).unwrap()
    };
    let reference = solve(&without);
    assert_eq!(reference.hand_points_used, 8);
    for bad in [&nan, &doubtful] {
        let s = solve(bad);
        assert_eq!(s.hand_points_used, 8);
        assert_eq!(s.free, reference.free);
    }
    // Exact frames: the pose comes back (a check that the mapping and the synthesis agree).
    let exact = solve(&hand);
    for (a, b) in exact.free.iter().zip(&truth) {
        assert!((a - b).abs() < 1e-6, "{:?} vs {truth:?}", exact.free);
    }

    let mut solver = scene.solver();
    solver.solve_with_hand(&frame, Some(&hand)).unwrap();
    let mut empty = hand.clone();
    empty.wrist = None;
    for j in empty.joints.iter_mut() {
        *j = Some(Landmark { position: Vector3::repeat(f64::NAN), confidence: None });
    }
    assert_eq!(solver.solve_hand(&empty), Err(IkError::TooFewHandPoints { found: 0 }));
    // With no usable hand point the body frame is solved from the Kinect alone.
    assert_eq!(solver.solve_with_hand(&frame, Some(&empty)).unwrap().hand_points_used, 0);
    let left = LeapHand { side: Side::Left, ..hand.clone() };
    assert_eq!(solver.solve_hand(&left), Err(IkError::WrongHand { found: Side::Left, wanted: Side::Right }));
    assert!(solver.solve_hand(&hand).is_ok());
}
