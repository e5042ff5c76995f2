//! What an MJCF import gives besides sinew's [`sinew_model::Model`]: joint properties, sites, wrapping
//! geoms, tendons and muscle actuators, in MuJoCo's order.

use crate::xml::{Element, Result};
use nalgebra::Isometry3;
use serde::{Deserialize, Serialize};
use sinew_path::mujoco_wrap::WrapKind;

/// An imported MJCF model.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MjcfModel {
    /// The skeleton: bodies, joints, coordinates (one per MuJoCo joint, in MuJoCo's order) and
    /// couplings (MuJoCo's joint equalities, exact here). It has no muscles: MuJoCo's are in
    /// [`MjcfModel::muscles`].
    pub model: sinew_model::Model,
    /// One per coordinate, in the same order.
    pub joints: Vec<JointProperties>,
    /// Sites, in MuJoCo's order.
    pub sites: Vec<Site>,
    /// The geoms tendons wrap over, in order of first use.
    pub wrap_geoms: Vec<WrapGeom>,
    /// Tendons, in MuJoCo's order.
    pub tendons: Vec<Tendon>,
    /// Muscle actuators, in MuJoCo's order.
    pub muscles: Vec<MuscleActuator>,
    /// `option timestep` (s).
    pub timestep: f64,
    /// `option integrator`.
    pub integrator: Integrator,
}

/// MuJoCo's joint properties that sinew's coordinates do not carry.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JointProperties {
    /// The joint's (and coordinate's) name.
    pub name: String,
    /// Rotor inertia added to the mass matrix's diagonal (kg m², or kg for a slide).
    pub armature: f64,
    /// Viscous damping (N m s/rad, or N s/m).
    pub damping: f64,
    /// Spring stiffness (N m/rad, or N/m).
    pub stiffness: f64,
    /// The spring's rest position (rad or m).
    pub spring_reference: f64,
    /// Dry friction (N m, or N).
    pub friction_loss: f64,
    /// Whether the range is enforced (by a soft limit in MuJoCo).
    pub limited: bool,
    /// The limit's `solreflimit`: time constant (s) and damping ratio (or, both negative,
    /// stiffness and damping).
    pub limit_solref: [f64; 2],
    /// The limit's `solimplimit`: `[d0, d_width, width, midpoint, power]`.
    pub limit_solimp: [f64; 5],
    /// Distance from the limit (rad or m) at which the limit becomes active.
    pub margin: f64,
}

/// A point on a body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Site {
    /// Name (MuJoCo allows none; then empty).
    pub name: String,
    /// The body's index in [`sinew_model::Model::bodies`]; `None`: ground.
    pub body: Option<usize>,
    /// Position in the body frame (m).
    pub position: [f64; 3],
}

/// A sphere or cylinder a spatial tendon wraps over.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WrapGeom {
    /// The geom's name.
    pub name: String,
    /// The body's index in [`sinew_model::Model::bodies`]; `None`: ground.
    pub body: Option<usize>,
    /// The geom frame in the body frame (a cylinder's axis is its z); in sinew's JSON as
    /// `[x, y, z, qw, qx, qy, qz]`.
    #[serde(with = "placement_serde")]
    pub placement: Isometry3<f64>,
    /// Sphere or (infinite) cylinder.
    pub kind: WrapKind,
    /// Radius (m).
    pub radius: f64,
}

/// A tendon.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tendon {
    /// Name.
    pub name: String,
    /// Its path.
    pub path: TendonPath,
    /// Spring stiffness (N/m).
    pub stiffness: f64,
    /// Damping (N s/m).
    pub damping: f64,
    /// The spring's rest length range `springlength` (m); `[-1, -1]` is MuJoCo's "the length
    /// at the reference pose".
    pub spring_length: [f64; 2],
    /// Whether `range` is enforced.
    pub limited: bool,
    /// Length range (m).
    pub range: [f64; 2],
    /// Dry friction (N).
    pub friction_loss: f64,
}

/// The path of a tendon.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum TendonPath {
    /// Through sites, wrapping over geoms between them.
    Spatial(Vec<SpatialElement>),
    /// `length = Σ coefficient · q`: (coordinate index, coefficient).
    Fixed(Vec<(usize, f64)>),
}

/// One element of a spatial tendon's path.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum SpatialElement {
    /// A site (index in [`MjcfModel::sites`]).
    Site(usize),
    /// A wrapping geom (index in [`MjcfModel::wrap_geoms`]) and its optional side site.
    Geom {
        /// The geom.
        geom: usize,
        /// The side site (index in [`MjcfModel::sites`]).
        side_site: Option<usize>,
    },
}

/// A MuJoCo muscle actuator (`<general>` with `dyntype`, `gaintype` and `biastype` "muscle")
/// on a tendon.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuscleActuator {
    /// Name.
    pub name: String,
    /// The tendon's index in [`MjcfModel::tendons`].
    pub tendon: usize,
    /// `ctrlrange` when `ctrllimited`.
    pub control_range: Option<[f64; 2]>,
    /// `forcerange` (N, negative pulling) when `forcelimited`.
    pub force_range: Option<[f64; 2]>,
    /// `lengthrange` (m): the tendon's length range, used to scale the muscle.
    pub length_range: [f64; 2],
    /// Activation time constants `dynprm`: `[tau_act, tau_deact, tausmooth]` (s).
    pub dynamics: [f64; 3],
    /// `gainprm`.
    pub gain: MuscleParameters,
    /// `biasprm`.
    pub bias: MuscleParameters,
}

/// MuJoCo's muscle parameters (`gainprm`/`biasprm` of a muscle, in order).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct MuscleParameters {
    /// Operating range of normalised length `[range0, range1]` (at `lengthrange`).
    pub range: [f64; 2],
    /// Peak active force (N); negative: from `scale`.
    pub force: f64,
    /// Force scale when `force` is negative.
    pub scale: f64,
    /// Normalised length where active force vanishes below optimum.
    pub lmin: f64,
    /// Normalised length where active force vanishes above optimum.
    pub lmax: f64,
    /// Maximum shortening velocity (optimal lengths per second).
    pub vmax: f64,
    /// Passive force at `lmax`, relative to peak force.
    pub fpmax: f64,
    /// Active force at saturated lengthening, relative to peak force.
    pub fvmax: f64,
}

impl MuscleParameters {
    /// From MuJoCo's parameter vector.
    pub fn from_prm(p: &[f64; 10]) -> MuscleParameters {
        MuscleParameters { range: [p[0], p[1]], force: p[2], scale: p[3], lmin: p[4], lmax: p[5], vmax: p[6], fpmax: p[7], fvmax: p[8] }
    }
}

/// MuJoCo's numerical integrators.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Integrator {
    /// Semi-implicit Euler (MuJoCo's default).
    Euler,
    /// Fourth-order Runge-Kutta.
    Rk4,
    /// Implicit in velocity.
    Implicit,
    /// Implicit in velocity, without the Coriolis derivatives.
    ImplicitFast,
}

/// `<option>`: time step, gravity and integrator.
pub(crate) fn read_option(option: &Element) -> Result<(f64, [f64; 3], Integrator)> {
    option.reader.check_attributes(option.node, crate::attributes::OPTION)?;
    option.reader.check_children(option.node, &[])?;
    let timestep = option.number("timestep", 0.002)?;
    if timestep <= 0.0 {
        return Err(option.error(format!("timestep must be positive, is {timestep}")));
    }
    let gravity = option.array("gravity", [0.0, 0.0, -9.81])?;
    let integrator = match option.keyword("integrator", &["Euler", "RK4", "implicit", "implicitfast"], "Euler")? {
        "RK4" => Integrator::Rk4,
        "implicit" => Integrator::Implicit,
        "implicitfast" => Integrator::ImplicitFast,
        _ => Integrator::Euler,
    };
    Ok((timestep, gravity, integrator))
}

/// An [`Isometry3`] as `[x, y, z, qw, qx, qy, qz]` (nalgebra's own serde support is not enabled
/// in the workspace).
mod placement_serde {
    use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion};
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(placement: &Isometry3<f64>, serializer: S) -> Result<S::Ok, S::Error> {
        let (t, q) = (placement.translation.vector, placement.rotation.quaternion());
        [t.x, t.y, t.z, q.w, q.i, q.j, q.k].serialize(serializer)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<Isometry3<f64>, D::Error> {
        let [x, y, z, w, i, j, k] = <[f64; 7]>::deserialize(deserializer)?;
        let norm = (w * w + i * i + j * j + k * k).sqrt();
        if !(norm.is_finite() && (norm - 1.0).abs() < 1e-9) {
            return Err(serde::de::Error::custom(format!("a placement's quaternion has norm {norm}, not 1")));
        }
        Ok(Isometry3::from_parts(Translation3::new(x, y, z), UnitQuaternion::new_unchecked(Quaternion::new(w, i, j, k))))
    }
}
