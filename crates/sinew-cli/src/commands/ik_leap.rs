//! `sinew ik <recording>.jsonl`: a Leap Motion hand recording to the model's coordinates
//! (`sinew_ik::IkSolver::solve_hand`): on MyoArm the forearm's rotation, the wrist and the 20
//! digit coordinates; on MoBL-ARMS, whose hand is rigid, the forearm's rotation and the wrist.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use serde_json::json;
use sinew_ik::{IkSolver, LeapHandMarkers};
use sinew_input::storage::Storage;
use sinew_input::{LeapOptions, LeapRecording, Side};
use sinew_model::{Model, Skeleton};
use std::path::Path;
use std::time::Instant;

/// What `sinew ik` takes for a Leap recording (see [`super::ik::Args`]).
pub struct LeapArgs<'a> {
    /// The Leap JSON-lines recording.
    pub recording: &'a Path,
    /// The model spec (an embedded name, a sinew `.json`, an `.osim` or an MJCF `.xml`).
    pub model: &'a str,
    /// `name=degrees` values of the coordinates held (the arm the Leap cannot see).
    pub hold: &'a [String],
    /// The coordinates out.
    pub out: &'a Path,
    /// The per-frame residuals out.
    pub errors: &'a Path,
    /// No progress bar.
    pub quiet: bool,
}

/// The model for a spec, MJCF files included (their skeleton: the hand IK needs no muscles).
fn load(spec: &str) -> anyhow::Result<Model> {
    if super::is_mjcf(spec) {
        Ok(super::load_mjcf(spec)?.model)
    } else {
        super::load_model(spec)
    }
}

/// The free coordinates with the `hold` values (degrees for rotational coordinates, m for
/// translational) over the model's defaults.
fn held_pose(model: &Model, skeleton: &Skeleton, hold: &[String]) -> anyhow::Result<Vec<f64>> {
    let free = skeleton.free_coordinates();
    let mut q: Vec<f64> = free.iter().map(|&i| model.coordinates[i].default_value).collect();
    for item in hold {
        let (name, value) = item.split_once('=').with_context(|| format!("--hold {item}: expected <coordinate>=<value>"))?;
        let value: f64 = value.trim().parse().with_context(|| format!("--hold {item}: {value} is not a number"))?;
        anyhow::ensure!(value.is_finite(), "--hold {item}: not a finite number");
        let index = model.coordinate_index(name.trim()).with_context(|| format!("--hold {item}: the model has no coordinate {name}"))?;
        let k = free.iter().position(|&i| i == index).with_context(|| format!("--hold {item}: {name} is set by a coupling, not free"))?;
        let rotational = model.motion_type(index) == sinew_model::MotionType::Rotational;
        let [low, high] = model.coordinates[index].range;
        let value = if rotational { value.to_radians() } else { value };
        anyhow::ensure!((low..=high).contains(&value), "--hold {item}: outside {name}'s range [{low}, {high}] (rad or m)");
        q[k] = value;
    }
    Ok(q)
}

/// Runs the command; its last stdout line is one JSON object.
pub fn run(args: LeapArgs) -> anyhow::Result<()> {
    let model = load(args.model)?;
    let hand = LeapHandMarkers::myoarm(&model)
        .or_else(|| LeapHandMarkers::mobl_arms(&model))
        .with_context(|| format!("model {}: no Leap hand mapping (MyoArm's or MoBL-ARMS's hand bodies and coordinates)", args.model))?;
    let skeleton = Skeleton::new(&model)?;
    let held = held_pose(&model, &skeleton, args.hold)?;
    let recording = LeapRecording::read(args.recording, &LeapOptions::default())?;
    anyhow::ensure!(!recording.frames.is_empty(), "{}: no frames", args.recording.display());
    let file = args.recording.display().to_string();
    let mut solver = IkSolver::for_hand(&model, hand.clone())?;
    let bar = if args.quiet { ProgressBar::hidden() } else { ProgressBar::new(recording.frames.len() as u64) };
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} frames {msg}").unwrap_or_else(|_| ProgressStyle::default_bar()));
    let (mut rows, mut error_rows, mut times) = (Vec::new(), Vec::new(), Vec::new());
    let (mut squares, mut solved, mut held_frames, mut warnings) = (0.0, 0usize, 0usize, 0usize);
    let mut calibration: Option<(usize, f64)> = None;
    let mut last = held.clone();
    let started = Instant::now();
    let mut solving = std::time::Duration::ZERO;
    for (index, frame) in recording.frames.iter().enumerate() {
        let right = frame.hands.iter().find(|h| h.side == Side::Right);
        let tick = Instant::now();
        let outcome = right.map(|h| {
            if calibration.is_none() {
                // The Leap's pose from the first frame with a hand: the palm onto the model's at the held pose.
                let (_, rms) = solver.place_body_from_hand(h, &held)?;
                calibration = Some((index, rms));
            }
            solver.solve_hand(h)
        });
        solving += tick.elapsed();
        let (free, rms, used) = match outcome {
            Some(Ok(solution)) => {
                // In metres: the fit weighs each Leap point by `hand_weight`.
                let rms = solution.rms_residual / solver.hand_weight;
                squares += rms * rms;
                solved += 1;
                (solution.free, rms, solution.hand_points_used)
            }
            problem => {
                // Never a dropped frame: the last pose is held and the frame counted.
                let why = match problem {
                    Some(Err(e)) => e.to_string(),
                    _ => "no right hand in view".to_string(),
                };
                eprintln!("warning: {file}: frame {index} (t = {} s): {why}; the last pose is held", frame.time);
                held_frames += 1;
                warnings += 1;
                (last.clone(), f64::NAN, 0)
            }
        };
        rows.push(skeleton.complete(&free));
        error_rows.push(vec![rms, used as f64]);
        times.push(frame.time);
        last = free;
        bar.inc(1);
    }
    bar.finish_and_clear();
    anyhow::ensure!(calibration.is_some(), "{file}: no frame has a right hand with 3 usable palm points to place the Leap");
    let motion = Storage::of_coordinates(&model, "Coordinates", times.clone(), &rows);
    let errors = Storage {
        file: args.errors.display().to_string(),
        name: "Leap hand residuals".into(),
        labels: vec!["rms_residual".into(), "points_used".into()],
        times,
        values: error_rows,
        in_degrees: false,
        warnings: Vec::new(),
    };
    for (storage, path) in [(&motion, args.out), (&errors, args.errors)] {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        std::fs::write(path, storage.to_text()).with_context(|| format!("writing {}", path.display()))?;
    }
    let frames = recording.frames.len();
    let round = |v: f64, places: i32| (v * 10f64.powi(places)).round() / 10f64.powi(places);
    let (calibration_frame, calibration_rms) = calibration.unwrap_or((0, f64::NAN));
    println!("wrote {} ({frames} frames) and {}", args.out.display(), args.errors.display());
    println!(
        "{}",
        json!({
            "frames": frames,
            "frames_held": held_frames,
            "coordinates_fitted": hand.hand_only.len(),
            "hand_rms_mm": round(if solved > 0 { (squares / solved as f64).sqrt() * 1000.0 } else { f64::NAN }, 4),
            "calibration_frame": calibration_frame,
            "calibration_rms_mm": round(calibration_rms * 1000.0, 4),
            "ms_per_frame": round(solving.as_secs_f64() * 1000.0 / frames as f64, 4),
            "warnings": warnings,
            "seconds": round(started.elapsed().as_secs_f64(), 3),
        })
    );
    Ok(())
}

/// Whether the trial is a Leap recording (`.jsonl`).
pub fn is_leap_recording(trial: &Path) -> bool {
    trial.extension().is_some_and(|e| e.eq_ignore_ascii_case("jsonl"))
}
