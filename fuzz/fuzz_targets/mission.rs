//! Mission files (segments, runways, limits): `fmu_fcs::mission::parse`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = fuzzkit::text_input(data);
    if let Err(e) = fmu_fcs::mission::parse(&text, "fuzz/mission.toml") {
        let msg = e.to_string();
        assert!(
            msg.contains("fuzz/mission.toml"),
            "error does not name the file: {msg}"
        );
    }
});
