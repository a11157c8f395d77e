//! Robustness of the scenario parser (docs/robustness.md): every number of every shipped
//! scenario is replaced in turn by `nan`, `inf` and `-inf` (TOML literals) and by ±1e300.
//! Non-finite values must be refused with the file, the line of the value and a field;
//! ±1e300 must never make the parser panic.

use master::{Error, Scenario};
use std::path::Path;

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

#[test]
fn non_finite_literals_are_found_in_arrays_and_inline_tables_but_not_in_strings_or_keys() {
    let file = Path::new("/nonexistent/s.toml");
    let base = "name = \"nan inf\"\ndescription = 'inf'\nstop_time = 1.0\n\
                [step]\nsize = 0.01\n[[fmu]]\nname = \"a\"\npath = \"a.fmu\"\n";
    // Accepted: `nan`/`inf` only inside strings.
    Scenario::parse(base, file).unwrap();
    for (extra, line, key) in [
        ("[fmu.parameters]\n\"x\" = nan\n", 10, "\"x\""),
        ("[fmu.parameters]\ny = { a = 1.0, b = -inf }\n", 10, "b"),
        ("[fmu.parameters]\nz = [\n  1.0,\n  +inf,\n]\n", 12, "z"),
    ] {
        let t = format!("{base}{extra}");
        match Scenario::parse(&t, file) {
            Err(Error::Scenario { location, message }) => {
                assert_eq!(location.line, Some(line), "{extra}: {message}");
                assert_eq!(location.field, key, "{extra}: {message}");
            }
            other => panic!("{extra}: expected a scenario error, got {other:?}"),
        }
    }
}
