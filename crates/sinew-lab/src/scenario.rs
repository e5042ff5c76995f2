//! Scenario files (RON): the room, the person, the motion, the controller, the outputs.
//!
//! Units are SI except where a field's name says otherwise (`degrees`, `heading_deg`). World
//! axes are OpenSim's: `y` up, the person facing `+x` at heading 0 (the thorax frame of the
//! model is placed at `person.thorax` and turned by `heading_deg` about `y`).

use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// Why a scenario cannot be used; names the file and the field.
#[derive(Debug, Error)]
pub enum ScenarioError {
    /// The file cannot be read.
    #[error("{file}: cannot read: {source}")]
    Read {
        /// The file.
        file: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The file is not a scenario (syntax, unknown or missing field, wrong type).
    #[error("{file}:{line}:{column}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// Line (1-based).
        line: usize,
        /// Column (1-based).
        column: usize,
        /// What is wrong, naming the field.
        message: String,
    },
    /// A field has a value that makes no sense.
    #[error("{file}: {field}: {message}")]
    Invalid {
        /// The file.
        file: String,
        /// The field, as a path (`objects[2].mass`).
        field: String,
        /// What is wrong.
        message: String,
    },
}

/// A living-lab scenario.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name, used for the output folder.
    pub name: String,
    /// What it shows (free text for the report).
    #[serde(default)]
    pub description: String,
    /// Model: an embedded name (`mobl_arms`, `arm26`) or a path to a sinew `.json` model.
    #[serde(default = "default_model")]
    pub model: String,
    /// Simulated time (s).
    pub duration: f64,
    /// Dynamics tick (s); the article's is 1 ms.
    #[serde(default = "default_dt")]
    pub dt: f64,
    /// The length PID's gains.
    #[serde(default)]
    pub controller: Gains,
    /// Where the person is and how the trunk moves.
    #[serde(default)]
    pub person: Person,
    /// The arm's target motion.
    pub motion: Motion,
    /// The room's objects.
    #[serde(default)]
    pub objects: Vec<Object>,
    /// Grasps between the hand and objects.
    #[serde(default)]
    pub grasps: Vec<Grasp>,
    /// Virtual sensors.
    #[serde(default)]
    pub sensors: Sensors,
    /// Measured force and torque at the hand to replay (CSV, see [`crate::replay`]).
    #[serde(default)]
    pub replay: Option<String>,
    /// Sit-to-stand support demand (see [`crate::support`]).
    #[serde(default)]
    pub support: Option<Support>,
    /// Targets for robot joints over time.
    #[serde(default)]
    pub robot_targets: Vec<RobotTarget>,
    /// Muscles (names) held at zero excitation (out of the controller).
    #[serde(default)]
    pub relaxed_muscles: Vec<String>,
}

fn default_model() -> String {
    "mobl_arms".into()
}
fn default_dt() -> f64 {
    0.001
}

/// Where a Leap Motion device sits in the Kinect's depth-camera frame: `p_camera = R·p_leap +
/// t` (m, after the Leap's millimetres are turned into metres). Measured once per set-up
/// (e.g. from points both devices see); the IK's hand weighting assumes its error is small
/// against the Leap's few millimetres.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct LeapPlacement {
    /// `t` (m).
    pub translation: [f64; 3],
    /// `R` as a unit quaternion `[w, x, y, z]` (normalised when read; must not be zero).
    pub rotation: [f64; 4],
}

impl LeapPlacement {
    /// The reader's options: the transform, or why it is not one (a zero or non-finite
    /// quaternion, a non-finite translation).
    pub fn options(&self) -> Result<sinew_input::LeapOptions, String> {
        let [w, x, y, z] = self.rotation;
        let q = nalgebra::Quaternion::new(w, x, y, z);
        if !(self.translation.iter().chain(&self.rotation).all(|v| v.is_finite()) && q.norm() > 1e-9) {
            return Err(format!("not a rigid transform: translation {:?}, rotation {:?}", self.translation, self.rotation));
        }
        let transform = nalgebra::Isometry3::from_parts(nalgebra::Translation3::from(nalgebra::Vector3::from(self.translation)), nalgebra::UnitQuaternion::from_quaternion(q));
        Ok(sinew_input::LeapOptions { transform })
    }
}

/// A Leap Motion recording beside a Kinect one ([`Motion::Kinect`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HandRecording {
    /// The JSON-lines file (`sinew_input::leap`'s format).
    pub file: String,
    /// The device's pose in the depth camera's frame.
    pub leap_to_camera: LeapPlacement,
    /// `t_kinect = t_leap + offset` (s, device times of the two files); `None`: the two
    /// recordings' first frames are taken as simultaneous (both started together).
    #[serde(default)]
    pub offset: Option<f64>,
}

/// Gains of the article's length PID (per metre of length error).
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gains {
    /// Proportional (1/m).
    pub kp: f64,
    /// Integral (1/(m s)).
    pub ki: f64,
    /// Derivative (s/m).
    pub kd: f64,
}

impl Default for Gains {
    fn default() -> Self {
        Gains { kp: 50.0, ki: 0.01, kd: 100.0 }
    }
}

/// The person's placement and trunk motion.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Person {
    /// Thorax (model ground) positions in the world over time (m); held before the first and
    /// after the last, smoothly interpolated between.
    pub thorax: Vec<Waypoint>,
    /// Heading about the vertical (deg); 0 faces `+x`.
    #[serde(default)]
    pub heading_deg: f64,
    /// Whole-body mass (kg), for the floor mat.
    #[serde(default = "default_body_mass")]
    pub body_mass: f64,
}

fn default_body_mass() -> f64 {
    70.0
}

impl Default for Person {
    fn default() -> Self {
        Person { thorax: vec![Waypoint { time: 0.0, position: [0.0, 1.3, 0.0] }], heading_deg: 0.0, body_mass: default_body_mass() }
    }
}

/// A position at a time.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Waypoint {
    /// Time (s).
    pub time: f64,
    /// Position (m, world).
    pub position: [f64; 3],
}

/// The arm's target motion.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Motion {
    /// Keyframes of free coordinates (degrees), eased between (see [`crate::motion`]).
    Scripted {
        /// The keyframes, in time order.
        keyframes: Vec<Keyframe>,
    },
    /// Keyframes as a posture, and while the hand holds `object`, the pose nearest that posture
    /// that keeps the hand on the object's grasp point ([`crate::reach`]).
    Reach {
        /// The object the hand holds.
        object: String,
        /// The posture keyframes.
        keyframes: Vec<Keyframe>,
    },
    /// An Azure Kinect body-tracking recording (the `offline_processor` JSON), turned into
    /// poses frame by frame by inverse kinematics ([`sinew_ik`]), linear between frames.
    Kinect {
        /// The file.
        file: String,
        /// The body to follow (`None`: the first one seen).
        #[serde(default)]
        body_id: Option<i64>,
        /// A Leap Motion recording of the same session: its right hand joins the IK
        /// (`sinew_ik::ArmTracker`: each Leap frame refits the wrist, each Kinect frame is
        /// solved with the newest hand within 50 ms).
        #[serde(default)]
        hand: Option<HandRecording>,
    },
    /// An OpenSim `.mot` file (path relative to the scenario file), columns matched by name.
    Mot {
        /// The file.
        file: String,
        /// `(from, to)` renames of the file's columns onto the model's coordinates.
        #[serde(default)]
        renames: Vec<(String, String)>,
    },
}

/// Free-coordinate targets at a time; coordinates not named keep their previous keyframe's
/// value (the model default before the first).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Keyframe {
    /// Time (s).
    pub time: f64,
    /// Coordinate values (deg).
    pub degrees: BTreeMap<String, f64>,
}

/// A room object.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Object {
    /// A sliding door.
    Door(Door),
    /// A bed.
    Bed(Bed),
    /// A robot from a URDF file (the RT-1 walker ships in `assets/robots/`).
    Robot(Robot),
    /// A barbell, held from the start.
    Barbell(Barbell),
    /// A floor pressure mat under the feet.
    FloorMat(FloorMat),
}

/// A sliding door on a prismatic joint, with friction, a latch and a handle with a 6-axis load
/// cell.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Door {
    /// Name.
    pub name: String,
    /// Centre of the closed door panel (m, world).
    pub position: [f64; 3],
    /// Opening direction (unit vector, world).
    #[serde(default = "default_door_axis")]
    pub axis: [f64; 3],
    /// Panel width (m).
    #[serde(default = "default_door_width")]
    pub width: f64,
    /// How far it opens (m).
    pub travel: f64,
    /// Panel mass (kg).
    pub mass: f64,
    /// Sliding friction (N).
    pub friction: f64,
    /// Extra force the latch holds until the door first moves 5 mm (N).
    #[serde(default)]
    pub latch: f64,
    /// Handle position on the closed door (m, world); `None`: where the hand is when the first
    /// grasp of the door forms.
    #[serde(default)]
    pub handle: Option<[f64; 3]>,
}

fn default_door_axis() -> [f64; 3] {
    [0.0, 0.0, 1.0]
}
fn default_door_width() -> f64 {
    0.9
}

/// A bed: a frame and a mattress.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bed {
    /// Name.
    pub name: String,
    /// Height of the sitting surface above the floor (m).
    pub height: f64,
    /// Centre of the bed's footprint on the floor (m, world).
    pub position: [f64; 3],
    /// Footprint (m): along x, along z.
    #[serde(default = "default_bed_size")]
    pub size: [f64; 2],
}

fn default_bed_size() -> [f64; 2] {
    [0.9, 2.0]
}

/// A robot from URDF.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Robot {
    /// Name.
    pub name: String,
    /// URDF file (relative to the scenario file, or `assets/...` of the repository).
    pub urdf: String,
    /// Root link position (m, world).
    pub position: [f64; 3],
    /// Heading about the vertical (deg).
    #[serde(default)]
    pub heading_deg: f64,
    /// The link the hand grasps or touches (force sensors sit on it).
    #[serde(default)]
    pub handle_link: Option<String>,
}

/// A barbell held in the hand.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Barbell {
    /// Name.
    pub name: String,
    /// Mass (kg).
    pub mass: f64,
}

/// A floor mat of pressure zones.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FloorMat {
    /// Name.
    pub name: String,
    /// Centre of the mat on the floor (m, world x and z); `None`: under the person's first
    /// thorax waypoint.
    #[serde(default)]
    pub position: Option<[f64; 2]>,
    /// Zone grid: along x, along z (the article's mat has 2 × 5 = 10).
    #[serde(default = "default_zones")]
    pub zones: [usize; 2],
    /// Mat size (m): along x, along z.
    #[serde(default = "default_mat_size")]
    pub size: [f64; 2],
}

fn default_zones() -> [usize; 2] {
    [2, 5]
}
fn default_mat_size() -> [f64; 2] {
    [0.6, 1.5]
}

/// A grasp: a stiff spring-damper between the hand and a point of an object, forming at a
/// time and breaking above a force.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Grasp {
    /// The object's name.
    pub object: String,
    /// When the hand closes (s).
    #[serde(default)]
    pub time: f64,
    /// When the hand lets go (s).
    #[serde(default)]
    pub release: Option<f64>,
    /// The grasp breaks above this force (N).
    #[serde(default = "default_break_force")]
    pub break_force: f64,
    /// Farthest the hand may be from the grasp point when it closes (m).
    #[serde(default = "default_reach")]
    pub reach: f64,
    /// Spring stiffness (N/m).
    #[serde(default = "default_grasp_stiffness")]
    pub stiffness: f64,
    /// Damping (N s/m).
    #[serde(default = "default_grasp_damping")]
    pub damping: f64,
}

fn default_break_force() -> f64 {
    400.0
}
fn default_reach() -> f64 {
    0.05
}
fn default_grasp_stiffness() -> f64 {
    3000.0
}
fn default_grasp_damping() -> f64 {
    150.0
}

/// Virtual sensor settings.
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensors {
    /// Sampling rate (Hz); the article's sensors run at 30 Hz.
    pub rate: f64,
}

impl Default for Sensors {
    fn default() -> Self {
        Sensors { rate: 30.0 }
    }
}

/// Sit-to-stand support demand on the hand (see [`crate::support`]).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Support {
    /// The bed the person rises from.
    pub bed: String,
    /// The object the hand pulls on.
    pub object: String,
    /// Rising starts (s).
    pub start: f64,
    /// Rising ends (s).
    pub end: f64,
}

/// A robot joint target from a time on.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotTarget {
    /// The robot's name.
    pub robot: String,
    /// The joint's name in its URDF.
    pub joint: String,
    /// From when (s).
    pub time: f64,
    /// Position target (rad or m) or velocity target (rad/s or m/s).
    pub target: JointTarget,
}

/// A joint target.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum JointTarget {
    /// Hold a position.
    Position(f64),
    /// Move at a speed.
    Velocity(f64),
}

impl Object {
    /// The object's name.
    pub fn name(&self) -> &str {
        match self {
            Object::Door(d) => &d.name,
            Object::Bed(b) => &b.name,
            Object::Robot(r) => &r.name,
            Object::Barbell(b) => &b.name,
            Object::FloorMat(m) => &m.name,
        }
    }
}

/// A scenario with the folder its relative paths start from.
#[derive(Clone, Debug)]
pub struct LoadedScenario {
    /// The scenario.
    pub scenario: Scenario,
    /// The file it came from (for messages).
    pub file: String,
    /// Its folder.
    pub base: PathBuf,
}

impl LoadedScenario {
    /// Resolves a path of the scenario: relative to the scenario's folder, else to the
    /// working directory (for `assets/...`).
    pub fn resolve(&self, path: &str) -> PathBuf {
        let local = self.base.join(path);
        if local.exists() {
            local
        } else {
            PathBuf::from(path)
        }
    }

    /// A field error.
    pub fn invalid(&self, field: impl Into<String>, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Invalid { file: self.file.clone(), field: field.into(), message: message.into() }
    }
}

/// Reads and checks a scenario file.
pub fn load(path: impl AsRef<Path>) -> Result<LoadedScenario, ScenarioError> {
    let path = path.as_ref();
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|source| ScenarioError::Read { file: file.clone(), source })?;
    let base = path.parent().map(Path::to_path_buf).unwrap_or_default();
    parse(&text, &file, base)
}

/// Parses and checks scenario text (`file` names it in messages; `base` resolves its paths).
pub fn parse(text: &str, file: &str, base: PathBuf) -> Result<LoadedScenario, ScenarioError> {
    let scenario: Scenario = ron::from_str(text).map_err(|e| ScenarioError::Syntax {
        file: file.to_string(),
        line: e.span.start.line,
        column: e.span.start.col,
        message: e.code.to_string(),
    })?;
    let loaded = LoadedScenario { scenario, file: file.to_string(), base };
    validate(&loaded)?;
    Ok(loaded)
}

fn positive(loaded: &LoadedScenario, field: &str, value: f64) -> Result<(), ScenarioError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(loaded.invalid(field, format!("must be a positive number, got {value}")))
    }
}

fn finite(loaded: &LoadedScenario, field: &str, values: &[f64]) -> Result<(), ScenarioError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(loaded.invalid(field, format!("must be finite, got {v}"))),
        None => Ok(()),
    }
}

fn validate(loaded: &LoadedScenario) -> Result<(), ScenarioError> {
    let s = &loaded.scenario;
    positive(loaded, "duration", s.duration)?;
    positive(loaded, "dt", s.dt)?;
    if s.dt > 0.01 {
        return Err(loaded.invalid("dt", format!("{} s is too long for muscle dynamics (at most 0.01 s)", s.dt)));
    }
    finite(loaded, "controller", &[s.controller.kp, s.controller.ki, s.controller.kd])?;
    positive(loaded, "sensors.rate", s.sensors.rate)?;
    positive(loaded, "person.body_mass", s.person.body_mass)?;
    if s.person.thorax.is_empty() {
        return Err(loaded.invalid("person.thorax", "needs at least one waypoint"));
    }
    for (i, w) in s.person.thorax.iter().enumerate() {
        finite(loaded, &format!("person.thorax[{i}]"), &[w.time, w.position[0], w.position[1], w.position[2]])?;
        if i > 0 && w.time <= s.person.thorax[i - 1].time {
            return Err(loaded.invalid(format!("person.thorax[{i}].time"), "waypoint times must increase"));
        }
    }
    match &s.motion {
        Motion::Scripted { keyframes } | Motion::Reach { keyframes, .. } => {
            if keyframes.is_empty() {
                return Err(loaded.invalid("motion.keyframes", "needs at least one keyframe"));
            }
            for (i, k) in keyframes.iter().enumerate() {
                finite(loaded, &format!("motion.keyframes[{i}]"), &[k.time])?;
                if i > 0 && k.time <= keyframes[i - 1].time {
                    return Err(loaded.invalid(format!("motion.keyframes[{i}].time"), "keyframe times must increase"));
                }
                for (name, value) in &k.degrees {
                    finite(loaded, &format!("motion.keyframes[{i}].degrees.{name}"), &[*value])?;
                }
            }
        }
        Motion::Mot { file, .. } | Motion::Kinect { file, .. } => {
            if !loaded.resolve(file).exists() {
                return Err(loaded.invalid("motion.file", format!("`{file}` does not exist")));
            }
            if let Motion::Kinect { hand: Some(hand), .. } = &s.motion {
                if !loaded.resolve(&hand.file).exists() {
                    return Err(loaded.invalid("motion.hand.file", format!("`{}` does not exist", hand.file)));
                }
                if let Err(e) = hand.leap_to_camera.options() {
                    return Err(loaded.invalid("motion.hand.leap_to_camera", e));
                }
                if hand.offset.is_some_and(|o| !o.is_finite()) {
                    return Err(loaded.invalid("motion.hand.offset", "must be a finite number"));
                }
            }
        }
    }
    let mut names = std::collections::BTreeSet::new();
    for (i, object) in s.objects.iter().enumerate() {
        let at = |field: &str| format!("objects[{i}] ({}).{field}", object.name());
        if !names.insert(object.name().to_string()) {
            return Err(loaded.invalid(format!("objects[{i}].name"), format!("`{}` is used twice", object.name())));
        }
        match object {
            Object::Door(d) => {
                positive(loaded, &at("mass"), d.mass)?;
                positive(loaded, &at("travel"), d.travel)?;
                positive(loaded, &at("width"), d.width)?;
                if d.friction.is_nan() || d.friction < 0.0 {
                    return Err(loaded.invalid(at("friction"), format!("must be zero or more, got {}", d.friction)));
                }
                if d.latch.is_nan() || d.latch < 0.0 {
                    return Err(loaded.invalid(at("latch"), format!("must be zero or more, got {}", d.latch)));
                }
                let norm = d.axis.iter().map(|a| a * a).sum::<f64>().sqrt();
                if norm.is_nan() || norm <= 1e-9 {
                    return Err(loaded.invalid(at("axis"), "must not be zero"));
                }
            }
            Object::Bed(b) => {
                if !(b.height >= 0.0 && b.height.is_finite()) {
                    return Err(loaded.invalid(at("height"), format!("must be zero or more, got {}", b.height)));
                }
                positive(loaded, &at("size[0]"), b.size[0])?;
                positive(loaded, &at("size[1]"), b.size[1])?;
            }
            Object::Robot(r) => {
                if !loaded.resolve(&r.urdf).exists() {
                    return Err(loaded.invalid(at("urdf"), format!("`{}` does not exist", r.urdf)));
                }
            }
            Object::Barbell(b) => positive(loaded, &at("mass"), b.mass)?,
            Object::FloorMat(m) => {
                if m.zones[0] == 0 || m.zones[1] == 0 {
                    return Err(loaded.invalid(at("zones"), "needs at least one zone each way"));
                }
                positive(loaded, &at("size[0]"), m.size[0])?;
                positive(loaded, &at("size[1]"), m.size[1])?;
            }
        }
    }
    if let Motion::Reach { object, .. } = &s.motion {
        if !names.contains(object) {
            return Err(loaded.invalid("motion.object", format!("no object named `{object}`")));
        }
    }
    for (i, g) in s.grasps.iter().enumerate() {
        if !names.contains(&g.object) {
            return Err(loaded.invalid(format!("grasps[{i}].object"), format!("no object named `{}`", g.object)));
        }
        positive(loaded, &format!("grasps[{i}].break_force"), g.break_force)?;
        positive(loaded, &format!("grasps[{i}].stiffness"), g.stiffness)?;
        positive(loaded, &format!("grasps[{i}].reach"), g.reach)?;
        if g.damping.is_nan() || g.damping < 0.0 {
            return Err(loaded.invalid(format!("grasps[{i}].damping"), format!("must be zero or more, got {}", g.damping)));
        }
    }
    if let Some(file) = &s.replay {
        if !loaded.resolve(file).exists() {
            return Err(loaded.invalid("replay", format!("`{file}` does not exist")));
        }
    }
    if let Some(support) = &s.support {
        for (field, name) in [("support.bed", &support.bed), ("support.object", &support.object)] {
            if !names.contains(name) {
                return Err(loaded.invalid(field, format!("no object named `{name}`")));
            }
        }
        if support.end.is_nan() || support.start.is_nan() || support.end <= support.start {
            return Err(loaded.invalid("support.end", "must come after support.start"));
        }
    }
    for (i, t) in s.robot_targets.iter().enumerate() {
        if !s.objects.iter().any(|o| matches!(o, Object::Robot(r) if r.name == t.robot)) {
            return Err(loaded.invalid(format!("robot_targets[{i}].robot"), format!("no robot named `{}`", t.robot)));
        }
    }
    Ok(())
}
