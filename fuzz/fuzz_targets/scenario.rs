//! Fuzzes the scenario reader (RON, then the field checks): any bytes give a scenario or an
//! error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = sinew_lab::parse(text, "fuzz.ron", std::env::temp_dir());
    }
});
