//! Pseudo-arclength continuation of periodic orbits in a model parameter.
//!
//! ## Unknowns and equations
//!
//! The branch is the curve of solutions y = (W z, (p − p₀)/Δp) of
//!
//! ```text
//! R(y) = W (P(z; p) − z) = 0           (2n equations, 2n + 1 unknowns)
//! ```
//!
//! with P the period map of [`crate::shooting`] (period nT), W the fixed
//! scaling of the first orbit (displacements over their largest value L,
//! velocities over L·2π/T) and Δp = |p_end − p_start|. The parameter
//! enters by rebuilding the problem at every p (the [`Family`] closure:
//! system, speed, elements), so any numeric model parameter can be
//! continued — the speed included (then the period changes with p).
//!
//! ## Predictor, corrector, step control
//!
//! From a point y_k with unit tangent τ_k (the null vector of the Jacobian
//! R_y = [W(Φ − I)W⁻¹ | W ∂P/∂p Δp], oriented like τ_{k−1}):
//! predictor ỹ = y_k + Δs τ_k; corrector Newton on
//!
//! ```text
//! [ R(y)             ]        [ R_y  ]
//! [ τ_kᵀ (y − ỹ)     ] = 0,   [ τ_kᵀ ]  Δy = −residual,
//! ```
//!
//! converged when ‖R‖∞ ≤ the shooting tolerance. ∂P/∂p is a forward
//! finite difference of the map (relative step 1e-6 of Δp: error
//! O(1e-6 Δp · ∂²P/∂p²), second order in the Newton's convergence only);
//! Φ is exact (see [`crate::shooting`]). Step control: Δs × 1.5 after a
//! corrector of ≤ 3 iterations, × 0.5 after one of ≥ 6 or a failure
//! (retried), within [Δs_min, Δs_max].
//!
//! ## Bifurcations
//!
//! Between consecutive points the test functions of [`crate::shooting::Floquet`]
//! are compared: a sign change of ψ_fold = det(Φ − I) marks a cyclic fold,
//! of ψ_pd = det(Φ + I) a period doubling, of ψ_ns a Neimark–Sacker point.
//! Each is located by the secant (Illinois) method on the test function
//! along the arclength (every trial point corrected onto the branch) until
//! the bracket is shorter than `locate_tolerance` in the scaled unknowns
//! (so p is within `locate_tolerance`·Δp, the state within that × W⁻¹).
//!
//! ## Branch switching at a period doubling
//!
//! At a located period doubling with the eigenvector e of Φ for μ = −1,
//! the period-2n map P² has a pitchfork: the period-n branch and a
//! period-2n branch tangent to (e, 0). The period-2n continuation starts
//! with that tangent from the located point (the corrector's arclength
//! condition is then orthogonal to the old branch, so it lands on the new
//! one) and is followed like any branch.

mod corrector;
mod locate;

use crate::elements::NonlinearElement;
use crate::shooting::{shoot_map, Floquet, Multiplier, PeriodMap, ShootingError, ShootingSettings};
use rotordyn_fe::RotorSystem;
use serde::{Deserialize, Serialize};

/// A forced problem at one parameter value.
pub struct ForcedProblem {
    /// The assembled system.
    pub sys: RotorSystem,
    /// Spin speed Ω (rad/s): the forcing frequency.
    pub omega: f64,
    /// Its nonlinear elements.
    pub elements: Vec<Box<dyn NonlinearElement>>,
}

/// Builds the problem at a parameter value.
pub type Family<'a> = dyn Fn(f64) -> Result<ForcedProblem, ShootingError> + 'a;

/// Settings of a continuation.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ContinuationSettings {
    /// Shooting settings (grid, tolerance, periods n of the first branch).
    pub shooting: ShootingSettings,
    /// Parameter range: the branch starts at `p_start` and runs towards
    /// `p_end`; it stops when p leaves the range.
    pub p_start: f64,
    pub p_end: f64,
    /// First, smallest and largest arclength step (scaled units: 1 = the
    /// whole parameter range when the branch is flat).
    pub ds_initial: f64,
    pub ds_min: f64,
    pub ds_max: f64,
    /// Points at most per branch.
    pub max_points: usize,
    /// Corrector iterations at most.
    pub max_corrector_iterations: usize,
    /// Location tolerance of bifurcation points (scaled units; p within
    /// this × |p_end − p_start|).
    pub locate_tolerance: f64,
    /// Follow the period-2n branch from each located period doubling.
    pub switch_at_period_doubling: bool,
}

impl Default for ContinuationSettings {
    fn default() -> Self {
        Self {
            shooting: ShootingSettings::default(),
            p_start: 0.0,
            p_end: 1.0,
            ds_initial: 0.02,
            ds_min: 1e-5,
            ds_max: 0.1,
            max_points: 400,
            max_corrector_iterations: 8,
            locate_tolerance: 1e-6,
            switch_at_period_doubling: true,
        }
    }
}

/// The kind of a detected bifurcation.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum BifurcationKind {
    /// A real multiplier through +1: the branch turns back in p.
    Fold,
    /// A real multiplier through −1.
    PeriodDoubling,
    /// A complex pair through the unit circle.
    NeimarkSacker,
}

/// One point of a branch.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BranchPoint {
    /// Parameter value.
    pub p: f64,
    /// [q; q̇] at t₀ (2n).
    pub z: Vec<f64>,
    /// Per DOF (min, max) of q over the orbit (m or rad).
    pub q_range: Vec<(f64, f64)>,
    /// Floquet multipliers (largest first), stability, test functions.
    pub floquet: Floquet,
    /// Corrector iterations of this point.
    pub iterations: usize,
    /// Arclength step that reached it (scaled units; 0 for the first).
    pub ds: f64,
}

/// A located bifurcation point.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct BifurcationPoint {
    pub kind: BifurcationKind,
    /// Located parameter value.
    pub p: f64,
    /// Width of the final bracket in p.
    pub p_bracket: f64,
    /// The branch point at the location.
    pub point: BranchPoint,
    /// Index of the branch point after which it lies.
    pub after_index: usize,
    /// The multiplier that crossed (nearest to +1, −1 or the unit circle).
    pub multiplier: Multiplier,
}

/// A continued branch.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Branch {
    /// Forcing periods per orbit (1 for the period-1 branch, 2 after a
    /// period-doubling switch, …).
    pub periods: usize,
    pub points: Vec<BranchPoint>,
    pub bifurcations: Vec<BifurcationPoint>,
    /// Why the continuation stopped.
    pub stop: String,
    /// Map evaluations: those with the monodromy matrix and those for
    /// ∂P/∂p (a finite-difference monodromy adds 4n more to each of the
    /// former, not counted here).
    pub map_evaluations: u64,
    /// For a branch switched onto: the index of the parent branch and of
    /// the bifurcation on it.
    pub parent: Option<(usize, usize)>,
}

/// Continues the periodic branch of `family` from `p_start` towards
/// `p_end`, starting from the state `z0` (or the linear steady state of the
/// problem at `p_start` when `None`); with `switch_at_period_doubling`,
/// also the period-2n branches from the located period doublings (one
/// level). Returns the branches, the first being the main one.
pub fn continue_branch(
    family: &Family<'_>,
    z0: Option<&[f64]>,
    settings: &ContinuationSettings,
) -> Result<Vec<Branch>, ShootingError> {
    let range = settings.p_end - settings.p_start;
    if !(range.is_finite() && range != 0.0 && settings.p_start.is_finite()) {
        return Err(ShootingError::Unsupported(format!(
            "parameter range {}..{}: need two distinct finite values",
            settings.p_start, settings.p_end
        )));
    }
    let sh = &settings.shooting;
    let prob = family(settings.p_start)?;
    let map = PeriodMap::new(
        &prob.sys,
        prob.omega,
        &prob.elements,
        &sh.transient,
        sh.periods,
        sh.t0_s,
    )?;
    let start = match z0 {
        Some(z) => z.to_vec(),
        None => crate::shooting::linear_steady_state(&prob.sys, prob.omega, sh.t0_s)?,
    };
    let orbit = shoot_map(&map, &start, sh)?;
    let w = crate::shooting::weights(&orbit.z, &orbit.q_range, orbit.period_s, map.length_scale());
    let ctx = corrector::Context {
        family,
        settings,
        w,
        range,
    };
    let first = BranchPoint {
        p: settings.p_start,
        z: orbit.z.clone(),
        q_range: orbit.q_range.clone(),
        floquet: orbit.floquet.clone(),
        iterations: orbit.iterations,
        ds: 0.0,
    };
    let main = ctx.follow(first, sh.periods, None, false)?;
    let mut branches = vec![main];
    if settings.switch_at_period_doubling {
        let pds: Vec<usize> = branches[0]
            .bifurcations
            .iter()
            .enumerate()
            .filter(|(_, b)| b.kind == BifurcationKind::PeriodDoubling)
            .map(|(i, _)| i)
            .collect();
        for bi in pds {
            let bif = branches[0].bifurcations[bi].clone();
            match ctx.switch_period_doubling(&bif, sh.periods) {
                Ok(mut b) => {
                    b.parent = Some((0, bi));
                    branches.push(b);
                }
                Err(e) => branches.push(Branch {
                    periods: 2 * sh.periods,
                    points: Vec::new(),
                    bifurcations: Vec::new(),
                    stop: format!("branch switching failed: {e}"),
                    map_evaluations: 0,
                    parent: Some((0, bi)),
                }),
            }
        }
    }
    Ok(branches)
}
