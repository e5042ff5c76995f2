//! Shared by the tests: Azure Kinect frames and Leap Motion hands synthesised from MoBL-ARMS's
//! own kinematics.
#![allow(dead_code)] // each test uses part of it

use nalgebra::{Isometry3, Matrix3, Point3, Rotation3, Translation3, UnitQuaternion, Vector3};
use serde_json::{json, Value};
use sinew_ik::{KinectArmMarkers, LeapHandMarkers};
use sinew_input::Landmark;
use sinew_model::{Model, Skeleton};

/// The person 2 m in front of the camera, facing it: thorax x (forward) to camera −z, y (up) to
/// camera −y (the camera's y points down), z (right) to camera −x.
pub fn camera_from_thorax() -> Isometry3<f64> {
    let rotation = Rotation3::from_matrix_unchecked(Matrix3::new(0.0, 0.0, -1.0, 0.0, -1.0, 0.0, -1.0, 0.0, 0.0));
    Isometry3::from_parts(Translation3::new(0.1, -0.2, 2.0), UnitQuaternion::from_rotation_matrix(&rotation))
}

/// One frame of the offline_processor's JSON (an element of `frames`) with the tracked joints
/// where `KinectArmMarkers` puts them at free coordinates `pose` (mm, camera frame), and no
/// joint orientations (`null`: the IK then fits positions alone).
pub fn kinect_frame(model: &Model, pose: &[f64], time: f64, frame_id: i64) -> Value {
    let skeleton = Skeleton::new(model).unwrap();
    let markers = KinectArmMarkers::mobl_arms(model).unwrap();
    let poses = skeleton.body_poses(&skeleton.complete(pose));
    let camera = camera_from_thorax();
    let mut joints = vec![json!([0.0, 0.0, 0.0]); 32];
    for marker in markers.trunk.iter().chain(&markers.arm) {
        let thorax = marker.body.map_or(Point3::from(marker.location), |b| poses[b] * Point3::from(marker.location));
        let p = camera * thorax;
        joints[marker.joint] = json!([p.x * 1000.0, p.y * 1000.0, p.z * 1000.0]);
    }
    json!({"timestamp_usec": (time * 1e6).round() as i64, "frame_id": frame_id, "num_bodies": 1,
        "bodies": [{"body_id": 1, "joint_positions": joints, "joint_orientations": vec![Value::Null; 32]}]})
}

/// The Leap's pose in the depth camera's frame: 1.6 m from the camera, turned 90° about x.
pub fn leap_to_camera() -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::new(0.1, 0.2, 1.6), UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2))
}

/// One Leap frame (a line of the JSON-lines format) of the right hand at free coordinates
/// `pose`: the mapped points where `LeapHandMarkers` puts them (mm, Leap frame, the device at
/// [`leap_to_camera`]), the other joints null.
pub fn leap_frame(model: &Model, pose: &[f64], time: f64, frame_id: i64) -> Value {
    let skeleton = Skeleton::new(model).unwrap();
    let markers = LeapHandMarkers::mobl_arms(model).unwrap();
    let poses = skeleton.body_poses(&skeleton.complete(pose));
    let to_leap = leap_to_camera().inverse() * camera_from_thorax();
    let hand = markers.hand_at(&poses, |p| Some(Landmark { position: (to_leap * p).coords * 1000.0, confidence: None }));
    let mm = |point: &Option<Landmark>| point.map_or(Value::Null, |l| json!([l.position.x, l.position.y, l.position.z]));
    let joints: Vec<Value> = hand.joints.iter().map(mm).collect();
    let wrist = mm(&hand.wrist);
    json!({"timestamp_usec": (time * 1e6).round() as i64, "frame_id": frame_id,
        "hands": [{"id": 1, "side": "right", "confidence": 0.95, "wrist": wrist, "joints": joints}]})
}

/// A `sinew serve` ([`sinew_lab::live::serve`]) running on a thread of its own for a test:
/// listening on a free loopback port, its outputs sent to a socket of the test's.
pub struct LoopbackServer {
    /// The server's thread; joined, its report.
    pub server: std::thread::JoinHandle<Result<sinew_lab::live::ServeReport, sinew_lab::LabError>>,
    /// Where the server's outputs arrive (read timeout as asked).
    pub outputs: std::net::UdpSocket,
    /// Where the server listens.
    pub listen: std::net::SocketAddr,
    /// The server's recordings.
    pub out: std::path::PathBuf,
}

impl LoopbackServer {
    /// Serves `model` with the configuration `configure` makes of the defaults (outputs at
    /// 50 Hz to the test's socket, whose reads time out after `read_timeout`), recording into
    /// a temporary folder named after `name`; returns after 300 ms, the time the server takes
    /// to build its simulation (and its room).
    pub fn start(model: &Model, name: &str, read_timeout: std::time::Duration, configure: impl FnOnce(&mut sinew_lab::live::ServeConfig)) -> LoopbackServer {
        use std::net::UdpSocket;
        let outputs = UdpSocket::bind("127.0.0.1:0").unwrap();
        outputs.set_read_timeout(Some(read_timeout)).unwrap();
        let listen = UdpSocket::bind("127.0.0.1:0").unwrap().local_addr().unwrap(); // a free port
        let mut config = sinew_lab::live::ServeConfig {
            send_rate: 50.0,
            ..sinew_lab::live::ServeConfig::new(listen.to_string(), outputs.local_addr().unwrap().to_string())
        };
        configure(&mut config);
        let out = std::env::temp_dir().join(format!("sinew-live-{name}-{}", std::process::id()));
        let (server_model, server_out) = (model.clone(), out.clone());
        let server = std::thread::spawn(move || sinew_lab::live::serve(&server_model, &config, &server_out, &std::sync::atomic::AtomicBool::new(false)));
        std::thread::sleep(std::time::Duration::from_millis(300));
        LoopbackServer { server, outputs, listen, out }
    }

    /// A socket that sends to the server.
    pub fn sender(&self) -> std::net::UdpSocket {
        let sender = std::net::UdpSocket::bind("127.0.0.1:0").unwrap();
        sender.connect(self.listen).unwrap();
        sender
    }
}
