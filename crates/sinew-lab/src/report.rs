//! The run's report: a summary table (peak force of every muscle), the article's peak-force
//! ratios, sensor summaries, and SVG plots of activation, force, joint angles and sensors over
//! time (like the article's Figs. 21 and 23). Written as `report.md` and `report.json`, each
//! first to a temporary name and then renamed, so a report on disk is always whole; a run that
//! stopped early says so at the top of both.
//!
//! Peak-force ratios: for each group of the article's Table 2 (elbow flexors BIClong, BICshort,
//! BRA, BRD; elbow extensors TRIlong, TRIlat, TRImed; deltoids DELT1, DELT2, DELT3), each
//! muscle's share of the group's summed peak force, against its share of the reference forces
//! the article cites (525.1/316.8/1177.4/276.0 N, 771.8/717.5/717.5 N, 1218.9/1103.5/201.6 N);
//! the error ratio of a muscle is `|share − reference share| / reference share`, and a group's
//! is their mean (the article's averages: 0.125, 0.03, 0.127).

use crate::record::Recording;
use crate::runner::RunOutcome;
use crate::scenario::LoadedScenario;
use crate::LabError;
use plotters::prelude::*;
use serde::Serialize;
use std::path::Path;

/// One group of the article's peak-force comparison.
pub struct RatioGroup {
    /// The group's name.
    pub name: &'static str,
    /// Its muscles.
    pub muscles: [&'static str; 4],
    /// The reference forces the article cites (N), `NaN` past the group's size.
    pub reference: [f64; 4],
    /// The article's average error ratio.
    pub article_error: f64,
}

/// The article's Table 2 groups.
pub const RATIO_GROUPS: [RatioGroup; 3] = [
    RatioGroup { name: "elbow flexors", muscles: ["BIClong", "BICshort", "BRA", "BRD"], reference: [525.1, 316.8, 1177.4, 276.0], article_error: 0.125 },
    RatioGroup { name: "elbow extensors", muscles: ["TRIlong", "TRIlat", "TRImed", ""], reference: [771.8, 717.5, 717.5, f64::NAN], article_error: 0.03 },
    RatioGroup { name: "deltoids", muscles: ["DELT1", "DELT2", "DELT3", ""], reference: [1218.9, 1103.5, 201.6, f64::NAN], article_error: 0.127 },
];

/// A group's peak-force ratios in the article's own metric: each muscle's peak force divided by
/// its group's reference muscle's (the first: BIClong, TRIlong, DELT1), against the same ratio
/// of the measured maximum forces; the error of a muscle is `|ratio − measured| / measured`, and
/// the group's is their mean with the reference muscle's zero included (the article's BICshort:
/// |0.44 − 0.603| / 0.603 = 0.266).
#[derive(Clone, Debug, Serialize)]
pub struct ArticleRatios {
    /// The group.
    pub group: String,
    /// Per muscle: name, peak force (N), ratio to the reference muscle, measured ratio, error.
    pub muscles: Vec<(String, f64, f64, f64, f64)>,
    /// Mean error (the reference's 0 included).
    pub mean_error: f64,
    /// The article's.
    pub article_error: f64,
}

/// The article's Table 2 metric on `peaks` (name, peak), see [`ArticleRatios`].
pub fn article_ratios(peaks: &[(String, f64)]) -> Vec<ArticleRatios> {
    RATIO_GROUPS
        .iter()
        .filter_map(|g| {
            let members: Vec<(usize, f64)> = g
                .muscles
                .iter()
                .enumerate()
                .filter(|(_, m)| !m.is_empty())
                .map(|(k, m)| peaks.iter().find(|(n, _)| n == m).map(|(_, p)| (k, *p)))
                .collect::<Option<_>>()?;
            let reference_peak = members.first().map_or(0.0, |(_, p)| *p);
            let muscles: Vec<(String, f64, f64, f64, f64)> = members
                .iter()
                .map(|&(k, p)| {
                    let ratio = if reference_peak > 0.0 { p / reference_peak } else { f64::NAN };
                    let measured = g.reference[k] / g.reference[0];
                    (g.muscles[k].to_string(), p, ratio, measured, (ratio - measured).abs() / measured)
                })
                .collect();
            let mean_error = muscles.iter().map(|m| m.4).sum::<f64>() / muscles.len() as f64;
            Some(ArticleRatios { group: g.name.to_string(), muscles, mean_error, article_error: g.article_error })
        })
        .collect()
}

/// How closely a coordinate followed its target.
#[derive(Clone, Debug, Serialize)]
pub struct Tracking {
    /// The coordinate.
    pub coordinate: String,
    /// RMS of simulated − target after the first 200 ms (deg), over the rows counted.
    pub rms_deg: f64,
    /// Largest |simulated − target| over those rows (deg).
    pub max_deg: f64,
    /// The delay (s, 0-0.5 in 5 ms steps) of the target that best matches the simulated angle:
    /// how far behind it runs.
    pub lag_s: f64,
    /// Rows counted (elv_angle: only where shoulder_elv ≥ 15°).
    pub rows: usize,
}

/// Tracking RMS (deg) above which a report warns that the motion was not followed.
pub const TRACKING_WARNING_DEG: f64 = 5.0;

/// Below this shoulder elevation (deg) elv_angle is not counted: there only the sum of
/// elv_angle and shoulder_rot is defined (the arm hangs along the axis elv_angle turns about).
pub const GIMBAL_ELEVATION_DEG: f64 = 15.0;

/// Tracking figures of every coordinate of `coordinates` (simulated and `_target` columns, deg).
pub fn tracking(coordinates: &Recording) -> Vec<Tracking> {
    let times = coordinates.times();
    let elevation = coordinates.column("shoulder_elv");
    coordinates
        .labels()
        .iter()
        .filter(|l| !l.ends_with("_target"))
        .map(|c| {
            let (sim, target) = (coordinates.column(c).unwrap_or_default(), coordinates.column(&format!("{c}_target")).unwrap_or_default());
            let counted: Vec<usize> = (0..times.len().min(sim.len()).min(target.len()))
                .filter(|&k| times[k] >= 0.2)
                .filter(|&k| c != "elv_angle" || elevation.as_ref().is_none_or(|e| e[k] >= GIMBAL_ELEVATION_DEG))
                .collect();
            let errors: Vec<f64> = counted.iter().map(|&k| sim[k] - target[k]).collect();
            let rms = if errors.is_empty() { f64::NAN } else { (errors.iter().map(|e| e * e).sum::<f64>() / errors.len() as f64).sqrt() };
            let max = errors.iter().fold(0.0f64, |m, e| m.max(e.abs()));
            // The lag: the shift of the target (in rows) that minimises the mismatch.
            let step = if times.len() > 1 { times[1] - times[0] } else { 0.01 };
            let mut best = (f64::INFINITY, 0.0);
            for shift in 0..=((0.5 / step.max(1e-6)).round() as usize) {
                let (mut sum, mut count) = (0.0, 0usize);
                for &k in &counted {
                    if k >= shift {
                        sum += (sim[k] - target[k - shift]).powi(2);
                        count += 1;
                    }
                }
                if count > 0 && sum / (count as f64) < best.0 - 1e-12 {
                    best = (sum / count as f64, shift as f64 * step);
                }
            }
            Tracking { coordinate: c.clone(), rms_deg: rms, max_deg: max, lag_s: best.1, rows: counted.len() }
        })
        .collect()
}

/// A group's ratios in a run.
#[derive(Clone, Debug, Serialize)]
pub struct GroupRatios {
    /// The group.
    pub group: String,
    /// Per muscle: name, peak force (N), share, reference share, error ratio.
    pub muscles: Vec<(String, f64, f64, f64, f64)>,
    /// Mean error ratio.
    pub mean_error: f64,
    /// The article's.
    pub article_error: f64,
}

/// The machine-readable report.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// Scenario name.
    pub scenario: String,
    /// Whether the whole duration ran.
    pub complete: bool,
    /// Why not.
    pub stopped_because: Option<String>,
    /// Simulated time (s).
    pub simulated_seconds: f64,
    /// Wall-clock time (s).
    pub wall_seconds: f64,
    /// Warnings.
    pub warnings: Vec<String>,
    /// Peak force of every muscle (N), model order.
    pub peak_forces: Vec<(String, f64)>,
    /// Mean and peak activation of every muscle.
    pub activations: Vec<(String, f64, f64)>,
    /// The article's peak-force ratios.
    pub ratios: Vec<GroupRatios>,
    /// Per sensor column: minimum, maximum, final value.
    pub sensors: Vec<(String, f64, f64, f64)>,
    /// RMS of simulated minus target angle per coordinate after the first 200 ms (deg;
    /// elv_angle only where shoulder_elv ≥ 15°).
    pub rms_deg: Vec<(String, f64)>,
    /// Tracking per coordinate: RMS, largest error, lag.
    pub tracking: Vec<Tracking>,
    /// Whether every coordinate followed its target within [`TRACKING_WARNING_DEG`] RMS.
    pub motion_followed: bool,
    /// The article's Table 2 in its own metric (ratios to each group's reference muscle).
    pub article_ratios: Vec<ArticleRatios>,
    /// The controller.
    pub controller: String,
    /// The muscle law (`MuJoCo`, the article's; `Millard2012Rigid`, OpenSim's).
    pub muscle_law: String,
    /// The skeleton's integrator (`GeneralizedAlpha`, the default; `RungeKutta4`, ...).
    pub integrator: String,
    /// Residual generalized forces the muscles could not make (computed muscle control).
    pub residuals: Option<ResidualReport>,
}

/// The residuals of a run: what the muscles could not make.
#[derive(Clone, Debug, Serialize)]
pub struct ResidualReport {
    /// Ticks solved.
    pub ticks: u64,
    /// Ticks with a residual above the controller's flag.
    pub flagged_ticks: u64,
    /// The flag (N m).
    pub flag_nm: f64,
    /// Per coordinate: name, RMS (N m), largest magnitude (N m), when (s).
    pub per_coordinate: Vec<(String, f64, f64, f64)>,
    /// Optimisations that failed (excitations held).
    pub failures: u64,
}

fn peak(values: &[f64]) -> f64 {
    values.iter().fold(0.0f64, |m, v| m.max(*v))
}

/// The peak-force ratios of `peaks` (name, peak).
pub fn ratios(peaks: &[(String, f64)]) -> Vec<GroupRatios> {
    RATIO_GROUPS
        .iter()
        .filter_map(|g| {
            let members: Vec<(usize, f64)> = g
                .muscles
                .iter()
                .enumerate()
                .filter(|(_, m)| !m.is_empty())
                .map(|(k, m)| peaks.iter().find(|(n, _)| n == m).map(|(_, p)| (k, *p)))
                .collect::<Option<_>>()?;
            let total: f64 = members.iter().map(|(_, p)| p).sum();
            let reference_total: f64 = members.iter().map(|(k, _)| g.reference[*k]).sum();
            let muscles: Vec<(String, f64, f64, f64, f64)> = members
                .iter()
                .map(|&(k, p)| {
                    let share = if total > 0.0 { p / total } else { 0.0 };
                    let reference = g.reference[k] / reference_total;
                    (g.muscles[k].to_string(), p, share, reference, (share - reference).abs() / reference)
                })
                .collect();
            let mean_error = muscles.iter().map(|m| m.4).sum::<f64>() / muscles.len() as f64;
            Some(GroupRatios { group: g.name.to_string(), muscles, mean_error, article_error: g.article_error })
        })
        .collect()
}

/// Writes the report and plots for a finished (or stopped) run.
pub fn write(loaded: &LoadedScenario, outcome: &RunOutcome) -> Result<(), LabError> {
    let out = &outcome.out;
    let r = &outcome.recordings;
    let (coordinates, muscles, sensors, names) = (&r.coordinates, &r.muscles, &r.sensors, &r.muscle_names);
    let peak_forces: Vec<(String, f64)> = names.iter().map(|m| (m.clone(), muscles.column(&format!("{m}.force")).map_or(0.0, |v| peak(&v)))).collect();
    let activations = names
        .iter()
        .map(|m| {
            let a = muscles.column(&format!("{m}.activation")).unwrap_or_default();
            let mean = if a.is_empty() { 0.0 } else { a.iter().sum::<f64>() / a.len() as f64 };
            (m.clone(), mean, peak(&a))
        })
        .collect();
    let sensor_summary = sensors
        .labels()
        .iter()
        .map(|label| {
            let v = sensors.column(label).unwrap_or_default();
            let (lo, hi) = v.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)));
            (label.clone(), lo, hi, v.last().copied().unwrap_or(f64::NAN))
        })
        .collect();
    let tracking = tracking(coordinates);
    let rms_deg: Vec<(String, f64)> = tracking.iter().map(|t| (t.coordinate.clone(), t.rms_deg)).collect();
    let motion_followed = tracking.iter().all(|t| t.rms_deg.is_nan() || t.rms_deg <= TRACKING_WARNING_DEG);
    let mut warnings = outcome.warnings.clone();
    let residuals = outcome.residuals.as_ref().map(|summary| ResidualReport {
        ticks: summary.ticks,
        flagged_ticks: summary.flagged_ticks,
        flag_nm: match loaded.scenario.controller {
            crate::scenario::ControllerSpec::Cmc { residual_flag, .. } => residual_flag,
            _ => f64::NAN,
        },
        per_coordinate: outcome
            .coordinate_names
            .iter()
            .enumerate()
            .map(|(j, c)| {
                let rms = (summary.sum_of_squares.get(j).copied().unwrap_or(0.0) / summary.ticks.max(1) as f64).sqrt();
                let (largest, at) = summary.largest.get(j).copied().unwrap_or((0.0, 0.0));
                (c.clone(), rms, largest, at)
            })
            .collect(),
        failures: summary.failures,
    });
    if let Some(r) = &residuals {
        if r.flagged_ticks > 0 {
            let worst = r.per_coordinate.iter().max_by(|a, b| a.2.total_cmp(&b.2));
            if let Some((c, _, largest, at)) = worst {
                warnings.insert(0, format!("the muscles could not make the motion's torques on {} of {} ticks: residuals above {} N m, the largest {largest:.1} N m on {c} at t = {at:.2} s (see the residuals table and residuals.sto)", r.flagged_ticks, r.ticks, r.flag_nm));
            }
        }
        if r.failures > 0 {
            warnings.insert(
                0,
                format!(
                    "{} static optimisations failed (excitations held): {}",
                    r.failures,
                    outcome.residuals.as_ref().and_then(|s| s.first_failure.clone()).unwrap_or_default()
                ),
            );
        }
    }
    if !motion_followed {
        let off: Vec<String> =
            tracking.iter().filter(|t| t.rms_deg > TRACKING_WARNING_DEG).map(|t| format!("{} {:.1}° RMS", t.coordinate, t.rms_deg)).collect();
        warnings.insert(0, format!("THE MOTION WAS NOT FOLLOWED: {} (more than {TRACKING_WARNING_DEG}° RMS)", off.join(", ")));
    }
    let report = Report {
        scenario: loaded.scenario.name.clone(),
        complete: outcome.complete,
        stopped_because: outcome.stopped_because.clone(),
        simulated_seconds: outcome.simulated,
        wall_seconds: outcome.wall,
        warnings,
        ratios: ratios(&peak_forces),
        article_ratios: article_ratios(&peak_forces),
        tracking,
        motion_followed,
        controller: outcome.controller.clone(),
        muscle_law: format!("{:?}", loaded.scenario.muscle_law),
        integrator: format!("{:?}", loaded.scenario.integrator),
        residuals,
        peak_forces,
        activations,
        sensors: sensor_summary,
        rms_deg,
    };
    plots(out, coordinates, muscles, sensors)?;
    let json = serde_json::to_string_pretty(&report).map_err(|e| LabError::Output(e.to_string()))?;
    write_whole(&out.join("report.json"), &json)?;
    write_whole(&out.join("report.md"), &markdown(loaded, &report))
}

fn write_whole(path: &Path, text: &str) -> Result<(), LabError> {
    let partial = path.with_extension("partial");
    std::fs::write(&partial, text).map_err(|e| LabError::Output(format!("{}: {e}", partial.display())))?;
    std::fs::rename(&partial, path).map_err(|e| LabError::Output(format!("{}: {e}", path.display())))
}

fn markdown(loaded: &LoadedScenario, r: &Report) -> String {
    let mut text = String::new();
    let line = |text: &mut String, s: String| {
        text.push_str(&s);
        text.push('\n');
    };
    line(&mut text, format!("# sinew run: {}", r.scenario));
    if !r.complete {
        line(&mut text, format!("\n**INCOMPLETE: stopped at t = {:.3} s — {}**", r.simulated_seconds, r.stopped_because.as_deref().unwrap_or("")));
    }
    if let Some(w) = r.warnings.iter().find(|w| w.starts_with("THE MOTION WAS NOT FOLLOWED")) {
        line(&mut text, format!("\n**WARNING: {w}**"));
    }
    if !loaded.scenario.description.is_empty() {
        line(&mut text, format!("\n{}", loaded.scenario.description));
    }
    let law = match loaded.scenario.muscle_law {
        sinew_engine::MuscleLaw::MuJoCo => "the article's (MuJoCo's curves on calibrated length ranges)",
        sinew_engine::MuscleLaw::Millard2012Rigid => "OpenSim's Millard 2012 with a rigid tendon",
        sinew_engine::MuscleLaw::Millard2012Elastic => "OpenSim's Millard 2012 with the model's elastic tendons",
    };
    line(&mut text, format!("\nController: {}. Muscle law: {law}.", r.controller));
    line(
        &mut text,
        format!(
            "\nSimulated {:.2} s in {:.2} s of wall-clock time ({:.2}x real time).",
            r.simulated_seconds,
            r.wall_seconds,
            r.simulated_seconds / r.wall_seconds.max(1e-9)
        ),
    );
    if !r.warnings.is_empty() {
        line(&mut text, format!("\n## Warnings ({})\n", r.warnings.len()));
        for w in &r.warnings {
            line(&mut text, format!("- {w}"));
        }
    }
    line(&mut text, "\n## Peak-force ratios, the article's Table 2 metric (ratio to the group's reference muscle)\n".into());
    line(&mut text, "| group | muscle | peak force (N) | ratio to reference | measured ratio | error |".into());
    line(&mut text, "|---|---|---|---|---|---|".into());
    for g in &r.article_ratios {
        for (m, p, ratio, measured, error) in &g.muscles {
            line(&mut text, format!("| {} | {m} | {p:.1} | {ratio:.3} | {measured:.3} | {error:.3} |", g.group));
        }
        line(&mut text, format!("| {} | **mean** (reference's 0 included) | | | | **{:.3}** (article {:.3}) |", g.group, g.mean_error, g.article_error));
    }
    line(&mut text, "\n## Peak-force shares of the group (sinew's earlier metric, not the article's)\n".into());
    line(&mut text, "| group | muscle | peak force (N) | share | reference share | error ratio |".into());
    line(&mut text, "|---|---|---|---|---|---|".into());
    for g in &r.ratios {
        for (m, p, share, reference, error) in &g.muscles {
            line(&mut text, format!("| {} | {m} | {p:.1} | {share:.3} | {reference:.3} | {error:.3} |", g.group));
        }
        line(&mut text, format!("| {} | **mean** | | | | **{:.3}** (article {:.3}) |", g.group, g.mean_error, g.article_error));
    }
    line(&mut text, format!("\n## Tracking (simulated − target after 200 ms; elv_angle only where shoulder_elv ≥ {GIMBAL_ELEVATION_DEG}°, below which only the sum of elv_angle and shoulder_rot is defined)\n"));
    line(&mut text, "| coordinate | RMS (deg) | largest (deg) | lag (ms) | rows |\n|---|---|---|---|---|".into());
    for t in &r.tracking {
        line(&mut text, format!("| {} | {:.2} | {:.2} | {:.0} | {} |", t.coordinate, t.rms_deg, t.max_deg, t.lag_s * 1000.0, t.rows));
    }
    if let Some(worst) = r.tracking.iter().max_by(|a, b| a.lag_s.total_cmp(&b.lag_s)) {
        line(&mut text, format!("\nWorst lag: {} ms ({}).", (worst.lag_s * 1000.0).round(), worst.coordinate));
    }
    if let Some(res) = &r.residuals {
        line(
            &mut text,
            format!(
                "\n## Residuals (generalized forces the muscles could not make; not applied)\n\n{} of {} ticks above {} N m; {} failed optimisations.\n",
                res.flagged_ticks, res.ticks, res.flag_nm, res.failures
            ),
        );
        line(&mut text, "| coordinate | RMS (N m) | largest (N m) | at (s) |\n|---|---|---|---|".into());
        for (c, rms, largest, at) in &res.per_coordinate {
            line(&mut text, format!("| {c} | {rms:.3} | {largest:.2} | {at:.2} |"));
        }
    }
    line(&mut text, "\n## Sensors\n".into());
    line(&mut text, "| signal | min | max | final |\n|---|---|---|---|".into());
    for (s, lo, hi, last) in &r.sensors {
        line(&mut text, format!("| {s} | {lo:.3} | {hi:.3} | {last:.3} |"));
    }
    line(&mut text, "\n## Peak force and activation of every muscle\n".into());
    line(&mut text, "| muscle | peak force (N) | mean activation | peak activation |\n|---|---|---|---|".into());
    for ((m, p), (_, mean, top)) in r.peak_forces.iter().zip(&r.activations) {
        line(&mut text, format!("| {m} | {p:.1} | {mean:.3} | {top:.3} |"));
    }
    line(&mut text, "\nPlots: `activation.svg`, `force.svg`, `angles.svg`, `sensors.svg`. Recordings: `coordinates.sto`/`.csv` (deg), `muscles.sto`/`.csv`, `hand_load.sto`/`.csv`, `sensors.sto`/`.csv`.".into());
    text
}

/// The muscles plotted (those the model has).
const PLOTTED: [&str; 10] = ["DELT1", "DELT2", "DELT3", "CORB", "BIClong", "BICshort", "BRA", "BRD", "TRIlong", "PECM1"];

fn plots(out: &Path, coordinates: &Recording, muscles: &Recording, sensors: &Recording) -> Result<(), LabError> {
    let series = |recording: &Recording, labels: Vec<String>| -> Vec<(String, Vec<f64>)> {
        labels.into_iter().filter_map(|l| recording.column(&l).map(|v| (l, v))).collect()
    };
    let activation = series(muscles, PLOTTED.iter().map(|m| format!("{m}.activation")).collect());
    plot(&out.join("activation.svg"), "activation", muscles.times(), &activation)?;
    let force = series(muscles, PLOTTED.iter().map(|m| format!("{m}.force")).collect());
    plot(&out.join("force.svg"), "muscle force (N)", muscles.times(), &force)?;
    let angles = series(coordinates, coordinates.labels().to_vec());
    plot(&out.join("angles.svg"), "angle (deg); thin lines: targets", coordinates.times(), &angles)?;
    let traces = series(sensors, sensors.labels().to_vec());
    plot(&out.join("sensors.svg"), "sensor value (N, m, fraction)", sensors.times(), &traces)
}

fn plot(path: &Path, y_label: &str, times: &[f64], series: &[(String, Vec<f64>)]) -> Result<(), LabError> {
    let error = |e: String| LabError::Output(format!("{}: {e}", path.display()));
    let root = SVGBackend::new(path, (1000, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| error(e.to_string()))?;
    let t_end = times.last().copied().unwrap_or(1.0).max(1e-3);
    let (lo, hi) = series.iter().flat_map(|(_, v)| v.iter()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| (a.min(*x), b.max(*x)));
    let (lo, hi) = if lo.is_finite() && hi > lo { (lo, hi) } else { (0.0, 1.0) };
    let pad = 0.05 * (hi - lo);
    let mut chart = ChartBuilder::on(&root)
        .margin(12)
        .x_label_area_size(36)
        .y_label_area_size(60)
        .build_cartesian_2d(0.0..t_end, (lo - pad)..(hi + pad))
        .map_err(|e| error(e.to_string()))?;
    chart.configure_mesh().x_desc("time (s)").y_desc(y_label).draw().map_err(|e| error(e.to_string()))?;
    for (k, (label, values)) in series.iter().enumerate() {
        let colour = Palette99::pick(k % 20).to_rgba();
        let points = times.iter().copied().zip(values.iter().copied());
        let style = if label.ends_with("_target") { colour.stroke_width(1) } else { colour.stroke_width(2) };
        chart
            .draw_series(LineSeries::new(points, style))
            .map_err(|e| error(e.to_string()))?
            .label(label.clone())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour));
    }
    chart.configure_series_labels().background_style(WHITE.mix(0.8)).border_style(BLACK).draw().map_err(|e| error(e.to_string()))?;
    root.present().map_err(|e| error(e.to_string()))
}
