//! Parser of the actuator data file `data/aircraft/a320/actuators.toml`.
//!
//! # Format
//!
//! TOML, every number in SI units (rad, rad/s, s, m, N, A, V, Ω, H, kg·m²).
//! Unknown keys are errors. Tables:
//!
//! * `[numerics]`: `max_substep` (s) — largest internal integration step.
//! * `[force_fight]`: `case` (integer 0..=6, see [`crate::force_fight`]),
//!   `start_time` (s), `gain` (–), `delay` (s), `offset` (m), `runaway_rate` (m/s).
//! * `[surfaces.<name>]` for each of `elevator`, `stabilizer`, `aileron_left`,
//!   `aileron_right`, `rudder`, `spoiler`, `flap`, with `model` one of
//!   - `"first_order"`: `time_constant` (s), `rate_limit` (rad/s), `min`, `max` (rad);
//!   - `"second_order"`: `natural_frequency` (rad/s), `damping` (–), `rate_limit`, `min`, `max`;
//!   - `"dual_ema"`: `min`, `max` (command limits, rad) and the sub-tables
//!     - `.motor`: `torque_constant` (N·m/A), `back_emf_constant` (V·s/rad),
//!       `resistance` (Ω), `inductance` (H), `current_limit` (A),
//!       `voltage_limit` (V), `rotor_inertia` (kg·m²), `viscous_friction` (N·m·s/rad);
//!     - `.screw`: `lead` (m/rev), `gear_ratio` (–), `gear_inertia` (kg·m²),
//!       `efficiency` (–), `backdrive_efficiency` (–), `coulomb_torque` (N·m);
//!     - `.rod`: `stiffness` (N/m), `damping` (N·s/m);
//!     - `.controller`: `position_gain` (1/s), `max_speed` (m/s), `speed_kp`
//!       (A·s/rad), `speed_ki` (A/rad), `current_kp` (V/A), `current_ki` (V/(A·s));
//!     - `.structure`: `arm` (m), `station_inertia` ([kg·m², kg·m²]),
//!       `torsion_stiffness` (N·m/rad), `torsion_damping` (N·m·s/rad),
//!       `hinge_damping` (N·m·s/rad), `stop_up` (rad, < 0), `stop_down` (rad, > 0),
//!       `stop_stiffness` (N·m/rad), `stop_damping` (N·m·s/rad);
//!     - `.hinge`: `area` (m²), `chord` (m), `ch0` (–), `ch_delta` (1/rad),
//!       `share` ([–, –], sum 1).
//!
//! # Errors
//!
//! Malformed content gives a [`ConfigError`] naming the file, the 1-based line
//! and the field, e.g. `actuators.toml:12: field 'time_constant': must be > 0`.
#![forbid(unsafe_code)]

use crate::ball_screw::BallScrewParams;
use crate::dual_ema::DualEmaParams;
use crate::ema::{ControllerParams, EmaParams, RodParams};
use crate::flexible_aileron::{HingeParams, StructureParams};
use crate::force_fight::{ForceFightCase, ForceFightParams};
use crate::motor::MotorParams;
use crate::surface_actuator::{FilterOrder, FilterParams};
use crate::system::{N_SURFACES, Surface, SurfaceConfig};
use serde::Deserialize;
use std::fmt;
use std::path::{Path, PathBuf};

/// Error in the actuator data file: where and what.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ConfigError {
    /// File the error is in.
    pub file: PathBuf,
    /// 1-based line (0 when the file could not be read).
    pub line: usize,
    /// Field (key or table) concerned.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: field '{}': {}",
            self.file.display(),
            self.line,
            self.field,
            self.message
        )
    }
}

impl std::error::Error for ConfigError {}

/// Validated actuator configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuatorConfig {
    /// Largest internal sub-step, s.
    pub max_substep: f64,
    /// Force-fight parameters.
    pub force_fight: ForceFightParams,
    /// Per-surface actuator models in [`Surface::ALL`] order.
    pub surfaces: [SurfaceConfig; N_SURFACES],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    numerics: RawNumerics,
    force_fight: RawForceFight,
    surfaces: RawSurfaces,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawNumerics {
    max_substep: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawForceFight {
    case: i64,
    start_time: f64,
    gain: f64,
    delay: f64,
    offset: f64,
    runaway_rate: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSurfaces {
    elevator: RawSurface,
    stabilizer: RawSurface,
    aileron_left: RawSurface,
    aileron_right: RawSurface,
    rudder: RawSurface,
    spoiler: RawSurface,
    flap: RawSurface,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSurface {
    model: String,
    time_constant: Option<f64>,
    natural_frequency: Option<f64>,
    damping: Option<f64>,
    rate_limit: Option<f64>,
    min: f64,
    max: f64,
    motor: Option<RawMotor>,
    screw: Option<RawScrew>,
    rod: Option<RawRod>,
    controller: Option<RawController>,
    structure: Option<RawStructure>,
    hinge: Option<RawHinge>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawMotor {
    torque_constant: f64,
    back_emf_constant: f64,
    resistance: f64,
    inductance: f64,
    current_limit: f64,
    voltage_limit: f64,
    rotor_inertia: f64,
    viscous_friction: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawScrew {
    lead: f64,
    gear_ratio: f64,
    gear_inertia: f64,
    efficiency: f64,
    backdrive_efficiency: f64,
    coulomb_torque: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawRod {
    stiffness: f64,
    damping: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawController {
    position_gain: f64,
    max_speed: f64,
    speed_kp: f64,
    speed_ki: f64,
    current_kp: f64,
    current_ki: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStructure {
    arm: f64,
    station_inertia: [f64; 2],
    torsion_stiffness: f64,
    torsion_damping: f64,
    hinge_damping: f64,
    stop_up: f64,
    stop_down: f64,
    stop_stiffness: f64,
    stop_damping: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawHinge {
    area: f64,
    chord: f64,
    ch0: f64,
    ch_delta: f64,
    share: [f64; 2],
}

/// Context for semantic checks: the file text and its name.
struct Ctx<'a> {
    file: &'a Path,
    text: &'a str,
}

impl Ctx<'_> {
    /// Line of `key` inside the table `[table]` (or of the table header when
    /// `key` is absent), 1-based; falls back to the header or line 1.
    fn locate(&self, table: &str, key: Option<&str>) -> usize {
        let mut current = String::new();
        let mut header_line = 0;
        for (n, raw) in self.text.lines().enumerate() {
            let line = raw.split('#').next().unwrap_or("").trim();
            if line.starts_with('[') {
                current = line
                    .trim_matches(|c| c == '[' || c == ']')
                    .trim()
                    .to_string();
                if current == table {
                    header_line = n + 1;
                    if key.is_none() {
                        return header_line;
                    }
                }
                continue;
            }
            if current == table
                && let Some(k) = key
                && let Some((lhs, _)) = line.split_once('=')
                && lhs.trim() == k
            {
                return n + 1;
            }
        }
        header_line.max(1)
    }

    fn err(&self, table: &str, key: &str, message: impl Into<String>) -> ConfigError {
        ConfigError {
            file: self.file.to_path_buf(),
            line: self.locate(table, Some(key)),
            field: format!("{table}.{key}"),
            message: message.into(),
        }
    }

    fn positive(&self, table: &str, key: &str, v: f64) -> Result<f64, ConfigError> {
        if v.is_finite() && v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(table, key, format!("must be a finite number > 0, got {v}")))
        }
    }

    fn non_negative(&self, table: &str, key: &str, v: f64) -> Result<f64, ConfigError> {
        if v.is_finite() && v >= 0.0 {
            Ok(v)
        } else {
            Err(self.err(table, key, format!("must be a finite number >= 0, got {v}")))
        }
    }

    fn need(
        &self,
        table: &str,
        key: &str,
        v: Option<f64>,
        model: &str,
    ) -> Result<f64, ConfigError> {
        v.ok_or_else(|| ConfigError {
            file: self.file.to_path_buf(),
            line: self.locate(table, None),
            field: format!("{table}.{key}"),
            message: format!("missing field `{key}` required by model \"{model}\""),
        })
    }

    fn need_table<T>(&self, table: &str, key: &str, v: Option<T>) -> Result<T, ConfigError> {
        v.ok_or_else(|| ConfigError {
            file: self.file.to_path_buf(),
            line: self.locate(table, None),
            field: format!("{table}.{key}"),
            message: format!("missing table [{table}.{key}] required by model \"dual_ema\""),
        })
    }
}

/// Turn a `toml` deserialisation error into a [`ConfigError`] with the line
/// from its span and the field from the message or the source line.
fn from_toml_error(file: &Path, text: &str, e: &toml::de::Error) -> ConfigError {
    let msg = e.message().trim().to_string();
    let (line, src_line) = match e.span() {
        Some(span) => {
            let start = span.start.min(text.len());
            let line = text[..start].matches('\n').count() + 1;
            (line, text.lines().nth(line - 1).unwrap_or("").to_string())
        }
        None => (1, String::new()),
    };
    let backticked = msg
        .split('`')
        .nth(1)
        .filter(|_| msg.contains("field `"))
        .map(str::to_string);
    let from_line = {
        let l = src_line.split('#').next().unwrap_or("").trim();
        if l.starts_with('[') {
            l.trim_matches(|c| c == '[' || c == ']').trim().to_string()
        } else {
            l.split_once('=')
                .map(|(k, _)| k.trim().to_string())
                .unwrap_or_default()
        }
    };
    let field = backticked.unwrap_or(if from_line.is_empty() {
        "<document>".into()
    } else {
        from_line
    });
    ConfigError {
        file: file.to_path_buf(),
        line,
        field,
        message: msg,
    }
}

impl ActuatorConfig {
    /// Path of the data file in the source tree (`data/aircraft/a320/actuators.toml`).
    pub fn default_path() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../data/aircraft/a320/actuators.toml")
    }

    /// Load the data file in the source tree.
    pub fn load_default() -> Result<Self, ConfigError> {
        Self::load(&Self::default_path())
    }

    /// Read and parse the file at `path`.
    pub fn load(path: &Path) -> Result<Self, ConfigError> {
        let text = std::fs::read_to_string(path).map_err(|e| ConfigError {
            file: path.to_path_buf(),
            line: 0,
            field: "<file>".into(),
            message: format!("cannot read: {e}"),
        })?;
        Self::parse(path, &text)
    }

    /// Parse `text`; `file` names the source in error messages.
    pub fn parse(file: &Path, text: &str) -> Result<Self, ConfigError> {
        let raw: RawFile = toml::from_str(text).map_err(|e| from_toml_error(file, text, &e))?;
        let cx = Ctx { file, text };
        let max_substep = cx.positive("numerics", "max_substep", raw.numerics.max_substep)?;
        let f = &raw.force_fight;
        let case = ForceFightCase::from_index(f.case)
            .map_err(|e| cx.err("force_fight", "case", e.to_string()))?;
        let force_fight = ForceFightParams {
            case,
            start_time: cx.non_negative("force_fight", "start_time", f.start_time)?,
            gain: if f.gain.is_finite() && f.gain > -1.0 {
                f.gain
            } else {
                return Err(cx.err(
                    "force_fight",
                    "gain",
                    format!("must be > -1, got {}", f.gain),
                ));
            },
            delay: cx.non_negative("force_fight", "delay", f.delay)?,
            offset: if f.offset.is_finite() {
                f.offset
            } else {
                return Err(cx.err("force_fight", "offset", "must be finite"));
            },
            runaway_rate: cx.positive("force_fight", "runaway_rate", f.runaway_rate)?,
        };
        let s = raw.surfaces;
        let raws = [
            s.elevator,
            s.stabilizer,
            s.aileron_left,
            s.aileron_right,
            s.rudder,
            s.spoiler,
            s.flap,
        ];
        let mut out = Vec::with_capacity(N_SURFACES);
        for (surf, r) in Surface::ALL.iter().zip(raws) {
            out.push(surface(&cx, &format!("surfaces.{}", surf.key()), r)?);
        }
        let surfaces: [SurfaceConfig; N_SURFACES] = out
            .try_into()
            .map_err(|_| cx.err("surfaces", "", "count"))?;
        Ok(Self {
            max_substep,
            force_fight,
            surfaces,
        })
    }
}

fn surface(cx: &Ctx<'_>, t: &str, r: RawSurface) -> Result<SurfaceConfig, ConfigError> {
    // A non-finite limit is reported at its own line (robustness sweep, tests/bad_values.rs).
    for (key, v) in [("min", r.min), ("max", r.max)] {
        if !v.is_finite() {
            return Err(cx.err(t, key, format!("must be a finite number, got {v}")));
        }
    }
    if r.min >= r.max {
        return Err(cx.err(
            t,
            "max",
            format!("limits must satisfy min < max, got [{}, {}]", r.min, r.max),
        ));
    }
    let filter_rate = |cx: &Ctx<'_>| -> Result<f64, ConfigError> {
        let v = cx.need(t, "rate_limit", r.rate_limit, &r.model)?;
        cx.positive(t, "rate_limit", v)
    };
    match r.model.as_str() {
        "first_order" => {
            let tau = cx.need(t, "time_constant", r.time_constant, &r.model)?;
            Ok(SurfaceConfig::Filter(FilterParams {
                order: FilterOrder::First {
                    time_constant: cx.positive(t, "time_constant", tau)?,
                },
                rate_limit: filter_rate(cx)?,
                min: r.min,
                max: r.max,
            }))
        }
        "second_order" => {
            let w = cx.need(t, "natural_frequency", r.natural_frequency, &r.model)?;
            let z = cx.need(t, "damping", r.damping, &r.model)?;
            Ok(SurfaceConfig::Filter(FilterParams {
                order: FilterOrder::Second {
                    natural_frequency: cx.positive(t, "natural_frequency", w)?,
                    damping: cx.positive(t, "damping", z)?,
                },
                rate_limit: filter_rate(cx)?,
                min: r.min,
                max: r.max,
            }))
        }
        "dual_ema" => {
            let m = cx.need_table(t, "motor", r.motor)?;
            let sc = cx.need_table(t, "screw", r.screw)?;
            let rod = cx.need_table(t, "rod", r.rod)?;
            let c = cx.need_table(t, "controller", r.controller)?;
            let st = cx.need_table(t, "structure", r.structure)?;
            let hg = cx.need_table(t, "hinge", r.hinge)?;
            let tm = format!("{t}.motor");
            let ts = format!("{t}.screw");
            let tr = format!("{t}.rod");
            let tc = format!("{t}.controller");
            let tt = format!("{t}.structure");
            let th = format!("{t}.hinge");
            let motor = MotorParams {
                torque_constant: cx.positive(&tm, "torque_constant", m.torque_constant)?,
                back_emf_constant: cx.positive(&tm, "back_emf_constant", m.back_emf_constant)?,
                resistance: cx.positive(&tm, "resistance", m.resistance)?,
                inductance: cx.positive(&tm, "inductance", m.inductance)?,
                current_limit: cx.positive(&tm, "current_limit", m.current_limit)?,
                voltage_limit: cx.positive(&tm, "voltage_limit", m.voltage_limit)?,
                rotor_inertia: cx.positive(&tm, "rotor_inertia", m.rotor_inertia)?,
                viscous_friction: cx.non_negative(&tm, "viscous_friction", m.viscous_friction)?,
            };
            let eff = cx.positive(&ts, "efficiency", sc.efficiency)?;
            if eff > 1.0 {
                return Err(cx.err(&ts, "efficiency", format!("must be <= 1, got {eff}")));
            }
            if !(sc.backdrive_efficiency.is_finite() && sc.backdrive_efficiency <= 1.0) {
                return Err(cx.err(&ts, "backdrive_efficiency", "must be finite and <= 1"));
            }
            let screw = BallScrewParams {
                lead: cx.positive(&ts, "lead", sc.lead)?,
                gear_ratio: cx.positive(&ts, "gear_ratio", sc.gear_ratio)?,
                gear_inertia: cx.non_negative(&ts, "gear_inertia", sc.gear_inertia)?,
                efficiency: eff,
                backdrive_efficiency: sc.backdrive_efficiency,
                coulomb_torque: cx.non_negative(&ts, "coulomb_torque", sc.coulomb_torque)?,
            };
            let rod = RodParams {
                stiffness: cx.positive(&tr, "stiffness", rod.stiffness)?,
                damping: cx.non_negative(&tr, "damping", rod.damping)?,
            };
            let controller = ControllerParams {
                position_gain: cx.positive(&tc, "position_gain", c.position_gain)?,
                max_speed: cx.positive(&tc, "max_speed", c.max_speed)?,
                speed_kp: cx.positive(&tc, "speed_kp", c.speed_kp)?,
                speed_ki: cx.non_negative(&tc, "speed_ki", c.speed_ki)?,
                current_kp: cx.positive(&tc, "current_kp", c.current_kp)?,
                current_ki: cx.non_negative(&tc, "current_ki", c.current_ki)?,
            };
            // Infinite stops passed the sign test before (robustness sweep): refuse them.
            for (key, v) in [("stop_up", st.stop_up), ("stop_down", st.stop_down)] {
                if !v.is_finite() {
                    return Err(cx.err(&tt, key, format!("must be a finite number, got {v}")));
                }
            }
            if st.stop_up >= 0.0 {
                return Err(cx.err(&tt, "stop_up", "stops must satisfy stop_up < 0 < stop_down"));
            }
            if st.stop_down <= 0.0 {
                return Err(cx.err(&tt, "stop_down", "stops must satisfy stop_up < 0 < stop_down"));
            }
            if !(st.stop_up <= r.min && r.max <= st.stop_down) {
                return Err(cx.err(t, "max", "command limits must lie within the mechanical stops"));
            }
            let structure = StructureParams {
                arm: cx.positive(&tt, "arm", st.arm)?,
                station_inertia: [
                    cx.positive(&tt, "station_inertia", st.station_inertia[0])?,
                    cx.positive(&tt, "station_inertia", st.station_inertia[1])?,
                ],
                torsion_stiffness: cx.positive(&tt, "torsion_stiffness", st.torsion_stiffness)?,
                torsion_damping: cx.non_negative(&tt, "torsion_damping", st.torsion_damping)?,
                hinge_damping: cx.non_negative(&tt, "hinge_damping", st.hinge_damping)?,
                stop_up: st.stop_up,
                stop_down: st.stop_down,
                stop_stiffness: cx.positive(&tt, "stop_stiffness", st.stop_stiffness)?,
                stop_damping: cx.non_negative(&tt, "stop_damping", st.stop_damping)?,
            };
            if !((hg.share[0] + hg.share[1] - 1.0).abs() < 1e-9 && hg.share[0] >= 0.0 && hg.share[1] >= 0.0) {
                return Err(cx.err(&th, "share", "shares must be >= 0 and sum to 1"));
            }
            for (key, v) in [("ch0", hg.ch0), ("ch_delta", hg.ch_delta)] {
                if !v.is_finite() {
                    return Err(cx.err(&th, key, format!("must be a finite number, got {v}")));
                }
            }
            let hinge = HingeParams {
                area: cx.positive(&th, "area", hg.area)?,
                chord: cx.positive(&th, "chord", hg.chord)?,
                ch0: hg.ch0,
                ch_delta: hg.ch_delta,
                share: hg.share,
            };
            Ok(SurfaceConfig::DualEma(DualEmaParams {
                ema: EmaParams {
                    motor,
                    screw,
                    rod,
                    controller,
                },
                structure,
                hinge,
                min: r.min,
                max: r.max,
            }))
        }
        other => Err(cx.err(
            t,
            "model",
            format!("unknown model \"{other}\" (expected \"first_order\", \"second_order\" or \"dual_ema\")"),
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn text() -> String {
        std::fs::read_to_string(ActuatorConfig::default_path()).unwrap()
    }

    fn parse_err(t: &str) -> ConfigError {
        ActuatorConfig::parse(Path::new("actuators.toml"), t).unwrap_err()
    }

    fn line_of(t: &str, needle: &str) -> usize {
        t.lines().position(|l| l.contains(needle)).unwrap() + 1
    }

    #[test]
    fn the_data_file_parses() {
        let c = ActuatorConfig::load_default().unwrap();
        assert!(matches!(
            c.surfaces[Surface::AileronRight.index()],
            SurfaceConfig::DualEma(_)
        ));
        assert!(matches!(
            c.surfaces[Surface::Elevator.index()],
            SurfaceConfig::Filter(_)
        ));
    }

    #[test]
    fn wrong_type_names_file_line_and_field() {
        let t = text().replacen("time_constant = 0.06", "time_constant = \"fast\"", 1);
        let e = parse_err(&t);
        assert_eq!(e.file, Path::new("actuators.toml"));
        assert_eq!(e.line, line_of(&t, "\"fast\""));
        assert_eq!(e.field, "time_constant");
        assert!(
            e.to_string()
                .starts_with(&format!("actuators.toml:{}: field 'time_constant'", e.line))
        );
    }

    #[test]
    fn unknown_and_missing_fields_are_named() {
        let t = text().replacen("lead = 0.005", "leed = 0.005", 1);
        let e = parse_err(&t);
        assert_eq!(e.field, "leed", "{e}");
        assert_eq!(e.line, line_of(&t, "leed"));
        let t = text().replacen("max_substep = 1.0e-4", "", 1);
        let e = parse_err(&t);
        assert_eq!(e.field, "max_substep", "{e}");
    }

    #[test]
    fn bad_values_are_named_with_their_line() {
        let t = text().replacen("time_constant = 0.06", "time_constant = -0.06", 1);
        let e = parse_err(&t);
        assert_eq!(e.field, "surfaces.elevator.time_constant");
        assert_eq!(e.line, line_of(&t, "-0.06"));
        let t = text().replacen("model = \"second_order\"", "model = \"third_order\"", 1);
        let e = parse_err(&t);
        assert!(e.field.ends_with(".model"), "{e}");
        assert_eq!(e.line, line_of(&t, "third_order"));
        let t = text().replacen("case = 0", "case = 9", 1);
        let e = parse_err(&t);
        assert_eq!(
            (e.field.as_str(), e.line),
            ("force_fight.case", line_of(&t, "case = 9"))
        );
        let t = text().replacen("[numerics]", "[numerics\n", 1);
        let e = parse_err(&t);
        assert_eq!(e.line, 1 + line_of(&t, "[numerics") - 1, "{e}");
    }
}
