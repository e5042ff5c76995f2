//! Reading OpenSim storage files as OpenSim writes them, and refusing broken ones clearly.

use sinew_input::{CoordinateMotion, Storage};
use sinew_model::embedded;
use std::path::Path;

/// `tests/data/arm26_reach.mot`, written by OpenSim's own Storage writer (committed with the
/// crate; provenance, licence and the script that regenerates it in `tests/data/README.md`).
fn reach() -> Storage {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/arm26_reach.mot");
    Storage::read(&path).unwrap_or_else(|e| panic!("{}: {e} (the motion is committed with the crate)", path.display()))
}

#[test]
fn reads_a_motion_written_by_opensim() {
    let motion = reach();
    assert_eq!(motion.labels, ["r_shoulder_elev", "r_elbow_flex"]);
    assert!(motion.in_degrees);
    assert_eq!(motion.times.len(), 601);
    assert_eq!((motion.times[0], motion.times[600]), (0.0, 6.0));
    // The file is 22.5(1 − cos(2πt/3)) and 60 − 50 cos(πt) degrees, printed to 8 decimals.
    for (row, &t) in motion.times.iter().enumerate() {
        let shoulder = 22.5 * (1.0 - (2.0 * std::f64::consts::PI * t / 3.0).cos());
        let elbow = 60.0 - 50.0 * (std::f64::consts::PI * t).cos();
        assert!((motion.values[row][0] - shoulder).abs() < 6e-9 && (motion.values[row][1] - elbow).abs() < 6e-9, "row {row}");
    }
}

#[test]
fn maps_onto_another_model_with_renames_and_radians() {
    let motion = reach();
    let model = embedded::default_model();
    let renames = [("r_shoulder_elev".to_string(), "shoulder_elv".to_string()), ("r_elbow_flex".to_string(), "elbow_flexion".to_string())];
    let mapped = CoordinateMotion::from_storage(&motion, &model, &renames).unwrap();
    let elbow = model.coordinate_index("elbow_flexion").unwrap();
    let shoulder = model.coordinate_index("shoulder_elv").unwrap();
    assert!((mapped.value_at(elbow, 1.0).unwrap() - 110f64.to_radians()).abs() < 1e-9);
    assert!((mapped.value_at(shoulder, 1.5).unwrap() - 45f64.to_radians()).abs() < 1e-9);
    // Between samples: linear; before and after: held.
    let halfway = 0.5 * (mapped.value_at(elbow, 0.01).unwrap() + mapped.value_at(elbow, 0.02).unwrap());
    assert!((mapped.value_at(elbow, 0.015).unwrap() - halfway).abs() < 1e-15);
    assert_eq!(mapped.value_at(elbow, -1.0), mapped.value_at(elbow, 0.0));
    assert!(mapped.missing(&model).contains(&"elv_angle"));
    assert!(mapped.unused_columns.is_empty());
}

#[test]
fn unmatched_and_renamed_columns_are_reported() {
    let motion = reach();
    let model = embedded::default_model();
    let e = CoordinateMotion::from_storage(&motion, &model, &[]).unwrap_err().to_string();
    assert!(e.contains("no column matches a coordinate") && e.contains("r_elbow_flex"), "{e}");
    let e = CoordinateMotion::from_storage(&motion, &model, &[("elbow".into(), "elbow_flexion".into())]).unwrap_err().to_string();
    assert!(e.contains("no column `elbow`"), "{e}");
}

/// (A header's `nRows` disagreeing with the data, and a file without rows, are read as OpenSim
/// reads them, with warnings: `tests/storage_cases.rs`.)
#[test]
fn malformed_files_name_the_line() {
    let good = "motion\nversion=1\nnRows=2\nnColumns=2\ninDegrees=no\nendheader\ntime\tknee\n0\t0.1\n0.01\t0.2\n";
    assert_eq!(Storage::parse(good, "m.mot").unwrap().values, vec![vec![0.1], vec![0.2]]);
    for (text, line, message) in [
        (good.replace("endheader\n", ""), 0, "no `endheader`"),
        (good.replace("0.01\t0.2", "0.01\tNaN"), 9, "not a finite number"),
        (good.replace("0.01\t0.2", "0.01\t0.2\t0.3"), 9, "3 values for 2 columns"),
        (good.replace("0.01\t0.2", "0\t0.2"), 9, "does not increase"),
        (good.replace("time\tknee", "t\tknee"), 7, "not `time`"),
        (good.replace("inDegrees=no", "inDegrees=maybe"), 5, "expected yes or no"),
    ] {
        let e = Storage::parse(&text, "m.mot").unwrap_err();
        let shown = e.to_string();
        assert!(shown.starts_with("m.mot:") && shown.contains(message), "{shown}");
        if line > 0 {
            assert!(shown.starts_with(&format!("m.mot:{line}:")), "{shown}");
        }
    }
}

#[test]
fn writes_what_it_reads() {
    let motion = reach();
    let again = Storage::parse(&motion.to_text(), "again.mot").unwrap();
    assert_eq!(again.labels, motion.labels);
    assert_eq!(again.times.len(), motion.times.len());
    for (a, b) in again.values.iter().flatten().zip(motion.values.iter().flatten()) {
        assert!((a - b).abs() < 1e-10);
    }
}

#[test]
fn a_row_with_an_unlabelled_column_that_is_not_a_number_is_an_error_not_a_panic() {
    // Found by the `storage_mot` fuzz target (its first run): a data row with more values than
    // labels whose extra value is not a number indexed past the labels.
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz/extra_column_not_a_number.mot");
    let error = Storage::read(&path).expect_err("the file is refused");
    let text = error.to_string();
    assert!(text.contains("column 4 (`beyond the labelled columns`)") && text.contains("is not a finite number"), "{text}");
}

/// OpenSim writes a coupled coordinate (MoBL-ARMS's `deviation`, `flexion`: every axis they
/// drive is a spline of them) in radians even in a file in degrees, and reads it back so
/// (checked with OpenSim 4.6's `SimbodyEngine::convertDegreesToRadians`). OpenSim's own IK
/// output (`sinew-ik`'s `tests/data/marker_ik/opensim_accuracy_1e-5_ik.mot`) read this way satisfies the
/// model's wrist couplings; read as degrees it would not.
#[test]
fn coupled_coordinates_are_read_and_written_as_opensim_does() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sinew-ik/tests/data/marker_ik/opensim_accuracy_1e-5_ik.mot");
    let storage = Storage::read(&path).unwrap();
    let model = embedded::default_model();
    let motion = CoordinateMotion::from_storage(&storage, &model, &[]).unwrap();
    let mut worst = 0.0f64;
    for name in ["wrist_hand_r1", "wrist_hand_r3"] {
        let coupling = model.couplings.iter().find(|c| c.dependent == name).unwrap();
        let (dependent, independent) = (model.coordinate_index(name).unwrap(), model.coordinate_index(&coupling.independent).unwrap());
        for &t in &storage.times {
            let (q, driver) = (motion.value_at(dependent, t).unwrap(), motion.value_at(independent, t).unwrap());
            // OpenSim's assembler meets the constraints to its accuracy (the IK tool's 1e-5; the
            // file shows up to 3.4e-7 rad); read as degrees, deviation would miss by ~0.1 rad.
            assert!((q - coupling.value(driver)).abs() < 1e-5, "{name} at {t}: {q} against {}", coupling.value(driver));
            worst = worst.max((q - coupling.value(driver)).abs());
        }
    }
    eprintln!("OpenSim's IK: wrist couplings met within {worst:.1e} rad");
    // And a motion written as OpenSim writes one reads back to the same radians.
    let q: Vec<f64> = (0..model.coordinates.len()).map(|i| 0.1 + 0.01 * i as f64).collect();
    let written = Storage::of_coordinates(&model, "Coordinates", vec![0.0, 0.01], &[q.clone(), q.clone()]);
    let deviation = model.coordinate_index("deviation").unwrap();
    assert_eq!(written.values[0][deviation], q[deviation], "coupled: as it is");
    let reread = CoordinateMotion::from_storage(&Storage::parse(&written.to_text(), "w.mot").unwrap(), &model, &[]).unwrap();
    for (i, expected) in q.iter().enumerate() {
        // 10 decimals written.
        assert!((reread.value_at(i, 0.0).unwrap() - expected).abs() < 1e-10, "{}", model.coordinates[i].name);
    }
}
