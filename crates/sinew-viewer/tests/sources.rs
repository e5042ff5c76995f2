//! The viewer's sources without a renderer: a live run in the app's own world obeys pause and
//! step, takes the viewer's push on the hand, and records `sinew run`'s files byte for byte
//! when nothing pushes; its recording replays with the same muscles, paths and door.

use bevy::app::App;
use sinew_viewer::source::{Live, Replay};
use std::path::{Path, PathBuf};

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

/// A frame of the viewer at 20 fps (the wall-clock seconds between frames).
const FRAME: f64 = 0.05;

#[test]
fn a_live_run_pauses_takes_a_push_and_replays() {
    let model = sinew_model::embedded::default_model();
    let out = temp("viewer-live-door");
    let mut app = App::new();
    let mut live = Live::start(&mut app, door(0.6), &model, out.clone(), &[]).expect("the live run starts");
    assert_eq!(live.layout().muscle_names.len(), 50);
    assert!(live.layout().objects.iter().any(|o| o.name == "door"), "the door is in the room");
    let world = app.world_mut();

    // Held after its first tick: frames while paused run nothing.
    for _ in 0..5 {
        live.advance(world, FRAME, 1.0, false, false, [0.0; 3]);
    }
    let held = live.latest().expect("a snapshot while paused").time;
    assert!((held - 0.001).abs() < 1e-9, "paused after the first tick, got t = {held}");

    // A step runs 10 ticks.
    live.advance(world, FRAME, 1.0, false, true, [0.0; 3]);
    let stepped = live.latest().unwrap().time;
    assert!((stepped - 0.011).abs() < 1e-9, "a 10 ms step, got t = {stepped}");

    // Playing at 4x: a 20 fps frame runs 200 ticks; a 50 N push along +y acts on the hand.
    live.advance(world, FRAME, 4.0, true, false, [0.0, 50.0, 0.0]);
    let played = live.latest().unwrap().time;
    assert!((played - 0.211).abs() < 1e-9, "4x for 50 ms of wall clock runs 0.2 s, got t = {played}");
    while live.finished().is_none() {
        live.advance(world, FRAME, 4.0, true, false, [0.0, 50.0, 0.0]);
    }
    assert!(live.finished().unwrap().starts_with("run complete"), "{:?}", live.finished());
    let last = live.latest().expect("a last snapshot");
    assert!((last.time - 0.6).abs() < 1e-9, "ran to the duration: {}", last.time);
    assert!(last.push[1] > 49.0, "the push was applied: {:?}", last.push);
    assert!(last.hand_load[1] > 40.0, "the hand load includes the push: {:?}", last.hand_load);
    assert!(last.muscles.iter().all(|m| m.path.len() >= 2), "every muscle has a drawn path");
    assert!(out.join("report.md").is_file(), "the report is written when the run ends");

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
fn the_live_mode_records_sinew_runs_files_byte_for_byte() {
    // Played at any speed, paused and stepped on the way: the same ticks, the same files.
    let model = sinew_model::embedded::default_model();
    for (scenario, duration) in [("door.ron", 6.0), ("validation.ron", 3.0), ("rt1_bed_40cm.ron", 3.0)] {
        let mut loaded = sinew_lab::load(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenarios").join(scenario)).unwrap();
        loaded.scenario.duration = duration;
        let offline = temp(&format!("viewer-offline-{scenario}"));
        let outcome = sinew_lab::run(&loaded, &model, &offline, sinew_lab::RunOptions::default()).unwrap();
        assert!(outcome.complete, "{scenario}: {:?}", outcome.stopped_because);

        let viewed = temp(&format!("viewer-live-{scenario}"));
        let mut app = App::new();
        let mut live = Live::start(&mut app, loaded.clone(), &model, viewed.clone(), &[]).unwrap();
        let world = app.world_mut();
        let mut frame = 0;
        while live.finished().is_none() {
            let (playing, step, speed) = match frame % 7 {
                0 => (false, false, 1.0),
                1 => (false, true, 1.0),
                2 => (true, false, 0.5),
                _ => (true, false, 16.0),
            };
            live.advance(world, FRAME, speed, playing, step, [0.0; 3]);
            frame += 1;
        }
        assert!(live.finished().unwrap().starts_with("run complete"), "{scenario}: {:?}", live.finished());
        let list = |dir: &Path| {
            let mut files: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().file_name()).collect();
            files.sort();
            files
        };
        let files = list(&offline);
        assert_eq!(files, list(&viewed), "{scenario}: the same files");
        // Every file the same, but for the reports' wall-clock figures (how fast it ran: the
        // live run's time includes the frames paused): those lines are left out of both.
        let wall_clock = |bytes: Vec<u8>| -> Vec<u8> {
            let text = String::from_utf8_lossy(&bytes).into_owned();
            text.lines().filter(|l| !l.contains("wall_seconds") && !l.contains("of wall-clock time")).collect::<Vec<_>>().join("\n").into_bytes()
        };
        for file in &files {
            let (mut a, mut b) = (std::fs::read(offline.join(file)).unwrap(), std::fs::read(viewed.join(file)).unwrap());
            if file.to_string_lossy().starts_with("report.") {
                (a, b) = (wall_clock(a), wall_clock(b));
            }
            assert!(a == b, "{scenario}: {} differs ({} against {} bytes)", file.to_string_lossy(), a.len(), b.len());
        }
        println!("{scenario} ({duration} s): {} files of the viewer's live mode byte-identical to sinew run's (the reports but for their wall-clock line), {frame} frames", files.len());
    }
}

#[test]
fn a_missing_recording_is_named() {
    let model = sinew_model::embedded::default_model();
    let error = Replay::open(door(0.5), &model, Path::new("/nonexistent/run"), &[]).err().expect("no recording there").to_string();
    assert!(error.contains("coordinates.csv"), "{error}");
}
