//! A still scene: the person of a [`Simulation`] as it stands, no room. Tests render it at
//! rest and at full activation; `sinew-viewer --still` shows the model alone.

use crate::arcs::WrapArcs;
use crate::capture::{self, Placement};
use crate::layout;
use crate::snapshot::{Layout, Snapshot};
use nalgebra::{UnitQuaternion, Vector3};
use sinew_engine::Simulation;
use sinew_model::Model;
use std::path::PathBuf;

/// A fixed layout and snapshot.
pub struct Still {
    /// What is drawn.
    pub layout: Layout,
    /// The scene.
    pub snapshot: Snapshot,
}

impl Still {
    /// The person of `sim` (built on `model`), its thorax at `thorax` (m, world) facing `+x`.
    pub fn of(sim: &Simulation, model: &Model, thorax: [f64; 3], mesh_dirs: &[PathBuf]) -> Still {
        let layout = layout::person(&model.name, model, mesh_dirs, 0.0);
        let snapshot = snapshot(sim, model, thorax);
        Still { layout, snapshot }
    }
}

/// The snapshot of `sim`'s person (built on `model`), thorax at `thorax` (world, m).
pub fn snapshot(sim: &Simulation, model: &Model, thorax: [f64; 3]) -> Snapshot {
    let placement = Placement { thorax: Vector3::from(thorax), heading: UnitQuaternion::identity() };
    let muscles = capture::simulation_muscles(&placement, &WrapArcs::new(model), sim);
    let hand = model.bodies.iter().position(|b| b.name == "hand");
    let hand_point = hand.map(|h| capture::body_point(&placement, &sim.body_poses()[h], &Vector3::from(model.bodies[h].mass_center))).unwrap_or_default();
    Snapshot {
        time: sim.time(),
        ground: placement.ground(),
        bodies: capture::bodies(&placement, sim.body_poses()),
        muscles,
        hand: hand_point,
        ..Snapshot::default()
    }
}
