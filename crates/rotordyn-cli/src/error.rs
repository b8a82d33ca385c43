//! CLI error: a message and an exit code class.
//!
//! Exit codes (documented in the README): 0 success, 1 runtime or numerical
//! failure (divergence, Newton failure, I/O), 2 bad input (model file, flags,
//! signal file).

use crate::diagnostic::SourceSnippet;
use std::fmt;

/// Which exit code an error maps to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// Bad input: exit code 2.
    Input,
    /// Runtime or numerical failure: exit code 1.
    Runtime,
}

/// An error to show the user: one line (or a short block) and its exit class,
/// with the offending source line when the input had a position.
#[derive(Debug)]
pub struct CliError {
    /// Exit class.
    pub kind: ErrorKind,
    /// Human-readable message, already naming file/field/range.
    pub message: String,
    /// Source snippet shown under the message (model files with a position).
    pub snippet: Option<Box<SourceSnippet>>,
}

impl CliError {
    /// Bad-input error (exit code 2).
    pub fn input(message: impl Into<String>) -> Self {
        CliError {
            kind: ErrorKind::Input,
            message: message.into(),
            snippet: None,
        }
    }

    /// Runtime error (exit code 1).
    pub fn runtime(message: impl Into<String>) -> Self {
        CliError {
            kind: ErrorKind::Runtime,
            message: message.into(),
            snippet: None,
        }
    }

    /// Bad input from a model text: the one-line message, and the snippet
    /// of `text` when the error has a position in it.
    pub fn model(e: &rotordyn_model::ModelError, text: &str) -> Self {
        CliError {
            snippet: SourceSnippet::of_model_error(e, text).map(Box::new),
            ..CliError::input(e.to_string())
        }
    }

    /// The whole report for stderr: `error: <message>` and, when there is
    /// one, the source snippet below it (`color`: with ANSI styles).
    pub fn report(&self, color: bool) -> String {
        let mut out = format!("error: {}\n", self.message);
        if let Some(s) = &self.snippet {
            out.push_str(&crate::diagnostic::render(s, color));
        }
        out
    }

    /// Process exit code for this error.
    pub fn exit_code(&self) -> i32 {
        match self.kind {
            ErrorKind::Input => 2,
            ErrorKind::Runtime => 1,
        }
    }
}

impl fmt::Display for CliError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for CliError {}

impl From<rotordyn_io::IoError> for CliError {
    fn from(e: rotordyn_io::IoError) -> Self {
        match e {
            // an --out that may not be replaced is a bad flag, not a failure
            rotordyn_io::IoError::Refused { .. } => CliError::input(e.to_string()),
            _ => CliError::runtime(e.to_string()),
        }
    }
}

impl From<rotordyn_study::Error> for CliError {
    fn from(e: rotordyn_study::Error) -> Self {
        use rotordyn_study::{Error, ErrorKind};
        match &e {
            // a model error shows the offending line of its text
            Error::Model { error, text } => CliError::model(error, text),
            _ => match e.kind() {
                ErrorKind::Input => CliError::input(e.to_string()),
                ErrorKind::Runtime => CliError::runtime(e.to_string()),
            },
        }
    }
}

/// Result alias for CLI code.
pub type CliResult<T> = Result<T, CliError>;
