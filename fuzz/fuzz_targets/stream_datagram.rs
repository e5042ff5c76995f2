//! Fuzzes the live input's datagram reading through its public entry: each input is sent as one
//! UDP datagram over loopback to a `UdpSource` and polled (the parsing of `sinew_input::stream`
//! is private to it; this drives it as `sinew serve` does). Any datagram gives a frame or an
//! error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sinew_input::UdpSource;
use std::net::UdpSocket;
use std::sync::{Mutex, OnceLock};

struct Link {
    source: UdpSource,
    sender: UdpSocket,
}

fuzz_target!(|data: &[u8]| {
    static LINK: OnceLock<Mutex<Link>> = OnceLock::new();
    let link = LINK.get_or_init(|| {
        let source = UdpSource::bind("127.0.0.1:0").expect("a loopback port");
        let sender = UdpSocket::bind("127.0.0.1:0").expect("a loopback port");
        sender.connect(source.local_addr().expect("bound")).expect("loopback");
        Mutex::new(Link { source, sender })
    });
    let mut link = link.lock().unwrap_or_else(|e| e.into_inner());
    if data.len() > 65_507 || link.sender.send(data).is_err() {
        return;
    }
    // Loopback delivery is immediate but not synchronous: poll until the datagram is counted.
    let counted = |s: &UdpSource| s.received() + s.rejected() + s.out_of_order();
    let before = counted(&link.source);
    for _ in 0..1000 {
        let _ = link.source.poll();
        if counted(&link.source) > before {
            break;
        }
    }
});
