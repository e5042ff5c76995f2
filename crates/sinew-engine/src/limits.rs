//! Coordinate-limit springs: OpenSim's `CoordinateLimitForce`.

use sinew_model::{KinematicState, Model};

/// The model's coordinate-limit forces, compiled.
///
/// For a coordinate `q` with speed `q̇`, OpenSim's force is
/// `f = −k_up·s_up·(q − q_up) + k_low·s_low·(q_low − q) − c·q̇·(s_up + s_low)`, where the
/// stiffnesses ramp in over the transition width `w` by SimTK's quintic step
/// `s(x) = x³(10 − 15x + 6x²)`, `x = (q − q_up)/w` above the upper limit and `(q_low − q)/w`
/// below the lower one (0 inside the range, 1 a full width beyond it). A force on a coupled
/// coordinate reaches the free coordinate it follows through `dq/dq_free`.
#[derive(Clone, Debug, Default)]
pub struct LimitForces {
    limits: Vec<CompiledLimit>,
}

#[derive(Clone, Debug)]
struct CompiledLimit {
    coordinate: usize,
    upper_stiffness: f64,
    upper_limit: f64,
    lower_stiffness: f64,
    lower_limit: f64,
    damping: f64,
    transition: f64,
}

/// SimTK's smooth step from 0 at `x ≤ 0` to 1 at `x ≥ 1`, zero first and second derivatives at
/// both ends.
#[inline(always)]
fn quintic_step(x: f64) -> f64 {
    let x = x.clamp(0.0, 1.0);
    x * x * x * (10.0 + x * (6.0 * x - 15.0))
}

/// The derivative of [`quintic_step`].
#[inline(always)]
fn quintic_step_slope(x: f64) -> f64 {
    if x <= 0.0 || x >= 1.0 {
        return 0.0;
    }
    30.0 * x * x * (1.0 - x) * (1.0 - x)
}

/// The limit forces' generalized forces and their diagonal stiffness and damping in the free
/// coordinates, for an integrator that treats them implicitly.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct LimitLinearization {
    /// Generalized forces (N m).
    pub forces: Vec<f64>,
    /// `∂τ_j/∂q_j` from the springs (≤ 0).
    pub stiffness: Vec<f64>,
    /// `∂τ_j/∂q̇_j` (≤ 0).
    pub damping: Vec<f64>,
}

impl LimitForces {
    /// The limit forces of `model`; an error naming the force when one names a coordinate the
    /// model lacks.
    pub fn new(model: &Model) -> Result<LimitForces, String> {
        let limits = model
            .coordinate_limit_forces
            .iter()
            .map(|f| {
                let coordinate = model
                    .coordinate_index(&f.coordinate)
                    .ok_or_else(|| format!("limit force `{}` names coordinate `{}`, which the model lacks", f.name, f.coordinate))?;
                Ok(CompiledLimit {
                    coordinate,
                    upper_stiffness: f.upper_stiffness,
                    upper_limit: f.upper_limit,
                    lower_stiffness: f.lower_stiffness,
                    lower_limit: f.lower_limit,
                    damping: f.damping,
                    transition: f.transition.max(f64::MIN_POSITIVE),
                })
            })
            .collect::<Result<_, String>>()?;
        Ok(LimitForces { limits })
    }

    /// The number of limit forces.
    pub fn len(&self) -> usize {
        self.limits.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.limits.is_empty()
    }

    /// Force (N m or N) of limit `index` on its coordinate at value `q` and speed `qdot`.
    #[inline]
    pub fn force(&self, index: usize, q: f64, qdot: f64) -> f64 {
        let l = &self.limits[index];
        let up = quintic_step((q - l.upper_limit) / l.transition);
        let low = quintic_step((l.lower_limit - q) / l.transition);
        -l.upper_stiffness * up * (q - l.upper_limit) + l.lower_stiffness * low * (l.lower_limit - q) - l.damping * qdot * (up + low)
    }

    /// The generalized forces with their stiffness and damping, at `state` and `speeds`
    /// (free coordinates). A force on a coupled coordinate `c = f(q_j)` contributes
    /// `s·f_c`, `s²·∂f_c/∂q_c`, `s²·∂f_c/∂q̇_c` with `s = dq_c/dq_j`.
    pub fn linearize(&self, state: &KinematicState, speeds: &[f64], out: &mut LimitLinearization) {
        self.linearize_coordinates(&state.q, &state.dependence, speeds, out);
    }

    /// [`LimitForces::linearize`] from all coordinates' values `q` and each coordinate's
    /// dependence on a free one (as in [`KinematicState`]), without the body poses.
    pub fn linearize_coordinates(&self, q: &[f64], dependence: &[Option<(usize, f64)>], speeds: &[f64], out: &mut LimitLinearization) {
        let n = speeds.len();
        for v in [&mut out.forces, &mut out.stiffness, &mut out.damping] {
            v.clear();
            v.resize(n, 0.0);
        }
        for (index, l) in self.limits.iter().enumerate() {
            let Some((free, slope)) = dependence[l.coordinate] else {
                continue;
            };
            let (force, stiffness, damping) = self.linearized(index, q[l.coordinate], slope, speeds[free]);
            out.forces[free] += force;
            out.stiffness[free] += stiffness;
            out.damping[free] -= damping;
        }
    }

    /// [`LimitForces::linearize_coordinates`] for `L` people at once (lane `i` is person `i`):
    /// `q[c]` every coordinate's values, `slopes[c]` its `dq_c/dq_free` (the free coordinate
    /// it follows, `columns[c]`, the same for every person of one skeleton; `None`: it follows
    /// none), `speeds[j]` the free speeds; into `forces`, `stiffness`, `damping` (one lane set
    /// per free coordinate, cleared first). Each lane's numbers are the single person's bit for
    /// bit (the same operations, in the same order).
    #[inline(always)]
    pub fn linearize_lanes<const L: usize>(
        &self,
        q: &[[f64; L]],
        columns: &[Option<usize>],
        slopes: &[[f64; L]],
        speeds: &[[f64; L]],
        [forces, stiffness, damping]: [&mut [[f64; L]]; 3],
    ) {
        for out in [&mut *forces, &mut *stiffness, &mut *damping] {
            out.fill([0.0; L]);
        }
        for (index, l) in self.limits.iter().enumerate() {
            let Some(free) = columns[l.coordinate] else {
                continue;
            };
            for i in 0..L {
                let (force, spring, damper) = self.linearized(index, q[l.coordinate][i], slopes[l.coordinate][i], speeds[free][i]);
                forces[free][i] += force;
                stiffness[free][i] += spring;
                damping[free][i] -= damper;
            }
        }
    }

    /// Limit `index`'s share of a free coordinate's force, stiffness and (to subtract)
    /// damping, its coordinate at `q` following the free one at `slope`, which moves at
    /// `speed`.
    #[inline(always)]
    fn linearized(&self, index: usize, q: f64, slope: f64, speed: f64) -> (f64, f64, f64) {
        let l = &self.limits[index];
        let qdot = slope * speed;
        let (x, y) = ((q - l.upper_limit) / l.transition, (l.lower_limit - q) / l.transition);
        let (up, low) = (quintic_step(x), quintic_step(y));
        let (up_slope, low_slope) = (quintic_step_slope(x) / l.transition, quintic_step_slope(y) / l.transition);
        let spring = -l.upper_stiffness * (up + up_slope * (q - l.upper_limit)) - l.lower_stiffness * (low + low_slope * (l.lower_limit - q));
        (slope * self.force(index, q, qdot), slope * slope * spring.min(0.0), slope * slope * l.damping * (up + low))
    }

    /// The dampers' part of [`LimitLinearization::damping`] alone, `∂τ_j/∂q̇_j ≤ 0` per free
    /// coordinate, into `out` (cleared and resized to `free`): from all coordinates' values `q`
    /// and `dependence` as in [`LimitForces::linearize_coordinates`], skipping the limits
    /// without damping. The dampers' generalized force is `out[j]·q̇_j`.
    pub fn damping_coordinates(&self, q: &[f64], dependence: &[Option<(usize, f64)>], free: usize, out: &mut Vec<f64>) {
        out.clear();
        out.resize(free, 0.0);
        for l in self.limits.iter().filter(|l| l.damping != 0.0) {
            let Some((j, slope)) = dependence[l.coordinate] else {
                continue;
            };
            let q = q[l.coordinate];
            let steps = quintic_step((q - l.upper_limit) / l.transition) + quintic_step((l.lower_limit - q) / l.transition);
            out[j] -= slope * slope * l.damping * steps;
        }
    }

    /// Adds every limit's generalized force in the free coordinates to `tau`, at `state` with
    /// free-coordinate speeds `speeds`.
    pub fn add_generalized_forces(&self, state: &KinematicState, speeds: &[f64], tau: &mut [f64]) {
        for (index, limit) in self.limits.iter().enumerate() {
            let Some((free, slope)) = state.dependence[limit.coordinate] else {
                continue; // a coordinate that cannot move
            };
            let q = state.q[limit.coordinate];
            let qdot = slope * speeds[free];
            tau[free] += slope * self.force(index, q, qdot);
        }
    }
}
