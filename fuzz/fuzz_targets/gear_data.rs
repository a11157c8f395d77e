//! Gear data files (`gear.toml`, format gear-v1): `fmu_gear::GearData::from_toml_str`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = fuzzkit::text_input(data);
    if let Err(e) = fmu_gear::GearData::from_toml_str(&text, "fuzz/gear.toml") {
        let msg = e.to_string();
        assert!(
            msg.contains("fuzz/gear.toml"),
            "error does not name the file: {msg}"
        );
    }
});
