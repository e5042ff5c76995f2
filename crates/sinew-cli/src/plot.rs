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
    GROUPS
        .iter()
        .find(|(_, prefixes)| prefixes.iter().any(|p| name.starts_with(p)))
        .map_or("other", |(group, _)| group)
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
        let members: Vec<usize> = (0..names.len())
            .filter(|&m| muscle_group(&names[m]) == group && curves[m].iter().any(|(_, r)| r.abs() > 1e-4))
            .collect();
        if members.is_empty() {
            continue;
        }
        let file = dir.join(format!("moment_arms_{coordinate}_{group}.svg"));
        let (x0, x1) = curves[members[0]].iter().fold((f64::MAX, f64::MIN), |(a, b), (x, _)| (a.min(*x), b.max(*x)));
        let (y0, y1) = members
            .iter()
            .flat_map(|&m| curves[m].iter().map(|(_, r)| r * 1e3))
            .fold((f64::MAX, f64::MIN), |(a, b), y| (a.min(y), b.max(y)));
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
