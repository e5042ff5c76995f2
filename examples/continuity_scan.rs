//! Writes every muscle's length over issue 3's continuity sweep as CSV, for comparison with
//! OpenSim: each free coordinate of MoBL-ARMS over its whole range in 0.1° steps
//! (`q = low + (high − low)·k/n`), the others at their defaults, exact paths (OpenSim's
//! wrapping). Columns `coordinate,k,q_rad,<muscle>...` (m), the layout
//! `tools/opensim_continuity_sweep.py` writes from OpenSim; `tools/compare_continuity.py`
//! compares the two and lists the jumps (`docs/wrap_jumps.md`). About 80 s.
//!
//! `cargo run --release --example continuity_scan -- sinew_sweep.csv`

use sinew::model::embedded;
use sinew::path::sampling::coordinate_sweeps;
use sinew::path::{PathGeometry, PathSet};
use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let out_path = std::env::args().nth(1).ok_or("usage: continuity_scan <out.csv>")?;
    let model = embedded::default_model();
    let paths = PathSet::new(&model)?;
    let skeleton = paths.skeleton();
    let free = skeleton.free_coordinates().to_vec();
    let defaults: Vec<f64> = free.iter().map(|&c| model.coordinates[c].default_value).collect();
    let mut kinematics = skeleton.new_state();
    let mut geometry = vec![PathGeometry::default(); paths.names().len()];
    let mut out = std::io::BufWriter::new(std::fs::File::create(&out_path)?);
    writeln!(out, "coordinate,k,q_rad,{}", paths.names().join(","))?;
    let ranges: Vec<[f64; 2]> = free.iter().map(|&c| model.coordinates[c].range).collect();
    let mut written = Ok(());
    coordinate_sweeps(&ranges, &defaults, 0.1, |j, k, q| {
        if k == 0 {
            eprintln!("sweeping {}", model.coordinates[free[j]].name);
        }
        skeleton.update(q, &mut kinematics);
        paths.evaluate_geometry_all(&kinematics, &mut geometry, 2);
        let lengths: Vec<String> = geometry.iter().map(|g| format!("{:?}", g.length)).collect();
        if written.is_ok() {
            written = writeln!(out, "{},{},{:?},{}", model.coordinates[free[j]].name, k, q[j], lengths.join(","));
        }
    });
    written?;
    out.flush()?;
    eprintln!("wrote {out_path}");
    Ok(())
}
