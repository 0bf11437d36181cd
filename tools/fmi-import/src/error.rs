//! The importer's one error type, the FMI status codes as a Rust enum and a
//! message the FMU logged.
//!
//! Every variant says which thing went wrong and where: the file, the
//! variable, the symbol, or the FMI function and instance together with
//! what the FMU logged during the failing call.

use std::fmt;
use std::path::PathBuf;

use modeldesc::{Causality, Variability};

use crate::variable::BaseType;

/// `fmi2Status`, with room for a code outside the standard's range (a
/// broken FMU can return anything).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
    Pending,
    /// A code no FMI 2.0 status has.
    Invalid(i32),
}

impl Status {
    pub fn from_code(code: i32) -> Status {
        match code {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            other => Status::Invalid(other),
        }
    }

    /// Whether a call that returned this status succeeded (`fmi2OK`, `fmi2Warning`).
    pub fn is_success(self) -> bool {
        matches!(self, Status::Ok | Status::Warning)
    }

    /// The level a log message of this status goes out at.
    pub(crate) fn log_level(self) -> log::Level {
        match self {
            Status::Ok | Status::Pending => log::Level::Info,
            Status::Warning | Status::Discard => log::Level::Warn,
            Status::Error | Status::Fatal | Status::Invalid(_) => log::Level::Error,
        }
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
            Status::Invalid(code) => write!(f, "status {code} (not an fmi2Status)"),
        }
    }
}

/// One message an FMU passed to the host's logger.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Message {
    pub status: Status,
    pub category: String,
    pub text: String,
}

impl fmt::Display for Message {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.category.is_empty() {
            write!(f, "{}", self.text)
        } else {
            write!(f, "[{}] {}", self.category, self.text)
        }
    }
}

/// The messages as ": first; second", or nothing when there are none.
struct Messages<'a>(&'a [Message]);

impl fmt::Display for Messages<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, message) in self.0.iter().enumerate() {
            f.write_str(if i == 0 { ": " } else { "; " })?;
            write!(f, "{message}")?;
        }
        Ok(())
    }
}

/// Everything that can go wrong opening or running an FMU.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Reading or unpacking a file failed.
    #[error("{}: {source}", .path.display())]
    Io { path: PathBuf, source: std::io::Error },

    /// The `.fmu` file is not a zip archive (or a damaged one).
    #[error("{} is not an FMU: not a readable zip archive ({source})", .path.display())]
    NotAZip { path: PathBuf, source: zip::result::ZipError },

    /// The archive or folder has no `modelDescription.xml` at its root.
    #[error("{} is not an FMU: it has no modelDescription.xml at its root", .path.display())]
    NoModelDescription { path: PathBuf },

    /// `modelDescription.xml` could not be read as an FMI 2.0 model description.
    #[error("{}: modelDescription.xml: {source}", .path.display())]
    ModelDescription { path: PathBuf, source: modeldesc::Error },

    /// The FMU does not implement Co-Simulation.
    #[error("{} has no CoSimulation element: model {model} is not a Co-Simulation FMU", .path.display())]
    NoCoSimulation { path: PathBuf, model: String },

    /// The `modelIdentifier` is not a plain file name, so it cannot name a binary in the FMU.
    #[error("{}: modelIdentifier \"{identifier}\" is not a plain file name", .path.display())]
    InvalidModelIdentifier { path: PathBuf, identifier: String },

    /// The FMU has no binary for this platform.
    #[error("{} has no binary for this platform: {} is missing", .path.display(), .binary.display())]
    MissingBinary {
        path: PathBuf,
        /// The binary looked for, relative to the FMU's root.
        binary: PathBuf,
    },

    /// The dynamic loader refused the binary.
    #[error("{}: cannot load {}: {source}", .path.display(), .library.display())]
    LoadLibrary { path: PathBuf, library: PathBuf, source: libloading::Error },

    /// The binary does not export a function the importer needs.
    #[error("{}: {} does not export {symbol}", .path.display(), .library.display())]
    MissingSymbol { path: PathBuf, library: PathBuf, symbol: &'static str },

    /// The binary is built for other FMI C types or another FMI version.
    #[error("{}: {} is incompatible: {what}", .path.display(), .library.display())]
    Incompatible { path: PathBuf, library: PathBuf, what: String },

    /// `fmi2Instantiate` returned NULL.
    #[error("fmi2Instantiate refused instance \"{instance}\" of {model}{}", Messages(.messages))]
    Instantiation { instance: String, model: String, messages: Vec<Message> },

    /// No variable of this name in the model description.
    #[error("{model} has no variable \"{name}\"")]
    UnknownVariable { name: String, model: String },

    /// The variable exists but has another type than the call is for.
    #[error("\"{name}\" is a {found} variable, not {expected}")]
    WrongType { name: String, expected: BaseType, found: &'static str },

    /// The variable's causality and variability do not allow the operation now.
    #[error("cannot set \"{name}\": it is a {variability} {causality} variable, and {allowed}")]
    NotSettable {
        name: String,
        causality: Causality,
        variability: Variability,
        /// What can be set in the instance's current state.
        allowed: &'static str,
    },

    /// An FMI function returned `fmi2Discard`, `fmi2Error`, `fmi2Fatal`,
    /// `fmi2Pending` (the importer makes no asynchronous calls) or a code
    /// outside the standard.
    #[error("{function} on instance \"{instance}\" returned {status}{}", Messages(.messages))]
    Fmu { function: &'static str, status: Status, instance: String, messages: Vec<Message> },

    /// A call was not made because an earlier call on the same FMU returned
    /// `fmi2Fatal`, after which FMI 2.0 allows no call on any of its instances.
    #[error("{function} not called on instance \"{instance}\": an earlier call on this FMU returned fmi2Fatal")]
    AfterFatal { function: &'static str, instance: String },

    /// The slices of value references and values differ in length.
    #[error("{function}: {value_references} value references but {values} values")]
    LengthMismatch { function: &'static str, value_references: usize, values: usize },

    /// A string to pass to the FMU contains a NUL character.
    #[error("{what} contains a NUL character, which a C string cannot hold")]
    NulInString { what: String },
}

impl Error {
    /// The FMI status, for errors that an FMU call returned.
    pub fn status(&self) -> Option<Status> {
        match self {
            Error::Fmu { status, .. } => Some(*status),
            _ => None,
        }
    }

    /// What the FMU logged during the call that failed (empty for errors
    /// that are not the FMU's).
    pub fn messages(&self) -> &[Message] {
        match self {
            Error::Fmu { messages, .. } | Error::Instantiation { messages, .. } => messages,
            _ => &[],
        }
    }
}
