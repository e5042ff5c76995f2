//! Recordings: named columns sampled over time, streamed to CSV as they come (flushed every
//! 100 rows, and on finishing, on error and on Ctrl-C) and written as OpenSim `.sto` at the
//! end, so OpenSim's tools plot them.
//!
//! Each recording formats and writes its files on a thread of its own: the simulation hands
//! a row over and goes on (formatting ~200 numbers a row took 7% of a run's time on the
//! simulating thread). Every row handed over is written: dropping a recording, on any kind
//! of stop, drains its rows into the CSV before the thread ends.

use crate::LabError;
use sinew_input::storage::Storage;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::thread::JoinHandle;

/// Rows between flushes of the CSV.
const FLUSH_EVERY: usize = 100;

/// Rows handed to the writing thread at a time (waking it for every row cost 3% of a run).
const BATCH: usize = 20;

/// One recording: a time column and named value columns.
pub struct Recording {
    labels: Vec<String>,
    times: Vec<f64>,
    rows: Vec<Vec<f64>>,
    /// Rows pushed but not yet handed to the thread (at most [`BATCH`]).
    pending: Vec<(f64, Vec<f64>)>,
    writer: Option<Sender<Command>>,
    thread: Option<JoinHandle<Result<(), LabError>>>,
}

/// What the writing thread is asked to do.
enum Command {
    Rows(Vec<(f64, Vec<f64>)>),
    /// Flush the CSV, then answer.
    Flush(Sender<()>),
    /// Write the `.sto` into this folder (after flushing the CSV).
    Finish(PathBuf),
}

/// The writing thread's files and copy of the rows (for the `.sto`).
struct Writer {
    name: String,
    labels: Vec<String>,
    in_degrees: bool,
    csv: BufWriter<File>,
    csv_path: PathBuf,
    times: Vec<f64>,
    rows: Vec<Vec<f64>>,
    unflushed: usize,
}

impl Recording {
    /// A recording named `name` (its files are `<dir>/<name>.csv` and `.sto`) with columns
    /// `labels`; `in_degrees` is written into the `.sto` header (angles in degrees).
    pub fn create(dir: &Path, name: &str, labels: Vec<String>, in_degrees: bool) -> Result<Recording, LabError> {
        let csv_path = dir.join(format!("{name}.csv"));
        let output_error = |e: std::io::Error| LabError::Output(format!("{}: {e}", csv_path.display()));
        let file = File::create(&csv_path).map_err(output_error)?;
        let mut csv = BufWriter::new(file);
        writeln!(csv, "time,{}", labels.join(",")).map_err(output_error)?;
        let writer = Writer {
            name: name.to_string(),
            labels: labels.clone(),
            in_degrees,
            csv,
            csv_path: csv_path.clone(),
            times: Vec::new(),
            rows: Vec::new(),
            unflushed: 0,
        };
        let (commands, received) = channel();
        let thread = std::thread::Builder::new()
            .name(format!("sinew-record-{name}"))
            .spawn(move || writer.serve(received))
            .map_err(|e| LabError::Output(format!("{}: cannot start its writing thread: {e}", csv_path.display())))?;
        Ok(Recording { labels, times: Vec::new(), rows: Vec::new(), pending: Vec::with_capacity(BATCH), writer: Some(commands), thread: Some(thread) })
    }

    /// The column labels.
    pub fn labels(&self) -> &[String] {
        &self.labels
    }

    /// Adds a row at time `t` (one value per label). It is written by the recording's
    /// thread; an error of an earlier write is returned here.
    pub fn push(&mut self, t: f64, row: Vec<f64>) -> Result<(), LabError> {
        debug_assert_eq!(row.len(), self.labels.len());
        self.pending.push((t, row.clone()));
        self.times.push(t);
        self.rows.push(row);
        if self.pending.len() >= BATCH {
            self.hand_over()?;
        }
        Ok(())
    }

    /// Hands the pending rows to the thread.
    fn hand_over(&mut self) -> Result<(), LabError> {
        if self.pending.is_empty() {
            return Ok(());
        }
        let rows = std::mem::replace(&mut self.pending, Vec::with_capacity(BATCH));
        self.send(Command::Rows(rows))
    }

    /// Flushes the CSV (waits until every row pushed so far is in the file).
    pub fn flush(&mut self) -> Result<(), LabError> {
        self.hand_over()?;
        let (done, wait) = channel();
        self.send(Command::Flush(done))?;
        match wait.recv() {
            Ok(()) => Ok(()),
            Err(_) => Err(self.writing_error()),
        }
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

    /// Flushes the CSV and writes the `.sto` next to it; waits for both.
    pub fn finish(&mut self, dir: &Path) -> Result<(), LabError> {
        self.hand_over()?;
        self.send(Command::Finish(dir.to_path_buf()))?;
        self.writer = None;
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(LabError::Output("a recording's writing thread panicked".into())),
            None => Err(LabError::Output("the recording was already finished".into())),
        }
    }

    /// Hands `command` to the thread; if it has stopped, its error.
    fn send(&mut self, command: Command) -> Result<(), LabError> {
        match &self.writer {
            Some(writer) if writer.send(command).is_ok() => Ok(()),
            _ => Err(self.writing_error()),
        }
    }

    /// Why the thread stopped (it stops only on a write error or after finishing).
    fn writing_error(&mut self) -> LabError {
        self.writer = None;
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(Err(error))) => error,
            Some(Err(_)) => LabError::Output("a recording's writing thread panicked".into()),
            _ => LabError::Output("the recording is finished; no more rows can be added".into()),
        }
    }
}

impl Drop for Recording {
    /// Lets the thread write every row handed over (the CSV is flushed when its writer drops).
    fn drop(&mut self) {
        let _ = self.hand_over();
        self.writer = None;
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

impl Writer {
    /// Carries out `commands` until the recording finishes or is dropped; stops at the first
    /// error.
    fn serve(mut self, commands: Receiver<Command>) -> Result<(), LabError> {
        let mut line = String::new();
        for command in commands {
            match command {
                Command::Rows(rows) => {
                    for (t, row) in rows {
                        format_row(&mut line, t, &row);
                        self.csv.write_all(line.as_bytes()).map_err(|e| self.error(e))?;
                        self.times.push(t);
                        self.rows.push(row);
                        self.unflushed += 1;
                        if self.unflushed >= FLUSH_EVERY {
                            self.flush()?;
                        }
                    }
                }
                Command::Flush(done) => {
                    self.flush()?;
                    let _ = done.send(());
                }
                Command::Finish(dir) => return self.finish(&dir),
            }
        }
        self.flush()
    }

    fn flush(&mut self) -> Result<(), LabError> {
        self.unflushed = 0;
        self.csv.flush().map_err(|e| self.error(e))
    }

    fn finish(mut self, dir: &Path) -> Result<(), LabError> {
        self.flush()?;
        let path = dir.join(format!("{}.sto", self.name));
        let storage = Storage {
            file: String::new(),
            name: self.name,
            labels: self.labels,
            times: self.times,
            values: self.rows,
            in_degrees: self.in_degrees,
            warnings: Vec::new(),
        };
        std::fs::write(&path, storage.to_text()).map_err(|e| LabError::Output(format!("{}: {e}", path.display())))
    }

    fn error(&self, error: std::io::Error) -> LabError {
        LabError::Output(format!("{}: {error}", self.csv_path.display()))
    }
}

/// One CSV line: the time in µs precision, the values with ten significant digits.
fn format_row(line: &mut String, t: f64, row: &[f64]) {
    use std::fmt::Write as _;
    line.clear();
    let _ = write!(line, "{t:.6}");
    for v in row {
        let _ = write!(line, ",{v:.9e}");
    }
    line.push('\n');
}
