//! `sinew ik` as a user runs it: the committed noisy MoBL-ARMS trial with OpenSim's weights
//! gives OpenSim 4.6's IK (`sinew-ik`'s `tests/data/marker_ik/`, run to the optimum) in
//! OpenSim's own `.mot` layout, the marker errors beside it and a last-line JSON summary; bad
//! input exits 1 naming the file and the place.

use sinew_input::storage::{CoordinateMotion, Storage};
use sinew_model::embedded;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn sinew(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sinew")).args(args).output().expect("the sinew binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sinew-cli-ik-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../sinew-ik/tests/data/marker_ik").join(name)
}

fn text(path: &Path) -> &str {
    path.to_str().unwrap()
}

#[test]
fn ik_of_a_trial_equals_opensims_in_its_own_layout() {
    let dir = scratch("trial");
    let out = dir.join("trial_ik.mot");
    let run = sinew(&["ik", text(&data("trial.trc")), "--weights", text(&data("ik_tasks.xml")), "-o", text(&out), "--quiet"]);
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    let summary: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(summary["frames"], 151);
    assert_eq!(summary["missing_markers"], 0);
    assert_eq!(summary["restarts"], 1);
    assert!(summary["ms_per_frame"].as_f64().unwrap() > 0.0);
    // OpenSim's trial marker RMS at the optimum is 3.0601 mm (its marker_error_RMS column);
    // the bound is 0.5 mm.
    let errors = Storage::read(data("opensim_accuracy_1e-8_ik_marker_errors.sto")).unwrap();
    let column = errors.column("marker_error_RMS").unwrap();
    let opensim_rms = (errors.values.iter().map(|r| r[column].powi(2)).sum::<f64>() / errors.values.len() as f64).sqrt() * 1e3;
    let ours_rms = summary["marker_rms_mm"].as_f64().unwrap();
    assert!((ours_rms - opensim_rms).abs() < 0.5, "{ours_rms} mm against OpenSim's {opensim_rms} mm");
    assert!(summary["worst_marker"]["marker"].is_string() && summary["worst_marker"]["error_mm"].as_f64().unwrap() > 0.0);

    let ours = Storage::read(&out).unwrap();
    let theirs = Storage::read(data("opensim_accuracy_1e-8_ik.mot")).unwrap();
    // The same columns in the same order, in the same units (inDegrees=yes, the coupled
    // deviation and flexion in radians as OpenSim writes them).
    assert_eq!(ours.labels, theirs.labels);
    assert_eq!(ours.times.len(), theirs.times.len());
    let model = embedded::default_model();
    let (ours, theirs) = (CoordinateMotion::from_storage(&ours, &model, &[]).unwrap(), CoordinateMotion::from_storage(&theirs, &model, &[]).unwrap());
    for (i, coordinate) in model.coordinates.iter().enumerate() {
        let rms =
            (ours.times.iter().map(|&t| (ours.value_at(i, t).unwrap() - theirs.value_at(i, t).unwrap()).powi(2)).sum::<f64>() / ours.times.len() as f64).sqrt();
        // The bound (1 degree RMS); measured at most 0.004 degrees.
        assert!(rms.to_degrees() < 1.0, "{}: {} deg RMS", coordinate.name, rms.to_degrees());
    }
    let marker_errors = Storage::read(dir.join("trial_ik_marker_errors.sto")).unwrap();
    assert_eq!(&marker_errors.labels[..3], ["total_squared_error", "marker_error_RMS", "marker_error_max"]);
    assert_eq!(marker_errors.labels.len(), 3 + 10);
    // OpenSim's marker_error_RMS frame by frame (its solution 0.0016 mm from sinew's at most).
    for (ours, theirs) in marker_errors.values.iter().zip(&errors.values) {
        assert!((ours[1] - theirs[column]).abs() < 2e-6, "marker_error_RMS {} against OpenSim's {}", ours[1], theirs[column]);
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn bad_input_exits_with_the_file_and_the_place() {
    let dir = scratch("bad");
    let out = dir.join("out.mot");
    let trial = std::fs::read_to_string(data("trial.trc")).unwrap();
    // A trial cut inside a row.
    let cut = dir.join("cut.trc");
    let end = trial.char_indices().filter(|(_, c)| *c == '\n').nth(9).unwrap().0 + 30;
    std::fs::write(&cut, &trial[..end]).unwrap();
    // A trial whose markers are none of the model's.
    let others = dir.join("others.trc");
    let renamed = trial
        .lines()
        .enumerate()
        .map(|(i, l)| if i == 3 { l.replace("R.", "L.").replace("C7", "T10").replace("Handle", "Cup") } else { l.to_string() })
        .collect::<Vec<_>>()
        .join("\n");
    std::fs::write(&others, renamed).unwrap();
    // Weights for a marker the model lacks, and a weight that is not a number.
    let unknown = dir.join("unknown.txt");
    std::fs::write(&unknown, "Handle 10\nR.Knee 2\n").unwrap();
    let not_a_number = dir.join("nan.txt");
    std::fs::write(&not_a_number, "Handle 10\nC7 heavy\n").unwrap();
    let weights = text(&data("ik_tasks.xml")).to_string();
    let (good, missing) = (data("trial.trc"), dir.join("missing.trc"));
    let cases: [(Vec<&str>, String); 5] = [
        (vec![text(&cut), "--weights", &weights], format!("{}:11:", cut.display())),
        (vec![text(&others)], format!("{}: none of its markers", others.display())),
        (vec![text(&good), "--weights", text(&unknown)], format!("{}: the weights name marker \"R.Knee\"", unknown.display())),
        (vec![text(&good), "--weights", text(&not_a_number)], format!("{}:2: \"heavy\" is not a number", not_a_number.display())),
        (vec![text(&missing)], format!("{}:", missing.display())),
    ];
    for (args, expected) in cases {
        let mut full = vec!["ik"];
        full.extend(args);
        full.extend(["-o", text(&out), "--quiet"]);
        let run = sinew(&full);
        let stderr = String::from_utf8_lossy(&run.stderr);
        assert_eq!(run.status.code(), Some(1), "{full:?}: {stderr}");
        assert!(stderr.contains(&expected), "{full:?}: expected `{expected}` in: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
    assert!(!out.exists(), "no output after an error");
    // An output that would overwrite the input is refused.
    let run = sinew(&["ik", text(&cut), "-o", text(&cut)]);
    assert!(String::from_utf8_lossy(&run.stderr).contains("would overwrite the input"));
    std::fs::remove_dir_all(&dir).ok();
}

/// The same trial as a C3D file (`trial.c3d`, ezc3d's writer from `trial.trc`: reals, so the
/// positions are the .trc's rounded to f32, within 3e-5 mm at these sizes) gives the same IK:
/// every coordinate within 1e-3 degrees of the .trc's at every frame and the same marker RMS to
/// 1e-3 mm. A truncated C3D is named with the frame where it ends.
#[test]
fn ik_of_the_trial_as_c3d_equals_the_trc() {
    let dir = scratch("c3d");
    let weights = text(&data("ik_tasks.xml")).to_string();
    let mut summaries = Vec::new();
    for trial in ["trial.trc", "trial.c3d"] {
        let out = dir.join(format!("{trial}.mot"));
        let run = sinew(&["ik", text(&data(trial)), "--weights", &weights, "-o", text(&out), "--quiet"]);
        assert!(run.status.success(), "{trial}: {}", String::from_utf8_lossy(&run.stderr));
        let stdout = String::from_utf8_lossy(&run.stdout).to_string();
        summaries.push((serde_json::from_str::<serde_json::Value>(stdout.lines().last().unwrap()).unwrap(), Storage::read(&out).unwrap()));
    }
    let ((trc, trc_mot), (c3d, c3d_mot)) = (&summaries[0], &summaries[1]);
    assert_eq!(c3d["frames"], 151);
    assert_eq!(c3d["missing_markers"], 0);
    assert!((c3d["marker_rms_mm"].as_f64().unwrap() - trc["marker_rms_mm"].as_f64().unwrap()).abs() < 1e-3, "{c3d} vs {trc}");
    assert_eq!(c3d_mot.labels, trc_mot.labels);
    assert_eq!(c3d_mot.times, trc_mot.times);
    for (a, b) in c3d_mot.values.iter().zip(&trc_mot.values) {
        for (x, y) in a.iter().zip(b) {
            // Degrees (radians for the two coupled coordinates: tighter still).
            assert!((x - y).abs() < 1e-3, "{x} vs {y}");
        }
    }
    let bytes = std::fs::read(data("trial.c3d")).unwrap();
    let cut = dir.join("cut.c3d");
    std::fs::write(&cut, &bytes[..bytes.len() - 700]).unwrap();
    let run = sinew(&["ik", text(&cut), "-o", text(&dir.join("cut.mot")), "--quiet"]);
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert_eq!(run.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains(&format!("{}: frame 150 (byte ", cut.display())) && stderr.contains("truncated"), "{stderr}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A marker missing in a frame: left out of that frame's fit (counted in the JSON), and
/// `marker_error_RMS` there is OpenSim's, over all 10 markers in use with the missing one as 0.
#[test]
fn a_missing_marker_counts_as_opensim_counts_it() {
    let dir = scratch("missing");
    let trial = std::fs::read_to_string(data("trial.trc")).unwrap();
    // Frame 5 (line 11): R.Forearm (the 6th marker, cells 2 + 15..18) left empty.
    let cut: Vec<String> = trial
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i != 10 {
                return l.to_string();
            }
            let mut cells: Vec<&str> = l.split('\t').collect();
            for c in &mut cells[17..20] {
                *c = "";
            }
            cells.join("\t")
        })
        .collect();
    let file = dir.join("gap.trc");
    std::fs::write(&file, cut.join("\n")).unwrap();
    let out = dir.join("gap.mot");
    let run = sinew(&["ik", text(&file), "--weights", text(&data("ik_tasks.xml")), "-o", text(&out), "--quiet"]);
    assert!(run.status.success(), "{}", String::from_utf8_lossy(&run.stderr));
    let stdout = String::from_utf8_lossy(&run.stdout);
    let summary: serde_json::Value = serde_json::from_str(stdout.lines().last().unwrap()).unwrap();
    assert_eq!(summary["missing_markers"], 1);
    // Read by hand: sinew's Storage reader refuses NaN cells (a motion cannot hold them).
    let text = std::fs::read_to_string(dir.join("gap_marker_errors.sto")).unwrap();
    let mut lines = text.split_once("endheader\n").unwrap().1.lines();
    let labels: Vec<&str> = lines.next().unwrap().split('\t').collect();
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split('\t').skip(1).map(|c| c.parse().unwrap()).collect()).collect();
    let forearm = labels.iter().position(|l| *l == "R.Forearm").unwrap() - 1;
    assert!(rows[4][forearm].is_nan());
    let row = &rows[4];
    // The file prints 10 decimals: total_squared_error's rounding (5e-11) moves the root by 1e-9.
    assert!((row[1] - (row[0] / 10.0).sqrt()).abs() < 2e-9, "{} vs sqrt({} / 10)", row[1], row[0]);
    assert!((row[1] - (row[0] / 9.0).sqrt()).abs() > 1e-4, "divided by the 9 measured");
    std::fs::remove_dir_all(&dir).ok();
}
