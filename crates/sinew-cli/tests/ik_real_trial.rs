//! `sinew ik` on a real marker trial against OpenSim 4.6's InverseKinematicsTool with the same
//! model, markers and weights (tools/reference/opensim_real_trial_ik.py: ezc3d's GPL-3
//! `Vicon.c3d`, a box lift, 580 frames, 19 markers on the right humerus, forearm and hand
//! placed on MoBL-ARMS). The trial is not redistributable: the script's OUT_DIR is given as
//! `SINEW_REAL_TRIAL_DIR`; without it the test says SKIPPED and why.
//!
//! What is compared, and why so:
//! - the weighted cost (OpenSim's `total_squared_error`, printed to 6 digits) frame by frame:
//!   where OpenSim's `shoulder_elv` exceeds 15 degrees within 1e-4 relative of OpenSim's
//!   (OpenSim at accuracy 1e-8; measured 2.5e-5); elsewhere (the arm at the side, where each
//!   solver's search decides the plane of elevation) never above OpenSim's by more than 1e-3
//!   (measured: within 2.5e-5 at every frame);
//! - each free coordinate's RMS difference (the bound, 1 degree) over every frame, but
//!   for `elv_angle` over the frames where OpenSim's `shoulder_elv` exceeds 15 degrees: with the
//!   arm at the side the plane of elevation moves no marker (MoBL-ARMS's gimbal, DESIGN.md), so
//!   each solver keeps what its search found; its RMS over all frames is printed;
//! - the marker RMS as OpenSim reports it (`marker_error_RMS` = sqrt(total / markers in the
//!   task set), missing markers counted as 0): within 0.5 mm.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// A storage file's labels and rows (NaN cells kept).
fn table(path: &Path) -> (Vec<String>, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let body = text.split_once("endheader").unwrap_or_else(|| panic!("{}: no endheader", path.display())).1;
    let mut lines = body.lines().filter(|l| !l.trim().is_empty());
    let labels = lines.next().unwrap().split('\t').map(|s| s.trim().to_string()).collect();
    let rows = lines.map(|l| l.split('\t').map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN)).collect()).collect();
    (labels, rows)
}

fn column(labels: &[String], name: &str) -> usize {
    labels.iter().position(|l| l == name).unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn a_real_trial_solves_as_opensim_does() {
    let Some(dir) = std::env::var_os("SINEW_REAL_TRIAL_DIR").map(PathBuf::from) else {
        let _ = writeln!(
            std::io::stderr(),
            "SKIPPED: SINEW_REAL_TRIAL_DIR is not set (tools/reference/opensim_real_trial_ik.py's output on ezc3d's Vicon.c3d, not redistributable)"
        );
        return;
    };
    let out = std::env::temp_dir().join(format!("sinew-real-trial-{}", std::process::id()));
    std::fs::create_dir_all(&out).unwrap();
    let mot = out.join("sinew_ik.mot");
    let file = |name: &str| dir.join(name).display().to_string();
    let run = Command::new(env!("CARGO_BIN_EXE_sinew"))
        .args(["ik", &file("trial.trc"), "--model", &file("model.osim"), "--weights", &file("ik_tasks.xml"), "-o", mot.to_str().unwrap(), "--quiet"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&run.stdout);
    assert!(run.status.success(), "{stdout}{}", String::from_utf8_lossy(&run.stderr));
    eprintln!("sinew ik: {}", stdout.lines().last().unwrap());

    let (labels, ours) = table(&mot);
    let (their_labels, theirs) = table(&dir.join("opensim_accuracy_1e-8_ik.mot"));
    assert_eq!(labels, their_labels);
    assert_eq!(ours.len(), theirs.len());
    let shoulder_elv = column(&labels, "shoulder_elv");
    for name in ["elv_angle", "shoulder_elv", "shoulder_rot", "elbow_flexion", "pro_sup", "deviation", "flexion"] {
        let c = column(&labels, name);
        // deviation and flexion are coupled: radians in OpenSim's .mot, as sinew writes them.
        let to_degrees = if matches!(name, "deviation" | "flexion") { 180.0 / std::f64::consts::PI } else { 1.0 };
        let rms = |frames: &mut dyn Iterator<Item = usize>| {
            let d: Vec<f64> = frames.map(|f| (ours[f][c] - theirs[f][c]) * to_degrees).collect();
            ((d.iter().map(|x| x * x).sum::<f64>() / d.len() as f64).sqrt(), d.len())
        };
        let (all, _) = rms(&mut (0..ours.len()));
        let (raised, n) = rms(&mut (0..ours.len()).filter(|&f| theirs[f][shoulder_elv] > 15.0));
        eprintln!("{name}: {all:.3} deg RMS over all {} frames, {raised:.3} over the {n} with shoulder_elv > 15 deg", ours.len());
        let compared = if name == "elv_angle" { raised } else { all };
        assert!(compared < 1.0, "{name}: {compared} deg RMS from OpenSim's");
    }

    let (error_labels, our_errors) = table(&out.join("sinew_ik_marker_errors.sto"));
    let (their_error_labels, their_errors) = table(&dir.join("opensim_accuracy_1e-8_ik_marker_errors.sto"));
    let (total, their_total) = (column(&error_labels, "total_squared_error"), column(&their_error_labels, "total_squared_error"));
    let markers = error_labels.len() - 4;
    let (mut ours_squares, mut their_squares, mut better) = (0.0, 0.0, 0);
    for (f, (a, b)) in our_errors.iter().zip(&their_errors).enumerate() {
        let relative = a[total] / b[their_total] - 1.0;
        if theirs[f][shoulder_elv] > 15.0 {
            assert!(relative.abs() < 1e-4, "frame {f}: weighted cost {} against OpenSim's {}", a[total], b[their_total]);
        } else {
            assert!(relative < 1e-3, "frame {f} (arm at the side): weighted cost {} against OpenSim's {}", a[total], b[their_total]);
        }
        better += usize::from(a[total] < b[their_total] * (1.0 - 1e-3));
        // marker_error_RMS as OpenSim computes it.
        let rms = column(&error_labels, "marker_error_RMS");
        assert!((a[rms] / b[column(&their_error_labels, "marker_error_RMS")] - 1.0).abs() < 1e-4, "frame {f}: marker_error_RMS {}", a[rms]);
        ours_squares += a[total] / markers as f64;
        their_squares += b[their_total] / markers as f64;
    }
    let (ours_rms, their_rms) = ((ours_squares / our_errors.len() as f64).sqrt() * 1e3, (their_squares / their_errors.len() as f64).sqrt() * 1e3);
    eprintln!("marker RMS as OpenSim reports it: sinew {ours_rms:.4} mm, OpenSim {their_rms:.4} mm; sinew's cost lower by > 0.1% at {better} frames");
    assert!((ours_rms - their_rms).abs() < 0.5, "{ours_rms} mm against OpenSim's {their_rms} mm");
    std::fs::remove_dir_all(&out).ok();
}
