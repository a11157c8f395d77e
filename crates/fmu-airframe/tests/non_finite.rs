//! Bad-value sweep of the shipped aircraft data folders (docs/robustness.md §3): every
//! number written as a value in every shipped aircraft file is replaced in turn by the TOML
//! literals `nan`, `inf` and `-inf` and by ±1e300; each must be refused with the line of the
//! value.

use std::path::Path;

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
    assert!(
        cases > 500,
        "only {cases} cases: the sweep lost its numbers"
    );
    assert!(findings.is_empty(), "{}", findings.join("\n"));
}

/// Byte ranges and 1-based lines of every number written as a value in `text`
/// (`key = 1.5` and the elements of one-line arrays `key = [1.0, 2.0]`).
fn numeric_fields(text: &str) -> Vec<(usize, std::ops::Range<usize>)> {
    let mut out = Vec::new();
    let mut offset = 0;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let body = line.split('#').next().unwrap_or("");
        if let Some(eq) = body.find('=') {
            let mut start = None;
            let mut quote = None;
            for (j, ch) in body.char_indices().skip(eq + 1) {
                // Skip the contents of strings.
                if let Some(q) = quote {
                    if ch == q {
                        quote = None;
                    }
                    continue;
                }
                if ch == '"' || ch == '\'' {
                    quote = Some(ch);
                    start = None;
                    continue;
                }
                let part_of_number =
                    ch.is_ascii_alphanumeric() || matches!(ch, '.' | '-' | '+' | '_');
                match (start, part_of_number) {
                    (None, true) => start = Some(j),
                    (Some(s), false) => {
                        push_number(&mut out, i + 1, offset, body, s, j);
                        start = None;
                    }
                    _ => {}
                }
            }
            if let Some(s) = start {
                push_number(&mut out, i + 1, offset, body, s, body.len());
            }
        }
        offset += line.len();
    }
    out
}

fn push_number(
    out: &mut Vec<(usize, std::ops::Range<usize>)>,
    line: usize,
    offset: usize,
    body: &str,
    s: usize,
    e: usize,
) {
    let tok = body[s..e].replace('_', "");
    // Numbers only, not booleans, words or strings.
    if tok.parse::<f64>().is_ok()
        && tok
            .chars()
            .next()
            .is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '+' || c == '.')
    {
        out.push((line, offset + s..offset + e));
    }
}
