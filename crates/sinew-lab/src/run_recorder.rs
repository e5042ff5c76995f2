//! A run's recordings, written by whichever driver steps the person: `sinew run`
//! ([`crate::run_ticks`]), the ECS (`sinew-lab-ecs`'s `Recorder`), the viewer's live mode.
//! Each driver calls [`RunRecorder::record`] once after every tick; the rows, their sampling
//! and their times are the recorder's, so every driver writes the same files.
//!
//! Sampling: the sensors once a sensor frame (the scenario's `sensors.rate`), stamped with the
//! time after the tick; coordinates every 10 ms, stamped after the tick; excitations,
//! activations, forces and the hand's load every 10 ms, stamped with the time the tick began
//! (they acted over it).

use crate::person::HandLoad;
use crate::pipeline::Pipeline;
use crate::record::Recording;
use crate::runner::RunRecordings;
use crate::scenario::LoadedScenario;
use crate::targets::ScenarioTargets;
use crate::LabError;
use sinew_engine::Simulation;
use std::path::{Path, PathBuf};

/// Seconds between the coordinate, muscle and hand-load rows.
const RECORD_PERIOD: f64 = 0.01;

/// The recordings of one person's run, and where they are written.
pub struct RunRecorder {
    out: PathBuf,
    coordinates: Recording,
    muscles: Recording,
    hand_load: Recording,
    sensors: Recording,
    residuals: Option<Recording>,
    muscle_names: Vec<String>,
    record_every: u64,
    sensor_every: u64,
    /// Ticks recorded so far.
    ticks: u64,
    /// When the next tick begins (the time after the last one).
    began: f64,
}

/// One tick's state, as a driver hands it to [`RunRecorder::record`].
pub struct TickRecord<'a> {
    /// The person's simulation after the tick.
    pub sim: &'a Simulation,
    /// What acted on the hand over the tick.
    pub hand_load: HandLoad,
    /// The controller's residual generalized forces over the tick (N m), if it has them.
    pub residuals: Option<&'a [f64]>,
}

impl RunRecorder {
    /// Creates the recordings of `loaded`'s person, stepped by `pipeline`, in `out` (made if
    /// missing), with the sensor channels `sensor_labels`.
    pub fn create(out: &Path, loaded: &LoadedScenario, pipeline: &Pipeline, sensor_labels: Vec<String>) -> Result<RunRecorder, LabError> {
        let s = &loaded.scenario;
        std::fs::create_dir_all(out).map_err(|e| LabError::Output(format!("{}: {e}", out.display())))?;
        let sim = pipeline.lab().simulation();
        let free = sim.coordinate_names();
        let suffixed = |names: &[String], suffix: &str| names.iter().map(|c| format!("{c}{suffix}")).collect::<Vec<_>>();
        let coordinates = Recording::create(out, "coordinates", [suffixed(free, ""), suffixed(free, "_target")].concat(), true)?;
        let muscle_names = sim.muscle_names().to_vec();
        let muscle_columns = [
            suffixed(&muscle_names, ".excitation"),
            suffixed(&muscle_names, ".activation"),
            suffixed(&muscle_names, ".force"),
            suffixed(&muscle_names, ".length"),
        ]
        .concat();
        let muscles = Recording::create(out, "muscles", muscle_columns, false)?;
        let load_columns = ["fx", "fy", "fz", "tx", "ty", "tz"].map(String::from).to_vec();
        let hand_load = Recording::create(out, "hand_load", load_columns, false)?;
        let sensors = Recording::create(out, "sensors", sensor_labels, false)?;
        let residuals = match pipeline.controller().residuals() {
            Some(_) => Some(Recording::create(out, "residuals", suffixed(free, ""), false)?),
            None => None,
        };
        Ok(RunRecorder {
            out: out.to_path_buf(),
            coordinates,
            muscles,
            hand_load,
            sensors,
            residuals,
            muscle_names,
            record_every: ((RECORD_PERIOD / s.dt).round() as u64).max(1),
            sensor_every: ((1.0 / s.sensors.rate / s.dt).round() as u64).max(1),
            ticks: 0,
            began: sim.time(),
        })
    }

    /// Whether the tick about to be recorded samples the sensors (their reading is asked for
    /// only then).
    pub fn samples_sensors(&self) -> bool {
        self.ticks.is_multiple_of(self.sensor_every)
    }

    /// Records the tick that just ran: `tick`'s state, the coordinates' targets
    /// `target_pose()` (rad, the free coordinates' order) when a coordinate row is due, and the
    /// sensors' reading `sensors()` when [`RunRecorder::samples_sensors`].
    pub fn record(&mut self, tick: &TickRecord, target_pose: impl FnOnce() -> Vec<f64>, sensors: impl FnOnce() -> Vec<f64>) -> Result<(), LabError> {
        let now = tick.sim.time();
        let began = self.began;
        if self.samples_sensors() {
            self.sensors.push(now, sensors())?;
        }
        if self.ticks.is_multiple_of(self.record_every) {
            let sim = tick.sim;
            let row: Vec<f64> = sim.coordinates().iter().chain(&target_pose()).map(|x| x.to_degrees()).collect();
            self.coordinates.push(now, row)?;
            let row: Vec<f64> = sim.excitations().iter().chain(sim.activations()).chain(sim.muscle_forces()).chain(sim.muscle_lengths()).copied().collect();
            self.muscles.push(began, row)?;
            let (f, m) = (tick.hand_load.force, tick.hand_load.torque);
            self.hand_load.push(began, vec![f.x, f.y, f.z, m.x, m.y, m.z])?;
            if let (Some(log), Some(residuals)) = (self.residuals.as_mut(), tick.residuals) {
                log.push(began, residuals.to_vec())?;
            }
        }
        self.ticks += 1;
        self.began = now;
        Ok(())
    }

    /// Writes every CSV's rows out now (a live run's safety on a signal; the `.sto` files are
    /// written by [`RunRecorder::finish`]).
    pub fn flush(&mut self) -> Result<(), LabError> {
        for recording in self.recordings_mut() {
            recording.flush()?;
        }
        Ok(())
    }

    /// Ends the recordings: the CSVs flushed and the `.sto` files written.
    pub fn finish(mut self) -> Result<RunRecordings, LabError> {
        let out = self.out.clone();
        for recording in self.recordings_mut() {
            recording.finish(&out)?;
        }
        Ok(RunRecordings {
            coordinates: self.coordinates,
            muscles: self.muscles,
            hand_load: self.hand_load,
            sensors: self.sensors,
            residuals: self.residuals,
            muscle_names: self.muscle_names,
        })
    }

    /// The sensor channels recorded.
    pub fn sensor_labels(&self) -> &[String] {
        self.sensors.labels()
    }

    /// The output folder.
    pub fn out(&self) -> &Path {
        &self.out
    }

    fn recordings_mut(&mut self) -> impl Iterator<Item = &mut Recording> {
        [&mut self.coordinates, &mut self.muscles, &mut self.hand_load, &mut self.sensors].into_iter().chain(self.residuals.as_mut())
    }
}

/// The coordinates' targets at time `t` as the recordings show them: the tracked frames'
/// pose (a recording's, sampled) when the targets come from frames, else the pose of the
/// targets the tick used.
pub fn recorded_target_pose(source: &ScenarioTargets, pipeline: &Pipeline, t: f64) -> Vec<f64> {
    source.frames().map_or_else(|| pipeline.frame().pose.clone(), |f| f.pose_at(t))
}

/// What a finished run of `pipeline` following `source` warns of: targets refused, the
/// person's warnings (grasps), a reach that missed, paths carried past OpenSim's jumps.
pub fn run_warnings(pipeline: &Pipeline, source: &ScenarioTargets) -> Vec<String> {
    let mut warnings = pipeline.target_warnings();
    let lab = pipeline.lab();
    warnings.extend(lab.warnings().iter().cloned());
    if source.unreached > 0.0 {
        warnings.push(format!("the reaching motion could not put the hand on its target at some frames (up to {:.3} m away)", source.unreached));
    }
    let glitches: usize = lab.simulation().path_glitches().iter().sum();
    if glitches > 0 {
        warnings.push(format!("{glitches} path evaluations refused as jumps to OpenSim's non-physiological wrap branches (muscles carried past them)"));
    }
    warnings
}
