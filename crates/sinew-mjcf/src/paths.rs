//! Tendon lengths and Jacobians at a pose: MuJoCo's `ten_length` and `ten_J`.
//!
//! A spatial tendon runs site to site; where a wrapping geom sits between two sites the
//! segment is wrapped by [`sinew_path::mujoco_wrap::wrap`] and becomes site → tangent point,
//! the arc, tangent point → site. The length is the sum. The Jacobian is MuJoCo's formula:
//! each straight piece from `a` to `b` on different bodies adds `e·(∂b/∂q − ∂a/∂q)` with
//! `e = (b − a)/|b − a|`, the tangent points moving with the geom's body. Where the tangent
//! points are where the path is shortest (a wrap from outside), this is the exact derivative
//! (the length is stationary with respect to sliding them); for a side site inside the geom
//! (one contact point found by a tolerance-limited Newton iteration) it is MuJoCo's
//! approximation, reproduced. A fixed tendon's Jacobian is its coefficients, carried through
//! the couplings.

use crate::types::{MjcfModel, SpatialElement, TendonPath};
use nalgebra::{DMatrix, Isometry3, Vector3};
use sinew_model::KinematicState;
use sinew_path::mujoco_wrap::{wrap, WrapGeom, WrapKind};

/// The tendons of an [`MjcfModel`], compiled for evaluation.
#[derive(Clone, Debug)]
pub struct TendonPaths {
    sites: Vec<(Option<usize>, Vector3<f64>)>,
    geoms: Vec<(Option<usize>, Isometry3<f64>, WrapKind, f64)>,
    paths: Vec<TendonPath>,
}

/// Lengths and Jacobians of every tendon at one pose.
#[derive(Clone, Debug, PartialEq)]
pub struct TendonState {
    /// Lengths (m), in tendon order.
    pub lengths: Vec<f64>,
    /// `jacobian[(tendon, j)] = ∂length/∂q_j` (m per rad, or m/m) for each free coordinate `j`
    /// of the [`KinematicState`]: MuJoCo's `ten_J`, the tendon's moment arm with the sign of a
    /// lengthening.
    pub jacobian: DMatrix<f64>,
}

impl TendonPaths {
    /// Compiles the tendons of `model`. Spatial paths are taken as the importer checks them
    /// (sites at both ends and on both sides of every geom); [`TendonPaths::evaluate`] panics
    /// on a hand-built path that is not.
    pub fn new(model: &MjcfModel) -> TendonPaths {
        TendonPaths {
            sites: model.sites.iter().map(|s| (s.body, Vector3::from(s.position))).collect(),
            geoms: model.wrap_geoms.iter().map(|g| (g.body, g.placement, g.kind, g.radius)).collect(),
            paths: model.tendons.iter().map(|t| t.path.clone()).collect(),
        }
    }

    /// Every tendon's length and Jacobian at `state`.
    pub fn evaluate(&self, state: &KinematicState) -> TendonState {
        let mut out = TendonState { lengths: Vec::new(), jacobian: DMatrix::zeros(0, 0) };
        self.evaluate_into(state, &mut out);
        out
    }

    /// [`TendonPaths::evaluate`] into `out`, reusing its buffers (resized as needed).
    pub fn evaluate_into(&self, state: &KinematicState, out: &mut TendonState) {
        out.lengths.clear();
        out.lengths.resize(self.paths.len(), 0.0);
        if out.jacobian.shape() != (self.paths.len(), state.free_count()) {
            out.jacobian = DMatrix::zeros(self.paths.len(), state.free_count());
        }
        out.jacobian.fill(0.0);
        for (i, path) in self.paths.iter().enumerate() {
            out.lengths[i] = match path {
                TendonPath::Fixed(terms) => fixed(terms, state, &mut out.jacobian, i),
                TendonPath::Spatial(elements) => self.spatial(elements, state, &mut out.jacobian, i),
            };
        }
    }

    fn site(&self, index: usize, state: &KinematicState) -> (Option<usize>, Vector3<f64>) {
        let (body, local) = self.sites[index];
        (body, on_body(body, &local, state))
    }

    fn spatial(&self, elements: &[SpatialElement], state: &KinematicState, jacobian: &mut DMatrix<f64>, row: usize) -> f64 {
        let site_of = |e: &SpatialElement| match e {
            SpatialElement::Site(s) => *s,
            SpatialElement::Geom { .. } => unreachable!("the importer checks that sites surround every geom"),
        };
        let mut length = 0.0;
        let mut j = 0;
        while j + 1 < elements.len() {
            let start = self.site(site_of(&elements[j]), state);
            let mut points = vec![start];
            match elements[j + 1] {
                SpatialElement::Geom { geom, side_site } => {
                    let end = self.site(site_of(&elements[j + 2]), state);
                    let (body, placement, kind, radius) = self.geoms[geom];
                    let pose = body.map(|b| state.poses[b] * placement).unwrap_or(placement);
                    let wrap_geom = WrapGeom { kind, centre: pose.translation.vector, rotation: pose.rotation.to_rotation_matrix().into_inner(), radius };
                    let side = side_site.map(|s| self.site(s, state).1);
                    if let Some(w) = wrap(&start.1, &end.1, &wrap_geom, side.as_ref()) {
                        length += (w.first - start.1).norm() + w.length + (end.1 - w.second).norm();
                        points.extend([(body, w.first), (body, w.second)]);
                    } else {
                        length += (end.1 - start.1).norm();
                    }
                    points.push(end);
                    j += 2;
                }
                SpatialElement::Site(s) => {
                    let end = self.site(s, state);
                    length += (end.1 - start.1).norm();
                    points.push(end);
                    j += 1;
                }
            }
            for pair in points.windows(2) {
                let [(body_a, a), (body_b, b)] = [pair[0], pair[1]];
                if body_a == body_b {
                    continue;
                }
                let direction = (b - a).normalize();
                for k in 0..state.free_count() {
                    let rate = point_rate(body_b, &b, state, k) - point_rate(body_a, &a, state, k);
                    jacobian[(row, k)] += direction.dot(&rate);
                }
            }
        }
        length
    }
}

/// `Σ coef · q` and its Jacobian through the couplings.
fn fixed(terms: &[(usize, f64)], state: &KinematicState, jacobian: &mut DMatrix<f64>, row: usize) -> f64 {
    let mut length = 0.0;
    for &(coordinate, coef) in terms {
        length += coef * state.q[coordinate];
        if let Some((free, slope)) = state.dependence[coordinate] {
            jacobian[(row, free)] += coef * slope;
        }
    }
    length
}

/// A point given in a body's frame, in ground.
fn on_body(body: Option<usize>, local: &Vector3<f64>, state: &KinematicState) -> Vector3<f64> {
    match body {
        Some(b) => (state.poses[b] * nalgebra::Point3::from(*local)).coords,
        None => *local,
    }
}

/// The rate of a point `x` (ground) fixed on `body` per unit of free coordinate `k`.
fn point_rate(body: Option<usize>, x: &Vector3<f64>, state: &KinematicState, k: usize) -> Vector3<f64> {
    match body {
        Some(b) => state.twist(b, k).point_rate(x, &state.poses[b].translation.vector),
        None => Vector3::zeros(),
    }
}
