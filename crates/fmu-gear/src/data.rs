//! Gear data file (`gear.toml`, format `"gear-v1"`) and its parser.
//!
//! # Format
//!
//! ```toml
//! format = "gear-v1"
//!
//! [common]
//! substep = 0.004           # s, internal integration sub-step (> 0, ≤ 0.005)
//! wow_threshold = 1000.0    # N, normal force for "touching"
//! wow_on_delay = 0.05       # s, debounce before weight-on-wheels is set
//! wow_off_delay = 0.2       # s, debounce before it is cleared
//!
//! [nose]                    # also [left] and [right]; all three are required
//! position = [x, y, z]      # m, bottom of the undeflected tyre at full strut extension, frame R
//!                           #    (structural reference: x forward, y right, z down)
//! [nose.strut]
//! model = "oleo"            # or "linear"
//! stroke = 0.40             # m
//! unsprung_mass = 80.0      # kg
//! stop_stiffness = 1.0e8    # N/m
//! stop_damping = 1.0e5      # N·s/m
//! # model = "oleo": static_load (N), static_stroke (m, < stroke), pressure_ratio (> 1),
//! #   polytropic_index (1..1.4), orifice_compression, orifice_rebound (N·s²/m²), linear_damping (N·s/m)
//! # model = "linear": spring (N/m), damping_compression, damping_rebound (N·s/m)
//! [nose.tyre]
//! count = 2                 # tyres on the leg
//! radius = 0.381            # m
//! width = 0.224             # m
//! pressure = 1.17e6         # Pa
//! stiffness = 1.0e6         # N/m per tyre
//! damping = 700.0           # N·s/m per tyre
//! wheel_inertia = 3.0       # kg·m² per wheel
//! relaxation_x = 0.4        # m
//! relaxation_y = 0.6        # m
//! patch_damping_ratio = 0.5 # –
//! [nose.steering]           # optional: the leg is steerable
//! max_angle = 1.309         # rad
//! max_rate = 0.349          # rad/s
//! [left.brake]              # optional: the leg is braked
//! max_torque = 100.0e3      # N·m for the whole leg
//! time_constant = 0.2       # s
//! antiskid_min_speed = 10.0 # m/s
//! ```
//!
//! Unknown keys are rejected. Every error names the file, the line and the field, e.g.
//! `gear.toml:27: field `stroke`: must be > 0 (got -0.4)`.

#![forbid(unsafe_code)]

use crate::brake::BrakeParams;
use crate::math::V3;
use crate::steering::SteeringParams;
use crate::strut::{StrutModel, StrutParams};
use crate::tyre::TyreParams;
use serde::Deserialize;
use std::fmt;
use std::path::Path;
use toml::Spanned;

/// The A320 gear data shipped with the workspace (`data/aircraft/a320/gear.toml`).
pub const A320_GEAR_TOML: &str = include_str!("../../../data/aircraft/a320/gear.toml");

/// An error in a gear data file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GearDataError {
    /// File name as given to the parser.
    pub file: String,
    /// 1-based line number (0 when unknown, e.g. the file could not be read).
    pub line: usize,
    /// Field (key) concerned.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for GearDataError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}:{}: field `{}`: {}",
            self.file, self.line, self.field, self.message
        )
    }
}

impl std::error::Error for GearDataError {}

/// Parameters common to the gear set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CommonData {
    /// Internal sub-step (s).
    pub substep: f64,
    /// Normal force above which a wheel touches (N).
    pub wow_threshold: f64,
    /// Debounce time before WOW is set (s).
    pub wow_on_delay: f64,
    /// Debounce time before WOW is cleared (s).
    pub wow_off_delay: f64,
}

/// Data of one gear leg.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegData {
    /// Tyre bottom at full extension, structural frame R (m).
    pub position: V3,
    /// Strut.
    pub strut: StrutParams,
    /// Tyres and wheels.
    pub tyre: TyreParams,
    /// Brake, if braked.
    pub brake: Option<BrakeParams>,
    /// Steering, if steerable.
    pub steering: Option<SteeringParams>,
}

/// Contents of a gear data file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearData {
    /// Common parameters.
    pub common: CommonData,
    /// Legs in the order nose, left main, right main.
    pub legs: [LegData; 3],
}

type S = Spanned<f64>;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawFile {
    format: Spanned<String>,
    common: RawCommon,
    nose: RawLeg,
    left: RawLeg,
    right: RawLeg,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawCommon {
    substep: S,
    wow_threshold: S,
    wow_on_delay: S,
    wow_off_delay: S,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawLeg {
    position: Spanned<[f64; 3]>,
    strut: RawStrut,
    tyre: RawTyre,
    brake: Option<RawBrake>,
    steering: Option<RawSteering>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawStrut {
    model: Spanned<String>,
    stroke: S,
    unsprung_mass: S,
    stop_stiffness: S,
    stop_damping: S,
    static_load: Option<S>,
    static_stroke: Option<S>,
    pressure_ratio: Option<S>,
    polytropic_index: Option<S>,
    orifice_compression: Option<S>,
    orifice_rebound: Option<S>,
    linear_damping: Option<S>,
    spring: Option<S>,
    damping_compression: Option<S>,
    damping_rebound: Option<S>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawTyre {
    count: Spanned<u32>,
    radius: S,
    width: S,
    pressure: S,
    stiffness: S,
    damping: S,
    wheel_inertia: S,
    relaxation_x: S,
    relaxation_y: S,
    patch_damping_ratio: S,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawBrake {
    max_torque: S,
    time_constant: S,
    antiskid_min_speed: S,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct RawSteering {
    max_angle: S,
    max_rate: S,
}

struct Ctx<'a> {
    file: &'a str,
    text: &'a str,
}

impl Ctx<'_> {
    fn line_of(&self, offset: usize) -> usize {
        let end = offset.min(self.text.len());
        self.text[..end].bytes().filter(|&b| b == b'\n').count() + 1
    }

    fn err(&self, offset: usize, field: &str, message: impl Into<String>) -> GearDataError {
        GearDataError {
            file: self.file.to_string(),
            line: self.line_of(offset),
            field: field.to_string(),
            message: message.into(),
        }
    }

    /// Check `lo < v ≤ hi` (or `lo ≤ v` when `lo_inclusive`).
    fn range(
        &self,
        v: &S,
        field: &str,
        lo: f64,
        lo_inclusive: bool,
        hi: f64,
    ) -> Result<f64, GearDataError> {
        let x = *v.get_ref();
        let ok_lo = if lo_inclusive { x >= lo } else { x > lo };
        if !x.is_finite() || !ok_lo || x > hi {
            let op = if lo_inclusive { "≥" } else { ">" };
            let hi_txt = if hi.is_finite() {
                format!(" and ≤ {hi}")
            } else {
                String::new()
            };
            return Err(self.err(
                v.span().start,
                field,
                format!("must be {op} {lo}{hi_txt} (got {x})"),
            ));
        }
        Ok(x)
    }

    fn pos(&self, v: &S, field: &str) -> Result<f64, GearDataError> {
        self.range(v, field, 0.0, false, f64::INFINITY)
    }

    fn nonneg(&self, v: &S, field: &str) -> Result<f64, GearDataError> {
        self.range(v, field, 0.0, true, f64::INFINITY)
    }

    fn need<'b>(
        &self,
        v: &'b Option<S>,
        at: usize,
        field: &str,
        model: &str,
    ) -> Result<&'b S, GearDataError> {
        v.as_ref()
            .ok_or_else(|| self.err(at, field, format!("required by strut model \"{model}\"")))
    }

    fn leg(&self, name: &str, raw: &RawLeg) -> Result<LegData, GearDataError> {
        let p = *raw.position.get_ref();
        if p.iter().any(|x| !x.is_finite()) {
            return Err(self.err(
                raw.position.span().start,
                &format!("{name}.position"),
                "must be finite",
            ));
        }
        let st = &raw.strut;
        let f = |k: &str| format!("{name}.strut.{k}");
        let stroke = self.pos(&st.stroke, &f("stroke"))?;
        let at = st.model.span().start;
        let model = match st.model.get_ref().as_str() {
            "oleo" => {
                let m = "oleo";
                let load = self.pos(
                    self.need(&st.static_load, at, &f("static_load"), m)?,
                    &f("static_load"),
                )?;
                let ss = self.need(&st.static_stroke, at, &f("static_stroke"), m)?;
                let s_static = self.range(ss, &f("static_stroke"), 0.0, false, stroke)?;
                let ratio = self.range(
                    self.need(&st.pressure_ratio, at, &f("pressure_ratio"), m)?,
                    &f("pressure_ratio"),
                    1.0,
                    false,
                    50.0,
                )?;
                let pi = self.need(&st.polytropic_index, at, &f("polytropic_index"), m)?;
                let n = self.range(pi, &f("polytropic_index"), 1.0, true, 1.4)?;
                let oc = self.nonneg(
                    self.need(&st.orifice_compression, at, &f("orifice_compression"), m)?,
                    &f("orifice_compression"),
                )?;
                let or = self.nonneg(
                    self.need(&st.orifice_rebound, at, &f("orifice_rebound"), m)?,
                    &f("orifice_rebound"),
                )?;
                let ld = self.nonneg(
                    self.need(&st.linear_damping, at, &f("linear_damping"), m)?,
                    &f("linear_damping"),
                )?;
                let model = StrutModel::oleo_from_static(load, s_static, ratio, n, oc, or, ld);
                if let StrutModel::Oleo { air_length, .. } = model
                    && air_length <= stroke * 1.01
                {
                    return Err(self.err(
                        ss.span().start,
                        &f("static_stroke"),
                        format!(
                            "with this pressure ratio the air column ({air_length:.3} m) is not longer than the stroke; raise static_stroke or the ratio"
                        ),
                    ));
                }
                model
            }
            "linear" => {
                let m = "linear";
                StrutModel::Linear {
                    spring: self.pos(self.need(&st.spring, at, &f("spring"), m)?, &f("spring"))?,
                    damping_compression: self.nonneg(
                        self.need(&st.damping_compression, at, &f("damping_compression"), m)?,
                        &f("damping_compression"),
                    )?,
                    damping_rebound: self.nonneg(
                        self.need(&st.damping_rebound, at, &f("damping_rebound"), m)?,
                        &f("damping_rebound"),
                    )?,
                }
            }
            other => {
                return Err(self.err(
                    at,
                    &f("model"),
                    format!("unknown strut model \"{other}\" (use \"oleo\" or \"linear\")"),
                ));
            }
        };
        let strut = StrutParams {
            model,
            stroke,
            stop_stiffness: self.pos(&st.stop_stiffness, &f("stop_stiffness"))?,
            stop_damping: self.nonneg(&st.stop_damping, &f("stop_damping"))?,
            unsprung_mass: self.pos(&st.unsprung_mass, &f("unsprung_mass"))?,
        };
        let t = &raw.tyre;
        let g = |k: &str| format!("{name}.tyre.{k}");
        if *t.count.get_ref() == 0 {
            return Err(self.err(t.count.span().start, &g("count"), "must be ≥ 1"));
        }
        let tyre = TyreParams {
            count: *t.count.get_ref(),
            radius: self.pos(&t.radius, &g("radius"))?,
            width: self.pos(&t.width, &g("width"))?,
            pressure: self.pos(&t.pressure, &g("pressure"))?,
            stiffness: self.pos(&t.stiffness, &g("stiffness"))?,
            damping: self.nonneg(&t.damping, &g("damping"))?,
            wheel_inertia: self.pos(&t.wheel_inertia, &g("wheel_inertia"))?,
            relaxation_x: self.pos(&t.relaxation_x, &g("relaxation_x"))?,
            relaxation_y: self.pos(&t.relaxation_y, &g("relaxation_y"))?,
            patch_damping_ratio: self.range(
                &t.patch_damping_ratio,
                &g("patch_damping_ratio"),
                0.0,
                true,
                2.0,
            )?,
        };
        let brake = match &raw.brake {
            None => None,
            Some(b) => {
                let h = |k: &str| format!("{name}.brake.{k}");
                Some(BrakeParams {
                    max_torque: self.nonneg(&b.max_torque, &h("max_torque"))?,
                    time_constant: self.nonneg(&b.time_constant, &h("time_constant"))?,
                    antiskid_min_speed: self
                        .nonneg(&b.antiskid_min_speed, &h("antiskid_min_speed"))?,
                })
            }
        };
        let steering = match &raw.steering {
            None => None,
            Some(s) => {
                let h = |k: &str| format!("{name}.steering.{k}");
                Some(SteeringParams {
                    max_angle: self.range(
                        &s.max_angle,
                        &h("max_angle"),
                        0.0,
                        true,
                        std::f64::consts::PI / 2.0,
                    )?,
                    max_rate: self.pos(&s.max_rate, &h("max_rate"))?,
                })
            }
        };
        Ok(LegData {
            position: p,
            strut,
            tyre,
            brake,
            steering,
        })
    }
}

/// The key on the line containing `offset` (text before `=`), used to name the field of a syntax or
/// type error.
fn key_at(text: &str, offset: usize) -> Option<String> {
    let start = text[..offset.min(text.len())]
        .rfind('\n')
        .map_or(0, |i| i + 1);
    let line = text[start..].lines().next()?;
    let (k, _) = line.split_once('=')?;
    let k = k.trim();
    (!k.is_empty() && !k.starts_with('#')).then(|| k.to_string())
}

impl GearData {
    /// Parse gear data from TOML text; `file` names the source in error messages.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, GearDataError> {
        let ctx = Ctx { file, text };
        let raw: RawFile = toml::from_str(text).map_err(|e| {
            let offset = e.span().map_or(0, |s| s.start);
            let msg = e.message().to_string();
            let field = msg
                .split('`')
                .nth(1)
                .map(str::to_string)
                .or_else(|| key_at(text, offset))
                .unwrap_or_else(|| "?".to_string());
            GearDataError {
                file: file.to_string(),
                line: if e.span().is_some() {
                    ctx.line_of(offset)
                } else {
                    0
                },
                field,
                message: msg,
            }
        })?;
        if raw.format.get_ref() != "gear-v1" {
            return Err(ctx.err(
                raw.format.span().start,
                "format",
                format!(
                    "unsupported format \"{}\" (expected \"gear-v1\")",
                    raw.format.get_ref()
                ),
            ));
        }
        let c = &raw.common;
        let common = CommonData {
            substep: ctx.range(&c.substep, "common.substep", 0.0, false, 0.005)?,
            wow_threshold: ctx.nonneg(&c.wow_threshold, "common.wow_threshold")?,
            wow_on_delay: ctx.nonneg(&c.wow_on_delay, "common.wow_on_delay")?,
            wow_off_delay: ctx.nonneg(&c.wow_off_delay, "common.wow_off_delay")?,
        };
        Ok(GearData {
            common,
            legs: [
                ctx.leg("nose", &raw.nose)?,
                ctx.leg("left", &raw.left)?,
                ctx.leg("right", &raw.right)?,
            ],
        })
    }

    /// Read and parse a gear data file.
    pub fn from_file(path: &Path) -> Result<Self, GearDataError> {
        let name = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| GearDataError {
            file: name.clone(),
            line: 0,
            field: "-".to_string(),
            message: format!("cannot read: {e}"),
        })?;
        Self::from_toml_str(&text, &name)
    }

    /// The A320 data shipped with the workspace.
    pub fn a320() -> Self {
        // The shipped file is checked by the tests; a failure here is a build defect.
        Self::from_toml_str(A320_GEAR_TOML, "data/aircraft/a320/gear.toml")
            .unwrap_or_else(|e| panic!("{e}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shipped_file_parses() {
        let d = GearData::a320();
        assert!(d.legs[0].steering.is_some() && d.legs[0].brake.is_none());
        assert!(d.legs[1].brake.is_some() && d.legs[2].brake.is_some());
        assert_eq!(d.legs[1].position[1], -d.legs[2].position[1]);
    }

    fn broken(from: &str, to: &str) -> GearDataError {
        let text = A320_GEAR_TOML.replacen(from, to, 1);
        assert_ne!(text, A320_GEAR_TOML, "pattern {from} not found");
        GearData::from_toml_str(&text, "gear.toml").unwrap_err()
    }

    fn line_of(pat: &str) -> usize {
        A320_GEAR_TOML
            .lines()
            .position(|l| l.contains(pat))
            .unwrap()
            + 1
    }

    #[test]
    fn errors_name_file_line_and_field() {
        let e = broken("stroke = 0.47 ", "stroke = -0.47 ");
        assert_eq!(e.file, "gear.toml");
        assert_eq!(e.field, "left.strut.stroke");
        assert_eq!(e.line, line_of("stroke = 0.47 "));
        assert!(e.to_string().starts_with("gear.toml:"), "{e}");

        let e = broken("radius = 0.381", "radius = \"big\"");
        assert_eq!(e.line, line_of("radius = 0.381"));
        assert_eq!(e.field, "radius");

        let e = broken("wheel_inertia = 3.0", "wheel_inertya = 3.0");
        assert!(
            e.field.contains("wheel_inertya") || e.message.contains("wheel_inertya"),
            "{e}"
        );
        assert!(e.line > 0);

        let e = broken("model = \"oleo\"", "model = \"rubber\"");
        assert_eq!(e.field, "nose.strut.model");
        assert_eq!(e.line, line_of("model = \"oleo\""));

        let e = broken("static_load = 100.0e3", "spring = 1.0e6");
        assert_eq!(e.field, "nose.strut.static_load");
    }
}
