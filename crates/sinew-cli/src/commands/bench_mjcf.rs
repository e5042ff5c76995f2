//! `sinew bench --model <file.xml>`: an MJCF model stepped by `sinew_engine::mjcf` (MuJoCo's
//! `mj_step`, reproduced), measured exactly as `../shared/tools/mujoco_baseline.py` measures
//! MuJoCo on the same file: the time step set to `--dt` (the script's `m.opt.timestep = dt`),
//! every muscle at `ctrl = 0.5 + 0.5·sin(2π·1 Hz·t + 2πk/n)`, the controls set every 200 steps,
//! one thread.

use serde_json::json;
use sinew_engine::mjcf::{MjcfArm, MjcfSimulation};
use std::f64::consts::PI;
use std::sync::Arc;
use std::time::Instant;

/// Steps between control updates, as the baseline script's chunks.
const CHUNK: usize = 200;

/// Runs `chunks` chunks of [`CHUNK`] steps.
fn run_chunks(sim: &mut MjcfSimulation, phases: &[f64], ctrl: &mut [f64], chunks: usize) -> anyhow::Result<()> {
    for _ in 0..chunks {
        let t = sim.time();
        for (u, phase) in ctrl.iter_mut().zip(phases) {
            *u = 0.5 + 0.5 * (2.0 * PI * t + phase).sin();
        }
        sim.set_controls(ctrl)?;
        sim.run(CHUNK)?;
    }
    Ok(())
}

/// Benchmarks the MJCF file `path`: prints one JSON line in the baseline script's fields.
pub fn run(path: &str, seconds: f64, dt: f64, warmup_steps: usize, people: usize) -> anyhow::Result<()> {
    anyhow::ensure!(people == 1, "--people {people}: an MJCF model is benchmarked as one person (as MuJoCo's baseline runs one)");
    let model = super::load_mjcf(path)?;
    let arm = Arc::new(MjcfArm::new(&model)?.with_timestep(dt)?);
    let mut sim = MjcfSimulation::new(arm.clone());
    let n = arm.muscle_names().len();
    let phases: Vec<f64> = (0..n).map(|k| 2.0 * PI * k as f64 / n.max(1) as f64).collect();
    let mut ctrl = vec![0.0; n];
    run_chunks(&mut sim, &phases, &mut ctrl, warmup_steps / CHUNK)?;
    let (mut steps, clock) = (0u64, Instant::now());
    while clock.elapsed().as_secs_f64() < seconds {
        run_chunks(&mut sim, &phases, &mut ctrl, 2000 / CHUNK)?;
        steps += 2000;
    }
    let elapsed = clock.elapsed().as_secs_f64();
    let report = json!({
        "system": "sinew",
        "version": env!("CARGO_PKG_VERSION"),
        "model": path,
        "format": "mjcf",
        "muscles": n,
        "dofs": arm.coordinate_names().len(),
        "free_coordinates": arm.free_names().len(),
        "steps_per_second": (steps as f64 / elapsed * 10.0).round() / 10.0,
        "simulated_seconds": sim.time(),
    });
    println!("{report}");
    Ok(())
}
