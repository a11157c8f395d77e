//! Bad-value sweep of the FlightControl's mission files (docs/robustness.md): every number
//! of every shipped mission replaced in turn by nan, inf, -inf (TOML literals) and ±1e300.
//! Lives in fuzz/ because fmu-fcs is owned elsewhere; findings are routed through
//! docs/robustness.md. Run: `cargo +nightly test --manifest-path fuzz/Cargo.toml --test sweep_fcs -- --nocapture`.

use std::path::Path;

#[test]
fn sweep_mission_files() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../missions");
    let (mut cases, mut findings) = (0, Vec::new());
    let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().filter_map(|e| e.ok().map(|e| e.path())).collect();
    files.sort();
    for p in files.iter().filter(|p| p.extension().is_some_and(|x| x == "toml")) {
        let name = p.file_name().unwrap().to_string_lossy().into_owned();
        let text = std::fs::read_to_string(p).unwrap();
        for (line, range) in numeric_fields(&text) {
            for bad in ["nan", "inf", "-inf", "1.0e300", "-1.0e300"] {
                cases += 1;
                let t = format!("{}{bad}{}", &text[..range.start], &text[range.end..]);
                match fmu_fcs::mission::parse(&t, &name) {
                    Err(e) if e.line == line || bad.ends_with("e300") => {}
                    Err(e) => findings.push(format!("{name}:{line} = {bad}: error at another line: {e}")),
                    Ok(_) if bad.ends_with("e300") => findings.push(format!("{name}:{line} = {bad}: accepted (physically impossible)")),
                    Ok(_) => findings.push(format!("{name}:{line} = {bad}: ACCEPTED non-finite")),
                }
            }
        }
    }
    let nonfinite = findings.iter().filter(|f| f.contains("ACCEPTED")).count();
    println!("mission sweep: {cases} cases, {} findings ({nonfinite} non-finite accepted)", findings.len());
    for f in &findings {
        println!("  {f}");
    }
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
                let part_of_number = ch.is_ascii_alphanumeric() || matches!(ch, '.' | '-' | '+' | '_');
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
    if tok.parse::<f64>().is_ok() && tok.chars().next().is_some_and(|c| c.is_ascii_digit() || c == '-' || c == '+' || c == '.') {
        out.push((line, offset + s..offset + e));
    }
}

