//! `sinew import <model.osim | model.xml> -o <out.json>`.

use anyhow::Context;
use std::path::PathBuf;

/// Arguments of `sinew import`.
#[derive(clap::Args)]
pub struct Args {
    /// The OpenSim 4.x model file, or a MuJoCo MJCF `.xml` (written as sinew's JSON of an MJCF
    /// model: skeleton, joints, sites, wrapping geoms, tendons, muscles; meshes not needed after).
    model: PathBuf,
    /// Where to write sinew's model (JSON).
    #[arg(short, long)]
    out: PathBuf,
}

/// Imports, writes the model, prints the warnings (stderr), the summary, and last the counts as
/// one JSON line (stdout).
pub fn run(args: Args) -> anyhow::Result<()> {
    super::output::refuse_overwriting([args.out.clone()], [args.model.as_path()])?;
    if args.model.extension().is_some_and(|e| e.eq_ignore_ascii_case("xml")) {
        let mjcf = sinew_mjcf::import_file(&args.model)?;
        if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
        }
        std::fs::write(&args.out, mjcf.to_json()).with_context(|| format!("writing {}", args.out.display()))?;
        let summary = mjcf.summary();
        println!("imported {} -> {} (MJCF)", args.model.display(), args.out.display());
        println!("{summary}");
        println!("{}", summary.to_json_line());
        return Ok(());
    }
    let import = sinew_osim::import_file(&args.model)?;
    for warning in &import.warnings {
        eprintln!("warning: {warning}");
    }
    if let Some(dir) = args.out.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    }
    std::fs::write(&args.out, import.model.to_json()).with_context(|| format!("writing {}", args.out.display()))?;
    let summary = import.model.summary();
    println!("imported {} -> {}", args.model.display(), args.out.display());
    println!("{summary}");
    println!("warnings               {}", import.warnings.len());
    println!("{}", summary.to_json_line());
    Ok(())
}
