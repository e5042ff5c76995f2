//! Muscle lengths and moment arms against OpenSim 4.6 on MoBL-ARMS: every muscle at every
//! sweep point of `tests/data/reference/mobl_arms_moment_arms.csv` (one coordinate swept, the
//! others at the model defaults) and of `mobl_arms_moment_arm_matrix.csv` (all 7 free
//! coordinates at each sweep point).
//!
//! Tolerances are the issue's: length within 0.1 mm of OpenSim's `length_m`; moment arm within
//! 1 mm of `moment_arm_fd_m`, OpenSim's own −dL/dq by central differences (h = 1e-5 rad), which
//! is the true moment arm (OpenSim's `computeMomentArm` leaves out moving points). Rows where
//! that difference straddles a path discontinuity (`fd_kink = 1`) are excepted and listed.

mod common;

use sinew::model::{embedded, Model};
use sinew::path::PathSet;
use std::collections::BTreeMap;

const LENGTH_TOLERANCE_M: f64 = 1e-4;
const MOMENT_ARM_TOLERANCE_M: f64 = 1e-3;

struct Sweep {
    coordinate: String,
    overrides_deg: Vec<(String, f64)>,
}

fn sweeps() -> BTreeMap<String, Sweep> {
    let summary = common::reference_json("mobl_arms_summary.json");
    summary["sweeps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| {
            let overrides = s["other_overrides_deg"].as_object().unwrap();
            (
                s["sweep"].as_str().unwrap().to_string(),
                Sweep {
                    coordinate: s["coordinate"].as_str().unwrap().to_string(),
                    overrides_deg: overrides.iter().map(|(k, v)| (k.clone(), v.as_f64().unwrap())).collect(),
                },
            )
        })
        .collect()
}

/// Free-coordinate values for a sweep point: defaults, the sweep's overrides, the swept value.
fn free_values(model: &Model, paths: &PathSet, sweep: &Sweep, angle_deg: f64) -> Vec<f64> {
    let skeleton = paths.skeleton();
    skeleton
        .free_coordinates()
        .iter()
        .map(|&i| {
            let name = &model.coordinates[i].name;
            if *name == sweep.coordinate {
                angle_deg.to_radians()
            } else if let Some((_, v)) = sweep.overrides_deg.iter().find(|(k, _)| k == name) {
                v.to_radians()
            } else {
                model.coordinates[i].default_value
            }
        })
        .collect()
}

/// The default model's paths, the reference sweeps, and evaluation buffers.
struct Fixture {
    model: Model,
    paths: PathSet,
    free_names: Vec<String>,
    sweeps: BTreeMap<String, Sweep>,
    state: sinew::model::KinematicState,
    results: Vec<sinew::path::PathResult>,
}

impl Fixture {
    fn new() -> Fixture {
        let model = embedded::default_model();
        let paths = PathSet::new(&model).unwrap();
        let free_names = paths.skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
        let state = paths.skeleton().new_state();
        let results = paths.new_results();
        Fixture { sweeps: sweeps(), model, paths, free_names, state, results }
    }

    /// Free-coordinate values at a sweep point.
    fn free(&self, sweep: &str, angle_deg: f64) -> Vec<f64> {
        free_values(&self.model, &self.paths, &self.sweeps[sweep], angle_deg)
    }

    /// Index of a free coordinate.
    fn coordinate(&self, name: &str) -> usize {
        self.free_names.iter().position(|n| n == name).unwrap()
    }

    /// The path of `muscle` at free-coordinate values `free`.
    fn evaluate(&mut self, free: &[f64], muscle: &str) -> &sinew::path::PathResult {
        let m = self.paths.names().iter().position(|n| n == muscle).unwrap();
        self.paths.skeleton().update(free, &mut self.state);
        self.paths.evaluate(&self.state, m, &mut self.results[m]);
        &self.results[m]
    }
}

#[test]
fn lengths_and_moment_arms_match_opensim_over_the_sweeps() {
    let mut fixture = Fixture::new();
    let mut reader = csv::Reader::from_path(common::reference_file("mobl_arms_moment_arms.csv")).unwrap();
    let mut failures = Vec::new();
    let mut kinks = Vec::new();
    let mut worst_length: BTreeMap<String, (f64, String)> = BTreeMap::new();
    let mut errors: BTreeMap<String, (Vec<f64>, Vec<f64>)> = BTreeMap::new();
    let mut worst_arm: BTreeMap<String, (f64, String)> = BTreeMap::new();
    let mut rows = 0;
    for record in reader.records() {
        let record = record.unwrap();
        let (sweep_name, coordinate, angle, muscle) = (&record[0], &record[1], record[2].parse::<f64>().unwrap(), &record[3]);
        let (length_ref, arm_ref, kink) = (record[4].parse::<f64>().unwrap(), record[6].parse::<f64>().unwrap(), &record[7] == "1");
        let free = fixture.free(sweep_name, angle);
        let j = fixture.coordinate(coordinate);
        let result = fixture.evaluate(&free, muscle);
        let (length, arm) = (result.length, result.moment_arms[j]);
        let length_error = (length - length_ref).abs();
        let arm_error = (arm - arm_ref).abs();
        let at = format!("{muscle} at {sweep_name} {angle:.1} deg");
        let entry = errors.entry(sweep_name.to_string()).or_insert((Vec::new(), Vec::new()));
        entry.0.push(length_error);
        if !kink {
            entry.1.push(arm_error);
        }
        let entry = worst_length.entry(sweep_name.to_string()).or_insert((0.0, String::new()));
        if length_error > entry.0 {
            *entry = (length_error, at.clone());
        }
        if length_error > LENGTH_TOLERANCE_M {
            failures.push(format!("{at}: length {length:.6} vs {length_ref:.6} m"));
        }
        if kink {
            kinks.push(at.clone());
        } else {
            let entry = worst_arm.entry(sweep_name.to_string()).or_insert((0.0, String::new()));
            if arm_error > entry.0 {
                *entry = (arm_error, at.clone());
            }
            if arm_error > MOMENT_ARM_TOLERANCE_M {
                failures.push(format!("{at}: moment arm {arm:.6} vs {arm_ref:.6} m"));
            }
        }
        rows += 1;
    }
    assert_eq!(rows, 1400);
    println!("| coordinate (sweep) | rows | length RMS (mm) | length max (mm) | moment arm RMS (mm) | moment arm max (mm) |");
    println!("|---|---|---|---|---|---|");
    for (sweep, e) in &errors {
        let rms = |v: &Vec<f64>| (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt() * 1e3;
        let max = |v: &Vec<f64>| v.iter().fold(0.0f64, |a, x| a.max(*x)) * 1e3;
        println!("| {sweep} | {} | {:.2e} | {:.2e} | {:.2e} | {:.2e} |", e.0.len(), rms(&e.0), max(&e.0), rms(&e.1), max(&e.1));
    }
    for (sweep, (error, at)) in &worst_length {
        println!("{sweep:>20}: worst length error {:.4} mm ({at})", error * 1e3);
    }
    for (sweep, (error, at)) in &worst_arm {
        println!("{sweep:>20}: worst moment-arm error {:.4} mm ({at})", error * 1e3);
    }
    println!("excepted (fd_kink = 1): {}", kinks.join("; "));
    assert!(failures.is_empty(), "{} of {rows} rows out of tolerance:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn moment_arm_matrix_matches_opensim_for_every_free_coordinate() {
    // The matrix file has every muscle against all 7 free coordinates at every sweep point.
    // It has no kink column: a row whose −dL/dq OpenSim took across a path discontinuity is
    // recognised the same way the sweep file marks its kinks, by the length jumping within
    // ±h (h = 1e-5 rad): sinew's own one-sided differences then disagree by more than 1 mm.
    let mut fixture = Fixture::new();
    let mut reader = csv::Reader::from_path(common::reference_file("mobl_arms_moment_arm_matrix.csv")).unwrap();
    let (mut failures, mut kinks, mut rows) = (Vec::new(), Vec::new(), 0);
    let mut worst: BTreeMap<String, (f64, String)> = BTreeMap::new();
    for record in reader.records() {
        let record = record.unwrap();
        let (sweep_name, angle, muscle, coordinate) = (&record[0], record[1].parse::<f64>().unwrap(), &record[2], &record[3]);
        let arm_ref: f64 = record[5].parse().unwrap();
        let free = fixture.free(sweep_name, angle);
        let j = fixture.coordinate(coordinate);
        let arm = fixture.evaluate(&free, muscle).moment_arms[j];
        let error = (arm - arm_ref).abs();
        let at = format!("{muscle} d/d{coordinate} at {sweep_name} {angle:.1} deg");
        rows += 1;
        if error <= MOMENT_ARM_TOLERANCE_M {
            let entry = worst.entry(coordinate.to_string()).or_insert((0.0, String::new()));
            if error > entry.0 {
                *entry = (error, at);
            }
            continue;
        }
        // One-sided differences of sinew's length, the way the kink flag is defined.
        let h = 1e-5;
        let mut length_at = |offset: f64| {
            let mut q = free.clone();
            q[j] += offset;
            fixture.evaluate(&q, muscle).length
        };
        let (minus, centre, plus) = (length_at(-h), length_at(0.0), length_at(h));
        let (left, right) = (-(centre - minus) / h, -(plus - centre) / h);
        if (left - right).abs() > MOMENT_ARM_TOLERANCE_M {
            kinks.push(format!("{at} (one-sided {left:.4} / {right:.4} m)"));
        } else {
            failures.push(format!("{at}: {arm:.6} vs {arm_ref:.6} m"));
        }
    }
    assert_eq!(rows, 9800);
    for (coordinate, (error, at)) in &worst {
        println!("{coordinate:>14}: worst moment-arm error {:.4} mm ({at})", error * 1e3);
    }
    println!("{} rows straddle a path discontinuity: {}", kinks.len(), kinks.join("; "));
    assert!(failures.is_empty(), "{} of {rows} rows out of tolerance:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn point_forces_do_the_work_of_the_moment_arms_where_the_path_allows() {
    // Virtual work: the point forces of a tension T, applied to their bodies, give generalized
    // forces Σ Jᵀf, which must equal r·T when the path's length depends on q only through
    // points fixed on bodies: straight paths, and sphere wraps (great circles, stationary in
    // their tangent points). Checked at a few poses for every muscle with only fixed or
    // conditional points and no wrap or only sphere wraps; 1e-9 N m per newton of tension.
    let model = embedded::default_model();
    let paths = PathSet::new(&model).unwrap();
    let skeleton = paths.skeleton();
    let mut state = skeleton.new_state();
    let mut results = paths.new_results();
    let simple: Vec<usize> = (0..model.muscles.len())
        .filter(|&m| {
            let path = &model.muscles[m].path;
            !path.points.iter().any(|p| matches!(p.kind, sinew::model::PathPointKind::Moving { .. }))
                && path
                    .wraps
                    .iter()
                    .all(|w| matches!(model.wrap_surfaces.iter().find(|s| s.name == w.surface).unwrap().shape, sinew::model::WrapShape::Sphere { .. }))
        })
        .collect();
    assert!(!simple.is_empty());
    for free in [[1.2, 0.9, 0.4, 1.2, 0.5, 0.1, -0.3], [0.3, 1.4, -0.6, 2.0, -1.0, -0.1, 0.6]] {
        skeleton.update(&free, &mut state);
        for &m in &simple {
            paths.evaluate(&state, m, &mut results[m]);
            let tension = 100.0;
            let mut tau = vec![0.0; free.len()];
            for f in results[m].point_forces(tension) {
                if let Some(b) = f.body {
                    for (j, t) in tau.iter_mut().enumerate() {
                        *t += state.twist(b, j).point_rate(&f.point, &state.poses[b].translation.vector).dot(&f.force);
                    }
                }
            }
            for (j, (a, b)) in tau.iter().zip(results[m].generalized_forces(tension)).enumerate() {
                assert!((a - b).abs() < 1e-9 * tension, "{} coordinate {j}: Σ Jᵀf {a} vs r·T {b}", paths.names()[m]);
            }
        }
    }
    println!("{} muscles checked", simple.len());
}
