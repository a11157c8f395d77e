//! # build-fmu: the FMI 2.0 co-simulation export kit
//!
//! A model crate implements [`CoSimModel`] (its physics and a declarative
//! [`VarSpec`] table) and invokes [`export_fmu!`] once; its cdylib then exports
//! all 34 FMI 2.0 co-simulation functions with the behaviour of the
//! Reference-FMUs: a call-sequence state machine, NULL checks, GUID check,
//! `file:` resource URIs, a safe variadic logger, `catch_unwind` at every entry,
//! time checks in `fmi2DoStep`, `fmi2Reset`, and FMU state get/set/serialize.
//!
//! The packaging side (modelDescription.xml, zip) lives in `build-fmu-pack`, so
//! none of it ends up in the FMU binaries.
//!
//! Layers, from the C symbol down:
//! - [`export_fmu!`] (in `export.rs`): one-line `#[no_mangle]` delegations;
//! - [`abi`]: pointer checks, state masks, `catch_unwind`, status escalation;
//! - [`instance::Instance`]: safe Rust, the state machine and the value store;
//! - the model: [`CoSimModel`] hooks on plain [`Values`].

pub mod abi;
mod export;
pub mod guid;
pub mod harness;
pub mod instance;
pub mod model;
pub mod types;
pub mod units;
pub mod variables;

pub use instance::{Instance, LOG_CATEGORIES, check_model, model_guid};
pub use model::{
    CoSimModel, DefaultExperiment, FmuError, InstantiateContext, Log, LogLevel,
    MAX_SUBSTEPS_PER_STEP, ModelInfo, StepOk, Values,
};
pub use snapshot;
pub use variables::{
    Causality, Dependencies, EnumItem, EnumType, Initial, Start, Store, StoreSizes, VarSpec,
    VarType, Variability, check_table,
};
