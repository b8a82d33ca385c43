//! Periodic orbits of the forced system by shooting, with their Floquet
//! multipliers.
//!
//! ## The problem
//!
//! Under unbalance forcing of period T = 2π/Ω the integrator defines a
//! stroboscopic map P: z = (q, q̇)(t₀) ↦ (q, q̇)(t₀ + nT) (n = 1 for the
//! period-1 orbit, n ≥ 2 for period-n orbits). A periodic orbit is a root
//! of
//!
//! ```text
//! H(z) = P(z) − z = 0,
//! ```
//!
//! solved by Newton: `(Φ − I) Δz = −H(z)` with Φ = ∂P/∂z the monodromy
//! matrix, halving Δz (up to 6 times) when the scaled residual does not
//! fall. The state is the full [q; q̇] of the model (2n entries; the
//! accelerations follow from the equilibrium at t₀).
//!
//! ## The monodromy matrix
//!
//! Φ is the Jacobian of the **discrete** map: the product over the grid
//! steps of the exact step tangents of the trapezoidal rule (implicit
//! function theorem on the step equation with the element tangents at the
//! converged end state, see `tangent`). For a linear system it is
//! `Π_k (I − hA/2)⁻¹(I + hA/2)`, whose eigenvalues are
//! `((1 + λh/2)/(1 − λh/2))^N` for the state-matrix eigenvalues λ — a test
//! checks exactly that. Its eigenvalues are the Floquet multipliers
//! ([`Floquet`]).
//!
//! Steps split at a located switching crossing (`event_location = true`,
//! elements with switching functions) are not covered: the sub-steps, the
//! explicit drift onto the surface and the event-time sensitivity (the
//! discrete saltation) are not differentiated. That combination is refused
//! with `Jacobian::Exact`; [`Jacobian::FiniteDifference`] differentiates the
//! map numerically instead (central differences, 4n map evaluations per
//! Newton iteration). Without event location the kink lies inside a step
//! and the propagated tangent is exact for that (piecewise-smooth) map: a
//! test checks it against central differences on the bilinear spring.
//! Which one to use: event location keeps the map second order and smooth
//! in z (needed for impact-like stiff contacts, where the map without it is
//! too rough for Newton); the exact tangent is ~10× cheaper per iteration
//! at 21 DOF and exact to the step tolerance.
//!
//! ## Start
//!
//! A given state (e.g. a transient's end state, which must lie at a time
//! t₀ with the same forcing phase), or the linear steady state
//! [`linear_steady_state`] (the harmonic unbalance response of the linear
//! part, plus the static gravity deflection).
//!
//! Not done: multiple shooting (one period per segment with continuity
//! conditions) for orbits whose one-period map is too sensitive.

mod floquet;
mod map;
mod tangent;

pub use floquet::{CriticalType, Floquet, Multiplier};
pub use map::{MapValue, PeriodMap};

use crate::elements::NonlinearElement;
use crate::error::TransientError;
use crate::settings::TransientSettings;
use faer::Mat;
use rotordyn_fe::RotorSystem;
use serde::{Deserialize, Serialize};

/// Errors of shooting and continuation.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum ShootingError {
    /// The integrator failed (set-up or a step).
    #[error(transparent)]
    Transient(#[from] TransientError),
    /// The problem could not be built at a parameter value (the caller's
    /// message, e.g. a model override out of range).
    #[error("{0}")]
    Problem(String),
    /// Something shooting does not support, and what to change.
    #[error("not supported by shooting: {0}")]
    Unsupported(String),
    /// The orbit left the finite range.
    #[error("the period map gave a non-finite state")]
    NotFinite,
    /// Newton on P(z) − z did not converge.
    #[error(
        "shooting did not converge: scaled residual {residual:.3e} after {iterations} iterations \
         (tolerance {tolerance:.1e})"
    )]
    NotConverged {
        residual: f64,
        iterations: usize,
        tolerance: f64,
    },
    /// Φ − I (or the continuation's bordered matrix) is singular.
    #[error("singular Newton matrix: {0}")]
    Singular(String),
    /// The eigenvalue solver failed on the monodromy matrix.
    #[error("the Floquet multipliers could not be computed (eigenvalue solver failed)")]
    Eigen,
}

/// How the monodromy matrix is computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Jacobian {
    /// Propagated step tangents of the discrete map (see the module docs).
    #[default]
    Exact,
    /// Central differences of the map (relative step 1e-6 of the state's
    /// scale).
    FiniteDifference,
}

/// Settings of the shooting Newton.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShootingSettings {
    /// The integrator's settings (grid, Newton, event location; the scheme
    /// must be average acceleration, no reduction).
    pub transient: TransientSettings,
    /// Forcing periods per orbit (1: period-1 orbit; n: period-n).
    pub periods: usize,
    /// Time of the stroboscopic section t₀ (s): sets the forcing phase.
    pub t0_s: f64,
    /// Converged when the scaled residual ‖W(P(z) − z)‖∞ ≤ `tolerance`
    /// (W: displacements over their scale L, velocities over L·2π/T, with L
    /// the orbit's largest |q|, floored at 1e-9 of the elements' length
    /// scale).
    pub tolerance: f64,
    /// Newton iterations at most.
    pub max_iterations: usize,
    /// Exact (propagated) or finite-difference monodromy matrix.
    pub jacobian: Jacobian,
}

impl Default for ShootingSettings {
    fn default() -> Self {
        Self {
            transient: TransientSettings {
                event_location: false,
                ..TransientSettings::default()
            },
            periods: 1,
            t0_s: 0.0,
            tolerance: 1e-9,
            max_iterations: 30,
            jacobian: Jacobian::Exact,
        }
    }
}

/// A converged periodic orbit.
#[derive(Clone, Debug)]
pub struct PeriodicOrbit {
    /// [q; q̇] at t₀ (2n).
    pub z: Vec<f64>,
    /// The orbit's period nT (s).
    pub period_s: f64,
    /// Forcing periods n.
    pub periods: usize,
    /// Monodromy matrix ∂P/∂z at `z` (2n × 2n).
    pub monodromy: Mat<f64>,
    /// Its multipliers and what they say.
    pub floquet: Floquet,
    /// Per DOF (min, max) of q over the orbit (grid points; m or rad).
    pub q_range: Vec<(f64, f64)>,
    /// Shooting Newton iterations (map evaluations with monodromy).
    pub iterations: usize,
    /// Final scaled residual.
    pub residual: f64,
    /// Step-solve Newton iterations of the last period evaluation.
    pub step_newton_iterations: u64,
}

/// Scaling weights W of [`ShootingSettings::tolerance`] for the state `z`
/// (2n) over a span with period `span` (s).
pub(crate) fn weights(z: &[f64], q_range: &[(f64, f64)], span: f64, length: f64) -> Vec<f64> {
    let n = z.len() / 2;
    let lq = q_range
        .iter()
        .fold(0.0_f64, |a, r| a.max(r.0.abs()).max(r.1.abs()))
        .max(1e-9 * length)
        .max(f64::MIN_POSITIVE);
    let lv = lq * 2.0 * std::f64::consts::PI / span;
    (0..2 * n)
        .map(|i| if i < n { 1.0 / lq } else { 1.0 / lv })
        .collect()
}

/// ‖W x‖∞.
pub(crate) fn wnorm(x: &[f64], w: &[f64]) -> f64 {
    x.iter().zip(w).fold(0.0_f64, |a, (x, w)| {
        if (x * w).is_nan() {
            f64::NAN
        } else {
            a.max((x * w).abs())
        }
    })
}

/// The map value with the monodromy matrix by the chosen method.
pub(crate) fn eval_with_jacobian(
    map: &PeriodMap<'_>,
    z: &[f64],
    how: Jacobian,
    w: &[f64],
) -> Result<MapValue, ShootingError> {
    match how {
        Jacobian::Exact if map.splits_steps() => Err(ShootingError::Unsupported(
            "jacobian = exact with event location on switching elements: the propagated tangent \
             does not cover steps split at a located crossing; use jacobian = finite-difference \
             or event_location = false"
                .into(),
        )),
        Jacobian::Exact => map.eval(z, true),
        Jacobian::FiniteDifference => {
            let mut v = map.eval(z, false)?;
            let scale: Vec<f64> = w.iter().map(|w| 1.0 / w).collect();
            v.monodromy = Some(map.fd_monodromy(z, &scale, 1e-6)?);
            Ok(v)
        }
    }
}

/// Solves `a x = b` (dense LU with partial pivoting); `None` when the
/// solution is not finite (singular `a`).
pub(crate) fn dense_solve(a: &Mat<f64>, b: &[f64]) -> Option<Vec<f64>> {
    use faer::linalg::solvers::Solve;
    let rhs = Mat::<f64>::from_fn(b.len(), 1, |i, _| b[i]);
    let x = a.partial_piv_lu().solve(&rhs);
    let out: Vec<f64> = (0..b.len()).map(|i| x[(i, 0)]).collect();
    out.iter().all(|x| x.is_finite()).then_some(out)
}

/// Finds the periodic orbit of the period map through Newton from `z0`.
pub fn shoot_map(
    map: &PeriodMap<'_>,
    z0: &[f64],
    s: &ShootingSettings,
) -> Result<PeriodicOrbit, ShootingError> {
    let span = map.span()?;
    let length = map.length_scale();
    let mut z = z0.to_vec();
    let first = map.eval(&z, false)?;
    let mut w = weights(&z, &first.q_range, span, length);
    let mut val = eval_with_jacobian(map, &z, s.jacobian, &w)?;
    let mut h: Vec<f64> = val.z_end.iter().zip(&z).map(|(p, z)| p - z).collect();
    let mut res = wnorm(&h, &w);
    let d = z.len();
    for iter in 0..=s.max_iterations {
        if res <= s.tolerance {
            let monodromy = val.monodromy.take().expect("evaluated with a Jacobian");
            let floquet = Floquet::of(&monodromy).ok_or(ShootingError::Eigen)?;
            return Ok(PeriodicOrbit {
                z,
                period_s: span,
                periods: s.periods,
                monodromy,
                floquet,
                q_range: val.q_range,
                iterations: iter,
                residual: res,
                step_newton_iterations: val.step_newton_iterations,
            });
        }
        if iter == s.max_iterations || !res.is_finite() {
            break;
        }
        let phi = val.monodromy.as_ref().expect("evaluated with a Jacobian");
        let a = Mat::<f64>::from_fn(d, d, |i, j| phi[(i, j)] - if i == j { 1.0 } else { 0.0 });
        let rhs: Vec<f64> = h.iter().map(|x| -x).collect();
        let dz = dense_solve(&a, &rhs)
            .ok_or_else(|| ShootingError::Singular("Φ − I of the period map".into()))?;
        // damped Newton: halve the step while the residual does not fall
        let mut lambda = 1.0;
        let mut accepted = None;
        for _ in 0..7 {
            let zt: Vec<f64> = z.iter().zip(&dz).map(|(z, d)| z + lambda * d).collect();
            match eval_with_jacobian(map, &zt, s.jacobian, &w) {
                Ok(v) => {
                    let ht: Vec<f64> = v.z_end.iter().zip(&zt).map(|(p, z)| p - z).collect();
                    let rt = wnorm(&ht, &w);
                    if rt.is_finite() && (rt < res || lambda < 1.0 / 32.0) {
                        accepted = Some((zt, v, ht, rt));
                        break;
                    }
                }
                Err(ShootingError::Transient(_) | ShootingError::NotFinite) => {}
                Err(e) => return Err(e),
            }
            lambda *= 0.5;
        }
        let Some((zt, v, ht, rt)) = accepted else {
            break;
        };
        z = zt;
        w = weights(&z, &v.q_range, span, length);
        val = v;
        h = ht;
        res = rt;
    }
    Err(ShootingError::NotConverged {
        residual: res,
        iterations: s.max_iterations,
        tolerance: s.tolerance,
    })
}

/// Finds the periodic orbit of `sys` with `elements` at speed `omega`
/// (rad/s) from the start state `z0` = [q; q̇] at `settings.t0_s`.
pub fn shoot(
    sys: &RotorSystem,
    omega: f64,
    elements: &[Box<dyn NonlinearElement>],
    z0: &[f64],
    settings: &ShootingSettings,
) -> Result<PeriodicOrbit, ShootingError> {
    let map = PeriodMap::new(
        sys,
        omega,
        elements,
        &settings.transient,
        settings.periods,
        settings.t0_s,
    )?;
    shoot_map(&map, z0, settings)
}

/// The linear steady state [q; q̇] at time `t` of `sys` at speed `omega`
/// without the nonlinear elements: the harmonic unbalance response
/// `(K − Ω²M + iΩ(C + ΩG)) X = F_c − i F_s`, q(t) = Re(X e^{iΩt}), plus
/// the static deflection K q_g = F_g under gravity.
pub fn linear_steady_state(
    sys: &RotorSystem,
    omega: f64,
    t: f64,
) -> Result<Vec<f64>, ShootingError> {
    use faer::c64;
    use faer::linalg::solvers::Solve;
    let model = crate::model::LinearModel::prepare(sys, omega, &[], None)?;
    let n = model.n;
    let a = Mat::<c64>::from_fn(n, n, |i, j| {
        let k = i + j * n;
        c64::new(
            model.stiff[k] - omega * omega * model.mass[k],
            omega * model.damp_gyro[k],
        )
    });
    let f = Mat::<c64>::from_fn(n, 1, |i, _| c64::new(model.fc[i], -model.fs[i]));
    let x = a.partial_piv_lu().solve(&f);
    let kmat = Mat::<f64>::from_fn(n, n, |i, j| model.stiff[i + j * n]);
    let g = Mat::<f64>::from_fn(n, 1, |i, _| model.fg[i]);
    let qg = if model.fg.iter().any(|&v| v != 0.0) {
        kmat.partial_piv_lu().solve(&g)
    } else {
        Mat::<f64>::zeros(n, 1)
    };
    let e = c64::new((omega * t).cos(), (omega * t).sin());
    let mut z = vec![0.0; 2 * n];
    for i in 0..n {
        let xt = x[(i, 0)] * e;
        z[i] = xt.re + qg[(i, 0)];
        z[n + i] = (c64::new(0.0, omega) * xt).re;
    }
    if z.iter().any(|v| !v.is_finite()) {
        return Err(ShootingError::Singular(
            "dynamic stiffness K − Ω²M + iΩC of the linear steady state".into(),
        ));
    }
    Ok(z)
}
