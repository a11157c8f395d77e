//! Actuator configuration files (`actuators.toml`): `fmu_actuators::ActuatorConfig::parse`.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let text = fuzzkit::text_input(data);
    if let Err(e) = fmu_actuators::ActuatorConfig::parse(Path::new("fuzz/actuators.toml"), &text) {
        let msg = e.to_string();
        assert!(
            msg.contains("fuzz/actuators.toml"),
            "error does not name the file: {msg}"
        );
    }
});
