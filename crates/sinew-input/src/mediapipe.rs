//! MediaPipe Pose world landmarks (33 points) and MediaPipe Hands world landmarks (21 points
//! per hand), read from a JSON-lines file, and their mapping onto the Azure Kinect joints the
//! IK follows.
//!
//! # File format
//!
//! UTF-8 text, one JSON object per line (blank lines are skipped), one line per camera frame,
//! in increasing time:
//!
//! ```json
//! {"time": 0.0333, "frame_id": 1, "pose_world_landmarks": [[x, y, z, visibility], ...],
//!  "right_hand_world_landmarks": [[x, y, z], ...], "left_hand_world_landmarks": [[x, y, z], ...]}
//! ```
//! (one line in the file; wrapped here.)
//!
//! - `time` (required): seconds, finite, increasing from line to line.
//! - `frame_id` (optional): integer frame number.
//! - `pose_world_landmarks` (required): exactly 33 entries in MediaPipe's `PoseLandmark` order
//!   (0 nose ... 32 right_foot_index), each `[x, y, z, visibility]` in metres in MediaPipe's
//!   world frame (origin midway between the hips; image-style axes +x right, +y down, +z away
//!   from the camera). `[]` means no person was detected: every joint is `None`. An entry
//!   `[x, y, z]` without visibility is kept with `confidence: None`; an entry with `null` or a
//!   non-finite number in x, y or z, or a visibility below [`MIN_VISIBILITY`], is `None` in the
//!   frame (left out, never zeroed) and counted in [`MediaPipeFrame::low_visibility`].
//! - `right_hand_world_landmarks`, `left_hand_world_landmarks` (optional, may be `null`): the
//!   21 MediaPipe Hands points in `HandLandmark` order (0 WRIST ... 20 PINKY_TIP), `[x, y, z]`
//!   in metres about the hand's approximate geometric centre. "Right" and "left" are the
//!   person's sides (MediaPipe's handedness label, which assumes a mirrored selfie image unless
//!   configured otherwise: un-mirror before writing).
//!
//! # Mapping onto the Kinect joints
//!
//! [`MediaPipeFrame::kinect_joints`] returns the points in k4abt order so that the IK written
//! for the Azure Kinect consumes MediaPipe unchanged. Direct correspondences are in
//! [`POSE_TO_KINECT`]. Estimated joints (confidence: the smaller of their sources'):
//! - PELVIS: midway between the hips (23, 24), i.e. MediaPipe's origin;
//! - NECK: midway between the shoulders (11, 12);
//! - SPINE_CHEST: 75 % of the way from PELVIS to NECK; SPINE_NAVEL: 35 % of the way
//!   (proportions of the thorax points the IK uses for MoBL-ARMS, a generic adult);
//! - HEAD: midway between the ears (7, 8);
//! - HAND_LEFT/RIGHT: midway between the pose's pinky and index points (17/19, 18/20), unless
//!   that side's hand landmarks are present: then the hand's points are moved (translated, not
//!   rotated) so that the hand's WRIST lies on the pose's wrist, and HAND is midway between
//!   WRIST and MIDDLE_FINGER_MCP, HANDTIP is MIDDLE_FINGER_TIP and THUMB is THUMB_TIP, with
//!   the pose wrist's confidence;
//! - CLAVICLE_LEFT/RIGHT and (without hand landmarks) HANDTIP: no MediaPipe counterpart, `None`.
//!
//! The origin differs from the Kinect's (the hips, not the camera) and the axes point the same
//! ways; the IK fits the thorax's pose to the trunk joints, so neither matters to it.

use crate::json::{finite, numbers, optional_int, optional_list, parse_lines, read_text, FieldError, LinesError};
use crate::{Landmark, SkeletonFrame};
use nalgebra::Vector3;
use serde_json::Value;
use std::path::Path;

/// Landmarks seen with a visibility below this are left out.
pub const MIN_VISIBILITY: f64 = 0.5;

/// The 33 MediaPipe Pose landmarks in index order.
pub const POSE_LANDMARKS: [&str; 33] = [
    "nose",
    "left_eye_inner",
    "left_eye",
    "left_eye_outer",
    "right_eye_inner",
    "right_eye",
    "right_eye_outer",
    "left_ear",
    "right_ear",
    "mouth_left",
    "mouth_right",
    "left_shoulder",
    "right_shoulder",
    "left_elbow",
    "right_elbow",
    "left_wrist",
    "right_wrist",
    "left_pinky",
    "right_pinky",
    "left_index",
    "right_index",
    "left_thumb",
    "right_thumb",
    "left_hip",
    "right_hip",
    "left_knee",
    "right_knee",
    "left_ankle",
    "right_ankle",
    "left_heel",
    "right_heel",
    "left_foot_index",
    "right_foot_index",
];

/// The 21 MediaPipe Hands landmarks in index order.
pub const HAND_LANDMARKS: [&str; 21] = [
    "WRIST",
    "THUMB_CMC",
    "THUMB_MCP",
    "THUMB_IP",
    "THUMB_TIP",
    "INDEX_FINGER_MCP",
    "INDEX_FINGER_PIP",
    "INDEX_FINGER_DIP",
    "INDEX_FINGER_TIP",
    "MIDDLE_FINGER_MCP",
    "MIDDLE_FINGER_PIP",
    "MIDDLE_FINGER_DIP",
    "MIDDLE_FINGER_TIP",
    "RING_FINGER_MCP",
    "RING_FINGER_PIP",
    "RING_FINGER_DIP",
    "RING_FINGER_TIP",
    "PINKY_MCP",
    "PINKY_PIP",
    "PINKY_DIP",
    "PINKY_TIP",
];

/// MediaPipe Pose landmarks that are the same point as a k4abt joint: `(pose index, k4abt
/// index)`. Shoulders, elbows, wrists, thumbs, hips, knees, ankles, feet (foot_index), nose,
/// eyes (the eye centres 2, 5) and ears.
pub const POSE_TO_KINECT: [(usize, usize); 21] = [
    (11, 5),  // left_shoulder -> SHOULDER_LEFT
    (12, 12), // right_shoulder -> SHOULDER_RIGHT
    (13, 6),  // left_elbow -> ELBOW_LEFT
    (14, 13), // right_elbow -> ELBOW_RIGHT
    (15, 7),  // left_wrist -> WRIST_LEFT
    (16, 14), // right_wrist -> WRIST_RIGHT
    (21, 10), // left_thumb -> THUMB_LEFT
    (22, 17), // right_thumb -> THUMB_RIGHT
    (23, 18), // left_hip -> HIP_LEFT
    (24, 22), // right_hip -> HIP_RIGHT
    (25, 19), // left_knee -> KNEE_LEFT
    (26, 23), // right_knee -> KNEE_RIGHT
    (27, 20), // left_ankle -> ANKLE_LEFT
    (28, 24), // right_ankle -> ANKLE_RIGHT
    (31, 21), // left_foot_index -> FOOT_LEFT
    (32, 25), // right_foot_index -> FOOT_RIGHT
    (0, 27),  // nose -> NOSE
    (2, 28),  // left_eye -> EYE_LEFT
    (7, 29),  // left_ear -> EAR_LEFT
    (5, 30),  // right_eye -> EYE_RIGHT
    (8, 31),  // right_ear -> EAR_RIGHT
];

/// One camera frame of MediaPipe output.
#[derive(Clone, Debug, PartialEq)]
pub struct MediaPipeFrame {
    /// Time (s).
    pub time: f64,
    /// The frame number, when the writer gave one.
    pub frame_id: Option<i64>,
    /// The 33 pose world landmarks (m, hip-centred); `None` where unseen or below
    /// [`MIN_VISIBILITY`].
    pub pose: [Option<Landmark>; 33],
    /// The right hand's 21 world landmarks (m, about the hand's centre), when given.
    pub right_hand: Option<[Option<Landmark>; 21]>,
    /// The left hand's 21 world landmarks, when given.
    pub left_hand: Option<[Option<Landmark>; 21]>,
    /// Landmarks of this frame left out (unseen, not finite, or below [`MIN_VISIBILITY`]).
    pub low_visibility: usize,
}

/// A MediaPipe JSON-lines file.
#[derive(Clone, Debug, PartialEq)]
pub struct MediaPipeRecording {
    /// The frames, in time order.
    pub frames: Vec<MediaPipeFrame>,
}

impl MediaPipeRecording {
    /// Reads a JSON-lines file (format in the module docs).
    pub fn read(path: impl AsRef<Path>) -> Result<MediaPipeRecording, LinesError> {
        let path = path.as_ref();
        MediaPipeRecording::parse(&read_text(path)?, &path.display().to_string())
    }

    /// Parses a JSON-lines text; `file` names it in errors.
    pub fn parse(text: &str, file: &str) -> Result<MediaPipeRecording, LinesError> {
        let mut last = f64::NEG_INFINITY;
        let frames = parse_lines(text, file, |value, _| {
            let frame = MediaPipeFrame::from_json(value)?;
            if frame.time <= last {
                return Err(FieldError::new("time", format!("{} s does not increase (previous {last} s)", frame.time)));
            }
            last = frame.time;
            Ok(frame)
        })?;
        Ok(MediaPipeRecording { frames })
    }
}

impl MediaPipeFrame {
    /// One frame from its JSON object (the format of one line; other fields are ignored).
    pub fn from_json(value: &Value) -> Result<MediaPipeFrame, FieldError> {
        let time = finite(value, "time")?;
        let frame_id = optional_int(value, "frame_id")?;
        let mut low_visibility = 0;
        let list = optional_list(value, "pose_world_landmarks")?.ok_or_else(|| FieldError::new("pose_world_landmarks", "missing"))?;
        let mut pose = [None; 33];
        if !list.is_empty() {
            if list.len() != 33 {
                return Err(FieldError::new("pose_world_landmarks", format!("{} landmarks, expected 33 (or [] for no person)", list.len())));
            }
            for (i, entry) in list.iter().enumerate() {
                pose[i] = pose_landmark(entry, &format!("pose_world_landmarks[{i}]"))?;
                low_visibility += usize::from(pose[i].is_none());
            }
        }
        let mut hand = |name: &str| -> Result<Option<[Option<Landmark>; 21]>, FieldError> {
            let Some(list) = optional_list(value, name)? else { return Ok(None) };
            if list.len() != 21 {
                return Err(FieldError::new(name, format!("{} landmarks, expected 21", list.len())));
            }
            let mut points = [None; 21];
            for (i, entry) in list.iter().enumerate() {
                points[i] = numbers(entry, 3, &format!("{name}[{i}]"))?.map(|v| Landmark { position: Vector3::new(v[0], v[1], v[2]), confidence: None });
                low_visibility += usize::from(points[i].is_none());
            }
            Ok(Some(points))
        };
        let right_hand = hand("right_hand_world_landmarks")?;
        let left_hand = hand("left_hand_world_landmarks")?;
        Ok(MediaPipeFrame { time, frame_id, pose, right_hand, left_hand, low_visibility })
    }

    /// The points in k4abt joint order (the mapping in the module docs).
    pub fn kinect_joints(&self) -> [Option<Landmark>; 32] {
        let mut joints = [None; 32];
        for (pose, kinect) in POSE_TO_KINECT {
            joints[kinect] = self.pose[pose];
        }
        let p = &self.pose;
        let pelvis = Landmark::midpoint(p[23], p[24]);
        let neck = Landmark::midpoint(p[11], p[12]);
        joints[0] = pelvis;
        joints[1] = Landmark::between(pelvis, neck, 0.35);
        joints[2] = Landmark::between(pelvis, neck, 0.75);
        joints[3] = neck;
        joints[26] = Landmark::midpoint(p[7], p[8]);
        // (pose wrist, pose pinky, pose index, hand landmarks, k4abt HAND, HANDTIP, THUMB)
        let sides = [(15, 17, 19, &self.left_hand, 8, 9, 10), (16, 18, 20, &self.right_hand, 15, 16, 17)];
        for (wrist, pinky, index, hand, k_hand, k_tip, k_thumb) in sides {
            joints[k_hand] = Landmark::midpoint(p[pinky], p[index]);
            let (Some(hand), Some(pose_wrist)) = (hand, p[wrist]) else { continue };
            let Some(hand_wrist) = hand[0] else { continue };
            let offset = pose_wrist.position - hand_wrist.position;
            let placed = |i: usize| hand[i].map(|h| Landmark { position: h.position + offset, confidence: pose_wrist.confidence });
            joints[k_hand] = Landmark::midpoint(placed(0), placed(9));
            joints[k_tip] = placed(12);
            joints[k_thumb] = placed(4);
        }
        joints
    }

    /// The frame as the IK's input: [`MediaPipeFrame::kinect_joints`]' positions, no
    /// orientations, `frame_id` (or `fallback_id` when the file gave none).
    pub fn to_skeleton_frame(&self, fallback_id: i64) -> SkeletonFrame {
        let joints = self.kinect_joints().map(|j| j.map(|l| l.position));
        SkeletonFrame { time: self.time, frame_id: self.frame_id.unwrap_or(fallback_id), joints, orientations: [None; 32] }
    }
}

/// `[x, y, z, visibility]` (visibility optional) as a landmark; `None` when unseen or below
/// [`MIN_VISIBILITY`].
fn pose_landmark(entry: &Value, place: &str) -> Result<Option<Landmark>, FieldError> {
    let Some(v) = numbers(entry, 3, place)? else { return Ok(None) };
    let position = Vector3::new(v[0], v[1], v[2]);
    match entry.as_array().and_then(|a| a.get(3)) {
        None => Ok(Some(Landmark { position, confidence: None })),
        Some(vis) => match vis.as_f64().filter(|x| x.is_finite()) {
            Some(vis) if vis >= MIN_VISIBILITY => Ok(Some(Landmark { position, confidence: Some(vis) })),
            Some(_) => Ok(None),
            None if vis.is_null() => Ok(None),
            None => Err(FieldError::new(format!("{place}[3]"), "visibility is not a number")),
        },
    }
}
