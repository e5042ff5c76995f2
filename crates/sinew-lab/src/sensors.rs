//! Virtual sensors with the article's signals, sampled at the sensors' rate (30 Hz).
//!
//! - Door `<door>.D_c`: door condition, the opening as a fraction of the travel (0 closed, 1
//!   fully open); `<door>.position` (m); `<door>.F_Hx`, `F_Hy`, `F_Hz`: the handle's load cell,
//!   the force the hand applies to the handle (N) in the handle's axes: x along the opening
//!   direction, y up, z = x × y. (The grasp is a point spring, so the cell's torques are zero
//!   and not listed.)
//! - Robot `<robot>.F_x`, `F_y`, `F_z`: the force the hand applies to the robot's handle link
//!   (N, world axes), grasp and contact together; `<robot>.handle_x`, `_y`, `_z`: the handle
//!   link's position (m, world).
//! - Floor mat `<mat>.F_M1` … `F_Mk` (N): the person stands with the feet 0.2 m apart under the
//!   thorax; the vertical load on the feet is the body weight less what the hand carries
//!   (the vertical force objects apply to the hand), shared by the two feet, each foot's share
//!   on the zone under it (zones numbered along z first, then x). While rising from a bed, the
//!   feet carry a quarter of the weight at seat-off growing to all of it standing.
//! - `hand.contact`: the magnitude of rapier's contact force on the hand (N).

use crate::scenario::{LoadedScenario, Object};
use crate::scene::Scene;
use nalgebra::Vector3;

/// What the sensors read from, at one sample.
pub struct SensorFrame<'a> {
    /// The room.
    pub scene: &'a Scene,
    /// Per active grasp: the object's name and the force it applies to the hand (N, world).
    pub grasps: Vec<(&'a str, Vector3<f64>)>,
    /// Contact force on the hand (N, world).
    pub contact: Vector3<f64>,
    /// Thorax position (m, world).
    pub thorax: Vector3<f64>,
    /// Body weight (N).
    pub weight: f64,
    /// Sit-to-stand progress, if rising.
    pub support_progress: Option<f64>,
    /// Everything applied to the hand (N, world).
    pub hand_load: Vector3<f64>,
}

enum Channel {
    Door { name: String },
    Robot { name: String },
    Mat { zones: [usize; 2], size: [f64; 2], centre: [f64; 2] },
    Contact,
}

/// The scenario's sensors.
pub struct SensorSet {
    channels: Vec<Channel>,
    labels: Vec<String>,
}

impl SensorSet {
    /// The sensors of `loaded`'s objects.
    pub fn new(loaded: &LoadedScenario) -> SensorSet {
        let start = loaded.scenario.person.thorax[0].position;
        SensorSet::of(&loaded.scenario.objects, [start[0], start[2]])
    }

    /// The sensors of `objects`, a floor mat without a position centred at `start` (`x`, `z`:
    /// where the person starts).
    pub fn of(objects: &[Object], start: [f64; 2]) -> SensorSet {
        let mut channels = Vec::new();
        let mut labels = Vec::new();
        for object in objects {
            match object {
                Object::Door(d) => {
                    channels.push(Channel::Door { name: d.name.clone() });
                    labels.extend(["D_c", "position", "F_Hx", "F_Hy", "F_Hz"].iter().map(|s| format!("{}.{s}", d.name)));
                }
                Object::Robot(r) => {
                    channels.push(Channel::Robot { name: r.name.clone() });
                    labels.extend(["F_x", "F_y", "F_z", "handle_x", "handle_y", "handle_z"].iter().map(|s| format!("{}.{s}", r.name)));
                }
                Object::FloorMat(m) => {
                    channels.push(Channel::Mat { zones: m.zones, size: m.size, centre: m.position.unwrap_or(start) });
                    labels.extend((1..=m.zones[0] * m.zones[1]).map(|k| format!("{}.F_M{k}", m.name)));
                }
                Object::Bed(_) | Object::Barbell(_) => {}
            }
        }
        channels.push(Channel::Contact);
        labels.push("hand.contact".into());
        SensorSet { channels, labels }
    }

    /// Column names.
    pub fn labels(&self) -> Vec<String> {
        self.labels.clone()
    }

    /// One sample of every channel.
    pub fn read(&self, frame: &SensorFrame) -> Vec<f64> {
        let mut row = Vec::with_capacity(self.labels.len());
        for channel in &self.channels {
            match channel {
                Channel::Door { name } => {
                    // A door that has left the room reads NaN.
                    let Some(door) = frame.scene.doors.iter().find(|d| &d.name == name) else {
                        row.extend([f64::NAN; 5]);
                        continue;
                    };
                    let opening = door.opening(&frame.scene.world);
                    let on_handle: Vector3<f64> = -frame.grasps.iter().filter(|(n, _)| n == name).map(|(_, f)| *f).sum::<Vector3<f64>>();
                    let x = Vector3::from(door.axis);
                    let y = Vector3::y();
                    let z = x.cross(&y);
                    row.extend([opening / door.travel, opening, on_handle.dot(&x), on_handle.dot(&y), on_handle.dot(&z)]);
                }
                Channel::Robot { name } => {
                    let on_handle: Vector3<f64> = -frame.grasps.iter().filter(|(n, _)| n == name).map(|(_, f)| *f).sum::<Vector3<f64>>() - frame.contact;
                    row.extend([on_handle.x, on_handle.y, on_handle.z]);
                    let robot = frame.scene.robots.iter().find(|r| &r.name == name);
                    let link = robot.and_then(|robot| robot.handle_link.as_ref().and_then(|l| robot.robot.links.get(l)));
                    let handle = link.and_then(|&b| frame.scene.world.bodies.get(b)).map(|b| b.translation());
                    let p = handle.unwrap_or(rapier3d_f64::prelude::Vector::splat(f64::NAN));
                    row.extend([p.x, p.y, p.z]);
                }
                Channel::Mat { zones, size, centre } => {
                    let feet_share = frame.support_progress.map_or(1.0, |p| 0.25 + 0.75 * p);
                    let load = (frame.weight * feet_share - frame.hand_load.y).max(0.0);
                    let mut values = vec![0.0; zones[0] * zones[1]];
                    for side in [-0.1, 0.1] {
                        let (fx, fz) = (frame.thorax.x, frame.thorax.z + side);
                        let ix = (((fx - centre[0]) / size[0] + 0.5) * zones[0] as f64).floor();
                        let iz = (((fz - centre[1]) / size[1] + 0.5) * zones[1] as f64).floor();
                        if ix >= 0.0 && iz >= 0.0 && (ix as usize) < zones[0] && (iz as usize) < zones[1] {
                            values[ix as usize * zones[1] + iz as usize] += load / 2.0;
                        }
                    }
                    row.extend(values);
                }
                Channel::Contact => row.push(frame.contact.norm()),
            }
        }
        row
    }
}
