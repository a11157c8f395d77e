//! The FMI 2.0 call surface of `fmu_fcs::FlightControl`: random call sequences with random arguments.
#![no_main]
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let res = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    fuzzkit::fmi::drive::<fmu_fcs::FlightControl>(data, &res);
});
