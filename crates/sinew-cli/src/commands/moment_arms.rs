//! `sinew moment-arms`: muscle lengths and moment arms at given poses, with optional plots,
//! from OpenSim's wrapping evaluated exactly (the oracle, by default) or from the path fit the
//! engine runs on (`--path-model fitted`), so the engine's paths can be compared with OpenSim's
//! at any pose; of an MJCF file, from MuJoCo's wrapping.

use super::poses::{collect, PoseArgs};
use anyhow::{bail, Context};
use sinew_path::fit::{model_fingerprint, FittedPaths, PathFit};
use sinew_path::PathSet;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// Where the lengths and moment arms come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PathChoice {
    /// OpenSim's wrapping, evaluated exactly at each pose (the oracle).
    Exact,
    /// The path fit the engine's default `PathModel::Fitted` runs on (the embedded fit of the
    /// embedded MoBL-ARMS, or `--fit`); muscles whose fit is not reliable are evaluated
    /// exactly, as the engine does.
    Fitted,
}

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
    /// Where lengths and moment arms come from (the `path` column says which per muscle).
    #[arg(long, value_enum, default_value = "exact")]
    path_model: PathChoice,
    /// A path fit written by `sinew fit-paths` for this model (with `--path-model fitted`;
    /// the embedded MoBL-ARMS has its own).
    #[arg(long)]
    fit: Option<PathBuf>,
}

/// The path fit for `model`: `file`'s, or the embedded model's own.
fn load_fit(model: &sinew_model::Model, file: Option<&Path>) -> anyhow::Result<Arc<FittedPaths>> {
    let Some(file) = file else {
        return sinew_path::fit::embedded_fit(model).ok_or_else(|| {
            anyhow::anyhow!("--path-model fitted: model `{}` has no embedded path fit; give one with --fit (made by `sinew fit-paths`)", model.name)
        });
    };
    let text = std::fs::read_to_string(file).with_context(|| format!("reading {}", file.display()))?;
    let fit = PathFit::from_json(&text, &file.display().to_string())?;
    if fit.model_fingerprint != model_fingerprint(model) {
        bail!("{}: this path fit was made for another model (fingerprint {}, the model's {})", file.display(), fit.model_fingerprint, model_fingerprint(model));
    }
    // As the engine evaluates it.
    Ok(Arc::new(FittedPaths::new(&fit)?.mixed_precision()))
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    let inputs = args.poses.inputs();
    super::output::refuse_overwriting([args.out.clone()], inputs.iter().map(PathBuf::as_path))?;
    if super::is_mjcf(&args.poses.model) {
        if args.path_model != PathChoice::Exact || args.fit.is_some() {
            bail!(
                "{}: an MJCF model's tendons are evaluated exactly (MuJoCo's wrapping); --path-model fitted and --fit are for OpenSim models",
                args.poses.model
            );
        }
        return run_mjcf(&args);
    }
    let model = super::load_model(&args.poses.model)?;
    let paths = PathSet::new(&model)?;
    if args.fit.is_some() && args.path_model != PathChoice::Fitted {
        bail!("--fit is used with --path-model fitted only");
    }
    let fitted = match args.path_model {
        PathChoice::Fitted => Some(load_fit(&model, args.fit.as_deref())?),
        PathChoice::Exact => None,
    };
    let mut fitted_state = fitted.as_ref().map(|f| f.new_state());
    let from_fit = |m: usize| fitted.as_ref().is_some_and(|f| f.is_reliable(m));
    let free_names: Vec<String> = paths.skeleton().free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let (poses, swept) = collect(&args.poses, &model, paths.skeleton())?;
    let mut state = paths.skeleton().new_state();
    let mut results = paths.new_results();
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let mut writer = csv::Writer::from_path(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    writer.write_record(["pose", "muscle", "coordinate", "length_m", "moment_arm_m", "path"])?;
    // curves[muscle][k] = (angle, moment arm about the swept coordinate)
    let mut curves: Vec<Vec<(f64, f64)>> = vec![Vec::new(); paths.names().len()];
    for pose in &poses {
        paths.skeleton().update(&pose.free, &mut state);
        if let (Some(fit), Some(fitted_state)) = (&fitted, fitted_state.as_mut()) {
            fit.evaluate(&pose.free, fitted_state);
        }
        let n = free_names.len();
        for (m, result) in results.iter_mut().enumerate() {
            match fitted_state.as_ref().filter(|_| from_fit(m)) {
                // The fit the engine runs on; OpenSim's wrapping only where there is no reliable fit.
                Some(fitted_state) => {
                    result.length = fitted_state.lengths[m];
                    result.moment_arms.clear();
                    result.moment_arms.extend_from_slice(&fitted_state.moment_arms[m * n..(m + 1) * n]);
                }
                None => paths.evaluate(&state, m, result),
            }
        }
        for (m, result) in results.iter().enumerate() {
            if !result.length.is_finite() {
                bail!("pose {}: muscle {} has a non-finite length", pose.name, paths.names()[m]);
            }
            let path = if from_fit(m) { "fitted" } else { "exact" };
            for (j, name) in free_names.iter().enumerate() {
                writer.write_record([
                    pose.name.as_str(),
                    paths.names()[m].as_str(),
                    name.as_str(),
                    &format!("{:.9e}", result.length),
                    &format!("{:.9e}", result.moment_arms[j]),
                    path,
                ])?;
            }
            if let (Some(angle), Some(coordinate)) = (pose.swept_deg, swept) {
                curves[m].push((angle, result.moment_arms[coordinate]));
            }
        }
    }
    writer.flush()?;
    let fitted_count = (0..paths.names().len()).filter(|&m| from_fit(m)).count();
    let source = match args.path_model {
        PathChoice::Exact => "OpenSim's wrapping, exact".to_string(),
        PathChoice::Fitted => format!("the path fit for {fitted_count} muscles, exact wrapping for {}", paths.names().len() - fitted_count),
    };
    println!("{} poses x {} muscles x {} coordinates ({source}) -> {}", poses.len(), paths.names().len(), free_names.len(), args.out.display());
    if let (Some(dir), Some(coordinate)) = (&args.plot, swept) {
        let written = crate::plot::moment_arm_plots(dir, &free_names[coordinate], paths.names(), &curves)?;
        println!("plots: {}", written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "));
    }
    Ok(())
}

/// `sinew moment-arms` on an MJCF file: each muscle's tendon length and moment arms
/// `r = −∂l/∂q` (the negated `ten_J`, through the couplings) from MuJoCo's wrapping
/// ([`sinew_mjcf::TendonPaths`]); the `path` column says `mujoco`.
fn run_mjcf(args: &Args) -> anyhow::Result<()> {
    let mjcf = super::load_mjcf(&args.poses.model)?;
    let model = &mjcf.model;
    let skeleton = sinew_model::Skeleton::new(model)?;
    let tendons = sinew_mjcf::TendonPaths::new(&mjcf);
    let free_names: Vec<String> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let muscle_names: Vec<String> = mjcf.muscles.iter().map(|m| m.name.clone()).collect();
    let (poses, swept) = collect(&args.poses, model, &skeleton)?;
    let mut state = skeleton.new_state();
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    let mut writer = csv::Writer::from_path(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    writer.write_record(["pose", "muscle", "coordinate", "length_m", "moment_arm_m", "path"])?;
    let mut curves: Vec<Vec<(f64, f64)>> = vec![Vec::new(); muscle_names.len()];
    for pose in &poses {
        skeleton.update(&pose.free, &mut state);
        let evaluated = tendons.evaluate(&state);
        for (m, muscle) in mjcf.muscles.iter().enumerate() {
            let length = evaluated.lengths[muscle.tendon];
            if !length.is_finite() {
                bail!("pose {}: muscle {} has a non-finite length", pose.name, muscle.name);
            }
            let row = evaluated.row(muscle.tendon);
            for (j, name) in free_names.iter().enumerate() {
                writer.write_record([
                    pose.name.as_str(),
                    muscle.name.as_str(),
                    name.as_str(),
                    &format!("{length:.9e}"),
                    &format!("{:.9e}", -row[j]),
                    "mujoco",
                ])?;
            }
            if let (Some(angle), Some(coordinate)) = (pose.swept_deg, swept) {
                curves[m].push((angle, -row[coordinate]));
            }
        }
    }
    writer.flush()?;
    println!("{} poses x {} muscles x {} coordinates (MuJoCo's wrapping, exact) -> {}", poses.len(), muscle_names.len(), free_names.len(), args.out.display());
    if let (Some(dir), Some(coordinate)) = (&args.plot, swept) {
        let written = crate::plot::moment_arm_plots(dir, &free_names[coordinate], &muscle_names, &curves)?;
        println!("plots: {}", written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>().join(", "));
    }
    Ok(())
}
