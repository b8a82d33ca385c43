//! The crate's single error type.

use thiserror::Error;

/// Everything a linear analysis can refuse to do, with the context needed to fix it.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LinearError {
    /// The system has no degree of freedom.
    #[error("the rotor system has no degrees of freedom")]
    EmptySystem,

    /// A system matrix or vector does not match the DOF map.
    #[error("{what} has size {found}, but the DOF map has {expected} DOFs")]
    DimensionMismatch {
        /// Which matrix or vector (`"M"`, `"K"`, `"gravity"`, ...).
        what: String,
        /// Size implied by the DOF map.
        expected: usize,
        /// Size found.
        found: String,
    },

    /// A system entry is NaN or infinite.
    #[error("{what} has a non-finite entry at ({row}, {col})")]
    NonFinite {
        /// Which matrix.
        what: String,
        /// Row index.
        row: usize,
        /// Column index.
        col: usize,
    },

    /// An element or load refers to a DOF index outside the map.
    #[error("{what} refers to DOF index {index}, but the system has {ndof} DOFs")]
    DofOutOfRange {
        /// The element or load.
        what: String,
        /// The offending index.
        index: usize,
        /// Number of DOFs.
        ndof: usize,
    },

    /// The mass matrix is singular or indefinite: some DOF carries no mass, so the
    /// state-space form `ż = A z` does not exist.
    #[error(
        "mass matrix is not positive definite: no (positive) mass at DOF {dof} (index {index}); \
         give that DOF a mass (e.g. a journal or pedestal mass) or remove it"
    )]
    SingularMass {
        /// DOF name, like `node3.y`.
        dof: String,
        /// Global index at which the Cholesky factorisation failed.
        index: usize,
    },

    /// The static stiffness matrix is singular: the rotor is not held (free-free or a
    /// mechanism), so `K u = F` has no unique solution.
    #[error(
        "stiffness matrix is singular (reciprocal condition {rcond:.3e} < {threshold:.1e}): \
         the rotor is not supported in every direction (free-free?)"
    )]
    SingularStiffness {
        /// Estimated reciprocal condition number σ_min/σ_max.
        rcond: f64,
        /// Threshold below which K is declared singular.
        threshold: f64,
    },

    /// The dynamic stiffness `K − Ω²M + iΩ(C + ΩG)` is singular: an undamped system
    /// driven exactly at one of its natural frequencies.
    #[error(
        "dynamic stiffness is singular at {omega_rad_s} rad/s (reciprocal condition {rcond:.3e}): \
         undamped resonance"
    )]
    SingularDynamicStiffness {
        /// Speed (rad/s).
        omega_rad_s: f64,
        /// Estimated reciprocal condition.
        rcond: f64,
    },

    /// The eigenvalue solver did not converge.
    #[error("eigenvalue solver did not converge at {omega_rad_s} rad/s")]
    EigenNoConvergence {
        /// Speed (rad/s).
        omega_rad_s: f64,
    },

    /// A user parameter is out of its allowed range.
    #[error("invalid {field} = {value}: allowed {allowed}")]
    InvalidParameter {
        /// Parameter name.
        field: String,
        /// Value given (formatted).
        value: String,
        /// Allowed range or set.
        allowed: String,
    },

    /// A requested node does not exist or has no x/y DOFs.
    #[error("node {node} has no {dir} DOF in this system")]
    UnknownNode {
        /// Node number.
        node: usize,
        /// Missing direction.
        dir: String,
    },
}

impl LinearError {
    pub(crate) fn param(field: &str, value: impl ToString, allowed: &str) -> Self {
        LinearError::InvalidParameter {
            field: field.to_string(),
            value: value.to_string(),
            allowed: allowed.to_string(),
        }
    }
}
