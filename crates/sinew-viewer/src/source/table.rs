//! A recording written by `sinew run` (`<name>.csv`: a `time` column, then named columns),
//! read whole for replay.

use crate::error::ViewerError;
use std::path::Path;

/// A recording's columns and rows.
#[derive(Clone, Debug, Default)]
pub struct Table {
    /// Column labels after `time`.
    pub labels: Vec<String>,
    /// Sample times (s), increasing.
    pub times: Vec<f64>,
    /// One row per time, one value per label.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    /// Reads `dir/<name>.csv`.
    pub fn read(dir: &Path, name: &str) -> Result<Table, ViewerError> {
        let path = dir.join(format!("{name}.csv"));
        let file = path.display().to_string();
        let bad = |reason: String| ViewerError::Recording { file: file.clone(), reason };
        let mut reader = csv::Reader::from_path(&path).map_err(|e| bad(e.to_string()))?;
        let header = reader.headers().map_err(|e| bad(e.to_string()))?.clone();
        if header.get(0) != Some("time") {
            return Err(bad("the first column is not `time`".into()));
        }
        let labels: Vec<String> = header.iter().skip(1).map(str::to_string).collect();
        let mut table = Table { labels, ..Table::default() };
        for (i, record) in reader.records().enumerate() {
            let line = i + 2;
            let record = record.map_err(|e| bad(format!("line {line}: {e}")))?;
            let values: Vec<f64> =
                record.iter().map(|v| v.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| bad(format!("line {line}: not all numbers")))?;
            if values.len() != table.labels.len() + 1 {
                return Err(bad(format!("line {line}: {} values for {} columns", values.len(), table.labels.len() + 1)));
            }
            if table.times.last().is_some_and(|&last| values[0] < last) {
                return Err(bad(format!("line {line}: time goes back")));
            }
            table.times.push(values[0]);
            table.rows.push(values[1..].to_vec());
        }
        if table.times.is_empty() {
            return Err(bad("no rows".into()));
        }
        Ok(table)
    }

    /// The index of column `label`.
    pub fn column(&self, label: &str) -> Option<usize> {
        self.labels.iter().position(|l| l == label)
    }

    /// The row in force at time `t`: the last sampled at or before it (the first before any).
    pub fn row_at(&self, t: f64) -> &[f64] {
        let i = self.times.partition_point(|&s| s <= t).saturating_sub(1);
        &self.rows[i]
    }

    /// The last sample time (s).
    pub fn end(&self) -> f64 {
        self.times.last().copied().unwrap_or(0.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_rows_and_finds_the_row_in_force() {
        let dir = std::env::temp_dir().join(format!("sinew-viewer-table-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("temp dir");
        std::fs::write(dir.join("t.csv"), "time,a,b\n0,1,2\n0.5,3,4\n").expect("write");
        let table = Table::read(&dir, "t").expect("reads");
        assert_eq!(table.row_at(0.4), &[1.0, 2.0]);
        assert_eq!(table.row_at(9.0), &[3.0, 4.0]);
        assert_eq!(table.column("b"), Some(1));
        std::fs::write(dir.join("bad.csv"), "time,a\n0,x\n").expect("write");
        let error = Table::read(&dir, "bad").unwrap_err().to_string();
        assert!(error.contains("line 2"), "{error}");
    }
}
