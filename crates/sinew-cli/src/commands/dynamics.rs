//! `sinew dynamics`: mass matrix and gravity holding torques at given poses (of an MJCF model:
//! in its free coordinates, each joint's armature included through the couplings, as MuJoCo's
//! `qM` includes it).

use super::poses::{collect, PoseArgs};
use anyhow::Context;
use serde_json::json;
use sinew_dynamics::RigidBodies;
use sinew_model::Skeleton;
use std::path::PathBuf;

/// Arguments of `sinew dynamics`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    poses: PoseArgs,
    /// Output JSON: `{"free_coordinates": [...], "poses": [{"pose", "mass_matrix", "gravity_torque"}]}`.
    #[arg(long)]
    out: PathBuf,
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let inputs = args.poses.inputs();
    super::output::refuse_overwriting([args.out.clone()], inputs.iter().map(PathBuf::as_path))?;
    // An MJCF file: its skeleton, with each joint's armature added as MuJoCo's `qM` has it.
    let mjcf = if super::is_mjcf(&args.poses.model) { Some(super::load_mjcf(&args.poses.model)?) } else { None };
    let model = match &mjcf {
        Some(mjcf) => mjcf.model.clone(),
        None => super::load_model(&args.poses.model)?,
    };
    let phantoms: Vec<&str> = model.bodies.iter().filter(|b| b.is_phantom()).map(|b| b.name.as_str()).collect();
    if !phantoms.is_empty() {
        eprintln!(
            "warning: phantom bodies {} (tiny mass, large inertia) are included as the model gives them; they dominate the mass matrix of the coordinates that turn them",
            phantoms.join(", ")
        );
    }
    let skeleton = Skeleton::new(&model)?;
    let free_names: Vec<String> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let (poses, _) = collect(&args.poses, &model, &skeleton)?;
    let bodies = RigidBodies::new(&model);
    let mut state = skeleton.new_state();
    let results: Vec<_> = poses
        .iter()
        .map(|pose| {
            skeleton.update(&pose.free, &mut state);
            let mut result = bodies.at_pose(&pose.name, &state);
            for (c, joint) in mjcf.iter().flat_map(|m| m.joints.iter().enumerate()) {
                if let Some((j, slope)) = state.dependence[c] {
                    result.mass_matrix[j][j] += slope * slope * joint.armature;
                }
            }
            result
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
