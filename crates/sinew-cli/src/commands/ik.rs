//! `sinew ik`: marker IK of a `.trc` or `.c3d` trial against the model's own markers, OpenSim's way
//! (`sinew_ik::MarkerIk`), written as OpenSim's `.mot` and its marker errors.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use sinew_ik::{MarkerIk, MarkerIkError, MarkerWeights};
use sinew_input::storage::Storage;
use sinew_input::{C3dFile, TrcFile};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `sinew ik`.
#[derive(clap::Args)]
pub struct Args {
    /// The marker trial: an OpenSim `.trc` (mm, cm or m) or a `.c3d` (its points, by their
    /// `POINT:LABELS`; invalid points are gaps); positions in the model's ground frame, as
    /// OpenSim's IK reads them. Its markers are matched to the model's by name. Or a Leap
    /// Motion recording (`.jsonl`, `sinew_input::LeapRecording`'s format): its right hand
    /// refits the forearm's rotation, the wrist and (on MyoArm) the thumb and fingers, the rest
    /// held (`--hold`); the Leap's pose is found from the first frame with a hand, the palm
    /// placed on the model's at the held pose.
    trial: PathBuf,
    /// Model: an embedded name, a sinew .json or an OpenSim .osim file; its markers are fitted.
    /// For a Leap recording also an MJCF `.xml` (MyoSuite's MyoArm, whose digits move).
    #[arg(long, default_value = "mobl_arms")]
    model: String,
    /// Marker weights: OpenSim's IK task set (an `<IKTaskSet>` or IK setup XML file; `apply`
    /// false weighs 0) or `name weight` lines. Markers not named weigh 1.
    #[arg(long)]
    weights: Option<PathBuf>,
    /// The coordinates out, as OpenSim's IK writes them (`.mot`: every coordinate, in degrees
    /// but for OpenSim's coupled ones, which stay in radians as OpenSim writes and reads them).
    #[arg(short, long)]
    out: PathBuf,
    /// The per-frame marker errors out (OpenSim's `total_squared_error`, `marker_error_RMS`,
    /// `marker_error_max`, then each model marker's distance, m; NaN where not measured).
    /// `marker_error_RMS` is OpenSim's: over every marker in use (weighted and in the trial),
    /// one missing in the frame counting as 0; the last line's `marker_rms_mm` is over the
    /// markers measured.
    /// Default: beside `--out`, `<stem>_marker_errors.sto`.
    #[arg(long)]
    errors: Option<PathBuf>,
    /// For a Leap recording: a coordinate held at a value (`name=degrees`, m for a translation),
    /// over the model's default; repeatable. The forearm's rotation and the wrist start there
    /// (the first frame with a hand places the Leap with them there).
    #[arg(long, value_name = "NAME=VALUE")]
    hold: Vec<String>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// The default errors file beside `out`: `<stem><suffix>`.
fn errors_path(out: &Path, suffix: &str) -> PathBuf {
    let stem = out.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "ik".into());
    out.with_file_name(format!("{stem}{suffix}"))
}

/// Runs the command; its last stdout line is one JSON object.
pub fn run(args: Args) -> anyhow::Result<()> {
    if super::ik_leap::is_leap_recording(&args.trial) {
        return run_leap(&args);
    }
    anyhow::ensure!(args.hold.is_empty(), "--hold is for a Leap recording (.jsonl); a marker trial fits every free coordinate");
    let errors_file = args.errors.clone().unwrap_or_else(|| errors_path(&args.out, "_marker_errors.sto"));
    let inputs: Vec<PathBuf> = [args.trial.clone()].into_iter().chain(args.weights.clone()).chain(super::model_file(&args.model)).collect();
    super::output::refuse_overwriting([args.out.clone(), errors_file.clone()], inputs.iter().map(PathBuf::as_path))?;
    anyhow::ensure!(args.out != errors_file, "{}: the coordinates and the marker errors would be the same file", args.out.display());
    let model = super::load_model(&args.model)?;
    anyhow::ensure!(!model.markers.is_empty(), "model {}: it has no markers to fit", args.model);
    let trial = if args.trial.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d")) {
        let c3d = C3dFile::read(&args.trial)?;
        anyhow::ensure!(!c3d.markers.is_empty(), "{}: no points (POINT:USED is 0)", c3d.file);
        c3d.to_trc()
    } else {
        TrcFile::read(&args.trial)?
    };
    for warning in &trial.warnings {
        eprintln!("warning: {warning}");
    }
    let weights = match &args.weights {
        Some(file) => {
            let read = MarkerWeights::read(file)?;
            for warning in &read.warnings {
                eprintln!("warning: {warning}");
            }
            read.weights
        }
        None => Vec::new(),
    };
    let mut ik = MarkerIk::new(&model, &weights).map_err(|e| match (&e, &args.weights) {
        (MarkerIkError::UnknownMarker(_), Some(file)) => anyhow::anyhow!("{}: {e}", file.display()),
        _ => anyhow::anyhow!("model {}: {e}", args.model),
    })?;
    // The trial's column for each model marker.
    let columns: Vec<Option<usize>> = ik.markers().iter().map(|m| trial.marker(&m.name)).collect();
    let mut warnings = trial.warnings.len();
    for (marker, column) in ik.markers().iter().zip(&columns) {
        if column.is_none() && marker.weight > 0.0 {
            eprintln!("warning: {}: model marker {} is not in the trial; left out of every frame", trial.file, marker.name);
            warnings += 1;
        }
    }
    for name in trial.markers.iter().filter(|n| !ik.markers().iter().any(|m| &m.name == *n)) {
        eprintln!("warning: {}: trial marker {name} is not on the model; ignored", trial.file);
        warnings += 1;
    }
    anyhow::ensure!(
        columns.iter().any(Option::is_some),
        "{}: none of its markers ({}) is one of the model's ({})",
        trial.file,
        trial.markers.join(", "),
        ik.markers().iter().map(|m| m.name.as_str()).collect::<Vec<_>>().join(", ")
    );
    // OpenSim's count for marker_error_RMS: the markers in use, measured in a frame or not.
    let in_use = ik.markers().iter().zip(&columns).filter(|(m, c)| c.is_some() && m.weight > 0.0).count();
    let bar = if args.quiet { ProgressBar::hidden() } else { ProgressBar::new(trial.times.len() as u64) };
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} frames {msg}").unwrap_or_else(|_| ProgressStyle::default_bar()));
    let mut rows = Vec::with_capacity(trial.times.len());
    let mut error_rows = Vec::with_capacity(trial.times.len());
    let (mut squares, mut counted, mut missing, mut restarts, mut held) = (0.0, 0usize, 0usize, 0usize, 0usize);
    let mut worst: Option<(usize, f64, usize)> = None;
    let mut last: Option<Vec<f64>> = None;
    let started = Instant::now();
    let mut solving = std::time::Duration::ZERO;
    for (frame, positions) in trial.positions.iter().enumerate() {
        let measured: Vec<Option<[f64; 3]>> = columns.iter().map(|c| c.and_then(|c| positions[c])).collect();
        let tick = Instant::now();
        let solved = ik.solve(&measured);
        solving += tick.elapsed();
        let (free, errors) = match solved {
            Ok(solution) => {
                squares += solution.rms * solution.rms * solution.used as f64;
                counted += solution.used;
                missing += solution.missing;
                restarts += usize::from(solution.restarted);
                if worst.is_none_or(|w| solution.worst.1 > w.1) {
                    worst = Some((solution.worst.0, solution.worst.1, frame));
                }
                (solution.free, solution.errors)
            }
            Err(MarkerIkError::TooFewMarkers { found, needed }) => {
                // Never a dropped frame: the last pose is held and the frame counted.
                let Some(previous) = last.clone() else {
                    anyhow::bail!(
                        "{}: frame {} (t = {} s): only {found} weighted markers on moving bodies measured (need {needed}) and no earlier frame to hold",
                        trial.file,
                        trial.frame_numbers[frame],
                        trial.times[frame]
                    );
                };
                eprintln!(
                    "warning: {}: frame {} (t = {} s): only {found} markers measured; the last pose is held",
                    trial.file, trial.frame_numbers[frame], trial.times[frame]
                );
                held += 1;
                warnings += 1;
                (previous, vec![None; measured.len()])
            }
            Err(e) => return Err(e.into()),
        };
        rows.push(ik.skeleton().complete(&free));
        let present: Vec<f64> = errors.iter().flatten().copied().collect();
        let total: f64 = present.iter().map(|e| e * e).sum();
        let rms = if present.is_empty() { f64::NAN } else { (total / in_use as f64).sqrt() };
        let max = present.iter().copied().fold(f64::NAN, f64::max);
        let mut error_row = vec![total, rms, max];
        error_row.extend(errors.iter().map(|e| e.unwrap_or(f64::NAN)));
        error_rows.push(error_row);
        last = Some(free);
        bar.inc(1);
    }
    bar.finish_and_clear();
    // As OpenSim's IK writes it: degrees, but coupled coordinates (MoBL-ARMS's deviation and
    // flexion) in radians, so that OpenSim and `sinew track` read it alike.
    let motion = Storage::of_coordinates(&model, "Coordinates", trial.times.clone(), &rows);
    let mut error_labels: Vec<String> = ["total_squared_error", "marker_error_RMS", "marker_error_max"].map(String::from).to_vec();
    error_labels.extend(ik.markers().iter().map(|m| m.name.clone()));
    let errors = Storage {
        file: errors_file.display().to_string(),
        name: "Model Marker Errors from IK".into(),
        labels: error_labels,
        times: trial.times.clone(),
        values: error_rows,
        in_degrees: false,
        warnings: Vec::new(),
    };
    for (storage, path) in [(&motion, &args.out), (&errors, &errors_file)] {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        std::fs::write(path, storage.to_text()).with_context(|| format!("writing {}", path.display()))?;
    }
    let frames = trial.times.len();
    let rms_mm = if counted > 0 { (squares / counted as f64).sqrt() * 1000.0 } else { f64::NAN };
    let round = |v: f64, places: i32| (v * 10f64.powi(places)).round() / 10f64.powi(places);
    let worst_json = worst.map(|(marker, error, frame)| {
        json!({"marker": ik.markers()[marker].name, "error_mm": round(error * 1000.0, 3), "frame": trial.frame_numbers[frame], "time": trial.times[frame]})
    });
    println!("wrote {} ({frames} frames) and {}", args.out.display(), errors_file.display());
    println!(
        "{}",
        json!({
            "frames": frames,
            "marker_rms_mm": round(rms_mm, 4),
            "worst_marker": worst_json,
            "ms_per_frame": round(solving.as_secs_f64() * 1000.0 / frames.max(1) as f64, 4),
            "missing_markers": missing,
            "frames_held": held,
            "restarts": restarts,
            "warnings": warnings,
            "seconds": round(started.elapsed().as_secs_f64(), 3),
        })
    );
    Ok(())
}

/// `sinew ik` on a Leap recording.
fn run_leap(args: &Args) -> anyhow::Result<()> {
    anyhow::ensure!(args.weights.is_none(), "--weights is for a marker trial; a Leap recording's points weigh alike");
    let errors_file = args.errors.clone().unwrap_or_else(|| errors_path(&args.out, "_hand_residuals.sto"));
    let inputs: Vec<PathBuf> = [args.trial.clone()].into_iter().chain(super::model_file(&args.model)).collect();
    super::output::refuse_overwriting([args.out.clone(), errors_file.clone()], inputs.iter().map(PathBuf::as_path))?;
    anyhow::ensure!(args.out != errors_file, "{}: the coordinates and the residuals would be the same file", args.out.display());
    super::ik_leap::run(super::ik_leap::LeapArgs {
        recording: &args.trial,
        model: &args.model,
        hold: &args.hold,
        out: &args.out,
        errors: &errors_file,
        quiet: args.quiet,
    })
}
