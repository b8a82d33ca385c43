//! Critical speeds: spin speeds Ω at which a natural frequency equals an
//! excitation harmonic, ω_d(Ω) = k·Ω (k = 1 for unbalance, 2 for twice-per-rev).
//!
//! The modes are followed by shape over a coarse speed grid (see `campbell`); on
//! each track g(Ω) = ω_d(Ω) − kΩ is bracketed by a sign change between grid
//! points, then the root is refined with Brent's method to a relative tolerance of
//! 1e-10 in Ω. Inside a bracket ω_d(Ω) is evaluated on the mode whose shape best
//! matches (MAC) the track's shape at the bracket's lower end. Every crossing is
//! reported with the whirl of the mode at the critical speed (forward critical
//! speeds are the ones a synchronous unbalance excites in an isotropic rotor).

use crate::campbell::score;
use crate::error::LinearError;
use crate::modal::{ModalSolver, ModeCore};
use crate::operators;
use crate::root::brent;
use crate::tracking::{n_candidates, track};
use crate::whirl::Whirl;
use rotordyn_fe::{Linearization, RotorSystem};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Largest relative residual |ω_d − kΩ|/(kΩ) accepted at a root; brackets whose
/// refinement ends with a larger one straddle a jump of the track, not a crossing.
pub const MAX_RESIDUAL: f64 = 1e-6;

/// Options of [`critical_speeds_with`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CriticalOptions {
    /// Speed range searched (rad/s), start < end.
    pub range_rad_s: (f64, f64),
    /// Excitation harmonic k (1 = synchronous, 2 = 2X); > 0.
    pub harmonic: f64,
    /// Number of grid speeds used to bracket the crossings (≥ 2).
    pub n_grid: usize,
    /// Number of modes followed (the lowest at the range start).
    pub n_modes: usize,
    /// Relative tolerance of the root in Ω.
    pub rel_tol: f64,
}

impl CriticalOptions {
    /// Defaults for a range: 1X, 81 grid speeds, 8 modes, rel. tolerance 1e-10.
    pub fn new(range_rad_s: (f64, f64)) -> Self {
        CriticalOptions {
            range_rad_s,
            harmonic: 1.0,
            n_grid: 81,
            n_modes: 8,
            rel_tol: 1e-10,
        }
    }
}

/// One critical speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CriticalSpeed {
    /// Critical spin speed (rad/s).
    pub speed_rad_s: f64,
    /// Critical spin speed (rpm).
    pub speed_rpm: f64,
    /// Natural frequency at the crossing, = k·Ω/2π (Hz).
    pub frequency_hz: f64,
    /// Whirl of the mode at the crossing.
    pub whirl: Whirl,
    /// Forward share of the mode at the crossing.
    pub forward_share: f64,
    /// Damping ratio of the mode at the crossing.
    pub damping_ratio: f64,
    /// Campbell track the crossing lies on (rank at the range start).
    pub track: usize,
    /// Residual |ω_d − kΩ| / (kΩ) at the returned speed.
    pub residual_rel: f64,
}

/// Result of [`critical_speeds`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CriticalSpeedsResult {
    /// Linearisation of nonlinear supports.
    pub linearization: Linearization,
    /// Excitation harmonic k.
    pub harmonic: f64,
    /// Range searched (rad/s).
    pub range_rad_s: (f64, f64),
    /// Critical speeds of the system as given (with damping), sorted by speed.
    pub damped: Vec<CriticalSpeed>,
    /// Critical speeds of the undamped system (C = 0, see [`undamped`](crate::undamped)).
    pub undamped: Vec<CriticalSpeed>,
}

/// Critical speeds ω_d(Ω) = k·Ω in `range_rad_s` for the damped and the undamped
/// system, with default options ([`CriticalOptions::new`]) and `harmonic` = k.
pub fn critical_speeds(
    sys: &RotorSystem,
    range_rad_s: (f64, f64),
    lin: Linearization,
    harmonic: u32,
) -> Result<CriticalSpeedsResult, LinearError> {
    let mut opt = CriticalOptions::new(range_rad_s);
    opt.harmonic = f64::from(harmonic);
    critical_speeds_with(sys, lin, &opt)
}

/// Critical speeds with explicit options.
pub fn critical_speeds_with(
    sys: &RotorSystem,
    lin: Linearization,
    opt: &CriticalOptions,
) -> Result<CriticalSpeedsResult, LinearError> {
    let (a, b) = opt.range_rad_s;
    operators::check_speed("range start", a)?;
    operators::check_speed("range end", b)?;
    if a >= b {
        return Err(LinearError::param(
            "range",
            format!("({a}, {b})"),
            "start < end (rad/s)",
        ));
    }
    if !(opt.harmonic.is_finite() && opt.harmonic > 0.0) {
        return Err(LinearError::param("harmonic", opt.harmonic, "> 0"));
    }
    if opt.n_grid < 2 {
        return Err(LinearError::param("n_grid", opt.n_grid, ">= 2"));
    }
    if opt.n_modes == 0 {
        return Err(LinearError::param("n_modes", 0, ">= 1"));
    }
    if !(opt.rel_tol.is_finite() && opt.rel_tol > 0.0) {
        return Err(LinearError::param("rel_tol", opt.rel_tol, "> 0"));
    }
    let damped = crossings(sys, lin, opt)?;
    let und = operators::undamped(sys);
    let undamped = crossings(&und, lin, opt)?;
    Ok(CriticalSpeedsResult {
        linearization: lin,
        harmonic: opt.harmonic,
        range_rad_s: opt.range_rad_s,
        damped,
        undamped,
    })
}

/// The mode at Ω best matching a reference shape.
fn matched(
    solver: &mut ModalSolver<'_>,
    omega: f64,
    reference: &ModeCore,
    n_cand: usize,
) -> Result<Option<ModeCore>, LinearError> {
    let trans = solver.translational().to_vec();
    let (mut cores, _, _) = solver.cores(omega)?;
    cores.truncate(n_cand);
    let mut best: Option<(f64, ModeCore)> = None;
    for c in cores {
        let (s, _) = score(reference, &c, &trans);
        if best.as_ref().is_none_or(|(bs, _)| s > *bs) {
            best = Some((s, c));
        }
    }
    Ok(best.map(|(_, c)| c))
}

fn crossings(
    sys: &RotorSystem,
    lin: Linearization,
    opt: &CriticalOptions,
) -> Result<Vec<CriticalSpeed>, LinearError> {
    let (a, b) = opt.range_rad_s;
    let n = opt.n_grid;
    let grid: Vec<f64> = (0..n)
        .map(|i| a + (b - a) * i as f64 / (n - 1) as f64)
        .collect();
    let tracked = track(sys, lin, &grid, opt.n_modes)?;
    let n_cand = n_candidates(opt.n_modes);
    refine_crossings(
        sys,
        lin,
        &grid,
        &tracked.modes,
        opt.harmonic,
        opt.rel_tol,
        n_cand,
    )
}

/// Crossings ω_d(Ω) = kΩ of already tracked modes: every sign change of
/// g = ω_d − kΩ between consecutive speeds of a track (`modes[track][speed]`
/// at `speeds`) is refined with Brent (relative tolerance `rel_tol` in Ω),
/// each evaluation the mode best matching the track's shape at the bracket's
/// lower end among the `n_cand` lowest. Brackets ending with a residual above
/// [`MAX_RESIDUAL`] (a jump of the track) are dropped, a crossing reached from
/// two tracks is reported once; sorted by speed.
///
/// The brackets are independent and refined in parallel (rayon, one
/// [`ModalSolver`] per worker); each root depends only on its own bracket, and
/// the duplicates are removed afterwards in track and speed order, so the
/// result does not depend on the thread count.
pub(crate) fn refine_crossings(
    sys: &RotorSystem,
    lin: Linearization,
    speeds: &[f64],
    modes: &[Vec<ModeCore>],
    k: f64,
    rel_tol: f64,
    n_cand: usize,
) -> Result<Vec<CriticalSpeed>, LinearError> {
    use rayon::prelude::*;
    // Validate once up front, so errors surface before the pool starts.
    ModalSolver::new(sys, lin)?;
    let mut brackets = Vec::new();
    for (t, hist) in modes.iter().enumerate() {
        for i in 0..hist.len().min(speeds.len()).saturating_sub(1) {
            let g0 = hist[i].lambda.im - k * speeds[i];
            let g1 = hist[i + 1].lambda.im - k * speeds[i + 1];
            if g0 > 0.0 && g1 <= 0.0 || g0 < 0.0 && g1 >= 0.0 {
                brackets.push((t, i, g0, g1));
            }
        }
    }
    let roots: Vec<Option<(usize, f64, ModeCore)>> = brackets
        .par_iter()
        .map_init(
            || ModalSolver::new(sys, lin),
            |solver, &(t, i, g0, g1)| match solver {
                Ok(s) => refine_one(
                    s,
                    &modes[t][i],
                    (speeds[i], speeds[i + 1]),
                    (g0, g1),
                    k,
                    rel_tol,
                    n_cand,
                )
                .map(|r| r.map(|(root, mode)| (t, root, mode))),
                Err(e) => Err(e.clone()),
            },
        )
        .collect::<Result<_, _>>()?;
    let mut out: Vec<CriticalSpeed> = Vec::new();
    for (t, root, mode) in roots.into_iter().flatten() {
        // The same crossing reached from two tracks is reported once.
        if out.iter().any(|c| {
            (c.speed_rad_s - root).abs() <= 1e-8 * root.abs()
                && (c.forward_share - mode.share).abs() <= 1e-6
        }) {
            continue;
        }
        let kw = k * root;
        out.push(CriticalSpeed {
            speed_rad_s: root,
            speed_rpm: root * 30.0 / PI,
            frequency_hz: mode.lambda.im / (2.0 * PI),
            whirl: Whirl::from_share(mode.share),
            forward_share: mode.share,
            damping_ratio: mode.zeta(),
            track: t,
            residual_rel: ((mode.lambda.im - kw) / kw).abs(),
        });
    }
    out.sort_by(|x, y| x.speed_rad_s.total_cmp(&y.speed_rad_s));
    Ok(out)
}

/// The root of g = ω_d − kΩ in one bracket `(w0, w1)` with `(g0, g1)`, following
/// the mode best matching `reference`; `None` when the bracket straddles a jump
/// of the track (no mode, or a residual above [`MAX_RESIDUAL`]).
fn refine_one(
    solver: &mut ModalSolver<'_>,
    reference: &ModeCore,
    (w0, w1): (f64, f64),
    (g0, g1): (f64, f64),
    k: f64,
    rel_tol: f64,
    n_cand: usize,
) -> Result<Option<(f64, ModeCore)>, LinearError> {
    let mut last: Option<ModeCore> = None;
    let (root, _) = brent(
        |w| -> Result<f64, LinearError> {
            let m = matched(solver, w, reference, n_cand)?;
            let g = m.as_ref().map_or(f64::NAN, |m| m.lambda.im - k * w);
            last = m;
            Ok(g)
        },
        w0,
        w1,
        g0,
        g1,
        rel_tol,
        0.0,
        200,
    )?;
    let Some(mode) = matched(solver, root, reference, n_cand)?.or(last) else {
        return Ok(None);
    };
    let kw = k * root;
    let residual_rel = ((mode.lambda.im - kw) / kw).abs();
    // A sign change caused by a track jumping between modes (weak MAC, e.g. a
    // mode turning overdamped) is a discontinuity, not a crossing: Brent then
    // stops at the jump with a large residual. Such brackets are dropped.
    if residual_rel.is_nan() || residual_rel > MAX_RESIDUAL {
        return Ok(None);
    }
    Ok(Some((root, mode)))
}
