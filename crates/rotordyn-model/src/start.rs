//! The `[integrator]` keys of a given initial state and of the resting
//! capture, and their validation.
//!
//! A transient run starts from q(t₀), q̇(t₀) (the accelerations follow from
//! the equations of motion at t₀). `start = "state"` takes them from
//!
//! - `[integrator.start_values]`: `"node3.x" = [q, v]` per named DOF
//!   (displacement in m or rad, velocity in m/s or rad/s), every other DOF
//!   at rest, t₀ = 0; or
//! - `start_file = "run1/end_state.json"`: the end state of an earlier run
//!   (q, q̇ of every DOF and its time t_end, which becomes t₀, so the
//!   unbalance phase Ωt continues), relative to the model file's folder.
//!
//! `rest_capture = κ` sets the Newmark integrator's resting-capture
//! threshold (in steps; `TransientSettings::rest_capture`).
//!
//! The checks here are those the model alone allows (names, finiteness,
//! ranges, which keys go together); the state file's contents are checked
//! against the assembled system when the run starts (rotordyn-study).

use crate::error::ModelError;
use crate::schema::{Integrator, Model, PedestalDirection, Start, Support};
use crate::validate::{parse_probe, Checker};
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// Largest |q| of a start value (m or rad): the largest length of a model
/// (`docs/model-file.md`, "Ranges").
pub const MAX_START_DISPLACEMENT: f64 = 1e4;
/// Largest |v| of a start value (m/s or rad/s).
pub const MAX_START_VELOCITY: f64 = 1e6;
/// Largest resting-capture threshold κ (steps), as the integrator's.
pub const MAX_REST_CAPTURE: f64 = 1e6;

/// The path of a state file as written in the model file, and the folder it
/// is relative to (the model file's, set by [`Model::set_base_dir`]; not
/// part of the model's text, so not of its hash or equality).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
#[serde(transparent)]
pub struct StateFile {
    /// The path as written.
    pub path: String,
    /// Folder of the model file (None: the working folder).
    #[serde(skip)]
    pub base_dir: Option<PathBuf>,
}

impl PartialEq for StateFile {
    fn eq(&self, other: &Self) -> bool {
        self.path == other.path
    }
}

impl StateFile {
    /// The file to read: the path as written when absolute, else joined to
    /// the model file's folder.
    pub fn resolved(&self) -> PathBuf {
        let p = Path::new(&self.path);
        match &self.base_dir {
            Some(dir) if p.is_relative() => dir.join(p),
            _ => p.to_path_buf(),
        }
    }
}

impl Model {
    /// Records the folder relative paths of the model (its `start_file`)
    /// refer to: the model file's folder.
    pub fn set_base_dir(&mut self, dir: &Path) {
        if let Some(f) = &mut self.integrator.start_file {
            f.base_dir = Some(dir.to_path_buf());
        }
    }

    /// SHA-256 hex of the canonical TOML of the rotor-bearing system alone:
    /// the model with its `[integrator]`, `[output]` and operating speed at
    /// their defaults. A state file records it, and a run starting from that
    /// file must have the same (the same DOFs with the same meaning).
    pub fn system_hash(&self) -> Result<String, ModelError> {
        let mut m = self.clone();
        m.integrator = Integrator::default();
        m.output = Default::default();
        m.operating.speed_rpm = 0.0;
        m.model_hash()
    }

    /// Whether `node`.`dir` is a DOF of the assembled model: x, y, rx, ry of
    /// every shaft node; a pedestal node's own directions (none when rigid).
    pub fn has_dof(&self, node: usize, dir: &str) -> bool {
        let n_shaft = self.n_shaft_nodes();
        if (1..=n_shaft).contains(&node) {
            // a lumped rotor's nodes have x and y only
            return !self.is_lumped() || matches!(dir, "x" | "y");
        }
        let Some(p) = node
            .checked_sub(n_shaft + 1)
            .and_then(|k| self.pedestals.get(k))
        else {
            return false;
        };
        p.support != Support::Rigid
            && p.directions.iter().any(|d| {
                matches!(
                    (d, dir),
                    (PedestalDirection::X, "x") | (PedestalDirection::Y, "y")
                )
            })
    }
}

/// Checks `start`, `start_values`, `start_file` and `rest_capture`.
pub(crate) fn validate(model: &Model, ck: &Checker<'_>) -> Result<(), ModelError> {
    let it = &model.integrator;
    if let Some(k) = it.rest_capture {
        if !(k.is_finite() && (0.0..=MAX_REST_CAPTURE).contains(&k)) {
            return Err(ck.invalid(
                "integrator.rest_capture",
                k,
                "must be finite with 0 <= rest_capture <= 1e6 (steps; 0 never rests)",
            ));
        }
    }
    match (it.start, &it.start_values, &it.start_file) {
        (Start::State, None, None) => {
            return Err(ck.invalid(
                "integrator.start",
                "\"state\"",
                "needs the state: `start_file = \"...\"` (an earlier run's end_state.json) or an `[integrator.start_values]` table",
            ))
        }
        (Start::State, Some(_), Some(_)) => {
            return Err(ck.structure(
                "integrator.start_file",
                "give either `start_file` or `[integrator.start_values]`, not both",
            ))
        }
        (Start::Rest | Start::LinearSteady, Some(_), _) => {
            return Err(ck.structure(
                "integrator.start_values",
                "`start_values` needs `start = \"state\"` in [integrator]",
            ))
        }
        (Start::Rest | Start::LinearSteady, _, Some(_)) => {
            return Err(ck.structure(
                "integrator.start_file",
                "`start_file` needs `start = \"state\"` in [integrator]",
            ))
        }
        _ => {}
    }
    if let Some(f) = &it.start_file {
        if f.path.trim().is_empty() {
            return Err(ck.invalid(
                "integrator.start_file",
                "\"\"",
                "must be the path of a state file (end_state.json of an earlier run)",
            ));
        }
    }
    for (name, &[q, v]) in it.start_values.iter().flatten() {
        let path = format!("integrator.start_values.{name}");
        let Some((node, dir)) = parse_probe(name) else {
            return Err(ck.invalid(
                &path,
                format!("\"{name}\""),
                "must name a DOF like \"node4.y\" (directions x, y, rx, ry)",
            ));
        };
        if !model.has_dof(node, dir) {
            return Err(ck.invalid(
                &path,
                format!("\"{name}\""),
                format!(
                    "no such DOF: shaft nodes 1..={} have x, y, rx, ry; a pedestal node only its directions",
                    model.n_shaft_nodes()
                ),
            ));
        }
        if !(q.is_finite() && q.abs() <= MAX_START_DISPLACEMENT) {
            return Err(ck.invalid(
                &format!("{path}[0]"),
                q,
                "displacement must be finite with |q| <= 1e4 (m, or rad for rx/ry)",
            ));
        }
        if !(v.is_finite() && v.abs() <= MAX_START_VELOCITY) {
            return Err(ck.invalid(
                &format!("{path}[1]"),
                v,
                "velocity must be finite with |v| <= 1e6 (m/s, or rad/s for rx/ry)",
            ));
        }
    }
    Ok(())
}
