//! Where a Leap Motion hand's points sit on MyoSuite's MyoArm, whose fingers and thumb move.

use crate::hand::{leap_joint, LeapHandMarkers, LeapMarker, LeapPoint};
use nalgebra::Vector3;
use sinew_model::{Model, Skeleton};

/// A finger's Leap name, its four bodies, the metacarpal's base (mm) and the tip (mm).
pub(crate) type Finger = (&'static str, [&'static str; 4], [f64; 3], [f64; 3]);

/// The index..pinky digits: Leap's name, MyoArm's metacarpal, proximal, middle and distal
/// phalanx bodies, the metacarpal's base in its body frame (mm, from the bone's mesh) and the
/// fingertip site in the distal phalanx's frame (mm, the file's `IFtip_r`..`LFtip_r`).
pub(crate) const FINGERS: [Finger; 4] = [
    ("INDEX", ["secondmc_r", "2proxph_r", "midph2_r", "distph2_r"], [-4.9, 31.1, -5.4], [2.0, -18.0, 0.0]),
    ("MIDDLE", ["thirdmc_r", "3proxph_r", "midph3_r", "distph3_r"], [-0.4, 32.4, -4.6], [2.0, -19.0, -1.0]),
    ("RING", ["fourthmc_r", "4proxph_r", "midph4_r", "distph4_r"], [3.0, 31.2, -1.9], [-1.0, -18.0, 1.0]),
    ("PINKY", ["fifthmc_r", "5proxph_r", "midph5_r", "distph5_r"], [3.6, 27.4, 1.0], [-1.0, -17.0, -3.0]),
];

/// The thumb's metacarpal, proximal and distal phalanx bodies, and its tip site `THtip_r` in
/// the distal phalanx's frame (mm).
pub(crate) const THUMB: ([&str; 3], [f64; 3]) = (["firstmc_r", "proximal_thumb_r", "distal_thumb_r"], [10.0, -20.0, -8.0]);

/// The coordinates a hand alone refits: the forearm's rotation and the wrist first (they place
/// the palm), then the thumb's and the fingers'.
const WRIST: [&str; 3] = ["pro_sup_r", "deviation_r", "flexion_r"];
const DIGITS: [&str; 20] = [
    "cmc_flexion",
    "cmc_abduction",
    "mp_flexion_r",
    "ip_flexion_r",
    "mcp2_flexion_r",
    "mcp2_abduction_r",
    "pm2_flexion_r",
    "md2_flexion_r",
    "mcp3_flexion_r",
    "mcp3_abduction_r",
    "pm3_flexion_r",
    "md3_flexion",
    "mcp4_flexion_r",
    "mcp4_abduction_r",
    "pm4_flexion",
    "md4_flexion_r",
    "mcp5_flexion_r",
    "mcp5_abduction_r",
    "pm5_flexion_r",
    "md5_flexion_r",
];

impl LeapHandMarkers {
    /// The mapping for MyoSuite's MyoArm (`myoarm_r.xml` imported by `sinew-mjcf`; bodies and
    /// coordinates looked up by name in `model`), `None` when the model lacks one of them.
    ///
    /// MyoArm's hand has 20 degrees of freedom beyond the wrist: the thumb's carpometacarpal
    /// (flexion, abduction), metacarpophalangeal and interphalangeal joints, and per finger the
    /// metacarpophalangeal (flexion, abduction), proximal and distal interphalangeal joints,
    /// each a hinge at the origin of the distal body's frame. All 24 distinct Leap points are
    /// fitted besides the wrist:
    ///
    /// - the wrist (`arm.next_joint`) at `lunate_r`'s origin, where `deviation_r` and
    ///   `flexion_r` hinge;
    /// - index..pinky: the carpometacarpal point (`<DIGIT>_METACARPAL`) at the base of the
    ///   metacarpal (the proximal extreme of MyoArm's bone mesh `2mc.stl`..`5mc.stl` along its
    ///   principal axis), the knuckle (`_PROXIMAL`), the proximal interphalangeal (`_INTERMEDIATE`)
    ///   and distal interphalangeal (`_DISTAL`) joints at the origins of the proximal, middle and
    ///   distal phalanges (their hinges' centres), and the tip (`_TIP`) at MyoArm's fingertip
    ///   site (`IFtip_r`..`LFtip_r`, the pad of the distal phalanx, 17-19 mm from the joint);
    /// - the thumb: Leap's zero-length metacarpal ends at the carpometacarpal joint
    ///   (`THUMB_PROXIMAL`, point 1; point 0 is the same point and left out so it is not counted
    ///   twice) at `firstmc_r`'s origin, its metacarpophalangeal (`THUMB_INTERMEDIATE`) and
    ///   interphalangeal (`THUMB_DISTAL`) joints at the origins of `proximal_thumb_r` and
    ///   `distal_thumb_r`, the tip at `THtip_r`.
    ///
    /// [`LeapHandMarkers::hand_only`] is `pro_sup_r`, `deviation_r`, `flexion_r`, then the 20
    /// digit coordinates, which are also [`LeapHandMarkers::fingers`]. The points are the
    /// model's (one subject's hand): a person's phalanges differ in length, and Leap's joint
    /// centres are its own hand model's, so real residuals stay at millimetres (scaling the
    /// hand to a person is future work).
    pub fn myoarm(model: &Model) -> Option<LeapHandMarkers> {
        let body = |name: &str| model.body_index(name);
        let at = |point: LeapPoint, body: usize, mm: [f64; 3]| LeapMarker { point, body, location: Vector3::from(mm) * 1e-3 };
        let joint = |name: String| LeapPoint::Joint(leap_joint(&name));
        let mut points = vec![at(LeapPoint::Wrist, body("lunate_r")?, [0.0; 3])];
        let (thumb_bodies, thumb_tip) = THUMB;
        for (k, name) in thumb_bodies.iter().enumerate() {
            points.push(at(LeapPoint::Joint(k + 1), body(name)?, [0.0; 3]));
        }
        points.push(at(joint("THUMB_TIP".into()), body(thumb_bodies[2])?, thumb_tip));
        for (digit, [metacarpal, proximal, middle, distal], base, tip) in FINGERS {
            points.push(at(joint(format!("{digit}_METACARPAL")), body(metacarpal)?, base));
            points.push(at(joint(format!("{digit}_PROXIMAL")), body(proximal)?, [0.0; 3]));
            points.push(at(joint(format!("{digit}_INTERMEDIATE")), body(middle)?, [0.0; 3]));
            points.push(at(joint(format!("{digit}_DISTAL")), body(distal)?, [0.0; 3]));
            points.push(at(joint(format!("{digit}_TIP")), body(distal)?, tip));
        }
        let skeleton = Skeleton::new(model).ok()?;
        let free = skeleton.free_coordinates();
        let free_index = |name: &&str| model.coordinate_index(name).and_then(|c| free.iter().position(|&f| f == c));
        let fingers = DIGITS.iter().map(free_index).collect::<Option<Vec<usize>>>()?;
        let mut hand_only = WRIST.iter().map(free_index).collect::<Option<Vec<usize>>>()?;
        hand_only.extend(&fingers);
        Some(LeapHandMarkers { points, hand_only, fingers })
    }
}
