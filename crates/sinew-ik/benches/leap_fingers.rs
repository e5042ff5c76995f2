//! One Leap frame on MyoArm's moving hand (`IkSolver::solve_hand`: the forearm's rotation, the
//! wrist and the 20 digit coordinates from the 24 distinct Leap points and the wrist), warm-started
//! from the previous frame as in tracking: two poses 1/60 s apart while the hand closes, the
//! points offset by a fixed 0.5-1 mm. `cargo bench -p sinew-ik --bench leap_fingers`

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use sinew_ik::{IkSolver, LeapHandMarkers};
use sinew_input::{Landmark, LeapHand};
use sinew_model::Skeleton;
use std::hint::black_box;

fn frame(c: &mut Criterion) {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/../sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml");
    let model = sinew_mjcf::import_file(file).expect("MyoArm imports").model;
    let skeleton = Skeleton::new(&model).unwrap();
    let hand = LeapHandMarkers::myoarm(&model).unwrap();
    let free = skeleton.free_coordinates();
    let mut state = skeleton.new_state();
    let leap = Isometry3::from_parts(Translation3::new(0.1, -0.2, 0.3), UnitQuaternion::from_euler_angles(0.1, 0.4, -0.2));
    // Two poses 1/60 s apart: the digits a third of the way closed, moving by 1.5% of their
    // ranges; the wrist turning by 0.3°.
    let poses: Vec<Vec<f64>> = [0.33, 0.345]
        .iter()
        .map(|&closing| {
            let mut q: Vec<f64> = free.iter().map(|&i| model.coordinates[i].default_value).collect();
            for &k in &hand.hand_only {
                let [low, high] = model.coordinates[free[k]].range;
                q[k] = low + (high - low) * if hand.fingers.contains(&k) { closing } else { 0.5 + 0.1 * closing };
            }
            q
        })
        .collect();
    let hands: Vec<LeapHand> = poses
        .iter()
        .map(|q| {
            skeleton.update(q, &mut state);
            hand.hand_at(&state.poses, |p| Some(Landmark { position: (leap * p).coords + Vector3::new(0.0005, -0.001, 0.0007), confidence: Some(0.9) }))
        })
        .collect();
    let mut solver = IkSolver::for_hand(&model, hand.clone()).unwrap();
    solver.place_body(leap, &poses[0]);
    solver.solve_hand(&hands[0]).unwrap();
    let mut k = 0;
    c.bench_function("ik Leap hand alone on MyoArm, fingers and thumb (warm start)", |b| {
        b.iter(|| {
            k += 1;
            black_box(solver.solve_hand(&hands[k % 2]).unwrap())
        })
    });
}

criterion_group!(benches, frame);
criterion_main!(benches);
