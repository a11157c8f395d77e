//! Robustness of the gear data parser (docs/robustness.md): every number of the shipped
//! `gear.toml` is replaced in turn by `nan`, `inf` and `-inf` (TOML literals), and by
//! ±1e300; non-finite values must be refused with the file, the line of the value and a
//! field, never accepted
//! (±1e300 may be refused, by a relation with another field, at that field's line).

use fmu_gear::GearData;

const FILE: &str = "data/aircraft/a320/gear.toml";

#[test]
fn every_number_replaced_by_nan_or_inf_is_refused_with_its_line() {
    let text = fmu_gear::data::A320_GEAR_TOML;
    let fields = numeric_fields(text);
    assert!(fields.len() > 40, "only {} numbers found", fields.len());
    let mut failures = Vec::new();
    let (mut cases, mut refused_huge) = (0, 0);
    for (line, range) in &fields {
        for bad in ["nan", "inf", "-inf", "1.0e300", "-1.0e300"] {
            cases += 1;
            let t = format!("{}{bad}{}", &text[..range.start], &text[range.end..]);
            match GearData::from_toml_str(&t, FILE) {
                Err(e) => {
                    if bad.ends_with("e300") {
                        refused_huge += 1;
                    }
                    // A relation between two fields (min < max) may name either of them.
                    let line_ok = e.line == *line || (bad.ends_with("e300") && e.line > 0);
                    if !line_ok || e.file != FILE || e.field.is_empty() {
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
