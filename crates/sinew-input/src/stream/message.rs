//! One datagram's JSON object → what it carries, by its `"type"` field. (The camera frames
//! are boxed: they are kilobytes, the other kinds a few words.)

use super::StreamKind;
use crate::json::{finite, kind, optional_int, FieldError};
use crate::{KinectBody, KinectFrame, LeapFrame, LeapOptions, MediaPipeFrame};
use serde_json::Value;
use std::collections::BTreeMap;

/// What a datagram carries.
#[derive(Clone, Debug, PartialEq)]
pub enum StreamData {
    /// One Azure Kinect frame (the body followed, if in view).
    Kinect(Box<KinectFrame>),
    /// One MediaPipe Pose/Hands frame.
    MediaPipe(Box<MediaPipeFrame>),
    /// One Leap Motion frame.
    Leap(LeapFrame),
    /// Model coordinates by name (rad or m, as the model defines them).
    Coordinates {
        /// Sender's time (s).
        time: f64,
        /// Coordinate name → value.
        values: BTreeMap<String, f64>,
    },
    /// Force-sensor readings by name (N).
    Forces {
        /// Sender's time (s).
        time: f64,
        /// Sensor name → reading.
        sensors: BTreeMap<String, f64>,
    },
}

impl StreamData {
    /// Which kind of datagram this came in.
    pub fn kind(&self) -> StreamKind {
        match self {
            StreamData::Kinect(_) => StreamKind::Kinect,
            StreamData::MediaPipe(_) => StreamKind::MediaPipe,
            StreamData::Leap(_) => StreamKind::Leap,
            StreamData::Coordinates { .. } => StreamKind::Coordinates,
            StreamData::Forces { .. } => StreamKind::Forces,
        }
    }

    /// The sender's time (s).
    pub fn time(&self) -> f64 {
        match self {
            StreamData::Kinect(f) => f.time,
            StreamData::MediaPipe(f) => f.time,
            StreamData::Leap(f) => f.time,
            StreamData::Coordinates { time, .. } | StreamData::Forces { time, .. } => *time,
        }
    }

    /// The sender's frame number, when the datagram has one.
    pub fn frame_id(&self) -> Option<i64> {
        match self {
            StreamData::Kinect(f) => f.frame_id,
            StreamData::MediaPipe(f) => f.frame_id,
            StreamData::Leap(f) => f.frame_id,
            StreamData::Coordinates { .. } | StreamData::Forces { .. } => None,
        }
    }
}

/// The datagram's kind from its `"type"` field; `Err` with a message when absent or unknown.
pub(crate) fn kind_of(value: &Value) -> Result<StreamKind, String> {
    match value.get("type") {
        None => Err("no \"type\" field (kinect, mediapipe, leap, coordinates or forces)".into()),
        Some(Value::String(t)) => StreamKind::ALL
            .into_iter()
            .find(|k| k.name() == t.as_str())
            .ok_or_else(|| format!("unknown type \"{t}\" (kinect, mediapipe, leap, coordinates or forces)")),
        Some(other) => Err(format!("\"type\" is {}, not a string", kind(other))),
    }
}

/// Reads the body of a datagram of kind `kind`. A Kinect frame comes with no body chosen
/// (`body: None`) and every body it holds beside it (the source chooses); the other kinds with
/// no bodies.
pub(crate) fn read(kind: StreamKind, value: &Value, leap: &LeapOptions) -> Result<(StreamData, Vec<KinectBody>), FieldError> {
    Ok((
        match kind {
            StreamKind::Kinect => {
                let frame_id = optional_int(value, "frame_id")?.ok_or_else(|| FieldError::new("frame_id", "missing"))?;
                let (time, frame_id, bodies) = KinectFrame::all_bodies(value, frame_id)?;
                return Ok((StreamData::Kinect(Box::new(KinectFrame { time, frame_id, body: None })), bodies));
            }
            StreamKind::MediaPipe => StreamData::MediaPipe(Box::new(MediaPipeFrame::from_json(value)?)),
            StreamKind::Leap => StreamData::Leap(LeapFrame::from_json(value, leap)?),
            StreamKind::Coordinates => StreamData::Coordinates { time: finite(value, "time")?, values: named_numbers(value, "values")? },
            StreamKind::Forces => StreamData::Forces { time: finite(value, "time")?, sensors: named_numbers(value, "sensors")? },
        },
        Vec::new(),
    ))
}

/// `object[name]` as a map of finite numbers.
fn named_numbers(object: &Value, name: &str) -> Result<BTreeMap<String, f64>, FieldError> {
    let map = match object.get(name) {
        Some(Value::Object(map)) => map,
        None | Some(Value::Null) => return Err(FieldError::new(name, "missing")),
        Some(other) => return Err(FieldError::new(name, format!("not an object of numbers: {}", kind(other)))),
    };
    map.iter()
        .map(|(key, v)| {
            let x = v.as_f64().filter(|x| x.is_finite());
            x.map(|x| (key.clone(), x)).ok_or_else(|| FieldError::new(format!("{name}.{key}"), format!("not a finite number: {v}")))
        })
        .collect()
}
