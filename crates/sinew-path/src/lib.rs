//! Musculotendon paths of a sinew model: which path points are active, where they are, how
//! the path wraps over spheres, cylinders, ellipsoids and tori (OpenSim's semantics), the
//! path's length, lengthening speed, and exact moment arms `r = −dL/dq` for every free
//! coordinate.
//!
//! Moment arms are computed analytically from the body Jacobians ([`sinew_model::KinematicState`]):
//! each straight segment of unit direction `e` from point `a` to point `b` contributes
//! `−e·(∂b/∂q − ∂a/∂q)`; moving path points add the rate of their location functions, and the
//! tangent points of a wrap move with the wrap surface's body (the length of an optimal wrap
//! is stationary with respect to sliding the tangent points, so their sliding adds nothing).
//!
//! For the dynamics engine, [`PathSet::evaluate_geometry`] gives the same wrapping, nodes and
//! length in `f64` only, with OpenSim's lengthening speed and the generalized forces of a
//! tension applied as OpenSim applies it ([`PathGeometry`]).
//!
//! MJCF tendons wrap by MuJoCo's rules instead ([`mujoco_wrap`]: spheres and infinite
//! cylinders, with side sites).
//!
//! For speed, [`fit`] fits each muscle's length with a polynomial of the coordinates it spans
//! (moment arms its exact derivatives), validated against the exact evaluator: all 50
//! MoBL-ARMS paths in microseconds instead of milliseconds, and smooth where OpenSim's
//! wrapping jumps.

#![warn(missing_docs)]

mod compile;
mod evaluate;
pub mod fit;
mod geometry;
pub mod mujoco_wrap;
pub mod sampling;
pub mod wrap;

pub use compile::{PathError, PathSet};
pub use evaluate::{PathNode, PathResult, PointForce};
pub use geometry::PathGeometry;
pub use wrap::apply::UnsettledPasses;
