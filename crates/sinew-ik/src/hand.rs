//! Where a Leap Motion hand's points sit on the model.

use nalgebra::{Isometry3, Point3, Vector3};
use sinew_input::{Landmark, LeapHand, Side, LEAP_JOINTS};
use sinew_model::{Model, Skeleton};

/// Which point of a Leap hand a marker follows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LeapPoint {
    /// The wrist (`arm.next_joint`, [`sinew_input::LeapHand::wrist`]).
    Wrist,
    /// The palm position ([`sinew_input::LeapHand::palm`]).
    Palm,
    /// One of the 25 joint points, by index ([`sinew_input::LEAP_JOINTS`] order).
    Joint(usize),
}

/// A model point that a Leap point follows.
#[derive(Clone, Debug, PartialEq)]
pub struct LeapMarker {
    /// The Leap point.
    pub point: LeapPoint,
    /// The body the model point is fixed on.
    pub body: usize,
    /// Location in the body frame (m).
    pub location: Vector3<f64>,
}

/// The Leap points that drive MoBL-ARMS's hand, and where they sit on it.
///
/// MoBL-ARMS's hand is one rigid body (`hand`, the carpals distal of the midcarpal joint, the
/// metacarpals and the fingers in one fixed posture), moved by the wrist's `deviation` and
/// `flexion` through `proximal_row`, and with the forearm by `pro_sup`. Only the points of a
/// real hand that stay (nearly) fixed on that body are fitted:
///
/// - the wrist (`arm.next_joint`) at the wrist centre, `proximal_row`'s origin (where the
///   Kinect's WRIST_RIGHT is, [`crate::KinectArmMarkers`]);
/// - for the index, middle, ring and pinky digits, the carpometacarpal joint (point `5·d`,
///   the metacarpal's `prev_joint`) at the base of the model's metacarpal and the knuckle (point
///   `5·d + 1`, the metacarpophalangeal joint) at the centre of the metacarpal head.
///
/// Left out: the finger points beyond the knuckles (the model's fingers do not move, a
/// person's do: fitting them would turn the wrist to make up for a bent finger), the whole
/// thumb (its carpometacarpal joint is a saddle that moves by tens of degrees against the
/// palm) and the palm position (Leap's own construct, not an anatomical point). The ring's and
/// the pinky's metacarpals move a little against the palm when a hand cups (4th/5th
/// carpometacarpal joints, up to 10-20° of flexion); they are kept because they give the fit its
/// breadth across the hand.
///
/// The locations (hand frame: y towards the wrist, x to the radial/index side, z dorsal) come
/// from the model's own bone meshes (`sdfast_1seg_hand_fr_c_{2,3,4,5}mc`, the same vertices in
/// OpenSim's `.vtp` and in the STL copies in `assets/meshes/mobl_arms/`, which sit in
/// the hand frame): each metacarpal's long axis by principal components, the base at the
/// proximal extreme of the bone along it, the knuckle half the head's width (9.5-10.6 mm)
/// short of the distal extreme. They are one subject's bones (the model's): a person's hand
/// differs in size and proportions (knuckle spacing, metacarpal lengths), and Leap's hand
/// model is its own estimate of joint centres, so real residuals stay at a few millimetres;
/// fitting the markers to a person (scaling) is future work.
#[derive(Clone, Debug, PartialEq)]
pub struct LeapHandMarkers {
    /// The fitted points.
    pub points: Vec<LeapMarker>,
    /// The free coordinates (indices into the skeleton's free coordinates) a hand alone
    /// refits, between body frames ([`crate::IkSolver::solve_hand`]): MoBL-ARMS's `pro_sup`,
    /// `deviation` and `flexion`. The hand's orientation fixes them once the forearm is placed.
    /// A hand with moving digits ([`LeapHandMarkers::myoarm`]) adds its digits' coordinates
    /// after these.
    pub hand_only: Vec<usize>,
    /// The coordinates among [`LeapHandMarkers::hand_only`] that move the digits (none for
    /// MoBL-ARMS's rigid hand). A hand alone that has lost its fit searches the wrist's
    /// coordinates against the palm's points ([`LeapPoint::on_palm`]) with the digits held,
    /// then fits everything from there.
    pub fingers: Vec<usize>,
}

impl LeapPoint {
    /// Whether the point stays fixed on the palm whatever the digits do: the wrist, the palm
    /// position, and each digit's carpometacarpal point and knuckle (points `5·d` and
    /// `5·d + 1`; for the thumb, whose Leap metacarpal has zero length, both are the
    /// carpometacarpal joint).
    pub fn on_palm(&self) -> bool {
        match self {
            LeapPoint::Wrist | LeapPoint::Palm => true,
            LeapPoint::Joint(j) => j % 5 <= 1,
        }
    }
}

/// Carpometacarpal (base) and knuckle (head centre) points of the index..pinky metacarpals in
/// MoBL-ARMS's hand frame (mm), from the model's meshes (see [`LeapHandMarkers`]).
const METACARPALS: [(&str, [f64; 3], [f64; 3]); 4] = [
    ("INDEX", [9.7, -6.6, -0.4], [18.9, -66.2, 9.5]),
    ("MIDDLE", [0.1, -6.8, 2.8], [0.9, -65.3, 10.4]),
    ("RING", [-9.1, -9.3, 1.6], [-14.4, -64.8, 4.6]),
    ("PINKY", [-18.3, -7.2, -3.3], [-24.3, -56.7, -5.1]),
];

pub(crate) fn leap_joint(name: &str) -> usize {
    LEAP_JOINTS.iter().position(|j| *j == name).expect("a Leap joint name")
}

impl LeapHandMarkers {
    /// The right hand a Leap would report with the bodies at `poses` (model frame, as
    /// `Skeleton::body_poses` gives them), for synthetic frames (tests, benchmarks, a virtual
    /// sensor): each fitted point's model-frame position goes through `place` (e.g. into the
    /// camera frame, with noise; `None` leaves it out); the points no marker follows are `None`.
    pub fn hand_at(&self, poses: &[Isometry3<f64>], mut place: impl FnMut(Point3<f64>) -> Option<Landmark>) -> LeapHand {
        let mut hand = LeapHand { id: 1, side: Side::Right, palm: None, wrist: None, joints: [None; 25] };
        for m in &self.points {
            let landmark = place(poses[m.body] * Point3::from(m.location));
            match m.point {
                LeapPoint::Wrist => hand.wrist = landmark,
                LeapPoint::Palm => hand.palm = landmark,
                LeapPoint::Joint(j) => hand.joints[j] = landmark,
            }
        }
        hand
    }

    /// The mapping for MoBL-ARMS (bodies and coordinates looked up by name in `model`);
    /// `None` when the model lacks one of them.
    pub fn mobl_arms(model: &Model) -> Option<LeapHandMarkers> {
        let hand = model.body_index("hand")?;
        let wrist = model.body_index("proximal_row")?;
        let mut points = vec![LeapMarker { point: LeapPoint::Wrist, body: wrist, location: Vector3::zeros() }];
        for (digit, base, head) in METACARPALS {
            // Leap names a digit's points by the bone that starts there: the metacarpal's base
            // is `<DIGIT>_METACARPAL`, the knuckle (the proximal phalanx's base) `<DIGIT>_PROXIMAL`.
            points.push(LeapMarker { point: LeapPoint::Joint(leap_joint(&format!("{digit}_METACARPAL"))), body: hand, location: Vector3::from(base) * 1e-3 });
            points.push(LeapMarker { point: LeapPoint::Joint(leap_joint(&format!("{digit}_PROXIMAL"))), body: hand, location: Vector3::from(head) * 1e-3 });
        }
        let skeleton = Skeleton::new(model).ok()?;
        let free = skeleton.free_coordinates();
        let hand_only = ["pro_sup", "deviation", "flexion"]
            .iter()
            .map(|name| model.coordinate_index(name).and_then(|c| free.iter().position(|&f| f == c)))
            .collect::<Option<Vec<usize>>>()?;
        Some(LeapHandMarkers { points, hand_only, fingers: Vec::new() })
    }
}
