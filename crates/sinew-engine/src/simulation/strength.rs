//! Isometric strength: the largest torque the muscles can hold about each free coordinate, in
//! each direction, at a pose (zero speed), as OpenSim users plot strength curves.
//!
//! For free coordinate `j` and muscle `i` with moment arm `r_ij` (m, `−∂l_i/∂q_j`), active force
//! at full activation `F_i = −gain(l_i, l̇ = 0)` and passive force `P_i = −bias(l_i)` (N, the
//! article's Eqs. 1-8 with a rigid tendon: the musculotendon length alone sets the fibre's):
//!
//! - `positive_j = Σ_{r_ij > 0} r_ij·F_i ≥ 0`: every muscle that turns `q_j` positive fully
//!   active, every other muscle at zero activation;
//! - `negative_j = Σ_{r_ij < 0} r_ij·F_i ≤ 0`: the same the other way (a negative number);
//! - `passive_j = Σ_i r_ij·P_i`: what the stretched muscles pull whatever their activation.
//!
//! The torque the muscles hold about `q_j` lies in `[negative_j + passive_j, positive_j +
//! passive_j]`; the active terms are given apart so a user can add the passive one or not.
//!
//! Two sources of moment arms: [`StrengthProbe`] takes the exact `−dL/dq` of OpenSim's wrapping
//! (the moment arms `sinew moment-arms` writes, OpenSim's true moment arms), and
//! [`Simulation::isometric_strength`] the ones a simulation applies (point forces along the
//! path, as OpenSim applies a tension: these differ from `−dL/dq` where an ellipsoid or torus
//! wrap is not stationary in its tangent points, by up to 1.9 N m on MoBL-ARMS, and more where
//! one muscle's two moment arms part by centimetres (near a wrap's branch switch, where
//! `−dL/dq` is steep: TMIN about shoulder_elv at 41.5°, −0.142 m against −0.001 m; SUP about
//! pro_sup above 20°); the `strength` test measures both).

use super::Simulation;
use crate::{MuscleCalibration, SimulationError};
use sinew_model::{KinematicState, Model};
use sinew_muscle::{bias, gain, MuscleParameters};
use sinew_path::{PathResult, PathSet};

/// The largest isometric torques the muscles can produce about one free coordinate (N m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct CoordinateStrength {
    /// Active torque turning the coordinate positive, muscles with a positive moment arm at
    /// full activation (≥ 0).
    pub positive: f64,
    /// Active torque turning the coordinate negative, muscles with a negative moment arm at
    /// full activation (≤ 0: a signed torque, not a magnitude).
    pub negative: f64,
    /// Torque of every muscle's passive force, acting whatever the activations.
    pub passive: f64,
}

/// A muscle's active force at full activation and zero speed, and its passive force (N, both ≥ 0)
/// at musculotendon `length` (m).
pub fn isometric_forces(parameters: &MuscleParameters, length: f64) -> (f64, f64) {
    (-gain(parameters, length, 0.0), -bias(parameters, length))
}

/// The strength about each of `coordinates` free coordinates, from every muscle's parameters,
/// length (m) and moment arms (m, one per free coordinate); see the module documentation.
pub fn isometric_strength<'a>(coordinates: usize, muscles: impl IntoIterator<Item = (&'a MuscleParameters, f64, &'a [f64])>) -> Vec<CoordinateStrength> {
    strength_of_forces(coordinates, muscles.into_iter().map(|(parameters, length, arms)| (isometric_forces(parameters, length), arms)))
}

/// [`isometric_strength`] from each muscle's `(active, passive)` isometric forces (N) and moment
/// arms (m).
fn strength_of_forces<'a>(coordinates: usize, muscles: impl IntoIterator<Item = ((f64, f64), &'a [f64])>) -> Vec<CoordinateStrength> {
    let mut strength = vec![CoordinateStrength::default(); coordinates];
    for ((active, passive), arms) in muscles {
        for (about, &arm) in strength.iter_mut().zip(arms) {
            let torque = arm * active;
            if arm > 0.0 {
                about.positive += torque;
            } else {
                about.negative += torque;
            }
            about.passive += arm * passive;
        }
    }
    strength
}

impl Simulation {
    /// The strength about each free coordinate at the current pose, taken at zero speed whatever
    /// the current speeds, from the lengths and moment arms the last MuscleForce stage (or
    /// [`Simulation::set_state`]) applied; disabled muscles pull nothing.
    pub fn isometric_strength(&self) -> Vec<CoordinateStrength> {
        let muscles = (0..self.lengths.len()).filter(|&m| self.enabled[m]).map(|m| (self.isometric_forces(m), &self.applied_arms[m]));
        strength_of_forces(self.q.len(), muscles)
    }

    /// Muscle `m`'s active force at full activation and zero speed and its passive force (N) at
    /// its current length (zero for a disabled muscle).
    pub fn isometric_forces(&self, m: usize) -> (f64, f64) {
        if !self.enabled[m] {
            return (0.0, 0.0);
        }
        self.law_components(m, self.lengths[m], 0.0)
    }
}

/// Strength at poses of one model, on OpenSim's exact wrapping with moment arms `−dL/dq`.
#[derive(Clone, Debug)]
pub struct StrengthProbe {
    paths: PathSet,
    calibration: MuscleCalibration,
    state: KinematicState,
    results: Vec<PathResult>,
}

impl StrengthProbe {
    /// A probe of `model` with the muscle parameters a [`Simulation::new`] of it uses.
    pub fn new(model: &Model) -> Result<StrengthProbe, SimulationError> {
        let paths = PathSet::new(model).map_err(|e| SimulationError::Model(e.to_string()))?;
        let calibration = MuscleCalibration::derive(model, &paths, crate::LengthCalibration::default())?;
        StrengthProbe::with_calibration(paths, calibration)
    }

    /// A probe with the paths compiled and the muscle parameters derived already.
    pub fn with_calibration(paths: PathSet, calibration: MuscleCalibration) -> Result<StrengthProbe, SimulationError> {
        if calibration.parameters.len() != paths.names().len() {
            return Err(SimulationError::BadInput(format!("calibration of {} muscles for a model of {}", calibration.parameters.len(), paths.names().len())));
        }
        let state = paths.skeleton().new_state();
        let results = paths.new_results();
        Ok(StrengthProbe { paths, calibration, state, results })
    }

    /// The compiled paths (muscle names, the skeleton and its free coordinates).
    pub fn paths(&self) -> &PathSet {
        &self.paths
    }

    /// The muscles' parameters.
    pub fn calibration(&self) -> &MuscleCalibration {
        &self.calibration
    }

    /// The strength about each free coordinate at pose `free` (rad or m, one value per free
    /// coordinate). A wrong count or a non-finite value is refused, and so is a pose where a
    /// muscle's path has no finite length or moment arm (naming the muscle).
    pub fn at(&mut self, free: &[f64]) -> Result<Vec<CoordinateStrength>, SimulationError> {
        let count = self.paths.skeleton().free_coordinates().len();
        if free.len() != count {
            return Err(SimulationError::BadInput(format!("pose: {} values given, {count} free coordinates expected", free.len())));
        }
        if let Some(j) = free.iter().position(|v| !v.is_finite()) {
            return Err(SimulationError::BadInput(format!("pose: free coordinate {j} is {}", free[j])));
        }
        self.paths.skeleton().update(free, &mut self.state);
        self.paths.evaluate_all(&self.state, &mut self.results);
        if let Some(m) = self.results.iter().position(|r| !r.length.is_finite() || r.moment_arms.iter().any(|a| !a.is_finite())) {
            return Err(SimulationError::Model(format!("muscle `{}` has no finite length or moment arm at this pose", self.paths.names()[m])));
        }
        let muscles = self.calibration.parameters.iter().zip(&self.results).map(|(p, r)| (p, r.length, r.moment_arms.as_slice()));
        Ok(isometric_strength(count, muscles))
    }

    /// Muscle `m`'s path at the last pose of [`StrengthProbe::at`]: length (m), moment arms `−dL/dq`.
    pub fn path(&self, m: usize) -> &PathResult {
        &self.results[m]
    }

    /// Muscle `m`'s active force at full activation and zero speed and its passive force (N) at
    /// the last pose of [`StrengthProbe::at`].
    pub fn isometric_forces(&self, m: usize) -> (f64, f64) {
        isometric_forces(&self.calibration.parameters[m], self.results[m].length)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A muscle at its optimal length: `L = 1`, active force `F0`, no passive force.
    fn parameters(peak: f64) -> MuscleParameters {
        MuscleParameters {
            range: [0.75, 1.05],
            force: peak,
            scale: 200.0,
            lmin: 0.5,
            lmax: 1.6,
            vmax: 1.5,
            fpmax: 1.3,
            fvmax: 1.2,
            length_range: [0.1, 0.13],
            acc0: 1.0,
        }
    }

    #[test]
    fn each_direction_sums_its_own_muscles() {
        // Optimal length: L0 = 0.03/0.3 = 0.1 m, L = 0.75 + (l − 0.1)/0.1 = 1 at l = 0.125 m.
        let (flexor, extensor) = (parameters(1000.0), parameters(500.0));
        let (flexor_arms, extensor_arms) = ([0.04, 0.0], [-0.02, 0.01]);
        let muscles = [(&flexor, 0.125, &flexor_arms[..]), (&extensor, 0.125, &extensor_arms[..])];
        let strength = isometric_strength(2, muscles);
        // Closed form: 0.04 m · 1000 N and −0.02 m · 500 N about the first coordinate; only the
        // extensor turns the second, 0.01 m · 500 N. Exact in binary up to one rounding.
        assert!((strength[0].positive - 40.0).abs() < 1e-12, "{strength:?}");
        assert!((strength[0].negative + 10.0).abs() < 1e-12, "{strength:?}");
        assert!((strength[1].positive - 5.0).abs() < 1e-12 && strength[1].negative == 0.0, "{strength:?}");
        assert!(strength.iter().all(|s| s.passive == 0.0), "{strength:?}");
    }

    #[test]
    fn a_stretched_muscle_adds_its_passive_torque() {
        // l = 0.16 m: L = 0.75 + 0.06/0.1 = 1.35, beyond (1 + 1.6)/2 = 1.3, where the passive
        // curve is linear, FP = fpmax·(0.5 + (1.35 − 1.3)/0.3), and the active curve's last
        // piece gives FL = 0.5·((1.6 − 1.35)/0.3)².
        let muscle = parameters(1000.0);
        let arms = [0.03];
        let strength = isometric_strength(1, [(&muscle, 0.16, &arms[..])]);
        let passive = 1000.0 * 1.3 * (0.5 + 0.05 / 0.3);
        let active = 1000.0 * 0.5 * (0.25f64 / 0.3).powi(2);
        assert!((strength[0].passive - 0.03 * passive).abs() < 1e-9, "{strength:?}");
        assert!((strength[0].positive - 0.03 * active).abs() < 1e-9, "{strength:?}");
    }
}
