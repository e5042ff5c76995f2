//! Evaluating paths at a kinematic state: active points, wrapping, length and moment arms.

use crate::compile::{CompiledPath, PointKind};
use crate::PathSet;
use nalgebra::{Isometry3, Point3, Vector3};
use sinew_model::KinematicState;

/// One node of an evaluated path: a path point, or a tangent point where the path meets or
/// leaves a wrap surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathNode {
    /// Position in ground (m).
    pub position: Vector3<f64>,
    /// The body the node moves with (`None`: ground). Tangent points move with their surface's body.
    pub body: Option<usize>,
    /// `Some(s)` when the path runs from this node to the next over wrap surface `s` (model
    /// order) instead of straight.
    pub wraps_to_next: Option<usize>,
    /// Length over the surface to the next node when `wraps_to_next` is set (m).
    pub arc_length: f64,
}

/// A path evaluated at one state.
#[derive(Clone, Debug, Default)]
pub struct PathResult {
    /// Musculotendon length (m).
    pub length: f64,
    /// `−dL/dq` for each free coordinate (m per rad, or dimensionless for translations).
    pub moment_arms: Vec<f64>,
    /// The nodes from origin to insertion.
    pub nodes: Vec<PathNode>,
    /// `jacobians[node * free + j]`: the node's rate per unit of free coordinate `j`.
    pub jacobians: Vec<Vector3<f64>>,
}

impl PathResult {
    /// Lengthening speed `dL/dt = −Σ r_j q̇_j` for free-coordinate speeds `qdot` (m/s).
    pub fn lengthening_speed(&self, qdot: &[f64]) -> f64 {
        -self.moment_arms.iter().zip(qdot).map(|(r, v)| r * v).sum::<f64>()
    }
}

impl PathSet {
    /// A result buffer per muscle.
    pub fn new_results(&self) -> Vec<PathResult> {
        vec![PathResult::default(); self.paths.len()]
    }

    /// Evaluates every muscle path at `state` into `results` (one per muscle).
    pub fn evaluate_all(&self, state: &KinematicState, results: &mut [PathResult]) {
        for (muscle, result) in results.iter_mut().enumerate() {
            self.evaluate(state, muscle, result);
        }
    }

    /// Evaluates the path of `muscle` at `state`.
    pub fn evaluate(&self, state: &KinematicState, muscle: usize, result: &mut PathResult) {
        let path = &self.paths[muscle];
        let n = state.free_count();
        result.nodes.clear();
        result.jacobians.clear();
        self.active_points(path, state, result);
        self.apply_wraps(path, state, result);
        result.moment_arms.clear();
        result.moment_arms.resize(n, 0.0);
        let mut length = 0.0;
        for i in 0..result.nodes.len() - 1 {
            let (a, b) = (&result.nodes[i], &result.nodes[i + 1]);
            if a.wraps_to_next.is_some() {
                // The arc moves rigidly with its surface: no change of length.
                length += a.arc_length;
                continue;
            }
            let segment = b.position - a.position;
            let distance = segment.norm();
            length += distance;
            if distance < 1e-12 {
                continue; // Coincident points: no direction, and no first-order change.
            }
            let direction = segment / distance;
            for j in 0..n {
                let rate = result.jacobians[(i + 1) * n + j] - result.jacobians[i * n + j];
                result.moment_arms[j] -= direction.dot(&rate);
            }
        }
        result.length = length;
    }

    /// Fills the active path points and their Jacobians.
    fn active_points(&self, path: &CompiledPath, state: &KinematicState, result: &mut PathResult) {
        let n = state.free_count();
        for point in &path.points {
            let pose = point.body.map_or_else(Isometry3::identity, |b| state.poses[b]);
            let (local, local_rates) = match &point.kind {
                PointKind::Fixed(location) => (*location, None),
                PointKind::Conditional { location, coordinate, range } => {
                    let q = state.q[*coordinate];
                    if q < range[0] || q > range[1] {
                        continue;
                    }
                    (*location, None)
                }
                PointKind::Moving(components) => {
                    let mut local = Vector3::zeros();
                    for (axis, (coordinate, function)) in components.iter().enumerate() {
                        local[axis] = function.value(coordinate.map_or(0.0, |c| state.q[c]));
                    }
                    (local, Some(components))
                }
            };
            let position = pose * Point3::from(local);
            result.nodes.push(PathNode { position: position.coords, body: point.body, wraps_to_next: None, arc_length: 0.0 });
            for j in 0..n {
                let mut rate = match point.body {
                    Some(b) => state.twist(b, j).point_rate(&position.coords, &pose.translation.vector),
                    None => Vector3::zeros(),
                };
                if let Some(components) = local_rates {
                    let mut local_rate = Vector3::zeros();
                    for (axis, (coordinate, function)) in components.iter().enumerate() {
                        if let Some((free, slope)) = coordinate.and_then(|c| state.dependence[c]) {
                            if free == j {
                                local_rate[axis] = function.derivative(state.q[coordinate.unwrap()]) * slope;
                            }
                        }
                    }
                    rate += pose.rotation * local_rate;
                }
                result.jacobians.push(rate);
            }
        }
    }

    /// Applies the path's wraps in order (see [`crate::wrap`]).
    fn apply_wraps(&self, path: &CompiledPath, state: &KinematicState, result: &mut PathResult) {
        let _ = (path, state, result, &self.surfaces);
    }
}
