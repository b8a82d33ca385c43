//! Results of a transient run: plain serde data.

use serde::{Deserialize, Serialize};

/// One recorded time series.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ProbeSeries {
    /// Name: `node4.x`, `node4.x.vel`, `rub@node4.normal_force`, `rub@node4.state`.
    pub name: String,
    /// SI unit (`m`, `m/s`, `N`, `rad`, `-` for state codes).
    pub unit: String,
    /// Values at the times [`TimeResponse::t`].
    pub values: Vec<f64>,
}

/// Once-per-period samples (Poincaré section) of the probed DOFs.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct PoincareSection {
    /// Sample times (s): integer multiples of the period after the discard.
    pub t: Vec<f64>,
    /// DOF names, one per distinct probed DOF.
    pub dofs: Vec<String>,
    /// `q[k][i]`: displacement of DOF `k` at sample `i`.
    pub q: Vec<Vec<f64>>,
    /// `v[k][i]`: velocity of DOF `k` at sample `i`.
    pub v: Vec<Vec<f64>>,
}

/// Time spent by one element in each of its states.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StateTime {
    /// Element name.
    pub element: String,
    /// (state label, time in s) over the whole run.
    pub time_s: Vec<(String, f64)>,
}

/// Extremum of one element output over the run (e.g. the maximum
/// penetration of a rub element).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct OutputExtremum {
    /// Element name.
    pub element: String,
    /// Output name.
    pub output: String,
    /// Unit.
    pub unit: String,
    /// Largest value seen at step ends (and event points).
    pub max: f64,
    /// Smallest value.
    pub min: f64,
}

/// Energy balance over the run (J):
/// `ΔT + ΔV = W_unbalance + W_gravity + W_nonlinear − D_damping + residual`,
/// with `T = ½ q̇ᵀMq̇`, `V = ½ qᵀKq` and each work term accumulated with the
/// trapezoidal rule `Σ (q₁ − q₀)·(F₀ + F₁)/2`, for which average acceleration
/// makes the balance exact up to rounding and Newton tolerance (gyroscopic
/// forces do no work). HHT-α's numerical dissipation shows up as residual.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct EnergyBalance {
    /// Kinetic energy change ΔT.
    pub delta_kinetic: f64,
    /// Linear potential energy change ΔV.
    pub delta_potential: f64,
    /// Work of the unbalance forces.
    pub work_unbalance: f64,
    /// Work of gravity.
    pub work_gravity: f64,
    /// Work of the nonlinear element forces.
    pub work_nonlinear: f64,
    /// Energy dissipated by C (≥ 0 for positive semi-definite C).
    pub dissipated: f64,
    /// |residual| / max(|each term|).
    pub relative_residual: f64,
}

/// Solver statistics.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Grid steps completed.
    pub steps: u64,
    /// Extra sub-steps (event splits and step cuts).
    pub substeps: u64,
    /// Step halvings after Newton failures.
    pub step_cuts: u64,
    /// Switching events located (steps split at a crossing).
    pub events: u64,
    /// Accepted sub-steps that ended across a switching surface (every
    /// branch change, located or not).
    pub crossings: u64,
    /// Events were approached on the pre-factorised Δt/16 lattice with
    /// explicit drifts (`TransientSettings::event_drift` and a stable
    /// drift); `false`: every event sub-step was an implicit step of its own
    /// length (refactorised K_eff, or the modal operator of that length).
    pub lattice_events: bool,
    /// The linear propagator that ran: `modal (n_c coordinates, eigenvector
    /// condition κ)` or `physical` with the reason the modal one did not apply.
    #[serde(default)]
    pub propagator: String,
    /// Newton iterations in total.
    pub newton_iterations: u64,
    /// Largest number of Newton iterations in one (sub-)step.
    pub newton_max: u32,
    /// Mean Newton iterations per (sub-)step.
    pub newton_mean: f64,
    /// Time step Δt (s).
    pub dt_s: f64,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Time spent in each element state.
    pub state_time: Vec<StateTime>,
    /// Extrema of the element outputs.
    pub output_extrema: Vec<OutputExtremum>,
    /// Energy balance (when `energy_check` is on).
    pub energy: Option<EnergyBalance>,
    /// The modal reduction the run integrated (`None`: the full model).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reduction: Option<crate::reduction::ReductionSummary>,
    /// Per switching surface where a law's force jumps: located crossings,
    /// rests on the surface and the time resting (rests under the
    /// reference integrator only; empty when no law jumps).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub surfaces: Vec<SurfaceStats>,
}

/// Crossings and rests on one switching surface of an element whose force
/// jumps there (see [`crate::NonlinearElement::force_jump`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct SurfaceStats {
    /// Element name.
    pub element: String,
    /// Index of the switching function.
    pub surface: usize,
    /// Located crossings (two per excursion past the surface).
    pub crossings: u64,
    /// Times the motion came to rest on the surface.
    pub rests: u64,
    /// Time resting on the surface (s), the force inside the jump.
    pub rest_time_s: f64,
}

/// Why and where a run was stopped.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Divergence {
    /// Time of detection (s).
    pub t_s: f64,
    /// DOF with the largest excursion (name).
    pub dof: String,
    /// Its value (m or rad; NaN or ±inf when non-finite).
    pub value: f64,
    /// What triggered: `non-finite state`, `runaway |q| > bound`, `energy growth`.
    pub trigger: String,
    /// Likely cause, in words.
    pub cause: String,
    /// Whirl direction at each element with a lateral pair:
    /// (element, "forward"/"backward", orbit-radius growth rate 1/s).
    pub whirl: Vec<(String, String, f64)>,
}

/// Start or final state of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StateVector {
    /// Time (s).
    pub t_s: f64,
    /// Displacements.
    pub q: Vec<f64>,
    /// Velocities.
    pub v: Vec<f64>,
}

/// Result of [`crate::simulate`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TimeResponse {
    /// Spin speed Ω (rad/s).
    pub omega_rad_s: f64,
    /// Recorded times (s).
    pub t: Vec<f64>,
    /// Recorded series.
    pub probes: Vec<ProbeSeries>,
    /// Once-per-period samples.
    pub poincare: PoincareSection,
    /// Statistics.
    pub summary: Summary,
    /// Last state reached (for continuation, e.g. a speed sweep).
    pub final_state: StateVector,
    /// `Some` when the run stopped on divergence; everything above is kept.
    pub diverged: Option<Divergence>,
    /// Per element, the ranges of its local displacements and outputs over
    /// the kept window (after the discarded periods).
    #[serde(default)]
    pub kept_extrema: Vec<crate::observe::KeptExtrema>,
    /// The force laws used outside their range over the kept window
    /// ([`crate::NonlinearElement::validity`]); empty: the run is within
    /// the model's validity.
    #[serde(default)]
    pub validity: Vec<crate::ValidityBreach>,
}
