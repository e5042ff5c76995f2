//! Computed muscle control on the embedded MoBL-ARMS: the inverse of activation dynamics is
//! exact, the muscles make the generalized forces static optimisation asked of them, and an arm
//! told to hold a raised pose under gravity holds it.

use sinew_engine::{CmcGains, ComputedMuscleControl, MuscleController, MuscleLaw, Simulation, SimulationOptions, TargetFrame};
use sinew_model::embedded;

fn simulation() -> Simulation {
    Simulation::new(&embedded::default_model(), SimulationOptions::default()).expect("the default model simulates")
}

#[test]
fn the_excitation_found_reaches_the_activation_asked_for() {
    let mut sim = simulation();
    let m = sim.muscle_names().len();
    let activations: Vec<f64> = (0..m).map(|i| 0.05 + 0.9 * ((i * 37 % 50) as f64 / 50.0)).collect();
    sim.set_activations(&activations).unwrap();
    for i in 0..m {
        let [low, high] = sim.activation_reach(i);
        assert!(low <= activations[i] && activations[i] <= high);
        for s in [0.0, 0.1, 0.5, 0.9, 1.0] {
            let target = low + (high - low) * s;
            let u = sim.excitation_reaching(i, target);
            // Closed form: the engine's own update with that excitation lands on the target
            // to rounding (a few ulps of the activation).
            assert!((sim.activation_after(i, u) - target).abs() < 1e-12, "muscle {i}: asked {target}, got {}", sim.activation_after(i, u));
        }
    }
}

#[test]
fn the_muscles_make_the_forces_asked_of_them_and_hold_a_raised_arm() {
    hold_a_raised_arm(simulation());
}

#[test]
fn opensims_millard_muscles_hold_the_raised_arm_too() {
    let options = SimulationOptions { muscle_law: MuscleLaw::Millard2012Rigid, ..SimulationOptions::default() };
    hold_a_raised_arm(Simulation::new(&embedded::default_model(), options).expect("MoBL-ARMS's muscles are Millard muscles"));
}

/// Computed muscle control holds 60° elevation, 60° plane, 90° elbow under gravity, the
/// muscles making the planned torques every tick.
fn hold_a_raised_arm(mut sim: Simulation) {
    let names = sim.coordinate_names().to_vec();
    let mut pose = sim.coordinates().to_vec();
    let at = |name: &str| names.iter().position(|c| c == name).unwrap();
    pose[at("shoulder_elv")] = 60f64.to_radians();
    pose[at("elv_angle")] = 60f64.to_radians();
    pose[at("elbow_flexion")] = 90f64.to_radians();
    sim.set_state(&pose, &vec![0.0; pose.len()]).unwrap();
    let mut cmc = ComputedMuscleControl::new(&sim, CmcGains::default());
    let target = TargetFrame::still(&pose);
    let mut u = vec![0.0; sim.muscle_names().len()];
    let (mut worst, mut largest_residual) = (0.0f64, 0.0f64);
    for tick in 0..1000 {
        cmc.excite(&sim, &target, &mut u);
        sim.set_excitations(&u).unwrap();
        sim.advance_activations();
        sim.compute_muscle_forces().unwrap();
        // The torque the muscles make this tick is what the optimiser planned, τ* − r: the
        // planned activations are reached exactly and the forces are evaluated at the same
        // state; what differs is the 1 ms-old moment arms and lengths the problem was built
        // from (a tick of motion: well under 1% here).
        let planned: Vec<f64> = cmc.demanded().iter().zip(cmc.residuals().unwrap()).map(|(t, r)| t - r).collect();
        for (j, (made, want)) in sim.muscle_torques().iter().zip(&planned).enumerate() {
            assert!((made - want).abs() < 0.01 * want.abs() + 0.05, "tick {tick}, {}: muscles make {made} N m, planned {want}", names[j]);
        }
        if tick >= 50 {
            largest_residual = cmc.residuals().unwrap().iter().fold(largest_residual, |m, r| m.max(r.abs()));
        }
        sim.integrate().unwrap();
        if tick >= 300 {
            for (q, p) in sim.coordinates().iter().zip(&pose) {
                worst = worst.max((q - p).abs());
            }
        }
    }
    println!("held within {:.3} deg after 0.3 s; largest residual after 50 ms {largest_residual:.2e} N m", worst.to_degrees());
    // The muscles start relaxed: one tick raises an activation by at most dt/τ_act = 0.1, so
    // the first ticks cannot hold the arm against gravity (the residuals say so). Once they
    // have had 50 ms, gravity on a raised arm is well within their strength: no residual above
    // 0.01 N m, and the pose held within a tenth of a degree after 0.3 s.
    assert!(largest_residual < 0.01, "residual {largest_residual} N m after 50 ms");
    assert!(worst.to_degrees() < 0.1, "drifted {} deg", worst.to_degrees());
}
