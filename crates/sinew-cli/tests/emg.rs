//! `sinew emg` on a short `sinew track` run and EMG synthesised from its own activations: the
//! command's numbers equal sinew-emg's chain run here on the same files, the offset aligns them,
//! misaligning lowers the success rate, and bad input is named, never a panic.

mod common;

use common::Noise;
use sinew_emg::{detect, envelope, normalise, success_rate, Action, AnalogRecording, Normalisation, OnOffRule, Processing};
use sinew_input::storage::Storage;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sinew(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sinew")).args(args).output().expect("the sinew binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-emg-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A 3 s elbow flexion and extension (MoBL-ARMS's `elbow_flexion`, degrees): rest at 20°, up to
/// 110° over 0.6-1.2 s, held to 1.8 s, down to 20° by 2.4 s.
fn write_motion(file: &Path) {
    let mut text = String::from("flexion\nversion=1\nnRows=301\nnColumns=2\ninDegrees=yes\nendheader\ntime\telbow_flexion\n");
    for i in 0..=300 {
        let t = i as f64 / 100.0;
        let ramp = |a: f64, b: f64| ((t - a) / (b - a)).clamp(0.0, 1.0);
        let smooth = |x: f64| x * x * (3.0 - 2.0 * x);
        let angle = 20.0 + 90.0 * (smooth(ramp(0.6, 1.2)) - smooth(ramp(1.8, 2.4)));
        text.push_str(&format!("{t:.2}\t{angle:.6}\n"));
    }
    std::fs::write(file, text).unwrap();
}

/// The run's activation of `muscle` at `t`, linearly interpolated (held before the first row).
fn activation_at(storage: &Storage, column: usize, t: f64) -> f64 {
    let k = storage.times.partition_point(|&s| s <= t);
    if k == 0 {
        return storage.values[0][column];
    }
    if k == storage.times.len() {
        return storage.values[k - 1][column];
    }
    let (t0, t1) = (storage.times[k - 1], storage.times[k]);
    let w = (t - t0) / (t1 - t0);
    storage.values[k - 1][column] * (1.0 - w) + storage.values[k][column] * w
}

/// The EMG's clock starts 0.5 s before the simulation's: sample i at EMG time i / 2000 s is the
/// simulation's time i / 2000 − 0.5 s (`--offset -0.5` aligns them). Each channel is unit
/// Gaussian noise times its muscle's activation, plus a 0.005 resting floor.
const EMG_LEAD: f64 = 0.5;

fn write_emg(file: &Path, storage: &Storage, columns: &[usize]) {
    let mut noise = Noise(11);
    let mut text = String::from("time (s)");
    for k in 0..columns.len() {
        text.push_str(&format!(",EMG{} (mV)", k + 1));
    }
    text.push('\n');
    let rate = 2000.0;
    for i in 0..(3.4 * rate) as usize {
        let t = i as f64 / rate;
        text.push_str(&format!("{t:.4}"));
        for &c in columns {
            let v = activation_at(storage, c, t - EMG_LEAD) * noise.gaussian() + 0.005 * noise.gaussian();
            text.push_str(&format!(",{v:.6}"));
        }
        text.push('\n');
    }
    std::fs::write(file, text).unwrap();
}

/// The last stdout line as JSON.
fn last_json(run: &Output) -> serde_json::Value {
    let stdout = String::from_utf8_lossy(&run.stdout);
    serde_json::from_str(stdout.lines().last().expect("a last line")).expect("the last line is JSON")
}

/// Eq. 17's success rate of `channel` against `muscle`, by sinew-emg's chain as `sinew emg`
/// documents it (20-450 Hz band-pass, rectification, 75 ms moving average, the trial's maximum,
/// the default on/off rule).
fn expected_rate(emg: &Path, channel: &str, storage: &Storage, column: usize, offset: f64, actions: &[Action]) -> (f64, Vec<f64>) {
    let recording = AnalogRecording::read(emg).unwrap();
    let c = recording.channel(channel).unwrap();
    let env = normalise(&envelope(&c.samples, c.rate, &Processing::moving_average(0.075)).unwrap(), Normalisation::TrialMax).unwrap();
    let times: Vec<f64> = c.times().iter().map(|t| t + offset).collect();
    let emg_on = detect(&env, &times, &OnOffRule::default()).unwrap();
    let activation: Vec<f64> = storage.values.iter().map(|row| row[column]).collect();
    let simulated_on = detect(&activation, &storage.times, &OnOffRule::default()).unwrap();
    let rate = success_rate(&emg_on, &simulated_on, actions).unwrap();
    (rate.mean, rate.per_action)
}

#[test]
fn emg_against_a_track_run() {
    let dir = scratch("track");
    let (motion, run_dir) = (dir.join("flexion.mot"), dir.join("run"));
    write_motion(&motion);
    let track = sinew(&["track", "--motion", motion.to_str().unwrap(), "--out", run_dir.to_str().unwrap()]);
    assert!(track.status.success(), "{}", String::from_utf8_lossy(&track.stderr));
    let storage = Storage::read(run_dir.join("muscles.sto")).unwrap();
    // The two muscles whose activation varies most over the run.
    let mut ranges: Vec<(f64, String, usize)> = storage
        .labels
        .iter()
        .enumerate()
        .filter_map(|(c, label)| label.strip_suffix(".activation").map(|m| (c, m)))
        .map(|(c, m)| {
            let (lo, hi) = storage.values.iter().fold((f64::MAX, f64::MIN), |(lo, hi), row| (lo.min(row[c]), hi.max(row[c])));
            (hi - lo, m.to_string(), c)
        })
        .collect();
    ranges.sort_by(|a, b| b.0.total_cmp(&a.0));
    let chosen = &ranges[..2];
    println!("muscles compared: {} (range {:.3}), {} (range {:.3})", chosen[0].1, chosen[0].0, chosen[1].1, chosen[1].0);
    let emg = dir.join("emg.csv");
    write_emg(&emg, &storage, &[chosen[0].2, chosen[1].2]);
    let map: Vec<String> = chosen.iter().enumerate().map(|(k, (_, m, _))| format!("EMG{}={m}", k + 1)).collect();
    let actions_text = "0.3:1.5,1.5:2.7";
    let actions = [Action::new(0.3, 1.5).unwrap(), Action::new(1.5, 2.7).unwrap()];
    let run = |offset: &str, out: &Path| {
        let mut args = vec![
            "emg",
            "--emg",
            emg.to_str().unwrap(),
            "--run",
            run_dir.to_str().unwrap(),
            "--actions",
            actions_text,
            "--offset",
            offset,
            "--out",
            out.to_str().unwrap(),
        ];
        for m in &map {
            args.extend(["--map", m.as_str()]);
        }
        sinew(&args)
    };

    let aligned_dir = dir.join("aligned");
    let aligned = run("-0.5", &aligned_dir);
    assert!(aligned.status.success(), "{}", String::from_utf8_lossy(&aligned.stderr));
    let json = last_json(&aligned);
    println!("aligned: {json}");
    assert_eq!(json["actions"], 2);
    let mut means = Vec::new();
    for (k, (_, muscle, column)) in chosen.iter().enumerate() {
        let (mean, per_action) = expected_rate(&emg, &format!("EMG{}", k + 1), &storage, *column, -EMG_LEAD, &actions);
        // The line rounds to 0.001.
        let printed = json["success_rate"][muscle].as_f64().unwrap();
        assert!((printed - mean).abs() <= 0.0005 + 1e-12, "{muscle}: printed {printed}, sinew-emg gives {mean}");
        // success_rate.csv: muscle, channel, per action, mean, to 1e-6.
        let table = std::fs::read_to_string(aligned_dir.join("success_rate.csv")).unwrap();
        let row: Vec<&str> = table.lines().find(|l| l.starts_with(&format!("{muscle},"))).expect("a row per muscle").split(',').collect();
        assert_eq!(row[1], format!("EMG{}", k + 1));
        for (cell, want) in row[2..].iter().zip(per_action.iter().chain([&mean])) {
            assert!((cell.parse::<f64>().unwrap() - want).abs() <= 5e-7, "{muscle}: {cell} against {want}");
        }
        means.push(mean);
    }
    let overall = json["overall"].as_f64().unwrap();
    assert!((overall - (means[0] + means[1]) / 2.0).abs() <= 0.0005 + 1e-12);
    for file in ["success_rate.md", "on_off.csv", &format!("emg_{}.svg", chosen[0].1)] {
        assert!(aligned_dir.join(file).is_file(), "{file}");
    }

    // Without the offset the EMG is 0.5 s late on the simulation: every muscle agrees less.
    let late = run("0", &dir.join("late"));
    assert!(late.status.success(), "{}", String::from_utf8_lossy(&late.stderr));
    let late_json = last_json(&late);
    println!("misaligned by 0.5 s: {late_json}");
    for (_, muscle, _) in chosen {
        let (a, l) = (json["success_rate"][muscle].as_f64().unwrap(), late_json["success_rate"][muscle].as_f64().unwrap());
        assert!(l < a, "{muscle}: {l} misaligned against {a} aligned");
    }
}

#[test]
fn bad_input_is_named_never_a_panic() {
    let dir = scratch("bad");
    // A run folder holding a muscles.sto of two rows per 10 ms over 2 s: one muscle.
    let run_dir = dir.join("run");
    std::fs::create_dir_all(&run_dir).unwrap();
    let mut sto = String::from("muscles\nversion=1\ninDegrees=no\nendheader\ntime\tBIClong.activation\n");
    for i in 0..=200 {
        let t = i as f64 / 100.0;
        sto.push_str(&format!("{t:.2}\t{}\n", if (0.8..1.4).contains(&t) { 0.6 } else { 0.02 }));
    }
    std::fs::write(run_dir.join("muscles.sto"), sto).unwrap();
    let emg = dir.join("emg.csv");
    let out = dir.join("out");
    let run = |emg: &Path, extra: &[&str]| {
        let mut args = vec!["emg", "--emg", emg.to_str().unwrap(), "--run", run_dir.to_str().unwrap(), "--out", out.to_str().unwrap()];
        args.extend(extra);
        sinew(&args)
    };
    let fails_with = |output: Output, needle: &str| {
        let stderr = String::from_utf8_lossy(&output.stderr).to_string();
        assert_eq!(output.status.code(), Some(1), "{needle}: {stderr}");
        assert!(stderr.contains(needle), "expected `{needle}` in: {stderr}");
    };
    let mut text = String::from("time,EMG1\n");
    for i in 0..4000 {
        text.push_str(&format!("{:.4},{}\n", i as f64 / 2000.0, if i == 1234 { "n/a".to_string() } else { format!("{}", (i % 7) as f64 * 0.01) }));
    }
    std::fs::write(&emg, &text).unwrap();
    // Line 1236 (the labels are line 1, sample 0 line 2), column 2.
    fails_with(run(&emg, &["--map", "EMG1=BIClong"]), &format!("{}:1236:2: `EMG1`: \"n/a\" is not a number", emg.display()));
    std::fs::write(&emg, text.replace("n/a", "0.01")).unwrap();
    fails_with(run(&emg, &["--map", "EMG9=BIClong"]), "no channel `EMG9` (it has EMG1)");
    fails_with(run(&emg, &["--map", "EMG1=NOSUCH"]), "no column `NOSUCH.activation` (its muscles: BIClong)");
    fails_with(run(&emg, &["--map", "EMG1=BIClong", "--actions", "1.0:2.5"]), "action 1 (1:2.5 s) is not within");
    fails_with(run(&emg, &["--map", "EMG1=BIClong", "--offset", "5"]), "share no time");
    fails_with(run(&emg, &["--map", "EMG1=BIClong", "--map", "EMG1=BIClong"]), "mapped twice");
    fails_with(run(&dir.join("missing.csv"), &["--map", "EMG1=BIClong"]), "missing.csv");
    let no_run = sinew(&["emg", "--emg", emg.to_str().unwrap(), "--run", dir.to_str().unwrap(), "--map", "EMG1=BIClong", "--out", out.to_str().unwrap()]);
    fails_with(no_run, "no muscles.sto");
    // A bad --map or --actions is refused by the argument parser (exit code 2).
    let bad_map = run(&emg, &["--map", "EMG1"]);
    assert_eq!(bad_map.status.code(), Some(2), "{}", String::from_utf8_lossy(&bad_map.stderr));
    let bad_action = run(&emg, &["--map", "EMG1=BIClong", "--actions", "2:1"]);
    assert_eq!(bad_action.status.code(), Some(2), "{}", String::from_utf8_lossy(&bad_action.stderr));
    // And the good file passes.
    let good = run(&emg, &["--map", "EMG1=BIClong"]);
    assert!(good.status.success(), "{}", String::from_utf8_lossy(&good.stderr));
    assert_eq!(last_json(&good)["actions"], 1);
    // Normalised to an MVC recording instead: the on/off rule is unchanged by scaling (its
    // threshold is the baseline's mean plus multiples of its SD and of the range, all scaled
    // alike), so the printed rates are the trial-maximum ones; an MVC without the
    // channel is named.
    let mvc = dir.join("mvc.csv");
    // The MVC: the same signal three times as strong, so the EMG is normalised to a third.
    let mut strong = String::from("time,EMG1\n");
    for i in 0..4000 {
        strong.push_str(&format!("{:.4},{}\n", i as f64 / 2000.0, 3.0 * (i % 7) as f64 * 0.01));
    }
    std::fs::write(&mvc, strong).unwrap();
    let with_mvc = run(&emg, &["--map", "EMG1=BIClong", "--mvc", mvc.to_str().unwrap()]);
    assert!(with_mvc.status.success(), "{}", String::from_utf8_lossy(&with_mvc.stderr));
    assert_eq!(last_json(&with_mvc), last_json(&good));
    std::fs::write(&mvc, text.replace("n/a", "0.01").replace("EMG1", "other")).unwrap();
    fails_with(run(&emg, &["--map", "EMG1=BIClong", "--mvc", mvc.to_str().unwrap()]), &format!("{}: no channel `EMG1` (it has other)", mvc.display()));
}

/// A C3D file's analog channel (`ezc3d_sample.c3d`'s `EMG1`, 1000 Hz from its first frame) gives
/// what the same samples give as a CSV; a C3D without analog channels is named.
#[test]
fn emg_from_a_c3d_equals_the_same_samples_as_csv() {
    let dir = scratch("c3d");
    let run_dir = dir.join("run");
    std::fs::create_dir_all(&run_dir).unwrap();
    let mut sto = String::from("muscles\nversion=1\ninDegrees=no\nendheader\ntime\tBIClong.activation\n");
    for i in 0..=200 {
        let t = i as f64 / 100.0;
        sto.push_str(&format!("{t:.2}\t{}\n", if (0.8..1.4).contains(&t) { 0.6 } else { 0.02 }));
    }
    std::fs::write(run_dir.join("muscles.sto"), sto).unwrap();
    let c3d_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sinew-input/tests/data/c3d/ezc3d_sample.c3d");
    let c3d = sinew_input::C3dFile::read(&c3d_path).unwrap();
    let channel = c3d.channel("EMG1").unwrap();
    let mut csv = String::from("time,EMG1\n");
    for (i, v) in channel.samples.iter().enumerate() {
        csv.push_str(&format!("{:.6},{v:?}\n", c3d.time(0) + i as f64 / c3d.analog_rate));
    }
    let csv_path = dir.join("emg.csv");
    std::fs::write(&csv_path, csv).unwrap();
    let mut results = Vec::new();
    for (emg, out) in [(c3d_path.as_path(), "out_c3d"), (csv_path.as_path(), "out_csv")] {
        let args = ["emg", "--emg", emg.to_str().unwrap(), "--map", "EMG1=BIClong", "--no-band-pass", "--run", run_dir.to_str().unwrap(), "--out"];
        let run = sinew(&[&args[..], &[dir.join(out).to_str().unwrap()]].concat());
        assert!(run.status.success(), "{}: {}", emg.display(), String::from_utf8_lossy(&run.stderr));
        results.push(last_json(&run));
    }
    assert_eq!(results[0], results[1]);
    assert_eq!(results[0]["actions"], 1);
    let no_analog = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sinew-ik/tests/data/marker_ik/trial.c3d");
    let run = sinew(&[
        "emg",
        "--emg",
        no_analog.to_str().unwrap(),
        "--map",
        "EMG1=BIClong",
        "--run",
        run_dir.to_str().unwrap(),
        "--out",
        dir.join("x").to_str().unwrap(),
    ]);
    assert_eq!(run.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&run.stderr).contains("trial.c3d: no analog channels"), "{}", String::from_utf8_lossy(&run.stderr));
    std::fs::remove_dir_all(&dir).ok();
}
