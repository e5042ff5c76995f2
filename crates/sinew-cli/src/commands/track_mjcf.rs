//! `sinew track --model <file>.xml --motion <file>.mot`: a recorded motion followed by an MJCF
//! model's own MuJoCo muscles (`sinew_engine::mjcf::MjcfComputedMuscleControl` on an
//! `MjcfSimulation`, MuJoCo's step at the file's time step), e.g. the hand coordinates `sinew ik`
//! gives from a Leap recording on MyoArm.

use anyhow::Context;
use serde_json::json;
use sinew_engine::mjcf::{MjcfArm, MjcfComputedMuscleControl, MjcfSimulation};
use sinew_engine::{CmcGains, TargetFrame};
use sinew_input::storage::{CoordinateMotion, Storage};
use sinew_lab::targets::FrameTargets;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

/// The files `sinew track` writes for an MJCF model.
pub const OUTPUTS: [&str; 4] = ["coordinates.sto", "targets.sto", "muscles.sto", "report.json"];

/// A coordinate followed worse than this (degrees RMS) is named as not followed.
const FOLLOWED_DEG: f64 = 5.0;

/// Where the recordings are sampled (s).
const RECORD_PERIOD: f64 = 0.01;

/// The residual scale of the controller (N m): a hand's torques are hundredths of a N m.
const RESIDUAL_SCALE: f64 = 1e-3;

/// What `sinew track` takes for an MJCF model.
pub struct TrackMjcf<'a> {
    /// The MJCF file.
    pub model: &'a str,
    /// The `.mot`/`.sto` of its coordinates.
    pub motion: &'a Path,
    /// `(from, to)` column renames.
    pub renames: &'a [(String, String)],
    /// The zero-phase low-pass cutoff for the motion (Hz), if any.
    pub lowpass_hz: Option<f64>,
    /// With a Kinect recording as the motion: a Leap recording beside it.
    pub hand: Option<super::track_kinect_mjcf::HandInput<'a>>,
    /// The output folder.
    pub out: &'a Path,
}

/// Low-passes every coordinate of `motion` (evenly sampled every `period` s) at `cutoff` Hz,
/// zero phase (a 2nd-order Butterworth forward and backward).
fn lowpass(motion: &mut CoordinateMotion, period: f64, cutoff: f64, file: &Path) -> anyhow::Result<()> {
    let rate = 1.0 / period;
    let filter = sinew_emg::Butterworth::new(sinew_emg::FilterKind::LowPass, 2, cutoff, rate)
        .map_err(|e| anyhow::anyhow!("--lowpass-hz {cutoff}: {e} ({} is sampled at {rate:.3} Hz)", file.display()))?;
    for samples in motion.coordinates.iter_mut().flatten() {
        *samples = filter.zero_phase(samples).map_err(|e| anyhow::anyhow!("--lowpass-hz {cutoff} on {}: {e}", file.display()))?;
    }
    Ok(())
}

/// Runs `sinew track` on an MJCF model; the last stdout line is one JSON object.
pub fn run(args: TrackMjcf, stop: &std::sync::atomic::AtomicBool) -> anyhow::Result<()> {
    let (model_file, motion_file, renames, out) = (args.model, args.motion, args.renames, args.out);
    let mjcf = super::load_mjcf(model_file)?;
    let arm = Arc::new(MjcfArm::new(&mjcf)?);
    let mut warnings: Vec<String> = Vec::new();
    let kinect = motion_file.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    let mut motion = if kinect {
        super::track_kinect_mjcf::kinect_motion(&mjcf, motion_file, args.hand, &mut warnings)?
    } else {
        let storage = Storage::read(motion_file).with_context(|| format!("reading {}", motion_file.display()))?;
        let motion = CoordinateMotion::from_storage(&storage, &mjcf.model, renames)?;
        warnings.extend(motion.warnings.iter().cloned());
        if !motion.unused_columns.is_empty() {
            warnings.push(format!("{}: columns matching no coordinate of the model, ignored: {}", motion_file.display(), motion.unused_columns.join(", ")));
        }
        motion
    };
    let times = motion.times.clone();
    anyhow::ensure!(times.len() >= 2, "{}: a motion needs two rows at least", motion_file.display());
    let duration = times[times.len() - 1] - times[0];
    let period = duration / (times.len() - 1) as f64;
    anyhow::ensure!(period > 0.0, "{}: the motion has no duration", motion_file.display());
    if let Some(k) = (1..times.len()).find(|&k| ((times[k] - times[k - 1]) - period).abs() > 0.01 * period) {
        anyhow::bail!(
            "{}: rows {} and {} are {} s apart where the file's mean step is {period} s (the targets' spline needs evenly spaced rows)",
            motion_file.display(),
            k,
            k + 1,
            times[k] - times[k - 1]
        );
    }
    if let Some(cutoff) = args.lowpass_hz {
        lowpass(&mut motion, period, cutoff, motion_file)?;
    }
    let skeleton = arm.skeleton();
    let free = skeleton.free_coordinates().to_vec();
    let start_time = times[0];
    let mut sim = MjcfSimulation::new(arm.clone());
    // Coordinates the motion lacks are held at the model's reference pose (followed there, and
    // reported apart).
    let reference: Vec<f64> = sim.coordinates().to_vec();
    let tracked: Vec<bool> = free.iter().map(|&c| motion.coordinates[c].is_some()).collect();
    let (times, motion) = (&times, &motion);
    let pose_at = |k: usize| -> Vec<f64> {
        let t = start_time + period * k.min(times.len() - 1) as f64;
        free.iter().zip(&reference).map(|(&c, &r)| motion.value_at(c, t).unwrap_or(r)).collect()
    };
    let mut targets = FrameTargets::new(period, true, pose_at(0), pose_at);
    let n = free.len();
    let mut frame = TargetFrame { pose: vec![0.0; n], velocity: vec![0.0; n], acceleration: vec![0.0; n], lengths: Vec::new() };
    targets.fill(0.0, &mut frame);
    sim.set_state(&frame.pose, &frame.velocity)?;
    let mut cmc = MjcfComputedMuscleControl::new(&sim, CmcGains { residual_scale: RESIDUAL_SCALE, ..CmcGains::default() });
    let mut controls = vec![0.0; arm.muscle_names().len()];
    let steps = (duration / arm.timestep()).floor() as usize;
    let every = ((RECORD_PERIOD / arm.timestep()).round() as usize).max(1);
    let (mut simulated_rows, mut target_rows, mut muscle_rows, mut record_times) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut squared = vec![0.0; n];
    let started = Instant::now();
    let mut stopped_because = None;
    for step in 0..steps {
        if stop.load(std::sync::atomic::Ordering::Relaxed) {
            stopped_because = Some("interrupted (SIGINT or SIGTERM)".to_string());
            break;
        }
        let t = sim.time();
        targets.advance(t, pose_at, None);
        targets.fill(t, &mut frame);
        cmc.controls(&sim, &frame, &mut controls);
        sim.set_controls(&controls)?;
        if let Err(error) = sim.step() {
            stopped_because = Some(error.to_string());
            break;
        }
        let t = sim.time();
        targets.advance(t, pose_at, None);
        let pose = targets.pose_at(t);
        for j in 0..n {
            squared[j] += (sim.coordinates()[j] - pose[j]).powi(2);
        }
        if step % every == 0 {
            record_times.push(start_time + t);
            simulated_rows.push(sim.all_coordinates());
            target_rows.push(skeleton.complete(&pose));
            muscle_rows.push(sim.activations().to_vec());
        }
    }
    let wall = started.elapsed().as_secs_f64();
    let done = (sim.time() / arm.timestep()).round().max(1.0);
    std::fs::create_dir_all(out).with_context(|| format!("creating {}", out.display()))?;
    let write = |name: &str, storage: Storage| -> anyhow::Result<()> {
        let path = out.join(name);
        std::fs::write(&path, storage.to_text()).with_context(|| format!("writing {}", path.display()))
    };
    write("coordinates.sto", Storage::of_coordinates(&mjcf.model, "Simulated coordinates", record_times.clone(), &simulated_rows))?;
    write("targets.sto", Storage::of_coordinates(&mjcf.model, "Target coordinates", record_times.clone(), &target_rows))?;
    let muscles = Storage {
        file: out.join("muscles.sto").display().to_string(),
        name: "Muscle activations".into(),
        labels: arm.muscle_names().iter().map(|m| format!("{m}.activation")).collect(),
        times: record_times,
        values: muscle_rows,
        in_degrees: false,
        warnings: Vec::new(),
    };
    write("muscles.sto", muscles)?;
    let names = arm.free_names();
    let rms: serde_json::Map<String, serde_json::Value> =
        (0..n).filter(|&j| tracked[j]).map(|j| (names[j].clone(), json!(((squared[j] / done).sqrt().to_degrees() * 1000.0).round() / 1000.0))).collect();
    let held: Vec<&String> = (0..n).filter(|&j| !tracked[j]).map(|j| &names[j]).collect();
    let not_followed: Vec<&String> = (0..n).filter(|&j| tracked[j] && (squared[j] / done).sqrt().to_degrees() > FOLLOWED_DEG).map(|j| &names[j]).collect();
    let summary = cmc.residual_summary();
    let largest: serde_json::Map<String, serde_json::Value> = (0..n).map(|j| (names[j].clone(), json!(summary.largest[j].0))).collect();
    let report = json!({
        "model": model_file,
        "motion": motion_file.display().to_string(),
        "lowpass_hz": args.lowpass_hz,
        "controller": "computed muscle control (MuJoCo's muscles, MjcfComputedMuscleControl)",
        "timestep": arm.timestep(),
        "simulated_seconds": sim.time(),
        "wall_seconds": wall,
        "real_time_factor": sim.time() / wall.max(1e-9),
        "rms_deg": rms,
        "rms_against": if args.lowpass_hz.is_some() { "the motion low-passed, as followed" } else { "the motion as written" },
        "not_followed": not_followed,
        "held_at_reference": held,
        "followed_below_deg": FOLLOWED_DEG,
        "largest_residual_nm": largest,
        "flagged_steps": summary.flagged_ticks,
        "optimisation_failures": summary.failures,
        "complete": stopped_because.is_none(),
        "stopped_because": stopped_because,
        "warnings": warnings,
    });
    std::fs::write(out.join("report.json"), serde_json::to_string_pretty(&report)?)?;
    for warning in &warnings {
        eprintln!("warning: {warning}");
    }
    if !not_followed.is_empty() {
        eprintln!("not followed (over {FOLLOWED_DEG}° RMS): {}", not_followed.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", "));
    }
    println!("wrote {} ({:.2} s simulated in {wall:.2} s)", out.display(), sim.time());
    println!("{}", json!({ "rms_deg": report["rms_deg"], "not_followed": report["not_followed"], "frames": times.len(), "warnings": warnings.len() }));
    if let Some(reason) = report["stopped_because"].as_str() {
        anyhow::bail!("stopped at t = {:.3} s: {reason}", sim.time());
    }
    Ok(())
}
