//! One 1 ms tick of the muscle-driven simulation, stage by stage (MoBL-ARMS, 50 muscles on the
//! fitted paths, 7 free coordinates), at a moving state: 300 ticks of `sinew bench`'s pattern
//! (every muscle at `0.5 + 0.5 sin(2π t + 2πk/50)`) from the default pose. Each stage is timed
//! on a fresh copy of that state (the copy is not timed), so every iteration does the same work;
//! copying a `Simulation` before each iteration leaves the caches colder than in a running loop,
//! so the whole tick here reads about a quarter slower than `sinew bench`'s steps.
//!
//! `cargo bench -p sinew-engine --bench stages`
//!
//! - Activation: 50 first-order activation updates;
//! - MuscleForce: the fitted paths (lengths, moment arms), the force-length-velocity curves,
//!   the muscles' generalized forces and their stiffness and damping for the implicit step;
//! - Step under the default, [`Integrator::GENERALIZED_ALPHA`] (one evaluation of kinematics,
//!   `M`, `C`, `∂V/∂q` and one solve a step, one or two steps a tick);
//! - Step under [`Integrator::RUNGE_KUTTA_4`] (four evaluations, then the implicit kick of
//!   limits, muscles and damping: Newton on `M − h·D − h²·K`), [`Integrator::IMPLICIT_FAST`]
//!   (one evaluation, one solve) and [`Integrator::VERLET_KICK`] (two evaluations, the kick);
//! - the whole tick, `Simulation::step`, under each integrator;
//! - MuscleForce and the whole tick again under each Millard law (OpenSim's muscle,
//!   [`MuscleLaw::Millard2012Rigid`] and [`MuscleLaw::Millard2012Elastic`]: the tendon forces,
//!   and for elastic tendons the fibres' predicted backward-Euler steps), from the same pattern's
//!   moving state under that law. Per muscle: divide by 50.

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use sinew_engine::{Integrator, MuscleLaw, Simulation, SimulationOptions};
use sinew_model::embedded;
use std::f64::consts::TAU;

/// `sinew bench`'s excitations at time `t`.
fn excitations(t: f64, n: usize) -> Vec<f64> {
    (0..n).map(|k| 0.5 + 0.5 * (TAU * t + TAU * k as f64 / n as f64).sin()).collect()
}

/// A simulation under `law` (and the default integrator) after 300 ticks of the pattern, its
/// next excitations set.
fn moving_under(law: MuscleLaw) -> Simulation {
    let model = embedded::default_model();
    let options = SimulationOptions { muscle_law: law, ..SimulationOptions::default() };
    let mut moving = Simulation::new(&model, options).expect("the default model simulates");
    let n = moving.muscle_names().len();
    for _ in 0..300 {
        let u = excitations(moving.time(), n);
        moving.set_excitations(&u).unwrap();
        moving.step().expect("the driven arm stays finite");
    }
    let u = excitations(moving.time(), n);
    moving.set_excitations(&u).unwrap();
    moving
}

fn stages(c: &mut Criterion) {
    let moving = moving_under(MuscleLaw::MuJoCo);
    // The state the Step stage starts from: activations advanced and muscle forces computed.
    let mut forces_done = moving.clone();
    forces_done.advance_activations();
    forces_done.compute_muscle_forces().unwrap();

    let mut group = c.benchmark_group("tick_stages_mobl_arms");
    group.bench_function("Activation (50 muscles)", |b| b.iter_batched_ref(|| moving.clone(), |s| s.advance_activations(), BatchSize::SmallInput));
    group.bench_function("MuscleForce (fitted paths, curves, slopes)", |b| {
        b.iter_batched_ref(|| moving.clone(), |s| s.compute_muscle_forces().unwrap(), BatchSize::SmallInput)
    });
    group.bench_function("Step (generalized-α, the default: one evaluation, one solve)", |b| {
        b.iter_batched_ref(|| forces_done.clone(), |s| s.integrate().unwrap(), BatchSize::SmallInput)
    });
    group.bench_function("whole tick (Simulation::step)", |b| b.iter_batched_ref(|| moving.clone(), |s| s.step().unwrap(), BatchSize::SmallInput));
    // The same states under the other integrators.
    let under = |s: &Simulation, integrator: Integrator| {
        let mut s = s.clone();
        s.set_options(SimulationOptions { integrator, ..*s.options() });
        s
    };
    for (integrator, name) in [
        (Integrator::RUNGE_KUTTA_4, "RK4 + implicit kick: four evaluations"),
        (Integrator::IMPLICIT_FAST, "implicit fast: one evaluation, one solve"),
        (Integrator::VERLET_KICK, "Verlet + implicit kick: two evaluations"),
    ] {
        let (moving, forces_done) = (under(&moving, integrator), under(&forces_done, integrator));
        group.bench_function(format!("Step ({name})"), |b| b.iter_batched_ref(|| forces_done.clone(), |s| s.integrate().unwrap(), BatchSize::SmallInput));
        group.bench_function(format!("whole tick, {name}"), |b| b.iter_batched_ref(|| moving.clone(), |s| s.step().unwrap(), BatchSize::SmallInput));
    }
    for (law, name) in [(MuscleLaw::Millard2012Rigid, "Millard rigid"), (MuscleLaw::Millard2012Elastic, "Millard elastic")] {
        let moving = moving_under(law);
        group.bench_function(format!("MuscleForce, {name} (fitted paths, tendon forces, fibre steps)"), |b| {
            b.iter_batched_ref(|| moving.clone(), |s| s.compute_muscle_forces().unwrap(), BatchSize::SmallInput)
        });
        group.bench_function(format!("whole tick, {name}"), |b| b.iter_batched_ref(|| moving.clone(), |s| s.step().unwrap(), BatchSize::SmallInput));
    }
    group.finish();
}

criterion_group!(benches, stages);
criterion_main!(benches);
