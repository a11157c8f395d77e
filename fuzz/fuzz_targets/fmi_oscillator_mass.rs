//! The FMI 2.0 call surface of `oscillator_mass::OscillatorMass`: random call sequences with random arguments.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let res = Path::new(env!("CARGO_MANIFEST_DIR")).join("../data");
    fuzzkit::fmi::drive::<oscillator_mass::OscillatorMass>(data, &res);
});
