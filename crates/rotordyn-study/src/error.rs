//! The one error type of the study layer.
//!
//! Every failure on the way from a model file to a verdict is an
//! [`Error`]: bad input (a model file, an override, a run size, an
//! observation; the CLI exits with code 2 on these), or a failure on the
//! way (a solver stop, the linear steady start, an output; exit code 1).
//! The lower layers' errors are kept as sources, with the context that
//! names what was being done; the messages are the ones the `rotordyn`
//! program prints.

use crate::run::{CaseOutcome, SolverFailure};

/// Whether an error is the input's fault or a failure on the way.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// Bad input: a model file, a flag or an argument out of range.
    Input,
    /// A runtime or numerical failure (solver, I/O).
    Runtime,
}

/// Why a study step failed.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Bad input; the message names the file or argument, the field and
    /// the allowed range.
    #[error("{0}")]
    Input(String),
    /// A runtime failure described by the study layer itself.
    #[error("{0}")]
    Runtime(String),
    /// A model text the model layer rejected (parse, validation, an
    /// override); `text` is the model's TOML, so a caller can show the
    /// offending line (the error's location names file, line and key).
    #[error("{error}")]
    Model {
        /// The model layer's error.
        #[source]
        error: rotordyn_model::ModelError,
        /// The model text the error's location points into.
        text: String,
    },
    /// The finite-element assembly of a valid model failed.
    #[error("{source_name}: {error}")]
    Assembly {
        /// Model display name (file path or `preset:NAME`).
        source_name: String,
        /// The assembly's error.
        #[source]
        error: rotordyn_fe::FeError,
    },
    /// A linear analysis a case needs failed (the linear steady start).
    #[error("{context}: {error}")]
    Linear {
        /// What the analysis was for.
        context: &'static str,
        /// The linear layer's error.
        #[source]
        error: rotordyn_linear::LinearError,
    },
    /// The modal reduction's size could not be computed for `--modes`.
    #[error("{0}")]
    Reduction(#[source] rotordyn_transient::TransientError),
    /// A transient run stopped (Newton failure, a singular step matrix);
    /// `partial` holds the outcome computed before it (the Δt run, when a
    /// certificate run failed).
    #[error("{}", failure.line(*speed_rpm))]
    Solver {
        /// What failed and what to change.
        failure: SolverFailure,
        /// Speed of the case (rpm).
        speed_rpm: f64,
        /// The outcome without the failed check, when the case's own run
        /// finished.
        partial: Option<Box<CaseOutcome>>,
    },
    /// Writing an output failed (or an output folder may not be replaced).
    #[error(transparent)]
    Io(#[from] rotordyn_io::IoError),
}

impl Error {
    /// Bad-input error.
    pub fn input(message: impl Into<String>) -> Error {
        Error::Input(message.into())
    }

    /// Runtime error.
    pub fn runtime(message: impl Into<String>) -> Error {
        Error::Runtime(message.into())
    }

    /// Whether the input is at fault (the CLI's exit code 2) or the run.
    pub fn kind(&self) -> ErrorKind {
        match self {
            Error::Input(_)
            | Error::Model { .. }
            | Error::Assembly { .. }
            | Error::Reduction(_)
            | Error::Io(rotordyn_io::IoError::Refused { .. }) => ErrorKind::Input,
            Error::Runtime(_) | Error::Linear { .. } | Error::Solver { .. } | Error::Io(_) => {
                ErrorKind::Runtime
            }
        }
    }
}

/// Result alias of the study layer.
pub type Result<T> = std::result::Result<T, Error>;
