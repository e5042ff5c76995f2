//! Where the Azure Kinect's joints sit on MyoSuite's MyoArm.

use crate::markers::{KinectArmMarkers, VirtualMarker};
use nalgebra::Vector3;
use sinew_input::KINECT_JOINTS;
use sinew_model::Model;

/// A point on the model: the body (`None`: ground) and the location in its frame (m).
pub type ModelPoint = (Option<usize>, Vector3<f64>);

/// The middle fingertip and the thumb tip in their distal phalanges' frames (mm): MyoArm's
/// `MFtip_r` and `THtip_r` sites, as the Leap mapping places them.
const MIDDLE_TIP: [f64; 3] = crate::hand_myoarm::FINGERS[1].3;
const THUMB_TIP: [f64; 3] = crate::hand_myoarm::THUMB.1;

impl KinectArmMarkers {
    /// The mapping for MyoSuite's MyoArm (bodies looked up by name in `model`, the file's
    /// marker sites through `site`, which gives a site's body and location by name, e.g. from
    /// `sinew_mjcf::MjcfModel::sites`); `None` when one is missing. Positions only (no joint
    /// orientations: the k4abt frames' offsets would need MyoArm's own reference directions).
    ///
    /// MyoArm's ground is MuJoCo's world (z up), its trunk welded to it: the trunk's joints are
    /// NECK at the `C7_marker_r` site, SPINE_CHEST at `thoracis_spine`, SPINE_NAVEL at
    /// `lumbar_spine`, CLAVICLE_LEFT at `clavicle_l` and SHOULDER_LEFT at `Shoulder_l`. The arm:
    /// CLAVICLE_RIGHT at `Clavicle_marker_r`, SHOULDER_RIGHT at the glenohumeral centre
    /// (`humerus_r`'s origin), ELBOW_RIGHT midway between `Elbow_Lateral_marker_r` and
    /// `Elbow_Medial_marker_r`, WRIST_RIGHT at the wrist's centre (`lunate_r`'s origin), HAND_RIGHT
    /// at the middle metacarpal (`thirdmc_r`'s origin, mid-palm), HANDTIP_RIGHT at the middle
    /// fingertip and THUMB_RIGHT at the thumb tip (both move with the digits). The shoulder's,
    /// the elbow's and the wrist's points seed the coarse search over the shoulder and the elbow.
    pub fn myoarm(model: &Model, site: impl Fn(&str) -> Option<ModelPoint>) -> Option<KinectArmMarkers> {
        let joint = |name: &str| KINECT_JOINTS.iter().position(|j| *j == name);
        let marker = |name: &str, (body, location): ModelPoint, proximal: bool| Some(VirtualMarker { joint: joint(name)?, body, location, proximal });
        let body = |name: &str, mm: [f64; 3]| -> Option<ModelPoint> { Some((Some(model.body_index(name)?), Vector3::from(mm) * 1e-3)) };
        let (lateral, medial) = (site("Elbow_Lateral_marker_r")?, site("Elbow_Medial_marker_r")?);
        if lateral.0 != medial.0 {
            return None;
        }
        let elbow = (lateral.0, (lateral.1 + medial.1) / 2.0);
        let trunk = vec![
            marker("NECK", site("C7_marker_r")?, true)?,
            marker("SPINE_CHEST", site("thoracis_spine")?, true)?,
            marker("SPINE_NAVEL", site("lumbar_spine")?, true)?,
            marker("CLAVICLE_LEFT", site("clavicle_l")?, true)?,
            marker("SHOULDER_LEFT", site("Shoulder_l")?, true)?,
        ];
        if trunk.iter().any(|m| m.body.is_some()) {
            return None;
        }
        let arm = vec![
            marker("CLAVICLE_RIGHT", site("Clavicle_marker_r")?, true)?,
            marker("SHOULDER_RIGHT", body("humerus_r", [0.0; 3])?, true)?,
            marker("ELBOW_RIGHT", elbow, true)?,
            marker("WRIST_RIGHT", body("lunate_r", [0.0; 3])?, true)?,
            marker("HAND_RIGHT", body("thirdmc_r", [0.0; 3])?, false)?,
            marker("HANDTIP_RIGHT", body("distph3_r", MIDDLE_TIP)?, false)?,
            marker("THUMB_RIGHT", body("distal_thumb_r", THUMB_TIP)?, false)?,
        ];
        Some(KinectArmMarkers { trunk, arm, orientations: Vec::new() })
    }
}
