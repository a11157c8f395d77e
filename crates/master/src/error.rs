//! Error types. Every error names the file, instance, variable or FMI function involved.
#![forbid(unsafe_code)]

use std::fmt;
use std::path::PathBuf;

use crate::fmu::{LogMessage, Status};
use crate::model_description::VarType;

/// Where in a scenario file something was written.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Location {
    /// The scenario file.
    pub file: PathBuf,
    /// 1-based line, when known.
    pub line: Option<usize>,
    /// Dotted field path, e.g. `connection[2].from`.
    pub field: String,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if !self.field.is_empty() {
            write!(f, " ({})", self.field)?;
        }
        Ok(())
    }
}

/// An FMI function returned `fmi2Error`/`fmi2Fatal` (or a status the caller did not accept).
#[derive(Debug, Clone, PartialEq)]
pub struct FmiError {
    /// Instance name.
    pub instance: String,
    /// FMI function, e.g. `fmi2DoStep`.
    pub function: &'static str,
    /// The status returned.
    pub status: Status,
    /// Simulation time of the call, when the caller knows it.
    pub time: Option<f64>,
    /// Messages the FMU logged since the previous reported error (most recent last).
    pub messages: Vec<LogMessage>,
}

impl fmt::Display for FmiError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} returned {} for instance \"{}\"",
            self.function, self.status, self.instance
        )?;
        if let Some(t) = self.time {
            write!(f, " at t = {t} s")?;
        }
        if self.messages.is_empty() {
            write!(f, " (the FMU logged nothing)")?;
        } else {
            write!(f, "; FMU log:")?;
            for m in &self.messages {
                write!(f, "\n  [{}] {}: {}", m.status, m.category, m.message)?;
            }
        }
        Ok(())
    }
}

impl std::error::Error for FmiError {}

/// The error type of this crate.
#[derive(Debug)]
pub enum Error {
    /// Reading or writing a file failed.
    Io {
        /// The file or directory.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// A file named in a scenario (or passed in) does not exist.
    MissingFile {
        /// What the file is for, e.g. `FMU "mass"`.
        what: String,
        /// The path as written.
        path: PathBuf,
        /// Every location that was tried.
        tried: Vec<PathBuf>,
        /// Where it was written, if in a scenario.
        location: Option<Location>,
    },
    /// The scenario file is malformed (syntax, unknown or missing field, bad value, bad expression).
    Scenario {
        /// Where.
        location: Location,
        /// What is wrong.
        message: String,
    },
    /// A `.fmu` or its `modelDescription.xml` is invalid or unsupported.
    InvalidFmu {
        /// The FMU file or directory.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The shared library could not be loaded or lacks FMI symbols.
    Load {
        /// The shared library.
        path: PathBuf,
        /// What went wrong (lists every missing symbol).
        message: String,
    },
    /// No instance with that name in the scenario.
    UnknownInstance {
        /// The name as written.
        name: String,
        /// Instance names that exist.
        known: Vec<String>,
        /// Where it was written.
        location: Option<Location>,
    },
    /// No variable with that name in the FMU.
    UnknownVariable {
        /// Instance name.
        instance: String,
        /// Variable name as written.
        name: String,
        /// Close names in that FMU.
        suggestions: Vec<String>,
        /// Where it was written.
        location: Option<Location>,
    },
    /// Connected or assigned values have different types.
    TypeMismatch {
        /// What is being connected or assigned (e.g. `spring.F -> mass.F`).
        what: String,
        /// Expected type.
        expected: VarType,
        /// Actual type (or the TOML type of a parameter value).
        found: String,
        /// Where it was written.
        location: Option<Location>,
    },
    /// Connected variables have different units.
    UnitMismatch {
        /// `from -> to`.
        what: String,
        /// Unit of the source and its base-unit definition.
        from_unit: String,
        /// Unit of the destination and its base-unit definition.
        to_unit: String,
        /// Where it was written.
        location: Option<Location>,
    },
    /// A connection or setting is not allowed (e.g. `to` is not an input).
    Invalid {
        /// What is wrong.
        message: String,
        /// Where it was written.
        location: Option<Location>,
    },
    /// An FMI call failed.
    Fmi(FmiError),
}

fn loc_suffix(f: &mut fmt::Formatter<'_>, location: &Option<Location>) -> fmt::Result {
    match location {
        Some(l) => write!(f, " [at {l}]"),
        None => Ok(()),
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io { path, source } => write!(f, "{}: {source}", path.display()),
            Error::MissingFile {
                what,
                path,
                tried,
                location,
            } => {
                write!(f, "{what}: file \"{}\" not found (tried", path.display())?;
                for (i, t) in tried.iter().enumerate() {
                    write!(f, "{}{}", if i == 0 { " " } else { ", " }, t.display())?;
                }
                write!(f, ")")?;
                loc_suffix(f, location)
            }
            Error::Scenario { location, message } => write!(f, "{location}: {message}"),
            Error::InvalidFmu { path, message } => {
                write!(f, "invalid FMU {}: {message}", path.display())
            }
            Error::Load { path, message } => write!(f, "cannot load {}: {message}", path.display()),
            Error::UnknownInstance {
                name,
                known,
                location,
            } => {
                write!(
                    f,
                    "unknown FMU instance \"{name}\"; the scenario has: {}",
                    known.join(", ")
                )?;
                loc_suffix(f, location)
            }
            Error::UnknownVariable {
                instance,
                name,
                suggestions,
                location,
            } => {
                write!(f, "instance \"{instance}\" has no variable \"{name}\"")?;
                if suggestions.is_empty() {
                    write!(f, " (no similar names)")?;
                } else {
                    write!(f, "; did you mean: {}?", suggestions.join(", "))?;
                }
                loc_suffix(f, location)
            }
            Error::TypeMismatch {
                what,
                expected,
                found,
                location,
            } => {
                write!(
                    f,
                    "type mismatch for {what}: expected {expected}, found {found}"
                )?;
                loc_suffix(f, location)
            }
            Error::UnitMismatch {
                what,
                from_unit,
                to_unit,
                location,
            } => {
                write!(f, "unit mismatch for {what}: {from_unit} vs {to_unit}")?;
                loc_suffix(f, location)
            }
            Error::Invalid { message, location } => {
                write!(f, "{message}")?;
                loc_suffix(f, location)
            }
            Error::Fmi(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Io { source, .. } => Some(source),
            Error::Fmi(e) => Some(e),
            _ => None,
        }
    }
}

impl From<FmiError> for Error {
    fn from(e: FmiError) -> Self {
        Error::Fmi(e)
    }
}

pub(crate) fn io_err(path: impl Into<PathBuf>) -> impl FnOnce(std::io::Error) -> Error {
    let path = path.into();
    move |source| Error::Io { path, source }
}
