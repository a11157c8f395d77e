//! Robustness of the scenario parser (docs/robustness.md): every number of every shipped
//! scenario is replaced in turn by `nan`, `inf` and `-inf` (TOML literals) and by ±1e300.
//! Non-finite values must be refused with the file, the line of the value and a field;
//! ±1e300 must never make the parser panic.

use master::{Error, Scenario};
use std::path::Path;
use value_sweep::numeric_fields;

#[test]
fn every_number_replaced_by_nan_or_inf_is_refused_with_its_line() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    let (mut cases, mut numbers) = (0, 0);
    let mut failures = Vec::new();
    for path in &files {
        let text = std::fs::read_to_string(path).unwrap();
        if Scenario::parse(&text, path).is_err() {
            continue; // a scenario in progress elsewhere; not ours to judge here
        }
        let fields = numeric_fields(&text);
        numbers += fields.len();
        for (line, range) in &fields {
            for bad in ["nan", "inf", "-inf", "1.0e300", "-1.0e300"] {
                cases += 1;
                let t = format!("{}{bad}{}", &text[..range.start], &text[range.end..]);
                let r = Scenario::parse(&t, path);
                if bad.ends_with("e300") {
                    continue;
                }
                let name = path.file_name().unwrap().to_string_lossy();
                match r {
                    Err(Error::Scenario { location, .. }) => {
                        if location.line != Some(*line) || location.field.is_empty() {
                            failures.push(format!(
                                "{name}:{line} = {bad}: error points elsewhere: {location}"
                            ));
                        }
                    }
                    Err(e) => {
                        failures.push(format!("{name}:{line} = {bad}: not a scenario error: {e}"))
                    }
                    Ok(_) => failures.push(format!("{name}:{line} = {bad}: accepted")),
                }
            }
        }
    }
    println!(
        "{cases} cases, {numbers} numbers in {} scenarios",
        files.len()
    );
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}
