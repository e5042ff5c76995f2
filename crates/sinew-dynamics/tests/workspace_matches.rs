//! The allocation-free path (`RigidBodies::equations_of_motion`) against the separate
//! functions it replaces in the engine (`Skeleton::update`, `frame_jets`, `mass_matrix`,
//! `bias_forces`, `gravity_torque`, nalgebra's Cholesky), at poses and speeds across the
//! range of the embedded models (MoBL-ARMS, Arm26) and beyond it.
//!
//! `M` and `∂V/∂q` are the same sums in the same order (bit-identical); `C` comes from
//! first- and second-order vector recursions instead of products of 3×3 jets, and `q̈` from a
//! different Cholesky, so both agree to rounding: 1e-12 of the largest entry.

use nalgebra::DVector;
use sinew_dynamics::RigidBodies;
use sinew_model::{embedded, Skeleton};

/// A small deterministic generator (no dependency): uniform in [−1, 1).
fn uniform(seed: &mut u64) -> f64 {
    *seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
    (*seed >> 11) as f64 / (1u64 << 52) as f64 - 1.0
}

fn largest(v: &DVector<f64>) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

#[test]
fn fast_path_matches_the_separate_functions() {
    for name in embedded::NAMES {
        check(name);
    }
}

fn check(name: &str) {
    let model = embedded::model(name).unwrap();
    let skeleton = Skeleton::new(&model).unwrap();
    let n = skeleton.free_coordinates().len();
    let bodies = RigidBodies::new(&model);
    let mut state = skeleton.new_state();
    let mut workspace = bodies.workspace(&skeleton);
    let mut seed = 7u64;
    let mut worst = [0.0f64; 2];
    for _ in 0..200 {
        let q: Vec<f64> = (0..n).map(|_| 2.0 * uniform(&mut seed)).collect();
        let v: Vec<f64> = (0..n).map(|_| 5.0 * uniform(&mut seed)).collect();
        let tau: Vec<f64> = (0..n).map(|_| uniform(&mut seed)).collect();
        skeleton.update(&q, &mut state);
        let jets = skeleton.frame_jets(&q, &v);
        let (m, c, g) = (bodies.mass_matrix(&state), bodies.bias_forces(&state, &jets), bodies.gravity_torque(&state));
        let fast = bodies.equations_of_motion(&skeleton, &q, &v, &mut workspace);
        assert_eq!(fast.state().poses, state.poses);
        assert_eq!(state.poses, skeleton.body_poses(&state.q), "update's poses are body_poses'");
        assert_eq!(fast.state().jacobians, state.jacobians);
        assert_eq!(fast.mass_matrix(), &m);
        assert_eq!(fast.gravity_torque(), &g);
        let c_error = largest(&(fast.bias_forces() - &c)) / largest(&c);
        assert!(c_error < 1e-12, "C {} vs {c}", fast.bias_forces());
        let a = bodies.accelerations(&state, &jets, &DVector::from_column_slice(&tau)).unwrap();
        let mut out = vec![0.0; n];
        assert!(bodies.accelerations_into(&skeleton, &q, &v, &tau, &mut workspace, &mut out));
        let a_error = largest(&(DVector::from_column_slice(&out) - &a)) / largest(&a);
        assert!(a_error < 1e-12, "q̈ {out:?} vs {a}");
        worst = [worst[0].max(c_error), worst[1].max(a_error)];
    }
    println!("{name}: largest relative differences C {:.1e}, q̈ {:.1e}", worst[0], worst[1]);
}
