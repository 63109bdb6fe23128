//! The errors before the loop runs.

use std::fmt;
use std::path::PathBuf;

/// Errors before the loop runs: bad input, missing or unreadable FMUs.
#[derive(Debug)]
pub enum Error {
    /// The scenario file is malformed.
    Scenario(String),
    /// A parameter does not exist or has the wrong type.
    Parameter(String),
    /// An FMU cannot be loaded or does not have what the loop needs.
    Fmu { path: PathBuf, msg: String },
    /// A file cannot be read or written.
    Io {
        path: PathBuf,
        what: String,
        source: std::io::Error,
    },
}

impl Error {
    /// The message without its kind.
    pub fn message(&self) -> String {
        match self {
            Error::Scenario(m) | Error::Parameter(m) => m.clone(),
            Error::Fmu { path, msg } => format!("{}: {msg}", path.display()),
            Error::Io { path, what, source } => format!("{what} {}: {source}", path.display()),
        }
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Scenario(m) => write!(f, "scenario: {m}"),
            Error::Parameter(m) => write!(f, "parameter: {m}"),
            Error::Fmu { .. } | Error::Io { .. } => write!(f, "{}", self.message()),
        }
    }
}

impl std::error::Error for Error {}
