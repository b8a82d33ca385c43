//! Largest Lyapunov exponent from two nearby trajectories (Benettin's
//! method with periodic renormalisation).
//!
//! A reference and a perturbed trajectory of the same discrete map (the
//! integrator's state [q; q̇; q̈]) are stepped together. The separation is
//! measured as `d = √(Σ Δqᵢ² + Σ (Δq̇ᵢ/ω_T)²)`, ω_T = 2π/T (T the period), so
//! both parts are lengths. Every `renormalize_every` periods the perturbed
//! state is pulled back along the separation to distance `d₀` and
//! `ln(d/d₀)` is accumulated:
//!
//! ```text
//! λ ≈ (1 / t_total) Σ ln(dⱼ / d₀)     (1/s)
//! ```
//!
//! λ > 0 indicates chaos; λ ≈ 0 a quasi-periodic orbit; λ < 0 a stable
//! periodic one (the rate of the slowest decaying mode).

use crate::elements::elements_from_faults;
use crate::elements::NonlinearElement;
use crate::error::TransientError;
use crate::integrator::{Integrator, Plan};
use crate::settings::{Start, TransientSettings};
use rotordyn_fe::RotorSystem;
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// Settings of [`lyapunov_two_trajectory`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct LyapunovSettings {
    /// Initial separation d₀ as a fraction of the element length scale L
    /// (or of 1 m without elements), e.g. 1e-6.
    pub relative_separation: f64,
    /// Periods between renormalisations (≥ 1).
    pub renormalize_every: usize,
    /// Periods over which the exponent is averaged (after the discard of
    /// the transient settings).
    pub periods: usize,
}

impl Default for LyapunovSettings {
    fn default() -> Self {
        Self {
            relative_separation: 1e-6,
            renormalize_every: 1,
            periods: 200,
        }
    }
}

/// Result of [`lyapunov_two_trajectory`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LyapunovResult {
    /// Largest Lyapunov exponent λ (1/s).
    pub exponent_per_s: f64,
    /// λ·T: growth per period (–).
    pub exponent_per_period: f64,
    /// Running estimate after each renormalisation (1/s).
    pub running: Vec<f64>,
    /// Initial separation d₀ (m).
    pub d0: f64,
}

/// Largest Lyapunov exponent of the motion of `sys` at `omega`.
///
/// Uses `settings` for the scheme, time grid and Newton controls; the
/// reference is integrated through `settings.discard_periods` first, then
/// the perturbed copy is started at separation d₀ along the DOF diagonal of q.
pub fn lyapunov_two_trajectory(
    sys: &RotorSystem,
    omega: f64,
    settings: &TransientSettings,
    start: &Start,
    lyap: &LyapunovSettings,
) -> Result<LyapunovResult, TransientError> {
    let elements = elements_from_faults(&sys.faults, &sys.dofs)?;
    settings.validate()?;
    let plan = Plan::new(sys, omega, &elements, settings.reduction)?;
    lyapunov_with_plan(&plan, &elements, settings, start, lyap)
}

/// As [`lyapunov_two_trajectory`] on a prepared [`Plan`] with its
/// `elements` (both trajectories, and any other run of the plan, share its
/// set-up).
pub fn lyapunov_with_plan(
    plan: &Arc<Plan>,
    elements: &[Box<dyn NonlinearElement>],
    settings: &TransientSettings,
    start: &Start,
    lyap: &LyapunovSettings,
) -> Result<LyapunovResult, TransientError> {
    if !(lyap.relative_separation > 0.0 && lyap.relative_separation < 1.0) {
        return Err(TransientError::InvalidSetting {
            field: "relative_separation",
            value: format!("{}", lyap.relative_separation),
            allowed: "0 < relative_separation < 1",
        });
    }
    if lyap.renormalize_every == 0 || lyap.periods < lyap.renormalize_every {
        return Err(TransientError::InvalidSetting {
            field: "renormalize_every",
            value: format!("{} (periods {})", lyap.renormalize_every, lyap.periods),
            allowed: "1 <= renormalize_every <= periods",
        });
    }
    let mut reference = Integrator::with_plan(plan, elements, settings, start)?;
    let spp = settings.steps_per_period as u64;
    for _ in 0..settings.discard_periods as u64 * spp {
        reference.advance()?;
    }
    reference.sync();
    let n = reference.q().len();
    let d0 = lyap.relative_separation * reference.length_scale;
    let state = Start::State {
        t0_s: reference.time(),
        q: reference
            .q()
            .iter()
            .map(|&q| q + d0 / (n as f64).sqrt())
            .collect(),
        v: reference.v().to_vec(),
    };
    let mut pert = Integrator::with_plan(plan, elements, settings, &state)?;
    let period = reference.dt() * spp as f64;
    let w_t = 2.0 * std::f64::consts::PI / period;
    let dist = |a: &Integrator<'_>, b: &Integrator<'_>| -> f64 {
        let mut s = 0.0;
        for i in 0..n {
            let dq = a.q()[i] - b.q()[i];
            let dv = (a.v()[i] - b.v()[i]) / w_t;
            s += dq * dq + dv * dv;
        }
        s.sqrt()
    };
    let d_start = dist(&reference, &pert);
    let mut sum = 0.0;
    let mut elapsed = 0.0;
    let mut running = Vec::with_capacity(lyap.periods / lyap.renormalize_every);
    let blocks = lyap.periods / lyap.renormalize_every;
    let steps_per_block = spp * lyap.renormalize_every as u64;
    for _ in 0..blocks {
        for _ in 0..steps_per_block {
            reference.advance()?;
            pert.advance()?;
        }
        reference.sync();
        pert.sync();
        let d = dist(&reference, &pert);
        if !(d.is_finite() && d > 0.0) {
            break;
        }
        sum += (d / d_start).ln();
        elapsed += steps_per_block as f64 * reference.dt();
        running.push(sum / elapsed);
        pert.rescale_towards(&reference.x, d_start / d);
    }
    let lambda = if elapsed > 0.0 {
        sum / elapsed
    } else {
        f64::NAN
    };
    Ok(LyapunovResult {
        exponent_per_s: lambda,
        exponent_per_period: lambda * period,
        running,
        d0: d_start,
    })
}
