//! `sinew emg`: compare a surface-EMG recording with a run's simulated activations, as the
//! article's Table 3 (Eq. 17's on/off agreement per muscle and action) and its Fig. 19.

use anyhow::Context;
use serde_json::json;
use sinew_emg::{
    detect, envelope, mvc_peak, normalise, success_rate, Action, AnalogChannel, AnalogLayout, AnalogRecording, Band, Normalisation, OnOff, OnOffRule,
    Processing, Smoothing,
};
use sinew_input::storage::Storage;
use sinew_input::C3dFile;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The files `sinew emg` writes into its output folder besides one `emg_<muscle>.svg` per muscle.
pub const EMG_OUTPUTS: [&str; 3] = ["success_rate.csv", "success_rate.md", "on_off.csv"];

/// Arguments of `sinew emg`.
#[derive(clap::Args)]
pub struct Args {
    /// The EMG: an analog CSV export (a time column and channels; Delsys EMGworks/Trigno
    /// Discover and Vicon Nexus `Devices` exports are recognised) or a `.c3d` file's analog
    /// channels (by their `ANALOG:LABELS`, scaled as the file says, timed from its first frame).
    #[arg(long)]
    emg: PathBuf,
    /// Compare channel `<channel>` with the simulated muscle `<muscle>` (a column
    /// `<muscle>.activation` of the run's `muscles.sto`): `--map EMG1=BIClong` (repeatable).
    #[arg(long, value_parser = parse_map, required = true)]
    map: Vec<(String, String)>,
    /// The output folder of `sinew run` or `sinew track` (its `muscles.sto` is read).
    #[arg(long)]
    run: PathBuf,
    /// The actions compared over, `t0:t1` in simulation time (s), comma-separated; default: one
    /// action over the whole time EMG and simulation share.
    #[arg(long, value_parser = parse_action, value_delimiter = ',', allow_hyphen_values = true)]
    actions: Vec<Action>,
    /// The moving-window average's window (ms): the article's 75 for clean recordings, 750 for
    /// noisy ones.
    #[arg(long, default_value_t = 75.0)]
    window_ms: f64,
    /// Smooth with a linear envelope instead (2nd-order Butterworth low-pass at 6 Hz, run forward
    /// and backward) of the moving-window average.
    #[arg(long, conflicts_with = "window_ms")]
    linear_envelope: bool,
    /// The EMG is already band-passed (or is already an envelope): no 20-450 Hz band-pass.
    #[arg(long)]
    no_band_pass: bool,
    /// Normalise each channel to the peak of its envelope in this MVC recording (same layout and
    /// labels, processed the same way) instead of to the trial's maximum.
    #[arg(long)]
    mvc: Option<PathBuf>,
    /// Simulation time of the EMG's time zero: `t_sim = t_emg + offset` (s).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    offset: f64,
    /// Output folder: the Table 3 CSV and markdown, on/off times, a plot per muscle.
    #[arg(long)]
    out: PathBuf,
    /// Write into `--out` even while another sinew process is writing there (its lock file).
    #[arg(long)]
    force: bool,
}

fn parse_map(text: &str) -> Result<(String, String), String> {
    match text.split_once('=') {
        Some((channel, muscle)) if !channel.trim().is_empty() && !muscle.trim().is_empty() => Ok((channel.trim().to_string(), muscle.trim().to_string())),
        _ => Err(format!("`{text}`: expected <channel>=<muscle>")),
    }
}

fn parse_action(text: &str) -> Result<Action, String> {
    Action::parse(text).map_err(|e| e.to_string())
}

/// One compared muscle.
struct Compared {
    muscle: String,
    channel: String,
    /// Normalised EMG envelope, in simulation time: (t, value).
    emg: Vec<(f64, f64)>,
    /// Simulated activation: (t, value).
    activation: Vec<(f64, f64)>,
    emg_on: OnOff,
    simulated_on: OnOff,
}

/// The file name of a muscle's plot: characters other than letters, digits, `_` and `-` become `_`.
fn plot_name(muscle: &str) -> String {
    let safe: String = muscle.chars().map(|c| if c.is_ascii_alphanumeric() || c == '_' || c == '-' { c } else { '_' }).collect();
    format!("emg_{safe}.svg")
}

fn channel<'a>(recording: &'a AnalogRecording, label: &str) -> anyhow::Result<&'a AnalogChannel> {
    recording.channel(label).with_context(|| {
        let labels: Vec<&str> = recording.channels.iter().map(|c| c.label.as_str()).collect();
        format!("{}: no channel `{label}` (it has {})", recording.file, labels.join(", "))
    })
}

/// An analog recording: a `.c3d` file's analog channels, or a CSV export.
fn read_analog(path: &Path) -> anyhow::Result<AnalogRecording> {
    if !path.extension().is_some_and(|e| e.eq_ignore_ascii_case("c3d")) {
        return Ok(AnalogRecording::read(path)?);
    }
    let c3d = C3dFile::read(path)?;
    anyhow::ensure!(!c3d.analog.is_empty(), "{}: no analog channels (ANALOG:USED is 0)", c3d.file);
    let start = c3d.time(0);
    let channels = c3d
        .analog
        .iter()
        .map(|a| AnalogChannel {
            label: a.label.clone(),
            device: None,
            unit: (!a.unit.is_empty()).then(|| a.unit.clone()),
            rate: c3d.analog_rate,
            start,
            samples: a.samples.clone(),
        })
        .collect();
    Ok(AnalogRecording { file: c3d.file.clone(), layout: AnalogLayout::C3d, channels, warnings: c3d.warnings })
}

/// Runs the command; its last stdout line is one JSON object.
pub fn run(args: Args) -> anyhow::Result<()> {
    anyhow::ensure!(args.window_ms.is_finite() && args.window_ms > 0.0, "--window-ms {}: expected a positive duration", args.window_ms);
    anyhow::ensure!(args.offset.is_finite(), "--offset {}: expected a number of seconds", args.offset);
    let mut muscles_seen: Vec<&str> = Vec::new();
    for (_, muscle) in &args.map {
        anyhow::ensure!(!muscles_seen.contains(&muscle.as_str()), "--map: the muscle `{muscle}` is mapped twice");
        muscles_seen.push(muscle);
    }
    let muscles_file = args.run.join("muscles.sto");
    anyhow::ensure!(muscles_file.is_file(), "{}: no muscles.sto (is it the output folder of sinew run or sinew track?)", args.run.display());
    let inputs: Vec<PathBuf> = [args.emg.clone(), muscles_file.clone()].into_iter().chain(args.mvc.clone()).collect();
    let plots: Vec<String> = args.map.iter().map(|(_, m)| plot_name(m)).collect();
    let outputs = EMG_OUTPUTS.iter().map(|s| s.to_string()).chain(plots.iter().cloned()).map(|name| args.out.join(name));
    super::output::refuse_overwriting(outputs, inputs.iter().map(PathBuf::as_path))?;

    let recording = read_analog(&args.emg)?;
    let mut warnings = recording.warnings.clone();
    let mvc = args.mvc.as_deref().map(read_analog).transpose()?;
    if let Some(mvc) = &mvc {
        warnings.extend(mvc.warnings.iter().cloned());
    }
    let storage = Storage::read(&muscles_file)?;
    warnings.extend(storage.warnings.iter().cloned());
    anyhow::ensure!(storage.times.len() >= 2, "{}: {} rows: too few to compare with", muscles_file.display(), storage.times.len());
    let (sim_start, sim_end) = (storage.times[0], storage.times[storage.times.len() - 1]);

    let band = (!args.no_band_pass).then_some(Band::SURFACE_EMG);
    let smoothing =
        if args.linear_envelope { Smoothing::LinearEnvelope { cutoff: 6.0, order: 2 } } else { Smoothing::MovingAverage { window: args.window_ms / 1000.0 } };
    let processing = Processing { band, smoothing };
    let rule = OnOffRule::default();

    let mut compared = Vec::new();
    for (label, muscle) in &args.map {
        let channel = channel(&recording, label)?;
        let what = || format!("{}: channel `{label}`", recording.file);
        let raw_envelope = envelope(&channel.samples, channel.rate, &processing).with_context(what)?;
        let normalisation = match &mvc {
            Some(mvc) => {
                let reference = self::channel(mvc, label)?;
                Normalisation::Peak(mvc_peak(&reference.samples, reference.rate, &processing).with_context(|| format!("{}: channel `{label}`", mvc.file))?)
            }
            None => Normalisation::TrialMax,
        };
        let normalised = normalise(&raw_envelope, normalisation).with_context(what)?;
        let times: Vec<f64> = channel.times().iter().map(|t| t + args.offset).collect();
        let emg_on = detect(&normalised, &times, &rule).with_context(what)?;
        let column = storage.column(&format!("{muscle}.activation")).with_context(|| {
            let names: Vec<&str> = storage.labels.iter().filter_map(|l| l.strip_suffix(".activation")).collect();
            let shown = names.iter().take(12).copied().collect::<Vec<_>>().join(", ");
            format!("{}: no column `{muscle}.activation` (its muscles: {shown}{})", muscles_file.display(), if names.len() > 12 { ", ..." } else { "" })
        })?;
        let activation: Vec<f64> = storage.values.iter().map(|row| row[column]).collect();
        let simulated_on = detect(&activation, &storage.times, &rule).with_context(|| format!("{}: `{muscle}.activation`", muscles_file.display()))?;
        // Every 1 in `step` samples is plotted: at most about 4000 points a line.
        let step = (normalised.len() / 4000).max(1);
        compared.push(Compared {
            muscle: muscle.clone(),
            channel: label.clone(),
            emg: times.iter().zip(&normalised).step_by(step).map(|(&t, &v)| (t, v)).collect(),
            activation: storage.times.iter().zip(&activation).map(|(&t, &v)| (t, v)).collect(),
            emg_on,
            simulated_on,
        });
    }

    // The time EMG (every mapped channel, offset) and simulation share.
    let mut shared = (sim_start, sim_end);
    for (label, _) in &args.map {
        let c = channel(&recording, label)?;
        shared = (shared.0.max(c.start + args.offset), shared.1.min(c.time(c.samples.len().saturating_sub(1)) + args.offset));
    }
    let actions = if args.actions.is_empty() {
        vec![Action::new(shared.0, shared.1)
            .map_err(|_| anyhow::anyhow!("the EMG (offset by {} s) and the simulation ({sim_start}-{sim_end} s) share no time: check --offset", args.offset))?]
    } else {
        args.actions.clone()
    };
    for (k, action) in actions.iter().enumerate() {
        anyhow::ensure!(
            action.start >= shared.0 - 1e-9 && action.end <= shared.1 + 1e-9,
            "action {} ({}:{} s) is not within the time the EMG (offset by {} s) and the simulation share, {:.4}-{:.4} s",
            k + 1,
            action.start,
            action.end,
            args.offset,
            shared.0,
            shared.1
        );
    }

    let mut rates = Vec::new();
    for c in &compared {
        rates.push(success_rate(&c.emg_on, &c.simulated_on, &actions)?);
    }
    let overall = rates.iter().map(|r| r.mean).sum::<f64>() / rates.len() as f64;

    let (_lock, lock_warnings) = super::output::OutputLock::acquire(&args.out, args.force)?;
    warnings.extend(lock_warnings);
    write_tables(&args.out, &compared, &rates, &actions, overall, &args)?;
    for (c, plot) in compared.iter().zip(&plots) {
        crate::plot::emg_plot(&args.out.join(plot), &c.muscle, &c.channel, &c.emg, &c.activation, &c.emg_on.intervals, &c.simulated_on.intervals, &actions)?;
    }
    for warning in &warnings {
        eprintln!("warning: {warning}");
    }
    let round = |x: f64| (x * 1000.0).round() / 1000.0;
    let mut per_muscle = serde_json::Map::new();
    for (c, r) in compared.iter().zip(&rates) {
        per_muscle.insert(c.muscle.clone(), json!(round(r.mean)));
    }
    println!("Table 3 in {}", args.out.join("success_rate.md").display());
    println!("{}", json!({ "success_rate": per_muscle, "overall": round(overall), "actions": actions.len() }));
    Ok(())
}

/// `success_rate.csv` and `.md` (Table 3: Eq. 17 per muscle and action, the mean per muscle,
/// the overall mean) and `on_off.csv` (each on stretch, EMG and simulation).
fn write_tables(out: &Path, compared: &[Compared], rates: &[sinew_emg::SuccessRate], actions: &[Action], overall: f64, args: &Args) -> anyhow::Result<()> {
    let write = |name: &str, text: String| std::fs::write(out.join(name), text).with_context(|| format!("writing {}", out.join(name).display()));
    let mut csv = String::from("muscle,channel");
    for k in 0..actions.len() {
        let _ = write!(csv, ",action_{}", k + 1);
    }
    csv.push_str(",success_rate\n");
    for (c, r) in compared.iter().zip(rates) {
        let _ = write!(csv, "{},{}", c.muscle, c.channel);
        for s in &r.per_action {
            let _ = write!(csv, ",{s:.6}");
        }
        let _ = writeln!(csv, ",{:.6}", r.mean);
    }
    write("success_rate.csv", csv)?;

    let smoothing =
        if args.linear_envelope { "linear envelope (6 Hz, 2nd order, zero phase)".to_string() } else { format!("{} ms moving-window average", args.window_ms) };
    let mut md = format!(
        "# EMG against simulation (the article's Table 3)\n\nEMG `{}` ({}band-pass, rectified, {smoothing}, normalised to {}), offset {} s; simulation `{}`.\n\
         On/off: a threshold of the resting baseline's mean + max(3 SD, 10% of the range above it), held 50 ms (`sinew_emg::onoff`). \
         Eq. 17 per action: the fraction of the action during which EMG and simulation agree on whether the muscle is on.\n\n",
        args.emg.display(),
        if args.no_band_pass { "no " } else { "20-450 Hz " },
        if args.mvc.is_some() { "the MVC's peak" } else { "the trial's maximum" },
        args.offset,
        args.run.display(),
    );
    md.push_str("| muscle | channel |");
    for (k, a) in actions.iter().enumerate() {
        let _ = write!(md, " action {} ({:.2}-{:.2} s) |", k + 1, a.start, a.end);
    }
    md.push_str(" success rate |\n|---|---|");
    md.push_str(&"---:|".repeat(actions.len() + 1));
    md.push('\n');
    for (c, r) in compared.iter().zip(rates) {
        let _ = write!(md, "| {} | {} |", c.muscle, c.channel);
        for s in &r.per_action {
            let _ = write!(md, " {s:.3} |");
        }
        let _ = writeln!(md, " {:.3} |", r.mean);
    }
    let _ = write!(md, "| **overall** | |");
    for k in 0..actions.len() {
        let _ = write!(md, " {:.3} |", rates.iter().map(|r| r.per_action[k]).sum::<f64>() / rates.len() as f64);
    }
    let _ = writeln!(md, " **{overall:.3}** |");
    write("success_rate.md", md)?;

    let mut on_off = String::from("muscle,source,on,off\n");
    for c in compared {
        for (source, found) in [("emg", &c.emg_on), ("simulation", &c.simulated_on)] {
            for (on, off) in &found.intervals {
                let _ = writeln!(on_off, "{},{source},{on:.4},{off:.4}", c.muscle);
            }
        }
    }
    write("on_off.csv", on_off)
}
