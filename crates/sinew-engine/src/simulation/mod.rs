//! The headless simulation of one person: state, one tick of the pipeline, and read-out.

mod alpha_lanes;
mod arm;
mod exact;
mod fibers;
mod fitted;
mod muscle_law;
mod muscles_together;
mod reach;
mod static_optimization;
mod stiffness;
mod strength;
mod tick;
mod together;

pub use muscle_law::MuscleLaw;
pub use static_optimization::{MuscleTorqueMap, StaticOptimizationSettings};
pub use strength::{isometric_forces, isometric_strength, CoordinateStrength, StrengthProbe};
pub use together::{step_together, PeopleBatch, PEOPLE_PER_BLOCK};

use crate::integrator::{advance, StageVectors};
use crate::{ExternalLoad, Integrator, MuscleCalibration, SimulationError};
use nalgebra::{DMatrix, Isometry3};
use sinew_dynamics::RigidBodies;
use sinew_model::{KinematicState, Model, Skeleton};
use sinew_muscle::activation_rate;
use sinew_path::fit::FittedState;
use sinew_path::{PathGeometry, PathSet};
use std::sync::Arc;
use tick::{TickBuffers, TickDynamics};

pub use arm::ArmModel;

/// Activation dynamics `ȧ = (u − a)/τ`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum ActivationModel {
    /// The article's Eq. 9: `τ = τ_act` while `u > a`, else `τ_deact` (constant).
    #[default]
    Article,
    /// MuJoCo's: `τ_act·(0.5 + 1.5a)` and `τ_deact/(0.5 + 1.5a)`.
    MuJoCo,
}

/// Settings of a [`Simulation`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimulationOptions {
    /// Tick length (s). The article's dynamics rate is 1 kHz.
    pub dt: f64,
    /// How the skeleton is integrated over a tick.
    pub integrator: Integrator,
    /// Activation dynamics.
    pub activation: ActivationModel,
    /// Whether muscles pull (off: a passive skeleton).
    pub muscles: bool,
    /// Whether gravity acts.
    pub gravity: bool,
    /// Whether the model's coordinate-limit forces act.
    pub limits: bool,
    /// Extra viscous damping on every free coordinate (N m s/rad).
    pub damping: f64,
    /// A free coordinate faster than this (rad/s or m/s) stops the simulation as diverged.
    pub max_speed: f64,
    /// A moment arm longer than this (m) is taken for a path discontinuity (OpenSim's wrapping
    /// jumps between branches, and the derivative at the jump is meaningless): the muscle
    /// keeps its last good moment arms for the tick, and [`Simulation::path_glitches`] counts it.
    pub max_moment_arm: f64,
    /// An exact path length further than this (m) from the one carried since the last exact
    /// evaluation is taken for a jump to one of OpenSim's non-physiological wrap branches (a
    /// torus or cylinder construction switching segment: ECRL jumps by 0.59 m, INFSP by 0.28 m,
    /// and a capped cylinder adjustment can drift to hundreds of metres): it is refused, the
    /// muscle keeps being carried from its last good evaluation, and
    /// [`Simulation::path_glitches`] counts it. A new length that persists through 10 refusals
    /// in a row and lies within half to one and a half times the muscle's calibrated length
    /// range is accepted: the path has really changed. Smooth changes between refreshes are below
    /// 0.1 mm (the `staggered_paths` test) and conditional path points switch by millimetres.
    pub max_length_jump: f64,
    /// Threads that evaluate the muscle paths (1: the caller's alone). Results are the same
    /// bits on any number.
    pub path_threads: usize,
    /// How often each muscle's path is evaluated exactly (see [`PathRefresh`]) when paths are exact.
    pub path_refresh: PathRefresh,
    /// Where muscle lengths and moment arms come from.
    pub path_model: PathModel,
    /// The muscle law of the MuscleForce stage.
    pub muscle_law: MuscleLaw,
    /// On fitted paths ([`PathModel::Fitted`]), how far (rad or m) a free coordinate may move
    /// before the muscles spanning it are evaluated again; in between, their lengths are carried
    /// to first order from the last evaluation and their moment arms held, as
    /// [`PathRefresh`] does for exact paths. 0 (the default): every muscle is evaluated at
    /// every tick, but for the groups of muscles none of whose coordinates moved at all
    /// (locked or still), whose values are the same bits.
    pub fitted_max_drift: f64,
}

/// Where muscle lengths and moment arms come from at each tick.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum PathModel {
    /// The model's path fit ([`sinew_path::fit`]: polynomials fitted to OpenSim's wrapping, all
    /// 50 MoBL-ARMS paths in tens of microseconds) when there is one: the embedded fit for the
    /// embedded MoBL-ARMS model, or one given by [`Simulation::set_path_fit`]. Without a fit,
    /// as [`PathModel::Exact`].
    #[default]
    Fitted,
    /// OpenSim's wrapping evaluated exactly, staggered by [`SimulationOptions::path_refresh`].
    Exact,
}

/// How often muscle paths are evaluated exactly. OpenSim's wrapping costs ~0.6 ms for all 50
/// MoBL-ARMS paths, six times a 1 kHz tick's budget; between exact evaluations a muscle's
/// length is carried to first order, `l(q) ≈ l(q₀) − r(q₀)·(q − q₀)`, its moment arms held at
/// `r(q₀)`, and its speed is `−r(q₀)·q̇`. Each muscle is evaluated exactly every `every` ticks
/// (muscles staggered, so each tick evaluates about `1/every` of them) and at once when any
/// free coordinate it spans has moved more than `max_drift` since its last exact evaluation. The error
/// is second order in the drift: the `staggered_paths_stay_close_to_exact` test measures it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathRefresh {
    /// Ticks between exact evaluations of one muscle (1: every tick, no approximation).
    pub every: usize,
    /// Largest change of any free coordinate (rad or m) before a muscle is evaluated again.
    pub max_drift: f64,
}

impl PathRefresh {
    /// Every path exactly at every tick.
    pub const EXACT: PathRefresh = PathRefresh { every: 1, max_drift: 0.0 };
}

impl Default for PathRefresh {
    /// Every 10 ticks, or after 0.01 rad of drift.
    fn default() -> Self {
        PathRefresh { every: 10, max_drift: 0.01 }
    }
}

impl Default for SimulationOptions {
    fn default() -> Self {
        SimulationOptions {
            dt: 1e-3,
            integrator: Integrator::default(),
            activation: ActivationModel::Article,
            muscles: true,
            gravity: true,
            limits: true,
            damping: 0.0,
            max_speed: 1000.0,
            max_moment_arm: 0.2,
            max_length_jump: 0.02,
            path_threads: 1,
            path_refresh: PathRefresh::default(),
            path_model: PathModel::default(),
            muscle_law: MuscleLaw::default(),
            fitted_max_drift: 0.0,
        }
    }
}

/// One simulated person: a model's skeleton driven by its muscles, limit springs, gravity and
/// external loads (see the crate documentation for the order of a tick). It holds the person's
/// state and shares the immutable model, an [`ArmModel`], with every other person built on it
/// ([`Simulation::on`]; a clone shares it too).
#[derive(Clone, Debug)]
pub struct Simulation {
    /// The model, shared with every other person of it (see [`ArmModel`]).
    arm: Arc<ArmModel>,
    options: SimulationOptions,
    time: f64,
    q: Vec<f64>,
    qdot: Vec<f64>,
    locked: Vec<bool>,
    excitations: Vec<f64>,
    activations: Vec<f64>,
    loads: Vec<ExternalLoad>,
    kinematics: KinematicState,
    results: Vec<PathGeometry>,
    lengths: Vec<f64>,
    /// The muscles' lengthening speeds (m/s); `qdot` holds the coordinates' speeds.
    muscle_speeds: Vec<f64>,
    tensions: Vec<f64>,
    /// Under [`MuscleLaw::MuJoCo`], each muscle's `(∂T/∂l, ∂T/∂l̇)` from the evaluation of its
    /// tension (the curves evaluated once for both).
    tension_slopes: Vec<(f64, f64)>,
    /// Scratch of [`Simulation::linearize_muscles`]: the coordinates one muscle spans, and each
    /// muscle's slopes to take implicitly.
    spanned: Vec<usize>,
    implicit_slopes: Vec<(f64, f64)>,
    /// Scratch of the fitted muscles' tensions under [`MuscleLaw::MuJoCo`]: `(T, ∂T/∂l, ∂T/∂l̇)`
    /// per muscle, evaluated all at once.
    law_outputs: Vec<(f64, f64, f64)>,
    /// Whether [`Simulation::integrate`] leaves the equations of motion at its end state to
    /// the caller ([`step_together`], which evaluates them for a block of people at once).
    end_equations_deferred: bool,
    /// Scratch: each fitted muscle's tension, zero for the others.
    taken_tensions: Vec<f64>,
    muscle_torques: Vec<f64>,
    /// `∂τ_m/∂q` and `∂τ_m/∂q̇` of the muscles at the tick's start (negative semidefinite parts).
    muscle_stiffness: DMatrix<f64>,
    muscle_damping: DMatrix<f64>,
    /// Per muscle, the moment arms actually applied (the last good ones at a discontinuity).
    applied_arms: MomentArms,
    path_glitches: Vec<usize>,
    enabled: Vec<bool>,
    saved_activations: Vec<f64>,
    /// Per muscle, where its path was last evaluated exactly: (free coordinates, length).
    exact_at: Vec<Option<(Vec<f64>, f64)>>,
    /// Evaluations (ticks and state changes) so far, for staggering.
    evaluations: usize,
    /// Exact path evaluations so far.
    exact_evaluations: usize,
    /// Per muscle, exact evaluations refused in a row as jumps.
    refusals: Vec<usize>,
    substeps: usize,
    fitted_state: FittedState,
    /// Per group of fitted muscles, its coordinates' values at its last evaluation (NaN: due),
    /// and which groups are due this tick (a buffer kept between ticks).
    fitted_at: Vec<Vec<f64>>,
    fitted_groups_due: Vec<bool>,
    /// Whether `fitted_at` (and the fitted state) is older than the lengths and moment arms in
    /// use, which came from a batch ([`step_together`]): every group due at the next
    /// evaluation alone.
    fitted_poses_stale: bool,
    /// The free coordinates `kinematics` was computed at (NaN before the first time).
    kinematics_at: Vec<f64>,
    /// The Step stage's buffers, kept from tick to tick (`None` until the first tick).
    tick_buffers: Option<TickBuffers>,
    /// Which muscles' exact paths are due this tick, and one muscle's moment arms (buffers kept
    /// between ticks).
    exact_due: Vec<bool>,
    exact_arms: Vec<f64>,
    /// The integrator's stage vectors, kept between ticks.
    stage_vectors: Option<StageVectors>,
    /// The state being integrated over a tick (buffers kept between ticks).
    next_q: Vec<f64>,
    next_qdot: Vec<f64>,
    /// The Millard muscles' fibres (elastic tendons: a state, see [`fibers`]).
    fibers: fibers::Fibers,
}

impl Simulation {
    /// A simulation of `model` at its default pose, at rest, muscles relaxed, with MuJoCo's
    /// length calibration (its [`ArmModel`] built for it alone; people who share a model:
    /// [`Simulation::on`]).
    pub fn new(model: &Model, options: SimulationOptions) -> Result<Simulation, SimulationError> {
        let arm = ArmModel::new(model, options.path_model, options.muscle_law)?;
        Simulation::from_arm(Arc::new(arm), options)
    }

    /// A simulation with muscle parameters already derived (deriving them samples the paths at
    /// a few hundred poses; share one calibration between simulations of one model).
    pub fn with_calibration(model: &Model, paths: PathSet, calibration: MuscleCalibration, options: SimulationOptions) -> Result<Simulation, SimulationError> {
        let arm = ArmModel::with_calibration(model, paths, calibration, options.muscle_law)?;
        Simulation::from_arm(Arc::new(arm), options)
    }

    /// The state of one person on `arm` (its muscle law checked by the caller).
    fn from_arm(arm: Arc<ArmModel>, options: SimulationOptions) -> Result<Simulation, SimulationError> {
        if !(options.dt > 0.0 && options.dt.is_finite()) {
            return Err(SimulationError::BadInput(format!("time step {} s is not a positive number", options.dt)));
        }
        let q = arm.default_pose.clone();
        let n = q.len();
        let muscles = arm.paths.names().len();
        let kinematics = arm.paths.skeleton().new_state();
        let fitted_state = arm.fitted.as_ref().map(|f| f.new_state()).unwrap_or_default();
        let fitted_at = arm.fitted.as_ref().map(|f| (0..f.group_count()).map(|g| vec![f64::NAN; f.group_coordinates(g).len()]).collect()).unwrap_or_default();
        let mut simulation = Simulation {
            fitted_state,
            fitted_at,
            fitted_groups_due: Vec::new(),
            fitted_poses_stale: false,
            kinematics_at: vec![f64::NAN; n],
            results: vec![PathGeometry::default(); muscles],
            options,
            time: 0.0,
            qdot: vec![0.0; n],
            locked: vec![false; n],
            q,
            excitations: vec![0.0; muscles],
            activations: vec![0.0; muscles],
            loads: Vec::new(),
            kinematics,
            lengths: vec![0.0; muscles],
            muscle_speeds: vec![0.0; muscles],
            tensions: vec![0.0; muscles],
            tension_slopes: vec![(0.0, 0.0); muscles],
            spanned: Vec::with_capacity(n),
            implicit_slopes: vec![(0.0, 0.0); muscles],
            law_outputs: vec![(0.0, 0.0, 0.0); muscles],
            end_equations_deferred: false,
            taken_tensions: vec![0.0; muscles],
            muscle_torques: vec![0.0; n],
            muscle_stiffness: DMatrix::zeros(n, n),
            muscle_damping: DMatrix::zeros(n, n),
            applied_arms: MomentArms { free: n, values: vec![0.0; n * muscles] },
            path_glitches: vec![0; muscles],
            enabled: vec![true; muscles],
            saved_activations: vec![0.0; muscles],
            exact_at: vec![None; muscles],
            evaluations: 0,
            exact_evaluations: 0,
            refusals: vec![0; muscles],
            substeps: 0,
            tick_buffers: None,
            stage_vectors: None,
            exact_due: Vec::new(),
            exact_arms: Vec::new(),
            next_q: Vec::new(),
            next_qdot: Vec::new(),
            fibers: fibers::Fibers::new(arm.muscle_law, muscles, n),
            arm,
        };
        simulation.evaluate_muscles();
        simulation.equilibrate_muscles()?;
        Ok(simulation)
    }

    /// The settings.
    pub fn options(&self) -> &SimulationOptions {
        &self.options
    }

    /// Changes the settings (takes effect at the next tick).
    pub fn set_options(&mut self, options: SimulationOptions) {
        self.options = options;
    }

    /// The compiled paths (and, through them, the skeleton).
    pub fn paths(&self) -> &PathSet {
        &self.arm.paths
    }

    /// The skeleton.
    pub fn skeleton(&self) -> &Skeleton {
        self.arm.paths.skeleton()
    }

    /// The bodies' inertias.
    pub fn bodies(&self) -> &RigidBodies {
        &self.arm.bodies
    }

    /// The muscles' parameters.
    pub fn calibration(&self) -> &MuscleCalibration {
        &self.arm.calibration
    }

    /// Names of the free coordinates, in state order.
    pub fn coordinate_names(&self) -> &[String] {
        &self.arm.free_names
    }

    /// Ranges of the free coordinates (rad or m).
    pub fn coordinate_ranges(&self) -> &[[f64; 2]] {
        &self.arm.free_ranges
    }

    /// Names of the muscles, in model order.
    pub fn muscle_names(&self) -> &[String] {
        self.arm.paths.names()
    }

    /// Index of the free coordinate `name`.
    pub fn coordinate_index(&self, name: &str) -> Result<usize, SimulationError> {
        self.arm.free_names.iter().position(|n| n == name).ok_or_else(|| SimulationError::UnknownName { kind: "free coordinate", name: name.to_string() })
    }

    /// Index of the muscle `name`.
    pub fn muscle_index(&self, name: &str) -> Result<usize, SimulationError> {
        self.muscle_names().iter().position(|n| n == name).ok_or_else(|| SimulationError::UnknownName { kind: "muscle", name: name.to_string() })
    }

    /// Index of the body `name`.
    pub fn body_index(&self, name: &str) -> Result<usize, SimulationError> {
        self.skeleton().body_names().iter().position(|n| n == name).ok_or_else(|| SimulationError::UnknownName { kind: "body", name: name.to_string() })
    }

    /// Simulated time (s).
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Free coordinates (rad or m).
    pub fn coordinates(&self) -> &[f64] {
        &self.q
    }

    /// Free-coordinate speeds (rad/s or m/s).
    pub fn speeds(&self) -> &[f64] {
        &self.qdot
    }

    /// Sets the pose and speeds (free coordinates) and re-evaluates the muscles there (elastic
    /// tendons' fibres at equilibrium: [`Simulation::equilibrate_muscles`]).
    pub fn set_state(&mut self, q: &[f64], qdot: &[f64]) -> Result<(), SimulationError> {
        self.check_vector("coordinates", q, self.q.len())?;
        self.check_vector("speeds", qdot, self.q.len())?;
        self.q.copy_from_slice(q);
        self.qdot.copy_from_slice(qdot);
        self.exact_at.fill(None);
        self.evaluate_muscles();
        self.equilibrate_muscles()
    }

    /// Starts over: time 0, free coordinates `q` at rest, muscles relaxed (excitations and
    /// activations 0), no loads, and the path refresh's schedule from its beginning, so that a
    /// reset simulation gives the same numbers as a new one (locks and options are kept).
    pub fn reset(&mut self, q: &[f64]) -> Result<(), SimulationError> {
        self.check_vector("coordinates", q, self.q.len())?;
        self.time = 0.0;
        self.q.copy_from_slice(q);
        self.qdot.fill(0.0);
        self.excitations.fill(0.0);
        self.activations.fill(0.0);
        self.saved_activations.fill(0.0);
        self.loads.clear();
        self.exact_at.fill(None);
        self.refusals.fill(0);
        self.evaluations = 0;
        self.substeps = 0;
        self.applied_arms.values.fill(0.0);
        self.evaluate_muscles();
        self.equilibrate_muscles()
    }

    /// Holds free coordinate `index` at `value` (no motion) or releases it (`None`).
    pub fn lock(&mut self, index: usize, value: Option<f64>) -> Result<(), SimulationError> {
        if index >= self.q.len() {
            return Err(SimulationError::BadInput(format!("free coordinate {index} does not exist ({} free)", self.q.len())));
        }
        match value {
            Some(v) if v.is_finite() => {
                self.locked[index] = true;
                self.q[index] = v;
                self.qdot[index] = 0.0;
            }
            Some(v) => return Err(SimulationError::BadInput(format!("cannot lock `{}` at {v}", self.arm.free_names[index]))),
            None => self.locked[index] = false,
        }
        self.evaluate_muscles();
        Ok(())
    }

    /// Takes muscle `index` out of the model (`false`: its path is not evaluated and it applies
    /// no force, passive force included) or puts it back (`true`).
    pub fn set_muscle_enabled(&mut self, index: usize, enabled: bool) -> Result<(), SimulationError> {
        if index >= self.enabled.len() {
            return Err(SimulationError::BadInput(format!("muscle {index} does not exist ({} muscles)", self.enabled.len())));
        }
        self.enabled[index] = enabled;
        self.forget_fitted_poses();
        self.evaluate_muscles();
        Ok(())
    }

    /// Whether each muscle takes part.
    pub fn muscles_enabled(&self) -> &[bool] {
        &self.enabled
    }

    /// Whether each free coordinate is locked.
    pub fn locked(&self) -> &[bool] {
        &self.locked
    }

    /// Muscle excitations `u` in [0, 1].
    pub fn excitations(&self) -> &[f64] {
        &self.excitations
    }

    /// Sets the excitations (one per muscle; each must be finite, and is clamped to [0, 1]).
    pub fn set_excitations(&mut self, excitations: &[f64]) -> Result<(), SimulationError> {
        self.check_vector("excitations", excitations, self.excitations.len())?;
        for (u, &e) in self.excitations.iter_mut().zip(excitations) {
            *u = e.clamp(0.0, 1.0);
        }
        Ok(())
    }

    /// Muscle activations `a` in [0, 1].
    pub fn activations(&self) -> &[f64] {
        &self.activations
    }

    /// Sets the activations (each finite, clamped to [0, 1]) and re-evaluates the tensions.
    pub fn set_activations(&mut self, activations: &[f64]) -> Result<(), SimulationError> {
        self.check_vector("activations", activations, self.activations.len())?;
        for (a, &v) in self.activations.iter_mut().zip(activations) {
            *a = v.clamp(0.0, 1.0);
        }
        self.evaluate_muscles();
        Ok(())
    }

    /// The external loads acting from now on (replaces the previous ones).
    pub fn set_loads(&mut self, loads: Vec<ExternalLoad>) -> Result<(), SimulationError> {
        for load in &loads {
            if load.body >= self.kinematics.poses.len() {
                return Err(SimulationError::BadInput(format!("load on body {} of {}", load.body, self.kinematics.poses.len())));
            }
            let values = [load.point, load.force, load.torque];
            let spring_ok = load.spring.is_none_or(|(k, c)| k >= 0.0 && c >= 0.0 && k.is_finite() && c.is_finite());
            if !spring_ok || values.iter().any(|v| v.iter().any(|x| !x.is_finite())) {
                return Err(SimulationError::BadInput(format!("load on `{}` is not finite", self.skeleton().body_names()[load.body])));
            }
        }
        self.loads = loads;
        Ok(())
    }

    /// The external loads acting.
    pub fn loads(&self) -> &[ExternalLoad] {
        &self.loads
    }

    /// Musculotendon lengths (m) at the start of the last tick (or at the state last set; not
    /// updated while [`SimulationOptions::muscles`] is off).
    pub fn muscle_lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// Lengthening speeds (m/s), as [`Simulation::muscle_lengths`].
    pub fn muscle_speeds(&self) -> &[f64] {
        &self.muscle_speeds
    }

    /// Tensions (N, pulling positive), as [`Simulation::muscle_lengths`].
    pub fn muscle_forces(&self) -> &[f64] {
        &self.tensions
    }

    /// The path of muscle `index` as last evaluated exactly (nodes and length; with fitted
    /// paths, never: [`Simulation::exact_muscle_path`] evaluates it at the current pose).
    pub fn muscle_path(&self, index: usize) -> &PathGeometry {
        &self.results[index]
    }

    /// The muscles' summed generalized forces `Σ r·T` (N m, free coordinates) of the last tick.
    pub fn muscle_torques(&self) -> &[f64] {
        &self.muscle_torques
    }

    /// Body poses in ground at the current pose.
    pub fn body_poses(&self) -> &[Isometry3<f64>] {
        &self.kinematics.poses
    }

    /// The kinematic state (poses, Jacobians) at the current pose.
    pub fn kinematic_state(&self) -> &KinematicState {
        &self.kinematics
    }

    /// Per muscle, how many evaluations met a path discontinuity (see
    /// [`SimulationOptions::max_moment_arm`]).
    pub fn path_glitches(&self) -> &[usize] {
        &self.path_glitches
    }

    /// The moment arms (m) applied to muscle `index` in the last tick.
    pub fn moment_arms(&self, index: usize) -> &[f64] {
        &self.applied_arms[index]
    }

    /// The free coordinates at which muscle `index`'s path was last evaluated exactly (its
    /// length and moment arms are carried from there; see [`PathRefresh`]).
    pub fn path_reference(&self, index: usize) -> Option<&[f64]> {
        self.exact_at[index].as_ref().map(|(q, _)| &q[..])
    }

    /// Whether muscle `index` is being carried past a refused path jump (see
    /// [`SimulationOptions::max_length_jump`]).
    pub fn path_refused(&self, index: usize) -> bool {
        self.refusals[index] > 0
    }

    /// Exact path evaluations so far (see [`PathRefresh`]).
    pub fn exact_path_evaluations(&self) -> usize {
        self.exact_evaluations
    }

    /// Substeps the integrator took in the last tick.
    pub fn last_substeps(&self) -> usize {
        self.substeps
    }

    /// Kinetic plus gravitational potential energy (J) at the current state.
    pub fn mechanical_energy(&self) -> f64 {
        self.arm.bodies.kinetic_energy(&self.kinematics, &self.qdot) + self.arm.bodies.potential_energy(&self.kinematics)
    }

    /// Inverse dynamics at the current pose and speeds for accelerations `qddot`, with the
    /// current loads: `M q̈ + C + ∂V/∂q − Jᵀ f` (N m).
    pub fn inverse_dynamics(&self, qddot: &[f64]) -> Vec<f64> {
        crate::inverse_dynamics(self.skeleton(), &self.arm.bodies, &self.q, &self.qdot, qddot, &self.loads)
    }

    fn check_vector(&self, what: &str, values: &[f64], expected: usize) -> Result<(), SimulationError> {
        if values.len() != expected {
            return Err(SimulationError::BadInput(format!("{what}: {} values given, {expected} expected", values.len())));
        }
        if let Some(i) = values.iter().position(|v| !v.is_finite()) {
            return Err(SimulationError::BadInput(format!("{what}[{i}] is {}", values[i])));
        }
        Ok(())
    }

    /// The read-out kinematics at the current pose, unless they are already there.
    fn refresh_kinematics(&mut self) {
        if self.kinematics_at != self.q {
            self.arm.paths.skeleton().update(&self.q, &mut self.kinematics);
            self.kinematics_at.clone_from(&self.q);
        }
    }

    /// Paths, lengths, speeds, tensions and their generalized forces at the current state.
    fn evaluate_muscles(&mut self) {
        self.refresh_kinematics();
        self.muscle_torques.fill(0.0);
        if !self.options.muscles {
            // A passive skeleton: paths are not needed (lengths keep their last values).
            self.tensions.fill(0.0);
            self.linearize_muscles();
            return;
        }
        for (tension, &enabled) in self.tensions.iter_mut().zip(&self.enabled) {
            if !enabled {
                *tension = 0.0;
            }
        }
        // Muscles with a reliable fit first; the others (and all, without a fit) exactly.
        self.evaluate_fitted_muscles();
        self.evaluate_exact_muscles();
        self.predict_fibers();
        self.linearize_muscles();
    }

    /// One tick, the pipeline's last three stages in order: [`Simulation::advance_activations`]
    /// (Activation), [`Simulation::compute_muscle_forces`] (MuscleForce), and
    /// [`Simulation::integrate`] (Step). On divergence the state is left as it was before the
    /// tick and the error names the culprit.
    pub fn step(&mut self) -> Result<(), SimulationError> {
        self.advance_activations();
        self.compute_muscle_forces()?;
        self.integrate()
    }

    /// One tick of a person without a room, from the Control stage on: `controller`'s
    /// excitations for `target` (written into `excitations`, one per muscle), then
    /// [`Simulation::step`] (Activation, MuscleForce, Step; the loads set with
    /// [`Simulation::set_loads`] act as ExternalForce). A room's drivers run the same
    /// stages through `sinew_lab::Pipeline`.
    pub fn tick(&mut self, controller: &mut dyn crate::MuscleController, target: &crate::TargetFrame, excitations: &mut [f64]) -> Result<(), SimulationError> {
        controller.excite(self, target, excitations);
        self.set_excitations(excitations)?;
        self.step()
    }

    /// Activation stage: `a ← clamp(a + dt·ȧ(u, a), 0, 1)` for every muscle (remembering the
    /// activations before, for a divergence to restore).
    pub fn advance_activations(&mut self) {
        let dt = self.options.dt;
        self.saved_activations.clone_from(&self.activations);
        for (m, a) in self.activations.iter_mut().enumerate() {
            let dynamics = &self.arm.calibration.activation[m];
            let u = self.excitations[m];
            let rate = match self.options.activation {
                ActivationModel::MuJoCo => activation_rate(dynamics, u, *a),
                ActivationModel::Article => {
                    let tau = if u > *a { dynamics.tau_activation } else { dynamics.tau_deactivation };
                    (u - *a) / tau.max(1e-6)
                }
            };
            *a = (*a + dt * rate).clamp(0.0, 1.0);
        }
    }

    /// MuscleForce stage: paths, lengths, speeds and tensions at the current state, and their
    /// generalized forces. A non-finite tension stops the tick, naming the muscle.
    pub fn compute_muscle_forces(&mut self) -> Result<(), SimulationError> {
        self.evaluate_muscles();
        self.check_muscle_forces()
    }

    /// The end of the MuscleForce stage: a non-finite tension, or a fibre whose prediction
    /// failed, stops the tick with the activations as they were before it.
    fn check_muscle_forces(&mut self) -> Result<(), SimulationError> {
        if let Some(m) = self.tensions.iter().position(|t| !t.is_finite()) {
            self.activations.clone_from(&self.saved_activations);
            let fiber = self.fibers.lengths.get(m).map_or_else(String::new, |l| format!(", fibre length {l} m"));
            return Err(self.diverged(format!(
                "muscle `{}` tension is {} (length {} m, speed {} m/s{fiber})",
                self.muscle_names()[m],
                self.tensions[m],
                self.lengths[m],
                self.muscle_speeds[m]
            )));
        }
        if let Some(culprit) = self.fiber_prediction_error().map(str::to_string) {
            self.activations.clone_from(&self.saved_activations);
            return Err(self.diverged(culprit));
        }
        Ok(())
    }

    /// Step stage: the skeleton over `dt` under the muscle torques of the MuscleForce stage,
    /// the limit springs, gravity and the external loads.
    pub fn integrate(&mut self) -> Result<(), SimulationError> {
        let dt = self.options.dt;
        let n = self.q.len();
        // Every buffer of the tick is sized once and reused: a tick allocates nothing.
        let mut buffers = self.tick_buffers.take().unwrap_or_else(|| TickBuffers::new(self));
        buffers.stiffness.copy_from(&self.muscle_stiffness);
        buffers.damping.copy_from(&self.muscle_damping);
        for load in &self.loads {
            load.add_spring_linearization(&self.kinematics, &mut buffers.stiffness, &mut buffers.damping);
        }
        debug_assert_eq!(buffers.stiffness.nrows(), n);
        buffers.start_q.copy_from_slice(&self.q);
        buffers.start_v.copy_from_slice(&self.qdot);
        // The limit springs' force at the tick's start, held in the smooth forces like the
        // muscles' (the kick applies its change over the tick); not needed by a tick of
        // generalized-α steps, which take the springs whole in their solve.
        if self.options.limits && !self.options.integrator.balances_at_end(&self.qdot, dt) {
            self.refresh_kinematics();
            buffers.start_springs.linearize(&self.arm.limits, &self.kinematics);
        } else {
            buffers.start_springs.clear(n);
        }
        let (mut q, mut qdot) = (std::mem::take(&mut self.next_q), std::mem::take(&mut self.next_qdot));
        q.clone_from(&self.q);
        qdot.clone_from(&self.qdot);
        let mut stages = self.stage_vectors.take().unwrap_or_else(|| StageVectors::new(n));
        let mut dynamics = TickDynamics { simulation: &*self, buffers, explicit_dampers: false, deciding: None };
        let substeps = advance(self.options.integrator, &mut q, &mut qdot, dt, &mut stages, &mut dynamics);
        self.tick_buffers = Some(dynamics.buffers);
        self.stage_vectors = Some(stages);
        self.end_step(q, qdot, substeps)
    }

    /// The end of [`Simulation::integrate`] once the integrator has taken the state to `q`,
    /// `qdot` in `substeps` (`None`: the dynamics could not be evaluated): a diverged state is
    /// refused with its culprit, else it becomes the state (the old one kept as the next
    /// tick's buffers).
    fn end_step(&mut self, mut q: Vec<f64>, mut qdot: Vec<f64>, substeps: Option<usize>) -> Result<(), SimulationError> {
        let dt = self.options.dt;
        let culprit = match substeps {
            None => Some("the mass matrix is not positive definite (a singular pose)".to_string()),
            Some(_) => self.first_bad_coordinate(&q, &qdot).or_else(|| self.step_fibers(&q).err()),
        };
        if let Some(culprit) = culprit {
            (self.next_q, self.next_qdot) = (q, qdot);
            self.activations.clone_from(&self.saved_activations);
            return Err(self.diverged(culprit));
        }
        self.substeps = substeps.unwrap_or(0);
        // The new state in, the old one kept as next tick's buffers.
        std::mem::swap(&mut self.q, &mut q);
        std::mem::swap(&mut self.qdot, &mut qdot);
        self.take_stepped_fibers();
        (self.next_q, self.next_qdot) = (q, qdot);
        for i in 0..self.q.len() {
            if self.locked[i] {
                self.qdot[i] = 0.0;
            }
        }
        self.time += dt;
        // The equations of motion at the new state, where the next tick starts, and the
        // kinematics read out from them (unless people stepped together evaluate them for a
        // whole block, `together.rs`; until then the kinematics are marked stale).
        // The deferral holds for this tick only (set again for each by `step_together`).
        if !std::mem::take(&mut self.end_equations_deferred) {
            self.finish_tick_equations();
        }
        self.saved_activations.clone_from(&self.activations);
        Ok(())
    }

    /// The equations of motion at the current state, held for the next tick, and the kinematics
    /// read out from them.
    fn finish_tick_equations(&mut self) {
        let buffers = self.tick_buffers.as_mut().expect("a tick has run");
        buffers.equations.at(&self.arm, &self.q, &self.qdot, (&self.kinematics, &self.kinematics_at));
        self.read_out_kinematics();
    }

    /// The kinematics of the equations of motion held for the next tick (evaluated at the
    /// current state) as this person's.
    pub(super) fn read_out_kinematics(&mut self) {
        let buffers = self.tick_buffers.as_ref().expect("a tick has run");
        if !buffers.equations.kinematics_elsewhere() {
            tick::copy_kinematics(buffers.equations.state(), &mut self.kinematics);
        }
        self.kinematics_at.clone_from(&self.q);
    }

    /// Runs `ticks` ticks, stopping at the first error.
    pub fn run(&mut self, ticks: usize) -> Result<(), SimulationError> {
        for _ in 0..ticks {
            self.step()?;
        }
        Ok(())
    }

    fn diverged(&self, culprit: String) -> SimulationError {
        SimulationError::Diverged { time: self.time, culprit }
    }

    fn first_bad_coordinate(&self, q: &[f64], qdot: &[f64]) -> Option<String> {
        let describe = |i: usize| format!("coordinate `{}` (moving body `{}`)", self.arm.free_names[i], self.arm.free_bodies[i]);
        if let Some(i) = q.iter().position(|x| !x.is_finite()) {
            return Some(format!("{} became {}", describe(i), q[i]));
        }
        if let Some(i) = qdot.iter().position(|x| !x.is_finite() || x.abs() > self.options.max_speed) {
            return Some(format!("{} reached {:.1} rad/s, beyond the bound of {} rad/s", describe(i), qdot[i], self.options.max_speed));
        }
        None
    }

    /// The indices of the free coordinates that are not locked, into `out`.
    fn moving_into(&self, out: &mut Vec<usize>) {
        out.clear();
        out.extend((0..self.q.len()).filter(|&i| !self.locked[i]));
    }
}

/// Every muscle's moment arms in one array, muscle after muscle (`values[m · free + j]`, the
/// layout of [`sinew_path::fit::FittedState::moment_arms`], so that they copy in one go);
/// `arms[m]` is muscle `m`'s.
#[derive(Clone, Debug)]
pub(super) struct MomentArms {
    free: usize,
    values: Vec<f64>,
}

impl std::ops::Index<usize> for MomentArms {
    type Output = [f64];
    fn index(&self, m: usize) -> &[f64] {
        &self.values[m * self.free..(m + 1) * self.free]
    }
}

impl std::ops::IndexMut<usize> for MomentArms {
    fn index_mut(&mut self, m: usize) -> &mut [f64] {
        &mut self.values[m * self.free..(m + 1) * self.free]
    }
}
