//! One static-optimisation solve of 50 muscles × 7 coordinates: cold (the warm start forgotten
//! before each solve) on random moment-arm-like problems with reachable and unreachable targets,
//! and warm on a second of 1 ms ticks of a slowly changing problem (targets swinging ±50 % and
//! the activation windows ±0.1 at 1 Hz, so about 0.3 % of each per tick), as the controller
//! calls it. `cargo bench -p sinew-control --bench static_optimization`

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::DMatrix;
use sinew_control::{SoProblem, SoSolution, StaticOptimization};
use std::f64::consts::TAU;
use std::hint::black_box;
use std::time::Duration;

/// SplitMix64, for reproducible problems.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.unit()
    }
}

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

/// As in tests/static_optimization.rs: arms 2-30 mm of either sign on about half the
/// coordinates, forces 100-2000 N, one muscle in ten crossing none; activation windows of
/// half-width 0.005-1 in [0, 1]; weights 0.2-5; reserve scales 0.01-1 N·m; targets reachable
/// (torques of activations within the bounds) or not (up to ±300 N·m).
fn random_problem(rng: &mut Rng, reachable: bool) -> Owned {
    let (n, m) = (50, 7);
    let mut arms = DMatrix::zeros(m, n);
    for i in 0..n {
        if rng.unit() < 0.1 {
            continue;
        }
        let force = rng.uniform(100.0, 2000.0);
        for j in 0..m {
            if rng.unit() < 0.5 {
                let sign = if rng.unit() < 0.5 { 1.0 } else { -1.0 };
                arms[(j, i)] = sign * rng.uniform(0.002, 0.03) * force;
            }
        }
    }
    let (mut lower, mut upper) = (vec![0.0; n], vec![0.0; n]);
    for i in 0..n {
        let (now, half) = (rng.unit(), rng.uniform(0.005, 1.0));
        lower[i] = (now - half).max(0.0);
        upper[i] = (now + half).min(1.0);
    }
    let weights = (0..n).map(|_| rng.uniform(0.2, 5.0)).collect();
    let residual_scale = (0..m).map(|_| 10f64.powf(rng.uniform(-2.0, 0.0))).collect();
    let target = if reachable {
        let a: Vec<f64> = (0..n).map(|i| rng.uniform(lower[i], upper[i])).collect();
        (0..m).map(|j| (0..n).map(|i| arms[(j, i)] * a[i]).sum()).collect()
    } else {
        (0..m).map(|_| rng.uniform(-300.0, 300.0)).collect()
    };
    Owned { arms, target, lower, upper, weights, residual_scale }
}

/// Tick `k` (1 ms) of a 1 Hz swing of `base` (periodic: tick 1000 is tick 0).
fn tick(base: &Owned, k: usize) -> Owned {
    let t = k as f64 * 1e-3;
    let target = base.target.iter().enumerate().map(|(j, b)| b * (1.0 + 0.5 * (TAU * t + j as f64).sin())).collect();
    let (mut lower, mut upper) = (base.lower.clone(), base.upper.clone());
    for i in 0..lower.len() {
        let shift = 0.1 * (TAU * t + i as f64).sin();
        lower[i] = (lower[i] + shift).clamp(0.0, 1.0);
        upper[i] = (upper[i] + shift).clamp(lower[i], 1.0);
    }
    Owned { arms: base.arms.clone(), target, lower, upper, weights: base.weights.clone(), residual_scale: base.residual_scale.clone() }
}

fn solve(c: &mut Criterion) {
    let mut rng = Rng(0xbe_0001);
    let mut group = c.benchmark_group("static_optimization_50x7");
    group.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(3));
    for reachable in [true, false] {
        let label = if reachable { "reachable" } else { "unreachable" };
        let problems: Vec<Owned> = (0..32).map(|_| random_problem(&mut rng, reachable)).collect();
        let mut solver = StaticOptimization::new(50, 7);
        let mut out = SoSolution::default();
        let mut k = 0;
        group.bench_function(format!("cold_{label}"), |b| {
            b.iter(|| {
                solver.reset();
                k = (k + 1) % problems.len();
                black_box(solver.solve(black_box(&problems[k].problem()), &mut out).unwrap());
            })
        });
        let base = random_problem(&mut rng, reachable);
        let ticks: Vec<Owned> = (0..1000).map(|k| tick(&base, k)).collect();
        let mut k = 0;
        solver.solve(&ticks[0].problem(), &mut out).unwrap();
        group.bench_function(format!("warm_{label}"), |b| {
            b.iter(|| {
                k = (k + 1) % ticks.len();
                black_box(solver.solve(black_box(&ticks[k].problem()), &mut out).unwrap());
            })
        });
    }
    group.finish();
}

criterion_group!(benches, solve);
criterion_main!(benches);
