//! `sinew summary <model>`.

use std::path::Path;

/// Arguments of `sinew summary`.
#[derive(clap::Args)]
pub struct Args {
    /// An embedded model name (mobl_arms, arm26), a sinew .json file, an .osim file or a MuJoCo
    /// .xml (MJCF) file.
    #[arg(default_value = "mobl_arms")]
    model: String,
}

/// Prints the model's summary; the last line is the counts as JSON.
pub fn run(args: Args) -> anyhow::Result<()> {
    if Path::new(&args.model).extension().is_some_and(|e| e.eq_ignore_ascii_case("xml")) {
        let mjcf = sinew_mjcf::import_file(&args.model)?;
        let summary = mjcf.summary();
        println!("model {} ({}, MJCF)", mjcf.model.name, mjcf.model.provenance.source_file);
        println!("{summary}");
        println!("{}", summary.to_json_line());
        return Ok(());
    }
    let model = super::load_model(&args.model)?;
    let summary = model.summary();
    println!("model {} ({})", model.name, model.provenance.source_file);
    println!("{summary}");
    println!("{}", summary.to_json_line());
    Ok(())
}
