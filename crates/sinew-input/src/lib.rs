//! Motion input for sinew: OpenSim's storage files (`.mot`, `.sto`), read as OpenSim and other
//! tools write them and written as OpenSim reads them; OpenSim's marker trajectories (`.trc`);
//! C3D motion-capture files (points and analog channels, every processor format);
//! Azure Kinect body-tracking recordings in the JSON of the Body Tracking SDK's
//! `offline_processor` sample; MediaPipe Pose/Hands and Leap Motion hand frames in JSON lines;
//! and a live UDP stream of all of these plus model coordinates and force-sensor readings.

#![warn(missing_docs)]

pub mod c3d;
pub mod json;
pub mod kinect;
pub mod landmark;
pub mod leap;
pub mod mediapipe;
pub mod storage;
pub mod stream;
pub mod trc;

pub use c3d::{C3dAnalog, C3dError, C3dFile};
pub use json::{FieldError, LinesError};
pub use kinect::{JointConfidence, KinectBody, KinectError, KinectFrame, KinectRecording, SkeletonFrame, KINECT_JOINTS};
pub use landmark::Landmark;
pub use leap::{LeapFrame, LeapHand, LeapOptions, LeapRecording, Side, LEAP_JOINTS};
pub use mediapipe::{MediaPipeFrame, MediaPipeRecording, MIN_VISIBILITY, POSE_TO_KINECT};
pub use storage::{CoordinateMotion, Storage, StorageError};
pub use stream::{
    send_json, send_signed, Allowed, Allowlist, AuthError, BodyFollower, Key, Limits, RejectReason, StreamData, StreamError, StreamFrame, StreamKind,
    UdpSource, MAX_DATAGRAM, MAX_FRAME_GAP,
};
pub use trc::{TrcError, TrcFile};

/// A number for a message: as written for ordinary sizes, in exponent form from 10^6 up and
/// below 10^-4 (1e300 prints as `1e300`, not 301 digits).
pub fn show_number(value: f64) -> String {
    if value.is_finite() && (value.abs() >= 1e6 || (value != 0.0 && value.abs() < 1e-4)) {
        format!("{value:e}")
    } else {
        format!("{value}")
    }
}
