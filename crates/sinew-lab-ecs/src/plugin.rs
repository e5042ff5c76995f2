//! The lab's sets and the plugin that puts them into a bevy `App`, shaped like bevy_rapier's.

use crate::components::Room;
use crate::{recorder, systems};
use bevy_app::{App, FixedUpdate, Plugin};
use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{InternedScheduleLabel, ScheduleLabel};
use bevy_time::{Fixed, Time};

/// The lab's system sets, run in this order ([`LabSet::ORDER`]), as bevy_rapier's
/// `PhysicsSet`s.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum LabSet {
    /// Objects and people enter and leave the room: rapier bodies built for new object
    /// components and removed for despawned ones, hand proxies, grasps, starting poses.
    SyncBackend,
    /// One tick: each person's stages (Sense → Ik → Targets → Control → Activation →
    /// MuscleForce → ExternalForce → the skeleton's Step, [`sinew_engine::Stage::ORDER`] as
    /// `sinew_lab::Pipeline` runs them), then the room's rapier step once.
    StepSimulation,
    /// The state back into components: [`crate::PersonStatus`], [`crate::Sensors`], bones'
    /// [`sinew_ecs::BonePose`] (world), [`sinew_ecs::MuscleState`], [`crate::DoorState`];
    /// then a [`crate::Recorder`]'s rows.
    Writeback,
}

impl LabSet {
    /// The sets, in the order they run.
    pub const ORDER: [LabSet; 3] = [LabSet::SyncBackend, LabSet::StepSimulation, LabSet::Writeback];
}

/// Adds the lab's sets, in order, and its systems to `schedule`; each run of the schedule is
/// one tick. The executor is left as it is (the systems are chained).
pub fn add_to_schedule(schedule: &mut Schedule) {
    schedule.configure_sets((LabSet::SyncBackend, LabSet::StepSimulation, LabSet::Writeback).chain());
    schedule.add_systems(
        (systems::remove_objects, systems::enter_people, systems::build_objects, systems::sync_grasps, systems::place_people, recorder::start_recorders)
            .chain()
            .in_set(LabSet::SyncBackend),
    );
    schedule.add_systems(systems::tick.in_set(LabSet::StepSimulation));
    schedule.add_systems((systems::writeback, recorder::record).chain().in_set(LabSet::Writeback));
}

/// The living lab as a bevy plugin: the [`Room`] resource (an empty room stepped every `dt`)
/// and the [`LabSet`]s in a schedule of the app's (`FixedUpdate` unless
/// [`LabPlugin::in_schedule`] names another). It changes neither the app's fixed time step
/// nor any executor unless asked ([`LabPlugin::with_time_step`]).
pub struct LabPlugin {
    dt: f64,
    schedule: InternedScheduleLabel,
    set_time_step: bool,
}

impl Default for LabPlugin {
    /// A 1 ms tick in `FixedUpdate`.
    fn default() -> Self {
        LabPlugin { dt: 0.001, schedule: FixedUpdate.intern(), set_time_step: false }
    }
}

impl LabPlugin {
    /// A room ticking every `dt` seconds (people must tick at the same `dt`).
    pub fn with_dt(mut self, dt: f64) -> LabPlugin {
        self.dt = dt;
        self
    }

    /// Ticks in `schedule` instead of `FixedUpdate`.
    pub fn in_schedule(mut self, schedule: impl ScheduleLabel) -> LabPlugin {
        self.schedule = schedule.intern();
        self
    }

    /// Also sets the app's fixed time step (`Time<Fixed>`) to `dt`, so that `FixedUpdate`
    /// runs the lab in real time.
    pub fn with_time_step(mut self) -> LabPlugin {
        self.set_time_step = true;
        self
    }
}

impl Plugin for LabPlugin {
    fn build(&self, app: &mut App) {
        if self.set_time_step {
            app.insert_resource(Time::<Fixed>::from_seconds(self.dt));
        }
        app.insert_resource(Room::new(self.dt));
        app.edit_schedule(self.schedule, add_to_schedule);
    }
}
