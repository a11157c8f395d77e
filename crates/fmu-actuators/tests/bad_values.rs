//! Robustness of the actuator data parser (docs/robustness.md): every number of the
//! shipped `actuators.toml` is replaced in turn by `nan`, `inf` and `-inf` (TOML literals),
//! and by ±1e300; non-finite values must be refused with the file, the line of the value
//! and a field, never accepted
//! (±1e300 may be refused, by a relation with another field, at that field's line).

use fmu_actuators::ActuatorConfig;
use std::path::Path;
use value_sweep::numeric_fields;

#[test]
fn every_number_replaced_by_nan_or_inf_is_refused_with_its_line() {
    let path = ActuatorConfig::default_path();
    let text = std::fs::read_to_string(&path).unwrap();
    let file = Path::new("actuators.toml");
    let fields = numeric_fields(&text);
    assert!(fields.len() > 20, "only {} numbers found", fields.len());
    let mut failures = Vec::new();
    let (mut cases, mut refused_huge) = (0, 0);
    for (line, range) in &fields {
        for bad in ["nan", "inf", "-inf", "1.0e300", "-1.0e300"] {
            cases += 1;
            let t = format!("{}{bad}{}", &text[..range.start], &text[range.end..]);
            match ActuatorConfig::parse(file, &t) {
                Err(e) => {
                    if bad.ends_with("e300") {
                        refused_huge += 1;
                    }
                    // A relation between two fields (min < max) may name either of them.
                    let line_ok = e.line == *line || (bad.ends_with("e300") && e.line > 0);
                    if !line_ok || e.file != file || e.field.is_empty() {
                        failures.push(format!("line {line} = {bad}: error points elsewhere: {e}"));
                    }
                }
                Ok(_) if !bad.ends_with("e300") => {
                    failures.push(format!("line {line} = {bad}: accepted"));
                }
                Ok(_) => {}
            }
        }
    }
    println!(
        "{cases} cases, {} numbers, ±1e300 refused in {refused_huge} cases",
        fields.len()
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
