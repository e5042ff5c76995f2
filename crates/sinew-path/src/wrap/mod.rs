//! Wrap surfaces and the wrapping of one straight path segment over one surface.

pub mod ellipsoid;

use nalgebra::Isometry3;
use sinew_model::{Quadrant, WrapShape, WrapSurface};

/// A wrap surface compiled for evaluation.
#[derive(Clone, Debug)]
pub struct Surface {
    /// Body index (`None`: ground).
    pub body: Option<usize>,
    /// The surface frame in the body frame.
    pub placement: Isometry3<f64>,
    /// Shape and dimensions.
    pub shape: WrapShape,
    /// Allowed side.
    pub quadrant: Quadrant,
    /// Whether it wraps at all.
    pub active: bool,
}

impl Surface {
    /// Compiles a surface fixed on `body`.
    pub fn new(surface: &WrapSurface, body: Option<usize>) -> Surface {
        Surface {
            body,
            placement: surface.placement.isometry(),
            shape: surface.shape.clone(),
            quadrant: surface.quadrant,
            active: surface.active,
        }
    }
}
