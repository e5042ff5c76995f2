//! The backward-Euler fibre step of an elastic-tendon Millard muscle
//! ([`Millard2012::step_fiber`], docs/millard.md) on MoBL-ARMS's muscles, at the musculotendon
//! lengths of `tests/data/reference/millard_equilibria.csv` (OpenSim 4.6's equilibria):
//!
//! - the step's `dl/dL` (what the skeleton's implicit step uses) equals central differences;
//! - OpenSim's equilibrium is a fixed point of the step;
//! - at zero activation, where the passively loaded tendon makes the fibre stiff beyond explicit
//!   Euler's bound at 1 ms, the step settles on OpenSim's equilibrium;
//! - the force stiffness over a step tends to the tendon's for a short step and to tendon and
//!   fibre in series for a long one (closed forms);
//! - a step of activation from 0 to 1 (the fibre shortening fast against a slack tendon, then
//!   meeting it taut) stepped at 1 ms does not overshoot the same motion computed at 10 µs (its RMS difference
//!   is printed: up to 2.8% of F0 over the 100 ms, for the shortest tendons; docs/millard.md).

use sinew_model::embedded;
use sinew_muscle::millard::{Millard2012, MillardState, Tendon};

/// One elastic muscle of the equilibria table: (muscle, musculotendon length, activation,
/// OpenSim's equilibrium fibre length, OpenSim's tendon force).
fn static_rows() -> Vec<(Millard2012, f64, f64, f64, f64)> {
    let model = embedded::default_model();
    let path = format!("{}/../../tests/data/reference/millard_equilibria.csv", env!("CARGO_MANIFEST_DIR"));
    let mut reader = csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let headers = reader.headers().unwrap().clone();
    let column = |name: &str| headers.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    let (length, activation, fiber, tendon_force) = (column("mtu_length_m"), column("activation"), column("fiber_length_m"), column("tendon_force_N"));
    let mut rows = Vec::new();
    for record in reader.records() {
        let r = record.unwrap();
        if &r[0] != "compliant" || &r[2] != "static" {
            continue;
        }
        let muscle = model.muscles.iter().find(|m| m.name == r[3]).unwrap();
        if Tendon::of(muscle) != Tendon::Elastic {
            continue;
        }
        let number = |i: usize| -> f64 { r[i].parse().unwrap() };
        rows.push((Millard2012::new(muscle, Tendon::Elastic).unwrap(), number(length), number(activation), number(fiber), number(tendon_force)));
    }
    assert_eq!(rows.len(), 49 * 4 * 3, "49 elastic muscles × 4 poses × 3 activations");
    rows
}

/// The fibre's own rate `λ = −c·(K_M + K_T)/r_v` at `state` (docs/millard.md's closed form).
fn fiber_rate(muscle: &Millard2012, state: &MillardState) -> f64 {
    let (sin, cos) = state.pennation_angle.sin_cos();
    let along = cos - state.fiber_length * sin * muscle.pennation.angle_slope(state.fiber_length);
    let by_velocity =
        muscle.max_isometric_force * cos * (state.activation * state.active_force_length_multiplier * state.force_velocity_slope + muscle.fiber_damping)
            / muscle.velocity_unit();
    -along * (state.fiber_stiffness_along_tendon + state.tendon_stiffness) / by_velocity
}

#[test]
fn path_partial_equals_central_differences() {
    let mut worst: f64 = 0.0;
    for (muscle, length, activation, fiber, _) in static_rows() {
        // From 2% off equilibrium, so that the fibre moves (as the table's moving case).
        let start = 1.02 * fiber;
        let step = |length: f64| muscle.step_fiber(start, length, activation, 1e-3, 0.0).unwrap();
        let at = step(length);
        if at.clamped {
            continue;
        }
        // ΔL = 1e-7 m: in the tendon's toe region dl/dL changes by half over 0.1 mm (truncation
        // 5e-4 relative at ΔL = 1e-6 m, so ~5e-6 here); Newton's stopping error (1e-9·F0 over
        // a balance slope of thousands of F0 per metre at 1 ms) is up to ~1.5e-13 m at each
        // end, which against the fibre's own change, dl/dL·2ΔL (dl/dL is as small as 0.05 for
        // the stiffest fibres), is up to ~3e-5 (at ΔL = 1e-8 it was 3e-4, seen).
        let dl = 1e-7;
        let numeric = (step(length + dl).fiber_length - step(length - dl).fiber_length) / (2.0 * dl);
        let error = (at.by_path_length - numeric).abs() / numeric.abs().max(1e-3);
        worst = worst.max(error);
        // 1e-4 relative: ten times the stopping error above.
        assert!(error < 1e-4, "F0 {} N at a = {activation}: dl/dL {} analytic, {numeric} by differences", muscle.max_isometric_force, at.by_path_length);
    }
    println!("worst relative error of dl/dL: {worst:.2e}");
}

#[test]
fn opensims_equilibrium_is_a_fixed_point() {
    for (muscle, length, activation, fiber, _) in static_rows() {
        let state = muscle.elastic(fiber, length, 0.0, activation).unwrap();
        let step = muscle.step_fiber(fiber, length, activation, 1e-3, 0.0).unwrap();
        // OpenSim stops its equilibrium at 1e-8·F0 of force error, and the step at 1e-9·F0: the
        // fibre moves by less than that imbalance over `∂r/∂l = c·(K_M + K_T)`, the length
        // change that would remove it (plus the table's 12 digits).
        let stiffness = step.along_tendon * (state.fiber_stiffness_along_tendon + state.tendon_stiffness);
        let bound = 1.1e-8 * muscle.max_isometric_force / stiffness + 1e-11 * fiber;
        let moved = (step.fiber_length - fiber).abs();
        assert!(moved <= bound, "moved from {fiber} to {} m at a = {activation} (bound {bound:.2e} m)", step.fiber_length);
    }
}

#[test]
fn relaxed_stiff_fibres_settle_on_opensims_equilibrium_at_one_millisecond() {
    let dt = 1e-3;
    let mut stiff = 0;
    for (muscle, length, activation, fiber, _) in static_rows() {
        if activation != 0.0 {
            continue;
        }
        // Start 2% off equilibrium, then 100 ticks at the same musculotendon length.
        let mut l = 1.02 * fiber;
        // Slow fibres (a tendon in its toe region, a slack fibre) relax over many ticks, as
        // they physically do: only contraction is checked for them.
        let is_stiff = fiber_rate(&muscle, &muscle.elastic(l, length, 0.0, 0.0).unwrap()) * dt < -2.0;
        stiff += usize::from(is_stiff);
        let mut velocity = 0.0;
        for _ in 0..100 {
            let step = muscle.step_fiber(l, length, 0.0, dt, velocity).unwrap();
            // Contractive: every step brings the fibre closer to equilibrium (checked down to
            // 1e-8 of the length: OpenSim's equilibrium is only that close to the root).
            let far = (l - fiber).abs() > 1e-8 * fiber;
            assert!(!far || (step.fiber_length - fiber).abs() <= (l - fiber).abs(), "away from equilibrium {fiber}: {l} to {}", step.fiber_length);
            (l, velocity) = (step.fiber_length, step.fiber_velocity);
        }
        // OpenSim's equilibrium holds to 1e-8·F0 of force, i.e. ~1e-8·F0/K of length; 1e-7
        // relative to the fibre length covers it for every muscle.
        assert!(!is_stiff || (l - fiber).abs() < 1e-7 * fiber, "settled at {l} m, OpenSim's equilibrium {fiber} m");
    }
    // The case the implicit step exists for: fibres explicit Euler could not step at 1 ms.
    assert!(stiff >= 1, "no relaxed fibre beyond explicit Euler's bound");
    println!("{stiff} relaxed fibres with |λ|·dt > 2 settled");
}

#[test]
fn stiffness_over_a_step_spans_tendon_to_series() {
    for (muscle, length, activation, fiber, tendon_force) in static_rows() {
        if activation != 1.0 || tendon_force < 0.05 * muscle.max_isometric_force {
            continue;
        }
        let state = muscle.elastic(fiber, length, 0.0, activation).unwrap();
        let (k_t, k_m) = (state.tendon_stiffness, state.fiber_stiffness_along_tendon);
        // A step of 1e-12 s: the fibre cannot move, the tendon's stiffness alone.
        let short = muscle.tendon_stiffness_over_step(&muscle.step_fiber(fiber, length, activation, 1e-12, 0.0).unwrap());
        assert!((short - k_t).abs() < 1e-6 * k_t, "short step: {short}, K_T {k_t}");
        if k_m > 0.0 {
            // A step of 1e12 s: the fibre at equilibrium, tendon and fibre in series. The
            // limit's error is 1/(h·|λ|) relative to 1 − K_T/(K_T + K_M), which is small when
            // the tendon is far stiffer than the fibre; cancellation costs ε·K_T/K_M.
            let series = k_t * k_m / (k_t + k_m);
            let long = muscle.tendon_stiffness_over_step(&muscle.step_fiber(fiber, length, activation, 1e12, 0.0).unwrap());
            assert!((long - series).abs() < 1e-4 * series, "long step: {long}, series {series}");
        }
    }
}

/// Tendon forces (N) every millisecond over `ticks` ms of a fibre starting at rest at `fiber`,
/// at activation 1 from t = 0, stepped at `h`.
fn activation_step(muscle: &Millard2012, length: f64, fiber: f64, h: f64, ticks: usize) -> Vec<f64> {
    let per_tick = (1e-3 / h).round() as usize;
    let (mut l, mut velocity) = (fiber, 0.0);
    let mut forces = Vec::with_capacity(ticks);
    for _ in 0..ticks {
        for _ in 0..per_tick {
            let step = muscle.step_fiber(l, length, 1.0, h, velocity).unwrap();
            (l, velocity) = (step.fiber_length, step.fiber_velocity);
        }
        forces.push(muscle.tendon_force(l, length).0);
    }
    forces
}

#[test]
fn an_activation_step_at_one_millisecond_does_not_overshoot_the_fine_step() {
    let mut worst = (0.0, String::new());
    for (muscle, length, activation, fiber, _) in static_rows() {
        if activation != 0.0 {
            continue;
        }
        // Relaxed at equilibrium (OpenSim's), then fully activated for 100 ms.
        let coarse = activation_step(&muscle, length, fiber, 1e-3, 100);
        let fine = activation_step(&muscle, length, fiber, 1e-5, 100);
        let f0 = muscle.max_isometric_force;
        let rms = (coarse.iter().zip(&fine).map(|(c, f)| (c - f).powi(2)).sum::<f64>() / coarse.len() as f64).sqrt() / f0;
        let peak_coarse = coarse.iter().fold(0.0f64, |m, &x| m.max(x));
        let peak_fine = fine.iter().fold(0.0f64, |m, &x| m.max(x));
        if rms > worst.0 {
            worst = (rms, format!("F0 {f0} N, l_Ts {} m", muscle.tendon_slack_length));
        }
        // The RMS difference is not asserted: a first-order step resolves the instant the
        // shortening fibre takes its slack tendon up (K_T rising 10,000-fold) only to a tick,
        // and for the shortest tendons (l_Ts/l0 = 0.12 to 0.18) that alone is 2.4 to 2.8% of
        // F0 RMS over the 100 ms (a BDF2 step does no better). It is reported.
        // No overshoot: where the fibre meets its tendon taut, the coarse step's force stays
        // within 2% of F0 of the fine one's peak.
        assert!(peak_coarse <= peak_fine + 0.02 * f0, "F0 {f0} N: peak {peak_coarse} N, fine {peak_fine} N");
    }
    println!("worst RMS difference from the 10 µs step: {:.3}% of F0 ({})", 100.0 * worst.0, worst.1);
}
