//! `sinew dynamics`: mass matrix and gravity holding torques at given poses.

use super::poses::{parse_sweep, read_poses, Pose};
use anyhow::Context;
use serde_json::json;
use sinew_dynamics::RigidBodies;
use sinew_model::Skeleton;
use std::path::PathBuf;

/// Arguments of `sinew dynamics`.
#[derive(clap::Args)]
pub struct Args {
    /// An embedded model name (mobl_arms, arm26), a sinew .json file or an .osim file.
    #[arg(long, default_value = "mobl_arms")]
    model: String,
    /// CSV of poses: header `pose,<coordinate>,...`, values in radians; unlisted coordinates
    /// take their defaults.
    #[arg(long, required_unless_present = "sweep")]
    poses: Option<PathBuf>,
    /// A sweep instead of (or after) `--poses`: `coordinate:start_deg:stop_deg:points`.
    #[arg(long)]
    sweep: Option<String>,
    /// Output JSON: `{"free_coordinates": [...], "poses": [{"pose", "mass_matrix", "gravity_torque"}]}`.
    #[arg(long)]
    out: PathBuf,
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let model = super::load_model(&args.model)?;
    let phantoms: Vec<&str> = model.bodies.iter().filter(|b| b.is_phantom()).map(|b| b.name.as_str()).collect();
    if !phantoms.is_empty() {
        eprintln!(
            "warning: phantom bodies {} (tiny mass, large inertia) are included as the model gives them; they dominate the mass matrix of the coordinates that turn them",
            phantoms.join(", ")
        );
    }
    let skeleton = Skeleton::new(&model)?;
    let free_names: Vec<String> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let defaults: Vec<f64> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
    let mut poses: Vec<Pose> = match &args.poses {
        Some(file) => read_poses(file, &model, &free_names, &defaults)?,
        None => Vec::new(),
    };
    if let Some(text) = &args.sweep {
        let (coordinate, start, stop, count) = parse_sweep(text, &free_names)?;
        for k in 0..count {
            let angle = if count == 1 { start } else { start + (stop - start) * k as f64 / (count - 1) as f64 };
            let mut free = defaults.clone();
            free[coordinate] = angle.to_radians();
            poses.push(Pose { name: format!("{}={angle:.3}", free_names[coordinate]), free, swept_deg: Some(angle) });
        }
    }
    let bodies = RigidBodies::new(&model);
    let mut state = skeleton.new_state();
    let results: Vec<_> = poses
        .iter()
        .map(|pose| {
            skeleton.update(&pose.free, &mut state);
            bodies.at_pose(&pose.name, &state)
        })
        .collect();
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let report = json!({ "free_coordinates": free_names, "poses": results });
    std::fs::write(&args.out, serde_json::to_string_pretty(&report)?).with_context(|| format!("writing {}", args.out.display()))?;
    println!("{} poses -> {}", poses.len(), args.out.display());
    Ok(())
}
