//! Issue 20, outputs and signals: `sinew import X.osim -o X.osim` overwrote its source, two runs
//! into one `--out` interleaved their rows, and SIGTERM (or Ctrl-C for `track`) ended a command
//! without its report and with empty recordings.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

fn sinew(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sinew")).args(args).output().expect("the sinew binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-outputs-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn text(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

const MOTION: &str = r#"motion: Scripted(keyframes: [(time: 0.0, degrees: {"shoulder_elv": 20.0}), (time: 2.0, degrees: {"shoulder_elv": 40.0})])"#;

#[test]
fn import_refuses_to_overwrite_its_source() {
    let dir = scratch("import");
    let model = dir.join("m.osim");
    std::fs::write(&model, "<OpenSimDocument/>").unwrap();
    // The same file, spelled another way.
    let same = dir.join(".").join("m.osim");
    let run = sinew(&["import", model.to_str().unwrap(), "-o", same.to_str().unwrap()]);
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("the output would overwrite the input") && stderr.contains("m.osim"), "{stderr}");
    assert_eq!(text(&model), "<OpenSimDocument/>");
}

#[test]
fn track_refuses_an_out_folder_that_holds_its_motion() {
    let dir = scratch("track-input");
    let motion = dir.join("coordinates.sto");
    let mot = "coordinates\nversion=1\nnRows=2\nnColumns=2\ninDegrees=yes\nendheader\ntime\tshoulder_elv\n0\t10\n1\t20\n";
    std::fs::write(&motion, mot).unwrap();
    let run = sinew(&["track", "--motion", motion.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("would overwrite the input") && stderr.contains("coordinates.sto"), "{stderr}");
    assert_eq!(text(&motion), mot);
}

#[test]
fn run_refuses_a_folder_another_process_writes_unless_forced_and_takes_over_a_stale_lock() {
    let dir = scratch("lock");
    let scenario = dir.join("short.ron");
    std::fs::write(&scenario, format!(r#"(name: "short", duration: 0.1, {MOTION})"#)).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let lock = out.join(".sinew.lock");
    // pid 1 is always running: another writer.
    std::fs::write(&lock, "1\n").unwrap();
    let busy = sinew(&["run", scenario.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(!busy.status.success());
    let stderr = String::from_utf8_lossy(&busy.stderr);
    assert!(stderr.contains("another sinew process (pid 1) is writing into this folder") && stderr.contains("--force"), "{stderr}");
    assert!(!out.join("coordinates.csv").exists());

    let forced = sinew(&["run", scenario.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--force"]);
    assert!(forced.status.success(), "{}", String::from_utf8_lossy(&forced.stderr));
    assert!(String::from_utf8_lossy(&forced.stderr).contains("process 1 is writing into this folder too"));
    assert!(!lock.exists(), "the lock is removed at the end");

    // pid_max on Linux is at most 2^22: a lock of pid 4194305 is stale.
    std::fs::write(&lock, "4194305\n").unwrap();
    let stale = sinew(&["run", scenario.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet"]);
    assert!(stale.status.success(), "{}", String::from_utf8_lossy(&stale.stderr));
    assert!(String::from_utf8_lossy(&stale.stderr).contains("stale lock of process 4194305 (no longer running) taken over"));
    assert!(!lock.exists());
}

#[test]
fn a_scenario_name_that_is_a_path_is_refused() {
    let dir = scratch("name");
    let scenario = dir.join("escape.ron");
    std::fs::write(&scenario, format!(r#"(name: "../../x", duration: 0.1, {MOTION})"#)).unwrap();
    let run = Command::new(env!("CARGO_BIN_EXE_sinew")).current_dir(&dir).args(["run", "escape.ron", "--quiet"]).output().unwrap();
    assert!(!run.status.success());
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(stderr.contains("escape.ron: name: `../../x` is not a plain folder name"), "{stderr}");
    assert!(!dir.join("../x").exists() && !dir.join("runs").exists());
}

/// Starts `sinew args`, waits until `started` exists (the command is writing), lets it run one
/// more second and sends `signal`; returns its output.
fn interrupt(args: &[&str], started: &Path, signal: &str) -> Output {
    let mut child: Child = Command::new(env!("CARGO_BIN_EXE_sinew")).args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    let since = Instant::now();
    while !started.exists() {
        assert!(since.elapsed() < Duration::from_secs(60), "{} never appeared", started.display());
        if let Some(status) = child.try_wait().unwrap() {
            panic!("ended before the signal: {status}: {}", String::from_utf8_lossy(&child.wait_with_output().unwrap().stderr));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_secs(1));
    let kill = Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status().unwrap();
    assert!(kill.success());
    let since = Instant::now();
    while child.try_wait().unwrap().is_none() {
        assert!(since.elapsed() < Duration::from_secs(30), "still running 30 s after SIG{signal}");
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Rows after the header of a CSV, and rows after `endheader` and the labels of a `.sto`.
fn data_rows(path: &Path) -> usize {
    let t = text(path);
    match t.find("endheader\n") {
        Some(end) => t[end..].lines().count().saturating_sub(2),
        None => t.lines().count().saturating_sub(1),
    }
}

#[test]
fn sigterm_ends_sinew_run_with_its_recordings_and_an_incomplete_report() {
    let dir = scratch("sigterm-run");
    let scenario = dir.join("long.ron");
    std::fs::write(&scenario, format!(r#"(name: "long", duration: 60.0, {MOTION})"#)).unwrap();
    let out = dir.join("out");
    let run = interrupt(&["run", scenario.to_str().unwrap(), "--out", out.to_str().unwrap(), "--quiet", "--realtime"], &out.join("sensors.csv"), "TERM");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("interrupted (SIGINT/Ctrl-C or SIGTERM)"), "{stderr}");
    let report = text(&out.join("report.md"));
    assert!(report.contains("INCOMPLETE") && report.contains("SIGTERM"), "{report}");
    // About one second at 100 Hz (coordinates) and 30 Hz (sensors) was recorded; at least 5 rows
    // each however loaded the machine (the run is paced to the wall clock, or falls behind it).
    for file in ["coordinates.sto", "coordinates.csv", "muscles.sto", "sensors.sto", "sensors.csv"] {
        assert!(data_rows(&out.join(file)) >= 5, "{file}: {}", text(&out.join(file)).lines().count());
    }
    assert!(!out.join(".sinew.lock").exists());
}

#[test]
fn sigterm_ends_sinew_serve_with_its_recordings_and_an_incomplete_report() {
    let dir = scratch("sigterm-serve");
    let config = dir.join("serve.ron");
    // Port 0: any free port; nothing listens on the discard port, outputs are counted refused.
    std::fs::write(&config, r#"(listen: "127.0.0.1:0", send_to: "127.0.0.1:9", duration: Some(60.0))"#).unwrap();
    let out = dir.join("out");
    let run = interrupt(&["serve", "--config", config.to_str().unwrap(), "--out", out.to_str().unwrap()], &out.join("muscles.csv"), "TERM");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(run.status.success(), "{stderr}");
    let report = text(&out.join("report.md"));
    assert!(report.contains("**INCOMPLETE: stopped at t = ") && report.contains("of 60 s by SIGINT/Ctrl-C or SIGTERM"), "{report}");
    // One second at 1 kHz, recorded every 10th tick: about 100 rows; at least 5 however loaded
    // the machine.
    for file in ["coordinates.sto", "coordinates.csv", "muscles.sto", "muscles.csv"] {
        assert!(data_rows(&out.join(file)) >= 5, "{file}: {}", text(&out.join(file)).lines().count());
    }
    assert!(!out.join(".sinew.lock").exists());
}

#[test]
fn ctrl_c_ends_sinew_track_with_its_recordings_and_an_incomplete_report() {
    let dir = scratch("sigint-track");
    // Ten minutes of a slow shoulder swing at 30 Hz: far longer than the test waits.
    let rows: Vec<String> = (0..18_000).map(|k| format!("{:.6}\t{:.6}", k as f64 / 30.0, 20.0 + 10.0 * (k as f64 / 300.0).sin())).collect();
    let motion = dir.join("swing.mot");
    std::fs::write(&motion, format!("swing\nversion=1\nnRows={}\nnColumns=2\ninDegrees=yes\nendheader\ntime\tshoulder_elv\n{}\n", rows.len(), rows.join("\n")))
        .unwrap();
    let out = dir.join("out");
    let run = interrupt(&["track", "--motion", motion.to_str().unwrap(), "--out", out.to_str().unwrap()], &out.join("sensors.csv"), "INT");
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    let stdout = String::from_utf8_lossy(&run.stdout);
    let last: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap_or("")).unwrap_or_else(|e| panic!("{e}: {stdout}"));
    assert!(last["rms_deg"]["shoulder_elv"].is_number(), "{last}");
    let report = text(&out.join("report.md"));
    assert!(report.contains("INCOMPLETE") && report.contains("interrupted"), "{report}");
    // At least 5 rows each (the run goes as fast as the machine lets it for about a second).
    for file in ["coordinates.sto", "coordinates.csv", "muscles.sto", "sensors.csv"] {
        assert!(data_rows(&out.join(file)) >= 5, "{file}: {}", text(&out.join(file)).lines().count());
    }
}
