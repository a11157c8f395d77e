//! One FMU instance: the model, its values, the call-sequence state machine and
//! the logger. Everything here is safe Rust; the raw-pointer handling is in
//! [`crate::abi`].

use crate::model::{CoSimModel, FmuError, InstantiateContext, Log, LogLevel, StepOk, Values};
use crate::types::*;
use crate::variables::{Causality, Store, StoreSizes, VarSpec, check_table};
use snapshot::Snapshot;
use std::any::TypeId;
use std::ffi::{CString, c_void};

/// Call-sequence states of FMI 2.0 co-simulation (Reference-FMUs naming).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum FsmState {
    /// After `fmi2Instantiate` or `fmi2Reset`.
    Instantiated = 1,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode = 2,
    /// Ready for `fmi2DoStep`.
    StepComplete = 4,
    /// The last step returned `fmi2Discard`.
    StepFailed = 8,
    /// After `fmi2Terminate`.
    Terminated = 16,
    /// After a call returned `fmi2Error`: only get, reset and free are allowed.
    Error = 32,
    /// After `fmi2Fatal` (or a caught panic): only free is allowed.
    Fatal = 64,
}

impl FsmState {
    fn from_u8(v: u8) -> Option<Self> {
        Some(match v {
            1 => Self::Instantiated,
            2 => Self::InitializationMode,
            4 => Self::StepComplete,
            8 => Self::StepFailed,
            16 => Self::Terminated,
            32 => Self::Error,
            _ => return None,
        })
    }
}

/// Allowed-state masks, one per group of functions.
pub mod mask {
    use super::FsmState as S;
    /// A set of states.
    pub type Mask = u8;
    const fn m(s: S) -> Mask {
        s as Mask
    }
    /// Any live state (not Fatal).
    pub const ANY: Mask = m(S::Instantiated)
        | m(S::InitializationMode)
        | m(S::StepComplete)
        | m(S::StepFailed)
        | m(S::Terminated)
        | m(S::Error);
    /// `fmi2SetupExperiment`, `fmi2EnterInitializationMode`.
    pub const INSTANTIATED: Mask = m(S::Instantiated);
    /// `fmi2ExitInitializationMode`.
    pub const INIT: Mask = m(S::InitializationMode);
    /// `fmi2DoStep`.
    pub const STEP: Mask = m(S::StepComplete);
    /// `fmi2Get*`.
    pub const GET: Mask = m(S::InitializationMode)
        | m(S::StepComplete)
        | m(S::StepFailed)
        | m(S::Terminated)
        | m(S::Error);
    /// `fmi2Set*`.
    pub const SET: Mask = m(S::Instantiated) | m(S::InitializationMode) | m(S::StepComplete);
    /// `fmi2Terminate`.
    pub const TERMINATE: Mask = m(S::StepComplete) | m(S::StepFailed);
    /// `fmi2Get*Status`.
    pub const STATUS: Mask = m(S::StepComplete) | m(S::StepFailed) | m(S::Terminated) | m(S::Error);
    /// `fmi2GetFMUstate` and friends.
    pub const FMU_STATE: Mask = m(S::Instantiated)
        | m(S::InitializationMode)
        | m(S::StepComplete)
        | m(S::StepFailed)
        | m(S::Terminated)
        | m(S::Error);
}

/// Log category names declared in every model description, in bit order.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    ("logEvents", "Mode changes and other model events"),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    ("logStatusDiscard", "Calls that return fmi2Discard"),
    ("logStatusError", "Calls that return fmi2Error"),
    ("logStatusFatal", "Calls that return fmi2Fatal"),
    ("logAll", "Everything"),
];
const CAT_EVENTS: u32 = 1;
const CAT_WARNING: u32 = 2;
const CAT_ALL: u32 = (1 << LOG_CATEGORIES.len()) - 1;

/// Longest message passed to the logger (bytes); a longer one (e.g. one that quotes a
/// 10 MB String parameter) is cut in the middle by [`shorten`].
const MAX_MESSAGE: usize = 4096;

/// `msg` cut to about [`MAX_MESSAGE`] bytes: its start and end, and how much was left out.
fn shorten(msg: &str) -> String {
    let keep = MAX_MESSAGE / 2;
    let mut head = keep;
    while !msg.is_char_boundary(head) {
        head -= 1;
    }
    let mut tail = msg.len() - keep;
    while !msg.is_char_boundary(tail) {
        tail += 1;
    }
    format!(
        "{} … ({} bytes left out) … {}",
        &msg[..head],
        tail - head,
        &msg[tail..]
    )
}

/// First field of every instance and saved state, to recognise our own pointers.
pub(crate) const INSTANCE_MAGIC: u64 = 0x4246_4d55_494e_5354; // "BFMUINST"
pub(crate) const STATE_MAGIC: u64 = 0x4246_4d55_5354_4154; // "BFMUSTAT"
const SERIAL_MAGIC: &[u8; 8] = b"BFMUSER1";

/// A saved FMU state (`fmi2FMUstate` points to one of these).
#[repr(C)]
pub struct SavedState<M: 'static> {
    pub(crate) magic: u64,
    /// The model type, after the magic: a state of another FMU built with this kit has the
    /// same magic and this same layout prefix, but another kind (see [`Instance::kind`]).
    pub(crate) kind: TypeId,
    model: M,
    values: Values,
    core: Core,
}

/// The part of an instance that a saved state restores besides the model.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Core {
    state: FsmState,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    terminated: bool,
    dirty: bool,
}

/// An FMU instance.
#[repr(C)]
pub struct Instance<M: CoSimModel> {
    pub(crate) magic: u64,
    /// `TypeId` of the model, the second field: every FMU built with this kit starts its
    /// instances with the same magic, so the magic alone would take an instance of another
    /// of our FMUs loaded in the same process (a mixed-up pointer in the importer) for one of
    /// this FMU's. Both fields are read through the common `repr(C)` prefix only.
    pub(crate) kind: TypeId,
    name: CString,
    logger: Fmi2CallbackLogger,
    env: Fmi2ComponentEnvironment,
    logging_on: bool,
    categories: u32,
    core: Core,
    model: M,
    pristine: M,
    values: Values,
    start_values: Values,
    /// The values at the start of the current `fmi2DoStep`, put back when the step fails, so
    /// that the master reads the outputs of the last successful time (the time
    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)` reports), not those of a diverged step.
    before_step: Values,
    /// Table row of each value reference, per store.
    rows: [Vec<u16>; 4],
    /// What `fmi2SetReal` may accept for each Real value reference, read from the table
    /// once so that the per-step check is one compact pass.
    real_rules: Vec<RealRule>,
    strings_out: Vec<CString>,
    guid: String,
    inject_panic: Option<String>,
    log: Log,
    /// Messages collected when there is no C logger (the Rust test harness).
    pub(crate) collected: Vec<String>,
}

/// What went wrong in [`Instance::new`].
#[derive(Debug)]
pub struct InstantiateError(pub String);

/// The GUID of a model (hash of its table).
pub fn model_guid<M: CoSimModel>() -> String {
    crate::guid::guid(&M::INFO, M::VARIABLES, M::ENUMERATIONS)
}

/// Table checks for a model: the table rules plus enumeration references.
pub fn check_model<M: CoSimModel>() -> Result<StoreSizes, crate::variables::TableError> {
    let sizes = check_table(M::VARIABLES)?;
    crate::variables::check_enums(M::VARIABLES, M::ENUMERATIONS)?;
    Ok(sizes)
}

/// Settability and range of one Real variable (see [`Instance::set_real`]).
#[derive(Debug, Clone, Copy)]
struct RealRule {
    /// Settable before `fmi2ExitInitializationMode`.
    before: bool,
    /// Settable after it.
    after: bool,
    /// Lower limit (−∞ if none).
    lo: f64,
    /// Upper limit (+∞ if none).
    hi: f64,
}

fn store_index(s: Store) -> usize {
    match s {
        Store::Real => 0,
        Store::Integer => 1,
        Store::Boolean => 2,
        Store::String => 3,
    }
}

impl<M: CoSimModel> Instance<M> {
    /// Create an instance after the ABI has checked the GUID and parsed the resource URI.
    pub fn new(
        ctx: InstantiateContext,
        logger: Fmi2CallbackLogger,
        env: Fmi2ComponentEnvironment,
        logging_on: bool,
        inject_panic: Option<String>,
    ) -> Result<Self, InstantiateError> {
        let sizes = check_model::<M>()
            .map_err(|e| InstantiateError(format!("invalid variable table: {e}")))?;
        let mut rows: [Vec<u16>; 4] = [
            vec![0; sizes.real],
            vec![0; sizes.integer],
            vec![0; sizes.boolean],
            vec![0; sizes.string],
        ];
        for (i, v) in M::VARIABLES.iter().enumerate() {
            rows[store_index(v.ty.store())][v.vr as usize] = i as u16;
        }
        let real_rules = rows[store_index(Store::Real)]
            .iter()
            .map(|&row| {
                let s = &M::VARIABLES[row as usize];
                RealRule {
                    before: s.set_allowed(false),
                    after: s.set_allowed(true),
                    lo: s.min.unwrap_or(f64::NEG_INFINITY),
                    hi: s.max.unwrap_or(f64::INFINITY),
                }
            })
            .collect();
        let model = M::instantiate(&ctx).map_err(InstantiateError)?;
        let values = Values::from_table(M::VARIABLES, sizes);
        let name = CString::new(ctx.instance_name.replace('\0', " ")).unwrap_or_default();
        Ok(Instance {
            magic: INSTANCE_MAGIC,
            kind: TypeId::of::<M>(),
            name,
            logger,
            env,
            logging_on,
            categories: if logging_on { CAT_ALL } else { 0 },
            core: Core {
                state: FsmState::Instantiated,
                time: 0.0,
                start_time: 0.0,
                stop_time: None,
                terminated: false,
                dirty: true,
            },
            pristine: model.clone(),
            model,
            start_values: values.clone(),
            before_step: values.clone(),
            values,
            rows,
            real_rules,
            strings_out: Vec::new(),
            guid: model_guid::<M>(),
            inject_panic,
            log: Log::default(),
            collected: Vec::new(),
        })
    }

    /// Current call-sequence state.
    pub fn state(&self) -> FsmState {
        self.core.state
    }
    /// Current simulation time, s.
    pub fn time(&self) -> f64 {
        self.core.time
    }
    /// The model (for tests and benchmarks).
    pub fn model(&self) -> &M {
        &self.model
    }
    /// The values (for tests and benchmarks).
    pub fn values(&self) -> &Values {
        &self.values
    }

    pub(crate) fn set_state(&mut self, s: FsmState) {
        self.core.state = s;
    }

    /// Panic if the test hook asks for a panic in this function.
    pub(crate) fn maybe_inject_panic(&self, function: &str) {
        if let Some(f) = &self.inject_panic
            && f == function
        {
            panic!("injected test panic in {function} (BUILD_FMU_INJECT_PANIC)");
        }
    }

    /// Send a message to the importer's logger. Errors and fatal errors are always
    /// sent; other messages only when logging is on for their category.
    pub fn log(&mut self, status: Fmi2Status, category: &str, msg: &str) {
        let always = status >= FMI2_DISCARD;
        let cat_bit = match category {
            "logEvents" => CAT_EVENTS,
            "logStatusWarning" => CAT_WARNING,
            _ => 0,
        };
        let enabled = self.logging_on && self.categories & cat_bit != 0;
        if !(always || enabled) {
            return;
        }
        let shortened;
        let msg = if msg.len() > MAX_MESSAGE {
            shortened = shorten(msg);
            shortened.as_str()
        } else {
            msg
        };
        if self.logger.is_none() {
            self.collected.push(format!("[{category}] {msg}"));
            return;
        }
        call_logger(self.logger, self.env, &self.name, status, category, msg);
    }

    fn flush_log(&mut self) {
        if self.log.pending.is_empty() {
            return;
        }
        let pending = std::mem::take(&mut self.log.pending);
        for (level, msg) in &pending {
            match level {
                LogLevel::Event => self.log(FMI2_OK, "logEvents", msg),
                LogLevel::Warning => self.log(FMI2_WARNING, "logStatusWarning", msg),
            }
        }
        self.log.pending = pending;
        self.log.pending.clear();
    }

    /// Log an error and return `fmi2Error` (the state is escalated by the ABI).
    pub(crate) fn error(&mut self, function: &str, msg: &str) -> Fmi2Status {
        self.log(FMI2_ERROR, "logStatusError", &format!("{function}: {msg}"));
        FMI2_ERROR
    }

    /// `fmi2SetDebugLogging` with already-decoded category names.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Fmi2Status {
        let mut bits = 0;
        for c in categories {
            match LOG_CATEGORIES.iter().position(|(n, _)| n == c) {
                Some(i) if LOG_CATEGORIES[i].0 == "logAll" => bits |= CAT_ALL,
                Some(i) => bits |= 1 << i,
                None => {
                    return self.error(
                        "fmi2SetDebugLogging",
                        &format!("unknown log category `{c}`"),
                    );
                }
            }
        }
        self.logging_on = on;
        if categories.is_empty() {
            bits = CAT_ALL;
        }
        if on {
            self.categories |= bits;
        } else {
            self.categories &= !bits;
        }
        FMI2_OK
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, start: f64, stop: Option<f64>) -> Fmi2Status {
        if !start.is_finite() {
            return self.error(
                "fmi2SetupExperiment",
                &format!("start time {start} is not finite"),
            );
        }
        if let Some(s) = stop
            && (s.is_nan() || s < start)
        {
            return self.error(
                "fmi2SetupExperiment",
                &format!("stop time {s} is before start time {start}"),
            );
        }
        self.core.start_time = start;
        self.core.time = start;
        self.core.stop_time = stop;
        FMI2_OK
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization(&mut self) -> Fmi2Status {
        let r = self
            .model
            .enter_initialization(&mut self.values, &mut self.log);
        self.flush_log();
        match r {
            Ok(()) => {
                self.core.state = FsmState::InitializationMode;
                self.core.dirty = true;
                FMI2_OK
            }
            Err(e) => self.fail("fmi2EnterInitializationMode", e),
        }
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization(&mut self) -> Fmi2Status {
        let r =
            self.model
                .exit_initialization(&mut self.values, self.core.start_time, &mut self.log);
        self.flush_log();
        match r {
            Ok(()) => {
                if let Some(msg) = self.non_finite_real() {
                    return self.error("fmi2ExitInitializationMode", &msg);
                }
                self.core.state = FsmState::StepComplete;
                self.core.dirty = true;
                FMI2_OK
            }
            Err(e) => self.fail("fmi2ExitInitializationMode", e),
        }
    }

    /// The first Real the model left non-finite (outputs, locals, calculated
    /// parameters), as an error text naming it: a NaN or infinity must never reach
    /// the importer as if it were a result. The check is a scan of the Real store.
    fn non_finite_real(&self) -> Option<String> {
        let i = self.values.real.iter().position(|x| !x.is_finite())?;
        let name = self.rows[store_index(Store::Real)]
            .get(i)
            .and_then(|&row| M::VARIABLES.get(row as usize))
            .map_or("?", |s| s.name);
        Some(format!(
            "the model computed a non-finite value {} for `{name}` (value reference {i}) at t = {} s; \
             check the parameters and inputs",
            self.values.real[i], self.core.time
        ))
    }

    fn fail(&mut self, function: &str, e: FmuError) -> Fmi2Status {
        match e {
            FmuError::Discard(m) => {
                self.log(
                    FMI2_DISCARD,
                    "logStatusDiscard",
                    &format!("{function}: {m}"),
                );
                FMI2_DISCARD
            }
            FmuError::Error(m) => self.error(function, &m),
            FmuError::Fatal(m) => {
                self.log(FMI2_FATAL, "logStatusFatal", &format!("{function}: {m}"));
                FMI2_FATAL
            }
        }
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Fmi2Status {
        self.core.state = FsmState::Terminated;
        FMI2_OK
    }

    /// `fmi2Reset`: back to the just-instantiated state with the start values.
    pub fn reset(&mut self) -> Fmi2Status {
        self.model.clone_from(&self.pristine);
        self.values.copy_from(&self.start_values);
        self.core = Core {
            state: FsmState::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            terminated: false,
            dirty: true,
        };
        FMI2_OK
    }

    fn refresh(&mut self) {
        if !self.core.dirty {
            return;
        }
        match self.core.state {
            FsmState::Instantiated => {}
            FsmState::InitializationMode => {
                self.initial_unknowns();
                self.core.dirty = false;
            }
            _ => {
                self.model.update_outputs(&mut self.values);
                self.core.dirty = false;
            }
        }
    }

    /// Initialization Mode: the initial unknowns (outputs, calculated parameters and
    /// locals) as `fmi2ExitInitializationMode` will compute them from the values set so
    /// far. FMI 2.0 lets an importer read them before leaving the mode (libcosim does,
    /// to iterate the initial values between FMUs). The model's initialisation runs on a
    /// copy, so the real one at `fmi2ExitInitializationMode` starts from the same
    /// model; when it cannot run yet (an input or parameter still missing), the values
    /// keep their start values and a warning says why.
    fn initial_unknowns(&mut self) {
        let mut model = self.model.clone();
        let mut values = self.values.clone();
        let mut log = Log::default();
        match model.exit_initialization(&mut values, self.core.start_time, &mut log) {
            Ok(()) => {
                for (store, rows) in self.rows.iter().enumerate() {
                    for (vr, &row) in rows.iter().enumerate() {
                        let c = M::VARIABLES[row as usize].causality;
                        if !matches!(
                            c,
                            Causality::Output | Causality::CalculatedParameter | Causality::Local
                        ) {
                            continue;
                        }
                        match store {
                            0 => self.values.real[vr] = values.real[vr],
                            1 => self.values.int[vr] = values.int[vr],
                            2 => self.values.boolean[vr] = values.boolean[vr],
                            _ => self.values.string[vr].clone_from(&values.string[vr]),
                        }
                    }
                }
            }
            Err(e) => self.log(
                FMI2_WARNING,
                "logStatusWarning",
                &format!(
                    "initial outputs not available in Initialization Mode yet (start values returned): {e}"
                ),
            ),
        }
    }

    fn check_vrs(&mut self, function: &str, store: Store, vrs: &[u32]) -> Result<(), Fmi2Status> {
        let n = self.rows[store_index(store)].len();
        for &vr in vrs {
            if vr as usize >= n {
                return Err(self.error(function, &format!("unknown value reference {vr}")));
            }
        }
        Ok(())
    }

    fn spec(&self, store: Store, vr: u32) -> &'static VarSpec {
        &M::VARIABLES[self.rows[store_index(store)][vr as usize] as usize]
    }

    fn check_settable(
        &mut self,
        function: &str,
        store: Store,
        vrs: &[u32],
    ) -> Result<(), Fmi2Status> {
        self.check_vrs(function, store, vrs)?;
        let initialized = self.core.state == FsmState::StepComplete;
        for &vr in vrs {
            if !self.spec(store, vr).set_allowed(initialized) {
                return Err(self.not_settable(function, store, vr, initialized));
            }
        }
        Ok(())
    }

    /// The refusal of a variable that cannot be set now.
    fn not_settable(
        &mut self,
        function: &str,
        store: Store,
        vr: u32,
        initialized: bool,
    ) -> Fmi2Status {
        let s = self.spec(store, vr);
        self.error(
            function,
            &format!(
                "variable `{}` (value reference {vr}, causality {}, variability {}) cannot be set {}",
                s.name,
                s.causality.as_str(),
                s.variability.as_str(),
                if initialized { "after initialization" } else { "before initialization" }
            ),
        )
    }

    /// `fmi2GetReal`.
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Fmi2Status {
        if let Err(s) = self.check_vrs("fmi2GetReal", Store::Real, vrs) {
            return s;
        }
        self.refresh();
        // Copy and, in the same pass, note the first non-finite value: a feed-through
        // output computed lazily from in-range inputs can still overflow.
        let mut bad = None;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let x = self.values.real[vr as usize];
            *o = x;
            if !x.is_finite() && bad.is_none() {
                bad = Some(vr);
            }
        }
        if let Some(vr) = bad {
            let name = self.spec(Store::Real, vr).name;
            let x = self.values.real[vr as usize];
            return self.error(
                "fmi2GetReal",
                &format!("`{name}` (value reference {vr}) is non-finite ({x}); check the parameters and inputs"),
            );
        }
        FMI2_OK
    }

    /// `fmi2SetReal`: all values are checked (settable, finite, within min/max)
    /// before any is stored. The decisions come from the per-reference rules built
    /// at instantiation (`real_rules`, from the variable table); the table itself is
    /// read only to word a refusal.
    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Fmi2Status {
        let initialized = self.core.state == FsmState::StepComplete;
        // Every reference known and settable now, then every value finite and in range.
        for &vr in vrs {
            match self.real_rules.get(vr as usize) {
                None => {
                    return self.error("fmi2SetReal", &format!("unknown value reference {vr}"));
                }
                Some(r) if !(if initialized { r.after } else { r.before }) => {
                    return self.not_settable("fmi2SetReal", Store::Real, vr, initialized);
                }
                Some(_) => {}
            }
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            let r = self.real_rules[vr as usize];
            let why = if !x.is_finite() {
                "is not finite"
            } else if x < r.lo || x > r.hi {
                "is outside [min, max]"
            } else {
                continue;
            };
            let s = self.spec(Store::Real, vr);
            return self.error(
                "fmi2SetReal",
                &format!(
                    "value {x} for `{}` {why} (min {:?}, max {:?}, unit {})",
                    s.name,
                    s.min,
                    s.max,
                    s.unit.unwrap_or("1")
                ),
            );
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            self.values.real[vr as usize] = x;
        }
        self.core.dirty = true;
        FMI2_OK
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Fmi2Status {
        if let Err(s) = self.check_vrs("fmi2GetInteger", Store::Integer, vrs) {
            return s;
        }
        self.refresh();
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.values.int[vr as usize];
        }
        FMI2_OK
    }

    /// `fmi2SetInteger` (Integer and Enumeration; range and enumeration items checked).
    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Fmi2Status {
        if let Err(s) = self.check_settable("fmi2SetInteger", Store::Integer, vrs) {
            return s;
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            let s = self.spec(Store::Integer, vr);
            let xf = f64::from(x);
            let mut ok = !(s.min.is_some_and(|lo| xf < lo) || s.max.is_some_and(|hi| xf > hi));
            let items = s.ty.enum_type(M::ENUMERATIONS);
            if let crate::variables::VarType::Enumeration(_) = s.ty {
                ok &= items.is_some_and(|e| e.has_value(x));
            }
            if !ok {
                // An enumeration's items are named in the message: a tool that shows the
                // variable as an Integer (ENUMERATIONS_AS_INTEGER) has no other list of them.
                let allowed = items
                    .map(|e| format!(" (allowed: {})", e.items_text()))
                    .unwrap_or_default();
                return self.error(
                    "fmi2SetInteger",
                    &format!("value {x} is not allowed for `{}`{allowed}", s.name),
                );
            }
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            self.values.int[vr as usize] = x;
        }
        self.core.dirty = true;
        FMI2_OK
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Fmi2Status {
        if let Err(s) = self.check_vrs("fmi2GetBoolean", Store::Boolean, vrs) {
            return s;
        }
        self.refresh();
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = i32::from(self.values.boolean[vr as usize]);
        }
        FMI2_OK
    }

    /// `fmi2SetBoolean` (any non-zero value is true).
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[i32]) -> Fmi2Status {
        if let Err(s) = self.check_settable("fmi2SetBoolean", Store::Boolean, vrs) {
            return s;
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            self.values.boolean[vr as usize] = x != 0;
        }
        self.core.dirty = true;
        FMI2_OK
    }

    /// `fmi2GetString`: the returned pointers stay valid until the next call on
    /// this instance.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [*const std::ffi::c_char]) -> Fmi2Status {
        if let Err(s) = self.check_vrs("fmi2GetString", Store::String, vrs) {
            return s;
        }
        self.refresh();
        self.strings_out.clear();
        for &vr in vrs {
            let s = &self.values.string[vr as usize];
            self.strings_out
                .push(CString::new(s.replace('\0', " ")).unwrap_or_default());
        }
        for (o, c) in out.iter_mut().zip(&self.strings_out) {
            *o = c.as_ptr();
        }
        FMI2_OK
    }

    /// `fmi2SetString` with already-decoded strings (copied).
    pub fn set_string(&mut self, vrs: &[u32], vals: &[String]) -> Fmi2Status {
        if let Err(s) = self.check_settable("fmi2SetString", Store::String, vrs) {
            return s;
        }
        for (&vr, x) in vrs.iter().zip(vals) {
            self.values.string[vr as usize].clone_from(x);
        }
        self.core.dirty = true;
        FMI2_OK
    }

    /// `fmi2DoStep`.
    pub fn do_step(&mut self, t: f64, h: f64) -> Fmi2Status {
        let time = self.core.time;
        let tol = 1e-8 * time.abs().max(1.0);
        if h.is_nan() || h <= 0.0 || !h.is_finite() {
            return self.error(
                "fmi2DoStep",
                &format!("communication step size must be > 0, got {h:e}"),
            );
        }
        if !t.is_finite() || (t - time).abs() > tol {
            return self.error(
                "fmi2DoStep",
                &format!("communication point {t:.17e} differs from the instance time {time:.17e}"),
            );
        }
        let max_h = self.model.max_step_size();
        if h > max_h {
            return self.error(
                "fmi2DoStep",
                &format!(
                    "communication step size {h:e} s is longer than this FMU takes in one call, \
                     {max_h:e} s ({} internal steps); split it into shorter steps",
                    crate::model::MAX_SUBSTEPS_PER_STEP
                ),
            );
        }
        if let Some(stop) = self.core.stop_time
            && t + h > stop + 1e-8 * stop.abs().max(1.0)
        {
            return self.error(
                "fmi2DoStep",
                &format!("step to {:.17e} goes past the stop time {stop:.17e}", t + h),
            );
        }
        self.refresh();
        self.before_step.copy_numbers_from(&self.values);
        let r = self.model.do_step(&mut self.values, t, h, &mut self.log);
        self.flush_log();
        if r.is_ok()
            && let Some(msg) = self.non_finite_real()
        {
            self.values.copy_numbers_from(&self.before_step);
            return self.error(
                "fmi2DoStep",
                &format!("{msg}; the outputs stay those of t = {time} s"),
            );
        }
        if r.is_err() {
            self.values.copy_numbers_from(&self.before_step);
        }
        match r {
            Ok(StepOk::Continue) => {
                self.core.time = t + h;
                self.core.dirty = false;
                FMI2_OK
            }
            Ok(StepOk::Terminate) => {
                self.core.time = t + h;
                self.core.dirty = false;
                self.core.terminated = true;
                self.core.state = FsmState::StepFailed;
                self.log(
                    FMI2_DISCARD,
                    "logStatusDiscard",
                    &format!(
                        "fmi2DoStep: the model reached its end condition at t = {} s",
                        t + h
                    ),
                );
                FMI2_DISCARD
            }
            Err(e) => {
                let s = self.fail("fmi2DoStep", e);
                if s == FMI2_DISCARD {
                    self.core.state = FsmState::StepFailed;
                }
                s
            }
        }
    }

    /// A status that this FMU never has: log why and return `fmi2Discard`.
    pub(crate) fn status_unavailable<T>(
        &mut self,
        function: &str,
        why: &str,
    ) -> Result<T, Fmi2Status> {
        self.log(
            FMI2_DISCARD,
            "logStatusDiscard",
            &format!("{function}: {why}"),
        );
        Err(FMI2_DISCARD)
    }

    /// `fmi2GetRealStatus`.
    pub fn real_status(&mut self, kind: Fmi2StatusKind) -> Result<f64, Fmi2Status> {
        if kind == FMI2_LAST_SUCCESSFUL_TIME {
            Ok(self.core.time)
        } else {
            self.log(
                FMI2_DISCARD,
                "logStatusDiscard",
                "fmi2GetRealStatus: only fmi2LastSuccessfulTime is available",
            );
            Err(FMI2_DISCARD)
        }
    }

    /// `fmi2GetBooleanStatus`.
    pub fn boolean_status(&mut self, kind: Fmi2StatusKind) -> Result<bool, Fmi2Status> {
        if kind == FMI2_TERMINATED {
            Ok(self.core.terminated)
        } else {
            self.log(
                FMI2_DISCARD,
                "logStatusDiscard",
                "fmi2GetBooleanStatus: only fmi2Terminated is available",
            );
            Err(FMI2_DISCARD)
        }
    }

    /// `fmi2GetFMUstate` into a new or reused saved state.
    pub fn save_state(&self, into: Option<&mut SavedState<M>>) -> Option<Box<SavedState<M>>> {
        match into {
            Some(s) => {
                s.model.clone_from(&self.model);
                s.values.copy_from(&self.values);
                s.core = self.core;
                None
            }
            None => Some(Box::new(SavedState {
                magic: STATE_MAGIC,
                kind: TypeId::of::<M>(),
                model: self.model.clone(),
                values: self.values.clone(),
                core: self.core,
            })),
        }
    }

    /// `fmi2SetFMUstate`.
    pub fn restore_state(&mut self, s: &SavedState<M>) {
        self.model.clone_from(&s.model);
        self.values.copy_from(&s.values);
        self.core = s.core;
    }

    /// Bytes of a serialized state.
    pub fn serialize_state(&self, s: &SavedState<M>) -> Vec<u8> {
        let mut out = Vec::with_capacity(256);
        out.extend_from_slice(SERIAL_MAGIC);
        self.guid.len().save(&mut out);
        out.extend_from_slice(self.guid.as_bytes());
        (s.core.state as u8).save(&mut out);
        s.core.time.save(&mut out);
        s.core.start_time.save(&mut out);
        s.core.stop_time.save(&mut out);
        s.core.terminated.save(&mut out);
        s.core.dirty.save(&mut out);
        s.values.save(&mut out);
        s.model.save(&mut out);
        out
    }

    /// Rebuild a saved state from bytes written by [`Instance::serialize_state`].
    pub fn deserialize_state(&self, bytes: &[u8]) -> Result<Box<SavedState<M>>, String> {
        let mut r = snapshot::Reader::new(bytes);
        let e = |e: snapshot::SnapshotError| e.to_string();
        if r.take(8).map_err(e)? != SERIAL_MAGIC {
            return Err("not a serialized FMU state of this kit".into());
        }
        let mut n = 0usize;
        n.load(&mut r).map_err(e)?;
        if r.take(n).map_err(e)? != self.guid.as_bytes() {
            return Err("the serialized state belongs to a different model (GUID differs)".into());
        }
        let mut st = 0u8;
        st.load(&mut r).map_err(e)?;
        let mut core = self.core;
        core.state = FsmState::from_u8(st).ok_or("invalid state tag")?;
        core.time.load(&mut r).map_err(e)?;
        core.start_time.load(&mut r).map_err(e)?;
        core.stop_time.load(&mut r).map_err(e)?;
        core.terminated.load(&mut r).map_err(e)?;
        core.dirty.load(&mut r).map_err(e)?;
        if !core.time.is_finite()
            || !core.start_time.is_finite()
            || core.stop_time.is_some_and(|s| !s.is_finite())
        {
            return Err("the serialized state's time, start or stop time is not finite".into());
        }
        let mut values = self.values.clone();
        values.load(&mut r).map_err(e)?;
        let mut model = self.model.clone();
        if matches!(
            core.state,
            FsmState::StepComplete | FsmState::StepFailed | FsmState::Terminated
        ) {
            model
                .prepare_restore(&values)
                .map_err(|m| format!("cannot rebuild the model for the saved state: {m}"))?;
        }
        model.load(&mut r).map_err(e)?;
        if r.remaining() != 0 {
            return Err(format!(
                "{} trailing bytes in the serialized state",
                r.remaining()
            ));
        }
        Ok(Box::new(SavedState {
            magic: STATE_MAGIC,
            kind: TypeId::of::<M>(),
            model,
            values,
            core,
        }))
    }
}

/// Call the variadic logger with a `"%s"` format, so the message is never
/// interpreted as a format string.
pub(crate) fn call_logger(
    logger: Fmi2CallbackLogger,
    env: Fmi2ComponentEnvironment,
    name: &CString,
    status: Fmi2Status,
    category: &str,
    msg: &str,
) {
    let Some(f) = logger else { return };
    let cat = CString::new(category).unwrap_or_default();
    let msg = CString::new(msg.replace('\0', " ")).unwrap_or_default();
    // SAFETY: the importer gave us this logger in fmi2Instantiate; every pointer
    // we pass is a valid NUL-terminated string that outlives the call, and the
    // format "%s" consumes exactly the one extra argument we pass.
    #[allow(unsafe_code)]
    unsafe {
        f(
            env,
            name.as_ptr(),
            status,
            cat.as_ptr(),
            c"%s".as_ptr(),
            msg.as_ptr(),
        );
    }
}

/// A null environment pointer (for logging before an instance exists).
pub(crate) fn null_env() -> *mut c_void {
    std::ptr::null_mut()
}

#[cfg(test)]
mod tests {
    #[test]
    fn long_messages_are_cut_in_the_middle() {
        let long = format!("start {} end", "é".repeat(10_000));
        let m = super::shorten(&long);
        assert!(m.len() < super::MAX_MESSAGE + 100, "{}", m.len());
        assert!(m.starts_with("start ") && m.ends_with(" end"));
        assert!(m.contains("bytes left out"));
    }
}
