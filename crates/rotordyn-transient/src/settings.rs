//! Solver settings: time-integration scheme, time grid, Newton tolerances,
//! event location, step cutting, recording and divergence bounds.
//!
//! Time grid: a *period* `T` is one revolution `2π/Ω` (default) or a given
//! duration; the step is `Δt = T / steps_per_period`, so once-per-period
//! (Poincaré) samples fall exactly on steps.

use crate::error::TransientError;
use serde::{Deserialize, Serialize};

/// Implicit time-integration scheme.
///
/// Newmark-β: `q₁ = q₀ + Δt v₀ + Δt²[(½ − β) a₀ + β a₁]`,
/// `v₁ = v₀ + Δt[(1 − γ) a₀ + γ a₁]`, equilibrium at t₁.
///
/// HHT-α (Hilber–Hughes–Taylor, α ∈ [−⅓, 0]): the same update with
/// `γ = ½ − α`, `β = (1 − α)²/4` and equilibrium
/// `M a₁ + (1+α)(C v₁ + K q₁ − F₁) − α(C v₀ + K q₀ − F₀) = 0`: second order,
/// unconditionally stable, damping the high-frequency modes (spectral radius
/// at infinity `(1+α)/(1−α)`); α = 0 is average acceleration.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "scheme", rename_all = "kebab-case")]
pub enum Scheme {
    /// Newmark-β with parameters γ and β (average acceleration: ½, ¼).
    Newmark {
        /// γ (–), in [½, 1].
        gamma: f64,
        /// β (–), in (0, ½]; ¼ for average acceleration (unconditionally stable when β ≥ γ/2).
        beta: f64,
    },
    /// HHT-α with α ∈ [−⅓, 0].
    Hht {
        /// α (–).
        alpha: f64,
    },
}

impl Default for Scheme {
    fn default() -> Self {
        Scheme::Newmark {
            gamma: 0.5,
            beta: 0.25,
        }
    }
}

impl Scheme {
    /// (γ, β, α) of the scheme (α = 0 for Newmark).
    pub fn coefficients(&self) -> (f64, f64, f64) {
        match *self {
            Scheme::Newmark { gamma, beta } => (gamma, beta, 0.0),
            Scheme::Hht { alpha } => (0.5 - alpha, 0.25 * (1.0 - alpha) * (1.0 - alpha), alpha),
        }
    }
}

/// How the linear part of a step is propagated (both give the same
/// Newmark solution up to rounding; see `modal`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Propagator {
    /// Modal when it applies (average acceleration γ = ½, β = ¼, no
    /// reduction, a well-conditioned eigenvector matrix of the state
    /// matrix) and no located force law jumps
    /// ([`crate::NonlinearElement::has_force_jump`]), else physical. The
    /// summary says which one ran.
    #[default]
    Auto,
    /// The trapezoidal rule in the eigenvector coordinates of the state
    /// matrix (one complex coordinate per mode pair, any sub-step length
    /// without refactorisation); an error when it does not apply.
    Modal,
    /// The dense or banded step operator on the physical q, q̇, q̈ (with the
    /// event lattice of `event_drift`).
    Physical,
}

/// What a probe records.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ProbeQuantity {
    /// Displacement (m or rad).
    Displacement,
    /// Velocity (m/s or rad/s).
    Velocity,
}

/// A DOF probe: one global DOF index and a quantity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Probe {
    /// Global DOF index (see `DofMap`).
    pub dof: usize,
    /// Displacement or velocity.
    pub quantity: ProbeQuantity,
}

/// Newton iteration controls.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct NewtonSettings {
    /// Converged when ‖residual‖∞ ≤ `tol_residual`·U, with U the step
    /// increment of the nonlinear DOFs max(|u − u₀|, |u_lin − u₀|) (so the
    /// relative acceleration error is ≈ `tol_residual` at any Δt), floored at
    /// 1e3·ε·|u| (rounding) …
    pub tol_residual: f64,
    /// … and the next Newton increment ‖Δu‖∞ ≤ `tol_increment`·U.
    pub tol_increment: f64,
    /// Iterations before the step is cut.
    pub max_iterations: usize,
}

impl Default for NewtonSettings {
    fn default() -> Self {
        Self {
            tol_residual: 1e-10,
            tol_increment: 1e-10,
            max_iterations: 25,
        }
    }
}

/// Start state of a run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "start", rename_all = "lowercase")]
pub enum Start {
    /// q = 0, q̇ = 0 at t = 0.
    #[default]
    Rest,
    /// Given displacements and velocities at time `t0_s` (e.g. the linear
    /// steady state from the harmonic response, or the end of a previous run).
    /// Always physical (length n); a reduced run
    /// ([`TransientSettings::reduction`]) projects them onto its basis, so a
    /// state outside the basis starts without its discarded-mode part.
    State {
        /// Start time (s); sets the unbalance phase Ωt.
        t0_s: f64,
        /// Displacements (length n).
        q: Vec<f64>,
        /// Velocities (length n).
        v: Vec<f64>,
    },
}

/// All settings of a transient run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TransientSettings {
    /// Integration scheme.
    pub scheme: Scheme,
    /// Period duration (s); `None` = one revolution 2π/Ω (requires Ω > 0).
    pub period_s: Option<f64>,
    /// Steps per period N (Δt = T/N), ≥ 4.
    pub steps_per_period: usize,
    /// Periods simulated in total (including the discarded ones).
    pub periods: usize,
    /// Periods discarded before recording.
    pub discard_periods: usize,
    /// Record every `decimation`-th step after the discard (≥ 1).
    pub decimation: usize,
    /// DOF probes.
    pub probes: Vec<Probe>,
    /// Record every element output and state code as probes too.
    pub record_elements: bool,
    /// Newton controls.
    pub newton: NewtonSettings,
    /// Locate switching-function zero crossings and split steps there.
    pub event_location: bool,
    /// Approach switching surfaces on a lattice of pre-factorised sub-steps
    /// (Δt/16 cells) with an explicit central-difference drift inside the
    /// crossing's cell, when that drift is stable for the model (fastest
    /// eigenvalue × Δt/16 ≤ 0.5); `false`, or an unstable drift, refactorises
    /// K_eff for every event sub-step instead. Both are second order.
    pub event_drift: bool,
    /// Maximum event splits inside one grid step.
    pub max_events_per_step: usize,
    /// A crossing closer than `event_tolerance`·Δt to a sub-step end is not
    /// split further (fraction of Δt, in (0, 0.1]).
    pub event_tolerance: f64,
    /// Maximum halvings of a sub-step when Newton fails.
    pub max_step_cuts: usize,
    /// Runaway bound on |q| (m or rad); `None` = 1e3 × the largest element
    /// length scale, or 1 m without elements.
    pub divergence_bound: Option<f64>,
    /// Accumulate the energy balance (costs one sparse C product per step).
    pub energy_check: bool,
    /// Modal reduction: `None` integrates the full model (the default);
    /// `Some(N)` a Craig–Bampton model: the m_b boundary DOFs kept
    /// physically (the nonlinear elements' DOFs and the bearing dampers'
    /// DOFs, [`crate::reduction::boundary_dofs`]) with their static
    /// constraint modes, plus the N lowest fixed-interface normal modes of
    /// K(Ω), M; 1 ≤ N ≤ n − m_b (see [`crate::reduction`]). Probes, Poincaré
    /// samples, the final state, the energy balance and the divergence
    /// diagnosis stay physical; a [`Start::State`] is projected onto the
    /// basis (its part along the discarded modes is dropped).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reduction: Option<usize>,
    /// Linear propagator (default: modal when it applies).
    #[serde(default)]
    pub propagator: Propagator,
    /// Capture threshold κ of a rest on a force jump (physical propagator
    /// with event location): at a located crossing of a jump surface that
    /// holds the motion (both sides push into it), a next bounce whose
    /// excursions on both sides would last less than κ·Δt ends the bounces
    /// and the DOF rests on the surface with the force that holds it (see
    /// `integrator::rest`).
    /// In [0, 1e6]; 0 never rests; default 1.
    #[serde(
        default = "default_rest_capture",
        skip_serializing_if = "is_default_rest_capture"
    )]
    pub rest_capture: f64,
}

fn default_rest_capture() -> f64 {
    1.0
}

fn is_default_rest_capture(k: &f64) -> bool {
    *k == default_rest_capture()
}

impl Default for TransientSettings {
    fn default() -> Self {
        Self {
            scheme: Scheme::default(),
            period_s: None,
            steps_per_period: 256,
            periods: 100,
            discard_periods: 50,
            decimation: 1,
            probes: Vec::new(),
            record_elements: true,
            newton: NewtonSettings::default(),
            event_location: true,
            event_drift: true,
            max_events_per_step: 8,
            event_tolerance: 1e-6,
            max_step_cuts: 8,
            divergence_bound: None,
            energy_check: true,
            reduction: None,
            propagator: Propagator::Auto,
            rest_capture: default_rest_capture(),
        }
    }
}

fn invalid(
    field: &'static str,
    value: impl std::fmt::Display,
    allowed: &'static str,
) -> TransientError {
    TransientError::InvalidSetting {
        field,
        value: value.to_string(),
        allowed,
    }
}

impl TransientSettings {
    /// The forcing period (s): `period_s`, else one revolution 2π/|Ω| at
    /// `omega` (rad/s); an error when neither is defined (Ω = 0).
    pub fn period(&self, omega: f64) -> Result<f64, TransientError> {
        match self.period_s {
            Some(p) => Ok(p),
            None if omega.is_finite() && omega.abs() > 0.0 => {
                Ok(2.0 * std::f64::consts::PI / omega.abs())
            }
            None => Err(TransientError::InvalidSetting {
                field: "period_s",
                value: "None".into(),
                allowed: "a period in s when omega = 0 (one revolution is undefined)",
            }),
        }
    }

    /// Checks every field; returns the first violation.
    pub fn validate(&self) -> Result<(), TransientError> {
        let (gamma, beta, alpha) = self.scheme.coefficients();
        match self.scheme {
            Scheme::Newmark { .. } => {
                if !(gamma.is_finite() && (0.5..=1.0).contains(&gamma)) {
                    return Err(invalid("scheme.gamma", gamma, "0.5 <= gamma <= 1"));
                }
                if !(beta.is_finite() && beta > 0.0 && beta <= 0.5) {
                    return Err(invalid("scheme.beta", beta, "0 < beta <= 0.5"));
                }
            }
            Scheme::Hht { .. } => {
                if !(alpha.is_finite() && (-1.0 / 3.0..=0.0).contains(&alpha)) {
                    return Err(invalid("scheme.alpha", alpha, "-1/3 <= alpha <= 0"));
                }
            }
        }
        if let Some(p) = self.period_s {
            if !(p.is_finite() && p > 0.0) {
                return Err(invalid("period_s", p, "finite, > 0"));
            }
        }
        if self.steps_per_period < 4 {
            return Err(invalid("steps_per_period", self.steps_per_period, ">= 4"));
        }
        if self.periods == 0 {
            return Err(invalid("periods", self.periods, ">= 1"));
        }
        if self.discard_periods >= self.periods {
            return Err(invalid(
                "discard_periods",
                self.discard_periods,
                "< periods",
            ));
        }
        if self.decimation == 0 {
            return Err(invalid("decimation", self.decimation, ">= 1"));
        }
        let n = &self.newton;
        if !(n.tol_residual.is_finite() && n.tol_residual > 0.0) {
            return Err(invalid(
                "newton.tol_residual",
                n.tol_residual,
                "finite, > 0",
            ));
        }
        if !(n.tol_increment.is_finite() && n.tol_increment > 0.0) {
            return Err(invalid(
                "newton.tol_increment",
                n.tol_increment,
                "finite, > 0",
            ));
        }
        if n.max_iterations == 0 {
            return Err(invalid("newton.max_iterations", n.max_iterations, ">= 1"));
        }
        if !(self.event_tolerance > 0.0 && self.event_tolerance <= 0.1) {
            return Err(invalid(
                "event_tolerance",
                self.event_tolerance,
                "0 < event_tolerance <= 0.1",
            ));
        }
        if !(self.rest_capture >= 0.0 && self.rest_capture <= 1e6) {
            return Err(invalid(
                "rest_capture",
                self.rest_capture,
                "0 <= rest_capture <= 1e6",
            ));
        }
        if self.max_step_cuts > 30 {
            return Err(invalid("max_step_cuts", self.max_step_cuts, "<= 30"));
        }
        if let Some(b) = self.divergence_bound {
            if !(b.is_finite() && b > 0.0) {
                return Err(invalid("divergence_bound", b, "finite, > 0"));
            }
        }
        // the upper bound n − m_b needs the system: checked when the basis is built
        if self.reduction == Some(0) {
            return Err(invalid(
                "reduction",
                0,
                ">= 1 fixed-interface modes (None for the full model)",
            ));
        }
        Ok(())
    }
}
