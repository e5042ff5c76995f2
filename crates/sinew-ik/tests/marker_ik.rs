//! Marker IK against OpenSim 4.6 (`tests/data/marker_ik/`, made by
//! `tools/reference/opensim_marker_ik.py`): MoBL-ARMS's own markers at 30 known poses, placed
//! by OpenSim, give the poses back; on a noisy trial, sinew's coordinates and marker errors
//! agree with OpenSim's `InverseKinematicsTool` given the same model, markers and weights (run
//! to the optimum; at OpenSim's default accuracy its assembler stops short, and the test says
//! by how much and shows it is OpenSim's stopping).

use sinew_ik::{MarkerIk, MarkerIkError, MarkerWeights};
use sinew_input::storage::{CoordinateMotion, Storage};
use sinew_input::TrcFile;
use sinew_model::{embedded, Model};
use std::path::PathBuf;

fn data(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/marker_ik").join(name)
}

/// A CSV of `time, <free coordinate>_deg...`: the free coordinates' names and rows (deg).
fn truth(name: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(data(name)).unwrap();
    let mut lines = text.lines();
    let names = lines.next().unwrap().split(',').skip(1).map(|n| n.trim_end_matches("_deg").to_string()).collect();
    let rows = lines.map(|l| l.split(',').skip(1).map(|v| v.parse().unwrap()).collect()).collect();
    (names, rows)
}

/// The trial's positions for each of the IK's markers, frame by frame.
fn measurements(ik: &MarkerIk, trial: &TrcFile) -> Vec<Vec<Option<[f64; 3]>>> {
    let columns: Vec<Option<usize>> = ik.markers().iter().map(|m| trial.marker(&m.name)).collect();
    assert!(columns.iter().all(Option::is_some), "every model marker is in the trial");
    trial.positions.iter().map(|frame| columns.iter().map(|c| c.and_then(|c| frame[c])).collect()).collect()
}

fn model() -> Model {
    embedded::default_model()
}

#[test]
fn known_poses_placed_by_opensim_come_back_within_a_tenth_of_a_degree() {
    let model = model();
    let mut ik = MarkerIk::new(&model, &[]).unwrap();
    let trial = TrcFile::read(data("known_poses.trc")).unwrap();
    let (names, poses) = truth("known_poses.csv");
    let free: Vec<&str> = ik.skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].name.as_str()).collect();
    assert_eq!(names, free);
    let frames = measurements(&ik, &trial);
    assert_eq!(frames.len(), 30);
    let mut worst = 0.0f64;
    for (pose, measured) in poses.iter().zip(&frames) {
        // Each pose on its own: a cold start (the seeded search), as a first frame is.
        ik.reset();
        let solution = ik.solve(measured).unwrap();
        for (q, expected) in solution.free.iter().zip(pose) {
            worst = worst.max((q.to_degrees() - expected).abs());
        }
        // OpenSim's TRC writer keeps ~16 significant digits of mm: the markers are matched
        // to well below a micrometre when the pose is found.
        assert!(solution.rms < 1e-6, "rms {} m at pose {pose:?}", solution.rms);
    }
    eprintln!("known poses: worst coordinate error {worst:.2e} deg");
    // The bound. Noise-free markers at an exact pose: what is left is the solver's
    // convergence, far inside it.
    assert!(worst < 0.1, "worst {worst} deg");
}

/// sinew's IK of the noisy trial with OpenSim's weights: per frame, the free coordinates (deg)
/// and the marker RMS (m).
fn solve_trial() -> (Vec<String>, Vec<Vec<f64>>, Vec<f64>, usize) {
    let model = model();
    let weights = MarkerWeights::read(data("ik_tasks.xml")).unwrap();
    assert_eq!(weights.weights.len(), 10);
    let mut ik = MarkerIk::new(&model, &weights.weights).unwrap();
    let trial = TrcFile::read(data("trial.trc")).unwrap();
    let names = ik.skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let (mut coordinates, mut rms, mut restarts) = (Vec::new(), Vec::new(), 0);
    for measured in measurements(&ik, &trial) {
        let solution = ik.solve(&measured).unwrap();
        restarts += usize::from(solution.restarted);
        coordinates.push(solution.free.iter().map(|q| q.to_degrees()).collect());
        rms.push(solution.rms);
    }
    (names, coordinates, rms, restarts)
}

/// OpenSim's IK of the trial at `accuracy`: its motion (read as OpenSim reads it: degrees, but
/// the coupled deviation and flexion in radians) and its per-frame `marker_error_RMS` (m).
fn opensim_run(model: &Model, accuracy: &str) -> (CoordinateMotion, Vec<f64>) {
    let storage = Storage::read(data(&format!("opensim_accuracy_{accuracy}_ik.mot"))).unwrap();
    assert!(storage.in_degrees);
    let motion = CoordinateMotion::from_storage(&storage, model, &[]).unwrap();
    let errors = Storage::read(data(&format!("opensim_accuracy_{accuracy}_ik_marker_errors.sto"))).unwrap();
    let column = errors.column("marker_error_RMS").unwrap();
    (motion, errors.values.iter().map(|row| row[column]).collect())
}

/// RMS over frames of `f(frame)`.
fn rms_over(frames: usize, f: impl Fn(usize) -> f64) -> f64 {
    ((0..frames).map(|k| f(k).powi(2)).sum::<f64>() / frames as f64).sqrt()
}

/// Per free coordinate, the RMS difference (deg) between sinew's and OpenSim's trial IK.
fn coordinate_differences(model: &Model, names: &[String], ours: &[Vec<f64>], opensim: &CoordinateMotion) -> Vec<f64> {
    let (_, truth) = truth("trial_truth.csv");
    names
        .iter()
        .enumerate()
        .map(|(j, name)| {
            let index = model.coordinate_index(name).unwrap();
            let theirs = |k: usize| opensim.value_at(index, opensim.times[k]).unwrap().to_degrees();
            let difference = rms_over(ours.len(), |k| ours[k][j] - theirs(k));
            eprintln!(
                "{name}: sinew - OpenSim {difference:.4} deg RMS; against the truth: sinew {:.3}, OpenSim {:.3} deg RMS",
                rms_over(ours.len(), |k| ours[k][j] - truth[k][j]),
                rms_over(ours.len(), |k| theirs(k) - truth[k][j])
            );
            difference
        })
        .collect()
}

/// The trial-wide marker RMS of sinew and of OpenSim, and their largest per-frame difference (m).
fn marker_rms_differences(ours: &[f64], theirs: &[f64]) -> (f64, f64, f64) {
    let overall = |v: &[f64]| rms_over(v.len(), |k| v[k]);
    let worst = ours.iter().zip(theirs).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    eprintln!(
        "marker RMS over the trial: sinew {:.4} mm, OpenSim {:.4} mm; largest per-frame difference {:.4} mm",
        overall(ours) * 1e3,
        overall(theirs) * 1e3,
        worst * 1e3
    );
    (overall(ours), overall(theirs), worst)
}

#[test]
fn a_noisy_trial_agrees_with_opensims_inverse_kinematics_tool() {
    let model = model();
    let (names, ours, our_rms, restarts) = solve_trial();
    // Only the first frame is a cold start; the rest are warm-started.
    assert_eq!(restarts, 1);
    // OpenSim run to the optimum (accuracy 1e-8): the same objective's minimiser.
    let (opensim, opensim_rms) = opensim_run(&model, "1e-8");
    assert_eq!(opensim.times.len(), ours.len());
    for (name, difference) in names.iter().zip(coordinate_differences(&model, &names, &ours, &opensim)) {
        // The bound (1 degree RMS).
        assert!(difference < 1.0, "{name}: {difference} deg RMS from OpenSim");
    }
    let (ours_overall, opensim_overall, worst_frame) = marker_rms_differences(&our_rms, &opensim_rms);
    // The bound (0.5 mm), on the trial's RMS and on every frame's.
    assert!((ours_overall - opensim_overall).abs() < 0.5e-3);
    assert!(worst_frame < 0.5e-3, "{worst_frame} m");
}

/// At OpenSim's default accuracy (1e-5) its assembler stops short of the optimum: the forearm's
/// and the wrist's coordinates, held only by the forearm's markers and one on the hand, end
/// 1.35 (pro_sup), 2.16 (deviation) and 1.49 (flexion) deg RMS from sinew's, over the issue's
/// 1-degree bound (the shoulder and elbow within 0.13 deg). That is OpenSim's stopping, not a different answer: at every
/// frame sinew's weighted cost is below OpenSim's (both evaluated by sinew's forward kinematics,
/// which equals OpenSim's to 1e-15 m), and at accuracy 1e-8 the two agree (the test above).
#[test]
fn at_its_default_accuracy_opensim_stops_above_the_optimum() {
    let model = model();
    let (names, ours, our_rms, _) = solve_trial();
    let (opensim, opensim_rms) = opensim_run(&model, "1e-5");
    let differences = coordinate_differences(&model, &names, &ours, &opensim);
    let pro_sup = names.iter().position(|n| n == "pro_sup").unwrap();
    assert!(differences[pro_sup] > 1.0, "the disagreement this test explains is gone: {}", differences[pro_sup]);
    // The trial's marker RMS still agrees within the 0.5 mm (3.060 against 3.081 mm);
    // single frames differ by up to 0.66 mm, OpenSim's being the larger where it stopped early.
    let (ours_overall, opensim_overall, _) = marker_rms_differences(&our_rms, &opensim_rms);
    assert!((ours_overall - opensim_overall).abs() < 0.5e-3);
    // The weighted cost Σ w_i |x_i(q) − m_i|² at both solutions.
    let weights = MarkerWeights::read(data("ik_tasks.xml")).unwrap();
    let mut ik = MarkerIk::new(&model, &weights.weights).unwrap();
    let trial = TrcFile::read(data("trial.trc")).unwrap();
    let frames = measurements(&ik, &trial);
    let free: Vec<usize> = ik.skeleton().free_coordinates().to_vec();
    let mut cost_of = |q: &[f64], measured: &[Option<[f64; 3]>]| -> f64 {
        let weight: Vec<f64> = ik.markers().iter().map(|m| m.weight).collect();
        ik.marker_positions(q).iter().zip(measured).zip(weight).map(|((x, m), w)| w * (x - nalgebra::Vector3::from(m.unwrap())).norm_squared()).sum()
    };
    let (mut ours_total, mut theirs_total) = (0.0, 0.0);
    for (k, measured) in frames.iter().enumerate() {
        let q_ours: Vec<f64> = ours[k].iter().map(|d| d.to_radians()).collect();
        let q_theirs: Vec<f64> = free.iter().map(|&i| opensim.value_at(i, opensim.times[k]).unwrap()).collect();
        let (c_ours, c_theirs) = (cost_of(&q_ours, measured), cost_of(&q_theirs, measured));
        // sinew's coordinates went through degrees and back (exact to ~1e-16 relative).
        assert!(c_ours <= c_theirs * (1.0 + 1e-9), "frame {k}: sinew {c_ours} above OpenSim {c_theirs}");
        ours_total += c_ours;
        theirs_total += c_theirs;
    }
    eprintln!("weighted cost over the trial: sinew {:.1} mm², OpenSim at accuracy 1e-5 {:.1} mm²", ours_total * 1e6, theirs_total * 1e6);
}

#[test]
fn gaps_drop_the_marker_for_those_frames_never_the_frame() {
    let model = model();
    let mut ik = MarkerIk::new(&model, &[]).unwrap();
    let trial = TrcFile::read(data("trial.trc")).unwrap();
    let frames = measurements(&ik, &trial);
    let handle = ik.markers().iter().position(|m| m.name == "Handle").unwrap();
    let ulna = ik.markers().iter().position(|m| m.name == "R.Ulna").unwrap();
    let mut total_missing = 0;
    for (k, frame) in frames.iter().enumerate().take(40) {
        let mut measured = frame.clone();
        if (10..20).contains(&k) {
            measured[handle] = None;
            measured[ulna] = Some([f64::NAN, 0.0, 0.0]);
        }
        let solution = ik.solve(&measured).unwrap();
        total_missing += solution.missing;
        let gap = (10..20).contains(&k);
        assert_eq!(solution.used, if gap { 8 } else { 10 });
        assert_eq!(solution.errors[handle].is_none(), gap);
        assert_eq!(solution.errors[ulna].is_none(), gap);
    }
    assert_eq!(total_missing, 20);
    // Fewer than three markers on moving bodies: an error for that frame, saying how many.
    let mut sparse = frames[0].clone();
    for (i, m) in ik.markers().iter().enumerate() {
        if !["C7", "R.Bicep", "Handle"].contains(&m.name.as_str()) {
            sparse[i] = None;
        }
    }
    assert_eq!(ik.solve(&sparse), Err(MarkerIkError::TooFewMarkers { found: 2, needed: 3 }));
    assert_eq!(ik.solve(&sparse[..3]), Err(MarkerIkError::WrongCount { given: 3, expected: 10 }));
}

#[test]
fn bad_weights_are_refused() {
    let model = model();
    let unknown = MarkerIk::new(&model, &[("R.Knee".into(), 1.0)]).err();
    assert_eq!(unknown, Some(MarkerIkError::UnknownMarker("R.Knee".into())));
    let negative = MarkerIk::new(&model, &[("Handle".into(), -2.0)]).err();
    assert!(matches!(negative, Some(MarkerIkError::BadWeight { .. })), "{negative:?}");
    let all_zero: Vec<(String, f64)> = model.markers.iter().map(|m| (m.name.clone(), 0.0)).collect();
    assert_eq!(MarkerIk::new(&model, &all_zero).err(), Some(MarkerIkError::NoMarkers));
}
