//! `cargo xtask sweep <scenario> <doe.csv> [--threads N] [--out DIR] [--no-package] [--plot]
//! [--branch-at T [--compare] [--restore initialized|instantiated]]`.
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
//! once and reuses them for its further runs (`master::Fmu::load_cached`), so no two threads
//! ever share a loaded binary's directory. A run's CSV and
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
//! `--branch-at T` shares the common prefix of the rows: the base scenario (no row values) runs
//! once to the first macro-step end at or after T and saves a branch point there
//! (`master::Simulation::run_until`: every FMU's state through `fmi2GetFMUstate` and
//! `fmi2SerializeFMUstate`, the master's buffers and loop state, the rows so far). Every row
//! then continues from it on its own `Simulation` (`fmi2DeSerializeFMUstate` and
//! `fmi2SetFMUstate`, see `--restore`), with the row's cells set at T. So the DOE columns must be values that may
//! be set after initialization: inputs that no connection drives, or tunable parameters; a
//! fixed parameter is refused with its causality and variability. A `stop_time` column must be
//! after T (the prefix runs with the largest one, so that no FMU refuses to step past the stop
//! time it was set up with). The prefix goes to `<out>/sweep/<scenario>/prefix/`; a row's CSV
//! starts with the prefix rows, so its metrics see the whole run.
//!
//! `--restore instantiated` (the default) sets the saved states in freshly instantiated
//! instances (`Simulation::run_from`; every FMU rebuilds its parameter-built models in
//! `prepare_restore`); `--restore initialized` initialises each row's instances from the
//! scenario first and sets the states afterwards (`Simulation::run_from_initialized`), about
//! 1 ms more per row, for FMUs of other makers whose serialized state is incomplete.
//!
//! `--compare` (with `--branch-at`) also runs every row without the shared prefix, each row on
//! its own `Simulation` from t = start to T, the row's values set at T, on to the end
//! (`run_until` then `resume`: no FMU state restored). It checks that each row's status,
//! simulated time and metrics are identical to the branched row's, writes
//! `<doe-stem>-unshared.csv` and prints both wall times: the saving.

use crate::package::{root, target_dir};
use master::scenario::{Located, ParamValue};
use master::{
    Branch, Causality, Location, Override, RunOptions, Scenario, Simulation, Value, VarType,
    Variability,
};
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
    /// A parameter of an instance (index into `scenario.fmus`), with the variable's type,
    /// causality and variability.
    Param {
        fmu: usize,
        var: String,
        ty: VarType,
        causality: Causality,
        variability: Variability,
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
    let usage = "usage: cargo xtask sweep <scenario> <doe.csv> [--threads N] [--out DIR] [--no-package] [--plot] [--branch-at T [--compare] [--restore initialized|instantiated]]";
    let (Some(name), Some(doe_path)) = (args.first(), args.get(1)) else {
        return Err(usage.into());
    };
    let mut threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mut out = root().join("out");
    let mut package = true;
    let mut plot = false;
    let mut branch_at: Option<f64> = None;
    let mut compare = false;
    let mut restore = Restore::Instantiated;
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
            "--branch-at" => {
                branch_at = Some(
                    args.get(i + 1)
                        .and_then(|v| v.parse::<f64>().ok())
                        .filter(|t| t.is_finite())
                        .ok_or("--branch-at needs a time in s")?,
                );
                i += 1;
            }
            "--compare" => compare = true,
            "--restore" => {
                restore = match args.get(i + 1).map(String::as_str) {
                    Some("initialized") => Restore::Initialized,
                    Some("instantiated") => Restore::Instantiated,
                    _ => return Err("--restore needs `initialized` or `instantiated`".into()),
                };
                i += 1;
            }
            "--no-package" => package = false,
            "--plot" => plot = true,
            other => return Err(format!("unknown option `{other}`\n{usage}")),
        }
        i += 1;
    }
    if compare && branch_at.is_none() {
        return Err(format!("--compare needs --branch-at\n{usage}"));
    }
    if package {
        crate::package::package(None)?;
    }
    let scenario = Scenario::load(crate::run::scenario_path(name)).map_err(|e| e.to_string())?;
    let doe_path = PathBuf::from(doe_path);
    let doe = read_doe(&doe_path)?;
    let dir = out.join("sweep").join(&scenario.name);
    let start = Instant::now();
    let (results, branched) = match branch_at {
        None => (sweep(&scenario, &doe, &doe_path, threads, &dir)?, None),
        Some(t) => {
            let b = sweep_branched(&scenario, &doe, threads, &dir, t, restore)?;
            (b.rows.clone(), Some(b))
        }
    };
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
    let threads = threads.clamp(1, n.max(1));
    println!(
        "{}: {n} runs ({failed} failed) on {threads} threads in {wall:.2} s wall: {:.1} runs per minute",
        scenario.name,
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
            let e: Vec<&str> = e.lines().map(str::trim).filter(|l| !l.is_empty()).collect();
            eprintln!("row at line {line}: {}", e.join(" | "));
        }
    }
    let Some(b) = branched else {
        return Ok(());
    };
    println!(
        "branch at t = {} s ({} macro steps, {} bytes of FMU state): prefix once in {:.2} s wall, \
         {n} rows from the branch in {:.2} s wall, total {wall:.2} s",
        b.time, b.macro_steps, b.state_bytes, b.prefix_wall_s, b.rows_wall_s
    );
    if !compare {
        println!("(--compare also runs the rows without the shared prefix and prints the saving)");
        return Ok(());
    }
    let t0 = Instant::now();
    let unshared = sweep_unshared(&scenario, &doe, threads, &dir.join("unshared"), b.time)?;
    let wall_unshared = t0.elapsed().as_secs_f64();
    let table = dir.join(format!("{stem}-unshared.csv"));
    std::fs::write(&table, table_csv(&doe, &unshared))
        .map_err(|e| format!("{}: {e}", table.display()))?;
    println!(
        "the same {n} rows without the shared prefix (each from t = {} s): {wall_unshared:.2} s wall \
         on {threads} threads; with the branch {wall:.2} s: {:.0} % saved, {:.2}× faster",
        scenario.start_time,
        100.0 * (1.0 - wall / wall_unshared),
        wall_unshared / wall
    );
    println!("table: {}", table.display());
    let differ: Vec<usize> = (0..n)
        .filter(|&i| !same_result(&results[i], &unshared[i]))
        .collect();
    if differ.is_empty() {
        println!(
            "results identical with and without the shared prefix (status, sim_time, metrics)"
        );
        Ok(())
    } else {
        Err(format!(
            "rows {differ:?} differ with and without the shared prefix"
        ))
    }
}

/// Status, simulated time (bits), metrics and error equal.
fn same_result(a: &RowResult, b: &RowResult) -> bool {
    a.status == b.status
        && a.sim_time.to_bits() == b.sim_time.to_bits()
        && a.metrics == b.metrics
        && a.error == b.error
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
            causality: v.causality,
            variability: v.variability,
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
            Target::Param { fmu, var, ty, .. } => {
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
    let work_root = work_root(scenario);
    let scenario = private_copies(scenario, &work_root)?;
    let rows = parallel(
        doe.rows.len(),
        threads,
        &work_root,
        dir,
        |row, work, out| run_row(&scenario, doe, &targets, row, doe_path, work, out),
    );
    let _ = std::fs::remove_dir_all(&work_root);
    rows
}

/// How the rows of a branched sweep get the branch's FMU states.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Restore {
    /// `Simulation::run_from_initialized`: each row's instances are initialised from the
    /// scenario, then get the saved states (needed by FlightControl, LandingGear and Actuators,
    /// whose serialized states hold the dynamic state only).
    Initialized,
    /// `Simulation::run_from`: the saved states are set in the instantiated state.
    Instantiated,
}

/// A sweep whose rows continue from one shared branch point.
#[derive(Debug, Clone)]
pub struct Branched {
    /// The rows, in row order.
    pub rows: Vec<RowResult>,
    /// Time of the branch point, s.
    pub time: f64,
    /// Macro steps of the shared prefix.
    pub macro_steps: u64,
    /// Serialized FMU states of the branch, bytes.
    pub state_bytes: usize,
    /// Wall time of the shared prefix, s.
    pub prefix_wall_s: f64,
    /// Wall time of the rows after the prefix, s.
    pub rows_wall_s: f64,
}

/// `--branch-at t`: the base scenario runs once to `t` and saves a branch point; every row
/// continues from it with its cells set at the branch time.
pub fn sweep_branched(
    scenario: &Scenario,
    doe: &Doe,
    threads: usize,
    dir: &Path,
    t: f64,
    restore: Restore,
) -> Result<Branched, String> {
    let targets = targets(scenario, doe)?;
    check_branch_columns(scenario, doe, &targets)?;
    let work_root = work_root(scenario);
    let scenario = private_copies(scenario, &work_root)?;
    let t0 = Instant::now();
    let mut prefix = scenario.clone();
    prefix.stop_time = largest_stop_time(&scenario, doe, &targets);
    let branch = Simulation::new(&prefix, work_root.join("prefix"))
        .map_err(|e| format!("the shared prefix: {e}"))
        .and_then(|mut sim| {
            let options = RunOptions {
                progress: None,
                ..RunOptions::default()
            };
            let mut r = sim
                .run_until(dir.join("prefix"), &options, t)
                .map_err(|e| format!("the shared prefix: {e}"))?;
            r.branch.take().ok_or_else(|| {
                format!(
                    "the base scenario ended ({}) at t = {} s, before the branch time {t} s",
                    r.status.as_str(),
                    r.end_time
                )
            })
        });
    let branch = match branch {
        Ok(b) => b,
        Err(e) => {
            let _ = std::fs::remove_dir_all(&work_root);
            return Err(e);
        }
    };
    let prefix_wall_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let rows = parallel(
        doe.rows.len(),
        threads,
        &work_root,
        dir,
        |row, work, out| {
            let row = row_overrides(&scenario, doe, &targets, row);
            branch_row(row, work, out, &branch, restore)
        },
    );
    let rows_wall_s = t1.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&work_root);
    Ok(Branched {
        rows: rows?,
        time: branch.time(),
        macro_steps: branch.macro_steps(),
        state_bytes: branch.state_bytes(),
        prefix_wall_s,
        rows_wall_s,
    })
}

/// The rows of [`sweep_branched`] computed without sharing the prefix: each row runs from the
/// start to `t` on its own, gets its cells at `t` and goes on (the same results).
pub fn sweep_unshared(
    scenario: &Scenario,
    doe: &Doe,
    threads: usize,
    dir: &Path,
    t: f64,
) -> Result<Vec<RowResult>, String> {
    let targets = targets(scenario, doe)?;
    check_branch_columns(scenario, doe, &targets)?;
    let work_root = work_root(scenario);
    let scenario = private_copies(scenario, &work_root)?;
    let rows = parallel(
        doe.rows.len(),
        threads,
        &work_root,
        dir,
        |row, work, out| unshared_row(row_overrides(&scenario, doe, &targets, row), work, out, t),
    );
    let _ = std::fs::remove_dir_all(&work_root);
    rows
}

/// Per process, so two sweeps of one scenario at once do not share directories.
fn work_root(scenario: &Scenario) -> PathBuf {
    target_dir()
        .join("master-work")
        .join(format!("sweep-{}-{}", scenario.name, std::process::id()))
}

/// Every row runs the same binaries: a private copy of each FMU, taken once, so a
/// `cargo xtask package` rewriting target/fmu during the sweep cannot change or break rows.
fn private_copies(scenario: &Scenario, work_root: &Path) -> Result<Scenario, String> {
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
    Ok(scenario)
}

/// Runs `run(row, work_dir, out_dir)` for every row on `threads` worker threads, each with its
/// own work directory; results in row order, a panic reported in its row.
fn parallel<F>(
    n: usize,
    threads: usize,
    work_root: &Path,
    dir: &Path,
    run: F,
) -> Result<Vec<RowResult>, String>
where
    F: Fn(usize, &Path, &Path) -> RowResult + Sync,
{
    let next = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<RowResult>>> = Mutex::new(vec![None; n]);
    let threads = threads.clamp(1, n.max(1));
    std::thread::scope(|s| {
        for k in 0..threads {
            let (next, slots, run) = (&next, &slots, &run);
            let work = work_root.join(format!("w{k}"));
            s.spawn(move || {
                loop {
                    let row = next.fetch_add(1, Ordering::Relaxed);
                    if row >= n {
                        break;
                    }
                    let out = dir.join("rows").join(format!("{row}"));
                    let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                        run(row, &work, &out)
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

/// With `--branch-at` the cells are set after initialization: every column must be an input
/// that no connection drives or a tunable parameter.
fn check_branch_columns(scenario: &Scenario, doe: &Doe, targets: &[Target]) -> Result<(), String> {
    for (col, target) in doe.columns.iter().zip(targets) {
        let Target::Param {
            fmu,
            var,
            causality,
            variability,
            ..
        } = target
        else {
            continue;
        };
        let inst = &scenario.fmus[*fmu].name;
        let need = "with --branch-at the cells are set at the branch time, after initialization, so a column must be an input that no connection drives or a tunable parameter";
        let driven = scenario
            .connections
            .iter()
            .find(|c| c.to.instance == *inst && c.to.variable == *var);
        if let Some(c) = driven {
            return Err(format!(
                "column `{col}`: {need}; {inst}.{var} is an input driven by the connection from {}",
                c.from
            ));
        }
        let ok = *causality == Causality::Input
            || (*causality == Causality::Parameter && *variability == Variability::Tunable);
        if !ok {
            return Err(format!(
                "column `{col}`: {need}; {inst}.{var} has causality \"{causality}\" and variability \"{variability}\""
            ));
        }
    }
    Ok(())
}

/// The stop time the shared prefix is set up with: the largest of the scenario's and the rows'
/// (an FMU refuses to step past the stop time of its `fmi2SetupExperiment`).
fn largest_stop_time(scenario: &Scenario, doe: &Doe, targets: &[Target]) -> f64 {
    let mut stop = scenario.stop_time;
    for (_, cells) in &doe.rows {
        for (target, cell) in targets.iter().zip(cells) {
            if *target == Target::StopTime
                && let Ok(t) = cell.parse::<f64>()
                && t.is_finite()
            {
                stop = stop.max(t);
            }
        }
    }
    stop
}

/// The scenario (stop time) and the overrides of one DOE row run from a branch.
fn row_overrides(
    base: &Scenario,
    doe: &Doe,
    targets: &[Target],
    row: usize,
) -> Result<(Scenario, Vec<Override>), String> {
    let mut sc = base.clone();
    let mut overrides = Vec::new();
    let (_, cells) = &doe.rows[row];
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
            Target::Param { fmu, var, ty, .. } => {
                let value = match param_value(cell, *ty).map_err(err)? {
                    ParamValue::Real(x) => Value::Real(x),
                    ParamValue::Integer(i) => Value::Integer(
                        i32::try_from(i)
                            .map_err(|_| err(format!("{i} does not fit a 32-bit fmi2Integer")))?,
                    ),
                    ParamValue::Boolean(b) => Value::Boolean(b),
                    ParamValue::String(s) => Value::String(s),
                };
                overrides.push(Override::new(
                    sc.fmus[*fmu].name.clone(),
                    var.clone(),
                    value,
                ));
            }
        }
    }
    Ok((sc, overrides))
}

/// One row of a branched sweep: its own `Simulation`, continued from the shared branch.
fn branch_row(
    row: Result<(Scenario, Vec<Override>), String>,
    work: &Path,
    out: &Path,
    branch: &Branch,
    restore: Restore,
) -> RowResult {
    let (sc, overrides) = match row {
        Ok(x) => x,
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
    let run = match restore {
        Restore::Initialized => sim.run_from_initialized(branch, out, &options, &overrides),
        Restore::Instantiated => sim.run_from(branch, out, &options, &overrides),
    };
    row_result(run, 0.0)
}

/// One row of [`sweep_unshared`]: from the start to `t`, the cells set at `t`, on to the end.
fn unshared_row(
    row: Result<(Scenario, Vec<Override>), String>,
    work: &Path,
    out: &Path,
    t: f64,
) -> RowResult {
    let (sc, overrides) = match row {
        Ok(x) => x,
        Err(e) => return failed(e),
    };
    let mut sim = match Simulation::new(&sc, work) {
        Ok(s) => s,
        Err(e) => return failed(e.to_string()),
    };
    let quiet = RunOptions {
        progress: Some(false),
        metrics: None,
    };
    let (branch, prefix_wall) = match sim.run_until(out.join("prefix"), &quiet, t) {
        Ok(mut r) => match r.branch.take() {
            Some(b) => (b, r.wall_time_s),
            None => {
                return failed(format!(
                    "the run ended ({}) at t = {} s, before the branch time {t} s",
                    r.status.as_str(),
                    r.end_time
                ));
            }
        },
        Err(e) => return failed(e.to_string()),
    };
    let options = RunOptions {
        progress: Some(false),
        metrics: crate::metrics::hook(&sc.name),
    };
    row_result(sim.resume(&branch, out, &options, &overrides), prefix_wall)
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
    row_result(sim.run(out, &options), 0.0)
}

/// The row of a finished or failed run; `extra_wall` (a prefix run before it) is added to the
/// wall time.
fn row_result(run: Result<master::RunReport, master::RunError>, extra_wall: f64) -> RowResult {
    let (report, error) = match run {
        Ok(r) => (r, None),
        Err(e) => {
            let msg = e.to_string();
            (*e.report, Some(msg))
        }
    };
    let wall = report.wall_time_s + extra_wall;
    RowResult {
        status: report.status.as_str().into(),
        sim_time: report.sim_time_s,
        wall_time: wall,
        rtf: if extra_wall > 0.0 && wall > 0.0 {
            report.sim_time_s / wall
        } else {
            report.real_time_factor
        },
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

    /// `scenarios/<name>.toml`, whose FMUs must be packaged (`cargo xtask test` packages
    /// them first); panics otherwise.
    fn packaged_scenario(name: &str) -> Scenario {
        let sc = Scenario::load(crate::run::scenario_path(name))
            .unwrap_or_else(|e| panic!("scenario {name}: {e}"));
        for f in &sc.fmus {
            if let Err(e) = f.resolved_path() {
                panic!("{name}: {e}: run `cargo xtask package` first (`cargo xtask test` does)");
            }
        }
        sc
    }

    #[test]
    fn same_table_with_one_or_two_threads_and_failed_rows_reported() {
        let sc = packaged_scenario("oscillator");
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

    /// Status, simulated time (bits), metrics, error.
    type Stripped = (String, u64, Map<String, Json>, Option<String>);

    fn strip(r: &[RowResult]) -> Vec<Stripped> {
        r.iter()
            .map(|r| {
                (
                    r.status.clone(),
                    r.sim_time.to_bits(),
                    r.metrics.clone(),
                    r.error.clone(),
                )
            })
            .collect()
    }

    /// The bouncing ball (tunable restitution `e`) with a gated stop; panics when
    /// BouncingBall.fmu is not packaged.
    fn ball(dir: &Path) -> Scenario {
        let fmu = target_dir().join("fmu/BouncingBall.fmu");
        assert!(
            fmu.is_file(),
            "BouncingBall.fmu not packaged: run `cargo xtask package` first (`cargo xtask test` does)"
        );
        std::fs::create_dir_all(dir).unwrap();
        let file = dir.join("ball.toml");
        let text = format!(
            "name = \"ball\"\nstop_time = 4.0\n[step]\npolicy = \"variable\"\nsize = 0.05\n\
             min_size = 0.0005\nrefine_when = [\"ball.h < 0.02\"]\n[stop]\n\
             condition = \"ball.h < 0.3 and ball.v < 0\"\nafter = \"ball.bounces >= 2\"\n\
             [output]\nvariables = [\"ball.h\", \"ball.v\", \"ball.bounces\"]\n\
             [[fmu]]\nname = \"ball\"\npath = {:?}\n[fmu.parameters]\nh0 = 1.0\ne = 0.7\n",
            fmu.display().to_string()
        );
        std::fs::write(&file, text).unwrap();
        Scenario::load(&file).unwrap()
    }

    #[test]
    fn branched_rows_equal_the_same_rows_without_the_shared_prefix() {
        let dir = std::env::temp_dir().join(format!("xtask-branch-test-{}", std::process::id()));
        let sc = ball(&dir);
        // Rows: unchanged, two restitutions, a shorter stop time, a bad cell.
        let doe = parse_doe("ball.e,stop_time\n,\n0.5,\n0.9,\n,1.0\n0.9,0.2\nx,\n").unwrap();
        for restore in [Restore::Initialized, Restore::Instantiated] {
            let b = sweep_branched(&sc, &doe, 2, &dir.join("branched"), 0.3, restore).unwrap();
            let u = sweep_unshared(&sc, &doe, 2, &dir.join("unshared"), 0.3).unwrap();
            // Equal but for the wording of the error of the row that ends before the branch.
            let (mut b_rows, mut u_rows) = (strip(&b.rows), strip(&u));
            b_rows[4].3 = None;
            u_rows[4].3 = None;
            assert_eq!(b_rows, u_rows, "{restore:?}");
            assert!(
                u[4].error
                    .as_deref()
                    .unwrap()
                    .contains("before the branch time")
            );
            assert!(b.time >= 0.3 && b.time < 0.36, "{}", b.time);
            assert!(b.macro_steps > 0 && b.state_bytes > 0);
            let status: Vec<&str> = b.rows.iter().map(|r| r.status.as_str()).collect();
            assert_eq!(
                status,
                [
                    "stopped",
                    "stopped",
                    "stopped",
                    "completed",
                    "error",
                    "error"
                ]
            );
            // The restitution changes the run after the branch.
            let t = |i: usize| b.rows[i].sim_time;
            assert!(t(1) < t(0) && t(0) < t(2), "{} {} {}", t(1), t(0), t(2));
            assert_eq!(t(3), 1.0);
            assert!(
                b.rows[4]
                    .error
                    .as_deref()
                    .unwrap()
                    .contains("not before stop_time")
            );
            assert!(b.rows[5].error.as_deref().unwrap().contains("ball.e"));
        }
        // The unchanged row is the plain run from the start.
        let plain = sweep(
            &sc,
            &parse_doe("ball.e\n\n").unwrap(),
            &dir,
            1,
            &dir.join("plain"),
        );
        let plain = plain.unwrap();
        let b = sweep_branched(
            &sc,
            &parse_doe("ball.e\n\n").unwrap(),
            1,
            &dir.join("one"),
            0.3,
            Restore::Initialized,
        )
        .unwrap();
        assert_eq!(strip(&plain), strip(&b.rows));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn branched_columns_must_be_free_inputs_or_tunable_parameters() {
        let dir = std::env::temp_dir().join(format!("xtask-branch-cols-{}", std::process::id()));
        let ball = ball(&dir);
        let e = sweep_branched(
            &ball,
            &parse_doe("ball.h0\n2\n").unwrap(),
            1,
            &dir,
            0.3,
            Restore::Initialized,
        )
        .unwrap_err();
        assert!(
            e.contains("ball.h0") && e.contains("\"fixed\"") && e.contains("tunable"),
            "{e}"
        );
        let osc = packaged_scenario("oscillator");
        let e = sweep_branched(
            &osc,
            &parse_doe("mass.F\n1\n").unwrap(),
            1,
            &dir,
            1.0,
            Restore::Initialized,
        )
        .unwrap_err();
        assert!(e.contains("mass.F") && e.contains("spring.F"), "{e}");
        // A branch after the end of the base run.
        let e = sweep_branched(
            &ball,
            &parse_doe("ball.e\n0.5\n").unwrap(),
            1,
            &dir,
            100.0,
            Restore::Initialized,
        )
        .unwrap_err();
        assert!(e.contains("before the branch time"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// Issue 7: the autoland continued from a branch on the glide path with no overrides is the
    /// full run, bit for bit (every recorded time and value, the status, the metrics).
    #[test]
    fn autoland_from_a_branch_at_150_s_reproduces_the_full_run() {
        let sc = packaged_scenario("autoland");
        let dir =
            std::env::temp_dir().join(format!("xtask-autoland-branch-{}", std::process::id()));
        let work_root = dir.join("work");
        let sc = private_copies(&sc, &work_root).unwrap();
        let options = || RunOptions {
            progress: Some(false),
            metrics: crate::metrics::hook(&sc.name),
        };
        let full = Simulation::new(&sc, work_root.join("full"))
            .unwrap()
            .run(dir.join("full"), &options())
            .unwrap();
        let mut r = Simulation::new(&sc, work_root.join("prefix"))
            .unwrap()
            .run_until(dir.join("prefix"), &options(), 150.0)
            .unwrap();
        let branch = r.branch.take().expect("paused at 150 s");
        assert!((branch.time() - 150.0).abs() < 1e-6, "{}", branch.time());
        let cont = Simulation::new(&sc, work_root.join("cont"))
            .unwrap()
            .run_from_initialized(&branch, dir.join("cont"), &options(), &[])
            .unwrap();
        assert_eq!(cont.status, full.status);
        assert_eq!(cont.macro_steps, full.macro_steps);
        assert_eq!(cont.series.columns, full.series.columns);
        assert_eq!(cont.series.len(), full.series.len());
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert!(
            bits(&cont.series.time) == bits(&full.series.time),
            "times differ"
        );
        let n = full.series.columns.len();
        if let Some(i) = (0..full.series.data.len())
            .find(|&i| full.series.data[i].to_bits() != cont.series.data[i].to_bits())
        {
            panic!(
                "{} differs at t = {}: {} vs {}",
                full.series.columns[i % n],
                full.series.time[i / n],
                full.series.data[i],
                cont.series.data[i]
            );
        }
        assert_eq!(cont.metrics, full.metrics);
        assert_eq!(full.metrics["touchdown"], Json::Bool(true));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
