//! `cargo xtask sweep <scenario> <doe.csv> [--threads N] [--out DIR] [--no-package] [--plot]`.
//!
//! Each row of the design-of-experiments CSV sets parameters of the scenario: the header names
//! `instance.variable` columns (`airframe.init.mass`, `gear.runway.condition`, `act.ff.case`),
//! and the special column `stop_time`. An empty cell keeps the scenario's value. Cells are
//! converted by the variable's type in the FMU's `modelDescription.xml`: Real (a number),
//! Integer and Enumeration (an integer), Boolean (`true`/`false`/`1`/`0`), String (as is).
//! Lines starting with `#` are comments.
//!
//! The rows run in parallel on all cores (`--threads N` to choose), with std threads; each run
//! has its own `master::Simulation`, i.e. its own FMU instances, in this one process. Each worker
//! thread unpacks the FMUs into its own work directory (`target/master-work/sweep-<scenario>/wK`)
//! for every run, so no two threads ever share a loaded binary's directory. A run's CSV and
//! summary go to `<out>/sweep/<scenario>/rows/<row>/`.
//!
//! The table `<out>/sweep/<scenario>/<doe-stem>.csv` has one line per DOE row, in row order:
//! `row`, the parameters as written, `status`, `sim_time`, `wall_time`, `rtf`, every metric key
//! of the scenario's metrics hook (the union over the rows, in order of first appearance) and
//! `error`. A failed run is reported in its row (`status = error`, the message in `error`) and
//! the other rows go on. Everything but `wall_time` and `rtf` is identical whatever the number
//! of threads: runs are independent and bit-reproducible, and rows are written in row order.
//!
//! `--plot` draws the scenario's figures (see `plot.rs`) with the successful rows overlaid, one
//! colour per row, into `<out>/sweep/<scenario>/figures/<scenario>-overlay*.{svg,png}`.
//!
//! Not done yet: branching the rows from one shared FMU-state snapshot (`fmi2GetFMUstate` after
//! a common prefix, then `fmi2SetFMUstate` per row); every row runs from t = start.

use crate::package::{root, target_dir};
use master::scenario::{Located, ParamValue};
use master::{Location, RunOptions, Scenario, Simulation, VarType};
use serde_json::{Map, Value as Json};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

/// The design of experiments: header and rows of cells.
#[derive(Debug, Clone, PartialEq)]
pub struct Doe {
    /// Column names.
    pub columns: Vec<String>,
    /// Rows of cells, with their 1-based line in the file.
    pub rows: Vec<(usize, Vec<String>)>,
}

/// What one DOE column sets.
#[derive(Debug, Clone, PartialEq)]
enum Target {
    /// `stop_time`.
    StopTime,
    /// A parameter of an instance (index into `scenario.fmus`), with the variable's type.
    Param {
        fmu: usize,
        var: String,
        ty: VarType,
    },
}

/// The outcome of one row.
#[derive(Debug, Clone, PartialEq)]
pub struct RowResult {
    /// `completed`, `stopped`, `terminated` or `error`.
    pub status: String,
    /// Simulated time, s.
    pub sim_time: f64,
    /// Wall time, s.
    pub wall_time: f64,
    /// Real-time factor.
    pub rtf: f64,
    /// The metrics hook's entries.
    pub metrics: Map<String, Json>,
    /// The error message of a failed run.
    pub error: Option<String>,
}

/// The command.
pub fn sweep_cli(args: &[String]) -> Result<(), String> {
    let usage = "usage: cargo xtask sweep <scenario> <doe.csv> [--threads N] [--out DIR] [--no-package] [--plot]";
    let (Some(name), Some(doe_path)) = (args.first(), args.get(1)) else {
        return Err(usage.into());
    };
    let mut threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut out = root().join("out");
    let mut package = true;
    let mut plot = false;
    let mut i = 2;
    while i < args.len() {
        match args[i].as_str() {
            "--threads" => {
                threads = args
                    .get(i + 1)
                    .and_then(|v| v.parse().ok())
                    .filter(|&n| n > 0)
                    .ok_or("--threads needs a positive number")?;
                i += 1;
            }
            "--out" => {
                out = PathBuf::from(args.get(i + 1).ok_or("--out needs a directory")?);
                i += 1;
            }
            "--no-package" => package = false,
            "--plot" => plot = true,
            other => return Err(format!("unknown option `{other}`\n{usage}")),
        }
        i += 1;
    }
    if package {
        crate::package::package(None)?;
    }
    let scenario = Scenario::load(crate::run::scenario_path(name)).map_err(|e| e.to_string())?;
    let doe_path = PathBuf::from(doe_path);
    let doe = read_doe(&doe_path)?;
    let dir = out.join("sweep").join(&scenario.name);
    let start = Instant::now();
    let results = sweep(&scenario, &doe, &doe_path, threads, &dir)?;
    let wall = start.elapsed().as_secs_f64();
    let stem = doe_path
        .file_stem()
        .map_or("sweep".into(), |s| s.to_string_lossy().into_owned());
    let table = dir.join(format!("{stem}.csv"));
    std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    std::fs::write(&table, table_csv(&doe, &results))
        .map_err(|e| format!("{}: {e}", table.display()))?;
    let failed = results.iter().filter(|r| r.error.is_some()).count();
    let n = results.len();
    println!(
        "{}: {n} runs ({failed} failed) on {} threads in {wall:.2} s wall: {:.1} runs per minute",
        scenario.name,
        threads.clamp(1, n.max(1)),
        if wall > 0.0 {
            n as f64 * 60.0 / wall
        } else {
            0.0
        }
    );
    println!("table: {}", table.display());
    if plot {
        for f in plot_rows(&scenario, &doe, &results, &dir)? {
            println!("figure: {}", f.display());
        }
    }
    for (r, (line, _)) in results.iter().zip(&doe.rows) {
        if let Some(e) = &r.error {
            eprintln!("row at line {line}: {}", e.lines().next().unwrap_or(""));
        }
    }
    Ok(())
}

/// The most runs overlaid in one `--plot` figure.
const MAX_OVERLAY: usize = 12;

/// `--plot`: the scenario's figures with the first [`MAX_OVERLAY`] successful rows overlaid,
/// each labelled with the parameters it set.
fn plot_rows(
    scenario: &Scenario,
    doe: &Doe,
    results: &[RowResult],
    dir: &Path,
) -> Result<Vec<PathBuf>, String> {
    let mut runs = Vec::new();
    for (i, (r, (_, cells))) in results.iter().zip(&doe.rows).enumerate() {
        if r.error.is_some() || runs.len() == MAX_OVERLAY {
            continue;
        }
        let csv = dir
            .join("rows")
            .join(i.to_string())
            .join(format!("{}.csv", scenario.name));
        let set: Vec<String> = doe
            .columns
            .iter()
            .zip(cells)
            .filter(|(_, v)| !v.is_empty())
            .map(|(c, v)| {
                format!(
                    "{}={v}",
                    c.split_once('.').map_or(c.as_str(), |(_, var)| var)
                )
            })
            .collect();
        let label = if set.is_empty() || set.join(" ").len() > 64 {
            format!("row {i}")
        } else {
            set.join(" ")
        };
        runs.push((label, crate::plot::read_csv(&csv)?));
    }
    crate::plot::plot_overlay(&scenario.name, Some(scenario), &runs, dir, "overlay")
}

/// Reads the DOE CSV (header row; `#` comment lines and blank lines skipped; RFC-4180 quotes).
pub fn read_doe(path: &Path) -> Result<Doe, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    parse_doe(&text).map_err(|e| format!("{}: {e}", path.display()))
}

fn parse_doe(text: &str) -> Result<Doe, String> {
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (_, header) = lines.next().ok_or("no header row")?;
    let columns: Vec<String> = split_csv(header)
        .into_iter()
        .map(|c| c.trim().to_string())
        .collect();
    if columns.iter().any(String::is_empty) {
        return Err("an empty column name in the header".into());
    }
    for (i, c) in columns.iter().enumerate() {
        if columns[..i].contains(c) {
            return Err(format!("column `{c}` appears twice"));
        }
    }
    let mut rows = Vec::new();
    for (n, line) in lines {
        let cells: Vec<String> = split_csv(line)
            .into_iter()
            .map(|c| c.trim().to_string())
            .collect();
        if cells.len() != columns.len() {
            return Err(format!(
                "line {}: {} cells for {} columns",
                n + 1,
                cells.len(),
                columns.len()
            ));
        }
        rows.push((n + 1, cells));
    }
    Ok(Doe { columns, rows })
}

/// Splits one CSV line, honouring double quotes (`""` inside quotes is a quote).
fn split_csv(line: &str) -> Vec<String> {
    let mut out = vec![String::new()];
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                chars.next();
                out.last_mut().map(|s| s.push('"')).unwrap_or(());
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(String::new()),
            (c, _) => out.last_mut().map(|s| s.push(c)).unwrap_or(()),
        }
    }
    out
}

/// Quotes a CSV field when needed.
fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// Resolves every DOE column against the scenario and the FMUs' model descriptions.
fn targets(scenario: &Scenario, doe: &Doe) -> Result<Vec<Target>, String> {
    let mut mds: Vec<Option<master::ModelDescription>> = vec![None; scenario.fmus.len()];
    let mut out = Vec::new();
    for col in &doe.columns {
        if col == "stop_time" {
            out.push(Target::StopTime);
            continue;
        }
        let Some((inst, var)) = col.split_once('.') else {
            return Err(format!(
                "column `{col}` is neither `instance.variable` nor `stop_time`"
            ));
        };
        let fmu = scenario.instance_index(inst).ok_or_else(|| {
            format!(
                "column `{col}`: no instance `{inst}` in scenario {} (instances: {})",
                scenario.name,
                scenario
                    .fmus
                    .iter()
                    .map(|f| f.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        })?;
        if mds[fmu].is_none() {
            let path = scenario.fmus[fmu]
                .resolved_path()
                .map_err(|e| e.to_string())?;
            mds[fmu] = Some(master::fmu::read_model_description(&path).map_err(|e| e.to_string())?);
        }
        let md = mds[fmu].as_ref().ok_or("model description")?;
        let v = md.variable(var).ok_or_else(|| {
            format!(
                "column `{col}`: {} has no variable `{var}` (closest: {})",
                md.model_name,
                md.similar_names(var, 5).join(", ")
            )
        })?;
        out.push(Target::Param {
            fmu,
            var: var.to_string(),
            ty: v.var_type,
        });
    }
    Ok(out)
}

/// Converts a cell by the variable's type.
fn param_value(cell: &str, ty: VarType) -> Result<ParamValue, String> {
    let bad = || format!("`{cell}` is not a valid {ty} value");
    match ty.access_type() {
        VarType::Real => cell.parse::<f64>().map(ParamValue::Real).map_err(|_| bad()),
        VarType::Integer => cell
            .parse::<i64>()
            .or_else(|_| {
                // `2.0` from a spreadsheet is accepted when it is integral.
                cell.parse::<f64>()
                    .ok()
                    .filter(|f| f.fract() == 0.0 && f.abs() < 9e15)
                    .map(|f| f as i64)
                    .ok_or(())
            })
            .map(ParamValue::Integer)
            .map_err(|_| bad()),
        VarType::Boolean => match cell.to_ascii_lowercase().as_str() {
            "true" | "1" => Ok(ParamValue::Boolean(true)),
            "false" | "0" => Ok(ParamValue::Boolean(false)),
            _ => Err(bad()),
        },
        _ => Ok(ParamValue::String(cell.to_string())),
    }
}

/// The scenario of one DOE row.
fn row_scenario(
    base: &Scenario,
    doe: &Doe,
    targets: &[Target],
    row: usize,
    doe_path: &Path,
) -> Result<Scenario, String> {
    let mut sc = base.clone();
    let (line, cells) = &doe.rows[row];
    for ((target, cell), col) in targets.iter().zip(cells).zip(&doe.columns) {
        if cell.is_empty() {
            continue;
        }
        let err = |e: String| format!("column `{col}`: {e}");
        match target {
            Target::StopTime => {
                sc.stop_time = cell
                    .parse::<f64>()
                    .ok()
                    .filter(|t| t.is_finite() && *t > sc.start_time)
                    .ok_or_else(|| err(format!("`{cell}` is not a stop time after the start")))?;
            }
            Target::Param { fmu, var, ty } => {
                let value = param_value(cell, *ty).map_err(err)?;
                let location = Location {
                    file: doe_path.to_path_buf(),
                    line: Some(*line),
                    field: col.clone(),
                };
                let params = &mut sc.fmus[*fmu].parameters;
                match params.iter_mut().find(|p| p.value.0 == *var) {
                    Some(p) => {
                        p.value.1 = value;
                        p.location = location;
                    }
                    None => {
                        params.push(Located {
                            value: (var.clone(), value),
                            location,
                        });
                        params.sort_by(|a, b| a.value.0.cmp(&b.value.0));
                    }
                }
            }
        }
    }
    Ok(sc)
}

/// Runs every row on `threads` worker threads; results in row order.
pub fn sweep(
    scenario: &Scenario,
    doe: &Doe,
    doe_path: &Path,
    threads: usize,
    dir: &Path,
) -> Result<Vec<RowResult>, String> {
    let targets = targets(scenario, doe)?;
    let n = doe.rows.len();
    let next = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<RowResult>>> = Mutex::new(vec![None; n]);
    // Per process, so two sweeps of one scenario at once do not share directories.
    let work_root = target_dir().join("master-work").join(format!(
        "sweep-{}-{}",
        scenario.name,
        std::process::id()
    ));
    let threads = threads.clamp(1, n.max(1));
    // Every row runs the same binaries: a private copy of each FMU, taken once, so a
    // `cargo xtask package` rewriting target/fmu during the sweep cannot change or break rows.
    let mut scenario = scenario.clone();
    let copies = work_root.join("fmus");
    std::fs::create_dir_all(&copies).map_err(|e| format!("{}: {e}", copies.display()))?;
    for spec in &mut scenario.fmus {
        let from = spec.resolved_path().map_err(|e| e.to_string())?;
        let to = copies.join(format!("{}.fmu", spec.name));
        std::fs::copy(&from, &to)
            .map_err(|e| format!("{} → {}: {e}", from.display(), to.display()))?;
        spec.candidates = vec![to];
    }
    let scenario = &scenario;
    std::thread::scope(|s| {
        for k in 0..threads {
            let (next, slots, targets) = (&next, &slots, &targets);
            let work = work_root.join(format!("w{k}"));
            s.spawn(move || {
                loop {
                    let row = next.fetch_add(1, Ordering::Relaxed);
                    if row >= n {
                        break;
                    }
                    let out = dir.join("rows").join(format!("{row}"));
                    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        run_row(scenario, doe, targets, row, doe_path, &work, &out)
                    }))
                    .unwrap_or_else(|p| {
                        let msg = p
                            .downcast_ref::<String>()
                            .cloned()
                            .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                            .unwrap_or_else(|| "panic".into());
                        failed(format!("panic: {msg}"))
                    });
                    if let Ok(mut v) = slots.lock() {
                        v[row] = Some(r);
                    }
                }
            });
        }
    });
    let _ = std::fs::remove_dir_all(&work_root);
    let slots = slots.into_inner().map_err(|_| "a worker thread panicked")?;
    Ok(slots
        .into_iter()
        .map(|r| r.unwrap_or_else(|| failed("not run".into())))
        .collect())
}

fn failed(error: String) -> RowResult {
    RowResult {
        status: "error".into(),
        sim_time: 0.0,
        wall_time: 0.0,
        rtf: 0.0,
        metrics: Map::new(),
        error: Some(error),
    }
}

/// One run: its own scenario, its own `Simulation` (own FMU instances).
fn run_row(
    base: &Scenario,
    doe: &Doe,
    targets: &[Target],
    row: usize,
    doe_path: &Path,
    work: &Path,
    out: &Path,
) -> RowResult {
    let sc = match row_scenario(base, doe, targets, row, doe_path) {
        Ok(sc) => sc,
        Err(e) => return failed(e),
    };
    let mut sim = match Simulation::new(&sc, work) {
        Ok(s) => s,
        Err(e) => return failed(e.to_string()),
    };
    let options = RunOptions {
        progress: Some(false),
        metrics: crate::metrics::hook(&sc.name),
    };
    let (report, error) = match sim.run(out, &options) {
        Ok(r) => (r, None),
        Err(e) => {
            let msg = e.to_string();
            (*e.report, Some(msg))
        }
    };
    RowResult {
        status: report.status.as_str().into(),
        sim_time: report.sim_time_s,
        wall_time: report.wall_time_s,
        rtf: report.real_time_factor,
        metrics: report.metrics,
        error,
    }
}

/// A metric value as a CSV cell.
fn cell(v: &Json) -> String {
    match v {
        Json::Null => String::new(),
        Json::Bool(b) => b.to_string(),
        Json::Number(n) => n.as_f64().map_or_else(|| n.to_string(), |f| format!("{f}")),
        Json::String(s) => quote(s),
        other => quote(&other.to_string()),
    }
}

/// The summary table.
fn table_csv(doe: &Doe, results: &[RowResult]) -> String {
    let mut keys: Vec<String> = Vec::new();
    for r in results {
        for k in r.metrics.keys() {
            if !keys.contains(k) {
                keys.push(k.clone());
            }
        }
    }
    let mut out = String::from("row");
    for c in doe.columns.iter().chain(
        ["status", "sim_time", "wall_time", "rtf"]
            .iter()
            .map(|s| s.to_string())
            .collect::<Vec<_>>()
            .iter(),
    ) {
        out.push(',');
        out.push_str(&quote(c));
    }
    for k in &keys {
        out.push(',');
        out.push_str(&quote(k));
    }
    out.push_str(",error\n");
    for (i, (r, (_, cells))) in results.iter().zip(&doe.rows).enumerate() {
        out.push_str(&i.to_string());
        for c in cells {
            out.push(',');
            out.push_str(&quote(c));
        }
        out.push_str(&format!(
            ",{},{},{},{}",
            r.status, r.sim_time, r.wall_time, r.rtf
        ));
        for k in &keys {
            out.push(',');
            out.push_str(&r.metrics.get(k).map(cell).unwrap_or_default());
        }
        out.push(',');
        let error = r.error.as_deref().unwrap_or("");
        let error: Vec<&str> = error
            .lines()
            .map(str::trim)
            .filter(|l| !l.is_empty())
            .collect();
        out.push_str(&quote(&error.join(" | ")));
        out.push('\n');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn doe_parses_quotes_comments_and_blank_cells() {
        let d = parse_doe("# c\nairframe.init.mass,fcs.mission\n\n60000,\"a,b\"\n,x\n").unwrap();
        assert_eq!(d.columns, ["airframe.init.mass", "fcs.mission"]);
        assert_eq!(d.rows[0], (4, vec!["60000".into(), "a,b".into()]));
        assert_eq!(d.rows[1].1, ["", "x"]);
        assert!(parse_doe("a.b,a.b\n1,2\n").is_err());
        assert!(parse_doe("a.b,c.d\n1\n").is_err());
    }

    #[test]
    fn cells_convert_by_type() {
        assert_eq!(param_value("2", VarType::Real), Ok(ParamValue::Real(2.0)));
        assert_eq!(
            param_value("2.0", VarType::Integer),
            Ok(ParamValue::Integer(2))
        );
        assert_eq!(
            param_value("3", VarType::Enumeration),
            Ok(ParamValue::Integer(3))
        );
        assert!(param_value("2.5", VarType::Integer).is_err());
        assert_eq!(
            param_value("1", VarType::Boolean),
            Ok(ParamValue::Boolean(true))
        );
        assert_eq!(
            param_value("a320", VarType::String),
            Ok(ParamValue::String("a320".into()))
        );
    }

    #[test]
    fn table_is_in_row_order_with_the_union_of_metric_keys() {
        let doe = parse_doe("m.k\n1\n2\n").unwrap();
        let mut a = failed("bad, \"x\"".into());
        a.metrics.insert("e".into(), Json::from(0.5));
        let mut b = failed(String::new());
        b.error = None;
        b.status = "completed".into();
        b.metrics.insert("f".into(), Json::from(true));
        let t = table_csv(&doe, &[a, b]);
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines[0], "row,m.k,status,sim_time,wall_time,rtf,e,f,error");
        assert_eq!(lines[1], "0,1,error,0,0,0,0.5,,\"bad, \"\"x\"\"\"");
        assert_eq!(lines[2], "1,2,completed,0,0,0,,true,");
    }

    /// The oscillator FMUs, if packaged (`cargo xtask package`); the test is skipped otherwise.
    fn oscillator() -> Option<Scenario> {
        let sc = Scenario::load(crate::run::scenario_path("oscillator")).ok()?;
        sc.fmus
            .iter()
            .all(|f| f.resolved_path().is_ok())
            .then_some(sc)
    }

    #[test]
    fn same_table_with_one_or_two_threads_and_failed_rows_reported() {
        let Some(sc) = oscillator() else {
            eprintln!("skipped: oscillator FMUs not packaged");
            return;
        };
        let doe =
            parse_doe("mass.m,spring.kc,stop_time\n1,1,2\n2,0.5,\n-1,1,\n1,x,\n0.5,2,1\n").unwrap();
        let dir = std::env::temp_dir().join(format!("xtask-sweep-test-{}", std::process::id()));
        let doe_path = dir.join("doe.csv");
        let one = sweep(&sc, &doe, &doe_path, 1, &dir.join("t1")).unwrap();
        let two = sweep(&sc, &doe, &doe_path, 2, &dir.join("t2")).unwrap();
        let strip = |r: &[RowResult]| {
            r.iter()
                .map(|r| {
                    (
                        r.status.clone(),
                        r.sim_time.to_bits(),
                        r.metrics.clone(),
                        r.error.clone(),
                    )
                })
                .collect::<Vec<_>>()
        };
        assert_eq!(strip(&one), strip(&two));
        let status: Vec<&str> = one.iter().map(|r| r.status.as_str()).collect();
        assert_eq!(
            status,
            ["completed", "completed", "error", "error", "completed"]
        );
        assert_eq!(one[0].sim_time, 2.0);
        assert!(one[3].error.as_deref().unwrap().contains("spring.kc"));
        assert!(one[0].metrics.contains_key("max_error_vs_analytic_m"));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
