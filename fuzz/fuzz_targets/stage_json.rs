//! Any stage file text: a gait (whose start state then decodes or errs) or an error.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Ok(g) = cycles::PlannedGait::from_json(text) {
            let _ = g.post_impact(&models::Biped2::default());
        }
    }
});
