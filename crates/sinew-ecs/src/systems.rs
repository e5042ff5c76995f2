//! The systems sinew runs in its stages.

use crate::components::{AppliedLoad, Bone, BonePose, Muscle, MuscleState, PidControl, SimulationStatus, SinewSimulation};
use bevy_ecs::prelude::*;
use sinew_control::Controller;

/// Whether the simulation may be stepped (no error has stopped it).
pub(crate) fn running(status: Res<SimulationStatus>) -> bool {
    status.error.is_none()
}

/// Control: the length PID writes every muscle's excitation.
pub(crate) fn pid_control(mut control: ResMut<PidControl>, simulation: Res<SinewSimulation>, mut muscles: Query<(&Muscle, &mut MuscleState)>) {
    let sim = &simulation.0;
    let control = &mut *control;
    let mut excitations = sim.excitations().to_vec();
    if control.targets.len() != excitations.len() {
        return; // targets not set yet
    }
    control.pid.excite(sim.muscle_lengths(), &control.targets, sim.options().dt, &mut excitations);
    for (muscle, mut state) in &mut muscles {
        state.excitation = excitations[muscle.index];
    }
}

/// Activation: the muscles' excitations into the simulation, then activation dynamics.
pub(crate) fn activation(mut simulation: ResMut<SinewSimulation>, mut status: ResMut<SimulationStatus>, muscles: Query<(&Muscle, &MuscleState)>) {
    let sim = &mut simulation.0;
    let mut excitations = sim.excitations().to_vec();
    for (muscle, state) in &muscles {
        excitations[muscle.index] = state.excitation;
    }
    if let Err(error) = sim.set_excitations(&excitations) {
        status.error = Some(error.to_string());
        return;
    }
    sim.advance_activations();
}

/// MuscleForce: paths, tensions and their generalized forces.
pub(crate) fn muscle_force(mut simulation: ResMut<SinewSimulation>, mut status: ResMut<SimulationStatus>) {
    if let Err(error) = simulation.0.compute_muscle_forces() {
        status.error = Some(error.to_string());
    }
}

/// ExternalForce: every [`AppliedLoad`] entity's load.
pub(crate) fn external_force(mut simulation: ResMut<SinewSimulation>, mut status: ResMut<SimulationStatus>, loads: Query<&AppliedLoad>) {
    let loads = loads.iter().map(|l| l.0).collect();
    if let Err(error) = simulation.0.set_loads(loads) {
        status.error = Some(error.to_string());
    }
}

/// Step: the skeleton over the tick.
pub(crate) fn step(mut simulation: ResMut<SinewSimulation>, mut status: ResMut<SimulationStatus>) {
    if status.error.is_some() {
        return; // an earlier stage of this tick failed
    }
    match simulation.0.integrate() {
        Ok(()) => status.ticks += 1,
        Err(error) => status.error = Some(error.to_string()),
    }
}

/// Writeback: the new state into the components.
pub(crate) fn writeback(simulation: Res<SinewSimulation>, mut muscles: Query<(&Muscle, &mut MuscleState)>, mut bones: Query<(&Bone, &mut BonePose)>) {
    let sim = &simulation.0;
    for (muscle, mut state) in &mut muscles {
        let m = muscle.index;
        state.activation = sim.activations()[m];
        state.length = sim.muscle_lengths()[m];
        state.speed = sim.muscle_speeds()[m];
        state.force = sim.muscle_forces()[m];
    }
    for (bone, mut pose) in &mut bones {
        pose.0 = sim.body_poses()[bone.index];
    }
}
