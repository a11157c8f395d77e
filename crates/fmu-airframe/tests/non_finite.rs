//! Bad-value sweep of the shipped aircraft data folders (docs/robustness.md §3): every
//! number written as a value in every shipped aircraft file is replaced in turn by the TOML
//! literals `nan`, `inf` and `-inf` and by ±1e300; each must be refused with the line of the
//! value.

use std::path::Path;
use value_sweep::numeric_fields;

#[test]
fn every_non_finite_number_in_the_aircraft_files_is_refused_at_its_line() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/aircraft");
    let tmp = std::env::temp_dir().join(format!("nonfinite-aircraft-{}", std::process::id()));
    let (mut cases, mut findings) = (0, Vec::new());
    let mut dirs: Vec<_> = std::fs::read_dir(&root)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .collect();
    dirs.sort();
    for src in dirs.iter().filter(|d| d.join("geometry.toml").exists()) {
        let ac = src.file_name().unwrap().to_string_lossy().into_owned();
        let dir = tmp.join(&ac);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        for e in std::fs::read_dir(src).unwrap().flatten() {
            if e.path().is_file() {
                std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
            }
        }
        for file in ["geometry.toml", "mass.toml", "engines.toml", "aero.toml"] {
            let Ok(text) = std::fs::read_to_string(src.join(file)) else {
                continue;
            };
            for (line, range) in numeric_fields(&text) {
                for bad in ["nan", "inf", "-inf", "1.0e300", "-1.0e300"] {
                    cases += 1;
                    let t = format!("{}{bad}{}", &text[..range.start], &text[range.end..]);
                    std::fs::write(dir.join(file), t).unwrap();
                    match fmu_airframe::aircraft::Aircraft::load(&dir) {
                        Err(e) if e.line == line => {}
                        Err(e) => findings.push(format!(
                            "{ac}/{file}:{line} = {bad}: error at another line: {e}"
                        )),
                        Ok(_) => findings.push(format!("{ac}/{file}:{line} = {bad}: accepted")),
                    }
                }
            }
            std::fs::write(dir.join(file), &text).unwrap();
        }
    }
    let _ = std::fs::remove_dir_all(&tmp);
    println!(
        "aircraft non-finite sweep: {cases} cases, {} findings",
        findings.len()
    );
    // 6,135 cases on 2026-12-17, when the rows of multi-line tables joined the sweep (only
    // 69 of the about 1,070 numbers of the A320's aero.toml were swept before).
    assert!(
        cases > 6_000,
        "only {cases} cases: the sweep lost its numbers"
    );
    assert!(findings.is_empty(), "{}", findings.join("\n"));
}
