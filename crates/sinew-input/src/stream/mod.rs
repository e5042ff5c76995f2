//! A live input stream over UDP: one JSON object per datagram, its `"type"` saying what it
//! carries (`kinect`, `mediapipe`, `leap`, `coordinates`, `forces`; formats in
//! `crates/sinew-input/STREAMS.md`).
//!
//! [`UdpSource::poll`] never blocks: it reads every datagram waiting on the socket and returns
//! one result per datagram, in arrival order ([`UdpSource::poll_until`] stops early at a
//! deadline, for a loop that must keep its pace). Nothing is lost silently; every datagram
//! read ends in exactly one of three counters:
//! - [`UdpSource::received`]: accepted, returned as `Ok`;
//! - [`UdpSource::rejected`]: not used, by reason ([`UdpSource::rejections`],
//!   [`RejectReason`]): a sender not on the allowlist, a missing or wrong signature, over the
//!   size limit, not UTF-8, not JSON, unknown type, a field missing or not finite, a number out
//!   of bounds ([`Limits`]), an implausible time, or a time off the stream's clock
//!   ([`clock`]); returned as `Err` naming the problem and the sender;
//! - [`UdpSource::out_of_order`]: readable but late or repeated on its type's clock, returned
//!   as [`StreamError::OutOfOrder`] and not used.
//!
//! Separately, [`UdpSource::dropped`] counts frames that never arrived: a jump in `frame_id`
//! from the last accepted frame of a type (from 7 to 10: 2 dropped). Lost in the network or
//! rejected here, a frame is counted once in `dropped` when a later one shows the gap; a
//! rejected datagram is in `rejected` too, as a datagram. A jump of more than
//! [`MAX_FRAME_GAP`] frames beyond one frame per millisecond of the sender's time since the
//! last one (no tracker runs above 1 kHz) is a renumbering ([`UdpSource::renumbered`]), not a
//! loss. Time order and frame-id gaps are
//! tracked per type, not per sender: one sender per type is expected.

pub mod auth;
pub mod bounds;
pub mod clock;
pub mod follow;
mod message;

pub use auth::{Allowed, Allowlist, AuthError, Key};
pub use bounds::Limits;
pub use follow::BodyFollower;
pub use message::StreamData;

use crate::json::json_message;
use crate::LeapOptions;
use clock::{StreamClock, Verdict};
use serde_json::Value;
use std::collections::BTreeMap;
use std::io::ErrorKind;
use std::net::{IpAddr, SocketAddr, ToSocketAddrs, UdpSocket};
use std::time::Instant;
use thiserror::Error;

/// The longest run of missing frame ids counted as lost, beyond one frame per millisecond of
/// the sender's time since the last frame (no tracker runs above 1 kHz); a longer jump is a
/// renumbering ([`UdpSource::renumbered`]).
pub const MAX_FRAME_GAP: u64 = 1000;

/// The socket receive buffer asked for (bytes): 4 MiB, about a second of a Kinect and a Leap
/// stream together, for when the reader is held up. The system may give less
/// ([`UdpSource::receive_buffer`]).
pub const RECEIVE_BUFFER: usize = 4 << 20;

/// The largest datagram read by default (64 KiB); larger ones are rejected.
pub const MAX_DATAGRAM: usize = 64 * 1024;

/// The kinds of datagram, by their `"type"` field.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum StreamKind {
    /// `"kinect"`: one frame of the Azure Kinect offline_processor JSON.
    Kinect,
    /// `"mediapipe"`: one line of the MediaPipe JSON-lines format.
    MediaPipe,
    /// `"leap"`: one line of the Leap Motion JSON-lines format.
    Leap,
    /// `"coordinates"`: model coordinate values by name.
    Coordinates,
    /// `"forces"`: force-sensor readings by name.
    Forces,
}

impl StreamKind {
    /// Every kind, in a fixed order.
    pub const ALL: [StreamKind; 5] = [StreamKind::Kinect, StreamKind::MediaPipe, StreamKind::Leap, StreamKind::Coordinates, StreamKind::Forces];

    /// The `"type"` string.
    pub fn name(self) -> &'static str {
        ["kinect", "mediapipe", "leap", "coordinates", "forces"][self as usize]
    }
}

/// One accepted datagram.
#[derive(Clone, Debug, PartialEq)]
pub struct StreamFrame {
    /// Who sent it.
    pub sender: SocketAddr,
    /// What it carries.
    pub data: StreamData,
}

/// Why a datagram was not used, or the socket failed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum StreamError {
    /// The socket could not be bound, read or written.
    #[error("UDP {address}: {message}")]
    Io {
        /// The local or peer address concerned.
        address: String,
        /// The system's message.
        message: String,
    },
    /// The datagram is larger than the limit.
    #[error("datagram from {sender}: more than {limit} bytes")]
    Oversized {
        /// Who sent it.
        sender: SocketAddr,
        /// The limit (bytes).
        limit: usize,
    },
    /// The datagram is not UTF-8 text.
    #[error("datagram from {sender}: not UTF-8 (invalid byte at {valid_up_to})")]
    NotUtf8 {
        /// Who sent it.
        sender: SocketAddr,
        /// Bytes of valid UTF-8 before the first invalid one.
        valid_up_to: usize,
    },
    /// The datagram is not one JSON object.
    #[error("datagram from {sender}: column {column}: not JSON: {message}")]
    Json {
        /// Who sent it.
        sender: SocketAddr,
        /// Column (1-based) of the problem.
        column: usize,
        /// What is wrong.
        message: String,
    },
    /// The `"type"` field is missing or unknown.
    #[error("datagram from {sender}: {message}")]
    Type {
        /// Who sent it.
        sender: SocketAddr,
        /// What is wrong.
        message: String,
    },
    /// A field of a datagram of a known type is missing or malformed.
    #[error("{} datagram from {sender}: {place}: {message}", kind.name())]
    Field {
        /// Who sent it.
        sender: SocketAddr,
        /// Its type.
        kind: StreamKind,
        /// Which field (`time`, `bodies[0].joint_positions`, `values.elbow_flexion`, ...).
        place: String,
        /// What is wrong.
        message: String,
    },
    /// The datagram is late or repeated on its type's clock (not after the last accepted
    /// time, by at most [`clock::STEP`]).
    #[error("{} datagram from {sender}: time {time} s is not after the last accepted {last} s: dropped", kind.name())]
    OutOfOrder {
        /// Who sent it.
        sender: SocketAddr,
        /// Its type.
        kind: StreamKind,
        /// Its time (s).
        time: f64,
        /// The last accepted time of that type (s).
        last: f64,
    },
    /// The sender is not on the allowlist.
    #[error("datagram from {sender}: not an allowed sender (serve's `allow`): dropped")]
    NotAllowed {
        /// Who sent it.
        sender: SocketAddr,
    },
    /// A key is set and the datagram's signature is missing or wrong.
    #[error("datagram from {sender}: {message}: dropped")]
    BadMac {
        /// Who sent it.
        sender: SocketAddr,
        /// What is wrong.
        message: &'static str,
    },
    /// A reading or a point is beyond its bound ([`Limits`]).
    #[error("{} datagram from {sender}: {place}: {value} is beyond the bound {limit}: dropped", kind.name())]
    OutOfBounds {
        /// Who sent it.
        sender: SocketAddr,
        /// Its type.
        kind: StreamKind,
        /// Which field (`sensors.fx`, `bodies[0].joint_positions[3]`: for a point, its distance
        /// from its frame's origin).
        place: String,
        /// The value (N, m).
        value: f64,
        /// The bound.
        limit: f64,
    },
    /// The time is beyond [`Limits::max_time`].
    #[error("{} datagram from {sender}: time {time} s is implausible (beyond {limit} s): dropped", kind.name())]
    BadTime {
        /// Who sent it.
        sender: SocketAddr,
        /// Its type.
        kind: StreamKind,
        /// Its time (s).
        time: f64,
        /// The bound (s).
        limit: f64,
    },
    /// The time is off its type's current clock (a jump ahead, or back by more than
    /// [`clock::STEP`]); [`clock::NEW_EPOCH_AFTER`] consistent ones start a new clock.
    #[error("{} datagram from {sender}: time {time} s is off the stream's clock (last accepted {last} s; {consistent} of {} consistent datagrams start a new clock): dropped", kind.name(), clock::NEW_EPOCH_AFTER)]
    OffClock {
        /// Who sent it.
        sender: SocketAddr,
        /// Its type.
        kind: StreamKind,
        /// Its time (s).
        time: f64,
        /// The last accepted time of that type (s).
        last: f64,
        /// Consistent datagrams on its candidate clock so far, itself included.
        consistent: u32,
    },
}

/// Why a datagram was rejected: one counter each ([`UdpSource::rejections`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum RejectReason {
    /// The sender is not on the allowlist.
    NotAllowed,
    /// A key is set and the signature is missing or wrong.
    BadMac,
    /// Over the size limit.
    Oversized,
    /// Not UTF-8.
    NotUtf8,
    /// Not one JSON object.
    Json,
    /// No or an unknown `"type"`.
    Type,
    /// A field missing or malformed.
    Field,
    /// A number beyond its bound.
    OutOfBounds,
    /// An implausible time.
    BadTime,
    /// A time off the stream's clock.
    OffClock,
}

impl RejectReason {
    /// Every reason, in a fixed order.
    pub const ALL: [RejectReason; 10] = [
        RejectReason::NotAllowed,
        RejectReason::BadMac,
        RejectReason::Oversized,
        RejectReason::NotUtf8,
        RejectReason::Json,
        RejectReason::Type,
        RejectReason::Field,
        RejectReason::OutOfBounds,
        RejectReason::BadTime,
        RejectReason::OffClock,
    ];

    /// A short name, for reports (`not_allowed`, `bad_mac`, `oversized`, `not_utf8`, `json`,
    /// `type`, `field`, `out_of_bounds`, `bad_time`, `off_clock`).
    pub fn name(self) -> &'static str {
        ["not_allowed", "bad_mac", "oversized", "not_utf8", "json", "type", "field", "out_of_bounds", "bad_time", "off_clock"][self as usize]
    }
}

impl StreamError {
    /// Why the datagram was rejected (`None` for a socket error and for a late datagram,
    /// counted in [`UdpSource::out_of_order`]).
    pub fn reason(&self) -> Option<RejectReason> {
        Some(match self {
            StreamError::Io { .. } | StreamError::OutOfOrder { .. } => return None,
            StreamError::NotAllowed { .. } => RejectReason::NotAllowed,
            StreamError::BadMac { .. } => RejectReason::BadMac,
            StreamError::Oversized { .. } => RejectReason::Oversized,
            StreamError::NotUtf8 { .. } => RejectReason::NotUtf8,
            StreamError::Json { .. } => RejectReason::Json,
            StreamError::Type { .. } => RejectReason::Type,
            StreamError::Field { .. } => RejectReason::Field,
            StreamError::OutOfBounds { .. } => RejectReason::OutOfBounds,
            StreamError::BadTime { .. } => RejectReason::BadTime,
            StreamError::OffClock { .. } => RejectReason::OffClock,
        })
    }
}

/// Distinct refused senders counted one by one; the rest are counted together.
pub const REFUSED_SENDERS_KEPT: usize = 64;

/// A non-blocking UDP receiver of input datagrams.
#[derive(Debug)]
pub struct UdpSource {
    socket: UdpSocket,
    start: Instant,
    buffer: Vec<u8>,
    limit: usize,
    limits: Limits,
    allow: Allowlist,
    key: Option<Key>,
    follower: BodyFollower,
    leap: LeapOptions,
    clocks: [StreamClock; 5],
    last_id: [Option<(i64, f64)>; 5],
    received: u64,
    rejections: [u64; 10],
    out_of_order: u64,
    dropped: u64,
    renumbered: u64,
    refused: BTreeMap<IpAddr, u64>,
    refused_others: u64,
    discarded: u64,
}

fn io(address: impl std::fmt::Display, e: std::io::Error) -> StreamError {
    StreamError::Io { address: address.to_string(), message: e.to_string() }
}

impl UdpSource {
    /// Binds a non-blocking socket to `addr` (`"127.0.0.1:9870"`, `"127.0.0.1:0"` for any
    /// free port). Only loopback senders are allowed until [`UdpSource::set_allowlist`].
    pub fn bind(addr: impl ToSocketAddrs + std::fmt::Debug) -> Result<UdpSource, StreamError> {
        let name = format!("{addr:?}").trim_matches('"').to_string();
        let socket = UdpSocket::bind(&addr).map_err(|e| io(&name, e))?;
        socket.set_nonblocking(true).map_err(|e| io(&name, e))?;
        // Room for a burst while the reader is busy (the system caps it: Linux's
        // net.core.rmem_max); a smaller buffer than asked is no error.
        let _ = socket2::SockRef::from(&socket).set_recv_buffer_size(RECEIVE_BUFFER);
        let limits = Limits::default();
        Ok(UdpSource {
            socket,
            start: Instant::now(),
            buffer: vec![0; MAX_DATAGRAM + 1],
            limit: MAX_DATAGRAM,
            limits,
            allow: Allowlist::default(),
            key: None,
            follower: BodyFollower::new(None),
            leap: LeapOptions::default(),
            clocks: std::array::from_fn(|_| StreamClock::new(limits.max_time)),
            last_id: [None; 5],
            received: 0,
            rejections: [0; 10],
            out_of_order: 0,
            dropped: 0,
            renumbered: 0,
            refused: BTreeMap::new(),
            refused_others: 0,
            discarded: 0,
        })
    }

    /// Rejects datagrams over `bytes` instead of [`MAX_DATAGRAM`]. (Over IPv4 and IPv6 a UDP
    /// datagram carries at most 65 507 / 65 527 bytes, so the default limit is never reached
    /// on a real network; a smaller one bounds what a sender may cost.)
    pub fn with_max_datagram(mut self, bytes: usize) -> UdpSource {
        self.limit = bytes;
        self.buffer = vec![0; bytes.saturating_add(1)];
        self
    }

    /// Follows the Kinect body `id` only (`None`, the default: by position, the rule of
    /// [`follow`]).
    pub fn follow_body(&mut self, id: Option<i64>) {
        self.follower = BodyFollower::new(id);
    }

    /// How Leap datagrams' points are moved (default: the Leap frame, in metres).
    pub fn set_leap_options(&mut self, options: LeapOptions) {
        self.leap = options;
    }

    /// The bounds datagrams must keep (default [`Limits::default`]); resets the clocks.
    pub fn set_limits(&mut self, limits: Limits) {
        self.limits = limits;
        self.clocks = std::array::from_fn(|_| StreamClock::new(limits.max_time));
    }

    /// Who may send (default: loopback only).
    pub fn set_allowlist(&mut self, allow: Allowlist) {
        self.allow = allow;
    }

    /// Requires every datagram to be signed with `key` (`None`, the default: unsigned).
    pub fn set_key(&mut self, key: Option<Key>) {
        self.key = key;
    }

    /// The address the socket is bound to.
    pub fn local_addr(&self) -> Result<SocketAddr, StreamError> {
        self.socket.local_addr().map_err(|e| io("(bound socket)", e))
    }

    /// Datagrams accepted.
    pub fn received(&self) -> u64 {
        self.received
    }

    /// Datagrams rejected, all reasons together.
    pub fn rejected(&self) -> u64 {
        self.rejections.iter().sum()
    }

    /// Datagrams rejected for `reason`.
    pub fn rejected_for(&self, reason: RejectReason) -> u64 {
        self.rejections[reason as usize]
    }

    /// Every reason with its count (zeros included), in [`RejectReason::ALL`] order.
    pub fn rejections(&self) -> impl Iterator<Item = (RejectReason, u64)> + '_ {
        RejectReason::ALL.into_iter().map(|r| (r, self.rejections[r as usize]))
    }

    /// Datagrams refused as not allowed, by sender address (the first
    /// [`REFUSED_SENDERS_KEPT`] addresses; see [`UdpSource::refused_other_senders`]).
    pub fn refused_senders(&self) -> &BTreeMap<IpAddr, u64> {
        &self.refused
    }

    /// Datagrams refused from senders beyond the first [`REFUSED_SENDERS_KEPT`].
    pub fn refused_other_senders(&self) -> u64 {
        self.refused_others
    }

    /// Readable datagrams dropped as late or repeated on their type's clock.
    pub fn out_of_order(&self) -> u64 {
        self.out_of_order
    }

    /// Frames missing from the `frame_id` sequence of their type.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Jumps in a type's `frame_id` too large to be losses (more than [`MAX_FRAME_GAP`] beyond
    /// one frame per millisecond of sender time): the sender renumbered.
    pub fn renumbered(&self) -> u64 {
        self.renumbered
    }

    /// New clock epochs started (a sender's clock jumped or restarted), all types together.
    pub fn clock_epochs(&self) -> u64 {
        self.clocks.iter().map(StreamClock::epochs).sum()
    }

    /// Kinect bodies acquired: the first followed, and each one after the followed body was
    /// lost.
    pub fn body_acquisitions(&self) -> u64 {
        self.follower.acquisitions()
    }

    /// The socket's receive buffer (bytes) as the system set it (Linux reports twice what it
    /// holds for data: the rest is its bookkeeping).
    pub fn receive_buffer(&self) -> Result<usize, StreamError> {
        socket2::SockRef::from(&self.socket).recv_buffer_size().map_err(|e| io("(bound socket)", e))
    }

    /// Datagrams the operating system dropped before they were read, because the socket's
    /// receive buffer was full (Linux: the `drops` column of `/proc/net/udp` for this socket;
    /// `None` elsewhere or when it cannot be read). These never reach the other counters.
    pub fn kernel_drops(&self) -> Option<u64> {
        let local = self.socket.local_addr().ok()?;
        let (table, address) = match local.ip() {
            IpAddr::V4(ip) => ("/proc/net/udp", format!("{:08X}:{:04X}", u32::from_ne_bytes(ip.octets()), local.port())),
            IpAddr::V6(ip) => {
                let words: String = ip.octets().chunks(4).map(|w| format!("{:08X}", u32::from_ne_bytes([w[0], w[1], w[2], w[3]]))).collect();
                ("/proc/net/udp6", format!("{words}:{:04X}", local.port()))
            }
        };
        let text = std::fs::read_to_string(table).ok()?;
        let line = text.lines().skip(1).find(|l| l.split_whitespace().nth(1) == Some(address.as_str()))?;
        line.split_whitespace().last()?.parse().ok()
    }

    /// Reads every datagram waiting, without blocking: one result per datagram. A socket error
    /// other than "nothing waiting" ends the poll with an [`StreamError::Io`].
    pub fn poll(&mut self) -> Vec<Result<StreamFrame, StreamError>> {
        self.poll_bounded(None)
    }

    /// As [`UdpSource::poll`], but returns once `deadline` has passed (after one datagram at
    /// least), leaving the rest waiting on the socket for the next poll.
    pub fn poll_until(&mut self, deadline: Instant) -> Vec<Result<StreamFrame, StreamError>> {
        self.poll_bounded(Some(deadline))
    }

    /// Reads and discards every datagram waiting (at the end of a session, so that what was
    /// sent but never read is counted, not lost silently), for at most 100 ms; returns how many.
    pub fn discard_waiting(&mut self) -> u64 {
        let start = Instant::now();
        let mut n = 0;
        while start.elapsed() < std::time::Duration::from_millis(100) {
            match self.socket.recv_from(&mut self.buffer) {
                Ok(_) => n += 1,
                Err(e) if e.kind() == ErrorKind::Interrupted => continue,
                Err(_) => break,
            }
        }
        self.discarded += n;
        n
    }

    /// Datagrams discarded unread by [`UdpSource::discard_waiting`].
    pub fn discarded(&self) -> u64 {
        self.discarded
    }

    fn poll_bounded(&mut self, deadline: Option<Instant>) -> Vec<Result<StreamFrame, StreamError>> {
        let mut out = Vec::new();
        loop {
            match self.socket.recv_from(&mut self.buffer) {
                Ok((n, sender)) => {
                    let result = self.accept(n, sender);
                    match &result {
                        Ok(_) => self.received += 1,
                        Err(e) => match e.reason() {
                            Some(reason) => self.rejections[reason as usize] += 1,
                            None => self.out_of_order += 1,
                        },
                    }
                    out.push(result);
                    if deadline.is_some_and(|d| Instant::now() >= d) {
                        break;
                    }
                }
                Err(e) if e.kind() == ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == ErrorKind::Interrupted => continue,
                Err(e) => {
                    out.push(Err(io(self.local_addr().map_or("(bound socket)".into(), |a| a.to_string()), e)));
                    break;
                }
            }
        }
        out
    }

    fn refuse(&mut self, sender: SocketAddr) -> StreamError {
        let ip = sender.ip();
        if let Some(count) = self.refused.get_mut(&ip) {
            *count += 1;
        } else if self.refused.len() < REFUSED_SENDERS_KEPT {
            self.refused.insert(ip, 1);
        } else {
            self.refused_others += 1;
        }
        StreamError::NotAllowed { sender }
    }

    /// Reads the `n` bytes in the buffer from `sender`: the sender, the signature, the text,
    /// the fields, the bounds, the clock; on success updates the frame-id bookkeeping of its
    /// type and, for a Kinect frame, chooses the body.
    fn accept(&mut self, n: usize, sender: SocketAddr) -> Result<StreamFrame, StreamError> {
        let arrival = self.start.elapsed().as_secs_f64();
        if !self.allow.allows(sender) {
            return Err(self.refuse(sender));
        }
        if n > self.limit {
            return Err(StreamError::Oversized { sender, limit: self.limit });
        }
        let bytes = match &self.key {
            Some(key) => key.verify(&self.buffer[..n]).map_err(|message| StreamError::BadMac { sender, message })?,
            None => &self.buffer[..n],
        };
        let text = std::str::from_utf8(bytes).map_err(|e| StreamError::NotUtf8 { sender, valid_up_to: e.valid_up_to() })?;
        let value: Value = serde_json::from_str(text).map_err(|e| StreamError::Json { sender, column: e.column(), message: json_message(text, &e) })?;
        if !value.is_object() {
            return Err(StreamError::Json { sender, column: 1, message: "not a JSON object".into() });
        }
        let kind = message::kind_of(&value).map_err(|message| StreamError::Type { sender, message })?;
        let (mut data, bodies) =
            message::read(kind, &value, &self.leap).map_err(|e| StreamError::Field { sender, kind, place: e.place, message: e.message })?;
        self.limits.check(&data, &bodies).map_err(|o| StreamError::OutOfBounds { sender, kind, place: o.place, value: o.value, limit: o.limit })?;
        let k = kind as usize;
        let time = data.time();
        match self.clocks[k].check(time, arrival) {
            Verdict::Accept => {}
            Verdict::NewEpoch { .. } => self.last_id[k] = None,
            Verdict::Late { last } => return Err(StreamError::OutOfOrder { sender, kind, time, last }),
            Verdict::OffClock { last, consistent } => return Err(StreamError::OffClock { sender, kind, time, last, consistent }),
            Verdict::Implausible => return Err(StreamError::BadTime { sender, kind, time, limit: self.limits.max_time }),
        }
        if let Some(id) = data.frame_id() {
            if let Some((previous, previous_time)) = self.last_id[k].filter(|&(p, _)| id > p) {
                let gap = id.abs_diff(previous) - 1;
                let plausible = MAX_FRAME_GAP as f64 + ((time - previous_time).max(0.0) * 1000.0).ceil();
                if gap as f64 <= plausible {
                    self.dropped = self.dropped.saturating_add(gap);
                } else {
                    self.renumbered += 1;
                }
            }
            self.last_id[k] = Some((id, time));
        }
        if let StreamData::Kinect(frame) = &mut data {
            let chosen = self.follower.choose(&bodies, arrival);
            frame.body = chosen.and_then(|i| bodies.into_iter().nth(i));
        }
        Ok(StreamFrame { sender, data })
    }
}

/// Sends `value` as one datagram on a connected socket (for tests, examples and senders
/// written in Rust).
pub fn send_json(socket: &UdpSocket, value: &Value) -> Result<(), StreamError> {
    send(socket, value, None)
}

/// Sends `value` as one datagram signed with `key` (the wire format of [`auth`]).
pub fn send_signed(socket: &UdpSocket, value: &Value, key: &Key) -> Result<(), StreamError> {
    send(socket, value, Some(key))
}

fn send(socket: &UdpSocket, value: &Value, key: Option<&Key>) -> Result<(), StreamError> {
    let peer = socket.peer_addr().map_or("(unconnected socket)".to_string(), |a| a.to_string());
    let text = serde_json::to_string(value).map_err(|e| StreamError::Io { address: peer.clone(), message: e.to_string() })?;
    let bytes = match key {
        Some(key) => key.sign(text.as_bytes()),
        None => text.into_bytes(),
    };
    socket.send(&bytes).map(|_| ()).map_err(|e| io(peer, e))
}
