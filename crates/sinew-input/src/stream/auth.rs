//! Who may drive the person: an allowlist of senders and an optional shared key that signs
//! every datagram with HMAC-SHA256.
//!
//! Wire format of a signed datagram (`crates/sinew-input/STREAMS.md`, "Senders"): the 64
//! lowercase hex digits of `HMAC-SHA256(key, J)`, one space (0x20), then `J`, the JSON text
//! exactly as sent. The MAC covers `J`'s bytes, nothing else: no canonical JSON is needed.

use hmac::{Hmac, KeyInit, Mac};
use sha2::Sha256;
use std::net::{IpAddr, SocketAddr};
use std::path::Path;
use thiserror::Error;

/// The shortest key accepted (bytes): 16 (128 bits).
pub const MIN_KEY_BYTES: usize = 16;

/// Hex digits of a MAC, and the bytes of the prefix (the digits and a space).
const MAC_HEX: usize = 64;

/// Why an allowlist entry or a key cannot be used.
#[derive(Debug, Error, Clone, PartialEq, Eq)]
pub enum AuthError {
    /// An allowlist entry is neither `loopback`, an IP address nor an IP address and port.
    #[error("allow entry \"{0}\": not \"loopback\", an IP address (\"192.168.1.20\") or an address and port (\"192.168.1.20:9000\")")]
    Entry(String),
    /// The key is not hex, or too short.
    #[error("key: {0}")]
    Key(String),
    /// The key file cannot be read.
    #[error("key file {file}: {message}")]
    KeyFile {
        /// The file.
        file: String,
        /// What is wrong.
        message: String,
    },
}

/// One entry of an [`Allowlist`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Allowed {
    /// Any loopback address (127.0.0.0/8, ::1), any port.
    Loopback,
    /// This address, any port.
    Ip(IpAddr),
    /// This address and port.
    Socket(SocketAddr),
}

/// The senders whose datagrams are read; everyone else's are rejected and counted by sender.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Allowlist(pub Vec<Allowed>);

impl Default for Allowlist {
    /// Loopback only.
    fn default() -> Allowlist {
        Allowlist(vec![Allowed::Loopback])
    }
}

impl Allowlist {
    /// Parses entries: `"loopback"`, an IP address (`"192.168.1.20"`, `"::1"`: any port) or a
    /// socket address (`"192.168.1.20:9000"`, `"[::1]:9000"`).
    pub fn parse<S: AsRef<str>>(entries: &[S]) -> Result<Allowlist, AuthError> {
        let entry = |text: &str| {
            let t = text.trim();
            if t.eq_ignore_ascii_case("loopback") {
                Ok(Allowed::Loopback)
            } else if let Ok(ip) = t.parse::<IpAddr>() {
                Ok(Allowed::Ip(ip))
            } else {
                t.parse::<SocketAddr>().map(Allowed::Socket).map_err(|_| AuthError::Entry(text.to_string()))
            }
        };
        entries.iter().map(|e| entry(e.as_ref())).collect::<Result<_, _>>().map(Allowlist)
    }

    /// Whether `sender` may send.
    pub fn allows(&self, sender: SocketAddr) -> bool {
        let ip = canonical(sender.ip());
        self.0.iter().any(|a| match *a {
            Allowed::Loopback => ip.is_loopback(),
            Allowed::Ip(allowed) => canonical(allowed) == ip,
            Allowed::Socket(allowed) => canonical(allowed.ip()) == ip && allowed.port() == sender.port(),
        })
    }

    /// Whether every entry is a loopback address.
    pub fn is_loopback_only(&self) -> bool {
        self.0.iter().all(|a| match *a {
            Allowed::Loopback => true,
            Allowed::Ip(ip) => canonical(ip).is_loopback(),
            Allowed::Socket(s) => canonical(s.ip()).is_loopback(),
        })
    }
}

/// An IPv4-mapped IPv6 address (`::ffff:10.0.0.1`, as a dual-stack socket reports IPv4
/// senders) as the IPv4 address.
fn canonical(ip: IpAddr) -> IpAddr {
    match ip {
        IpAddr::V6(v6) => v6.to_ipv4_mapped().map_or(ip, IpAddr::V4),
        v4 => v4,
    }
}

/// A shared key for HMAC-SHA256 signatures.
#[derive(Clone, PartialEq, Eq)]
pub struct Key(Vec<u8>);

impl std::fmt::Debug for Key {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Key({} bytes)", self.0.len()) // never the key itself
    }
}

impl Key {
    /// A key from its hex digits (at least [`MIN_KEY_BYTES`] bytes; surrounding whitespace
    /// ignored).
    pub fn from_hex(hex: &str) -> Result<Key, AuthError> {
        let bytes = decode_hex(hex.trim()).ok_or_else(|| AuthError::Key("not an even number of hex digits".into()))?;
        if bytes.len() < MIN_KEY_BYTES {
            return Err(AuthError::Key(format!("{} bytes, at least {MIN_KEY_BYTES} needed (32 hex digits)", bytes.len())));
        }
        Ok(Key(bytes))
    }

    /// A key from a file holding its hex digits.
    pub fn read(path: impl AsRef<Path>) -> Result<Key, AuthError> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| AuthError::KeyFile { file: file.clone(), message: e.to_string() })?;
        Key::from_hex(&text).map_err(|e| AuthError::KeyFile { file, message: e.to_string() })
    }

    fn mac(&self) -> Hmac<Sha256> {
        // HMAC takes a key of any length: this cannot fail.
        <Hmac<Sha256> as KeyInit>::new_from_slice(&self.0).expect("HMAC accepts any key length")
    }

    /// `json` signed: the datagram to send (the wire format in the module docs).
    pub fn sign(&self, json: &[u8]) -> Vec<u8> {
        let mut mac = self.mac();
        mac.update(json);
        let tag = mac.finalize().into_bytes();
        let mut out = Vec::with_capacity(MAC_HEX + 1 + json.len());
        for byte in tag.iter() {
            out.extend_from_slice(format!("{byte:02x}").as_bytes());
        }
        out.push(b' ');
        out.extend_from_slice(json);
        out
    }

    /// The JSON of a signed datagram whose MAC is right; `Err` says what is wrong.
    pub fn verify<'a>(&self, datagram: &'a [u8]) -> Result<&'a [u8], &'static str> {
        if datagram.len() <= MAC_HEX || datagram[MAC_HEX] != b' ' {
            return Err("unsigned (no 64-hex-digit HMAC-SHA256 and space before the JSON)");
        }
        let tag = std::str::from_utf8(&datagram[..MAC_HEX]).ok().and_then(decode_hex).ok_or("unsigned (the MAC is not hex)")?;
        let json = &datagram[MAC_HEX + 1..];
        let mut mac = self.mac();
        mac.update(json);
        mac.verify_slice(&tag).map_err(|_| "wrong MAC (another key, or the datagram was altered)")?;
        Ok(json)
    }
}

/// Hex digits (either case) as bytes; `None` when not an even number of hex digits.
fn decode_hex(text: &str) -> Option<Vec<u8>> {
    let digits = text.as_bytes();
    if !digits.len().is_multiple_of(2) {
        return None;
    }
    let value = |c: u8| (c as char).to_digit(16).map(|d| d as u8);
    digits.chunks(2).map(|pair| Some(value(pair[0])? << 4 | value(pair[1])?)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rfc_4231_test_case_2() {
        // RFC 4231 §4.3: key "Jefe", data "what do ya want for nothing?". (The key is below
        // the minimum, so it is built directly here.)
        let key = Key(b"Jefe".to_vec());
        let signed = key.sign(b"what do ya want for nothing?");
        assert_eq!(&signed[..64], b"5bdcc146bf60754e6a042426089575c75a003f089d2739839dec58b964ec3843");
        assert_eq!(key.verify(&signed), Ok(&b"what do ya want for nothing?"[..]));
        let mut altered = signed.clone();
        *altered.last_mut().unwrap() = b'!';
        assert!(key.verify(&altered).is_err());
    }

    #[test]
    fn allowlist_entries() {
        let list = Allowlist::parse(&["loopback", "10.0.0.5", "192.168.1.20:9000"]).unwrap();
        let at = |s: &str| list.allows(s.parse().unwrap());
        assert!(at("127.0.0.3:5") && at("10.0.0.5:1") && at("192.168.1.20:9000") && at("[::ffff:10.0.0.5]:7"));
        assert!(!at("192.168.1.20:9001") && !at("10.0.0.6:1"));
        assert!(Allowlist::parse(&["10.0.0.300"]).is_err());
        assert!(Key::from_hex("00ff").is_err() && Key::from_hex("zz").is_err());
        assert!(Key::from_hex(&"ab".repeat(16)).is_ok());
    }
}
