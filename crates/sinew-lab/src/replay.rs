//! Replay of measured force and torque at the hand (the article applies its sensors' readings
//! with MuJoCo's `mj_applyFT`).
//!
//! CSV with a header; columns `time` (s), `fx`, `fy`, `fz` (N) and optionally `tx`, `ty`, `tz`
//! (N m), all in world axes (the room's: `y` up), the force acting on the hand at its centre of
//! mass. Rows at any rate (the article's sensors: 30 Hz), times increasing; values are linear
//! between rows and held past the ends. A malformed row is an error naming its line.

use crate::LabError;
use std::path::Path;

/// A measured force and torque over time.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceReplay {
    /// Sample times (s).
    pub times: Vec<f64>,
    /// `[fx, fy, fz, tx, ty, tz]` per sample.
    pub values: Vec<[f64; 6]>,
}

impl ForceReplay {
    /// Reads a replay CSV.
    pub fn read(path: &Path) -> Result<ForceReplay, LabError> {
        let file = path.display().to_string();
        let bad = |line: usize, message: String| LabError::Input(format!("{file}:{line}: {message}"));
        let mut reader = csv::Reader::from_path(path).map_err(|e| LabError::Input(format!("{file}: {e}")))?;
        let headers = reader.headers().map_err(|e| bad(1, e.to_string()))?.clone();
        let column = |name: &str| headers.iter().position(|h| h.trim() == name);
        let time = column("time").ok_or_else(|| bad(1, "no `time` column".into()))?;
        let forces: Vec<usize> = ["fx", "fy", "fz"].iter().map(|n| column(n).ok_or_else(|| bad(1, format!("no `{n}` column")))).collect::<Result<_, _>>()?;
        let torques: Vec<Option<usize>> = ["tx", "ty", "tz"].iter().map(|n| column(n)).collect();
        let mut replay = ForceReplay { times: Vec::new(), values: Vec::new() };
        for (row, record) in reader.records().enumerate() {
            let line = row + 2;
            let record = record.map_err(|e| bad(line, e.to_string()))?;
            let number = |c: usize| -> Result<f64, LabError> {
                let text = record.get(c).unwrap_or("").trim();
                let value: f64 = text.parse().map_err(|_| bad(line, format!("`{text}` in column `{}` is not a number", &headers[c])))?;
                if value.is_finite() {
                    Ok(value)
                } else {
                    Err(bad(line, format!("{value} in column `{}`", &headers[c])))
                }
            };
            let t = number(time)?;
            if let Some(&last) = replay.times.last() {
                if t <= last {
                    return Err(bad(line, format!("time {t} does not increase")));
                }
            }
            let mut values = [0.0; 6];
            for (k, &c) in forces.iter().enumerate() {
                values[k] = number(c)?;
            }
            for (k, c) in torques.iter().enumerate() {
                if let Some(c) = c {
                    values[3 + k] = number(*c)?;
                }
            }
            replay.times.push(t);
            replay.values.push(values);
        }
        if replay.times.is_empty() {
            return Err(LabError::Input(format!("{file}: no rows")));
        }
        Ok(replay)
    }

    /// Force and torque at `t`.
    pub fn at(&self, t: f64) -> [f64; 6] {
        let k = self.times.partition_point(|&x| x <= t);
        if k == 0 {
            return self.values[0];
        }
        if k >= self.times.len() {
            return self.values[self.times.len() - 1];
        }
        let (t0, t1) = (self.times[k - 1], self.times[k]);
        let s = (t - t0) / (t1 - t0);
        let (a, b) = (&self.values[k - 1], &self.values[k]);
        std::array::from_fn(|i| a[i] + (b[i] - a[i]) * s)
    }
}
