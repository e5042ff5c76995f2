//! Poses given on the command line: a CSV file (`pose,<coordinate>,...`, radians) or a sweep.

use anyhow::{bail, Context};
use sinew_model::{Model, Skeleton};
use std::path::{Path, PathBuf};

/// The model and poses options shared by `sinew moment-arms`, `sinew strength` and `sinew dynamics`.
#[derive(clap::Args)]
pub struct PoseArgs {
    /// An embedded model name (mobl_arms, arm26), a sinew .json file or an .osim file (for
    /// `moment-arms` and `dynamics`, an MJCF .xml file too).
    #[arg(long, default_value = "mobl_arms")]
    pub model: String,
    /// CSV of poses: header `pose,<coordinate>,...`, values in radians; unlisted coordinates
    /// take their defaults.
    #[arg(long, required_unless_present = "sweep")]
    pub poses: Option<PathBuf>,
    /// A sweep instead of (or after) `--poses`: `coordinate:start_deg:stop_deg:points`.
    #[arg(long)]
    pub sweep: Option<String>,
}

impl PoseArgs {
    /// The files these options read (the model file, the poses file).
    pub fn inputs(&self) -> Vec<PathBuf> {
        super::model_file(&self.model).into_iter().chain(self.poses.clone()).collect()
    }
}

/// The poses the options ask for, in order (the file's, then the sweep's), and the swept free
/// coordinate's index if there is a sweep.
pub fn collect(args: &PoseArgs, model: &Model, skeleton: &Skeleton) -> anyhow::Result<(Vec<Pose>, Option<usize>)> {
    let free_names: Vec<String> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].name.clone()).collect();
    let defaults: Vec<f64> = skeleton.free_coordinates().iter().map(|&i| model.coordinates[i].default_value).collect();
    let mut poses = match &args.poses {
        Some(file) => read_poses(file, model, &free_names, &defaults)?,
        None => Vec::new(),
    };
    let mut swept = None;
    if let Some(text) = &args.sweep {
        let (coordinate, start, stop, count) = parse_sweep(text, &free_names)?;
        for k in 0..count {
            let angle = if count == 1 { start } else { start + (stop - start) * k as f64 / (count - 1) as f64 };
            let mut free = defaults.clone();
            free[coordinate] = angle.to_radians();
            poses.push(Pose { name: format!("{}={angle:.3}", free_names[coordinate]), free, swept_deg: Some(angle) });
        }
        swept = Some(coordinate);
    }
    Ok((poses, swept))
}

/// One pose: a name and values of the free coordinates.
pub struct Pose {
    /// Name (the CSV's `pose` column, or `coordinate=angle` for a sweep).
    pub name: String,
    /// Values of the free coordinates (rad).
    pub free: Vec<f64>,
    /// The swept angle (deg), for a sweep.
    pub swept_deg: Option<f64>,
}

/// The most poses a `--sweep` may ask for: 10,000 (a 0.01° step over 100°; `moment-arms` writes
/// 350 rows per pose for MoBL-ARMS, 3.5 million rows at this bound).
pub const MAX_SWEEP_POINTS: usize = 10_000;

/// Parses `coordinate:start_deg:stop_deg:points`; returns the free coordinate index, start, stop, count.
fn parse_sweep(text: &str, free_names: &[String]) -> anyhow::Result<(usize, f64, f64, usize)> {
    let parts: Vec<&str> = text.split(':').collect();
    let [name, start, stop, count] = parts.as_slice() else {
        bail!("--sweep {text}: expected coordinate:start_deg:stop_deg:points");
    };
    let Some(coordinate) = free_names.iter().position(|n| n == name) else {
        bail!("--sweep {text}: {name} is not a free coordinate (free: {})", free_names.join(", "));
    };
    let number = |s: &str| s.parse::<f64>().ok().filter(|v| v.is_finite());
    let (Some(start), Some(stop)) = (number(start), number(stop)) else {
        bail!("--sweep {text}: start and stop must be numbers (degrees)");
    };
    let count: usize = count.parse().ok().filter(|c| *c >= 1).with_context(|| format!("--sweep {text}: points must be a whole number >= 1"))?;
    if count > MAX_SWEEP_POINTS {
        bail!(
            "--sweep {text}: {count} points is more than {MAX_SWEEP_POINTS} (a sweep of 10^9 points wrote 5.3 GB in 20 s); sweep a narrower range or in parts"
        );
    }
    Ok((coordinate, start, stop, count))
}

/// Reads a poses CSV: header `pose,<free coordinate>,...`, values in radians; unlisted
/// coordinates take `defaults`.
fn read_poses(file: &Path, model: &Model, free_names: &[String], defaults: &[f64]) -> anyhow::Result<Vec<Pose>> {
    let mut reader = csv::Reader::from_path(file).with_context(|| format!("reading {}", file.display()))?;
    let header: Vec<String> = reader.headers()?.iter().map(|h| h.trim().to_string()).collect();
    if header.first().map(String::as_str) != Some("pose") {
        bail!("{}: the first column must be `pose`", file.display());
    }
    let mut columns = Vec::new();
    for name in &header[1..] {
        match free_names.iter().position(|n| n == name) {
            Some(j) => columns.push(j),
            None if model.coordinate_index(name).is_some() => {
                bail!("{}: column {name} is a coupled coordinate; give the free coordinates ({})", file.display(), free_names.join(", "))
            }
            None => bail!("{}: column {name} is not a coordinate of the model", file.display()),
        }
    }
    let mut poses = Vec::new();
    for (row, record) in reader.records().enumerate() {
        let record = record.with_context(|| format!("{}: row {}", file.display(), row + 2))?;
        let mut free = defaults.to_vec();
        for (k, &j) in columns.iter().enumerate() {
            let text = record.get(k + 1).unwrap_or("").trim();
            let value: f64 = text
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .with_context(|| format!("{}: row {}, column {}: \"{text}\" is not a finite number (radians)", file.display(), row + 2, header[k + 1]))?;
            free[j] = value;
        }
        poses.push(Pose { name: record.get(0).unwrap_or("").to_string(), free, swept_deg: None });
    }
    Ok(poses)
}
