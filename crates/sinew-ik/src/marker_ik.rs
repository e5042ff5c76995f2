//! Marker IK, OpenSim's way: per frame, the free coordinates `q` minimising
//! `Σ_i w_i |x_i(q) − m_i|²` over the model's markers `x_i` and their measured positions `m_i`
//! (OpenSim's `InverseKinematicsTool` objective, marker tasks only), inside the ranges of the
//! clamped coordinates (a locked one held at its default), the coupled coordinates following
//! their constraints exactly. Warm-started from the last frame; a first frame, or one whose fit
//! is poor and much worse than the last frame's (lost), is restarted from the best poses of a
//! seeded beam search down the chain ([`crate::marker_search`]).
//! Measurements are in the model's ground frame (m), as OpenSim reads a `.trc`.

use crate::fit::{levenberg_marquardt, CoordinateFit, PointTarget, Targets};
use crate::marker_search::{self, Chain, SearchSettings};
use nalgebra::{Point3, Vector3};
use sinew_model::{KinematicState, Model, ModelError, Skeleton, GROUND};
use thiserror::Error;

/// Why marker IK cannot be set up or a frame solved.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum MarkerIkError {
    /// The model cannot be compiled.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A weight names a marker the model does not have.
    #[error("the weights name marker \"{0}\", which the model does not have")]
    UnknownMarker(String),
    /// A weight is negative or not finite.
    #[error("marker {name}: weight {weight} is not a finite number ≥ 0")]
    BadWeight {
        /// The marker.
        name: String,
        /// Its weight.
        weight: f64,
    },
    /// The model has no marker with a positive weight.
    #[error("the model has no marker with a positive weight")]
    NoMarkers,
    /// A frame's measurements are not one per model marker.
    #[error("{given} measured positions for {expected} model markers")]
    WrongCount {
        /// Positions given.
        given: usize,
        /// Model markers.
        expected: usize,
    },
    /// Too few weighted markers were measured in a frame to place the arm.
    #[error("only {found} weighted markers measured in this frame (need {needed})")]
    TooFewMarkers {
        /// Markers measured, weighted and finite.
        found: usize,
        /// The least that [`MarkerIk`] solves with.
        needed: usize,
    },
}

/// A model marker as IK uses it.
#[derive(Clone, Debug, PartialEq)]
pub struct IkMarker {
    /// The model's name for it.
    pub name: String,
    /// The body it is fixed on (`None`: ground).
    pub body: Option<usize>,
    /// Location in the body frame (m).
    pub location: Vector3<f64>,
    /// Its weight `w_i` in the objective (1 unless given; 0 leaves it out).
    pub weight: f64,
}

/// One solved frame.
#[derive(Clone, Debug, PartialEq)]
pub struct MarkerIkFrame {
    /// The free coordinates (the skeleton's free-coordinate order, rad or m).
    pub free: Vec<f64>,
    /// Per model marker, the distance between model and measured marker (m); `None` where it
    /// was not measured (or not finite) or weighs 0.
    pub errors: Vec<Option<f64>>,
    /// RMS of [`MarkerIkFrame::errors`] over the markers used (m), unweighted, as OpenSim's
    /// `marker_error_RMS`.
    pub rms: f64,
    /// The largest error and its marker (index into [`MarkerIk::markers`]).
    pub worst: (usize, f64),
    /// Markers used (weighted and measured).
    pub used: usize,
    /// Weighted markers missing from this frame (not measured, or NaN).
    pub missing: usize,
    /// Levenberg-Marquardt iterations, restarts included.
    pub iterations: usize,
    /// Whether the frame was solved from the seeded search (a cold start or a poor warm fit).
    pub restarted: bool,
}

/// Marker IK for one model; keeps the last solution as the next frame's start.
pub struct MarkerIk {
    skeleton: Skeleton,
    state: KinematicState,
    markers: Vec<IkMarker>,
    bounds: Vec<[f64; 2]>,
    previous: Option<Vec<f64>>,
    /// The last solved frame's RMS marker error (m).
    previous_rms: f64,
    default: Vec<f64>,
    /// Most Levenberg-Marquardt iterations per fit (100 by default).
    pub max_iterations: usize,
    /// RMS marker error (m) above which a warm-started frame is solved again from the seeded
    /// search, when it is also 1.5 times the last frame's (a fit that lost its valley, not a
    /// trial whose soft-tissue error is large throughout: restarting those frames made the
    /// solution jump between valleys of equal cost, as `elv_angle` with the arm at the side,
    /// where OpenSim's IK, warm-started, stays in one). 20 mm by default: well above a marker
    /// set's noise, well below a fit caught in a wrong valley.
    pub restart_rms: f64,
    /// The seeded search of a cold or lost frame ([`SearchSettings`]).
    pub search: SearchSettings,
    chain: Chain,
}

impl MarkerIk {
    /// IK for `model`'s markers, each weighing 1 except those in `weights` (`(name, w)`; 0
    /// leaves a marker out). Unknown names and negative or non-finite weights are errors.
    pub fn new(model: &Model, weights: &[(String, f64)]) -> Result<MarkerIk, MarkerIkError> {
        let skeleton = Skeleton::new(model)?;
        for (name, weight) in weights {
            if !model.markers.iter().any(|m| &m.name == name) {
                return Err(MarkerIkError::UnknownMarker(name.clone()));
            }
            if !weight.is_finite() || *weight < 0.0 {
                return Err(MarkerIkError::BadWeight { name: name.clone(), weight: *weight });
            }
        }
        let markers: Vec<IkMarker> = model
            .markers
            .iter()
            .map(|m| IkMarker {
                name: m.name.clone(),
                body: if m.body == GROUND { None } else { model.body_index(&m.body) },
                location: Vector3::from(m.location),
                weight: weights.iter().rev().find(|(n, _)| n == &m.name).map_or(1.0, |(_, w)| *w),
            })
            .collect();
        if !markers.iter().any(|m| m.weight > 0.0) {
            return Err(MarkerIkError::NoMarkers);
        }
        let free = skeleton.free_coordinates();
        let bounds = free
            .iter()
            .map(|&i| {
                let c = &model.coordinates[i];
                if c.locked {
                    [c.default_value; 2]
                } else if c.clamped {
                    c.range
                } else {
                    [f64::NEG_INFINITY, f64::INFINITY]
                }
            })
            .collect();
        let default: Vec<f64> = free.iter().map(|&i| model.coordinates[i].default_value).collect();
        let state = skeleton.new_state();
        let chain = Chain::new(&skeleton, &default);
        Ok(MarkerIk {
            skeleton,
            state,
            markers,
            bounds,
            previous: None,
            previous_rms: 0.0,
            default,
            max_iterations: 100,
            restart_rms: 0.02,
            search: SearchSettings::default(),
            chain,
        })
    }

    /// The model's markers with their weights, in model order (the order of a frame's
    /// measurements).
    pub fn markers(&self) -> &[IkMarker] {
        &self.markers
    }

    /// The skeleton (free-coordinate names and order).
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// Forgets the last solution: the next frame is a cold start.
    pub fn reset(&mut self) {
        self.previous = None;
    }

    /// The model markers' positions in ground at the free coordinates `free`.
    pub fn marker_positions(&mut self, free: &[f64]) -> Vec<Vector3<f64>> {
        self.skeleton.update(free, &mut self.state);
        self.markers.iter().map(|m| m.body.map_or(m.location, |b| (self.state.poses[b] * Point3::from(m.location)).coords)).collect()
    }

    /// Solves one frame: `measured[i]` is model marker `i`'s position in ground (m), `None`
    /// (or not finite) where it was not seen; those markers are left out and counted. Needs 3
    /// weighted markers off ground measured.
    pub fn solve(&mut self, measured: &[Option<[f64; 3]>]) -> Result<MarkerIkFrame, MarkerIkError> {
        if measured.len() != self.markers.len() {
            return Err(MarkerIkError::WrongCount { given: measured.len(), expected: self.markers.len() });
        }
        let mut used = Vec::new();
        let mut missing = 0;
        for (i, (marker, position)) in self.markers.iter().zip(measured).enumerate() {
            if marker.weight <= 0.0 {
                continue;
            }
            match position.filter(|p| p.iter().all(|x| x.is_finite())) {
                Some(p) => used.push((i, Vector3::from(p))),
                None => missing += 1,
            }
        }
        let moving = used.iter().filter(|(i, _)| self.markers[*i].body.is_some()).count();
        if moving < 3 {
            return Err(MarkerIkError::TooFewMarkers { found: moving, needed: 3 });
        }
        let targets = Targets {
            points: used
                .iter()
                .map(|&(i, p)| {
                    let m = &self.markers[i];
                    PointTarget { body: m.body, location: m.location, proximal: true, measured: p, weight: m.weight.sqrt() }
                })
                .collect(),
            frames: Vec::new(),
        };
        let (mut free, mut cost, mut iterations) = (Vec::new(), f64::INFINITY, 0);
        let mut restarted = self.previous.is_none();
        if let Some(start) = self.previous.clone() {
            (free, cost, iterations) = self.fit(&targets, start, self.max_iterations);
            let rms = self.rms_of(&targets, &free);
            restarted = rms > self.restart_rms && rms > 1.5 * self.previous_rms;
        }
        if restarted {
            // Every start a few iterations (most fall into their valley's floor by then), then
            // the best few on to convergence.
            let (race, finalists) = self.search.race;
            let mut raced: Vec<(f64, Vec<f64>)> = Vec::new();
            for start in self.search_starts(&targets) {
                let (q, c, i) = self.fit(&targets, start, race);
                iterations += i;
                raced.push((c, q));
            }
            raced.sort_by(|a, b| a.0.total_cmp(&b.0));
            for (_, start) in raced.into_iter().take(finalists.max(1)) {
                let (q, c, i) = self.fit(&targets, start, self.max_iterations);
                iterations += i;
                if c < cost {
                    (free, cost) = (q, c);
                }
            }
        }
        let positions = self.marker_positions(&free);
        let mut errors = vec![None; self.markers.len()];
        for &(i, p) in &used {
            errors[i] = Some((positions[i] - p).norm());
        }
        let squares: f64 = errors.iter().flatten().map(|e| e * e).sum();
        let worst = errors.iter().enumerate().filter_map(|(i, e)| e.map(|e| (i, e))).fold((0, -1.0), |a, b| if b.1 > a.1 { b } else { a });
        self.previous = Some(free.clone());
        self.previous_rms = (squares / used.len() as f64).sqrt();
        Ok(MarkerIkFrame { free, rms: (squares / used.len() as f64).sqrt(), worst, used: used.len(), missing, iterations, restarted, errors })
    }

    /// Levenberg-Marquardt from `start` (clamped into the bounds): the coordinates, the
    /// weighted cost `Σ w_i |x_i − m_i|²` and the iterations.
    fn fit(&mut self, targets: &Targets, mut start: Vec<f64>, max_iterations: usize) -> (Vec<f64>, f64, usize) {
        for (v, b) in start.iter_mut().zip(&self.bounds) {
            *v = v.clamp(b[0], b[1]);
        }
        let mut problem = CoordinateFit { skeleton: &self.skeleton, state: &mut self.state, ranges: &self.bounds, targets, scale: 0.0 };
        levenberg_marquardt(&mut problem, start, max_iterations)
    }

    /// The unweighted RMS marker error of `targets` at `free`.
    fn rms_of(&mut self, targets: &Targets, free: &[f64]) -> f64 {
        self.skeleton.update(free, &mut self.state);
        let squares: f64 = targets
            .points
            .iter()
            .map(|t| (t.body.map_or(t.location, |b| (self.state.poses[b] * Point3::from(t.location)).coords) - t.measured).norm_squared())
            .sum();
        (squares / targets.points.len() as f64).sqrt()
    }

    /// Starts for a cold or lost frame: [`crate::marker_search`]'s beam search down the
    /// chain, the model's default pose and the last solution competing with its poses.
    fn search_starts(&mut self, targets: &Targets) -> Vec<Vec<f64>> {
        let extra: Vec<Vec<f64>> = self.previous.iter().cloned().collect();
        marker_search::starts(&self.skeleton, &self.chain, &self.search, &self.bounds, &self.default, &extra, targets)
    }
}
