//! The FMI 2.0 call surface of `fmu_airframe::AirframeFmu`: random call sequences with random arguments.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let res = Path::new(env!("CARGO_MANIFEST_DIR")).join("../data");
    fuzzkit::fmi::drive::<fmu_airframe::AirframeFmu>(data, &res);
});
