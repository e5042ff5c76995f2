//! External forces and torques on the bones: MuJoCo's `mj_applyFT`.

use nalgebra::{Point3, Vector3};
use sinew_model::KinematicState;

/// In which axes an [`ExternalLoad`]'s force and torque are given.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum LoadFrame {
    /// Ground (world) axes.
    #[default]
    World,
    /// The body's own axes (they turn with it).
    Body,
}

/// A force and a torque applied at a point fixed on a body.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalLoad {
    /// The body (model order).
    pub body: usize,
    /// Where the force acts, in the body's frame (m).
    pub point: Vector3<f64>,
    /// The force (N), in `frame` axes.
    pub force: Vector3<f64>,
    /// A pure torque (N m), in `frame` axes.
    pub torque: Vector3<f64>,
    /// The axes of `force` and `torque`.
    pub frame: LoadFrame,
    /// When the force comes from a spring-damper to a point (a grasp): its stiffness (N/m)
    /// and damping (N s/m), isotropic. The engine then applies the force's change over the
    /// tick implicitly, as it does the muscles' (`∂τ/∂q = −k·JᵀJ`, `∂τ/∂q̇ = −c·JᵀJ`, `J` the
    /// point's Jacobian), so a stiff grasp on a light hand stays stable at 1 ms.
    pub spring: Option<(f64, f64)>,
    /// The apparent mass (kg, a 3×3 matrix in world axes) of what the load comes from, as felt
    /// at the point: a held barbell's `m·I`. Not used by the
    /// integration (the load's force already carries it, a tick late); controllers use it to
    /// anticipate how the force will change when they accelerate the point.
    pub payload: nalgebra::Matrix3<f64>,
}

impl ExternalLoad {
    /// A force in world axes at a point on `body` (body frame).
    pub fn force_at(body: usize, point: Vector3<f64>, force: Vector3<f64>) -> ExternalLoad {
        ExternalLoad { body, point, force, torque: Vector3::zeros(), frame: LoadFrame::World, spring: None, payload: nalgebra::Matrix3::zeros() }
    }

    /// The force and torque in world axes and the point in ground, at `state`.
    pub fn in_world(&self, state: &KinematicState) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let pose = state.poses[self.body];
        let point = (pose * Point3::from(self.point)).coords;
        match self.frame {
            LoadFrame::World => (point, self.force, self.torque),
            LoadFrame::Body => (point, pose.rotation * self.force, pose.rotation * self.torque),
        }
    }

    /// Adds `−k·JᵀJ` and `−c·JᵀJ` of a spring load to `stiffness` and `damping` (free
    /// coordinates); nothing for other loads.
    pub fn add_spring_linearization(&self, state: &KinematicState, stiffness: &mut nalgebra::DMatrix<f64>, damping: &mut nalgebra::DMatrix<f64>) {
        let Some((k, c)) = self.spring else { return };
        let (point, _, _) = self.in_world(state);
        let origin = state.poses[self.body].translation.vector;
        let rates: Vec<Vector3<f64>> = state.twists(self.body).iter().map(|t| t.point_rate(&point, &origin)).collect();
        for (i, a) in rates.iter().enumerate() {
            for (j, b) in rates.iter().enumerate() {
                let jj = a.dot(b);
                stiffness[(i, j)] -= k * jj;
                damping[(i, j)] -= c * jj;
            }
        }
    }

    /// Adds `Jᵀ Λ J`, the payload's apparent inertia in the free coordinates, to `inertia`.
    pub fn add_payload_inertia(&self, state: &KinematicState, inertia: &mut nalgebra::DMatrix<f64>) {
        if self.payload == nalgebra::Matrix3::zeros() {
            return;
        }
        let (point, _, _) = self.in_world(state);
        let origin = state.poses[self.body].translation.vector;
        let rates: Vec<Vector3<f64>> = state.twists(self.body).iter().map(|t| t.point_rate(&point, &origin)).collect();
        for (i, a) in rates.iter().enumerate() {
            let pa = self.payload * a;
            for (j, b) in rates.iter().enumerate() {
                inertia[(i, j)] += pa.dot(b);
            }
        }
    }

    /// Adds the load's generalized forces `Jᵀ [f; m]` in the free coordinates to `tau`.
    pub fn add_generalized_forces(&self, state: &KinematicState, tau: &mut [f64]) {
        let (point, force, torque) = self.in_world(state);
        let origin = state.poses[self.body].translation.vector;
        for (j, twist) in state.twists(self.body).iter().enumerate() {
            tau[j] += force.dot(&twist.point_rate(&point, &origin)) + torque.dot(&twist.angular);
        }
    }
}
