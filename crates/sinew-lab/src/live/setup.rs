//! Before a session: the configuration checked (a number that would make the session silent or
//! endless is refused), the input socket bound with its allowlist and key, and warnings for a
//! socket reachable beyond this machine.

use super::ServeConfig;
use crate::LabError;
use sinew_input::{Allowlist, Key, UdpSource};
use std::net::SocketAddr;

fn invalid(field: &str, message: impl std::fmt::Display) -> LabError {
    LabError::Config(format!("{field}: {message}"))
}

impl ServeConfig {
    /// Checks the values serde cannot: `send_rate` finite and > 0, `duration` finite and ≥ 0
    /// when given, `hand_max_age` finite and ≥ 0, the controller's gains finite, every `allow`
    /// entry readable, at most one of `key` and `key_file`.
    pub fn validate(&self) -> Result<(), LabError> {
        if !(self.send_rate.is_finite() && self.send_rate > 0.0) {
            return Err(invalid("send_rate", format!("{} Hz: must be a finite number above 0 (at most one output per 1 ms tick is sent)", self.send_rate)));
        }
        if let Some(d) = self.duration.filter(|d| !(d.is_finite() && *d >= 0.0)) {
            return Err(invalid("duration", format!("{d} s: must be a finite number of seconds ≥ 0, or None to run until stopped")));
        }
        if !(self.hand_max_age.is_finite() && self.hand_max_age >= 0.0) {
            return Err(invalid("hand_max_age", format!("{} s: must be finite and ≥ 0", self.hand_max_age)));
        }
        if let Some(spec) = &self.controller {
            let gains: Vec<f64> = match *spec {
                crate::scenario::ControllerSpec::Cmc { kp, kv, .. } => vec![kp, kv],
                crate::scenario::ControllerSpec::LengthPid { kp, ki, kd } => vec![kp, ki, kd],
            };
            if !gains.iter().all(|v| v.is_finite() && *v >= 0.0) {
                return Err(invalid("controller", format!("gains {gains:?} must be finite and not negative")));
            }
            spec.check().map_err(|e| invalid("controller", e))?;
        }
        Allowlist::parse(&self.allow).map_err(|e| invalid("allow", e))?;
        if self.key.is_some() && self.key_file.is_some() {
            return Err(invalid("key", "give key or key_file, not both"));
        }
        Ok(())
    }

    /// The shared key, when one is configured.
    pub fn read_key(&self) -> Result<Option<Key>, LabError> {
        match (&self.key, &self.key_file) {
            (Some(hex), _) => Key::from_hex(hex).map(Some).map_err(|e| invalid("key", e)),
            (None, Some(file)) => Key::read(file).map(Some).map_err(|e| invalid("key_file", e)),
            (None, None) => Ok(None),
        }
    }
}

/// The input socket, bound, with the configured allowlist, key and body; the address it is
/// bound to (the port chosen when `listen` asks for port 0); and warnings for the log.
pub(crate) fn open_source(config: &ServeConfig) -> Result<(UdpSource, SocketAddr, Vec<String>), LabError> {
    config.validate()?;
    let key = config.read_key()?;
    let allow = Allowlist::parse(&config.allow).map_err(|e| invalid("allow", e))?;
    let mut source = UdpSource::bind(config.listen.as_str()).map_err(|e| LabError::Input(e.to_string()))?;
    let bound = source.local_addr().map_err(|e| LabError::Input(e.to_string()))?;
    let mut warnings = Vec::new();
    if !bound.ip().is_loopback() {
        warnings.push(format!(
            "listening on {bound}, beyond loopback: other hosts can reach this port ({}; {})",
            if allow.is_loopback_only() { "their datagrams are refused: only loopback is in `allow`" } else { "the senders in `allow` are read" },
            if key.is_some() {
                "every datagram must be signed with the key"
            } else {
                "no `key`: datagrams are not signed, any allowed address can be spoofed on the network"
            }
        ));
    }
    source.set_allowlist(allow);
    source.set_key(key);
    source.follow_body(config.body_id);
    Ok((source, bound, warnings))
}
