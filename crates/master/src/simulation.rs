//! The co-simulation master: instantiation, initialization, the macro-step loop with
//! Gauss-Seidel or Jacobi coupling, recording, stop conditions and the run summary.
//!
//! Everything the loop needs is resolved in [`Simulation::new`]: per FMU and per type one
//! vector of value references to read after each step (connection sources, recorded and
//! condition variables, deduplicated) and one vector of connected inputs to write before each
//! step; connections become index triples copying between those buffers. The loop then makes
//! one batched `fmi2Get*`/`fmi2Set*` call per FMU and type and allocates nothing (String
//! connections are the exception: they are copied one by one through owned strings).
//!
//! Branch points: [`Simulation::run_until`] pauses the loop and saves a [`Branch`] (serialized
//! FMU states, the master's buffers and loop state, the rows so far);
//! [`Simulation::run_from`], [`Simulation::run_from_initialized`] and [`Simulation::resume`]
//! continue the same loop from it with [`Override`]s.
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
    /// Paused at a branch point by [`Simulation::run_until`]; the FMUs were not terminated.
    Paused {
        /// Time of the branch point, s.
        time: f64,
    },
    /// An error ended the run (see [`RunError`]).
    Error,
}

impl RunStatus {
    /// The summary spelling: `completed`, `stopped`, `terminated`, `paused` or `error`.
    pub fn as_str(&self) -> &'static str {
        match self {
            RunStatus::Completed => "completed",
            RunStatus::Stopped { .. } => "stopped",
            RunStatus::Terminated { .. } => "terminated",
            RunStatus::Paused { .. } => "paused",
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
    /// The branch point saved by [`Simulation::run_until`] (status [`RunStatus::Paused`]).
    pub branch: Option<Branch>,
    /// The branch time, for a run continued by [`Simulation::run_from`], s.
    pub branched_at: Option<f64>,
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

/// A value set on a run continued from a [`Branch`] ([`Simulation::run_from`]): an input that
/// no connection drives, or a tunable parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// Instance name.
    pub instance: String,
    /// Variable name.
    pub variable: String,
    /// The value (Integer values are accepted for Real variables).
    pub value: Value,
}

impl Override {
    /// `instance.variable = value`.
    pub fn new(
        instance: impl Into<String>,
        variable: impl Into<String>,
        value: impl Into<Value>,
    ) -> Override {
        Override {
            instance: instance.into(),
            variable: variable.into(),
            value: value.into(),
        }
    }
}

/// A branch point: a run paused by [`Simulation::run_until`], from which
/// [`Simulation::run_from`] continues any number of times, on any simulation built from the
/// same scenario.
///
/// It holds, per instance, the FMU state serialized by the FMU (`fmi2GetFMUstate`,
/// `fmi2SerializeFMUstate`) and the master's read and connected-input buffers; the loop state
/// (time, macro-step count of the fixed-step grid, smallest and largest step, next output
/// time, stop gate, crossing-prediction values, last step); the rows recorded so far; and the
/// structure of the scenario (instances, GUIDs, connections, coupling, step, conditions,
/// outputs) that a continuing simulation must share.
#[derive(Clone)]
pub struct Branch {
    scenario: String,
    structure: Vec<String>,
    time: f64,
    stop_time: f64,
    nodes: Vec<BranchNode>,
    steps: u64,
    h_min: f64,
    h_max: f64,
    cursor: Cursor,
    series: TimeSeries,
    wall_time_s: f64,
    id: u64,
}

#[derive(Clone, PartialEq)]
struct BranchNode {
    name: String,
    fmu_state: Vec<u8>,
    r_val: Vec<f64>,
    i_val: Vec<i32>,
    b_val: Vec<i32>,
    ri_val: Vec<f64>,
    ii_val: Vec<i32>,
    bi_val: Vec<i32>,
}

impl Branch {
    /// The scenario it was saved from.
    pub fn scenario(&self) -> &str {
        &self.scenario
    }

    /// Time of the branch point, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Macro steps taken up to the branch point.
    pub fn macro_steps(&self) -> u64 {
        self.steps
    }

    /// The rows recorded up to the branch point.
    pub fn series(&self) -> &TimeSeries {
        &self.series
    }

    /// The serialized FMU state of an instance.
    pub fn fmu_state(&self, instance: &str) -> Option<&[u8]> {
        self.nodes
            .iter()
            .find(|n| n.name == instance)
            .map(|n| n.fmu_state.as_slice())
    }

    /// Total size of the serialized FMU states, bytes.
    pub fn state_bytes(&self) -> usize {
        self.nodes.iter().map(|n| n.fmu_state.len()).sum()
    }

    /// Wall time of the run that saved it (initialization and the macro steps to the branch), s.
    pub fn wall_time_s(&self) -> f64 {
        self.wall_time_s
    }

    /// A 64-bit FNV-1a hash of the scenario structure it needs.
    pub fn fingerprint(&self) -> u64 {
        fingerprint(&self.structure)
    }
}

/// Equal saved states and loop states; the wall time and the identity used by
/// [`Simulation::resume`] are not compared.
impl PartialEq for Branch {
    fn eq(&self, o: &Branch) -> bool {
        self.scenario == o.scenario
            && self.structure == o.structure
            && self.time.to_bits() == o.time.to_bits()
            && self.stop_time.to_bits() == o.stop_time.to_bits()
            && self.nodes == o.nodes
            && self.steps == o.steps
            && self.h_min.to_bits() == o.h_min.to_bits()
            && self.h_max.to_bits() == o.h_max.to_bits()
            && self.cursor == o.cursor
            && self.series == o.series
    }
}

impl std::fmt::Debug for Branch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Branch")
            .field("scenario", &self.scenario)
            .field("time", &self.time)
            .field("macro_steps", &self.steps)
            .field(
                "state_bytes",
                &self
                    .nodes
                    .iter()
                    .map(|n| (n.name.as_str(), n.fmu_state.len()))
                    .collect::<Vec<_>>(),
            )
            .field("rows", &self.series.len())
            .field("fingerprint", &format_args!("{:016x}", self.fingerprint()))
            .finish()
    }
}

fn fingerprint(lines: &[String]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in lines
        .iter()
        .flat_map(|l| l.bytes().chain(std::iter::once(b'\n')))
    {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The loop state carried from one macro step to the next (besides time and step count).
#[derive(Debug, Clone, PartialEq)]
struct Cursor {
    /// Index of the next output time `start + k · interval`.
    next_out_k: u64,
    /// The stop condition's `after` gate has held.
    gate_open: bool,
    /// Values at the start of the previous step of the terms used for crossing prediction
    /// (gate terms, then stop terms).
    prev: Vec<f64>,
    /// The last macro step, s.
    last_h: f64,
}

/// Where a run starts.
#[derive(Clone, Copy)]
enum Start<'a> {
    /// Initialization at `start_time`; pause at the first macro-step end at `pause_at` or later.
    Fresh { pause_at: Option<f64> },
    /// A branch point, then the overrides.
    Branch {
        branch: &'a Branch,
        overrides: &'a [Override],
        restore: Restore,
    },
}

/// How the instances get the state of a branch point.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Restore {
    /// Reset if they ran, then `fmi2DeSerializeFMUstate` + `fmi2SetFMUstate` in the
    /// instantiated state.
    Instantiated,
    /// Initialised from the scenario as for a run, then the saved state set.
    Initialized,
    /// Still paused at this branch: nothing to restore.
    InPlace,
}

impl Restore {
    fn as_str(self) -> &'static str {
        match self {
            Restore::Instantiated => "instantiated",
            Restore::Initialized => "initialized",
            Restore::InPlace => "in place",
        }
    }
}

/// Identity of a saved branch, for [`Simulation::resume`].
static BRANCH_IDS: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);

fn at(mut e: FmiError, t: f64) -> Error {
    e.time = Some(t);
    Error::Fmi(e)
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
    /// The branch this simulation is paused at (set by `run_until`, cleared by every run).
    paused_at: Option<u64>,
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
    /// Unpacks every FMU of the scenario into `work_dir/<instance>/` (unless that directory
    /// already holds the same archive: [`Fmu::load_cached`]), instantiates it, and resolves and
    /// checks every name, type and unit.
    pub fn new(scenario: &Scenario, work_dir: impl AsRef<Path>) -> Result<Simulation, Error> {
        let work_dir = work_dir.as_ref();
        std::fs::create_dir_all(work_dir).map_err(io_err(work_dir))?;
        let mut nodes: Vec<Node> = Vec::new();
        for spec in &scenario.fmus {
            let path = spec.resolved_path()?;
            let fmu = Fmu::load_cached(&path, work_dir.join(&spec.name))?;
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
            paused_at: None,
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
        self.run_with(out_dir.as_ref(), options, Start::Fresh { pause_at: None })
    }

    /// Runs the scenario like [`Simulation::run`], but pauses at the end of the first macro step
    /// that reaches `pause_at` (`t >= pause_at`, within 1e-9 of a macro step) and saves a
    /// [`Branch`] there, in [`RunReport::branch`]; the status is [`RunStatus::Paused`] and
    /// `fmi2Terminate` is not called. [`Simulation::run_from`] continues from the branch, on this
    /// simulation or on another one built from the same scenario.
    ///
    /// If the run ends before `pause_at` (its stop condition, `stop_time`, an FMU terminating),
    /// it ends as [`Simulation::run`] does and `branch` is `None`. Every FMU must declare
    /// `canGetAndSetFMUstate` and `canSerializeFMUstate`.
    pub fn run_until(
        &mut self,
        out_dir: impl AsRef<Path>,
        options: &RunOptions,
        pause_at: f64,
    ) -> Result<RunReport, RunError> {
        self.run_with(
            out_dir.as_ref(),
            options,
            Start::Fresh {
                pause_at: Some(pause_at),
            },
        )
    }

    /// Continues a run from a [`Branch`] saved by [`Simulation::run_until`], on this simulation
    /// or on another one built from the same scenario (same instances, GUIDs, parameters,
    /// connections, coupling, step, conditions and outputs; only `stop_time` may differ).
    ///
    /// Each instance is reset if it ran before and gets the saved state in the instantiated
    /// state (`fmi2DeSerializeFMUstate`, `fmi2SetFMUstate`, `fmi2FreeFMUstate`), which FMI 2.0
    /// allows; this needs FMUs whose serialized state is complete. The master's read and input
    /// buffers, the macro-step count of the fixed-step grid, the output schedule, the stop gate
    /// and the crossing prediction are restored. Then `overrides` are set: only inputs that no
    /// connection drives and tunable parameters can be (others are refused with an error naming
    /// the variable, its causality and variability); the outputs of the instances overridden
    /// are read again and passed on, as an exchange at the branch time. The CSV starts with the
    /// branch's rows, and the macro steps go on to `stop_time` or the stop condition, followed
    /// by `fmi2Terminate`.
    ///
    /// With no overrides the result is bit-identical to the uninterrupted run. The FMUs keep the
    /// stop time of the run that saved the branch (`fmi2SetupExperiment` is not called again),
    /// so the scenario's `stop_time` must lie after the branch and not after that stop time.
    ///
    /// In the report, `macro_steps`, `min_step_s`, `max_step_s`, `sim_time_s` and the series
    /// cover the whole run from `start_time`, as for an uninterrupted run; the wall times,
    /// `fmu_step_time_s` and `real_time_factor` cover this continuation only.
    pub fn run_from(
        &mut self,
        branch: &Branch,
        out_dir: impl AsRef<Path>,
        options: &RunOptions,
        overrides: &[Override],
    ) -> Result<RunReport, RunError> {
        self.run_with(
            out_dir.as_ref(),
            options,
            Start::Branch {
                branch,
                overrides,
                restore: Restore::Instantiated,
            },
        )
    }

    /// [`Simulation::run_from`], but the instances are first initialised from the scenario
    /// exactly as for a run (setup, parameters, `fmi2ExitInitializationMode`, the initial
    /// exchange) and get the saved state afterwards (`fmi2SetFMUstate` is allowed after
    /// initialization too). For FMUs whose serialized state holds the dynamic state only and
    /// relies on the model built at initialization from the parameters (ours rebuild it when
    /// deserializing, other makers' may not); the branch's fingerprint covers the parameters,
    /// so the model built here is the one that saved the state. Costs one initialization per
    /// continuation.
    pub fn run_from_initialized(
        &mut self,
        branch: &Branch,
        out_dir: impl AsRef<Path>,
        options: &RunOptions,
        overrides: &[Override],
    ) -> Result<RunReport, RunError> {
        self.run_with(
            out_dir.as_ref(),
            options,
            Start::Branch {
                branch,
                overrides,
                restore: Restore::Initialized,
            },
        )
    }

    /// Continues the run this simulation paused at `branch` ([`Simulation::run_until`], with no
    /// run since) in place: no FMU state is restored, the overrides are set and the macro steps
    /// go on, as in [`Simulation::run_from`]. This is the uninterrupted run with values set at
    /// the branch time, for comparing with continuations from a shared branch.
    pub fn resume(
        &mut self,
        branch: &Branch,
        out_dir: impl AsRef<Path>,
        options: &RunOptions,
        overrides: &[Override],
    ) -> Result<RunReport, RunError> {
        self.run_with(
            out_dir.as_ref(),
            options,
            Start::Branch {
                branch,
                overrides,
                restore: Restore::InPlace,
            },
        )
    }

    fn run_with(
        &mut self,
        out_dir: &Path,
        options: &RunOptions,
        start: Start<'_>,
    ) -> Result<RunReport, RunError> {
        let wall_start = Instant::now();
        let paused_at = self.paused_at.take();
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
            resumed_t: sc.start_time,
            resumed_steps: 0,
            branch: None,
        };
        let result = std::fs::create_dir_all(out_dir)
            .map_err(io_err(out_dir))
            .and_then(|()| CsvWriter::create(&csv_path, &self.columns))
            .and_then(|w| {
                st.csv = Some(w);
                self.execute(&mut st, options, start, paused_at)
            });
        let flushed = st.csv.as_mut().map(|c| c.flush()).unwrap_or(Ok(()));
        let result = result.and_then(|status| flushed.map(|()| status));
        self.ran = true;

        let sim_time = st.t - self.scenario.start_time;
        let simulated_here = st.t - st.resumed_t;
        let steps_here = st.steps - st.resumed_steps;
        let wall = wall_start.elapsed().as_secs_f64();
        let loop_s = st.loop_time.as_secs_f64();
        let fmu_s = st.fmu_time.as_secs_f64();
        let mut branch = st.branch.take();
        if let Some(b) = &mut branch {
            b.wall_time_s = wall;
            self.paused_at = Some(b.id);
        }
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
                simulated_here / wall
            } else {
                f64::INFINITY
            },
            macro_steps: st.steps,
            min_step_s: if st.steps > 0 { st.h_min } else { 0.0 },
            max_step_s: st.h_max,
            fmu_step_time_s: fmu_s,
            master_overhead_per_step_s: if steps_here > 0 {
                (loop_s - fmu_s).max(0.0) / steps_here as f64
            } else {
                0.0
            },
            csv_path,
            summary_path: summary_path.clone(),
            series: st.series,
            metrics: Map::new(),
            branch,
            branched_at: match start {
                Start::Branch { branch, .. } => Some(branch.time),
                Start::Fresh { .. } => None,
            },
        };
        if let Some(hook) = &options.metrics {
            report.metrics = hook(&report);
        }
        let summary = summary_json(&self.scenario, &report, result.as_ref().err(), start);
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

    /// Initialization (or a branch restored), the macro steps, then `fmi2Terminate` (or a
    /// branch saved at the pause).
    fn execute(
        &mut self,
        st: &mut LoopState,
        options: &RunOptions,
        start: Start<'_>,
        paused_at: Option<u64>,
    ) -> Result<RunStatus, Error> {
        let (mut cursor, pause_at) = match start {
            Start::Fresh { pause_at } => {
                if let Some(tp) = pause_at {
                    if tp.is_nan() {
                        return Err(Error::Invalid {
                            message: "the pause time is NaN".into(),
                            location: None,
                        });
                    }
                    self.check_state_support()?;
                }
                self.init_instances()?;
                self.record(st, self.scenario.start_time)?;
                (self.fresh_cursor(), pause_at)
            }
            Start::Branch {
                branch,
                overrides,
                restore,
            } => {
                if restore == Restore::InPlace && paused_at != Some(branch.id) {
                    return Err(Error::Invalid {
                        message: format!(
                            "resume: this simulation is not paused at the branch at t = {} s (it was not saved here, or the simulation ran since); use run_from",
                            branch.time
                        ),
                        location: None,
                    });
                }
                (self.restore(st, branch, overrides, restore)?, None)
            }
        };
        let status = self.macro_steps(st, &mut cursor, options, pause_at)?;
        if let RunStatus::Paused { .. } = status {
            st.branch = Some(self.capture(st, cursor)?);
            return Ok(status);
        }
        let t = st.t;
        for node in &mut self.nodes {
            node.inst.terminate().map_err(|e| at(e, t))?;
        }
        Ok(status)
    }

    /// Instantiated (or reset) to initialised: setup, parameters, the initial exchange.
    fn init_instances(&mut self) -> Result<(), Error> {
        let start = self.scenario.start_time;
        let stop_time = self.scenario.stop_time;
        let tol = self.scenario.tolerance;

        // With `init_order`, each instance is initialised in turn and gets the outputs of the
        // instances initialised before it as inputs while in initialization mode.
        let init_seq: Vec<usize> = match &self.scenario.init_order {
            Some(o) => o.clone(),
            None => (0..self.nodes.len()).collect(),
        };
        let iterations = self.scenario.init_iterations;
        let sequential = self.scenario.init_order.is_some() && iterations == 0;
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
            if iterations > 0 {
                continue; // exits below, after the passes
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
        if iterations > 0 {
            // Passes in initialization mode, each a Jacobi exchange of the initial outputs.
            let n = self.nodes.len();
            for _ in 0..iterations {
                for i in 0..n {
                    self.set_inputs(i).map_err(|e| at(e, start))?;
                    self.get_outputs(i).map_err(|e| at(e, start))?;
                }
                for i in 0..n {
                    self.scatter(i).map_err(|e| at(e, start))?;
                }
            }
            for i in 0..n {
                self.set_inputs(i).map_err(|e| at(e, start))?;
                self.nodes[i]
                    .inst
                    .exit_initialization_mode()
                    .map_err(|e| at(e, start))?;
                self.get_outputs(i).map_err(|e| at(e, start))?;
            }
            for i in 0..n {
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
        Ok(())
    }

    /// The loop state right after initialization.
    fn fresh_cursor(&self) -> Cursor {
        Cursor {
            next_out_k: 1,
            gate_open: self.after.as_ref().is_none_or(|a| self.holds(a)),
            // Gate terms, then stop terms.
            prev: self
                .after
                .iter()
                .chain(self.stop.iter())
                .flat_map(|c| c.terms.iter())
                .map(|t| self.value(t.probe))
                .collect(),
            last_h: self.scenario.step.size,
        }
    }

    /// The macro-step loop, from `st.t` to `stop_time`, the stop condition, an FMU terminating
    /// or the pause time. Allocates nothing (String connections aside).
    fn macro_steps(
        &mut self,
        st: &mut LoopState,
        cur: &mut Cursor,
        options: &RunOptions,
        pause_at: Option<f64>,
    ) -> Result<RunStatus, Error> {
        let start = self.scenario.start_time;
        let stop_time = self.scenario.stop_time;
        let step = &self.scenario.step;
        let (size, min_size, variable) = (
            step.size,
            step.min_size,
            step.policy == StepPolicy::Variable,
        );
        let eps = size * 1e-9;
        let interval = self.scenario.output.interval;
        let n_gate = self.after.as_ref().map_or(0, |c| c.terms.len());
        let order = self.scenario.order.clone();
        let mut progress = Progress::new(options.progress, &self.scenario.name, st.t, stop_time);
        let coupling = self.scenario.coupling;
        let loop_start = Instant::now();
        let mut status = RunStatus::Completed;
        let mut t = st.t;
        let mut recorded_last = true;

        while t < stop_time - eps {
            // Step size.
            let mut h = size;
            if variable {
                if self.refine.iter().any(|c| self.holds(c)) {
                    h = min_size;
                }
                let (cond, offset) = if cur.gate_open {
                    (self.stop.as_ref(), n_gate)
                } else {
                    (self.after.as_ref(), 0)
                };
                if let Some(cond) = cond {
                    for (k, term) in cond.terms.iter().enumerate() {
                        let x = self.value(term.probe);
                        if let Some(tc) =
                            time_to_cross(term.op, x, cur.prev[offset + k], term.value, cur.last_h)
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
                        cur.prev[k] = self.value(term.probe);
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
            cur.last_h = h;

            // Conditions.
            if !cur.gate_open {
                cur.gate_open = self.after.as_ref().is_some_and(|a| self.holds(a));
            }
            if cur.gate_open {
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
                    let due = t >= start + cur.next_out_k as f64 * iv - eps;
                    while t >= start + cur.next_out_k as f64 * iv - eps {
                        cur.next_out_k += 1;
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
            // Pause (the branch point): not at the last step, which completes the run.
            if pause_at.is_some_and(|tp| t >= tp - eps) && t < stop_time - eps {
                status = RunStatus::Paused { time: t };
                break;
            }
            progress.update(t);
        }
        if !recorded_last && !matches!(status, RunStatus::Paused { .. }) {
            self.record(st, t)?;
        }
        st.loop_time = loop_start.elapsed();
        progress.finish(t);
        Ok(status)
    }

    /// Every FMU must be able to save and serialize its state for a branch point.
    fn check_state_support(&self) -> Result<(), Error> {
        for node in &self.nodes {
            let md = node.inst.model_description();
            let ok = md
                .co_simulation
                .as_ref()
                .is_some_and(|c| c.can_get_and_set_fmu_state && c.can_serialize_fmu_state);
            if !ok {
                return Err(Error::Invalid {
                    message: format!(
                        "instance \"{}\" ({}) does not declare canGetAndSetFMUstate and canSerializeFMUstate: no branch point can be saved",
                        node.name, md.model_name
                    ),
                    location: None,
                });
            }
        }
        Ok(())
    }

    /// Saves the branch point: every FMU's serialized state and the master's loop state.
    fn capture(&mut self, st: &LoopState, cur: Cursor) -> Result<Branch, Error> {
        let t = st.t;
        let structure = self.structure();
        let mut nodes = Vec::with_capacity(self.nodes.len());
        for node in &mut self.nodes {
            let state = node.inst.get_fmu_state().map_err(|e| at(e, t))?;
            let bytes = node.inst.serialize_fmu_state(&state);
            let freed = node.inst.free_fmu_state(state);
            let bytes = bytes.map_err(|e| at(e, t))?;
            freed.map_err(|e| at(e, t))?;
            nodes.push(BranchNode {
                name: node.name.clone(),
                fmu_state: bytes,
                r_val: node.r_val.clone(),
                i_val: node.i_val.clone(),
                b_val: node.b_val.clone(),
                ri_val: node.ri_val.clone(),
                ii_val: node.ii_val.clone(),
                bi_val: node.bi_val.clone(),
            });
        }
        Ok(Branch {
            scenario: self.scenario.name.clone(),
            structure,
            time: t,
            stop_time: self.scenario.stop_time,
            nodes,
            steps: st.steps,
            h_min: st.h_min,
            h_max: st.h_max,
            cursor: cur,
            series: st.series.clone(),
            wall_time_s: 0.0,
            id: BRANCH_IDS.fetch_add(1, std::sync::atomic::Ordering::Relaxed),
        })
    }

    /// What a branch must share with the simulation that continues it, one line per item:
    /// the scenario name, the instances, GUIDs and parameters, connections, order, coupling,
    /// step, start time, tolerance, conditions and recorded columns (not `stop_time`).
    fn structure(&self) -> Vec<String> {
        let sc = &self.scenario;
        let mut s = vec![format!("scenario {}", sc.name)];
        for n in &self.nodes {
            let md = n.inst.model_description();
            s.push(format!("instance {} {} {}", n.name, md.model_name, md.guid));
            for (name, value, _) in &n.params {
                s.push(format!("parameter {}.{name} = {value:?}", n.name));
            }
        }
        for c in &sc.connections {
            s.push(format!("connection {} -> {}", c.from, c.to));
        }
        s.push(format!("order {:?}", sc.order));
        s.push(format!("init_order {:?}", sc.init_order));
        s.push(format!("init_iterations {}", sc.init_iterations));
        s.push(format!("coupling {}", sc.coupling.as_str()));
        s.push(format!(
            "step {} {} {}",
            sc.step.policy.as_str(),
            sc.step.size,
            sc.step.min_size
        ));
        for r in &self.refine {
            s.push(format!("refine_when {}", r.text));
        }
        s.push(format!("start_time {}", sc.start_time));
        s.push(format!("tolerance {:?}", sc.tolerance));
        if let Some(c) = &self.stop {
            s.push(format!("stop {}", c.text));
        }
        if let Some(c) = &self.after {
            s.push(format!("after {}", c.text));
        }
        s.push(format!("output interval {:?}", sc.output.interval));
        s.push(format!("output {}", self.columns.join(",")));
        s
    }

    /// Restores a branch point and applies the overrides; the loop state to continue with.
    fn restore(
        &mut self,
        st: &mut LoopState,
        branch: &Branch,
        overrides: &[Override],
        restore: Restore,
    ) -> Result<Cursor, Error> {
        let t = branch.time;
        let mine = self.structure();
        if mine != branch.structure {
            let diff = mine
                .iter()
                .zip(&branch.structure)
                .find(|(a, b)| a != b)
                .map(|(a, b)| format!("here `{a}`, in the branch `{b}`"))
                .unwrap_or_else(|| {
                    format!(
                        "{} items here, {} in the branch",
                        mine.len(),
                        branch.structure.len()
                    )
                });
            return Err(Error::Invalid {
                message: format!(
                    "the branch (scenario \"{}\", t = {t} s, fingerprint {:016x}) was saved from a differently built scenario (fingerprint here {:016x}): {diff}",
                    branch.scenario,
                    branch.fingerprint(),
                    fingerprint(&mine)
                ),
                location: None,
            });
        }
        if self.scenario.stop_time <= t + self.scenario.step.size * 1e-9 {
            return Err(Error::Invalid {
                message: format!(
                    "the branch at t = {t} s is not before stop_time = {} s",
                    self.scenario.stop_time
                ),
                location: None,
            });
        }
        if self.scenario.stop_time > branch.stop_time {
            return Err(Error::Invalid {
                message: format!(
                    "stop_time = {} s is after the stop time {} s that the FMUs were set up with (fmi2SetupExperiment) in the run that saved the branch",
                    self.scenario.stop_time, branch.stop_time
                ),
                location: None,
            });
        }
        let overrides = self.resolve_overrides(overrides)?;

        // The rows recorded before the branch.
        st.series.time.extend_from_slice(&branch.series.time);
        st.series.data.extend_from_slice(&branch.series.data);
        if let Some(csv) = st.csv.as_mut() {
            for r in 0..branch.series.len() {
                csv.write_row(branch.series.time[r], branch.series.row(r))?;
            }
        }
        st.t = t;
        st.resumed_t = t;
        st.steps = branch.steps;
        st.resumed_steps = branch.steps;
        st.h_min = branch.h_min;
        st.h_max = branch.h_max;

        if restore == Restore::Initialized {
            self.init_instances()?;
        }
        if restore != Restore::InPlace {
            let reset = self.ran && restore == Restore::Instantiated;
            for (node, saved) in self.nodes.iter_mut().zip(&branch.nodes) {
                node.inst.set_error_time(Some(t));
                if reset {
                    node.inst.reset().map_err(|e| at(e, t))?;
                }
                let state = node
                    .inst
                    .deserialize_fmu_state(&saved.fmu_state)
                    .map_err(|e| at(e, t))?;
                let set = node.inst.set_fmu_state(&state);
                let freed = node.inst.free_fmu_state(state);
                set.map_err(|e| at(e, t))?;
                freed.map_err(|e| at(e, t))?;
                node.r_val.copy_from_slice(&saved.r_val);
                node.i_val.copy_from_slice(&saved.i_val);
                node.b_val.copy_from_slice(&saved.b_val);
                node.ri_val.copy_from_slice(&saved.ri_val);
                node.ii_val.copy_from_slice(&saved.ii_val);
                node.bi_val.copy_from_slice(&saved.bi_val);
            }
        }

        // Overrides, then an exchange at the branch time from the instances overridden.
        let mut touched: Vec<usize> = Vec::new();
        for (i, name, value) in overrides {
            self.nodes[i]
                .inst
                .set_value(&name, value)
                .map_err(|e| match e {
                    Error::Fmi(f) => at(f, t),
                    other => other,
                })?;
            if !touched.contains(&i) {
                touched.push(i);
            }
        }
        for i in touched {
            self.get_outputs(i).map_err(|e| at(e, t))?;
            self.scatter(i).map_err(|e| at(e, t))?;
        }
        Ok(branch.cursor.clone())
    }

    /// Checks overrides against the model descriptions: inputs no connection drives and tunable
    /// parameters, with a value of the variable's type.
    fn resolve_overrides(
        &self,
        overrides: &[Override],
    ) -> Result<Vec<(usize, String, Value)>, Error> {
        let mut out = Vec::with_capacity(overrides.len());
        for o in overrides {
            let i = self
                .nodes
                .iter()
                .position(|n| n.name == o.instance)
                .ok_or_else(|| Error::UnknownInstance {
                    name: o.instance.clone(),
                    known: self.nodes.iter().map(|n| n.name.clone()).collect(),
                    location: None,
                })?;
            let node = &self.nodes[i];
            let var = node.inst.variable(&o.variable)?;
            let what = format!("{}.{}", o.instance, o.variable);
            let settable = var.causality == Causality::Input
                || (var.causality == Causality::Parameter
                    && var.variability == Variability::Tunable);
            if !settable {
                return Err(Error::Invalid {
                    message: format!(
                        "override {what}: causality \"{}\", variability \"{}\" cannot be set after initialization; only inputs and tunable parameters can",
                        var.causality, var.variability
                    ),
                    location: None,
                });
            }
            let fits = matches!(
                (var.var_type.access_type(), &o.value),
                (VarType::Real, Value::Real(_) | Value::Integer(_))
                    | (VarType::Integer, Value::Integer(_))
                    | (VarType::Boolean, Value::Boolean(_))
                    | (VarType::String, Value::String(_))
            );
            if !fits {
                return Err(Error::TypeMismatch {
                    what: format!("override {what}"),
                    expected: var.var_type,
                    found: o.value.type_name().to_owned(),
                    location: None,
                });
            }
            let vr = var.value_reference;
            let connected = match kind_of(var.var_type) {
                Some(Kind::Real) => node.ri_vr.contains(&vr),
                Some(Kind::Int) => node.ii_vr.contains(&vr),
                Some(Kind::Bool) => node.bi_vr.contains(&vr),
                None => self
                    .links
                    .iter()
                    .any(|l| l.string.iter().any(|s| s.dst_node == i && s.dst_vr == vr)),
            };
            if connected {
                return Err(Error::Invalid {
                    message: format!(
                        "override {what}: a connected input, which the master writes from its connection before every step"
                    ),
                    location: None,
                });
            }
            out.push((i, o.variable.clone(), o.value.clone()));
        }
        Ok(out)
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
    /// Time and macro-step count this call started its loop from (the start, or a branch).
    resumed_t: f64,
    resumed_steps: u64,
    /// The branch point saved at a pause.
    branch: Option<Branch>,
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

fn summary_json(
    scenario: &Scenario,
    r: &RunReport,
    error: Option<&Error>,
    start: Start<'_>,
) -> Json {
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
    if let Some(b) = &r.branch {
        obj.insert(
            "branch".into(),
            json!({
                "time_s": b.time,
                "macro_steps": b.steps,
                "rows": b.series.len(),
                "fingerprint": format!("{:016x}", b.fingerprint()),
                "state_bytes": b.nodes.iter().map(|n| (n.name.clone(), json!(n.fmu_state.len()))).collect::<Map<String, Json>>(),
            }),
        );
    }
    if let Start::Branch {
        branch,
        overrides,
        restore,
    } = start
    {
        let value = |v: &Value| match v {
            Value::Real(x) => finite(*x),
            Value::Integer(i) => json!(i),
            Value::Boolean(b) => json!(b),
            Value::String(s) => json!(s),
        };
        obj.insert(
            "branched_from".into(),
            json!({
                "time_s": branch.time,
                "macro_steps": branch.steps,
                "rows": branch.series.len(),
                "fingerprint": format!("{:016x}", branch.fingerprint()),
                "restore": restore.as_str(),
                "overrides": overrides
                    .iter()
                    .map(|o| (format!("{}.{}", o.instance, o.variable), value(&o.value)))
                    .collect::<Map<String, Json>>(),
            }),
        );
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
