//! Same inputs, same bits; and a simulation that blows up says where, keeping its last good state.

mod common;

use nalgebra::Vector3;
use sinew_engine::{ExternalLoad, SimulationError, SimulationOptions};

#[test]
fn two_runs_from_one_state_are_bit_identical() {
    let run = || {
        let mut sim = common::simulation(SimulationOptions::default());
        for tick in 0..300 {
            let t = tick as f64 * 1e-3;
            let u: Vec<f64> = (0..50).map(|m| 0.5 + 0.5 * (2.0 * std::f64::consts::PI * t + m as f64).sin()).collect();
            sim.set_excitations(&u).unwrap();
            sim.step().unwrap();
        }
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<u64>>();
        (bits(sim.coordinates()), bits(sim.speeds()), bits(sim.activations()), bits(sim.muscle_forces()))
    };
    assert_eq!(run(), run());
}

#[test]
fn a_blow_up_names_the_coordinate_and_keeps_the_last_good_state() {
    let mut sim = common::simulation(SimulationOptions { muscles: false, ..SimulationOptions::default() });
    sim.step().unwrap();
    let hand = sim.body_index("hand").unwrap();
    // 10 MN on the hand: no arm survives that in 1 ms.
    sim.set_loads(vec![ExternalLoad::force_at(hand, Vector3::zeros(), Vector3::new(0.0, 1e7, 0.0))]).unwrap();
    let (q, v, t) = (sim.coordinates().to_vec(), sim.speeds().to_vec(), sim.time());
    let error = sim.step().expect_err("must diverge");
    println!("{error}");
    match &error {
        SimulationError::Diverged { culprit, .. } => assert!(culprit.contains("coordinate `") && culprit.contains("moving body `"), "{culprit}"),
        other => panic!("expected a divergence, got {other}"),
    }
    assert_eq!((sim.coordinates(), sim.speeds(), sim.time()), (&q[..], &v[..], t), "the state must be the last good one");
}

#[test]
fn bad_inputs_are_refused_with_their_names() {
    let mut sim = common::simulation(SimulationOptions::default());
    let message = sim.set_excitations(&[0.5; 3]).unwrap_err().to_string();
    assert!(message.contains("excitations") && message.contains("50 expected"), "{message}");
    let mut u = vec![0.1; 50];
    u[7] = f64::NAN;
    let message = sim.set_excitations(&u).unwrap_err().to_string();
    assert!(message.contains("excitations[7]"), "{message}");
    let load = ExternalLoad::force_at(3, Vector3::zeros(), Vector3::new(f64::INFINITY, 0.0, 0.0));
    assert!(sim.set_loads(vec![load]).unwrap_err().to_string().contains("not finite"));
    assert!(sim.muscle_index("NOPE").unwrap_err().to_string().contains("NOPE"));
}
