//! The fitted paths the engine runs on (`sinew_path::fit`, the embedded MoBL-ARMS fit) against
//! OpenSim 4.6's sweeps, against their own derivatives, and for continuity.
//!
//! OpenSim's wrapping is not a smooth function of the pose for many MoBL-ARMS muscles: over the
//! shoulder's range its lengths jump by 0.1 to 5 mm at many poses, and by centimetres to metres
//! where a wrap switches branch (SUP by 41 mm at pro_sup 4°; EDCM is 85 mm longer at the default
//! pose than on the branch that covers the rest of its box), so no smooth path can follow them
//! everywhere. The test therefore holds every fit to what its own report (recorded when it was
//! made, from validation samples the reference rows are independent of) says of it: a fit whose
//! validation errors are all within the tolerances (0.1 mm, 1 mm) must meet them at
//! every OpenSim row; any other must be within its recorded largest validation error. Rows where
//! OpenSim is on another branch than the one the fit follows (more than 5 mm away, the fit's
//! own branch test) are listed and excepted, as the moment-arm file's `fd_kink` rows are. The
//! table printed is the README's.

mod common;

use sinew::model::{embedded, Model};
use sinew::path::fit::{embedded_fit, FittedPaths, PathFit, MOBL_ARMS_FIT_JSON};
use sinew::path::sampling::coordinate_sweeps;
use sinew::path::PathSet;
use std::collections::BTreeMap;

const LENGTH_TOLERANCE_M: f64 = 1e-4;
/// Further than this from the fit, OpenSim's path is on another branch (the fit's own test).
const OFF_BRANCH_M: f64 = 5e-3;
const MOMENT_ARM_TOLERANCE_M: f64 = 1e-3;
/// Allowance over a fit's recorded validation maximum at the reference rows: the exact
/// evaluator's own difference from OpenSim (at most 1.2e-6 mm, `tests/moment_arms.rs`) and
/// the validation samples being a sample of the box, not its supremum (10 µm, 0.1 mm).
const LENGTH_ALLOWANCE_M: f64 = 1e-5;
const MOMENT_ARM_ALLOWANCE_M: f64 = 1e-4;

fn free_values(model: &Model, paths: &PathSet, sweeps: &serde_json::Value, sweep: &str, angle_deg: f64) -> Vec<f64> {
    let spec = sweeps.as_array().unwrap().iter().find(|s| s["sweep"] == sweep).unwrap();
    let overrides = spec["other_overrides_deg"].as_object().unwrap();
    paths
        .skeleton()
        .free_coordinates()
        .iter()
        .map(|&i| {
            let name = &model.coordinates[i].name;
            if name == spec["coordinate"].as_str().unwrap() {
                angle_deg.to_radians()
            } else if let Some(v) = overrides.get(name) {
                v.as_f64().unwrap().to_radians()
            } else {
                model.coordinates[i].default_value
            }
        })
        .collect()
}

#[test]
fn the_embedded_fit_belongs_to_the_embedded_model_only() {
    let model = embedded::default_model();
    assert!(embedded_fit(&model).is_some(), "the embedded fit's fingerprint must match the embedded model: refit with `sinew fit-paths`");
    let fit = PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap();
    assert!(fit.check_model(&model).is_ok());
    let mut changed = model.clone();
    changed.muscles[0].max_isometric_force += 1.0;
    assert!(embedded_fit(&changed).is_none(), "a changed model must not use the fit");
    assert!(fit.check_model(&changed).is_err());
    // Round trip, and a corrupted file named in the error.
    assert_eq!(PathFit::from_json(&fit.to_json(), "again").unwrap(), fit);
    let broken = MOBL_ARMS_FIT_JSON.replacen("\"degree\"", "\"degre\"", 1);
    let error = PathFit::from_json(&broken, "broken.json").unwrap_err().to_string();
    assert!(error.contains("broken.json"), "{error}");
}

#[test]
fn fitted_paths_match_opensim_as_their_fit_report_says() {
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let fit = PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap();
    let fast = FittedPaths::new(&fit).unwrap();
    let mut state = fast.new_state();
    let sweeps = common::reference_json("mobl_arms_summary.json")["sweeps"].clone();
    let free_names: Vec<String> = paths.skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let n = free_names.len();
    let smooth = |m: usize| fit.muscles[m].report.length_max <= LENGTH_TOLERANCE_M && fit.muscles[m].report.moment_arm_max <= MOMENT_ARM_TOLERANCE_M;
    let mut reader = csv::Reader::from_path(common::reference_file("mobl_arms_moment_arms.csv")).unwrap();
    let (mut failures, mut off_branch, mut rows) = (Vec::new(), Vec::new(), 0);
    let mut by_sweep: BTreeMap<String, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let mut by_class: BTreeMap<&str, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    for record in reader.records() {
        let record = record.unwrap();
        let (sweep, coordinate, angle, muscle) = (&record[0], &record[1], record[2].parse::<f64>().unwrap(), &record[3]);
        let (length_ref, arm_ref, kink) = (record[4].parse::<f64>().unwrap(), record[6].parse::<f64>().unwrap(), &record[7] == "1");
        let m = paths.names().iter().position(|x| x == muscle).unwrap();
        let j = free_names.iter().position(|x| x == coordinate).unwrap();
        fast.evaluate(&free_values(&model, &paths, &sweeps, sweep, angle), &mut state);
        let (length_error, arm_error) = ((state.lengths[m] - length_ref).abs(), (state.moment_arms[m * n + j] - arm_ref).abs());
        let report = &fit.muscles[m].report;
        let (length_limit, arm_limit) = if smooth(m) {
            (LENGTH_TOLERANCE_M, MOMENT_ARM_TOLERANCE_M)
        } else {
            (report.length_max + LENGTH_ALLOWANCE_M, report.moment_arm_max + MOMENT_ARM_ALLOWANCE_M)
        };
        let at = format!("{muscle} at {sweep} {angle:.1} deg");
        if length_error > OFF_BRANCH_M {
            off_branch.push(format!("{at} ({:+.1} mm)", (length_ref - state.lengths[m]) * 1e3));
            continue;
        }
        if length_error > length_limit {
            failures.push(format!("{at}: length error {:.4} mm > {:.4} mm", length_error * 1e3, length_limit * 1e3));
        }
        if !kink && arm_error > arm_limit {
            failures.push(format!("{at}: moment-arm error {:.4} mm > {:.4} mm", arm_error * 1e3, arm_limit * 1e3));
        }
        let class = if smooth(m) { "muscles fitted within 0.1 mm / 1 mm everywhere" } else { "the other muscles" };
        for entry in [by_sweep.entry(sweep.to_string()).or_default(), by_class.entry(class).or_default()] {
            entry.0.push(length_error);
            if !kink {
                entry.1.push(arm_error);
            }
        }
        rows += 1;
    }
    rows += off_branch.len();
    assert_eq!(rows, 1400);
    let rms = |v: &[f64]| (v.iter().map(|x| x * x).sum::<f64>() / v.len().max(1) as f64).sqrt() * 1e3;
    let max = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(*x)) * 1e3;
    println!("| fitted paths against OpenSim | rows | length RMS (mm) | length max (mm) | moment arm RMS (mm) | moment arm max (mm) |");
    println!("|---|---|---|---|---|---|");
    for (name, (lengths, arms)) in by_sweep.iter().map(|(k, v)| (k.as_str(), v)).chain(by_class.iter().map(|(k, v)| (*k, v))) {
        println!("| {name} | {} | {:.3} | {:.3} | {:.3} | {:.3} |", lengths.len(), rms(lengths), max(lengths), rms(arms), max(arms));
    }
    let others: Vec<&str> = (0..fit.muscles.len()).filter(|&m| !smooth(m)).map(|m| fit.muscles[m].name.as_str()).collect();
    println!("{} muscles held to their fit reports: {}", others.len(), others.join(", "));
    println!("{} rows where OpenSim is on another branch than the fit follows: {}", off_branch.len(), off_branch.join("; "));
    // The only muscles whose OpenSim path leaves the followed branch on these sweeps.
    assert!(off_branch.iter().all(|r| r.starts_with("SUP ") || r.starts_with("EDCM ")), "{off_branch:?}");
    assert!(failures.is_empty(), "{} of {rows} rows out of tolerance:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn fitted_moment_arms_are_the_fitted_lengths_derivatives() {
    // r = −∂L/∂q of the polynomial itself: central differences (h = 1e-6 rad, error ~h² L''' ≈
    // 1e-12 m, rounding ~1e-16/1e-6 = 1e-10 m) agree to 1e-8 m, inside the box and beyond it.
    let fast = FittedPaths::new(&PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap()).unwrap();
    let (mut state, mut up, mut down) = (fast.new_state(), fast.new_state(), fast.new_state());
    let n = 7;
    for q in [[1.2, 0.9, 0.4, 1.2, 0.5, 0.1, -0.3], [0.3, 1.4, -0.6, 2.0, -1.0, -0.1, 0.6], [-1.7, -0.05, 2.2, 2.4, 1.6, 0.5, -1.3]] {
        fast.evaluate(&q, &mut state);
        for j in 0..n {
            let h = 1e-6;
            let (mut a, mut b) = (q, q);
            a[j] += h;
            b[j] -= h;
            fast.evaluate(&a, &mut up);
            fast.evaluate(&b, &mut down);
            for m in 0..fast.muscle_count() {
                let numeric = -(up.lengths[m] - down.lengths[m]) / (2.0 * h);
                let analytic = state.moment_arms[m * n + j];
                assert!((numeric - analytic).abs() < 1e-8, "muscle {m} coordinate {j} at {q:?}: {analytic} vs {numeric}");
            }
        }
    }
}

#[test]
fn fitted_paths_are_continuous_where_opensim_jumps() {
    // The continuity sweep: every free coordinate across its range in 0.1° steps, the
    // others at their defaults. OpenSim's wrapping (the exact evaluator) jumps by more than
    // 0.5 mm at 55 steps, each listed and checked in `tests/path_continuity.rs`; the fitted
    // paths may not jump anywhere (their largest step is the slope times 0.1°: under 0.5 mm for
    // moment arms under 0.29 m).
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let fast = FittedPaths::new(&PathFit::from_json(MOBL_ARMS_FIT_JSON, "embedded").unwrap()).unwrap();
    let free = paths.skeleton().free_coordinates().to_vec();
    let ranges: Vec<[f64; 2]> = free.iter().map(|&c| model.coordinates[c].range).collect();
    let defaults: Vec<f64> = free.iter().map(|&c| model.coordinates[c].default_value).collect();
    let (mut state, mut previous) = (fast.new_state(), fast.new_state());
    let mut fitted_jumps = Vec::new();
    coordinate_sweeps(&ranges, &defaults, 0.1, |j, k, q| {
        fast.evaluate(q, &mut state);
        for m in 0..paths.names().len() {
            if k > 0 && (state.lengths[m] - previous.lengths[m]).abs() > 5e-4 {
                fitted_jumps.push(format!("{} at {} {:.1} deg", paths.names()[m], model.coordinates[free[j]].name, q[j].to_degrees()));
            }
        }
        std::mem::swap(&mut state, &mut previous);
    });
    assert!(fitted_jumps.is_empty(), "fitted paths jump by over 0.5 mm at: {}", fitted_jumps.join("; "));
}
