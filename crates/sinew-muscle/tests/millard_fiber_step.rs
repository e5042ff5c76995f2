//! The linearly implicit fibre step of an elastic-tendon Millard muscle
//! ([`Millard2012::step_fiber`], docs/millard.md) on MoBL-ARMS's muscles, at the musculotendon
//! lengths of `tests/data/reference/millard_equilibria.csv` (OpenSim 4.6's equilibria):
//!
//! - the linearisation equals central differences of the damped fibre velocity;
//! - OpenSim's equilibrium is a fixed point of the step;
//! - at zero activation, where the passively loaded tendon makes the fibre stiff beyond explicit
//!   Euler's bound at 1 ms, the step still settles on OpenSim's equilibrium;
//! - the force stiffness over a step tends to the tendon's for a short step and to tendon and
//!   fibre in series for a long one (closed forms).

use sinew_model::embedded;
use sinew_muscle::millard::{Millard2012, Tendon};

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

#[test]
fn linearization_equals_central_differences() {
    let mut worst: f64 = 0.0;
    for (muscle, length, activation, fiber, _) in static_rows() {
        // Off equilibrium, so that the fibre moves (2% longer, as the table's moving case).
        let l = 1.02 * fiber;
        let velocity = |l: f64, length: f64| muscle.elastic(l, length, 0.0, activation).unwrap().fiber_velocity;
        let state = muscle.elastic(l, length, 0.0, activation).unwrap();
        if state.fiber_clamped {
            continue;
        }
        let lin = muscle.linearize_fiber(&state);
        // Steps of 1e-7 m: the curves are smooth quintics, the central difference's error
        // (h²·v''' ~ 1e-14 relative) is below the velocity solve's tolerance (1e-10·F0).
        let h = 1e-7;
        let by_fiber = (velocity(l + h, length) - velocity(l - h, length)) / (2.0 * h);
        let by_path = (velocity(l, length + h) - velocity(l, length - h)) / (2.0 * h);
        for (analytic, numeric) in [(lin.by_fiber_length, by_fiber), (lin.by_path_length, by_path)] {
            // 1e-5 relative: the velocity solve stops at 1e-10·F0 of force error, which over a
            // 2e-7 m difference is up to ~1e-6 of the slope.
            let error = (analytic - numeric).abs() / numeric.abs().max(1e-3);
            worst = worst.max(error);
            assert!(error < 1e-5, "{} at a = {activation}: analytic {analytic}, differences {numeric}", muscle_name(&muscle));
        }
    }
    println!("worst relative error of the linearisation: {worst:.2e}");
}

fn muscle_name(muscle: &Millard2012) -> String {
    format!("muscle with F0 {} N, l0 {} m", muscle.max_isometric_force, muscle.optimal_fiber_length)
}

#[test]
fn opensims_equilibrium_is_a_fixed_point() {
    for (muscle, length, activation, fiber, _) in static_rows() {
        let state = muscle.elastic(fiber, length, 0.0, activation).unwrap();
        let lin = muscle.linearize_fiber(&state);
        let next = muscle.step_fiber(fiber, &lin, 1e-3, 0.0);
        // OpenSim stops its equilibrium at 1e-8·F0 of force error. The step moves the fibre by
        // `h·v/(1 − h·λ)`, less than `v/|λ|` = the residual over `∂r/∂l = c·(K_M + K_T)`: the
        // length change that would remove that residual (plus the table's 12 digits).
        let stiffness = lin.along_tendon * (state.fiber_stiffness_along_tendon + state.tendon_stiffness);
        let bound = 1e-8 * muscle.max_isometric_force / stiffness + 1e-11 * fiber;
        assert!((next - fiber).abs() <= bound, "moved from {fiber} to {next} m at a = {activation} (bound {bound:.2e} m)");
    }
}

#[test]
fn relaxed_stiff_fibres_settle_on_opensims_equilibrium_at_one_millisecond() {
    let dt = 1e-3;
    let mut stiff = 0;
    for (muscle, length, activation, fiber, tendon_force) in static_rows() {
        if activation != 0.0 {
            continue;
        }
        let _ = tendon_force;
        // Start 2% off equilibrium, then 100 ticks at the same musculotendon length.
        let mut l = 1.02 * fiber;
        let first = muscle.linearize_fiber(&muscle.elastic(l, length, 0.0, 0.0).unwrap());
        // Slow fibres (a tendon in its toe region, a slack fibre) relax over many ticks, as
        // they physically do: only contraction is checked for them.
        let is_stiff = first.by_fiber_length * dt < -2.0;
        stiff += usize::from(is_stiff);
        for _ in 0..100 {
            let state = muscle.elastic(l, length, 0.0, 0.0).unwrap();
            let next = muscle.step_fiber(l, &muscle.linearize_fiber(&state), dt, 0.0);
            // Contractive: every step brings the fibre closer to equilibrium (a step is a damped
            // Newton step on the balance; it may pass the equilibrium, by less than it started).
            // (Checked down to 1e-8 of the length: OpenSim's equilibrium is only that close to
            // the balance's root, see the final bound.)
            let far = (l - fiber).abs() > 1e-8 * fiber;
            assert!(!far || (next - fiber).abs() <= (l - fiber).abs(), "away from equilibrium {fiber}: {l} to {next}");
            l = next;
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
        let lin = muscle.linearize_fiber(&state);
        let (k_t, k_m) = (state.tendon_stiffness, state.fiber_stiffness_along_tendon);
        let short = muscle.tendon_stiffness_over_step(&lin, 1e-12);
        assert!((short - k_t).abs() < 1e-6 * k_t, "short step: {short}, K_T {k_t}");
        if k_m > 0.0 {
            let series = k_t * k_m / (k_t + k_m);
            // h = 1e12 s: the error of the limit is 1/(h·|λ|) relative to 1 − K_T/(K_T + K_M),
            // which is small (1e-4) when the tendon is far stiffer than the fibre.
            let long = muscle.tendon_stiffness_over_step(&lin, 1e12);
            assert!((long - series).abs() < 1e-4 * series, "long step: {long}, series {series}");
        }
    }
}
