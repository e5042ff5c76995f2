//! What the Python renderer (`sinew/render.py`) draws: bones as segments between the origins of
//! jointed bodies, and muscle paths as their nodes, placed in the frame the caller asks for.

use nalgebra::{Point3, Vector3};
use numpy::{PyArray2, PyArray3};
use pyo3::prelude::*;
use sinew_engine::Simulation;
use sinew_model::Model;

/// The model's joints as `(parent body, child body)` indices; `None` is the ground (the model
/// frame's origin).
pub fn bone_pairs(model: &Model, sim: &Simulation) -> Vec<(Option<usize>, usize)> {
    model
        .joints
        .iter()
        .filter_map(|joint| {
            let child = sim.body_index(&joint.child).ok()?;
            Some((sim.body_index(&joint.parent).ok(), child))
        })
        .collect()
}

/// Bones as an `(k, 2, 3)` array of segment ends, each point mapped by `place` from the model
/// frame.
pub fn bone_segments<'py>(
    py: Python<'py>,
    sim: &Simulation,
    bones: &[(Option<usize>, usize)],
    place: impl Fn(Vector3<f64>) -> Vector3<f64>,
) -> Bound<'py, PyArray3<f64>> {
    let origin = |body: Option<usize>| body.map_or_else(Vector3::zeros, |b| (sim.body_poses()[b] * Point3::origin()).coords);
    let segments: Vec<Vec<Vec<f64>>> =
        bones.iter().map(|&(parent, child)| [origin(parent), origin(Some(child))].iter().map(|p| place(*p).as_slice().to_vec()).collect()).collect();
    if segments.is_empty() {
        return PyArray3::zeros(py, [0, 2, 3], false);
    }
    PyArray3::from_vec3(py, &segments).expect("segments of two points of three values")
}

/// Every muscle's path nodes as an `(n, 3)` array, model order, each point mapped by `place`.
pub fn muscle_paths<'py>(py: Python<'py>, sim: &Simulation, place: impl Fn(Vector3<f64>) -> Vector3<f64>) -> Vec<Bound<'py, PyArray2<f64>>> {
    (0..sim.muscle_names().len())
        .map(|m| {
            let nodes: Vec<Vec<f64>> = sim.exact_muscle_path(m).nodes.iter().map(|node| place(node.position).as_slice().to_vec()).collect();
            if nodes.is_empty() {
                PyArray2::zeros(py, [0, 3], false)
            } else {
                PyArray2::from_vec2(py, &nodes).expect("nodes of three values")
            }
        })
        .collect()
}
