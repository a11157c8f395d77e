//! A pure-Rust driver for a [`CoSimModel`] through the same [`Instance`] the C
//! ABI uses (same state machine, checks and value store), without dlopen. Model
//! crates use it in their tests; the FFI path is tested through the packaged
//! FMUs.
//!
//! ```
//! # use build_fmu::harness::Harness;
//! # #[derive(Clone, Default)] struct Zero;
//! # snapshot::impl_snapshot!(Zero {});
//! # impl build_fmu::CoSimModel for Zero {
//! #   const INFO: build_fmu::ModelInfo = build_fmu::ModelInfo { model_identifier: "Zero", model_name: "Zero",
//! #     description: "", version: "1", author: "", license: "",
//! #     default_experiment: build_fmu::DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1 },
//! #     variable_step: true };
//! #   const VARIABLES: &'static [build_fmu::VarSpec] = &[build_fmu::VarSpec::real("y", 0).output().no_feedthrough()];
//! #   fn instantiate(_: &build_fmu::InstantiateContext) -> Result<Self, String> { Ok(Zero) }
//! #   fn exit_initialization(&mut self, _: &mut build_fmu::Values, _: f64, _: &mut build_fmu::Log) -> Result<(), build_fmu::FmuError> { Ok(()) }
//! #   fn do_step(&mut self, v: &mut build_fmu::Values, t: f64, h: f64, _: &mut build_fmu::Log) -> Result<build_fmu::StepOk, build_fmu::FmuError> { v.real[0] = t + h; Ok(build_fmu::StepOk::Continue) }
//! # }
//! let mut h = Harness::<Zero>::new(None).unwrap();
//! h.init(0.0, None).unwrap();
//! h.step(0.5).unwrap();
//! assert_eq!(h.real("y"), 0.5);
//! ```

use crate::instance::Instance;
use crate::model::{CoSimModel, InstantiateContext};
use crate::types::*;
use crate::variables::{Store, VarSpec};
use std::path::PathBuf;

/// Drives one instance of `M` from Rust.
pub struct Harness<M: CoSimModel> {
    inst: Instance<M>,
}

fn lookup<M: CoSimModel>(name: &str, store: Store) -> Result<&'static VarSpec, String> {
    M::VARIABLES
        .iter()
        .find(|v| v.name == name && v.ty.store() == store)
        .ok_or_else(|| {
            format!(
                "{}: no {store:?} variable `{name}`",
                M::INFO.model_identifier
            )
        })
}

impl<M: CoSimModel> Harness<M> {
    /// Instantiate with an optional resources folder.
    pub fn new(resources: Option<PathBuf>) -> Result<Self, String> {
        let ctx = InstantiateContext {
            instance_name: "harness".into(),
            resources,
        };
        let inst =
            Instance::<M>::new(ctx, None, std::ptr::null_mut(), true, None).map_err(|e| e.0)?;
        Ok(Harness { inst })
    }

    fn check(&mut self, what: &str, status: Fmi2Status) -> Result<Fmi2Status, String> {
        if status == FMI2_OK {
            return Ok(status);
        }
        if status >= FMI2_ERROR {
            self.inst.set_state(if status == FMI2_FATAL {
                crate::instance::FsmState::Fatal
            } else {
                crate::instance::FsmState::Error
            });
        }
        Err(format!(
            "{what} returned status {status}: {}",
            self.inst.collected.join(" | ")
        ))
    }

    /// Set a Real parameter or input by name.
    pub fn set_real(&mut self, name: &str, v: f64) -> Result<(), String> {
        let s = lookup::<M>(name, Store::Real)?;
        let st = self.inst.set_real(&[s.vr], &[v]);
        self.check("set_real", st).map(|_| ())
    }
    /// Set several Real variables by name in one `fmi2SetReal` call (all or none).
    pub fn set_reals(&mut self, names: &[&str], vals: &[f64]) -> Result<(), String> {
        let vrs = names
            .iter()
            .map(|n| lookup::<M>(n, Store::Real).map(|s| s.vr))
            .collect::<Result<Vec<_>, _>>()?;
        let st = self.inst.set_real(&vrs, vals);
        self.check("set_reals", st).map(|_| ())
    }
    /// Set an Integer or Enumeration variable by name.
    pub fn set_int(&mut self, name: &str, v: i32) -> Result<(), String> {
        let s = lookup::<M>(name, Store::Integer)?;
        let st = self.inst.set_integer(&[s.vr], &[v]);
        self.check("set_int", st).map(|_| ())
    }
    /// Set a Boolean variable by name.
    pub fn set_bool(&mut self, name: &str, v: bool) -> Result<(), String> {
        let s = lookup::<M>(name, Store::Boolean)?;
        let st = self.inst.set_boolean(&[s.vr], &[i32::from(v)]);
        self.check("set_bool", st).map(|_| ())
    }
    /// Set a String variable by name.
    pub fn set_string(&mut self, name: &str, v: &str) -> Result<(), String> {
        let s = lookup::<M>(name, Store::String)?;
        let st = self.inst.set_string(&[s.vr], &[v.to_owned()]);
        self.check("set_string", st).map(|_| ())
    }

    /// Setup experiment, enter and exit initialization.
    pub fn init(&mut self, start: f64, stop: Option<f64>) -> Result<(), String> {
        let st = self.inst.setup_experiment(start, stop);
        self.check("setup_experiment", st)?;
        let st = self.inst.enter_initialization();
        self.check("enter_initialization", st)?;
        let st = self.inst.exit_initialization();
        self.check("exit_initialization", st).map(|_| ())
    }

    /// Enter initialization mode only (to set inputs that need it), then call
    /// [`Harness::exit_init`].
    pub fn enter_init(&mut self, start: f64, stop: Option<f64>) -> Result<(), String> {
        let st = self.inst.setup_experiment(start, stop);
        self.check("setup_experiment", st)?;
        let st = self.inst.enter_initialization();
        self.check("enter_initialization", st).map(|_| ())
    }

    /// Exit initialization mode.
    pub fn exit_init(&mut self) -> Result<(), String> {
        let st = self.inst.exit_initialization();
        self.check("exit_initialization", st).map(|_| ())
    }

    /// One communication step of `h` from the current time. `Ok(true)` when the
    /// model reports its end condition (FMI: Discard with terminated).
    pub fn step(&mut self, h: f64) -> Result<bool, String> {
        let t = self.inst.time();
        let st = self.inst.do_step(t, h);
        if st == FMI2_DISCARD && self.inst.boolean_status(FMI2_TERMINATED) == Ok(true) {
            return Ok(true);
        }
        self.check("do_step", st).map(|_| false)
    }

    /// Reset to the just-instantiated state.
    pub fn reset(&mut self) {
        self.inst.reset();
    }

    /// Current time, s.
    pub fn time(&self) -> f64 {
        self.inst.time()
    }

    /// Read a Real variable by name (panics on an unknown name: a test error).
    pub fn real(&mut self, name: &str) -> f64 {
        let s = lookup::<M>(name, Store::Real).unwrap_or_else(|e| panic!("{e}"));
        let mut out = [0.0];
        self.inst.get_real(&[s.vr], &mut out);
        out[0]
    }
    /// Read an Integer or Enumeration variable by name.
    pub fn int(&mut self, name: &str) -> i32 {
        let s = lookup::<M>(name, Store::Integer).unwrap_or_else(|e| panic!("{e}"));
        let mut out = [0];
        self.inst.get_integer(&[s.vr], &mut out);
        out[0]
    }
    /// Read a Boolean variable by name.
    pub fn boolean(&mut self, name: &str) -> bool {
        let s = lookup::<M>(name, Store::Boolean).unwrap_or_else(|e| panic!("{e}"));
        let mut out = [0];
        self.inst.get_boolean(&[s.vr], &mut out);
        out[0] != 0
    }

    /// The model (to inspect internal state in tests).
    pub fn model(&self) -> &M {
        self.inst.model()
    }

    /// Messages the instance logged so far.
    pub fn messages(&self) -> &[String] {
        &self.inst.collected
    }
}
