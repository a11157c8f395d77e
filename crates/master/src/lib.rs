#![doc = include_str!("../README.md")]
// The FFI to FMU binaries needs `unsafe`; it is confined to `fmu.rs`, and every other module
// carries `#![forbid(unsafe_code)]`.
#![allow(unsafe_code)]
// Errors carry the names, locations and FMU log text that make them useful; they are built only
// on the cold path, so their size does not matter for the loop.
#![allow(clippy::result_large_err)]

pub mod error;
pub mod expr;
pub mod fmu;
pub mod model_description;
pub mod output;
pub mod scenario;
pub mod simulation;
pub mod ssp;

pub use error::{Error, FmiError, Location};
pub use expr::{CmpOp, Condition, Term, VarRef};
pub use fmu::{
    FMI2_CS_SYMBOLS, Fmu, FmuState, Instance, InstanceOptions, LogMessage, Status, StatusKind,
    Value,
};
pub use model_description::{
    Causality, Initial, ModelDescription, ScalarVariable, VarType, Variability,
};
pub use output::TimeSeries;
pub use scenario::{Coupling, Scenario, StepPolicy};
pub use simulation::{
    Branch, MetricsHook, Override, RunError, RunOptions, RunReport, RunStatus, Simulation,
};
pub use ssp::export_ssp;
