//! `sinew bench`: steps per second of the muscle-driven simulation, measured as
//! `../shared/tools/mujoco_baseline.py` measures MuJoCo; with `--people N`, N people of one
//! model stepped together on `--threads` threads, beside one person on one thread measured in
//! the same run (the two alternating in rounds of half a second).

use serde_json::json;
use sinew_engine::{step_together, ArmModel, Integrator, MuscleLaw, PeopleBatch, Simulation, SimulationOptions};
use sinew_model::lanes::{self, Registers};
use std::f64::consts::PI;
use std::sync::Arc;
use std::time::Instant;

/// Arguments of `sinew bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Model: an embedded name (`mobl_arms`, `arm26`), a sinew .json, an OpenSim .osim or an
    /// MJCF .xml file (stepped as MuJoCo steps it, see `bench_mjcf`).
    #[arg(long, default_value = "mobl_arms")]
    model: String,
    /// Wall-clock seconds to measure (with `--people` above 1: for each of the two
    /// measurements, which alternate in rounds of about half a second).
    #[arg(long, default_value_t = 5.0)]
    seconds: f64,
    /// Time step (s).
    #[arg(long, default_value_t = 0.001)]
    dt: f64,
    /// Steps run before measuring.
    #[arg(long, default_value_t = 1000)]
    warmup_steps: usize,
    /// Worker threads. With one person: threads evaluating that person's exact muscle paths
    /// (1 is the like-for-like figure against MuJoCo's single thread); with more people: threads
    /// each stepping a share of the people, one after another.
    #[arg(long, default_value_t = 1)]
    threads: usize,
    /// People of the same model stepped together, each with its own state and its own phase of
    /// the excitation pattern.
    #[arg(long, default_value_t = 1)]
    people: usize,
    /// With more than one person, step them one by one (each its own tick) instead of in blocks
    /// of eight with their fitted paths, MuscleForce and Step stages and end-of-tick equations
    /// of motion in SIMD across the block's people (`sinew_engine::step_together`).
    #[arg(long)]
    one_by_one: bool,
    /// The integrator: `generalized-alpha` (the engine's default: the generalized-α method
    /// linearized, one evaluation and one solve a tick, second order, RK4's substeps beyond
    /// 0.01 rad a tick), `rk4` (Runge-Kutta 4 with speed-based substeps, four evaluations a
    /// substep), `verlet-kick` (velocity Verlet, two dynamics evaluations a tick) or
    /// `semi-implicit` (semi-implicit Euler, one evaluation a tick; these three end each
    /// (sub)step with the implicit kick of the limits' and muscles' stiffness and damping), or
    /// `implicit-fast` (linearly implicit Euler, MuJoCo's `implicitfast` with the stiffness
    /// too: one evaluation and one solve a tick, first order).
    #[arg(long, value_enum, default_value = "generalized-alpha")]
    integrator: IntegratorChoice,
    /// The muscle law of the MuscleForce stage: `mujoco` (the article's curves, the default),
    /// `millard-rigid` (OpenSim's Millard 2012 with a rigid tendon; every muscle must be one) or
    /// `millard-elastic` (Millard 2012 with the model's tendons, elastic fibres as states).
    #[arg(long, value_enum, default_value = "mujoco")]
    muscle_law: MuscleLawChoice,
    /// How far (rad) a coordinate may move before the fitted muscles spanning it are evaluated
    /// again, carried to first order in between (`SimulationOptions::fitted_max_drift`;
    /// default the engine's).
    #[arg(long)]
    fitted_max_drift: Option<f64>,
    /// The vector registers of the loops over people in lanes (`sinew_model::lanes::registers`):
    /// `avx512` (the default where the processor has it: the fitted paths sixteen people a
    /// block), `avx2` or `portable`; a width the processor lacks falls back to the widest it
    /// has, and the JSON's `registers` says which ran.
    #[arg(long, value_enum)]
    registers: Option<RegistersChoice>,
}

/// `--registers`' values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RegistersChoice {
    /// `Registers::Avx512`.
    Avx512,
    /// `Registers::Avx2`.
    Avx2,
    /// `Registers::Portable`.
    Portable,
}

/// `--muscle-law`'s values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum MuscleLawChoice {
    /// `MuscleLaw::MuJoCo`.
    Mujoco,
    /// `MuscleLaw::Millard2012Rigid`.
    MillardRigid,
    /// `MuscleLaw::Millard2012Elastic`.
    MillardElastic,
}

impl MuscleLawChoice {
    fn law(self) -> MuscleLaw {
        match self {
            MuscleLawChoice::Mujoco => MuscleLaw::MuJoCo,
            MuscleLawChoice::MillardRigid => MuscleLaw::Millard2012Rigid,
            MuscleLawChoice::MillardElastic => MuscleLaw::Millard2012Elastic,
        }
    }
}

/// `--integrator`'s values.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum IntegratorChoice {
    /// `Integrator::RUNGE_KUTTA_4`.
    Rk4,
    /// `Integrator::SemiImplicitEuler`.
    SemiImplicit,
    /// `Integrator::IMPLICIT_FAST`.
    ImplicitFast,
    /// `Integrator::VERLET_KICK`.
    VerletKick,
    /// `Integrator::GENERALIZED_ALPHA`.
    GeneralizedAlpha,
}

impl IntegratorChoice {
    fn integrator(self) -> Integrator {
        match self {
            IntegratorChoice::Rk4 => Integrator::RUNGE_KUTTA_4,
            IntegratorChoice::SemiImplicit => Integrator::SemiImplicitEuler,
            IntegratorChoice::ImplicitFast => Integrator::IMPLICIT_FAST,
            IntegratorChoice::VerletKick => Integrator::VERLET_KICK,
            IntegratorChoice::GeneralizedAlpha => Integrator::GENERALIZED_ALPHA,
        }
    }
}

/// One person of the benchmark: a simulation and the phases of its excitation pattern.
struct Person {
    sim: Simulation,
    phases: Vec<f64>,
    excitations: Vec<f64>,
    /// Per muscle, `(cos, sin)` of `2π·1 Hz·t + phase` at the next step's time, rotated by
    /// `2π·dt` a step (the pattern without 50 calls of `sin` a step: the harness's own cost,
    /// which MuJoCo's baseline spends once per 200 steps), recomputed exactly every
    /// [`EXACT_PATTERN_EVERY`] steps.
    phasors: Vec<(f64, f64)>,
    /// Steps since the phasors were last computed exactly.
    since_exact: usize,
}

impl std::borrow::Borrow<Simulation> for Person {
    fn borrow(&self) -> &Simulation {
        &self.sim
    }
}

impl std::borrow::BorrowMut<Simulation> for Person {
    fn borrow_mut(&mut self) -> &mut Simulation {
        &mut self.sim
    }
}

/// Seconds of one round of the many people's measurement, alternating with one person's.
const ROUND_SECONDS: f64 = 0.5;

/// Steps between exact evaluations of the excitation pattern (the rotation's rounding, about
/// 1e-16 a step, stays below 1e-13 in between).
const EXACT_PATTERN_EVERY: usize = 1000;

impl Person {
    /// Person `p` on `arm`: muscle `k` excited with phase `2πk/n + 0.37 p` (so no two people
    /// move alike).
    fn new(arm: &Arc<ArmModel>, options: SimulationOptions, p: usize) -> anyhow::Result<Person> {
        let sim = Simulation::on(arm.clone(), options)?;
        let n = sim.muscle_names().len();
        let phases = (0..n).map(|k| 2.0 * PI * k as f64 / n.max(1) as f64 + 0.37 * p as f64).collect();
        Ok(Person { sim, phases, excitations: vec![0.0; n], phasors: vec![(1.0, 0.0); n], since_exact: EXACT_PATTERN_EVERY })
    }

    /// Sets the excitations of the next step, `u = 0.5 + 0.5·sin(2π·1 Hz·t + phase)`.
    fn excite(&mut self) -> anyhow::Result<()> {
        if self.since_exact >= EXACT_PATTERN_EVERY {
            let t = self.sim.time();
            for (z, phase) in self.phasors.iter_mut().zip(&self.phases) {
                let (sin, cos) = (2.0 * PI * t + phase).sin_cos();
                *z = (cos, sin);
            }
            self.since_exact = 0;
        }
        for (u, &(_, sin)) in self.excitations.iter_mut().zip(&self.phasors) {
            *u = 0.5 + 0.5 * sin;
        }
        let (turn_sin, turn_cos) = (2.0 * PI * self.sim.options().dt).sin_cos();
        for z in self.phasors.iter_mut() {
            *z = (z.0 * turn_cos - z.1 * turn_sin, z.1 * turn_cos + z.0 * turn_sin);
        }
        self.since_exact += 1;
        self.sim.set_excitations(&self.excitations)?;
        Ok(())
    }

    /// One step with every muscle at `u = 0.5 + 0.5·sin(2π·1 Hz·t + phase)`.
    fn step(&mut self) -> anyhow::Result<()> {
        self.excite()?;
        self.sim.step()?;
        Ok(())
    }
}

/// Steps `people` by one step each: their excitations set, then all together
/// (`sinew_engine::step_together`: in blocks of [`sinew_engine::PEOPLE_PER_BLOCK`] people,
/// SIMD across each block's people) when `batch` is given (sized for them all: one batch's
/// scratch serves every block, which measured 5% faster than a batch per block), else one by
/// one.
fn step_people(people: &mut [Person], batch: Option<&mut PeopleBatch>) -> anyhow::Result<()> {
    let Some(batch) = batch else {
        return people.iter_mut().try_for_each(Person::step);
    };
    for person in people.iter_mut() {
        person.excite()?;
    }
    step_together(people, batch).map_err(|(p, e)| anyhow::anyhow!("person {p} of a thread's share: {e}"))?;
    Ok(())
}

/// Steps `people` for `seconds` of wall clock after `warmup` steps each, on `threads` threads
/// (each a contiguous share of the people, stepped together with one batch, in blocks of
/// [`sinew_engine::PEOPLE_PER_BLOCK`], when `together`, else one after another); returns the
/// person-steps taken, the seconds they took, and of the person-steps stepped together how
/// many had their Step stage in lanes ([`PeopleBatch::steps_in_lanes`]).
fn measure(people: &mut [Person], threads: usize, warmup: usize, seconds: f64, together: bool) -> anyhow::Result<(u64, f64, (u64, u64))> {
    for person in people.iter_mut() {
        for _ in 0..warmup {
            person.step()?;
        }
    }
    let share = people.len().div_ceil(threads.max(1));
    let fit = if together { people[0].sim.path_fit() } else { None };
    let clock = Instant::now();
    let counts = std::thread::scope(|scope| {
        let workers: Vec<_> = people
            .chunks_mut(share)
            .map(|chunk| {
                let fit = fit.clone();
                scope.spawn(move || -> anyhow::Result<(u64, (u64, u64))> {
                    let mut batch = fit.map(|fit| PeopleBatch::new(fit, chunk.len()));
                    let mut steps = 0u64;
                    while clock.elapsed().as_secs_f64() < seconds {
                        for _ in 0..100 {
                            step_people(chunk, batch.as_mut())?;
                        }
                        steps += 100 * chunk.len() as u64;
                    }
                    let in_lanes = batch.as_ref().map_or((0, 0), PeopleBatch::steps_in_lanes);
                    Ok((steps, in_lanes))
                })
            })
            .collect();
        workers.into_iter().map(|w| w.join().expect("a bench thread panicked")).collect::<anyhow::Result<Vec<_>>>()
    })?;
    let in_lanes = counts.iter().fold((0, 0), |(a, b), (_, (c, d))| (a + c, b + d));
    Ok((counts.iter().map(|(steps, _)| steps).sum(), clock.elapsed().as_secs_f64(), in_lanes))
}

fn rounded(x: f64) -> f64 {
    (x * 10.0).round() / 10.0
}

/// Runs the command: prints one JSON line.
pub fn run(args: Args) -> anyhow::Result<()> {
    anyhow::ensure!(args.seconds > 0.0 && args.seconds.is_finite(), "--seconds must be a positive number, got {}", args.seconds);
    anyhow::ensure!(args.people >= 1, "--people must be at least 1");
    if super::is_mjcf(&args.model) {
        return super::bench_mjcf::run(&args.model, args.seconds, args.dt, args.warmup_steps, args.people);
    }
    let model = super::load_model(&args.model)?;
    let threads = args.threads.max(1);
    let path_threads = if args.people == 1 { threads } else { 1 };
    let options = SimulationOptions {
        dt: args.dt,
        path_threads,
        integrator: args.integrator.integrator(),
        muscle_law: args.muscle_law.law(),
        fitted_max_drift: args.fitted_max_drift.unwrap_or(SimulationOptions::default().fitted_max_drift),
        ..SimulationOptions::default()
    };
    let registers = match args.registers {
        Some(RegistersChoice::Avx512) | None => lanes::use_registers(Registers::Avx512),
        Some(RegistersChoice::Avx2) => lanes::use_registers(Registers::Avx2),
        Some(RegistersChoice::Portable) => lanes::use_registers(Registers::Portable),
    };
    let started = Instant::now();
    // One arm model (paths, bodies, calibration), shared by every person.
    let arm = Arc::new(ArmModel::new(&model, options.path_model, options.muscle_law)?);
    let mut people = (0..args.people).map(|p| Person::new(&arm, options, p)).collect::<anyhow::Result<Vec<Person>>>()?;
    eprintln!("built the arm model (muscle calibration included) and {} simulation(s) on it in {:.2} s", args.people, started.elapsed().as_secs_f64());
    // One person: the threads evaluate its paths (above); more: each steps a share of them.
    let person_threads = if args.people == 1 { 1 } else { threads };
    let together = args.people > 1 && !args.one_by_one;
    // With many people, one person on one thread is measured in the same run, the figure their
    // rate is set against: the two alternate in rounds of about half a second (the first round
    // after the warm-up), so that a change of the machine's speed during the run (other
    // tenants' load) reaches both alike.
    let mut one = Vec::new();
    if args.people > 1 {
        one.push(Person::new(&arm, SimulationOptions { path_threads: 1, ..options }, 0)?);
    }
    let rounds = if args.people > 1 { (args.seconds / ROUND_SECONDS).ceil().max(1.0) as usize } else { 1 };
    let slice = args.seconds / rounds as f64;
    let (mut steps, mut elapsed, mut in_lanes, mut stepped_together) = (0, 0.0, 0, 0);
    let (mut single_steps, mut single_elapsed) = (0, 0.0);
    for round in 0..rounds {
        let warmup = if round == 0 { args.warmup_steps } else { 0 };
        let (s, e, (lanes, together_steps)) = measure(&mut people, person_threads, warmup, slice, together)?;
        (steps, elapsed, in_lanes, stepped_together) = (steps + s, elapsed + e, in_lanes + lanes, stepped_together + together_steps);
        if !one.is_empty() {
            let (s, e, _) = measure(&mut one, 1, warmup, slice, false)?;
            (single_steps, single_elapsed) = (single_steps + s, single_elapsed + e);
        }
    }
    let sim = &people[0].sim;
    let glitches: usize = sim.path_glitches().iter().sum();
    let per_person = steps as f64 / elapsed / args.people as f64;
    let mut report = json!({
        "system": "sinew",
        "version": env!("CARGO_PKG_VERSION"),
        "model": args.model,
        "muscles": sim.muscle_names().len(),
        "threads": threads,
        "people": args.people,
        "integrator": format!("{:?}", args.integrator).to_lowercase(),
        "muscle_law": format!("{:?}", options.muscle_law),
        "dofs": sim.coordinates().len(),
        "steps_per_second": rounded(per_person),
        "simulated_seconds": sim.time(),
        "path_discontinuities": glitches,
        "fitted_paths": sim.fitted_muscle_count(),
        "exact_paths_per_step": (sim.exact_path_evaluations() as f64 / (sim.time() / args.dt).max(1.0) * 100.0).round() / 100.0,
    });
    if args.people > 1 {
        let single = single_steps as f64 / single_elapsed;
        let total = steps as f64 / elapsed;
        report["total_steps_per_second"] = json!(rounded(total));
        report["paths_together"] = json!(together && people[0].sim.path_fit().is_some());
        // The share of the person-steps whose Step stage ran in lanes of people.
        report["steps_in_lanes"] = json!((in_lanes as f64 / stepped_together.max(1) as f64 * 1000.0).round() / 1000.0);
        report["single_person_steps_per_second"] = json!(rounded(single));
        report["total_over_single"] = json!((total / single * 100.0).round() / 100.0);
        report["registers"] = json!(format!("{registers:?}").to_lowercase());
    }
    println!("{report}");
    Ok(())
}
