//! `sinew view`: opens the living-lab viewer (the `sinew-viewer` binary of the `sinew-viewer`
//! crate, which holds the bevy renderer so that this tool builds without it).

use anyhow::Context;
use std::ffi::OsString;
use std::path::PathBuf;
use std::process::Command;

/// Arguments of `sinew view`: passed on to `sinew-viewer` unchanged.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scenario and the viewer's options (`sinew-viewer --help` lists them), e.g.
    /// `assets/scenarios/door.ron --replay runs/door`.
    #[arg(trailing_var_arg = true, allow_hyphen_values = true, required = true)]
    pub args: Vec<OsString>,
}

/// The `sinew-viewer` beside this executable, else the one on `PATH`.
fn viewer() -> PathBuf {
    let name = format!("sinew-viewer{}", std::env::consts::EXE_SUFFIX);
    std::env::current_exe().ok().and_then(|exe| exe.parent().map(|dir| dir.join(&name))).filter(|p| p.is_file()).unwrap_or_else(|| PathBuf::from(name))
}

/// Runs the viewer and waits for it.
pub fn run(args: Args) -> anyhow::Result<()> {
    let viewer = viewer();
    let status = Command::new(&viewer)
        .args(&args.args)
        .status()
        .with_context(|| format!("cannot start {} (build it first: cargo build --release -p sinew-viewer)", viewer.display()))?;
    anyhow::ensure!(status.success(), "the viewer exited with {status}");
    Ok(())
}
