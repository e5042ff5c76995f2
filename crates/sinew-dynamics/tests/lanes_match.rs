//! `RigidBodies::equations_of_motion_lanes`, `mass_matrix_at_lanes`, `WorkspaceLanes::solve`
//! and `RigidBodies::accelerations_lanes` (8 people at once) against the single-person
//! `equations_of_motion`, `mass_matrix_at`, `Workspace::solve` and `accelerations_into` run
//! person by person (and `WorkspaceLanes::copy_person_into` against the single workspace), at
//! seeded random poses over the coordinate ranges (widened by 10%) and speeds in ±6 rad/s, for
//! MoBL-ARMS, Arm26 and Arm26 with offsets (`common`).
//!
//! The lane pass does the single pass's operations in the same order on each lane (the
//! kinematics, the sums over bodies, the Cholesky factor and substitutions), so `M`, `C`,
//! `∂V/∂q` and the solutions are asserted *equal* (`==` on `f64`; the single assembly skips
//! exactly-zero twists the lane assembly adds, which can change only the sign of a zero). No
//! tolerance. `M`'s structural zeros (from the model) are checked to be zeros of every
//! single-person `M`.

#[path = "../../sinew-model/tests/common/mod.rs"]
mod common;

use common::{lane, models, random_people, uniform, LANES};
use sinew_dynamics::RigidBodies;
use sinew_model::lanes::{self as registers, Lanes, Registers};
use sinew_model::Skeleton;

#[test]
fn every_lane_equals_the_single_person_equations_and_solve() {
    for (name, model) in models() {
        let skeleton = Skeleton::new(&model).unwrap();
        let bodies = RigidBodies::new(&model);
        let n = skeleton.free_coordinates().len();
        let mut lanes = bodies.lane_workspace::<LANES>(&skeleton);
        let mut single = bodies.workspace(&skeleton);
        let mut copied = bodies.workspace(&skeleton);
        let everyone: Vec<usize> = (0..n).collect();
        // Every other coordinate held: a proper subset (all of Arm26's but its first).
        let some: Vec<usize> = (0..n).filter(|j| j % 2 == 0 || n <= 2).skip(usize::from(n <= 2)).collect();
        let mut seed = 29u64;
        let (mut compared, mut structural_zeros) = (0, 0);
        for _ in 0..60 {
            let (q, v) = random_people(&model, &skeleton, &mut seed);
            let tau: Vec<Lanes<LANES>> = (0..n).map(|_| Lanes::from_fn(|_| 20.0 * uniform(&mut seed) - 10.0)).collect();
            bodies.equations_of_motion_lanes(&skeleton, &q, &v, &mut lanes);
            let (mut x_all, mut x_some) = (vec![Lanes::ZERO; n], vec![Lanes::ZERO; n]);
            assert_eq!(lanes.solve(&everyone, &tau, &mut x_all), [true; LANES], "{name}: M positive definite");
            assert_eq!(lanes.solve(&some, &tau, &mut x_some), [true; LANES]);
            let mut accelerations = vec![Lanes::ZERO; n];
            let mut rest = bodies.lane_workspace::<LANES>(&skeleton);
            bodies.mass_matrix_at_lanes(&skeleton, &q, &mut rest);
            assert_eq!(bodies.accelerations_lanes(&skeleton, &q, &v, &tau, &mut lanes, &mut accelerations), [true; LANES]);
            for l in 0..LANES {
                let (q_l, v_l, tau_l) = (lane(&q, l), lane(&v, l), lane(&tau, l));
                let eom = bodies.equations_of_motion(&skeleton, &q_l, &v_l, &mut single);
                assert_eq!(lanes.mass_matrix_of(l), *eom.mass_matrix(), "{name}: M, lane {l}");
                assert_eq!(lanes.bias_forces_of(l), *eom.bias_forces(), "{name}: C, lane {l}");
                assert_eq!(lanes.gravity_torque_of(l), *eom.gravity_torque(), "{name}: ∂V/∂q, lane {l}");
                for i in 0..n {
                    for j in 0..n {
                        if !lanes.mass_entry_used(i, j) {
                            assert_eq!(eom.mass_matrix()[(i, j)], 0.0, "{name}: structural zero ({i}, {j})");
                            structural_zeros += 1;
                        }
                    }
                }
                let mut x = vec![0.0; n];
                assert!(single.solve(&everyone, &tau_l, &mut x));
                assert_eq!(lane(&x_all, l), x, "{name}: M x = τ, lane {l}");
                assert!(single.solve(&some, &tau_l, &mut x));
                assert_eq!(lane(&x_some, l), x, "{name}: M[{some:?}] x = τ, lane {l}");
                assert!(bodies.accelerations_into(&skeleton, &q_l, &v_l, &tau_l, &mut single, &mut x));
                assert_eq!(lane(&accelerations, l), x, "{name}: q̈, lane {l}");
                lanes.copy_person_into(l, &mut copied);
                let eom = bodies.equations_of_motion(&skeleton, &q_l, &v_l, &mut single);
                let (from, to) = (copied.state(), eom.state());
                assert!(
                    from.q == to.q && from.poses == to.poses && from.jacobians == to.jacobians && from.dependence == to.dependence,
                    "{name}: copied state, lane {l}"
                );
                assert!((0..from.q.len()).all(|c| from.coordinate_rate(c) == to.coordinate_rate(c)), "{name}: copied rates, lane {l}");
                assert!(copied.motions() == eom.motions(), "{name}: copied motions, lane {l}");
                assert!(
                    copied.mass_matrix() == eom.mass_matrix() && copied.bias_forces() == eom.bias_forces() && copied.gravity_torque() == eom.gravity_torque(),
                    "{name}: copied M, C, ∂V/∂q, lane {l}"
                );
                // The split copy: the kinematics into a state of their own, the rest the same.
                let mut split = bodies.workspace(&skeleton);
                let mut state = skeleton.new_state();
                lanes.copy_person_split_into(l, &mut split, &mut state);
                assert!(
                    state.q == to.q && state.poses == to.poses && state.jacobians == to.jacobians && state.dependence == to.dependence,
                    "{name}: split state, lane {l}"
                );
                assert!(
                    split.motions() == eom.motions()
                        && split.mass_matrix() == eom.mass_matrix()
                        && split.bias_forces() == eom.bias_forces()
                        && split.gravity_torque() == eom.gravity_torque(),
                    "{name}: split motions, M, C, ∂V/∂q, lane {l}"
                );
                let at_rest = bodies.mass_matrix_at(&skeleton, &q_l, &mut single);
                assert_eq!(rest.mass_matrix_of(l), *at_rest.mass_matrix(), "{name}: M at rest, lane {l}");
                assert_eq!(rest.gravity_torque_of(l), *at_rest.gravity_torque(), "{name}: ∂V/∂q at rest, lane {l}");
                assert_eq!(rest.bias_forces_of(l), *at_rest.bias_forces(), "{name}: C at rest (zero), lane {l}");
                compared += 1;
            }
        }
        println!(
            "{name}: {compared} people equal to the single-person equations and solves ({} structural zeros of M per person)",
            structural_zeros / compared
        );
    }
}

/// Every number a lane's evaluation gives, as bits (a zero's sign counts here).
fn bits(workspace: &sinew_dynamics::WorkspaceLanes<LANES>, solution: &[Lanes<LANES>], l: usize) -> Vec<u64> {
    let n = workspace.free_count();
    let mass = (0..n).flat_map(|i| (0..n).map(move |j| (i, j))).map(|(i, j)| workspace.mass_entry(i, j).0[l]);
    let vectors = workspace.bias_forces().iter().chain(workspace.gravity_torque()).chain(solution).map(|v| v.0[l]);
    mass.chain(vectors).map(f64::to_bits).collect()
}

#[test]
fn a_lane_depends_only_on_its_own_person() {
    for (name, model) in models() {
        let skeleton = Skeleton::new(&model).unwrap();
        let bodies = RigidBodies::new(&model);
        let n = skeleton.free_coordinates().len();
        let mut seed = 3u64;
        let (q, v) = random_people(&model, &skeleton, &mut seed);
        let tau: Vec<Lanes<LANES>> = (0..n).map(|_| Lanes::from_fn(|_| 2.0 * uniform(&mut seed) - 1.0)).collect();
        let mut first = bodies.lane_workspace::<LANES>(&skeleton);
        let mut x_first = vec![Lanes::ZERO; n];
        bodies.accelerations_lanes(&skeleton, &q, &v, &tau, &mut first, &mut x_first);
        for kept in [0, 5, LANES - 1] {
            let (mut other_q, mut other_v) = random_people(&model, &skeleton, &mut seed);
            let mut other_tau: Vec<Lanes<LANES>> = (0..n).map(|_| Lanes::from_fn(|_| 2.0 * uniform(&mut seed) - 1.0)).collect();
            for j in 0..n {
                other_q[j].0[kept] = q[j].0[kept];
                other_v[j].0[kept] = v[j].0[kept];
                other_tau[j].0[kept] = tau[j].0[kept];
            }
            // Other lanes poisoned with a non-finite speed and a lane state left from another batch.
            other_v[0].0[(kept + 1) % LANES] = f64::NAN;
            let mut second = bodies.lane_workspace::<LANES>(&skeleton);
            let mut x_second = vec![Lanes::ZERO; n];
            bodies.accelerations_lanes(&skeleton, &v, &q, &tau, &mut second, &mut x_second);
            let positive = bodies.accelerations_lanes(&skeleton, &other_q, &other_v, &other_tau, &mut second, &mut x_second);
            assert!(positive[kept]);
            assert_eq!(bits(&second, &x_second, kept), bits(&first, &x_first, kept), "{name}: lane {kept}");
        }
    }
}

/// Every version of the lane passes the processor has (portable, 256-bit AVX2, 512-bit
/// AVX-512) gives the same bits as the portable one (the same IEEE operations in the same
/// order), kinematics included.
#[test]
fn every_register_width_gives_the_same_bits() {
    for (name, model) in models() {
        let skeleton = Skeleton::new(&model).unwrap();
        let bodies = RigidBodies::new(&model);
        let n = skeleton.free_coordinates().len();
        let mut seed = 41u64;
        for _ in 0..10 {
            let (q, v) = random_people(&model, &skeleton, &mut seed);
            let tau: Vec<Lanes<LANES>> = (0..n).map(|_| Lanes::from_fn(|_| 2.0 * uniform(&mut seed) - 1.0)).collect();
            let mut runs = Vec::new();
            let widest = registers::widest_registers();
            let widths: Vec<Registers> = [Registers::Portable, Registers::Avx2, Registers::Avx512].into_iter().filter(|&width| width <= widest).collect();
            for &width in &widths {
                registers::use_registers(width);
                let mut workspace = bodies.lane_workspace::<LANES>(&skeleton);
                let mut x = vec![Lanes::ZERO; n];
                bodies.accelerations_lanes(&skeleton, &q, &v, &tau, &mut workspace, &mut x);
                let kinematics = workspace.kinematics();
                let mut numbers: Vec<u64> = (0..LANES).flat_map(|l| bits(&workspace, &x, l)).collect();
                for b in 0..kinematics.body_count() {
                    for l in 0..LANES {
                        let (pose, motion) = (kinematics.pose_of(b, l), kinematics.motion_of(b, l));
                        numbers.extend(pose.translation.vector.iter().chain(pose.rotation.coords.iter()).map(|x| x.to_bits()));
                        numbers.extend(
                            [motion.angular_velocity, motion.angular_acceleration, motion.velocity, motion.acceleration]
                                .iter()
                                .flat_map(|m| m.iter().map(|x| x.to_bits())),
                        );
                        for j in 0..n {
                            let twist = kinematics.twist_of(b, j, l);
                            numbers.extend(twist.angular.iter().chain(twist.linear.iter()).map(|x| x.to_bits()));
                        }
                    }
                }
                runs.push(numbers);
            }
            registers::use_registers(widest);
            for (width, run) in widths.iter().zip(&runs) {
                assert!(*run == runs[0], "{name}: the {width:?} version differs from the portable one");
            }
        }
    }
}
