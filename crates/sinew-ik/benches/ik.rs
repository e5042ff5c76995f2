//! One 30 Hz frame of IK (thorax fit + coordinate fit + both together), warm-started from the
//! previous frame's solution as in tracking, from joint positions with and without the joint
//! orientations, and with a Leap hand's 9 points besides; and a Leap hand alone between body
//! frames (the wrist refitted, the arm held). `cargo bench -p sinew-ik --bench ik`

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use sinew_ik::{IkSolver, KinectArmMarkers, LeapHandMarkers};
use sinew_input::{Landmark, LeapHand, SkeletonFrame};
use sinew_model::{embedded, Skeleton};
use std::hint::black_box;

fn frame(c: &mut Criterion) {
    let model = embedded::default_model();
    let markers = KinectArmMarkers::mobl_arms(&model).unwrap();
    let skeleton = Skeleton::new(&model).unwrap();
    let mut state = skeleton.new_state();
    let camera = Isometry3::from_parts(Translation3::new(0.0, -0.2, 2.0), UnitQuaternion::from_euler_angles(0.1, 3.0, 0.05));
    // Two poses 1/30 s apart on a reaching motion.
    let poses = [[1.2, 0.8, 0.2, 1.0, 0.3, 0.05, -0.2], [1.21, 0.82, 0.21, 1.04, 0.31, 0.05, -0.19]];
    let frames: Vec<SkeletonFrame> = poses
        .iter()
        .map(|q| {
            skeleton.update(q, &mut state);
            let mut joints = [None; 32];
            for m in markers.trunk.iter().chain(&markers.arm) {
                let g = m.body.map_or(Point3::from(m.location), |b| state.poses[b] * Point3::from(m.location));
                joints[m.joint] = Some((camera * g).coords + Vector3::new(0.003, -0.002, 0.004));
            }
            // Orientations as the markers define them, each turned by a fixed 3°.
            let mut orientations = [None; 32];
            let turn = UnitQuaternion::from_scaled_axis(Vector3::new(0.03, -0.03, 0.02));
            for m in &markers.orientations {
                let body = m.body.map_or(UnitQuaternion::identity(), |b| state.poses[b].rotation);
                orientations[m.joint] = Some(turn * camera.rotation * body * m.body_from_joint);
            }
            SkeletonFrame { time: 0.0, frame_id: 0, joints, orientations }
        })
        .collect();
    // The Leap's points at the same poses, offset by a fixed 1-2 mm.
    let hand_markers = LeapHandMarkers::mobl_arms(&model).unwrap();
    let hands: Vec<LeapHand> = poses
        .iter()
        .map(|q| {
            skeleton.update(q, &mut state);
            hand_markers
                .hand_at(&state.poses, |p| Some(Landmark { position: (camera * p).coords + Vector3::new(0.001, 0.0015, -0.001), confidence: Some(0.9) }))
        })
        .collect();
    let positions_only: Vec<SkeletonFrame> = frames.iter().map(|f| SkeletonFrame { orientations: [None; 32], ..f.clone() }).collect();
    for (name, frames) in [("ik frame (warm start, positions)", &positions_only), ("ik frame (warm start, positions + orientations)", &frames)] {
        let mut solver = IkSolver::new(&model, markers.clone()).unwrap();
        solver.solve(&frames[0]).unwrap();
        let mut k = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                black_box(solver.solve(&frames[k % 2]).unwrap())
            })
        });
    }
    for (name, frames) in
        [("ik frame (warm start, positions + Leap hand)", &positions_only), ("ik frame (warm start, positions + orientations + Leap hand)", &frames)]
    {
        let mut solver = IkSolver::new(&model, markers.clone()).unwrap().with_hand_markers(hand_markers.clone());
        solver.solve_with_hand(&frames[0], Some(&hands[0])).unwrap();
        let mut k = 0;
        c.bench_function(name, |b| {
            b.iter(|| {
                k += 1;
                black_box(solver.solve_with_hand(&frames[k % 2], Some(&hands[k % 2])).unwrap())
            })
        });
    }
    let mut solver = IkSolver::new(&model, markers.clone()).unwrap().with_hand_markers(hand_markers.clone());
    solver.solve_with_hand(&frames[0], Some(&hands[0])).unwrap();
    let mut k = 0;
    c.bench_function("ik Leap hand alone (warm start)", |b| {
        b.iter(|| {
            k += 1;
            black_box(solver.solve_hand(&hands[k % 2]).unwrap())
        })
    });
}

criterion_group!(benches, frame);
criterion_main!(benches);
