//! Static optimisation at a given state, once: the muscle activations that make given
//! generalized forces at least effort, with the muscle law and moment arms the simulation has at
//! its current state. It is what computed muscle control solves each tick (its step 3, see
//! [`crate::ComputedMuscleControl`]), without the tick's activation bounds or its inverse
//! dynamics, for comparisons with OpenSim's `StaticOptimization`, which solves the same
//! criterion pose by pose.

use super::Simulation;
use nalgebra::DMatrix;
use sinew_control::{SoError, SoProblem, SoSolution, StaticOptimization};

/// What a one-off static optimisation takes besides the generalized forces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StaticOptimizationSettings {
    /// `[lo, hi]`, the bounds of every enabled muscle's activation (a disabled muscle's are 0).
    pub activation_bounds: [f64; 2],
    /// `ρ` (N m) of the reserve actuator on every free coordinate: its cost is `(r/ρ)²`, against
    /// a muscle's `a²`.
    pub residual_scale: f64,
    /// Whether the muscles' passive forces count towards the generalized forces (computed muscle
    /// control counts them; OpenSim's `StaticOptimization` overrides each muscle's force with
    /// `a·F^a` and so leaves them out).
    pub passive: bool,
}

impl Default for StaticOptimizationSettings {
    /// Activations in `[0, 1]`, ρ = 0.01 N m (computed muscle control's default), passive forces
    /// counted.
    fn default() -> Self {
        StaticOptimizationSettings { activation_bounds: [0.0, 1.0], residual_scale: 0.01, passive: true }
    }
}

/// The problem's matrices at a state: `arms[(j, i)] = r_ji F_i^a` (N m per unit activation) and
/// the passive forces' generalized forces `Σ_i r_ji F_i^p` (N m).
#[derive(Clone, Debug, PartialEq)]
pub struct MuscleTorqueMap {
    /// Free coordinates × muscles: the generalized force of each muscle at unit activation
    /// (zero rows for locked coordinates).
    pub arms: DMatrix<f64>,
    /// Per free coordinate, the muscles' passive generalized force (0 on locked coordinates).
    pub passive: Vec<f64>,
}

impl Simulation {
    /// The muscles' generalized forces at the current state, per unit activation and passive
    /// ([`Simulation::force_components`] times [`Simulation::moment_arms`]).
    pub fn muscle_torque_map(&self) -> MuscleTorqueMap {
        let (n, m) = (self.q.len(), self.results.len());
        let mut map = MuscleTorqueMap { arms: DMatrix::zeros(n, m), passive: vec![0.0; n] };
        for i in 0..m {
            let (active, passive) = self.force_components(i);
            let arms = self.moment_arms(i);
            for j in (0..n).filter(|&j| !self.locked[j]) {
                map.arms[(j, i)] = arms[j] * active;
                map.passive[j] += arms[j] * passive;
            }
        }
        map
    }

    /// Static optimisation at the current state: `min Σ aᵢ² + Σ (r_j/ρ)²` subject to
    /// `Σᵢ r_ji (F_i^a aᵢ + F_i^p) + r_j = τ_j` (the passive term only with
    /// [`StaticOptimizationSettings::passive`]) and `aᵢ` within the bounds, for the generalized
    /// forces `tau` (N m, one per free coordinate; ignored on locked ones). The residuals `r`
    /// are reserve actuators, reported in the solution, not applied.
    pub fn static_optimization(&self, tau: &[f64], settings: &StaticOptimizationSettings) -> Result<SoSolution, SoError> {
        let (n, m) = (self.q.len(), self.results.len());
        if tau.len() != n {
            return Err(SoError::DimensionMismatch { input: "target", found: tau.len(), expected: n, coordinates: n, muscles: m });
        }
        let map = self.muscle_torque_map();
        let target: Vec<f64> = (0..n).map(|j| if self.locked[j] { 0.0 } else { tau[j] - if settings.passive { map.passive[j] } else { 0.0 } }).collect();
        let [lo, hi] = settings.activation_bounds;
        let lower: Vec<f64> = (0..m).map(|i| if self.enabled[i] { lo } else { 0.0 }).collect();
        let upper: Vec<f64> = (0..m).map(|i| if self.enabled[i] { hi } else { 0.0 }).collect();
        let weights = vec![1.0; m];
        let scale = vec![settings.residual_scale; n];
        let problem = SoProblem { arms: &map.arms, target: &target, lower: &lower, upper: &upper, weights: &weights, residual_scale: &scale };
        let mut solution = SoSolution::default();
        StaticOptimization::new(m, n).solve(&problem, &mut solution)?;
        Ok(solution)
    }
}
