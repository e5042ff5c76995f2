//! A live run in the viewer's own world: the scenario spawned as entities
//! ([`sinew_lab_ecs::spawn_scenario`]), stepped by [`sinew_lab_ecs::LabPlugin`]'s sets in the
//! [`LiveTick`] schedule, as many ticks a frame as the viewer's clock asks for (paused, stepped,
//! faster or slower), the viewer's drag applied to the hand. The person carries a
//! [`sinew_lab_ecs::Recorder`], so the run records the files `sinew run` writes (byte for byte
//! when nothing is pushed: `tests/sources.rs`) and its report when it ends or the viewer quits.
//! No thread, no copies: each frame's [`Snapshot`] is read from the world after its ticks.

use crate::arcs::WrapArcs;
use crate::capture::{self, Placement};
use crate::error::ViewerError;
use crate::layout;
use crate::snapshot::{Layout, Snapshot};
use bevy::app::App;
use bevy::ecs::prelude::*;
use bevy::ecs::schedule::ScheduleLabel;
use nalgebra::Vector3;
use rapier3d_f64::prelude::ColliderHandle;
use sinew_lab::LoadedScenario;
use sinew_lab_ecs::{LabPerson, LabPlugin, PersonStatus, Recorder, Room, Sensors};
use sinew_model::Model;
use std::path::PathBuf;

/// The schedule the live run's ticks run in (one run of it is one tick), driven by the
/// viewer's clock instead of bevy's fixed time step.
#[derive(ScheduleLabel, Debug, Clone, PartialEq, Eq, Hash)]
pub struct LiveTick;

/// At most this much simulated time per frame at speed 1 (s): a frame that took longer (a
/// window dragged, a slow renderer) does not make the run race to catch up.
const MAX_FRAME: f64 = 0.1;

/// Ticks a step runs (10 ms at the 1 ms tick).
const STEP_SECONDS: f64 = 0.01;

/// A live run: the person's entity in the app's world, what is drawn, the newest snapshot.
pub struct Live {
    loaded: LoadedScenario,
    layout: Layout,
    person: Entity,
    arcs: WrapArcs,
    handles: Vec<ColliderHandle>,
    hand: Option<usize>,
    hand_local: Vector3<f64>,
    dt: f64,
    ticks: u64,
    /// Ticks owed to the clock (fractional).
    owed: f64,
    latest: Option<Snapshot>,
    finished: Option<String>,
}

impl Live {
    /// Adds the lab to `app` (its sets in [`LiveTick`]), spawns `loaded` on `model` recording
    /// into `out`, and runs the first tick; a window is not needed.
    pub fn start(app: &mut App, loaded: LoadedScenario, model: &Model, out: PathBuf, mesh_dirs: &[PathBuf]) -> Result<Live, ViewerError> {
        let s = &loaded.scenario;
        let layout = layout::person(&s.name, model, mesh_dirs, s.duration);
        app.add_plugins(LabPlugin::default().with_dt(s.dt).in_schedule(LiveTick));
        let world = app.world_mut();
        let person = sinew_lab_ecs::spawn_scenario(&mut world.commands(), &loaded, model)?;
        world.flush();
        world.entity_mut(person).insert(Recorder::new(out));
        let hand = model.bodies.iter().position(|b| b.name == "hand");
        let mut live = Live {
            dt: s.dt,
            layout,
            person,
            arcs: WrapArcs::new(model),
            handles: Vec::new(),
            hand,
            hand_local: hand.map(|h| Vector3::from(model.bodies[h].mass_center)).unwrap_or_default(),
            ticks: 0,
            owed: 0.0,
            latest: None,
            finished: None,
            loaded,
        };
        live.tick(world, [0.0; 3], 1);
        if let Some(why) = world.get::<PersonStatus>(person).and_then(|s| s.error.clone()) {
            return Err(ViewerError::LiveStart(why));
        }
        let room = world.resource::<Room>();
        let (objects, handles) = layout::room(&room.scene);
        live.handles = handles;
        let layout = &mut live.layout;
        layout.objects = objects;
        layout.sensor_labels = world.get::<Sensors>(person).map(|s| s.labels.clone()).unwrap_or_default();
        layout.warnings.extend(room.warnings.iter().cloned());
        layout.warnings.extend(world.get::<LabPerson>(person).map(|p| p.build_warnings().to_vec()).unwrap_or_default());
        live.latest = live.snapshot(world, [0.0; 3]);
        Ok(live)
    }

    /// What is drawn.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The newest state.
    pub fn latest(&self) -> Option<&Snapshot> {
        self.latest.as_ref()
    }

    /// Why the run ended, once it has.
    pub fn finished(&self) -> Option<&str> {
        self.finished.as_deref()
    }

    /// The person's entity.
    pub fn person(&self) -> Entity {
        self.person
    }

    /// Runs the ticks one frame owes: `wall` seconds of the wall clock at `speed` while
    /// `playing`, or one step's ticks when `step`; the hand pushed with `push` (N, world) from
    /// the first of them. Ends the run (recordings and report) at the scenario's duration or
    /// when the person stops.
    pub fn advance(&mut self, world: &mut World, wall: f64, speed: f64, playing: bool, step: bool, push: [f32; 3]) {
        if self.finished.is_some() {
            return;
        }
        let ticks = if step {
            self.owed = 0.0;
            (STEP_SECONDS / self.dt).round() as u64
        } else if playing {
            self.owed = (self.owed + wall.min(MAX_FRAME) * speed / self.dt).min(MAX_FRAME * speed.max(1.0) / self.dt);
            let whole = self.owed.floor();
            self.owed -= whole;
            whole as u64
        } else {
            0
        };
        if ticks > 0 {
            self.tick(world, push, ticks);
        }
        if let Some(snapshot) = self.snapshot(world, push) {
            self.latest = Some(snapshot);
        }
    }

    /// Ends the run now, for the reason `why` (the viewer quits): recordings and report
    /// written.
    pub fn end(&mut self, world: &mut World, why: &str) {
        if self.finished.is_some() {
            return;
        }
        if let Some(mut recorder) = world.get_mut::<Recorder>(self.person) {
            recorder.stopping(why);
        }
        self.finish(world);
    }

    /// Runs up to `ticks` ticks, stopping at the duration or the person's error.
    fn tick(&mut self, world: &mut World, push: [f32; 3], ticks: u64) {
        let duration = (self.loaded.scenario.duration / self.dt).round() as u64;
        if let Some(mut person) = world.get_mut::<LabPerson>(self.person) {
            let force = Vector3::new(push[0] as f64, push[1] as f64, push[2] as f64);
            person.pipeline_mut().lab_mut().set_hand_push(force);
        }
        for _ in 0..ticks.min(duration.saturating_sub(self.ticks)) {
            world.run_schedule(LiveTick);
            self.ticks += 1;
            if world.get::<PersonStatus>(self.person).is_none_or(|s| s.error.is_some()) {
                break;
            }
        }
        let stopped = world.get::<PersonStatus>(self.person).is_none_or(|s| s.error.is_some());
        if self.ticks >= duration || stopped {
            self.finish(world);
        }
    }

    /// Ends the recording and writes the report; says so in [`Live::finished`].
    fn finish(&mut self, world: &mut World) {
        let person = self.person;
        let outcome = world.resource_scope(|world, room: Mut<Room>| {
            let mut entity = world.get_entity_mut(person).map_err(|e| e.to_string())?;
            let status = entity.get::<PersonStatus>().cloned().unwrap_or_default();
            let mut recorder = entity.take::<Recorder>().ok_or("the run has no recorder")?;
            let person = entity.get::<LabPerson>().ok_or("the person is gone")?;
            let outcome = recorder.finish(person, &status, &room).map_err(|e| e.to_string())?;
            sinew_lab::report::write(&self.loaded, &outcome).map_err(|e| e.to_string())?;
            Ok::<_, String>(outcome)
        });
        self.finished = Some(match outcome {
            Ok(o) if o.complete => format!("run complete ({:.1} s); recordings in {}", o.simulated, o.out.display()),
            Ok(o) => format!("run stopped at {:.2} s: {}", o.simulated, o.stopped_because.unwrap_or_default()),
            Err(e) => format!("run failed: {e}"),
        });
    }

    /// The snapshot of the world now.
    fn snapshot(&self, world: &World, push: [f32; 3]) -> Option<Snapshot> {
        let person = world.get::<LabPerson>(self.person)?;
        let sensors = world.get::<Sensors>(self.person)?;
        let status = world.get::<PersonStatus>(self.person)?;
        let room = world.get_resource::<Room>()?;
        Some(person.with_pipeline(|pipeline| {
            let lab = pipeline.lab();
            let sim = lab.simulation();
            let (thorax, heading) = lab.trunk(sim.time());
            let placement = Placement { thorax, heading };
            let hand = self.hand.map(|h| capture::body_point(&placement, &sim.body_poses()[h], &self.hand_local)).unwrap_or_default();
            Snapshot {
                time: sim.time(),
                ground: placement.ground(),
                bodies: capture::bodies(&placement, sim.body_poses()),
                muscles: capture::simulation_muscles(&placement, &self.arcs, sim),
                objects: layout::room_poses(&room.scene, &self.handles),
                sensors: sensors.values.clone(),
                hand,
                hand_load: capture::vector(&Vector3::from(status.hand_load)),
                push,
            }
        }))
    }
}
