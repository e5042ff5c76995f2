use sinew_engine::*;
use sinew_model::embedded;
use sinew_path::PathSet;
fn main() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let motion = MuscleCalibration::derive(&model, &paths, LengthCalibration::default()).unwrap();
    for (label, limits, exc, integ) in [("limits, u=.5, rk4", true, 0.5, Integrator::default()), ("no limits, u=.5", false, 0.5, Integrator::default()), ("limits, u=0", true, 0.0, Integrator::default()), ("limits, u=.5, euler", true, 0.5, Integrator::SemiImplicitEuler)] {
        let mut o = SimulationOptions::default();
        o.limits = limits; o.integrator = integ;
        let mut sim = Simulation::with_calibration(&model, paths.clone(), motion.clone(), o).unwrap();
        sim.set_excitations(&vec![exc; 50]).unwrap();
        let mut rough = 0.0f64;
        let mut prev = sim.speeds().to_vec();
        let mut err = None;
        for i in 0..300 { if let Err(e) = sim.step() { err = Some(e); break; } let v = sim.speeds(); if i > 50 { for j in 0..7 { rough = rough.max((v[j]-prev[j]).abs()); } } prev = v.to_vec(); }
        println!("{label}: t {:.3} max step-to-step speed change {:.3} q {:.3?} v {:.3?} err {:?}", sim.time(), rough, sim.coordinates(), sim.speeds(), err);
    }
}
