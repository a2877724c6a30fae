//! Any plan config text: settings or an error naming the file (with line:col when located).
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        if let Err(e) = planner::PlanConfig::from_toml(text) {
            let at = e.at.clone();
            let shown = e.in_file("fuzz.toml").to_string();
            match at {
                Some(at) => assert!(
                    shown.starts_with(&format!("fuzz.toml:{}:{}:", at.line, at.column)),
                    "{shown}"
                ),
                None => assert!(shown.starts_with("fuzz.toml: "), "{shown}"),
            }
        }
    }
});
