//! Bad-value sweep of the shipped mission files (docs/robustness.md §3): every number of every
//! `missions/*.toml` replaced in turn by `nan`, `inf`, `-inf` (TOML literals) and ±1e300; each
//! must be refused, the non-finite ones at the line of the value.

use std::path::Path;
use value_sweep::numeric_fields;

#[test]
fn every_number_replaced_by_a_bad_value_is_refused() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../missions");
    let (mut cases, mut findings) = (0, Vec::new());
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    files.sort();
    for p in files
        .iter()
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
    {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(p).unwrap();
        for (line, range) in numeric_fields(&text) {
            for bad in ["nan", "inf", "-inf", "1.0e300", "-1.0e300"] {
                cases += 1;
                let t = format!("{}{bad}{}", &text[..range.start], &text[range.end..]);
                match fmu_fcs::mission::parse(&t, &name) {
                    Err(e) if e.line == line || bad.ends_with("e300") => {}
                    Err(e) => {
                        findings.push(format!("{name}:{line} = {bad}: error at another line: {e}"))
                    }
                    Ok(_) => findings.push(format!("{name}:{line} = {bad}: accepted")),
                }
            }
        }
    }
    println!("mission sweep: {cases} cases, {} findings", findings.len());
    assert!(
        cases > 300,
        "only {cases} cases: the sweep lost its numbers"
    );
    assert!(findings.is_empty(), "{}", findings.join("\n"));
}
