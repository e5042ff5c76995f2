//! The static-optimisation solver against an independent QP solver (Clarabel, an interior-point
//! method, on the un-eliminated problem with the reserves as variables), against closed forms,
//! warm against cold, with a locked coordinate, on bad input, and for allocations.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT::NonnegativeConeT, SupportedConeT::ZeroConeT};
use nalgebra::DMatrix;
use sinew_control::{SoError, SoProblem, SoSolution, StaticOptimization};
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

// ---------------------------------------------------------------------------------------------
// Allocation counting (per thread, so tests running in parallel do not see each other's).

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> usize {
    ALLOCATIONS.with(|c| c.get())
}

// ---------------------------------------------------------------------------------------------
// Random problems.

/// SplitMix64: a small, well-mixed, reproducible generator (no dependency needed).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }
}

/// An owned problem.
#[derive(Clone)]
struct Owned {
    arms: DMatrix<f64>,
    target: Vec<f64>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    weights: Vec<f64>,
    residual_scale: Vec<f64>,
}

impl Owned {
    fn problem(&self) -> SoProblem<'_> {
        SoProblem {
            arms: &self.arms,
            target: &self.target,
            lower: &self.lower,
            upper: &self.upper,
            weights: &self.weights,
            residual_scale: &self.residual_scale,
        }
    }
}

/// A moment-arm-like problem: each muscle crosses about half the coordinates (one in ten none:
/// a zero column) with arms of 2-30 mm of either sign and a maximal force of 100-2000 N; one
/// problem in five has a zero row; bounds are what activation can reach in a tick from a random
/// activation (a window of half-width 0.005-1 clipped to [0, 1], one muscle in twenty with equal
/// bounds); weights 0.2-5; reserve scales log-uniform in 0.01-1 N·m. Half the targets are
/// reachable (the torques of activations within the bounds), half are not (up to ±300 N·m).
fn random_problem(rng: &mut Rng, muscles: usize, coordinates: usize, reachable: bool) -> Owned {
    let mut arms = DMatrix::zeros(coordinates, muscles);
    for i in 0..muscles {
        if rng.chance(0.1) {
            continue;
        }
        let force = rng.uniform(100.0, 2000.0);
        for j in 0..coordinates {
            if rng.chance(0.5) {
                let arm = rng.uniform(0.002, 0.03) * if rng.chance(0.5) { 1.0 } else { -1.0 };
                arms[(j, i)] = arm * force;
            }
        }
    }
    if rng.chance(0.2) {
        let j = (rng.next() % coordinates as u64) as usize;
        arms.row_mut(j).fill(0.0);
    }
    let (mut lower, mut upper) = (vec![0.0; muscles], vec![0.0; muscles]);
    for i in 0..muscles {
        let now = rng.unit();
        if rng.chance(0.05) {
            lower[i] = now;
            upper[i] = now;
        } else {
            let half = rng.uniform(0.005, 1.0);
            lower[i] = (now - half).max(0.0);
            upper[i] = (now + half).min(1.0);
        }
    }
    let weights = (0..muscles).map(|_| rng.uniform(0.2, 5.0)).collect();
    let residual_scale = (0..coordinates).map(|_| 10f64.powf(rng.uniform(-2.0, 0.0))).collect();
    let target = if reachable {
        let a: Vec<f64> = (0..muscles).map(|i| rng.uniform(lower[i], upper[i])).collect();
        (0..coordinates).map(|j| (0..muscles).map(|i| arms[(j, i)] * a[i]).sum()).collect()
    } else {
        (0..coordinates).map(|_| rng.uniform(-300.0, 300.0)).collect()
    };
    Owned { arms, target, lower, upper, weights, residual_scale }
}

/// `f(a) = Σ w a² + Σ ((b − A a)/ρ)²`.
fn objective(p: &Owned, a: &[f64]) -> f64 {
    let effort: f64 = p.weights.iter().zip(a).map(|(w, a)| w * a * a).sum();
    let reserve: f64 = (0..p.target.len())
        .map(|j| {
            let r = p.target[j] - (0..a.len()).map(|i| p.arms[(j, i)] * a[i]).sum::<f64>();
            (r / p.residual_scale[j]).powi(2)
        })
        .sum();
    effort + reserve
}

/// The largest KKT violation of `out`, relative to the size of the terms the gradient
/// `g_i = w_i a_i − Σ_j A[j,i] (b_j − Σ_k A[j,k] a_k)/ρ_j²` is the difference of:
/// `w_i|a_i| + Σ_j |A[j,i]| (|b_j| + Σ_k |A[j,k] a_k|)/ρ_j²` (rounding in `b − A a` alone makes
/// the gradient uncertain by about 1e-16 of that). Also checks the bounds and `r = b − A a`.
fn kkt_violation(p: &Owned, out: &SoSolution) -> f64 {
    let (m, n) = p.arms.shape();
    let a = &out.activations;
    let mut worst: f64 = 0.0;
    let mut y = vec![0.0; m];
    let mut size_y = vec![0.0; m];
    for j in 0..m {
        let ax: f64 = (0..n).map(|i| p.arms[(j, i)] * a[i]).sum();
        let r = p.target[j] - ax;
        assert!((out.residuals[j] - r).abs() <= 1e-12 * (1.0 + p.target[j].abs()), "residual {j}");
        let rho2 = p.residual_scale[j].powi(2);
        y[j] = r / rho2;
        size_y[j] = (p.target[j].abs() + (0..n).map(|i| (p.arms[(j, i)] * a[i]).abs()).sum::<f64>()) / rho2;
    }
    for i in 0..n {
        assert!(a[i] >= p.lower[i] && a[i] <= p.upper[i] && a[i].is_finite(), "muscle {i} out of bounds");
        let g = p.weights[i] * a[i] - (0..m).map(|j| p.arms[(j, i)] * y[j]).sum::<f64>();
        let size = p.weights[i] * a[i].abs() + (0..m).map(|j| p.arms[(j, i)].abs() * size_y[j]).sum::<f64>() + 1e-300;
        let violation = if p.lower[i] == p.upper[i] {
            0.0
        } else if a[i] == p.lower[i] {
            (-g).max(0.0)
        } else if a[i] == p.upper[i] {
            g.max(0.0)
        } else {
            g.abs()
        };
        worst = worst.max(violation / size);
    }
    worst
}

/// Clarabel's solution `(a, r)` of the un-eliminated problem, with the reserves scaled (`s =
/// r/ρ`, better conditioned for an interior-point method): variables `x = [a; s]`,
/// `min ½ xᵀ diag(2w, 2) x` s.t. `[A diag(ρ)] x = b`, `a_i = lo_i` where the bounds are equal,
/// `lo ≤ a ≤ hi` otherwise; tolerances [`TOL_ABS`], [`TOL_REL`].
/// Clarabel's absolute gap and feasibility tolerance (default 1e-8).
const TOL_ABS: f64 = 1e-10;
/// Clarabel's relative gap tolerance (default 1e-8): as tight as it goes, so that unreachable
/// targets' objectives (~1e9) do not set its accuracy.
const TOL_REL: f64 = 1e-15;
fn clarabel_solve(p: &Owned) -> (Vec<f64>, Vec<f64>) {
    let (m, n) = p.arms.shape();
    let vars = n + m;
    let diag: Vec<f64> = (0..n).map(|i| 2.0 * p.weights[i]).chain((0..m).map(|_| 2.0)).collect();
    let quad = CscMatrix::new_from_triplets(vars, vars, (0..vars).collect(), (0..vars).collect(), diag);
    let q = vec![0.0; vars];
    let (mut rows, mut cols, mut vals, mut rhs) = (vec![], vec![], vec![], vec![]);
    let mut row = 0;
    for j in 0..m {
        for i in 0..n {
            if p.arms[(j, i)] != 0.0 {
                rows.push(row);
                cols.push(i);
                vals.push(p.arms[(j, i)]);
            }
        }
        rows.push(row);
        cols.push(n + j);
        vals.push(p.residual_scale[j]);
        rhs.push(p.target[j]);
        row += 1;
    }
    let fixed: Vec<usize> = (0..n).filter(|&i| p.lower[i] == p.upper[i]).collect();
    for &i in &fixed {
        rows.push(row);
        cols.push(i);
        vals.push(1.0);
        rhs.push(p.lower[i]);
        row += 1;
    }
    let boxed: Vec<usize> = (0..n).filter(|&i| p.lower[i] < p.upper[i]).collect();
    for &i in &boxed {
        rows.extend([row, row + 1]);
        cols.extend([i, i]);
        vals.extend([1.0, -1.0]);
        rhs.extend([p.upper[i], -p.lower[i]]);
        row += 2;
    }
    let constraints = CscMatrix::new_from_triplets(row, vars, rows, cols, vals);
    let cones = [ZeroConeT(m + fixed.len()), NonnegativeConeT(2 * boxed.len())];
    let settings = DefaultSettingsBuilder::default().verbose(false).tol_gap_abs(TOL_ABS).tol_gap_rel(TOL_REL).tol_feas(TOL_ABS).max_iter(200).build().unwrap();
    let mut solver = DefaultSolver::new(&quad, &q, &constraints, &rhs, &cones, settings).unwrap();
    solver.solve();
    assert_eq!(solver.solution.status, SolverStatus::Solved);
    let x = &solver.solution.x;
    (x[..n].to_vec(), (0..m).map(|j| x[n + j] * p.residual_scale[j]).collect())
}

// ---------------------------------------------------------------------------------------------

/// `f(a + d) − f(a)` without forming either (each is up to ~1e9 for unreachable targets, their
/// difference ~1e-7): `Σ w_i (2 a_i d_i + d_i²) + Σ_j ((A d)_j² − 2 r_j (A d)_j)/ρ_j²` with
/// `r = b − A a`; and the sum of the absolute values of those terms (its rounding scale).
fn objective_increase(p: &Owned, a: &[f64], d: &[f64]) -> (f64, f64) {
    let (m, n) = p.arms.shape();
    let (mut increase, mut size) = (0.0, 0.0);
    for i in 0..n {
        let t = p.weights[i] * (2.0 * a[i] * d[i] + d[i] * d[i]);
        increase += t;
        size += p.weights[i] * (2.0 * (a[i] * d[i]).abs() + d[i] * d[i]);
    }
    for j in 0..m {
        let r = p.target[j] - (0..n).map(|i| p.arms[(j, i)] * a[i]).sum::<f64>();
        let ad: f64 = (0..n).map(|i| p.arms[(j, i)] * d[i]).sum();
        let rho2 = p.residual_scale[j].powi(2);
        increase += (ad * ad - 2.0 * r * ad) / rho2;
        size += (ad * ad + 2.0 * (r * ad).abs()) / rho2;
    }
    (increase, size)
}

#[test]
fn matches_clarabel_on_300_random_problems() {
    // 300 problems of 50 muscles × 7 coordinates, half with reachable targets.
    //
    // Clarabel's point, clipped into the box (it may lie outside by its feasibility tolerance),
    // is feasible, so with ours the minimiser a* the objective f = aᵀHa − 2cᵀa + const (H ⪰
    // W = diag(w), strictly convex) gives, for d = a_ref − a*,
    //   Δf = f(a_ref) − f(a*) = dᵀHd + 2∇f(a*)ᵀd ≥ dᵀHd ≥ min w · |d|²
    // (∇f(a*)ᵀd ≥ 0 for every feasible direction at a minimiser). Δf is computed by
    // `objective_increase`, accurate to ~1e-16 of its terms' size `s`. So we assert:
    //   (1) ours is no worse than Clarabel's point: Δf ≥ −1e-12·s;
    //   (2) ours passes the strong-convexity test: min w·|d|² ≤ Δf + 1e-12·s (true of a
    //       minimiser against any feasible point, false of a point that is not one, whenever
    //       the other point is close enough);
    //   (3) the points agree to Clarabel's own accuracy: it stops at a duality gap
    //       gap ≤ 1e-10 + 1e-15·|f| (its tol_gap_abs, tol_gap_rel), so f(a_ref) − f* ≤ gap and
    //       |a_ref − a*|∞ ≤ sqrt(gap/min w); a factor 2 covers its feasibility tolerance (1e-10)
    //       and its gap being measured on its equilibrated problem. Unreachable targets make
    //       |f| ~ 1e9 and that bound ~1e-3, reachable ~1e-5: Clarabel pins a* down no better,
    //       however exact ours is. (Δf itself is not held to the gap: clipping Clarabel's point
    //       by 1e-10 where a held muscle's gradient is ~1e7 moves f by more than its gap.)
    //       |r − r_ref| ≤ max_j Σ_i |A[j,i]| · |a − a_ref|∞ + 1e-8 (1 + |b|∞) follows;
    //   (4) ours satisfies KKT to 1e-12 relative (see `kkt_violation`; rounding alone is ~1e-16
    //       there; the requirement is ~1e-9), Clarabel irrelevant.
    let mut rng = Rng(0x5eed_0001);
    let mut solver = StaticOptimization::new(50, 7);
    let mut out = SoSolution::default();
    let mut worst = [0.0f64; 2]; // |Δa|∞ for reachable, unreachable
    let mut worst_ratio = 0.0f64; // |Δa|∞ / bound (3)
    let mut worst_dr = 0.0f64;
    let (mut worst_kkt, mut lowest) = (0.0f64, f64::INFINITY);
    let (mut total_iterations, mut max_iterations, mut with_residual) = (0, 0, 0);
    for k in 0..300 {
        let reachable = k % 2 == 0;
        let p = random_problem(&mut rng, 50, 7, reachable);
        solver.reset();
        let stats = solver.solve(&p.problem(), &mut out).unwrap_or_else(|e| panic!("problem {k}: {e}"));
        total_iterations += stats.iterations;
        max_iterations = max_iterations.max(stats.iterations);
        let (a_ref, r_ref) = clarabel_solve(&p);
        let a = &out.activations;
        let d: Vec<f64> = (0..50).map(|i| a_ref[i].clamp(p.lower[i], p.upper[i]) - a[i]).collect();
        let (increase, size) = objective_increase(&p, a, &d);
        assert!(increase >= -1e-12 * size, "problem {k}: Clarabel's point lower by {increase:e} (scale {size:e})");
        lowest = lowest.min(increase / size.max(1e-300));
        let min_w = p.weights.iter().cloned().fold(f64::INFINITY, f64::min);
        let d2: f64 = d.iter().map(|x| x * x).sum();
        assert!(min_w * d2 <= increase + 1e-12 * size, "problem {k}: min w |d|² {:e} > Δf {increase:e}", min_w * d2);
        let gap = TOL_ABS + TOL_REL * objective(&p, a);
        let da = d.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let da_raw = a.iter().zip(&a_ref).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        let bound = 2.0 * (gap / min_w).sqrt();
        assert!(da_raw <= bound, "problem {k}: |Δa| {da_raw:e} beyond {bound:e}");

        worst_ratio = worst_ratio.max(da_raw / bound);
        worst[usize::from(!reachable)] = worst[usize::from(!reachable)].max(da.max(da_raw));
        // r − r_ref = −A (a − a_ref) up to Clarabel's feasibility tolerance on A a + r = b.
        let arm_norm = (0..7).map(|j| (0..50).map(|i| p.arms[(j, i)].abs()).sum::<f64>()).fold(0.0, f64::max);
        let b_max = p.target.iter().fold(0.0f64, |m, b| m.max(b.abs()));
        let dr = out.residuals.iter().zip(&r_ref).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert!(dr <= arm_norm * da_raw + 1e-8 * (1.0 + b_max), "problem {k}: |Δr| {dr:e}");
        worst_dr = worst_dr.max(dr);
        let kkt = kkt_violation(&p, &out);
        assert!(kkt <= 1e-12, "problem {k}: KKT violation {kkt:e}");
        worst_kkt = worst_kkt.max(kkt);
        if out.residuals.iter().any(|r| r.abs() > 1e-3) {
            with_residual += 1;
        }
    }
    // The unreachable half must really exercise the reserves.
    assert!(with_residual >= 150, "{with_residual} problems with a reserve above 1 mN·m");
    println!(
        "300 problems: |Δa|∞ ≤ {:.2e} (reachable), {:.2e} (unreachable), at most {worst_ratio:.2} of bound (3); \
         |Δr|∞ ≤ {worst_dr:.2e} N·m; Δf/s ≥ {lowest:.2e}; KKT ≤ {worst_kkt:.2e}; \
         cold iterations mean {:.1}, max {max_iterations}; {with_residual} with reserves > 1 mN·m",
        worst[0],
        worst[1],
        total_iterations as f64 / 300.0
    );
}

#[test]
fn one_coordinate_without_active_bounds_is_the_closed_form() {
    // One coordinate: stationarity w_i a_i = A_i y with y = r/ρ² = (b − Σ_k A_k a_k)/ρ², so
    // a_i = (A_i/w_i) y and ρ² y = b − y Σ_k A_k²/w_k, i.e.
    //   y = b / (ρ² + Σ_k A_k²/w_k),   a_i = A_i b / (w_i (ρ² + Σ_k A_k²/w_k)),   r = ρ² y.
    // Here Σ A²/w = 400 + 50 + 50 = 500, ρ² = 0.01: y = 3/500.01, all a_i inside (0, 1).
    // Tolerance 1e-14 relative: a 1×1 system of three terms, a few roundings.
    let arms = DMatrix::from_row_slice(1, 3, &[20.0, 10.0, 5.0]);
    let (w, rho, b) = ([1.0, 2.0, 0.5], 0.1, 3.0);
    let problem = SoProblem { arms: &arms, target: &[b], lower: &[0.0; 3], upper: &[1.0; 3], weights: &w, residual_scale: &[rho] };
    let mut solver = StaticOptimization::new(3, 1);
    let mut out = SoSolution::default();
    let stats = solver.solve(&problem, &mut out).unwrap();
    let y = b / (rho * rho + 500.0);
    for i in 0..3 {
        let expected = arms[(0, i)] * y / w[i];
        assert!(expected > 0.0 && expected < 1.0);
        assert!((out.activations[i] - expected).abs() <= 1e-14 * expected, "a_{i} {} vs {expected}", out.activations[i]);
    }
    // r = b − Σ A_i a_i cancels b = 3 down to 6e-5: its rounding is ~1e-16 of |b|, not of r.
    assert!((out.residuals[0] - rho * rho * y).abs() <= 1e-14 * b, "r {} vs {}", out.residuals[0], rho * rho * y);
    assert_eq!(stats.active_bounds, 0);
}

#[test]
fn one_coordinate_with_a_muscle_at_its_upper_bound_is_the_closed_form() {
    // The same, with muscle 0's upper bound 0.01 below its free value 20·y ≈ 0.12: at the
    // optimum it is held there (its gradient w_0 a_0 − A_0 y is then < 0, pushing up) and the
    // others are the closed form for the torque left, b' = b − A_0 hi_0, over Σ' A²/w = 100:
    //   y' = b' / (ρ² + 100),   a_i = A_i y' / w_i.
    let arms = DMatrix::from_row_slice(1, 3, &[20.0, 10.0, 5.0]);
    let (w, rho, b, hi0) = ([1.0, 2.0, 0.5], 0.1, 3.0, 0.01);
    let problem = SoProblem { arms: &arms, target: &[b], lower: &[0.0; 3], upper: &[hi0, 1.0, 1.0], weights: &w, residual_scale: &[rho] };
    let mut out = SoSolution::default();
    let stats = StaticOptimization::new(3, 1).solve(&problem, &mut out).unwrap();
    let y = (b - 20.0 * hi0) / (rho * rho + 100.0);
    assert_eq!(out.activations[0], hi0);
    assert!(w[0] * hi0 - 20.0 * y < 0.0, "the bound must be active");
    for i in 1..3 {
        let expected = arms[(0, i)] * y / w[i];
        assert!((out.activations[i] - expected).abs() <= 1e-14 * expected, "a_{i} {} vs {expected}", out.activations[i]);
    }
    assert_eq!(stats.active_bounds, 1);
}

/// Problem `k` of a slowly changing sequence (1 ms ticks of a 1 Hz movement): targets and the
/// activation windows drift by about 0.6 % of their range per tick.
fn tick(base: &Owned, k: usize) -> Owned {
    let mut p = base.clone();
    let t = k as f64 * 1e-3;
    for (j, b) in p.target.iter_mut().enumerate() {
        *b *= 1.0 + 0.5 * (std::f64::consts::TAU * t + j as f64).sin();
    }
    for i in 0..p.lower.len() {
        if p.lower[i] < p.upper[i] {
            let shift = 0.1 * (std::f64::consts::TAU * t + i as f64).sin();
            p.lower[i] = (p.lower[i] + shift).clamp(0.0, 1.0);
            p.upper[i] = (p.upper[i] + shift).clamp(p.lower[i], 1.0);
        }
    }
    p
}

#[test]
fn warm_start_gives_the_cold_answer_in_fewer_iterations() {
    // 500 ticks of two base problems (reachable and not), solved warm (one solver throughout)
    // and cold (reset before each). Both are exact, so they agree to rounding: 1e-12 on the
    // activations (in [0, 1]) and 1e-12·(1 + |b|) on the residuals.
    let mut rng = Rng(0x5eed_0002);
    for reachable in [true, false] {
        let base = random_problem(&mut rng, 50, 7, reachable);
        let (mut warm, mut cold) = (StaticOptimization::new(50, 7), StaticOptimization::new(50, 7));
        let (mut out_warm, mut out_cold) = (SoSolution::default(), SoSolution::default());
        let (mut warm_iterations, mut cold_iterations, mut one_iteration) = (0, 0, 0);
        for k in 0..500 {
            let p = tick(&base, k);
            let sw = warm.solve(&p.problem(), &mut out_warm).unwrap();
            cold.reset();
            let sc = cold.solve(&p.problem(), &mut out_cold).unwrap();
            for (a, b) in out_warm.activations.iter().zip(&out_cold.activations) {
                assert!((a - b).abs() <= 1e-12, "tick {k}: {a} vs {b}");
            }
            for (j, (a, b)) in out_warm.residuals.iter().zip(&out_cold.residuals).enumerate() {
                assert!((a - b).abs() <= 1e-12 * (1.0 + p.target[j].abs()), "tick {k}: {a} vs {b}");
            }
            assert!(kkt_violation(&p, &out_warm) <= 1e-12);
            warm_iterations += sw.iterations;
            cold_iterations += sc.iterations;
            if sw.iterations == 1 {
                one_iteration += 1;
            }
        }
        println!("reachable {reachable}: warm {warm_iterations} iterations, cold {cold_iterations}, {one_iteration} warm solves of one");
        assert!(2 * warm_iterations < cold_iterations, "warm {warm_iterations} vs cold {cold_iterations}");
    }
}

#[test]
fn a_zero_row_is_a_coordinate_only_the_reserve_moves() {
    // Coordinate 3 zeroed: its reserve takes all of b_3 (r_3 = b_3 exactly, nothing else acts
    // on it) and the activations are those of the problem without that coordinate, to rounding
    // (1e-12: the two solves differ only by a decoupled row of the 7×7 system).
    let mut rng = Rng(0x5eed_0003);
    for reachable in [true, false] {
        let mut p = random_problem(&mut rng, 50, 7, reachable);
        p.arms.row_mut(3).fill(0.0);
        p.target[3] = 12.5;
        let mut out = SoSolution::default();
        StaticOptimization::new(50, 7).solve(&p.problem(), &mut out).unwrap();
        assert_eq!(out.residuals[3], 12.5);
        let keep = [0, 1, 2, 4, 5, 6];
        let reduced = Owned {
            arms: p.arms.select_rows(&keep),
            target: keep.iter().map(|&j| p.target[j]).collect(),
            residual_scale: keep.iter().map(|&j| p.residual_scale[j]).collect(),
            ..p.clone()
        };
        let mut out6 = SoSolution::default();
        StaticOptimization::new(50, 6).solve(&reduced.problem(), &mut out6).unwrap();
        for (a, b) in out.activations.iter().zip(&out6.activations) {
            assert!((a - b).abs() <= 1e-12, "{a} vs {b}");
        }
        assert!(kkt_violation(&p, &out) <= 1e-12);
    }
    // Every row zero: nothing can act, every muscle at its least effort, the bound nearest 0.
    let arms = DMatrix::zeros(2, 3);
    let problem =
        SoProblem { arms: &arms, target: &[1.0, -2.0], lower: &[0.0, 0.2, 0.0], upper: &[1.0, 0.5, 0.0], weights: &[1.0; 3], residual_scale: &[0.1; 2] };
    let mut out = SoSolution::default();
    let stats = StaticOptimization::new(3, 2).solve(&problem, &mut out).unwrap();
    assert_eq!(out.activations, [0.0, 0.2, 0.0]);
    assert_eq!(out.residuals, [1.0, -2.0]);
    assert_eq!(stats.active_bounds, 3);
}

#[test]
fn bad_inputs_name_the_entry() {
    let mut rng = Rng(0x5eed_0004);
    let good = random_problem(&mut rng, 5, 2, true);
    let mut solver = StaticOptimization::new(5, 2);
    let mut out = SoSolution::default();
    let mut check = |p: &Owned, expected: SoError| {
        let got = solver.solve(&p.problem(), &mut out).unwrap_err();
        assert_eq!(got, expected);
        assert!(!got.to_string().is_empty());
    };
    let mut p = good.clone();
    p.target.push(0.0);
    check(&p, SoError::DimensionMismatch { input: "target", found: 3, expected: 2, coordinates: 2, muscles: 5 });
    let mut p = good.clone();
    p.weights.pop();
    check(&p, SoError::DimensionMismatch { input: "weights", found: 4, expected: 5, coordinates: 2, muscles: 5 });
    let mut p = good.clone();
    p.arms[(1, 3)] = f64::NAN;
    match solver_error(&p) {
        SoError::NonFiniteArm { coordinate: 1, muscle: 3, value } => assert!(value.is_nan()),
        e => panic!("{e:?}"),
    }
    let mut p = good.clone();
    p.upper[4] = f64::INFINITY;
    check(&p, SoError::NonFinite { input: "upper", index: 4, value: f64::INFINITY });
    let mut p = good.clone();
    p.target[1] = f64::NEG_INFINITY;
    check(&p, SoError::NonFinite { input: "target", index: 1, value: f64::NEG_INFINITY });
    let mut p = good.clone();
    (p.lower[2], p.upper[2]) = (0.6, 0.4);
    check(&p, SoError::InvertedBounds { muscle: 2, lower: 0.6, upper: 0.4 });
    let mut p = good.clone();
    p.weights[0] = 0.0;
    check(&p, SoError::NonPositiveWeight { muscle: 0, value: 0.0 });
    let mut p = good.clone();
    p.weights[1] = -1.0;
    check(&p, SoError::NonPositiveWeight { muscle: 1, value: -1.0 });
    let mut p = good.clone();
    p.residual_scale[1] = 0.0;
    check(&p, SoError::NonPositiveResidualScale { coordinate: 1, value: 0.0 });
    let mut p = good.clone();
    p.residual_scale[0] = 1e-200; // ρ² underflows to 0
    check(&p, SoError::NonPositiveResidualScale { coordinate: 0, value: 1e-200 });
    // After all that the solver still solves (input errors leave its state alone).
    solver.solve(&good.problem(), &mut out).unwrap();
    assert!(kkt_violation(&good, &out) <= 1e-12);
}

fn solver_error(p: &Owned) -> SoError {
    StaticOptimization::new(5, 2).solve(&p.problem(), &mut SoSolution::default()).unwrap_err()
}

#[test]
fn the_iteration_cap_returns_a_feasible_iterate() {
    // A cap of 1 on a cold solve (which needs more): NotConverged, and the solution holds a
    // finite point within the bounds with its true residuals.
    let mut rng = Rng(0x5eed_0005);
    let p = random_problem(&mut rng, 50, 7, false);
    let mut solver = StaticOptimization::new(50, 7);
    solver.set_max_iterations(1);
    let mut out = SoSolution::default();
    assert_eq!(solver.solve(&p.problem(), &mut out), Err(SoError::NotConverged { iterations: 1 }));
    for i in 0..50 {
        let a = out.activations[i];
        assert!(a.is_finite() && a >= p.lower[i] && a <= p.upper[i]);
    }
    for j in 0..7 {
        let r = p.target[j] - (0..50).map(|i| p.arms[(j, i)] * out.activations[i]).sum::<f64>();
        assert!((out.residuals[j] - r).abs() <= 1e-12 * (1.0 + p.target[j].abs()));
    }
    // With the cap back it finishes from there.
    solver.set_max_iterations(1000);
    solver.solve(&p.problem(), &mut out).unwrap();
    assert!(kkt_violation(&p, &out) <= 1e-12);
}

#[test]
fn extreme_magnitudes_fail_without_nan() {
    // Finite inputs whose products overflow: an error (or an answer), never a NaN or a panic.
    let arms = DMatrix::from_row_slice(1, 2, &[1e200, -1e200]);
    let problem = SoProblem { arms: &arms, target: &[1e200], lower: &[0.0; 2], upper: &[1.0; 2], weights: &[1e-200; 2], residual_scale: &[1e-100] };
    let mut out = SoSolution::default();
    let _ = StaticOptimization::new(2, 1).solve(&problem, &mut out);
    assert!(out.activations.iter().all(|a| a.is_finite() && (0.0..=1.0).contains(a)), "{:?}", out.activations);
    assert!(out.residuals.iter().all(|r| !r.is_nan()), "{:?}", out.residuals);
}

#[test]
fn solves_after_the_first_do_not_allocate() {
    let mut rng = Rng(0x5eed_0006);
    let base = random_problem(&mut rng, 50, 7, false);
    let problems: Vec<Owned> = (0..50).map(|k| tick(&base, 10 * k)).collect();
    let mut solver = StaticOptimization::new(50, 7);
    let mut out = SoSolution::default();
    solver.solve(&problems[0].problem(), &mut out).unwrap();
    let before = allocations();
    for p in &problems {
        solver.solve(&p.problem(), &mut out).unwrap();
        solver.reset();
        solver.solve(&p.problem(), &mut out).unwrap();
    }
    assert_eq!(allocations() - before, 0);
}
