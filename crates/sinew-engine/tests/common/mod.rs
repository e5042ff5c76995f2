//! Shared set-up: the default model with its paths and muscle calibration, derived once.
#![allow(dead_code)] // each test uses part of it

use sinew_engine::{LengthCalibration, MuscleCalibration, Simulation, SimulationOptions};
use sinew_model::{embedded, Model};
use sinew_path::PathSet;
use std::sync::OnceLock;

/// The default model, its paths and calibration.
pub fn mobl() -> &'static (Model, PathSet, MuscleCalibration) {
    static CELL: OnceLock<(Model, PathSet, MuscleCalibration)> = OnceLock::new();
    CELL.get_or_init(|| {
        let model = embedded::default_model();
        let paths = PathSet::new(&model).expect("the default model's paths compile");
        let calibration = MuscleCalibration::derive(&model, &paths, LengthCalibration::default()).expect("calibrates");
        (model, paths, calibration)
    })
}

/// A simulation of the default model with `options`.
pub fn simulation(options: SimulationOptions) -> Simulation {
    let (model, paths, calibration) = mobl();
    Simulation::with_calibration(model, paths.clone(), calibration.clone(), options).expect("builds")
}
