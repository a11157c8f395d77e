//! Recorded results: the in-memory time series, the CSV writer and the terminal progress line.
#![forbid(unsafe_code)]

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use crate::error::{Error, io_err};

/// Recorded values: one row per recorded time, one column per variable.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct TimeSeries {
    /// Column names (`instance.variable`), without the time column.
    pub columns: Vec<String>,
    /// Recorded times, s.
    pub time: Vec<f64>,
    /// Values, row-major: `data[row * columns.len() + col]`.
    pub data: Vec<f64>,
}

impl TimeSeries {
    /// An empty series with the given columns and room for `rows` rows.
    pub fn with_capacity(columns: Vec<String>, rows: usize) -> TimeSeries {
        let data = Vec::with_capacity(rows * columns.len());
        TimeSeries {
            columns,
            time: Vec::with_capacity(rows),
            data,
        }
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// `true` when nothing was recorded.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// Index of a column.
    pub fn column_index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// A copy of one column.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let c = self.column_index(name)?;
        let n = self.columns.len();
        Some((0..self.len()).map(|r| self.data[r * n + c]).collect())
    }

    /// One row of values.
    pub fn row(&self, row: usize) -> &[f64] {
        let n = self.columns.len();
        &self.data[row * n..(row + 1) * n]
    }

    /// The last recorded value of a column.
    pub fn last(&self, name: &str) -> Option<f64> {
        let c = self.column_index(name)?;
        (!self.is_empty()).then(|| self.row(self.len() - 1)[c])
    }

    /// Appends a row (`values.len()` must equal the number of columns).
    pub fn push(&mut self, time: f64, values: &[f64]) {
        debug_assert_eq!(values.len(), self.columns.len());
        self.time.push(time);
        self.data.extend_from_slice(values);
    }
}

/// Streams rows to `<out>/<scenario>.csv`: a header `time,inst.var,...`, then one line per row
/// with the shortest representation that round-trips (`{}` formatting of `f64`).
pub struct CsvWriter {
    path: PathBuf,
    out: BufWriter<File>,
}

impl CsvWriter {
    /// Creates the file and writes the header.
    pub fn create(path: &Path, columns: &[String]) -> Result<CsvWriter, Error> {
        let file = File::create(path).map_err(io_err(path))?;
        let mut w = CsvWriter {
            path: path.to_path_buf(),
            out: BufWriter::with_capacity(1 << 16, file),
        };
        w.write_header(columns)?;
        Ok(w)
    }

    fn write_header(&mut self, columns: &[String]) -> Result<(), Error> {
        let mut line = String::from("time");
        for c in columns {
            line.push(',');
            line.push_str(&csv_field(c));
        }
        line.push('\n');
        self.out
            .write_all(line.as_bytes())
            .map_err(io_err(&self.path))
    }

    /// Writes one row; no allocation.
    pub fn write_row(&mut self, time: f64, values: &[f64]) -> Result<(), Error> {
        write_row_to(&mut self.out, time, values).map_err(io_err(&self.path))
    }

    /// Flushes buffered rows to disk.
    pub fn flush(&mut self) -> Result<(), Error> {
        self.out.flush().map_err(io_err(&self.path))
    }

    /// The file path.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Writes `time,v1,v2,...\n`, each number as [`write_number`] writes it.
pub fn write_row_to(out: &mut impl Write, time: f64, values: &[f64]) -> std::io::Result<()> {
    let mut digits = zmij::Buffer::new();
    let mut text = [0u8; NUMBER_LEN];
    out.write_all(layout(&mut digits, &mut text, time))?;
    for &v in values {
        out.write_all(b",")?;
        out.write_all(layout(&mut digits, &mut text, v))?;
    }
    out.write_all(b"\n")
}

/// Longest text [`layout`] writes: a sign, then 309 integer digits (`f64::MAX`) or
/// "0." + 323 zeros + 17 digits (the smallest subnormal is 5e-324).
const NUMBER_LEN: usize = 1 + 2 + 323 + 17;

/// Writes `x` as `format!("{x}")` does: the shortest decimal digits that read back to the
/// same `f64`, in positional notation without an exponent ("0.0000001",
/// "1000000000000000000000"), no ".0" on whole numbers, "-0", "NaN", "inf" and "-inf".
/// Where two digit strings of that shortest length read back to `x` (an exact tie), the
/// last digit may differ from std's choice (65 of the 209,872 values of the unit test, most
/// of them random bit patterns); the number read back is the same.
pub fn write_number(out: &mut impl Write, x: f64) -> std::io::Result<()> {
    out.write_all(layout(&mut zmij::Buffer::new(), &mut [0u8; NUMBER_LEN], x))
}

/// [`write_number`]'s text in `text`, from the shortest digits of `x` that `digits` (Żmij)
/// finds; std's own formatter is about three times slower, which a CSV row of 40 numbers
/// per step notices.
fn layout<'a>(digits: &'a mut zmij::Buffer, text: &'a mut [u8; NUMBER_LEN], x: f64) -> &'a [u8] {
    if !x.is_finite() || x == 0.0 {
        return match (x.is_nan(), x.is_sign_negative(), x == 0.0) {
            (true, _, _) => b"NaN",
            (false, false, false) => b"inf",
            (false, true, false) => b"-inf",
            (false, false, true) => b"0",
            (false, true, true) => b"-0",
        };
    }
    // Żmij writes "d.ddd", "ddd.0" or "0.000ddd" for decimal exponents −5 to 15, which
    // is std's text but for the ".0"; else "d.ddde±N" (mantissa and exponent).
    let s = digits.format_finite(x).as_bytes();
    let Some(e) = s.iter().position(|&c| c == b'e') else {
        return s.strip_suffix(b".0").unwrap_or(s);
    };
    let (mantissa, exponent) = (&s[..e], parse_exponent(&s[e + 1..]));
    let mantissa = mantissa.strip_prefix(b"-").unwrap_or(mantissa);
    // The significant digits and the position of the decimal point among them: the value
    // is 0.d1d2d3… × 10^point.
    let mut sig = [0u8; 32];
    let mut n = 0usize;
    let mut point = 0i32;
    let mut seen_point = false;
    for &c in mantissa {
        match c {
            b'.' => seen_point = true,
            b'0' if n == 0 => {
                if seen_point {
                    point -= 1;
                }
            }
            d => {
                sig[n] = d;
                n += 1;
                if !seen_point {
                    point += 1;
                }
            }
        }
    }
    // Trailing zeros of the fraction carry no value.
    while n > 1 && sig[n - 1] == b'0' {
        n -= 1;
    }
    let point = point + exponent;
    let mut len = 0usize;
    let mut put = |bytes: &[u8]| {
        text[len..len + bytes.len()].copy_from_slice(bytes);
        len += bytes.len();
    };
    if x < 0.0 {
        put(b"-");
    }
    let digits = &sig[..n];
    if point <= 0 {
        put(b"0.");
        for _ in 0..-point {
            put(b"0");
        }
        put(digits);
    } else if point as usize >= n {
        put(digits);
        for _ in 0..point as usize - n {
            put(b"0");
        }
    } else {
        let (int, frac) = digits.split_at(point as usize);
        put(int);
        put(b".");
        put(frac);
    }
    &text[..len]
}

/// The exponent after Żmij's 'e' ("-7", "+21" or "21").
fn parse_exponent(s: &[u8]) -> i32 {
    let (negative, digits) = match s.first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    };
    let e = digits
        .iter()
        .fold(0i32, |e, d| e * 10 + i32::from(d - b'0'));
    if negative { -e } else { e }
}

/// Quotes a CSV field when needed.
fn csv_field(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_owned()
    }
}

/// A one-line progress bar on stderr, shown only when stderr is a terminal.
pub(crate) struct Progress {
    enabled: bool,
    last: Instant,
    label: String,
    start: f64,
    span: f64,
}

impl Progress {
    pub(crate) fn new(enabled: Option<bool>, label: &str, start: f64, stop: f64) -> Progress {
        let enabled = enabled.unwrap_or_else(|| std::io::stderr().is_terminal());
        Progress {
            enabled,
            last: Instant::now(),
            label: label.to_owned(),
            start,
            span: stop - start,
        }
    }

    #[inline]
    pub(crate) fn update(&mut self, t: f64) {
        if self.enabled && self.last.elapsed() >= Duration::from_millis(200) {
            self.last = Instant::now();
            self.draw(t);
        }
    }

    fn draw(&self, t: f64) {
        let frac = ((t - self.start) / self.span).clamp(0.0, 1.0);
        let filled = (frac * 30.0).round() as usize;
        eprint!(
            "\r{} [{}{}] {:5.1}% t = {:.3} s ",
            self.label,
            "#".repeat(filled),
            " ".repeat(30 - filled),
            frac * 100.0,
            t
        );
    }

    pub(crate) fn finish(&mut self, t: f64) {
        if self.enabled {
            self.draw(t);
            eprintln!();
        }
    }
}

#[cfg(test)]
mod tests {
    /// The CSV text of a number is `format!("{x}")`'s, for every kind of `f64`.
    #[test]
    fn numbers_are_written_as_display_writes_them() {
        let mut cases = vec![
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.5,
            1.5e-7,
            1e-5,
            1e-6,
            123456.0,
            1e15,
            1e16,
            1e17,
            1e21,
            1e22,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::EPSILON,
            7280.000000024252,
            0.549_029_723_459_433_7,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        for e in -330..=310 {
            let p = 10f64.powi(e);
            cases.extend([
                p,
                -p,
                1.25 * p,
                9.999_999_999_999_999 * p,
                p.next_up(),
                p.next_down(),
            ]);
        }
        for i in 0..2000 {
            cases.push(i as f64);
            cases.push(i as f64 * 0.001);
            cases.push(i as f64 * 1e6 + 0.5);
        }
        // Uniformly random bit patterns (every exponent), from a fixed xorshift seed.
        let mut z = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..200_000 {
            z ^= z << 13;
            z ^= z >> 7;
            z ^= z << 17;
            cases.push(f64::from_bits(z));
        }
        let mut out = Vec::new();
        let mut ties = 0;
        for x in &cases {
            out.clear();
            write_number(&mut out, *x).unwrap();
            let ours = std::str::from_utf8(&out).unwrap();
            let std = format!("{x}");
            let back: f64 = ours.parse().unwrap();
            assert!(
                back.to_bits() == x.to_bits() || (x.is_nan() && back.is_nan()),
                "{ours} does not read back to {std}"
            );
            if ours != std {
                // Where two shortest digit strings read back to `x`, the two algorithms may
                // pick different ones: then only the last digit differs.
                ties += 1;
                assert_eq!(ours.len(), std.len(), "{ours} vs {std}");
                assert_eq!(
                    ours[..ours.len() - 1],
                    std[..std.len() - 1],
                    "{ours} vs {std}"
                );
            }
        }
        assert!(ties * 1000 < cases.len(), "{ties} ties in {}", cases.len());
    }

    #[test]
    fn a_row_is_the_numbers_joined_by_commas() {
        let mut out = Vec::new();
        write_row_to(&mut out, 0.25, &[1.0, -0.0, 1e-7, f64::NAN, 3e21]).unwrap();
        assert_eq!(
            String::from_utf8(out).unwrap(),
            "0.25,1,-0,0.0000001,NaN,3000000000000000000000\n"
        );
    }

    use super::*;

    #[test]
    fn rows_round_trip_full_precision() {
        let mut buf = Vec::new();
        let vals = [0.1 + 0.2, -1.0e-300, 1.0 / 3.0, 12345678.9];
        write_row_to(&mut buf, 0.30000000000000004, &vals).unwrap();
        let line = String::from_utf8(buf).unwrap();
        assert!(line.ends_with('\n'));
        let parsed: Vec<f64> = line
            .trim_end()
            .split(',')
            .map(|f| f.parse().unwrap())
            .collect();
        assert_eq!(parsed[0], 0.30000000000000004);
        assert_eq!(&parsed[1..], &vals);
    }

    #[test]
    fn csv_file_has_header_and_rows() {
        let dir = std::env::temp_dir().join(format!("master-csv-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("t.csv");
        let cols = vec!["a.x".to_owned(), "b.y,z".to_owned()];
        let mut w = CsvWriter::create(&path, &cols).unwrap();
        w.write_row(0.0, &[1.0, 2.5]).unwrap();
        w.write_row(0.5, &[f64::NAN, -0.0]).unwrap();
        w.flush().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, "time,a.x,\"b.y,z\"\n0,1,2.5\n0.5,NaN,-0\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn time_series_access() {
        let mut ts = TimeSeries::with_capacity(vec!["a".into(), "b".into()], 4);
        assert!(ts.is_empty() && ts.last("a").is_none());
        ts.push(0.0, &[1.0, 2.0]);
        ts.push(1.0, &[3.0, 4.0]);
        assert_eq!(ts.len(), 2);
        assert_eq!(ts.column("b").unwrap(), vec![2.0, 4.0]);
        assert_eq!(ts.row(1), &[3.0, 4.0]);
        assert_eq!(ts.last("a"), Some(3.0));
        assert!(ts.column("c").is_none());
    }
}
