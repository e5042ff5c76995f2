use sinew_engine::*;
use sinew_model::embedded;
use sinew_path::PathSet;
fn main() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let motion = MuscleCalibration::derive(&model, &paths, LengthCalibration::default()).unwrap();
    let o = SimulationOptions::default();
    let mut sim = Simulation::with_calibration(&model, paths.clone(), motion.clone(), o).unwrap();
    sim.set_excitations(&vec![0.5; 50]).unwrap();
    for i in 0..300 { let (mut big, mut who) = (0.0f64, 0); for m in 0..50 { for r in &sim.muscle_path(m).moment_arms { if r.abs() > big { big = r.abs(); who = m; } } } sim.step().unwrap(); if i > 60 && i < 70 { println!("{i} max|r| {big:.3} {} T {:.1} tau {:.1?}", sim.muscle_names()[who], sim.muscle_forces()[who], sim.muscle_torques()); } if false { println!("{i} sub {} q {:.4?} v {:.3?}", sim.last_substeps(), sim.coordinates(), sim.speeds()); } }
}
