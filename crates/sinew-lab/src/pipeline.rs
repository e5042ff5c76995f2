//! The one tick, defined once: every driver (`sinew run`, `sinew track`, the live mode, the
//! step-response experiment, the viewer) runs a [`Pipeline`] through [`Pipeline::tick`].
//!
//! A tick runs [`sinew_engine::Stage::ORDER`]:
//! 1. **Sense, Ik, Targets** — the [`TargetSource`] gives the tick's [`TargetFrame`] (a motion's
//!    30 Hz frames, a stream's newest pose through the IK, a script's ramp), with target
//!    musculotendon lengths when the controller reads them, checked by a [`TargetGuard`]
//!    (non-finite frames replaced by the last good one, poses clamped to the ranges; counted);
//! 2. **Control** — the person's [`MuscleController`] (chosen once, [`ControllerChoice`]) sets
//!    the excitations;
//! 3. **Activation, MuscleForce, ExternalForce, Step** — [`Lab::step`]: the engine's activation
//!    and muscle forces, the room's loads on the hand (grasp springs, contacts, replayed or
//!    streamed forces, a push), the skeleton's step, then the room's rapier step;
//! 4. **Writeback** — the caller reads the results ([`Pipeline::lab`]): sensors, recordings,
//!    outputs, an observer.

use crate::lab::Lab;
use crate::motion::TargetLengths;
#[allow(unused_imports)] // named in the docs
use crate::person::{step_room, Person};
use crate::scene::Scene;
use crate::LabError;
use sinew_engine::{ControllerChoice, MuscleController, TargetFrame, TargetGuard};

/// Where a tick's targets come from (the Sense, Ik and Targets stages).
pub trait TargetSource {
    /// The target state for the tick that starts now (`lab`'s time) into `frame`: pose,
    /// speeds and accelerations of the free coordinates, and, when `lengths` is given (the
    /// controller reads target lengths), each muscle's target length from it.
    fn targets(&mut self, lab: &Lab, lengths: Option<&mut TargetLengths>, frame: &mut TargetFrame) -> Result<(), LabError>;
}

/// A person in a room with their controller: what one tick needs besides the targets.
pub struct Pipeline {
    lab: Lab,
    controller: Box<dyn MuscleController>,
    lengths: Option<TargetLengths>,
    frame: TargetFrame,
    guard: TargetGuard,
    excitations: Vec<f64>,
}

impl Pipeline {
    /// `lab`'s person driven by the controller `choice` builds (the scenario's relaxed muscles
    /// taken out of its hands).
    pub fn new(lab: Lab, choice: &ControllerChoice) -> Pipeline {
        let mut controller = choice.build(lab.simulation());
        controller.set_relaxed(lab.relaxed_muscles());
        Pipeline::with_controller(lab, controller)
    }

    /// `lab`'s person driven by `controller`.
    pub fn with_controller(lab: Lab, controller: Box<dyn MuscleController>) -> Pipeline {
        let n = lab.simulation().muscle_names().len();
        let lengths = controller.needs_lengths().then(|| TargetLengths::new(lab.simulation()));
        let frame = TargetFrame::still(lab.simulation().coordinates());
        let guard = TargetGuard::new(lab.simulation().coordinate_ranges());
        Pipeline { lab, controller, lengths, frame, guard, excitations: vec![0.0; n] }
    }

    /// One tick: targets, control, and [`Lab::step`]. A diverged engine gives
    /// `LabError::Simulation(SimulationError::Diverged { .. })`, the arm at its last good state.
    pub fn tick(&mut self, source: &mut dyn TargetSource) -> Result<(), LabError> {
        self.targets_and_control(source)?;
        self.lab.step(&self.excitations)
    }

    /// The person's part of a tick in a room shared with others (`room`, the ECS's): targets,
    /// control and [`Person::act`], the room as `room` has it (lent to the person's [`Lab`]
    /// for the call). Once every person in it has acted, [`step_room`] steps the room; with one
    /// person the two make [`Pipeline::tick`].
    pub fn tick_in(&mut self, room: &mut Scene, source: &mut dyn TargetSource) -> Result<(), LabError> {
        std::mem::swap(&mut self.lab.scene, room);
        let result = self.targets_and_control(source).and_then(|()| self.lab.person.act(&mut self.lab.scene, &self.excitations));
        std::mem::swap(&mut self.lab.scene, room);
        result
    }

    /// The room lent to this person's [`Lab`] for `f` (a reading of [`Lab::sensor_frame`] or of
    /// a target source in a shared room).
    pub fn with_room<R>(&mut self, room: &mut Scene, f: impl FnOnce(&mut Lab) -> R) -> R {
        std::mem::swap(&mut self.lab.scene, room);
        let result = f(&mut self.lab);
        std::mem::swap(&mut self.lab.scene, room);
        result
    }

    /// Sense, Ik, Targets and Control.
    fn targets_and_control(&mut self, source: &mut dyn TargetSource) -> Result<(), LabError> {
        source.targets(&self.lab, self.lengths.as_mut(), &mut self.frame)?;
        self.guard.check(&mut self.frame);
        self.controller.excite(self.lab.simulation(), &self.frame, &mut self.excitations);
        Ok(())
    }

    /// The person and the room.
    pub fn lab(&self) -> &Lab {
        &self.lab
    }

    /// The person and the room, to change between ticks (a push, a reset, locks).
    pub fn lab_mut(&mut self) -> &mut Lab {
        &mut self.lab
    }

    /// The controller.
    pub fn controller(&self) -> &dyn MuscleController {
        &*self.controller
    }

    /// The last tick's targets.
    pub fn frame(&self) -> &TargetFrame {
        &self.frame
    }

    /// Starts the controller over (integrals, warm start, residual statistics).
    pub fn reset_controller(&mut self) {
        self.controller.reset();
    }

    /// What the target check repaired so far (counts).
    pub fn target_guard(&self) -> &TargetGuard {
        &self.guard
    }

    /// The target check's warnings (non-finite targets kept out, poses clamped), for a report.
    pub fn target_warnings(&self) -> Vec<String> {
        self.guard.warnings(self.lab.simulation().coordinate_names())
    }
}
