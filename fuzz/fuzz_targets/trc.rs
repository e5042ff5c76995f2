//! Fuzzes the `.trc` marker reader: any bytes give markers or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sinew_input::TrcFile;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Ok(trc) = TrcFile::parse(&text, "fuzz.trc") {
        assert_eq!(trc.positions.len(), trc.times.len());
        assert!(trc.positions.iter().all(|frame| frame.len() == trc.markers.len()));
    }
});
