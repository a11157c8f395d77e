//! The generic FMI 2.0 co-simulation entry points. [`crate::export_fmu!`] emits
//! one `#[no_mangle] extern "C"` function per symbol that forwards here.
//!
//! Every function does the same four things in the same order:
//! 1. checks its pointer arguments (NULL, our magic number);
//! 2. checks the call-sequence state (Reference-FMUs masks, [`crate::instance::mask`]);
//! 3. runs the body inside `catch_unwind`: a panic is logged, the instance is
//!    marked unusable and `fmi2Fatal` is returned, so the host survives;
//! 4. escalates the state on `fmi2Error` / `fmi2Fatal`.
//!
//! # Safety
//! All functions are `unsafe`: the importer must pass pointers that are either
//! NULL or valid for the lengths it states, as FMI 2.0 requires. We check what
//! can be checked (NULL, our own magic numbers) and never trust lengths beyond
//! what the standard says.

#![allow(unsafe_code)]

use crate::instance::{
    FsmState, INSTANCE_MAGIC, Instance, STATE_MAGIC, SavedState, call_logger, mask, model_guid,
    null_env,
};
use crate::model::{CoSimModel, InstantiateContext};
use crate::types::*;
use std::any::TypeId;
use std::ffi::{CStr, CString, c_char};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// Version string returned by `fmi2GetVersion`.
pub static VERSION: &CStr = c"2.0";
/// Types platform returned by `fmi2GetTypesPlatform`.
pub static TYPES_PLATFORM: &CStr = c"default";

/// The environment variable of the panic test hook: set it to the name of an
/// FMI function (e.g. `fmi2DoStep`) before `fmi2Instantiate`, and that function
/// panics inside the FMU. Used only by the conformance tests.
pub const INJECT_PANIC_ENV: &str = "BUILD_FMU_INJECT_PANIC";

fn panic_text(p: &(dyn std::any::Any + Send)) -> String {
    if let Some(s) = p.downcast_ref::<&str>() {
        (*s).to_owned()
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.clone()
    } else {
        "unknown panic payload".to_owned()
    }
}

/// Resolve `c` to our instance, or `None` if it is NULL or not ours.
unsafe fn instance<'a, M: CoSimModel>(c: Fmi2Component) -> Option<&'a mut Instance<M>> {
    if c.is_null() {
        return None;
    }
    let inst = c as *mut Instance<M>;
    // SAFETY: the importer passes back the pointer fmi2Instantiate returned; the
    // magic number (first field, repr(C)) catches freed or foreign pointers.
    // The kind (second field, same prefix in every kit FMU) catches an instance of another
    // of our FMUs; it is read only after the magic matched.
    unsafe {
        if (*inst).magic != INSTANCE_MAGIC || (*inst).kind != TypeId::of::<M>() {
            return None;
        }
        Some(&mut *inst)
    }
}

/// The common frame of every instance function.
unsafe fn guarded<M: CoSimModel>(
    c: Fmi2Component,
    function: &'static str,
    allowed: mask::Mask,
    body: impl FnOnce(&mut Instance<M>) -> Fmi2Status,
) -> Fmi2Status {
    // SAFETY: see `instance`.
    let Some(inst) = (unsafe { instance::<M>(c) }) else {
        return FMI2_ERROR;
    };
    let state = inst.state();
    if state == FsmState::Fatal {
        inst.log(FMI2_ERROR, "logStatusError", &format!("{function}: the instance is unusable after a fatal error; only fmi2FreeInstance is allowed"));
        return FMI2_ERROR;
    }
    if (state as u8) & allowed == 0 {
        return inst.error(
            function,
            &format!("illegal call sequence: not allowed in state {state:?}"),
        );
    }
    let ptr: *mut Instance<M> = inst;
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: `ptr` is the live instance resolved above.
        let inst = unsafe { &mut *ptr };
        inst.maybe_inject_panic(function);
        body(inst)
    }));
    // SAFETY: the instance memory is still valid after a panic (we never free in a body).
    let inst = unsafe { &mut *ptr };
    match r {
        Ok(status) => {
            if status == FMI2_ERROR {
                inst.set_state(FsmState::Error);
            } else if status == FMI2_FATAL {
                inst.set_state(FsmState::Fatal);
            }
            status
        }
        Err(p) => {
            inst.set_state(FsmState::Fatal);
            inst.log(
                FMI2_FATAL,
                "logStatusFatal",
                &format!(
                    "{function}: internal error (panic: {}); the instance is unusable",
                    panic_text(&*p)
                ),
            );
            FMI2_FATAL
        }
    }
}

/// Build a slice from an importer's pointer and count (empty when `n == 0`).
unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        return Some(&[]);
    }
    if p.is_null() {
        return None;
    }
    // SAFETY: FMI 2.0 requires `p` to point to `n` elements.
    Some(unsafe { std::slice::from_raw_parts(p, n) })
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        return Some(&mut []);
    }
    if p.is_null() {
        return None;
    }
    // SAFETY: FMI 2.0 requires `p` to point to `n` writable elements.
    Some(unsafe { std::slice::from_raw_parts_mut(p, n) })
}

/// Decode a C string argument (None for NULL or invalid UTF-8).
unsafe fn c_str<'a>(p: Fmi2String) -> Option<&'a str> {
    if p.is_null() {
        return None;
    }
    // SAFETY: FMI strings are NUL-terminated.
    unsafe { CStr::from_ptr(p) }.to_str().ok()
}

/// Decode a percent-encoded `file:` URI into a local path. Accepts `file:///abs`,
/// `file:/abs` and `file://localhost/abs`; other schemes and hosts are refused.
pub fn resource_path(uri: &str) -> Result<std::path::PathBuf, String> {
    // The scheme is case-insensitive (RFC 3986 §3.1): `file:`, `FILE:`, `File:`.
    let rest = uri
        .get(..5)
        .filter(|scheme| scheme.eq_ignore_ascii_case("file:"))
        .map(|_| &uri[5..])
        .ok_or_else(|| format!("resource location `{uri}` is not a file: URI"))?;
    let path = if let Some(r) = rest.strip_prefix("//") {
        // authority part
        let (host, p) = match r.find('/') {
            Some(i) => (&r[..i], &r[i..]),
            None => (r, "/"),
        };
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(format!(
                "resource location `{uri}` names a remote host `{host}`"
            ));
        }
        p
    } else {
        rest
    };
    if !path.starts_with('/') {
        return Err(format!("resource location `{uri}` is not an absolute path"));
    }
    let bytes = path.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = bytes
                .get(i + 1..i + 3)
                .and_then(|h| std::str::from_utf8(h).ok())
                .and_then(|h| u8::from_str_radix(h, 16).ok())
                .ok_or_else(|| format!("resource location `{uri}` has a bad percent escape"))?;
            out.push(hex);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    let s =
        String::from_utf8(out).map_err(|_| format!("resource location `{uri}` is not UTF-8"))?;
    Ok(std::path::PathBuf::from(s))
}

/// `fmi2GetTypesPlatform`.
pub fn get_types_platform() -> *const c_char {
    TYPES_PLATFORM.as_ptr()
}

/// `fmi2GetVersion`.
pub fn get_version() -> *const c_char {
    VERSION.as_ptr()
}

/// `fmi2Instantiate`.
///
/// # Safety
/// See the module documentation.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: CoSimModel>(
    instance_name: Fmi2String,
    fmu_type: Fmi2Type,
    guid: Fmi2String,
    resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let r = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: non-null, points to the importer's callback struct.
        let f = unsafe { *functions };
        let env = f.component_environment;
        // SAFETY: C strings from the importer.
        let name = unsafe { c_str(instance_name) };
        let log_name = CString::new(name.unwrap_or("?")).unwrap_or_default();
        let fail = |msg: &str| {
            call_logger(
                f.logger,
                env,
                &log_name,
                FMI2_ERROR,
                "logStatusError",
                &format!("fmi2Instantiate: {msg}"),
            );
            std::ptr::null_mut()
        };
        if f.logger.is_none() {
            return std::ptr::null_mut();
        }
        let Some(name) = name.filter(|n| !n.is_empty()) else {
            return fail(if instance_name.is_null() {
                "missing instance name (NULL)"
            } else if name.is_none() {
                "the instance name is not UTF-8"
            } else {
                "missing instance name (empty)"
            });
        };
        if fmu_type != FMI2_COSIMULATION {
            return fail("this FMU supports co-simulation only (fmuType must be fmi2CoSimulation)");
        }
        let expected = model_guid::<M>();
        // SAFETY: C string from the importer.
        match unsafe { c_str(guid) } {
            Some(g) if g == expected => {}
            Some(g) => return fail(&format!("wrong GUID `{g}`, this binary is `{expected}`")),
            None => return fail("missing GUID"),
        }
        // SAFETY: C string from the importer (NULL allowed).
        let resources = match unsafe { c_str(resource_location) } {
            None | Some("") => None,
            Some(uri) => match resource_path(uri) {
                Ok(p) => Some(p),
                Err(e) => return fail(&e),
            },
        };
        let ctx = InstantiateContext {
            instance_name: name.to_owned(),
            resources,
        };
        let inject = std::env::var(crate::abi::INJECT_PANIC_ENV).ok();
        if inject.as_deref() == Some("fmi2Instantiate") {
            panic!("injected test panic in fmi2Instantiate (BUILD_FMU_INJECT_PANIC)");
        }
        match Instance::<M>::new(ctx, f.logger, env, logging_on != 0, inject) {
            Ok(inst) => Box::into_raw(Box::new(inst)) as Fmi2Component,
            Err(e) => fail(&e.0),
        }
    }));
    match r {
        Ok(p) => p,
        Err(p) => {
            // SAFETY: as above; log the panic if we can.
            if !functions.is_null() {
                let f = unsafe { *functions };
                let name = CString::new("?").unwrap_or_default();
                call_logger(
                    f.logger,
                    f.component_environment,
                    &name,
                    FMI2_FATAL,
                    "logStatusFatal",
                    &format!(
                        "fmi2Instantiate: internal error (panic: {})",
                        panic_text(&*p)
                    ),
                );
            }
            let _ = null_env();
            std::ptr::null_mut()
        }
    }
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_instance<M: CoSimModel>(c: Fmi2Component) {
    // SAFETY: see `instance`.
    if unsafe { instance::<M>(c) }.is_none() {
        return;
    }
    let _ = catch_unwind(AssertUnwindSafe(|| {
        let p = c as *mut Instance<M>;
        // SAFETY: our live instance; clear the magic so a second free is ignored.
        unsafe {
            (*p).magic = 0;
            drop(Box::from_raw(p));
        }
    }));
}

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SetDebugLogging", mask::ANY, |inst| {
            let Some(cats) = slice(categories, n) else {
                return inst.error(
                    "fmi2SetDebugLogging",
                    "categories must not be NULL when nCategories > 0",
                );
            };
            let mut names = Vec::with_capacity(n);
            for &p in cats {
                match c_str(p) {
                    Some(s) => names.push(s),
                    None => {
                        return inst.error(
                            "fmi2SetDebugLogging",
                            "a category name is NULL or not UTF-8",
                        );
                    }
                }
            }
            inst.set_debug_logging(logging_on != 0, &names)
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn setup_experiment<M: CoSimModel>(
    c: Fmi2Component,
    _tolerance_defined: Fmi2Boolean,
    _tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi2Boolean,
    stop_time: f64,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SetupExperiment", mask::INSTANTIATED, |inst| {
            inst.setup_experiment(start_time, (stop_time_defined != 0).then_some(stop_time))
        })
    }
}

macro_rules! simple {
    ($(#[$doc:meta])* $fn:ident, $name:literal, $mask:expr, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $fn<M: CoSimModel>(c: Fmi2Component) -> Fmi2Status {
            unsafe { guarded::<M>(c, $name, $mask, |inst| inst.$method()) }
        }
    };
}
simple!(
    /// `fmi2EnterInitializationMode`.
    enter_initialization_mode, "fmi2EnterInitializationMode", mask::INSTANTIATED, enter_initialization);
simple!(
    /// `fmi2ExitInitializationMode`.
    exit_initialization_mode, "fmi2ExitInitializationMode", mask::INIT, exit_initialization);
simple!(
    /// `fmi2Terminate`.
    terminate, "fmi2Terminate", mask::TERMINATE, terminate);
simple!(
    /// `fmi2Reset` (allowed in every live state, also after `fmi2Error`).
    reset, "fmi2Reset", mask::ANY, reset);

macro_rules! getter {
    ($(#[$doc:meta])* $fn:ident, $name:literal, $t:ty, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $fn<M: CoSimModel>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> Fmi2Status {
            unsafe {
                guarded::<M>(c, $name, mask::GET, |inst| {
                    let (Some(vrs), Some(out)) = (slice(vr, nvr), slice_mut(value, nvr)) else {
                        return inst.error($name, "vr and value must not be NULL when nvr > 0");
                    };
                    inst.$method(vrs, out)
                })
            }
        }
    };
}
getter!(
    /// `fmi2GetReal`.
    get_real, "fmi2GetReal", f64, get_real);
getter!(
    /// `fmi2GetInteger`.
    get_integer, "fmi2GetInteger", i32, get_integer);
getter!(
    /// `fmi2GetBoolean`.
    get_boolean, "fmi2GetBoolean", i32, get_boolean);
getter!(
    /// `fmi2GetString`.
    get_string, "fmi2GetString", Fmi2String, get_string);

macro_rules! setter {
    ($(#[$doc:meta])* $fn:ident, $name:literal, $t:ty, $method:ident) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// See the module documentation.
        pub unsafe fn $fn<M: CoSimModel>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: *const $t,
        ) -> Fmi2Status {
            unsafe {
                guarded::<M>(c, $name, mask::SET, |inst| {
                    let (Some(vrs), Some(vals)) = (slice(vr, nvr), slice(value, nvr)) else {
                        return inst.error($name, "vr and value must not be NULL when nvr > 0");
                    };
                    inst.$method(vrs, vals)
                })
            }
        }
    };
}
setter!(
    /// `fmi2SetReal`.
    set_real, "fmi2SetReal", f64, set_real);
setter!(
    /// `fmi2SetInteger`.
    set_integer, "fmi2SetInteger", i32, set_integer);
setter!(
    /// `fmi2SetBoolean`.
    set_boolean, "fmi2SetBoolean", i32, set_boolean);

/// `fmi2SetString`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_string<M: CoSimModel>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2String,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SetString", mask::SET, |inst| {
            let (Some(vrs), Some(ptrs)) = (slice(vr, nvr), slice(value, nvr)) else {
                return inst.error(
                    "fmi2SetString",
                    "vr and value must not be NULL when nvr > 0",
                );
            };
            let mut vals = Vec::with_capacity(nvr);
            for &p in ptrs {
                match c_str(p) {
                    Some(s) => vals.push(s.to_owned()),
                    None => {
                        return inst.error("fmi2SetString", "a string value is NULL or not UTF-8");
                    }
                }
            }
            inst.set_string(vrs, &vals)
        })
    }
}

/// Resolve a saved-state pointer.
unsafe fn saved<'a, M: CoSimModel>(s: Fmi2FmuState) -> Option<&'a mut SavedState<M>> {
    if s.is_null() {
        return None;
    }
    let p = s as *mut SavedState<M>;
    // SAFETY: a pointer we handed out; the magic (first field) catches foreign pointers.
    unsafe {
        if (*p).magic != STATE_MAGIC || (*p).kind != TypeId::of::<M>() {
            return None;
        }
        Some(&mut *p)
    }
}

/// `fmi2GetFMUstate`: reuses `*state` if it already holds one of our states.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_fmu_state<M: CoSimModel>(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetFMUstate", mask::FMU_STATE, |inst| {
            if state.is_null() {
                return inst.error("fmi2GetFMUstate", "FMUstate must not be NULL");
            }
            match saved::<M>(*state) {
                Some(s) => {
                    inst.save_state(Some(s));
                }
                None => {
                    if let Some(b) = inst.save_state(None) {
                        *state = Box::into_raw(b) as Fmi2FmuState;
                    }
                }
            }
            FMI2_OK
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SetFMUstate", mask::FMU_STATE, |inst| {
            match saved::<M>(state) {
                Some(s) => {
                    inst.restore_state(s);
                    FMI2_OK
                }
                None => inst.error(
                    "fmi2SetFMUstate",
                    "FMUstate is NULL or not a state of this FMU",
                ),
            }
        })
    }
}

/// `fmi2FreeFMUstate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn free_fmu_state<M: CoSimModel>(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2FreeFMUstate", mask::FMU_STATE, |inst| {
            if state.is_null() {
                return inst.error("fmi2FreeFMUstate", "FMUstate must not be NULL");
            }
            if (*state).is_null() {
                return FMI2_OK;
            }
            match saved::<M>(*state) {
                Some(s) => {
                    s.magic = 0;
                    drop(Box::from_raw(s as *mut SavedState<M>));
                    *state = std::ptr::null_mut();
                    FMI2_OK
                }
                None => inst.error("fmi2FreeFMUstate", "not a state of this FMU"),
            }
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SerializedFMUstateSize", mask::FMU_STATE, |inst| {
            let Some(s) = saved::<M>(state) else {
                return inst.error(
                    "fmi2SerializedFMUstateSize",
                    "FMUstate is NULL or not a state of this FMU",
                );
            };
            if size.is_null() {
                return inst.error("fmi2SerializedFMUstateSize", "size must not be NULL");
            }
            *size = inst.serialize_state(s).len();
            FMI2_OK
        })
    }
}

/// `fmi2SerializeFMUstate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SerializeFMUstate", mask::FMU_STATE, |inst| {
            let Some(s) = saved::<M>(state) else {
                return inst.error(
                    "fmi2SerializeFMUstate",
                    "FMUstate is NULL or not a state of this FMU",
                );
            };
            let data = inst.serialize_state(s);
            if data.len() > size {
                return inst.error(
                    "fmi2SerializeFMUstate",
                    &format!("buffer of {size} bytes is too small, {} needed", data.len()),
                );
            }
            let Some(out) = slice_mut(bytes as *mut u8, data.len()) else {
                return inst.error("fmi2SerializeFMUstate", "serializedState must not be NULL");
            };
            out.copy_from_slice(&data);
            FMI2_OK
        })
    }
}

/// `fmi2DeSerializeFMUstate`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn deserialize_fmu_state<M: CoSimModel>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2DeSerializeFMUstate", mask::FMU_STATE, |inst| {
            if state.is_null() {
                return inst.error("fmi2DeSerializeFMUstate", "FMUstate must not be NULL");
            }
            let Some(data) = slice(bytes as *const u8, size) else {
                return inst.error(
                    "fmi2DeSerializeFMUstate",
                    "serializedState must not be NULL",
                );
            };
            match inst.deserialize_state(data) {
                Ok(b) => {
                    if let Some(old) = saved::<M>(*state) {
                        old.magic = 0;
                        drop(Box::from_raw(old as *mut SavedState<M>));
                    }
                    *state = Box::into_raw(b) as Fmi2FmuState;
                    FMI2_OK
                }
                Err(e) => inst.error("fmi2DeSerializeFMUstate", &e),
            }
        })
    }
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_directional_derivative<M: CoSimModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetDirectionalDerivative", mask::ANY, |inst| {
            inst.error(
                "fmi2GetDirectionalDerivative",
                "not supported: this FMU does not provide directional derivatives",
            )
        })
    }
}

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
///
/// # Safety
/// See the module documentation.
pub unsafe fn set_real_input_derivatives<M: CoSimModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2SetRealInputDerivatives", mask::ANY, |inst| {
            inst.error(
                "fmi2SetRealInputDerivatives",
                "not supported: canInterpolateInputs is false",
            )
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real_output_derivatives<M: CoSimModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2GetRealOutputDerivatives", mask::ANY, |inst| {
            inst.error(
                "fmi2GetRealOutputDerivatives",
                "not supported: maxOutputDerivativeOrder is 0",
            )
        })
    }
}

/// `fmi2DoStep`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn do_step<M: CoSimModel>(
    c: Fmi2Component,
    current_communication_point: f64,
    communication_step_size: f64,
    _no_set_fmu_state_prior: Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2DoStep", mask::STEP, |inst| {
            inst.do_step(current_communication_point, communication_step_size)
        })
    }
}

/// `fmi2CancelStep`: we never return `fmi2Pending`, so there is nothing to cancel.
///
/// # Safety
/// See the module documentation.
pub unsafe fn cancel_step<M: CoSimModel>(c: Fmi2Component) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, "fmi2CancelStep", mask::ANY, |inst| {
            inst.error(
                "fmi2CancelStep",
                "no step is pending (fmi2DoStep never returns fmi2Pending)",
            )
        })
    }
}

/// The common frame of the four `fmi2Get*Status` functions: NULL check of the
/// output pointer, then `query` gives the value or the status to return.
unsafe fn status_query<M: CoSimModel, T>(
    c: Fmi2Component,
    function: &'static str,
    value: *mut T,
    query: impl FnOnce(&mut Instance<M>) -> Result<T, Fmi2Status>,
) -> Fmi2Status {
    unsafe {
        guarded::<M>(c, function, mask::STATUS, |inst| {
            if value.is_null() {
                return inst.error(function, "value must not be NULL");
            }
            match query(inst) {
                Ok(v) => {
                    *value = v;
                    FMI2_OK
                }
                Err(s) => s,
            }
        })
    }
}

/// `fmi2GetStatus`: only meaningful for asynchronous steps, which we do not do.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_status<M: CoSimModel>(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    unsafe {
        status_query::<M, _>(c, "fmi2GetStatus", value, |inst| {
            inst.status_unavailable("fmi2GetStatus", "no asynchronous step status is available")
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_real_status<M: CoSimModel>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut f64,
) -> Fmi2Status {
    unsafe { status_query::<M, _>(c, "fmi2GetRealStatus", value, |inst| inst.real_status(kind)) }
}

/// `fmi2GetIntegerStatus`: nothing available.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_integer_status<M: CoSimModel>(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    value: *mut i32,
) -> Fmi2Status {
    unsafe {
        status_query::<M, _>(c, "fmi2GetIntegerStatus", value, |inst| {
            inst.status_unavailable("fmi2GetIntegerStatus", "no integer status is defined")
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated`.
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_boolean_status<M: CoSimModel>(
    c: Fmi2Component,
    kind: Fmi2StatusKind,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    unsafe {
        status_query::<M, _>(c, "fmi2GetBooleanStatus", value, |inst| {
            inst.boolean_status(kind).map(i32::from)
        })
    }
}

/// `fmi2GetStringStatus`: nothing available (no pending step).
///
/// # Safety
/// See the module documentation.
pub unsafe fn get_string_status<M: CoSimModel>(
    c: Fmi2Component,
    _kind: Fmi2StatusKind,
    value: *mut Fmi2String,
) -> Fmi2Status {
    unsafe {
        status_query::<M, _>(c, "fmi2GetStringStatus", value, |inst| {
            inst.status_unavailable("fmi2GetStringStatus", "no asynchronous step is pending")
        })
    }
}

#[cfg(test)]
mod tests {
    use super::resource_path;
    use std::path::PathBuf;

    #[test]
    fn resource_uris() {
        let p = PathBuf::from("/tmp/my fmu/resources");
        assert_eq!(resource_path("file:///tmp/my%20fmu/resources").unwrap(), p);
        assert_eq!(resource_path("file:/tmp/my%20fmu/resources").unwrap(), p);
        assert_eq!(
            resource_path("file://localhost/tmp/my%20fmu/resources").unwrap(),
            p
        );
        assert_eq!(resource_path("FILE:///tmp/my%20fmu/resources").unwrap(), p);
        assert_eq!(resource_path("File:/tmp/my%20fmu/resources").unwrap(), p);
        assert!(resource_path("http://x/y").is_err());
        assert!(resource_path("fil").is_err());
        assert!(resource_path("file://server/share").is_err());
        assert!(resource_path("file:///bad%2").is_err());
        assert!(resource_path("file:relative").is_err());
    }
}
