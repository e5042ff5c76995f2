//! One stream's clock: which timestamps follow the sender's current clock, which are late, and
//! when a sender whose clock jumped or restarted is followed onto its new clock.
//!
//! The rule (`crates/sinew-input/STREAMS.md`, "Time"), per datagram type, with `t` the
//! datagram's time, `(t₀, a₀)` the time and arrival of the last accepted datagram and `a` this
//! one's arrival (the receiver's monotonic clock):
//! - `|t| > max_time` (1e10 s, 317 years): implausible, rejected ([`Verdict::Implausible`]);
//!   the clock is not touched.
//! - `t₀ < t ≤ t₀ + (a − a₀) + STEP` (`STEP` = 5 s): on the current clock, accepted. A
//!   sender's clock may run ahead of the receiver's by up to 5 s between two datagrams (a pause
//!   is followed seamlessly: its length is on both clocks).
//! - `t₀ − STEP ≤ t ≤ t₀`: late or repeated ([`Verdict::Late`], "out of order" as before).
//! - otherwise: off the current clock ([`Verdict::OffClock`]): a jump ahead or back.
//!
//! Every datagram not accepted (late or off clock) is also offered to up to [`CANDIDATES`]
//! candidate clocks: it extends the one it is consistent with (after that candidate's last
//! time, within its elapsed arrival time + `STEP`), or starts a new one (replacing the oldest).
//! When a candidate holds [`NEW_EPOCH_AFTER`] datagrams — with none accepted on the current
//! clock meanwhile, since every acceptance clears the candidates — it becomes the current clock
//! (a new epoch, [`Verdict::NewEpoch`]) and that datagram is accepted. A sender that restarts
//! loses its first four datagrams on the new clock; one stray timestamp, or any number of
//! unrelated ones, changes nothing.

/// How far (s) a sender's clock may run ahead of the receiver's between two datagrams, and how
/// far back a datagram counts as late rather than off the clock.
pub const STEP: f64 = 5.0;

/// Consistent datagrams off the current clock that start a new epoch (the last of them is
/// accepted).
pub const NEW_EPOCH_AFTER: u32 = 5;

/// Candidate clocks kept at once.
pub const CANDIDATES: usize = 4;

/// What the clock says about one datagram's time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Verdict {
    /// On the current clock: use it.
    Accept,
    /// The datagram started a new epoch (the sender's clock jumped or restarted): use it.
    NewEpoch {
        /// The last accepted time of the old epoch (s).
        previous: f64,
    },
    /// Not after the last accepted time, by at most [`STEP`]: late or repeated.
    Late {
        /// The last accepted time (s).
        last: f64,
    },
    /// Too far ahead of or behind the current clock.
    OffClock {
        /// The last accepted time (s).
        last: f64,
        /// Consistent datagrams on this datagram's candidate clock so far, this one included.
        consistent: u32,
    },
    /// Beyond `max_time` (or not finite).
    Implausible,
}

#[derive(Clone, Copy, Debug)]
struct Point {
    time: f64,
    arrival: f64,
}

impl Point {
    /// Whether `next` follows this point on the same clock.
    fn followed_by(self, next: Point) -> bool {
        next.time > self.time && next.time - self.time <= (next.arrival - self.arrival).max(0.0) + STEP
    }
}

#[derive(Clone, Copy, Debug)]
struct Candidate {
    last: Point,
    count: u32,
}

/// The clock of one datagram type.
#[derive(Clone, Debug)]
pub struct StreamClock {
    max_time: f64,
    last: Option<Point>,
    candidates: Vec<Candidate>,
    epochs: u64,
}

impl StreamClock {
    /// A clock with nothing accepted yet, rejecting `|t| > max_time` (s).
    pub fn new(max_time: f64) -> StreamClock {
        StreamClock { max_time, last: None, candidates: Vec::with_capacity(CANDIDATES), epochs: 0 }
    }

    /// New epochs started (clock jumps or restarts followed).
    pub fn epochs(&self) -> u64 {
        self.epochs
    }

    /// The last accepted time (s).
    pub fn last(&self) -> Option<f64> {
        self.last.map(|p| p.time)
    }

    /// Judges a datagram at sender time `time` (s) that arrived at `arrival` (s, any monotonic
    /// origin), and records it.
    pub fn check(&mut self, time: f64, arrival: f64) -> Verdict {
        if !time.is_finite() || time.abs() > self.max_time {
            return Verdict::Implausible;
        }
        let point = Point { time, arrival };
        let Some(last) = self.last else {
            self.last = Some(point);
            return Verdict::Accept;
        };
        if last.followed_by(point) {
            self.last = Some(point);
            self.candidates.clear();
            return Verdict::Accept;
        }
        let late = time <= last.time && last.time - time <= STEP;
        let consistent = match self.candidates.iter_mut().find(|c| c.last.followed_by(point)) {
            Some(c) => {
                c.last = point;
                c.count += 1;
                c.count
            }
            None => {
                if self.candidates.len() == CANDIDATES {
                    self.candidates.remove(0);
                }
                self.candidates.push(Candidate { last: point, count: 1 });
                1
            }
        };
        if consistent >= NEW_EPOCH_AFTER {
            self.last = Some(point);
            self.candidates.clear();
            self.epochs += 1;
            return Verdict::NewEpoch { previous: last.time };
        }
        if late {
            Verdict::Late { last: last.time }
        } else {
            Verdict::OffClock { last: last.time, consistent }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(clock: &mut StreamClock, times: impl IntoIterator<Item = (f64, f64)>) -> Vec<Verdict> {
        times.into_iter().map(|(t, a)| clock.check(t, a)).collect()
    }

    #[test]
    fn a_stray_timestamp_changes_nothing() {
        let mut clock = StreamClock::new(1e10);
        let frames = (0..10).map(|k| (k as f64 / 30.0, k as f64 / 30.0));
        assert!(run(&mut clock, frames).iter().all(|v| *v == Verdict::Accept));
        assert_eq!(clock.check(1e300, 0.34), Verdict::Implausible);
        assert!(matches!(clock.check(1e6, 0.35), Verdict::OffClock { consistent: 1, .. }));
        assert_eq!(clock.check(10.0 / 30.0, 10.0 / 30.0), Verdict::Accept);
        assert_eq!(clock.epochs(), 0);
    }

    #[test]
    fn a_restart_is_followed_after_five_frames() {
        let mut clock = StreamClock::new(1e10);
        for k in 0..90 {
            assert_eq!(clock.check(k as f64 / 30.0, k as f64 / 30.0), Verdict::Accept);
        }
        // The sender's clock restarts from 0 at arrival 3 s: 0 s is 2.97 s behind (late).
        let verdicts = run(&mut clock, (0..6).map(|k| (k as f64 / 30.0, 3.0 + k as f64 / 30.0)));
        assert!(matches!(verdicts[0], Verdict::Late { .. }));
        assert!(matches!(verdicts[3], Verdict::Late { .. }));
        assert!(matches!(verdicts[4], Verdict::NewEpoch { .. }), "{verdicts:?}");
        assert_eq!(verdicts[5], Verdict::Accept);
        assert_eq!(clock.epochs(), 1);
    }

    #[test]
    fn a_pause_is_followed_and_a_jump_is_not() {
        let mut clock = StreamClock::new(1e10);
        clock.check(1.0, 1.0);
        assert_eq!(clock.check(61.0, 60.5), Verdict::Accept); // a minute's pause on both clocks
        assert!(matches!(clock.check(80.0, 60.6), Verdict::OffClock { .. }));
        assert!(matches!(clock.check(50.0, 60.7), Verdict::OffClock { .. }));
        assert!(matches!(clock.check(59.0, 60.7), Verdict::Late { .. }));
    }
}
