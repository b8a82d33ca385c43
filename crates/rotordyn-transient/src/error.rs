//! The crate's error type. Every variant carries the context needed to act on
//! it (field and allowed range, time and element, residual).

use thiserror::Error;

/// Errors of the transient solver.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum TransientError {
    /// A setting is outside its allowed range.
    #[error("setting `{field}` = {value} is invalid (allowed: {allowed})")]
    InvalidSetting {
        /// Field name in [`crate::TransientSettings`].
        field: &'static str,
        /// Offending value, formatted.
        value: String,
        /// Allowed range, in words.
        allowed: &'static str,
    },
    /// A nonlinear element specification is invalid.
    #[error("element `{element}`: `{field}` = {value} is invalid (allowed: {allowed})")]
    InvalidElement {
        /// Element name.
        element: String,
        /// Parameter name.
        field: &'static str,
        /// Offending value, formatted.
        value: String,
        /// Allowed range, in words.
        allowed: &'static str,
    },
    /// A DOF index does not exist in the system.
    #[error("{what}: DOF index {index} out of range (system has {n} DOFs)")]
    DofOutOfRange {
        /// What referred to the DOF.
        what: String,
        /// Offending index.
        index: usize,
        /// Number of DOFs.
        n: usize,
    },
    /// Matrix or vector sizes do not agree.
    #[error("{what}: expected size {expected}, got {got}")]
    DimensionMismatch {
        /// What has the wrong size.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A matrix that must be invertible is singular (or not finite).
    #[error("{what} is singular or not finite")]
    Singular {
        /// Which matrix (e.g. "mass matrix M", "effective matrix at dt = …").
        what: String,
    },
    /// Newton's method did not converge even after the maximum number of step cuts.
    #[error(
        "Newton failed at t = {t:.9e} s (dt = {dt:.3e} s after {cuts} cuts): residual {residual:.3e} \
         after {iterations} iterations; largest force residual in element `{element}`"
    )]
    NewtonFailed {
        /// Time at the start of the failing sub-step (s).
        t: f64,
        /// Sub-step length at the last attempt (s).
        dt: f64,
        /// Number of halvings tried.
        cuts: usize,
        /// Final scaled residual norm.
        residual: f64,
        /// Iterations in the last attempt.
        iterations: usize,
        /// Element whose DOFs carry the largest residual.
        element: String,
    },
}
