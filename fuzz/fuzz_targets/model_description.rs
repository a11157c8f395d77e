//! `modelDescription.xml` reader of the master: `master::ModelDescription::parse`.
#![no_main]
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = fuzzkit::text_input(data);
    if let Ok(md) = master::ModelDescription::parse(&text) {
        // Exercise the look-ups on whatever was accepted.
        for v in &md.variables {
            let _ = md.effective_unit(v);
            let _ = md.variable(&v.name);
        }
        let _ = md.similar_names("x", 3);
    }
});
