//! Fuzzes the C3D reader: any bytes give points and analog channels or an error, never a panic
//! (nor an allocation the file's length does not back).
#![no_main]

use libfuzzer_sys::fuzz_target;
use sinew_input::C3dFile;

fuzz_target!(|data: &[u8]| {
    if let Ok(c3d) = C3dFile::parse(data, "fuzz.c3d") {
        assert_eq!(c3d.positions.len(), c3d.residuals.len());
        assert!(c3d.positions.iter().all(|frame| frame.len() == c3d.markers.len()));
        assert!(c3d.analog.iter().all(|channel| channel.samples.len() == c3d.positions.len() * c3d.analog_per_frame));
        let trc = c3d.to_trc();
        assert_eq!(trc.times.len(), trc.positions.len());
    }
});
