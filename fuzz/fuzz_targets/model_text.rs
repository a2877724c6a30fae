//! Any model text: a derivation or an error at `fuzz.model:line:col`, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Err(e) = model_dsl::Derivation::from_source("fuzz.model", text) {
            assert!(e.to_string().starts_with("fuzz.model:"), "{e}");
        }
    }
});
