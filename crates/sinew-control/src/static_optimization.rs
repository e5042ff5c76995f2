//! Static optimisation, the inner solve of a computed-muscle controller: once per tick, the
//! muscle activations that produce the desired joint torques at least effort.
//!
//! # The problem
//!
//! For `n` muscles and `m` coordinates, with `A[j,i]` the torque about coordinate `j` of muscle
//! `i` per unit activation (moment arm × force per unit activation, N·m) and `b_j` the torque
//! the muscles must supply (desired minus passive, N·m):
//!
//! ```text
//! minimise    Σ_i w_i a_i²  +  Σ_j (r_j / ρ_j)²
//! subject to  Σ_i A[j,i] a_i + r_j = b_j      for every coordinate j
//!             lo_i ≤ a_i ≤ hi_i               for every muscle i
//! ```
//!
//! `r_j` is a reserve ("residual") actuator on coordinate `j`, penalised by a small scale `ρ_j`
//! (N·m), so the problem is feasible whatever `b` is. Eliminating `r = b − A a`, with
//! `W = diag(w)` and `P = diag(1/ρ²)`,
//!
//! ```text
//! f(a) = aᵀ (W + AᵀPA) a − 2 bᵀPA a + bᵀPb,     lo ≤ a ≤ hi,
//! ```
//!
//! a strictly convex quadratic (`W` is positive definite) over a box: one minimiser `a*`,
//! characterised by the KKT conditions on the gradient `g = ½∇f = W a − Aᵀ y`, `y = P (b − A a)`:
//! `g_i = 0` where `lo_i < a_i < hi_i`, `g_i ≥ 0` where `a_i = lo_i`, `g_i ≤ 0` where `a_i = hi_i`.
//! (`y_j = r_j/ρ_j²` is the multiplier of coordinate `j`'s torque balance.)
//!
//! # The method
//!
//! A primal active-set method. Every muscle is either *free* or held at one of its bounds (the
//! working set); the iterate `a` is always within the box. One iteration minimises `f` over the
//! free muscles with the held ones fixed. On the free set `F` that is the linear system
//! `(W_F + A_FᵀPA_F) a_F = A_FᵀP c`, `c = b − Σ_{i∉F} A_i a_i`, of the size of `F` (up to 50);
//! but its solution is `a_F = W_F⁻¹ A_Fᵀ y` with `y` the solution of the `m × m` system
//!
//! ```text
//! (P⁻¹ + A_F W_F⁻¹ A_Fᵀ) y = c,        P⁻¹ = diag(ρ²)
//! ```
//!
//! (the Woodbury identity; from stationarity `W_F a_F = A_Fᵀ y` and `y = P (c − A_F a_F)`). Its
//! matrix is symmetric positive definite for any `A` — a zero row of `A` (a locked or unspanned
//! coordinate) leaves `ρ_j²` on its diagonal — so a Cholesky factorisation solves it. One Newton
//! step of iterative refinement follows, on the gradient `g_F` recomputed from the residual
//! `r = c − A_F a_F` itself (`δa_F = −H_F⁻¹ g_F`, Woodbury again, the same factor): with small
//! `ρ` the multiplier `y = r/ρ²` magnifies the rounding of the `m × m` solve, and this brings the
//! free muscles' gradients back to the rounding of `r`. Forming it costs `O(|F|·m²)`, the rest `O(n·m + m³)`.
//!
//! Two phases use that subproblem. Phase 1, block principal pivoting (Júdice & Pires): a muscle
//! is infeasible when it is free and its subproblem value leaves the box, or held and its
//! gradient pushes it off its bound; all infeasible muscles swap at once (held at the bound
//! crossed, or freed), and when none is infeasible the point is a KKT point, the answer. It
//! needs few steps when the muscles are weakly coupled, but may cycle otherwise, so it runs only
//! (up to 10 steps) while the number of infeasible muscles falls.
//!
//! Phase 2, from phase 1's point, is the primal active-set method, which is guaranteed to end: a
//! ratio test — if the way from `a` to the subproblem's minimiser leaves the box, `a` goes as far
//! as it can and the muscle that blocks is held at its bound; otherwise `a` moves to the
//! minimiser, where `y` is the true multiplier, and the held muscle whose bound pushes the wrong
//! way the most (beyond a relative tolerance) is freed; if none does, `a` satisfies KKT. Each
//! iteration lowers `f` or changes the working set without raising it, so no working set recurs
//! (barring degenerate ties) and the method ends in finitely many steps; an iteration cap backs
//! that up (see [`SoError::NotConverged`]). Its steps change one hold at a time, so there `c`
//! and `M` are updated by rank one (`O(m²)`) instead of rebuilt and the refinement is skipped;
//! a step that reaches the minimiser is redone from freshly built ones, refined, before its
//! multipliers are trusted, so the answer is as accurate either way.
//!
//! A muscle whose bounds are equal is fixed there and never freed.
//!
//! A cold solve starts with every muscle free (its first step is the unconstrained minimiser).
//! A warm solve — every solve after the first with the same sizes, until
//! [`StaticOptimization::reset`] — starts from the previous working set and activations
//! (clipped into the new box): when successive ticks change little, the first subproblem is
//! already the answer and the solve is one iteration.
//!
//! All buffers live in [`StaticOptimization`]; a solve allocates only when the problem's sizes
//! differ from the previous solve's (or from those given to [`StaticOptimization::new`]), or
//! when the lengths of the [`SoSolution`]'s vectors are not yet the problem's.

use nalgebra::DMatrix;
use thiserror::Error;

/// One tick's static-optimisation problem (see the [module docs](self) for the math).
#[derive(Clone, Copy, Debug)]
pub struct SoProblem<'a> {
    /// `A`, coordinates × muscles: `A[j,i]` is the torque about coordinate `j` of muscle `i` at
    /// unit activation (moment arm × force per unit activation, N·m). A row of zeros is allowed.
    pub arms: &'a DMatrix<f64>,
    /// `b`, one per coordinate: the torque the muscles and reserves must produce (N·m).
    pub target: &'a [f64],
    /// `lo`, one per muscle: the least activation reachable this tick.
    pub lower: &'a [f64],
    /// `hi`, one per muscle: the greatest activation reachable this tick (`lower ≤ upper`).
    pub upper: &'a [f64],
    /// `w`, one per muscle, positive: the cost of muscle `i`'s activation, `w_i a_i²`.
    pub weights: &'a [f64],
    /// `ρ`, one per coordinate, positive (N·m): the cost of a reserve torque is `(r_j/ρ_j)²`.
    pub residual_scale: &'a [f64],
}

/// A solution: written by [`StaticOptimization::solve`], which sizes its vectors.
#[derive(Clone, Debug, Default)]
pub struct SoSolution {
    /// `a`, one per muscle, within `[lower, upper]`.
    pub activations: Vec<f64>,
    /// `r = b − A a`, one per coordinate: the reserve torques (N·m).
    pub residuals: Vec<f64>,
}

/// What a solve took.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SoStats {
    /// Subproblems solved (each one `m × m` factorisation); 1 when a warm start was already right.
    pub iterations: usize,
    /// Muscles at one of their bounds at the solution (those with equal bounds included).
    pub active_bounds: usize,
}

/// Why a solve failed. Input errors are found before anything is changed: the solver's warm
/// start and the [`SoSolution`] are left as they were.
#[derive(Error, Debug, Clone, PartialEq)]
pub enum SoError {
    /// An input slice's length is not the number of muscles or coordinates of `arms`.
    #[error("`{input}` has {found} entries, expected {expected} (arms is {coordinates} coordinates × {muscles} muscles)")]
    DimensionMismatch {
        /// The field of [`SoProblem`].
        input: &'static str,
        /// Its length.
        found: usize,
        /// The length it should have.
        expected: usize,
        /// `arms.nrows()`.
        coordinates: usize,
        /// `arms.ncols()`.
        muscles: usize,
    },
    /// An entry of `arms` is NaN or infinite.
    #[error("arms[{coordinate}, {muscle}] is {value}")]
    NonFiniteArm {
        /// Its row.
        coordinate: usize,
        /// Its column.
        muscle: usize,
        /// The value.
        value: f64,
    },
    /// An entry of `target`, `lower`, `upper`, `weights` or `residual_scale` is NaN or infinite.
    #[error("`{input}`[{index}] is {value}")]
    NonFinite {
        /// The field of [`SoProblem`].
        input: &'static str,
        /// The entry.
        index: usize,
        /// The value.
        value: f64,
    },
    /// A muscle's lower bound exceeds its upper bound.
    #[error("muscle {muscle}: lower bound {lower} > upper bound {upper}")]
    InvertedBounds {
        /// The muscle.
        muscle: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// A weight is not positive (or so small that its reciprocal overflows).
    #[error("weights[{muscle}] = {value} is not positive (with a finite reciprocal)")]
    NonPositiveWeight {
        /// The muscle.
        muscle: usize,
        /// The weight.
        value: f64,
    },
    /// A residual scale is not positive (or so small that `1/ρ²` overflows).
    #[error("residual_scale[{coordinate}] = {value} is not positive (with a finite 1/ρ²)")]
    NonPositiveResidualScale {
        /// The coordinate.
        coordinate: usize,
        /// The scale.
        value: f64,
    },
    /// The iteration cap ([`StaticOptimization::set_max_iterations`]) was reached before the KKT
    /// conditions held. The [`SoSolution`] holds the last iterate, which is within the bounds,
    /// finite, and no worse than the start, with its true residuals; the warm start is kept.
    #[error("no KKT point after {iterations} iterations (the solution holds the last iterate)")]
    NotConverged {
        /// Iterations done.
        iterations: usize,
    },
    /// The reduced system lost positive definiteness or produced a non-finite value, which
    /// finite inputs of extreme magnitude (products overflowing) can cause. The [`SoSolution`]
    /// holds the last (finite, within-bounds) iterate; the warm start is forgotten.
    #[error("numerical breakdown at iteration {iterations} (inputs of extreme magnitude?)")]
    Numerical {
        /// The iteration at which it happened.
        iterations: usize,
    },
}

/// Where a muscle is in the working set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Hold {
    /// Free: set by the subproblem.
    Free,
    /// Held at its lower bound.
    Lower,
    /// Held at its upper bound.
    Upper,
    /// Equal bounds: held, never freed.
    Fixed,
}

/// Phase-1 (block-pivoting) steps before the primal active-set method takes over.
const PIVOTING_STEPS: usize = 10;

/// The static-optimisation solver: its workspace and warm-start state. See the
/// [module docs](self) for the problem and the method.
#[derive(Clone, Debug)]
pub struct StaticOptimization {
    muscles: usize,
    coordinates: usize,
    max_iterations: usize,
    tolerance: f64,
    /// Whether `hold` and `activations` are a previous solve's (warm start).
    warm: bool,
    hold: Vec<Hold>,
    activations: Vec<f64>,
    /// The subproblem's minimiser on the free muscles.
    trial: Vec<f64>,
    inverse_weights: Vec<f64>,
    /// Muscles freed in this solve that blocked at once: not freed again this solve.
    stuck: Vec<bool>,
    /// `c`.
    rhs: Vec<f64>,
    /// `A_F W_F⁻¹ g_F`, then `M⁻¹` of it (the refinement).
    work: Vec<f64>,
    /// `W_F⁻¹ g_F` (the refinement).
    gradient: Vec<f64>,
    /// `1/ρ²`.
    inverse_scale2: Vec<f64>,
    /// `y`.
    multipliers: Vec<f64>,
    /// `P⁻¹ + A_F W_F⁻¹ A_Fᵀ` (lower triangle, row-major m × m) and its Cholesky factor.
    reduced: Vec<f64>,
    factor: Vec<f64>,
}

impl StaticOptimization {
    /// The default relative tolerance on the held muscles' gradients (see
    /// [`StaticOptimization::set_tolerance`]).
    pub const DEFAULT_TOLERANCE: f64 = 1e-11;

    /// A solver with its buffers sized for `muscles` and `coordinates` (a problem of other sizes
    /// is still solved: the buffers are resized then).
    pub fn new(muscles: usize, coordinates: usize) -> StaticOptimization {
        let mut solver = StaticOptimization {
            muscles: 0,
            coordinates: 0,
            max_iterations: 0,
            tolerance: Self::DEFAULT_TOLERANCE,
            warm: false,
            hold: Vec::new(),
            activations: Vec::new(),
            trial: Vec::new(),
            inverse_weights: Vec::new(),
            stuck: Vec::new(),
            rhs: Vec::new(),
            work: Vec::new(),
            gradient: Vec::new(),
            inverse_scale2: Vec::new(),
            multipliers: Vec::new(),
            reduced: Vec::new(),
            factor: Vec::new(),
        };
        solver.resize(muscles, coordinates);
        solver
    }

    /// The iteration cap (subproblems solved, both phases): by default `4·muscles + 20`; a cold
    /// solve of 50 × 7 took at most 90 in the tests, a warm one usually 1 (see
    /// [`SoError::NotConverged`]). Reset to the default when the sizes change.
    pub fn max_iterations(&self) -> usize {
        self.max_iterations
    }

    /// Sets the iteration cap (at least 1) until the sizes change.
    pub fn set_max_iterations(&mut self, cap: usize) {
        self.max_iterations = cap.max(1);
    }

    /// Sets the relative tolerance on the held muscles' gradients: muscle `i` held at a bound is
    /// freed when its gradient pushes off the bound by more than `tolerance · (w_i|a_i| +
    /// Σ_j |A[j,i] y_j|)` (the size of the terms it is the difference of). Default
    /// [`StaticOptimization::DEFAULT_TOLERANCE`]; the free muscles' gradients are zero to
    /// rounding whatever it is.
    pub fn set_tolerance(&mut self, tolerance: f64) {
        self.tolerance = tolerance.abs();
    }

    /// Forgets the warm start: the next solve is cold.
    pub fn reset(&mut self) {
        self.warm = false;
    }

    fn resize(&mut self, muscles: usize, coordinates: usize) {
        self.muscles = muscles;
        self.coordinates = coordinates;
        self.max_iterations = 4 * muscles + 20;
        self.warm = false;
        self.hold.resize(muscles, Hold::Free);
        self.activations.resize(muscles, 0.0);
        self.trial.resize(muscles, 0.0);
        self.inverse_weights.resize(muscles, 0.0);
        self.stuck.resize(muscles, false);
        self.rhs.resize(coordinates, 0.0);
        self.work.resize(coordinates, 0.0);
        self.gradient.resize(muscles, 0.0);
        self.inverse_scale2.resize(coordinates, 0.0);
        self.multipliers.resize(coordinates, 0.0);
        self.reduced.resize(coordinates * coordinates, 0.0);
        self.factor.resize(coordinates * coordinates, 0.0);
    }

    /// Solves the problem; `out.activations` (len muscles) and `out.residuals` (len
    /// coordinates) are written.
    ///
    /// On success `out` is the minimiser, satisfying the KKT conditions to rounding (the held
    /// muscles' gradients to the relative tolerance of
    /// [`StaticOptimization::set_tolerance`]), and `out.residuals` is `b − A a` computed from
    /// it. On [`SoError::NotConverged`] or [`SoError::Numerical`] `out` holds the last iterate;
    /// on an input error `out` is untouched. Never panics, never writes a NaN.
    pub fn solve(&mut self, problem: &SoProblem<'_>, out: &mut SoSolution) -> Result<SoStats, SoError> {
        validate(problem)?;
        let (m, n) = problem.arms.shape();
        if n != self.muscles || m != self.coordinates {
            self.resize(n, m);
        }
        out.activations.resize(n, 0.0);
        out.residuals.resize(m, 0.0);
        for (inverse, w) in self.inverse_weights.iter_mut().zip(problem.weights) {
            *inverse = 1.0 / w;
        }
        for (inverse, rho) in self.inverse_scale2.iter_mut().zip(problem.residual_scale) {
            *inverse = 1.0 / (rho * rho);
        }
        self.stuck.fill(false);

        let result = self.iterate(problem);
        // Whatever happened the iterate is finite and within the bounds (see `iterate`); after
        // a breakdown its working set is not worth starting from.
        self.warm = !matches!(result, Err(SoError::Numerical { .. }));
        out.activations.copy_from_slice(&self.activations);
        residuals(problem, &self.activations, &mut out.residuals);
        let iterations = result?;
        let active_bounds = (0..n).filter(|&i| out.activations[i] == problem.lower[i] || out.activations[i] == problem.upper[i]).count();
        Ok(SoStats { iterations, active_bounds })
    }

    /// The active-set iterations from the warm or cold start; the number of subproblems solved.
    fn iterate(&mut self, problem: &SoProblem<'_>) -> Result<usize, SoError> {
        let (lo, hi) = (problem.lower, problem.upper);
        let mut iterations = 0;
        if self.warm {
            for i in 0..self.muscles {
                let (h, a) = if lo[i] == hi[i] {
                    (Hold::Fixed, lo[i])
                } else {
                    match self.hold[i] {
                        Hold::Lower => (Hold::Lower, lo[i]),
                        Hold::Upper => (Hold::Upper, hi[i]),
                        // A muscle fixed last tick whose bounds now differ starts free.
                        Hold::Free | Hold::Fixed => (Hold::Free, self.activations[i].clamp(lo[i], hi[i])),
                    }
                };
                self.hold[i] = h;
                self.activations[i] = a;
            }
        } else {
            // Cold: every muscle free but the fixed ones.
            for i in 0..self.muscles {
                self.hold[i] = if lo[i] == hi[i] { Hold::Fixed } else { Hold::Free };
                self.activations[i] = lo[i];
            }
        }

        // Phase 1: block principal pivoting (Júdice & Pires). A muscle is infeasible when it is
        // free and its subproblem value leaves the box, or held and its gradient pushes it off
        // its bound; every infeasible muscle swaps (held at the bound it crossed, or freed) at
        // once. None infeasible: a KKT point, the answer. This is fast when H is near diagonal
        // (reachable targets) but can cycle when the reserves couple the muscles strongly, so it
        // runs only while the number of infeasible muscles falls; phase 2 takes over then.
        let mut fewest = usize::MAX;
        for _ in 0..PIVOTING_STEPS {
            if iterations >= self.max_iterations {
                return Err(SoError::NotConverged { iterations });
            }
            iterations += 1;
            if let Err(()) = self.subproblem(problem) {
                return Err(SoError::Numerical { iterations });
            }
            let mut infeasible = 0;
            for i in 0..self.muscles {
                let bad = match self.hold[i] {
                    Hold::Free => self.trial[i] < lo[i] || self.trial[i] > hi[i],
                    Hold::Lower | Hold::Upper => self.pushes_off(i, problem) > 0.0,
                    Hold::Fixed => false,
                };
                infeasible += usize::from(bad);
            }
            if infeasible == 0 {
                for i in 0..self.muscles {
                    if self.hold[i] == Hold::Free {
                        self.activations[i] = self.trial[i];
                    }
                }
                return Ok(iterations);
            }
            let swap = infeasible < fewest;
            fewest = fewest.min(infeasible);
            for i in 0..self.muscles {
                match self.hold[i] {
                    Hold::Free => {
                        let t = self.trial[i];
                        if t < lo[i] && swap {
                            (self.hold[i], self.activations[i]) = (Hold::Lower, lo[i]);
                        } else if t > hi[i] && swap {
                            (self.hold[i], self.activations[i]) = (Hold::Upper, hi[i]);
                        } else {
                            self.activations[i] = t.clamp(lo[i], hi[i]);
                        }
                    }
                    // Freed where it is (at its bound): `activations` stays feasible.
                    Hold::Lower | Hold::Upper if swap && self.pushes_off(i, problem) > 0.0 => self.hold[i] = Hold::Free,
                    _ => {}
                }
            }
            if !swap {
                break;
            }
        }

        // Phase 2: the primal active-set method from phase 1's (feasible) point. Its steps
        // change one hold at a time, so `c` and `M` are updated by rank one rather than
        // rebuilt, and the refinement is skipped, while the step is blocked; a step that is not
        // is redone from a fresh `c` and `M` with refinement (`exact`) before the multipliers
        // are trusted, so the answer is as accurate as phase 1's.
        let mut just_freed: Option<usize> = None;
        self.assemble(problem);
        let mut exact = true;
        loop {
            if iterations >= self.max_iterations {
                return Err(SoError::NotConverged { iterations });
            }
            iterations += 1;
            if self.solve_reduced(problem, exact).is_err() {
                if exact {
                    return Err(SoError::Numerical { iterations });
                }
                // The updated M lost definiteness to rounding: rebuild it.
                self.assemble(problem);
                exact = true;
                continue;
            }

            // Ratio test along a → trial.
            let mut alpha = 1.0;
            let mut block: Option<(usize, Hold)> = None;
            for i in 0..self.muscles {
                if self.hold[i] != Hold::Free {
                    continue;
                }
                let (a, p) = (self.activations[i], self.trial[i] - self.activations[i]);
                if p < 0.0 {
                    let t = (lo[i] - a) / p;
                    if t < alpha {
                        alpha = t.max(0.0);
                        block = Some((i, Hold::Lower));
                    }
                } else if p > 0.0 {
                    let t = (hi[i] - a) / p;
                    if t < alpha {
                        alpha = t.max(0.0);
                        block = Some((i, Hold::Upper));
                    }
                }
            }

            if let Some((k, side)) = block {
                if just_freed == Some(k) && alpha == 0.0 {
                    // Freed on a gradient that rounding made look wrong-signed: it blocks at once.
                    // Hold it again and do not free it again this solve.
                    self.stuck[k] = true;
                } else {
                    for i in 0..self.muscles {
                        if self.hold[i] == Hold::Free {
                            let a = self.activations[i];
                            self.activations[i] = (a + alpha * (self.trial[i] - a)).clamp(lo[i], hi[i]);
                        }
                    }
                }
                self.hold[k] = side;
                self.activations[k] = if side == Hold::Lower { lo[k] } else { hi[k] };
                self.toggle(problem, k, false);
                exact = false;
                just_freed = None;
                continue;
            }
            if !exact {
                self.assemble(problem);
                exact = true;
                continue;
            }

            // The subproblem's minimiser is within the box: move there; `y` is its multiplier.
            for i in 0..self.muscles {
                if self.hold[i] == Hold::Free {
                    self.activations[i] = self.trial[i].clamp(lo[i], hi[i]);
                }
            }
            let mut worst: Option<(usize, f64)> = None;
            for i in 0..self.muscles {
                if matches!(self.hold[i], Hold::Lower | Hold::Upper) && !self.stuck[i] {
                    let excess = self.pushes_off(i, problem);
                    if excess > 0.0 && worst.is_none_or(|(_, v)| excess > v) {
                        worst = Some((i, excess));
                    }
                }
            }
            match worst {
                None => return Ok(iterations),
                Some((k, _)) => {
                    self.hold[k] = Hold::Free;
                    self.toggle(problem, k, true);
                    exact = false;
                    just_freed = Some(k);
                }
            }
        }
    }

    /// How far held muscle `i`'s gradient `g_i = w_i a_i − A_iᵀ y` (with `y` in `multipliers`)
    /// pushes it off its bound beyond the tolerance: positive when it should be freed (at the
    /// lower bound `g_i < 0`, at the upper `g_i > 0`), the excess over `tolerance · (w_i|a_i| +
    /// Σ_j |A[j,i] y_j|)`.
    fn pushes_off(&self, i: usize, problem: &SoProblem<'_>) -> f64 {
        let m = self.coordinates;
        let sign = if self.hold[i] == Hold::Lower { 1.0 } else { -1.0 };
        let column = &problem.arms.as_slice()[i * m..(i + 1) * m];
        let (mut dot, mut size) = (0.0, 0.0);
        for (a, y) in column.iter().zip(&self.multipliers) {
            dot += a * y;
            size += (a * y).abs();
        }
        let wa = problem.weights[i] * self.activations[i];
        -sign * (wa - dot) - self.tolerance * (wa.abs() + size)
    }

    /// Minimises over the free muscles with the others held: `y` into `multipliers`, the free
    /// muscles' `W_F⁻¹ A_Fᵀ y` into `trial`. `Err` if the reduced matrix is not numerically
    /// positive definite or a value is not finite.
    fn subproblem(&mut self, problem: &SoProblem<'_>) -> Result<(), ()> {
        self.assemble(problem);
        self.solve_reduced(problem, true)
    }

    /// `c = b − Σ_held A_i a_i` into `rhs` and `M = diag(ρ²) + Σ_free A_i A_iᵀ / w_i` (lower
    /// triangle) into `reduced`, from scratch.
    fn assemble(&mut self, problem: &SoProblem<'_>) {
        let m = self.coordinates;
        let arms = problem.arms.as_slice();
        self.rhs.copy_from_slice(problem.target);
        self.reduced.fill(0.0);
        for j in 0..m {
            self.reduced[j * m + j] = problem.residual_scale[j] * problem.residual_scale[j];
        }
        for i in 0..self.muscles {
            let column = &arms[i * m..(i + 1) * m];
            if self.hold[i] == Hold::Free {
                rank_one(&mut self.reduced, column, self.inverse_weights[i], m);
            } else {
                let a = self.activations[i];
                for (cj, aj) in self.rhs.iter_mut().zip(column) {
                    *cj -= aj * a;
                }
            }
        }
    }

    /// Updates `rhs` and `reduced` for muscle `i` freed (`freed`) or held (at its current
    /// activation): `M ± A_i A_iᵀ / w_i`, `c ± A_i a_i`.
    fn toggle(&mut self, problem: &SoProblem<'_>, i: usize, freed: bool) {
        let m = self.coordinates;
        let column = &problem.arms.as_slice()[i * m..(i + 1) * m];
        let sign = if freed { 1.0 } else { -1.0 };
        rank_one(&mut self.reduced, column, sign * self.inverse_weights[i], m);
        let a = sign * self.activations[i];
        for (cj, aj) in self.rhs.iter_mut().zip(column) {
            *cj += aj * a;
        }
    }

    /// Solves the subproblem whose `c` and `M` are in `rhs` and `reduced`: `y` into
    /// `multipliers`, the free muscles' `W_F⁻¹ A_Fᵀ y` into `trial`, refined when `refine`.
    fn solve_reduced(&mut self, problem: &SoProblem<'_>, refine: bool) -> Result<(), ()> {
        let m = self.coordinates;
        let arms = problem.arms.as_slice();
        cholesky(&self.reduced, &mut self.factor, m)?;
        self.multipliers.copy_from_slice(&self.rhs);
        cholesky_solve(&self.factor, &mut self.multipliers, m);
        if !self.multipliers.iter().all(|y| y.is_finite()) {
            return Err(());
        }
        for i in 0..self.muscles {
            if self.hold[i] == Hold::Free {
                let column = &arms[i * m..(i + 1) * m];
                self.trial[i] = dot(column, &self.multipliers) * self.inverse_weights[i];
            }
        }
        if !refine {
            return Ok(());
        }
        // One step of iterative refinement in the muscles' space. With small ρ, y = r/ρ² is
        // sensitive: M y = c solved to rounding (relative to |M||y|) leaves the true residual
        // r = c − A_F a_F wrong by that rounding, magnified by 1/ρ² in the gradient. So: the
        // gradient g_F = W_F a_F − A_Fᵀ P r at the trial point, from r computed directly, and
        // the Newton correction a_F −= H_F⁻¹ g_F, by Woodbury
        // H_F⁻¹ g = W_F⁻¹ g − W_F⁻¹ A_Fᵀ M⁻¹ A_F W_F⁻¹ g.
        self.free_residual(arms);
        self.work.fill(0.0);
        for i in 0..self.muscles {
            if self.hold[i] == Hold::Free {
                let column = &arms[i * m..(i + 1) * m];
                let scaled = self.inverse_weights[i] * (problem.weights[i] * self.trial[i] - dot(column, &self.multipliers));
                self.gradient[i] = scaled;
                for (v, a) in self.work.iter_mut().zip(column) {
                    *v += a * scaled;
                }
            }
        }
        cholesky_solve(&self.factor, &mut self.work, m);
        for i in 0..self.muscles {
            if self.hold[i] == Hold::Free {
                let column = &arms[i * m..(i + 1) * m];
                let t = self.trial[i] - (self.gradient[i] - self.inverse_weights[i] * dot(column, &self.work));
                if !t.is_finite() {
                    return Err(());
                }
                self.trial[i] = t;
            }
        }
        // y = P r at the refined trial point: the multipliers the held muscles are tested with.
        self.free_residual(arms);
        Ok(())
    }

    /// `y = P (c − Σ_free A_i trial_i)` into `multipliers` (`c` in `rhs`).
    fn free_residual(&mut self, arms: &[f64]) {
        let m = self.coordinates;
        self.multipliers.copy_from_slice(&self.rhs);
        for i in 0..self.muscles {
            if self.hold[i] == Hold::Free {
                let t = self.trial[i];
                for (y, a) in self.multipliers.iter_mut().zip(&arms[i * m..(i + 1) * m]) {
                    *y -= a * t;
                }
            }
        }
        for (y, p) in self.multipliers.iter_mut().zip(&self.inverse_scale2) {
            *y *= p;
        }
    }
}

/// `M += s · a aᵀ` on the lower triangle (row-major `m × m`).
fn rank_one(matrix: &mut [f64], a: &[f64], s: f64, m: usize) {
    for j in 0..m {
        let t = a[j] * s;
        for (mjk, ak) in matrix[j * m..j * m + j + 1].iter_mut().zip(a) {
            *mjk += t * ak;
        }
    }
}

/// `Σ_k x_k y_k`.
fn dot(x: &[f64], y: &[f64]) -> f64 {
    x.iter().zip(y).map(|(a, b)| a * b).sum()
}

/// `r = b − A a`.
fn residuals(problem: &SoProblem<'_>, activations: &[f64], out: &mut [f64]) {
    let m = problem.arms.nrows();
    out.copy_from_slice(problem.target);
    for (column, a) in problem.arms.as_slice().chunks_exact(m.max(1)).zip(activations) {
        for (r, aj) in out.iter_mut().zip(column) {
            *r -= aj * a;
        }
    }
}

/// The Cholesky factor `L` (lower triangle, row-major) of the symmetric `m × m` matrix whose
/// lower triangle is in `matrix`. `Err` unless every pivot is positive and finite.
fn cholesky(matrix: &[f64], factor: &mut [f64], m: usize) -> Result<(), ()> {
    for j in 0..m {
        for k in 0..=j {
            let mut s = matrix[j * m + k];
            for l in 0..k {
                s -= factor[j * m + l] * factor[k * m + l];
            }
            if k == j {
                if !(s > 0.0 && s.is_finite()) {
                    return Err(());
                }
                factor[j * m + j] = s.sqrt();
            } else {
                factor[j * m + k] = s / factor[k * m + k];
            }
        }
    }
    Ok(())
}

/// Solves `L Lᵀ x = v` in place.
fn cholesky_solve(factor: &[f64], v: &mut [f64], m: usize) {
    for j in 0..m {
        let mut s = v[j];
        for k in 0..j {
            s -= factor[j * m + k] * v[k];
        }
        v[j] = s / factor[j * m + j];
    }
    for j in (0..m).rev() {
        let mut s = v[j];
        for k in j + 1..m {
            s -= factor[k * m + j] * v[k];
        }
        v[j] = s / factor[j * m + j];
    }
}

/// Checks the problem's sizes and values, naming the first bad entry.
fn validate(problem: &SoProblem<'_>) -> Result<(), SoError> {
    let (coordinates, muscles) = problem.arms.shape();
    let lengths = [
        ("target", problem.target.len(), coordinates),
        ("lower", problem.lower.len(), muscles),
        ("upper", problem.upper.len(), muscles),
        ("weights", problem.weights.len(), muscles),
        ("residual_scale", problem.residual_scale.len(), coordinates),
    ];
    for (input, found, expected) in lengths {
        if found != expected {
            return Err(SoError::DimensionMismatch { input, found, expected, coordinates, muscles });
        }
    }
    for muscle in 0..muscles {
        for coordinate in 0..coordinates {
            let value = problem.arms[(coordinate, muscle)];
            if !value.is_finite() {
                return Err(SoError::NonFiniteArm { coordinate, muscle, value });
            }
        }
    }
    let slices = [
        ("target", problem.target),
        ("lower", problem.lower),
        ("upper", problem.upper),
        ("weights", problem.weights),
        ("residual_scale", problem.residual_scale),
    ];
    for (input, values) in slices {
        if let Some((index, &value)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(SoError::NonFinite { input, index, value });
        }
    }
    for muscle in 0..muscles {
        let (lower, upper) = (problem.lower[muscle], problem.upper[muscle]);
        if lower > upper {
            return Err(SoError::InvertedBounds { muscle, lower, upper });
        }
        let value = problem.weights[muscle];
        if !(value > 0.0 && (1.0 / value).is_finite()) {
            return Err(SoError::NonPositiveWeight { muscle, value });
        }
    }
    for (coordinate, &value) in problem.residual_scale.iter().enumerate() {
        if !(value > 0.0 && value * value > 0.0 && (1.0 / (value * value)).is_finite()) {
            return Err(SoError::NonPositiveResidualScale { coordinate, value });
        }
    }
    Ok(())
}
