//! Running a scenario: the article's loop with the room in it.
//!
//! Every 1 ms tick, in the pipeline's order:
//! 1. **Targets** — at the input rate (`sensors.rate`, 30 Hz like the article's camera and
//!    sensors) the motion gives a target pose and the paths give each muscle's target length
//!    there; between two input frames the targets are interpolated linearly (scripts and files
//!    know the next frame; linear keeps the PID's derivative finite and continuous in value).
//! 2. **Control** — the length PID turns length errors into excitations.
//! 3. **ExternalForce** — grasp springs, contacts from the last rapier step, replayed sensor
//!    forces and the sit-to-stand support act on the hand.
//! 4. **Activation, MuscleForce, Step** — the engine's tick.
//! 5. **Scene** — the grasps' and contacts' reactions push the rapier bodies, the hand proxy
//!    moves to the new hand, robots take their targets, rapier steps.
//! 6. **Writeback** — sensors at their rate, recordings at 100 Hz.
//!
//! Stages 3 to 5 are [`Lab::step`], which other drivers (a learning environment's policy in
//! place of the PID) use as well.
//!
//! The trunk (the model's ground, the thorax) is placed in the room by `person.thorax` and
//! moved kinematically along it; its acceleration is not fed back into the arm's dynamics (a
//! walk at a steady pace has none to speak of, and sit-to-stand rises in 2 s).

use crate::lab::Lab;
use crate::motion::TargetMotion;
use crate::observe::{HandPush, TickView};
use crate::record::Recording;
use crate::sensors::SensorSet;
use crate::scenario::LoadedScenario;
use crate::LabError;
use nalgebra::{Point3, Vector3};
use rapier3d_f64::prelude::Vector;
use sinew_control::{Controller, LengthPid, PidGains};
use sinew_engine::{Simulation, SimulationError, SimulationOptions};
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

/// What a run produced.
#[derive(Debug, Clone)]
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
}


/// Runs `loaded` on `model`, writing recordings, plots and the report into `out`.
pub fn run(loaded: &LoadedScenario, model: &Model, out: &Path, mut options: RunOptions) -> Result<RunOutcome, LabError> {
    let s = &loaded.scenario;
    std::fs::create_dir_all(out).map_err(|e| LabError::Output(format!("{}: {e}", out.display())))?;
    let started = Instant::now();
    let mut warnings: Vec<String> = Vec::new();
    let sim = Simulation::new(model, SimulationOptions { dt: s.dt, ..SimulationOptions::default() })?;
    let n = sim.muscle_names().len();
    let free = sim.coordinate_names().to_vec();
    let defaults = sim.coordinates().to_vec();
    let motion = TargetMotion::new(loaded, model, &free, &defaults)?;
    if let TargetMotion::Recorded { motion: recorded, free: indices, .. } = &motion {
        warnings.extend(recorded.warnings.iter().cloned());
        let missing: Vec<&str> = recorded.missing(model).into_iter().filter(|name| indices.iter().any(|&i| model.coordinates[i].name == *name)).collect();
        if !missing.is_empty() {
            warnings.push(format!("the motion has no column for {}: held at the model's defaults", missing.join(", ")));
        }
    }
    if let TargetMotion::Sampled { skipped, hand, .. } = &motion {
        if hand.1 > 0 {
            warnings.push(format!("{} of {} hand frames could not be used (no right hand, too few points, or no body frame to hold) and were left out", hand.1, hand.0 + hand.1));
        }
        if *skipped > 0 {
            warnings.push(format!("{skipped} tracked frames could not be fitted by IK (too few joints) and were left out"));
        }
    }

    // Start at the motion's first pose, at rest.
    let mut lab = Lab::new(loaded, model, sim, &motion.at(0.0))?;
    let (hand, hand_local) = lab.hand();
    let sensors = SensorSet::new(loaded);

    // Targets at input frames.
    let frame_period = 1.0 / s.sensors.rate;
    let mut lengths = crate::motion::TargetLengths::new(lab.simulation());
    let mut target_lengths = |pose: &[f64]| lengths.at(pose);
    let reach_object = match &s.motion {
        crate::scenario::Motion::Reach { object, .. } => Some(object.clone()),
        _ => None,
    };
    let ranges = lab.simulation().coordinate_ranges().to_vec();
    let unreached = std::cell::Cell::new(0.0f64);
    let skeleton = lab.simulation().skeleton().clone();
    // The target pose at `time`: the motion's, or, while the hand holds the reach object, the
    // pose nearest it that keeps the hand on the object's grasp point.
    let target_pose = |time: f64, lab: &Lab| -> Vec<f64> {
        let posture = motion.at(time);
        let Some(object) = &reach_object else { return posture };
        let (thorax, heading) = lab.trunk(time);
        let point = match lab.held_anchor(object) {
            Some(anchor) => lab.scene().anchor_state(&anchor).0,
            None => {
                // Not held yet: reach for where it would be held, from the posture's hand.
                let mut state = skeleton.new_state();
                skeleton.update(&posture, &mut state);
                let hand_model = (state.poses[hand] * Point3::from(hand_local)).coords;
                let hand_now = thorax + heading * hand_model;
                match lab.scene().grasp_point(object, Vector::from(hand_now)) {
                    Some(p) => p,
                    None => return posture,
                }
            }
        };
        let local = heading.inverse() * (Vector3::from(point) - thorax);
        let (pose, distance) = crate::reach::reach(&skeleton, hand, &hand_local, &local, &posture, &ranges);
        if distance > 0.02 {
            unreached.set(unreached.get().max(distance));
        }
        pose
    };
    // A reaching motion starts with the hand where it reaches for.
    let first = target_pose(0.0, &lab);
    lab.place(&first)?;
    let mut frame_index = 0usize;
    let mut frame_poses = (first, target_pose(frame_period, &lab));
    let mut frames = (target_lengths(&frame_poses.0), target_lengths(&frame_poses.1));
    let gains = PidGains { kp: s.controller.kp, ki: s.controller.ki, kd: s.controller.kd };
    let mut pid = LengthPid::new(n, gains);

    // Recordings.
    let degrees = |names: &[String], suffix: &str| names.iter().map(|c| format!("{c}{suffix}")).collect::<Vec<_>>();
    let mut coordinates = Recording::create(out, "coordinates", [degrees(&free, ""), degrees(&free, "_target")].concat(), true)?;
    let muscle_names = lab.simulation().muscle_names().to_vec();
    let mut muscles = Recording::create(
        out,
        "muscles",
        [degrees(&muscle_names, ".excitation"), degrees(&muscle_names, ".activation"), degrees(&muscle_names, ".force"), degrees(&muscle_names, ".length")].concat(),
        false,
    )?;
    let mut external = Recording::create(out, "hand_load", vec!["fx".into(), "fy".into(), "fz".into(), "tx".into(), "ty".into(), "tz".into()], false)?;
    let mut sensor_log = Recording::create(out, "sensors", sensors.labels(), false)?;

    let ticks = (s.duration / s.dt).round() as usize;
    let record_every = ((0.01 / s.dt).round() as usize).max(1);
    let sensor_every = ((frame_period / s.dt).round() as usize).max(1);
    let mut stopped_because = None;
    let mut excitations = vec![0.0; n];
    let sensor_labels = sensors.labels();
    let mut last_sensors: Vec<f64> = Vec::new();

    for tick in 0..ticks {
        let t = lab.simulation().time();
        if options.stop.is_some_and(|flag| flag.load(Ordering::Relaxed)) {
            stopped_because = Some("interrupted (SIGINT/Ctrl-C or SIGTERM)".to_string());
            break;
        }
        // Targets: the two input frames around t, linearly between.
        let frame = (t / frame_period).floor() as usize;
        if frame != frame_index {
            frame_index = frame;
            let pose = target_pose((frame + 1) as f64 * frame_period, &lab);
            let next = target_lengths(&pose);
            frames = (std::mem::take(&mut frames.1), next);
            frame_poses = (std::mem::take(&mut frame_poses.1), pose);
        }
        let w = (t / frame_period - frame as f64).clamp(0.0, 1.0);
        let targets: Vec<f64> = frames.0.iter().zip(&frames.1).map(|(a, b)| a + (b - a) * w).collect();

        // Control, then the grasps, the loads on the hand, the engine's tick and the room.
        pid.excite(lab.simulation().muscle_lengths(), &targets, s.dt, &mut excitations);
        match lab.step(&excitations) {
            Ok(()) => {}
            Err(LabError::Simulation(error @ SimulationError::Diverged { .. })) => {
                stopped_because = Some(error.to_string());
                break;
            }
            Err(error) => return Err(error),
        }

        // Sensors and recordings.
        let now = lab.simulation().time();
        if tick % sensor_every == 0 {
            last_sensors = sensors.read(&lab.sensor_frame());
            sensor_log.push(now, last_sensors.clone())?;
        }
        if tick % record_every == 0 {
            let sim = lab.simulation();
            let w = (now / frame_period - (now / frame_period).floor()).clamp(0.0, 1.0);
            let pose: Vec<f64> = frame_poses.0.iter().zip(&frame_poses.1).map(|(a, b)| a + (b - a) * w).collect();
            let row: Vec<f64> = sim.coordinates().iter().chain(&pose).map(|x| x.to_degrees()).collect();
            coordinates.push(now, row)?;
            let row: Vec<f64> = sim.excitations().iter().chain(sim.activations()).chain(sim.muscle_forces()).chain(sim.muscle_lengths()).copied().collect();
            // Excitations, activations, forces and loads acted over the tick that began at t.
            muscles.push(t, row)?;
            let load = lab.hand_load();
            external.push(t, vec![load.force.x, load.force.y, load.force.z, load.torque.x, load.torque.y, load.torque.z])?;
        }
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
            lab.set_hand_push(push.force);
        }
        if tick % 100 == 0 {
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
    warnings.extend(lab.warnings().iter().cloned());
    if unreached.get() > 0.0 {
        warnings.push(format!("the reaching motion could not put the hand on its target at some frames (up to {:.3} m away)", unreached.get()));
    }
    let glitches: usize = lab.simulation().path_glitches().iter().sum();
    if glitches > 0 {
        warnings.push(format!("{glitches} path evaluations refused as jumps to OpenSim's non-physiological wrap branches (muscles carried past them)"));
    }
    for recording in [&mut coordinates, &mut muscles, &mut external, &mut sensor_log] {
        recording.finish(out)?;
    }
    let outcome = RunOutcome {
        out: out.to_path_buf(),
        simulated: lab.simulation().time(),
        wall: started.elapsed().as_secs_f64(),
        complete: stopped_because.is_none(),
        stopped_because,
        warnings,
    };
    crate::report::write(loaded, &outcome, &coordinates, &muscles, &sensor_log, &muscle_names)?;
    Ok(outcome)
}
