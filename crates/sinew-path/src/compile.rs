//! Compiling the model's muscle paths into index-based form.

use crate::wrap::apply::UnsettledPasses;
use crate::wrap::Surface;
use nalgebra::Vector3;
use sinew_model::{Function, Model, ModelError, PathPointKind, Skeleton, GROUND};
use thiserror::Error;

/// Why a model's paths cannot be compiled.
#[derive(Debug, Error)]
pub enum PathError {
    /// The model is inconsistent.
    #[error(transparent)]
    Model(#[from] ModelError),
}

/// The compiled muscle paths of a model, with its skeleton. Immutable; evaluate it at any
/// number of states.
#[derive(Clone, Debug)]
pub struct PathSet {
    pub(crate) skeleton: Skeleton,
    pub(crate) names: Vec<String>,
    pub(crate) paths: Vec<CompiledPath>,
    pub(crate) surfaces: Vec<Surface>,
    pub(crate) coordinate_ranges: Vec<[f64; 2]>,
    pub(crate) unsettled: UnsettledPasses,
}

#[derive(Clone, Debug)]
pub(crate) struct CompiledPath {
    pub points: Vec<CompiledPoint>,
    pub wraps: Vec<CompiledWrap>,
}

#[derive(Clone, Debug)]
pub(crate) struct CompiledPoint {
    /// Body index, `None` for ground.
    pub body: Option<usize>,
    pub kind: PointKind,
}

#[derive(Clone, Debug)]
pub(crate) enum PointKind {
    Fixed(Vector3<f64>),
    Conditional {
        location: Vector3<f64>,
        coordinate: usize,
        range: [f64; 2],
    },
    /// Boxed: 408 bytes against the other kinds' few dozen.
    Moving(Box<[(Option<usize>, Function); 3]>),
}

#[derive(Clone, Debug)]
pub(crate) struct CompiledWrap {
    pub surface: usize,
    /// First and last path point (0-based, inclusive, over all the path's points, active or not)
    /// between which the surface may wrap.
    pub first: usize,
    pub last: usize,
    pub method: sinew_model::WrapMethod,
}

impl PathSet {
    /// Compiles the paths of every muscle of `model`.
    pub fn new(model: &Model) -> Result<PathSet, PathError> {
        let skeleton = Skeleton::new(model)?;
        let body = |name: &str| if name == GROUND { None } else { model.body_index(name) };
        let coordinate = |name: &str| model.coordinate_index(name).expect("validated model");
        let surfaces: Vec<Surface> = model.wrap_surfaces.iter().map(|s| Surface::new(s, body(&s.body))).collect();
        let mut paths = Vec::with_capacity(model.muscles.len());
        for muscle in &model.muscles {
            let points: Vec<CompiledPoint> = muscle
                .path
                .points
                .iter()
                .map(|p| CompiledPoint {
                    body: body(&p.body),
                    kind: match &p.kind {
                        PathPointKind::Fixed { location } => PointKind::Fixed(Vector3::from(*location)),
                        PathPointKind::Conditional { location, coordinate: c, range } => {
                            PointKind::Conditional { location: Vector3::from(*location), coordinate: coordinate(c), range: *range }
                        }
                        PathPointKind::Moving { location } => {
                            PointKind::Moving(Box::new((**location).clone().map(|c| (c.coordinate.as_deref().map(coordinate), c.function))))
                        }
                    },
                })
                .collect();
            let count = points.len();
            let wraps = muscle
                .path
                .wraps
                .iter()
                .map(|w| {
                    let surface = model.wrap_surfaces.iter().position(|s| s.name == w.surface).expect("validated model");
                    let first = if w.range[0] < 1 { 0 } else { w.range[0] as usize - 1 };
                    let last = if w.range[1] < 1 { count - 1 } else { (w.range[1] as usize - 1).min(count - 1) };
                    CompiledWrap { surface, first, last, method: w.method }
                })
                .collect();
            paths.push(CompiledPath { points, wraps });
        }
        Ok(PathSet {
            skeleton,
            names: model.muscles.iter().map(|m| m.name.clone()).collect(),
            paths,
            surfaces,
            coordinate_ranges: model.coordinates.iter().map(|c| c.range).collect(),
            unsettled: UnsettledPasses::LastPass,
        })
    }

    /// The same paths, keeping `policy`'s state where OpenSim's wrap passes do not settle
    /// (default [`UnsettledPasses::LastPass`], OpenSim's own choice, jumps included;
    /// [`UnsettledPasses::Shortest`] keeps the shortest state the passes visited).
    pub fn with_unsettled_passes(mut self, policy: UnsettledPasses) -> PathSet {
        self.unsettled = policy;
        self
    }

    /// The skeleton the paths move with.
    pub fn skeleton(&self) -> &Skeleton {
        &self.skeleton
    }

    /// Muscle names, in model order.
    pub fn names(&self) -> &[String] {
        &self.names
    }
}
