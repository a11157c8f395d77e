//! Scenario files (TOML): which FMUs, their parameters, the connections, the stepping policy,
//! the stop condition and the outputs. See the crate README for the format.
//!
//! Everything that can be checked without the FMUs is checked at load time, and every error
//! names the file, the line and the field. Names of variables are checked against the FMUs by
//! [`crate::Simulation::new`].
#![forbid(unsafe_code)]

use std::collections::{BTreeMap, HashSet};
use std::path::{Path, PathBuf};

use serde::Deserialize;
use toml::Spanned;

use crate::error::{Error, Location, io_err};
use crate::expr::{Condition, VarRef};
use crate::model_description::closest;

/// How FMUs exchange values between macro steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// Sequential: each FMU steps with the newest outputs of the FMUs before it in `order`.
    GaussSeidel,
    /// Parallel: all FMUs step with the outputs of the previous macro step, then exchange.
    Jacobi,
}

impl Coupling {
    /// The scenario-file spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Coupling::GaussSeidel => "gauss-seidel",
            Coupling::Jacobi => "jacobi",
        }
    }
}

/// Macro-step policy.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepPolicy {
    /// Always `size` (the last step may be shorter to end exactly at `stop_time`).
    Fixed,
    /// `size`, reduced (down to `min_size`) when a `refine_when` condition holds or when a
    /// stop/gate threshold is predicted to be crossed within the next step.
    Variable,
}

impl StepPolicy {
    /// The scenario-file spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            StepPolicy::Fixed => "fixed",
            StepPolicy::Variable => "variable",
        }
    }
}

/// A value with the place it was written.
#[derive(Debug, Clone, PartialEq)]
pub struct Located<T> {
    /// The value.
    pub value: T,
    /// Where it was written.
    pub location: Location,
}

/// A parameter value from `[fmu.parameters]`.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    /// A float.
    Real(f64),
    /// An integer.
    Integer(i64),
    /// A boolean.
    Boolean(bool),
    /// A string.
    String(String),
}

impl ParamValue {
    /// Name of the TOML type, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            ParamValue::Real(_) => "float",
            ParamValue::Integer(_) => "integer",
            ParamValue::Boolean(_) => "boolean",
            ParamValue::String(_) => "string",
        }
    }
}

/// One `[[fmu]]` entry.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuSpec {
    /// Instance name (no dots).
    pub name: String,
    /// The path as written.
    pub path: PathBuf,
    /// Candidate locations, in the order tried: the scenario's directory, for paths starting
    /// with `target/` `$CARGO_TARGET_DIR/...`, then the workspace root.
    pub candidates: Vec<PathBuf>,
    /// `[fmu.parameters]`, sorted by name.
    pub parameters: Vec<Located<(String, ParamValue)>>,
    /// `logging = true`: instantiate with `loggingOn` and echo the FMU's log to stderr.
    pub logging: bool,
    /// Where the entry starts.
    pub location: Location,
}

impl FmuSpec {
    /// The first existing candidate, or a [`Error::MissingFile`] listing all of them.
    pub fn resolved_path(&self) -> Result<PathBuf, Error> {
        self.candidates
            .iter()
            .find(|p| p.is_file())
            .cloned()
            .ok_or_else(|| Error::MissingFile {
                what: format!("FMU \"{}\"", self.name),
                path: self.path.clone(),
                tried: self.candidates.clone(),
                location: Some(self.location.clone()),
            })
    }
}

/// Where an FMU path `written` in a file of directory `dir` is looked for, in order: as
/// written if absolute; else beside the file, then for a path starting with `target/` under
/// the relocated Cargo target directory `target_dir` (before the workspace's own `target/`,
/// which then holds stale products if any), then under the workspace root.
fn fmu_candidates(
    written: &Path,
    dir: &Path,
    target_dir: Option<&Path>,
    workspace: Option<&Path>,
) -> Vec<PathBuf> {
    if written.is_absolute() {
        return vec![written.to_path_buf()];
    }
    let mut candidates = vec![dir.join(written)];
    if let (Ok(rest), Some(target)) = (written.strip_prefix("target"), target_dir) {
        candidates.push(target.join(rest));
    }
    if let Some(ws) = workspace {
        candidates.push(ws.join(written));
    }
    candidates
}

/// One `[[connection]]`.
#[derive(Debug, Clone, PartialEq)]
pub struct ConnectionSpec {
    /// Source `instance.variable`.
    pub from: VarRef,
    /// Destination `instance.variable` (an input).
    pub to: VarRef,
    /// Where it was written.
    pub location: Location,
}

/// `[step]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StepSpec {
    /// Fixed or variable.
    pub policy: StepPolicy,
    /// Nominal macro step, s.
    pub size: f64,
    /// Smallest macro step for the variable policy, s (default `size / 100`).
    pub min_size: f64,
    /// Use `min_size` while any of these holds (variable policy).
    pub refine_when: Vec<Located<Condition>>,
}

/// `[stop]`.
#[derive(Debug, Clone, PartialEq)]
pub struct StopSpec {
    /// Stop when this holds (after the gate opened).
    pub condition: Located<Condition>,
    /// Gate: the condition is only evaluated once this has held at least once.
    pub after: Option<Located<Condition>>,
}

/// `[output]`.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSpec {
    /// Recorded variables; empty means every numeric output of every FMU.
    pub variables: Vec<Located<VarRef>>,
    /// Recording interval, s; `None` records every macro step.
    pub interval: Option<f64>,
}

/// A loaded scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Scenario {
    /// Scenario name (the `name` key, else the file stem); names the output files.
    pub name: String,
    /// The scenario file (absolute when loaded from disk).
    pub file: PathBuf,
    /// Optional description.
    pub description: Option<String>,
    /// Start time, s (default 0).
    pub start_time: f64,
    /// Stop time, s.
    pub stop_time: f64,
    /// Relative tolerance passed to `fmi2SetupExperiment`, if given.
    pub tolerance: Option<f64>,
    /// Coupling scheme (default Gauss-Seidel).
    pub coupling: Coupling,
    /// Stepping order: indices into `fmus` (declaration order unless `order` is given).
    pub order: Vec<usize>,
    /// Sequential initialization order (`init_order`): each instance exits initialization
    /// mode in this order, with its connected inputs from the instances before it set while
    /// it is in initialization mode. `None`: all instances initialise with their start
    /// values, then one exchange in stepping order.
    pub init_order: Option<Vec<usize>>,
    /// Iterated initialization (`init_iterations`, default 0 = off): every instance enters
    /// initialization mode with its parameters (in `init_order` if given); then this many
    /// passes, each setting every instance's connected inputs and reading its outputs, then
    /// transferring every connection at once; then every instance exits initialization mode
    /// with the inputs of the last pass. The instances thus start from a common fixed point
    /// of their initial outputs when the passes converge; libcosim initialises this way,
    /// with one pass per FMU. The sequential exchange of `init_order` is then not made.
    pub init_iterations: u32,
    /// The FMU instances.
    pub fmus: Vec<FmuSpec>,
    /// The connections.
    pub connections: Vec<ConnectionSpec>,
    /// The step policy.
    pub step: StepSpec,
    /// The stop condition, if any.
    pub stop: Option<StopSpec>,
    /// What to record.
    pub output: OutputSpec,
}

// ----- raw TOML shape ------------------------------------------------------------------------

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScenario {
    name: Option<String>,
    description: Option<String>,
    start_time: Option<Spanned<f64>>,
    stop_time: Spanned<f64>,
    tolerance: Option<Spanned<f64>>,
    coupling: Option<Spanned<String>>,
    order: Option<Vec<Spanned<String>>>,
    init_order: Option<Vec<Spanned<String>>>,
    init_iterations: Option<Spanned<i64>>,
    #[serde(default)]
    include: Vec<Spanned<String>>,
    #[serde(default)]
    fmu: Vec<Spanned<RawFmu>>,
    #[serde(default)]
    connection: Vec<Spanned<RawConnection>>,
    step: Spanned<RawStep>,
    stop: Option<RawStop>,
    output: Option<RawOutput>,
}

/// An included file (`include = ["..."]`): FMUs, connections and orders only.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawInclude {
    description: Option<String>,
    order: Option<Vec<Spanned<String>>>,
    init_order: Option<Vec<Spanned<String>>>,
    #[serde(default)]
    fmu: Vec<Spanned<RawFmu>>,
    #[serde(default)]
    connection: Vec<Spanned<RawConnection>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFmu {
    name: Spanned<String>,
    path: Option<Spanned<String>>,
    logging: Option<bool>,
    #[serde(default)]
    parameters: BTreeMap<String, Spanned<toml::Value>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawConnection {
    from: Spanned<String>,
    to: Spanned<String>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStep {
    policy: Option<Spanned<String>>,
    size: Spanned<f64>,
    min_size: Option<Spanned<f64>>,
    #[serde(default)]
    refine_when: Vec<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStop {
    condition: Spanned<String>,
    after: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawOutput {
    #[serde(default)]
    variables: Vec<Spanned<String>>,
    interval: Option<Spanned<f64>>,
}

/// Maps byte offsets to 1-based lines.
struct Lines<'a> {
    file: &'a Path,
    starts: Vec<usize>,
}

impl<'a> Lines<'a> {
    fn new(file: &'a Path, text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(text.match_indices('\n').map(|(i, _)| i + 1));
        Lines { file, starts }
    }

    fn line(&self, offset: usize) -> usize {
        match self.starts.binary_search(&offset) {
            Ok(i) => i + 1,
            Err(i) => i,
        }
    }

    fn at(&self, span: std::ops::Range<usize>, field: impl Into<String>) -> Location {
        Location {
            file: self.file.to_path_buf(),
            line: Some(self.line(span.start)),
            field: field.into(),
        }
    }
}

/// Refuses the TOML literals `nan` and `inf` (with any sign) written as a value: no time,
/// step size, interval or parameter of a scenario may be non-finite (docs/robustness.md).
/// A scan of text that already parsed as TOML, skipping strings, comments, keys and table
/// headers, so that the error names the line and the key.
fn refuse_non_finite(lines: &Lines<'_>, text: &str) -> Result<(), Error> {
    let b = text.as_bytes();
    let is_tok = |c: u8| c.is_ascii_alphanumeric() || matches!(c, b'+' | b'-' | b'_' | b'.');
    let (mut i, mut depth, mut value_side, mut line_start) = (0, 0usize, false, true);
    let (mut key, mut key_from) = (String::new(), 0);
    while i < b.len() {
        if line_start {
            line_start = false;
            value_side = depth > 0;
            key_from = i;
            if depth == 0 && text[i..].trim_start_matches([' ', '\t']).starts_with('[') {
                while i < b.len() && b[i] != b'\n' {
                    i += 1; // a table header
                }
                continue;
            }
        }
        let c = b[i];
        match c {
            b'\n' => {
                line_start = true;
                i += 1;
            }
            b'#' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
            }
            b'"' | b'\'' => {
                let q = if c == b'"' { "\"\"\"" } else { "'''" };
                if text[i..].starts_with(q) {
                    let Some(end) = text[i + 3..].find(q) else {
                        return Ok(());
                    };
                    i += 3 + end + 3;
                } else {
                    i += 1;
                    while i < b.len() && b[i] != c && b[i] != b'\n' {
                        i += if c == b'"' && b[i] == b'\\' { 2 } else { 1 };
                    }
                    i += 1;
                }
            }
            b'=' => {
                let k = text[key_from..i].trim();
                key = k.rsplit([',', '{']).next().unwrap_or(k).trim().to_owned();
                value_side = true;
                i += 1;
            }
            b'[' | b'{' if value_side => {
                depth += 1;
                key_from = i + 1;
                i += 1;
            }
            b']' | b'}' if value_side => {
                depth = depth.saturating_sub(1);
                i += 1;
            }
            b',' => {
                key_from = i + 1;
                i += 1;
            }
            c if is_tok(c) => {
                let s = i;
                while i < b.len() && is_tok(b[i]) {
                    i += 1;
                }
                let tok = &text[s..i];
                if value_side
                    && !text[i..].trim_start_matches([' ', '\t']).starts_with('=')
                    && matches!(tok, "nan" | "+nan" | "-nan" | "inf" | "+inf" | "-inf")
                {
                    return Err(scenario_err(
                        lines.at(s..i, key.clone()),
                        format!("`{key} = {tok}`: numbers in a scenario must be finite"),
                    ));
                }
            }
            _ => i += 1,
        }
    }
    Ok(())
}

fn scenario_err(location: Location, message: impl Into<String>) -> Error {
    Error::Scenario {
        location,
        message: message.into(),
    }
}

/// A TOML syntax or shape error of `text` (read from `lines.file`), with its line and key.
fn syntax_err(lines: &Lines<'_>, text: &str, e: &toml::de::Error) -> Error {
    let line = e.span().map(|s| lines.line(s.start));
    // The key written on the offending line, if there is one.
    let field = line
        .and_then(|l| text.lines().nth(l - 1))
        .and_then(|l| l.split_once('=').map(|(k, _)| k.trim().to_owned()))
        .unwrap_or_default();
    scenario_err(
        Location {
            file: lines.file.to_path_buf(),
            line,
            field,
        },
        e.message().trim_end().to_owned(),
    )
}

/// An `[[fmu]]` entry after merging an including file's entry of the same name into it.
struct RawFmuMerged {
    name: Spanned<String>,
    span: std::ops::Range<usize>,
    /// (source of the path, path).
    path: Option<(usize, Spanned<String>)>,
    logging: bool,
    /// key → (source, index of the entry in its file, value).
    parameters: BTreeMap<String, (usize, usize, Spanned<toml::Value>)>,
}

impl RawFmuMerged {
    fn from_entry(f: Spanned<RawFmu>, src: usize, index: usize) -> Self {
        let span = f.span();
        let f = f.into_inner();
        RawFmuMerged {
            name: f.name,
            span,
            path: f.path.map(|p| (src, p)),
            logging: f.logging.unwrap_or(false),
            parameters: f
                .parameters
                .into_iter()
                .map(|(k, v)| (k, (src, index, v)))
                .collect(),
        }
    }

    /// Merge the including file's entry `f` (source `src`): its path, logging flag and
    /// parameters override.
    fn merge(&mut self, f: Spanned<RawFmu>, src: usize, index: usize) {
        let f = f.into_inner();
        if let Some(p) = f.path {
            self.path = Some((src, p));
        }
        if let Some(l) = f.logging {
            self.logging = l;
        }
        for (k, v) in f.parameters {
            self.parameters.insert(k, (src, index, v));
        }
    }
}

/// The nearest ancestor of `start` whose `Cargo.toml` declares `[workspace]`.
fn workspace_root(start: &Path) -> Option<PathBuf> {
    let mut dir = Some(start);
    while let Some(d) = dir {
        let manifest = d.join("Cargo.toml");
        let is_workspace = std::fs::read_to_string(&manifest)
            .map(|text| text.lines().any(|l| l.trim() == "[workspace]"))
            .unwrap_or(false);
        if is_workspace {
            return Some(d.to_path_buf());
        }
        dir = d.parent();
    }
    None
}

impl Scenario {
    /// Reads and checks a scenario file.
    pub fn load(path: impl AsRef<Path>) -> Result<Scenario, Error> {
        let path = path.as_ref();
        if !path.is_file() {
            return Err(Error::MissingFile {
                what: "scenario".into(),
                path: path.to_path_buf(),
                tried: vec![path.to_path_buf()],
                location: None,
            });
        }
        let text = std::fs::read_to_string(path).map_err(io_err(path))?;
        let abs = std::fs::canonicalize(path).map_err(io_err(path))?;
        Self::parse(&text, &abs)
    }

    /// Parses scenario text as if read from `file` (relative FMU paths resolve against
    /// `file`'s directory, then against the enclosing Cargo workspace root).
    pub fn parse(text: &str, file: &Path) -> Result<Scenario, Error> {
        let lines = Lines::new(file, text);
        let raw: RawScenario = toml::from_str(text).map_err(|e| syntax_err(&lines, text, &e))?;
        refuse_non_finite(&lines, text)?;
        let whole = Location {
            file: file.to_path_buf(),
            line: None,
            field: String::new(),
        };
        let base_dir = file.parent().map(Path::to_path_buf).unwrap_or_default();
        let workspace = workspace_root(&base_dir);

        // ---- included files (FMUs and connections first, parameters merged by instance)
        let mut inc_paths: Vec<PathBuf> = Vec::new();
        let mut inc_texts: Vec<String> = Vec::new();
        for (i, inc) in raw.include.iter().enumerate() {
            let location = lines.at(inc.span(), format!("include[{i}]"));
            let written = PathBuf::from(inc.get_ref());
            let cand = if written.is_absolute() {
                written.clone()
            } else {
                base_dir.join(&written)
            };
            if !cand.is_file() {
                return Err(Error::MissingFile {
                    what: "included scenario file".into(),
                    path: written,
                    tried: vec![cand],
                    location: Some(location),
                });
            }
            let t = std::fs::read_to_string(&cand).map_err(io_err(&cand))?;
            inc_paths.push(std::fs::canonicalize(&cand).unwrap_or(cand));
            inc_texts.push(t);
        }
        let inc_lines: Vec<Lines<'_>> = inc_paths
            .iter()
            .zip(&inc_texts)
            .map(|(p, t)| Lines::new(p, t))
            .collect();
        let mut includes: Vec<RawInclude> = Vec::new();
        for (l, t) in inc_lines.iter().zip(&inc_texts) {
            includes.push(toml::from_str(t).map_err(|e| syntax_err(l, t, &e))?);
            refuse_non_finite(l, t)?;
        }
        // Every source: its lines, and its directory for relative FMU paths.
        let mut srcs: Vec<(&Lines<'_>, PathBuf)> = inc_lines
            .iter()
            .map(|l| {
                (
                    l,
                    l.file.parent().map(Path::to_path_buf).unwrap_or_default(),
                )
            })
            .collect();
        srcs.push((&lines, base_dir.clone()));
        let main_src = srcs.len() - 1;

        // (source, index in its file, entry); the including file's entries with the name of
        // an included entry are merged into it.
        let mut entries: Vec<(usize, usize, RawFmuMerged)> = Vec::new();
        let mut raw_conns: Vec<(usize, usize, Spanned<RawConnection>)> = Vec::new();
        let mut raw_order: Option<(usize, Vec<Spanned<String>>)> = None;
        let mut raw_init_order: Option<(usize, Vec<Spanned<String>>)> = None;
        let mut description = None;
        for (si, inc) in includes.into_iter().enumerate() {
            for (i, f) in inc.fmu.into_iter().enumerate() {
                entries.push((si, i, RawFmuMerged::from_entry(f, si, i)));
            }
            for (i, c) in inc.connection.into_iter().enumerate() {
                raw_conns.push((si, i, c));
            }
            if let Some(o) = inc.order {
                raw_order = Some((si, o));
            }
            if let Some(o) = inc.init_order {
                raw_init_order = Some((si, o));
            }
            if inc.description.is_some() {
                description = inc.description;
            }
        }
        let n_included = entries.len();
        for (i, f) in raw.fmu.into_iter().enumerate() {
            let name = f.get_ref().name.get_ref().clone();
            if let Some(e) = entries[..n_included]
                .iter_mut()
                .find(|(_, _, e)| e.name.get_ref() == &name)
            {
                e.2.merge(f, main_src, i);
            } else {
                entries.push((main_src, i, RawFmuMerged::from_entry(f, main_src, i)));
            }
        }
        for (i, c) in raw.connection.into_iter().enumerate() {
            raw_conns.push((main_src, i, c));
        }
        if let Some(o) = raw.order {
            raw_order = Some((main_src, o));
        }
        if let Some(o) = raw.init_order {
            raw_init_order = Some((main_src, o));
        }
        if raw.description.is_some() {
            description = raw.description;
        }

        // ---- FMUs
        if entries.is_empty() {
            return Err(scenario_err(
                whole.with_field("fmu"),
                "the scenario has no [[fmu]] entries",
            ));
        }
        let mut fmus: Vec<FmuSpec> = Vec::new();
        for (si, i, f) in entries {
            let (lines, _) = &srcs[si];
            let field = format!("fmu[{i}].name");
            let name = f.name.get_ref().clone();
            if name.is_empty() || name.contains('.') || name.contains(char::is_whitespace) {
                return Err(scenario_err(
                    lines.at(f.name.span(), field),
                    format!("instance name \"{name}\" must be non-empty without dots or spaces"),
                ));
            }
            if fmus.iter().any(|o| o.name == name) {
                return Err(scenario_err(
                    lines.at(f.name.span(), field),
                    format!("duplicate instance name \"{name}\""),
                ));
            }
            let Some((psrc, path)) = &f.path else {
                return Err(scenario_err(
                    lines.at(f.span.clone(), format!("fmu[{i}].path")),
                    format!("[[fmu]] \"{name}\" has no path (and no included entry of that name)"),
                ));
            };
            let pdir = &srcs[*psrc].1;
            let written = PathBuf::from(path.get_ref());
            let target_dir = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from);
            let candidates =
                fmu_candidates(&written, pdir, target_dir.as_deref(), workspace.as_deref());
            let mut parameters = Vec::new();
            for (key, (vsrc, vi, value)) in f.parameters {
                let location = srcs[vsrc]
                    .0
                    .at(value.span(), format!("fmu[{vi}].parameters.{key}"));
                let v = match value.into_inner() {
                    toml::Value::Float(x) => ParamValue::Real(x),
                    toml::Value::Integer(x) => ParamValue::Integer(x),
                    toml::Value::Boolean(x) => ParamValue::Boolean(x),
                    toml::Value::String(x) => ParamValue::String(x),
                    other => {
                        return Err(scenario_err(
                            location,
                            format!(
                                "parameter values must be numbers, booleans or strings, not {}",
                                other.type_str()
                            ),
                        ));
                    }
                };
                parameters.push(Located {
                    value: (key, v),
                    location,
                });
            }
            fmus.push(FmuSpec {
                name,
                path: written,
                candidates,
                parameters,
                logging: f.logging,
                location: lines.at(f.span.clone(), format!("fmu[{i}]")),
            });
        }
        let names: Vec<String> = fmus.iter().map(|f| f.name.clone()).collect();
        let check_instance = |r: &VarRef, location: &Location| -> Result<(), Error> {
            if names.contains(&r.instance) {
                Ok(())
            } else {
                let mut known = closest(&r.instance, names.iter().map(String::as_str), 3)
                    .into_iter()
                    .map(str::to_owned)
                    .collect::<Vec<_>>();
                for n in &names {
                    if !known.contains(n) {
                        known.push(n.clone());
                    }
                }
                Err(Error::UnknownInstance {
                    name: r.instance.clone(),
                    known,
                    location: Some(location.clone()),
                })
            }
        };
        let var_ref_in = |lines: &Lines<'_>,
                          s: &Spanned<String>,
                          field: String|
         -> Result<Located<VarRef>, Error> {
            let location = lines.at(s.span(), field);
            let r = VarRef::parse(s.get_ref()).map_err(|e| scenario_err(location.clone(), e))?;
            check_instance(&r, &location)?;
            Ok(Located { value: r, location })
        };
        let var_ref = |s: &Spanned<String>, field: String| -> Result<Located<VarRef>, Error> {
            var_ref_in(&lines, s, field)
        };
        let condition = |s: &Spanned<String>, field: String| -> Result<Located<Condition>, Error> {
            let location = lines.at(s.span(), field);
            let c = Condition::parse(s.get_ref()).map_err(|e| {
                scenario_err(location.clone(), format!("in \"{}\": {e}", s.get_ref()))
            })?;
            for t in &c.terms {
                check_instance(&t.var, &location)?;
            }
            Ok(Located { value: c, location })
        };

        // ---- connections
        let mut connections = Vec::new();
        let mut driven: HashSet<VarRef> = HashSet::new();
        for (si, i, c) in &raw_conns {
            let l = srcs[*si].0;
            let c_in = c.get_ref();
            let from = var_ref_in(l, &c_in.from, format!("connection[{i}].from"))?;
            let to = var_ref_in(l, &c_in.to, format!("connection[{i}].to"))?;
            if !driven.insert(to.value.clone()) {
                return Err(scenario_err(
                    to.location,
                    format!("input {} is connected more than once", to.value),
                ));
            }
            connections.push(ConnectionSpec {
                from: from.value,
                to: to.value,
                location: l.at(c.span(), format!("connection[{i}]")),
            });
        }

        // ---- times
        let start_time = raw.start_time.as_ref().map(|s| *s.get_ref()).unwrap_or(0.0);
        let stop_time = *raw.stop_time.get_ref();
        if !(stop_time.is_finite() && stop_time > start_time) {
            return Err(scenario_err(
                lines.at(raw.stop_time.span(), "stop_time"),
                format!(
                    "stop_time ({stop_time}) must be finite and greater than start_time ({start_time})"
                ),
            ));
        }
        let init_iterations = match &raw.init_iterations {
            None => 0,
            Some(n) => u32::try_from(*n.get_ref())
                .ok()
                .filter(|&n| n <= 1000)
                .ok_or_else(|| {
                    scenario_err(
                        lines.at(n.span(), "init_iterations"),
                        format!(
                            "init_iterations must be a whole number from 0 to 1000, got {}",
                            n.get_ref()
                        ),
                    )
                })?,
        };
        if let Some(t) = &raw.tolerance {
            if t.get_ref().is_nan() || *t.get_ref() <= 0.0 {
                return Err(scenario_err(
                    lines.at(t.span(), "tolerance"),
                    "tolerance must be positive",
                ));
            }
        }

        // ---- coupling and order
        let coupling = match raw.coupling.as_ref() {
            None => Coupling::GaussSeidel,
            Some(c) => match c.get_ref().as_str() {
                "gauss-seidel" => Coupling::GaussSeidel,
                "jacobi" => Coupling::Jacobi,
                other => {
                    return Err(scenario_err(
                        lines.at(c.span(), "coupling"),
                        format!("coupling \"{other}\" is not one of \"gauss-seidel\", \"jacobi\""),
                    ));
                }
            },
        };
        let parse_order =
            |list: &(usize, Vec<Spanned<String>>), key: &str| -> Result<Vec<usize>, Error> {
                let (si, list) = list;
                let l = srcs[*si].0;
                let mut order = Vec::new();
                for (i, n) in list.iter().enumerate() {
                    let location = l.at(n.span(), format!("{key}[{i}]"));
                    let Some(idx) = names.iter().position(|x| x == n.get_ref()) else {
                        return Err(Error::UnknownInstance {
                            name: n.get_ref().clone(),
                            known: names.clone(),
                            location: Some(location),
                        });
                    };
                    if order.contains(&idx) {
                        return Err(scenario_err(
                            location,
                            format!("\"{}\" appears twice in {key}", n.get_ref()),
                        ));
                    }
                    order.push(idx);
                }
                if order.len() != fmus.len() {
                    let missing: Vec<&str> = names
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| !order.contains(i))
                        .map(|(_, n)| n.as_str())
                        .collect();
                    let at = list
                        .first()
                        .map_or_else(|| whole.with_field(key), |n| l.at(n.span(), key.to_owned()));
                    return Err(scenario_err(
                        at,
                        format!(
                            "{key} must list every instance; missing: {}",
                            missing.join(", ")
                        ),
                    ));
                }
                Ok(order)
            };
        let order = match &raw_order {
            None => (0..fmus.len()).collect(),
            Some(list) => parse_order(list, "order")?,
        };
        let init_order = match &raw_init_order {
            None => None,
            Some(list) => Some(parse_order(list, "init_order")?),
        };

        // ---- step
        let raw_step = raw.step.get_ref();
        let policy = match raw_step.policy.as_ref() {
            None => StepPolicy::Fixed,
            Some(p) => match p.get_ref().as_str() {
                "fixed" => StepPolicy::Fixed,
                "variable" => StepPolicy::Variable,
                other => {
                    return Err(scenario_err(
                        lines.at(p.span(), "step.policy"),
                        format!("step policy \"{other}\" is not one of \"fixed\", \"variable\""),
                    ));
                }
            },
        };
        let size = *raw_step.size.get_ref();
        if !(size.is_finite() && size > 0.0) {
            return Err(scenario_err(
                lines.at(raw_step.size.span(), "step.size"),
                "step size must be positive",
            ));
        }
        let min_size = match &raw_step.min_size {
            None => size / 100.0,
            Some(m) => {
                let v = *m.get_ref();
                if !(v > 0.0 && v <= size) {
                    return Err(scenario_err(
                        lines.at(m.span(), "step.min_size"),
                        format!("min_size ({v}) must be positive and at most size ({size})"),
                    ));
                }
                v
            }
        };
        let mut refine_when = Vec::new();
        for (i, c) in raw_step.refine_when.iter().enumerate() {
            refine_when.push(condition(c, format!("step.refine_when[{i}]"))?);
        }
        if policy == StepPolicy::Fixed && !refine_when.is_empty() {
            return Err(scenario_err(
                refine_when[0].location.clone(),
                "refine_when needs policy = \"variable\"",
            ));
        }

        // ---- stop
        let stop = match &raw.stop {
            None => None,
            Some(s) => Some(StopSpec {
                condition: condition(&s.condition, "stop.condition".into())?,
                after: s
                    .after
                    .as_ref()
                    .map(|a| condition(a, "stop.after".into()))
                    .transpose()?,
            }),
        };

        // ---- output
        let output = match &raw.output {
            None => OutputSpec {
                variables: Vec::new(),
                interval: None,
            },
            Some(o) => {
                let mut variables = Vec::new();
                for (i, v) in o.variables.iter().enumerate() {
                    variables.push(var_ref(v, format!("output.variables[{i}]"))?);
                }
                let interval = match &o.interval {
                    None => None,
                    Some(iv) => {
                        let v = *iv.get_ref();
                        if v.is_nan() || v <= 0.0 {
                            return Err(scenario_err(
                                lines.at(iv.span(), "output.interval"),
                                "output interval must be positive",
                            ));
                        }
                        Some(v)
                    }
                };
                OutputSpec {
                    variables,
                    interval,
                }
            }
        };

        let name = raw.name.clone().unwrap_or_else(|| {
            file.file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or_else(|| "scenario".into())
        });
        if name.is_empty() || name.contains(['/', '\\']) {
            return Err(scenario_err(
                whole.with_field("name"),
                format!("scenario name \"{name}\" cannot name a file"),
            ));
        }

        Ok(Scenario {
            name,
            file: file.to_path_buf(),
            description,
            start_time,
            stop_time,
            tolerance: raw.tolerance.map(|t| t.into_inner()),
            coupling,
            order,
            init_order,
            init_iterations,
            fmus,
            connections,
            step: StepSpec {
                policy,
                size,
                min_size,
                refine_when,
            },
            stop,
            output,
        })
    }

    /// The instance index of a name.
    pub fn instance_index(&self, name: &str) -> Option<usize> {
        self.fmus.iter().position(|f| f.name == name)
    }
}

impl Location {
    fn with_field(&self, field: &str) -> Location {
        Location {
            file: self.file.clone(),
            line: self.line,
            field: field.to_owned(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
name = "osc"
stop_time = 10
coupling = "jacobi"
order = ["spring", "mass"]

[step]
policy = "variable"
size = 0.01
min_size = 1e-4
refine_when = ["mass.x < 0.1"]

[stop]
condition = "mass.v < 0.1 and mass.x > -1"
after = "spring.contact"

[output]
variables = ["mass.x", "spring.F"]
interval = 0.05

[[fmu]]
name = "mass"
path = "fmus/Mass.fmu"
[fmu.parameters]
m = 2
x0 = 1.5
fixed = true
label = "a"

[[fmu]]
name = "spring"
path = "/abs/Spring.fmu"
logging = true

[[connection]]
from = "spring.F"
to = "mass.F"

[[connection]]
from = "mass.x"
to = "spring.x"
"#;

    fn parse(text: &str) -> Result<Scenario, Error> {
        Scenario::parse(text, Path::new("/nowhere/scen/osc.toml"))
    }

    fn err(text: &str) -> String {
        parse(text).unwrap_err().to_string()
    }

    #[test]
    fn parses_a_full_scenario() {
        let s = parse(GOOD).unwrap();
        assert_eq!(s.name, "osc");
        assert_eq!((s.start_time, s.stop_time), (0.0, 10.0));
        assert_eq!(s.coupling, Coupling::Jacobi);
        assert_eq!(s.order, vec![1, 0]);
        assert_eq!(
            s.fmus[0].candidates[0],
            PathBuf::from("/nowhere/scen/fmus/Mass.fmu")
        );
        assert_eq!(s.fmus[1].candidates, vec![PathBuf::from("/abs/Spring.fmu")]);
        assert!(s.fmus[1].logging && !s.fmus[0].logging);
        let params: Vec<_> = s.fmus[0]
            .parameters
            .iter()
            .map(|p| p.value.clone())
            .collect();
        assert!(params.contains(&("m".into(), ParamValue::Integer(2))));
        assert!(params.contains(&("x0".into(), ParamValue::Real(1.5))));
        assert!(params.contains(&("fixed".into(), ParamValue::Boolean(true))));
        assert!(params.contains(&("label".into(), ParamValue::String("a".into()))));
        let m = s.fmus[0]
            .parameters
            .iter()
            .find(|p| p.value.0 == "m")
            .unwrap();
        assert_eq!(m.location.line, Some(25));
        assert_eq!(s.connections.len(), 2);
        assert_eq!(s.connections[0].from.to_string(), "spring.F");
        assert_eq!(s.connections[1].location.line, Some(39));
        assert_eq!(s.step.policy, StepPolicy::Variable);
        assert_eq!((s.step.size, s.step.min_size), (0.01, 1e-4));
        assert_eq!(s.step.refine_when.len(), 1);
        let stop = s.stop.as_ref().unwrap();
        assert_eq!(stop.condition.value.terms.len(), 2);
        assert_eq!(
            stop.after.as_ref().unwrap().value.terms[0].var.variable,
            "contact"
        );
        assert_eq!(s.output.variables.len(), 2);
        assert_eq!(s.output.interval, Some(0.05));
    }

    #[test]
    fn defaults() {
        let s =
            parse("stop_time = 1.0\n[step]\nsize = 0.1\n[[fmu]]\nname = \"a\"\npath = \"a.fmu\"\n")
                .unwrap();
        assert_eq!(s.name, "osc");
        assert_eq!(s.coupling, Coupling::GaussSeidel);
        assert_eq!(s.step.policy, StepPolicy::Fixed);
        assert_eq!(s.step.min_size, 0.001);
        assert_eq!(s.order, vec![0]);
        assert_eq!(s.init_iterations, 0);
        assert!(s.stop.is_none() && s.output.variables.is_empty() && s.output.interval.is_none());
    }

    #[test]
    fn fmu_paths_prefer_the_relocated_target_directory() {
        let (dir, ws) = (Path::new("/ws/scenarios"), Path::new("/ws"));
        let tgt = Path::new("/tmp/tgt");
        let c = fmu_candidates(Path::new("target/fmu/A.fmu"), dir, Some(tgt), Some(ws));
        assert_eq!(
            c,
            [
                PathBuf::from("/ws/scenarios/target/fmu/A.fmu"),
                PathBuf::from("/tmp/tgt/fmu/A.fmu"),
                PathBuf::from("/ws/target/fmu/A.fmu"),
            ]
        );
        // Not a build product: no target directory candidate.
        let c = fmu_candidates(Path::new("fmus/A.fmu"), dir, Some(tgt), Some(ws));
        assert_eq!(
            c,
            [
                PathBuf::from("/ws/scenarios/fmus/A.fmu"),
                PathBuf::from("/ws/fmus/A.fmu"),
            ]
        );
        let c = fmu_candidates(Path::new("/abs/A.fmu"), dir, Some(tgt), Some(ws));
        assert_eq!(c, [PathBuf::from("/abs/A.fmu")]);
        let c = fmu_candidates(Path::new("target/fmu/A.fmu"), dir, None, None);
        assert_eq!(c, [PathBuf::from("/ws/scenarios/target/fmu/A.fmu")]);
    }

    #[test]
    fn init_iterations_are_a_whole_number_up_to_1000() {
        let base =
            "stop_time = 1.0\nINIT\n[step]\nsize = 0.1\n[[fmu]]\nname = \"a\"\npath = \"a.fmu\"\n";
        let s = parse(&base.replace("INIT", "init_iterations = 4")).unwrap();
        assert_eq!(s.init_iterations, 4);
        for bad in ["-1", "1001"] {
            let e = err(&base.replace("INIT", &format!("init_iterations = {bad}")));
            assert!(
                e.contains("osc.toml:2 (init_iterations)") && e.contains(bad),
                "{e}"
            );
        }
        let e = err(&base.replace("INIT", "init_iterations = 2.5"));
        assert!(e.contains("osc.toml:2"), "{e}");
    }

    #[test]
    fn syntax_and_field_errors_name_the_line() {
        let e = err(&GOOD.replace("size = 0.01", "sise = 0.01"));
        assert!(
            e.contains("osc.toml:9 (sise)") && e.contains("unknown field") && e.contains("sise"),
            "{e}"
        );
        let e = err(&GOOD.replace("stop_time = 10", "stop_time = \"ten\""));
        assert!(e.contains("osc.toml:3") && e.contains("stop_time"), "{e}");
        let e = err("[step]\nsize = 1\n");
        assert!(e.contains("missing field `stop_time`"), "{e}");
        let e = err(&GOOD.replace("coupling = \"jacobi\"", "coupling = \"newton\""));
        assert!(e.contains(":4") && e.contains("\"newton\""), "{e}");
        let e = err(&GOOD.replace("policy = \"variable\"", "policy = \"adaptive\""));
        assert!(e.contains(":8 (step.policy)"), "{e}");
    }

    #[test]
    fn semantic_errors() {
        let e = err(&GOOD.replace("from = \"spring.F\"", "from = \"sprung.F\""));
        assert!(
            e.contains("unknown FMU instance \"sprung\"")
                && e.contains("spring")
                && e.contains(":36 (connection[0].from)"),
            "{e}"
        );
        let e = err(&GOOD.replace("from = \"spring.F\"", "from = \"springF\""));
        assert!(
            e.contains("not of the form instance.variable") && e.contains("connection[0].from"),
            "{e}"
        );
        let e = err(&GOOD.replace("to = \"spring.x\"", "to = \"mass.F\""));
        assert!(e.contains("connected more than once"), "{e}");
        let e = err(&GOOD.replace("order = [\"spring\", \"mass\"]", "order = [\"spring\"]"));
        assert!(e.contains("missing: mass"), "{e}");
        let e = err(&GOOD.replace(
            "order = [\"spring\", \"mass\"]",
            "order = [\"spring\", \"spring\"]",
        ));
        assert!(e.contains("twice"), "{e}");
        let e = err(&GOOD.replace("min_size = 1e-4", "min_size = 1"));
        assert!(e.contains("min_size"), "{e}");
        let e = err(&GOOD.replace("mass.v < 0.1 and", "mass.v < 0.1 or"));
        assert!(e.contains("stop.condition") && e.contains("\"or\""), "{e}");
        let e = err(&GOOD.replace("name = \"spring\"", "name = \"mass\""));
        assert!(e.contains("duplicate instance name"), "{e}");
        let e = err(&GOOD.replace("name = \"spring\"", "name = \"spr.ing\""));
        assert!(e.contains("without dots"), "{e}");
        let e = err(&GOOD.replace("stop_time = 10", "stop_time = -1"));
        assert!(e.contains("greater than start_time"), "{e}");
        let e = err(&GOOD.replace("label = \"a\"", "label = [1]"));
        assert!(
            e.contains("fmu[0].parameters.label") && e.contains("array"),
            "{e}"
        );
        let e = err(&GOOD.replace("policy = \"variable\"", "policy = \"fixed\""));
        assert!(e.contains("refine_when needs"), "{e}");
    }

    #[test]
    fn missing_fmu_lists_tried_paths() {
        let s = parse(GOOD).unwrap();
        let e = s.fmus[0].resolved_path().unwrap_err().to_string();
        assert!(
            e.contains("FMU \"mass\"") && e.contains("/nowhere/scen/fmus/Mass.fmu"),
            "{e}"
        );
        assert!(
            Scenario::load("/nowhere/x.toml")
                .unwrap_err()
                .to_string()
                .contains("scenario: file")
        );
    }

    #[test]
    fn include_prepends_and_merges() {
        let dir = std::env::temp_dir().join(format!("master-include-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("system.toml"),
            "order = [\"spring\", \"mass\"]\ninit_order = [\"mass\", \"spring\"]\n\n[[fmu]]\nname = \"mass\"\npath = \"fmus/Mass.fmu\"\n[fmu.parameters]\nm = 2\nk = 3\n\n[[fmu]]\nname = \"spring\"\npath = \"/abs/Spring.fmu\"\n\n[[connection]]\nfrom = \"spring.F\"\nto = \"mass.F\"\n",
        )
        .unwrap();
        let main = "include = [\"system.toml\"]\nstop_time = 1\n[step]\nsize = 0.1\n\n[[fmu]]\nname = \"mass\"\n[fmu.parameters]\nk = 5\n\n[[fmu]]\nname = \"extra\"\npath = \"x.fmu\"\n\n[[connection]]\nfrom = \"mass.x\"\nto = \"spring.x\"\n";
        // The included order lacks "extra": the error names the included file and line.
        let e = Scenario::parse(main, &dir.join("main.toml"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("system.toml:1 (order)") && e.contains("missing: extra"),
            "{e}"
        );
        let bad = main.replace("[[fmu]]\nname = \"extra\"\npath = \"x.fmu\"\n", "");
        let s = Scenario::parse(&bad, &dir.join("main.toml")).unwrap();
        let names: Vec<&str> = s.fmus.iter().map(|f| f.name.as_str()).collect();
        assert_eq!(names, ["mass", "spring"]);
        assert_eq!(s.fmus[0].candidates[0], dir.join("fmus/Mass.fmu"));
        let p = |k: &str| {
            s.fmus[0]
                .parameters
                .iter()
                .find(|p| p.value.0 == k)
                .unwrap()
                .clone()
        };
        assert_eq!(p("m").value.1, ParamValue::Integer(2));
        assert!(p("m").location.file.ends_with("system.toml"));
        assert_eq!(p("m").location.line, Some(8));
        assert_eq!(p("k").value.1, ParamValue::Integer(5));
        assert!(p("k").location.file.ends_with("main.toml"));
        assert_eq!(p("k").location.line, Some(9));
        assert_eq!(s.connections.len(), 2);
        assert_eq!(s.connections[0].from.to_string(), "spring.F");
        assert!(s.connections[0].location.file.ends_with("system.toml"));
        assert_eq!(s.connections[1].from.to_string(), "mass.x");
        assert_eq!(s.order, vec![1, 0]);
        assert_eq!(s.init_order, Some(vec![0, 1]));
        let e = Scenario::parse(
            &bad.replace("from = \"mass.x\"", "from = \"mas.x\""),
            &dir.join("main.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("main.toml:13 (connection[0].from)"), "{e}");
        std::fs::write(
            dir.join("system.toml"),
            "[[fmu]]\nname = \"mass\"\npath = 3\n",
        )
        .unwrap();
        let e = Scenario::parse(&bad, &dir.join("main.toml"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("system.toml:3"), "{e}");
        let e = Scenario::parse(
            "include = [\"nope.toml\"]\nstop_time = 1\n[step]\nsize = 0.1\n",
            &dir.join("main.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("nope.toml"), "{e}");
        let e = Scenario::parse(
            "stop_time = 1\n[step]\nsize = 0.1\n[[fmu]]\nname = \"a\"\n",
            &dir.join("main.toml"),
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("main.toml:4 (fmu[0].path)"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
