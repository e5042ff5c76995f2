//! `sinew summary <model>`.

/// Arguments of `sinew summary`.
#[derive(clap::Args)]
pub struct Args {
    /// An embedded model name (mobl_arms, arm26, myoarm), a sinew .json file, an .osim file or a
    /// MuJoCo .xml (MJCF) file.
    #[arg(default_value = "mobl_arms")]
    model: String,
}

/// Prints the model's summary; the last line is the counts as JSON.
pub fn run(args: Args) -> anyhow::Result<()> {
    if super::is_mjcf(&args.model) {
        let mjcf = super::load_mjcf(&args.model)?;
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
