//! Wrap surfaces, the wrapping of one straight path segment over one surface (a module per
//! shape, each reproducing OpenSim 4.x's algorithm), and their application to a whole path
//! ([`apply`]).

pub mod apply;
mod closest;
pub mod cylinder;
pub mod ellipsoid;
pub mod geodesic;
mod geometry;
pub mod real;
pub mod sphere;
pub mod torus;

use nalgebra::Isometry3;
use real::{Real, V3};
use sinew_model::{Quadrant, WrapMethod, WrapShape, WrapSurface};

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

/// Tangent points (surface frame) and the length over the surface between them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tangents<T> {
    /// Where the path from the segment's first point meets the surface.
    pub r1: V3<T>,
    /// Where it leaves the surface towards the second point.
    pub r2: V3<T>,
    /// Length over the surface.
    pub arc: T,
}

/// What wrapping one segment over one surface gives, with OpenSim's return codes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Outcome<T> {
    /// No wrap.
    NoWrap,
    /// An endpoint is inside the surface; the segment stays straight.
    Inside,
    /// An optional wrap (`None`: OpenSim reports one it cannot use).
    Wrapped(Option<Tangents<T>>),
    /// A compulsory wrap.
    Mandatory(Tangents<T>),
}

impl<T> Outcome<T> {
    fn code(&self) -> apply::Code {
        match self {
            Outcome::NoWrap => apply::Code::NoWrap,
            Outcome::Inside => apply::Code::Inside,
            Outcome::Wrapped(_) => apply::Code::Wrapped,
            Outcome::Mandatory(_) => apply::Code::Mandatory,
        }
    }

    /// The tangent points of a usable wrap.
    pub fn tangents(&self) -> Option<&Tangents<T>> {
        match self {
            Outcome::Wrapped(Some(t)) | Outcome::Mandatory(t) => Some(t),
            _ => None,
        }
    }
}

/// The quadrant as (axis, sign); sign 0 for none.
pub fn quadrant_constraint(quadrant: Quadrant) -> (usize, f64) {
    match quadrant {
        Quadrant::All => (0, 0.0),
        Quadrant::PosX => (0, 1.0),
        Quadrant::NegX => (0, -1.0),
        Quadrant::PosY => (1, 1.0),
        Quadrant::NegY => (1, -1.0),
        Quadrant::PosZ => (2, 1.0),
        Quadrant::NegZ => (2, -1.0),
    }
}

impl Surface {
    /// Compiles a surface fixed on `body`.
    pub fn new(surface: &WrapSurface, body: Option<usize>) -> Surface {
        Surface { body, placement: surface.placement.isometry(), shape: surface.shape.clone(), quadrant: surface.quadrant, active: surface.active }
    }

    /// Wraps the segment `p1`–`p2`, given in the surface's own frame, over this surface.
    /// `single_wrap`: the path has exactly one wrap assignment (OpenSim's cylinder and torus
    /// adjust tangent heights otherwise). Tangent points come back in the surface frame.
    ///
    /// Where OpenSim's algorithm yields non-finite tangent points or arc (a zero-length segment
    /// on a torus; an ellipsoid plane cutting only a thin cap, which gives OpenSim a NaN length),
    /// the wrap is reported unusable, so the segment stays straight: sinew never returns NaN.
    pub fn wrap_local<T: Real>(&self, p1: V3<T>, p2: V3<T>, method: WrapMethod, single_wrap: bool) -> Outcome<T> {
        usable(self.wrap_shape(p1, p2, method, single_wrap))
    }

    /// For a torus, [`Surface::wrap_local`] in two stages: the local cylinder OpenSim wraps over
    /// (`Some(None)`: no wrap), then [`Surface::wrap_torus_over`]. `None` for other shapes.
    pub fn torus_cylinder<T: Real>(&self, p1: &V3<T>, p2: &V3<T>) -> Option<Option<torus::LocalCylinder<T>>> {
        match self.shape {
            WrapShape::Torus { outer_radius, .. } => Some(torus::LocalCylinder::new(outer_radius, self.quadrant, p1, p2)),
            _ => None,
        }
    }

    /// The second stage of a torus's [`Surface::wrap_local`]: the wrap over `local`, the
    /// segment's local cylinder (from [`Surface::torus_cylinder`]).
    pub fn wrap_torus_over<T: Real>(&self, local: &torus::LocalCylinder<T>, p1: &V3<T>, p2: &V3<T>, single_wrap: bool) -> Outcome<T> {
        match self.shape {
            WrapShape::Torus { inner_radius, .. } => usable(torus_outcome(local.wrap(inner_radius, p1, p2, single_wrap))),
            _ => Outcome::NoWrap,
        }
    }

    fn wrap_shape<T: Real>(&self, p1: V3<T>, p2: V3<T>, method: WrapMethod, single_wrap: bool) -> Outcome<T> {
        let constraint = quadrant_constraint(self.quadrant);
        match &self.shape {
            WrapShape::Sphere { radius } => match sphere::wrap(*radius, constraint, &p1, &p2) {
                sphere::SphereOutcome::Inside => Outcome::Inside,
                sphere::SphereOutcome::NoWrap => Outcome::NoWrap,
                sphere::SphereOutcome::Unusable => Outcome::Wrapped(None),
                sphere::SphereOutcome::Wrapped(w) => {
                    let t = Tangents { r1: w.r1, r2: w.r2, arc: w.arc };
                    if w.mandatory {
                        Outcome::Mandatory(t)
                    } else {
                        Outcome::Wrapped(Some(t))
                    }
                }
            },
            WrapShape::Cylinder { radius, length } => match cylinder::wrap(*radius, length / 2.0, constraint, &p1, &p2, single_wrap) {
                Err(cylinder::NoWrap::Inside) => Outcome::Inside,
                Err(cylinder::NoWrap::Clear) => Outcome::NoWrap,
                Ok(w) => {
                    let t = Tangents { r1: w.r1, r2: w.r2, arc: w.arc };
                    if w.mandatory {
                        Outcome::Mandatory(t)
                    } else {
                        Outcome::Wrapped(Some(t))
                    }
                }
            },
            WrapShape::Ellipsoid { radii } => match ellipsoid::wrap(*radii, method, self.quadrant, p1, p2) {
                ellipsoid::EllipsoidWrap::NoWrap => Outcome::NoWrap,
                ellipsoid::EllipsoidWrap::Inside => Outcome::Inside,
                ellipsoid::EllipsoidWrap::Wrapped { r1, r2, length } => Outcome::Mandatory(Tangents { r1, r2, arc: length }),
            },
            WrapShape::Torus { inner_radius, outer_radius } => torus_outcome(torus::wrap(*inner_radius, *outer_radius, self.quadrant, &p1, &p2, single_wrap)),
        }
    }
}

fn torus_outcome<T>(outcome: torus::TorusOutcome<T>) -> Outcome<T> {
    match outcome {
        torus::TorusOutcome::NoWrap => Outcome::NoWrap,
        torus::TorusOutcome::Rejected => Outcome::Wrapped(None),
        torus::TorusOutcome::Wrapped(w) => Outcome::Wrapped(Some(Tangents { r1: w.r1, r2: w.r2, arc: w.arc })),
    }
}

/// A shape's outcome as sinew reports it: non-finite tangent points or arc make the wrap
/// unusable; non-finite derivatives of finite values are taken as 0.
fn usable<T: Real>(outcome: Outcome<T>) -> Outcome<T> {
    let clean = |t: &Tangents<T>| {
        let v = |p: V3<T>| V3::new(p.x.sanitized(), p.y.sanitized(), p.z.sanitized());
        Tangents { r1: v(t.r1), r2: v(t.r2), arc: t.arc.sanitized() }
    };
    match outcome {
        Outcome::Wrapped(Some(t)) | Outcome::Mandatory(t) if ![t.r1.x, t.r1.y, t.r1.z, t.r2.x, t.r2.y, t.r2.z, t.arc].iter().all(|x| x.v().is_finite()) => {
            Outcome::Wrapped(None)
        }
        // Finite values whose derivatives are not (a wrap going all the way round, where
        // the arc's plane is undefined): the derivative is taken as 0 there.
        Outcome::Wrapped(Some(t)) => Outcome::Wrapped(Some(clean(&t))),
        Outcome::Mandatory(t) => Outcome::Mandatory(clean(&t)),
        other => other,
    }
}
