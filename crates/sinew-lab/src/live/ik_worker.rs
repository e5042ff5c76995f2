//! The IK off the 1 kHz thread: a worker thread owns the [`ArmTracker`] and solves the newest
//! body frame and the newest hand frame handed to it; the tick loop hands frames over and
//! picks solutions up without ever waiting for a solve.
//!
//! Newest wins: a frame handed over while an older one of the same kind (body, hand) is still
//! waiting replaces it, and [`IkWorker::submit`] says so (the loop counts it as superseded).
//! Of the two kinds waiting, the one that arrived first is solved first (a hand is kept for
//! the body frames after it, see `sinew_ik::ArmTracker`). Solves start at least
//! [`MIN_SOLVE_INTERVAL`] apart, so that a flood of frames takes at most part of a core from
//! the tick loop (the newest frame waits, the rest are superseded). Every frame handed over ends as
//! superseded, as an [`Outcome`], or — at the end of a session — counted by
//! [`IkWorker::finish`] as unfinished.

use sinew_ik::ArmTracker;
use sinew_input::{LeapFrame, SkeletonFrame};
use std::sync::mpsc::{channel, Receiver, Sender};
use std::sync::{Arc, Condvar, Mutex, MutexGuard};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

/// The shortest time between the starts of two solves: 2 ms (a camera frame every 33 ms and a
/// Leap frame every 8-10 ms leave it idle; a flood is solved at 500 Hz at most, leaving the
/// tick loop the rest of the machine).
pub(crate) const MIN_SOLVE_INTERVAL: Duration = Duration::from_millis(2);

/// A frame for the IK.
pub(crate) enum Job {
    /// A body frame (Kinect or MediaPipe).
    Body {
        /// `"kinect"` or `"mediapipe"`, for messages.
        kind: &'static str,
        /// The sender's frame number.
        frame_id: Option<i64>,
        /// The joints.
        skeleton: Box<SkeletonFrame>,
        /// When its datagram arrived.
        arrival: Instant,
    },
    /// A Leap frame.
    Hand {
        /// The frame.
        leap: Box<LeapFrame>,
        /// When its datagram arrived.
        arrival: Instant,
    },
}

impl Job {
    fn arrival(&self) -> Instant {
        match self {
            Job::Body { arrival, .. } | Job::Hand { arrival, .. } => *arrival,
        }
    }
}

/// A solved (or failed) frame.
pub(crate) enum Outcome {
    /// A body frame (`time`: its device time, s): the free coordinates and whether a hand was
    /// solved with it, or why not.
    Body { kind: &'static str, frame_id: Option<i64>, time: f64, arrival: Instant, result: Result<(Vec<f64>, bool), String> },
    /// A hand frame (`time`: its device time, s): the free coordinates with the wrist
    /// refitted, or why not.
    Hand { frame_id: Option<i64>, time: f64, arrival: Instant, result: Result<Vec<f64>, String> },
}

#[derive(Default)]
struct Slots {
    body: Option<Job>,
    hand: Option<Job>,
    stop: bool,
}

struct Shared {
    slots: Mutex<Slots>,
    wake: Condvar,
}

impl Shared {
    /// The slots (a poisoned lock — a panic in the worker while it held it — still holds
    /// plain data: it is used as it is).
    fn lock(&self) -> MutexGuard<'_, Slots> {
        self.slots.lock().unwrap_or_else(|e| e.into_inner())
    }
}

/// The IK worker thread and its two slots.
pub(crate) struct IkWorker {
    shared: Arc<Shared>,
    /// Jobs not yet in the shared slots because the worker held the lock (body, hand): the
    /// 1 kHz loop never waits for the lock. A worker preempted while holding it would otherwise
    /// hold back the loop's real-time thread for as long as the scheduler keeps the worker
    /// off the CPU (a priority inversion: 20 ms stalls seen under a flood on a busy machine).
    pending: [Option<Job>; 2],
    done: Receiver<Outcome>,
    thread: Option<JoinHandle<()>>,
}

impl IkWorker {
    /// Starts the worker with `tracker`; times given to the tracker are arrivals since `start`.
    pub(crate) fn spawn(tracker: ArmTracker, start: Instant) -> std::io::Result<IkWorker> {
        let shared = Arc::new(Shared { slots: Mutex::new(Slots::default()), wake: Condvar::new() });
        let (send, done) = channel();
        let worker = shared.clone();
        let thread = std::thread::Builder::new().name("sinew-ik".into()).spawn(move || run(&worker, tracker, start, &send))?;
        Ok(IkWorker { shared, pending: [None, None], done, thread: Some(thread) })
    }

    /// Hands `job` over without waiting for the lock (see `pending`). Returns the jobs
    /// replaced before the worker took them up (superseded), `[body, hand]`: a pending job of
    /// the same kind, and jobs in the worker's slots replaced by the hand-over.
    pub(crate) fn submit(&mut self, job: Job) -> [u64; 2] {
        let index = match job {
            Job::Body { .. } => 0,
            Job::Hand { .. } => 1,
        };
        let mut replaced = [0; 2];
        replaced[index] = u64::from(self.pending[index].replace(job).is_some());
        let handed = self.hand_over();
        [replaced[0] + handed[0], replaced[1] + handed[1]]
    }

    /// Moves the pending jobs into the worker's slots if the lock is free now; the untaken
    /// jobs in the slots they replaced, `[body, hand]`. Called by [`IkWorker::submit`] and,
    /// for jobs left pending by a busy lock, every time the loop polls.
    pub(crate) fn hand_over(&mut self) -> [u64; 2] {
        if self.pending.iter().all(Option::is_none) {
            return [0; 2];
        }
        let mut slots = match self.shared.slots.try_lock() {
            Ok(slots) => slots,
            Err(std::sync::TryLockError::Poisoned(p)) => p.into_inner(),
            Err(std::sync::TryLockError::WouldBlock) => return [0; 2],
        };
        let mut replaced = [0; 2];
        if let Some(job) = self.pending[0].take() {
            replaced[0] = u64::from(slots.body.replace(job).is_some());
        }
        if let Some(job) = self.pending[1].take() {
            replaced[1] = u64::from(slots.hand.replace(job).is_some());
        }
        drop(slots);
        self.shared.wake.notify_one();
        replaced
    }

    /// The outcomes ready, without waiting.
    pub(crate) fn outcomes(&self) -> impl Iterator<Item = Outcome> + '_ {
        self.done.try_iter()
    }

    /// Stops the worker after the solve in hand (at most one) and returns how many frames
    /// handed over were not applied: still waiting in a slot, or solved but not picked up.
    pub(crate) fn finish(mut self) -> u64 {
        let waiting = {
            let mut slots = self.shared.lock();
            slots.stop = true;
            u64::from(slots.body.take().is_some()) + u64::from(slots.hand.take().is_some()) + self.pending.iter_mut().filter_map(Option::take).count() as u64
        };
        self.shared.wake.notify_one();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join(); // a panic in a solve already ended its outcomes
        }
        waiting + self.done.try_iter().count() as u64
    }
}

impl Drop for IkWorker {
    fn drop(&mut self) {
        self.shared.lock().stop = true;
        self.shared.wake.notify_one();
        if let Some(thread) = self.thread.take() {
            let _ = thread.join();
        }
    }
}

/// The worker's loop: wait for a job, solve it outside the lock, send the outcome.
fn run(shared: &Shared, mut tracker: ArmTracker, start: Instant, done: &Sender<Outcome>) {
    let mut last_start: Option<Instant> = None;
    loop {
        // (Never a zero sleep: that yields the CPU, and on a busy machine the worker would
        // queue behind every other thread for each frame.)
        if let Some(wait) = last_start.map(|t| (t + MIN_SOLVE_INTERVAL).saturating_duration_since(Instant::now())).filter(|w| !w.is_zero()) {
            std::thread::sleep(wait);
        }
        let job = {
            let mut slots = shared.lock();
            loop {
                if slots.stop {
                    return;
                }
                let first = match (&slots.body, &slots.hand) {
                    (Some(b), Some(h)) if h.arrival() < b.arrival() => slots.hand.take(),
                    (Some(_), _) => slots.body.take(),
                    (None, Some(_)) => slots.hand.take(),
                    (None, None) => None,
                };
                match first {
                    Some(job) => break job,
                    None => slots = shared.wake.wait(slots).unwrap_or_else(|e| e.into_inner()),
                }
            }
        };
        last_start = Some(Instant::now());
        let outcome = match job {
            Job::Body { kind, frame_id, skeleton, arrival } => {
                let result = tracker.body(&skeleton, arrival.duration_since(start).as_secs_f64());
                let result = result.map(|t| (t.solution.free, t.hand_time.is_some())).map_err(|e| e.to_string());
                Outcome::Body { kind, frame_id, time: skeleton.time, arrival, result }
            }
            Job::Hand { leap, arrival } => {
                let result = tracker.hand(&leap, arrival.duration_since(start).as_secs_f64());
                Outcome::Hand { frame_id: leap.frame_id, time: leap.time, arrival, result: result.map(|s| s.free).map_err(|e| e.to_string()) }
            }
        };
        if done.send(outcome).is_err() {
            return; // nobody listens any more
        }
    }
}
