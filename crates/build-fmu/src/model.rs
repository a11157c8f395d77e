//! The co-simulation model trait and the types its hooks see.

use crate::variables::{EnumType, Start, StoreSizes, VarSpec};
use snapshot::Snapshot;
use std::path::PathBuf;

/// Values of all variables, indexed by value reference within each type.
///
/// Models read their inputs and parameters here and write their outputs here;
/// the ABI layer copies between these vectors and the importer. The vectors are
/// sized once at instantiation and never reallocated.
#[derive(Debug, Clone, PartialEq)]
pub struct Values {
    /// Real variables by value reference.
    pub real: Vec<f64>,
    /// Integer and Enumeration variables by value reference.
    pub int: Vec<i32>,
    /// Boolean variables by value reference.
    pub boolean: Vec<bool>,
    /// String variables by value reference.
    pub string: Vec<String>,
}

impl Values {
    /// Start values from the table (zero/false/empty where there is none).
    pub fn from_table(table: &[VarSpec], sizes: StoreSizes) -> Self {
        let mut v = Values {
            real: vec![0.0; sizes.real],
            int: vec![0; sizes.integer],
            boolean: vec![false; sizes.boolean],
            string: vec![String::new(); sizes.string],
        };
        for s in table {
            let i = s.vr as usize;
            match s.start {
                Start::Real(x) => v.real[i] = x,
                Start::Integer(x) => v.int[i] = x,
                Start::Boolean(x) => v.boolean[i] = x,
                Start::String(x) => v.string[i] = x.to_owned(),
                Start::None => {}
            }
        }
        v
    }

    /// Copy the Real, Integer and Boolean values of `other` (of the same table) into
    /// `self`, leaving the strings: the stores a step writes, without touching a `String`.
    pub fn copy_numbers_from(&mut self, other: &Values) {
        self.real.copy_from_slice(&other.real);
        self.int.copy_from_slice(&other.int);
        self.boolean.copy_from_slice(&other.boolean);
    }

    /// Overwrite these values with `other` without reallocating (same sizes).
    pub fn copy_from(&mut self, other: &Values) {
        self.copy_numbers_from(other);
        for (a, b) in self.string.iter_mut().zip(&other.string) {
            a.clone_from(b);
        }
    }
}

impl Snapshot for Values {
    fn save(&self, out: &mut Vec<u8>) {
        self.real.save(out);
        self.int.save(out);
        self.boolean.save(out);
        self.string.len().save(out);
        for s in &self.string {
            s.len().save(out);
            out.extend_from_slice(s.as_bytes());
        }
    }
    fn load(&mut self, input: &mut snapshot::Reader<'_>) -> Result<(), snapshot::SnapshotError> {
        self.real.load(input)?;
        self.int.load(input)?;
        self.boolean.load(input)?;
        let mut n = 0usize;
        n.load(input)?;
        if n != self.string.len() {
            return Err(snapshot::SnapshotError::Invalid("string count differs"));
        }
        for s in &mut self.string {
            let mut len = 0usize;
            len.load(input)?;
            let bytes = input.take(len)?;
            *s = String::from_utf8(bytes.to_vec())
                .map_err(|_| snapshot::SnapshotError::Invalid("string is not UTF-8"))?;
        }
        Ok(())
    }
}

/// Internal steps one `fmi2DoStep` may take at most (see [`CoSimModel::max_step_size`]). A
/// million keeps one call to seconds (an airframe RK4 step takes about 10 µs) and allows
/// steps far longer than any co-simulation uses, while a step size of 1e300 would otherwise
/// never return.
pub const MAX_SUBSTEPS_PER_STEP: u32 = 1_000_000;

/// A failure of a model hook, mapped to an FMI status by the ABI layer.
#[derive(Debug, Clone, PartialEq)]
pub enum FmuError {
    /// `fmi2Discard`: the step could not be completed but the instance is intact
    /// (e.g. an input out of the model's range); the importer may retry or stop.
    Discard(String),
    /// `fmi2Error`: the instance cannot continue without a reset.
    Error(String),
    /// `fmi2Fatal`: the instance is corrupted.
    Fatal(String),
}

impl FmuError {
    /// The message.
    pub fn message(&self) -> &str {
        match self {
            FmuError::Discard(m) | FmuError::Error(m) | FmuError::Fatal(m) => m,
        }
    }
}

impl std::fmt::Display for FmuError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.message())
    }
}

/// Successful outcome of a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepOk {
    /// Continue normally.
    Continue,
    /// The model reached its end condition (e.g. the aircraft stopped): the ABI
    /// returns `fmi2Discard` with `fmi2Terminated = true` as FMI 2.0 intends.
    Terminate,
}

/// Where messages of a hook go. Collected messages are passed to the importer's
/// logger after the hook returns (no I/O inside the physics).
#[derive(Debug, Default)]
pub struct Log {
    pub(crate) pending: Vec<(LogLevel, String)>,
}

/// Level of a model message; mapped to the FMI log categories.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogLevel {
    /// `logEvents`: mode switches, trim results.
    Event,
    /// `logStatusWarning`.
    Warning,
}

impl Log {
    /// Record an event (flight-state change, trim result, ...).
    pub fn event(&mut self, msg: impl Into<String>) {
        self.pending.push((LogLevel::Event, msg.into()));
    }
    /// Record a warning.
    pub fn warning(&mut self, msg: impl Into<String>) {
        self.pending.push((LogLevel::Warning, msg.into()));
    }
    /// Number of messages recorded and not yet passed on.
    pub fn len(&self) -> usize {
        self.pending.len()
    }
    /// True if no message is waiting.
    pub fn is_empty(&self) -> bool {
        self.pending.is_empty()
    }
    /// The messages recorded and not yet passed on, oldest first.
    pub fn messages(&self) -> impl Iterator<Item = (LogLevel, &str)> {
        self.pending.iter().map(|(l, m)| (*l, m.as_str()))
    }
}

/// What a model knows at instantiation.
#[derive(Debug, Clone)]
pub struct InstantiateContext {
    /// The instance name given by the importer.
    pub instance_name: String,
    /// The FMU's `resources/` folder as a local path, if the importer gave one.
    pub resources: Option<PathBuf>,
}

/// `DefaultExperiment` of the model description.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DefaultExperiment {
    /// Start time, s.
    pub start_time: f64,
    /// Stop time, s.
    pub stop_time: f64,
    /// Communication step size the model is designed for, s.
    pub step_size: f64,
}

/// Static facts about a model: identity, documentation and capability flags.
#[derive(Debug, Clone, Copy)]
pub struct ModelInfo {
    /// `modelIdentifier`: the shared-library name, a C identifier.
    pub model_identifier: &'static str,
    /// `modelName`.
    pub model_name: &'static str,
    /// `description`.
    pub description: &'static str,
    /// `version` of the model.
    pub version: &'static str,
    /// `author`.
    pub author: &'static str,
    /// `license`.
    pub license: &'static str,
    /// Default experiment.
    pub default_experiment: DefaultExperiment,
    /// Whether `doStep` accepts any step size (sub-stepping internally).
    pub variable_step: bool,
}

/// A model exported as an FMI 2.0 co-simulation FMU.
///
/// The model owns its physics state; inputs, parameters and outputs live in
/// [`Values`]. All hooks run inside `catch_unwind` in the ABI layer. The model
/// must be [`Clone`] (for `fmi2GetFMUstate` and `fmi2Reset`) and [`Snapshot`]
/// (for `fmi2SerializeFMUstate`); share large read-only data through `Arc`.
pub trait CoSimModel: Clone + Send + Snapshot + 'static {
    /// Identity and capabilities.
    const INFO: ModelInfo;
    /// The variable table.
    const VARIABLES: &'static [VarSpec];
    /// Enumeration types used by the table.
    const ENUMERATIONS: &'static [EnumType] = &[];
    /// Declare the table's enumeration-typed variables in `modelDescription.xml` as FMI
    /// `Integer` (range from the items, the items listed in the description) rather than
    /// `Enumeration`. On by default: libcosim 0.0.6 (the Open Simulation Platform) drops
    /// Enumeration variables, so their parameters could not be set there. Either way the
    /// values are set with `fmi2SetInteger` and checked against the items, and the
    /// generated docs list the items.
    const ENUMERATIONS_AS_INTEGER: bool = true;
    /// Files and folders (relative to the workspace root) the packager copies into
    /// the FMU's `resources/`, keeping their relative paths below `data/`.
    const RESOURCES: &'static [&'static str] = &[];

    /// Create the model; load data files from `ctx.resources`. No parameter values
    /// are known yet.
    fn instantiate(ctx: &InstantiateContext) -> Result<Self, String>;

    /// `fmi2EnterInitializationMode`: parameters set so far are in `values`.
    fn enter_initialization(
        &mut self,
        _values: &mut Values,
        _log: &mut Log,
    ) -> Result<(), FmuError> {
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: all parameters and initial inputs are known;
    /// initialise the state (trim, settle) and compute the outputs at the start time.
    fn exit_initialization(
        &mut self,
        values: &mut Values,
        start_time: f64,
        log: &mut Log,
    ) -> Result<(), FmuError>;

    /// A serialized FMU state saved after initialization is being deserialized
    /// (`fmi2DeSerializeFMUstate`), possibly into an instance that was never
    /// initialized or was initialized with other parameters: rebuild what
    /// [`CoSimModel::exit_initialization`] derives from the parameters (data files,
    /// configuration), from the saved `values`, without computing an initial
    /// condition. [`Snapshot::load`] then reads the saved dynamic state into it. The
    /// default does nothing: right for models whose snapshot carries everything.
    fn prepare_restore(&mut self, values: &Values) -> Result<(), String> {
        let _ = values;
        Ok(())
    }

    /// The largest communication step (s) one `fmi2DoStep` may take, so that a step cannot
    /// run (nearly) forever: an FMU that sub-steps at `dt` returns
    /// `MAX_SUBSTEPS_PER_STEP as f64 * dt`. A longer step is refused with `fmi2Error`
    /// before the model runs, naming this bound. The default has none.
    fn max_step_size(&self) -> f64 {
        f64::INFINITY
    }

    /// Recompute outputs with direct feed-through after inputs changed. Called
    /// lazily before outputs are read. The default does nothing (no feed-through).
    fn update_outputs(&mut self, _values: &mut Values) {}

    /// Advance from `t` to `t + h` with the current inputs and write the outputs
    /// at `t + h`. Must not allocate or perform I/O.
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        log: &mut Log,
    ) -> Result<StepOk, FmuError>;
}
