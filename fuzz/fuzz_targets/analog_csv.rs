//! Fuzzes the analog CSV reader and the EMG chain on what it reads (band-pass, 75 ms moving
//! average, normalisation, on/off): any bytes give channels or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sinew_emg::{detect, envelope, normalise, AnalogRecording, Normalisation, OnOffRule, Processing};

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    let Ok(recording) = AnalogRecording::parse(&text, "fuzz.csv") else { return };
    for channel in &recording.channels {
        let Ok(env) = envelope(&channel.samples, channel.rate, &Processing::moving_average(0.075)) else { continue };
        let Ok(normalised) = normalise(&env, Normalisation::TrialMax) else { continue };
        let _ = detect(&normalised, &channel.times(), &OnOffRule::default());
    }
});
