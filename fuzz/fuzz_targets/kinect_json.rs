//! Fuzzes the Azure Kinect recording reader (offline_processor JSON): any bytes give a
//! recording or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = sinew_input::KinectRecording::parse(text, "fuzz.json", None);
    }
});
