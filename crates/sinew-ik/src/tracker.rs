//! Body frames (Kinect) and hand frames (Leap) on one clock, into poses.

use crate::solve::{IkError, IkSolution, IkSolver};
use sinew_input::{LeapFrame, LeapHand, Side, SkeletonFrame};

/// Follows a body tracker and a hand tracker together: each Leap frame's right hand refits the
/// wrist at once ([`IkSolver::solve_hand`]) and is kept; each body frame is solved with the
/// newest kept hand if that is at most [`ArmTracker::hand_max_age`] away from it in time
/// ([`IkSolver::solve_with_hand`]), alone otherwise.
///
/// Times are on one clock, which the caller chooses: the devices' clocks differ, so live
/// input uses arrival times, and recordings a stated offset between the two files (`sinew
/// track --hand`).
pub struct ArmTracker {
    solver: IkSolver,
    /// The largest gap (s) between a body frame and the hand solved with it: 0.05 s by default,
    /// a Kinect frame's period and a half (a hand moves about 1 cm in that time at a brisk
    /// 0.2 m/s; the Leap's 90-120 Hz normally leaves 10 ms at most).
    pub hand_max_age: f64,
    hand: Option<(f64, LeapHand)>,
}

/// A body frame's solution.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackedBody {
    /// The solve.
    pub solution: IkSolution,
    /// The time of the hand solved with it, if one was.
    pub hand_time: Option<f64>,
}

impl ArmTracker {
    /// Tracks with `solver` (give it a hand mapping, [`IkSolver::with_hand_markers`], for hands
    /// to be used).
    pub fn new(solver: IkSolver) -> ArmTracker {
        ArmTracker { solver, hand_max_age: 0.05, hand: None }
    }

    /// The solver.
    pub fn solver(&self) -> &IkSolver {
        &self.solver
    }

    /// The solver, to change its settings.
    pub fn solver_mut(&mut self) -> &mut IkSolver {
        &mut self.solver
    }

    /// A body frame at `time` (s): solved with the newest hand within
    /// [`ArmTracker::hand_max_age`], or alone.
    pub fn body(&mut self, frame: &SkeletonFrame, time: f64) -> Result<TrackedBody, IkError> {
        let hand = self.hand.as_ref().filter(|(t, _)| (time - t).abs() <= self.hand_max_age);
        let hand_time = hand.map(|(t, _)| *t);
        let solution = self.solver.solve_with_hand(frame, hand.map(|(_, h)| h))?;
        Ok(TrackedBody { solution, hand_time })
    }

    /// A Leap frame at `time` (s): its right hand is kept for the next body frames, and the
    /// wrist refitted to it now. A frame without a right hand forgets the kept one
    /// ([`IkError::NoRightHand`]); before any body frame the refit is refused
    /// ([`IkError::NoBodyPose`]) but the hand is kept.
    pub fn hand(&mut self, frame: &LeapFrame, time: f64) -> Result<IkSolution, IkError> {
        let Some(hand) = frame.hands.iter().find(|h| h.side == Side::Right) else {
            self.hand = None;
            return Err(IkError::NoRightHand);
        };
        self.hand = Some((time, hand.clone()));
        self.solver.solve_hand(hand)
    }
}
