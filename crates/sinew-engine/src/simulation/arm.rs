//! The arm model shared by every person of one model, as MuJoCo splits `mjModel` from `mjData`:
//! what a [`Simulation`] reads and never changes (the skeleton and its bodies, the compiled
//! muscle paths and their fit, the limit forces, the muscles' calibration and their law's
//! parameters, the free coordinates' names, ranges and bodies). A [`Simulation`] is the state of
//! one person on it (coordinates, speeds, activations, loads, the tick's buffers); many people of
//! one model share one `Arc<ArmModel>` ([`Simulation::on`]).

use super::{muscle_law, MuscleLaw, PathModel, Simulation, SimulationOptions};
use crate::calibration::{LengthCalibration, MuscleCalibration};
use crate::limits::LimitForces;
use crate::SimulationError;
use sinew_dynamics::RigidBodies;
use sinew_model::Model;
use sinew_path::fit::FittedPaths;
use sinew_path::PathSet;
use std::sync::Arc;

/// The immutable part of a simulation of one model (see the module documentation).
#[derive(Clone, Debug)]
pub struct ArmModel {
    pub(super) paths: PathSet,
    pub(super) bodies: RigidBodies,
    pub(super) limits: LimitForces,
    pub(super) calibration: MuscleCalibration,
    /// The calibration's curve constants with their divisions done (the MuJoCo law's tension).
    pub(super) prepared: Vec<sinew_muscle::PreparedMuscle>,
    /// The same, four muscles to a register (the fitted muscles' tensions, all at once).
    pub(super) prepared_together: sinew_muscle::PreparedMuscles,
    /// What the muscle law needs per muscle (built from the model).
    pub(super) law_muscles: muscle_law::LawMuscles,
    /// The law `law_muscles` was built for.
    pub(super) muscle_law: MuscleLaw,
    pub(super) free_names: Vec<String>,
    pub(super) free_ranges: Vec<[f64; 2]>,
    /// For each free coordinate, the body its joint moves (for diagnoses).
    pub(super) free_bodies: Vec<String>,
    /// The model's default free coordinates.
    pub(super) default_pose: Vec<f64>,
    /// The model's path fit, if it has one (used in [`PathModel::Fitted`] mode).
    pub(super) fitted: Option<Arc<FittedPaths>>,
}

impl ArmModel {
    /// `model` compiled for simulations with `muscle_law`, its muscles calibrated with MuJoCo's
    /// length calibration on the lengths `path_model` gives.
    pub fn new(model: &Model, path_model: PathModel, muscle_law: MuscleLaw) -> Result<ArmModel, SimulationError> {
        let paths = PathSet::new(model).map_err(|e| SimulationError::Model(e.to_string()))?;
        let calibration = MuscleCalibration::derive_on(model, &paths, LengthCalibration::default(), path_model)?;
        ArmModel::with_calibration(model, paths, calibration, muscle_law)
    }

    /// `model` with its paths compiled and its muscle parameters already derived (deriving them
    /// samples the paths at a few hundred poses).
    pub fn with_calibration(model: &Model, paths: PathSet, calibration: MuscleCalibration, muscle_law: MuscleLaw) -> Result<ArmModel, SimulationError> {
        if calibration.parameters.len() != model.muscles.len() {
            return Err(SimulationError::BadInput(format!("calibration has {} muscles, the model {}", calibration.parameters.len(), model.muscles.len())));
        }
        let limits = LimitForces::new(model).map_err(SimulationError::Model)?;
        let free = paths.skeleton().free_coordinates().to_vec();
        let free_names = free.iter().map(|&c| model.coordinates[c].name.clone()).collect();
        let free_ranges = free.iter().map(|&c| model.coordinates[c].range).collect();
        let free_bodies = free
            .iter()
            .map(|&c| {
                let joint = &model.coordinates[c].joint;
                model.joints.iter().find(|j| &j.name == joint).map_or_else(|| joint.clone(), |j| j.child.clone())
            })
            .collect();
        let default_pose = free.iter().map(|&c| model.coordinates[c].default_value).collect();
        let prepared: Vec<sinew_muscle::PreparedMuscle> = calibration.parameters.iter().map(sinew_muscle::PreparedMuscle::new).collect();
        Ok(ArmModel {
            law_muscles: muscle_law::LawMuscles::new(muscle_law, model)?,
            muscle_law,
            fitted: sinew_path::fit::embedded_fit(model),
            bodies: RigidBodies::new(model),
            paths,
            limits,
            prepared_together: sinew_muscle::PreparedMuscles::new(&prepared),
            prepared,
            calibration,
            free_names,
            free_ranges,
            free_bodies,
            default_pose,
        })
    }

    /// The compiled paths (and, through them, the skeleton).
    pub fn paths(&self) -> &PathSet {
        &self.paths
    }

    /// The muscles' calibration.
    pub fn calibration(&self) -> &MuscleCalibration {
        &self.calibration
    }

    /// The muscle law the model was compiled for.
    pub fn muscle_law(&self) -> MuscleLaw {
        self.muscle_law
    }

    /// Names of the free coordinates, in order.
    pub fn coordinate_names(&self) -> &[String] {
        &self.free_names
    }

    /// Names of the muscles, in model order.
    pub fn muscle_names(&self) -> &[String] {
        self.paths.names()
    }
}

impl Simulation {
    /// A person at `arm`'s default pose, at rest, muscles relaxed: the state alone, the model
    /// shared (many people of one model: clone the `Arc`). `options.muscle_law` must be the one
    /// `arm` was built for.
    pub fn on(arm: Arc<ArmModel>, options: SimulationOptions) -> Result<Simulation, SimulationError> {
        if options.muscle_law != arm.muscle_law {
            return Err(SimulationError::BadInput(format!(
                "the arm model was built for the {:?} muscle law, the options ask for {:?}",
                arm.muscle_law, options.muscle_law
            )));
        }
        Simulation::from_arm(arm, options)
    }

    /// The arm model this person is simulated on (share it with [`Simulation::on`]).
    pub fn arm_model(&self) -> &Arc<ArmModel> {
        &self.arm
    }
}
