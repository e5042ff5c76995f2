//! `sinew fit-paths`: fits every muscle path of a model with polynomials (the engine's fast
//! path model, `sinew_path::fit`) and writes the fit as JSON beside the model.

use anyhow::Context;
use indicatif::{ProgressBar, ProgressStyle};
use sinew_path::fit::{FitOptions, FitProgress, PathFit};
use sinew_path::PathSet;
use std::path::PathBuf;

/// Arguments of `sinew fit-paths`.
#[derive(clap::Args)]
pub struct Args {
    /// Model: an embedded name (`mobl_arms`, `arm26`), a sinew .json or an OpenSim .osim file.
    #[arg(long, default_value = "mobl_arms")]
    model: String,
    /// Where to write the fit (JSON).
    #[arg(long, short)]
    out: PathBuf,
    /// Threads sampling the exact paths.
    #[arg(long, default_value_t = 2)]
    threads: usize,
}

/// Runs the command: samples the exact paths, fits, prints a line per muscle (degree, outlying
/// samples, validation errors) and a JSON summary as the last line.
pub fn run(args: Args) -> anyhow::Result<()> {
    let inputs = super::model_file(&args.model).into_iter().collect::<Vec<_>>();
    super::output::refuse_overwriting([args.out.clone()], inputs.iter().map(PathBuf::as_path))?;
    let model = super::load_model(&args.model)?;
    let paths = PathSet::new(&model)?;
    let options = FitOptions { threads: args.threads.max(1), ..FitOptions::default() };
    let bar = ProgressBar::new(model.muscles.len() as u64);
    bar.set_style(ProgressStyle::with_template("{bar:40} {pos}/{len} muscles {msg} [{elapsed}]").expect("a valid template"));
    let fit = PathFit::fit(&model, &paths, &options, |event| match event {
        FitProgress::Sampling { muscles, samples } => bar.set_message(format!("sampling {} muscle(s) at {samples} poses", muscles.len())),
        FitProgress::Fitted { muscle, degree, report } => {
            let line = format!(
                "{muscle:10} degree {degree:2}  outliers {:4}/{:4}  length RMS {:.4} max {:.4} mm  moment arm RMS {:.3} max {:.3} mm",
                report.outliers,
                report.samples,
                report.length_rms * 1e3,
                report.length_max * 1e3,
                report.moment_arm_rms * 1e3,
                report.moment_arm_max * 1e3
            );
            bar.suspend(|| eprintln!("{line}"));
            bar.inc(1);
        }
    })?;
    bar.finish_and_clear();
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    std::fs::write(&args.out, fit.to_json()).with_context(|| format!("writing {}", args.out.display()))?;
    let within = fit.muscles.iter().filter(|m| m.report.length_max <= 1e-4 && m.report.moment_arm_max <= 1e-3).count();
    println!(
        "{}",
        serde_json::json!({
            "muscles": fit.muscles.len(),
            "within_0.1mm_and_1mm": within,
            "worst_length_rms_m": fit.muscles.iter().map(|m| m.report.length_rms).fold(0.0, f64::max),
            "out": args.out.display().to_string(),
        })
    );
    Ok(())
}
