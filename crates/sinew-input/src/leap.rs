//! Leap Motion (Ultraleap) hand frames as 25 joint positions per hand, read from a JSON-lines
//! file, millimetres in the Leap frame turned into metres, optionally moved into another frame.
//!
//! # The 25 points
//!
//! Each of the 5 digits (0 thumb, 1 index, 2 middle, 3 ring, 4 pinky: Leap's finger types) has
//! 4 bones ordered base → tip (0 metacarpal, 1 proximal, 2 intermediate, 3 distal); its 5
//! points are the `prev_joint` of each bone then the distal bone's `next_joint` (the tip).
//! Point `5·digit + k` is therefore:
//! - k = 0: metacarpal.prev_joint (the carpometacarpal joint; for the thumb Leap's metacarpal
//!   has zero length, so points 0 and 1 coincide);
//! - k = 1: proximal.prev_joint (= metacarpal.next_joint, the knuckle);
//! - k = 2: intermediate.prev_joint; k = 3: distal.prev_joint; k = 4: distal.next_joint (tip).
//!
//! Names in [`LEAP_JOINTS`]. The palm position and the wrist (`arm.next_joint`) are carried
//! beside the 25 points, not among them.
//!
//! The IK (`sinew_ik::LeapHandMarkers`) fits the right hand's wrist and the index..pinky
//! metacarpal bases and knuckles (points 5, 6, 10, 11, 15, 16, 20, 21) on MoBL-ARMS's rigid
//! hand (the finger points beyond the knuckles, the thumb and the palm read but not fitted),
//! and every point but 0 (the same as 1) on MyoSuite's MyoArm, whose thumb and fingers move.
//!
//! # File format
//!
//! UTF-8, one JSON object per line (blank lines skipped), in increasing time:
//!
//! ```json
//! {"timestamp_usec": 1000000, "frame_id": 9, "hands": [{"id": 12, "side": "right",
//!  "confidence": 0.97, "palm": [x, y, z], "wrist": [x, y, z], "joints": [[x, y, z], ...]}]}
//! ```
//! (one line in the file; wrapped here.)
//!
//! - `timestamp_usec` (required): the device's time in microseconds, as Leap reports it.
//! - `frame_id` (optional): Leap's frame id.
//! - `hands` (optional; absent or `[]`: no hand in view): per hand `side` (required, `"left"`
//!   or `"right"`, case-insensitive), `id` (optional, 0 when absent), `confidence` (optional,
//!   [0, 1], given to every point of the hand), `palm` and `wrist` (optional), `joints`
//!   (required, exactly 25 points in the order above).
//! - Points are `[x, y, z]` in millimetres in the Leap frame: right-handed, origin at the top
//!   centre of the device, +y up, +z toward the user, +x along the device's long side. A point
//!   that is `null`, or has a `null` or non-finite number, is `None` (left out, never zeroed).
//!
//! Positions come out in metres, then moved by [`LeapOptions::transform`]:
//! `p_out = R·(p_mm / 1000) + t`. The default is the identity (the Leap frame itself); to use
//! Leap hands with the Kinect IK, give the device's pose in the depth-camera frame.

use crate::json::{finite, kind, optional_int, optional_list, parse_lines, point, read_text, FieldError, LinesError};
use crate::Landmark;
use nalgebra::{Isometry3, Point3};
use serde_json::Value;
use std::path::Path;

/// The 25 points of a Leap hand, in index order (see the module docs).
pub const LEAP_JOINTS: [&str; 25] = [
    "THUMB_METACARPAL",
    "THUMB_PROXIMAL",
    "THUMB_INTERMEDIATE",
    "THUMB_DISTAL",
    "THUMB_TIP",
    "INDEX_METACARPAL",
    "INDEX_PROXIMAL",
    "INDEX_INTERMEDIATE",
    "INDEX_DISTAL",
    "INDEX_TIP",
    "MIDDLE_METACARPAL",
    "MIDDLE_PROXIMAL",
    "MIDDLE_INTERMEDIATE",
    "MIDDLE_DISTAL",
    "MIDDLE_TIP",
    "RING_METACARPAL",
    "RING_PROXIMAL",
    "RING_INTERMEDIATE",
    "RING_DISTAL",
    "RING_TIP",
    "PINKY_METACARPAL",
    "PINKY_PROXIMAL",
    "PINKY_INTERMEDIATE",
    "PINKY_DISTAL",
    "PINKY_TIP",
];

/// How Leap positions are turned into sinew's.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LeapOptions {
    /// The Leap frame's pose in the output frame: `p_out = R·p_leap + t` (m), applied after the
    /// millimetre → metre conversion. Identity by default.
    pub transform: Isometry3<f64>,
}

impl Default for LeapOptions {
    fn default() -> LeapOptions {
        LeapOptions { transform: Isometry3::identity() }
    }
}

/// Which hand.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Side {
    /// The person's left hand.
    Left,
    /// The person's right hand.
    Right,
}

/// One tracked hand.
#[derive(Clone, Debug, PartialEq)]
pub struct LeapHand {
    /// Leap's hand id.
    pub id: i64,
    /// Which hand.
    pub side: Side,
    /// The palm position (m, output frame).
    pub palm: Option<Landmark>,
    /// The wrist (`arm.next_joint`; m, output frame).
    pub wrist: Option<Landmark>,
    /// The 25 points in [`LEAP_JOINTS`] order (m, output frame); `None` where not given.
    pub joints: [Option<Landmark>; 25],
}

/// One Leap frame.
#[derive(Clone, Debug, PartialEq)]
pub struct LeapFrame {
    /// Device time (s).
    pub time: f64,
    /// Leap's frame id, when given.
    pub frame_id: Option<i64>,
    /// The hands in view.
    pub hands: Vec<LeapHand>,
}

/// A Leap JSON-lines file.
#[derive(Clone, Debug, PartialEq)]
pub struct LeapRecording {
    /// The frames, in time order.
    pub frames: Vec<LeapFrame>,
}

impl LeapRecording {
    /// Reads a JSON-lines file (format in the module docs).
    pub fn read(path: impl AsRef<Path>, options: &LeapOptions) -> Result<LeapRecording, LinesError> {
        let path = path.as_ref();
        LeapRecording::parse(&read_text(path)?, &path.display().to_string(), options)
    }

    /// Parses a JSON-lines text; `file` names it in errors.
    pub fn parse(text: &str, file: &str, options: &LeapOptions) -> Result<LeapRecording, LinesError> {
        let mut last = f64::NEG_INFINITY;
        let frames = parse_lines(text, file, |value, _| {
            let frame = LeapFrame::from_json(value, options)?;
            if frame.time <= last {
                return Err(FieldError::new("timestamp_usec", format!("{} s does not increase (previous {last} s)", frame.time)));
            }
            last = frame.time;
            Ok(frame)
        })?;
        Ok(LeapRecording { frames })
    }
}

impl LeapFrame {
    /// One frame from its JSON object (the format of one line; other fields are ignored).
    pub fn from_json(value: &Value, options: &LeapOptions) -> Result<LeapFrame, FieldError> {
        let time = finite(value, "timestamp_usec")? * 1e-6;
        let frame_id = optional_int(value, "frame_id")?;
        let list = optional_list(value, "hands")?.unwrap_or(&[]);
        let hands = list
            .iter()
            .enumerate()
            .map(|(h, hand)| read_hand(hand, options).map_err(|e| FieldError::new(format!("hands[{h}].{}", e.place), e.message)))
            .collect::<Result<_, _>>()?;
        Ok(LeapFrame { time, frame_id, hands })
    }
}

impl LeapHand {
    /// The hand's points in k4abt order, for the Kinect IK: WRIST = wrist, HAND = palm, HANDTIP
    /// = middle tip, THUMB = thumb tip, on the hand's side; every other joint `None`.
    pub fn kinect_joints(&self) -> [Option<Landmark>; 32] {
        let mut joints = [None; 32];
        let (wrist, hand, tip, thumb) = match self.side {
            Side::Left => (7, 8, 9, 10),
            Side::Right => (14, 15, 16, 17),
        };
        joints[wrist] = self.wrist;
        joints[hand] = self.palm;
        joints[tip] = self.joints[14];
        joints[thumb] = self.joints[4];
        joints
    }
}

/// One hand object, points in metres in the output frame.
fn read_hand(hand: &Value, options: &LeapOptions) -> Result<LeapHand, FieldError> {
    let side = match hand.get("side").and_then(Value::as_str).map(str::to_ascii_lowercase).as_deref() {
        Some("left") => Side::Left,
        Some("right") => Side::Right,
        _ => return Err(FieldError::new("side", format!("missing or not \"left\"/\"right\": {}", hand.get("side").map_or("absent", kind)))),
    };
    let id = optional_int(hand, "id")?.unwrap_or(0);
    let confidence = match hand.get("confidence") {
        None | Some(Value::Null) => None,
        Some(_) => Some(finite(hand, "confidence")?),
    };
    let landmark = |v: &Value, place: &str| -> Result<Option<Landmark>, FieldError> {
        Ok(point(v, place)?.map(|mm| Landmark { position: (options.transform * Point3::from(mm * 1e-3)).coords, confidence }))
    };
    let optional = |name: &str| hand.get(name).filter(|v| !v.is_null()).map_or(Ok(None), |v| landmark(v, name));
    let list = optional_list(hand, "joints")?.ok_or_else(|| FieldError::new("joints", "missing"))?;
    if list.len() != 25 {
        return Err(FieldError::new("joints", format!("{} points, expected 25", list.len())));
    }
    let mut joints = [None; 25];
    for (j, p) in list.iter().enumerate() {
        joints[j] = landmark(p, &format!("joints[{j}]"))?;
    }
    Ok(LeapHand { id, side, palm: optional("palm")?, wrist: optional("wrist")?, joints })
}
