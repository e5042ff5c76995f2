//! Issue 20: a real trial's `.mot` whose header says `nRows=250` over 88 rows was refused,
//! although OpenSim 4.6 reads its 88 rows. Each file of `tests/data/mot/` is read here as
//! OpenSim 4.6's `Storage` and `TimeSeriesTable` read it (`tools/opensim_storage_cases.py`;
//! its output is `tests/data/mot/opensim_4.6.txt`): what both refuse is refused, what they read
//! is read (the rows after the labels), with a warning where the header disagrees.

use sinew_input::storage::{CoordinateMotion, Storage, StorageError};
use std::path::PathBuf;

fn path(case: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/mot").join(format!("{case}.mot"))
}

fn read(case: &str) -> Storage {
    Storage::read(path(case)).unwrap_or_else(|e| panic!("{case}: {e}"))
}

fn refused(case: &str) -> String {
    match Storage::read(path(case)) {
        Ok(_) => panic!("{case}: read"),
        Err(e) => e.to_string(),
    }
}

/// The 88 rows every readable case holds: times 0 to 0.87 s, row 41 at 0.4 s = (12.432, 32.2727)
/// as OpenSim prints them (6 digits).
fn assert_the_88_rows(case: &str, storage: &Storage) {
    assert_eq!(storage.labels, ["shoulder_elv", "elbow_flexion"], "{case}");
    assert_eq!(storage.times.len(), 88, "{case}");
    assert_eq!((storage.times[0], storage.times[87]), (0.0, 0.87), "{case}");
    assert!((storage.values[40][0] - 12.432).abs() < 5e-4 && (storage.values[40][1] - 32.2727).abs() < 5e-5, "{case}: {:?}", storage.values[40]);
}

#[test]
fn a_good_file_reads_without_warnings() {
    for case in ["good", "crlf", "datarows_old_keys"] {
        let storage = read(case);
        assert_the_88_rows(case, &storage);
        assert!(storage.in_degrees);
        assert_eq!(storage.warnings, Vec::<String>::new(), "{case}");
    }
}

#[test]
fn header_nrows_larger_than_the_data_reads_the_rows_with_a_warning() {
    // The real trial: OpenSim's Storage and TimeSeriesTable both read 88 rows.
    let storage = read("nrows_larger");
    assert_the_88_rows("nrows_larger", &storage);
    assert_eq!(storage.warnings.len(), 1);
    assert!(
        storage.warnings[0].ends_with("nrows_larger.mot:3: the header declares nRows=250 but the file has 88 rows: the 88 rows are read"),
        "{:?}",
        storage.warnings
    );
}

#[test]
fn header_nrows_smaller_missing_or_not_a_count_reads_every_row() {
    // TimeSeriesTable reads all 88 in each case (Storage stops at nRows, or reads none without).
    let smaller = read("nrows_smaller");
    assert_the_88_rows("nrows_smaller", &smaller);
    assert!(smaller.warnings.len() == 1 && smaller.warnings[0].contains(":3: the header declares nRows=50 but the file has 88 rows"), "{:?}", smaller.warnings);
    let missing = read("nrows_missing");
    assert_the_88_rows("nrows_missing", &missing);
    assert!(missing.warnings.is_empty(), "{:?}", missing.warnings);
    let not_a_count = read("nrows_not_a_number");
    assert_the_88_rows("nrows_not_a_number", &not_a_count);
    assert!(not_a_count.warnings.len() == 1 && not_a_count.warnings[0].contains(":3: nRows=many is not a count: ignored"), "{:?}", not_a_count.warnings);
}

#[test]
fn header_ncolumns_disagreeing_reads_the_labelled_columns_with_a_warning() {
    // TimeSeriesTable reads 88 rows of the two labelled columns each time (Storage misreads).
    for (case, declared) in [("ncolumns_larger", 5), ("ncolumns_smaller", 2)] {
        let storage = read(case);
        assert_the_88_rows(case, &storage);
        assert_eq!(storage.warnings.len(), 1, "{case}");
        assert!(
            storage.warnings[0].contains(&format!(":4: the header declares nColumns={declared} but line 7 labels 3 columns (time and 2): the labels are read")),
            "{:?}",
            storage.warnings
        );
    }
    let missing = read("ncolumns_missing");
    assert_the_88_rows("ncolumns_missing", &missing);
    assert!(missing.warnings.is_empty());
}

#[test]
fn in_degrees_missing_is_no_as_in_opensim() {
    let storage = read("indegrees_missing");
    assert_the_88_rows("indegrees_missing", &storage);
    assert!(!storage.in_degrees);
}

#[test]
fn a_blank_line_between_rows_is_passed_over_with_a_warning() {
    // Storage reads 88 rows; TimeSeriesTable stops at the blank line (40). The rows are read.
    let storage = read("blank_line_in_data");
    assert_eq!(storage.times.len(), 88);
    assert_eq!(storage.values[40], vec![20.0, 30.0]);
    assert_eq!(storage.warnings.len(), 1);
    assert!(storage.warnings[0].contains("blank_line_in_data.mot:48: 1 blank line(s) between rows, passed over"), "{:?}", storage.warnings);
}

#[test]
fn no_rows_is_read_but_is_no_motion() {
    // Both OpenSim readers read 0 rows.
    let storage = read("no_rows");
    assert!(storage.times.is_empty() && storage.labels.len() == 2);
    assert!(storage.warnings.iter().any(|w| w.contains("no data rows")), "{:?}", storage.warnings);
    let model = sinew_model::embedded::default_model();
    let e = CoordinateMotion::from_storage(&storage, &model, &[]).unwrap_err().to_string();
    assert!(e.ends_with("no_rows.mot: no data rows: no motion to follow"), "{e}");
}

#[test]
fn what_opensim_refuses_is_refused_with_the_line() {
    // Both readers refuse these.
    assert!(refused("no_endheader").contains("no `endheader` line"));
    let e = refused("first_column_not_time");
    assert!(e.contains("first_column_not_time.mot:7: the first column is `frame`, not `time`"), "{e}");
    // TimeSeriesTable refuses these (line 48: the 41st row); Storage misreads them.
    let e = refused("row_short");
    assert!(e.contains("row_short.mot:48: 2 values for 3 columns"), "{e}");
    let e = refused("row_long");
    assert!(e.contains("row_long.mot:48: 4 values for 3 columns"), "{e}");
    let e = refused("time_repeats");
    assert!(e.contains("time_repeats.mot:48: time 0.39 does not increase (previous 0.39)"), "{e}");
    let e = refused("time_decreases");
    assert!(e.contains("time_decreases.mot:48: time 0.1 does not increase (previous 0.39)"), "{e}");
}

#[test]
fn values_that_are_not_numbers_are_refused_naming_column_row_and_value() {
    // OpenSim reads these as NaN (TimeSeriesTable) or stops at them (Storage): no motion can
    // follow a NaN, so sinew refuses them.
    let e = refused("value_not_a_number");
    assert!(e.contains("value_not_a_number.mot:48: column 2 (`shoulder_elv`): \"abc\" is not a finite number"), "{e}");
    let e = refused("value_nan");
    assert!(e.contains("value_nan.mot:48: column 2 (`shoulder_elv`): \"nan\" is not a finite number"), "{e}");
}

#[test]
fn an_angle_no_person_has_is_refused_naming_column_row_and_value() {
    // Issue 20: 1e300 degrees ran to exit 0 with an RMS of inf. OpenSim reads it; the file is
    // read, and refused where it becomes a coordinate's motion.
    let storage = read("value_1e300");
    assert_eq!(storage.values[40][0], 1e300);
    let model = sinew_model::embedded::default_model();
    let e = CoordinateMotion::from_storage(&storage, &model, &[]).unwrap_err();
    assert!(matches!(&e, StorageError::Value { column, row: 41, time, .. } if column == "shoulder_elv" && *time == 0.4), "{e:?}");
    assert!(
        e.to_string()
            .ends_with("value_1e300.mot: column `shoulder_elv`, row 41 (time 0.4 s): 1e300 deg is beyond ±10 rad, more than a person's shoulder_elv can reach"),
        "{e}"
    );
    // 573 degrees (10.0007 rad) is past the bound, 572 degrees is not.
    for (degrees, ok) in [(572.0, true), (573.0, false), (-573.0, false)] {
        let mut near = storage.clone();
        near.values[40][0] = degrees;
        assert_eq!(CoordinateMotion::from_storage(&near, &model, &[]).is_ok(), ok, "{degrees}");
    }
}
