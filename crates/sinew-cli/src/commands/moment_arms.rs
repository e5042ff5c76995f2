//! `sinew moment-arms`: muscle lengths and moment arms at given poses, with optional plots.

use super::poses::{collect, PoseArgs};
use anyhow::{bail, Context};
use sinew_path::PathSet;
use std::path::PathBuf;

/// Arguments of `sinew moment-arms`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    poses: PoseArgs,
    /// Output CSV: `pose,muscle,coordinate,length_m,moment_arm_m`.
    #[arg(long)]
    out: PathBuf,
    /// Folder for SVG plots of moment arm against the swept angle, one per muscle group
    /// (needs `--sweep`).
    #[arg(long, requires = "sweep")]
    plot: Option<PathBuf>,
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let inputs = args.poses.inputs();
    super::output::refuse_overwriting([args.out.clone()], inputs.iter().map(PathBuf::as_path))?;
    let model = super::load_model(&args.poses.model)?;
    let paths = PathSet::new(&model)?;
    let free_names: Vec<String> = paths.skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let (poses, swept) = collect(&args.poses, &model, paths.skeleton())?;
    let mut state = paths.skeleton().new_state();
    let mut results = paths.new_results();
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let mut writer = csv::Writer::from_path(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    writer.write_record(["pose", "muscle", "coordinate", "length_m", "moment_arm_m"])?;
    // curves[muscle][k] = (angle, moment arm about the swept coordinate)
    let mut curves: Vec<Vec<(f64, f64)>> = vec![Vec::new(); paths.names().len()];
    for pose in &poses {
        paths.skeleton().update(&pose.free, &mut state);
        paths.evaluate_all(&state, &mut results);
        for (m, result) in results.iter().enumerate() {
            if !result.length.is_finite() {
                bail!("pose {}: muscle {} has a non-finite length", pose.name, paths.names()[m]);
            }
            for (j, name) in free_names.iter().enumerate() {
                writer.write_record([
                    pose.name.as_str(),
                    paths.names()[m].as_str(),
                    name.as_str(),
                    &format!("{:.9e}", result.length),
                    &format!("{:.9e}", result.moment_arms[j]),
                ])?;
            }
            if let (Some(angle), Some(coordinate)) = (pose.swept_deg, swept) {
                curves[m].push((angle, result.moment_arms[coordinate]));
            }
        }
    }
    writer.flush()?;
    println!("{} poses x {} muscles x {} coordinates -> {}", poses.len(), paths.names().len(), free_names.len(), args.out.display());
    if let (Some(dir), Some(coordinate)) = (&args.plot, swept) {
        let written = crate::plot::moment_arm_plots(dir, &free_names[coordinate], paths.names(), &curves)?;
        println!("plots: {}", written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "));
    }
    Ok(())
}
