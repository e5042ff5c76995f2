//! `sinew experiment step-response`: the article's elbow tracking experiment.

use anyhow::Context;
use plotters::prelude::*;
use sinew_lab::experiment::{run_all, run_cmc, table, StepCase, SPEEDS};
use std::path::PathBuf;

/// Arguments of `sinew experiment`.
#[derive(clap::Args)]
pub struct Args {
    /// Which experiment (`step-response`).
    name: String,
    /// Model (embedded name or file).
    #[arg(long, default_value = "mobl_arms")]
    model: String,
    /// Output folder for the table (Markdown, CSV) and plots.
    #[arg(long, default_value = "runs/step-response")]
    out: PathBuf,
    /// The controller: `pid` (the article's length PID with its five gain sets, the article's
    /// table) or `cmc` (computed muscle control with its default gains).
    #[arg(long, default_value = "pid", value_parser = ["pid", "cmc"])]
    controller: String,
    /// Position gain `Kp` (1/s²) of computed muscle control (default: `CmcGains::default()`).
    #[arg(long)]
    kp: Option<f64>,
    /// Velocity gain `Kv` (1/s) of computed muscle control (default: `CmcGains::default()`).
    #[arg(long)]
    kv: Option<f64>,
    /// Write into `--out` even while another sinew process is writing there (its lock file).
    #[arg(long)]
    force: bool,
}

/// Runs the command.
pub fn run(args: Args) -> anyhow::Result<()> {
    anyhow::ensure!(args.name == "step-response", "unknown experiment `{}` (known: step-response)", args.name);
    let model = super::load_model(&args.model)?;
    let written: Vec<String> = ["step_response.md".to_string(), "step_response.csv".to_string()]
        .into_iter()
        .chain(SPEEDS.iter().map(|speed| format!("step_response_{speed}rad_s.svg")))
        .collect();
    let names: Vec<&str> = written.iter().map(String::as_str).collect();
    let model_file = super::model_file(&args.model);
    super::output::refuse_overwriting_in(&args.out, &names, model_file.as_deref())?;
    let (_lock, lock_warnings) = super::output::OutputLock::acquire(&args.out, args.force)?;
    for warning in &lock_warnings {
        eprintln!("warning: {warning}");
    }
    std::fs::create_dir_all(&args.out).with_context(|| format!("creating {}", args.out.display()))?;
    let progress = |c: &StepCase| eprintln!("{} rad/s, {} {:?}: final {:.1} deg", c.speed, c.controller, c.gains, c.final_angle);
    let cases = match args.controller.as_str() {
        "cmc" => {
            let mut gains = sinew_engine::CmcGains::default();
            gains.kp = args.kp.unwrap_or(gains.kp);
            gains.kv = args.kv.unwrap_or(gains.kv);
            anyhow::ensure!(
                gains.kp.is_finite() && gains.kp >= 0.0 && gains.kv.is_finite() && gains.kv >= 0.0,
                "--kp and --kv must be finite and not negative (got {} and {})",
                gains.kp,
                gains.kv
            );
            run_cmc(&model, gains, progress)?
        }
        _ => run_all(&model, progress)?,
    };
    let text = table(&cases);
    std::fs::write(args.out.join("step_response.md"), &text)?;
    let mut csv = String::from("speed,kp,kd,ki,rise_s,settling_s,overshoot_percent,lag_s,final_deg\n");
    let opt = |x: Option<f64>| x.map_or(String::new(), |v| format!("{v:.4}"));
    for c in &cases {
        csv.push_str(&format!(
            "{},{},{},{},{},{},{:.2},{},{:.2}\n",
            c.speed,
            c.gains.0,
            c.gains.1,
            c.gains.2,
            opt(c.rise),
            opt(c.settling),
            c.overshoot,
            opt(c.lag),
            c.final_angle
        ));
    }
    std::fs::write(args.out.join("step_response.csv"), csv)?;
    for speed in SPEEDS {
        let path = args.out.join(format!("step_response_{speed}rad_s.svg"));
        plot(&path, speed, cases.iter().filter(|c| c.speed == speed).collect())?;
    }
    print!("{text}");
    println!("table, CSV and plots in {}", args.out.display());
    Ok(())
}

fn plot(path: &std::path::Path, speed: f64, cases: Vec<&StepCase>) -> anyhow::Result<()> {
    let root = SVGBackend::new(path, (900, 520)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| anyhow::anyhow!("{e}"))?;
    let end = cases.iter().filter_map(|c| c.times.last()).fold(0.0f64, |m, t| m.max(*t));
    let top = cases.iter().flat_map(|c| c.angle.iter()).fold(100.0f64, |m, a| m.max(*a));
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("elbow 0→90° at {speed} rad/s"), ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(35)
        .y_label_area_size(45)
        .build_cartesian_2d(0.0..end, -5.0..top + 5.0)
        .map_err(|e| anyhow::anyhow!("{e}"))?;
    chart.configure_mesh().x_desc("time (s)").y_desc("elbow flexion (deg)").draw().map_err(|e| anyhow::anyhow!("{e}"))?;
    if let Some(first) = cases.first() {
        chart
            .draw_series(LineSeries::new(first.times.iter().copied().zip(first.target.iter().copied()), BLACK.stroke_width(1)))
            .map_err(|e| anyhow::anyhow!("{e}"))?
            .label("target")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], BLACK));
    }
    for (k, c) in cases.iter().enumerate() {
        let colour = Palette99::pick(k).to_rgba();
        chart
            .draw_series(LineSeries::new(c.times.iter().copied().zip(c.angle.iter().copied()), colour.stroke_width(2)))
            .map_err(|e| anyhow::anyhow!("{e}"))?
            .label(if c.controller == "length PID" {
                format!("Kp/Kd/Ki {}/{}/{}", c.gains.0, c.gains.1, c.gains.2)
            } else {
                format!("CMC Kp/Kv {}/{}", c.gains.0, c.gains.1)
            })
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(|e| anyhow::anyhow!("{e}"))?;
    root.present().map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(())
}
