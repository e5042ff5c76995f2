//! Embedding sinew without an ECS: build a simulation of the default model, drive the elbow
//! flexors for 0.3 s, and read the state back.
//!
//! `cargo run --release -p sinew-engine --example headless`

use sinew_engine::{Simulation, SimulationOptions};
use sinew_model::embedded;

fn main() -> Result<(), sinew_engine::SimulationError> {
    let model = embedded::default_model();
    let mut sim = Simulation::new(&model, SimulationOptions::default())?;
    let elbow = sim.coordinate_index("elbow_flexion")?;
    let mut excitations = vec![0.0; sim.muscle_names().len()];
    for name in ["BIClong", "BICshort", "BRA", "BRD"] {
        excitations[sim.muscle_index(name)?] = 0.3;
    }
    sim.set_excitations(&excitations)?;
    for _ in 0..300 {
        sim.step()?; // 1 ms each
    }
    println!("after {:.3} s the elbow is at {:.1} deg", sim.time(), sim.coordinates()[elbow].to_degrees());
    for name in ["BIClong", "BRA", "TRIlong"] {
        let m = sim.muscle_index(name)?;
        println!("{name:8} activation {:.3}, length {:.4} m, force {:.1} N", sim.activations()[m], sim.muscle_lengths()[m], sim.muscle_forces()[m]);
    }
    Ok(())
}
