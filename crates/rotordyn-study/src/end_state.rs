//! The end state of a run (`end_state.json` in `rotordyn run`'s folder) and
//! the start states a model file asks for with `start = "state"`.
//!
//! An end state is the time t_end (s) a run stopped at and the
//! displacements q (m or rad) and velocities q̇ (m/s or rad/s) of every DOF,
//! named as the DOF table names them (`node3.x`), with the system hash of
//! the model that wrote it ([`rotordyn_model::Model::system_hash`]: the
//! rotor-bearing system without its `[integrator]`, `[output]` and speed).
//! A run started from it (`start_file`) starts at t₀ = t_end with those q,
//! q̇, so it continues the earlier trajectory: the same steps as one longer
//! run, the unbalance phase Ωt included (to rounding: the grid times are
//! t₀ + kΔt instead of (N + k)Δt).

use crate::error::{Error, Result};
use rotordyn_fe::RotorSystem;
use rotordyn_model::Model;
use rotordyn_transient::{Start, TimeResponse};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The `format` of a state file.
pub const END_STATE_FORMAT: &str = "rotordyn end state";
/// The `version` of the state file format.
pub const END_STATE_VERSION: u32 = 1;
/// Largest state file read (bytes): the largest model (~4000 DOFs) writes
/// well below 1 MiB.
pub const MAX_END_STATE_BYTES: u64 = 16 << 20;

/// The end state of a run, as `end_state.json` holds it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EndState {
    /// Always [`END_STATE_FORMAT`].
    pub format: String,
    /// Always [`END_STATE_VERSION`].
    pub version: u32,
    /// [`Model::system_hash`] of the model that ran.
    pub system_hash: String,
    /// Spin speed of the run (rpm), for the reader.
    pub speed_rpm: f64,
    /// Time the run ended at (s).
    pub t_s: f64,
    /// DOF names, in the DOF table's order.
    pub dofs: Vec<String>,
    /// Displacements (m or rad), one per DOF.
    pub q: Vec<f64>,
    /// Velocities (m/s or rad/s), one per DOF.
    pub v: Vec<f64>,
}

impl EndState {
    /// The end state of run `r` of `model` (assembled as `sys`) at `speed_rpm`.
    pub fn of(model: &Model, sys: &RotorSystem, r: &TimeResponse, speed_rpm: f64) -> EndState {
        EndState {
            format: END_STATE_FORMAT.to_string(),
            version: END_STATE_VERSION,
            system_hash: model.system_hash().unwrap_or_default(),
            speed_rpm,
            t_s: r.final_state.t_s,
            dofs: (0..sys.dofs.len()).map(|i| sys.dofs.name(i)).collect(),
            q: r.final_state.q.clone(),
            v: r.final_state.v.clone(),
        }
    }

    /// Reads a state file (at most [`MAX_END_STATE_BYTES`]).
    pub fn read(path: &Path) -> Result<EndState> {
        use std::io::Read;
        let shown = path.display();
        let cannot = |m: String| Error::input(format!("{shown}: cannot read state file: {m}"));
        let file = std::fs::File::open(path).map_err(|e| cannot(e.to_string()))?;
        let mut bytes = Vec::new();
        file.take(MAX_END_STATE_BYTES + 1)
            .read_to_end(&mut bytes)
            .map_err(|e| cannot(e.to_string()))?;
        if bytes.len() as u64 > MAX_END_STATE_BYTES {
            return Err(cannot(format!(
                "larger than {} MiB: not a state file",
                MAX_END_STATE_BYTES >> 20
            )));
        }
        serde_json::from_slice(&bytes)
            .map_err(|e| cannot(format!("not an end_state.json of `rotordyn run` ({e})")))
    }

    /// The start of a run of `model` (assembled as `sys`) from this state,
    /// read from `file`: checks the format, the system hash, the DOF names
    /// and the lengths and finiteness of q and q̇.
    pub fn to_start(&self, model: &Model, sys: &RotorSystem, file: &Path) -> Result<Start> {
        let bad = |m: String| {
            Error::input(format!(
                "{}: state file for integrator.start_file: {m}",
                file.display()
            ))
        };
        if self.format != END_STATE_FORMAT || self.version != END_STATE_VERSION {
            return Err(bad(format!(
                "format \"{}\" version {}: must be \"{END_STATE_FORMAT}\" version {END_STATE_VERSION}",
                self.format, self.version
            )));
        }
        let hash = model.system_hash().unwrap_or_default();
        if self.system_hash != hash {
            return Err(bad(format!(
                "written for another rotor-bearing system (system hash {}, this model's {}): \
                 a state continues the model that wrote it (only [integrator], [output] and the speed may differ)",
                short(&self.system_hash),
                short(&hash)
            )));
        }
        let n = sys.dofs.len();
        if self.dofs.len() != n || self.q.len() != n || self.v.len() != n {
            return Err(bad(format!(
                "{} DOF names, {} displacements and {} velocities: the model has {n} DOFs",
                self.dofs.len(),
                self.q.len(),
                self.v.len()
            )));
        }
        for (i, name) in self.dofs.iter().enumerate() {
            let own = sys.dofs.name(i);
            if *name != own {
                return Err(bad(format!(
                    "dofs[{i}] = \"{name}\": the model's DOF {i} is \"{own}\""
                )));
            }
        }
        if !self.t_s.is_finite() {
            return Err(bad(format!("t_s = {}: must be finite (s)", self.t_s)));
        }
        for (label, xs) in [("q", &self.q), ("v", &self.v)] {
            if let Some(i) = xs.iter().position(|x| !x.is_finite()) {
                return Err(bad(format!(
                    "{label}[{i}] ({}) = {}: must be finite",
                    self.dofs[i], xs[i]
                )));
            }
        }
        Ok(Start::State {
            t0_s: self.t_s,
            q: self.q.clone(),
            v: self.v.clone(),
        })
    }
}

fn short(hash: &str) -> &str {
    hash.get(..12).unwrap_or(hash)
}

/// The start of `[integrator.start_values]`: the named DOFs' q and q̇, every
/// other DOF at rest, at t₀ = 0 (names checked by the model validation;
/// here against the assembled DOF table).
pub fn start_from_values(model: &Model, sys: &RotorSystem) -> Result<Start> {
    let n = sys.dofs.len();
    let (mut q, mut v) = (vec![0.0; n], vec![0.0; n]);
    for (name, &[qi, vi]) in model.integrator.start_values.iter().flatten() {
        let i = sys.dofs.index_by_name(name).ok_or_else(|| {
            Error::input(format!(
                "integrator.start_values.{name}: no such DOF (nodes: {:?})",
                sys.dofs.nodes()
            ))
        })?;
        q[i] = qi;
        v[i] = vi;
    }
    Ok(Start::State { t0_s: 0.0, q, v })
}
