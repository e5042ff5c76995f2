//! `sinew serve`: the live mode — UDP inputs in, the simulation at 1 kHz in real time, muscle
//! states out as UDP JSON datagrams; latency statistics at the end.

use anyhow::Context;
use sinew_lab::live::{serve, ServeConfig};
use std::path::PathBuf;

/// Arguments of `sinew serve`.
#[derive(clap::Args)]
pub struct Args {
    /// Model: an embedded name, a sinew .json or an OpenSim .osim file.
    #[arg(long, default_value = "mobl_arms")]
    model: String,
    /// Configuration (RON): `(listen: "127.0.0.1:9870", send_to: "127.0.0.1:9871", send_rate: 100.0,
    /// duration: None, controller: Some(Cmc(kp: 1600.0, kv: 80.0)), body_id: None, leap_to_camera:
    /// None, hand_max_age: 0.05)`.
    #[arg(long)]
    config: PathBuf,
    /// Folder for the recordings.
    #[arg(long, default_value = "runs/serve")]
    out: PathBuf,
    /// Write into `--out` even while another sinew process is writing there (its lock file).
    #[arg(long)]
    force: bool,
}

/// Runs the command until its duration ends, Ctrl-C or SIGTERM.
pub fn run(args: Args) -> anyhow::Result<()> {
    let model = super::load_model(&args.model)?;
    let text = std::fs::read_to_string(&args.config).with_context(|| format!("reading {}", args.config.display()))?;
    let config: ServeConfig =
        ron::from_str(&text).map_err(|e| anyhow::anyhow!("{}:{}:{}: {}", args.config.display(), e.span.start.line, e.span.start.col, e.code))?;
    let inputs: Vec<PathBuf> = [args.config.clone()].into_iter().chain(super::model_file(&args.model)).collect();
    super::output::refuse_overwriting_in(&args.out, &super::output::RUN_OUTPUTS, inputs.iter().map(PathBuf::as_path))?;
    let (_lock, lock_warnings) = super::output::OutputLock::acquire(&args.out, args.force)?;
    for warning in &lock_warnings {
        eprintln!("warning: {warning}");
    }
    let stop = super::stop_on_signals();
    eprintln!("listening on {}, sending to {} at {} Hz (Ctrl-C or SIGTERM stops)", config.listen, config.send_to, config.send_rate);
    let report = serve(&model, &config, &args.out, &stop)?;
    for warning in &report.warnings {
        eprintln!("warning: {warning}");
    }
    let ms = |q: f64| report.latency_quantile(q).map_or("—".to_string(), |v| format!("{:.3}", v * 1e3));
    let lateness = |q: f64| report.tick_lateness.quantile(q).map_or("—".to_string(), |v| format!("{:.3}", v * 1e3));
    let mut summary = format!(
        "{} ticks ({} late; tick start lateness median {} ms, 99th percentile {} ms; the loop at {} priority), {} input frames used, {} superseded by a newer one within a tick; Leap hands used {} (+{} superseded, {} unusable), body frames with a hand {}; datagrams received {}, rejected {}, out of order {}, frames dropped {}, inputs unusable {}; {} outputs sent, {} refused (no listener); latency median {} ms, 99th percentile {} ms",
        report.ticks,
        report.late_ticks,
        lateness(0.5),
        lateness(0.99),
        if report.realtime_priority { "real-time (SCHED_FIFO)" } else { "ordinary" },
        report.frames_used, report.superseded, report.hand_frames_used, report.hand_superseded, report.hand_frames_unusable, report.body_frames_with_hand, report.received, report.rejected, report.out_of_order, report.dropped, report.unusable, report.sent, report.undelivered, ms(0.5), ms(0.99)
    );
    for (door, opening) in &report.door_openings {
        summary.push_str(&format!("; door `{door}` opened {opening:.3} m"));
    }
    for (object, peak) in &report.peak_grasp_forces {
        summary.push_str(&format!("; peak force through the grasp on `{object}` {peak:.1} N"));
    }
    println!("{summary}");
    // report.md: the summary, marked INCOMPLETE when a signal came before the configured
    // duration ended (with no duration a signal is the usual end), or an error stopped it.
    let seconds = report.ticks as f64 * 1e-3;
    let signalled = stop.load(std::sync::atomic::Ordering::Relaxed);
    let incomplete = match (&report.error, config.duration) {
        (Some(error), _) => Some(format!("stopped at t = {seconds:.3} s: {error}")),
        (None, Some(duration)) if signalled && seconds < duration => Some(format!("stopped at t = {seconds:.3} s of {duration} s by SIGINT/Ctrl-C or SIGTERM")),
        _ => None,
    };
    let mut text = format!("# sinew serve\n\nmodel {}, configuration {}\n\n", args.model, args.config.display());
    if let Some(reason) = &incomplete {
        text.push_str(&format!("**INCOMPLETE: {reason}**\n\n"));
    } else if signalled {
        text.push_str(&format!("stopped at t = {seconds:.3} s by SIGINT/Ctrl-C or SIGTERM\n\n"));
    }
    text.push_str(&summary);
    text.push('\n');
    for warning in &report.warnings {
        text.push_str(&format!("\n- warning: {warning}"));
    }
    let path = args.out.join("report.md");
    std::fs::write(&path, text).with_context(|| format!("writing {}", path.display()))?;
    match report.error {
        Some(error) => anyhow::bail!("stopped: {error} (recordings in {})", args.out.display()),
        None => Ok(()),
    }
}
