//! Loading FMI 2.0 co-simulation FMUs and driving their instances through the C ABI.
//!
//! This is the only module of the crate with `unsafe` code. The unsafe surface is:
//!
//! - `dlopen` of `binaries/linux64/<modelIdentifier>.so` and resolution of the 34 FMI 2 common
//!   and co-simulation symbols into a table of function pointers ([`FMI2_CS_SYMBOLS`]). The
//!   pointer types are written from the FMI 2.0 `fmi2FunctionTypes.h` signatures.
//! - Calls through that table. Every call passes a component pointer obtained from
//!   `fmi2Instantiate` that stays valid until `fmi2FreeInstance` in [`Instance`]'s `Drop`, and
//!   slices whose lengths are the `nvr` arguments.
//! - The callback table handed to `fmi2Instantiate`: the variadic logger is a C shim
//!   (`src/c/logger.c`, compiled by `build.rs`) that formats with `vsnprintf` and calls
//!   `master_fmi2_log_message` with the finished text; memory callbacks are `calloc`/`free`.
//!   The callback table and the log sink (the `componentEnvironment`) are boxed, so their
//!   addresses stay fixed for the instance's whole life, and they are dropped only after
//!   `fmi2FreeInstance`.
//! - The shared library is kept alive (through an `Arc`) until every instance is freed.
//!
//! The wrappers do not enforce the FMI state machine: they pass calls on and report the status
//! the FMU returned, so that conformance tests can check how an FMU reacts to illegal sequences.
//! Status `fmi2OK`, `fmi2Warning`, `fmi2Discard` and `fmi2Pending` come back as `Ok(Status)`;
//! `fmi2Error` and `fmi2Fatal` come back as [`FmiError`] with the messages the FMU logged.

use std::collections::VecDeque;
use std::ffi::{CStr, CString, c_char, c_void};
use std::fmt;
use std::path::{Path, PathBuf};
use std::ptr::{self, NonNull};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use libloading::Library;

use crate::error::{Error, FmiError, io_err};
use crate::model_description::{ModelDescription, ScalarVariable, VarType};

// ---------------------------------------------------------------------------------------------
// FMI 2 C types
// ---------------------------------------------------------------------------------------------

type Component = *mut c_void;
type FmuStatePtr = *mut c_void;
type Vr = u32;
type Fmi2Boolean = i32;

/// `fmi2Type` value for co-simulation.
const FMI2_COSIMULATION: i32 = 1;

/// The variadic `fmi2CallbackLogger`.
type LoggerFn =
    unsafe extern "C" fn(*mut c_void, *const c_char, i32, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
struct CallbackFunctions {
    logger: Option<LoggerFn>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, i32)>,
    component_environment: *mut c_void,
}

unsafe extern "C" {
    /// The C shim in `src/c/logger.c`.
    fn master_fmi2_logger(
        env: *mut c_void,
        instance_name: *const c_char,
        status: i32,
        category: *const c_char,
        format: *const c_char,
        ...
    );
}

/// `fmi2Status` as returned by the FMU.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// `fmi2OK` (0).
    Ok,
    /// `fmi2Warning` (1).
    Warning,
    /// `fmi2Discard` (2).
    Discard,
    /// `fmi2Error` (3).
    Error,
    /// `fmi2Fatal` (4).
    Fatal,
    /// `fmi2Pending` (5).
    Pending,
    /// A value outside the enumeration.
    Invalid(i32),
}

impl Status {
    /// Maps the C value.
    pub fn from_raw(raw: i32) -> Status {
        match raw {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            other => Status::Invalid(other),
        }
    }

    /// The C value.
    pub fn to_raw(self) -> i32 {
        match self {
            Status::Ok => 0,
            Status::Warning => 1,
            Status::Discard => 2,
            Status::Error => 3,
            Status::Fatal => 4,
            Status::Pending => 5,
            Status::Invalid(v) => v,
        }
    }

    /// `true` for Error, Fatal and out-of-range values.
    pub fn is_error(self) -> bool {
        matches!(self, Status::Error | Status::Fatal | Status::Invalid(_))
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Status::Ok => f.write_str("fmi2OK"),
            Status::Warning => f.write_str("fmi2Warning"),
            Status::Discard => f.write_str("fmi2Discard"),
            Status::Error => f.write_str("fmi2Error"),
            Status::Fatal => f.write_str("fmi2Fatal"),
            Status::Pending => f.write_str("fmi2Pending"),
            Status::Invalid(v) => write!(f, "invalid status {v}"),
        }
    }
}

/// `fmi2StatusKind` for the `fmi2Get*Status` functions.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatusKind {
    /// `fmi2DoStepStatus`.
    DoStepStatus = 0,
    /// `fmi2PendingStatus`.
    PendingStatus = 1,
    /// `fmi2LastSuccessfulTime`.
    LastSuccessfulTime = 2,
    /// `fmi2Terminated`.
    Terminated = 3,
}

macro_rules! fmi2_api {
    ($($field:ident = $sym:literal : fn($($arg:ty),*) $(-> $ret:ty)?;)*) => {
        /// Resolved FMI 2 function pointers.
        #[derive(Clone, Copy)]
        struct Api { $($field: unsafe extern "C" fn($($arg),*) $(-> $ret)?,)* }

        /// The 25 common and 9 co-simulation FMI 2 function names that an FMU must export.
        pub const FMI2_CS_SYMBOLS: [&str; 34] = [$($sym),*];

        impl Api {
            /// Resolves every symbol; on failure returns the names of all missing symbols.
            ///
            /// # Safety
            /// `lib` must be an FMI 2 library whose symbols have the FMI 2.0 signatures.
            unsafe fn load(lib: &Library) -> Result<Api, Vec<&'static str>> {
                let mut missing = Vec::new();
                $(
                    // SAFETY: the type is the FMI 2.0 signature of this symbol.
                    let $field = match unsafe {
                        lib.get::<unsafe extern "C" fn($($arg),*) $(-> $ret)?>(concat!($sym, "\0").as_bytes())
                    } {
                        Ok(s) => Some(*s),
                        Err(_) => { missing.push($sym); None }
                    };
                )*
                if !missing.is_empty() {
                    return Err(missing);
                }
                Ok(Api { $($field: $field.expect("checked above"),)* })
            }
        }
    };
}

fmi2_api! {
    get_types_platform = "fmi2GetTypesPlatform": fn() -> *const c_char;
    get_version = "fmi2GetVersion": fn() -> *const c_char;
    set_debug_logging = "fmi2SetDebugLogging": fn(Component, Fmi2Boolean, usize, *const *const c_char) -> i32;
    instantiate = "fmi2Instantiate":
        fn(*const c_char, i32, *const c_char, *const c_char, *const CallbackFunctions, Fmi2Boolean, Fmi2Boolean) -> Component;
    free_instance = "fmi2FreeInstance": fn(Component);
    setup_experiment = "fmi2SetupExperiment": fn(Component, Fmi2Boolean, f64, f64, Fmi2Boolean, f64) -> i32;
    enter_initialization_mode = "fmi2EnterInitializationMode": fn(Component) -> i32;
    exit_initialization_mode = "fmi2ExitInitializationMode": fn(Component) -> i32;
    terminate = "fmi2Terminate": fn(Component) -> i32;
    reset = "fmi2Reset": fn(Component) -> i32;
    get_real = "fmi2GetReal": fn(Component, *const Vr, usize, *mut f64) -> i32;
    get_integer = "fmi2GetInteger": fn(Component, *const Vr, usize, *mut i32) -> i32;
    get_boolean = "fmi2GetBoolean": fn(Component, *const Vr, usize, *mut Fmi2Boolean) -> i32;
    get_string = "fmi2GetString": fn(Component, *const Vr, usize, *mut *const c_char) -> i32;
    set_real = "fmi2SetReal": fn(Component, *const Vr, usize, *const f64) -> i32;
    set_integer = "fmi2SetInteger": fn(Component, *const Vr, usize, *const i32) -> i32;
    set_boolean = "fmi2SetBoolean": fn(Component, *const Vr, usize, *const Fmi2Boolean) -> i32;
    set_string = "fmi2SetString": fn(Component, *const Vr, usize, *const *const c_char) -> i32;
    get_fmu_state = "fmi2GetFMUstate": fn(Component, *mut FmuStatePtr) -> i32;
    set_fmu_state = "fmi2SetFMUstate": fn(Component, FmuStatePtr) -> i32;
    free_fmu_state = "fmi2FreeFMUstate": fn(Component, *mut FmuStatePtr) -> i32;
    serialized_fmu_state_size = "fmi2SerializedFMUstateSize": fn(Component, FmuStatePtr, *mut usize) -> i32;
    serialize_fmu_state = "fmi2SerializeFMUstate": fn(Component, FmuStatePtr, *mut u8, usize) -> i32;
    deserialize_fmu_state = "fmi2DeSerializeFMUstate": fn(Component, *const u8, usize, *mut FmuStatePtr) -> i32;
    get_directional_derivative = "fmi2GetDirectionalDerivative":
        fn(Component, *const Vr, usize, *const Vr, usize, *const f64, *mut f64) -> i32;
    set_real_input_derivatives = "fmi2SetRealInputDerivatives": fn(Component, *const Vr, usize, *const i32, *const f64) -> i32;
    get_real_output_derivatives = "fmi2GetRealOutputDerivatives": fn(Component, *const Vr, usize, *const i32, *mut f64) -> i32;
    do_step = "fmi2DoStep": fn(Component, f64, f64, Fmi2Boolean) -> i32;
    cancel_step = "fmi2CancelStep": fn(Component) -> i32;
    get_status = "fmi2GetStatus": fn(Component, i32, *mut i32) -> i32;
    get_real_status = "fmi2GetRealStatus": fn(Component, i32, *mut f64) -> i32;
    get_integer_status = "fmi2GetIntegerStatus": fn(Component, i32, *mut i32) -> i32;
    get_boolean_status = "fmi2GetBooleanStatus": fn(Component, i32, *mut Fmi2Boolean) -> i32;
    get_string_status = "fmi2GetStringStatus": fn(Component, i32, *mut *const c_char) -> i32;
}

// ---------------------------------------------------------------------------------------------
// Logging
// ---------------------------------------------------------------------------------------------

/// One message logged by an FMU through the logger callback.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMessage {
    /// The instance name the FMU passed.
    pub instance: String,
    /// The status the FMU passed.
    pub status: Status,
    /// The category the FMU passed.
    pub category: String,
    /// The formatted message.
    pub message: String,
}

const LOG_CAPACITY: usize = 1000;
const ERROR_MESSAGES: usize = 50;

/// Per-instance destination of log messages (the `componentEnvironment`).
struct LogSink {
    echo: bool,
    inner: Mutex<SinkInner>,
}

#[derive(Default)]
struct SinkInner {
    /// Most recent messages with their sequence numbers.
    messages: VecDeque<(u64, LogMessage)>,
    next_seq: u64,
    /// Messages with a smaller sequence number were already attached to an error.
    reported: u64,
}

impl LogSink {
    fn push(&self, msg: LogMessage) {
        if self.echo {
            eprintln!(
                "[{}] [{}] {}: {}",
                msg.instance, msg.status, msg.category, msg.message
            );
        }
        let mut inner = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let seq = inner.next_seq;
        inner.next_seq += 1;
        if inner.messages.len() == LOG_CAPACITY {
            inner.messages.pop_front();
        }
        inner.messages.push_back((seq, msg));
    }

    /// Messages since the last reported error (at most [`ERROR_MESSAGES`]); marks them reported.
    fn take_unreported(&self) -> Vec<LogMessage> {
        let mut inner = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        let from = inner.reported;
        inner.reported = inner.next_seq;
        let fresh: Vec<LogMessage> = inner
            .messages
            .iter()
            .filter(|(s, _)| *s >= from)
            .map(|(_, m)| m.clone())
            .collect();
        let skip = fresh.len().saturating_sub(ERROR_MESSAGES);
        fresh.into_iter().skip(skip).collect()
    }

    fn all(&self) -> Vec<LogMessage> {
        let inner = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        inner.messages.iter().map(|(_, m)| m.clone()).collect()
    }

    fn clear(&self) {
        let mut inner = self.inner.lock().unwrap_or_else(|p| p.into_inner());
        inner.messages.clear();
        inner.reported = inner.next_seq;
    }
}

/// Copies a possibly-NULL C string.
///
/// # Safety
/// `p` must be NULL or point to a NUL-terminated string.
unsafe fn lossy(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Receives the formatted message from the C logger shim and stores it in the instance's sink.
///
/// # Safety
/// Called only by `master_fmi2_logger`; `env` is the `LogSink` pointer this module passed as
/// `componentEnvironment` (or NULL), and the strings are NULL or NUL-terminated.
#[unsafe(no_mangle)]
unsafe extern "C" fn master_fmi2_log_message(
    env: *mut c_void,
    instance: *const c_char,
    status: i32,
    category: *const c_char,
    message: *const c_char,
) {
    // A panic must not unwind into the FMU.
    let _ = std::panic::catch_unwind(|| {
        // SAFETY: see the function's contract.
        let msg = unsafe {
            LogMessage {
                instance: lossy(instance),
                status: Status::from_raw(status),
                category: lossy(category),
                message: lossy(message),
            }
        };
        if env.is_null() {
            eprintln!(
                "[{}] [{}] {}: {}",
                msg.instance, msg.status, msg.category, msg.message
            );
        } else {
            // SAFETY: a non-NULL env is the boxed LogSink of a live instance.
            let sink = unsafe { &*(env as *const LogSink) };
            sink.push(msg);
        }
    });
}

// ---------------------------------------------------------------------------------------------
// Fmu
// ---------------------------------------------------------------------------------------------

/// Removes a directory on drop.
struct DirGuard(PathBuf);

impl Drop for DirGuard {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

struct FmuShared {
    api: Api,
    // Field order matters: the library is closed before the unpacked files are removed.
    _library: Library,
    _temp: Option<DirGuard>,
    md: ModelDescription,
    dir: PathBuf,
    library_path: PathBuf,
    resource_uri: String,
}

/// A loaded FMI 2.0 co-simulation FMU: unpacked files, parsed model description and resolved
/// shared library. Cheap to clone; instances keep it alive.
#[derive(Clone)]
pub struct Fmu {
    shared: Arc<FmuShared>,
}

impl fmt::Debug for Fmu {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Fmu")
            .field("model_name", &self.shared.md.model_name)
            .field("dir", &self.shared.dir)
            .finish()
    }
}

static UNIQUE: AtomicU64 = AtomicU64::new(0);

fn unique_suffix() -> String {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    format!(
        "{}-{}-{}",
        std::process::id(),
        UNIQUE.fetch_add(1, Ordering::Relaxed),
        nanos % 1_000_000_000
    )
}

/// Extracts a `.fmu` archive into `dir` (created if needed).
pub fn extract_fmu(fmu: &Path, dir: &Path) -> Result<(), Error> {
    require_file(fmu)?;
    let file = std::fs::File::open(fmu).map_err(io_err(fmu))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| Error::InvalidFmu {
        path: fmu.to_path_buf(),
        message: format!("not a ZIP archive: {e}"),
    })?;
    std::fs::create_dir_all(dir).map_err(io_err(dir))?;
    archive.extract(dir).map_err(|e| Error::InvalidFmu {
        path: fmu.to_path_buf(),
        message: format!("cannot extract: {e}"),
    })
}

/// The shared libraries [`Fmu::load_cached`] has loaded in this process (their paths), with
/// the stamp of the archive each came from.
static LOADED_LIBS: std::sync::Mutex<std::collections::BTreeMap<PathBuf, String>> =
    std::sync::Mutex::new(std::collections::BTreeMap::new());

/// The `binaries/linux64/*.so` entries an [`archive_stamp`] lists.
fn stamp_libraries(stamp: &str) -> impl Iterator<Item = &str> {
    stamp
        .lines()
        .filter_map(|l| l.split(' ').next())
        .filter(|n| n.starts_with("binaries/linux64/") && n.ends_with(".so"))
}

/// Name of the file [`Fmu::load_cached`] writes into an unpacked FMU directory.
pub const UNPACKED_STAMP: &str = ".master-unpacked";

/// What identifies the contents of a `.fmu` archive: every entry's name, size and CRC-32, read
/// from the ZIP central directory (nothing is decompressed).
pub fn archive_stamp(fmu: &Path) -> Result<String, Error> {
    let file = std::fs::File::open(fmu).map_err(io_err(fmu))?;
    let mut archive = zip::ZipArchive::new(file).map_err(|e| Error::InvalidFmu {
        path: fmu.to_path_buf(),
        message: format!("not a ZIP archive: {e}"),
    })?;
    let mut stamp = String::new();
    for i in 0..archive.len() {
        let e = archive.by_index_raw(i).map_err(|e| Error::InvalidFmu {
            path: fmu.to_path_buf(),
            message: format!("entry {i}: {e}"),
        })?;
        stamp.push_str(&format!("{} {} {:08x}\n", e.name(), e.size(), e.crc32()));
    }
    Ok(stamp)
}

/// [`Error::MissingFile`] unless `fmu` is a file.
fn require_file(fmu: &Path) -> Result<(), Error> {
    if fmu.is_file() {
        return Ok(());
    }
    Err(Error::MissingFile {
        what: "FMU".into(),
        path: fmu.to_path_buf(),
        tried: vec![fmu.to_path_buf()],
        location: None,
    })
}

/// Reads and parses `modelDescription.xml` directly from a `.fmu` archive, without extracting.
pub fn read_model_description(fmu: &Path) -> Result<ModelDescription, Error> {
    use std::io::Read;
    let file = std::fs::File::open(fmu).map_err(io_err(fmu))?;
    let invalid = |message: String| Error::InvalidFmu {
        path: fmu.to_path_buf(),
        message,
    };
    let mut archive =
        zip::ZipArchive::new(file).map_err(|e| invalid(format!("not a ZIP archive: {e}")))?;
    let mut entry = archive
        .by_name("modelDescription.xml")
        .map_err(|e| invalid(format!("no modelDescription.xml: {e}")))?;
    let mut xml = String::new();
    entry
        .read_to_string(&mut xml)
        .map_err(|e| invalid(format!("cannot read modelDescription.xml: {e}")))?;
    ModelDescription::parse(&xml).map_err(|e| invalid(format!("modelDescription.xml {e}")))
}

/// `file:///…` URI of a directory, percent-encoding everything but unreserved characters and `/`.
pub(crate) fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    for &b in path.to_string_lossy().as_bytes() {
        if b.is_ascii_alphanumeric() || b"-._~/".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

impl Fmu {
    /// Unpacks `path` (a `.fmu` file) into a fresh temporary directory, removed when the last
    /// handle and instance are dropped, and loads it.
    pub fn load(path: impl AsRef<Path>) -> Result<Fmu, Error> {
        let path = path.as_ref();
        let stem = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        let dir = std::env::temp_dir().join(format!("master-fmu-{stem}-{}", unique_suffix()));
        let guard = DirGuard(dir.clone());
        extract_fmu(path, &dir)?;
        Self::open(&dir, Some(guard))
    }

    /// Unpacks `path` into `dir` (which is kept) and loads it.
    pub fn load_into(path: impl AsRef<Path>, dir: impl AsRef<Path>) -> Result<Fmu, Error> {
        extract_fmu(path.as_ref(), dir.as_ref())?;
        Self::open(dir.as_ref(), None)
    }

    /// Loads `path` from `dir`, unpacking it there first unless `dir` already holds exactly
    /// this archive's contents: the [`archive_stamp`] written into `dir/.master-unpacked` by
    /// the last unpacking must equal the archive's. Anything else (no stamp, another FMU or
    /// build) is replaced: the archive is unpacked into a sibling directory, stamped there and
    /// renamed into place, so an interrupted unpacking leaves no stamped partial tree and a
    /// concurrent process either sees the old directory or the complete new one. Repeated
    /// runs of a scenario and the rows of a sweep thus skip the decompression. The directory
    /// is the master's: files changed inside it by hand are not detected.
    ///
    /// A shared library, once loaded, stays loaded until the process exits (our FMUs link
    /// with `-z nodelete`, and `dlopen` of a loaded path returns the loaded image), so an
    /// archive whose library this process has already loaded from `dir` out of another
    /// archive is refused with [`Error::Invalid`] instead of pairing the new model description
    /// with the old code.
    pub fn load_cached(path: impl AsRef<Path>, dir: impl AsRef<Path>) -> Result<Fmu, Error> {
        let (path, dir) = (path.as_ref(), dir.as_ref());
        require_file(path)?;
        let stamp = archive_stamp(path)?;
        let stamp_path = dir.join(UNPACKED_STAMP);
        let abs = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
        let libs: Vec<PathBuf> = stamp_libraries(&stamp).map(|l| abs.join(l)).collect();
        let mut loaded = LOADED_LIBS.lock().unwrap_or_else(|e| e.into_inner());
        let holds_ours = || std::fs::read_to_string(&stamp_path).is_ok_and(|s| s == stamp);
        if !holds_ours() {
            if let Some(lib) = libs
                .iter()
                .find(|l| loaded.get(*l).is_some_and(|s| *s != stamp))
            {
                return Err(Error::Invalid {
                    message: format!(
                        "cannot unpack {} into {}: this process has loaded {} from another archive, and a loaded library stays loaded until the process exits; use another work directory",
                        path.display(),
                        dir.display(),
                        lib.display()
                    ),
                    location: None,
                });
            }
            let name = dir.file_name().map(|n| n.to_string_lossy().into_owned());
            let tmp = dir.with_file_name(format!(
                ".{}.unpacking-{}",
                name.unwrap_or_default(),
                unique_suffix()
            ));
            let tmp_stamp = tmp.join(UNPACKED_STAMP);
            let unpacked = extract_fmu(path, &tmp)
                .and_then(|()| std::fs::write(&tmp_stamp, &stamp).map_err(io_err(&tmp_stamp)));
            if let Err(e) = unpacked {
                let _ = std::fs::remove_dir_all(&tmp);
                return Err(e);
            }
            if dir.exists() {
                // The stamp first: should the removal stop half-way, no stamp is left.
                let _ = std::fs::remove_file(&stamp_path);
                std::fs::remove_dir_all(dir).map_err(io_err(dir))?;
            }
            if let Err(e) = std::fs::rename(&tmp, dir) {
                let _ = std::fs::remove_dir_all(&tmp);
                // Another process may have put the same archive there in the meantime.
                if !holds_ours() {
                    return Err(io_err(dir)(e));
                }
            }
        }
        let fmu = Self::open(dir, None)?;
        for l in libs {
            loaded.insert(l, stamp.clone());
        }
        Ok(fmu)
    }

    /// Loads an already unpacked FMU directory.
    pub fn from_dir(dir: impl AsRef<Path>) -> Result<Fmu, Error> {
        Self::open(dir.as_ref(), None)
    }

    fn open(dir: &Path, temp: Option<DirGuard>) -> Result<Fmu, Error> {
        let dir = std::fs::canonicalize(dir).map_err(io_err(dir))?;
        let xml_path = dir.join("modelDescription.xml");
        let xml = std::fs::read_to_string(&xml_path).map_err(|e| Error::InvalidFmu {
            path: dir.clone(),
            message: format!("cannot read {}: {e}", xml_path.display()),
        })?;
        let md = ModelDescription::parse(&xml).map_err(|e| Error::InvalidFmu {
            path: dir.clone(),
            message: format!("modelDescription.xml {e}"),
        })?;
        let Some(cs) = md.co_simulation.as_ref() else {
            return Err(Error::InvalidFmu {
                path: dir.clone(),
                message:
                    "the FMU has no <CoSimulation> interface (model exchange is not supported)"
                        .into(),
            });
        };
        let library_path = dir
            .join("binaries")
            .join("linux64")
            .join(format!("{}.so", cs.model_identifier));
        if !library_path.is_file() {
            return Err(Error::MissingFile {
                what: format!("shared library of FMU \"{}\"", md.model_name),
                path: library_path.clone(),
                tried: vec![library_path],
                location: None,
            });
        }
        // SAFETY: loading runs the library's initialisers; an FMU binary is trusted code by the
        // nature of co-simulation.
        let library = unsafe { Library::new(&library_path) }.map_err(|e| Error::Load {
            path: library_path.clone(),
            message: e.to_string(),
        })?;
        // SAFETY: the library declares itself an FMI 2 FMU; the table uses the FMI 2 signatures.
        let api = unsafe { Api::load(&library) }.map_err(|missing| Error::Load {
            path: library_path.clone(),
            message: format!("missing FMI 2 symbols: {}", missing.join(", ")),
        })?;
        let resource_uri = file_uri(&dir.join("resources"));
        Ok(Fmu {
            shared: Arc::new(FmuShared {
                api,
                _library: library,
                _temp: temp,
                md,
                dir,
                library_path,
                resource_uri,
            }),
        })
    }

    /// The parsed model description.
    pub fn model_description(&self) -> &ModelDescription {
        &self.shared.md
    }

    /// The directory the FMU is unpacked in.
    pub fn dir(&self) -> &Path {
        &self.shared.dir
    }

    /// The loaded shared library.
    pub fn library_path(&self) -> &Path {
        &self.shared.library_path
    }

    /// The `file:///…/resources` URI passed to `fmi2Instantiate`.
    pub fn resource_uri(&self) -> &str {
        &self.shared.resource_uri
    }

    /// `fmi2GetVersion()`.
    pub fn version(&self) -> String {
        // SAFETY: no arguments; the FMU returns NULL or a static NUL-terminated string.
        unsafe { lossy((self.shared.api.get_version)()) }
    }

    /// `fmi2GetTypesPlatform()`.
    pub fn types_platform(&self) -> String {
        // SAFETY: as for `version`.
        unsafe { lossy((self.shared.api.get_types_platform)()) }
    }

    /// Instantiates a co-simulation instance with default options (invisible, logging off).
    pub fn instantiate(&self, name: &str) -> Result<Instance, Error> {
        self.instantiate_with(name, &InstanceOptions::default())
    }

    /// Instantiates a co-simulation instance (`fmi2Instantiate`).
    pub fn instantiate_with(
        &self,
        name: &str,
        options: &InstanceOptions,
    ) -> Result<Instance, Error> {
        let md = &self.shared.md;
        let cstr = |what: &str, s: &str| {
            CString::new(s).map_err(|_| Error::Invalid {
                message: format!("{what} \"{}\" contains a NUL byte", s.escape_debug()),
                location: None,
            })
        };
        let c_name = cstr("instance name", name)?;
        let c_guid = cstr("GUID", options.guid.as_deref().unwrap_or(&md.guid))?;
        let c_uri = cstr(
            "resource location",
            options
                .resource_location
                .as_deref()
                .unwrap_or(&self.shared.resource_uri),
        )?;
        let sink = Box::new(LogSink {
            echo: options.echo_log,
            inner: Mutex::new(SinkInner::default()),
        });
        let callbacks = Box::new(CallbackFunctions {
            logger: Some(master_fmi2_logger),
            allocate_memory: Some(libc::calloc),
            free_memory: Some(libc::free),
            step_finished: None,
            component_environment: &*sink as *const LogSink as *mut c_void,
        });
        // SAFETY: all strings are NUL-terminated and live across the call; the callback table and
        // the sink are boxed and outlive the instance (dropped after fmi2FreeInstance).
        let component = unsafe {
            (self.shared.api.instantiate)(
                c_name.as_ptr(),
                FMI2_COSIMULATION,
                c_guid.as_ptr(),
                c_uri.as_ptr(),
                &*callbacks,
                i32::from(options.visible),
                i32::from(options.logging_on),
            )
        };
        let Some(component) = NonNull::new(component) else {
            return Err(Error::Fmi(FmiError {
                instance: name.to_owned(),
                function: "fmi2Instantiate",
                status: Status::Error,
                time: None,
                messages: sink.take_unreported(),
            }));
        };
        Ok(Instance {
            fmu: self.clone(),
            component,
            name: name.to_owned(),
            _callbacks: callbacks,
            sink,
            states: Vec::new(),
            id: UNIQUE.fetch_add(1, Ordering::Relaxed),
            bool_scratch: Vec::new(),
            time: None,
        })
    }
}

/// Options for [`Fmu::instantiate_with`].
#[derive(Debug, Clone, Default)]
pub struct InstanceOptions {
    /// `visible` argument.
    pub visible: bool,
    /// `loggingOn` argument.
    pub logging_on: bool,
    /// Print every logged message to stderr as it arrives.
    pub echo_log: bool,
    /// Pass this GUID instead of the model description's (for conformance tests).
    pub guid: Option<String>,
    /// Pass this resource location instead of `file:///<dir>/resources`.
    pub resource_location: Option<String>,
}

// ---------------------------------------------------------------------------------------------
// Instance
// ---------------------------------------------------------------------------------------------

/// A typed value for the by-name accessors.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// Real value.
    Real(f64),
    /// Integer or enumeration value.
    Integer(i32),
    /// Boolean value.
    Boolean(bool),
    /// String value.
    String(String),
}

impl Value {
    /// The value as f64 (booleans as 0/1); `None` for strings.
    pub fn as_f64(&self) -> Option<f64> {
        match *self {
            Value::Real(v) => Some(v),
            Value::Integer(v) => Some(f64::from(v)),
            Value::Boolean(b) => Some(if b { 1.0 } else { 0.0 }),
            Value::String(_) => None,
        }
    }

    /// Name of the value's type, for messages.
    pub fn type_name(&self) -> &'static str {
        match self {
            Value::Real(_) => "Real",
            Value::Integer(_) => "Integer",
            Value::Boolean(_) => "Boolean",
            Value::String(_) => "String",
        }
    }
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Real(v)
    }
}
impl From<i32> for Value {
    fn from(v: i32) -> Self {
        Value::Integer(v)
    }
}
impl From<bool> for Value {
    fn from(v: bool) -> Self {
        Value::Boolean(v)
    }
}
impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::String(v.to_owned())
    }
}

/// An FMU state saved with [`Instance::get_fmu_state`]. It can only be used with the instance
/// that created it and is freed with [`Instance::free_fmu_state`] or when the instance drops.
#[derive(Debug)]
pub struct FmuState {
    ptr: FmuStatePtr,
    owner: u64,
}

/// A co-simulation instance. Freed (`fmi2FreeInstance`) on drop.
///
/// An instance may be moved to another thread (FMI 2 allows calls from any thread as long as
/// they are not concurrent), which `&mut self` on every call guarantees.
pub struct Instance {
    fmu: Fmu,
    component: NonNull<c_void>,
    name: String,
    // Dropped after the component is freed (see `Drop`): the FMU may hold these pointers.
    _callbacks: Box<CallbackFunctions>,
    sink: Box<LogSink>,
    states: Vec<FmuStatePtr>,
    id: u64,
    bool_scratch: Vec<Fmi2Boolean>,
    time: Option<f64>,
}

// SAFETY: the component is only used through `&mut self`, never concurrently; the FMI 2
// standard allows an instance to be called from different threads in sequence.
unsafe impl Send for Instance {}

impl fmt::Debug for Instance {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name)
            .field("model", &self.fmu.shared.md.model_name)
            .finish()
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        let api = self.fmu.shared.api;
        for mut state in self.states.drain(..) {
            // SAFETY: each pointer came from this component's fmi2GetFMUstate/DeSerialize.
            unsafe { (api.free_fmu_state)(self.component.as_ptr(), &mut state) };
        }
        // SAFETY: the component came from fmi2Instantiate and is freed exactly once.
        unsafe { (api.free_instance)(self.component.as_ptr()) };
    }
}

fn check_len(function: &str, vrs: usize, values: usize) {
    assert_eq!(
        vrs, values,
        "{function}: {vrs} value references but {values} values"
    );
}

impl Instance {
    #[inline]
    fn api(&self) -> &Api {
        &self.fmu.shared.api
    }

    #[inline]
    fn c(&self) -> Component {
        self.component.as_ptr()
    }

    #[inline]
    fn status(&self, function: &'static str, raw: i32) -> Result<Status, FmiError> {
        let status = Status::from_raw(raw);
        if status.is_error() {
            Err(self.error(function, status))
        } else {
            Ok(status)
        }
    }

    #[cold]
    fn error(&self, function: &'static str, status: Status) -> FmiError {
        FmiError {
            instance: self.name.clone(),
            function,
            status,
            time: self.time,
            messages: self.sink.take_unreported(),
        }
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The FMU this instance belongs to.
    pub fn fmu(&self) -> &Fmu {
        &self.fmu
    }

    /// The FMU's model description.
    pub fn model_description(&self) -> &ModelDescription {
        &self.fmu.shared.md
    }

    /// All messages logged so far (the last 1000).
    pub fn log(&self) -> Vec<LogMessage> {
        self.sink.all()
    }

    /// Messages logged since the last reported error (at most 50), marking them reported.
    pub fn take_unreported_messages(&mut self) -> Vec<LogMessage> {
        self.sink.take_unreported()
    }

    /// Forgets logged messages.
    pub fn clear_log(&mut self) {
        self.sink.clear()
    }

    /// Sets the simulation time attached to errors from later calls (`do_step` sets it itself).
    pub fn set_error_time(&mut self, time: Option<f64>) {
        self.time = time;
    }

    /// `fmi2SetDebugLogging`; an empty `categories` means all categories.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<Status, Error> {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| {
                CString::new(*c).map_err(|_| Error::Invalid {
                    message: format!("category {c:?} has a NUL byte"),
                    location: None,
                })
            })
            .collect::<Result<_, _>>()?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let cats = if ptrs.is_empty() {
            ptr::null()
        } else {
            ptrs.as_ptr()
        };
        // SAFETY: `ptrs` holds `len` valid C strings that live across the call.
        let raw =
            unsafe { (self.api().set_debug_logging)(self.c(), i32::from(on), ptrs.len(), cats) };
        Ok(self.status("fmi2SetDebugLogging", raw)?)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<Status, FmiError> {
        // SAFETY: plain values.
        let raw = unsafe {
            (self.api().setup_experiment)(
                self.c(),
                i32::from(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start,
                i32::from(stop.is_some()),
                stop.unwrap_or(0.0),
            )
        };
        self.status("fmi2SetupExperiment", raw)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<Status, FmiError> {
        // SAFETY: component only.
        let raw = unsafe { (self.api().enter_initialization_mode)(self.c()) };
        self.status("fmi2EnterInitializationMode", raw)
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<Status, FmiError> {
        // SAFETY: component only.
        let raw = unsafe { (self.api().exit_initialization_mode)(self.c()) };
        self.status("fmi2ExitInitializationMode", raw)
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<Status, FmiError> {
        // SAFETY: component only.
        let raw = unsafe { (self.api().terminate)(self.c()) };
        self.status("fmi2Terminate", raw)
    }

    /// `fmi2Reset`.
    pub fn reset(&mut self) -> Result<Status, FmiError> {
        // SAFETY: component only.
        let raw = unsafe { (self.api().reset)(self.c()) };
        self.status("fmi2Reset", raw)
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint)`. Errors carry time `t`; errors of
    /// later calls carry `t + h` once the step succeeded.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64, no_set_prior: bool) -> Result<Status, FmiError> {
        self.time = Some(t);
        // SAFETY: plain values.
        let raw = unsafe { (self.api().do_step)(self.c(), t, h, i32::from(no_set_prior)) };
        let status = self.status("fmi2DoStep", raw)?;
        if status == Status::Ok || status == Status::Warning {
            // Later calls happen at the new communication point.
            self.time = Some(t + h);
        }
        Ok(status)
    }

    /// `fmi2CancelStep`.
    pub fn cancel_step(&mut self) -> Result<Status, FmiError> {
        // SAFETY: component only.
        let raw = unsafe { (self.api().cancel_step)(self.c()) };
        self.status("fmi2CancelStep", raw)
    }

    /// `fmi2GetReal`. Panics if the slices differ in length.
    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> Result<Status, FmiError> {
        check_len("fmi2GetReal", vrs.len(), values.len());
        // SAFETY: both buffers have `vrs.len()` elements.
        let raw = unsafe {
            (self.api().get_real)(self.c(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.status("fmi2GetReal", raw)
    }

    /// `fmi2SetReal`. Panics if the slices differ in length.
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> Result<Status, FmiError> {
        check_len("fmi2SetReal", vrs.len(), values.len());
        // SAFETY: both buffers have `vrs.len()` elements.
        let raw =
            unsafe { (self.api().set_real)(self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.status("fmi2SetReal", raw)
    }

    /// `fmi2GetInteger`. Panics if the slices differ in length.
    #[inline]
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<Status, FmiError> {
        check_len("fmi2GetInteger", vrs.len(), values.len());
        // SAFETY: both buffers have `vrs.len()` elements.
        let raw = unsafe {
            (self.api().get_integer)(self.c(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.status("fmi2GetInteger", raw)
    }

    /// `fmi2SetInteger`. Panics if the slices differ in length.
    #[inline]
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status, FmiError> {
        check_len("fmi2SetInteger", vrs.len(), values.len());
        // SAFETY: both buffers have `vrs.len()` elements.
        let raw =
            unsafe { (self.api().set_integer)(self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.status("fmi2SetInteger", raw)
    }

    /// `fmi2GetBoolean` with raw `fmi2Boolean` values (C `int`). Panics on a length mismatch.
    #[inline]
    pub fn get_boolean_raw(&mut self, vrs: &[u32], values: &mut [i32]) -> Result<Status, FmiError> {
        check_len("fmi2GetBoolean", vrs.len(), values.len());
        // SAFETY: both buffers have `vrs.len()` elements.
        let raw = unsafe {
            (self.api().get_boolean)(self.c(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.status("fmi2GetBoolean", raw)
    }

    /// `fmi2SetBoolean` with raw `fmi2Boolean` values. Panics on a length mismatch.
    #[inline]
    pub fn set_boolean_raw(&mut self, vrs: &[u32], values: &[i32]) -> Result<Status, FmiError> {
        check_len("fmi2SetBoolean", vrs.len(), values.len());
        // SAFETY: both buffers have `vrs.len()` elements.
        let raw =
            unsafe { (self.api().set_boolean)(self.c(), vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.status("fmi2SetBoolean", raw)
    }

    /// `fmi2GetBoolean` (any non-zero value is true). Panics on a length mismatch.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> Result<Status, FmiError> {
        check_len("fmi2GetBoolean", vrs.len(), values.len());
        let mut scratch = std::mem::take(&mut self.bool_scratch);
        scratch.clear();
        scratch.resize(vrs.len(), 0);
        let result = self.get_boolean_raw(vrs, &mut scratch);
        for (v, &r) in values.iter_mut().zip(&scratch) {
            *v = r != 0;
        }
        self.bool_scratch = scratch;
        result
    }

    /// `fmi2SetBoolean`. Panics on a length mismatch.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> Result<Status, FmiError> {
        check_len("fmi2SetBoolean", vrs.len(), values.len());
        let mut scratch = std::mem::take(&mut self.bool_scratch);
        scratch.clear();
        scratch.extend(values.iter().map(|&b| i32::from(b)));
        let result = self.set_boolean_raw(vrs, &scratch);
        self.bool_scratch = scratch;
        result
    }

    /// `fmi2GetString`; the strings are copied before the next FMI call.
    pub fn get_string(&mut self, vrs: &[u32]) -> Result<Vec<String>, FmiError> {
        let mut ptrs: Vec<*const c_char> = vec![ptr::null(); vrs.len()];
        // SAFETY: both buffers have `vrs.len()` elements.
        let raw = unsafe {
            (self.api().get_string)(self.c(), vrs.as_ptr(), vrs.len(), ptrs.as_mut_ptr())
        };
        self.status("fmi2GetString", raw)?;
        // SAFETY: on success the FMU filled NULL or NUL-terminated strings valid until the next call.
        Ok(ptrs.iter().map(|&p| unsafe { lossy(p) }).collect())
    }

    /// `fmi2SetString`. Panics on a length mismatch; strings with NUL bytes are rejected.
    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> Result<Status, Error> {
        check_len("fmi2SetString", vrs.len(), values.len());
        let owned: Vec<CString> = values
            .iter()
            .map(|s| {
                CString::new(*s).map_err(|_| Error::Invalid {
                    message: format!("string {s:?} has a NUL byte"),
                    location: None,
                })
            })
            .collect::<Result<_, _>>()?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `ptrs` holds `vrs.len()` C strings that live across the call.
        let raw =
            unsafe { (self.api().set_string)(self.c(), vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) };
        Ok(self.status("fmi2SetString", raw)?)
    }

    /// Looks a variable up by name, with close names in the error.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable, Error> {
        let md = &self.fmu.shared.md;
        md.variable(name).ok_or_else(|| Error::UnknownVariable {
            instance: self.name.clone(),
            name: name.to_owned(),
            suggestions: md
                .similar_names(name, 5)
                .into_iter()
                .map(str::to_owned)
                .collect(),
            location: None,
        })
    }

    /// Reads a variable by name.
    pub fn get_value(&mut self, name: &str) -> Result<Value, Error> {
        let var = self.variable(name)?;
        let vr = [var.value_reference];
        Ok(match var.var_type.access_type() {
            VarType::Real => {
                let mut v = [0.0];
                self.get_real(&vr, &mut v)?;
                Value::Real(v[0])
            }
            VarType::Integer => {
                let mut v = [0];
                self.get_integer(&vr, &mut v)?;
                Value::Integer(v[0])
            }
            VarType::Boolean => {
                let mut v = [0];
                self.get_boolean_raw(&vr, &mut v)?;
                Value::Boolean(v[0] != 0)
            }
            _ => Value::String(self.get_string(&vr)?.pop().unwrap_or_default()),
        })
    }

    /// Writes a variable by name. Integer values are accepted for Real variables; everything
    /// else must match the variable's type.
    pub fn set_value(&mut self, name: &str, value: impl Into<Value>) -> Result<Status, Error> {
        let value = value.into();
        let var = self.variable(name)?;
        let vr = [var.value_reference];
        let var_type = var.var_type;
        let mismatch = || Error::TypeMismatch {
            what: format!("{}.{name}", self.name),
            expected: var_type,
            found: value.type_name().to_owned(),
            location: None,
        };
        match (var_type.access_type(), &value) {
            (VarType::Real, Value::Real(v)) => Ok(self.set_real(&vr, &[*v])?),
            (VarType::Real, Value::Integer(v)) => Ok(self.set_real(&vr, &[f64::from(*v)])?),
            (VarType::Integer, Value::Integer(v)) => Ok(self.set_integer(&vr, &[*v])?),
            (VarType::Boolean, Value::Boolean(v)) => {
                Ok(self.set_boolean_raw(&vr, &[i32::from(*v)])?)
            }
            (VarType::String, Value::String(s)) => self.set_string(&vr, &[s.as_str()]),
            _ => Err(mismatch()),
        }
    }

    /// Reads a Real variable by name.
    pub fn get_real_by_name(&mut self, name: &str) -> Result<f64, Error> {
        self.typed_get(name, VarType::Real)
            .map(|v| v.as_f64().unwrap_or(f64::NAN))
    }

    /// Writes a Real variable by name.
    pub fn set_real_by_name(&mut self, name: &str, value: f64) -> Result<Status, Error> {
        self.set_value(name, value)
    }

    /// Reads an Integer (or Enumeration) variable by name.
    pub fn get_integer_by_name(&mut self, name: &str) -> Result<i32, Error> {
        match self.typed_get(name, VarType::Integer)? {
            Value::Integer(v) => Ok(v),
            _ => unreachable!("typed_get checked the type"),
        }
    }

    /// Writes an Integer (or Enumeration) variable by name.
    pub fn set_integer_by_name(&mut self, name: &str, value: i32) -> Result<Status, Error> {
        self.set_value(name, value)
    }

    /// Reads a Boolean variable by name.
    pub fn get_boolean_by_name(&mut self, name: &str) -> Result<bool, Error> {
        match self.typed_get(name, VarType::Boolean)? {
            Value::Boolean(v) => Ok(v),
            _ => unreachable!("typed_get checked the type"),
        }
    }

    /// Writes a Boolean variable by name.
    pub fn set_boolean_by_name(&mut self, name: &str, value: bool) -> Result<Status, Error> {
        self.set_value(name, value)
    }

    /// Reads a String variable by name.
    pub fn get_string_by_name(&mut self, name: &str) -> Result<String, Error> {
        match self.typed_get(name, VarType::String)? {
            Value::String(v) => Ok(v),
            _ => unreachable!("typed_get checked the type"),
        }
    }

    /// Writes a String variable by name.
    pub fn set_string_by_name(&mut self, name: &str, value: &str) -> Result<Status, Error> {
        self.set_value(name, value)
    }

    fn typed_get(&mut self, name: &str, expected: VarType) -> Result<Value, Error> {
        let var = self.variable(name)?;
        if var.var_type.access_type() != expected {
            return Err(Error::TypeMismatch {
                what: format!("{}.{name}", self.name),
                expected,
                found: var.var_type.to_string(),
                location: None,
            });
        }
        self.get_value(name)
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, FmiError> {
        let mut p: FmuStatePtr = ptr::null_mut();
        // SAFETY: a NULL *state asks the FMU to allocate a new one.
        let raw = unsafe { (self.api().get_fmu_state)(self.c(), &mut p) };
        self.status("fmi2GetFMUstate", raw)?;
        self.states.push(p);
        Ok(FmuState {
            ptr: p,
            owner: self.id,
        })
    }

    /// `fmi2GetFMUstate` overwriting an existing state.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<Status, FmiError> {
        self.check_owner(state, "fmi2GetFMUstate")?;
        let old = state.ptr;
        // SAFETY: the pointer came from this component.
        let raw = unsafe { (self.api().get_fmu_state)(self.c(), &mut state.ptr) };
        if let Some(slot) = self.states.iter_mut().find(|p| **p == old) {
            *slot = state.ptr;
        }
        self.status("fmi2GetFMUstate", raw)
    }

    /// `fmi2SetFMUstate`.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<Status, FmiError> {
        self.check_owner(state, "fmi2SetFMUstate")?;
        // SAFETY: the pointer came from this component and was not freed (owner and list check).
        let raw = unsafe { (self.api().set_fmu_state)(self.c(), state.ptr) };
        self.status("fmi2SetFMUstate", raw)
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<Status, FmiError> {
        self.check_owner(&state, "fmi2FreeFMUstate")?;
        self.states.retain(|p| *p != state.ptr);
        let mut p = state.ptr;
        // SAFETY: the pointer came from this component and is freed once (removed from the list).
        let raw = unsafe { (self.api().free_fmu_state)(self.c(), &mut p) };
        self.status("fmi2FreeFMUstate", raw)
    }

    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, FmiError> {
        self.check_owner(state, "fmi2SerializeFMUstate")?;
        let mut size = 0usize;
        // SAFETY: the pointer came from this component.
        let raw = unsafe { (self.api().serialized_fmu_state_size)(self.c(), state.ptr, &mut size) };
        self.status("fmi2SerializedFMUstateSize", raw)?;
        let mut bytes = vec![0u8; size];
        // SAFETY: the buffer has `size` bytes.
        let raw = unsafe {
            (self.api().serialize_fmu_state)(self.c(), state.ptr, bytes.as_mut_ptr(), size)
        };
        self.status("fmi2SerializeFMUstate", raw)?;
        Ok(bytes)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, FmiError> {
        let mut p: FmuStatePtr = ptr::null_mut();
        // SAFETY: the buffer has `bytes.len()` bytes; a NULL *state asks for a new state.
        let raw = unsafe {
            (self.api().deserialize_fmu_state)(self.c(), bytes.as_ptr(), bytes.len(), &mut p)
        };
        self.status("fmi2DeSerializeFMUstate", raw)?;
        self.states.push(p);
        Ok(FmuState {
            ptr: p,
            owner: self.id,
        })
    }

    fn check_owner(&self, state: &FmuState, function: &'static str) -> Result<(), FmiError> {
        if state.owner == self.id && self.states.contains(&state.ptr) {
            Ok(())
        } else {
            Err(FmiError {
                instance: self.name.clone(),
                function,
                status: Status::Error,
                time: self.time,
                messages: vec![LogMessage {
                    instance: self.name.clone(),
                    status: Status::Error,
                    category: "master".into(),
                    message: "the FMU state belongs to another instance or was freed".into(),
                }],
            })
        }
    }

    /// `fmi2GetDirectionalDerivative`. Panics on length mismatches.
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<Status, FmiError> {
        check_len("fmi2GetDirectionalDerivative", knowns.len(), dv_known.len());
        check_len(
            "fmi2GetDirectionalDerivative",
            unknowns.len(),
            dv_unknown.len(),
        );
        // SAFETY: every buffer has the length passed with it.
        let raw = unsafe {
            (self.api().get_directional_derivative)(
                self.c(),
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                dv_known.as_ptr(),
                dv_unknown.as_mut_ptr(),
            )
        };
        self.status("fmi2GetDirectionalDerivative", raw)
    }

    /// `fmi2SetRealInputDerivatives`. Panics on length mismatches.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> Result<Status, FmiError> {
        check_len("fmi2SetRealInputDerivatives", vrs.len(), orders.len());
        check_len("fmi2SetRealInputDerivatives", vrs.len(), values.len());
        // SAFETY: every buffer has `vrs.len()` elements.
        let raw = unsafe {
            (self.api().set_real_input_derivatives)(
                self.c(),
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        };
        self.status("fmi2SetRealInputDerivatives", raw)
    }

    /// `fmi2GetRealOutputDerivatives`. Panics on length mismatches.
    pub fn get_real_output_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<Status, FmiError> {
        check_len("fmi2GetRealOutputDerivatives", vrs.len(), orders.len());
        check_len("fmi2GetRealOutputDerivatives", vrs.len(), values.len());
        // SAFETY: every buffer has `vrs.len()` elements.
        let raw = unsafe {
            (self.api().get_real_output_derivatives)(
                self.c(),
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_mut_ptr(),
            )
        };
        self.status("fmi2GetRealOutputDerivatives", raw)
    }

    /// `fmi2GetStatus`: the returned value is the queried status.
    pub fn get_status(&mut self, kind: StatusKind) -> Result<Status, FmiError> {
        let mut v = 0;
        // SAFETY: out-pointer to a local.
        let raw = unsafe { (self.api().get_status)(self.c(), kind as i32, &mut v) };
        self.status("fmi2GetStatus", raw)?;
        Ok(Status::from_raw(v))
    }

    /// `fmi2GetRealStatus`.
    pub fn get_real_status(&mut self, kind: StatusKind) -> Result<f64, FmiError> {
        let mut v = 0.0;
        // SAFETY: out-pointer to a local.
        let raw = unsafe { (self.api().get_real_status)(self.c(), kind as i32, &mut v) };
        self.status("fmi2GetRealStatus", raw)?;
        Ok(v)
    }

    /// `fmi2GetIntegerStatus`.
    pub fn get_integer_status(&mut self, kind: StatusKind) -> Result<i32, FmiError> {
        let mut v = 0;
        // SAFETY: out-pointer to a local.
        let raw = unsafe { (self.api().get_integer_status)(self.c(), kind as i32, &mut v) };
        self.status("fmi2GetIntegerStatus", raw)?;
        Ok(v)
    }

    /// `fmi2GetBooleanStatus`.
    pub fn get_boolean_status(&mut self, kind: StatusKind) -> Result<bool, FmiError> {
        let mut v = 0;
        // SAFETY: out-pointer to a local.
        let raw = unsafe { (self.api().get_boolean_status)(self.c(), kind as i32, &mut v) };
        self.status("fmi2GetBooleanStatus", raw)?;
        Ok(v != 0)
    }

    /// `fmi2GetStringStatus`.
    pub fn get_string_status(&mut self, kind: StatusKind) -> Result<String, FmiError> {
        let mut p: *const c_char = ptr::null();
        // SAFETY: out-pointer to a local.
        let raw = unsafe { (self.api().get_string_status)(self.c(), kind as i32, &mut p) };
        self.status("fmi2GetStringStatus", raw)?;
        // SAFETY: on success NULL or a NUL-terminated string.
        Ok(unsafe { lossy(p) })
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`.
    pub fn last_successful_time(&mut self) -> Result<f64, FmiError> {
        self.get_real_status(StatusKind::LastSuccessfulTime)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`.
    pub fn terminated(&mut self) -> Result<bool, FmiError> {
        self.get_boolean_status(StatusKind::Terminated)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn symbol_table_has_34_unique_names() {
        let mut names = FMI2_CS_SYMBOLS.to_vec();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), 34);
        assert!(names.contains(&"fmi2DoStep") && names.contains(&"fmi2GetStringStatus"));
    }

    #[test]
    fn file_uri_percent_encodes() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/résumé")),
            "file:///tmp/a%20b/r%C3%A9sum%C3%A9"
        );
    }

    #[test]
    fn logger_shim_formats_and_routes_to_the_sink() {
        let sink = LogSink {
            echo: false,
            inner: Mutex::new(SinkInner::default()),
        };
        let env = &sink as *const LogSink as *mut c_void;
        // SAFETY: calling the C shim the way an FMU would, with a matching format.
        unsafe {
            master_fmi2_logger(
                env,
                c"inst".as_ptr(),
                3,
                c"logStatusError".as_ptr(),
                c"x=%d %s %.2f".as_ptr(),
                42i32,
                c"ok".as_ptr(),
                1.5f64,
            );
            master_fmi2_logger(
                env,
                c"inst".as_ptr(),
                0,
                c"cat".as_ptr(),
                c"%s".as_ptr(),
                c"100% %n literal".as_ptr(),
            );
        }
        let long = "y".repeat(5000);
        let c_long = CString::new(long.clone()).unwrap();
        // SAFETY: as above; exercises the heap path of the shim.
        unsafe {
            master_fmi2_logger(
                env,
                ptr::null(),
                1,
                ptr::null(),
                c"%s".as_ptr(),
                c_long.as_ptr(),
            )
        };
        let all = sink.all();
        assert_eq!(all[0].message, "x=42 ok 1.50");
        assert_eq!(all[0].status, Status::Error);
        assert_eq!(all[0].category, "logStatusError");
        assert_eq!(all[1].message, "100% %n literal");
        assert_eq!(all[2].message, long);
        assert_eq!(all[2].instance, "");
        assert_eq!(sink.take_unreported().len(), 3);
        assert!(sink.take_unreported().is_empty());
    }
}
