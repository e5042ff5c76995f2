//! `sinew.ScenarioRun` and `sinew.run`: a scenario followed as `sinew run` follows it, with
//! its own motion and controller through the one tick (`sinew_lab::ScenarioRun`, the builder
//! `sinew run` uses), tick by tick from Python or whole.
//!
//! ```python
//! run = sinew.ScenarioRun("assets/scenarios/door.ron")
//! run.tick(1000)                      # 1 s; the GIL is released
//! run.coordinates, run.sensors()["door.position"]
//! whole = sinew.run("assets/scenarios/door.ron", "runs/door", duration=3.0)
//! whole["sensors"]["door.position"]   # the recordings, as `sinew run` writes them
//! ```

use crate::lab::lab_error;
use numpy::PyArray1;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sinew_lab::sensors::SensorSet;
use sinew_lab::{LoadedScenario, ScenarioRun};

/// `path` loaded, its duration replaced by `duration` when given (s, positive).
fn load(path: &str, duration: Option<f64>) -> PyResult<LoadedScenario> {
    let mut loaded = sinew_lab::load(path).map_err(|e| PyValueError::new_err(e.to_string()))?;
    if let Some(seconds) = duration {
        if !(seconds > 0.0 && seconds.is_finite()) {
            return Err(PyValueError::new_err(format!("duration {seconds} s is not a positive number")));
        }
        loaded.scenario.duration = seconds;
    }
    Ok(loaded)
}

/// A scenario's person following the scenario's motion with its controller, in its room,
/// one tick at a time: the same builder and the same tick as `sinew run`. World axes: `y` up;
/// metres, newtons, seconds, radians. Used from the thread that made it (its controller is not
/// `Sync`).
#[pyclass(name = "ScenarioRun", module = "sinew._native", unsendable)]
pub struct PyScenarioRun {
    run: ScenarioRun,
    sensors: SensorSet,
}

#[pymethods]
impl PyScenarioRun {
    /// `ScenarioRun(scenario, duration=None)`: a scenario file (RON, as `sinew run` takes).
    #[new]
    #[pyo3(signature = (scenario, duration = None))]
    fn new(scenario: &str, duration: Option<f64>) -> PyResult<Self> {
        let loaded = load(scenario, duration)?;
        let model = crate::load_model(&loaded.scenario.model)?;
        let run = ScenarioRun::new(&loaded, &model).map_err(lab_error)?;
        Ok(PyScenarioRun { run, sensors: SensorSet::new(&loaded) })
    }

    /// Runs `ticks` ticks (the GIL released). A diverged simulation raises `RuntimeError`
    /// naming the cause.
    #[pyo3(signature = (ticks = 1))]
    fn tick(&mut self, py: Python<'_>, ticks: usize) -> PyResult<()> {
        let run = &mut self.run;
        py.detach(|| (0..ticks).try_for_each(|_| run.tick())).map_err(lab_error)
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.run.pipeline.lab().simulation().time()
    }

    /// Free coordinate names, model order.
    #[getter]
    fn coordinate_names(&self) -> Vec<String> {
        self.run.pipeline.lab().simulation().coordinate_names().to_vec()
    }

    /// Free coordinates (rad).
    #[getter]
    fn coordinates<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.run.pipeline.lab().simulation().coordinates())
    }

    /// Activations.
    #[getter]
    fn activations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.run.pipeline.lab().simulation().activations())
    }

    /// Muscle tensions (N).
    #[getter]
    fn muscle_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.run.pipeline.lab().simulation().muscle_forces())
    }

    /// The scenario's virtual sensors now, `{label: value}`, as `sinew run` records them.
    fn sensors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let values = self.sensors.read(&self.run.pipeline.lab().sensor_frame());
        let dict = PyDict::new(py);
        for (label, value) in self.sensors.labels().into_iter().zip(values) {
            dict.set_item(label, value)?;
        }
        Ok(dict)
    }

    /// Warnings so far: building the run, targets the guard repaired, the room's.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        let pipeline = &self.run.pipeline;
        self.run.warnings.iter().cloned().chain(pipeline.target_warnings()).chain(pipeline.lab().warnings().iter().cloned()).collect()
    }
}

/// `run(scenario, out, duration=None)`: the scenario run whole as `sinew run` runs it
/// (recordings, plots and `report.md` into `out`; the GIL released), returning
/// `{"complete", "stopped_because", "simulated", "warnings", "coordinates": {"time", name:
/// degrees...}, "sensors": {"time", label: value...}}` from the recordings in memory (full
/// precision; the files hold 10 significant digits).
#[pyfunction]
#[pyo3(signature = (scenario, out, duration = None))]
pub fn run<'py>(py: Python<'py>, scenario: &str, out: &str, duration: Option<f64>) -> PyResult<Bound<'py, PyDict>> {
    let loaded = load(scenario, duration)?;
    let model = crate::load_model(&loaded.scenario.model)?;
    let out = std::path::PathBuf::from(out);
    let outcome = py.detach(|| sinew_lab::run(&loaded, &model, &out, sinew_lab::RunOptions::default())).map_err(lab_error)?;
    let result = PyDict::new(py);
    result.set_item("complete", outcome.complete)?;
    result.set_item("stopped_because", outcome.stopped_because.clone())?;
    result.set_item("simulated", outcome.simulated)?;
    result.set_item("warnings", outcome.warnings.clone())?;
    for (key, recording) in [("coordinates", &outcome.recordings.coordinates), ("sensors", &outcome.recordings.sensors)] {
        let columns = PyDict::new(py);
        columns.set_item("time", PyArray1::from_slice(py, recording.times()))?;
        for label in recording.labels() {
            let values = recording.column(label).unwrap_or_default();
            columns.set_item(label, PyArray1::from_vec(py, values))?;
        }
        result.set_item(key, columns)?;
    }
    Ok(result)
}
