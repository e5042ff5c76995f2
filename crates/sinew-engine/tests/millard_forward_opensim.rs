//! Issue 18's forward simulation: MoBL-ARMS with the elastic-tendon Millard law
//! ([`MuscleLaw::Millard2012Elastic`]) against OpenSim 4.6's Manager (accuracy 1e-8) over 1 s
//! from the same start, every muscle's activation following the same pattern of steps and ramps
//! (`tests/data/reference/millard_forward_*.csv`, written by
//! `tools/reference/opensim_forward_millard.py`, which says what OpenSim simulates: activations
//! fed, gravity and the coordinate-limit forces on, the ligaments off). In most runs only the
//! elbow moves: every other free coordinate is locked at its start, as in OpenSim's run; in the
//! arm run every free coordinate but shoulder_rot moves (with the whole arm free OpenSim's own
//! fibre-velocity solve fails for DELT1 at 0.012 s, as shoulder_rot spins up), from the wrist
//! flexed 10°.
//!
//! sinew runs at its fixed 1 ms tick on OpenSim's exact wrapping evaluated every tick, the
//! activations set every tick to the pattern's mean over the tick (its value at the tick's middle:
//! the pattern is piecewise linear), no extra damping. Bars (issue 18): every muscle's tendon
//! force within 2% of its maximum isometric force RMS over the 101 samples, every free
//! coordinate within 1 degree RMS.
//!
//! What broke (docs/millard.md, "The elbow drift"): the first version held each tendon force at
//! its value at the tick's start over the whole tick, which lags every changing tendon force by
//! half a tick; the elbow, driven by a net torque of a few N·m against the forearm's small
//! inertia, drifted 10.7° RMS from OpenSim's (19° at 1 s), and ANC's force 5.0% of F0 RMS. The
//! skeleton alone, the rigid tendon, and sinew at 0.01 ms (0.15° off at 0.45 s, a tenth of the
//! 0.1 ms run's) located it: a first-order integration error of sinew's, not a model difference.
//! The tick now predicts each fibre's step and integrates the skeleton under the trapezoidal mean
//! of the tendon force.

use sinew_engine::{Integrator, MuscleLaw, PathModel, PathRefresh, Simulation, SimulationOptions};
use sinew_model::embedded;
use std::collections::BTreeMap;

fn reference(name: &str) -> csv::Reader<std::fs::File> {
    let path = format!("{}/../../tests/data/reference/{name}", env!("CARGO_MANIFEST_DIR"));
    csv::ReaderBuilder::new().comment(Some(b'#')).from_path(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

/// Each muscle's activation knots `(t, a)`.
fn pattern() -> BTreeMap<String, Vec<(f64, f64)>> {
    let mut knots: BTreeMap<String, Vec<(f64, f64)>> = BTreeMap::new();
    for record in reference("millard_forward_activations.csv").records() {
        let r = record.unwrap();
        knots.entry(r[0].to_string()).or_default().push((r[1].parse().unwrap(), r[2].parse().unwrap()));
    }
    knots
}

/// The piecewise-linear function through `knots` at `t` (constant beyond the ends).
fn at(knots: &[(f64, f64)], t: f64) -> f64 {
    if t <= knots[0].0 {
        return knots[0].1;
    }
    for pair in knots.windows(2) {
        let ((t0, a0), (t1, a1)) = (pair[0], pair[1]);
        if t <= t1 {
            return if t1 > t0 { a0 + (a1 - a0) * (t - t0) / (t1 - t0) } else { a1 };
        }
    }
    knots[knots.len() - 1].1
}

/// What OpenSim's run of `tools/reference/opensim_forward_millard.py` simulated.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Variant {
    /// The model's tendons (`millard_forward_opensim.csv`).
    Elastic,
    /// Every tendon rigid (`millard_forward_opensim_rigid.csv`).
    Rigid,
    /// No muscle: gravity and the limit forces alone (`millard_forward_opensim_skeleton.csv`).
    Skeleton,
    /// The model's tendons with six of the seven free coordinates moving, shoulder_rot locked
    /// (`millard_forward_opensim_arm.csv`: with it free OpenSim's own integration fails at
    /// 0.012 s, DELT1's fibre-velocity solve; the script's documentation).
    Arm,
}

impl Variant {
    /// Whether coordinate `name` moves in OpenSim's run (the others are locked at their start).
    fn moves(self, name: &str) -> bool {
        match self {
            Variant::Arm => name != "shoulder_rot",
            _ => name == "elbow_flexion",
        }
    }
}

/// sinew against OpenSim over the samples up to `until` (s).
struct Comparison {
    /// Per muscle: name, tendon force RMS error as a fraction of F0, fibre length RMS error as
    /// a fraction of the optimal fibre length.
    muscles: Vec<(String, f64, f64)>,
    /// Per free coordinate: name, RMS error (degrees), largest error (degrees).
    coordinates: Vec<(String, f64, f64)>,
}

fn compare(variant: Variant, until: f64) -> Comparison {
    compare_with(variant, until, Integrator::default())
}

/// [`compare`] with the skeleton's step taken by `integrator`.
fn compare_with(variant: Variant, until: f64, integrator: Integrator) -> Comparison {
    compare_at(variant, until, integrator, SimulationOptions::default().dt)
}

/// [`compare_with`] at ticks of `dt` (s).
fn compare_at(variant: Variant, until: f64, integrator: Integrator, dt: f64) -> Comparison {
    let model = embedded::default_model();
    let (file, muscle_law) = match variant {
        Variant::Elastic => ("millard_forward_opensim.csv", MuscleLaw::Millard2012Elastic),
        Variant::Rigid => ("millard_forward_opensim_rigid.csv", MuscleLaw::Millard2012Rigid),
        Variant::Skeleton => ("millard_forward_opensim_skeleton.csv", MuscleLaw::Millard2012Elastic),
        Variant::Arm => ("millard_forward_opensim_arm.csv", MuscleLaw::Millard2012Elastic),
    };
    let options = SimulationOptions {
        muscle_law,
        muscles: variant != Variant::Skeleton,
        path_model: PathModel::Exact,
        path_refresh: PathRefresh::EXACT,
        integrator,
        dt,
        ..SimulationOptions::default()
    };
    let mut sim = Simulation::new(&model, options).unwrap();
    let knots = pattern();
    let muscles: Vec<Vec<(f64, f64)>> = sim.muscle_names().iter().map(|n| knots[n].clone()).collect();
    let activations_at = |t: f64| muscles.iter().map(|k| at(k, t)).collect::<Vec<f64>>();

    let mut opensim = reference(file);
    let headers = opensim.headers().unwrap().clone();
    let column = |name: &str| headers.iter().position(|h| h == name).unwrap_or_else(|| panic!("no column {name}"));
    let coordinate_columns: Vec<usize> = sim.coordinate_names().iter().map(|c| column(&format!("{c}_rad"))).collect();
    let force_columns: Vec<usize> = sim.muscle_names().iter().map(|m| column(&format!("{m}_tendon_force_N"))).collect();
    let fiber_columns: Vec<usize> = sim.muscle_names().iter().map(|m| column(&format!("{m}_fiber_length_m"))).collect();
    let rows: Vec<Vec<f64>> = opensim.records().map(|r| r.unwrap().iter().map(|x| x.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 101, "1 s at 100 Hz");

    // The same start: OpenSim's first row's pose, at rest, fibres at equilibrium.
    let start: Vec<f64> = coordinate_columns.iter().map(|&c| rows[0][c]).collect();
    sim.set_state(&start, &vec![0.0; start.len()]).unwrap();
    for (i, name) in sim.coordinate_names().to_vec().iter().enumerate() {
        if !variant.moves(name) {
            sim.lock(i, Some(start[i])).unwrap();
        }
    }
    let dt = sim.options().dt;
    let (m, n) = (sim.muscle_names().len(), start.len());
    let (mut force_error, mut fiber_error, mut coordinate_error, mut coordinate_worst) = (vec![0.0; m], vec![0.0; m], vec![0.0; n], vec![0.0f64; n]);
    let ticks_per_row = (0.01 / dt).round() as usize;
    let mut samples = 0.0;
    for (j, row) in rows.iter().enumerate() {
        let t = j as f64 * 0.01;
        if t > until + 1e-9 {
            break;
        }
        sim.set_activations(&activations_at(t)).unwrap();
        if j == 0 {
            sim.equilibrate_muscles().unwrap();
        }
        samples += 1.0;
        if variant != Variant::Skeleton {
            for i in 0..m {
                force_error[i] += (sim.muscle_forces()[i] - row[force_columns[i]]).powi(2);
                fiber_error[i] += (sim.fiber_lengths()[i] - row[fiber_columns[i]]).powi(2);
            }
        }
        for i in 0..n {
            let error = sim.coordinates()[i] - row[coordinate_columns[i]];
            coordinate_error[i] += error.powi(2);
            coordinate_worst[i] = coordinate_worst[i].max(error.abs().to_degrees());
        }
        if j % 10 == 0 {
            let e = sim.coordinate_index("elbow_flexion").unwrap();
            println!("{variant:?} t {t:.2}: elbow {:.3} deg, OpenSim {:.3} deg", sim.coordinates()[e].to_degrees(), row[coordinate_columns[e]].to_degrees());
        }
        for k in 0..ticks_per_row {
            let tick_middle = t + (k as f64 + 0.5) * dt;
            let a = activations_at(tick_middle);
            sim.set_excitations(&a).unwrap();
            sim.set_activations(&a).unwrap();
            sim.step().unwrap_or_else(|e| panic!("{e}"));
        }
    }
    let muscles = (0..m)
        .map(|i| {
            let muscle = &model.muscles[i];
            let force = (force_error[i] / samples).sqrt() / muscle.max_isometric_force;
            let fiber = (fiber_error[i] / samples).sqrt() / muscle.optimal_fiber_length;
            (muscle.name.clone(), force, fiber)
        })
        .collect();
    let coordinates = (0..n).map(|i| (sim.coordinate_names()[i].clone(), (coordinate_error[i] / samples).sqrt().to_degrees(), coordinate_worst[i])).collect();
    Comparison { muscles, coordinates }
}

/// Issue 18's bars against `comparison`: the failures, after printing every figure.
fn beyond_issue_18s_bars(comparison: &Comparison) -> Vec<String> {
    let mut failures = Vec::new();
    println!("muscle: tendon force RMS error (% of F0), fibre length RMS error (% of l0)");
    for (name, force, fiber) in &comparison.muscles {
        println!("  {name:8} {:7.3}% {:7.3}%", 100.0 * force, 100.0 * fiber);
        if *force > 0.02 {
            failures.push(format!("{name}: tendon force {:.2}% of F0 RMS", 100.0 * force));
        }
    }
    println!("coordinate: RMS error, largest error (degrees)");
    for (name, rms, worst) in &comparison.coordinates {
        println!("  {name:14} {rms:.3} {worst:.3}");
        if *rms > 1.0 {
            failures.push(format!("{name}: {rms:.2} degrees RMS"));
        }
    }
    failures
}

#[test]
fn one_second_of_steps_and_ramps_matches_opensims_forward_simulation() {
    let failures = beyond_issue_18s_bars(&compare(Variant::Elastic, 1.0));
    assert!(failures.is_empty(), "beyond issue 18's bars:\n{}", failures.join("\n"));
}

/// The same second with six of the arm's seven coordinates free (shoulder_rot locked, as
/// OpenSim can integrate it), from the wrist flexed 10° (off EDCM's non-physiological wrap
/// branch; the script's START_POSE_DEG_ARM): the shoulder falls from 30° to −7° and back, the
/// wrist flexes to 67°. At the default integrator, the generalized-α method (2026-12-24):
/// elv_angle 0.08°, shoulder_elv 0.59°, elbow 0.19°, pro_sup 0.06°, deviation 0.02°, flexion
/// 0.03° RMS; every tendon force within 0.44% of F0 RMS (PECM2). Under RK4, the default
/// before: 0.19°, 0.59°, 0.35°, 0.50°, 0.09°, 0.07°; 0.45% F0.
///
/// What broke: MoBL-ARMS's always-on limit dampers (0.1 N m s/rad on every coordinate, at
/// every angle) were applied by the implicit kick after each Runge-Kutta step, which is first
/// order; against the forearm's and hand's small inertias that gave elbow 4.61°, pro_sup 2.95°,
/// shoulder_elv 1.72° RMS (the skeleton alone, muscles off, 0.48° of deviation at 0.1 s off a
/// 0.01 ms run). The dampers are not stiff at 1 ms (`h·tr(M⁻¹D)` 0.5 to 0.7), so they now act
/// in the Runge-Kutta forces (deviation 1.5e-5° at 0.1 s). Before that (docs/millard.md, "The
/// arm run"): from the default wrist OpenSim's own reference was thrown by EDCM's torus wrap
/// jumping (0.53 → 0.89 → 0.44 m within 1 ms, 3,571 N), which sinew refuses; and OpenSim's
/// `GeometryPath::addInEquivalentForces` skips same-body segments, also when a MovingPathPoint
/// makes their length depend on a coordinate (BIClong, FCU, EDCR, ... on pro_sup), which
/// sinew's exact paths now do as well.
#[test]
fn the_arm_falling_and_driven_for_a_second_matches_opensim() {
    let failures = beyond_issue_18s_bars(&compare(Variant::Arm, 1.0));
    assert!(failures.is_empty(), "beyond issue 18's bars:\n{}", failures.join("\n"));
}

/// The arm run with the skeleton's Runge-Kutta substeps at most 1 mrad apart (the default is
/// 20 mrad; the muscles are still evaluated once per 1 ms tick, and the limit springs' implicit
/// kick follows each substep): issue 18's bars hold, every coordinate within 0.67° RMS
/// (shoulder_elv; elbow 0.41°), every tendon force within 0.5% of F0 RMS (PECM2). Finer
/// substeps no longer gain much over the default (above): what is left is the muscles'
/// evaluation once per tick (sinew at 1 ms against sinew at 0.1 ms: elbow 0.82° RMS at the
/// default substeps, 0.43° at 1 mrad).
#[test]
fn the_arm_with_substeps_of_a_milliradian_matches_opensim() {
    let comparison = compare_with(Variant::Arm, 1.0, Integrator::RungeKutta4 { max_angle: 1e-3, max_substeps: 64 });
    let failures = beyond_issue_18s_bars(&comparison);
    assert!(failures.is_empty(), "beyond issue 18's bars:\n{}", failures.join("\n"));
}

/// The bisection's rigid-tendon step (OpenSim's `ignore_tendon_compliance` on every muscle):
/// the same bars hold; the elastic tendon's drift was not in the skeleton or the paths.
#[test]
fn with_rigid_tendons_the_same_second_matches_opensim() {
    let failures = beyond_issue_18s_bars(&compare(Variant::Rigid, 1.0));
    assert!(failures.is_empty(), "beyond issue 18's bars:\n{}", failures.join("\n"));
}

/// The bisection's skeleton step (no muscle: gravity and the 14 limit forces): the forearm
/// falls from 60° to 18° in 0.2 s. Compared until then, before it strikes its extension limit
/// at about 0.24 s (a stiff impact, after which the rebound amplifies any difference).
///
/// Under RK4 sinew's largest error is 3.7e-7° at 1 ms (the limit dampers, 0.1 N m s/rad on the
/// elbow, act in the Runge-Kutta forces; OpenSim's Manager runs at accuracy 1e-8); 1e-5° leaves
/// room for rounding. It was 0.05° while the dampers were applied by implicit Euler after each
/// Runge-Kutta step (first order).
#[test]
fn the_falling_forearm_alone_matches_opensim_until_it_strikes_its_limit() {
    let comparison = compare_with(Variant::Skeleton, 0.2, Integrator::RUNGE_KUTTA_4);
    for (name, rms, worst) in &comparison.coordinates {
        println!("  {name:14} RMS {rms:.3e}, largest {worst:.3e} degrees");
        assert!(*worst < 1e-5, "{name}: {worst:.3e} degrees from OpenSim's within 0.2 s");
    }
}

/// The same fall under the default integrator, the generalized-α method: one evaluation a tick
/// and second order, so its error against OpenSim (whose own is ~1e-8) is the method's `O(h²)`:
/// 1.1e-4° at 1 ms and 2.8e-5° at 0.5 ms (2026-12-24, `ρ∞ = ½`, ratio 3.96), where
/// [`Integrator::IMPLICIT_FAST`], first order, is 0.17° off. Without the change of gravity's
/// and the inertial forces over the last step taken again (those forces are not in the step's
/// linearization) it was 0.0144° and 0.0074° (`ρ∞ = 0`): first order. Held to 1e-3° (nine
/// times the measured) and to its order: at 0.5 ms the largest error must
/// fall to under a third (a quarter for a second-order method, a half for a first-order one).
#[test]
fn the_falling_forearm_under_the_default_is_second_order() {
    let worst = |dt: f64| {
        let comparison = compare_at(Variant::Skeleton, 0.2, Integrator::default(), dt);
        comparison.coordinates.iter().fold(0.0f64, |m, (_, _, worst)| m.max(*worst))
    };
    let (coarse, fine) = (worst(1e-3), worst(5e-4));
    println!("the default integrator: largest error {coarse:.3e}° at 1 ms, {fine:.3e}° at 0.5 ms (ratio {:.2})", coarse / fine);
    assert!(coarse < 1e-3, "{coarse:.3e} degrees from OpenSim's within 0.2 s at 1 ms");
    assert!(fine < coarse / 3.0, "halving the step took the error from {coarse:.3e} to {fine:.3e} degrees only");
}
