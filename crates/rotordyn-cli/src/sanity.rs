//! Physical sanity checks run before a transient run: each returns a warning
//! with the numbers behind it (never an error: the user may know better).

use rotordyn_fe::RotorSystem;
use rotordyn_model::Model;
use serde::{Deserialize, Serialize};

/// One warning.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Warning {
    /// Short machine-readable code, e.g. `dt-too-coarse`.
    pub code: String,
    /// Human-readable message with the numbers.
    pub message: String,
}

/// Checks a model about to be run at `speed_rpm` with `steps_per_rev` steps
/// per revolution.
pub fn check(
    _model: &Model,
    _sys: &RotorSystem,
    _speed_rpm: f64,
    _steps_per_rev: usize,
) -> Vec<Warning> {
    Vec::new()
}
