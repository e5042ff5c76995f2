//! A bevy user's own App with sinew's living lab in it: a person walks up to the sliding door
//! of `assets/scenarios/door.ron`, takes its handle at 4 s and leads it along its rail (the
//! scenario's `Reach` motion on the door), letting go at 9 s.
//!
//! `cargo run --release --example living_lab_app -- --headless --seconds 10`
//!
//! Headless, the app is `bevy_time`'s `TimePlugin` with [`LabPlugin`] in `FixedUpdate` at the
//! lab's 1 ms (`with_time_step`), updated in a loop with ten fixed ticks per update
//! (`TimeUpdateStrategy::FixedTimesteps`): bevy's `MinimalPlugins` without its
//! `ScheduleRunnerPlugin` loop (the `bevy` crate itself is not a dependency). This build has
//! no window (sinew's viewer holds the renderer), so `--headless` is required. The last line
//! printed is one JSON object: the door's opening and the peak handle force.

use bevy_app::{App, FixedUpdate};
use bevy_ecs::prelude::*;
use bevy_time::{TimePlugin, TimeUpdateStrategy};
use sinew::lab::scenario::Object;
use sinew::lab::LabError;
use sinew::lab_ecs::{Door, DoorState, Grasp, LabPerson, LabPlugin, LabSet, PersonStatus};

/// The largest force the hand has put on the door's handle so far (N).
#[derive(Resource, Default)]
pub struct PeakHandleForce(pub f64);

/// A system of the user's, after the lab's Writeback: the handle's peak force.
fn watch_handle(doors: Query<&DoorState>, mut peak: ResMut<PeakHandleForce>) {
    for door in &doors {
        let [x, y, z] = door.handle_force;
        peak.0 = peak.0.max((x * x + y * y + z * z).sqrt());
    }
}

/// The app, with the door and the person spawned; returns it with the door's and the
/// person's entities.
pub fn build_app() -> Result<(App, Entity, Entity), LabError> {
    let loaded = sinew::lab::load(concat!(env!("CARGO_MANIFEST_DIR"), "/assets/scenarios/door.ron"))?;
    let model = sinew::model::embedded::default_model();
    let mut app = App::new();
    app.add_plugins((TimePlugin, LabPlugin::default().with_time_step()));
    app.insert_resource(TimeUpdateStrategy::FixedTimesteps(10));
    app.init_resource::<PeakHandleForce>();
    app.add_systems(FixedUpdate, watch_handle.after(LabSet::Writeback));

    // The door of door.ron, and its person reaching for the handle.
    let spec = loaded.scenario.objects.iter().find_map(|o| if let Object::Door(d) = o { Some(d.clone()) } else { None });
    let spec = spec.ok_or_else(|| LabError::Config("door.ron has no door".into()))?;
    let world = app.world_mut();
    let door = world.spawn(Door(spec)).id();
    let person = world.spawn(LabPerson::from_scenario(&loaded, &model)?).id();
    world.spawn((Grasp { target: door, spec: loaded.scenario.grasps[0].clone() }, ChildOf(person)));
    Ok((app, door, person))
}

/// Runs `app` until `person` has simulated `seconds` (or stopped).
pub fn run(app: &mut App, person: Entity, seconds: f64) -> PersonStatus {
    loop {
        app.update();
        let status = app.world().get::<PersonStatus>(person).cloned().unwrap_or_default();
        if status.time >= seconds - 1e-9 || status.error.is_some() {
            return status;
        }
    }
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let seconds = match args.iter().position(|a| a == "--seconds").map(|i| args.get(i + 1).and_then(|s| s.parse::<f64>().ok())) {
        None => 10.0,
        Some(Some(s)) if s > 0.0 && s.is_finite() => s,
        Some(_) => {
            eprintln!("--seconds takes a positive number of seconds");
            return std::process::ExitCode::from(2);
        }
    };
    if !args.iter().any(|a| a == "--headless") {
        eprintln!("this build has no window (the renderer lives in sinew-viewer): run with --headless");
        return std::process::ExitCode::from(2);
    }
    let (mut app, door, person) = match build_app() {
        Ok(built) => built,
        Err(error) => {
            eprintln!("error: {error}");
            return std::process::ExitCode::FAILURE;
        }
    };
    let started = std::time::Instant::now();
    let status = run(&mut app, person, seconds);
    let wall = started.elapsed().as_secs_f64();
    for warning in &status.warnings {
        eprintln!("warning: {warning}");
    }
    if let Some(error) = &status.error {
        eprintln!("error: {error}");
    }
    let opening = app.world().get::<DoorState>(door).map_or(f64::NAN, |d| d.opening);
    let peak = app.world().resource::<PeakHandleForce>().0;
    let line = serde_json::json!({
        "door_opening_m": opening,
        "peak_handle_force_n": peak,
        "simulated_s": status.time,
        "ticks": status.ticks,
        "wall_s": wall,
        "warnings": status.warnings.len(),
        "error": status.error,
    });
    println!("{line}");
    if status.error.is_some() {
        std::process::ExitCode::FAILURE
    } else {
        std::process::ExitCode::SUCCESS
    }
}
