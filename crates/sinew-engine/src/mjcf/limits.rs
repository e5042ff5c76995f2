//! Joint limits as MuJoCo 4.0 treats them: soft one-sided constraints solved with the
//! accelerations (MuJoCo's `mjCNSTR_LIMIT_JOINT` rows and its convex constraint problem).
//!
//! A limited joint `c` whose distance to a limit, `dist = q_c − lower` or `upper − q_c`, is
//! below its `margin` gives a row with Jacobian `J` (`±dq_c/dq_free` on the free coordinate it
//! follows), reference acceleration `aref = −B·(J·q̇) − K·imp·(dist − margin)` and
//! regularisation `R = (1 − imp)/imp · dof_invweight0`, where `imp` is `solimplimit`'s
//! impedance at `|dist − margin|` and, from `solreflimit = (τ, ζ)`, `K = 1/(d_w² τ² ζ²)`,
//! `B = 2/(d_w τ)` (`τ` at least two time steps, MuJoCo's `refsafe`). The accelerations
//! minimise `½(q̈ − q̈₀)ᵀ M (q̈ − q̈₀) + Σ ½ R⁻¹ (J q̈ − aref)²` over the rows where
//! `J q̈ < aref` (MuJoCo's Newton solver converges to this minimiser); the constraint force is
//! `Jᵀ f`, `f = −R⁻¹ (J q̈ − aref)`. Each row touches one free coordinate, so the problem's
//! Hessian is `M` plus a diagonal, and an active-set iteration finds its minimiser.

use sinew_dynamics::cholesky;
use sinew_mjcf::MjcfModel;
use sinew_model::KinematicState;

/// The model's limited joints, compiled.
#[derive(Clone, Debug, Default)]
pub(super) struct JointLimits {
    limits: Vec<Limit>,
}

#[derive(Clone, Copy, Debug)]
struct Limit {
    coordinate: usize,
    range: [f64; 2],
    solref: [f64; 2],
    solimp: [f64; 5],
    margin: f64,
    /// MuJoCo's `dof_invweight0` of the joint.
    inverse_weight: f64,
}

/// One active limit row.
#[derive(Clone, Copy, Debug, Default)]
pub(super) struct Row {
    /// Which limit: the coordinate, and whether it is the upper one.
    key: (usize, bool),
    /// The free coordinate it acts on.
    free: usize,
    /// `J` on that coordinate.
    jacobian: f64,
    aref: f64,
    /// `1/R`.
    stiffness: f64,
}

/// Buffers of [`JointLimits::solve`], kept between steps.
#[derive(Clone, Debug, Default)]
pub(super) struct LimitBuffers {
    pub(super) rows: Vec<Row>,
    active: Vec<bool>,
    /// The rows active at the last solve (its warm start, as MuJoCo's solver warm-starts).
    previous: Vec<(usize, bool)>,
    hessian: nalgebra::DMatrix<f64>,
    rhs: Vec<f64>,
    acceleration: Vec<f64>,
    factor: Vec<f64>,
}

/// Most active-set iterations (each a Cholesky solve); MyoArm's steps take one to three.
const ITERATIONS: usize = 30;

impl JointLimits {
    /// The limited joints of `model`, with MuJoCo's `dof_invweight0` (one per coordinate).
    pub(super) fn new(model: &MjcfModel, inverse_weights: &[f64]) -> JointLimits {
        let limits = model
            .joints
            .iter()
            .enumerate()
            .filter(|(_, j)| j.limited)
            .map(|(c, j)| Limit {
                coordinate: c,
                range: model.model.coordinates[c].range,
                solref: j.limit_solref,
                solimp: j.limit_solimp,
                margin: j.margin,
                inverse_weight: inverse_weights[c],
            })
            .collect();
        JointLimits { limits }
    }

    /// The active rows at `state` (speeds `v`, time step `h`) into `rows`.
    pub(super) fn rows(&self, state: &KinematicState, v: &[f64], h: f64, rows: &mut Vec<Row>) {
        rows.clear();
        for l in &self.limits {
            let Some((free, slope)) = state.dependence[l.coordinate] else { continue };
            let q = state.q[l.coordinate];
            for (dist, sign, upper) in [(q - l.range[0], 1.0, false), (l.range[1] - q, -1.0, true)] {
                if dist >= l.margin {
                    continue;
                }
                let jacobian = sign * slope;
                let (k, b, imp) = softness(l, dist - l.margin, h);
                rows.push(Row {
                    key: (l.coordinate, upper),
                    free,
                    jacobian,
                    aref: -b * jacobian * v[free] - k * imp * (dist - l.margin),
                    stiffness: imp / ((1.0 - imp) * l.inverse_weight).max(sinew_muscle::MIN_VALUE),
                });
            }
        }
    }

    /// The constraint forces `Jᵀ f` (added to `force`) of the rows in `buffers` for mass matrix
    /// `mass` and smooth forces `smooth` (`M q̈₀ = smooth`) on the coordinates `moving`; `false`
    /// when a solve fails.
    pub(super) fn solve(mass: &nalgebra::DMatrix<f64>, smooth: &[f64], moving: &[usize], buffers: &mut LimitBuffers, force: &mut [f64]) -> bool {
        let LimitBuffers { rows, active, previous, hessian, rhs, acceleration, factor } = buffers;
        if rows.is_empty() {
            previous.clear();
            return true;
        }
        let n = smooth.len();
        acceleration.resize(n, 0.0);
        // Start from the last solve's active rows (none: the unconstrained accelerations). The
        // minimiser is unique (the problem is strictly convex), and a set whose solution has
        // every active row pushing and every other row satisfied is it.
        active.clear();
        active.extend(rows.iter().map(|r| previous.contains(&r.key)));
        for _ in 0..ITERATIONS {
            hessian.clone_from(mass);
            rhs.clear();
            rhs.extend_from_slice(smooth);
            for (r, _) in rows.iter().zip(active.iter()).filter(|(_, &a)| a) {
                hessian[(r.free, r.free)] += r.stiffness * r.jacobian * r.jacobian;
                rhs[r.free] += r.stiffness * r.jacobian * r.aref;
            }
            if !cholesky::solve_subset(hessian, moving, rhs, acceleration, factor) {
                return false;
            }
            let mut changed = false;
            for (r, a) in rows.iter().zip(active.iter_mut()) {
                let now = r.jacobian * acceleration[r.free] < r.aref;
                changed |= now != *a;
                *a = now;
            }
            if !changed {
                break;
            }
        }
        debug_assert_eq!(force.len(), n);
        previous.clear();
        for (r, _) in rows.iter().zip(active.iter()).filter(|(_, &a)| a) {
            force[r.free] -= r.stiffness * (r.jacobian * acceleration[r.free] - r.aref) * r.jacobian;
            previous.push(r.key);
        }
        true
    }
}

/// `(K, B, imp)` of a limit at signed distance `x` past its margin (MuJoCo's
/// `mj_makeImpedance` with `refsafe`).
fn softness(l: &Limit, x: f64, h: f64) -> (f64, f64, f64) {
    const MIN_IMP: f64 = 0.0001;
    const MAX_IMP: f64 = 0.9999;
    let [d0, dw, width, mid, power] = l.solimp;
    let (d0, dw) = (d0.clamp(MIN_IMP, MAX_IMP), dw.clamp(MIN_IMP, MAX_IMP));
    let imp = if d0 == dw || width <= sinew_muscle::MIN_VALUE {
        0.5 * (d0 + dw)
    } else {
        let x = (x.abs() / width).min(1.0);
        let y = if x >= 1.0 {
            1.0
        } else if x <= 0.0 {
            0.0
        } else if power == 1.0 {
            x
        } else if x <= mid {
            x.powf(power) / mid.powf(power - 1.0)
        } else {
            1.0 - (1.0 - x).powf(power) / (1.0 - mid).powf(power - 1.0)
        };
        d0 + y * (dw - d0)
    };
    let [a, b] = l.solref;
    let (k, damping) = if a > 0.0 {
        let timeconst = a.max(2.0 * h);
        (1.0 / (dw * dw * timeconst * timeconst * b * b).max(sinew_muscle::MIN_VALUE), 2.0 / (dw * timeconst).max(sinew_muscle::MIN_VALUE))
    } else {
        (-a / (dw * dw), -b / dw)
    };
    (k, damping, imp)
}
