//! OpenSim `.trc` marker files: a file as OpenSim's TRCFileAdapter writes it, read back in
//! metres with its gaps; bad files named by line and column.

use sinew_input::{TrcError, TrcFile};

/// Two markers over three frames at 100 Hz in millimetres, as OpenSim writes them (tabs, the
/// names over the first of each marker's three columns, a blank line before the rows); the
/// elbow is missing in frame 2 (empty cells), the wrist NaN in frame 3.
fn good() -> String {
    [
        "PathFileType\t4\t(X/Y/Z)\ttrial.trc",
        "DataRate\tCameraRate\tNumFrames\tNumMarkers\tUnits\tOrigDataRate\tOrigDataStartFrame\tOrigNumFrames",
        "100.00\t100.00\t3\t2\tmm\t100.00\t1\t3",
        "Frame#\tTime\tR.Elbow\t\t\tR.Wrist\t\t\t",
        "\t\tX1\tY1\tZ1\tX2\tY2\tZ2",
        "",
        "1\t0.000\t100.0\t-200.5\t300.0\t10\t20\t30",
        "2\t0.010\t\t\t\t11\t21\t31",
        "3\t0.020\t102.0\t-202.5\t302.0\tNaN\tNaN\tNaN",
        "",
    ]
    .join("\n")
}

fn place(text: &str) -> (usize, Option<usize>, String) {
    match TrcFile::parse(text, "trial.trc") {
        Err(TrcError::Format { line, column, message, .. }) => (line, column, message),
        other => panic!("expected a format error, got {other:?}"),
    }
}

#[test]
fn a_file_as_opensim_writes_it() {
    let trc = TrcFile::parse(&good(), "trial.trc").unwrap();
    assert_eq!((trc.data_rate, trc.camera_rate, trc.units.as_str()), (100.0, 100.0, "mm"));
    assert_eq!(trc.markers, ["R.Elbow", "R.Wrist"]);
    assert_eq!(trc.frame_numbers, [1, 2, 3]);
    assert_eq!(trc.times, [0.0, 0.01, 0.02]);
    // Millimetres to metres, divided by 1000: correctly rounded, so equal to the decimal's double.
    assert_eq!(trc.positions[0][0], Some([0.1, -0.2005, 0.3]));
    assert_eq!(trc.positions[1][0], None);
    assert_eq!(trc.positions[2][1], None);
    assert_eq!(trc.positions[1][1], Some([0.011, 0.021, 0.031]));
    assert_eq!(trc.gaps, [1, 1]);
    assert!(trc.warnings.is_empty(), "{:?}", trc.warnings);
    assert_eq!(trc.marker("R.Wrist"), Some(1));
    // As OpenSim's own Arm26 `arm26_elbow_flex.trc` is laid out: header lines padded with tabs
    // to the data's width, no blank line before the rows, whole-number times written bare.
    let padded = good()
        .replace("trial.trc", "trial.trc\t\t\t\t")
        .replace("OrigNumFrames", "OrigNumFrames\t\t")
        .replace("\t1\t3\n", "\t1\t3\t\t\n")
        .replace("\tZ2\n\n", "\tZ2\n")
        .replace("1\t0.000\t", "1\t0\t");
    let same = TrcFile::parse(&padded, "trial.trc").unwrap();
    assert_eq!((same.times.clone(), same.positions.clone(), same.gaps.clone()), (trc.times.clone(), trc.positions.clone(), trc.gaps.clone()));
    assert!(same.warnings.is_empty(), "{:?}", same.warnings);
    // As a widely shared MATLAB `writeTRCFile` writes the header: `PathFileType  4` with spaces,
    // the values padded with double tabs, the units as ` mm`.
    let matlab = good()
        .replace("PathFileType\t4\t(X/Y/Z)\ttrial.trc", "PathFileType  4\t(X/Y/Z) /data")
        .replace("100.00\t100.00\t3\t2\tmm\t", "  100.0\t\t  100.0\t\t      3\t\t      2\t\t mm\t");
    let same = TrcFile::parse(&matlab, "trial.trc").unwrap();
    assert_eq!((same.data_rate, same.units.as_str(), same.positions.clone()), (100.0, "mm", trc.positions.clone()));
    assert!(same.warnings.is_empty(), "{:?}", same.warnings);
    let (line, column, message) = place(&matlab.replace(" mm\t", " yd\t"));
    // ` yd` is the fifth value but in the ninth cell.
    assert_eq!((line, column), (3, Some(9)), "{message}");
    // Metres are kept; counts that disagree with the data are warnings naming line 3.
    let metres = good().replace("\tmm\t", "\tm\t").replace("\t3\t2\t", "\t5\t2\t");
    let trc = TrcFile::parse(&metres, "trial.trc").unwrap();
    assert_eq!(trc.positions[0][1], Some([10.0, 20.0, 30.0]));
    assert_eq!(trc.warnings.len(), 1);
    assert!(trc.warnings[0].starts_with("trial.trc:3: NumFrames=5"), "{:?}", trc.warnings);
}

#[test]
fn bad_files_are_named_by_line_and_column() {
    // Unknown units: line 3, the Units column (5).
    let (line, column, message) = place(&good().replace("\tmm\t", "\tinches\t"));
    assert_eq!((line, column), (3, Some(5)), "{message}");
    assert!(message.contains("inches"), "{message}");
    // A truncated last row (the file cut inside frame 3's first marker).
    let whole = good().replace("NaN\tNaN\tNaN", "12\t22\t32");
    let cut = &whole[..whole.find("\t12\t22").unwrap() + 3];
    let (line, column, message) = place(cut);
    assert_eq!((line, column), (9, Some(6)), "{message}");
    assert!(message.contains("1 of its X, Y, Z"), "{message}");
    let (line, _, message) = place(&good().replace("3\t0.020\t102.0\t-202.5\t302.0\tNaN\tNaN\tNaN", "3\t0.020"));
    assert_eq!(line, 9, "{message}");
    assert!(message.contains("truncated"), "{message}");
    // A row with more cells than the markers take.
    let (line, column, _) = place(&good().replace("10\t20\t30", "10\t20\t30\t40"));
    assert_eq!((line, column), (7, Some(9)));
    // A cell that is not a number: line 8, column 6 (the wrist's X).
    let (line, column, message) = place(&good().replace("\t11\t21", "\televen\t21"));
    assert_eq!((line, column), (8, Some(6)), "{message}");
    assert!(message.contains("`R.Wrist` X") && message.contains("eleven"), "{message}");
    // Time going back; a frame number that is not whole.
    assert_eq!(place(&good().replace("3\t0.020", "3\t0.005")).0, 9);
    assert_eq!(place(&good().replace("2\t0.010", "2.5\t0.010")).1, Some(1));
    // A header without its rate, not a .trc, cut in its header, no frames.
    assert_eq!(place(&good().replace("100.00\t100.00\t3", "\t100.00\t3")).0, 3);
    assert_eq!(place("time\tx\n0\t1\n").0, 1);
    assert_eq!(place(&good().lines().take(3).collect::<Vec<_>>().join("\n")).0, 3);
    assert!(place(&good().lines().take(6).collect::<Vec<_>>().join("\n")).2.contains("no frames"));
    // A marker name off its column.
    assert_eq!(place(&good().replace("R.Elbow\t\t\tR.Wrist", "R.Elbow\t\tR.Wrist")).1, Some(5));
    let error = TrcFile::parse(&good().replace("\tmm\t", "\tinches\t"), "trial.trc").unwrap_err();
    assert!(error.to_string().starts_with("trial.trc:3:5: "), "{error}");
    assert!(matches!(TrcFile::read("/no/such.trc"), Err(TrcError::Io { .. })));
}
