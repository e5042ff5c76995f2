//! Replaying a recording of `sinew run` (`runs/<name>/`): the arm from `coordinates.csv`
//! (forward kinematics and the muscle paths recomputed at each recorded pose), muscle states
//! from `muscles.csv`, sensors from `sensors.csv`, the hand's load from `hand_load.csv`.
//!
//! The room is rebuilt from the scenario and moved by what the sensors recorded: a door's
//! panel by `<door>.position`, a robot's links together by its handle's displacement
//! (`<robot>.handle_x/_y/_z`; its joints' own motion is not recorded), a barbell with the hand.

use super::table::Table;
use crate::arcs::WrapArcs;
use crate::capture::{self, MuscleValues, Placement};
use crate::error::ViewerError;
use crate::layout;
use crate::snapshot::{Layout, ObjectKind, Pose, Snapshot};
use nalgebra::{UnitQuaternion, Vector3};
use sinew_lab::motion::thorax_at;
use sinew_lab::scene::Scene;
use sinew_lab::LoadedScenario;
use sinew_model::{KinematicState, Model, Skeleton};
use sinew_path::{PathGeometry, PathSet};
use std::path::{Path, PathBuf};

/// How a room object moves in a replay.
enum Motion {
    Fixed,
    /// Along `axis` by the sensor column's opening (m).
    Door {
        axis: [f32; 3],
        column: usize,
    },
    /// By the handle's displacement from its first sample.
    Robot {
        columns: [usize; 3],
    },
    /// With the hand.
    Barbell,
}

/// A recording opened for replay.
pub struct Replay {
    layout: Layout,
    loaded: LoadedScenario,
    heading: UnitQuaternion<f64>,
    coordinates: Table,
    muscles: Table,
    sensors: Table,
    hand_load: Table,
    skeleton: Skeleton,
    paths: PathSet,
    state: KinematicState,
    geometry: Vec<PathGeometry>,
    /// Column of each free coordinate (model's free order) in `coordinates`.
    free_columns: Vec<usize>,
    /// Per muscle: excitation, activation, force, length columns in `muscles`.
    muscle_columns: Vec<[usize; 4]>,
    base_poses: Vec<Pose>,
    motions: Vec<Motion>,
    hand: usize,
    hand_local: Vector3<f64>,
    arcs: WrapArcs,
}

impl Replay {
    /// Opens the recording in `dir` of scenario `loaded` on `model`, bones drawn with meshes
    /// from `mesh_dirs`.
    pub fn open(loaded: LoadedScenario, model: &Model, dir: &Path, mesh_dirs: &[PathBuf]) -> Result<Replay, ViewerError> {
        let s = &loaded.scenario;
        let coordinates = Table::read(dir, "coordinates")?;
        let muscles = Table::read(dir, "muscles")?;
        let sensors = Table::read(dir, "sensors")?;
        let hand_load = Table::read(dir, "hand_load")?;
        let skeleton = Skeleton::new(model).map_err(|e| ViewerError::Model(e.to_string()))?;
        let paths = PathSet::new(model).map_err(|e| ViewerError::Model(e.to_string()))?;
        let file = |name: &str| dir.join(format!("{name}.csv")).display().to_string();
        let missing = |name: &str, column: &str| ViewerError::Recording {
            file: file(name),
            reason: format!("no column `{column}` (is it a recording of this scenario's model?)"),
        };
        let free_columns = skeleton
            .free_coordinates()
            .iter()
            .map(|&i| {
                let name = &model.coordinates[i].name;
                coordinates.column(name).ok_or_else(|| missing("coordinates", name))
            })
            .collect::<Result<Vec<_>, _>>()?;
        let muscle_columns = model
            .muscles
            .iter()
            .map(|m| {
                let mut columns = [0usize; 4];
                for (slot, quantity) in columns.iter_mut().zip(["excitation", "activation", "force", "length"]) {
                    let label = format!("{}.{quantity}", m.name);
                    *slot = muscles.column(&label).ok_or_else(|| missing("muscles", &label))?;
                }
                Ok(columns)
            })
            .collect::<Result<Vec<_>, ViewerError>>()?;
        let hand =
            model.bodies.iter().position(|b| b.name == "hand").ok_or_else(|| ViewerError::Model(format!("model `{}` has no body named `hand`", s.model)))?;
        let hand_local = Vector3::from(model.bodies[hand].mass_center);
        let heading = UnitQuaternion::from_axis_angle(&Vector3::y_axis(), s.person.heading_deg.to_radians());

        // The room as it starts, and how each object moves.
        let mut state = skeleton.new_state();
        let first: Vec<f64> = free_columns.iter().map(|&c| coordinates.rows[0][c].to_radians()).collect();
        skeleton.update(&first, &mut state);
        let placement = Placement { thorax: Vector3::from(thorax_at(&s.person.thorax, 0.0).0), heading };
        let hand_start = capture::body_point(&placement, &state.poses[hand], &hand_local);
        let hand_start = rapier3d_f64::prelude::Vector::new(hand_start[0] as f64, hand_start[1] as f64, hand_start[2] as f64);
        let scene = Scene::new(&loaded, hand_start, s.dt)?;
        let (objects, handles) = layout::room(&scene);
        let base_poses = layout::room_poses(&scene, &handles);
        let motions = objects
            .iter()
            .map(|o| match o.kind {
                ObjectKind::Door => {
                    let door = scene.doors.iter().find(|d| d.name == o.name);
                    match (door, sensors.column(&format!("{}.position", o.name))) {
                        (Some(d), Some(column)) => Motion::Door { axis: [d.axis.x as f32, d.axis.y as f32, d.axis.z as f32], column },
                        _ => Motion::Fixed,
                    }
                }
                ObjectKind::Robot => {
                    let c = |axis: &str| sensors.column(&format!("{}.handle_{axis}", o.name));
                    match (c("x"), c("y"), c("z")) {
                        (Some(x), Some(y), Some(z)) => Motion::Robot { columns: [x, y, z] },
                        _ => Motion::Fixed,
                    }
                }
                ObjectKind::Barbell => Motion::Barbell,
                ObjectKind::Floor | ObjectKind::Bed => Motion::Fixed,
            })
            .collect();

        let mut layout = layout::person(&s.name, model, mesh_dirs, coordinates.end().max(muscles.end()));
        layout.objects = objects;
        layout.sensor_labels = sensors.labels.clone();
        layout.warnings.extend(scene.warnings.iter().cloned());
        let geometry = vec![PathGeometry::default(); model.muscles.len()];
        Ok(Replay {
            layout,
            loaded,
            heading,
            coordinates,
            muscles,
            sensors,
            hand_load,
            skeleton,
            paths,
            state,
            geometry,
            free_columns,
            muscle_columns,
            base_poses,
            motions,
            hand,
            hand_local,
            arcs: WrapArcs::new(model),
        })
    }

    /// What is drawn.
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// The scene at time `t` (s; clamped to the recording).
    pub fn at(&mut self, t: f64) -> Snapshot {
        let t = t.clamp(0.0, self.layout.duration);
        let q: Vec<f64> = {
            let row = self.coordinates.row_at(t);
            self.free_columns.iter().map(|&c| row[c].to_radians()).collect()
        };
        self.skeleton.update(&q, &mut self.state);
        let placement = Placement { thorax: Vector3::from(thorax_at(&self.loaded.scenario.person.thorax, t).0), heading: self.heading };
        self.paths.evaluate_geometry_all(&self.state, &mut self.geometry, 1);
        let row = self.muscles.row_at(t);
        let muscles = self
            .muscle_columns
            .iter()
            .zip(&self.geometry)
            .map(|(c, g)| {
                capture::muscle(
                    &placement,
                    &self.arcs,
                    &self.state.poses,
                    &g.nodes,
                    MuscleValues { excitation: row[c[0]], activation: row[c[1]], force: row[c[2]], length: row[c[3]] },
                )
            })
            .collect();
        let hand = capture::body_point(&placement, &self.state.poses[self.hand], &self.hand_local);
        let sensors = self.sensors.row_at(t).to_vec();
        let first_sensors = &self.sensors.rows[0];
        let objects = self
            .base_poses
            .iter()
            .zip(&self.motions)
            .map(|(base, motion)| {
                let mut pose = *base;
                match motion {
                    Motion::Fixed => {}
                    Motion::Door { axis, column } => {
                        let opening = sensors[*column] as f32;
                        for (k, a) in axis.iter().enumerate() {
                            pose.translation[k] += a * opening;
                        }
                    }
                    Motion::Robot { columns } => {
                        for k in 0..3 {
                            pose.translation[k] += (sensors[columns[k]] - first_sensors[columns[k]]) as f32;
                        }
                    }
                    Motion::Barbell => pose.translation = hand,
                }
                pose
            })
            .collect();
        let load = self.hand_load.row_at(t);
        Snapshot {
            time: t,
            ground: placement.ground(),
            bodies: capture::bodies(&placement, &self.state.poses),
            muscles,
            objects,
            sensors,
            hand,
            hand_load: [load[0] as f32, load[1] as f32, load[2] as f32],
            push: [0.0; 3],
        }
    }
}
