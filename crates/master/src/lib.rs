#![doc = include_str!("../README.md")]
// The FFI to FMU binaries needs `unsafe`; it is confined to `fmu.rs`, and every other module
// carries `#![forbid(unsafe_code)]`.
#![allow(unsafe_code)]

pub mod error;
pub mod expr;
pub mod fmu;
pub mod model_description;
pub mod scenario;

pub use error::{Error, FmiError, Location};
pub use expr::{CmpOp, Condition, Term, VarRef};
pub use fmu::{
    FMI2_CS_SYMBOLS, Fmu, FmuState, Instance, InstanceOptions, LogMessage, Status, StatusKind,
    Value,
};
pub use model_description::{
    Causality, Initial, ModelDescription, ScalarVariable, VarType, Variability,
};
pub use scenario::{Coupling, Scenario, StepPolicy};
