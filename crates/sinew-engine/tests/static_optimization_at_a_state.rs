//! `Simulation::muscle_torque_map` and `Simulation::static_optimization`: the map is the
//! muscles' own generalized forces at any activation, and the optimisation's answer makes the
//! generalized forces asked for.

use sinew_engine::{Simulation, SimulationOptions, StaticOptimizationSettings};
use sinew_model::embedded;

/// The embedded MoBL-ARMS, arm raised and moving (so that the force-velocity curve matters).
fn moving_arm() -> Simulation {
    let mut sim = Simulation::new(&embedded::default_model(), SimulationOptions::default()).expect("the default model simulates");
    let names = sim.coordinate_names().to_vec();
    let at = |name: &str| names.iter().position(|c| c == name).unwrap();
    let mut q = sim.coordinates().to_vec();
    let mut qdot = vec![0.0; q.len()];
    q[at("shoulder_elv")] = 50f64.to_radians();
    q[at("elbow_flexion")] = 70f64.to_radians();
    qdot[at("shoulder_elv")] = 0.8;
    qdot[at("elbow_flexion")] = -1.2;
    sim.set_state(&q, &qdot).unwrap();
    sim
}

#[test]
fn the_torque_map_is_the_muscles_generalized_force_at_any_activation() {
    let mut sim = moving_arm();
    let m = sim.muscle_names().len();
    let activations: Vec<f64> = (0..m).map(|i| 0.02 + 0.9 * ((i * 31 % 50) as f64 / 50.0)).collect();
    sim.set_activations(&activations).unwrap();
    let map = sim.muscle_torque_map();
    for (j, made) in sim.muscle_torques().iter().enumerate() {
        let predicted = map.passive[j] + (0..m).map(|i| map.arms[(j, i)] * activations[i]).sum::<f64>();
        // The same tensions `−(gain·a + bias)` on the same moment arms, summed in another
        // order: rounding only.
        assert!((predicted - made).abs() < 1e-9 * (1.0 + made.abs()), "coordinate {j}: map gives {predicted}, the muscles make {made}");
    }
}

#[test]
fn the_optimised_activations_make_the_generalized_forces_asked_for() {
    let mut sim = moving_arm();
    let m = sim.muscle_names().len();
    // Forces the muscles can make: those of a known activation pattern.
    let pattern: Vec<f64> = (0..m).map(|i| 0.05 + 0.3 * ((i * 17 % 50) as f64 / 50.0)).collect();
    sim.set_activations(&pattern).unwrap();
    let tau = sim.muscle_torques().to_vec();
    for passive in [true, false] {
        let settings = StaticOptimizationSettings { passive, ..StaticOptimizationSettings::default() };
        let solution = sim.static_optimization(&tau, &settings).expect("solves");
        let map = sim.muscle_torque_map();
        for (j, &asked) in tau.iter().enumerate() {
            let made = (0..m).map(|i| map.arms[(j, i)] * solution.activations[i]).sum::<f64>() + if passive { map.passive[j] } else { 0.0 };
            // The reserves close the balance exactly (r = b − A a), and they are small: the
            // pattern makes τ, and a reserve of r costs (r/0.01 N m)², so the optimum leaves at
            // most a few hundredths of a newton metre to them.
            assert!((made + solution.residuals[j] - asked).abs() < 1e-9 * (1.0 + asked.abs()), "coordinate {j}: balance");
            assert!(solution.residuals[j].abs() < 0.05, "coordinate {j}: reserve {} N m", solution.residuals[j]);
        }
        assert!(solution.activations.iter().all(|a| (0.0..=1.0).contains(a)));
        // The least effort does not exceed the pattern's, which also makes τ (up to its reserves).
        let effort: f64 = solution.activations.iter().map(|a| a * a).sum();
        if passive {
            assert!(effort <= pattern.iter().map(|a| a * a).sum::<f64>(), "effort {effort}");
        }
    }
    assert!(sim.static_optimization(&tau[..3], &StaticOptimizationSettings::default()).is_err(), "a τ of the wrong length is refused");
}
