//! Writes a synthetic Leap recording of a hand opening and closing on MyoSuite's MyoArm, and
//! the coordinates that made it, for `sinew ik` to read back:
//!
//! ```sh
//! cargo run --release -p sinew-ik --example leap_open_close -- out/hand
//! cargo run --release -p sinew-cli -- ik out/hand/open_close.leap.jsonl \
//!     --model crates/sinew-mjcf/tests/data/myoarm_r/myoarm_r.xml -o out/hand/ik.mot
//! ```
//!
//! `<dir>/open_close.leap.jsonl`: 4 s at 60 Hz in the Leap JSON-lines format (mm, the Leap's
//! frame), every point with 1 mm 3-D RMS of Gaussian noise (the Leap's dynamic accuracy);
//! `<dir>/open_close_truth.mot`: MyoArm's coordinates at each frame (OpenSim's `.mot`, degrees).
//! The motion is described in `tests/common/open_close.rs`, which the finger-IK test shares.

#[path = "../tests/common/mod.rs"]
mod common;

use sinew_input::storage::Storage;
use sinew_model::Skeleton;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = PathBuf::from(std::env::args().nth(1).unwrap_or_else(|| "out/hand".into()));
    std::fs::create_dir_all(&dir)?;
    let model = common::open_close::myoarm();
    let skeleton = Skeleton::new(model)?;
    let (text, poses, _) = common::open_close::recording(0.001, 7);
    let times: Vec<f64> = (0..poses.len()).map(|f| f as f64 / common::open_close::RATE).collect();
    let rows: Vec<Vec<f64>> = poses.iter().map(|q| skeleton.complete(q)).collect();
    let truth = Storage::of_coordinates(model, "MyoArm open and close (the poses of the recording)", times, &rows);
    let (recording, truth_file) = (dir.join("open_close.leap.jsonl"), dir.join("open_close_truth.mot"));
    std::fs::write(&recording, text)?;
    std::fs::write(&truth_file, truth.to_text())?;
    println!("wrote {} ({} frames) and {}", recording.display(), poses.len(), truth_file.display());
    Ok(())
}
