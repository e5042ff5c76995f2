//! A live input stream over UDP: one JSON object per datagram, its `"type"` saying what it
//! carries (`kinect`, `mediapipe`, `leap`, `coordinates`, `forces`; formats in
//! `crates/sinew-input/STREAMS.md`).
//!
//! [`UdpSource::poll`] never blocks: it reads every datagram waiting on the socket and returns
//! one result per datagram, in arrival order. Nothing is lost silently; every datagram read
//! ends in exactly one of three counters:
//! - [`UdpSource::received`]: accepted, returned as `Ok`;
//! - [`UdpSource::rejected`]: unreadable (over the size limit, not UTF-8, not JSON, unknown
//!   type, a field missing or not finite), returned as `Err` naming the problem and the sender;
//! - [`UdpSource::out_of_order`]: readable but not newer than the last accepted datagram of its
//!   type (an older or repeated timestamp), returned as [`StreamError::OutOfOrder`] and not
//!   used.
//!
//! Separately, [`UdpSource::dropped`] counts frames that never arrived: a jump in `frame_id`
//! from the last accepted frame of a type (from 7 to 10: 2 dropped). Lost in the network or
//! rejected here, a frame is counted once in `dropped` when a later one shows the gap; a
//! rejected datagram is in `rejected` too, as a datagram. Time order and frame-id gaps are
//! tracked per type, not per sender: one sender per type is expected.

mod message;

pub use message::StreamData;

use crate::json::json_message;
use crate::LeapOptions;
use serde_json::Value;
use std::io::ErrorKind;
use std::net::{SocketAddr, ToSocketAddrs, UdpSocket};
use thiserror::Error;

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
    /// The datagram is not newer than the last accepted one of its type.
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
}

/// A non-blocking UDP receiver of input datagrams.
#[derive(Debug)]
pub struct UdpSource {
    socket: UdpSocket,
    buffer: Vec<u8>,
    limit: usize,
    follow: Option<i64>,
    leap: LeapOptions,
    last_time: [Option<f64>; 5],
    last_id: [Option<i64>; 5],
    received: u64,
    rejected: u64,
    out_of_order: u64,
    dropped: u64,
}

fn io(address: impl std::fmt::Display, e: std::io::Error) -> StreamError {
    StreamError::Io { address: address.to_string(), message: e.to_string() }
}

impl UdpSource {
    /// Binds a non-blocking socket to `addr` (`"0.0.0.0:9870"`, `"127.0.0.1:0"` for any free
    /// port).
    pub fn bind(addr: impl ToSocketAddrs + std::fmt::Debug) -> Result<UdpSource, StreamError> {
        let name = format!("{addr:?}").trim_matches('"').to_string();
        let socket = UdpSocket::bind(&addr).map_err(|e| io(&name, e))?;
        socket.set_nonblocking(true).map_err(|e| io(&name, e))?;
        Ok(UdpSource {
            socket,
            buffer: vec![0; MAX_DATAGRAM + 1],
            limit: MAX_DATAGRAM,
            follow: None,
            leap: LeapOptions::default(),
            last_time: [None; 5],
            last_id: [None; 5],
            received: 0,
            rejected: 0,
            out_of_order: 0,
            dropped: 0,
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

    /// Follows the Kinect body `id` (`None`: the first body seen, then that one).
    pub fn follow_body(&mut self, id: Option<i64>) {
        self.follow = id;
    }

    /// How Leap datagrams' points are moved (default: the Leap frame, in metres).
    pub fn set_leap_options(&mut self, options: LeapOptions) {
        self.leap = options;
    }

    /// The address the socket is bound to.
    pub fn local_addr(&self) -> Result<SocketAddr, StreamError> {
        self.socket.local_addr().map_err(|e| io("(bound socket)", e))
    }

    /// Datagrams accepted.
    pub fn received(&self) -> u64 {
        self.received
    }

    /// Datagrams rejected as unreadable.
    pub fn rejected(&self) -> u64 {
        self.rejected
    }

    /// Readable datagrams dropped for not being newer than the last of their type.
    pub fn out_of_order(&self) -> u64 {
        self.out_of_order
    }

    /// Frames missing from the `frame_id` sequence of their type.
    pub fn dropped(&self) -> u64 {
        self.dropped
    }

    /// Reads every datagram waiting, without blocking: one result per datagram. A socket error
    /// other than "nothing waiting" ends the poll with an [`StreamError::Io`].
    pub fn poll(&mut self) -> Vec<Result<StreamFrame, StreamError>> {
        let mut out = Vec::new();
        loop {
            match self.socket.recv_from(&mut self.buffer) {
                Ok((n, sender)) => {
                    let result = self.accept(n, sender);
                    match &result {
                        Ok(_) => self.received += 1,
                        Err(StreamError::OutOfOrder { .. }) => self.out_of_order += 1,
                        Err(_) => self.rejected += 1,
                    }
                    out.push(result);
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

    /// Reads the `n` bytes in the buffer from `sender`; on success updates the time and
    /// frame-id bookkeeping of its type.
    fn accept(&mut self, n: usize, sender: SocketAddr) -> Result<StreamFrame, StreamError> {
        if n > self.limit {
            return Err(StreamError::Oversized { sender, limit: self.limit });
        }
        let text = std::str::from_utf8(&self.buffer[..n]).map_err(|e| StreamError::NotUtf8 { sender, valid_up_to: e.valid_up_to() })?;
        let value: Value =
            serde_json::from_str(text).map_err(|e| StreamError::Json { sender, column: e.column(), message: json_message(text, &e) })?;
        if !value.is_object() {
            return Err(StreamError::Json { sender, column: 1, message: "not a JSON object".into() });
        }
        let kind = message::kind_of(&value).map_err(|message| StreamError::Type { sender, message })?;
        let data = message::read(kind, &value, self.follow, &self.leap)
            .map_err(|e| StreamError::Field { sender, kind, place: e.place, message: e.message })?;
        let k = kind as usize;
        let time = data.time();
        if let Some(last) = self.last_time[k].filter(|&last| time <= last) {
            return Err(StreamError::OutOfOrder { sender, kind, time, last });
        }
        self.last_time[k] = Some(time);
        if let Some(id) = data.frame_id() {
            if let Some(previous) = self.last_id[k].filter(|&p| id > p) {
                self.dropped = self.dropped.saturating_add(id.abs_diff(previous) - 1);
            }
            self.last_id[k] = Some(id);
        }
        if let StreamData::Kinect(frame) = &data {
            if self.follow.is_none() {
                self.follow = frame.body.as_ref().map(|b| b.body_id);
            }
        }
        Ok(StreamFrame { sender, data })
    }
}

/// Sends `value` as one datagram on a connected socket (for tests, examples and senders
/// written in Rust).
pub fn send_json(socket: &UdpSocket, value: &Value) -> Result<(), StreamError> {
    let peer = socket.peer_addr().map_or("(unconnected socket)".to_string(), |a| a.to_string());
    let text = serde_json::to_string(value).map_err(|e| StreamError::Io { address: peer.clone(), message: e.to_string() })?;
    socket.send(text.as_bytes()).map(|_| ()).map_err(|e| io(peer, e))
}
