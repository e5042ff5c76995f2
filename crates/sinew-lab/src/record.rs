//! Recordings: named columns sampled over time, streamed to CSV as they come (flushed every
//! second of simulated time, and on finishing, on error and on Ctrl-C) and written as OpenSim
//! `.sto` at the end, so OpenSim's tools plot them.

use crate::LabError;
use sinew_input::storage::Storage;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// One recording: a time column and named value columns.
pub struct Recording {
    name: String,
    labels: Vec<String>,
    in_degrees: bool,
    times: Vec<f64>,
    rows: Vec<Vec<f64>>,
    csv: BufWriter<File>,
    csv_path: PathBuf,
    unflushed: usize,
}

impl Recording {
    /// A recording named `name` (its files are `<dir>/<name>.csv` and `.sto`) with columns
    /// `labels`; `in_degrees` is written into the `.sto` header (angles in degrees).
    pub fn create(dir: &Path, name: &str, labels: Vec<String>, in_degrees: bool) -> Result<Recording, LabError> {
        let csv_path = dir.join(format!("{name}.csv"));
        let file = File::create(&csv_path).map_err(|e| LabError::Output(format!("{}: {e}", csv_path.display())))?;
        let mut csv = BufWriter::new(file);
        writeln!(csv, "time,{}", labels.join(",")).map_err(|e| LabError::Output(format!("{}: {e}", csv_path.display())))?;
        Ok(Recording { name: name.to_string(), labels, in_degrees, times: Vec::new(), rows: Vec::new(), csv, csv_path, unflushed: 0 })
    }

    /// The column labels.
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// Adds a row at time `t` (one value per label).
    pub fn push(&mut self, t: f64, row: Vec<f64>) -> Result<(), LabError> {
        debug_assert_eq!(row.len(), self.labels.len());
        let mut line = format!("{t:.6}");
        for v in &row {
            line.push(',');
            line.push_str(&format!("{v:.9e}"));
        }
        writeln!(self.csv, "{line}").map_err(|e| LabError::Output(format!("{}: {e}", self.csv_path.display())))?;
        self.times.push(t);
        self.rows.push(row);
        self.unflushed += 1;
        if self.unflushed >= 100 {
            self.flush()?;
        }
        Ok(())
    }

    /// Flushes the CSV.
    pub fn flush(&mut self) -> Result<(), LabError> {
        self.unflushed = 0;
        self.csv.flush().map_err(|e| LabError::Output(format!("{}: {e}", self.csv_path.display())))
    }

    /// Times recorded.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The values of column `label` over time.
    pub fn column(&self, label: &str) -> Option<Vec<f64>> {
        let c = self.labels.iter().position(|l| l == label)?;
        Some(self.rows.iter().map(|r| r[c]).collect())
    }

    /// Flushes the CSV and writes the `.sto` next to it.
    pub fn finish(&mut self, dir: &Path) -> Result<(), LabError> {
        self.flush()?;
        let storage = Storage {
            file: String::new(),
            name: self.name.clone(),
            labels: self.labels.clone(),
            times: self.times.clone(),
            values: self.rows.clone(),
            in_degrees: self.in_degrees,
            warnings: Vec::new(),
        };
        let path = dir.join(format!("{}.sto", self.name));
        std::fs::write(&path, storage.to_text()).map_err(|e| LabError::Output(format!("{}: {e}", path.display())))
    }
}
