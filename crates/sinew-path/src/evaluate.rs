//! Evaluating paths at a kinematic state: active points, wrapping, length and moment arms.

use crate::compile::{CompiledPath, CompiledPoint, PointKind};
use crate::wrap::apply::{Element, PointInput, WrapInput, WrapWork};
use crate::PathSet;
use nalgebra::{Isometry3, Point3, Vector3};
use sinew_model::KinematicState;

/// OpenSim's tolerance on a conditional path point's coordinate range.
const CONDITIONAL_TOLERANCE: f64 = 1e-5;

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
    points: Vec<Option<Vector3<f64>>>,
    point_jacobians: Vec<Vector3<f64>>,
    work: WrapWork,
}

/// A force that a muscle's tension applies to a body at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PointForce {
    /// The body (`None`: ground).
    pub body: Option<usize>,
    /// Where it acts, in ground (m).
    pub point: Vector3<f64>,
    /// The force, in ground (N).
    pub force: Vector3<f64>,
}

/// Wraps of one path held without a heap allocation (MoBL-ARMS's longest list has 4).
pub(crate) const INLINE_WRAPS: usize = 6;

/// The wrap assignments of one path at a state.
pub(crate) type WrapInputs<'a> = smallvec::SmallVec<[WrapInput<'a>; INLINE_WRAPS]>;

impl PathResult {
    /// Lengthening speed `dL/dt = −Σ r_j q̇_j` for free-coordinate speeds `qdot` (m/s).
    pub fn lengthening_speed(&self, qdot: &[f64]) -> f64 {
        -self.moment_arms.iter().zip(qdot).map(|(r, v)| r * v).sum::<f64>()
    }

    /// The generalized forces of a tension `tension` (N) in the free coordinates:
    /// `τ_j = r_j · tension` (virtual work of the tension on the length). This is exact for
    /// every path, OpenSim's wrap constructions included, and is what reduced-coordinate
    /// dynamics should apply.
    pub fn generalized_forces(&self, tension: f64) -> Vec<f64> {
        self.moment_arms.iter().map(|r| r * tension).collect()
    }

    /// The tension as forces at points on bodies, as OpenSim's `getPointForceDirections`
    /// gives them: where consecutive nodes are on different bodies, the tension pulls each
    /// towards the other along the straight segment between them; nodes on one body (a wrap's
    /// two tangent points, points on the same bone) pass it on internally.
    ///
    /// Applied to the bodies these give the same generalized forces as
    /// [`PathResult::generalized_forces`] for straight paths and for wraps whose length is
    /// stationary in its tangent points (spheres; cylinders to their sliding tolerance); OpenSim's
    /// ellipsoid and torus constructions and moving path points add terms point forces cannot
    /// carry, which the generalized forces include.
    pub fn point_forces(&self, tension: f64) -> Vec<PointForce> {
        let mut forces = Vec::new();
        for pair in self.nodes.windows(2) {
            let (a, b) = (&pair[0], &pair[1]);
            if a.body == b.body || a.wraps_to_next.is_some() {
                continue;
            }
            let segment = b.position - a.position;
            let distance = segment.norm();
            if distance < 1e-12 {
                continue;
            }
            let pull = segment / distance * tension;
            forces.push(PointForce { body: a.body, point: a.position, force: pull });
            forces.push(PointForce { body: b.body, point: b.position, force: -pull });
        }
        forces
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
        self.point_positions(path, state, result);
        let wraps = self.wrap_inputs(path, state);
        let points = PointInput { positions: &result.points, jacobians: &result.point_jacobians, free: n };
        result.moment_arms.clear();
        result.moment_arms.resize(n, 0.0);
        result.work.unsettled = self.unsettled;
        result.length = result.work.apply(&points, &wraps, &mut result.moment_arms);
        // Nodes at the positions the length was measured at, with their Jacobians.
        result.nodes.clear();
        result.jacobians.clear();
        for k in 0..result.work.path.len() {
            let element = result.work.path[k];
            let position = result.work.ground(element, &points, &wraps);
            result.jacobians.extend_from_slice(result.work.ground_jacobian(element, &points));
            let node = match element {
                Element::Point(i) => PathNode { position, body: path.points[i].body, wraps_to_next: None, arc_length: 0.0 },
                Element::Tangent { wrap, second } => {
                    let surface = path.wraps[wrap].surface;
                    let (wraps_to_next, arc_length) = if second { (None, 0.0) } else { (Some(surface), result.work.tangents[wrap].arc) };
                    PathNode { position, body: self.surfaces[surface].body, wraps_to_next, arc_length }
                }
            };
            result.nodes.push(node);
        }
    }

    /// The wrap assignments of `path` at `state` (on the stack up to [`INLINE_WRAPS`]).
    pub(crate) fn wrap_inputs<'a>(&'a self, path: &CompiledPath, state: &'a KinematicState) -> WrapInputs<'a> {
        path.wraps
            .iter()
            .map(|w| {
                let surface = &self.surfaces[w.surface];
                WrapInput {
                    surface,
                    body_pose: surface.body.map_or_else(Isometry3::identity, |b| state.poses[b]),
                    twists: surface.body.map_or(&[][..], |b| state.twists(b)),
                    first: w.first,
                    last: w.last,
                    method: w.method,
                }
            })
            .collect()
    }

    /// Where `point` is in ground at `state` (`None`: an inactive conditional point), and the
    /// rates of a moving point's location, in ground, per the free coordinate each follows.
    pub(crate) fn locate(&self, point: &CompiledPoint, state: &KinematicState) -> Option<(Vector3<f64>, LocationRates)> {
        let pose = point.body.map_or_else(Isometry3::identity, |b| state.poses[b]);
        let mut local_rate: LocationRates = [None; 3];
        let local = match &point.kind {
            PointKind::Fixed(location) => *location,
            PointKind::Conditional { location, coordinate, range } => {
                let q = state.q[*coordinate];
                if q < range[0] - CONDITIONAL_TOLERANCE || q > range[1] + CONDITIONAL_TOLERANCE {
                    return None;
                }
                *location
            }
            PointKind::Moving(components) => {
                let mut local = Vector3::zeros();
                for (axis, (coordinate, function)) in components.iter().enumerate() {
                    let Some(c) = *coordinate else {
                        local[axis] = function.value(0.0);
                        continue;
                    };
                    // OpenSim evaluates a moving point at its coordinate clamped to the range.
                    let range = self.coordinate_ranges[c];
                    let q = state.q[c].clamp(range[0], range[1]);
                    local[axis] = function.value(q);
                    if let (Some((free, slope)), true) = (state.dependence[c], q == state.q[c]) {
                        let mut rate = Vector3::zeros();
                        rate[axis] = function.derivative(q) * slope;
                        local_rate[axis] = Some((free, pose.rotation * rate));
                    }
                }
                local
            }
        };
        Some(((pose * Point3::from(local)).coords, local_rate))
    }

    /// Ground positions (`None` for inactive conditional points) and Jacobians of all points.
    fn point_positions(&self, path: &CompiledPath, state: &KinematicState, result: &mut PathResult) {
        let n = state.free_count();
        result.points.clear();
        result.point_jacobians.clear();
        result.point_jacobians.resize(path.points.len() * n, Vector3::zeros());
        for (index, point) in path.points.iter().enumerate() {
            let Some((position, local_rate)) = self.locate(point, state) else {
                result.points.push(None);
                continue;
            };
            result.points.push(Some(position));
            for j in 0..n {
                let mut rate = match point.body {
                    Some(b) => state.twist(b, j).point_rate(&position, &state.poses[b].translation.vector),
                    None => Vector3::zeros(),
                };
                for (free, local) in local_rate.iter().flatten() {
                    if *free == j {
                        rate += local;
                    }
                }
                result.point_jacobians[index * n + j] = rate;
            }
        }
    }
}

/// The rates of a moving point's location (ground frame), one per axis: the free coordinate
/// the axis follows and the rate per unit of it.
pub(crate) type LocationRates = [Option<(usize, Vector3<f64>)>; 3];
