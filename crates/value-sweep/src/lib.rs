//! Test support for the bad-value sweeps of the data-file parsers (docs/robustness.md §3):
//! where the numbers of a TOML text are, so that a test can replace each in turn by `nan`,
//! `inf` or ±1e300 and check that the parser refuses it at its line. A dev-dependency only.
#![forbid(unsafe_code)]

/// Byte ranges and 1-based lines of every number written as a value in `text`
/// (`key = 1.5`, the elements of arrays `key = [1.0, 2.0]`, also of arrays over several
/// lines, and of nested arrays).
pub fn numeric_fields(text: &str) -> Vec<(usize, std::ops::Range<usize>)> {
    let mut out = Vec::new();
    let mut offset = 0;
    // Open brackets of the array value the previous lines left unclosed.
    let mut depth = 0usize;
    for (i, line) in text.split_inclusive('\n').enumerate() {
        let body = line.split('#').next().unwrap_or("");
        // Inside a multi-line array the whole line is value; else what follows `key =`.
        // (A table header `[name]` has no `=` and is outside any array.)
        let from = if depth > 0 {
            Some(0)
        } else {
            body.find('=').map(|eq| eq + 1)
        };
        if let Some(from) = from {
            let mut start = None;
            let mut quote = None;
            for (j, ch) in body.char_indices().skip_while(|&(j, _)| j < from) {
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
                match ch {
                    '[' => depth += 1,
                    ']' => depth = depth.saturating_sub(1),
                    _ => {}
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

#[cfg(test)]
mod tests {
    use super::numeric_fields;

    /// The numbers `numeric_fields` finds, as (line, text).
    fn found(text: &str) -> Vec<(usize, &str)> {
        numeric_fields(text)
            .into_iter()
            .map(|(line, r)| (line, &text[r]))
            .collect()
    }

    #[test]
    fn finds_values_one_line_and_multi_line_arrays() {
        let text = "\
[[CL]]
name = \"flap 2\"   # 3 in a comment
value = -1.5e-3
on = true
breakpoints = [
    [0, 0.5],   # 7
    [1_000, 2],
]
values = [[1.0, 2.0], [3.0, 4.0]]
[next]
k = 5
";
        assert_eq!(
            found(text),
            [
                (3, "-1.5e-3"),
                (6, "0"),
                (6, "0.5"),
                (7, "1_000"),
                (7, "2"),
                (9, "1.0"),
                (9, "2.0"),
                (9, "3.0"),
                (9, "4.0"),
                (11, "5"),
            ]
        );
    }
}
