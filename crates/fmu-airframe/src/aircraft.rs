//! Loading a vehicle from a data folder `data/aircraft/<name>/`.
//!
//! A folder holds four TOML files (other files, e.g. `gear.toml` and
//! `actuators.toml`, belong to other FMUs and are ignored here):
//!
//! - `geometry.toml`: reference geometry (`area` m², `span` m, `chord` m,
//!   `moment_point` [x, y, z] m in the structural frame R: origin at the nose,
//!   x forward, y right, z down), `wing_point` (R, the point whose height above
//!   the runway gives h/b for ground effect), `min_airspeed` (m/s, floor of V in
//!   the non-dimensional rates) and an optional `[ground]` table (`cg_height` m
//!   of the CG above the runway at rest on the gear, `pitch` rad).
//! - `mass.toml`: `empty_mass` kg, `empty_cg` (m), `[empty_inertia]` with `ixx`,
//!   `iyy`, `izz`, `ixz` (kg·m², Ixz = ∫xz dm), `payload_cg`, `max_payload`,
//!   `default_payload`, `default_fuel` (kg), and `[[tank]]` entries (`name`,
//!   `capacity` kg, `position` (m), `priority`: lower feeds first).
//! - `engines.toml` (optional; no file = unpowered): `[[engine]]` entries with
//!   `name`, `position` (m, R), `direction` (unit vector, body axes),
//!   `max_thrust` N, `bypass_ratio`, `idle_fraction`, `n1_idle`,
//!   `thrust_exponent`, `tau_n1` and `tau` (s), `accel_rate` and `decel_rate`
//!   (N1 fraction/s), `reverse_k`, `reverse_deploy_time`, `reverse_stow_time` (s),
//!   a `[engine.lapse]` table (`model = "mattingly"` with `throttle_ratio`, or
//!   `"bartel_young"` with `cruise_mach`, `cruise_altitude` m, `cruise_thrust` N)
//!   and a `[engine.fuel]` table (`model = "tsfc"` with `scale`, `idle_flow` kg/s,
//!   or `"icao"` with `ff_idle`, `ff_approach`, `ff_climb`, `ff_takeoff` kg/s and
//!   `alt_coeff` kg/(s·kN·m)).
//! - `aero.toml`: an optional `[ground_effect]` table (`model` = `"none"`,
//!   `"wieselsberger"`, `"phillips_hunsaker"` or `"mccormick"`, `aspect_ratio`,
//!   `taper_ratio`, `induced_k`) and arrays of terms `[[CL]]`, `[[CD]]`, `[[CY]]`,
//!   `[[Cl]]`, `[[Cm]]`, `[[Cn]]`. A term has a `name`, optional `multiply`
//!   (list of variable names) and either
//!   - `value = 0.05` (a constant), or
//!   - `inputs = ["alpha", "mach"]`, `breakpoints = [[...], [...]]` (one strictly
//!     increasing list per input) and `values` (nested arrays, first input
//!     outermost, or one flat row-major list), or
//!   - `inputs = [...]` and `csv = "file.csv"` (1 or 2 inputs). A 1-input CSV has two
//!     columns `x, value`; a 2-input CSV has a header row `name, y1, y2, …` with the
//!     second input's breakpoints, then one row per first-input breakpoint
//!     `x, v(x, y1), v(x, y2), …`. Lines starting with `#` are comments.
//!
//!   Variable names: see [`crate::aero::Var::ALL`] (`alpha`, `beta`, `abs_beta`,
//!   `mach`, `reynolds`, `altitude`, `flap`, `slat`, `elevator`, `stabilizer`,
//!   `aileron_left`, `aileron_right`, `rudder`, `spoiler`, `gear`, `p_hat`, `q_hat`,
//!   `r_hat`, `alpha_dot_hat`, `h_over_b`). All angles in rad.
//!
//! Every number must be finite and at most 1e12 in magnitude, and each key has its physical
//! range (docs/data-formats.md lists them): e.g. `engine.<name>.idle_fraction` in [0, 1),
//! `default_fuel` at most what the tanks hold. Every error names the file, the line and the
//! field, with the value and the allowed range:
//! `engines.toml:10: field `engine.left.idle_fraction`: must be in [0, 1), got 1.3`.

use std::fmt;
use std::path::{Path, PathBuf};

use environment::Vec3;
use serde::Deserialize;
use toml::Spanned;

use crate::aero::{AeroModel, GroundEffect, GroundEffectModel, Reference, Term, Var};
use crate::engine::{EngineData, FuelModel, Lapse};
use crate::mass::{MassData, Tank, inertia_tensor};
use crate::table::Table;

/// A data-folder error: file, line (1-based, 0 if unknown), field and message.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadError {
    /// File that failed.
    pub file: PathBuf,
    /// Line number (1-based; 0 when not known).
    pub line: usize,
    /// Field (key) concerned, if known.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: field `{}`: {}",
            self.file.display(),
            self.line,
            self.field,
            self.message
        )
    }
}

impl std::error::Error for LoadError {}

/// Initial placement on the ground.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroundPose {
    /// CG height above the runway at rest (m).
    pub cg_height: f64,
    /// Pitch attitude at rest (rad).
    pub pitch: f64,
}

/// A complete vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Aircraft {
    /// Folder name.
    pub name: String,
    /// Aerodynamic model.
    pub aero: AeroModel,
    /// Engines (possibly none).
    pub engines: Vec<EngineData>,
    /// Mass data.
    pub mass: MassData,
    /// Wing point for the ground-effect height (R, m).
    pub wing_point: Vec3,
    /// Default payload (kg).
    pub default_payload: f64,
    /// Default fuel (kg).
    pub default_fuel: f64,
    /// Pose at rest on the runway, if given.
    pub ground: Option<GroundPose>,
}

// ---------------------------------------------------------------- raw files

/// A number with its place in the file, for range errors at its line.
type Num = Spanned<f64>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GeometryFile {
    area: Num,
    span: Num,
    chord: Num,
    moment_point: [f64; 3],
    wing_point: Option<[f64; 3]>,
    /// Default 1 m/s.
    min_airspeed: Option<Num>,
    ground: Option<GroundRaw>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GroundRaw {
    cg_height: Num,
    pitch: Num,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InertiaRaw {
    ixx: Num,
    iyy: Num,
    izz: Num,
    /// Default 0.
    ixz: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TankRaw {
    name: String,
    capacity: Num,
    position: [f64; 3],
    #[serde(default)]
    priority: u32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MassFile {
    empty_mass: Num,
    empty_cg: [f64; 3],
    empty_inertia: InertiaRaw,
    #[serde(default)]
    payload_cg: Option<[f64; 3]>,
    /// The three below default to 0.
    max_payload: Option<Num>,
    default_payload: Option<Num>,
    default_fuel: Option<Num>,
    #[serde(default)]
    tank: Vec<TankRaw>,
}

// The fields of the two internally tagged tables below cannot be `Spanned` (serde buffers
// them before toml could attach a span); the whole table is, and `key_in` finds a key's line
// inside it.

#[derive(Deserialize)]
#[serde(deny_unknown_fields, tag = "model", rename_all = "snake_case")]
enum LapseRaw {
    Mattingly {
        #[serde(default = "one")]
        throttle_ratio: f64,
    },
    BartelYoung {
        cruise_mach: f64,
        cruise_altitude: f64,
        cruise_thrust: Option<f64>,
    },
}

fn one() -> f64 {
    1.0
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, tag = "model", rename_all = "snake_case")]
enum FuelRaw {
    Tsfc {
        scale: f64,
        idle_flow: f64,
    },
    Icao {
        ff_idle: f64,
        ff_approach: f64,
        ff_climb: f64,
        ff_takeoff: f64,
        alt_coeff: f64,
    },
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EngineRaw {
    name: String,
    position: [f64; 3],
    direction: Spanned<[f64; 3]>,
    max_thrust: Num,
    bypass_ratio: Num,
    idle_fraction: Num,
    n1_idle: Num,
    thrust_exponent: Num,
    tau_n1: Spanned<Vec<Num>>,
    tau: Vec<Num>,
    accel_rate: Num,
    decel_rate: Num,
    reverse_k: Num,
    reverse_deploy_time: Num,
    reverse_stow_time: Num,
    lapse: Spanned<LapseRaw>,
    fuel: Spanned<FuelRaw>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct EnginesFile {
    #[serde(default)]
    engine: Vec<EngineRaw>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GroundEffectRaw {
    model: Spanned<String>,
    aspect_ratio: Option<Num>,
    taper_ratio: Option<Num>,
    induced_k: Option<Num>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TermRaw {
    name: Spanned<String>,
    inputs: Option<Spanned<Vec<String>>>,
    multiply: Option<Spanned<Vec<String>>>,
    value: Option<f64>,
    breakpoints: Option<Spanned<Vec<Vec<f64>>>>,
    values: Option<Spanned<toml::Value>>,
    csv: Option<Spanned<String>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct AeroFile {
    ground_effect: Option<GroundEffectRaw>,
    #[serde(default, rename = "CL")]
    cl: Vec<TermRaw>,
    #[serde(default, rename = "CD")]
    cd: Vec<TermRaw>,
    #[serde(default, rename = "CY")]
    cy: Vec<TermRaw>,
    #[serde(default, rename = "Cl")]
    c_roll: Vec<TermRaw>,
    #[serde(default, rename = "Cm")]
    cm: Vec<TermRaw>,
    #[serde(default, rename = "Cn")]
    cn: Vec<TermRaw>,
}

// ---------------------------------------------------------------- helpers

struct Src {
    file: PathBuf,
    text: String,
}

impl Src {
    fn read(path: PathBuf) -> Result<Self, LoadError> {
        let text = std::fs::read_to_string(&path).map_err(|e| LoadError {
            file: path.clone(),
            line: 0,
            field: String::new(),
            message: format!("cannot read: {e}"),
        })?;
        Ok(Self { file: path, text })
    }

    fn line_of(&self, offset: usize) -> usize {
        self.text[..offset.min(self.text.len())]
            .matches('\n')
            .count()
            + 1
    }

    fn err(
        &self,
        span: Option<std::ops::Range<usize>>,
        field: &str,
        message: impl Into<String>,
    ) -> LoadError {
        let line = span.map(|s| self.line_of(s.start)).unwrap_or(0);
        LoadError {
            file: self.file.clone(),
            line,
            field: field.to_string(),
            message: message.into(),
        }
    }

    fn parse<T: for<'de> Deserialize<'de>>(&self) -> Result<T, LoadError> {
        self.refuse_non_finite()?;
        toml::from_str(&self.text).map_err(|e| {
            let span = e.span();
            // The key on the offending line, if the line has one.
            let field = span
                .clone()
                .and_then(|s| {
                    let start = self.text[..s.start.min(self.text.len())]
                        .rfind('\n')
                        .map_or(0, |i| i + 1);
                    let line = self.text[start..].lines().next().unwrap_or("");
                    line.split_once('=').map(|(k, _)| k.trim().to_string())
                })
                .unwrap_or_default();
            let msg = e.message().to_string();
            let field = if field.is_empty() {
                msg.split('`').nth(1).unwrap_or("").to_string()
            } else {
                field
            };
            self.err(span, &field, msg)
        })
    }
}

impl Src {
    /// Refuse the TOML literals `nan` and `inf` (with or without a sign) anywhere on the
    /// value side, naming the line and the key: no number in an aircraft file may be
    /// non-finite. Comments, strings and table headers are skipped; multi-line arrays are
    /// followed by their bracket depth.
    fn refuse_non_finite(&self) -> Result<(), LoadError> {
        let mut depth = 0usize;
        let mut key = String::new();
        for (n, raw) in self.text.lines().enumerate() {
            let line = strip_comment(raw);
            let t = line.trim_start();
            if depth == 0 && t.starts_with('[') {
                continue; // a table header
            }
            let value = if depth == 0 {
                match t.split_once('=') {
                    Some((k, v)) => {
                        key = k.trim().to_string();
                        v
                    }
                    None => continue,
                }
            } else {
                t
            };
            let mut in_str: Option<char> = None;
            let mut tok = String::new();
            for c in value.chars().chain(std::iter::once(' ')) {
                if let Some(q) = in_str {
                    if c == q {
                        in_str = None;
                    }
                    continue;
                }
                if c.is_ascii_alphanumeric() || matches!(c, '+' | '-' | '_' | '.') {
                    tok.push(c);
                    continue;
                }
                let word = tok.trim_start_matches(['+', '-']);
                let huge = tok
                    .replace('_', "")
                    .parse::<f64>()
                    .is_ok_and(|x| x.abs() > MAX_MAGNITUDE);
                if word == "nan" || word == "inf" || huge {
                    return Err(LoadError {
                        file: self.file.clone(),
                        line: n + 1,
                        field: key.clone(),
                        message: if huge {
                            format!(
                                "`{tok}` is beyond any physical value here (|x| > {MAX_MAGNITUDE:e} in SI units)"
                            )
                        } else {
                            format!("`{tok}` is not a finite number")
                        },
                    });
                }
                tok.clear();
                match c {
                    '"' | '\'' => in_str = Some(c),
                    '[' => depth += 1,
                    ']' => depth = depth.saturating_sub(1),
                    _ => {}
                }
            }
        }
        Ok(())
    }
}

/// Largest magnitude any number in an aircraft file may have (SI units): above every mass
/// (kg), inertia (kg·m²), force (N) or Reynolds-number breakpoint an aircraft needs, far below
/// the ±1e300 that would overflow the equations of motion.
const MAX_MAGNITUDE: f64 = 1e12;

/// `line` without a trailing `#` comment (a `#` inside a string is kept).
fn strip_comment(line: &str) -> &str {
    let mut in_str: Option<char> = None;
    for (i, c) in line.char_indices() {
        match in_str {
            Some(q) if c == q => in_str = None,
            Some(_) => {}
            None if c == '"' || c == '\'' => in_str = Some(c),
            None if c == '#' => return &line[..i],
            None => {}
        }
    }
    line
}

/// The allowed values of one key: an interval, each end included or not, and an optional
/// note saying where a bound that depends on other keys comes from.
#[derive(Debug, Clone, Copy)]
struct Bounds {
    lo: f64,
    lo_in: bool,
    hi: f64,
    hi_in: bool,
    note: &'static str,
}

impl Bounds {
    const fn new(lo: f64, lo_in: bool, hi: f64, hi_in: bool) -> Self {
        Self {
            lo,
            lo_in,
            hi,
            hi_in,
            note: "",
        }
    }

    /// `[lo, hi]`.
    const fn closed(lo: f64, hi: f64) -> Self {
        Self::new(lo, true, hi, true)
    }

    const fn note(self, note: &'static str) -> Self {
        Self { note, ..self }
    }

    fn contains(&self, x: f64) -> bool {
        let above = x > self.lo || (self.lo_in && x == self.lo);
        let below = x < self.hi || (self.hi_in && x == self.hi);
        above && below
    }
}

impl fmt::Display for Bounds {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // Ends to 7 significant digits (π/2 as 1.570796, not 1.5707963267948966).
        let short = |x: f64| format!("{x:.6e}").parse::<f64>().unwrap_or(x);
        if self.hi == f64::INFINITY {
            let op = if self.lo_in { ">=" } else { ">" };
            write!(f, "{op} {}", short(self.lo))?;
        } else {
            let (l, r) = (
                if self.lo_in { '[' } else { '(' },
                if self.hi_in { ']' } else { ')' },
            );
            write!(f, "in {l}{}, {}{r}", short(self.lo), short(self.hi))?;
        }
        if !self.note.is_empty() {
            write!(f, " ({})", self.note)?;
        }
        Ok(())
    }
}

/// x > 0.
const POSITIVE: Bounds = Bounds::new(0.0, false, f64::INFINITY, false);
/// x ≥ 0.
const NON_NEGATIVE: Bounds = Bounds::new(0.0, true, f64::INFINITY, false);
/// [0, 1]: a fraction.
const FRACTION: Bounds = Bounds::closed(0.0, 1.0);
/// [0, 1): a fraction `x` the model divides by `1 − x`.
const FRACTION_BELOW_ONE: Bounds = Bounds::new(0.0, true, 1.0, false);

/// `v` if `bounds` contain it, else an error at the line of `span` naming `field`, the value
/// and the allowed range.
fn check(
    src: &Src,
    span: Option<std::ops::Range<usize>>,
    field: &str,
    v: f64,
    bounds: Bounds,
) -> Result<f64, LoadError> {
    if bounds.contains(v) {
        Ok(v)
    } else {
        Err(src.err(span, field, format!("must be {bounds}, got {v}")))
    }
}

/// [`check`] for a number that carries its own span.
fn in_range(src: &Src, v: &Num, field: &str, bounds: Bounds) -> Result<f64, LoadError> {
    check(src, Some(v.span()), field, *v.get_ref(), bounds)
}

/// [`in_range`] for an optional key: `default` if it is absent (the default must lie in
/// `bounds` unless a missing key is an error).
fn in_range_or(
    src: &Src,
    v: &Option<Num>,
    field: &str,
    bounds: Bounds,
    default: f64,
) -> Result<f64, LoadError> {
    v.as_ref()
        .map_or(Ok(default), |v| in_range(src, v, field, bounds))
}

/// Span of `key = …` inside `within` (the span of a table), outside comments: the line of a
/// field that cannot carry its own span.
fn key_in(src: &Src, within: std::ops::Range<usize>, key: &str) -> Option<std::ops::Range<usize>> {
    let text = &src.text[within.clone()];
    let mut from = 0;
    while let Some(i) = text[from..].find(key) {
        let at = from + i;
        let line = &text[text[..at].rfind('\n').map_or(0, |n| n + 1)..at];
        let starts = line
            .chars()
            .next_back()
            .is_none_or(|c| c.is_whitespace() || matches!(c, '{' | ','));
        if starts
            && strip_comment(line).len() == line.len()
            && text[at + key.len()..].trim_start().starts_with('=')
        {
            return Some(within.start + at..within.start + at + key.len());
        }
        from = at + key.len();
    }
    None
}

fn flatten(v: &toml::Value, out: &mut Vec<f64>) -> Result<(), String> {
    match v {
        toml::Value::Float(x) => out.push(*x),
        toml::Value::Integer(i) => out.push(*i as f64),
        toml::Value::Array(a) => {
            for x in a {
                flatten(x, out)?;
            }
        }
        other => return Err(format!("expected numbers, found {}", other.type_str())),
    }
    Ok(())
}

fn read_csv(dir: &Path, name: &str, dims: usize) -> Result<(Vec<Vec<f64>>, Vec<f64>), LoadError> {
    let path = dir.join(name);
    let src = Src::read(path)?;
    let mut rows: Vec<(usize, Vec<&str>)> = Vec::new();
    for (i, l) in src.text.lines().enumerate() {
        let t = l.trim();
        if t.is_empty() || t.starts_with('#') {
            continue;
        }
        rows.push((i + 1, t.split(',').map(str::trim).collect()));
    }
    let bad = |line: usize, field: &str, m: String| LoadError {
        file: src.file.clone(),
        line,
        field: field.to_string(),
        message: m,
    };
    let num = |line: usize, col: usize, s: &str| -> Result<f64, LoadError> {
        match s.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(x),
            _ => Err(bad(
                line,
                &format!("column {}", col + 1),
                format!("`{s}` is not a finite number"),
            )),
        }
    };
    match dims {
        1 => {
            let mut x = Vec::new();
            let mut v = Vec::new();
            for (line, r) in &rows {
                if r.len() != 2 {
                    return Err(bad(
                        *line,
                        "row",
                        format!("expected 2 columns, found {}", r.len()),
                    ));
                }
                x.push(num(*line, 0, r[0])?);
                v.push(num(*line, 1, r[1])?);
            }
            Ok((vec![x], v))
        }
        2 => {
            let Some(((hl, head), body)) = rows.split_first() else {
                return Err(bad(0, "header", "empty CSV".into()));
            };
            let ys = head[1..]
                .iter()
                .enumerate()
                .map(|(c, s)| num(*hl, c + 1, s))
                .collect::<Result<Vec<_>, _>>()?;
            let mut xs = Vec::new();
            let mut v = Vec::new();
            for (line, r) in body {
                if r.len() != ys.len() + 1 {
                    return Err(bad(
                        *line,
                        "row",
                        format!("expected {} columns, found {}", ys.len() + 1, r.len()),
                    ));
                }
                xs.push(num(*line, 0, r[0])?);
                for (c, s) in r[1..].iter().enumerate() {
                    v.push(num(*line, c + 1, s)?);
                }
            }
            Ok((vec![xs, ys], v))
        }
        _ => Err(bad(
            0,
            "inputs",
            format!("CSV tables support 1 or 2 inputs, not {dims}"),
        )),
    }
}

fn vars(
    src: &Src,
    names: &Option<Spanned<Vec<String>>>,
    field: &str,
) -> Result<Vec<Var>, LoadError> {
    let Some(names) = names else {
        return Ok(Vec::new());
    };
    names
        .get_ref()
        .iter()
        .map(|n| {
            Var::from_name(n).ok_or_else(|| {
                let known: Vec<&str> = Var::ALL.iter().map(|(_, s)| *s).collect();
                src.err(
                    Some(names.span()),
                    field,
                    format!("unknown variable `{n}` (known: {})", known.join(", ")),
                )
            })
        })
        .collect()
}

fn term(src: &Src, dir: &Path, coef: &str, raw: &TermRaw) -> Result<Term, LoadError> {
    let name = raw.name.get_ref().clone();
    let field = |f: &str| format!("{coef}.{name}.{f}");
    let inputs = vars(src, &raw.inputs, &field("inputs"))?;
    let multiply = vars(src, &raw.multiply, &field("multiply"))?;
    let table = match (raw.value, &raw.breakpoints, &raw.values, &raw.csv) {
        (Some(v), None, None, None) => {
            if !inputs.is_empty() {
                return Err(src.err(
                    raw.inputs.as_ref().map(|i| i.span()),
                    &field("inputs"),
                    "a constant `value` takes no inputs",
                ));
            }
            Table::constant(v)
        }
        (None, Some(bp), Some(vals), None) => {
            if bp.get_ref().len() != inputs.len() {
                return Err(src.err(
                    Some(bp.span()),
                    &field("breakpoints"),
                    format!(
                        "{} breakpoint lists for {} inputs",
                        bp.get_ref().len(),
                        inputs.len()
                    ),
                ));
            }
            let mut flat = Vec::new();
            flatten(vals.get_ref(), &mut flat)
                .map_err(|m| src.err(Some(vals.span()), &field("values"), m))?;
            Table::new(bp.get_ref().clone(), flat).map_err(|e| {
                let (span, f) = match e {
                    crate::table::TableError::WrongSize { .. }
                    | crate::table::TableError::NotFinite => (vals.span(), "values"),
                    _ => (bp.span(), "breakpoints"),
                };
                src.err(Some(span), &field(f), e.to_string())
            })?
        }
        (None, None, None, Some(csv)) => {
            let (axes, v) = read_csv(dir, csv.get_ref(), inputs.len())?;
            Table::new(axes, v).map_err(|e| LoadError {
                file: dir.join(csv.get_ref()),
                line: 0,
                field: format!("{coef}.{name}"),
                message: e.to_string(),
            })?
        }
        _ => {
            return Err(src.err(
                Some(raw.name.span()),
                &field("value"),
                "give exactly one of `value`, `breakpoints` + `values`, or `csv`",
            ));
        }
    };
    Ok(Term::new(format!("{coef}_{name}"), inputs, multiply, table))
}

/// Pitch at rest: (−π/2, π/2), where the 3-2-1 Euler angles the pose is built from are regular.
const PITCH: Bounds = Bounds::new(
    -std::f64::consts::FRAC_PI_2,
    false,
    std::f64::consts::FRAC_PI_2,
    false,
)
.note("±π/2");

/// `[ground]` of geometry.toml.
fn ground_pose(src: &Src, g: &GroundRaw) -> Result<GroundPose, LoadError> {
    Ok(GroundPose {
        // The CG of an aircraft standing on its gear is above the runway.
        cg_height: in_range(src, &g.cg_height, "ground.cg_height", POSITIVE)?,
        pitch: in_range(src, &g.pitch, "ground.pitch", PITCH)?,
    })
}

/// The empty inertia, refused unless some mass distribution has it: positive moments, none
/// above the sum of the other two (Ixx + Iyy − Izz = 2∫z² dm ≥ 0, and so on), and
/// |Ixz| ≤ √(∫x² dm · ∫z² dm) (Cauchy–Schwarz, with ∫x² dm = (Iyy + Izz − Ixx)/2 and
/// ∫z² dm = (Ixx + Iyy − Izz)/2). These make the tensor positive semi-definite; a singular
/// one (all mass on a line) is refused last.
fn empty_inertia(src: &Src, i: &InertiaRaw) -> Result<environment::Mat3, LoadError> {
    let field = |k: &str| format!("empty_inertia.{k}");
    let ixx = in_range(src, &i.ixx, &field("ixx"), POSITIVE)?;
    let iyy = in_range(src, &i.iyy, &field("iyy"), POSITIVE)?;
    let izz = in_range(src, &i.izz, &field("izz"), POSITIVE)?;
    for (k, v, others, sum) in [
        ("ixx", &i.ixx, "iyy + izz", iyy + izz),
        ("iyy", &i.iyy, "ixx + izz", ixx + izz),
        ("izz", &i.izz, "ixx + iyy", ixx + iyy),
    ] {
        // A relative slack of 1e-9 lets a flat body (Izz = Ixx + Iyy) be written in decimals.
        if *v.get_ref() > sum * (1.0 + 1e-9) {
            return Err(src.err(
                Some(v.span()),
                &field(k),
                format!(
                    "must be <= {others} = {sum} (no mass distribution has one moment of inertia \
                     above the sum of the other two), got {}",
                    v.get_ref()
                ),
            ));
        }
    }
    let b = ((iyy + izz - ixx) / 2.0 * ((ixx + iyy - izz) / 2.0))
        .max(0.0)
        .sqrt();
    let xz = Bounds::closed(-b, b).note("|Ixz| <= sqrt(∫x² dm · ∫z² dm)");
    let ixz = in_range_or(src, &i.ixz, &field("ixz"), xz, 0.0)?;
    let tensor = inertia_tensor(ixx, iyy, izz, ixz);
    if tensor.det() <= 0.0 {
        return Err(src.err(
            Some(i.ixz.as_ref().unwrap_or(&i.ixx).span()),
            "empty_inertia",
            "inertia tensor is not positive definite (all mass on a line)",
        ));
    }
    Ok(tensor)
}

/// mass.toml: the mass data, the default payload and the default fuel.
fn mass_data(src: &Src, m: &MassFile) -> Result<(MassData, f64, f64), LoadError> {
    let empty_mass = in_range(src, &m.empty_mass, "empty_mass", POSITIVE)?;
    let empty_inertia = empty_inertia(src, &m.empty_inertia)?;
    let mut tanks = Vec::with_capacity(m.tank.len());
    for t in &m.tank {
        let field = format!("tank.{}.capacity", t.name);
        tanks.push(Tank {
            name: t.name.clone(),
            capacity: in_range(src, &t.capacity, &field, NON_NEGATIVE)?,
            position: Vec3::from_array(t.position),
            priority: t.priority,
        });
    }
    let max_payload = in_range_or(src, &m.max_payload, "max_payload", NON_NEGATIVE, 0.0)?;
    let payload = Bounds::closed(0.0, max_payload).note("0 to max_payload");
    let default_payload = in_range_or(src, &m.default_payload, "default_payload", payload, 0.0)?;
    let capacity = tanks.iter().map(|t| t.capacity).sum();
    let fuel = Bounds::closed(0.0, capacity).note("0 to the tanks' total capacity");
    let default_fuel = in_range_or(src, &m.default_fuel, "default_fuel", fuel, 0.0)?;
    let mass = MassData {
        empty_mass,
        empty_cg: Vec3::from_array(m.empty_cg),
        empty_inertia,
        payload_cg: Vec3::from_array(m.payload_cg.unwrap_or(m.empty_cg)),
        max_payload,
        tanks,
    };
    Ok((mass, default_payload, default_fuel))
}

/// One `[[engine]]` of engines.toml.
fn engine(src: &Src, e: EngineRaw) -> Result<EngineData, LoadError> {
    let field = |k: &str| format!("engine.{}.{k}", e.name);
    let num = |v: &Num, k: &str, b: Bounds| in_range(src, v, &field(k), b);
    // A key of the `lapse` or `fuel` table, found by name inside the table.
    let sub = |table: &std::ops::Range<usize>, t: &str, k: &str, v: f64, b: Bounds| {
        let span = key_in(src, table.clone(), k).or(Some(table.clone()));
        check(src, span, &field(&format!("{t}.{k}")), v, b)
    };

    let direction = Vec3::from_array(*e.direction.get_ref());
    if (direction.norm() - 1.0).abs() > 1e-6 {
        return Err(src.err(
            Some(e.direction.span()),
            &field("direction"),
            "must be a unit vector",
        ));
    }
    let n1s = e.tau_n1.get_ref();
    if n1s.len() != e.tau.len()
        || e.tau.is_empty()
        || n1s.windows(2).any(|w| w[1].get_ref() <= w[0].get_ref())
    {
        return Err(src.err(
            Some(e.tau_n1.span()),
            &field("tau_n1"),
            "tau_n1 must be strictly increasing and as long as tau",
        ));
    }
    // N1 is a fraction of its maximum; the state is held in [0, 1].
    let tau_n1 = (n1s.iter().enumerate())
        .map(|(i, x)| num(x, &format!("tau_n1[{i}]"), FRACTION))
        .collect::<Result<Vec<_>, _>>()?;
    let tau = (e.tau.iter().enumerate())
        .map(|(i, x)| num(x, &format!("tau[{i}]"), POSITIVE))
        .collect::<Result<Vec<_>, _>>()?;
    let max_thrust = num(&e.max_thrust, "max_thrust", POSITIVE)?;

    let ls = e.lapse.span();
    let lapse = match e.lapse.into_inner() {
        LapseRaw::Mattingly { throttle_ratio } => Lapse::Mattingly {
            throttle_ratio: sub(&ls, "lapse", "throttle_ratio", throttle_ratio, POSITIVE)?,
        },
        LapseRaw::BartelYoung {
            cruise_mach,
            cruise_altitude,
            cruise_thrust,
        } => {
            use environment::atmosphere::{H_TOP, Z_MIN, geopotential_to_geometric};
            // Subsonic: the CAS of the reference Mach comes from the isentropic relation,
            // which has no shock.
            let mach = Bounds::new(0.0, false, 1.0, false);
            let cruise_mach = sub(&ls, "lapse", "cruise_mach", cruise_mach, mach)?;
            let alt = Bounds::closed(Z_MIN, geopotential_to_geometric(H_TOP))
                .note("the US76 atmosphere, -5 km to 86 km");
            let cruise_altitude = sub(&ls, "lapse", "cruise_altitude", cruise_altitude, alt)?;
            // Thrust lapses with altitude: the cruise thrust is below the static maximum.
            let thrust = Bounds::new(0.0, false, max_thrust, true).note("0 to max_thrust");
            let cruise_thrust = match cruise_thrust {
                Some(t) => sub(&ls, "lapse", "cruise_thrust", t, thrust)?,
                // physics.md §9.1: T_cr = 0.2·T0 + 890 N if unknown.
                None => 0.2 * max_thrust + 890.0,
            };
            let atm = environment::atmosphere::isa(cruise_altitude);
            let p10 = environment::atmosphere::isa(3048.0).p; // 10 000 ft = 3048 m exactly
            Lapse::BartelYoung {
                cruise_mach,
                cruise_thrust,
                p_cruise: atm.p,
                p_10k: p10,
                v_ref_cas: environment::atmosphere::cas_from_mach(cruise_mach, atm.p),
            }
        }
    };

    let fs = e.fuel.span();
    let fuel = match e.fuel.into_inner() {
        FuelRaw::Tsfc { scale, idle_flow } => FuelModel::Tsfc {
            scale: sub(&fs, "fuel", "scale", scale, POSITIVE)?,
            idle_flow: sub(&fs, "fuel", "idle_flow", idle_flow, NON_NEGATIVE)?,
        },
        // The cubic interpolates any four flows (its abscissae 7, 30, 85, 100 % are
        // distinct), so only their sign is physical; `alt_coeff` may have either sign.
        FuelRaw::Icao {
            ff_idle,
            ff_approach,
            ff_climb,
            ff_takeoff,
            alt_coeff,
        } => FuelModel::icao_from_points(
            sub(&fs, "fuel", "ff_idle", ff_idle, NON_NEGATIVE)?,
            sub(&fs, "fuel", "ff_approach", ff_approach, NON_NEGATIVE)?,
            sub(&fs, "fuel", "ff_climb", ff_climb, NON_NEGATIVE)?,
            sub(&fs, "fuel", "ff_takeoff", ff_takeoff, NON_NEGATIVE)?,
            alt_coeff,
        ),
    };

    Ok(EngineData {
        position: Vec3::from_array(e.position),
        direction,
        max_thrust,
        // 0 is a turbojet; Bartel & Young take √λ.
        bypass_ratio: num(&e.bypass_ratio, "bypass_ratio", NON_NEGATIVE)?,
        lapse,
        // The thrust map and its inverse divide by 1 − idle_fraction and 1 − n1_idle.
        idle_fraction: num(&e.idle_fraction, "idle_fraction", FRACTION_BELOW_ONE)?,
        n1_idle: num(&e.n1_idle, "n1_idle", FRACTION_BELOW_ONE)?,
        // The inverse map takes the 1/n-th power.
        thrust_exponent: num(&e.thrust_exponent, "thrust_exponent", POSITIVE)?,
        tau_n1,
        tau,
        // 0 would freeze the spool; a negative rate inverts the rate limit.
        accel_rate: num(&e.accel_rate, "accel_rate", POSITIVE)?,
        decel_rate: num(&e.decel_rate, "decel_rate", POSITIVE)?,
        // Full reverse gives −k·T: a reverser turns back at most the forward thrust.
        reverse_k: num(&e.reverse_k, "reverse_k", FRACTION)?,
        // 0 is an instantaneous reverser.
        reverse_deploy_time: num(&e.reverse_deploy_time, "reverse_deploy_time", NON_NEGATIVE)?,
        reverse_stow_time: num(&e.reverse_stow_time, "reverse_stow_time", NON_NEGATIVE)?,
        fuel,
        name: e.name,
    })
}

/// Taper ratio (tip over root chord): (0, 1]. Phillips & Hunsaker's correlations jump at a
/// pointed tip: their R_T^0.00273 is still 0.94 at R_T = 1e-10 but 0 at R_T = 0.
const TAPER: Bounds = Bounds::new(0.0, false, 1.0, true);

/// `[ground_effect]` of aero.toml.
fn ground_effect(src: &Src, ge: &GroundEffectRaw) -> Result<GroundEffect, LoadError> {
    let model = match ge.model.get_ref().as_str() {
        "none" => GroundEffectModel::None,
        "wieselsberger" => GroundEffectModel::Wieselsberger,
        "phillips_hunsaker" => GroundEffectModel::PhillipsHunsaker,
        "mccormick" => GroundEffectModel::McCormick,
        other => {
            return Err(src.err(
                Some(ge.model.span()),
                "ground_effect.model",
                format!(
                    "unknown model `{other}` (none, wieselsberger, phillips_hunsaker, mccormick)"
                ),
            ));
        }
    };
    let field = |k: &str| format!("ground_effect.{k}");
    // Phillips & Hunsaker need the planform (they divide by R_A^0.882); the other models
    // use neither number.
    let planform = |v: &Option<Num>, k: &str, b: Bounds| match v {
        Some(v) => in_range(src, v, &field(k), b),
        None if model == GroundEffectModel::PhillipsHunsaker => Err(src.err(
            Some(ge.model.span()),
            &field(k),
            "required by model `phillips_hunsaker`",
        )),
        None => Ok(0.0),
    };
    Ok(GroundEffect {
        model,
        aspect_ratio: planform(&ge.aspect_ratio, "aspect_ratio", POSITIVE)?,
        taper_ratio: planform(&ge.taper_ratio, "taper_ratio", TAPER)?,
        // k of CD = CD0 + k·CL² (1/(π e A) > 0); 0 leaves the drag alone.
        induced_k: in_range_or(src, &ge.induced_k, &field("induced_k"), NON_NEGATIVE, 0.0)?,
        ..GroundEffect::default()
    })
}

impl Aircraft {
    /// Load the vehicle in folder `dir` (e.g. `data/aircraft/a320`).
    pub fn load(dir: impl AsRef<Path>) -> Result<Self, LoadError> {
        let dir = dir.as_ref();
        let name = dir
            .file_name()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();

        // geometry.toml
        let gsrc = Src::read(dir.join("geometry.toml"))?;
        let g: GeometryFile = gsrc.parse()?;
        let reference = Reference {
            area: in_range(&gsrc, &g.area, "area", POSITIVE)?,
            span: in_range(&gsrc, &g.span, "span", POSITIVE)?,
            chord: in_range(&gsrc, &g.chord, "chord", POSITIVE)?,
            moment_point: g.moment_point,
            // The floor of V in p·b/2V and the like: 0 divides by zero at rest.
            min_airspeed: in_range_or(&gsrc, &g.min_airspeed, "min_airspeed", POSITIVE, 1.0)?,
        };
        let ground = match &g.ground {
            Some(p) => Some(ground_pose(&gsrc, p)?),
            None => None,
        };

        // mass.toml
        let msrc = Src::read(dir.join("mass.toml"))?;
        let (mass, default_payload, default_fuel) = mass_data(&msrc, &msrc.parse()?)?;

        // engines.toml (optional)
        let epath = dir.join("engines.toml");
        let mut engines = Vec::new();
        if epath.exists() {
            let esrc = Src::read(epath)?;
            let ef: EnginesFile = esrc.parse()?;
            for e in ef.engine {
                engines.push(engine(&esrc, e)?);
            }
        }

        // aero.toml
        let asrc = Src::read(dir.join("aero.toml"))?;
        let a: AeroFile = asrc.parse()?;
        let mut aero = AeroModel::empty(reference);
        if let Some(ge) = &a.ground_effect {
            aero.ground_effect = ground_effect(&asrc, ge)?;
        }
        for (coef, list, out) in [
            ("CL", &a.cl, &mut aero.cl),
            ("CD", &a.cd, &mut aero.cd),
            ("CY", &a.cy, &mut aero.cy),
            ("Cl", &a.c_roll, &mut aero.c_roll),
            ("Cm", &a.cm, &mut aero.cm),
            ("Cn", &a.cn, &mut aero.cn),
        ] {
            for t in list {
                out.push(term(&asrc, dir, coef, t)?);
            }
        }

        Ok(Aircraft {
            name,
            aero,
            engines,
            mass,
            wing_point: Vec3::from_array(g.wing_point.unwrap_or(g.moment_point)),
            default_payload,
            default_fuel,
            ground,
        })
    }

    /// Folder `data/aircraft` of the workspace (for tests and tools).
    pub fn data_root() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/aircraft")
    }

    /// Load a vehicle shipped in the workspace by folder name.
    pub fn builtin(name: &str) -> Result<Self, LoadError> {
        Self::load(Self::data_root().join(name))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::sync::atomic::{AtomicUsize, Ordering};

    /// One line edit: (1-based line of the shipped file, what that line must start with, the
    /// replacement, which may span several lines).
    type Edit<'a> = (usize, &'a str, &'a str);

    /// Load a temp copy of the shipped a320 folder with `edits` applied to `file`. Line
    /// numbers refer to the shipped file.
    fn load_edited(file: &str, edits: &[Edit]) -> Result<Aircraft, LoadError> {
        static N: AtomicUsize = AtomicUsize::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let root = std::env::temp_dir().join(format!("aircraft-ranges-{}-{n}", std::process::id()));
        let dir = root.join("a320");
        std::fs::create_dir_all(&dir).unwrap();
        let src = Aircraft::data_root().join("a320");
        for e in std::fs::read_dir(&src).unwrap().flatten() {
            if e.path().is_file() {
                std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
            }
        }
        let text = std::fs::read_to_string(src.join(file)).unwrap();
        let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
        for &(n, was, new) in edits {
            assert!(
                lines[n - 1].starts_with(was),
                "{file}:{n} is `{}`, not `{was}…`: the shipped data changed",
                lines[n - 1]
            );
            lines[n - 1] = new.to_string();
        }
        std::fs::write(dir.join(file), lines.join("\n") + "\n").unwrap();
        let r = Aircraft::load(&dir);
        let _ = std::fs::remove_dir_all(&root);
        r
    }

    /// `file` with `edits` must be refused at `line`, naming `field`, with `msg` in the message.
    fn refused(file: &str, edits: &[Edit], line: usize, field: &str, msg: &str) {
        let e = match load_edited(file, edits) {
            Ok(_) => panic!("{file} {edits:?}: accepted"),
            Err(e) => e,
        };
        assert!(
            e.file.ends_with(file) && e.line == line && e.field == field && e.message.contains(msg),
            "{file} {edits:?}: expected line {line}, field `{field}`, message with `{msg}`; got {e}"
        );
    }

    #[test]
    fn every_shipped_vehicle_loads() {
        let mut names = Vec::new();
        for d in std::fs::read_dir(Aircraft::data_root()).unwrap().flatten() {
            if d.path().join("geometry.toml").exists() {
                let a = Aircraft::load(d.path()).unwrap_or_else(|e| panic!("{e}"));
                names.push(a.name);
            }
        }
        names.sort();
        assert_eq!(
            names,
            [
                "a320",
                "nesc-brick",
                "nesc-brick-undamped",
                "nesc-cannonball",
                "nesc-sphere"
            ]
        );
        assert_eq!(Aircraft::builtin("a320").unwrap().engines.len(), 2);
    }

    #[test]
    fn geometry_ranges() {
        let g = "geometry.toml";
        refused(
            g,
            &[(4, "area", "area = 0.0")],
            4,
            "area",
            "must be > 0, got 0",
        );
        refused(g, &[(5, "span", "span = -34.1")], 5, "span", "got -34.1");
        refused(g, &[(6, "chord", "chord = 0")], 6, "chord", "must be > 0");
        let v = (13, "min_airspeed", "min_airspeed = 0.0");
        refused(g, &[v], 13, "min_airspeed", "must be > 0");
        let h = (18, "cg_height", "cg_height = -0.5");
        refused(g, &[h], 18, "ground.cg_height", "must be > 0, got -0.5");
        let p = (19, "pitch", "pitch = 1.6");
        refused(g, &[p], 19, "ground.pitch", "(±π/2), got 1.6");
    }

    #[test]
    fn mass_ranges() {
        let m = "mass.toml";
        let e = (5, "empty_mass", "empty_mass = -5");
        refused(m, &[e], 5, "empty_mass", "must be > 0, got -5");
        refused(m, &[(16, "ixx", "ixx = 0")], 16, "empty_inertia.ixx", "> 0");
        // Two negative moments: the determinant is positive, and `ixx > 0`, the former
        // check, passed.
        let neg = [(17, "iyy", "iyy = -3.7e6"), (18, "izz", "izz = -4.7e6")];
        refused(
            m,
            &neg,
            17,
            "empty_inertia.iyy",
            "must be > 0, got -3700000",
        );
        let izz = (18, "izz", "izz = 5.0e6");
        refused(m, &[izz], 18, "empty_inertia.izz", "<= ixx + iyy = 4800000");
        let ixz = (19, "ixz", "ixz = 5.0e5");
        refused(m, &[ixz], 19, "empty_inertia.ixz", "got 500000");
        let c = (31, "capacity", "capacity = -1.0");
        refused(m, &[c], 31, "tank.left_wing.capacity", "must be >= 0");
        // The priority is an unsigned integer: its type refuses the rest.
        let p = (27, "priority", "priority = -1");
        refused(m, &[p], 27, "priority", "expected u32");
        let p = (33, "priority", "priority = 1.5");
        refused(m, &[p], 33, "priority", "expected u32");
        let mp = (8, "max_payload", "max_payload = -1.0");
        refused(m, &[mp], 8, "max_payload", "must be >= 0");
        let dp = (9, "default_payload", "default_payload = 25000.0");
        let msg = "must be in [0, 20000] (0 to max_payload), got 25000";
        refused(m, &[dp], 9, "default_payload", msg);
        let dp = (9, "default_payload", "default_payload = -1.0");
        refused(m, &[dp], 9, "default_payload", "got -1");
        let df = (10, "default_fuel", "default_fuel = 20000.0");
        let msg = "must be in [0, 18700] (0 to the tanks' total capacity), got 20000";
        refused(m, &[df], 10, "default_fuel", msg);
        // A flat body (Izz = Ixx + Iyy) written in decimals, whose sum rounds below Izz.
        let flat = [
            (16, "ixx", "ixx = 0.1"),
            (17, "iyy", "iyy = 0.7"),
            (18, "izz", "izz = 0.8"),
            (19, "ixz", "ixz = 0.0"),
        ];
        load_edited(m, &flat).unwrap();
    }

    #[test]
    fn engine_ranges() {
        let f = "engines.toml";
        let cases: [(Edit, &str, &str); 12] = [
            (
                (8, "max_thrust", "max_thrust = 0.0"),
                "left.max_thrust",
                "must be > 0",
            ),
            (
                (9, "bypass_ratio", "bypass_ratio = -1"),
                "left.bypass_ratio",
                ">= 0",
            ),
            (
                (38, "idle_fraction", "idle_fraction = 1.3"),
                "right.idle_fraction",
                "must be in [0, 1), got 1.3",
            ),
            (
                (11, "n1_idle", "n1_idle = 1.0"),
                "left.n1_idle",
                "in [0, 1), got 1",
            ),
            (
                (12, "thrust_exponent", "thrust_exponent = 0"),
                "left.thrust_exponent",
                "> 0",
            ),
            (
                (13, "tau_n1", "tau_n1 = [0.22, 0.6, 1.5]"),
                "left.tau_n1[2]",
                "in [0, 1], got 1.5",
            ),
            (
                (14, "tau", "tau = [4.0, 0.0, 0.8]"),
                "left.tau[1]",
                "> 0, got 0",
            ),
            (
                (15, "accel_rate", "accel_rate = 0.0"),
                "left.accel_rate",
                "> 0",
            ),
            (
                (44, "decel_rate", "decel_rate = -0.15"),
                "right.decel_rate",
                "> 0",
            ),
            (
                (17, "reverse_k", "reverse_k = 1.5"),
                "left.reverse_k",
                "in [0, 1]",
            ),
            (
                (18, "reverse_deploy_time", "reverse_deploy_time = -1.0"),
                "left.reverse_deploy_time",
                ">= 0",
            ),
            (
                (47, "reverse_stow_time", "reverse_stow_time = -2.5"),
                "right.reverse_stow_time",
                ">= 0, got -2.5",
            ),
        ];
        for (edit, field, msg) in cases {
            refused(f, &[edit], edit.0, &format!("engine.{field}"), msg);
        }
        // Keys of the `lapse` and `fuel` tables, also of the second engine, also after a
        // comment naming the key, and in an inline table.
        let tr = (51, "throttle_ratio", "throttle_ratio = 0.0");
        refused(f, &[tr], 51, "engine.right.lapse.throttle_ratio", "> 0");
        let s = [
            (54, "model", "model = \"tsfc\"  # scale = 1 is uninstalled"),
            (55, "scale", "scale = 0.0"),
        ];
        refused(f, &s, 55, "engine.right.fuel.scale", "must be > 0, got 0");
        let idle = (29, "idle_flow", "idle_flow = -0.1");
        refused(f, &[idle], 29, "engine.left.fuel.idle_flow", ">= 0");
        let inline = [
            (
                21,
                "[engine.lapse]",
                "lapse = { model = \"mattingly\", throttle_ratio = -1.0 }",
            ),
            (22, "model", ""),
            (23, "throttle_ratio", ""),
        ];
        refused(f, &inline, 21, "engine.left.lapse.throttle_ratio", "-1");
    }

    #[test]
    fn bartel_young_and_icao_ranges() {
        let f = "engines.toml";
        // The right engine's lapse as Bartel & Young: its keys on lines 51, 52, 53.
        let model = (50, "model", "model = \"bartel_young\"");
        let keys = |mach: &str, alt: &str, thrust: &str| {
            format!("cruise_mach = {mach}\ncruise_altitude = {alt}\ncruise_thrust = {thrust}")
        };
        let ok = keys("0.78", "11000.0", "25000.0");
        load_edited(f, &[model, (51, "throttle_ratio", &ok)]).unwrap();
        let atm = "(the US76 atmosphere, -5 km to 86 km), got 90000";
        let max = "in (0, 117900] (0 to max_thrust), got 200000";
        for (k, line, key, msg) in [
            (
                keys("1.0", "11000.0", "25000.0"),
                51,
                "cruise_mach",
                "in (0, 1), got 1",
            ),
            (keys("0", "11000.0", "25000.0"), 51, "cruise_mach", "got 0"),
            (
                keys("0.78", "90000.0", "25000.0"),
                52,
                "cruise_altitude",
                atm,
            ),
            (
                keys("0.78", "-6000.0", "25000.0"),
                52,
                "cruise_altitude",
                "in [-5000, ",
            ),
            (keys("0.78", "11000.0", "0.0"), 53, "cruise_thrust", "got 0"),
            (keys("0.78", "11000.0", "2.0e5"), 53, "cruise_thrust", max),
        ] {
            let field = format!("engine.right.lapse.{key}");
            refused(f, &[model, (51, "throttle_ratio", &k)], line, &field, msg);
        }

        // The left engine's fuel model as ICAO points: ff_climb on line 30.
        let icao = |climb: &str| {
            let rest = format!("ff_climb = {climb}\nff_takeoff = 1.166\nalt_coeff = -5.2e-7");
            load_edited(
                f,
                &[
                    (26, "model", "model = \"icao\""),
                    (27, "scale", "ff_idle = 0.107\nff_approach = 0.326"),
                    (29, "idle_flow", &rest),
                ],
            )
        };
        // Non-monotonic flows and a negative altitude coefficient are what the fit can take.
        icao("0.2").unwrap();
        let e = icao("-0.961").unwrap_err();
        assert!(
            e.line == 30 && e.field == "engine.left.fuel.ff_climb" && e.message.contains(">= 0"),
            "{e}"
        );
    }

    #[test]
    fn ground_effect_ranges() {
        let a = "aero.toml";
        let ar = (13, "aspect_ratio", "aspect_ratio = 0.0");
        refused(a, &[ar], 13, "ground_effect.aspect_ratio", "must be > 0");
        let t = (14, "taper_ratio", "taper_ratio = 0.0");
        refused(a, &[t], 14, "ground_effect.taper_ratio", "in (0, 1], got 0");
        let t = (14, "taper_ratio", "taper_ratio = 1.2");
        refused(a, &[t], 14, "ground_effect.taper_ratio", "got 1.2");
        let k = (15, "induced_k", "induced_k = -0.039");
        refused(a, &[k], 15, "ground_effect.induced_k", ">= 0");
        let gone = (13, "aspect_ratio", "");
        refused(a, &[gone], 12, "ground_effect.aspect_ratio", "required");
        // The other models need no planform.
        let none = [
            (12, "model", "model = \"mccormick\""),
            (13, "aspect_ratio", ""),
            (14, "taper_ratio", ""),
        ];
        load_edited(a, &none).unwrap();
    }
}
