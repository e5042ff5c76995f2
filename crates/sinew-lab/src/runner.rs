//! Running a scenario: the one tick ([`crate::Pipeline::tick`]) over the scenario's duration,
//! with the scenario's motion as the targets ([`crate::targets::ScenarioTargets`]), then the
//! Writeback stage's readers: sensors at their rate, recordings at 100 Hz, an observer.
//!
//! The trunk (the model's ground, the thorax) is placed in the room by `person.thorax` and
//! moved kinematically along it; its acceleration is not fed back into the arm's dynamics (a
//! walk at a steady pace has none to speak of, and sit-to-stand rises in 2 s).

use crate::lab::Lab;
use crate::motion::TargetMotion;
use crate::observe::{HandPush, TickView};
use crate::pipeline::Pipeline;
use crate::record::Recording;
use crate::run_recorder::{recorded_target_pose, run_warnings, RunRecorder, TickRecord};
use crate::scenario::LoadedScenario;
use crate::sensors::SensorSet;
use crate::targets::ScenarioTargets;
use crate::LabError;
use sinew_engine::{ControllerChoice, ResidualSummary, Simulation, SimulationError};
use sinew_model::Model;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// How to run.
#[derive(Default)]
pub struct RunOptions<'a> {
    /// Pace the run to the wall clock (otherwise as fast as it goes).
    pub realtime: bool,
    /// Called now and then with the simulated time (s).
    pub progress: Option<&'a mut dyn FnMut(f64)>,
    /// Set from outside (Ctrl-C) to stop the run early; recordings and the report are written.
    pub stop: Option<&'a AtomicBool>,
    /// Called after every tick with the run's state; what it returns acts on the next tick
    /// (see [`crate::observe`]).
    pub observer: Option<&'a mut dyn FnMut(&TickView) -> HandPush>,
}

/// The recordings of a run (also written to its output folder).
pub struct RunRecordings {
    /// Simulated and target angles (deg), 100 Hz.
    pub coordinates: Recording,
    /// Excitation, activation, force and length of every muscle, 100 Hz.
    pub muscles: Recording,
    /// What acted on the hand, 100 Hz.
    pub hand_load: Recording,
    /// The virtual sensors at their rate.
    pub sensors: Recording,
    /// The controller's residual generalized forces (N m per free coordinate), 100 Hz, for
    /// controllers that compute them.
    pub residuals: Option<Recording>,
    /// The muscles' names, model order.
    pub muscle_names: Vec<String>,
}

impl std::fmt::Debug for RunRecordings {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("RunRecordings").field("rows", &self.coordinates.times().len()).field("muscles", &self.muscle_names.len()).finish()
    }
}

/// What a run produced.
#[derive(Debug)]
pub struct RunOutcome {
    /// The output folder.
    pub out: PathBuf,
    /// Simulated time reached (s).
    pub simulated: f64,
    /// Wall-clock time (s).
    pub wall: f64,
    /// Whether the whole duration ran (false: stopped by Ctrl-C or an error).
    pub complete: bool,
    /// Why it stopped early.
    pub stopped_because: Option<String>,
    /// Warnings (counted and described).
    pub warnings: Vec<String>,
    /// The controller's name.
    pub controller: String,
    /// The controller's residual statistics, if it computes residuals.
    pub residuals: Option<ResidualSummary>,
    /// The free coordinates' names, model order.
    pub coordinate_names: Vec<String>,
    /// The recordings.
    pub recordings: RunRecordings,
}

/// A scenario's person ready to follow its motion: the simulation on `model`, the lab (room,
/// grasps) at the motion's first pose at rest (a reaching motion's hand already where it
/// reaches for), the scenario's controller in the one tick ([`Pipeline`]), and the motion as
/// its targets. Every driver that follows a scenario builds it here: `sinew run`
/// ([`run_ticks`]), Python's `sinew.ScenarioRun`, and the same steps in `sinew-lab-ecs`'s
/// `LabPerson::from_scenario` (a room of its own replaced by the shared one).
pub struct ScenarioRun {
    /// The one tick, with the lab it steps.
    pub pipeline: Pipeline,
    /// The scenario's motion as targets.
    pub source: ScenarioTargets,
    /// What building it found (the motion's missing columns, frames the IK could not fit).
    pub warnings: Vec<String>,
}

impl ScenarioRun {
    /// Builds `loaded`'s person and room on `model`.
    pub fn new(loaded: &LoadedScenario, model: &Model) -> Result<ScenarioRun, LabError> {
        let sim = Simulation::new(model, loaded.scenario.simulation_options())?;
        let mut run = ScenarioRun::build(loaded, model, sim, |sim, pose| Lab::new(loaded, model, sim, pose))?;
        // A reaching motion starts with the hand where it reaches for.
        let first = run.source.first_pose(run.pipeline.lab());
        run.pipeline.lab_mut().place(&first)?;
        Ok(run)
    }

    /// `loaded`'s person on `arm` (an arm model of `model` shared with other people) in an
    /// empty room of its own, not yet placed: a shared room replaces it and places the person
    /// once its objects are in (sinew-lab-ecs's `LabPerson`).
    pub fn without_room(loaded: &LoadedScenario, model: &Model, arm: &std::sync::Arc<sinew_engine::ArmModel>) -> Result<ScenarioRun, LabError> {
        let sim = Simulation::on(arm.clone(), loaded.scenario.simulation_options())?;
        ScenarioRun::build(loaded, model, sim, |sim, pose| {
            let person = crate::Person::new(loaded, model, sim, pose)?;
            let (at, _) = person.hand_world(0.0);
            Ok(Lab::from_parts(person, crate::scene::Scene::empty(rapier3d_f64::prelude::Vector::from(at), loaded.scenario.dt)))
        })
    }

    /// The steps every way of building shares: the motion (its warnings kept), the lab made by
    /// `lab` at the motion's first pose at rest, the scenario's controller, the targets.
    fn build(
        loaded: &LoadedScenario,
        model: &Model,
        sim: Simulation,
        lab: impl FnOnce(Simulation, &[f64]) -> Result<Lab, LabError>,
    ) -> Result<ScenarioRun, LabError> {
        let s = &loaded.scenario;
        let mut warnings = Vec::new();
        let free = sim.coordinate_names().to_vec();
        let defaults = sim.coordinates().to_vec();
        let motion = TargetMotion::new(loaded, model, &free, &defaults)?;
        motion_warnings(&motion, model, &mut warnings);
        // Start at the motion's first pose, at rest.
        let lab = lab(sim, &motion.at(0.0))?;
        let choice: ControllerChoice = s.controller.choice();
        let spline = matches!(choice, ControllerChoice::Cmc(_));
        let source = ScenarioTargets::new(loaded, motion, &lab, spline);
        Ok(ScenarioRun { pipeline: Pipeline::new(lab, &choice), source, warnings })
    }

    /// One tick: the scenario's targets at this time, then every stage ([`Pipeline::tick`]).
    pub fn tick(&mut self) -> Result<(), LabError> {
        self.pipeline.tick(&mut self.source)
    }
}

/// The motion's warnings: columns a recording lacks, frames the IK could not fit.
fn motion_warnings(motion: &TargetMotion, model: &Model, warnings: &mut Vec<String>) {
    if let TargetMotion::Recorded { motion: recorded, free: indices, .. } = motion {
        warnings.extend(recorded.warnings.iter().cloned());
        let missing: Vec<&str> = recorded.missing(model).into_iter().filter(|name| indices.iter().any(|&i| model.coordinates[i].name == *name)).collect();
        if !missing.is_empty() {
            warnings.push(format!("the motion has no column for {}: held at the model's defaults", missing.join(", ")));
        }
    }
    if let TargetMotion::Sampled { skipped, hand, .. } = motion {
        if hand.1 > 0 {
            warnings.push(format!(
                "{} of {} hand frames could not be used (no right hand, too few points, or no body frame to hold) and were left out",
                hand.1,
                hand.0 + hand.1
            ));
        }
        if *skipped > 0 {
            warnings.push(format!("{skipped} tracked frames could not be fitted by IK (too few joints) and were left out"));
        }
    }
}

/// Runs `loaded` on `model`, writing recordings into `out` (the report is the caller's:
/// [`crate::report::write`], or [`crate::run`] for both).
pub fn run_ticks(loaded: &LoadedScenario, model: &Model, out: &Path, mut options: RunOptions) -> Result<RunOutcome, LabError> {
    let s = &loaded.scenario;
    std::fs::create_dir_all(out).map_err(|e| LabError::Output(format!("{}: {e}", out.display())))?;
    let started = Instant::now();
    let ScenarioRun { mut pipeline, mut source, mut warnings } = ScenarioRun::new(loaded, model)?;
    let free = pipeline.lab().simulation().coordinate_names().to_vec();
    let sensors = SensorSet::new(loaded);
    let sensor_labels = sensors.labels();
    let mut recorder = RunRecorder::create(out, loaded, &pipeline, sensor_labels.clone())?;
    let ticks = (s.duration / s.dt).round() as usize;
    let mut stopped_because = None;
    let mut last_sensors: Vec<f64> = Vec::new();

    for tick in 0..ticks {
        if options.stop.is_some_and(|flag| flag.load(Ordering::Relaxed)) {
            stopped_because = Some("interrupted (SIGINT/Ctrl-C or SIGTERM)".to_string());
            break;
        }
        match pipeline.tick(&mut source) {
            Ok(()) => {}
            Err(LabError::Simulation(error @ SimulationError::Diverged { .. })) => {
                stopped_because = Some(error.to_string());
                break;
            }
            Err(error) => return Err(error),
        }

        // Writeback: sensors and recordings.
        let lab = pipeline.lab();
        let now = lab.simulation().time();
        let record = TickRecord { sim: lab.simulation(), hand_load: lab.hand_load(), residuals: pipeline.controller().residuals() };
        recorder.record(
            &record,
            || recorded_target_pose(&source, &pipeline, now),
            || {
                last_sensors = sensors.read(&lab.sensor_frame());
                last_sensors.clone()
            },
        )?;
        if let Some(observer) = options.observer.as_mut() {
            let (thorax, heading) = lab.trunk(now);
            let view = TickView {
                sim: lab.simulation(),
                scene: lab.scene(),
                thorax,
                heading,
                sensor_labels: &sensor_labels,
                sensors: &last_sensors,
                hand_load: lab.hand_load().force,
            };
            let push = observer(&view);
            if push.stop {
                stopped_because = Some("stopped by the observer".to_string());
                break;
            }
            pipeline.lab_mut().set_hand_push(push.force);
        }
        if tick.is_multiple_of(100) {
            if let Some(progress) = options.progress.as_mut() {
                progress(now);
            }
            if options.realtime {
                let ahead = now - started.elapsed().as_secs_f64();
                if ahead > 0.0 {
                    std::thread::sleep(std::time::Duration::from_secs_f64(ahead));
                }
            }
        }
    }
    warnings.extend(run_warnings(&pipeline, &source));
    let lab = pipeline.lab();
    let recordings = recorder.finish()?;
    Ok(RunOutcome {
        out: out.to_path_buf(),
        simulated: lab.simulation().time(),
        wall: started.elapsed().as_secs_f64(),
        complete: stopped_because.is_none(),
        stopped_because,
        warnings,
        controller: pipeline.controller().name().to_string(),
        residuals: pipeline.controller().residual_summary(),
        coordinate_names: free,
        recordings,
    })
}
