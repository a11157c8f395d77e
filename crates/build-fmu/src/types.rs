//! FMI 2.0 C types, written by hand from the official `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h` (FMI 2.0.4). A C test (`tests/c_header.rs`) compiles our
//! generated header against the official headers shipped with fmpy, so any
//! mismatch in a signature fails the build.

use std::ffi::{c_char, c_void};

/// `fmi2Component`: opaque pointer to an instance.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: opaque pointer owned by the importer.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: opaque pointer to a saved state.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference` (`unsigned int`).
pub type Fmi2ValueReference = u32;
/// `fmi2Real` (`double`).
pub type Fmi2Real = f64;
/// `fmi2Integer` (`int`).
pub type Fmi2Integer = i32;
/// `fmi2Boolean` (`int`; any non-zero value is true).
pub type Fmi2Boolean = i32;
/// `fmi2Char`.
pub type Fmi2Char = c_char;
/// `fmi2String` (`const char*`).
pub type Fmi2String = *const c_char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;

/// `fmi2Status` as its C `int` value.
pub type Fmi2Status = i32;
/// `fmi2OK`.
pub const FMI2_OK: Fmi2Status = 0;
/// `fmi2Warning`.
pub const FMI2_WARNING: Fmi2Status = 1;
/// `fmi2Discard`.
pub const FMI2_DISCARD: Fmi2Status = 2;
/// `fmi2Error`.
pub const FMI2_ERROR: Fmi2Status = 3;
/// `fmi2Fatal`.
pub const FMI2_FATAL: Fmi2Status = 4;
/// `fmi2Pending`.
pub const FMI2_PENDING: Fmi2Status = 5;

/// `fmi2Type`: `fmi2ModelExchange` = 0, `fmi2CoSimulation` = 1.
pub type Fmi2Type = i32;
/// `fmi2CoSimulation`.
pub const FMI2_COSIMULATION: Fmi2Type = 1;

/// `fmi2StatusKind`.
pub type Fmi2StatusKind = i32;
/// `fmi2DoStepStatus`.
pub const FMI2_DO_STEP_STATUS: Fmi2StatusKind = 0;
/// `fmi2PendingStatus`.
pub const FMI2_PENDING_STATUS: Fmi2StatusKind = 1;
/// `fmi2LastSuccessfulTime`.
pub const FMI2_LAST_SUCCESSFUL_TIME: Fmi2StatusKind = 2;
/// `fmi2Terminated`.
pub const FMI2_TERMINATED: Fmi2StatusKind = 3;

/// `fmi2CallbackLogger`: variadic, `printf`-style. We always call it with the
/// format `"%s"` and a preformatted message, so a `%` in a message is harmless.
pub type Fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        Fmi2ComponentEnvironment,
        Fmi2String,
        Fmi2Status,
        Fmi2String,
        Fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory`.
pub type Fmi2CallbackAllocateMemory = Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(*mut c_void)>;
/// `fmi2StepFinished`.
pub type Fmi2StepFinished = Option<unsafe extern "C" fn(Fmi2ComponentEnvironment, Fmi2Status)>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// Logger (required by the standard).
    pub logger: Fmi2CallbackLogger,
    /// Memory allocation (we do not use it; Rust allocates).
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    /// Memory release (unused).
    pub free_memory: Fmi2CallbackFreeMemory,
    /// Asynchronous step notification (unused: we never return `fmi2Pending`).
    pub step_finished: Fmi2StepFinished,
    /// Passed back as the first argument of every callback.
    pub component_environment: Fmi2ComponentEnvironment,
}
