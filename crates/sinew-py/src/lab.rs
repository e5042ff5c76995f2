//! `sinew.Lab`: a living-lab scenario's room and person (`sinew_lab::Lab`), stepped with the
//! excitations Python gives, for the Gymnasium door environment.
//!
//! ```python
//! lab = sinew.Lab()                    # the embedded door task; or Lab("path/to/scenario.ron")
//! lab.reset(lab.start_pose)            # at rest, the room rebuilt, the grasp forms at t = 0
//! lab.step(np.full(50, 0.1), 10)       # 10 ticks of 1 ms with the room; the GIL is released
//! lab.door_opening("door"), lab.sensors()["door.F_Hx"], lab.holds("door")
//! ```

use crate::drawing;
use nalgebra::Vector3;
use numpy::{PyArray1, PyArray2, PyArray3, PyReadonlyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sinew_engine::Simulation;
use sinew_lab::motion::TargetMotion;
use sinew_lab::scene::DoorBody;
use sinew_lab::sensors::SensorSet;
use sinew_lab::{Lab, LabError};

/// The door task's scenario, embedded: the room, person, start pose and grasp of
/// `sinew/Door-v0`.
const DOOR_TASK: &str = include_str!("../../../assets/scenarios/door_task.ron");

/// A lab error as the Python exception for its kind.
pub(crate) fn lab_error(e: LabError) -> PyErr {
    match e {
        LabError::Simulation(e) => crate::error(e),
        LabError::Output(_) => PyRuntimeError::new_err(e.to_string()),
        LabError::Scenario(_) | LabError::Model(_) | LabError::Input(_) | LabError::Config(_) => PyValueError::new_err(e.to_string()),
    }
}

/// A scenario's person in its room, stepped tick by tick with given excitations. World axes:
/// `y` up, the person facing `+x`; metres, newtons, seconds.
#[pyclass(name = "Lab", module = "sinew._native")]
pub struct PyLab {
    lab: Lab,
    start: Vec<f64>,
    sensors: SensorSet,
    bones: Vec<(Option<usize>, usize)>,
}

impl PyLab {
    fn door(&self, name: &str) -> PyResult<&DoorBody> {
        let doors = &self.lab.scene().doors;
        doors.iter().find(|d| d.name == name).ok_or_else(|| {
            let names: Vec<&str> = doors.iter().map(|d| d.name.as_str()).collect();
            PyValueError::new_err(format!(
                "no door named `{name}` in the room (doors: {})",
                if names.is_empty() { "none".to_string() } else { names.join(", ") }
            ))
        })
    }

    /// Maps a point of the model frame into the room at the current time.
    fn placer(&self) -> impl Fn(Vector3<f64>) -> Vector3<f64> {
        let (origin, turn) = self.lab.trunk(self.lab.simulation().time());
        move |p| origin + turn * p
    }
}

#[pymethods]
impl PyLab {
    /// `Lab(scenario=None)`: a scenario file (RON, as `sinew run` takes), or `None` for the
    /// embedded door task (`assets/scenarios/door_task.ron`). The arm starts at rest at the
    /// scenario motion's first pose.
    #[new]
    #[pyo3(signature = (scenario = None))]
    fn new(scenario: Option<&str>) -> PyResult<Self> {
        let loaded = match scenario {
            None => sinew_lab::parse(DOOR_TASK, "door_task.ron (embedded)", std::path::PathBuf::new()),
            Some(path) => sinew_lab::load(path),
        }
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
        let model = crate::load_model(&loaded.scenario.model)?;
        let sim = Simulation::new(&model, loaded.scenario.simulation_options()).map_err(crate::error)?;
        let (free, defaults) = (sim.coordinate_names().to_vec(), sim.coordinates().to_vec());
        let start = TargetMotion::new(&loaded, &model, &free, &defaults).map_err(lab_error)?.at(0.0);
        let bones = drawing::bone_pairs(&model, &sim);
        let sensors = SensorSet::new(&loaded);
        let lab = Lab::new(&loaded, &model, sim, &start).map_err(lab_error)?;
        Ok(PyLab { lab, start, sensors, bones })
    }

    /// Starts over at free coordinates `q` (default: `start_pose`) at rest, muscles relaxed,
    /// the room rebuilt, time 0.
    #[pyo3(signature = (q = None))]
    fn reset(&mut self, q: Option<PyReadonlyArray1<'_, f64>>) -> PyResult<()> {
        let pose = match &q {
            Some(q) => q.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?.to_vec(),
            None => self.start.clone(),
        };
        self.lab.reset(&pose).map_err(lab_error)
    }

    /// Runs `ticks` ticks with `excitations` (one per muscle, in [0, 1]) held; the GIL is
    /// released. A diverged simulation raises `RuntimeError` with its last good state kept.
    #[pyo3(signature = (excitations, ticks = 1))]
    fn step(&mut self, py: Python<'_>, excitations: PyReadonlyArray1<'_, f64>, ticks: usize) -> PyResult<()> {
        let values = excitations.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?.to_vec();
        let lab = &mut self.lab;
        py.detach(|| (0..ticks).try_for_each(|_| lab.step(&values))).map_err(lab_error)
    }

    /// Simulated time (s).
    #[getter]
    fn time(&self) -> f64 {
        self.lab.simulation().time()
    }

    /// The scenario motion's first pose (free coordinates, rad): where `reset()` starts.
    #[getter]
    fn start_pose<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.start)
    }

    /// Number of muscles.
    #[getter]
    fn muscle_count(&self) -> usize {
        self.lab.simulation().muscle_names().len()
    }

    /// Muscle names, model order.
    #[getter]
    fn muscle_names(&self) -> Vec<String> {
        self.lab.simulation().muscle_names().to_vec()
    }

    /// Free coordinate names, state order.
    #[getter]
    fn coordinate_names(&self) -> Vec<String> {
        self.lab.simulation().coordinate_names().to_vec()
    }

    /// Free coordinates (rad).
    #[getter]
    fn coordinates<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.lab.simulation().coordinates())
    }

    /// Free coordinate speeds (rad/s).
    #[getter]
    fn speeds<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.lab.simulation().speeds())
    }

    /// Activations.
    #[getter]
    fn activations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.lab.simulation().activations())
    }

    /// Muscle tensions (N).
    #[getter]
    fn muscle_forces<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, self.lab.simulation().muscle_forces())
    }

    /// Warnings so far (grasps that could not form or broke, the room's loading).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.lab.warnings().to_vec()
    }

    /// The hand's grasp point (its centre of mass) in the room (m, world).
    fn hand_position(&self) -> Vec<f64> {
        self.lab.hand_world(self.lab.simulation().time()).0.as_slice().to_vec()
    }

    /// How far door `name` has opened (m).
    #[pyo3(signature = (name = "door"))]
    fn door_opening(&self, name: &str) -> PyResult<f64> {
        Ok(self.door(name)?.opening(&self.lab.scene().world))
    }

    /// How fast door `name` opens (m/s).
    #[pyo3(signature = (name = "door"))]
    fn door_speed(&self, name: &str) -> PyResult<f64> {
        Ok(self.door(name)?.speed(&self.lab.scene().world))
    }

    /// Whether the hand holds `object` now (a grasp breaks above its force).
    #[pyo3(signature = (object = "door"))]
    fn holds(&self, object: &str) -> bool {
        self.lab.holds(object)
    }

    /// The scenario's virtual sensors now, `{label: value}` (`door.D_c`, `door.position`,
    /// `door.F_Hx` … as `sinew run` records them; see sinew-lab's `sensors` module).
    fn sensors<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let values = self.sensors.read(&self.lab.sensor_frame());
        let dict = PyDict::new(py);
        for (label, value) in self.sensors.labels().into_iter().zip(values) {
            dict.set_item(label, value)?;
        }
        Ok(dict)
    }

    /// Points of the model frame (`(n, 3)`, m) placed in the room now, where the trunk is.
    fn to_world<'py>(&self, py: Python<'py>, points: numpy::PyReadonlyArray2<'_, f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        use numpy::PyUntypedArrayMethods;
        if points.shape().len() != 2 || points.shape()[1] != 3 {
            return Err(PyValueError::new_err(format!("points must have shape (n, 3), got {:?}", points.shape())));
        }
        let values = points.as_slice().map_err(|e| PyValueError::new_err(e.to_string()))?;
        let place = self.placer();
        let rows: Vec<Vec<f64>> = values.chunks(3).map(|p| place(Vector3::new(p[0], p[1], p[2])).as_slice().to_vec()).collect();
        if rows.is_empty() {
            return Ok(PyArray2::zeros(py, [0, 3], false));
        }
        Ok(PyArray2::from_vec2(py, &rows).expect("rows of three values"))
    }

    /// For drawing: bones as `(k, 2, 3)` segment ends between jointed bodies' origins (world).
    fn bone_segments<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        drawing::bone_segments(py, self.lab.simulation(), &self.bones, self.placer())
    }

    /// For drawing: every muscle's path nodes (world), an `(n, 3)` array each, model order.
    fn muscle_paths<'py>(&self, py: Python<'py>) -> Vec<Bound<'py, PyArray2<f64>>> {
        drawing::muscle_paths(py, self.lab.simulation(), self.placer())
    }

    /// For drawing: each door as `{"name", "centre", "half_extents", "closed", "handle"}`
    /// (world, m; the panel's box now and its centre closed; the handle `None` until placed).
    fn doors<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let world = &self.lab.scene().world;
        self.lab
            .scene()
            .doors
            .iter()
            .map(|door| {
                let (centre, half) = door.panel_box(world);
                let dict = PyDict::new(py);
                dict.set_item("name", &door.name)?;
                dict.set_item("centre", [centre.x, centre.y, centre.z])?;
                dict.set_item("half_extents", [half.x, half.y, half.z])?;
                dict.set_item("closed", [door.closed.x, door.closed.y, door.closed.z])?;
                let handle = door.handle.map(|local| {
                    let p = world.bodies[door.panel].position().transform_point(local);
                    [p.x, p.y, p.z]
                });
                dict.set_item("handle", handle)?;
                Ok(dict)
            })
            .collect()
    }
}
