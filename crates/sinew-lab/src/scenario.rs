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
    /// Name, used for the output folder (`runs/<name>`): a plain folder name, see
    /// [`plain_name`].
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
    /// The person's controller: `Cmc(kp: 1600, kv: 80)` (computed muscle control, the default)
    /// or `LengthPid(kp: 50, ki: 0.01, kd: 3.333)` (the article's, reproduction mode).
    #[serde(default)]
    pub controller: ControllerSpec,
    /// The person's muscle law: `MuJoCo` (the article's curves, the default) or
    /// `Millard2012Rigid` (OpenSim's Millard 2012 muscle with a rigid tendon).
    #[serde(default)]
    pub muscle_law: sinew_engine::MuscleLaw,
    /// How the person's skeleton is integrated: `GeneralizedAlpha` (the engine's default),
    /// `RungeKutta4`, `VerletKick` or `ImplicitFast` (`sinew_engine::Integrator`'s constants).
    #[serde(default)]
    pub integrator: IntegratorSpec,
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
        let transform = nalgebra::Isometry3::from_parts(
            nalgebra::Translation3::from(nalgebra::Vector3::from(self.translation)),
            nalgebra::UnitQuaternion::from_quaternion(q),
        );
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

impl Scenario {
    /// The engine's options for this scenario's person: its tick and muscle law, the rest the
    /// engine's defaults. Every driver builds the person's simulation with these.
    pub fn simulation_options(&self) -> sinew_engine::SimulationOptions {
        sinew_engine::SimulationOptions {
            dt: self.dt,
            muscle_law: self.muscle_law,
            integrator: self.integrator.integrator(),
            ..sinew_engine::SimulationOptions::default()
        }
    }
}

impl LoadedScenario {
    /// A scenario with no room (no objects, grasps, replay or support), the person standing
    /// still at the origin with the model's default pose as the motion and the default
    /// controller: the frame for drivers whose targets come from elsewhere (the live mode
    /// without a room, the experiments).
    pub fn bare(name: &str, model: &str, duration: f64) -> LoadedScenario {
        let scenario = Scenario {
            name: name.into(),
            description: String::new(),
            model: model.into(),
            duration,
            dt: default_dt(),
            controller: ControllerSpec::default(),
            muscle_law: sinew_engine::MuscleLaw::default(),
            integrator: IntegratorSpec::default(),
            person: Person::default(),
            motion: Motion::Scripted { keyframes: vec![Keyframe { time: 0.0, degrees: Default::default() }] },
            objects: vec![],
            grasps: vec![],
            sensors: Sensors::default(),
            replay: None,
            support: None,
            robot_targets: vec![],
            relaxed_muscles: vec![],
        };
        LoadedScenario { scenario, file: format!("<{name}>"), base: std::path::PathBuf::from(".") }
    }
}

/// A person's integrator as a scenario names it.
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq, Eq)]
pub enum IntegratorSpec {
    /// `sinew_engine::Integrator::GENERALIZED_ALPHA`, the engine's default.
    #[default]
    GeneralizedAlpha,
    /// `sinew_engine::Integrator::RUNGE_KUTTA_4` (the default before issue 17).
    RungeKutta4,
    /// `sinew_engine::Integrator::VERLET_KICK`.
    VerletKick,
    /// `sinew_engine::Integrator::IMPLICIT_FAST`.
    ImplicitFast,
}

impl IntegratorSpec {
    /// The engine's integrator this names.
    pub fn integrator(self) -> sinew_engine::Integrator {
        match self {
            IntegratorSpec::GeneralizedAlpha => sinew_engine::Integrator::GENERALIZED_ALPHA,
            IntegratorSpec::RungeKutta4 => sinew_engine::Integrator::RUNGE_KUTTA_4,
            IntegratorSpec::VerletKick => sinew_engine::Integrator::VERLET_KICK,
            IntegratorSpec::ImplicitFast => sinew_engine::Integrator::IMPLICIT_FAST,
        }
    }
}

/// A person's controller as a scenario or the live configuration names it.
#[derive(Clone, Copy, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub enum ControllerSpec {
    /// Real-time computed muscle control (`sinew_engine::ComputedMuscleControl`): feedback
    /// gains on the coordinates and the residual actuators' scale.
    Cmc {
        /// Position gain (1/s², default 400).
        #[serde(default = "cmc_kp")]
        kp: f64,
        /// Velocity gain (1/s, default 40).
        #[serde(default = "cmc_kv")]
        kv: f64,
        /// Residual actuators' scale ρ (N m, default 0.01): a residual `r` costs `(r/ρ)²`.
        #[serde(default = "cmc_residual_scale")]
        residual_scale: f64,
        /// A residual above this (N m, default 1) flags the tick in the report.
        #[serde(default = "cmc_residual_flag")]
        residual_flag: f64,
    },
    /// The article's length PID (per metre of length error; its Kd of 100 read per 30 Hz frame
    /// is 3.333).
    LengthPid {
        /// Proportional (1/m).
        kp: f64,
        /// Integral (1/(m s)).
        ki: f64,
        /// Derivative (s/m).
        kd: f64,
    },
}

fn cmc_kp() -> f64 {
    sinew_engine::CmcGains::default().kp
}
fn cmc_kv() -> f64 {
    sinew_engine::CmcGains::default().kv
}
fn cmc_residual_scale() -> f64 {
    sinew_engine::CmcGains::default().residual_scale
}
fn cmc_residual_flag() -> f64 {
    sinew_engine::CmcGains::default().residual_flag
}

impl Default for ControllerSpec {
    /// Computed muscle control with its default gains.
    fn default() -> Self {
        ControllerSpec::Cmc { kp: cmc_kp(), kv: cmc_kv(), residual_scale: cmc_residual_scale(), residual_flag: cmc_residual_flag() }
    }
}

impl ControllerSpec {
    /// The engine's controller choice.
    pub fn choice(&self) -> sinew_engine::ControllerChoice {
        match *self {
            ControllerSpec::Cmc { kp, kv, residual_scale, residual_flag } => {
                sinew_engine::ControllerChoice::Cmc(sinew_engine::CmcGains { kp, kv, residual_scale, residual_flag })
            }
            ControllerSpec::LengthPid { kp, ki, kd } => sinew_engine::ControllerChoice::LengthPid(sinew_control::PidGains { kp, ki, kd }),
        }
    }

    /// The article's length PID with its gains as the built-in scenarios read them (Kd per
    /// 30 Hz frame).
    pub fn article_pid() -> ControllerSpec {
        ControllerSpec::LengthPid { kp: 50.0, ki: 0.01, kd: 100.0 / 30.0 }
    }

    /// Checks what the bounds on gains (`scenario::bounds`) do not: the residual actuators'
    /// scale positive and their flag not negative.
    pub fn check(&self) -> Result<(), String> {
        if let ControllerSpec::Cmc { residual_scale, residual_flag, .. } = *self {
            if !(residual_scale.is_finite() && residual_scale > 0.0) {
                return Err(format!("residual_scale must be a positive number, got {residual_scale}"));
            }
            if !(residual_flag.is_finite() && residual_flag >= 0.0) {
                return Err(format!("residual_flag must be a number not below 0, got {residual_flag}"));
            }
        }
        Ok(())
    }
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
    /// that keeps the hand on the object's grasp point ([`crate::reach`]); a door's handle is
    /// taken along its rail to where the posture's hand would put it (the hand leads, the grasp
    /// pulls the door: the posture's motion across the rail is what the rail does not allow).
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

    /// A field error (field and message cut to an [`excerpt`]: they may quote the input).
    pub fn invalid(&self, field: impl Into<String>, message: impl Into<String>) -> ScenarioError {
        ScenarioError::Invalid { file: self.file.clone(), field: excerpt(&field.into()), message: excerpt(&message.into()) }
    }
}

/// Most characters of the input an error quotes.
pub const EXCERPT: usize = 200;

/// `text` if it is at most [`EXCERPT`] characters, else its first ones and how long it was: a
/// 50 MB junk scenario was echoed whole on stderr.
pub fn excerpt(text: &str) -> String {
    match text.char_indices().nth(EXCERPT) {
        None => text.to_string(),
        Some((end, _)) => format!("{}… ({} characters in all)", &text[..end], text.chars().count()),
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
        message: excerpt(&e.code.to_string()),
    })?;
    let loaded = LoadedScenario { scenario, file: file.to_string(), base };
    validate(&loaded)?;
    Ok(loaded)
}

fn positive(loaded: &LoadedScenario, field: &str, value: f64) -> Result<(), ScenarioError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(loaded.invalid(field, format!("must be a positive number, got {}", sinew_input::show_number(value))))
    }
}

/// Bounds on values no person or lab has (README, "Scenario files"): a value beyond them is a
/// typo or a broken file, refused with its field named.
pub mod bounds {
    /// Longest scenario (s): an hour, a long lab session (3.6 million ticks at 1 ms).
    pub const MAX_DURATION: f64 = 3600.0;
    /// Shortest tick (s): 10 µs (100,000 ticks per simulated second).
    pub const MIN_DT: f64 = 1e-5;
    /// Longest tick (s) with which every built-in scenario (`assets/scenarios/`) runs to its end
    /// (`tests/longest_tick.rs`; searched in 1 ms steps: at 0.007 s the door's mass matrix loses
    /// positive definiteness at 0.12 s, at 0.0075 s door_task's and rt1_bed_8cm's, at 0.01 s the
    /// door diverges at 7.35 s).
    pub const MAX_DT: f64 = 0.006;
    /// Largest PID gain (kp 1/m, ki 1/(m s), kd s/m): 100 times the article's kp of 50 and kd of
    /// 100; gains are zero or more (a negative gain is positive feedback).
    pub const MAX_GAIN: f64 = 10_000.0;
    /// Heaviest object (kg): a door, a barbell, a person (`person.body_mass`).
    pub const MAX_MASS: f64 = 1000.0;
    /// Farthest position from the origin (m, per axis): a room, not a city.
    pub const MAX_POSITION: f64 = 100.0;
    /// Largest size, door width or travel (m).
    pub const MAX_SIZE: f64 = 20.0;
    /// Largest force (N): friction, latch, grasp break force.
    pub const MAX_FORCE: f64 = 100_000.0;
    /// Largest robot joint speed target (m/s or rad/s): a walker moves at about 1 m/s.
    pub const MAX_SPEED: f64 = 10.0;
    /// Largest robot joint position target (m or rad).
    pub const MAX_JOINT_POSITION: f64 = 100.0;
    /// Largest keyframe angle (deg): 10 rad, as for recorded motions.
    pub const MAX_DEGREES: f64 = 573.0;
    /// Largest Leap-to-Kinect time offset (s).
    pub const MAX_OFFSET: f64 = 3600.0;
    /// Highest sensor rate (Hz): at most one sample per 1 ms tick.
    pub const MAX_RATE: f64 = 1000.0;
    /// Stiffest grasp spring (N/m) and its largest damping (N s/m).
    pub const MAX_STIFFNESS: f64 = 1e6;
}

/// Refuses `value` outside `[low, high]` (and NaN), naming `field` and the bound.
fn within(loaded: &LoadedScenario, field: &str, value: f64, low: f64, high: f64, unit: &str) -> Result<(), ScenarioError> {
    if value >= low && value <= high {
        Ok(())
    } else {
        let (value, low, high) = (sinew_input::show_number(value), sinew_input::show_number(low), sinew_input::show_number(high));
        Err(loaded.invalid(field, format!("{value} {unit} is outside [{low}, {high}] {unit}, beyond any person or lab")))
    }
}

fn finite(loaded: &LoadedScenario, field: &str, values: &[f64]) -> Result<(), ScenarioError> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(loaded.invalid(field, format!("must be finite, got {v}"))),
        None => Ok(()),
    }
}

/// Whether `name` can be a folder of its own under `runs/`: 1 to 100 letters, digits, `-`, `_`
/// and `.`, not `.` alone and without `..` (so never a path: no separator, no parent, not
/// absolute).
pub fn plain_name(name: &str) -> bool {
    (1..=100).contains(&name.len()) && name != "." && !name.contains("..") && name.chars().all(|c| c.is_ascii_alphanumeric() || "-_.".contains(c))
}

/// Checks a scenario's fields (what [`parse`] does after reading): files exist, names resolve,
/// values are within [`bounds`].
pub fn validate(loaded: &LoadedScenario) -> Result<(), ScenarioError> {
    let s = &loaded.scenario;
    if !plain_name(&s.name) {
        let shown: String = s.name.chars().take(100).collect();
        return Err(loaded.invalid(
            "name",
            format!("`{shown}` is not a plain folder name (1 to 100 letters, digits, `-`, `_`, `.`; no `..`, no `/`): it names the output folder runs/<name>"),
        ));
    }
    use bounds::*;
    positive(loaded, "duration", s.duration)?;
    within(loaded, "duration", s.duration, 0.0, MAX_DURATION, "s")?;
    positive(loaded, "dt", s.dt)?;
    if s.dt > MAX_DT {
        return Err(loaded.invalid("dt", format!("{} s is too long: the built-in scenarios diverge above {MAX_DT} s", s.dt)));
    }
    within(loaded, "dt", s.dt, MIN_DT, MAX_DT, "s")?;
    s.controller.check().map_err(|e| loaded.invalid("controller", e))?;
    let gains: Vec<(&str, f64, &str)> = match s.controller {
        ControllerSpec::Cmc { kp, kv, .. } => vec![("controller.kp", kp, "1/s²"), ("controller.kv", kv, "1/s")],
        ControllerSpec::LengthPid { kp, ki, kd } => vec![("controller.kp", kp, "1/m"), ("controller.ki", ki, "1/(m s)"), ("controller.kd", kd, "s/m")],
    };
    for (field, gain, unit) in gains {
        within(loaded, field, gain, 0.0, MAX_GAIN, unit)?;
    }
    positive(loaded, "sensors.rate", s.sensors.rate)?;
    within(loaded, "sensors.rate", s.sensors.rate, 0.0, MAX_RATE, "Hz")?;
    positive(loaded, "person.body_mass", s.person.body_mass)?;
    within(loaded, "person.body_mass", s.person.body_mass, 0.0, MAX_MASS, "kg")?;
    if s.person.thorax.is_empty() {
        return Err(loaded.invalid("person.thorax", "needs at least one waypoint"));
    }
    for (i, w) in s.person.thorax.iter().enumerate() {
        finite(loaded, &format!("person.thorax[{i}]"), &[w.time, w.position[0], w.position[1], w.position[2]])?;
        for (axis, x) in w.position.iter().enumerate() {
            within(loaded, &format!("person.thorax[{i}].position[{axis}]"), *x, -MAX_POSITION, MAX_POSITION, "m")?;
        }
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
                    within(loaded, &format!("motion.keyframes[{i}].degrees.{name}"), *value, -MAX_DEGREES, MAX_DEGREES, "deg")?;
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
                if let Some(offset) = hand.offset {
                    within(loaded, "motion.hand.offset", offset, -MAX_OFFSET, MAX_OFFSET, "s")?;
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
        let position: &[f64] = match object {
            Object::Door(d) => &d.position,
            Object::Bed(b) => &b.position,
            Object::Robot(r) => &r.position,
            Object::FloorMat(m) => m.position.as_ref().map_or(&[][..], |p| &p[..]),
            Object::Barbell(_) => &[],
        };
        for (axis, x) in position.iter().enumerate() {
            within(loaded, &at(&format!("position[{axis}]")), *x, -MAX_POSITION, MAX_POSITION, "m")?;
        }
        match object {
            Object::Door(d) => {
                positive(loaded, &at("mass"), d.mass)?;
                positive(loaded, &at("travel"), d.travel)?;
                positive(loaded, &at("width"), d.width)?;
                within(loaded, &at("mass"), d.mass, 0.0, MAX_MASS, "kg")?;
                within(loaded, &at("travel"), d.travel, 0.0, MAX_SIZE, "m")?;
                within(loaded, &at("width"), d.width, 0.0, MAX_SIZE, "m")?;
                within(loaded, &at("friction"), d.friction, 0.0, MAX_FORCE, "N")?;
                within(loaded, &at("latch"), d.latch, 0.0, MAX_FORCE, "N")?;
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
            Object::Barbell(b) => {
                positive(loaded, &at("mass"), b.mass)?;
                within(loaded, &at("mass"), b.mass, 0.0, MAX_MASS, "kg")?;
            }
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
        within(loaded, &format!("grasps[{i}].break_force"), g.break_force, 0.0, MAX_FORCE, "N")?;
        within(loaded, &format!("grasps[{i}].stiffness"), g.stiffness, 0.0, MAX_STIFFNESS, "N/m")?;
        within(loaded, &format!("grasps[{i}].damping"), g.damping, 0.0, MAX_STIFFNESS, "N s/m")?;
        within(loaded, &format!("grasps[{i}].reach"), g.reach, 0.0, MAX_SIZE, "m")?;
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
        finite(loaded, &format!("robot_targets[{i}].time"), &[t.time])?;
        match t.target {
            JointTarget::Velocity(v) => within(loaded, &format!("robot_targets[{i}].target"), v, -MAX_SPEED, MAX_SPEED, "m/s or rad/s")?,
            JointTarget::Position(x) => within(loaded, &format!("robot_targets[{i}].target"), x, -MAX_JOINT_POSITION, MAX_JOINT_POSITION, "m or rad")?,
        }
    }
    Ok(())
}
