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
    /// Free coordinates of the evaluation.
    free: usize,
    /// Per body, the free coordinates that move it at this pose (scratch of the evaluation:
    /// a straight piece's Jacobian visits only these).
    moving: Vec<Vec<usize>>,
    /// The Jacobian row by row (tendon `t`'s row at `t·n..(t + 1)·n`).
    rows: Vec<f64>,
    /// Per body, one tendon's pull on it (see [`Pulls`]).
    pulls: Pulls,
    /// Every site in ground at this pose.
    sites: Vec<Vector3<f64>>,
}

/// One tendon's straight pieces gathered per body before its Jacobian row is formed: an end
/// `x` of a piece with unit direction `e` (away from the end, signed) on a body at `o` adds
/// `e·(ω_k × (x − o) + v_k) = e·v_k + ((x − o) × e)·ω_k` for each coordinate `k` moving the
/// body, so per body the sums `Σe` and `Σ(x − o) × e` are enough.
#[derive(Clone, Debug, Default, PartialEq)]
struct Pulls {
    sums: Vec<(Vector3<f64>, Vector3<f64>)>,
    touched: Vec<usize>,
}

impl Pulls {
    fn add(&mut self, body: usize, e: Vector3<f64>, lever: Vector3<f64>) {
        let (sum, moment) = &mut self.sums[body];
        if !self.touched.contains(&body) {
            self.touched.push(body);
            (*sum, *moment) = (Vector3::zeros(), Vector3::zeros());
        }
        *sum += e;
        *moment += lever;
    }

    /// Adds the gathered pulls into `row` and starts over.
    fn drain_into(&mut self, state: &KinematicState, moving: &[Vec<usize>], row: &mut [f64]) {
        for &body in &self.touched {
            let (sum, moment) = self.sums[body];
            let twists = state.twists(body);
            for &k in &moving[body] {
                row[k] += sum.dot(&twists[k].linear) + moment.dot(&twists[k].angular);
            }
        }
        self.touched.clear();
    }
}

impl TendonState {
    /// Tendon `t`'s row of the Jacobian, `∂length_t/∂q_j` (m per rad, or m/m) for each free
    /// coordinate `j` of the [`KinematicState`]: MuJoCo's `ten_J`, the tendon's moment arm with
    /// the sign of a lengthening.
    pub fn row(&self, t: usize) -> &[f64] {
        &self.rows[t * self.free..(t + 1) * self.free]
    }

    /// The Jacobian as a `tendons × free coordinates` matrix (see [`TendonState::row`]).
    pub fn jacobian(&self) -> DMatrix<f64> {
        DMatrix::from_row_slice(self.lengths.len(), self.free, &self.rows)
    }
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
        let mut out = TendonState { lengths: Vec::new(), free: 0, moving: Vec::new(), rows: Vec::new(), pulls: Pulls::default(), sites: Vec::new() };
        self.evaluate_into(state, &mut out);
        out
    }

    /// [`TendonPaths::evaluate`] into `out`, reusing its buffers (resized as needed).
    pub fn evaluate_into(&self, state: &KinematicState, out: &mut TendonState) {
        out.lengths.clear();
        out.lengths.resize(self.paths.len(), 0.0);
        let n = state.free_count();
        out.free = n;
        out.rows.clear();
        out.rows.resize(self.paths.len() * n, 0.0);
        out.moving.resize_with(state.poses.len(), Vec::new);
        out.pulls.sums.resize(state.poses.len(), (Vector3::zeros(), Vector3::zeros()));
        out.sites.clear();
        out.sites.extend(self.sites.iter().map(|(body, local)| on_body(*body, local, state)));
        for (b, columns) in out.moving.iter_mut().enumerate() {
            columns.clear();
            columns.extend(state.twists(b).iter().enumerate().filter(|(_, t)| t.angular != Vector3::zeros() || t.linear != Vector3::zeros()).map(|(k, _)| k));
        }
        for (i, path) in self.paths.iter().enumerate() {
            let row = &mut out.rows[i * n..(i + 1) * n];
            out.lengths[i] = match path {
                TendonPath::Fixed(terms) => fixed(terms, state, row),
                TendonPath::Spatial(elements) => {
                    let length = self.spatial(elements, state, &out.sites, &mut out.pulls);
                    out.pulls.drain_into(state, &out.moving, row);
                    length
                }
            };
        }
    }

    /// The length of a spatial path with its sites in ground at `sites`, its pulls on the
    /// bodies gathered into `pulls`.
    fn spatial(&self, elements: &[SpatialElement], state: &KinematicState, sites: &[Vector3<f64>], pulls: &mut Pulls) -> f64 {
        let site = |index: usize| (self.sites[index].0, sites[index]);
        let site_of = |e: &SpatialElement| match e {
            SpatialElement::Site(s) => *s,
            SpatialElement::Geom { .. } => unreachable!("the importer checks that sites surround every geom"),
        };
        let mut length = 0.0;
        let mut j = 0;
        while j + 1 < elements.len() {
            let start = site(site_of(&elements[j]));
            // The segment's points: start, the tangent points of a wrap, end.
            let mut points = [start; 4];
            let mut count = 1;
            let mut push = |p: (Option<usize>, Vector3<f64>)| {
                points[count] = p;
                count += 1;
            };
            match elements[j + 1] {
                SpatialElement::Geom { geom, side_site } => {
                    let end = site(site_of(&elements[j + 2]));
                    let (body, placement, kind, radius) = self.geoms[geom];
                    let pose = body.map(|b| state.poses[b] * placement).unwrap_or(placement);
                    let wrap_geom = WrapGeom { kind, centre: pose.translation.vector, rotation: pose.rotation.to_rotation_matrix().into_inner(), radius };
                    let side = side_site.map(|s| sites[s]);
                    if let Some(w) = wrap(&start.1, &end.1, &wrap_geom, side.as_ref()) {
                        length += (w.first - start.1).norm() + w.length + (end.1 - w.second).norm();
                        push((body, w.first));
                        push((body, w.second));
                    } else {
                        length += (end.1 - start.1).norm();
                    }
                    push(end);
                    j += 2;
                }
                SpatialElement::Site(s) => {
                    let end = site(s);
                    length += (end.1 - start.1).norm();
                    push(end);
                    j += 1;
                }
            }
            for pair in points[..count].windows(2) {
                let [(body_a, a), (body_b, b)] = [pair[0], pair[1]];
                if body_a == body_b {
                    continue;
                }
                // `e·(∂b/∂q − ∂a/∂q)`, each end over the coordinates that move its body: a
                // point `x` on a body at `o` moves at `ω × (x − o) + v` per unit of `q_k`, and
                // `e·(ω × r) = ω·(r × e)`.
                let direction = (b - a).normalize();
                for (body, point, sign) in [(body_b, b, 1.0), (body_a, a, -1.0)] {
                    let Some(body) = body else { continue };
                    let e = sign * direction;
                    pulls.add(body, e, (point - state.poses[body].translation.vector).cross(&e));
                }
            }
        }
        length
    }
}

/// `Σ coef · q` and its Jacobian row through the couplings.
fn fixed(terms: &[(usize, f64)], state: &KinematicState, row: &mut [f64]) -> f64 {
    let mut length = 0.0;
    for &(coordinate, coef) in terms {
        length += coef * state.q[coordinate];
        if let Some((free, slope)) = state.dependence[coordinate] {
            row[free] += coef * slope;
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
