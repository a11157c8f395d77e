//! Master scenario files: `master::Scenario::parse`.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let text = fuzzkit::text_input(data);
    let _ = master::Scenario::parse(&text, Path::new("/nonexistent/fuzz/scenario.toml"));
});
