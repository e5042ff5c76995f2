//! Geometry-only path evaluation for the dynamics engine: OpenSim's wrapping in `f64` (no
//! dual numbers), the nodes and the length, then OpenSim's lengthening speed and the
//! generalized forces of a tension applied as OpenSim applies it.
//!
//! Straight segments carry the tension. A segment from node `a` to node `b` with unit direction
//! `e` counts when its nodes are on different bodies or either is a moving path point; node
//! velocities are the material velocities of the node's body at the node (tangent points move
//! with their surface's body) plus a moving point's location rate. Then
//!
//! - lengthening speed `L̇ = Σ e·(v_b − v_a)` (OpenSim's `GeometryPath::computeLengtheningSpeed`;
//!   segments on one rigid body without moving points add exactly zero there),
//! - generalized forces `τ_j = T Σ e·(J_a,j − J_b,j)` over the segments whose nodes are on
//!   different bodies (the tension pulls `a` along `+e` and `b` along `−e`), as OpenSim's
//!   `GeometryPath::addInEquivalentForces` applies them: it skips every segment with both ends on
//!   one body (`if (bo != bf)`), a moving point's work along it included. So `τ·q̇ = −T L̇`
//!   exactly where no moving point shares a body with its neighbour, and otherwise
//!   `τ·q̇ = −T (L̇ − L̇_same)`, `L̇_same` ([`PathGeometry::same_body_lengthening_speed`]) the
//!   moving points' sliding along such segments: OpenSim's dynamics are not power-consistent
//!   there, and sinew's follow OpenSim's (BIClong on pro_sup at the forward test's start: `−dL/dq`
//!   −0.013521 m, of which the same-body segment −0.001489; applied −0.012032, OpenSim's).
//!
//! Where the wrap length is stationary in its tangent points (straight paths, spheres), this
//! `L̇` equals `−Σ r_j q̇_j` from [`crate::PathResult`]'s exact moment arms; OpenSim's ellipsoid
//! and torus constructions are not stationary, and there the two differ, as they do in OpenSim.

use crate::evaluate::LocationRates;
use crate::wrap::apply::{Element, PointInput, WrapWork};
use crate::{PathNode, PathSet};
use nalgebra::Vector3;
use sinew_model::KinematicState;

/// A path's geometry at one state: nodes and length, from [`PathSet::evaluate_geometry`].
#[derive(Clone, Debug, Default)]
pub struct PathGeometry {
    /// Musculotendon length (m), as OpenSim measures it.
    pub length: f64,
    /// The nodes from origin to insertion, at the positions the length was measured at.
    pub nodes: Vec<PathNode>,
    /// Per node, the location rates of a moving path point (none for other nodes).
    node_rates: Vec<LocationRates>,
    points: Vec<Option<Vector3<f64>>>,
    point_rates: Vec<LocationRates>,
    work: WrapWork,
}

impl PathSet {
    /// Evaluates the geometry of `muscle`'s path at `state` into `out`: active points,
    /// OpenSim's wrapping (the same choices and length as [`PathSet::evaluate`]), nodes and
    /// length, in `f64` only. Reuse `out` across calls to avoid allocations.
    pub fn evaluate_geometry(&self, state: &KinematicState, muscle: usize, out: &mut PathGeometry) {
        let path = &self.paths[muscle];
        out.points.clear();
        out.point_rates.clear();
        for point in &path.points {
            match self.locate(point, state) {
                Some((position, rates)) => {
                    out.points.push(Some(position));
                    out.point_rates.push(rates);
                }
                None => {
                    out.points.push(None);
                    out.point_rates.push([None; 3]);
                }
            }
        }
        let wraps = self.wrap_inputs(path, state);
        let points = PointInput { positions: &out.points, jacobians: &[], free: 0 };
        out.work.unsettled = self.unsettled;
        out.length = out.work.apply_geometry(&points, &wraps);
        out.nodes.clear();
        out.node_rates.clear();
        for k in 0..out.work.path.len() {
            let element = out.work.path[k];
            let position = out.work.ground(element, &points, &wraps);
            let (node, rates) = match element {
                Element::Point(i) => (PathNode { position, body: path.points[i].body, wraps_to_next: None, arc_length: 0.0 }, out.point_rates[i]),
                Element::Tangent { wrap, second } => {
                    let surface = path.wraps[wrap].surface;
                    let (wraps_to_next, arc_length) = if second { (None, 0.0) } else { (Some(surface), out.work.tangents[wrap].arc) };
                    (PathNode { position, body: self.surfaces[surface].body, wraps_to_next, arc_length }, [None; 3])
                }
            };
            out.nodes.push(node);
            out.node_rates.push(rates);
        }
    }
}

impl PathSet {
    /// [`PathSet::evaluate_geometry`] for every muscle into `out` (one per muscle, model order),
    /// on `threads` threads (`std::thread::scope`; 0 or 1: on the caller's alone). The threads
    /// take muscles one at a time, so costly paths do not pile up on one of them. Spawning costs
    /// tens of microseconds per call, so it pays only where the paths cost far more.
    pub fn evaluate_geometry_all(&self, state: &KinematicState, out: &mut [PathGeometry], threads: usize) {
        self.evaluate_geometry_where(state, out, threads, |_| true);
    }

    /// [`PathSet::evaluate_geometry_all`] for the muscles `due` accepts only (the others' entries
    /// are left as they were).
    pub fn evaluate_geometry_where(&self, state: &KinematicState, out: &mut [PathGeometry], threads: usize, due: impl Fn(usize) -> bool + Sync) {
        if threads <= 1 {
            for (muscle, geometry) in out.iter_mut().enumerate().filter(|(m, _)| due(*m)) {
                self.evaluate_geometry(state, muscle, geometry);
            }
            return;
        }
        let queue = std::sync::Mutex::new(out.iter_mut().enumerate().filter(|(m, _)| due(*m)));
        let work = || loop {
            let next = queue.lock().map(|mut q| q.next()).unwrap_or(None);
            let Some((muscle, geometry)) = next else { break };
            self.evaluate_geometry(state, muscle, geometry);
        };
        std::thread::scope(|scope| {
            for _ in 1..threads {
                scope.spawn(work);
            }
            work();
        });
    }
}

impl PathGeometry {
    /// The segments that carry the tension: `(a, b, e)` with `e` the unit direction from node
    /// `a` to node `b = a + 1` (see the module documentation for which count): those whose
    /// length can change, for the lengthening speed.
    fn tension_segments(&self) -> impl Iterator<Item = (usize, usize, Vector3<f64>)> + '_ {
        let moving = |k: usize| self.node_rates[k].iter().any(Option::is_some);
        (1..self.nodes.len()).filter_map(move |b| {
            let a = b - 1;
            let (na, nb) = (&self.nodes[a], &self.nodes[b]);
            if na.wraps_to_next.is_some() || (na.body == nb.body && !moving(a) && !moving(b)) {
                return None;
            }
            let segment = nb.position - na.position;
            let distance = segment.norm();
            (distance > 1e-12).then(|| (a, b, segment / distance))
        })
    }

    /// Velocity in ground of node `k` for free-coordinate speeds `qdot` (m/s).
    fn node_velocity(&self, state: &KinematicState, k: usize, qdot: &[f64]) -> Vector3<f64> {
        let node = &self.nodes[k];
        let mut velocity = Vector3::zeros();
        if let Some(b) = node.body {
            let origin = state.poses[b].translation.vector;
            let (mut angular, mut linear) = (Vector3::zeros(), Vector3::zeros());
            for (twist, speed) in state.twists(b).iter().zip(qdot) {
                angular += twist.angular * *speed;
                linear += twist.linear * *speed;
            }
            velocity = angular.cross(&(node.position - origin)) + linear;
        }
        for (free, rate) in self.node_rates[k].iter().flatten() {
            velocity += rate * qdot[*free];
        }
        velocity
    }

    /// The lengthening speed `dL/dt` (m/s) for free-coordinate speeds `qdot`, as OpenSim's
    /// `GeometryPath::computeLengtheningSpeed` gives it: `Σ e·(v_b − v_a)` over the straight
    /// segments (module documentation). `state` must be the one the geometry was evaluated at.
    pub fn lengthening_speed(&self, state: &KinematicState, qdot: &[f64]) -> f64 {
        self.tension_segments().map(|(a, b, e)| e.dot(&(self.node_velocity(state, b, qdot) - self.node_velocity(state, a, qdot)))).sum()
    }

    /// The part of [`PathGeometry::lengthening_speed`] from segments with both nodes on one
    /// body (a moving point sliding along its own body), which OpenSim's force application,
    /// and so [`PathGeometry::add_generalized_forces`], leaves out: `τ·q̇ = −T (L̇ − L̇_same)`.
    pub fn same_body_lengthening_speed(&self, state: &KinematicState, qdot: &[f64]) -> f64 {
        self.tension_segments()
            .filter(|&(a, b, _)| self.nodes[a].body == self.nodes[b].body)
            .map(|(a, b, e)| e.dot(&(self.node_velocity(state, b, qdot) - self.node_velocity(state, a, qdot))))
            .sum()
    }

    /// Adds to `tau` (one entry per free coordinate) the generalized forces of a tension
    /// `tension` (N) applied as OpenSim applies it: point forces `±T e` at the ends of each
    /// straight segment between two bodies, on the nodes' bodies, and moving points' location
    /// rates: `τ_j += T Σ e·(J_a,j − J_b,j)`. Segments on one body are skipped, as OpenSim's
    /// `addInEquivalentForces` skips them, moving points included (module documentation).
    /// Their power is `τ·q̇ = −T·(`[`PathGeometry::lengthening_speed`]` −
    /// `[`PathGeometry::same_body_lengthening_speed`]`)`.
    pub fn add_generalized_forces(&self, state: &KinematicState, tension: f64, tau: &mut [f64]) {
        for (a, b, e) in self.tension_segments().filter(|&(a, b, _)| self.nodes[a].body != self.nodes[b].body) {
            let pull = e * tension;
            for (k, force) in [(a, pull), (b, -pull)] {
                let node = &self.nodes[k];
                if let Some(body) = node.body {
                    // J_j·f = (ω_j × (x − o) + v_j)·f = ω_j·((x − o) × f) + v_j·f.
                    let moment = (node.position - state.poses[body].translation.vector).cross(&force);
                    for (t, twist) in tau.iter_mut().zip(state.twists(body)) {
                        *t += twist.angular.dot(&moment) + twist.linear.dot(&force);
                    }
                }
                for (free, rate) in self.node_rates[k].iter().flatten() {
                    tau[*free] += rate.dot(&force);
                }
            }
        }
    }

    /// The generalized forces of `tension` (see [`PathGeometry::add_generalized_forces`]),
    /// one per free coordinate, in a new vector.
    pub fn generalized_forces(&self, state: &KinematicState, tension: f64) -> Vec<f64> {
        let mut tau = vec![0.0; state.free_count()];
        self.add_generalized_forces(state, tension, &mut tau);
        tau
    }
}
