//! The README's end-to-end chain, markers → `sinew ik` → `sinew track` → activations →
//! `sinew emg`, as a fresh clone runs it: on the committed stand-in (`sinew-ik`'s synthetic
//! MoBL-ARMS marker trial `trial.c3d`, 151 frames at 100 Hz, and
//! `tests/data/end_to_end/emg.csv`, EMG made from a run of this same chain, so its success
//! rates check the plumbing, not physiology), and, when `SINEW_REAL_TRIAL_DIR` (the output of
//! `tools/reference/opensim_real_trial_ik.py`) and `SINEW_C3D_DIR` (holding ezc3d's GPL-3
//! `Vicon.c3d`) are set, on that real trial (not redistributable: SKIPPED without them).

mod common;

use common::Noise;
use sinew_input::storage::Storage;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sinew(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sinew")).args(args).output().expect("the sinew binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-end-to-end-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn repo(path: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..").join(path)
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Runs `args`, asserting success; its last stdout line as JSON.
fn run_ok(args: &[&str]) -> serde_json::Value {
    let run = sinew(args);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{args:?}: {stdout}{}", String::from_utf8_lossy(&run.stderr));
    serde_json::from_str(stdout.lines().last().expect("a last line")).expect("the last line is JSON")
}

/// The stand-in's EMG channels and the muscles they are made from (and mapped onto).
const STAND_IN: [(&str, &str); 4] = [("EMG1", "DELT1"), ("EMG2", "DELT2"), ("EMG3", "BIClong"), ("EMG4", "TRIlong")];

/// The stand-in EMG from a run's `muscles.sto`: at 1000 Hz over the run, each channel unit
/// Gaussian noise times its muscle's activation (linear between the run's rows) plus a 0.005
/// resting floor, in mV, 6 decimals.
fn stand_in_emg(muscles: &Storage) -> String {
    let columns: Vec<usize> = STAND_IN.iter().map(|(_, m)| muscles.column(&format!("{m}.activation")).expect("the muscle's activation")).collect();
    let mut noise = Noise(16);
    let mut out = String::from("time (s)");
    for (channel, _) in STAND_IN {
        out.push_str(&format!(",{channel} (mV)"));
    }
    out.push('\n');
    let end = *muscles.times.last().unwrap();
    for i in 0..=(end * 1000.0).round() as usize {
        let t = i as f64 / 1000.0;
        out.push_str(&format!("{t:.3}"));
        let k = muscles.times.partition_point(|&s| s <= t).clamp(1, muscles.times.len() - 1);
        let w = ((t - muscles.times[k - 1]) / (muscles.times[k] - muscles.times[k - 1])).clamp(0.0, 1.0);
        for &c in &columns {
            let a = muscles.values[k - 1][c] * (1.0 - w) + muscles.values[k][c] * w;
            out.push_str(&format!(",{:.6}", a * noise.gaussian() + 0.005 * noise.gaussian()));
        }
        out.push('\n');
    }
    out
}

/// Every value of two CSV texts of the same shape: the largest difference.
fn largest_difference(a: &str, b: &str) -> f64 {
    assert_eq!(a.lines().count(), b.lines().count(), "rows");
    a.lines()
        .zip(b.lines())
        .skip(1)
        .flat_map(|(x, y)| x.split(',').zip(y.split(',')).map(|(p, q)| (p.parse::<f64>().unwrap() - q.parse::<f64>().unwrap()).abs()).collect::<Vec<_>>())
        .fold(0.0, f64::max)
}

/// `sinew ik` then `sinew track` of `markers` into `dir`; the track line.
fn ik_and_track(dir: &Path, ik_args: &[&str], track_args: &[&str]) -> serde_json::Value {
    let mot = dir.join("trial_ik.mot");
    let mut ik = vec!["ik"];
    ik.extend(ik_args);
    ik.extend(["-o", text(&mot), "--quiet"]);
    let summary = run_ok(&ik);
    eprintln!("sinew ik: {summary}");
    let track_dir = dir.join("track");
    let mut track = vec!["track", "--motion", text(&mot), "--out", text(&track_dir)];
    track.extend(track_args);
    let line = run_ok(&track);
    eprintln!("sinew track: {line}");
    line
}

#[test]
fn the_readme_chain_runs_on_the_committed_stand_in() {
    let dir = scratch("stand-in");
    let (trial, weights) = (repo("crates/sinew-ik/tests/data/marker_ik/trial.c3d"), repo("crates/sinew-ik/tests/data/marker_ik/ik_tasks.xml"));
    let track =
        ik_and_track(&dir, &[text(&trial), "--weights", text(&weights)], &["--lowpass-hz", "6", "--hold-elv-angle-below", "5", "--phantom-inertia", "0.01"]);
    assert_eq!(track["frames"], 151);
    let rms = track["rms_deg"].as_object().unwrap();
    for (coordinate, value) in rms {
        let value = value.as_f64().unwrap();
        // Measured 0.09-1.21 deg (pro_sup 0.78; 5.78 while the limit springs were left wholly to
        // the implicit kick, which held a coordinate resting on its limit at a false speed). 1 deg
        // of margin over the largest.
        assert!(value < 2.2, "{coordinate}: {value} deg RMS");
    }
    assert_eq!(track["not_followed"], serde_json::json!([]));

    // The committed EMG is the one this run makes (SINEW_WRITE_STAND_IN=1 rewrites it).
    let muscles = Storage::read(dir.join("track/muscles.sto")).unwrap();
    let emg = repo("crates/sinew-cli/tests/data/end_to_end/emg.csv");
    let made = stand_in_emg(&muscles);
    if std::env::var_os("SINEW_WRITE_STAND_IN").is_some() {
        std::fs::write(&emg, &made).unwrap();
    }
    let committed = std::fs::read_to_string(&emg).expect("the committed stand-in EMG");
    // The run's activations, printed to 6 digits by both: equal up to the last digit printed.
    let difference = largest_difference(&committed, &made);
    assert!(difference <= 2e-6, "the committed EMG differs from this run's by {difference} mV");

    let mut args = vec!["emg".to_string(), "--emg".into(), text(&emg).into(), "--run".into(), dir.join("track").display().to_string()];
    for (channel, muscle) in STAND_IN {
        args.extend(["--map".into(), format!("{channel}={muscle}")]);
    }
    args.extend(["--out".into(), dir.join("emg").display().to_string()]);
    let line = run_ok(&args.iter().map(String::as_str).collect::<Vec<_>>());
    eprintln!("sinew emg: {line}");
    assert_eq!(line["actions"], 1);
    for (_, muscle) in STAND_IN {
        // EMG made from the run's own activations: the on/off agree most of the time (measured
        // in the README); a muscle held near its threshold agrees less (see emg.rs).
        let rate = line["success_rate"][muscle].as_f64().unwrap();
        assert!((0.5..=1.0).contains(&rate), "{muscle}: {rate}");
    }
    assert!(dir.join("emg/success_rate.md").exists() && dir.join("emg/emg_DELT1.svg").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn with_the_models_phantom_inertia_the_stand_in_is_not_followed() {
    // MoBL-ARMS as given (1 kg m² on each of its four phantom bodies): the shoulder is not
    // followed (measured with the 6 Hz filter: shoulder_rot 66 deg RMS, pro_sup 45).
    let dir = scratch("as-given");
    let (trial, weights) = (repo("crates/sinew-ik/tests/data/marker_ik/trial.c3d"), repo("crates/sinew-ik/tests/data/marker_ik/ik_tasks.xml"));
    let track = ik_and_track(&dir, &[text(&trial), "--weights", text(&weights)], &["--lowpass-hz", "6"]);
    let not_followed: Vec<&str> = track["not_followed"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert!(not_followed.contains(&"shoulder_rot"), "{not_followed:?}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_readme_chain_on_the_real_trial() {
    let (Some(trial_dir), Some(c3d_dir)) = (std::env::var_os("SINEW_REAL_TRIAL_DIR").map(PathBuf::from), std::env::var_os("SINEW_C3D_DIR").map(PathBuf::from))
    else {
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED: SINEW_REAL_TRIAL_DIR (tools/reference/opensim_real_trial_ik.py's output) and SINEW_C3D_DIR (holding ezc3d's Vicon.c3d) are not both set: the trial is not redistributable"
        );
        return;
    };
    let dir = scratch("real");
    let file = |name: &str| trial_dir.join(name).display().to_string();
    let track = ik_and_track(
        &dir,
        &[&file("trial.trc"), "--model", &file("model.osim"), "--weights", &file("ik_tasks.xml")],
        &["--lowpass-hz", "6", "--hold-elv-angle-below", "5", "--phantom-inertia", "0.01"],
    );
    for (coordinate, value) in track["rms_deg"].as_object().unwrap() {
        // Measured 0.06-2.25 deg (pro_sup the largest); the README's bound for "followed".
        assert!(value.as_f64().unwrap() < 5.0, "{coordinate}: {value} deg RMS");
    }
    let c3d = c3d_dir.join("Vicon.c3d").display().to_string();
    let mut args = vec!["emg", "--emg", c3d.as_str(), "--run"];
    let run = dir.join("track").display().to_string();
    let out = dir.join("emg").display().to_string();
    args.push(&run);
    for map in REAL_MAP {
        args.extend(["--map", map]);
    }
    args.extend(["--out", &out]);
    let line = run_ok(&args);
    eprintln!("sinew emg: {line}");
    assert_eq!(line["success_rate"].as_object().unwrap().len(), REAL_MAP.len());
    std::fs::remove_dir_all(&dir).ok();
}

/// The real trial's EMG channels with a MoBL-ARMS muscle (its trapezius and serratus channels
/// have none).
const REAL_MAP: [&str; 10] = [
    "Delt_ant.EMG1=DELT1",
    "Delt_med.EMG2=DELT2",
    "Delt_post.EMG3=DELT3",
    "Biceps.EMG4=BIClong",
    "Triceps.EMG5=TRIlong",
    "Supra.EMG9=SUPSP",
    "Infra.EMG10=INFSP",
    "Subscap.EMG11=SUBSC",
    "Pec.IM EMG12=PECM1",
    "Gd_dors.IM EMG13=LAT1",
];
