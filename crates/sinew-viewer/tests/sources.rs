//! The viewer's sources without a renderer: a live run publishes snapshots, obeys pause and
//! takes the viewer's push on the hand; its recording replays with the same muscles, paths and
//! door.

use sinew_viewer::source::{Live, Replay};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// The door scenario, shortened to `duration` seconds.
fn door(duration: f64) -> sinew_lab::LoadedScenario {
    let base = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios");
    let text = std::fs::read_to_string(base.join("door.ron")).expect("the door scenario");
    let text = text.replace("duration: 10.0", &format!("duration: {duration}"));
    sinew_lab::parse(&text, "door.ron (shortened)", base).expect("the shortened door scenario parses")
}

fn temp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Waits up to `limit` for `done`.
fn wait_for(limit: Duration, mut done: impl FnMut() -> bool) -> bool {
    let start = Instant::now();
    while start.elapsed() < limit {
        if done() {
            return true;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    false
}

#[test]
fn a_live_run_pauses_takes_a_push_and_replays() {
    let model = sinew_model::embedded::default_model();
    let out = temp("viewer-live-door");
    let live = Live::start(door(0.6), model.clone(), out.clone(), &[], true).expect("the live run starts");
    assert_eq!(live.layout().muscle_names.len(), 50);
    assert!(live.layout().objects.iter().any(|o| o.name == "door"), "the door is in the room");

    // Held after its first tick.
    std::thread::sleep(Duration::from_millis(200));
    let held = live.latest().expect("a snapshot while paused");
    assert!(held.time < 0.01, "paused at the start, got t = {}", held.time);

    // A 10-tick step, then play at 4x with a 50 N push along +y.
    live.control(|c| c.step_ticks = 10);
    assert!(wait_for(Duration::from_secs(5), || live.latest().is_some_and(|s| s.time >= 0.0105)), "the step ran");
    live.control(|c| {
        c.paused = false;
        c.speed = 4.0;
        c.push = [0.0, 50.0, 0.0];
    });
    assert!(wait_for(Duration::from_secs(60), || live.finished().is_some()), "the run ends");
    let last = live.latest().expect("a last snapshot");
    assert!(last.push[1] > 49.0, "the push was applied: {:?}", last.push);
    assert!(last.hand_load[1] > 40.0, "the hand load includes the push: {:?}", last.hand_load);
    assert!(last.muscles.iter().all(|m| m.path.len() >= 2), "every muscle has a drawn path");
    drop(live);

    // The recording replays.
    let mut replay = Replay::open(door(0.6), &model, &out, &[]).expect("the live run's recording opens");
    let end = replay.layout().duration;
    assert!(end > 0.5, "recorded to {end}");
    let first = replay.at(0.0);
    let later = replay.at(end);
    assert_eq!(later.muscles.len(), 50);
    assert!(later.muscles.iter().all(|m| m.path.len() >= 2));
    assert_ne!(first.bodies, later.bodies, "the arm moved");
    assert_eq!(replay.at(99.0).time, end, "time is clamped to the recording");
}

#[test]
fn a_missing_recording_is_named() {
    let model = sinew_model::embedded::default_model();
    let error = Replay::open(door(0.5), &model, Path::new("/nonexistent/run"), &[]).err().expect("no recording there").to_string();
    assert!(error.contains("coordinates.csv"), "{error}");
}
