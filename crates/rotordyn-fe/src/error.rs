//! The assembly layer's error type.

use rotordyn_model::ModelError;
use thiserror::Error;

/// Errors from assembling a model into a [`crate::RotorSystem`].
#[derive(Debug, Error, Clone, PartialEq)]
pub enum FeError {
    /// The model failed validation (the message names field, rule and value).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// A model item could not be resolved although validation passed
    /// (an internal inconsistency; please report).
    #[error("{item}: {message}")]
    Unresolved {
        /// Field path of the item, e.g. `disks[0]`.
        item: String,
        /// What could not be resolved.
        message: String,
    },
    /// An assembled matrix holds a non-finite entry (overflowing input).
    #[error(
        "matrix {matrix}: non-finite entry {value} at ({row}, {col}) = ({row_dof}, {col_dof})"
    )]
    NonFinite {
        /// `M`, `C`, `K` or `G`.
        matrix: &'static str,
        /// Row index.
        row: usize,
        /// Column index.
        col: usize,
        /// Row DOF name.
        row_dof: String,
        /// Column DOF name.
        col_dof: String,
        /// The entry.
        value: f64,
    },
}
