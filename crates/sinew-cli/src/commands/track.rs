//! `sinew track`: follow a recorded motion with the muscles and report how well.

use anyhow::Context;
use serde_json::json;
use sinew_input::storage::Storage;
use sinew_lab::scenario::{ControllerSpec, Gains, HandRecording, LeapPlacement, LoadedScenario, Motion};
use sinew_lab::RunOptions;
use std::path::PathBuf;

/// Arguments of `sinew track`.
#[derive(clap::Args)]
pub struct Args {
    /// Model: an embedded name, a sinew .json or an OpenSim .osim file; or an MJCF model
    /// (`myoarm`, an `.xml`), followed by its MuJoCo muscles with computed muscle control
    /// (a `.mot`, or a Kinect recording with MyoArm's marker sites, `--hand` beside it; writes
    /// coordinates.sto, targets.sto, muscles.sto, report.json).
    #[arg(long, default_value = "mobl_arms")]
    model: String,
    /// The motion: an OpenSim `.mot`/`.sto` of coordinates (columns matched by name), or an
    /// Azure Kinect body-tracking recording (`.json`, the offline_processor's format: IK per
    /// frame).
    #[arg(long)]
    motion: PathBuf,
    /// A Leap Motion recording (JSON lines) of the same session beside a Kinect `--motion`: its
    /// right hand joins the IK (each Leap frame refits the wrist, each Kinect frame is solved
    /// with the newest hand within 50 ms). Needs `--leap-to-camera`.
    #[arg(long, requires = "leap_to_camera")]
    hand: Option<PathBuf>,
    /// The Leap's pose in the Kinect's depth-camera frame, `tx,ty,tz,qw,qx,qy,qz` (m; unit
    /// quaternion): `p_camera = R·p_leap + t`.
    #[arg(long, value_parser = parse_placement)]
    leap_to_camera: Option<LeapPlacement>,
    /// `t_kinect = t_leap + offset` (s, the two files' device times); default: their first
    /// frames taken as simultaneous.
    #[arg(long, allow_hyphen_values = true)]
    hand_offset: Option<f64>,
    /// Map a column of the file onto a model coordinate: `--rename from=to` (repeatable).
    #[arg(long, value_parser = parse_rename)]
    rename: Vec<(String, String)>,
    /// Output folder: recordings, plots (angles.svg: target against simulated), report.
    #[arg(long, default_value = "runs/track")]
    out: PathBuf,
    /// The controller: `cmc` (computed muscle control, the default) or `pid` (the article's
    /// length PID).
    #[arg(long, default_value = "cmc", value_parser = ["cmc", "pid"])]
    controller: String,
    /// The length PID's gains `kp,ki,kd` (default: the article's, Kd read per 30 Hz frame:
    /// 50,0.01,3.333); implies `--controller pid`.
    #[arg(long, value_parser = parse_gains)]
    gains: Option<Gains>,
    /// Low-pass the `.mot`/`.sto` motion at this cutoff (Hz) before tracking it, as OpenSim's
    /// CMC and RRA filter their kinematics (6 Hz in its examples): a 2nd-order Butterworth run
    /// forward and backward (zero phase, −6 dB at the cutoff). The motion as tracked is written
    /// as `target_motion.mot` in `--out`; the report names it. For an MJCF model the motion
    /// (a `.mot` or the IK of a Kinect recording) is filtered the same way.
    #[arg(long, value_name = "HZ")]
    lowpass_hz: Option<f64>,
    /// Where the motion's shoulder_elv is below this (degrees), replace its elv_angle by the
    /// value linear in time between the frames on either side that are not (before the
    /// filter): with the arm at the side the plane of elevation moves no bone (MoBL-ARMS's
    /// gimbal), so an IK's elv_angle there follows marker noise (on ezc3d's Vicon.c3d it
    /// swings from −95° to +26° in 0.4 s at shoulder_elv 0-2°) and no muscle can make it. Written into
    /// `target_motion.mot` as `--lowpass-hz` is.
    #[arg(long, value_name = "DEG")]
    hold_elv_angle_below: Option<f64>,
    /// Give the model's phantom bodies (under 1 g with ≥ 0.01 kg m² of inertia: MoBL-ARMS's
    /// clavphant, scapphant, humphant, humphant1, 1 kg m² each) this principal inertia (kg m²)
    /// instead. The model's own 1 kg m² puts 1.0-3.3 kg m² on elv_angle (the bones add 0-0.45,
    /// by pose), so swinging the plane of elevation with the arm low costs hundreds of N m. The embedded
    /// path fit belongs to the model as given: with this option the paths are evaluated exactly
    /// (OpenSim's wrapping), about 7x slower.
    #[arg(long, value_name = "KG_M2")]
    phantom_inertia: Option<f64>,
    /// Write into `--out` even while another sinew process is writing there (its lock file).
    #[arg(long)]
    force: bool,
}

/// The low-passed motion's name in `--out`.
/// The motion as tracked, in `--out`, when `--lowpass-hz` or `--hold-elv-angle-below` change it.
const PREPARED: &str = "target_motion.mot";

fn parse_rename(text: &str) -> Result<(String, String), String> {
    let (from, to) = text.split_once('=').ok_or_else(|| format!("`{text}`: expected from=to"))?;
    Ok((from.trim().to_string(), to.trim().to_string()))
}

fn parse_placement(text: &str) -> Result<LeapPlacement, String> {
    let values: Vec<f64> = text.split(',').map(|v| v.trim().parse::<f64>().map_err(|_| format!("`{v}` is not a number"))).collect::<Result<_, _>>()?;
    match values[..] {
        [tx, ty, tz, qw, qx, qy, qz] => {
            let placement = LeapPlacement { translation: [tx, ty, tz], rotation: [qw, qx, qy, qz] };
            placement.options().map(|_| placement)
        }
        _ => Err(format!("`{text}`: expected tx,ty,tz,qw,qx,qy,qz")),
    }
}

fn parse_gains(text: &str) -> Result<Gains, String> {
    let values: Vec<f64> = text.split(',').map(|v| v.trim().parse::<f64>().map_err(|_| format!("`{v}` is not a number"))).collect::<Result<_, _>>()?;
    match values[..] {
        [kp, ki, kd] if values.iter().all(|v| v.is_finite()) => Ok(Gains { kp, ki, kd }),
        _ => Err(format!("`{text}`: expected kp,ki,kd")),
    }
}

/// Runs the command; its last stdout line is one JSON object.
pub fn run(args: Args) -> anyhow::Result<()> {
    if super::is_mjcf(&args.model) {
        return run_mjcf(&args);
    }
    let mut model = super::load_model(&args.model)?;
    let inputs: Vec<PathBuf> = [args.motion.clone()].into_iter().chain(args.hand.clone()).chain(super::model_file(&args.model)).collect();
    super::output::refuse_overwriting_in(&args.out, &super::output::RUN_OUTPUTS, inputs.iter().map(PathBuf::as_path))?;
    super::output::refuse_overwriting_in(&args.out, &[PREPARED], inputs.iter().map(PathBuf::as_path))?;
    let mut notes = Vec::new();
    if let Some(inertia) = args.phantom_inertia {
        let changed = super::track_prepare::set_phantom_inertia(&mut model, inertia)?;
        notes.push(format!("the phantom bodies {} given {inertia} kg m² of inertia instead of the model's (paths evaluated exactly)", changed.join(", ")));
    }
    let motion_file = std::fs::canonicalize(&args.motion).with_context(|| format!("{}", args.motion.display()))?;
    let kinect = args.motion.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    anyhow::ensure!(kinect || args.hand.is_none(), "--hand goes with a Kinect recording (.json) as --motion");
    let mut input_warnings = 0;
    anyhow::ensure!(
        !kinect || (args.lowpass_hz.is_none() && args.hold_elv_angle_below.is_none()),
        "--lowpass-hz and --hold-elv-angle-below change a .mot or .sto motion, not a Kinect recording"
    );
    let mut prepared = None;
    let (duration, frames, motion) = if kinect {
        let recording = sinew_input::KinectRecording::read(&args.motion, None)?;
        for warning in &recording.warnings {
            eprintln!("warning: {warning}");
        }
        input_warnings = recording.warnings.len();
        let (first, last) = (recording.frames.first().map_or(0.0, |f| f.time), recording.frames.last().map_or(0.0, |f| f.time));
        let hand = match (&args.hand, args.leap_to_camera) {
            (Some(file), Some(leap_to_camera)) => {
                let file = std::fs::canonicalize(file).with_context(|| format!("{}", file.display()))?;
                Some(HandRecording { file: file.display().to_string(), leap_to_camera, offset: args.hand_offset })
            }
            _ => None,
        };
        (last - first, recording.frames.len(), Motion::Kinect { file: motion_file.display().to_string(), body_id: None, hand })
    } else {
        let storage = Storage::read(&args.motion).with_context(|| format!("reading {}", args.motion.display()))?;
        let duration = storage.times.last().copied().unwrap_or(0.0);
        let mut file = motion_file.display().to_string();
        if args.lowpass_hz.is_some() || args.hold_elv_angle_below.is_some() {
            let mut motion = storage.clone();
            if let Some(below) = args.hold_elv_angle_below {
                let held = super::track_prepare::hold_elv_angle(&mut motion, &args.rename, below)?;
                notes.push(format!("elv_angle held (linear between its neighbours) on the {held} frames with shoulder_elv below {below}°"));
            }
            if let Some(cutoff) = args.lowpass_hz {
                motion = super::track_prepare::lowpass(&motion, cutoff)?;
                notes.push(format!("the motion low-passed at {cutoff} Hz (2nd-order Butterworth forward and backward)"));
            }
            let path = std::path::absolute(args.out.join(PREPARED))?;
            file = path.display().to_string();
            notes.push(format!("tracked {}", path.display()));
            prepared = Some((path, motion));
        }
        (duration, storage.times.len(), Motion::Mot { file, renames: args.rename.clone() })
    };
    anyhow::ensure!(duration > 0.0, "{}: the motion has no duration", args.motion.display());
    // An empty room (LoadedScenario::bare) with the recorded motion and the chosen controller.
    let mut loaded = LoadedScenario::bare("track", &args.model, duration);
    loaded.file = args.motion.display().to_string();
    let scenario = &mut loaded.scenario;
    scenario.description = format!("Tracking {}", args.motion.display());
    if !notes.is_empty() {
        scenario.description += &format!("; {}", notes.join("; "));
    }
    scenario.motion = motion;
    scenario.controller = match (args.gains, args.controller.as_str()) {
        (Some(Gains { kp, ki, kd }), _) => ControllerSpec::LengthPid { kp, ki, kd },
        (None, "pid") => ControllerSpec::article_pid(),
        (None, _) => ControllerSpec::default(),
    };
    let (_lock, lock_warnings) = super::output::OutputLock::acquire(&args.out, args.force)?;
    for warning in &lock_warnings {
        eprintln!("warning: {warning}");
    }
    if let Some((path, filtered)) = &prepared {
        std::fs::write(path, filtered.to_text()).with_context(|| format!("{}", path.display()))?;
    }
    // The bounds a scenario file meets (duration at most an hour, gains, the motion's file):
    // the motion gives the duration here.
    sinew_lab::scenario::validate(&loaded)?;
    for note in &notes {
        eprintln!("note: {note}");
    }
    let stop = super::stop_on_signals();
    let outcome = sinew_lab::run(&loaded, &model, &args.out, RunOptions { stop: Some(&stop), ..RunOptions::default() })?;
    for warning in &outcome.warnings {
        eprintln!("warning: {warning}");
    }
    let report: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(args.out.join("report.json"))?)?;
    // Every coordinate of the report is in the line: a non-finite RMS (report.json writes it
    // as null) is `null`, with a warning, never left out.
    let mut rms = serde_json::Map::new();
    let mut warnings = outcome.warnings.len() + input_warnings;
    for entry in report["rms_deg"].as_array().into_iter().flatten() {
        let Some(name) = entry[0].as_str() else { continue };
        match entry[1].as_f64().filter(|v| v.is_finite()) {
            Some(value) => rms.insert(name.to_string(), json!((value * 1000.0).round() / 1000.0)),
            None => {
                eprintln!("warning: {name}: the tracking error is not a finite number (the simulation or the target went out of bounds); reported as null");
                warnings += 1;
                rms.insert(name.to_string(), serde_json::Value::Null)
            }
        };
    }
    if let Some(reason) = &outcome.stopped_because {
        eprintln!("stopped at t = {:.3} s: {reason}", outcome.simulated);
    }
    // The coordinates off their targets by more than the report's bound (its warning's list).
    let bound = sinew_lab::report::TRACKING_WARNING_DEG;
    let not_followed: Vec<&String> = rms.iter().filter(|(_, v)| v.as_f64().is_none_or(|v| v > bound)).map(|(name, _)| name).collect();
    println!(
        "{}",
        json!({ "rms_deg": rms, "not_followed": not_followed, "frames": frames, "lowpass_hz": args.lowpass_hz, "hold_elv_angle_below": args.hold_elv_angle_below, "phantom_inertia": args.phantom_inertia, "warnings": warnings })
    );
    anyhow::ensure!(outcome.complete, "the run did not finish");
    Ok(())
}

/// `sinew track` on an MJCF model.
fn run_mjcf(args: &Args) -> anyhow::Result<()> {
    anyhow::ensure!(
        args.controller == "cmc" && args.gains.is_none(),
        "an MJCF model is followed by computed muscle control only (the length PID reads sinew's muscle law)"
    );
    let kinect = args.motion.extension().is_some_and(|e| e.eq_ignore_ascii_case("json"));
    anyhow::ensure!(kinect || args.hand.is_none(), "--hand goes with a Kinect recording (.json) as --motion");
    let hand = match (&args.hand, args.leap_to_camera) {
        (Some(file), Some(placement)) => Some(super::track_kinect_mjcf::HandInput {
            file,
            options: placement.options().map_err(|e| anyhow::anyhow!("--leap-to-camera: {e}"))?,
            offset: args.hand_offset,
        }),
        _ => None,
    };
    let inputs: Vec<PathBuf> = [args.motion.clone()].into_iter().chain(args.hand.clone()).chain(super::model_file(&args.model)).collect();
    super::output::refuse_overwriting_in(&args.out, &super::track_mjcf::OUTPUTS, inputs.iter().map(PathBuf::as_path))?;
    let (_lock, lock_warnings) = super::output::OutputLock::acquire(&args.out, args.force)?;
    for warning in &lock_warnings {
        eprintln!("warning: {warning}");
    }
    let stop = super::stop_on_signals();
    let track =
        super::track_mjcf::TrackMjcf { model: &args.model, motion: &args.motion, renames: &args.rename, lowpass_hz: args.lowpass_hz, hand, out: &args.out };
    super::track_mjcf::run(track, &stop)
}
