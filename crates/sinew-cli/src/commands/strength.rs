//! `sinew strength`: the largest isometric torque the muscles can produce about each free
//! coordinate, in each direction, at given poses, with optional strength-curve plots.

use super::poses::{collect, PoseArgs};
use anyhow::Context;
use sinew_engine::StrengthProbe;
use std::path::PathBuf;

/// Arguments of `sinew strength`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    poses: PoseArgs,
    /// Output CSV: `pose`, each free coordinate's value (`<coordinate>_deg`), then per free
    /// coordinate `<coordinate>_positive_nm` (≥ 0: every muscle turning it positive at full
    /// activation, the others at zero), `<coordinate>_negative_nm` (≤ 0, a signed torque: the
    /// same the other way) and `<coordinate>_passive_nm` (the muscles' passive forces, acting
    /// whatever the activation; add it to either for the total). N m, at zero speed.
    #[arg(long, verbatim_doc_comment)]
    out: PathBuf,
    /// Folder for an SVG of the strength curves against the swept angle, one panel per free
    /// coordinate (`strength_<swept>.svg`; needs `--sweep`).
    #[arg(long, requires = "sweep")]
    plot: Option<PathBuf>,
}

/// The strength about every free coordinate over a sweep, for plotting: per free coordinate,
/// the points (swept angle in degrees, positive, negative, passive torque in N m).
pub type StrengthCurves = Vec<Vec<(f64, [f64; 3])>>;

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let inputs = args.poses.inputs();
    super::output::refuse_overwriting([args.out.clone()], inputs.iter().map(PathBuf::as_path))?;
    let model = super::load_model(&args.poses.model)?;
    let mut probe = StrengthProbe::new(&model)?;
    let free_names: Vec<String> = probe.paths().skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let (poses, swept) = collect(&args.poses, &model, probe.paths().skeleton())?;
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let mut writer = csv::Writer::from_path(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let mut header = vec!["pose".to_string()];
    header.extend(free_names.iter().map(|n| format!("{n}_deg")));
    for name in &free_names {
        header.extend(["positive", "negative", "passive"].map(|what| format!("{name}_{what}_nm")));
    }
    writer.write_record(&header)?;
    let mut curves: StrengthCurves = vec![Vec::new(); free_names.len()];
    for pose in &poses {
        let strength = probe.at(&pose.free).with_context(|| format!("pose {}", pose.name))?;
        let mut record = vec![pose.name.clone()];
        record.extend(pose.free.iter().map(|q| format!("{:.6}", q.to_degrees())));
        for s in &strength {
            record.extend([s.positive, s.negative, s.passive].map(|t| format!("{t:.6e}")));
        }
        writer.write_record(&record)?;
        if let Some(angle) = pose.swept_deg {
            for (curve, s) in curves.iter_mut().zip(&strength) {
                curve.push((angle, [s.positive, s.negative, s.passive]));
            }
        }
    }
    writer.flush()?;
    println!("{} poses x {} coordinates -> {}", poses.len(), free_names.len(), args.out.display());
    if let (Some(dir), Some(coordinate)) = (&args.plot, swept) {
        let written = crate::plot::strength_plot(dir, &free_names[coordinate], &free_names, &curves)?;
        println!("plot: {}", written.display());
    }
    Ok(())
}
