//! The live session's recordings, written off the 1 kHz loop: the loop hands each row over a
//! channel (never waiting) and a thread of ordinary priority writes the files, so a write
//! that blocks while the disk is busy (dirty-page throttling can hold one for tens of ms)
//! never holds a tick back. Every row handed over is written: the thread drains the channel
//! before it ends, on every kind of stop.

use crate::record::Recording;
use crate::LabError;
use std::sync::mpsc::{channel, Sender};
use std::thread::JoinHandle;

/// One row of one recording.
struct Row {
    /// Which recording (in the order given to [`Recorder::spawn`]).
    recording: usize,
    time: f64,
    values: Vec<f64>,
}

/// The recording thread.
pub(crate) struct Recorder {
    rows: Option<Sender<Row>>,
    thread: Option<JoinHandle<Result<Vec<Recording>, LabError>>>,
}

impl Recorder {
    /// Starts the thread writing into `recordings`. Call it before the loop raises its own
    /// priority (a new thread inherits its parent's).
    pub(crate) fn spawn(mut recordings: Vec<Recording>) -> std::io::Result<Recorder> {
        let (rows, received) = channel::<Row>();
        let thread = std::thread::Builder::new().name("sinew-recorder".into()).spawn(move || {
            // After an error the rows keep being read (the loop never blocks) but not written;
            // the error is what `finish` returns.
            let mut failed: Option<LabError> = None;
            for row in received {
                if failed.is_none() {
                    if let Some(recording) = recordings.get_mut(row.recording) {
                        if let Err(error) = recording.push(row.time, row.values) {
                            failed = Some(error);
                        }
                    }
                }
            }
            match failed {
                Some(error) => Err(error),
                None => Ok(recordings),
            }
        })?;
        Ok(Recorder { rows: Some(rows), thread: Some(thread) })
    }

    /// Hands a row of recording `recording` over (never blocks; dropped only if the thread
    /// has ended, which `finish` then reports).
    pub(crate) fn push(&self, recording: usize, time: f64, values: Vec<f64>) {
        if let Some(rows) = &self.rows {
            let _ = rows.send(Row { recording, time, values });
        }
    }

    /// Waits for every row handed over to be written and returns the recordings, in the order
    /// given, or the first write error.
    pub(crate) fn finish(mut self) -> Result<Vec<Recording>, LabError> {
        self.rows = None;
        match self.thread.take().map(JoinHandle::join) {
            Some(Ok(result)) => result,
            Some(Err(_)) => Err(LabError::Output("the recording thread panicked".into())),
            None => Err(LabError::Output("the recording thread was not running".into())),
        }
    }
}

impl Drop for Recorder {
    fn drop(&mut self) {
        self.rows = None;
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}
