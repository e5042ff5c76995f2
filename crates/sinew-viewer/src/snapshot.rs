//! What the viewer draws, as plain data: the fixed [`Layout`] of a scene (bones, muscles, the
//! room's shapes, the sensors) and a [`Snapshot`] of its state at one time. Sources (a live
//! run, a recording) produce them; the bevy app only draws them.

/// A rigid pose: translation (m) and rotation (unit quaternion `[x, y, z, w]`), world frame
/// (`y` up, as the scenarios and bevy have it).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Position (m).
    pub translation: [f32; 3],
    /// Orientation `[x, y, z, w]`.
    pub rotation: [f32; 4],
}

impl Default for Pose {
    fn default() -> Self {
        Pose { translation: [0.0; 3], rotation: [0.0, 0.0, 0.0, 1.0] }
    }
}

/// A triangle mesh in a body's frame (m).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<[f32; 3]>,
    /// One normal per vertex.
    pub normals: Vec<[f32; 3]>,
    /// Three vertex indices per triangle (empty: the positions taken three by three).
    pub indices: Vec<u32>,
}

/// How a bone is drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum BoneShape {
    /// The model's meshes, read from files (body frame).
    Meshes(Vec<TriangleMesh>),
    /// A capsule from the body's origin to `end` (body frame, m): the next joint's centre.
    Capsule {
        /// The far end (m, body frame).
        end: [f32; 3],
        /// Radius (m).
        radius: f32,
    },
    /// Nothing to draw (a phantom body, or one with no child and no mesh).
    Hidden,
}

/// What a room object is, for its colour and for the panel's labels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ObjectKind {
    /// The floor.
    Floor,
    /// A sliding door's panel.
    Door,
    /// A bed.
    Bed,
    /// A robot's link.
    Robot,
    /// A barbell.
    Barbell,
}

/// The shape of a room object, in its own frame (m).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ObjectShape {
    /// A box with these half extents.
    Cuboid([f32; 3]),
    /// A ball.
    Ball(f32),
    /// A cylinder along its `y` axis.
    Cylinder {
        /// Half height.
        half_height: f32,
        /// Radius.
        radius: f32,
    },
    /// A capsule along its `y` axis.
    Capsule {
        /// Half the distance between the end spheres' centres.
        half_height: f32,
        /// Radius.
        radius: f32,
    },
}

/// One drawable room object (one rapier collider).
#[derive(Clone, Debug, PartialEq)]
pub struct RoomObject {
    /// The scenario object's name (`floor` for the floor).
    pub name: String,
    /// What it is.
    pub kind: ObjectKind,
    /// Its shape.
    pub shape: ObjectShape,
}

/// The fixed part of what is drawn.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// The scenario's name.
    pub name: String,
    /// One per model body (model order).
    pub bones: Vec<BoneShape>,
    /// The trunk, drawn in the model's ground frame (the thorax).
    pub trunk: BoneShape,
    /// The bodies' names.
    pub body_names: Vec<String>,
    /// The muscles' names (model order).
    pub muscle_names: Vec<String>,
    /// Each muscle's maximum isometric force (N), to scale the force shown.
    pub max_forces: Vec<f64>,
    /// The room.
    pub objects: Vec<RoomObject>,
    /// The sensors' labels.
    pub sensor_labels: Vec<String>,
    /// The run's length (s).
    pub duration: f64,
    /// Warnings from building it (meshes not found and the like).
    pub warnings: Vec<String>,
}

/// One muscle at one time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct MuscleState {
    /// The path from origin to insertion through its path and wrap points (world, m).
    pub path: Vec<[f32; 3]>,
    /// Activation (0-1).
    pub activation: f64,
    /// Excitation (0-1).
    pub excitation: f64,
    /// Tension (N).
    pub force: f64,
    /// Musculotendon length (m).
    pub length: f64,
}

/// The state of the scene at one time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Snapshot {
    /// Simulated time (s).
    pub time: f64,
    /// The model's ground (the thorax) in the world.
    pub ground: Pose,
    /// Every body's pose (model order).
    pub bodies: Vec<Pose>,
    /// Every muscle (model order).
    pub muscles: Vec<MuscleState>,
    /// Every room object's pose ([`Layout::objects`] order).
    pub objects: Vec<Pose>,
    /// The sensors' values ([`Layout::sensor_labels`] order; empty before the first sample).
    pub sensors: Vec<f64>,
    /// The hand's centre of mass (world, m), where a drag pushes.
    pub hand: [f32; 3],
    /// The room's load on the hand (N, world).
    pub hand_load: [f32; 3],
    /// The viewer's push on the hand that [`Snapshot::hand_load`] includes (N, world), zero
    /// when none.
    pub push: [f32; 3],
}
