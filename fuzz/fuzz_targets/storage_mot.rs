//! Fuzzes the `.mot`/`.sto` reader and its mapping onto MoBL-ARMS (interpolated at a few
//! times): any bytes give a motion or an error, never a panic.
#![no_main]

use libfuzzer_sys::fuzz_target;
use sinew_input::storage::{CoordinateMotion, Storage};
use std::sync::OnceLock;

fuzz_target!(|data: &[u8]| {
    static MODEL: OnceLock<sinew_model::Model> = OnceLock::new();
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(storage) = Storage::parse(text, "fuzz.mot") else { return };
    let model = MODEL.get_or_init(sinew_model::embedded::default_model);
    if let Ok(motion) = CoordinateMotion::from_storage(&storage, model, &[]) {
        let end = motion.times.last().copied().unwrap_or(0.0);
        for index in 0..model.coordinates.len() {
            for t in [-1.0, 0.0, end * 0.5, end, end + 1.0] {
                let _ = motion.value_at(index, t);
            }
        }
    }
});
