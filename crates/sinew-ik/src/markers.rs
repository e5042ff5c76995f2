//! Where the tracked joints sit on the model.

use nalgebra::Vector3;
use sinew_input::KINECT_JOINTS;
use sinew_model::{Model, GROUND};

/// A model point that a tracked joint follows.
#[derive(Clone, Debug, PartialEq)]
pub struct VirtualMarker {
    /// The tracked joint's index (k4abt order).
    pub joint: usize,
    /// The body the point is fixed on (`None`: the thorax, which is ground in MoBL-ARMS).
    pub body: Option<usize>,
    /// Location in the body frame (m).
    pub location: Vector3<f64>,
    /// Whether the point moves with the shoulder and elbow coordinates only (not the forearm's
    /// rotation or the wrist): used for the first stage of a coarse search.
    pub proximal: bool,
}

/// The Azure Kinect joints that drive MoBL-ARMS's right arm, and where they sit on it.
///
/// Arm: SHOULDER_RIGHT at the glenohumeral centre (the humerus origin), ELBOW_RIGHT midway
/// between the model's lateral and medial epicondyle markers, WRIST_RIGHT at the wrist centre
/// (proximal_row's origin), HAND_RIGHT at the model's `Handle` marker (the palm), HANDTIP_RIGHT
/// at the middle fingertip and THUMB_RIGHT at the thumb tip (estimates on the hand frame),
/// CLAVICLE_RIGHT at the `R.Clavicle` marker. Trunk (fixed to the thorax): NECK at `C7`, and
/// SPINE_CHEST, SPINE_NAVEL, CLAVICLE_LEFT, SHOULDER_LEFT at estimates mirrored from the right
/// side across the sagittal plane (z = 0). The estimates are generic; fitting them to a person
/// (scaling) is future work.
#[derive(Clone, Debug, PartialEq)]
pub struct KinectArmMarkers {
    /// Points fixed to the thorax, used to find its pose in the camera frame.
    pub trunk: Vec<VirtualMarker>,
    /// Points on the arm, used for the coordinates.
    pub arm: Vec<VirtualMarker>,
}

fn joint(name: &str) -> usize {
    KINECT_JOINTS.iter().position(|j| *j == name).expect("a k4abt joint name")
}

impl KinectArmMarkers {
    /// The mapping for MoBL-ARMS (bodies looked up by name in `model`); `None` when the model
    /// lacks one of them.
    pub fn mobl_arms(model: &Model) -> Option<KinectArmMarkers> {
        let body = |name: &str| if name == GROUND { Some(None) } else { model.body_index(name).map(Some) };
        let marker = |name: &str| model.markers.iter().find(|m| m.name == name).map(|m| Vector3::from(m.location));
        let point = |joint_name: &str, body_name: &str, location: Vector3<f64>| -> Option<VirtualMarker> {
            let proximal = !["radius", "proximal_row", "hand"].contains(&body_name) || location == Vector3::zeros();
            Some(VirtualMarker { joint: joint(joint_name), body: body(body_name)?, location, proximal })
        };
        let elbow = (marker("R.Elbow.Lateral")? + marker("R.Elbow.Medial")?) / 2.0;
        let arm = vec![
            point("CLAVICLE_RIGHT", "clavicle", marker("R.Clavicle")?)?,
            point("SHOULDER_RIGHT", "humerus", Vector3::zeros())?,
            point("ELBOW_RIGHT", "humerus", elbow)?,
            point("WRIST_RIGHT", "proximal_row", Vector3::zeros())?,
            point("HAND_RIGHT", "hand", marker("Handle")?)?,
            point("HANDTIP_RIGHT", "hand", Vector3::new(0.0, -0.16, 0.0))?,
            point("THUMB_RIGHT", "hand", Vector3::new(0.045, -0.09, 0.035))?,
        ];
        let trunk = vec![
            point("NECK", GROUND, marker("C7")?)?,
            point("SPINE_CHEST", GROUND, Vector3::new(-0.06, -0.12, 0.0))?,
            point("SPINE_NAVEL", GROUND, Vector3::new(-0.06, -0.32, 0.0))?,
            point("CLAVICLE_LEFT", GROUND, Vector3::new(0.0, 0.01, -0.06))?,
            point("SHOULDER_LEFT", GROUND, Vector3::new(-0.027, 0.0, -0.17))?,
        ];
        Some(KinectArmMarkers { trunk, arm })
    }
}
