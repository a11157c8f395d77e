//! Figures of a run: `cargo xtask run <scenario> --plot` and `cargo xtask plot <scenario> [--out DIR]`.
//!
//! The figure kind is chosen by the scenario name: `force-fight*`, `rto*`, `city-pair*`,
//! `autoland*`, `cruise-turn*` and `nesc-NN*` have dedicated figures (the paper's figures and
//! the NASA check-case overlays); every other scenario gets a generic figure with the columns of
//! its `[output] variables` (or every recorded column) in small multiples.
//!
//! Columns are found by variable name whatever the instance is called (`gear.nose.force.z`
//! matches `gear.gear.nose.force.z`, `lg.gear.nose.force.z`, …). A missing column drops its
//! curve with a note on the figure and on stderr; nothing here panics on missing data.
//!
//! Each figure is written twice, `<out>/figures/<name>.svg` and `<out>/figures/<name>.png`.
//! Text: the SVG backend writes `<text>` elements (no font needed to write them); the PNG
//! backend rasterises text with `ab_glyph` from the DejaVu Sans bytes embedded by the `dejavu`
//! crate, so neither needs fontconfig, freetype or any font installed on the machine.

use master::{Scenario, TimeSeries, scenario::ParamValue};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::f64::consts::PI;
use std::path::{Path, PathBuf};

const DEG: f64 = 180.0 / PI;
const KT: f64 = 3600.0 / 1852.0;
const FT: f64 = 1.0 / 0.3048;
/// The most points drawn per curve (min/max-bucket decimation above that).
const MAX_POINTS: usize = 4000;
/// The most panels on one generic figure page.
const PANELS_PER_PAGE: usize = 20;
/// The font family registered for the PNG backend.
const FONT: &str = "sans-serif";

/// Line style of a curve.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Line {
    /// Solid, width 2.
    Solid,
    /// Dashed (commands, references), width 1.
    Dashed,
    /// Thin solid (comparison data), width 1.
    Thin,
    /// Dashed, width 2 (ours over reference data).
    Overlay,
}

/// One curve of a panel.
#[derive(Debug, Clone)]
struct Curve {
    label: String,
    x: Vec<f64>,
    y: Vec<f64>,
    line: Line,
    /// Colour index; `None`: the curve's position in its panel.
    color: Option<usize>,
}

/// One chart of a figure.
#[derive(Debug, Clone, Default)]
struct Panel {
    title: String,
    x_label: String,
    y_label: String,
    curves: Vec<Curve>,
    /// Labels for integer y values (enumerations such as the flight state).
    y_ticks: Option<Vec<String>>,
    /// No legend on this panel (e.g. the same curves as the first panel).
    no_legend: bool,
}

/// One figure: a grid of panels.
#[derive(Debug, Clone)]
struct Figure {
    /// File stem.
    name: String,
    title: String,
    /// Appended to the title of a single run's figure, left out of an overlay (e.g. the case).
    run_note: String,
    cols: usize,
    panels: Vec<Panel>,
    /// Curves that could not be drawn, and why.
    notes: Vec<String>,
}

/// Column look-up over a recorded series, by variable name, whatever the instance is called.
struct Data<'a> {
    scenario: Option<&'a Scenario>,
    series: &'a TimeSeries,
    notes: Vec<String>,
}

impl<'a> Data<'a> {
    /// The column of `var` (`instance.var` for the first instance that has it), scaled.
    fn col(&self, var: &str) -> Option<(String, Vec<f64>)> {
        let name = self
            .series
            .columns
            .iter()
            .find(|c| c.as_str() == var)
            .or_else(|| {
                self.series
                    .columns
                    .iter()
                    .find(|c| c.split_once('.').is_some_and(|(_, v)| v == var))
            })?;
        Some((name.clone(), self.series.column(name)?))
    }

    /// A curve of `var` against time, scaled by `k`, or a note when the column is missing.
    fn curve(&mut self, var: &str, label: &str, k: f64, line: Line) -> Option<Curve> {
        match self.col(var) {
            Some((_, y)) => Some(Curve {
                label: label.into(),
                x: self.series.time.clone(),
                y: y.into_iter().map(|v| v * k).collect(),
                line,
                color: None,
            }),
            None => {
                self.notes
                    .push(format!("no column `{var}`: `{label}` skipped"));
                None
            }
        }
    }

    /// A curve of `yvar` against `xvar`, each scaled.
    fn xy(&mut self, xvar: &str, kx: f64, yvar: &str, ky: f64, label: &str) -> Option<Curve> {
        let (x, y) = (self.col(xvar), self.col(yvar));
        match (x, y) {
            (Some((_, x)), Some((_, y))) => Some(Curve {
                label: label.into(),
                x: x.into_iter().map(|v| v * kx).collect(),
                y: y.into_iter().map(|v| v * ky).collect(),
                line: Line::Solid,
                color: None,
            }),
            (x, _) => {
                let miss = if x.is_none() { xvar } else { yvar };
                self.notes
                    .push(format!("no column `{miss}`: `{label}` skipped"));
                None
            }
        }
    }

    /// A panel against time from `(var, label, scale, line)` entries.
    fn panel(&mut self, title: &str, y_label: &str, vars: &[(&str, &str, f64, Line)]) -> Panel {
        let curves = vars
            .iter()
            .filter_map(|(v, l, k, s)| self.curve(v, l, *k, *s))
            .collect();
        Panel {
            title: title.into(),
            x_label: "time [s]".into(),
            y_label: y_label.into(),
            curves,
            y_ticks: None,
            no_legend: false,
        }
    }

    /// A scenario parameter (any instance) as a number.
    fn param(&self, var: &str) -> Option<f64> {
        self.scenario?
            .fmus
            .iter()
            .flat_map(|f| f.parameters.iter())
            .find(|p| p.value.0 == var)
            .and_then(|p| match &p.value.1 {
                ParamValue::Real(v) => Some(*v),
                ParamValue::Integer(v) => Some(*v as f64),
                ParamValue::Boolean(b) => Some(f64::from(u8::from(*b))),
                ParamValue::String(_) => None,
            })
    }

    /// A horizontal reference line over the recorded time span.
    fn hline(&self, label: &str, y: f64) -> Curve {
        let t0 = self.series.time.first().copied().unwrap_or(0.0);
        let t1 = self.series.time.last().copied().unwrap_or(1.0);
        Curve {
            label: label.into(),
            x: vec![t0, t1],
            y: vec![y, y],
            line: Line::Dashed,
            color: None,
        }
    }
}

/// `cargo xtask plot <scenario> [--out DIR]`: figures from an existing `<out>/<scenario>.csv`.
pub fn plot_cli(args: &[String]) -> Result<(), String> {
    let Some(name) = args.first() else {
        return Err("usage: cargo xtask plot <scenario> [--out DIR]".into());
    };
    let mut out = crate::package::root().join("out");
    if let Some(i) = args.iter().position(|a| a == "--out") {
        out = PathBuf::from(args.get(i + 1).ok_or("--out needs a directory")?);
    }
    let scenario = Scenario::load(crate::run::scenario_path(name)).ok();
    let stem = scenario
        .as_ref()
        .map(|s| s.name.clone())
        .unwrap_or_else(|| name.clone());
    let mut files = plot_cases(&stem, scenario.as_ref(), &out)?;
    let csv = out.join(format!("{stem}.csv"));
    if files.is_empty() || csv.exists() {
        let series = read_csv(&csv)?;
        files.extend(plot(&stem, scenario.as_ref(), &series, &out)?);
    }
    for f in files {
        println!("figure: {}", f.display());
    }
    Ok(())
}

/// A run made of several cases (`force-fight`: one run per `ff.case`) lists them in its summary,
/// `{"cases": ["none", "gain", ...]}`, with one `<out>/<name>-<case>.csv` each: those are drawn
/// overlaid, one colour per case, as `<name>-cases*.{svg,png}`. Nothing is drawn (and no error
/// raised) for a run without cases.
fn plot_cases(name: &str, scenario: Option<&Scenario>, out: &Path) -> Result<Vec<PathBuf>, String> {
    let summary = out.join(format!("{name}.summary.json"));
    let Some(cases) = std::fs::read_to_string(&summary)
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .and_then(|j| j.get("cases")?.as_array().cloned())
    else {
        return Ok(Vec::new());
    };
    let mut runs = Vec::new();
    for case in cases.iter().filter_map(|c| c.as_str()) {
        let csv = out.join(format!("{name}-{case}.csv"));
        match read_csv(&csv) {
            Ok(s) => runs.push((case.to_string(), s)),
            Err(e) => eprintln!("plot {name}: case {case} skipped: {e}"),
        }
    }
    if runs.is_empty() {
        return Ok(Vec::new());
    }
    plot_overlay(name, scenario, &runs, out, "cases")
}

/// `run --plot`: the figures of a finished run, from its in-memory series.
pub fn plot_report(name: &str, report: &master::RunReport, out: &Path) -> Result<(), String> {
    let scenario = Scenario::load(crate::run::scenario_path(name)).ok();
    let mut files = plot_cases(&report.scenario, scenario.as_ref(), out)?;
    files.extend(plot(
        &report.scenario,
        scenario.as_ref(),
        &report.series,
        out,
    )?);
    for f in files {
        println!("figure: {}", f.display());
    }
    Ok(())
}

/// Draws the figures of a run into `<out>/figures/` and returns the files written.
pub fn plot(
    name: &str,
    scenario: Option<&Scenario>,
    series: &TimeSeries,
    out: &Path,
) -> Result<Vec<PathBuf>, String> {
    let (mut figures, notes) = figures_of(name, scenario, series);
    for n in &notes {
        eprintln!("plot {name}: {n}");
    }
    for f in &mut figures {
        f.notes.extend(notes.iter().cloned());
    }
    write_figures(&figures, &out.join("figures"))
}

/// Several runs of one scenario (the rows of a sweep) overlaid in the scenario's figures,
/// one colour per run, into `<out>/figures/<name>-<suffix>*.{svg,png}`.
pub fn plot_overlay(
    name: &str,
    scenario: Option<&Scenario>,
    runs: &[(String, TimeSeries)],
    out: &Path,
    suffix: &str,
) -> Result<Vec<PathBuf>, String> {
    let mut merged: Vec<Figure> = Vec::new();
    let mut notes = Vec::new();
    for (k, (label, series)) in runs.iter().enumerate() {
        let (figs, n) = figures_of(name, scenario, series);
        notes.extend(n.into_iter().map(|n| format!("{label}: {n}")));
        for (i, f) in figs.into_iter().enumerate() {
            if merged.len() <= i {
                let mut empty = f.clone();
                empty.name = match f.name.strip_prefix(name) {
                    Some(rest) => format!("{name}-{suffix}{rest}"),
                    None => format!("{}-{suffix}", f.name),
                };
                empty.title = format!("{} ({} runs)", f.title, runs.len());
                empty.run_note.clear();
                for p in &mut empty.panels {
                    if p.curves.len() > 1 {
                        let names: Vec<&str> = p.curves.iter().map(|c| c.label.as_str()).collect();
                        p.title = format!("{}: {}", p.title, names.join(", "));
                    }
                    p.curves.clear();
                }
                merged.push(empty);
            }
            for (j, p) in f.panels.into_iter().enumerate() {
                if let Some(target) = merged[i].panels.get_mut(j) {
                    target.no_legend = false;
                    // One legend entry per run; the curves of a run share its colour (the
                    // single-run figure names them).
                    target
                        .curves
                        .extend(p.curves.into_iter().enumerate().map(|(m, mut c)| {
                            c.label = if m == 0 { label.clone() } else { String::new() };
                            c.color = Some(k);
                            c
                        }));
                }
            }
        }
    }
    notes.sort();
    notes.dedup();
    for f in &mut merged {
        f.notes.extend(notes.iter().cloned());
    }
    write_figures(&merged, &out.join("figures"))
}

/// The figures of one run and the notes on what could not be drawn.
fn figures_of(
    name: &str,
    scenario: Option<&Scenario>,
    series: &TimeSeries,
) -> (Vec<Figure>, Vec<String>) {
    let mut data = Data {
        scenario,
        series,
        notes: Vec::new(),
    };
    let mut figures = match kind(name) {
        Kind::ForceFight => force_fight(&mut data, name),
        Kind::Rto => rto(&mut data, name),
        Kind::CityPair => city_pair(&mut data, name),
        Kind::Autoland => autoland(&mut data, name),
        Kind::CruiseTurn => cruise_turn(&mut data, name),
        Kind::Nesc(case) => nesc(&mut data, name, case),
        Kind::Generic => Vec::new(),
    };
    // Fall back to the generic figure when a dedicated one found none of its columns.
    if figures
        .iter()
        .all(|f| f.panels.iter().all(|p| p.curves.is_empty()))
    {
        if !figures.is_empty() {
            data.notes
                .push("none of the dedicated figure's columns recorded: generic figure".into());
        }
        figures = generic(&mut data, name);
    }
    (figures, data.notes)
}

/// Writes each figure as SVG and PNG into `dir`.
fn write_figures(figures: &[Figure], dir: &Path) -> Result<Vec<PathBuf>, String> {
    register_font();
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let mut files = Vec::new();
    for f in figures {
        let rows = f.panels.len().div_ceil(f.cols).max(1);
        let size = (
            (f.cols as u32 * 520).max(640),
            rows as u32 * 300 + 50 + 16 * f.notes.len().min(6) as u32,
        );
        let svg = dir.join(format!("{}.svg", f.name));
        render(SVGBackend::new(&svg, size).into_drawing_area(), f)
            .map_err(|e| format!("{}: {e}", svg.display()))?;
        let png = dir.join(format!("{}.png", f.name));
        render(BitMapBackend::new(&png, size).into_drawing_area(), f)
            .map_err(|e| format!("{}: {e}", png.display()))?;
        files.push(svg);
        files.push(png);
    }
    Ok(files)
}

/// Registers DejaVu Sans for the PNG backend (once).
fn register_font() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font; a failure here would only lose PNG text.
        if plotters::style::register_font(FONT, FontStyle::Normal, dejavu::sans::regular()).is_err()
        {
            eprintln!("plot: the embedded DejaVu Sans font did not load; PNG text is missing");
        }
    });
}

/// The figure family of a scenario name.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Kind {
    ForceFight,
    Rto,
    CityPair,
    Autoland,
    CruiseTurn,
    Nesc(u32),
    Generic,
}

fn kind(name: &str) -> Kind {
    if name.starts_with("force-fight") {
        Kind::ForceFight
    } else if name.starts_with("rto") || name.starts_with("rejected") {
        Kind::Rto
    } else if name.starts_with("city-pair") || name.starts_with("mission") {
        Kind::CityPair
    } else if name.starts_with("autoland") {
        Kind::Autoland
    } else if name.starts_with("cruise-turn") {
        Kind::CruiseTurn
    } else if let Some(n) = name
        .strip_prefix("nesc-")
        .and_then(|r| r.get(..2))
        .and_then(|d| d.parse().ok())
    {
        Kind::Nesc(n)
    } else {
        Kind::Generic
    }
}

fn figure(name: &str, title: String, cols: usize, panels: Vec<Panel>) -> Figure {
    Figure {
        name: name.into(),
        title,
        run_note: String::new(),
        cols,
        panels,
        notes: Vec::new(),
    }
}

/// Every `[output]` variable (or every recorded column) in small multiples.
fn generic(d: &mut Data, name: &str) -> Vec<Figure> {
    let wanted: Vec<String> = d
        .scenario
        .map(|s| {
            s.output
                .variables
                .iter()
                .map(|v| format!("{}.{}", v.value.instance, v.value.variable))
                .collect()
        })
        .filter(|v: &Vec<String>| !v.is_empty())
        .unwrap_or_else(|| d.series.columns.clone());
    let mut panels = Vec::new();
    for col in &wanted {
        match d.series.column(col) {
            Some(y) => panels.push(Panel {
                title: col.clone(),
                x_label: "time [s]".into(),
                y_label: String::new(),
                curves: vec![Curve {
                    label: col.clone(),
                    x: d.series.time.clone(),
                    y,
                    line: Line::Solid,
                    color: None,
                }],
                y_ticks: None,
                no_legend: false,
            }),
            None => d.notes.push(format!("no column `{col}`: panel skipped")),
        }
    }
    let pages = panels.len().div_ceil(PANELS_PER_PAGE).max(1);
    let mut figures = Vec::new();
    for (i, chunk) in panels.chunks(PANELS_PER_PAGE).enumerate() {
        let stem = if pages == 1 {
            name.to_string()
        } else {
            format!("{name}-{}", i + 1)
        };
        let cols = match chunk.len() {
            0..=1 => 1,
            2..=4 => 2,
            5..=9 => 3,
            _ => 4,
        };
        figures.push(figure(
            &stem,
            format!("{name}: recorded variables"),
            cols,
            chunk.to_vec(),
        ));
    }
    if figures.is_empty() {
        figures.push(figure(
            name,
            format!("{name}: nothing recorded"),
            1,
            vec![Panel::default()],
        ));
    }
    figures
}

/// Force fight: Euler angles, EMA torques and the surface twisting moment of one case (one
/// quantity a panel, so that the per-case overlay stays readable).
fn force_fight(d: &mut Data, name: &str) -> Vec<Figure> {
    let case = d
        .param("ff.case")
        .map(|c| format!(" (case {c:.0})"))
        .unwrap_or_default();
    let one = |d: &mut Data, title: &str, unit: &str, var: &str, label: &str, k: f64| {
        d.panel(title, unit, &[(var, label, k, Line::Solid)])
    };
    let p = vec![
        one(d, "Roll angle φ", "[deg]", "att.phi", "φ", DEG),
        one(d, "Heading ψ", "[deg]", "att.psi", "ψ", DEG),
        one(d, "Pitch angle θ", "[deg]", "att.theta", "θ", DEG),
        one(
            d,
            "Surface twisting moment M_t",
            "[kN·m]",
            "aileron.twist_moment",
            "M_t,surface",
            1e-3,
        ),
        one(
            d,
            "EMA 1 motor torque",
            "[N·m]",
            "ema1.torque",
            "τ EMA1",
            1.0,
        ),
        one(
            d,
            "EMA 2 motor torque",
            "[N·m]",
            "ema2.torque",
            "τ EMA2",
            1.0,
        ),
        d.panel(
            "Right aileron",
            "[deg]",
            &[
                ("cmd.aileron.right", "command", DEG, Line::Dashed),
                ("aileron.station1.deflection", "station 1", DEG, Line::Solid),
                ("aileron.station2.deflection", "station 2", DEG, Line::Solid),
            ],
        ),
        one(d, "Roll rate p", "[deg/s]", "imu.p", "p", DEG),
    ];
    let mut f = figure(name, format!("{name}: force fight"), 2, p);
    f.run_note = case;
    vec![f]
}

/// Rejected take-off: speeds with V1/VR/V2, gear forces, distance and lateral deviation.
fn rto(d: &mut Data, name: &str) -> Vec<Figure> {
    let mut speed = d.panel(
        "Velocity",
        "[kt]",
        &[
            ("nav.gs", "ground speed", KT, Line::Solid),
            ("air.cas", "CAS", KT, Line::Solid),
        ],
    );
    let v1 = d.param("decision_speed").unwrap_or(100.0 / KT);
    let vr = d.param("vr").unwrap_or(142.0 / KT);
    let v2 = d.param("v2").unwrap_or(147.0 / KT);
    if !d.series.is_empty() {
        for (l, v) in [("V1 (decision)", v1), ("VR", vr), ("V2", v2)] {
            speed
                .curves
                .push(d.hline(&format!("{l} {:.0} kt", v * KT), v * KT));
        }
    }
    let gx = d.panel(
        "Gear forces x (body)",
        "[kN]",
        &[
            ("gear.nose.force.x", "nose", 1e-3, Line::Solid),
            ("gear.left.force.x", "left main", 1e-3, Line::Solid),
            ("gear.right.force.x", "right main", 1e-3, Line::Solid),
        ],
    );
    let gz = d.panel(
        "Gear forces z (body)",
        "[kN]",
        &[
            ("gear.nose.force.z", "nose", 1e-3, Line::Solid),
            ("gear.left.force.z", "left main", 1e-3, Line::Solid),
            ("gear.right.force.z", "right main", 1e-3, Line::Solid),
        ],
    );
    let dist = d.panel(
        "Distance along the runway",
        "[m]",
        &[("kin.rwy.x", "x_rwy", 1.0, Line::Solid)],
    );
    let lat = d.panel(
        "Lateral deviation",
        "[m]",
        &[("kin.rwy.y", "y_rwy", 1.0, Line::Solid)],
    );
    let brake = d.panel(
        "Brakes and throttle",
        "[-]",
        &[
            ("brake.left", "brake left", 1.0, Line::Solid),
            ("brake.right", "brake right", 1.0, Line::Dashed),
            ("eng[1].throttle", "throttle 1", 1.0, Line::Solid),
        ],
    );
    vec![figure(
        name,
        format!("{name}: rejected take-off"),
        2,
        vec![speed, gx, gz, brake, dist, lat],
    )]
}

/// Time in minutes for the mission figures.
fn to_minutes(mut p: Panel) -> Panel {
    for c in &mut p.curves {
        c.x.iter_mut().for_each(|t| *t /= 60.0);
    }
    p.x_label = "time [min]".into();
    p
}

/// City-pair mission: commanded and actual altitude and speed, fuel flow, flight state.
fn city_pair(d: &mut Data, name: &str) -> Vec<Figure> {
    let alt = d.panel(
        "Altitude",
        "[ft]",
        &[
            ("fms.h_cmd", "commanded", FT, Line::Dashed),
            ("nav.h", "actual", FT, Line::Solid),
        ],
    );
    let spd = d.panel(
        "Speed",
        "[kt]",
        &[
            ("fms.v_cmd", "commanded", KT, Line::Dashed),
            ("air.tas", "TAS", KT, Line::Solid),
            ("nav.gs", "ground speed", KT, Line::Thin),
        ],
    );
    let fuel = d.panel(
        "Fuel flow",
        "[kg/h]",
        &[("fuel.flow", "fuel flow", 3600.0, Line::Solid)],
    );
    let mut state = d.panel(
        "Flight state",
        "",
        &[("fms.state", "fms.state", 1.0, Line::Solid)],
    );
    state.y_ticks = Some(
        ["", "UN", "RU", "TA", "TO", "CL", "CR", "DE", "AP", "LD"]
            .iter()
            .map(|s| s.to_string())
            .collect(),
    );
    let panels = [alt, spd, fuel, state]
        .into_iter()
        .map(to_minutes)
        .collect();
    vec![figure(
        name,
        format!("{name}: city-pair mission"),
        2,
        panels,
    )]
}

/// Autoland: vertical path with the 3° glide path and the flare, lateral track.
fn autoland(d: &mut Data, name: &str) -> Vec<Figure> {
    let mut glide = Panel {
        title: "Glide path".into(),
        x_label: "distance from threshold x_rwy [m]".into(),
        y_label: "height above runway [m]".into(),
        ..Panel::default()
    };
    let height = d.xy("kin.rwy.x", 1.0, "kin.rwy.z", -1.0, "CG height");
    if let Some(c) = &height {
        let x0 =
            c.x.iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(0.0, f64::min);
        // 3° beam through the glide-slope antenna (about 300 m past the threshold).
        let tan = (3.0 * PI / 180.0).tan();
        glide.curves.push(c.clone());
        glide.curves.push(Curve {
            label: "3° glide path".into(),
            x: vec![x0, 300.0],
            y: vec![(300.0 - x0) * tan, 0.0],
            line: Line::Dashed,
            color: None,
        });
    }
    // The flare window: from 30 m radio altitude to 10 s after touchdown (radio altitude within
    // 0.3 m of its lowest value).
    let window = d.col("radio.alt").and_then(|(_, h)| {
        let t = &d.series.time;
        let i0 = h.iter().position(|&v| v < 30.0)?;
        let floor = h[i0..]
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(f64::INFINITY, f64::min);
        let i1 = (i0..h.len())
            .find(|&i| h[i] <= floor + 0.3)
            .unwrap_or(h.len() - 1);
        Some((t[i0], t[i1] + 10.0))
    });
    let mut flare_path = Panel {
        title: "Flare: height over distance".into(),
        x_label: "x_rwy [m]".into(),
        y_label: "height above runway [m]".into(),
        ..Panel::default()
    };
    let mut flare = d.panel(
        "Flare: radio altitude and sink rate",
        "[m], [m/s]",
        &[
            ("radio.alt", "radio altitude", 1.0, Line::Solid),
            ("nav.vd", "sink rate (down +)", 1.0, Line::Solid),
        ],
    );
    match window {
        Some((t0, t1)) => {
            let time = d.series.time.clone();
            let keep = |c: &mut Curve| {
                let (x, y): (Vec<f64>, Vec<f64>) =
                    c.x.iter()
                        .zip(&c.y)
                        .zip(&time)
                        .filter(|(_, t)| (t0..=t1).contains(*t))
                        .map(|((x, y), _)| (*x, *y))
                        .unzip();
                c.x = x;
                c.y = y;
            };
            flare.curves.iter_mut().for_each(keep);
            if let Some(mut c) = height {
                keep(&mut c);
                flare_path.curves.push(c);
            }
            flare.title = format!("{} ({t0:.0} … {t1:.0} s)", flare.title);
        }
        None => d
            .notes
            .push("no radio altitude below 30 m: flare panels show the whole run".into()),
    }
    let mut lateral = Panel {
        title: "Lateral track".into(),
        x_label: "x_rwy [m]".into(),
        y_label: "y_rwy [m]".into(),
        ..Panel::default()
    };
    lateral
        .curves
        .extend(d.xy("kin.rwy.x", 1.0, "kin.rwy.y", 1.0, "track"));
    let ils = d.panel(
        "ILS deviations",
        "[deg]",
        &[
            ("ils.loc_dev", "localizer", DEG, Line::Solid),
            ("ils.gs_dev", "glide slope", DEG, Line::Solid),
        ],
    );
    let speed = d.panel(
        "Speed",
        "[kt]",
        &[
            ("fms.v_cmd", "commanded", KT, Line::Dashed),
            ("air.cas", "CAS", KT, Line::Solid),
            ("nav.gs", "ground speed", KT, Line::Thin),
        ],
    );
    vec![figure(
        name,
        format!("{name}: autoland"),
        2,
        vec![glide, flare_path, flare, lateral, ils, speed],
    )]
}

/// Cruise turn: ground track, bank, altitude and speed.
fn cruise_turn(d: &mut Data, name: &str) -> Vec<Figure> {
    let mut panels = vec![d.panel(
        "Course",
        "[deg]",
        &[
            ("fms.chi_cmd", "commanded", DEG, Line::Dashed),
            ("nav.track", "track", DEG, Line::Solid),
            ("att.psi", "heading ψ", DEG, Line::Thin),
        ],
    )];
    panels.push(d.panel(
        "Attitude",
        "[deg]",
        &[
            ("fms.phi_cmd", "bank command", DEG, Line::Dashed),
            ("att.phi", "bank φ", DEG, Line::Solid),
            ("att.theta", "pitch θ", DEG, Line::Solid),
        ],
    ));
    panels.push(d.panel(
        "Altitude",
        "[ft]",
        &[
            ("fms.h_cmd", "commanded", FT, Line::Dashed),
            ("nav.h", "actual", FT, Line::Solid),
        ],
    ));
    panels.push(d.panel(
        "Speed",
        "[kt]",
        &[
            ("fms.v_cmd", "commanded", KT, Line::Dashed),
            ("air.tas", "TAS", KT, Line::Solid),
        ],
    ));
    panels.push(d.panel(
        "Surface commands",
        "[deg]",
        &[
            ("cmd.elevator", "elevator", DEG, Line::Solid),
            ("cmd.aileron.right", "aileron right", DEG, Line::Solid),
            ("cmd.rudder", "rudder", DEG, Line::Solid),
        ],
    ));
    // The ground track only when latitude and longitude were recorded.
    if d.col("nav.lat").is_some() && d.col("nav.lon").is_some() {
        let mut track = Panel {
            title: "Ground track".into(),
            x_label: "longitude [deg]".into(),
            y_label: "latitude [deg]".into(),
            ..Panel::default()
        };
        track
            .curves
            .extend(d.xy("nav.lon", DEG, "nav.lat", DEG, "track"));
        panels.push(track);
    } else {
        panels.push(d.panel(
            "Throttle",
            "[-]",
            &[("eng[1].throttle", "throttle 1", 1.0, Line::Solid)],
        ));
    }
    vec![figure(name, format!("{name}: cruise turn"), 2, panels)]
}

/// Our variable, its NASA column, the NASA-to-plot factor, our-to-plot factor, the unit.
const NESC_MAP: &[(&str, &str, f64, f64, &str)] = &[
    ("nav.h", "altitudeMsl_ft", 1.0, FT, "ft"),
    ("nav.lat", "latitude_deg", 1.0, DEG, "deg"),
    ("nav.lon", "longitude_deg", 1.0, DEG, "deg"),
    ("nav.vn", "feVelocity_ft_s_X", 1.0, FT, "ft/s"),
    ("nav.ve", "feVelocity_ft_s_Y", 1.0, FT, "ft/s"),
    ("nav.vd", "feVelocity_ft_s_Z", 1.0, FT, "ft/s"),
    ("att.phi", "eulerAngle_deg_Roll", 1.0, DEG, "deg"),
    ("att.theta", "eulerAngle_deg_Pitch", 1.0, DEG, "deg"),
    ("att.psi", "eulerAngle_deg_Yaw", 1.0, DEG, "deg"),
    (
        "imu.p",
        "bodyAngularRateWrtEi_deg_s_Roll",
        1.0,
        DEG,
        "deg/s",
    ),
    (
        "imu.q",
        "bodyAngularRateWrtEi_deg_s_Pitch",
        1.0,
        DEG,
        "deg/s",
    ),
    ("imu.r", "bodyAngularRateWrtEi_deg_s_Yaw", 1.0, DEG, "deg/s"),
    ("ecef.x", "gePosition_ft_X", 1.0, FT, "ft"),
    ("ecef.y", "gePosition_ft_Y", 1.0, FT, "ft"),
    ("ecef.z", "gePosition_ft_Z", 1.0, FT, "ft"),
    ("air.tas", "trueAirspeed_nmi_h", 1.0, KT, "kt"),
    ("air.mach", "mach", 1.0, 1.0, "-"),
    (
        "air.qbar",
        "dynamicPressure_lbf_ft2",
        1.0,
        1.0 / 47.880_259,
        "lbf/ft²",
    ),
    (
        "air.rho",
        "airDensity_slug_ft3",
        1.0,
        1.0 / 515.378_818,
        "slug/ft³",
    ),
    ("air.sound_speed", "speedOfSound_ft_s", 1.0, FT, "ft/s"),
    (
        "air.p_static",
        "ambientPressure_lbf_ft2",
        1.0,
        1.0 / 47.880_259,
        "lbf/ft²",
    ),
    ("air.t_static", "ambientTemperature_dgR", 1.0, 1.8, "°R"),
];

/// The NASA data folder (`tests::nesc_dir`: `$NESC_DATA`, else `shared/nesc` beside the
/// workspace).
fn nesc_dir() -> PathBuf {
    ::tests::nesc_dir()
}

/// NESC check case: every mapped variable, ours (in imperial display units) over the NASA tools'.
fn nesc(d: &mut Data, name: &str, case: u32) -> Vec<Figure> {
    let prefix = format!("Atmos_{case:02}_");
    let dir = std::fs::read_dir(nesc_dir()).ok().and_then(|rd| {
        rd.flatten().map(|e| e.path()).find(|p| {
            p.is_dir()
                && p.file_name()
                    .is_some_and(|f| f.to_string_lossy().starts_with(&prefix))
        })
    });
    let mut tools: Vec<(String, TimeSeries)> = Vec::new();
    match &dir {
        Some(dir) => {
            let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
                .map(|rd| rd.flatten().map(|e| e.path()).collect())
                .unwrap_or_default();
            files.retain(|p| p.extension().is_some_and(|e| e == "csv"));
            files.sort();
            for f in files {
                let stem = f.file_stem().unwrap_or_default().to_string_lossy();
                let tool = stem.rsplit('_').take(2).collect::<Vec<_>>();
                let tool = format!("NASA {}_{}", tool.get(1).unwrap_or(&""), tool[0]);
                match read_csv(&f) {
                    Ok(s) => tools.push((tool, s)),
                    Err(e) => d.notes.push(format!("{e}: skipped")),
                }
            }
        }
        None => d.notes.push(format!(
            "no NASA data folder {prefix}* under {}: our curves only",
            nesc_dir().display()
        )),
    }
    let mut panels = Vec::new();
    for &(var, nasa, k_nasa, k_ours, unit) in NESC_MAP {
        let Some((col, y)) = d.col(var) else {
            continue;
        };
        let ours: Vec<f64> = y.into_iter().map(|v| v * k_ours).collect();
        let mut curves = Vec::new();
        // The smallest over the tools of the largest |ours - tool| at common 0.1 s rows.
        let mut closest: Option<(f64, &str)> = None;
        for (k, (tool, s)) in tools.iter().enumerate() {
            let Some(v) = s.column(nasa) else { continue };
            let v: Vec<f64> = v.into_iter().map(|v| v * k_nasa).collect();
            if let Some(dev) = max_deviation(&d.series.time, &ours, &s.time, &v)
                && closest.is_none_or(|(c, _)| dev < c)
            {
                closest = Some((dev, tool.as_str()));
            }
            curves.push(Curve {
                label: tool.clone(),
                x: s.time.clone(),
                y: v,
                line: Line::Thin,
                color: Some(k + 1),
            });
        }
        curves.push(Curve {
            label: format!("ours ({col})"),
            x: d.series.time.clone(),
            y: ours,
            line: Line::Overlay,
            color: Some(0),
        });
        let title = match closest {
            Some((dev, tool)) => format!(
                "{var} / {nasa}: max |Δ| {} {unit} vs {}",
                short(dev, dev),
                tool.trim_start_matches("NASA ")
            ),
            None => format!("{var} / {nasa}"),
        };
        panels.push(Panel {
            title,
            x_label: "time [s]".into(),
            y_label: format!("[{unit}]"),
            curves,
            y_ticks: None,
            no_legend: !panels.is_empty(),
        });
    }
    let title = format!("{name}: Airframe FMU against the NASA check-case tools");
    let mut figs = Vec::new();
    let n = panels.len().div_ceil(12).max(1);
    for (i, chunk) in panels.chunks(12).enumerate() {
        let stem = if n == 1 {
            name.to_string()
        } else {
            format!("{name}-{}", i + 1)
        };
        let mut chunk = chunk.to_vec();
        chunk[0].no_legend = false;
        figs.push(figure(&stem, title.clone(), 3, chunk));
    }
    figs
}

/// The largest |a - b| over the rows of `a` whose time (to 1 ms) is also a time of `b`.
fn max_deviation(ta: &[f64], a: &[f64], tb: &[f64], b: &[f64]) -> Option<f64> {
    let key = |t: f64| (t * 1000.0).round() as i64;
    let index: std::collections::HashMap<i64, f64> =
        tb.iter().zip(b).map(|(t, v)| (key(*t), *v)).collect();
    ta.iter()
        .zip(a)
        .filter_map(|(t, v)| index.get(&key(*t)).map(|w| (v - w).abs()))
        .filter(|d| d.is_finite())
        .fold(None, |m: Option<f64>, d| Some(m.map_or(d, |m| m.max(d))))
}

/// Reads a CSV with a header row and a first column `time` (ours or NASA's) into a series.
/// Cells that do not parse as numbers become NaN.
pub fn read_csv(path: &Path) -> Result<TimeSeries, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines();
    let header: Vec<String> = lines
        .next()
        .ok_or_else(|| format!("{}: empty file", path.display()))?
        .split(',')
        .map(|s| s.trim().to_string())
        .collect();
    if header.first().map(String::as_str) != Some("time") {
        return Err(format!(
            "{}: the first column is not `time`",
            path.display()
        ));
    }
    let mut s = TimeSeries::with_capacity(header[1..].to_vec(), 0);
    let mut row = vec![f64::NAN; header.len() - 1];
    for line in lines.filter(|l| !l.trim().is_empty()) {
        let mut cells = line
            .split(',')
            .map(|c| c.trim().parse::<f64>().unwrap_or(f64::NAN));
        let t = cells.next().unwrap_or(f64::NAN);
        row.iter_mut().for_each(|v| *v = f64::NAN);
        for (v, c) in row.iter_mut().zip(cells) {
            *v = c;
        }
        s.push(t, &row);
    }
    Ok(s)
}

/// Colours of successive curves (a qualitative, colour-blind-friendly set).
const COLORS: [RGBColor; 8] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(120, 120, 120),
    RGBColor(0, 0, 0),
];

/// Points of a curve, finite only, reduced to at most [`MAX_POINTS`] by keeping the minimum
/// and maximum of each bucket (so peaks survive).
fn points(c: &Curve) -> Vec<(f64, f64)> {
    let pts: Vec<(f64, f64)> =
        c.x.iter()
            .zip(&c.y)
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|(x, y)| (*x, *y))
            .collect();
    if pts.len() <= MAX_POINTS {
        return pts;
    }
    let bucket = pts.len().div_ceil(MAX_POINTS / 2);
    let mut out = Vec::with_capacity(MAX_POINTS + 2);
    for chunk in pts.chunks(bucket) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[lo].1 {
                lo = i;
            }
            if p.1 > chunk[hi].1 {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}

/// A range with a margin; a flat or empty range becomes a small interval around its value.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
        let pad = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        return (lo - pad, hi + pad);
    }
    (lo - 0.04 * span, hi + 0.04 * span)
}

/// Draws a figure on any plotters backend.
fn render<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, fig: &Figure) -> Result<(), String> {
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (_, h) = root.dim_in_pixel();
    let notes = fig.notes.len().min(6) as u32;
    let (main, foot) = root.split_vertically(h - 16 * notes);
    for (i, n) in fig.notes.iter().take(6).enumerate() {
        let text = if i == 5 && fig.notes.len() > 6 {
            format!("note: … and {} more (see stderr)", fig.notes.len() - 5)
        } else {
            format!("note: {n}")
        };
        foot.draw_text(
            &text,
            &(FONT, 12).into_font().color(&RGBColor(160, 0, 0)),
            (10, 16 * i as i32),
        )
        .map_err(err)?;
    }
    let title = format!("{}{}", fig.title, fig.run_note);
    let main = main.titled(&title, (FONT, 20)).map_err(err)?;
    let rows = fig.panels.len().div_ceil(fig.cols).max(1);
    let areas = main.split_evenly((rows, fig.cols));
    for (panel, area) in fig.panels.iter().zip(areas.iter()) {
        draw_panel(area, panel).map_err(err)?;
    }
    root.present().map_err(err)
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &Panel,
) -> Result<(), DrawingAreaErrorKind<DB::ErrorType>> {
    let curves: Vec<(&Curve, Vec<(f64, f64)>)> = p.curves.iter().map(|c| (c, points(c))).collect();
    let (x0, x1) = range(curves.iter().flat_map(|c| c.1.iter().map(|p| p.0)));
    let (y0, y1) = range(curves.iter().flat_map(|c| c.1.iter().map(|p| p.1)));
    let (x0, x1) = if curves.iter().all(|c| c.1.is_empty()) {
        (0.0, 1.0)
    } else {
        (x0, x1)
    };
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 14))
        .margin(6)
        .x_label_area_size(34)
        .y_label_area_size(y_label_width(p, y0, y1))
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let ticks = p.y_ticks.clone();
    let fmt_y = move |v: &f64| match &ticks {
        Some(t) => {
            let i = v.round();
            if (v - i).abs() < 1e-6 && i >= 0.0 {
                t.get(i as usize).cloned().unwrap_or_default()
            } else {
                String::new()
            }
        }
        None => short(*v, y1 - y0),
    };
    chart
        .configure_mesh()
        .x_desc(&p.x_label)
        .y_desc(&p.y_label)
        .label_style((FONT, 11))
        .axis_desc_style((FONT, 12))
        .x_label_formatter(&|v| short(*v, x1 - x0))
        .y_label_formatter(&fmt_y)
        .light_line_style(TRANSPARENT)
        .bold_line_style(RGBColor(225, 225, 225))
        .draw()?;
    if curves.iter().all(|c| c.1.is_empty()) {
        area.draw_text(
            "no data",
            &(FONT, 14).into_font().color(&RGBColor(160, 0, 0)),
            (80, 60),
        )?;
        return Ok(());
    }
    for (i, (c, pts)) in curves.into_iter().enumerate() {
        let color = COLORS[c.color.unwrap_or(i) % COLORS.len()];
        let style = match c.line {
            Line::Solid | Line::Overlay => color.stroke_width(2),
            Line::Dashed | Line::Thin => color.stroke_width(1),
        };
        let legend = move |(x, y): (i32, i32)| PathElement::new(vec![(x, y), (x + 16, y)], style);
        let drawn = if matches!(c.line, Line::Dashed | Line::Overlay) {
            chart.draw_series(DashedLineSeries::new(pts, 6, 4, style))?
        } else {
            chart.draw_series(LineSeries::new(pts, style))?
        };
        if !c.label.is_empty() {
            drawn.label(&c.label).legend(legend);
        }
    }
    if p.no_legend || (p.curves.len() == 1 && p.curves[0].label == p.title) {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .position(legend_corner(&p.curves, (x0, x1), (y0, y1)))
        .background_style(WHITE.mix(0.8))
        .border_style(RGBColor(200, 200, 200))
        .label_font((FONT, 11))
        .draw()?;
    Ok(())
}

/// Room for the y tick labels (about 7 px a character) and the axis description.
fn y_label_width(p: &Panel, y0: f64, y1: f64) -> u32 {
    let chars = match &p.y_ticks {
        Some(t) => t.iter().map(|s| s.chars().count()).max().unwrap_or(2),
        None => [y0, y1, 0.5 * (y0 + y1)]
            .iter()
            .map(|v| short(*v, y1 - y0).chars().count())
            .max()
            .unwrap_or(4),
    };
    (chars as u32 * 7 + 28).clamp(48, 120)
}

/// The corner of the panel with the fewest data points (where the legend hides least).
fn legend_corner(
    curves: &[Curve],
    (x0, x1): (f64, f64),
    (y0, y1): (f64, f64),
) -> SeriesLabelPosition {
    let mut count = [0usize; 4];
    for c in curves {
        for (x, y) in c.x.iter().zip(&c.y) {
            let (u, v) = ((x - x0) / (x1 - x0), (y - y0) / (y1 - y0));
            let right = u > 0.55;
            let left = u < 0.45;
            let top = v > 0.6;
            let bottom = v < 0.4;
            for (i, hit) in [top && right, top && left, bottom && right, bottom && left]
                .into_iter()
                .enumerate()
            {
                count[i] += usize::from(hit);
            }
        }
    }
    let corners = [
        SeriesLabelPosition::UpperRight,
        SeriesLabelPosition::UpperLeft,
        SeriesLabelPosition::LowerRight,
        SeriesLabelPosition::LowerLeft,
    ];
    let best = (0..4).min_by_key(|&i| count[i]).unwrap_or(0);
    corners[best].clone()
}

/// A compact tick label for a value on an axis spanning `span`: as many decimals as the
/// tick spacing (about a tenth of the span) needs, scientific notation for tiny magnitudes.
fn short(v: f64, span: f64) -> String {
    let span = if span.is_finite() && span > 0.0 {
        span
    } else {
        v.abs().max(1.0)
    };
    if v.abs() < span * 1e-9 {
        return "0".into();
    }
    if v.abs().max(span) < 1e-3 {
        return format!("{v:.2e}");
    }
    let decimals = (-(span / 10.0).log10()).ceil().clamp(0.0, 12.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn series(cols: &[&str], rows: usize) -> TimeSeries {
        let mut s = TimeSeries::with_capacity(cols.iter().map(|c| c.to_string()).collect(), rows);
        for r in 0..rows {
            let t = r as f64 * 0.1;
            let v: Vec<f64> = (0..cols.len()).map(|c| (t + c as f64).sin()).collect();
            s.push(t, &v);
        }
        s
    }

    #[test]
    fn tick_labels_follow_the_span() {
        assert_eq!(short(-2.2e-16, 2.0), "0");
        assert_eq!(short(0.5, 2.0), "0.5");
        assert_eq!(short(20_925_646.5, 4.0), "20925646.5");
        assert_eq!(short(3.0e-5, 6.0e-5), "3.00e-5");
        assert_eq!(short(1500.0, 3000.0), "1500");
    }

    #[test]
    fn kinds_by_name() {
        assert_eq!(kind("force-fight-3"), Kind::ForceFight);
        assert_eq!(kind("rto-wet"), Kind::Rto);
        assert_eq!(kind("city-pair"), Kind::CityPair);
        assert_eq!(kind("nesc-09"), Kind::Nesc(9));
        assert_eq!(kind("oscillator"), Kind::Generic);
        assert_eq!(kind("nesc-x"), Kind::Generic);
    }

    #[test]
    fn column_by_variable_name_whatever_the_instance() {
        let s = series(&["gear.gear.nose.force.z", "fcs.fms.state"], 3);
        let d = Data {
            scenario: None,
            series: &s,
            notes: Vec::new(),
        };
        assert_eq!(
            d.col("gear.nose.force.z").unwrap().0,
            "gear.gear.nose.force.z"
        );
        assert_eq!(d.col("fms.state").unwrap().0, "fcs.fms.state");
        assert!(d.col("nose.force.z").is_none());
    }

    #[test]
    fn decimation_keeps_extremes() {
        let n = 100_000;
        let c = Curve {
            label: String::new(),
            x: (0..n).map(|i| i as f64).collect(),
            y: (0..n)
                .map(|i| if i == 54_321 { 9.0 } else { 0.0 })
                .collect(),
            line: Line::Solid,
            color: None,
        };
        let p = points(&c);
        assert!(p.len() <= MAX_POINTS + 2);
        assert!(p.iter().any(|&(x, y)| x == 54_321.0 && y == 9.0));
    }

    #[test]
    fn dedicated_figures_with_missing_columns_do_not_panic() {
        let dir = std::env::temp_dir().join(format!("xtask-plot-test-{}", std::process::id()));
        let s = series(&["airframe.att.phi", "act.ema1.torque"], 50);
        for name in [
            "force-fight",
            "rto",
            "city-pair",
            "autoland",
            "cruise-turn",
            "nesc-01",
            "other",
        ] {
            let files = plot(name, None, &s, &dir).unwrap();
            assert!(
                files
                    .iter()
                    .all(|f| f.metadata().is_ok_and(|m| m.len() > 0))
            );
        }
        let empty = TimeSeries::default();
        plot("rto", None, &empty, &dir).unwrap();
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn csv_reads_our_and_nasa_layouts() {
        let dir = std::env::temp_dir().join(format!("xtask-csv-test-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("a.csv");
        std::fs::write(&f, "time,a.x,b\n0,1,2\n0.1,3,\n").unwrap();
        let s = read_csv(&f).unwrap();
        assert_eq!(s.columns, ["a.x", "b"]);
        assert_eq!(s.column("a.x").unwrap(), [1.0, 3.0]);
        assert!(s.column("b").unwrap()[1].is_nan());
        let _ = std::fs::remove_dir_all(&dir);
    }
}
