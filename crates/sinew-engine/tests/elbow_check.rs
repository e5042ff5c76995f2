//! The article's dynamics check: the elbow driven from 0 to 90 degrees by BIClong, BICshort, BRA
//! and BRD (all other muscles out, the other joints held) with a 50 N downward load at the hand;
//! the muscles' summed torque about the elbow must match the inverse-dynamics torque of the
//! motion they produce, `τ = M q̈ + C + ∂V/∂q − Jᵀf` (the article's Eq. 16).

mod common;

use nalgebra::Vector3;
use sinew_control::{Controller, LengthPid, PidGains};
use sinew_engine::{ExternalLoad, SimulationOptions};

#[test]
fn elbow_flexor_torque_matches_inverse_dynamics() {
    let mut sim = common::simulation(SimulationOptions::default());
    let elbow = sim.coordinate_index("elbow_flexion").unwrap();
    let drivers: Vec<usize> = ["BIClong", "BICshort", "BRA", "BRD"].iter().map(|m| sim.muscle_index(m).unwrap()).collect();
    for m in 0..50 {
        sim.set_muscle_enabled(m, drivers.contains(&m)).unwrap();
    }
    // Upper arm hanging by the side, forearm neutral, elbow straight.
    let start = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
    sim.set_state(&start, &[0.0; 7]).unwrap();
    for (i, &value) in start.iter().enumerate() {
        if i != elbow {
            sim.lock(i, Some(value)).unwrap();
        }
    }
    let hand = sim.body_index("hand").unwrap();
    sim.set_loads(vec![ExternalLoad::force_at(hand, Vector3::zeros(), Vector3::new(0.0, -50.0, 0.0))]).unwrap();

    // Target: a smooth ramp 0 -> 90 deg over 1 s, then held for 1 s; target lengths from the
    // paths at the target pose; the length PID turns length errors into excitations. Its
    // derivative gain is 5 here, not the article's 100: with flexors alone (nothing pulls the
    // elbow back but gravity and the load), Kd = 100 makes every small descent fire the flexors
    // at full excitation, and the elbow ratchets up past the target to 128 deg. The check is of
    // the dynamics, which hold whatever drives the muscles.
    let paths = sim.paths().clone();
    let mut target_state = paths.skeleton().new_state();
    let mut target_result = paths.new_results().remove(0);
    let mut pid = LengthPid::new(drivers.len(), PidGains { kp: 50.0, ki: 0.01, kd: 5.0 });
    let dt = sim.options().dt;
    // Per tick: the state at its start and the muscles' elbow torque computed there.
    let (mut states, mut muscle_torque) = (vec![], vec![]);
    for tick in 0..2000 {
        let t = tick as f64 * dt;
        let s = t.min(1.0);
        let target_angle = 90f64.to_radians() * (3.0 * s * s - 2.0 * s * s * s);
        let mut pose = start;
        pose[elbow] = target_angle;
        paths.skeleton().update(&pose, &mut target_state);
        let targets: Vec<f64> = drivers
            .iter()
            .map(|&m| {
                paths.evaluate(&target_state, m, &mut target_result);
                target_result.length
            })
            .collect();
        let lengths: Vec<f64> = drivers.iter().map(|&m| sim.muscle_lengths()[m]).collect();
        let mut u = vec![0.0; drivers.len()];
        pid.excite(&lengths, &targets, dt, &mut u);
        let mut excitations = vec![0.0; 50];
        for (k, &m) in drivers.iter().enumerate() {
            excitations[m] = u[k];
        }
        sim.set_excitations(&excitations).unwrap();
        states.push((sim.coordinates().to_vec(), sim.speeds().to_vec()));
        sim.step().expect("the elbow check runs");
        muscle_torque.push(sim.muscle_torques()[elbow]);
    }
    let final_angle = sim.coordinates()[elbow].to_degrees();
    println!("elbow after 2 s: {final_angle:.1} deg (target 90)");
    assert!((final_angle - 90.0).abs() < 10.0, "the flexors should bring the elbow near 90 deg, got {final_angle:.1}");

    // Inverse dynamics along the simulated motion, q̈ by central differences of the speeds.
    let (model, _, _) = common::mobl();
    let limits = sinew_engine::LimitForces::new(model).unwrap();
    let skeleton = sim.skeleton().clone();
    let mut kinematics = skeleton.new_state();
    let peak = muscle_torque.iter().fold(0.0f64, |m, t| m.max(t.abs()));
    let (mut worst, mut worst_with_limits, mut worst_at) = (0.0f64, 0.0f64, 0.0);
    for k in 1..states.len() - 1 {
        let (q, v) = &states[k];
        let mut qdd = vec![0.0; 7];
        qdd[elbow] = (states[k + 1].1[elbow] - states[k - 1].1[elbow]) / (2.0 * dt);
        let id = sinew_engine::inverse_dynamics(&skeleton, sim.bodies(), q, v, &qdd, sim.loads())[elbow];
        skeleton.update(q, &mut kinematics);
        let mut limit = vec![0.0; 7];
        limits.add_generalized_forces(&kinematics, v, &mut limit);
        if k as f64 * dt >= 1.2 {
            let difference = (id - muscle_torque[k]).abs();
            if difference > worst {
                (worst, worst_at) = (difference, k as f64 * dt);
            }
            worst_with_limits = worst_with_limits.max((id - muscle_torque[k] - limit[elbow]).abs());
        }
    }
    println!(
        "after 1.2 s: |ID - muscle torque| at most {worst:.4} N m ({:.2}% of the {peak:.2} N m peak, at t = {worst_at:.3} s); \
         with the elbow's limit spring and damper added to the muscles: {worst_with_limits:.4} N m",
        100.0 * worst / peak
    );
    // Issue 8's criterion: within 5% of the peak once the motion settles. What remains is the
    // elbow's own passive limit force and damping (printed) and the O(dt) of holding muscle
    // forces over a tick.
    assert!(worst < 0.05 * peak, "difference {worst} N m against a {peak} N m peak");
}
