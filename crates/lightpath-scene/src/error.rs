//! Load errors: one line each, `file:line:column: message`, with a fault kind.

use std::fmt;
use std::path::{Path, PathBuf};

/// Where in which file a problem was found. `line` and `column` are 1-based; 0 means the
/// position inside the file is unknown (the message then starts with just `file:`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Location {
    /// The file (as given to the loader, or as resolved for included and mesh files).
    pub file: PathBuf,
    /// 1-based line, 0 when unknown.
    pub line: u32,
    /// 1-based column, 0 when unknown.
    pub column: u32,
}

impl Location {
    /// A position in a file.
    pub fn new(file: impl Into<PathBuf>, line: u32, column: u32) -> Location {
        Location { file: file.into(), line, column }
    }
    /// A whole file, no position.
    pub fn file(file: impl Into<PathBuf>) -> Location {
        Location { file: file.into(), line: 0, column: 0 }
    }
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file.display())?;
        if self.line > 0 {
            write!(f, ":{}", self.line)?;
            if self.column > 0 {
                write!(f, ":{}", self.column)?;
            }
        }
        Ok(())
    }
}

/// What went wrong.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// A file is missing or unreadable.
    Io,
    /// Malformed XML, OBJ or PLY syntax.
    Parse,
    /// A value is wrong: bad number, unknown parameter, missing reference, NaN vertex, …
    Invalid,
    /// Valid Mitsuba input that lightpath does not support (plugin type, texture, …).
    Unsupported,
}

fn prefix(location: &Option<Location>) -> String {
    match location {
        Some(l) => format!("{l}: "),
        None => String::new(),
    }
}

/// A scene that could not be loaded. Displays as one line: `file:line:col: message`.
#[derive(Clone, Debug, thiserror::Error)]
#[error("{}{}", prefix(.location), .message)]
pub struct LoadError {
    /// The fault kind.
    pub kind: ErrorKind,
    /// Where, when known.
    pub location: Option<Location>,
    /// What, without the location prefix.
    pub message: String,
}

impl LoadError {
    /// A new error.
    pub fn new(kind: ErrorKind, location: Option<Location>, message: impl Into<String>) -> LoadError {
        LoadError { kind, location, message: message.into() }
    }
    pub(crate) fn io(location: Option<Location>, path: &Path, err: &std::io::Error) -> LoadError {
        LoadError::new(ErrorKind::Io, location, format!("cannot read \"{}\": {err}", path.display()))
    }
    pub(crate) fn parse(location: Location, message: impl Into<String>) -> LoadError {
        LoadError::new(ErrorKind::Parse, Some(location), message)
    }
    pub(crate) fn invalid(location: &Location, message: impl Into<String>) -> LoadError {
        LoadError::new(ErrorKind::Invalid, Some(location.clone()), message)
    }
    pub(crate) fn unsupported(location: &Location, message: impl Into<String>) -> LoadError {
        LoadError::new(ErrorKind::Unsupported, Some(location.clone()), message)
    }
    /// Appends context (e.g. which XML element referenced a mesh file).
    pub(crate) fn context(mut self, text: impl fmt::Display) -> LoadError {
        self.message = format!("{} ({text})", self.message);
        self
    }
}

/// Result alias.
pub type Result<T> = std::result::Result<T, LoadError>;
