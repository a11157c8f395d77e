//! The co-simulation master: instantiation, initialization, the macro-step loop with
//! Gauss-Seidel or Jacobi coupling, recording, stop conditions and the run summary.
//!
//! Everything the loop needs is resolved in [`Simulation::new`]: per FMU and per type one
//! vector of value references to read after each step (connection sources, recorded and
//! condition variables, deduplicated) and one vector of connected inputs to write before each
//! step; connections become index triples copying between those buffers. The loop then makes
//! one batched `fmi2Get*`/`fmi2Set*` call per FMU and type and allocates nothing (String
//! connections are the exception: they are copied one by one through owned strings).
#![forbid(unsafe_code)]

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use serde_json::{Map, Value as Json, json};

use crate::error::{Error, FmiError, Location, io_err};
use crate::expr::{CmpOp, Condition, VarRef};
use crate::fmu::{Fmu, Instance, InstanceOptions, Status, Value};
use crate::model_description::{
    Causality, Initial, ModelDescription, ScalarVariable, VarType, Variability,
};
use crate::output::{CsvWriter, Progress, TimeSeries};
use crate::scenario::{Coupling, ParamValue, Scenario, StepPolicy};

/// Extra summary metrics computed by the caller from the finished (or failed) run.
pub type MetricsHook = Box<dyn Fn(&RunReport) -> Map<String, Json>>;

/// Options for [`Simulation::run`].
#[derive(Default)]
pub struct RunOptions {
    /// Progress line on stderr: `None` shows it only when stderr is a terminal.
    pub progress: Option<bool>,
    /// Called before the summary is written; its entries go under `"metrics"` in the summary
    /// and into [`RunReport::metrics`].
    pub metrics: Option<MetricsHook>,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq)]
pub enum RunStatus {
    /// Reached `stop_time`.
    Completed,
    /// The `[stop]` condition held.
    Stopped {
        /// Time at which it held, s.
        time: f64,
        /// The condition text.
        condition: String,
    },
    /// An FMU returned `fmi2Discard` and reported `fmi2Terminated = true`.
    Terminated {
        /// The instance.
        instance: String,
        /// Time reached, s.
        time: f64,
    },
    /// An error ended the run (see [`RunError`]).
    Error,
}

impl RunStatus {
    /// The summary spelling: `completed`, `stopped`, `terminated` or `error`.
    pub fn as_str(&self) -> &'static str {
        match self {
            RunStatus::Completed => "completed",
            RunStatus::Stopped { .. } => "stopped",
            RunStatus::Terminated { .. } => "terminated",
            RunStatus::Error => "error",
        }
    }
}

/// What a run produced. Also carried by [`RunError`] for failed runs.
#[derive(Debug, Clone, PartialEq)]
pub struct RunReport {
    /// Scenario name.
    pub scenario: String,
    /// How the run ended.
    pub status: RunStatus,
    /// Start time, s.
    pub start_time: f64,
    /// Last time reached by every FMU, s.
    pub end_time: f64,
    /// `end_time - start_time`, s.
    pub sim_time_s: f64,
    /// Wall time of the whole run (initialization, loop, termination), s.
    pub wall_time_s: f64,
    /// Wall time of the macro-step loop alone, s.
    pub loop_wall_time_s: f64,
    /// `sim_time_s / wall_time_s`.
    pub real_time_factor: f64,
    /// Macro steps taken.
    pub macro_steps: u64,
    /// Smallest macro step taken, s (0 if none).
    pub min_step_s: f64,
    /// Largest macro step taken, s (0 if none).
    pub max_step_s: f64,
    /// Wall time spent inside `fmi2DoStep`, s.
    pub fmu_step_time_s: f64,
    /// Loop wall time outside `fmi2DoStep` (get/set, exchange, recording, conditions) per macro
    /// step, s.
    pub master_overhead_per_step_s: f64,
    /// The CSV file.
    pub csv_path: PathBuf,
    /// The summary file.
    pub summary_path: PathBuf,
    /// Everything recorded (also in the CSV).
    pub series: TimeSeries,
    /// Metrics returned by the [`MetricsHook`].
    pub metrics: Map<String, Json>,
}

/// A failed run: the error plus everything recorded until then (already flushed to the CSV and
/// summarised with an `error` object).
#[derive(Debug)]
pub struct RunError {
    /// What went wrong.
    pub error: Error,
    /// The partial report.
    pub report: Box<RunReport>,
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "scenario \"{}\" failed: {}",
            self.report.scenario, self.error
        )
    }
}

impl std::error::Error for RunError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.error)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kind {
    Real,
    Int,
    Bool,
}

/// A value in a node's read buffer.
#[derive(Debug, Clone, Copy)]
struct Probe {
    node: usize,
    kind: Kind,
    slot: usize,
}

#[derive(Debug, Clone, Copy)]
struct Link {
    src_slot: usize,
    dst_node: usize,
    dst_slot: usize,
}

#[derive(Debug, Clone)]
struct StringLink {
    src_vr: u32,
    dst_node: usize,
    dst_vr: u32,
}

#[derive(Debug, Default)]
struct Links {
    real: Vec<Link>,
    int: Vec<Link>,
    bool: Vec<Link>,
    string: Vec<StringLink>,
}

#[derive(Debug, Clone, Copy)]
struct CTerm {
    probe: Probe,
    op: CmpOp,
    value: f64,
}

#[derive(Debug, Clone)]
struct CCondition {
    text: String,
    terms: Vec<CTerm>,
}

struct Node {
    name: String,
    inst: Instance,
    params: Vec<(String, Value, Location)>,
    // Read after every step.
    r_vr: Vec<u32>,
    r_val: Vec<f64>,
    i_vr: Vec<u32>,
    i_val: Vec<i32>,
    b_vr: Vec<u32>,
    b_val: Vec<i32>,
    // Connected inputs, written before every step.
    ri_vr: Vec<u32>,
    ri_val: Vec<f64>,
    ii_vr: Vec<u32>,
    ii_val: Vec<i32>,
    bi_vr: Vec<u32>,
    bi_val: Vec<i32>,
    // Start values of the connected inputs, restored at the start of every run.
    ri_start: Vec<f64>,
    ii_start: Vec<i32>,
    bi_start: Vec<i32>,
}

impl Node {
    /// Put the start values back into the connected-input buffers: a second run (after
    /// `fmi2Reset`) must not see the last exchange of the previous run while the instances
    /// that feed them are not initialised yet.
    fn restore_input_starts(&mut self) {
        self.ri_val.copy_from_slice(&self.ri_start);
        self.ii_val.copy_from_slice(&self.ii_start);
        self.bi_val.copy_from_slice(&self.bi_start);
    }

    fn read_slot(&mut self, kind: Kind, vr: u32) -> usize {
        fn slot<T: Default>(vrs: &mut Vec<u32>, vals: &mut Vec<T>, vr: u32) -> usize {
            if let Some(i) = vrs.iter().position(|&v| v == vr) {
                return i;
            }
            vrs.push(vr);
            vals.push(T::default());
            vrs.len() - 1
        }
        match kind {
            Kind::Real => slot(&mut self.r_vr, &mut self.r_val, vr),
            Kind::Int => slot(&mut self.i_vr, &mut self.i_val, vr),
            Kind::Bool => slot(&mut self.b_vr, &mut self.b_val, vr),
        }
    }

    fn input_slot(&mut self, kind: Kind, var: &ScalarVariable) -> usize {
        let vr = var.value_reference;
        match kind {
            Kind::Real => {
                self.ri_vr.push(vr);
                self.ri_val.push(match var.start {
                    Some(crate::model_description::StartValue::Real(v)) => v,
                    _ => 0.0,
                });
                self.ri_start
                    .push(*self.ri_val.last().expect("just pushed"));
                self.ri_vr.len() - 1
            }
            Kind::Int => {
                self.ii_vr.push(vr);
                self.ii_val.push(match var.start {
                    Some(crate::model_description::StartValue::Integer(v)) => v,
                    _ => 0,
                });
                self.ii_start
                    .push(*self.ii_val.last().expect("just pushed"));
                self.ii_vr.len() - 1
            }
            Kind::Bool => {
                self.bi_vr.push(vr);
                self.bi_val.push(match var.start {
                    Some(crate::model_description::StartValue::Boolean(v)) => i32::from(v),
                    _ => 0,
                });
                self.bi_start
                    .push(*self.bi_val.last().expect("just pushed"));
                self.bi_vr.len() - 1
            }
        }
    }
}

fn kind_of(t: VarType) -> Option<Kind> {
    match t.access_type() {
        VarType::Real => Some(Kind::Real),
        VarType::Integer => Some(Kind::Int),
        VarType::Boolean => Some(Kind::Bool),
        _ => None,
    }
}

/// A scenario instantiated and ready to run.
pub struct Simulation {
    scenario: Scenario,
    nodes: Vec<Node>,
    links: Vec<Links>,
    columns: Vec<String>,
    probes: Vec<Probe>,
    stop: Option<CCondition>,
    after: Option<CCondition>,
    refine: Vec<CCondition>,
    ran: bool,
}

impl std::fmt::Debug for Simulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Simulation")
            .field("scenario", &self.scenario.name)
            .field(
                "instances",
                &self
                    .nodes
                    .iter()
                    .map(|n| n.name.as_str())
                    .collect::<Vec<_>>(),
            )
            .finish()
    }
}

fn unit_text(md: &ModelDescription, unit: Option<&str>) -> String {
    match unit {
        None => "(no unit)".into(),
        Some(u) => match md.unit_definition(u).and_then(|d| d.base_unit) {
            Some(b) => format!("\"{u}\" [{b}]"),
            None => format!("\"{u}\" [no BaseUnit]"),
        },
    }
}

impl Simulation {
    /// Unpacks every FMU of the scenario into `work_dir/<instance>/`, instantiates it, and
    /// resolves and checks every name, type and unit.
    pub fn new(scenario: &Scenario, work_dir: impl AsRef<Path>) -> Result<Simulation, Error> {
        let work_dir = work_dir.as_ref();
        std::fs::create_dir_all(work_dir).map_err(io_err(work_dir))?;
        let mut nodes: Vec<Node> = Vec::new();
        for spec in &scenario.fmus {
            let path = spec.resolved_path()?;
            let dir = work_dir.join(&spec.name);
            if dir.exists() {
                std::fs::remove_dir_all(&dir).map_err(io_err(&dir))?;
            }
            let fmu = Fmu::load_into(&path, &dir)?;
            if scenario.step.policy == StepPolicy::Variable {
                let can = fmu
                    .model_description()
                    .co_simulation
                    .as_ref()
                    .is_some_and(|c| c.can_handle_variable_communication_step_size);
                if !can {
                    return Err(Error::Invalid {
                        message: format!(
                            "step policy \"variable\" needs canHandleVariableCommunicationStepSize=\"true\", which FMU \"{}\" ({}) does not declare",
                            spec.name,
                            path.display()
                        ),
                        location: Some(spec.location.clone()),
                    });
                }
            }
            let options = InstanceOptions {
                logging_on: spec.logging,
                echo_log: spec.logging,
                ..InstanceOptions::default()
            };
            let inst = fmu.instantiate_with(&spec.name, &options)?;
            nodes.push(Node {
                name: spec.name.clone(),
                inst,
                params: Vec::new(),
                r_vr: Vec::new(),
                r_val: Vec::new(),
                i_vr: Vec::new(),
                i_val: Vec::new(),
                b_vr: Vec::new(),
                b_val: Vec::new(),
                ri_vr: Vec::new(),
                ri_val: Vec::new(),
                ii_vr: Vec::new(),
                ii_val: Vec::new(),
                bi_vr: Vec::new(),
                bi_val: Vec::new(),
                ri_start: Vec::new(),
                ii_start: Vec::new(),
                bi_start: Vec::new(),
            });
        }

        let lookup = |nodes: &[Node],
                      r: &VarRef,
                      location: &Location|
         -> Result<(usize, ScalarVariable), Error> {
            let idx =
                scenario
                    .instance_index(&r.instance)
                    .ok_or_else(|| Error::UnknownInstance {
                        name: r.instance.clone(),
                        known: scenario.fmus.iter().map(|f| f.name.clone()).collect(),
                        location: Some(location.clone()),
                    })?;
            let md = nodes[idx].inst.model_description();
            md.variable(&r.variable)
                .cloned()
                .map(|v| (idx, v))
                .ok_or_else(|| Error::UnknownVariable {
                    instance: r.instance.clone(),
                    name: r.variable.clone(),
                    suggestions: md
                        .similar_names(&r.variable, 5)
                        .into_iter()
                        .map(str::to_owned)
                        .collect(),
                    location: Some(location.clone()),
                })
        };

        // ---- connections
        let mut links: Vec<Links> = (0..nodes.len()).map(|_| Links::default()).collect();
        let mut connected_inputs: HashMap<(usize, u32), ()> = HashMap::new();
        for c in &scenario.connections {
            let (si, sv) = lookup(&nodes, &c.from, &c.location)?;
            let (di, dv) = lookup(&nodes, &c.to, &c.location)?;
            let what = format!("connection {} -> {}", c.from, c.to);
            if dv.causality != Causality::Input {
                return Err(Error::Invalid {
                    message: format!(
                        "{what}: {} has causality \"{}\"; only inputs can be connected to",
                        c.to, dv.causality
                    ),
                    location: Some(c.location.clone()),
                });
            }
            if matches!(sv.causality, Causality::Independent | Causality::Input) {
                return Err(Error::Invalid {
                    message: format!(
                        "{what}: {} has causality \"{}\" and cannot drive a connection",
                        c.from, sv.causality
                    ),
                    location: Some(c.location.clone()),
                });
            }
            if sv.var_type != dv.var_type {
                return Err(Error::TypeMismatch {
                    what,
                    expected: dv.var_type,
                    found: format!("{} ({})", sv.var_type, c.from),
                    location: Some(c.location.clone()),
                });
            }
            let smd = nodes[si].inst.model_description();
            let dmd = nodes[di].inst.model_description();
            let su = smd.effective_unit(&sv).map(str::to_owned);
            let du = dmd.effective_unit(&dv).map(str::to_owned);
            let sbase = su
                .as_deref()
                .and_then(|u| smd.unit_definition(u))
                .and_then(|d| d.base_unit);
            let dbase = du
                .as_deref()
                .and_then(|u| dmd.unit_definition(u))
                .and_then(|d| d.base_unit);
            if su != du || sbase != dbase {
                return Err(Error::UnitMismatch {
                    what,
                    from_unit: format!("{} has {}", c.from, unit_text(smd, su.as_deref())),
                    to_unit: format!("{} has {}", c.to, unit_text(dmd, du.as_deref())),
                    location: Some(c.location.clone()),
                });
            }
            connected_inputs.insert((di, dv.value_reference), ());
            match kind_of(sv.var_type) {
                Some(kind) => {
                    let src_slot = nodes[si].read_slot(kind, sv.value_reference);
                    let dst_slot = nodes[di].input_slot(kind, &dv);
                    let link = Link {
                        src_slot,
                        dst_node: di,
                        dst_slot,
                    };
                    match kind {
                        Kind::Real => links[si].real.push(link),
                        Kind::Int => links[si].int.push(link),
                        Kind::Bool => links[si].bool.push(link),
                    }
                }
                None => links[si].string.push(StringLink {
                    src_vr: sv.value_reference,
                    dst_node: di,
                    dst_vr: dv.value_reference,
                }),
            }
        }

        // ---- parameters
        for (idx, spec) in scenario.fmus.iter().enumerate() {
            for p in &spec.parameters {
                let (name, value) = &p.value;
                let r = VarRef {
                    instance: spec.name.clone(),
                    variable: name.clone(),
                };
                let (_, var) = lookup(&nodes, &r, &p.location)?;
                let settable = matches!(var.causality, Causality::Parameter | Causality::Input)
                    || matches!(var.initial, Some(Initial::Exact | Initial::Approx));
                if !settable || var.variability == Variability::Constant {
                    return Err(Error::Invalid {
                        message: format!(
                            "{r} cannot be set as a parameter (causality \"{}\", variability \"{}\", initial {})",
                            var.causality,
                            var.variability,
                            var.initial
                                .map(|i| format!("\"{i}\""))
                                .unwrap_or_else(|| "default".into())
                        ),
                        location: Some(p.location.clone()),
                    });
                }
                if connected_inputs.contains_key(&(idx, var.value_reference))
                    && var.causality == Causality::Input
                {
                    return Err(Error::Invalid {
                        message: format!("{r} is a connected input; it cannot also be a parameter"),
                        location: Some(p.location.clone()),
                    });
                }
                let mismatch = || Error::TypeMismatch {
                    what: format!("parameter {r}"),
                    expected: var.var_type,
                    found: value.type_name().to_owned(),
                    location: Some(p.location.clone()),
                };
                let v = match (var.var_type.access_type(), value) {
                    (VarType::Real, ParamValue::Real(x)) => Value::Real(*x),
                    (VarType::Real, ParamValue::Integer(x)) => Value::Real(*x as f64),
                    (VarType::Integer, ParamValue::Integer(x)) => {
                        Value::Integer(i32::try_from(*x).map_err(|_| Error::Invalid {
                            message: format!(
                                "parameter {r} = {x} does not fit a 32-bit fmi2Integer"
                            ),
                            location: Some(p.location.clone()),
                        })?)
                    }
                    (VarType::Boolean, ParamValue::Boolean(x)) => Value::Boolean(*x),
                    (VarType::String, ParamValue::String(x)) => Value::String(x.clone()),
                    _ => return Err(mismatch()),
                };
                nodes[idx]
                    .params
                    .push((name.clone(), v, p.location.clone()));
            }
        }

        // ---- recorded variables
        let mut columns = Vec::new();
        let mut probes = Vec::new();
        let numeric_probe =
            |nodes: &mut Vec<Node>, r: &VarRef, location: &Location| -> Result<Probe, Error> {
                let (idx, var) = lookup(nodes, r, location)?;
                let kind = kind_of(var.var_type).ok_or_else(|| Error::TypeMismatch {
                    what: format!("{r} (recorded or compared)"),
                    expected: VarType::Real,
                    found: var.var_type.to_string(),
                    location: Some(location.clone()),
                })?;
                let slot = nodes[idx].read_slot(kind, var.value_reference);
                Ok(Probe {
                    node: idx,
                    kind,
                    slot,
                })
            };
        if scenario.output.variables.is_empty() {
            for (idx, node) in nodes.iter_mut().enumerate() {
                let outs: Vec<(String, Kind, u32)> = node
                    .inst
                    .model_description()
                    .variables
                    .iter()
                    .filter(|v| v.causality == Causality::Output)
                    .filter_map(|v| {
                        kind_of(v.var_type).map(|k| (v.name.clone(), k, v.value_reference))
                    })
                    .collect();
                for (name, kind, vr) in outs {
                    let slot = node.read_slot(kind, vr);
                    columns.push(format!("{}.{name}", node.name));
                    probes.push(Probe {
                        node: idx,
                        kind,
                        slot,
                    });
                }
            }
        } else {
            for v in &scenario.output.variables {
                probes.push(numeric_probe(&mut nodes, &v.value, &v.location)?);
                columns.push(v.value.to_string());
            }
        }

        // ---- conditions
        let compile = |nodes: &mut Vec<Node>,
                       c: &Condition,
                       location: &Location|
         -> Result<CCondition, Error> {
            let mut terms = Vec::new();
            for t in &c.terms {
                terms.push(CTerm {
                    probe: numeric_probe(nodes, &t.var, location)?,
                    op: t.op,
                    value: t.value,
                });
            }
            Ok(CCondition {
                text: c.to_string(),
                terms,
            })
        };
        let (stop, after) = match &scenario.stop {
            None => (None, None),
            Some(s) => (
                Some(compile(
                    &mut nodes,
                    &s.condition.value,
                    &s.condition.location,
                )?),
                match &s.after {
                    None => None,
                    Some(a) => Some(compile(&mut nodes, &a.value, &a.location)?),
                },
            ),
        };
        let mut refine = Vec::new();
        for r in &scenario.step.refine_when {
            refine.push(compile(&mut nodes, &r.value, &r.location)?);
        }

        Ok(Simulation {
            scenario: scenario.clone(),
            nodes,
            links,
            columns,
            probes,
            stop,
            after,
            refine,
            ran: false,
        })
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// Recorded column names (`instance.variable`).
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// An instance by name.
    pub fn instance(&self, name: &str) -> Option<&Instance> {
        self.nodes.iter().find(|n| n.name == name).map(|n| &n.inst)
    }

    /// An instance by name, mutable (e.g. to set extra values before [`Simulation::run`]).
    pub fn instance_mut(&mut self, name: &str) -> Option<&mut Instance> {
        self.nodes
            .iter_mut()
            .find(|n| n.name == name)
            .map(|n| &mut n.inst)
    }

    /// Runs the scenario: writes `<out_dir>/<scenario>.csv` and `<out_dir>/<scenario>.summary.json`.
    ///
    /// Sequence: `fmi2SetupExperiment` (start, stop, tolerance), `fmi2EnterInitializationMode`,
    /// parameters, `fmi2ExitInitializationMode`, an initial exchange in stepping order, then the
    /// macro steps, then `fmi2Terminate`. A second call resets the instances first.
    ///
    /// On failure the rows recorded so far are flushed, the summary gets an `error` object, and
    /// the error is returned together with the partial report.
    pub fn run(
        &mut self,
        out_dir: impl AsRef<Path>,
        options: &RunOptions,
    ) -> Result<RunReport, RunError> {
        let wall_start = Instant::now();
        let out_dir = out_dir.as_ref();
        let csv_path = out_dir.join(format!("{}.csv", self.scenario.name));
        let summary_path = out_dir.join(format!("{}.summary.json", self.scenario.name));
        let sc = &self.scenario;
        let rows_hint = {
            let dt = sc
                .output
                .interval
                .unwrap_or(sc.step.size)
                .max(sc.step.min_size);
            (((sc.stop_time - sc.start_time) / dt).ceil() as usize)
                .saturating_add(2)
                .min(4_000_000)
        };
        let mut st = LoopState {
            series: TimeSeries::with_capacity(self.columns.clone(), rows_hint),
            csv: None,
            row: vec![0.0; self.columns.len()],
            t: sc.start_time,
            steps: 0,
            h_min: f64::INFINITY,
            h_max: 0.0,
            fmu_time: Duration::ZERO,
            loop_time: Duration::ZERO,
        };
        let result = std::fs::create_dir_all(out_dir)
            .map_err(io_err(out_dir))
            .and_then(|()| CsvWriter::create(&csv_path, &self.columns))
            .and_then(|w| {
                st.csv = Some(w);
                self.execute(&mut st, options)
            });
        let flushed = st.csv.as_mut().map(|c| c.flush()).unwrap_or(Ok(()));
        let result = result.and_then(|status| flushed.map(|()| status));
        self.ran = true;

        let sim_time = st.t - self.scenario.start_time;
        let wall = wall_start.elapsed().as_secs_f64();
        let loop_s = st.loop_time.as_secs_f64();
        let fmu_s = st.fmu_time.as_secs_f64();
        let mut report = RunReport {
            scenario: self.scenario.name.clone(),
            status: result
                .as_ref()
                .map(Clone::clone)
                .unwrap_or(RunStatus::Error),
            start_time: self.scenario.start_time,
            end_time: st.t,
            sim_time_s: sim_time,
            wall_time_s: wall,
            loop_wall_time_s: loop_s,
            real_time_factor: if wall > 0.0 {
                sim_time / wall
            } else {
                f64::INFINITY
            },
            macro_steps: st.steps,
            min_step_s: if st.steps > 0 { st.h_min } else { 0.0 },
            max_step_s: st.h_max,
            fmu_step_time_s: fmu_s,
            master_overhead_per_step_s: if st.steps > 0 {
                (loop_s - fmu_s).max(0.0) / st.steps as f64
            } else {
                0.0
            },
            csv_path,
            summary_path: summary_path.clone(),
            series: st.series,
            metrics: Map::new(),
        };
        if let Some(hook) = &options.metrics {
            report.metrics = hook(&report);
        }
        let summary = summary_json(&self.scenario, &report, result.as_ref().err());
        let written = serde_json::to_string_pretty(&summary)
            .map_err(|e| Error::Invalid {
                message: format!("cannot serialise the summary: {e}"),
                location: None,
            })
            .and_then(|text| {
                std::fs::write(&summary_path, text + "\n").map_err(io_err(&summary_path))
            });
        match (result, written) {
            (Ok(_), Ok(())) => Ok(report),
            (Err(error), _) | (Ok(_), Err(error)) => {
                report.status = RunStatus::Error;
                Err(RunError {
                    error,
                    report: Box::new(report),
                })
            }
        }
    }

    fn execute(&mut self, st: &mut LoopState, options: &RunOptions) -> Result<RunStatus, Error> {
        let start = self.scenario.start_time;
        let stop_time = self.scenario.stop_time;
        let tol = self.scenario.tolerance;
        let at = |mut e: FmiError, t: f64| {
            e.time = Some(t);
            Error::Fmi(e)
        };

        // ---- initialization
        // With `init_order`, each instance is initialised in turn and gets the outputs of the
        // instances initialised before it as inputs while in initialization mode.
        let init_seq: Vec<usize> = match &self.scenario.init_order {
            Some(o) => o.clone(),
            None => (0..self.nodes.len()).collect(),
        };
        let sequential = self.scenario.init_order.is_some();
        for node in &mut self.nodes {
            node.restore_input_starts();
        }
        for &i in &init_seq {
            let node = &mut self.nodes[i];
            node.inst.set_error_time(Some(start));
            if self.ran {
                node.inst.reset().map_err(|e| at(e, start))?;
            }
            node.inst
                .setup_experiment(tol, start, Some(stop_time))
                .map_err(|e| at(e, start))?;
            node.inst
                .enter_initialization_mode()
                .map_err(|e| at(e, start))?;
            for (name, value, location) in &node.params {
                node.inst
                    .set_value(name, value.clone())
                    .map_err(|e| match e {
                        Error::Fmi(f) => at(f, start),
                        Error::TypeMismatch {
                            what,
                            expected,
                            found,
                            ..
                        } => Error::TypeMismatch {
                            what,
                            expected,
                            found,
                            location: Some(location.clone()),
                        },
                        other => other,
                    })?;
            }
            if sequential {
                // Inputs from instances not yet initialised still hold their start values.
                self.set_inputs(i).map_err(|e| at(e, start))?;
            }
            let node = &mut self.nodes[i];
            node.inst
                .exit_initialization_mode()
                .map_err(|e| at(e, start))?;
            if sequential {
                self.get_outputs(i).map_err(|e| at(e, start))?;
                self.scatter(i).map_err(|e| at(e, start))?;
            }
        }
        let order = self.scenario.order.clone();
        for &i in &order {
            self.set_inputs(i).map_err(|e| at(e, start))?;
            self.get_outputs(i).map_err(|e| at(e, start))?;
            self.scatter(i).map_err(|e| at(e, start))?;
        }
        for i in 0..self.nodes.len() {
            self.set_inputs(i).map_err(|e| at(e, start))?;
        }
        self.record(st, start)?;

        // ---- macro steps
        let step = &self.scenario.step;
        let (size, min_size, variable) = (
            step.size,
            step.min_size,
            step.policy == StepPolicy::Variable,
        );
        let eps = size * 1e-9;
        let interval = self.scenario.output.interval;
        let mut next_out_k: u64 = 1;
        let mut gate_open = self.after.is_none();
        if let Some(a) = &self.after {
            gate_open = self.holds(a);
        }
        // Values at the start of the previous step of the terms used for crossing prediction
        // (gate terms, then stop terms).
        let n_gate = self.after.as_ref().map_or(0, |c| c.terms.len());
        let mut prev: Vec<f64> = self
            .after
            .iter()
            .chain(self.stop.iter())
            .flat_map(|c| c.terms.iter())
            .map(|t| self.value(t.probe))
            .collect();
        let mut last_h = size;
        let mut progress = Progress::new(options.progress, &self.scenario.name, start, stop_time);
        let coupling = self.scenario.coupling;
        let loop_start = Instant::now();
        let mut status = RunStatus::Completed;
        let mut t = start;
        let mut recorded_last = true;

        while t < stop_time - eps {
            // Step size.
            let mut h = size;
            if variable {
                if self.refine.iter().any(|c| self.holds(c)) {
                    h = min_size;
                }
                let (cond, offset) = if gate_open {
                    (self.stop.as_ref(), n_gate)
                } else {
                    (self.after.as_ref(), 0)
                };
                if let Some(cond) = cond {
                    for (k, term) in cond.terms.iter().enumerate() {
                        let x = self.value(term.probe);
                        if let Some(tc) =
                            time_to_cross(term.op, x, prev[offset + k], term.value, last_h)
                        {
                            if tc < h {
                                h = tc.max(min_size);
                            }
                        }
                    }
                }
            }
            let mut t_next = if variable {
                t + h
            } else {
                start + (st.steps + 1) as f64 * size
            };
            if t_next > stop_time - eps {
                t_next = stop_time;
            }
            let h = t_next - t;
            if variable {
                // Values at the start of this step, for the next crossing prediction.
                let mut k = 0;
                for c in self.after.iter().chain(self.stop.iter()) {
                    for term in &c.terms {
                        prev[k] = self.value(term.probe);
                        k += 1;
                    }
                }
            }

            // Step and exchange.
            match coupling {
                Coupling::GaussSeidel => {
                    for &i in &order {
                        self.set_inputs(i).map_err(|e| at(e, t))?;
                        if let Some(s) = self.step_node(i, t, h, st)? {
                            status = s;
                        }
                        self.get_outputs(i).map_err(|e| at(e, t_next))?;
                        self.scatter(i).map_err(|e| at(e, t_next))?;
                    }
                }
                Coupling::Jacobi => {
                    for &i in &order {
                        self.set_inputs(i).map_err(|e| at(e, t))?;
                        if let Some(s) = self.step_node(i, t, h, st)? {
                            status = s;
                        }
                    }
                    for &i in &order {
                        self.get_outputs(i).map_err(|e| at(e, t_next))?;
                        self.scatter(i).map_err(|e| at(e, t_next))?;
                    }
                }
            }
            st.steps += 1;
            st.h_min = st.h_min.min(h);
            st.h_max = st.h_max.max(h);
            t = t_next;
            st.t = t;
            last_h = h;

            // Conditions.
            if !gate_open {
                gate_open = self.after.as_ref().is_some_and(|a| self.holds(a));
            }
            if gate_open {
                if let Some(stop) = &self.stop {
                    if self.holds(stop) {
                        status = RunStatus::Stopped {
                            time: t,
                            condition: stop.text.clone(),
                        };
                    }
                }
            }

            // Recording.
            let due = match interval {
                None => true,
                Some(iv) => {
                    let due = t >= start + next_out_k as f64 * iv - eps;
                    while t >= start + next_out_k as f64 * iv - eps {
                        next_out_k += 1;
                    }
                    due
                }
            };
            recorded_last = false;
            if due || status != RunStatus::Completed {
                self.record(st, t)?;
                recorded_last = true;
            }
            if status != RunStatus::Completed {
                break;
            }
            progress.update(t);
        }
        if !recorded_last {
            self.record(st, t)?;
        }
        st.loop_time = loop_start.elapsed();
        progress.finish(t);

        for node in &mut self.nodes {
            node.inst.terminate().map_err(|e| at(e, t))?;
        }
        Ok(status)
    }

    /// `fmi2DoStep` on one node; `Some(status)` when the FMU asked to terminate.
    #[inline]
    fn step_node(
        &mut self,
        i: usize,
        t: f64,
        h: f64,
        st: &mut LoopState,
    ) -> Result<Option<RunStatus>, Error> {
        let node = &mut self.nodes[i];
        let t0 = Instant::now();
        let s = node.inst.do_step(t, h, true);
        st.fmu_time += t0.elapsed();
        match s? {
            Status::Ok | Status::Warning => Ok(None),
            Status::Discard => {
                if node.inst.terminated().unwrap_or(false) {
                    Ok(Some(RunStatus::Terminated {
                        instance: node.name.clone(),
                        time: t + h,
                    }))
                } else {
                    Err(Error::Fmi(FmiError {
                        instance: node.name.clone(),
                        function: "fmi2DoStep",
                        status: Status::Discard,
                        time: Some(t),
                        messages: node.inst.take_unreported_messages(),
                    }))
                }
            }
            other => Err(Error::Fmi(FmiError {
                instance: node.name.clone(),
                function: "fmi2DoStep",
                status: other,
                time: Some(t),
                messages: node.inst.take_unreported_messages(),
            })),
        }
    }

    #[inline]
    fn set_inputs(&mut self, i: usize) -> Result<(), FmiError> {
        let n = &mut self.nodes[i];
        if !n.ri_vr.is_empty() {
            n.inst.set_real(&n.ri_vr, &n.ri_val)?;
        }
        if !n.ii_vr.is_empty() {
            n.inst.set_integer(&n.ii_vr, &n.ii_val)?;
        }
        if !n.bi_vr.is_empty() {
            n.inst.set_boolean_raw(&n.bi_vr, &n.bi_val)?;
        }
        Ok(())
    }

    #[inline]
    fn get_outputs(&mut self, i: usize) -> Result<(), FmiError> {
        let n = &mut self.nodes[i];
        if !n.r_vr.is_empty() {
            n.inst.get_real(&n.r_vr, &mut n.r_val)?;
        }
        if !n.i_vr.is_empty() {
            n.inst.get_integer(&n.i_vr, &mut n.i_val)?;
        }
        if !n.b_vr.is_empty() {
            n.inst.get_boolean_raw(&n.b_vr, &mut n.b_val)?;
        }
        Ok(())
    }

    #[inline]
    fn scatter(&mut self, i: usize) -> Result<(), FmiError> {
        let links = &self.links[i];
        for l in &links.real {
            let v = self.nodes[i].r_val[l.src_slot];
            self.nodes[l.dst_node].ri_val[l.dst_slot] = v;
        }
        for l in &links.int {
            let v = self.nodes[i].i_val[l.src_slot];
            self.nodes[l.dst_node].ii_val[l.dst_slot] = v;
        }
        for l in &links.bool {
            let v = self.nodes[i].b_val[l.src_slot];
            self.nodes[l.dst_node].bi_val[l.dst_slot] = v;
        }
        for l in &links.string {
            let v = self.nodes[i].inst.get_string(&[l.src_vr])?;
            let v: Vec<&str> = v.iter().map(String::as_str).collect();
            self.nodes[l.dst_node]
                .inst
                .set_string(&[l.dst_vr], &v)
                .map_err(|e| match e {
                    Error::Fmi(f) => f,
                    other => FmiError {
                        instance: self.nodes[l.dst_node].name.clone(),
                        function: "fmi2SetString",
                        status: Status::Error,
                        time: None,
                        messages: vec![crate::fmu::LogMessage {
                            instance: self.nodes[l.dst_node].name.clone(),
                            status: Status::Error,
                            category: "master".into(),
                            message: other.to_string(),
                        }],
                    },
                })?;
        }
        Ok(())
    }

    #[inline]
    fn value(&self, p: Probe) -> f64 {
        let n = &self.nodes[p.node];
        match p.kind {
            Kind::Real => n.r_val[p.slot],
            Kind::Int => f64::from(n.i_val[p.slot]),
            Kind::Bool => f64::from(i32::from(n.b_val[p.slot] != 0)),
        }
    }

    #[inline]
    fn holds(&self, c: &CCondition) -> bool {
        c.terms
            .iter()
            .all(|t| t.op.eval(self.value(t.probe), t.value))
    }

    fn record(&self, st: &mut LoopState, t: f64) -> Result<(), Error> {
        for (slot, p) in st.row.iter_mut().zip(&self.probes) {
            *slot = self.value(*p);
        }
        st.series.push(t, &st.row);
        match st.csv.as_mut() {
            Some(csv) => csv.write_row(t, &st.row),
            None => Ok(()),
        }
    }
}

struct LoopState {
    series: TimeSeries,
    csv: Option<CsvWriter>,
    row: Vec<f64>,
    t: f64,
    steps: u64,
    h_min: f64,
    h_max: f64,
    fmu_time: Duration,
    loop_time: Duration,
}

/// Predicted time until `x op c` becomes true, from the rate over the last step; `None` if it
/// already holds, the value moves away, or the operator is `==`/`!=`.
fn time_to_cross(op: CmpOp, x: f64, x_prev: f64, c: f64, last_h: f64) -> Option<f64> {
    if op.eval(x, c) || last_h <= 0.0 {
        return None;
    }
    let rate = (x - x_prev) / last_h;
    let gap = c - x;
    let approaching = match op {
        CmpOp::Lt | CmpOp::Le => gap < 0.0 && rate < 0.0,
        CmpOp::Gt | CmpOp::Ge => gap > 0.0 && rate > 0.0,
        CmpOp::Eq | CmpOp::Ne => false,
    };
    (approaching && rate.is_finite()).then(|| gap / rate)
}

fn summary_json(scenario: &Scenario, r: &RunReport, error: Option<&Error>) -> Json {
    let finite = |x: f64| if x.is_finite() { json!(x) } else { Json::Null };
    let mut s = json!({
        "scenario": r.scenario,
        "scenario_file": scenario.file.display().to_string(),
        "status": r.status.as_str(),
        "start_time_s": r.start_time,
        "stop_time_s": scenario.stop_time,
        "end_time_s": r.end_time,
        "sim_time_s": r.sim_time_s,
        "wall_time_s": r.wall_time_s,
        "loop_wall_time_s": r.loop_wall_time_s,
        "real_time_factor": finite(r.real_time_factor),
        "macro_steps": r.macro_steps,
        "min_step_s": r.min_step_s,
        "max_step_s": r.max_step_s,
        "fmu_step_time_s": r.fmu_step_time_s,
        "master_overhead_per_step_s": r.master_overhead_per_step_s,
        "coupling": scenario.coupling.as_str(),
        "step_policy": scenario.step.policy.as_str(),
        "step_size_s": scenario.step.size,
        "instances": scenario.fmus.iter().map(|f| f.name.clone()).collect::<Vec<_>>(),
        "csv": r.csv_path.display().to_string(),
        "rows": r.series.len(),
    });
    let obj = s.as_object_mut().expect("object literal");
    match &r.status {
        RunStatus::Stopped { time, condition } => {
            obj.insert(
                "stop".into(),
                json!({ "time_s": time, "condition": condition }),
            );
        }
        RunStatus::Terminated { instance, time } => {
            obj.insert(
                "terminated_by".into(),
                json!({ "instance": instance, "time_s": time }),
            );
        }
        _ => {}
    }
    if let Some(e) = error {
        obj.insert("status".into(), json!("error"));
        let mut eo = json!({ "message": e.to_string() });
        if let Error::Fmi(f) = e {
            let m = eo.as_object_mut().expect("object literal");
            m.insert("instance".into(), json!(f.instance));
            m.insert("function".into(), json!(f.function));
            m.insert("status".into(), json!(f.status.to_string()));
            m.insert("time".into(), f.time.map_or(Json::Null, |t| json!(t)));
            m.insert(
                "messages".into(),
                f.messages
                    .iter()
                    .map(|l| json!({ "status": l.status.to_string(), "category": l.category, "message": l.message }))
                    .collect(),
            );
        }
        obj.insert("error".into(), eo);
    }
    if !r.metrics.is_empty() {
        obj.insert("metrics".into(), Json::Object(r.metrics.clone()));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crossing_prediction() {
        // x falls from 1.0 to 0.9 over 0.1 s: rate -1, so x < 0.5 in 0.4 s.
        let tc = time_to_cross(CmpOp::Lt, 0.9, 1.0, 0.5, 0.1).unwrap();
        assert!((tc - 0.4).abs() < 1e-12);
        assert_eq!(
            time_to_cross(CmpOp::Lt, 0.9, 0.8, 0.5, 0.1),
            None,
            "moving away"
        );
        assert_eq!(
            time_to_cross(CmpOp::Lt, 0.4, 0.5, 0.5, 0.1),
            None,
            "already true"
        );
        let tc = time_to_cross(CmpOp::Ge, 2.0, 1.0, 4.0, 0.5).unwrap();
        assert!((tc - 1.0).abs() < 1e-12);
        assert_eq!(time_to_cross(CmpOp::Eq, 0.9, 1.0, 0.5, 0.1), None);
    }
}
