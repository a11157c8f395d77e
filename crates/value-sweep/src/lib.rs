//! Test support for the bad-value sweeps of the data-file parsers (docs/robustness.md §3):
//! where the numbers of a TOML text are, so that a test can replace each in turn by `nan`,
//! `inf` or ±1e300 and check that the parser refuses it at its line. A dev-dependency only.
#![forbid(unsafe_code)]

/// Byte ranges and 1-based lines of every number written as a value in `text`
/// (`key = 1.5` and the elements of one-line arrays `key = [1.0, 2.0]`).
pub fn numeric_fields(text: &str) -> Vec<(usize, std::ops::Range<usize>)> {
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
