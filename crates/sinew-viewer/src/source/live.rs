//! A live run: [`sinew_lab::run`] on its own thread, paced to the wall clock at the viewer's
//! speed, paused and stepped by the viewer, its newest state published as a [`Snapshot`],
//! and the viewer's drag applied to the hand. The run records as `sinew run` does (into the
//! folder given), so a live session can be replayed afterwards.

use crate::arcs::WrapArcs;
use crate::capture::{self, Placement};
use crate::error::ViewerError;
use crate::layout;
use crate::snapshot::{Layout, Snapshot};
use nalgebra::Vector3;
use sinew_lab::observe::{HandPush, TickView};
use sinew_lab::{LoadedScenario, RunOptions};
use sinew_model::Model;
use std::path::PathBuf;
use std::sync::mpsc;
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// What the viewer asks of the running simulation.
#[derive(Clone, Copy, Debug)]
pub struct LiveControl {
    /// Hold the simulation.
    pub paused: bool,
    /// Simulated seconds per wall-clock second.
    pub speed: f64,
    /// Ticks still to run while paused (a step).
    pub step_ticks: usize,
    /// The viewer's push on the hand (N, world).
    pub push: [f32; 3],
    /// End the run.
    pub quit: bool,
}

impl Default for LiveControl {
    fn default() -> Self {
        LiveControl { paused: false, speed: 1.0, step_ticks: 0, push: [0.0; 3], quit: false }
    }
}

/// State shared between the run's thread and the viewer.
#[derive(Default)]
struct Shared {
    control: Mutex<LiveControl>,
    wake: Condvar,
    latest: Mutex<Option<Snapshot>>,
    finished: Mutex<Option<String>>,
}

fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(|poisoned| poisoned.into_inner())
}

/// A running simulation.
pub struct Live {
    layout: Layout,
    shared: Arc<Shared>,
    thread: Option<JoinHandle<()>>,
}

/// How often the run publishes its state (wall clock).
const PUBLISH_EVERY: Duration = Duration::from_millis(8);

impl Live {
    /// Starts `loaded` on `model`, recording into `out`, held after its first tick if `paused`;
    /// returns once the first tick has run.
    pub fn start(loaded: LoadedScenario, model: Model, out: PathBuf, mesh_dirs: &[PathBuf], paused: bool) -> Result<Live, ViewerError> {
        let mut layout = layout::person(&loaded.scenario.name, &model, mesh_dirs, loaded.scenario.duration);
        let shared = Arc::new(Shared::default());
        lock(&shared.control).paused = paused;
        let (first_tx, first_rx) = mpsc::channel::<Layout>();
        let thread_shared = Arc::clone(&shared);
        let base = layout.clone();
        let thread = std::thread::Builder::new()
            .name("sinew-live".into())
            .spawn(move || {
                let shared = thread_shared;
                let outcome = run(&loaded, &model, out, base, &shared, first_tx);
                *lock(&shared.finished) = Some(match outcome {
                    Ok(o) if o.complete => format!("run complete ({:.1} s); recordings in {}", o.simulated, o.out.display()),
                    Ok(o) => format!("run stopped at {:.2} s: {}", o.simulated, o.stopped_because.unwrap_or_default()),
                    Err(e) => format!("run failed: {e}"),
                });
            })
            .map_err(|e| ViewerError::LiveStart(e.to_string()))?;
        match first_rx.recv() {
            Ok(room) => layout = room,
            Err(_) => {
                let _ = thread.join();
                let why = lock(&shared.finished).clone().unwrap_or_else(|| "no reason given".into());
                return Err(ViewerError::LiveStart(why));
            }
        }
        Ok(Live { layout, shared, thread: Some(thread) })
    }

    /// What is drawn.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The newest state.
    pub fn latest(&self) -> Option<Snapshot> {
        lock(&self.shared.latest).clone()
    }

    /// Changes the controls (`change` edits them) and wakes the run.
    pub fn control(&self, change: impl FnOnce(&mut LiveControl)) {
        change(&mut lock(&self.shared.control));
        self.shared.wake.notify_all();
    }

    /// The controls in force.
    pub fn controls(&self) -> LiveControl {
        *lock(&self.shared.control)
    }

    /// Why the run ended, once it has.
    pub fn finished(&self) -> Option<String> {
        lock(&self.shared.finished).clone()
    }
}

impl Drop for Live {
    fn drop(&mut self) {
        self.control(|c| c.quit = true);
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// The run's thread.
fn run(
    loaded: &LoadedScenario,
    model: &Model,
    out: PathBuf,
    base: Layout,
    shared: &Shared,
    first: mpsc::Sender<Layout>,
) -> Result<sinew_lab::RunOutcome, sinew_lab::LabError> {
    let hand = model.bodies.iter().position(|b| b.name == "hand");
    let hand_local = hand.map(|h| Vector3::from(model.bodies[h].mass_center)).unwrap_or_default();
    let arcs = WrapArcs::new(model);
    let mut first = Some((first, base));
    let mut handles = Vec::new();
    let mut anchor = (Instant::now(), 0.0f64, 1.0f64);
    let mut published = Instant::now() - PUBLISH_EVERY;
    // The push this tick applied (returned by the previous call): part of the view's hand load.
    let mut applied = [0.0f32; 3];
    let mut observer = |view: &TickView| -> HandPush {
        if let Some((sender, mut layout)) = first.take() {
            let (objects, h) = layout::room(view.scene);
            handles = h;
            layout.objects = objects;
            layout.sensor_labels = view.sensor_labels.to_vec();
            layout.warnings.extend(view.scene.warnings.iter().cloned());
            let _ = sender.send(layout);
        }
        let now_sim = view.sim.time();
        let mut control = lock(&shared.control);
        let mut stepped = false;
        loop {
            if control.quit {
                return HandPush { force: Vector3::zeros(), stop: true };
            }
            if !control.paused {
                break;
            }
            if control.step_ticks > 0 {
                control.step_ticks -= 1;
                stepped = true;
                break;
            }
            // Held: show where it stands, then wait for the viewer.
            publish(shared, view, &arcs, &handles, hand, &hand_local, applied);
            published = Instant::now();
            control = shared.wake.wait_timeout(control, Duration::from_millis(50)).map(|(g, _)| g).unwrap_or_else(|p| p.into_inner().0);
            anchor = (Instant::now(), now_sim, control.speed);
        }
        let push = control.push;
        let speed = control.speed.max(1e-3);
        drop(control);
        if stepped {
            anchor = (Instant::now(), now_sim, speed);
        } else {
            // Pace: simulated time runs `speed` times the wall clock from the last anchor.
            if speed != anchor.2 {
                anchor = (Instant::now(), now_sim, speed);
            }
            let due = anchor.1 + anchor.0.elapsed().as_secs_f64() * speed;
            let ahead = now_sim - due;
            if ahead > 0.002 {
                std::thread::sleep(Duration::from_secs_f64(ahead / speed));
            } else if ahead < -0.1 {
                anchor = (Instant::now(), now_sim, speed); // cannot keep up: do not race to catch up
            }
        }
        if published.elapsed() >= PUBLISH_EVERY || stepped {
            publish(shared, view, &arcs, &handles, hand, &hand_local, applied);
            published = Instant::now();
        }
        applied = push;
        HandPush { force: Vector3::new(push[0] as f64, push[1] as f64, push[2] as f64), stop: false }
    };
    std::fs::create_dir_all(&out).map_err(|e| sinew_lab::LabError::Output(format!("{}: {e}", out.display())))?;
    sinew_lab::run(loaded, model, &out, RunOptions { observer: Some(&mut observer), ..RunOptions::default() })
}

/// Makes the snapshot of `view` and puts it where the viewer reads it.
fn publish(
    shared: &Shared,
    view: &TickView,
    arcs: &WrapArcs,
    handles: &[rapier3d_f64::prelude::ColliderHandle],
    hand: Option<usize>,
    hand_local: &Vector3<f64>,
    push: [f32; 3],
) {
    let snapshot = snapshot(view, arcs, handles, hand, hand_local, push);
    *lock(&shared.latest) = Some(snapshot);
}

/// The snapshot of a tick.
pub fn snapshot(
    view: &TickView,
    arcs: &WrapArcs,
    handles: &[rapier3d_f64::prelude::ColliderHandle],
    hand: Option<usize>,
    hand_local: &Vector3<f64>,
    push: [f32; 3],
) -> Snapshot {
    let sim = view.sim;
    let placement = Placement { thorax: view.thorax, heading: view.heading };
    let muscles = capture::simulation_muscles(&placement, arcs, sim);
    let hand_point = hand.map(|h| capture::body_point(&placement, &sim.body_poses()[h], hand_local)).unwrap_or_default();
    Snapshot {
        time: sim.time(),
        ground: placement.ground(),
        bodies: capture::bodies(&placement, sim.body_poses()),
        muscles,
        objects: layout::room_poses(view.scene, handles),
        sensors: view.sensors.to_vec(),
        hand: hand_point,
        hand_load: capture::vector(&view.hand_load),
        push,
    }
}
