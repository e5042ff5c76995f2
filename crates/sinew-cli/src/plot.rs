//! SVG plots.

use anyhow::Context;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The muscle group of a MoBL-ARMS / Holzbaur muscle name, for grouping plots.
pub fn muscle_group(name: &str) -> &'static str {
    const GROUPS: [(&str, &[&str]); 6] = [
        ("shoulder", &["DELT", "SUPSP", "INFSP", "SUBSC", "TMIN", "TMAJ", "PECM", "LAT", "CORB"]),
        ("elbow_flexors", &["BIC", "BRA", "BRD"]),
        ("elbow_extensors", &["TRI", "ANC"]),
        ("forearm_rotators", &["SUP", "PT", "PQ"]),
        ("wrist", &["ECR", "ECU", "FCR", "FCU", "PL"]),
        ("fingers_thumb", &["FDS", "FDP", "EDC", "EDM", "EIP", "EPL", "EPB", "FPL", "APL"]),
    ];
    GROUPS.iter().find(|(_, prefixes)| prefixes.iter().any(|p| name.starts_with(p))).map_or("other", |(group, _)| group)
}

/// One SVG per muscle group: moment arm (mm) about `coordinate` against its angle (deg).
/// Muscles whose moment arm stays under 0.1 mm are left out.
pub fn moment_arm_plots(dir: &Path, coordinate: &str, names: &[String], curves: &[Vec<(f64, f64)>]) -> anyhow::Result<Vec<PathBuf>> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let mut groups: Vec<&str> = names.iter().map(|n| muscle_group(n)).collect();
    groups.sort();
    groups.dedup();
    let mut written = Vec::new();
    for group in groups {
        let members: Vec<usize> = (0..names.len()).filter(|&m| muscle_group(&names[m]) == group && curves[m].iter().any(|(_, r)| r.abs() > 1e-4)).collect();
        if members.is_empty() {
            continue;
        }
        let file = dir.join(format!("moment_arms_{coordinate}_{group}.svg"));
        let (x0, x1) = curves[members[0]].iter().fold((f64::MAX, f64::MIN), |(a, b), (x, _)| (a.min(*x), b.max(*x)));
        let (y0, y1) = members.iter().flat_map(|&m| curves[m].iter().map(|(_, r)| r * 1e3)).fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
        let pad = ((y1 - y0) * 0.08).max(1.0);
        let root = SVGBackend::new(&file, (900, 560)).into_drawing_area();
        root.fill(&WHITE)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(format!("{group}: moment arm about {coordinate}"), ("sans-serif", 22))
            .margin(16)
            .x_label_area_size(44)
            .y_label_area_size(60)
            .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - pad)..(y1 + pad))?;
        chart.configure_mesh().x_desc(format!("{coordinate} (deg)")).y_desc("moment arm (mm)").draw()?;
        for (k, &m) in members.iter().enumerate() {
            let color = Palette99::pick(k).to_rgba();
            chart
                .draw_series(LineSeries::new(curves[m].iter().map(|(x, r)| (*x, r * 1e3)), color.stroke_width(2)))?
                .label(names[m].as_str())
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        chart.configure_series_labels().background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
        root.present()?;
        drop(chart);
        drop(root);
        written.push(file);
    }
    Ok(written)
}

/// One SVG, `strength_<swept>.svg` in `dir`: a panel per free coordinate of its isometric
/// strength (N m) against the swept angle (deg), positive (blue), negative (red) and passive
/// (grey) torque. `curves[j]` holds coordinate `j`'s points `(angle, [positive, negative, passive])`.
pub fn strength_plot(dir: &Path, swept: &str, coordinates: &[String], curves: &[Vec<(f64, [f64; 3])>]) -> anyhow::Result<PathBuf> {
    std::fs::create_dir_all(dir).with_context(|| format!("creating {}", dir.display()))?;
    let file = dir.join(format!("strength_{swept}.svg"));
    let columns = 2;
    let rows = coordinates.len().div_ceil(columns);
    let target = file.clone();
    let whole = SVGBackend::new(&target, (1100, 330 * rows as u32 + 50)).into_drawing_area();
    whole.fill(&WHITE)?;
    let root = whole.titled(&format!("Isometric strength against {swept} (full activation, zero speed)"), ("sans-serif", 24))?;
    let lines = [("positive (active)", BLUE.to_rgba()), ("negative (active)", RED.to_rgba()), ("passive", RGBColor(110, 110, 110).to_rgba())];
    for (j, panel) in root.split_evenly((rows, columns)).iter().enumerate().take(coordinates.len()) {
        let points = &curves[j];
        let (x0, x1) = points.iter().fold((f64::MAX, f64::MIN), |(a, b), (x, _)| (a.min(*x), b.max(*x)));
        let (y0, y1) = points.iter().flat_map(|(_, t)| t.iter().copied()).fold((0.0f64, 0.0f64), |(a, b), y| (a.min(y), b.max(y)));
        let pad = ((y1 - y0) * 0.08).max(0.5);
        // Room above the curves for the legend (upper right), so it hides none of them.
        let legend_room = (y1 - y0) * 0.4 + pad;
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("about {}", coordinates[j]), ("sans-serif", 20))
            .margin(10)
            .x_label_area_size(44)
            .y_label_area_size(64)
            .build_cartesian_2d(x0..x1.max(x0 + 1e-9), (y0 - pad)..(y1 + legend_room))?;
        chart
            .configure_mesh()
            .x_desc(format!("{swept} (deg)"))
            .y_desc("torque (N m)")
            .label_style(("sans-serif", 15))
            .axis_desc_style(("sans-serif", 16))
            .draw()?;
        for (k, (label, color)) in lines.iter().enumerate() {
            let color = *color;
            chart
                .draw_series(LineSeries::new(points.iter().map(|(x, t)| (*x, t[k])), color.stroke_width(2)))?
                .label(*label)
                .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .label_font(("sans-serif", 14))
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()?;
    }
    whole.present()?;
    Ok(file)
}

/// One SVG: a muscle's normalised EMG envelope (blue) beside its simulated activation (red)
/// against time (s), as the article's Fig. 19, with the on stretches found in each as bars under
/// the curves and the actions' bounds as grey lines.
#[allow(clippy::too_many_arguments)]
pub fn emg_plot(
    file: &Path,
    muscle: &str,
    channel: &str,
    emg: &[(f64, f64)],
    activation: &[(f64, f64)],
    emg_on: &[(f64, f64)],
    simulated_on: &[(f64, f64)],
    actions: &[sinew_emg::Action],
) -> anyhow::Result<()> {
    let (x0, x1) = emg.iter().chain(activation).fold((f64::MAX, f64::MIN), |(a, b), (t, _)| (a.min(*t), b.max(*t)));
    let top = emg.iter().chain(activation).map(|(_, v)| *v).fold(1.0f64, f64::max) * 1.05;
    let bottom = emg.iter().chain(activation).map(|(_, v)| *v).fold(0.0f64, f64::min) - 0.16;
    let root = SVGBackend::new(file, (1000, 420)).into_drawing_area();
    root.fill(&WHITE)?;
    let mut chart = ChartBuilder::on(&root)
        .caption(format!("{muscle}: EMG `{channel}` (normalised) against simulated activation"), ("sans-serif", 20))
        .margin(14)
        .x_label_area_size(40)
        .y_label_area_size(54)
        .build_cartesian_2d(x0..x1.max(x0 + 1e-9), bottom..top)?;
    chart.configure_mesh().x_desc("time (s)").y_desc("normalised EMG, activation").draw()?;
    for action in actions {
        for t in [action.start, action.end] {
            chart.draw_series(LineSeries::new([(t, bottom), (t, top)], RGBColor(170, 170, 170).stroke_width(1)))?;
        }
    }
    let (blue, red) = (RGBColor(30, 90, 200), RGBColor(200, 40, 40));
    chart
        .draw_series(LineSeries::new(emg.iter().copied(), blue.stroke_width(1)))?
        .label("EMG envelope, normalised")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], blue.stroke_width(2)));
    chart
        .draw_series(LineSeries::new(activation.iter().copied(), red.stroke_width(2)))?
        .label("simulated activation")
        .legend(move |(x, y)| PathElement::new([(x, y), (x + 18, y)], red.stroke_width(2)));
    // On bars: EMG's at −0.06, the simulation's at −0.12.
    for (intervals, level, color) in [(emg_on, -0.06, blue), (simulated_on, -0.12, red)] {
        chart.draw_series(intervals.iter().map(|&(on, off)| Rectangle::new([(on, level - 0.02), (off, level + 0.02)], color.filled())))?;
    }
    chart.configure_series_labels().position(SeriesLabelPosition::UpperRight).background_style(WHITE.mix(0.85)).border_style(BLACK).draw()?;
    root.present().with_context(|| format!("writing {}", file.display()))?;
    Ok(())
}
