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
}

impl ExternalLoad {
    /// A force in world axes at a point on `body` (body frame).
    pub fn force_at(body: usize, point: Vector3<f64>, force: Vector3<f64>) -> ExternalLoad {
        ExternalLoad { body, point, force, torque: Vector3::zeros(), frame: LoadFrame::World }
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

    /// Adds the load's generalized forces `Jᵀ [f; m]` in the free coordinates to `tau`.
    pub fn add_generalized_forces(&self, state: &KinematicState, tau: &mut [f64]) {
        let (point, force, torque) = self.in_world(state);
        let origin = state.poses[self.body].translation.vector;
        for (j, twist) in state.twists(self.body).iter().enumerate() {
            tau[j] += force.dot(&twist.point_rate(&point, &origin)) + torque.dot(&twist.angular);
        }
    }
}
