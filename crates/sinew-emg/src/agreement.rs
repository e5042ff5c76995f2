//! The article's Eq. 17: how well the simulation's on/off pattern of a muscle agrees with the
//! EMG's during an action, and the success rate of its Table 3.
//!
//! The printed equation subtracts `u_REF − u_REF`, which is identically zero; it is read here
//! with the second term the simulation's: for a muscle and an action `[t₀, t₁]`, with `u(t)` 1
//! where the muscle is on and 0 where it is off,
//!
//! `S = 1 − (1 / (t₁ − t₀)) ∫_{t₀}^{t₁} |u_REF(t) − u_SIM(t)| dt`,
//!
//! the fraction of the action during which EMG (the reference) and simulation agree on whether
//! the muscle is on. It is computed exactly from the on stretches (no resampling): the
//! integral is the length of their symmetric difference inside the action. The success rate of
//! a muscle (Table 3) is the mean of S over the actions.

use crate::onoff::OnOff;
use crate::EmgError;

/// One action of a trial: the interval `[start, end)` (s) over which on/off states are compared.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Action {
    /// Start (s).
    pub start: f64,
    /// End (s).
    pub end: f64,
}

impl Action {
    /// Parses `t0:t1` (seconds), as `sinew emg --actions` takes it.
    pub fn parse(text: &str) -> Result<Action, EmgError> {
        let bad = || EmgError::Parameter(format!("action `{text}`: expected <start>:<end> in seconds, start < end"));
        let (a, b) = text.split_once(':').ok_or_else(bad)?;
        let (start, end) = (a.trim().parse::<f64>().map_err(|_| bad())?, b.trim().parse::<f64>().map_err(|_| bad())?);
        Action::new(start, end).map_err(|_| bad())
    }

    /// The action `[start, end)`; `start < end`, both finite.
    pub fn new(start: f64, end: f64) -> Result<Action, EmgError> {
        if start.is_finite() && end.is_finite() && start < end {
            Ok(Action { start, end })
        } else {
            Err(EmgError::Parameter(format!("action {start}:{end}: expected finite times with start < end")))
        }
    }

    /// Its duration (s).
    pub fn duration(&self) -> f64 {
        self.end - self.start
    }
}

/// The length of time both are on within `[start, end]`.
fn both_on(a: &OnOff, b: &OnOff, start: f64, end: f64) -> f64 {
    let (mut i, mut j, mut total) = (0, 0, 0.0);
    while i < a.intervals.len() && j < b.intervals.len() {
        let (a0, a1) = a.intervals[i];
        let (b0, b1) = b.intervals[j];
        let lo = a0.max(b0).max(start);
        let hi = a1.min(b1).min(end);
        total += (hi - lo).max(0.0);
        if a1 < b1 {
            i += 1;
        } else {
            j += 1;
        }
    }
    total
}

/// Eq. 17 for one muscle and one action: `1 − |on_REF △ on_SIM ∩ action| / |action|`.
pub fn on_off_agreement(reference: &OnOff, simulated: &OnOff, action: Action) -> f64 {
    let (start, end) = (action.start, action.end);
    let disagreement = reference.on_time(start, end) + simulated.on_time(start, end) - 2.0 * both_on(reference, simulated, start, end);
    1.0 - disagreement / action.duration()
}

/// A muscle's agreement per action and its success rate (the mean over the actions).
#[derive(Clone, Debug, PartialEq)]
pub struct SuccessRate {
    /// Eq. 17 for each action, in the order given.
    pub per_action: Vec<f64>,
    /// Their mean: the muscle's entry in Table 3.
    pub mean: f64,
}

/// Eq. 17 over `actions` (at least one) and their mean.
pub fn success_rate(reference: &OnOff, simulated: &OnOff, actions: &[Action]) -> Result<SuccessRate, EmgError> {
    if actions.is_empty() {
        return Err(EmgError::Parameter("no actions to compare over".into()));
    }
    let per_action: Vec<f64> = actions.iter().map(|&a| on_off_agreement(reference, simulated, a)).collect();
    let mean = per_action.iter().sum::<f64>() / per_action.len() as f64;
    Ok(SuccessRate { per_action, mean })
}
