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
//! Every error names the file, the line and the field.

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

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GeometryFile {
    area: f64,
    span: f64,
    chord: f64,
    moment_point: [f64; 3],
    wing_point: Option<[f64; 3]>,
    #[serde(default = "default_min_airspeed")]
    min_airspeed: f64,
    ground: Option<GroundPose>,
}

fn default_min_airspeed() -> f64 {
    1.0
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct InertiaRaw {
    ixx: f64,
    iyy: f64,
    izz: f64,
    #[serde(default)]
    ixz: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct TankRaw {
    name: String,
    capacity: f64,
    position: [f64; 3],
    #[serde(default)]
    priority: u32,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MassFile {
    empty_mass: Spanned<f64>,
    empty_cg: [f64; 3],
    empty_inertia: InertiaRaw,
    #[serde(default)]
    payload_cg: Option<[f64; 3]>,
    #[serde(default)]
    max_payload: f64,
    #[serde(default)]
    default_payload: f64,
    #[serde(default)]
    default_fuel: f64,
    #[serde(default)]
    tank: Vec<TankRaw>,
}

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
    max_thrust: f64,
    bypass_ratio: f64,
    idle_fraction: f64,
    n1_idle: f64,
    thrust_exponent: f64,
    tau_n1: Spanned<Vec<f64>>,
    tau: Vec<f64>,
    accel_rate: f64,
    decel_rate: f64,
    reverse_k: f64,
    reverse_deploy_time: f64,
    reverse_stow_time: f64,
    lapse: LapseRaw,
    fuel: FuelRaw,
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
    #[serde(default)]
    aspect_ratio: f64,
    #[serde(default)]
    taper_ratio: f64,
    #[serde(default)]
    induced_k: f64,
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

fn finite_positive(src: &Src, v: f64, field: &str) -> Result<f64, LoadError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(src.err(
            find_key(src, field),
            field,
            format!("must be a positive number, got {v}"),
        ))
    }
}

/// Span of the first `key =` in the file (for semantic errors on plain fields).
fn find_key(src: &Src, key: &str) -> Option<std::ops::Range<usize>> {
    let mut off = 0;
    for line in src.text.split_inclusive('\n') {
        let t = line.trim_start();
        if let Some(rest) = t.strip_prefix(key)
            && rest.trim_start().starts_with('=')
        {
            return Some(off..off + line.len());
        }
        off += line.len();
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
    Ok(Term {
        name: format!("{coef}_{name}"),
        inputs,
        multiply,
        table,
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
        finite_positive(&gsrc, g.area, "area")?;
        finite_positive(&gsrc, g.span, "span")?;
        finite_positive(&gsrc, g.chord, "chord")?;
        let reference = Reference {
            area: g.area,
            span: g.span,
            chord: g.chord,
            moment_point: g.moment_point,
            min_airspeed: g.min_airspeed,
        };

        // mass.toml
        let msrc = Src::read(dir.join("mass.toml"))?;
        let m: MassFile = msrc.parse()?;
        let em = *m.empty_mass.get_ref();
        if em.is_nan() || em <= 0.0 {
            return Err(msrc.err(Some(m.empty_mass.span()), "empty_mass", "must be positive"));
        }
        let i = &m.empty_inertia;
        let empty_inertia = inertia_tensor(i.ixx, i.iyy, i.izz, i.ixz);
        if empty_inertia.det() <= 0.0 || i.ixx <= 0.0 {
            return Err(msrc.err(
                find_key(&msrc, "ixx"),
                "empty_inertia",
                "inertia tensor is not positive definite",
            ));
        }
        let tanks = m
            .tank
            .iter()
            .map(|t| Tank {
                name: t.name.clone(),
                capacity: t.capacity,
                position: Vec3::from_array(t.position),
                priority: t.priority,
            })
            .collect();
        let mass = MassData {
            empty_mass: *m.empty_mass.get_ref(),
            empty_cg: Vec3::from_array(m.empty_cg),
            empty_inertia,
            payload_cg: Vec3::from_array(m.payload_cg.unwrap_or(m.empty_cg)),
            max_payload: m.max_payload,
            tanks,
        };

        // engines.toml (optional)
        let epath = dir.join("engines.toml");
        let mut engines = Vec::new();
        if epath.exists() {
            let esrc = Src::read(epath)?;
            let ef: EnginesFile = esrc.parse()?;
            for e in ef.engine {
                let d = Vec3::from_array(*e.direction.get_ref());
                if (d.norm() - 1.0).abs() > 1e-6 {
                    return Err(esrc.err(
                        Some(e.direction.span()),
                        &format!("engine.{}.direction", e.name),
                        "must be a unit vector",
                    ));
                }
                if e.tau_n1.get_ref().len() != e.tau.len()
                    || e.tau.is_empty()
                    || e.tau_n1.get_ref().windows(2).any(|w| w[1] <= w[0])
                {
                    return Err(esrc.err(
                        Some(e.tau_n1.span()),
                        &format!("engine.{}.tau_n1", e.name),
                        "tau_n1 must be strictly increasing and as long as tau",
                    ));
                }
                let lapse = match e.lapse {
                    LapseRaw::Mattingly { throttle_ratio } => Lapse::Mattingly { throttle_ratio },
                    LapseRaw::BartelYoung {
                        cruise_mach,
                        cruise_altitude,
                        cruise_thrust,
                    } => {
                        let atm = environment::atmosphere::isa(cruise_altitude);
                        let p10 = environment::atmosphere::isa(3048.0).p; // 10 000 ft = 3048 m exactly
                        Lapse::BartelYoung {
                            cruise_mach,
                            // physics.md §9.1: T_cr = 0.2·T0 + 890 N if unknown.
                            cruise_thrust: cruise_thrust.unwrap_or(0.2 * e.max_thrust + 890.0),
                            p_cruise: atm.p,
                            p_10k: p10,
                            v_ref_cas: environment::atmosphere::cas_from_mach(cruise_mach, atm.p),
                        }
                    }
                };
                let fuel = match e.fuel {
                    FuelRaw::Tsfc { scale, idle_flow } => FuelModel::Tsfc { scale, idle_flow },
                    FuelRaw::Icao {
                        ff_idle,
                        ff_approach,
                        ff_climb,
                        ff_takeoff,
                        alt_coeff,
                    } => FuelModel::icao_from_points(
                        ff_idle,
                        ff_approach,
                        ff_climb,
                        ff_takeoff,
                        alt_coeff,
                    ),
                };
                engines.push(EngineData {
                    name: e.name,
                    position: Vec3::from_array(e.position),
                    direction: d,
                    max_thrust: e.max_thrust,
                    bypass_ratio: e.bypass_ratio,
                    lapse,
                    idle_fraction: e.idle_fraction,
                    n1_idle: e.n1_idle,
                    thrust_exponent: e.thrust_exponent,
                    tau_n1: e.tau_n1.into_inner(),
                    tau: e.tau,
                    accel_rate: e.accel_rate,
                    decel_rate: e.decel_rate,
                    reverse_k: e.reverse_k,
                    reverse_deploy_time: e.reverse_deploy_time,
                    reverse_stow_time: e.reverse_stow_time,
                    fuel,
                });
            }
        }

        // aero.toml
        let asrc = Src::read(dir.join("aero.toml"))?;
        let a: AeroFile = asrc.parse()?;
        let mut aero = AeroModel::empty(reference);
        if let Some(ge) = a.ground_effect {
            let model = match ge.model.get_ref().as_str() {
                "none" => GroundEffectModel::None,
                "wieselsberger" => GroundEffectModel::Wieselsberger,
                "phillips_hunsaker" => GroundEffectModel::PhillipsHunsaker,
                "mccormick" => GroundEffectModel::McCormick,
                other => {
                    return Err(asrc.err(
                        Some(ge.model.span()),
                        "ground_effect.model",
                        format!("unknown model `{other}` (none, wieselsberger, phillips_hunsaker, mccormick)"),
                    ));
                }
            };
            aero.ground_effect = GroundEffect {
                model,
                aspect_ratio: ge.aspect_ratio,
                taper_ratio: ge.taper_ratio,
                induced_k: ge.induced_k,
                ..GroundEffect::default()
            };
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
            default_payload: m.default_payload,
            default_fuel: m.default_fuel,
            ground: g.ground,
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
