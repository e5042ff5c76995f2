//! Mass properties of bodies: from `<inertial>`, or from the body's geoms as MuJoCo's
//! `inertiafromgeom` computes them (solid primitives at their `density`, default 1000 kg/m³,
//! or their `mass`; meshes in [`crate::mesh`]).

use crate::xml::{Element, Result};
use nalgebra::{Isometry3, Matrix3, Vector3};

/// Mass, centre of mass and central inertia, in some frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct MassProperties {
    pub mass: f64,
    pub centre: Vector3<f64>,
    /// About `centre`, in the frame's axes.
    pub inertia: Matrix3<f64>,
}

impl MassProperties {
    /// Nothing.
    pub fn zero() -> MassProperties {
        MassProperties { mass: 0.0, centre: Vector3::zeros(), inertia: Matrix3::zeros() }
    }

    /// The same body seen from the frame in which `frame` places the one it is given in.
    pub fn transformed(&self, frame: &Isometry3<f64>) -> MassProperties {
        let r = frame.rotation.to_rotation_matrix().into_inner();
        MassProperties { mass: self.mass, centre: (frame * nalgebra::Point3::from(self.centre)).coords, inertia: r * self.inertia * r.transpose() }
    }

    /// The union of several bodies (parallel-axis theorem).
    pub fn combined(parts: &[MassProperties]) -> MassProperties {
        let mass: f64 = parts.iter().map(|p| p.mass).sum();
        if mass <= 0.0 {
            return MassProperties::zero();
        }
        let centre = parts.iter().map(|p| p.centre * p.mass).sum::<Vector3<f64>>() / mass;
        let inertia = parts
            .iter()
            .map(|p| {
                let d = p.centre - centre;
                p.inertia + p.mass * (Matrix3::identity() * d.norm_squared() - d * d.transpose())
            })
            .sum();
        MassProperties { mass, centre, inertia }
    }

    /// MuJoCo's `boundmass`/`boundinertia`: the mass raised to `bounds[0]` and each principal
    /// moment to `bounds[1]` (the principal axes kept); unchanged when nothing is below them.
    pub fn bounded(self, bounds: [f64; 2]) -> MassProperties {
        let [mass_bound, inertia_bound] = bounds;
        let mass = self.mass.max(mass_bound);
        let eigen = self.inertia.symmetric_eigen();
        let inertia = if eigen.eigenvalues.iter().any(|&m| m < inertia_bound) {
            let clamped = eigen.eigenvalues.map(|m| m.max(inertia_bound));
            eigen.eigenvectors * Matrix3::from_diagonal(&clamped) * eigen.eigenvectors.transpose()
        } else {
            self.inertia
        };
        MassProperties { mass, centre: self.centre, inertia }
    }

    /// sinew's `[Ixx, Iyy, Izz, Ixy, Ixz, Iyz]` (matrix entries).
    pub fn inertia_entries(&self) -> [f64; 6] {
        let i = &self.inertia;
        [i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 1)], i[(0, 2)], i[(1, 2)]]
    }
}

/// An `<inertial>`: `mass`, `pos`, orientation and `diaginertia` (principal moments in the
/// inertial frame) or `fullinertia` (`I11 I22 I33 I12 I13 I23` in the inertial frame).
pub(crate) fn read_inertial(element: &Element, frame: &Isometry3<f64>) -> Result<MassProperties> {
    let mass = element.numbers("mass")?.ok_or_else(|| element.error("<inertial> needs a mass"))?;
    let [mass] = mass.as_slice() else { return Err(element.error("mass needs 1 number")) };
    if *mass < 0.0 {
        return Err(element.error(format!("mass must not be negative, is {mass}")));
    }
    let inertia = match (element.has("diaginertia"), element.has("fullinertia")) {
        (true, false) => Matrix3::from_diagonal(&Vector3::from(element.array("diaginertia", [0.0; 3])?)),
        (false, true) => {
            let [xx, yy, zz, xy, xz, yz] = element.array("fullinertia", [0.0; 6])?;
            Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz)
        }
        _ => return Err(element.error("<inertial> needs exactly one of diaginertia and fullinertia")),
    };
    let local = MassProperties { mass: *mass, centre: Vector3::zeros(), inertia };
    Ok(local.transformed(frame))
}

/// A solid primitive geom's volume and its inertia per unit mass about its centre, in its
/// frame (MuJoCo's formulas; `size` as MJCF gives it: radius, half-lengths).
pub(crate) fn primitive(kind: &str, size: &[f64; 3]) -> Option<(f64, Matrix3<f64>)> {
    use std::f64::consts::PI;
    let [a, b, c] = *size;
    let diagonal = |x: f64, y: f64, z: f64| Matrix3::from_diagonal(&Vector3::new(x, y, z));
    match kind {
        "sphere" => Some((4.0 * PI * a.powi(3) / 3.0, diagonal(1.0, 1.0, 1.0) * (0.4 * a * a))),
        "cylinder" => {
            let (r, h) = (a, 2.0 * b);
            let side = (3.0 * r * r + h * h) / 12.0;
            Some((PI * r * r * h, diagonal(side, side, r * r / 2.0)))
        }
        "capsule" => {
            let (r, h) = (a, 2.0 * b);
            let volume = PI * (r * r * h + 4.0 * r.powi(3) / 3.0);
            // Per unit mass: the cylinder's share and the two hemispheres' share, displaced.
            let spheres = 4.0 * r / (4.0 * r + 3.0 * h);
            let cylinder = 1.0 - spheres;
            let side = cylinder * (3.0 * r * r + h * h) / 12.0 + spheres * (0.4 * r * r + h * (3.0 * r + 2.0 * h) / 8.0);
            let axial = cylinder * r * r / 2.0 + spheres * 0.4 * r * r;
            Some((volume, diagonal(side, side, axial)))
        }
        "ellipsoid" => Some((4.0 * PI * a * b * c / 3.0, diagonal(b * b + c * c, a * a + c * c, a * a + b * b) / 5.0)),
        "box" => Some((8.0 * a * b * c, diagonal(b * b + c * c, a * a + c * c, a * a + b * b) / 3.0)),
        _ => None,
    }
}
