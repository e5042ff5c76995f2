//! The C3D reader against ezc3d 1.7.2 (tools/reference/ezc3d_c3d.py): labels, rates, units,
//! frame counts, every point (invalid ones alike) and every analog sample as ezc3d reads them,
//! and every residual as py-c3d 0.6.0 reads it.
//!
//! - `ezc3d_sample.c3d` (committed, written by ezc3d's writer) is checked everywhere.
//! - Real files from lab systems (Vicon, Qualisys, BTS, NDI Optotrak, Kistler, a DEC-format
//!   integer file) cannot be committed (see tests/data/c3d/README.md): put them and their
//!   `<stem>.ezc3d.json` tables in a folder and point `SINEW_C3D_DIR` at it; without it the test
//!   says SKIPPED and why.
//!
//! A truncated file (the Optotrak example: its header declares 1149 frames, it holds 29) is
//! refused by sinew, where ezc3d reads the whole frames there are without a word; the test
//! checks that the frames sinew names as missing are those ezc3d did not read.
//!
//! Tolerances: points are compared in the file's units after sinew's conversion to metres and
//! back (x / 1000 x 1000 rounds within 2 ulp: 1e-12 relative); analog samples are computed in
//! the same order as ezc3d's ((raw - offset) x scale x general scale, in f64) and must be equal
//! to 1e-12 relative as well (ezc3d keeps SCALE and GEN_SCALE as doubles, as sinew does).

use serde_json::Value;
use sinew_input::{C3dError, C3dFile};
use std::io::Write;
use std::path::{Path, PathBuf};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1.0)
}

fn per_metre(units: &str) -> f64 {
    match units.to_ascii_lowercase().as_str() {
        "m" => 1.0,
        "cm" => 100.0,
        _ => 1000.0,
    }
}

/// Compares one file with its table; returns a summary line.
fn compare(c3d_path: &Path, table_path: &Path) -> String {
    let c3d = match C3dFile::read(c3d_path) {
        Ok(c3d) => c3d,
        Err(e @ C3dError::Data { .. }) if e.to_string().ends_with("truncated") => {
            // ezc3d (and py-c3d) read the whole frames a truncated file holds without a word;
            // sinew refuses it: the frames the header and parameters declare are not there.
            let text = std::fs::read_to_string(table_path).unwrap();
            let table: Value = serde_json::from_str(&text).unwrap();
            let C3dError::Data { frame, .. } = &e else { unreachable!() };
            let whole = frame - table["first_frame"].as_u64().unwrap() as usize;
            assert_eq!(whole, table["frames"].as_u64().unwrap() as usize, "{e}: ezc3d read another count of whole frames");
            return format!("REFUSED as truncated, where ezc3d reads the {whole} whole frames silently: {e}");
        }
        Err(e) => panic!("{e}"),
    };
    let text = std::fs::read_to_string(table_path).unwrap_or_else(|e| panic!("{}: {e}", table_path.display()));
    let table: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", table_path.display()));
    let name = c3d_path.display().to_string();
    let strings = |key: &str| -> Vec<String> { table[key].as_array().unwrap().iter().map(|s| s.as_str().unwrap().to_string()).collect() };
    assert_eq!(c3d.markers, strings("markers"), "{name}: point labels");
    let frames = table["frames"].as_u64().unwrap() as usize;
    assert_eq!(c3d.positions.len(), frames, "{name}: frames");
    assert_eq!(c3d.first_frame, table["first_frame"].as_u64().unwrap() as usize, "{name}: first frame");
    if !c3d.markers.is_empty() {
        assert_eq!(c3d.point_rate, table["point_rate"].as_f64().unwrap(), "{name}: POINT:RATE");
        assert_eq!(c3d.point_units, table["point_units"].as_str().unwrap(), "{name}: POINT:UNITS");
    }
    let scale = per_metre(&c3d.point_units);
    let (mut compared, mut invalid) = (0usize, 0usize);
    for (f, row) in table["points"].as_array().unwrap().iter().enumerate() {
        for (p, point) in row.as_array().unwrap().iter().enumerate() {
            let ours = c3d.positions[f][p];
            match (point.as_array(), ours) {
                (None, None) => invalid += 1,
                (Some(xyz), Some(position)) => {
                    for axis in 0..3 {
                        let theirs = xyz[axis].as_f64().unwrap();
                        assert!(close(position[axis] * scale, theirs), "{name}: frame {f} point {p} axis {axis}: {} vs ezc3d {theirs}", position[axis] * scale);
                    }
                    compared += 1;
                }
                (theirs, ours) => panic!("{name}: frame {f} point {} ({}): sinew {ours:?}, ezc3d {theirs:?}", p, c3d.markers[p]),
            }
        }
    }
    // Residuals against py-c3d's (the C3D manual's reading; ezc3d reads the fourth word's bytes
    // otherwise): where py-c3d read the frames (not the truncated file), every residual equal
    // and invalid where sinew's point is.
    if let Some(rows) = table["residuals_pyc3d"].as_array() {
        assert_eq!(rows.len(), frames, "{name}: py-c3d frames");
        for (f, row) in rows.iter().enumerate() {
            for (p, theirs) in row.as_array().unwrap().iter().enumerate() {
                let ours = c3d.residuals[f][p].map(|r| r * scale);
                match (ours, theirs.as_f64()) {
                    (None, None) => {}
                    // py-c3d keeps residuals in f32: one rounding, 2^-24 relative, apart.
                    (Some(a), Some(b)) => assert!((a - b).abs() <= 1.2e-7 * a.abs().max(1e-9), "{name}: frame {f} point {p}: residual {a} vs py-c3d {b}"),
                    (a, b) => panic!("{name}: frame {f} point {p}: residual {a:?}, py-c3d {b:?}"),
                }
            }
        }
    }
    let labels = strings("analog_labels");
    let analog_labels: Vec<&str> = c3d.analog.iter().map(|c| c.label.as_str()).collect();
    assert_eq!(analog_labels, labels, "{name}: analog labels");
    let units = strings("analog_units");
    let mut samples = 0usize;
    for (k, channel) in c3d.analog.iter().enumerate() {
        assert_eq!(c3d.analog_rate, table["analog_rate"].as_f64().unwrap(), "{name}: ANALOG:RATE");
        if let Some(unit) = units.get(k) {
            assert_eq!(&channel.unit, unit, "{name}: channel {} unit", channel.label);
        }
        let theirs = table["analogs"][k].as_array().unwrap();
        assert_eq!(channel.samples.len(), theirs.len(), "{name}: channel {} samples", channel.label);
        for (s, (&ours, theirs)) in channel.samples.iter().zip(theirs).enumerate() {
            let theirs = theirs.as_f64().unwrap_or(f64::NAN);
            assert!(close(ours, theirs), "{name}: channel {} sample {s}: {ours} vs ezc3d {theirs}", channel.label);
            samples += 1;
        }
    }
    format!(
        "{}: {:?} {} data, {} points x {frames} frames ({compared} valid, {invalid} invalid), {} channels, {samples} analog samples; warnings: {:?}",
        c3d_path.file_name().unwrap().to_string_lossy(),
        c3d.processor,
        if c3d.reals { "real" } else { "integer" },
        c3d.markers.len(),
        c3d.analog.len(),
        c3d.warnings
    )
}

#[test]
fn the_ezc3d_written_sample_equals_ezc3d() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/c3d");
    let summary = compare(&dir.join("ezc3d_sample.c3d"), &dir.join("ezc3d_sample.ezc3d.json"));
    assert!(summary.contains("4 points x 200 frames (795 valid, 5 invalid), 3 channels, 6000 analog samples"), "{summary}");
}

#[test]
fn real_lab_files_equal_ezc3d() {
    let Some(dir) = std::env::var_os("SINEW_C3D_DIR").map(PathBuf::from) else {
        let _ = writeln!(std::io::stderr(), "SKIPPED: SINEW_C3D_DIR is not set, so no real lab C3D file is compared with ezc3d (none can be committed: see crates/sinew-input/tests/data/c3d/README.md)"
        );
        return;
    };
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d")))
        .collect();
    files.sort();
    let mut compared = 0;
    for file in files {
        let table = file.with_extension("ezc3d.json");
        if !table.is_file() {
            let _ = writeln!(std::io::stderr(), "SKIPPED {}: no {} beside it (tools/reference/ezc3d_c3d.py tables)", file.display(), table.display());
            continue;
        }
        eprintln!("{}", compare(&file, &table));
        compared += 1;
    }
    assert!(compared >= 2, "{}: {compared} C3D files with ezc3d tables (at least two expected)", dir.display());
}
