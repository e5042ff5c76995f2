//! Python bindings of sinew: `sinew.Simulation`, the headless engine, with its state as NumPy
//! arrays.
//!
//! ```python
//! import numpy as np, sinew
//! sim = sinew.Simulation("mobl_arms")            # or a path to a sinew .json / OpenSim .osim
//! sim.set_excitations(np.full(sim.muscle_count, 0.2))
//! sim.apply_force("hand", [0.0, -20.0, 0.0])     # N, world axes, at the body's origin
//! sim.step(100)                                  # 100 ticks of 1 ms; the GIL is released
//! sim.coordinates, sim.activations, sim.muscle_forces
//! ```
//!
//! `sinew.Lab` (module `lab`) steps a living-lab scenario's room with the simulation.
//!
//! Arrays handed out are new NumPy arrays (a copy of a few hundred numbers per call); arrays
//! passed in are read in place. Bad calls raise `ValueError` (wrong shape, NaN, unknown name or
//! model) or `RuntimeError` (a model that cannot be simulated, a simulation that diverged — its
//! state is then the last good one), never crash the interpreter.

mod drawing;
mod lab;
mod run;

use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArray3, PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use sinew_control::{LengthPid, PidGains};
use sinew_engine::{ExternalLoad, Simulation, SimulationError, SimulationOptions, TargetFrame};
use sinew_model::Model;

fn error(e: SimulationError) -> PyErr {
    match e {
        SimulationError::BadInput(_) | SimulationError::UnknownName { .. } => PyValueError::new_err(e.to_string()),
        SimulationError::Model(_) | SimulationError::Diverged { .. } => PyRuntimeError::new_err(e.to_string()),
    }
}

/// A model by embedded name (`mobl_arms`, `arm26`), sinew `.json` or OpenSim `.osim` path.
fn load_model(spec: &str) -> PyResult<Model> {
    if sinew_model::embedded::NAMES.contains(&spec) {
        return sinew_model::embedded::model(spec).map_err(|e| PyRuntimeError::new_err(e.to_string()));
    }
    let path = std::path::Path::new(spec);
    if !path.exists() {
        return Err(PyValueError::new_err(format!(
            "unknown model `{spec}`: give an embedded name ({}) or the path of a .json or .osim file",
            sinew_model::embedded::NAMES.join(", ")
        )));
    }
    if path.extension().is_some_and(|e| e.eq_ignore_ascii_case("osim")) {
        return sinew_osim::import_file(path).map(|i| i.model).map_err(|e| PyValueError::new_err(e.to_string()));
    }
    Model::load(path).map_err(|e| PyValueError::new_err(e.to_string()))
}

fn vector(values: &[f64], what: &str) -> PyResult<Vector3<f64>> {
    match values {
        [x, y, z] if values.iter().all(|v| v.is_finite()) => Ok(Vector3::new(*x, *y, *z)),
        [_, _, _] => Err(PyValueError::new_err(format!("{what} must be finite, got {values:?}"))),
        _ => Err(PyValueError::new_err(format!("{what} needs 3 values, got {}", values.len()))),
    }
}

/// One simulated person (the default model: MoBL-ARMS, 50 muscles, 7 free coordinates).
#[pyclass(name = "Simulation", module = "sinew._native")]
pub struct PySimulation {
    inner: Simulation,
    /// The article's length PID and its target (the pose held still, its lengths), when
    /// attached.
    pid: Option<(LengthPid, TargetFrame)>,
    loads: Vec<ExternalLoad>,
    /// Jointed bodies `(parent, child)`, for drawing.
    bones: Vec<(Option<usize>, usize)>,
}

#[pymethods]
impl PySimulation {
    /// `Simulation(model="mobl_arms", dt=0.001)`.
    #[new]
    #[pyo3(signature = (model = "mobl_arms", dt = 0.001))]
    fn new(model: &str, dt: f64) -> PyResult<Self> {
        let model = load_model(model)?;
        let inner = Simulation::new(&model, SimulationOptions { dt, ..SimulationOptions::default() }).map_err(error)?;
        let bones = drawing::bone_pairs(&model, &inner);
        Ok(PySimulation { inner, pid: None, loads: Vec::new(), bones })
    }

    /// Runs `n` ticks (the GIL is released meanwhile). With a PID attached
    /// (`set_pid_targets`), each tick's excitations come from it.
    #[pyo3(signature = (n = 1))]
    fn step(&mut self, py: Python<'_>, n: usize) -> PyResult<()> {
        let (inner, pid) = (&mut self.inner, &mut self.pid);
        py.detach(|| match pid {
            None => inner.run(n),
            Some((pid, target)) => {
                // The engine's tick from the Control stage on (`Simulation::tick`), as every
                // driver runs it.
                let mut excitations = inner.excitations().to_vec();
                for _ in 0..n {
                    inner.tick(pid, target, &mut excitations)?;
                }
                Ok(())
            }
        })
        .map_err(error)
    }

    /// Attaches the article's controller: every tick, excitations from the PID on each muscle's
    /// length error against its length at the target pose `targets` (free coordinates, rad;
    /// lengths from the simulation's own path model). Gains per metre: `kp`, `ki` (per metre
    /// second), `kd` (second per metre; the article's 100 read per second, see the README).
    #[pyo3(signature = (targets, kp = 50.0, ki = 0.01, kd = 100.0))]
    fn set_pid_targets(&mut self, targets: PyReadonlyArray1<'_, f64>, kp: f64, ki: f64, kd: f64) -> PyResult<()> {
        let pose = targets.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        let n = self.inner.coordinate_names().len();
        if pose.len() != n {
            return Err(PyValueError::new_err(format!("targets must have {n} values (the free coordinates), got {}", pose.len())));
        }
        if let Some(i) = pose.iter().position(|v| !v.is_finite()) {
            return Err(PyValueError::new_err(format!("targets[{i}] ({}) is {}", self.inner.coordinate_names()[i], pose[i])));
        }
        if let Some((name, value)) = [("kp", kp), ("ki", ki), ("kd", kd)].into_iter().find(|(_, v)| !v.is_finite() || *v < 0.0) {
            return Err(PyValueError::new_err(format!("gain {name} must be a finite number >= 0, got {value}")));
        }
        let mut target = TargetFrame::still(pose);
        target.lengths = sinew_lab::motion::TargetLengths::new(&self.inner).at(pose);
        let pid = LengthPid::new(target.lengths.len(), PidGains { kp, ki, kd });
        self.pid = Some((pid, target));
        Ok(())
    }

    /// Detaches the PID (excitations stay as last set).
    fn clear_pid(&mut self) {
        self.pid = None;
    }

    /// Sets every muscle's excitation (a 1-D array, one value in [0, 1] per muscle).
    fn set_excitations(&mut self, excitations: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let values = excitations.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        self.inner.set_excitations(values).map_err(error)
    }

    /// Sets the free coordinates (rad) and their speeds (rad/s).
    fn set_state(&mut self, coordinates: PyReadonlyArray1<'_, f64>, speeds: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let q = coordinates.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        let v = speeds.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        self.inner.set_state(q, v).map_err(error)
    }

    /// Adds a force (N, world axes) at `point` (m, in the body's frame; default its origin) on
    /// `body`, acting from the next tick until `clear_forces`.
    #[pyo3(signature = (body, force, point = None))]
    fn apply_force(&mut self, body: &str, force: Vec<f64>, point: Option<Vec<f64>>) -> PyResult<()> {
        let index = self.inner.body_index(body).map_err(error)?;
        let force = vector(&force, "force")?;
        let point = match point {
            Some(p) => vector(&p, "point")?,
            None => Vector3::zeros(),
        };
        self.loads.push(ExternalLoad::force_at(index, point, force));
        self.inner.set_loads(self.loads.clone()).map_err(error)
    }

    /// Removes every applied force.
    fn clear_forces(&mut self) -> PyResult<()> {
        self.loads.clear();
        self.inner.set_loads(Vec::new()).map_err(error)
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.inner.time()
    }

    /// Number of muscles.
    #[getter]
    fn muscle_count(&self) -> usize {
        self.inner.muscle_names().len()
    }

    /// Muscle names, model order.
    #[getter]
    fn muscle_names(&self) -> Vec<String> {
        self.inner.muscle_names().to_vec()
    }

    /// Free coordinate names, state order.
    #[getter]
    fn coordinate_names(&self) -> Vec<String> {
        self.inner.coordinate_names().to_vec()
    }

    /// Body names, model order.
    #[getter]
    fn body_names(&self) -> Vec<String> {
        self.inner.skeleton().body_names().to_vec()
    }

    /// Free coordinates (rad).
    #[getter]
    fn coordinates<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.coordinates())
    }

    /// Free coordinate speeds (rad/s).
    #[getter]
    fn speeds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.speeds())
    }

    /// Excitations.
    #[getter]
    fn excitations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.excitations())
    }

    /// Activations.
    #[getter]
    fn activations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.activations())
    }

    /// Musculotendon lengths (m).
    #[getter]
    fn muscle_lengths<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.muscle_lengths())
    }

    /// Muscle tensions (N).
    #[getter]
    fn muscle_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.inner.muscle_forces())
    }

    /// The hand's origin (m, model frame).
    fn hand_position(&self) -> PyResult<Vec<f64>> {
        hand_position(&self.inner)
    }

    /// Resets to free coordinates `q` at rest, muscles relaxed, forces cleared.
    fn reset(&mut self, q: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let q = q.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        self.loads.clear();
        self.inner.reset(q).map_err(error)
    }

    /// Body poses in ground: one row per body, `[x, y, z, qw, qx, qy, qz]` (m; unit quaternion).
    fn body_poses<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self
            .inner
            .body_poses()
            .iter()
            .map(|p| {
                let (t, q) = (p.translation.vector, p.rotation);
                vec![t.x, t.y, t.z, q.w, q.i, q.j, q.k]
            })
            .collect();
        PyArray2::from_vec2(py, &rows).expect("rows of equal length")
    }

    /// For drawing: bones as `(k, 2, 3)` segment ends between jointed bodies' origins (m, model
    /// frame; the ground is its origin).
    fn bone_segments<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        drawing::bone_segments(py, &self.inner, &self.bones, |p| p)
    }

    /// For drawing: every muscle's path nodes as last evaluated (m, model frame), an `(n, 3)`
    /// array each, model order.
    fn muscle_paths<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        drawing::muscle_paths(py, &self.inner, |p| p)
    }
}

/// `n` simulations of one model stepped together on native threads (for vectorised
/// environments). Deterministic: each simulation's result does not depend on the threads.
#[pyclass(name = "VectorSimulation", module = "sinew._native")]
pub struct PyVectorSimulation {
    sims: Vec<Simulation>,
    /// When the model has a path fit, one batch per block of simulations, by block size (at
    /// least as many blocks as threads, at most `sinew_engine::batch_block_size()` people
    /// each: 16 with AVX-512, else 8): each block's fitted paths are evaluated together, SIMD
    /// across its people.
    batches: std::collections::BTreeMap<usize, Vec<sinew_engine::PeopleBatch>>,
    /// Worker threads kept between calls, by thread count (starting threads on every call cost
    /// a tenth of the 2-thread speed-up).
    pools: std::collections::BTreeMap<usize, rayon::ThreadPool>,
}

#[pymethods]
impl PyVectorSimulation {
    /// `VectorSimulation(n, model="mobl_arms", dt=0.001)`.
    #[new]
    #[pyo3(signature = (n, model = "mobl_arms", dt = 0.001))]
    fn new(n: usize, model: &str, dt: f64) -> PyResult<Self> {
        if n == 0 {
            return Err(PyValueError::new_err("a vector of simulations needs at least one"));
        }
        let model = load_model(model)?;
        // One simulation built, the others its copies: the calibration (which samples the paths
        // at a few hundred poses) and the lookup of the embedded path fit are done once, and every
        // copy shares the first one's arm model (`sinew_engine::ArmModel`, behind an `Arc`).
        let first = Simulation::new(&model, SimulationOptions { dt, ..SimulationOptions::default() }).map_err(error)?;
        let sims = vec![first; n];
        Ok(PyVectorSimulation { sims, batches: Default::default(), pools: Default::default() })
    }

    /// Number of simulations.
    fn __len__(&self) -> usize {
        self.sims.len()
    }

    /// Sets excitations `(n, muscles)` and runs `ticks` ticks of every simulation on `threads`
    /// threads (the GIL is released). A simulation that fails raises `RuntimeError` naming it;
    /// the others have stepped.
    #[pyo3(signature = (excitations, ticks = 1, threads = 1))]
    fn step(&mut self, py: Python<'_>, excitations: numpy::PyReadonlyArray2<'_, f64>, ticks: usize, threads: usize) -> PyResult<()> {
        let shape = excitations.shape();
        let muscles = self.sims[0].muscle_names().len();
        if shape != [self.sims.len(), muscles] {
            return Err(PyValueError::new_err(format!("excitations must have shape ({}, {muscles}), got {shape:?}", self.sims.len())));
        }
        let values = excitations.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        for (k, sim) in self.sims.iter_mut().enumerate() {
            sim.set_excitations(&values[k * muscles..(k + 1) * muscles]).map_err(|e| PyValueError::new_err(format!("simulation {k}: {e}")))?;
        }
        let threads = threads.clamp(1, self.sims.len());
        if threads > 1 && !self.pools.contains_key(&threads) {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .map_err(|e| PyRuntimeError::new_err(format!("starting {threads} threads: {e}")))?;
            self.pools.insert(threads, pool);
        }
        // Blocks of at most the paths' batch's block of people, at least one per thread.
        let lanes = sinew_engine::batch_block_size().min(self.sims.len().div_ceil(threads)).max(1);
        if let Some(fit) = self.sims[0].path_fit() {
            let n = self.sims.len();
            self.batches
                .entry(lanes)
                .or_insert_with(|| (0..n).step_by(lanes).map(|start| sinew_engine::PeopleBatch::new(fit.clone(), lanes.min(n - start))).collect());
        }
        let batches = self.batches.get_mut(&lanes);
        let (sims, pool) = (&mut self.sims, self.pools.get(&threads));
        let results: Vec<Result<(), String>> = py.detach(|| {
            use rayon::prelude::*;
            if let Some(batches) = batches {
                // Blocks of people with their fitted paths evaluated together.
                let step = |(b, (block, batch)): (usize, (&mut [Simulation], &mut sinew_engine::PeopleBatch))| {
                    (0..ticks)
                        .try_for_each(|_| sinew_engine::step_together(block, batch).map(|_| ()).map_err(|(p, e)| format!("simulation {}: {e}", b * lanes + p)))
                };
                return match pool {
                    Some(pool) => pool.install(|| sims.par_chunks_mut(lanes).zip(batches.par_iter_mut()).enumerate().with_max_len(1).map(step).collect()),
                    None => sims.chunks_mut(lanes).zip(batches.iter_mut()).enumerate().map(step).collect(),
                };
            }
            let step = |(k, sim): (usize, &mut Simulation)| sim.run(ticks).map_err(|e| format!("simulation {k}: {e}"));
            match pool {
                // Work stealing hands out one simulation at a time, so one slow person does not
                // hold back a whole fixed share.
                Some(pool) => pool.install(|| sims.par_iter_mut().enumerate().with_max_len(1).map(step).collect()),
                None => sims.iter_mut().enumerate().map(step).collect(),
            }
        });
        match results.into_iter().find_map(Result::err) {
            Some(message) => Err(PyRuntimeError::new_err(message)),
            None => Ok(()),
        }
    }

    /// Free coordinates of every simulation, `(n, coordinates)`.
    fn coordinates<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self.sims.iter().map(|s| s.coordinates().to_vec()).collect();
        PyArray2::from_vec2(py, &rows).expect("rows of equal length")
    }

    /// The hand's centre of mass of every simulation (m, model frame), `(n, 3)`.
    fn hand_positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let rows = self.sims.iter().map(hand_position).collect::<PyResult<Vec<_>>>()?;
        Ok(PyArray2::from_vec2(py, &rows).expect("rows of equal length"))
    }

    /// Resets simulation `index` to free coordinates `q` at rest, muscles relaxed.
    fn reset(&mut self, index: usize, q: PyReadonlyArray1<'_, f64>) -> PyResult<()> {
        let q = q.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        let sim = self.sims.get_mut(index).ok_or_else(|| PyValueError::new_err(format!("no simulation {index}")))?;
        sim.reset(q).map_err(error)
    }
}

fn hand_position(sim: &Simulation) -> PyResult<Vec<f64>> {
    let hand = sim.body_index("hand").map_err(error)?;
    let p = sim.body_poses()[hand] * nalgebra::Point3::origin();
    Ok(vec![p.x, p.y, p.z])
}

/// The native part of the `sinew` Python package (`sinew._native`).
#[pymodule]
#[pyo3(name = "_native")]
fn native(module: &Bound<'_, PyModule>) -> PyResult<()> {
    module.add_class::<PySimulation>()?;
    module.add_class::<PyVectorSimulation>()?;
    module.add_class::<lab::PyLab>()?;
    module.add_class::<run::PyScenarioRun>()?;
    module.add_function(wrap_pyfunction!(run::run, module)?)?;
    module.add("__version__", env!("CARGO_PKG_VERSION"))?;
    module.add("models", sinew_model::embedded::NAMES.to_vec())?;
    Ok(())
}
