//! The article's tracking experiment: the elbow driven from 0 to 90 degrees along a ramp at 1,
//! 2.5 and 10 rad/s by the length PID with its five gain sets, every other free coordinate held
//! still (locked), every muscle under the controller; rise time, settling time, overshoot and lag
//! of the simulated elbow per case.
//!
//! Definitions (the target ramps from 0 at `t = 0.1 s` to 90° at `t_ramp`):
//! - rise time: from the simulated angle's first crossing of 10% of the step (9°) to its first
//!   crossing of 90% (81°);
//! - settling time: from the moment the target reaches 90° until the angle enters, and stays
//!   inside, ±5% of the step (±4.5°) for the rest of the run (`None`: it never does);
//! - overshoot: the largest excess over 90°, in percent of the step;
//! - lag: the time the simulated angle takes to reach half the step (45°) after the target did.
//!
//! How the ramp reaches the controller: the length PID reads it exactly at every tick (the
//! article's table). Computed muscle control reads it as every tracked motion reaches it, in
//! frames at the article's 30 Hz input rate through the spline of [`crate::targets`] (speeds
//! and accelerations from the frames, one frame of look-ahead), [`RampInput::Frames`]; the exact
//! ramp, [`RampInput::Exact`], is a speed that jumps to 10 rad/s and back to zero at once, an
//! infinite acceleration no muscle follows (at 10 rad/s it overshoots by about 10% whatever the
//! gains: the stop takes the triceps' activation time and peak torque).

use crate::lab::Lab;
use crate::motion::TargetLengths;
use crate::pipeline::{Pipeline, TargetSource};
use crate::scenario::LoadedScenario;
use crate::targets::FrameTargets;
use crate::LabError;
use sinew_control::PidGains;
use sinew_engine::{CmcGains, ControllerChoice, Simulation, SimulationOptions, TargetFrame};
use sinew_model::Model;

/// The article's gain sets `(Kp, Kd, Ki)`.
pub const GAIN_SETS: [(f64, f64, f64); 5] = [(10.0, 100.0, 0.01), (30.0, 100.0, 0.01), (50.0, 100.0, 0.01), (100.0, 200.0, 0.01), (150.0, 200.0, 0.01)];
/// The article's ramp speeds (rad/s).
pub const SPEEDS: [f64; 3] = [1.0, 2.5, 10.0];
/// When the ramp starts (s).
const RAMP_START: f64 = 0.1;
/// How long each case runs after the target arrives (s).
const HOLD: f64 = 1.0;

/// One case's trajectory and figures.
#[derive(Clone, Debug)]
pub struct StepCase {
    /// The controller's name.
    pub controller: String,
    /// Gains: `(Kp, Kd, Ki)` of the length PID; `(Kp, Kv, 0)` of computed muscle control.
    pub gains: (f64, f64, f64),
    /// Ramp speed (rad/s).
    pub speed: f64,
    /// Sample times (s), target and simulated elbow angles (deg), every 5 ms.
    pub times: Vec<f64>,
    /// Target angle (deg).
    pub target: Vec<f64>,
    /// Simulated angle (deg).
    pub angle: Vec<f64>,
    /// Rise time (s).
    pub rise: Option<f64>,
    /// Settling time after the target arrives (s).
    pub settling: Option<f64>,
    /// Overshoot (% of the step).
    pub overshoot: f64,
    /// Lag at half the step (s).
    pub lag: Option<f64>,
    /// Angle at the end (deg).
    pub final_angle: f64,
}

/// The ramp as a tick's targets: the elbow's target angle, speed and (zero) acceleration at
/// every tick, every other coordinate held; target lengths (for the length PID) of the muscles
/// spanning the elbow only, the others' kept at their starting lengths.
struct Ramp {
    pose: Vec<f64>,
    elbow: usize,
    speed: f64,
    step: f64,
    spanning: Vec<usize>,
    lengths: Vec<f64>,
}

impl Ramp {
    fn angle(&self, t: f64) -> f64 {
        ((t - RAMP_START) * self.speed).clamp(0.0, self.step)
    }
}

impl TargetSource for Ramp {
    fn targets(&mut self, lab: &Lab, lengths: Option<&mut TargetLengths>, frame: &mut TargetFrame) -> Result<(), LabError> {
        let t = lab.simulation().time();
        let mut pose = self.pose.clone();
        pose[self.elbow] = self.angle(t);
        frame.velocity = vec![0.0; pose.len()];
        frame.acceleration = vec![0.0; pose.len()];
        let moving = t >= RAMP_START && self.angle(t) < self.step;
        frame.velocity[self.elbow] = if moving { self.speed } else { 0.0 };
        if let Some(lengths) = lengths {
            lengths.update(&pose, &self.spanning, &mut self.lengths);
            frame.lengths.clone_from(&self.lengths);
        }
        frame.pose = pose;
        Ok(())
    }
}

/// How the ramp reaches the controller.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RampInput {
    /// The exact ramp at every tick (its speed a step, its acceleration zero).
    Exact,
    /// Frames at the article's 30 Hz input rate, splined as every tracked motion is.
    Frames,
}

/// The input rate of [`RampInput::Frames`] (Hz), the article's camera rate.
pub const FRAME_RATE: f64 = 30.0;

/// The ramp's 30 Hz frames through [`FrameTargets`]' spline.
struct RampFrames {
    ramp: Ramp,
    frames: Option<FrameTargets>,
}

impl RampFrames {
    fn pose(ramp: &Ramp, k: usize) -> Vec<f64> {
        let mut pose = ramp.pose.clone();
        pose[ramp.elbow] = ramp.angle(k as f64 / FRAME_RATE);
        pose
    }
}

impl TargetSource for RampFrames {
    fn targets(&mut self, lab: &Lab, _lengths: Option<&mut TargetLengths>, frame: &mut TargetFrame) -> Result<(), LabError> {
        let t = lab.simulation().time();
        let ramp = &self.ramp;
        let frames = self.frames.get_or_insert_with(|| FrameTargets::new(1.0 / FRAME_RATE, true, RampFrames::pose(ramp, 0), |k| RampFrames::pose(ramp, k)));
        frames.advance(t, |k| RampFrames::pose(ramp, k), None);
        frames.fill(t, frame);
        Ok(())
    }
}

/// Runs one case of the length PID with gains `(Kp, Kd, Ki)` on `model`.
pub fn run_case(model: &Model, gains: (f64, f64, f64), speed: f64) -> Result<StepCase, LabError> {
    run_controller(model, &ControllerChoice::LengthPid(PidGains { kp: gains.0, kd: gains.1, ki: gains.2 }), speed, RampInput::Exact)
}

/// Runs the ramp at `speed` (rad/s) with the controller `choice` on `model`, the ramp given as
/// `input`, through the one tick ([`Pipeline::tick`]) in a room with nothing in it. The case's
/// `target` is the ramp itself, whichever the input.
pub fn run_controller(model: &Model, choice: &ControllerChoice, speed: f64, input: RampInput) -> Result<StepCase, LabError> {
    let step = 90f64.to_radians();
    let ramp_end = RAMP_START + step / speed;
    let duration = ramp_end + HOLD;
    let loaded = LoadedScenario::bare("step-response", "mobl_arms", duration);
    let sim = Simulation::new(model, SimulationOptions::default())?;
    let elbow = sim.coordinate_index("elbow_flexion")?;
    let mut pose = sim.coordinates().to_vec();
    pose[elbow] = 0.0;
    let mut lab = Lab::new(&loaded, model, sim, &pose)?;
    for i in 0..pose.len() {
        if i != elbow {
            lab.simulation_mut().lock(i, Some(pose[i]))?;
        }
    }
    lab.place(&pose)?;
    let sim = lab.simulation();
    let n = sim.muscle_names().len();
    // Only the muscles that span the elbow change their target length.
    let spanning: Vec<usize> = (0..n).filter(|&m| sim.moment_arms(m)[elbow].abs() > 1e-12).collect();
    let ramp = Ramp { pose: pose.clone(), elbow, speed, step, spanning, lengths: sim.muscle_lengths().to_vec() };
    let (name, gains) = match (*choice, input) {
        (ControllerChoice::LengthPid(g), RampInput::Exact) => ("length PID", (g.kp, g.kd, g.ki)),
        (ControllerChoice::LengthPid(g), RampInput::Frames) => ("length PID, 30 Hz frames", (g.kp, g.kd, g.ki)),
        (ControllerChoice::Cmc(CmcGains { kp, kv, .. }), RampInput::Frames) => ("computed muscle control, 30 Hz frames", (kp, kv, 0.0)),
        (ControllerChoice::Cmc(CmcGains { kp, kv, .. }), RampInput::Exact) => ("computed muscle control, exact ramp", (kp, kv, 0.0)),
    };
    let mut source = RampFrames { ramp, frames: None };
    let exact = input == RampInput::Exact;
    let mut pipeline = Pipeline::new(lab, choice);
    let mut case = StepCase {
        controller: name.into(),
        gains,
        speed,
        times: vec![],
        target: vec![],
        angle: vec![],
        rise: None,
        settling: None,
        overshoot: 0.0,
        lag: None,
        final_angle: 0.0,
    };
    let dt = pipeline.lab().simulation().options().dt;
    let ticks = (duration / dt).round() as usize;
    for tick in 0..ticks {
        if exact {
            pipeline.tick(&mut source.ramp)?;
        } else {
            pipeline.tick(&mut source)?;
        }
        if tick.is_multiple_of(5) {
            let now = pipeline.lab().simulation().time();
            case.times.push(now);
            case.target.push(source.ramp.angle(now).to_degrees());
            case.angle.push(pipeline.lab().simulation().coordinates()[elbow].to_degrees());
        }
    }
    figures(&mut case, ramp_end);
    Ok(case)
}

fn first_crossing(times: &[f64], values: &[f64], level: f64) -> Option<f64> {
    times.iter().zip(values).find(|(_, v)| **v >= level).map(|(t, _)| *t)
}

fn figures(case: &mut StepCase, ramp_end: f64) {
    let (times, angle) = (&case.times, &case.angle);
    let (low, high) = (first_crossing(times, angle, 9.0), first_crossing(times, angle, 81.0));
    case.rise = low.zip(high).map(|(a, b)| b - a);
    case.overshoot = (angle.iter().fold(f64::NEG_INFINITY, |m, a| m.max(*a)) - 90.0).max(0.0) / 90.0 * 100.0;
    let outside_last = times.iter().zip(angle).rfind(|(t, a)| **t >= ramp_end && (**a - 90.0).abs() > 4.5).map(|(t, _)| *t);
    let end = times.last().copied().unwrap_or(0.0);
    case.settling = match outside_last {
        None => Some(0.0),
        Some(t) if t < end - 1e-9 => Some(t + 0.005 - ramp_end),
        Some(_) => None,
    };
    let target_half = first_crossing(times, &case.target, 45.0);
    case.lag = first_crossing(times, angle, 45.0).zip(target_half).map(|(a, b)| a - b);
    case.final_angle = angle.last().copied().unwrap_or(f64::NAN);
}

/// Computed muscle control at the three speeds, with `gains`: the ramp in 30 Hz frames, then
/// the exact ramp (for comparison), per speed.
pub fn run_cmc(model: &Model, gains: CmcGains, mut progress: impl FnMut(&StepCase)) -> Result<Vec<StepCase>, LabError> {
    let mut cases = Vec::new();
    for &speed in &SPEEDS {
        for input in [RampInput::Frames, RampInput::Exact] {
            let case = run_controller(model, &ControllerChoice::Cmc(gains), speed, input)?;
            progress(&case);
            cases.push(case);
        }
    }
    Ok(cases)
}

/// All 15 cases of the length PID (5 gain sets × 3 speeds).
pub fn run_all(model: &Model, mut progress: impl FnMut(&StepCase)) -> Result<Vec<StepCase>, LabError> {
    let mut cases = Vec::new();
    for &speed in &SPEEDS {
        for &gains in &GAIN_SETS {
            let case = run_case(model, gains, speed)?;
            progress(&case);
            cases.push(case);
        }
    }
    Ok(cases)
}

/// The table as Markdown.
pub fn table(cases: &[StepCase]) -> String {
    let mut text = String::from("| speed (rad/s) | controller: Kp/Kd/Ki (PID), Kp/Kv (CMC) | rise (ms) | settling after target (ms) | overshoot (%) | lag at 45° (ms) | final (deg) |\n|---|---|---|---|---|---|---|\n");
    let ms = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{:.0}", v * 1000.0));
    for c in cases {
        text.push_str(&format!(
            "| {} | {} {} | {} | {} | {:.1} | {} | {:.1} |\n",
            c.speed,
            c.controller,
            if c.controller.starts_with("length PID") { format!("{}/{}/{}", c.gains.0, c.gains.1, c.gains.2) } else { format!("{}/{}", c.gains.0, c.gains.1) },
            ms(c.rise),
            ms(c.settling),
            c.overshoot,
            ms(c.lag),
            c.final_angle
        ));
    }
    text
}
