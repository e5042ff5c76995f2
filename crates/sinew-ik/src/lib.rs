//! Inverse kinematics from tracked skeleton joints to a sinew model.
//!
//! Two steps per frame, after the article: the thorax pose in the camera frame from the joints
//! fixed to the trunk (a least-squares rigid fit), then the model's free coordinates from the
//! arm's joints, expressed in the thorax frame, by damped least squares (Levenberg-Marquardt)
//! on the point Jacobians, kept inside the coordinates' ranges, warm-started from the previous
//! frame. Joints that are missing in a frame are left out of its fit, never pulled to zero.
//!
//! Where the tracker gives joint orientations (Azure Kinect does), they join both fits: the
//! spine's frames hold the thorax with the trunk's points, the arm's frames hold the humerus,
//! the forearm and the hand, each through a fixed offset between joint frame and body frame
//! set at a reference pose ([`KinectArmMarkers`]), weighed against positions as their noises
//! are ([`IkSolver::orientation_scale`]). A last fit moves the thorax and the coordinates
//! together.
//!
//! A Leap Motion hand adds points on the hand ([`LeapHandMarkers`]: the wrist and the
//! index..pinky carpometacarpal and knuckle points, nothing beyond the knuckles since the
//! model's fingers do not move), already in the camera frame, weighed against the Kinect's
//! joints by their noises ([`IkSolver::hand_weight`]). A hand alone, between body frames, refits
//! only the forearm's rotation and the wrist, the rest held ([`IkSolver::solve_hand`]);
//! [`ArmTracker`] pairs the two streams in time. On a model whose digits move (MyoSuite's
//! MyoArm, [`LeapHandMarkers::myoarm`]) all 25 points are fitted and the hand alone also
//! refits the thumb's and the fingers' coordinates; without a body tracker the body's pose is
//! given once ([`IkSolver::for_hand`], [`IkSolver::place_body`]).
//!
//! Motion-capture markers (a `.trc` of the model's own marker set) go through [`MarkerIk`]:
//! OpenSim's weighted least squares of marker distances in the model's ground frame, per frame.

#![warn(missing_docs)]

mod fit;
mod hand;
mod hand_myoarm;
mod marker_ik;
pub mod marker_search;
mod markers;
mod markers_myoarm;
mod solve;
mod tracker;
mod weights;

pub use hand::{LeapHandMarkers, LeapMarker, LeapPoint};
pub use marker_ik::{IkMarker, MarkerIk, MarkerIkError, MarkerIkFrame};
pub use marker_search::SearchSettings;
pub use markers::{k4abt_joint_frame, KinectArmMarkers, OrientationMarker, VirtualMarker};
pub use markers_myoarm::ModelPoint;
pub use solve::{IkError, IkSolution, IkSolver};
pub use tracker::{ArmTracker, TrackedBody};
pub use weights::{MarkerWeights, WeightsError};
