//! The lane passes with `Sines::Polynomial` (sines and cosines by polynomial on all lanes,
//! within 2.55 ulp of libm's: `sinew-model/tests/sines.rs`) against the single-person
//! functions (libm), at the seeded random people of `common`: the bounds below follow from
//! that 2.55 ulp.
//!
//! - Poses, absolute (m, and unitless quaternion components): each joint axis's quaternion
//!   `(cos θ/2, a sin θ/2)` is off by at most `2.55·2⁻⁵³·√2 ≈ 4e-16` (2-norm); a product of
//!   unit quaternions is off by at most the sum of its factors' errors, and MoBL-ARMS's hand
//!   has 20 axes above it: `8e-15`, ×2 for a rotation's matrix entries, times at most 1 m of
//!   levers for the origins; the two runs also round differently (≈ 200 operations along the
//!   chain, ε each: 4e-14). Asserted: 1e-13.
//! - Twists, motions, `M`, `C`, `∂V/∂q`, relative to the largest magnitude of the same quantity
//!   in the lane: products of up to three such factors (rotated axes, levers, speeds), each
//!   good to ~6e-14: asserted 1e-12.
//! - `q̈`: perturbation theory for `M x = b` gives `‖Δx‖/‖x‖ ≤ κ (ε_M + ε_b + 2γ) / (1 − κ ε_M)`,
//!   with `κ` = `M`'s condition number (from its eigenvalues), `ε_M = ‖ΔM‖_F/‖M‖₂`,
//!   `ε_b = ‖Δb‖/‖b‖` the measured differences of `M` and `b = τ − C − ∂V/∂q`, and
//!   `γ = n(n+1)ε` each Cholesky solve's backward error. Asserted per lane.

#[path = "../../sinew-model/tests/common/mod.rs"]
mod common;

use common::{lane, models, random_people, uniform, LANES};
use nalgebra::{DMatrix, DVector};
use sinew_dynamics::RigidBodies;
use sinew_model::lanes::{Lanes, Sines};
use sinew_model::Skeleton;

fn largest(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, |m, v| m.max(v.abs()))
}

/// `max |a − b| / max |b|` (0 when both are all zero).
fn relative(a: &[f64], b: &[f64]) -> f64 {
    let scale = largest(b.iter().copied());
    let difference = largest(a.iter().zip(b).map(|(x, y)| x - y));
    if difference == 0.0 {
        0.0
    } else {
        difference / scale
    }
}

#[test]
fn polynomial_sines_agree_to_their_bound() {
    for (name, model) in models() {
        let skeleton = Skeleton::new(&model).unwrap();
        let bodies = RigidBodies::new(&model);
        let n = skeleton.free_coordinates().len();
        let mut lanes = bodies.lane_workspace::<LANES>(&skeleton);
        lanes.set_sines(Sines::Polynomial);
        let mut single = bodies.workspace(&skeleton);
        let mut seed = 61u64;
        let mut worst = [0.0f64; 4];
        let (mut worst_solve, mut worst_solve_share, mut worst_condition) = (0.0f64, 0.0f64, 0.0f64);
        for _ in 0..60 {
            let (q, v) = random_people(&model, &skeleton, &mut seed);
            let tau: Vec<Lanes<LANES>> = (0..n).map(|_| Lanes::from_fn(|_| 20.0 * uniform(&mut seed) - 10.0)).collect();
            let mut x = vec![Lanes::ZERO; n];
            assert_eq!(bodies.accelerations_lanes(&skeleton, &q, &v, &tau, &mut lanes, &mut x), [true; LANES]);
            let kinematics = lanes.kinematics();
            for l in 0..LANES {
                let (q_l, v_l, tau_l) = (lane(&q, l), lane(&v, l), lane(&tau, l));
                let mut x_single = vec![0.0; n];
                assert!(bodies.accelerations_into(&skeleton, &q_l, &v_l, &tau_l, &mut single, &mut x_single));
                let state = single.state();
                let mut pose_error = 0.0f64;
                let (mut twists, mut twists_single, mut motions, mut motions_single) = (vec![], vec![], vec![], vec![]);
                for b in 0..kinematics.body_count() {
                    let (pose, reference) = (kinematics.pose_of(b, l), state.poses[b]);
                    pose_error = pose_error
                        .max((pose.translation.vector - reference.translation.vector).amax())
                        .max((pose.rotation.coords - reference.rotation.coords).amax());
                    for j in 0..n {
                        let (t, r) = (kinematics.twist_of(b, j, l), state.twist(b, j));
                        twists.extend(t.angular.iter().chain(t.linear.iter()));
                        twists_single.extend(r.angular.iter().chain(r.linear.iter()));
                    }
                    let (m, r) = (kinematics.motion_of(b, l), single.motions()[b]);
                    for (a, b) in [
                        (m.angular_velocity, r.angular_velocity),
                        (m.angular_acceleration, r.angular_acceleration),
                        (m.velocity, r.velocity),
                        (m.acceleration, r.acceleration),
                    ] {
                        motions.extend(a.iter());
                        motions_single.extend(b.iter());
                    }
                }
                let mass = lanes.mass_matrix_of(l);
                let (bias, gravity) = (lanes.bias_forces_of(l), lanes.gravity_torque_of(l));
                let errors = [
                    relative(&twists, &twists_single),
                    relative(&motions, &motions_single),
                    relative(mass.as_slice(), single.mass_matrix().as_slice()),
                    relative(bias.as_slice(), single.bias_forces().as_slice()).max(relative(gravity.as_slice(), single.gravity_torque().as_slice())),
                ];
                assert!(pose_error < 1e-13, "{name}: poses differ by {pose_error:e}, lane {l}");
                for (what, error) in ["twists", "motions", "M", "C and ∂V/∂q"].iter().zip(errors) {
                    assert!(error < 1e-12, "{name}: {what} differ by {error:e} (relative), lane {l}");
                }
                worst = [worst[0].max(pose_error), worst[1].max(errors[0]), worst[2].max(errors[1]), worst[3].max(errors[2].max(errors[3]))];
                // q̈ against the bound from M's conditioning and the measured differences.
                let eigenvalues = single.mass_matrix().clone().symmetric_eigenvalues();
                let condition = eigenvalues.max() / eigenvalues.min();
                let reference_mass: &DMatrix<f64> = single.mass_matrix();
                let epsilon_mass = (&mass - reference_mass).norm() / eigenvalues.max();
                let tau_vector = DVector::from_column_slice(&tau_l);
                let rhs = &tau_vector - &bias - &gravity;
                let rhs_single = &tau_vector - single.bias_forces() - single.gravity_torque();
                let epsilon_rhs = (&rhs - &rhs_single).norm() / rhs_single.norm();
                let gamma = (n * (n + 1)) as f64 * f64::EPSILON;
                let bound = condition * (epsilon_mass + epsilon_rhs + 2.0 * gamma) / (1.0 - condition * epsilon_mass);
                let x_lane = DVector::from_vec(lane(&x, l));
                let x_reference = DVector::from_vec(x_single);
                let solve_error = (&x_lane - &x_reference).norm() / x_reference.norm();
                assert!(solve_error <= bound, "{name}: q̈ differs by {solve_error:e} (relative), bound {bound:e}, lane {l}");
                worst_solve = worst_solve.max(solve_error);
                worst_solve_share = worst_solve_share.max(solve_error / bound);
                worst_condition = worst_condition.max(condition);
            }
        }
        println!(
            "{name}: poses {:.1e} (absolute), twists {:.1e}, motions {:.1e}, M/C/∂V/∂q {:.1e} (relative); q̈ {:.1e} (relative, at most {:.2} of its bound; κ up to {:.1e})",
            worst[0], worst[1], worst[2], worst[3], worst_solve, worst_solve_share, worst_condition
        );
    }
}
