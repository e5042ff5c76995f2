//! Guards on what a command writes: an output never overwrites one of its inputs, and an
//! output folder has one writer at a time (a lock file holding the writer's pid).

use std::fs::OpenOptions;
use std::io::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// The lock file a command holds in its output folder while it writes there.
pub const LOCK_FILE: &str = ".sinew.lock";

/// The files `sinew run` and `sinew track` write directly into their output folder (recordings,
/// report, plots); `sinew serve` writes the first four pairs.
pub const RUN_OUTPUTS: [&str; 14] = [
    "coordinates.csv",
    "coordinates.sto",
    "muscles.csv",
    "muscles.sto",
    "sensors.csv",
    "sensors.sto",
    "hand_load.csv",
    "hand_load.sto",
    "report.md",
    "report.json",
    "activation.svg",
    "force.svg",
    "angles.svg",
    "sensors.svg",
];

/// Why an output cannot be written.
#[derive(Debug, Error)]
pub enum OutputError {
    /// The output is one of the command's inputs.
    #[error("{output}: the output would overwrite the input {input}; choose another output path")]
    OverwritesInput {
        /// The output path, as given.
        output: String,
        /// The input, as given.
        input: String,
    },
    /// Another process holds the output folder's lock.
    #[error(
        "{folder}: another sinew process (pid {pid}) is writing into this folder (lock file {lock}); choose another --out, or pass --force to write anyway"
    )]
    Busy {
        /// The output folder.
        folder: String,
        /// The holder's pid.
        pid: u32,
        /// The lock file.
        lock: String,
    },
    /// The folder or its lock file cannot be created, read or written.
    #[error("{path}: {source}")]
    Io {
        /// The path.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> OutputError + '_ {
    move |source| OutputError::Io { path: path.display().to_string(), source }
}

/// Refuses when one of `outputs` is (after following links: canonical paths) one of
/// `inputs`. Paths that do not exist cannot be an existing input and pass.
pub fn refuse_overwriting<'a>(outputs: impl IntoIterator<Item = PathBuf>, inputs: impl IntoIterator<Item = &'a Path> + Clone) -> Result<(), OutputError> {
    for output in outputs {
        let Ok(canonical_output) = std::fs::canonicalize(&output) else { continue };
        for input in inputs.clone() {
            if std::fs::canonicalize(input).is_ok_and(|i| i == canonical_output) {
                return Err(OutputError::OverwritesInput { output: output.display().to_string(), input: input.display().to_string() });
            }
        }
    }
    Ok(())
}

/// Refuses when a file `folder` would receive (one of `names`) is one of `inputs`.
pub fn refuse_overwriting_in<'a>(folder: &Path, names: &[&str], inputs: impl IntoIterator<Item = &'a Path> + Clone) -> Result<(), OutputError> {
    refuse_overwriting(names.iter().map(|name| folder.join(name)), inputs)
}

/// The lock on an output folder: `<folder>/.sinew.lock`, created atomically (`create_new`)
/// with this process's pid, removed when the lock is dropped.
#[derive(Debug)]
pub struct OutputLock {
    path: PathBuf,
}

/// Whether process `pid` is alive, read from `/proc/<pid>`. Without a `/proc` (not Linux, or not
/// mounted) every holder counts as alive: the lock is then only taken with `--force`.
fn alive(pid: u32) -> bool {
    !Path::new("/proc/self").exists() || Path::new("/proc").join(pid.to_string()).exists()
}

impl OutputLock {
    /// Creates `folder` if needed and takes its lock. A lock held by a live process is refused
    /// ([`OutputError::Busy`]) unless `force` (then taken over, with a warning); a stale lock
    /// (its pid no longer running, or no pid in it) is taken over with a warning. The warnings
    /// are returned for the caller to print.
    pub fn acquire(folder: &Path, force: bool) -> Result<(OutputLock, Vec<String>), OutputError> {
        std::fs::create_dir_all(folder).map_err(io(folder))?;
        let path = folder.join(LOCK_FILE);
        let own = std::process::id();
        let mut warnings = Vec::new();
        // Twice at most: a stale lock is removed and the atomic creation tried once more; if
        // another process took the lock in between, its lock stands.
        for attempt in 0..2 {
            match OpenOptions::new().write(true).create_new(true).open(&path) {
                Ok(mut file) => {
                    writeln!(file, "{own}").map_err(io(&path))?;
                    return Ok((OutputLock { path }, warnings));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {}
                Err(e) => return Err(io(&path)(e)),
            }
            let holder = read_pid(&path)?;
            match holder {
                Some(pid) if alive(pid) && (attempt > 0 || !force) => {
                    return Err(OutputError::Busy { folder: folder.display().to_string(), pid, lock: path.display().to_string() });
                }
                Some(pid) if alive(pid) => {
                    warnings.push(format!(
                        "{}: process {pid} is writing into this folder too; --force: writing anyway (the two runs' files may mix)",
                        folder.display()
                    ));
                    std::fs::write(&path, format!("{own}\n")).map_err(io(&path))?;
                    return Ok((OutputLock { path }, warnings));
                }
                Some(pid) => warnings.push(format!("{}: stale lock of process {pid} (no longer running) taken over", path.display())),
                None => warnings.push(format!("{}: lock file without a pid taken over", path.display())),
            }
            match std::fs::remove_file(&path) {
                Ok(()) => {}
                Err(e) if e.kind() == std::io::ErrorKind::NotFound => {}
                Err(e) => return Err(io(&path)(e)),
            }
        }
        let pid = read_pid(&path)?.unwrap_or(0);
        Err(OutputError::Busy { folder: folder.display().to_string(), pid, lock: path.display().to_string() })
    }
}

/// The pid in a lock file (`None`: empty or not a pid). A lock just created by another process
/// may not hold its pid yet: an empty file is read again after 100 ms.
fn read_pid(path: &Path) -> Result<Option<u32>, OutputError> {
    for wait in [false, true] {
        if wait {
            std::thread::sleep(std::time::Duration::from_millis(100));
        }
        match std::fs::read_to_string(path) {
            Ok(text) if text.trim().is_empty() => continue,
            Ok(text) => return Ok(text.trim().parse().ok()),
            // Removed in between (its holder finished): no holder.
            Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
            Err(e) => return Err(io(path)(e)),
        }
    }
    Ok(None)
}

impl Drop for OutputLock {
    /// Removes the lock file if it still holds this process's pid (a `--force`d run may have
    /// taken it over).
    fn drop(&mut self) {
        let own = std::process::id();
        if std::fs::read_to_string(&self.path).is_ok_and(|text| text.trim().parse() == Ok(own)) {
            let _ = std::fs::remove_file(&self.path);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("sinew-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        dir
    }

    #[test]
    fn a_held_lock_is_refused_and_released_on_drop() {
        let dir = scratch("held");
        let (lock, warnings) = OutputLock::acquire(&dir, false).unwrap();
        assert!(warnings.is_empty());
        assert_eq!(std::fs::read_to_string(dir.join(LOCK_FILE)).unwrap(), format!("{}\n", std::process::id()));
        let error = OutputLock::acquire(&dir, false).unwrap_err();
        assert!(matches!(error, OutputError::Busy { pid, .. } if pid == std::process::id()), "{error}");
        drop(lock);
        assert!(!dir.join(LOCK_FILE).exists());
    }

    #[test]
    fn a_stale_lock_is_taken_over_with_a_warning() {
        let dir = scratch("stale");
        std::fs::create_dir_all(&dir).unwrap();
        // pid_max on Linux is at most 2^22: this pid cannot be running.
        std::fs::write(dir.join(LOCK_FILE), "4194305\n").unwrap();
        let (_lock, warnings) = OutputLock::acquire(&dir, false).unwrap();
        assert_eq!(warnings.len(), 1);
        assert!(warnings[0].contains("stale lock of process 4194305"), "{warnings:?}");
        assert_eq!(std::fs::read_to_string(dir.join(LOCK_FILE)).unwrap(), format!("{}\n", std::process::id()));
    }

    #[test]
    fn force_takes_a_live_lock_with_a_warning() {
        let dir = scratch("force");
        std::fs::create_dir_all(&dir).unwrap();
        // pid 1 is always alive.
        std::fs::write(dir.join(LOCK_FILE), "1\n").unwrap();
        assert!(matches!(OutputLock::acquire(&dir, false), Err(OutputError::Busy { pid: 1, .. })));
        let (lock, warnings) = OutputLock::acquire(&dir, true).unwrap();
        assert!(warnings[0].contains("process 1 is writing into this folder too"), "{warnings:?}");
        drop(lock);
        assert!(!dir.join(LOCK_FILE).exists());
    }

    #[test]
    fn an_output_that_is_an_input_is_refused() {
        let dir = scratch("same");
        std::fs::create_dir_all(&dir).unwrap();
        let input = dir.join("coordinates.sto");
        std::fs::write(&input, "x").unwrap();
        let error = refuse_overwriting_in(&dir.join("."), &RUN_OUTPUTS, [input.as_path()]).unwrap_err();
        assert!(matches!(error, OutputError::OverwritesInput { .. }), "{error}");
        assert!(refuse_overwriting([dir.join("other.json")], [input.as_path()]).is_ok());
    }
}
