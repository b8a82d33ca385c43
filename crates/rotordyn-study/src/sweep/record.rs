//! What a sweep stores per point: parameter values, outcome, motion verdict
//! with its numbers, order amplitudes, rub contact measures, the Poincaré
//! section, a decimated spectrum and (for continuation) the final state.

use serde::{Deserialize, Serialize};

/// Outcome class of one point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PointStatus {
    /// The run completed and was classified.
    Ok,
    /// The physics (or the integrator) diverged; `diagnosis` says how.
    Diverged,
    /// The point could not be run (e.g. a parameter value the model rejects).
    Failed,
}

/// The verdict label of a point outside model validity.
pub const OUTSIDE_VALIDITY: &str = "outside-validity";

impl PointStatus {
    /// Lowercase label.
    pub fn as_str(self) -> &'static str {
        match self {
            PointStatus::Ok => "ok",
            PointStatus::Diverged => "diverged",
            PointStatus::Failed => "failed",
        }
    }
}

/// Result of one sweep point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PointRecord {
    /// Point index in the grid.
    pub index: usize,
    /// Parameter values (file units), in `--param` order.
    pub values: Vec<f64>,
    /// Outcome class.
    pub status: PointStatus,
    /// Motion verdict (`period-2`, `chaos`, …) or the status label.
    pub verdict: String,
    /// Period n for period-n motion, 0 otherwise.
    pub period: i64,
    /// Gottwald–Melbourne K (NaN when not computed).
    pub k_01: f64,
    /// Largest Lyapunov exponent estimate (1/s; NaN when not computed).
    pub lyapunov: f64,
    /// Amplitudes (m) at 1X, 2X, 3X, ½X, ⅓X, ¼X of the observed DOF.
    pub orders: [f64; 6],
    /// Largest rub penetration over the run (m): the rub element's
    /// `penetration` output (radial displacement minus clearance), so a
    /// negative value is the smallest clearance left when contact never
    /// happened; NaN for a model without a rub.
    pub max_penetration_m: f64,
    /// Share of the simulated time (discarded revolutions included) a rub
    /// element spent in contact (largest over rub elements; NaN without one).
    pub contact_fraction: f64,
    /// Poincaré section of the observed DOF (m), once per revolution.
    pub poincare: Vec<f64>,
    /// Poincaré section of the observed DOF's velocity (m/s).
    pub poincare_velocity: Vec<f64>,
    /// Verdict at Δt/2 when `--verify-dt` is on, else empty.
    pub verdict_half_dt: String,
    /// True when the Δt/2 verdict differs (a numerical artefact).
    pub dt_sensitive: bool,
    /// The verdict's certificate, `outcome (why) [checks]` (`certified`,
    /// `artefact …`, `transient …`, `unresolved …`); empty when none ran.
    #[serde(default)]
    pub certificate: String,
    /// `outside model validity (what, how far)` when a force law left its
    /// range over the kept window (the verdict is then `outside-validity`
    /// and no motion is claimed); empty within validity.
    #[serde(default)]
    pub validity: String,
    /// Diagnosis or failure message (empty when ok).
    pub diagnosis: String,
    /// Decimated amplitude spectrum of the observed DOF for the waterfall:
    /// bin centres in orders of the running speed (f / f_rev), up to
    /// [`SPECTRUM_MAX_ORDER`]. Empty when not computed.
    #[serde(default)]
    pub spectrum_order: Vec<f64>,
    /// Peak amplitude (m) in each decimated bin (maximum over the original
    /// bins it covers, so spectral lines keep their height).
    #[serde(default)]
    pub spectrum_amp: Vec<f64>,
    /// Final state for continuation: q (m, rad), then v (m/s, rad/s), then the
    /// rotor angle Ωt mod 2π (rad) at the end of the run, so the next point
    /// starts with the unbalance forcing in phase. Not written to the tables.
    #[serde(default)]
    pub final_state: Vec<f64>,
}

/// Highest order kept in [`PointRecord::spectrum_order`].
pub const SPECTRUM_MAX_ORDER: f64 = 4.0;

/// Largest number of decimated spectrum bins stored per point.
pub const SPECTRUM_MAX_BINS: usize = 400;

impl PointRecord {
    /// A record for a point that failed before or during its run.
    pub fn failed(index: usize, values: Vec<f64>, status: PointStatus, diagnosis: String) -> Self {
        PointRecord {
            index,
            values,
            status,
            verdict: status.as_str().to_string(),
            period: 0,
            k_01: f64::NAN,
            lyapunov: f64::NAN,
            orders: [f64::NAN; 6],
            max_penetration_m: f64::NAN,
            contact_fraction: f64::NAN,
            poincare: vec![],
            poincare_velocity: vec![],
            verdict_half_dt: String::new(),
            dt_sensitive: false,
            certificate: String::new(),
            validity: String::new(),
            diagnosis,
            spectrum_order: vec![],
            spectrum_amp: vec![],
            final_state: vec![],
        }
    }
}
