//! `[[harmonic_forces]]`: synchronous harmonic forces of given amplitude.
//!
//! A harmonic force acts on one lateral DOF (x or y) of a shaft node:
//!
//! F(t) = A cos(Ωt + φ)   (N),
//!
//! at the running speed Ω, with an amplitude A that does not depend on Ω
//! (an unbalance's is U·Ω²). In the phasor convention of the linear
//! analyses F(t) = Re(F̂ e^{iΩt}) with F̂ = A e^{iφ}; a rotating force of
//! constant magnitude A is the pair x: φ, y: φ − 90°. Being synchronous the
//! forcing keeps the period 2π/Ω of the unbalance, so periodic orbits,
//! shooting and continuation apply unchanged.

use crate::derived::Mesh;
use crate::error::ModelError;
use crate::schema::Model;
use crate::validate::Checker;
use serde::{Deserialize, Serialize};

/// Largest harmonic force amplitude accepted (N).
pub const MAX_HARMONIC_AMPLITUDE: f64 = 1e9;

/// The lateral direction a harmonic force acts along.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ForceDirection {
    /// Horizontal x.
    X,
    /// Vertical y.
    Y,
}

/// A synchronous harmonic force F(t) = A cos(Ωt + φ) on a shaft node's DOF.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HarmonicForce {
    /// Axial position (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// Shaft node number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// `x` or `y`.
    pub direction: ForceDirection,
    /// Amplitude A (N), 0 ≤ A ≤ 1e9.
    pub amplitude: f64,
    /// Phase φ (degrees), default 0.
    #[serde(default)]
    pub phase_deg: f64,
}

/// Checks every `[[harmonic_forces]]` entry.
pub(crate) fn validate(model: &Model, ck: &Checker<'_>, mesh: &Mesh) -> Result<(), ModelError> {
    for (i, h) in model.harmonic_forces.iter().enumerate() {
        let path = format!("harmonic_forces[{i}]");
        ck.position(&path, h.z, h.node, mesh)?;
        let a = h.amplitude;
        if !(a.is_finite() && (0.0..=MAX_HARMONIC_AMPLITUDE).contains(&a)) {
            return Err(ck.invalid(
                &format!("{path}.amplitude"),
                a,
                "must be finite with 0 <= amplitude <= 1e9 (N)",
            ));
        }
        let p = h.phase_deg;
        if !(p.is_finite() && p.abs() <= 1e6) {
            return Err(ck.invalid(
                &format!("{path}.phase_deg"),
                p,
                "must be finite with |phase_deg| <= 1e6 (deg)",
            ));
        }
    }
    Ok(())
}
