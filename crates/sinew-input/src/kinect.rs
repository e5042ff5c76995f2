//! Azure Kinect body tracking (k4abt, 32 joints) as the SDK's `offline_processor` sample writes
//! it: one JSON object with `joint_names`, and `frames` of `{timestamp_usec, frame_id,
//! num_bodies, bodies: [{body_id, joint_positions: [[x, y, z] × 32] (mm, depth-camera frame),
//! joint_orientations}]}`.
//!
//! Positions come out in metres, still in the depth camera's frame (+x right, +y down, +z
//! forward). Frames without the tracked body are kept as dropped (counted, not filled in); a
//! joint whose position is missing or not finite is `None` in its frame, so the IK can leave it
//! out rather than pull towards zero. Structural problems (not JSON, joint names that are not
//! the 32 of k4abt, a body whose joint list has the wrong length) are errors naming the frame.
//!
//! One element of `frames` is also what the live stream carries ([`crate::stream`]), read by
//! [`KinectFrame::from_json`]. A body may carry `confidence_level`: 32 entries, each the
//! k4abt level as a number (0 NONE, 1 LOW, 2 MEDIUM, 3 HIGH) or its name (`"NONE"`, ...,
//! case-insensitive, `K4ABT_JOINT_CONFIDENCE_` prefix allowed); a joint at NONE is `None`
//! (left out like a missing joint). The offline_processor files carry no such field.

use crate::json::{finite, optional_int, optional_list, FieldError};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};
use serde_json::Value;
use std::path::Path;
use thiserror::Error;

/// The 32 k4abt joints in index order (`K4ABT_JOINT_` prefix dropped).
pub const KINECT_JOINTS: [&str; 32] = [
    "PELVIS",
    "SPINE_NAVEL",
    "SPINE_CHEST",
    "NECK",
    "CLAVICLE_LEFT",
    "SHOULDER_LEFT",
    "ELBOW_LEFT",
    "WRIST_LEFT",
    "HAND_LEFT",
    "HANDTIP_LEFT",
    "THUMB_LEFT",
    "CLAVICLE_RIGHT",
    "SHOULDER_RIGHT",
    "ELBOW_RIGHT",
    "WRIST_RIGHT",
    "HAND_RIGHT",
    "HANDTIP_RIGHT",
    "THUMB_RIGHT",
    "HIP_LEFT",
    "KNEE_LEFT",
    "ANKLE_LEFT",
    "FOOT_LEFT",
    "HIP_RIGHT",
    "KNEE_RIGHT",
    "ANKLE_RIGHT",
    "FOOT_RIGHT",
    "HEAD",
    "NOSE",
    "EYE_LEFT",
    "EAR_LEFT",
    "EYE_RIGHT",
    "EAR_RIGHT",
];

/// Why a Kinect recording could not be read.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum KinectError {
    /// The file could not be read.
    #[error("{file}: {message}")]
    Io {
        /// The file.
        file: String,
        /// The system's message.
        message: String,
    },
    /// The JSON is malformed.
    #[error("{file}:{line}:{column}: malformed JSON: {message}")]
    Json {
        /// The file.
        file: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// The JSON is not an offline_processor recording, or part of it is malformed.
    #[error("{file}: {place}: {message}")]
    Format {
        /// The file.
        file: String,
        /// Where: `joint_names`, `frames[12].bodies[0].joint_positions`, ...
        place: String,
        /// What is wrong.
        message: String,
    },
}

/// One frame of the tracked body.
#[derive(Clone, Debug, PartialEq)]
pub struct SkeletonFrame {
    /// Device time (s).
    pub time: f64,
    /// The SDK's frame number.
    pub frame_id: i64,
    /// Joint positions in the depth-camera frame (m), in k4abt order; `None` where missing or
    /// not finite.
    pub joints: [Option<Vector3<f64>>; 32],
    /// Joint orientations in the depth-camera frame (each joint's own axes, mirrored between
    /// left and right as the SDK defines them); `None` where missing, not finite or not a
    /// (near-)unit quaternion. Empty (all `None`) for sources that give none.
    pub orientations: [Option<UnitQuaternion<f64>>; 32],
}

/// A recording of one body.
#[derive(Clone, Debug, PartialEq)]
pub struct KinectRecording {
    /// The body followed.
    pub body_id: i64,
    /// Its frames, in time order.
    pub frames: Vec<SkeletonFrame>,
    /// Frames in which that body was not tracked.
    pub dropped_frames: usize,
    /// Joints that were missing or not finite, over all kept frames.
    pub invalid_joints: usize,
    /// Frames of the body left out as unusable ([`KinectBody::unusable`]).
    pub rejected_frames: usize,
    /// Why frames were left out, one line each (the first [`MAX_WARNINGS`], then a count).
    pub warnings: Vec<String>,
}

/// Farthest a joint may be from the camera (mm, per axis): 10 m, beyond the Azure Kinect's depth
/// range (at most 5.46 m). A joint farther (1e300) is a broken file.
pub const MAX_JOINT_DISTANCE_MM: f64 = 10_000.0;

/// Largest gap between two kept frames (s): an hour (the longest scenario) without the body
/// is not one session; a gap of 1e9 s made `sinew track` simulate 30 years.
pub const MAX_GAP: f64 = 3600.0;

/// Warnings listed one by one before they are only counted.
pub const MAX_WARNINGS: usize = 10;

/// The canonical name of a k4abt joint name (case-insensitive; `SPINE_NAVAL` accepted).
fn canonical(name: &str) -> String {
    let upper = name.trim().to_ascii_uppercase();
    let upper = upper.strip_prefix("K4ABT_JOINT_").unwrap_or(&upper).to_string();
    if upper == "SPINE_NAVAL" {
        "SPINE_NAVEL".into()
    } else {
        upper
    }
}

impl KinectRecording {
    /// Reads a recording file, following `body_id` (or the first body seen).
    pub fn read(path: impl AsRef<Path>, body_id: Option<i64>) -> Result<KinectRecording, KinectError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| KinectError::Io { file: file.clone(), message: e.to_string() })?;
        KinectRecording::parse(&text, &file, body_id)
    }

    /// Parses a recording's text; `file` names it in errors.
    pub fn parse(text: &str, file: &str, body_id: Option<i64>) -> Result<KinectRecording, KinectError> {
        let root: Value =
            serde_json::from_str(text).map_err(|e| KinectError::Json { file: file.to_string(), line: e.line(), column: e.column(), message: e.to_string() })?;
        let format = |place: String, message: String| KinectError::Format { file: file.to_string(), place, message };
        let names = root
            .get("joint_names")
            .and_then(Value::as_array)
            .ok_or_else(|| format("joint_names".into(), "missing: not an offline_processor recording".into()))?;
        let names: Vec<String> = names.iter().map(|n| n.as_str().map(canonical).unwrap_or_default()).collect();
        if names.len() != 32 || names.iter().zip(KINECT_JOINTS).any(|(a, b)| a != b) {
            return Err(format("joint_names".into(), format!("expected the 32 k4abt joints in order (PELVIS, SPINE_NAVEL, ...), found {} names", names.len())));
        }
        let frames = root.get("frames").and_then(Value::as_array).ok_or_else(|| format("frames".into(), "missing or not a list".into()))?;
        let mut followed = body_id;
        let mut recording = KinectRecording {
            body_id: body_id.unwrap_or(-1),
            frames: Vec::new(),
            dropped_frames: 0,
            invalid_joints: 0,
            rejected_frames: 0,
            warnings: Vec::new(),
        };
        for (k, value) in frames.iter().enumerate() {
            let frame = KinectFrame::from_json(value, followed, k as i64).map_err(|e| format(format!("frames[{k}].{}", e.place), e.message))?;
            let Some(body) = frame.body else {
                recording.dropped_frames += 1;
                continue;
            };
            if followed.is_none() {
                followed = Some(body.body_id);
                recording.body_id = body.body_id;
            }
            if let Some(reason) = &body.unusable {
                recording.rejected_frames += 1;
                if recording.warnings.len() < MAX_WARNINGS {
                    recording.warnings.push(format!("{file}: frames[{k}] (body {}): {reason}: frame left out", body.body_id));
                }
                continue;
            }
            if let Some(last) = recording.frames.last().map(|f| f.time) {
                if frame.time <= last {
                    return Err(format(format!("frames[{k}].timestamp_usec"), format!("time {} s does not increase (previous {last} s)", frame.time)));
                }
                if frame.time - last > MAX_GAP {
                    return Err(format(
                        format!("frames[{k}].timestamp_usec"),
                        format!("{} s after the previous frame of the body, more than {MAX_GAP} s: not one session", frame.time - last),
                    ));
                }
            }
            recording.invalid_joints += body.invalid_joints;
            recording.frames.push(body.skeleton);
        }
        if recording.rejected_frames > MAX_WARNINGS {
            recording.warnings.push(format!("{file}: {} frames left out in all as unusable ({} listed)", recording.rejected_frames, MAX_WARNINGS));
        }
        if recording.frames.is_empty() {
            return Err(format("frames".into(), format!("no frame tracks body {}", body_id.map_or("(any)".into(), |b| b.to_string()))));
        }
        Ok(recording)
    }
}

/// A k4abt joint confidence level.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum JointConfidence {
    /// The joint is out of range (too far from the camera): no position.
    None,
    /// Predicted, not observed (occluded).
    Low,
    /// Observed: the highest level the SDK currently gives.
    Medium,
    /// Reserved by the SDK for future use.
    High,
}

impl JointConfidence {
    /// The level from its number (0-3) or name, case-insensitive, with or without the
    /// `K4ABT_JOINT_CONFIDENCE_` prefix.
    pub fn from_json(value: &Value) -> Option<JointConfidence> {
        let levels = [JointConfidence::None, JointConfidence::Low, JointConfidence::Medium, JointConfidence::High];
        if let Some(n) = value.as_u64() {
            return levels.get(usize::try_from(n).ok()?).copied();
        }
        let name = value.as_str()?.trim().to_ascii_uppercase();
        let name = name.strip_prefix("K4ABT_JOINT_CONFIDENCE_").unwrap_or(&name);
        ["NONE", "LOW", "MEDIUM", "HIGH"].iter().position(|l| *l == name).map(|i| levels[i])
    }
}

/// One tracked body of a frame.
#[derive(Clone, Debug, PartialEq)]
pub struct KinectBody {
    /// The SDK's body id (0 when the object gives none).
    pub body_id: i64,
    /// Its joints (m, depth-camera frame).
    pub skeleton: SkeletonFrame,
    /// Each joint's confidence level, where the object gives one.
    pub confidence: [Option<JointConfidence>; 32],
    /// Joints left out: missing, not finite, or at confidence NONE.
    pub invalid_joints: usize,
    /// Why the whole body cannot be used, if so: a joint position given as text (or other
    /// non-numbers), a joint beyond [`MAX_JOINT_DISTANCE_MM`], or every joint at the camera's
    /// origin (what a tracker writes for no body). A recording leaves such frames out.
    pub unusable: Option<String>,
}

/// One frame: an element of the offline_processor's `frames`, or a stream datagram's body.
#[derive(Clone, Debug, PartialEq)]
pub struct KinectFrame {
    /// Device time (s), from `timestamp_usec`.
    pub time: f64,
    /// The SDK's frame number, when given.
    pub frame_id: Option<i64>,
    /// The body followed, when the frame has it.
    pub body: Option<KinectBody>,
}

impl KinectFrame {
    /// Reads one frame object, keeping the body `follow` (or the first one when `None`); the
    /// skeleton's `frame_id` is `default_id` when the object gives none. Errors name the field
    /// (`timestamp_usec`, `bodies[0].joint_positions`, ...).
    pub fn from_json(value: &Value, follow: Option<i64>, default_id: i64) -> Result<KinectFrame, FieldError> {
        let time = finite(value, "timestamp_usec")? * 1e-6;
        let frame_id = optional_int(value, "frame_id")?;
        let bodies = optional_list(value, "bodies")?.unwrap_or(&[]);
        let id_of = |b: &Value| b.get("body_id").and_then(Value::as_i64).unwrap_or(0);
        let chosen = bodies.iter().enumerate().find(|(_, b)| follow.is_none_or(|f| id_of(b) == f));
        let body = match chosen {
            None => None,
            Some((b, body)) => {
                let place = format!("bodies[{b}]");
                let skeleton_id = frame_id.unwrap_or(default_id);
                Some(read_body(body, id_of(body), time, skeleton_id).map_err(|e| FieldError::new(format!("{place}.{}", e.place), e.message))?)
            }
        };
        Ok(KinectFrame { time, frame_id, body })
    }

    /// Reads one frame object with every body in it (the live stream chooses among them):
    /// `(time, frame_id, bodies)`.
    pub(crate) fn all_bodies(value: &Value, default_id: i64) -> Result<(f64, Option<i64>, Vec<KinectBody>), FieldError> {
        let time = finite(value, "timestamp_usec")? * 1e-6;
        let frame_id = optional_int(value, "frame_id")?;
        let bodies = optional_list(value, "bodies")?.unwrap_or(&[]);
        let skeleton_id = frame_id.unwrap_or(default_id);
        let bodies = bodies
            .iter()
            .enumerate()
            .map(|(b, body)| {
                let id = body.get("body_id").and_then(Value::as_i64).unwrap_or(0);
                read_body(body, id, time, skeleton_id).map_err(|e| FieldError::new(format!("bodies[{b}].{}", e.place), e.message))
            })
            .collect::<Result<_, _>>()?;
        Ok((time, frame_id, bodies))
    }
}

/// One body object: positions (mm → m), orientations and confidence levels.
fn read_body(body: &Value, body_id: i64, time: f64, frame_id: i64) -> Result<KinectBody, FieldError> {
    let positions = optional_list(body, "joint_positions")?.ok_or_else(|| FieldError::new("joint_positions", "missing or not a list"))?;
    if positions.len() != 32 {
        return Err(FieldError::new("joint_positions", format!("{} joints, expected 32", positions.len())));
    }
    let mut confidence = [None; 32];
    if let Some(levels) = optional_list(body, "confidence_level")? {
        if levels.len() != 32 {
            return Err(FieldError::new("confidence_level", format!("{} levels, expected 32", levels.len())));
        }
        for (j, level) in levels.iter().enumerate() {
            let parsed = JointConfidence::from_json(level);
            confidence[j] = Some(
                parsed.ok_or_else(|| FieldError::new(format!("confidence_level[{j}]"), format!("not a k4abt confidence level (0-3, NONE..HIGH): {level}")))?,
            );
        }
    }
    let mut joints = [None; 32];
    let mut invalid_joints = 0;
    let mut unusable = None;
    let mut at_origin = 0;
    for (j, p) in positions.iter().enumerate() {
        if unusable.is_none() {
            let values = p.as_array().map_or(&[][..], Vec::as_slice);
            if values.iter().any(|v| !(v.is_number() || v.is_null())) {
                let shown: String = p.to_string().chars().take(80).collect();
                unusable = Some(format!("joint_positions[{j}] ({}) is {shown}, not numbers", KINECT_JOINTS[j]));
            } else if let Some(far) = values.iter().filter_map(Value::as_f64).find(|v| v.abs() > MAX_JOINT_DISTANCE_MM) {
                unusable = Some(format!(
                    "joint_positions[{j}] ({}) has {} mm, beyond {MAX_JOINT_DISTANCE_MM} mm from the camera",
                    KINECT_JOINTS[j],
                    crate::show_number(far)
                ));
            }
            if values.len() == 3 && values.iter().all(|v| v.as_f64() == Some(0.0)) {
                at_origin += 1;
            }
        }
        // As in the offline files, a joint that is not three finite numbers is missing.
        let xyz: Option<Vec<f64>> = p.as_array().map(|a| a.iter().filter_map(Value::as_f64).collect());
        let xyz = xyz.filter(|v| v.len() == 3 && v.iter().all(|x| x.is_finite()));
        match xyz {
            Some(v) if confidence[j] != Some(JointConfidence::None) => joints[j] = Some(Vector3::new(v[0], v[1], v[2]) * 1e-3),
            _ => invalid_joints += 1,
        }
    }
    let mut orientations = [None; 32];
    if let Some(list) = body.get("joint_orientations").and_then(Value::as_array) {
        for (j, o) in list.iter().take(32).enumerate() {
            let wxyz: Option<Vec<f64>> = o.as_array().map(|a| a.iter().filter_map(Value::as_f64).collect());
            if let Some(v) = wxyz.filter(|v| v.len() == 4 && v.iter().all(|x| x.is_finite())) {
                let q = Quaternion::new(v[0], v[1], v[2], v[3]);
                if (q.norm() - 1.0).abs() < 1e-3 {
                    orientations[j] = Some(UnitQuaternion::from_quaternion(q));
                }
            }
        }
    }
    if unusable.is_none() && at_origin == 32 {
        unusable = Some("all 32 joints at the camera's origin (0, 0, 0): no tracked body".into());
    }
    Ok(KinectBody { body_id, skeleton: SkeletonFrame { time, frame_id, joints, orientations }, confidence, invalid_joints, unusable })
}
