//! Where the tracked joints sit on the model.

use nalgebra::{Isometry3, Matrix3, Rotation3, UnitQuaternion, Vector3};
use sinew_input::KINECT_JOINTS;
use sinew_model::{Model, Skeleton, GROUND};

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

/// A body whose orientation a tracked joint's frame follows.
///
/// The joint frame is fixed on the body: `R_camera_joint = R_camera_thorax · R_thorax_body(q) ·
/// body_from_joint`, so the fit's target for the body is `R_thorax_body = R_camera_thorax⁻¹ ·
/// R_camera_joint · body_from_joint⁻¹`.
#[derive(Clone, Debug, PartialEq)]
pub struct OrientationMarker {
    /// The tracked joint's index (k4abt order).
    pub joint: usize,
    /// The body the joint frame turns with (`None`: the thorax).
    pub body: Option<usize>,
    /// The joint frame's axes in the body frame (the fixed offset between the two).
    pub body_from_joint: UnitQuaternion<f64>,
    /// Whether the body moves with the shoulder and elbow coordinates only (see
    /// [`VirtualMarker::proximal`]).
    pub proximal: bool,
}

/// The k4abt frame of a joint at MoBL-ARMS's reference pose, in the thorax frame (x forward,
/// y up, z right), from the direction `along` of its bone: x along it, y forward (the thorax's
/// x made normal to x), z = x × y.
///
/// For the right arm's joints `along` points from the joint's child to the joint (up when the
/// arm hangs; z is then medial), for the spine's from the joint to its child (up). This reads
/// the SDK's figure (x along the bone, the right side's axes mirrored from the left's) as
/// discussed in Azure-Kinect-Sensor-SDK issues 654, 687 and 1414, where users also report
/// the figure and the SDK's output disagreeing for the hand (unverified). A real sensor's
/// offsets should come from [`KinectArmMarkers::calibrate_orientations`] at a known pose; the
/// fit itself only needs the offsets to be fixed, not this particular convention.
pub fn k4abt_joint_frame(along: &Vector3<f64>) -> UnitQuaternion<f64> {
    let x = along.normalize();
    let forward = Vector3::x();
    let y = (forward - x * x.dot(&forward)).normalize();
    let z = x.cross(&y);
    UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(Matrix3::from_columns(&[x, y, z])))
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
///
/// Orientations: SPINE_NAVEL's and SPINE_CHEST's frames turn with the thorax (their bones
/// point to SPINE_CHEST and NECK), SHOULDER_RIGHT's frame with the humerus, ELBOW_RIGHT's with the radius
/// (the forearm, pronation included: k4abt's elbow frame describes the elbow→wrist bone),
/// WRIST_RIGHT's and HAND_RIGHT's with the hand. Their offsets are set at the reference pose
/// (every free coordinate 0: the arm hanging, elbow straight, forearm and wrist neutral), where
/// each joint's frame is [`k4abt_joint_frame`] of its bone: for the arm from its child joint's
/// point (ELBOW, WRIST, HAND, HANDTIP) to its own, for the spine from its own to its child's.
#[derive(Clone, Debug, PartialEq)]
pub struct KinectArmMarkers {
    /// Points fixed to the thorax, used to find its pose in the camera frame.
    pub trunk: Vec<VirtualMarker>,
    /// Points on the arm, used for the coordinates.
    pub arm: Vec<VirtualMarker>,
    /// Joint frames on the arm's bodies, used for the coordinates when a frame carries them.
    pub orientations: Vec<OrientationMarker>,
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
        let skeleton = Skeleton::new(model).ok()?;
        let mut state = skeleton.new_state();
        skeleton.update(&vec![0.0; skeleton.free_coordinates().len()], &mut state);
        let at_reference = |m: &VirtualMarker| m.body.map_or(m.location, |b| (state.poses[b] * nalgebra::Point3::from(m.location)).coords);
        let point_of = |name: &str| arm.iter().chain(&trunk).find(|m| m.joint == joint(name)).map(at_reference);
        let frame = |joint_name: &str, child: &str, body_name: &str| -> Option<OrientationMarker> {
            let b = body(body_name)?;
            let bone = point_of(child)? - point_of(joint_name)?;
            let thorax_from_joint = k4abt_joint_frame(&if b.is_some() { -bone } else { bone });
            let thorax_from_body = b.map_or(UnitQuaternion::identity(), |b| state.poses[b].rotation);
            Some(OrientationMarker {
                joint: joint(joint_name),
                body: b,
                body_from_joint: thorax_from_body.inverse() * thorax_from_joint,
                proximal: body_name != "radius" && body_name != "hand",
            })
        };
        let orientations = vec![
            frame("SPINE_NAVEL", "SPINE_CHEST", GROUND)?,
            frame("SPINE_CHEST", "NECK", GROUND)?,
            frame("SHOULDER_RIGHT", "ELBOW_RIGHT", "humerus")?,
            frame("ELBOW_RIGHT", "WRIST_RIGHT", "radius")?,
            frame("WRIST_RIGHT", "HAND_RIGHT", "hand")?,
            frame("HAND_RIGHT", "HANDTIP_RIGHT", "hand")?,
        ];
        Some(KinectArmMarkers { trunk, arm, orientations })
    }

    /// Sets every orientation offset from one frame at a known pose (a calibration, e.g. the
    /// subject holding the reference pose, or any pose solved from positions):
    /// `body_from_joint = R_thorax_body(free)⁻¹ · R_camera_thorax⁻¹ · R_camera_joint`. Joints
    /// without an orientation in `orientations` keep their offsets.
    pub fn calibrate_orientations(
        &mut self,
        skeleton: &Skeleton,
        free: &[f64],
        camera_from_thorax: &Isometry3<f64>,
        orientations: &[Option<UnitQuaternion<f64>>; 32],
    ) {
        let poses = skeleton.body_poses(&skeleton.complete(free));
        for m in &mut self.orientations {
            if let Some(camera_from_joint) = orientations[m.joint] {
                let thorax_from_body = m.body.map_or(UnitQuaternion::identity(), |b| poses[b].rotation);
                m.body_from_joint = thorax_from_body.inverse() * camera_from_thorax.rotation.inverse() * camera_from_joint;
            }
        }
    }
}
