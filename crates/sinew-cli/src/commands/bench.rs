//! `sinew bench`: steps per second of the muscle-driven simulation, measured as
//! `../shared/tools/mujoco_baseline.py` measures MuJoCo.

use serde_json::json;
use sinew_engine::{Simulation, SimulationOptions};
use std::time::Instant;

/// Arguments of `sinew bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Model: an embedded name (`mobl_arms`, `arm26`), a sinew .json or an OpenSim .osim file.
    #[arg(long, default_value = "mobl_arms")]
    model: String,
    /// Wall-clock seconds to measure.
    #[arg(long, default_value_t = 5.0)]
    seconds: f64,
    /// Time step (s).
    #[arg(long, default_value_t = 0.001)]
    dt: f64,
    /// Steps run before measuring.
    #[arg(long, default_value_t = 1000)]
    warmup_steps: usize,
    /// Threads evaluating the muscle paths (1 is the like-for-like figure against MuJoCo's
    /// single thread).
    #[arg(long, default_value_t = 1)]
    threads: usize,
}

/// Runs the command: every muscle gets `u = 0.5 + 0.5·sin(2π·1 Hz·t + 2πk/n)`, set every step,
/// and the simulation steps at `dt` on one thread; prints one JSON line.
pub fn run(args: Args) -> anyhow::Result<()> {
    anyhow::ensure!(args.seconds > 0.0 && args.seconds.is_finite(), "--seconds must be a positive number, got {}", args.seconds);
    let model = super::load_model(&args.model)?;
    let started = Instant::now();
    let mut sim = Simulation::new(&model, SimulationOptions { dt: args.dt, path_threads: args.threads.max(1), ..SimulationOptions::default() })?;
    eprintln!("built the simulation (muscle calibration included) in {:.2} s", started.elapsed().as_secs_f64());
    let n = sim.muscle_names().len();
    let phases: Vec<f64> = (0..n).map(|k| 2.0 * std::f64::consts::PI * k as f64 / n.max(1) as f64).collect();
    let mut excitations = vec![0.0; n];
    let mut step = |sim: &mut Simulation| -> anyhow::Result<()> {
        let t = sim.time();
        for (u, phase) in excitations.iter_mut().zip(&phases) {
            *u = 0.5 + 0.5 * (2.0 * std::f64::consts::PI * t + phase).sin();
        }
        sim.set_excitations(&excitations)?;
        sim.step()?;
        Ok(())
    };
    for _ in 0..args.warmup_steps {
        step(&mut sim)?;
    }
    let (mut steps, clock) = (0u64, Instant::now());
    while clock.elapsed().as_secs_f64() < args.seconds {
        for _ in 0..100 {
            step(&mut sim)?;
        }
        steps += 100;
    }
    let elapsed = clock.elapsed().as_secs_f64();
    let glitches: usize = sim.path_glitches().iter().sum();
    println!(
        "{}",
        json!({
            "system": "sinew",
            "version": env!("CARGO_PKG_VERSION"),
            "model": args.model,
            "muscles": n,
            "threads": args.threads.max(1),
            "dofs": sim.coordinates().len(),
            "steps_per_second": (steps as f64 / elapsed * 10.0).round() / 10.0,
            "simulated_seconds": sim.time(),
            "path_discontinuities": glitches,
            "fitted_paths": sim.fitted_muscle_count(),
            "exact_paths_per_step": (sim.exact_path_evaluations() as f64 / (sim.time() / args.dt).max(1.0) * 100.0).round() / 100.0,
        })
    );
    Ok(())
}
