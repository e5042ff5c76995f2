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

use crate::LabError;
use sinew_control::{Controller, LengthPid, PidGains};
use sinew_engine::{Simulation, SimulationOptions};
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
    /// Gains `(Kp, Kd, Ki)`.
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

/// Runs one case on `model`.
pub fn run_case(model: &Model, gains: (f64, f64, f64), speed: f64) -> Result<StepCase, LabError> {
    let mut sim = Simulation::new(model, SimulationOptions::default())?;
    let elbow = sim.coordinate_index("elbow_flexion")?;
    let mut pose = sim.coordinates().to_vec();
    pose[elbow] = 0.0;
    sim.set_state(&pose, &vec![0.0; pose.len()])?;
    for (i, &value) in pose.iter().enumerate() {
        if i != elbow {
            sim.lock(i, Some(value))?;
        }
    }
    let step = 90f64.to_radians();
    let ramp_end = RAMP_START + step / speed;
    let duration = ramp_end + HOLD;
    let mut lengths = crate::motion::TargetLengths::new(&sim);
    let n = sim.muscle_names().len();
    let mut pid = LengthPid::new(n, PidGains { kp: gains.0, kd: gains.1, ki: gains.2 });
    let mut excitations = vec![0.0; n];
    let target_at = |t: f64| ((t - RAMP_START) * speed).clamp(0.0, step);
    // Only the muscles that span the elbow change their target length.
    let spanning: Vec<usize> = (0..n).filter(|&m| sim.moment_arms(m)[elbow].abs() > 1e-12).collect();
    let mut targets = sim.muscle_lengths().to_vec();
    let mut case = StepCase { gains, speed, times: vec![], target: vec![], angle: vec![], rise: None, settling: None, overshoot: 0.0, lag: None, final_angle: 0.0 };
    let ticks = (duration / sim.options().dt).round() as usize;
    for tick in 0..ticks {
        let t = sim.time();
        let mut target_pose = pose.clone();
        target_pose[elbow] = target_at(t);
        lengths.update(&target_pose, &spanning, &mut targets);
        pid.excite(sim.muscle_lengths(), &targets, sim.options().dt, &mut excitations);
        sim.set_excitations(&excitations)?;
        sim.step()?;
        if tick % 5 == 0 {
            case.times.push(sim.time());
            case.target.push(target_at(sim.time()).to_degrees());
            case.angle.push(sim.coordinates()[elbow].to_degrees());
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

/// All 15 cases (5 gain sets × 3 speeds).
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
    let mut text = String::from("| speed (rad/s) | Kp/Kd/Ki | rise (ms) | settling after target (ms) | overshoot (%) | lag at 45° (ms) | final (deg) |\n|---|---|---|---|---|---|---|\n");
    let ms = |x: Option<f64>| x.map_or("—".to_string(), |v| format!("{:.0}", v * 1000.0));
    for c in cases {
        text.push_str(&format!(
            "| {} | {}/{}/{} | {} | {} | {:.1} | {} | {:.1} |\n",
            c.speed,
            c.gains.0,
            c.gains.1,
            c.gains.2,
            ms(c.rise),
            ms(c.settling),
            c.overshoot,
            ms(c.lag),
            c.final_angle
        ));
    }
    text
}
