//! `sinew serve`: the live mode — UDP inputs in, the simulation at 1 kHz in real time, muscle
//! states out as UDP JSON datagrams; latency statistics at the end.

use anyhow::Context;
use sinew_lab::live::{serve, ServeConfig};
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Arguments of `sinew serve`.
#[derive(clap::Args)]
pub struct Args {
    /// Model: an embedded name, a sinew .json or an OpenSim .osim file.
    #[arg(long, default_value = "mobl_arms")]
    model: String,
    /// Configuration (RON): `(listen: "127.0.0.1:9870", send_to: "127.0.0.1:9871", send_rate: 100.0,
    /// duration: None, controller: (kp: 50.0, ki: 0.01, kd: 3.333), body_id: None, leap_to_camera:
    /// None, hand_max_age: 0.05)`.
    #[arg(long)]
    config: PathBuf,
    /// Folder for the recordings.
    #[arg(long, default_value = "runs/serve")]
    out: PathBuf,
}

/// Runs the command until its duration ends or Ctrl-C.
pub fn run(args: Args) -> anyhow::Result<()> {
    let model = super::load_model(&args.model)?;
    let text = std::fs::read_to_string(&args.config).with_context(|| format!("reading {}", args.config.display()))?;
    let config: ServeConfig = ron::from_str(&text).map_err(|e| anyhow::anyhow!("{}:{}:{}: {}", args.config.display(), e.span.start.line, e.span.start.col, e.code))?;
    let stop = Arc::new(AtomicBool::new(false));
    {
        let stop = stop.clone();
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::Relaxed));
    }
    eprintln!("listening on {}, sending to {} at {} Hz (Ctrl-C stops)", config.listen, config.send_to, config.send_rate);
    let report = serve(&model, &config, &args.out, &stop)?;
    for warning in &report.warnings {
        eprintln!("warning: {warning}");
    }
    let ms = |q: f64| report.latency_quantile(q).map_or("—".to_string(), |v| format!("{:.3}", v * 1e3));
    println!(
        "{} ticks ({} late), {} input frames used, {} superseded by a newer one within a tick; Leap hands used {} (+{} superseded, {} unusable), body frames with a hand {}; datagrams received {}, rejected {}, out of order {}, frames dropped {}, inputs unusable {}; {} outputs sent, {} refused (no listener); latency median {} ms, 99th percentile {} ms",
        report.ticks, report.late_ticks, report.frames_used, report.superseded, report.hand_frames_used, report.hand_superseded, report.hand_frames_unusable, report.body_frames_with_hand, report.received, report.rejected, report.out_of_order, report.dropped, report.unusable, report.sent, report.undelivered, ms(0.5), ms(0.99)
    );
    match report.error {
        Some(error) => anyhow::bail!("stopped: {error} (recordings in {})", args.out.display()),
        None => Ok(()),
    }
}
