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

/// Writes `time,v1,v2,...\n`.
pub fn write_row_to(out: &mut impl Write, time: f64, values: &[f64]) -> std::io::Result<()> {
    write!(out, "{time}")?;
    for v in values {
        write!(out, ",{v}")?;
    }
    out.write_all(b"\n")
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
