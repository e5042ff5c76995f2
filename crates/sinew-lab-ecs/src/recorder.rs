//! Recording a person as `sinew run` records: put a [`Recorder`] on a [`LabPerson`] and the
//! lab's sets write the same files (`coordinates`, `muscles`, `hand_load`, `sensors`, and
//! `residuals` for controllers that have them; `.csv` as they come, `.sto` at the end) through
//! [`sinew_lab::RunRecorder`], the recorder every driver shares.
//!
//! The recording starts in SyncBackend once the person is placed and takes a row after each of
//! their ticks in Writeback. [`Recorder::finish`] ends it and returns the run's outcome, from
//! which [`sinew_lab::report::write`] writes `sinew run`'s report.

use crate::components::{LabPerson, PersonStatus, PersonTargets, Room, Sensors};
use bevy_ecs::prelude::*;
use sinew_lab::run_recorder::{recorded_target_pose, run_warnings, TickRecord};
use sinew_lab::{LabError, RunOutcome, RunRecorder};
use std::path::PathBuf;
use std::sync::Mutex;
use std::time::Instant;

/// Records its person's run into a folder (see the module's documentation).
#[derive(Component)]
pub struct Recorder {
    out: PathBuf,
    recorder: Mutex<Option<RunRecorder>>,
    /// The person's ticks recorded.
    recorded: u64,
    started: Instant,
    /// Why the recording stopped early (it cannot be written).
    failed: Option<String>,
    /// Why the run is being ended early ([`Recorder::stopping`]).
    stopping: Option<String>,
}

impl Recorder {
    /// Records into `out` (made if missing) from the person's first tick.
    pub fn new(out: impl Into<PathBuf>) -> Recorder {
        Recorder { out: out.into(), recorder: Mutex::new(None), recorded: 0, started: Instant::now(), failed: None, stopping: None }
    }

    /// The output folder.
    pub fn out(&self) -> &std::path::Path {
        &self.out
    }

    /// Why the recording stopped early, if it did (an output that cannot be written).
    pub fn failed(&self) -> Option<&str> {
        self.failed.as_deref()
    }

    /// Notes why the run is ended before its duration (the app quits, the user stops it): the
    /// report's reason. Rows are still taken until [`Recorder::finish`].
    pub fn stopping(&mut self, why: impl Into<String>) {
        self.stopping = Some(why.into());
    }

    /// Writes the CSVs' rows out now (on a signal, before a risky step).
    pub fn flush(&mut self) -> Result<(), LabError> {
        match self.recorder.get_mut().unwrap_or_else(|e| e.into_inner()).as_mut() {
            Some(recorder) => recorder.flush(),
            None => Ok(()),
        }
    }

    /// Ends the recording of `person` (whose status is `status`): the `.sto` files written, and
    /// the run's outcome as `sinew run` returns it (its warnings those of the person, the
    /// room's, the motion's and the targets'). Errors if the person never started.
    pub fn finish(&mut self, person: &LabPerson, status: &PersonStatus, room: &Room) -> Result<RunOutcome, LabError> {
        let recorder = self.recorder.get_mut().unwrap_or_else(|e| e.into_inner()).take();
        let Some(recorder) = recorder else {
            return Err(LabError::Output(format!(
                "{}: nothing was recorded (the person never ticked, or the recording was finished already)",
                self.out.display()
            )));
        };
        let recordings = recorder.finish()?;
        let targets = person.targets.lock().unwrap_or_else(|e| e.into_inner());
        person.with_pipeline(|pipeline| {
            let loaded = pipeline.lab().scenario();
            let mut warnings = person.build_warnings().to_vec();
            warnings.extend(room.warnings.iter().cloned());
            match &*targets {
                PersonTargets::Scenario(source) => warnings.extend(run_warnings(pipeline, source)),
                PersonTargets::Source(_) => {
                    warnings.extend(pipeline.target_warnings());
                    warnings.extend(pipeline.lab().warnings().iter().cloned());
                }
            }
            let sim = pipeline.lab().simulation();
            let duration_ticks = (loaded.scenario.duration / loaded.scenario.dt).round() as u64;
            let stopped_because = status.error.clone().or_else(|| self.failed.clone()).or_else(|| self.stopping.clone());
            Ok(RunOutcome {
                out: self.out.clone(),
                simulated: sim.time(),
                wall: self.started.elapsed().as_secs_f64(),
                complete: stopped_because.is_none() && status.ticks >= duration_ticks,
                stopped_because: stopped_because
                    .or_else(|| (status.ticks < duration_ticks).then(|| format!("ended before the scenario's {} s", loaded.scenario.duration))),
                warnings,
                controller: pipeline.controller().name().to_string(),
                residuals: pipeline.controller().residual_summary(),
                coordinate_names: sim.coordinate_names().to_vec(),
                recordings,
            })
        })
    }
}

/// SyncBackend (after the people are placed): a recorder whose person is placed starts, its
/// sensor channels those the person's sensors read in this room.
pub(crate) fn start_recorders(room: Res<Room>, mut people: Query<(&mut LabPerson, &mut Recorder)>) {
    for (mut person, mut recorder) in &mut people {
        let recorder = &mut *recorder;
        let slot = recorder.recorder.get_mut().unwrap_or_else(|e| e.into_inner());
        if slot.is_some() || recorder.recorded > 0 || recorder.failed.is_some() || !person.placed {
            continue;
        }
        let person = &mut *person;
        let pipeline = person.pipeline.get_mut().unwrap_or_else(|e| e.into_inner());
        let p = pipeline.lab().person();
        let start = p.scenario().scenario.person.thorax[0].position;
        let labels = sinew_lab::sensors::SensorSet::of(&room.scene.objects, [start[0], start[2]]).labels();
        match RunRecorder::create(&recorder.out, p.scenario(), pipeline, labels) {
            Ok(created) => {
                *slot = Some(created);
                recorder.started = Instant::now();
            }
            Err(error) => recorder.failed = Some(error.to_string()),
        }
    }
}

/// Writeback (after the state is read back): a row for each tick a recorded person ran. The
/// sensors' channels are the recording's: a channel gone from the room reads NaN, a new one is
/// left out.
pub(crate) fn record(mut people: Query<(&mut LabPerson, &PersonStatus, &Sensors, &mut Recorder)>) {
    for (mut person, status, sensors, mut recorder) in &mut people {
        let recorder = &mut *recorder;
        if status.ticks <= recorder.recorded {
            continue;
        }
        recorder.recorded = status.ticks;
        let slot = recorder.recorder.get_mut().unwrap_or_else(|e| e.into_inner());
        let Some(run) = slot.as_mut() else { continue };
        let person = &mut *person;
        let targets = person.targets.get_mut().unwrap_or_else(|e| e.into_inner());
        let pipeline = person.pipeline.get_mut().unwrap_or_else(|e| e.into_inner());
        let lab = pipeline.lab();
        let now = lab.simulation().time();
        let tick = TickRecord { sim: lab.simulation(), hand_load: lab.hand_load(), residuals: pipeline.controller().residuals() };
        let target_pose = || match &*targets {
            PersonTargets::Scenario(source) => recorded_target_pose(source, pipeline, now),
            PersonTargets::Source(_) => pipeline.frame().pose.clone(),
        };
        let reading = if run.samples_sensors() {
            let labels = run.sensor_labels();
            if labels == sensors.labels.as_slice() {
                sensors.values.clone()
            } else {
                labels.iter().map(|l| sensors.get(l).unwrap_or(f64::NAN)).collect()
            }
        } else {
            Vec::new()
        };
        if let Err(error) = run.record(&tick, target_pose, move || reading) {
            recorder.failed = Some(error.to_string());
            *slot = None;
        }
    }
}
