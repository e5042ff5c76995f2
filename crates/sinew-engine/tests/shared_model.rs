//! Many people on one arm model (issue 14's model/state split): people built on one shared
//! `ArmModel` step exactly as people built alone, each with its own state.

use sinew_engine::{ArmModel, MuscleLaw, PathModel, Simulation, SimulationOptions};
use sinew_model::embedded;
use std::sync::Arc;

/// Steps `sim` for `ticks` with every muscle at `0.5 + 0.5 sin(2π t + phase_k)`, phase offset
/// `offset`; returns the coordinates' bits.
fn drive(sim: &mut Simulation, ticks: usize, offset: f64) -> Vec<u64> {
    let n = sim.muscle_names().len();
    let mut u = vec![0.0; n];
    for _ in 0..ticks {
        let t = sim.time();
        for (k, x) in u.iter_mut().enumerate() {
            *x = 0.5 + 0.5 * (2.0 * std::f64::consts::PI * (t + k as f64 / n as f64) + offset).sin();
        }
        sim.set_excitations(&u).unwrap();
        sim.step().unwrap();
    }
    sim.coordinates().iter().map(|x| x.to_bits()).collect()
}

#[test]
fn people_on_one_arm_model_step_as_people_built_alone() {
    let model = embedded::default_model();
    let options = SimulationOptions::default();
    let arm = Arc::new(ArmModel::new(&model, options.path_model, options.muscle_law).unwrap());
    let mut first = Simulation::on(arm.clone(), options).unwrap();
    let mut second = Simulation::on(arm.clone(), options).unwrap();
    assert_eq!(Arc::strong_count(&arm), 3, "the two people hold the one model");
    assert!(Arc::ptr_eq(first.arm_model(), second.arm_model()));
    let mut alone = Simulation::new(&model, options).unwrap();
    // Bit for bit: the shared model is the same data a simulation builds for itself.
    let (a, b, c) = (drive(&mut first, 400, 0.0), drive(&mut second, 400, 1.0), drive(&mut alone, 400, 0.0));
    assert_eq!(a, c);
    // The other person moved otherwise: states are their own.
    assert_ne!(a, b);
    assert_eq!(first.time(), second.time());
}

#[test]
fn an_arm_model_built_for_another_muscle_law_is_refused() {
    let model = embedded::default_model();
    let arm = Arc::new(ArmModel::new(&model, PathModel::Fitted, MuscleLaw::MuJoCo).unwrap());
    let options = SimulationOptions { muscle_law: MuscleLaw::Millard2012Rigid, ..SimulationOptions::default() };
    let Err(error) = Simulation::on(arm, options) else { panic!("a mismatched muscle law was accepted") };
    let text = error.to_string();
    assert!(text.contains("MuJoCo") && text.contains("Millard2012Rigid"), "{text}");
}
