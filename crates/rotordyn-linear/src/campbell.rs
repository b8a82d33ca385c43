//! Campbell diagram: natural frequencies against spin speed, with modes followed
//! by shape rather than by index.
//!
//! At each speed the modes are matched to the tracks of the previous speed by the
//! modal assurance criterion on the translational DOFs (see `whirl`). The
//! assignment is greedy on the score MAC − 10⁻³·|Δf|/f: the small frequency term
//! only breaks ties between shapes that are equally similar (repeated roots), it
//! never overrides a clear shape match. Because forward and backward shapes are
//! orthogonal, a forward and a backward mode that cross in frequency keep their
//! tracks. Each track also records the MAC of every step, so a consumer can see
//! where a match was weak (e.g. a mode turning overdamped). The eigenproblems of
//! the different speeds are independent and solved in parallel (rayon); the
//! matching is sequential.

use crate::error::LinearError;
use crate::modal::{ModalSolver, ModeCore};
use crate::whirl::{self, Whirl};
use rotordyn_fe::{Linearization, RotorSystem};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// One mode followed across speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CampbellTrack {
    /// Track number: rank of the mode at the first speed (0 = lowest).
    pub id: usize,
    /// Damped natural frequency Im λ/2π per speed (Hz).
    pub frequencies_hz: Vec<f64>,
    /// Undamped-like natural frequency |λ|/2π per speed (Hz).
    pub wn_hz: Vec<f64>,
    /// Damping ratio per speed (–).
    pub damping_ratios: Vec<f64>,
    /// Logarithmic decrement per speed (–).
    pub log_decs: Vec<f64>,
    /// Whirl per speed.
    pub whirl: Vec<Whirl>,
    /// Forward share per speed (–).
    pub forward_share: Vec<f64>,
    /// MAC with the track's shape at the previous speed (1 at the first speed).
    pub mac: Vec<f64>,
}

/// Result of [`campbell`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CampbellResult {
    /// Speeds (rad/s), as given.
    pub speeds_rad_s: Vec<f64>,
    /// Speeds (rpm).
    pub speeds_rpm: Vec<f64>,
    /// Linearisation of nonlinear supports.
    pub linearization: Linearization,
    /// Tracks, by rank at the first speed.
    pub tracks: Vec<CampbellTrack>,
}

/// Internal tracking output: per track, per speed, the matched mode.
pub(crate) struct Tracked {
    pub modes: Vec<Vec<ModeCore>>, // [track][speed]
    pub mac: Vec<Vec<f64>>,
}

/// How many candidate modes are considered for `n` tracks.
fn n_candidates(n: usize) -> usize {
    2 * n + 4
}

/// Index of the candidate best matching a reference shape (greedy score).
pub(crate) fn score(reference: &ModeCore, cand: &ModeCore, trans: &[usize]) -> (f64, f64) {
    let m = whirl::mac(&reference.shape, &cand.shape, trans);
    let f0 = reference.lambda.im.abs().max(1e-12);
    let df = ((cand.lambda.im - reference.lambda.im) / f0).abs().min(1.0);
    (m - 1e-3 * df, m)
}

/// Modes at every speed, solved in parallel (one [`ModalSolver`] per worker
/// thread, rayon), each list cut to the candidates tracking needs.
fn solve_all(
    sys: &RotorSystem,
    lin: Linearization,
    speeds: &[f64],
    keep: usize,
) -> Result<Vec<Vec<ModeCore>>, LinearError> {
    use rayon::prelude::*;
    // Validate and factor once up front, so errors surface before the pool starts.
    ModalSolver::new(sys, lin)?;
    speeds
        .par_iter()
        .map_init(
            || ModalSolver::new(sys, lin),
            |solver, &w| match solver {
                Ok(s) => s.cores(w).map(|(mut c, _, _)| {
                    c.truncate(keep);
                    c
                }),
                Err(e) => Err(e.clone()),
            },
        )
        .collect()
}

/// Follows `n_modes` modes over `speeds` by MAC.
pub(crate) fn track(
    sys: &RotorSystem,
    lin: Linearization,
    speeds: &[f64],
    n_modes: usize,
) -> Result<Tracked, LinearError> {
    let trans = crate::whirl::translational(&sys.dofs);
    let all = solve_all(sys, lin, speeds, n_candidates(n_modes))?;
    let mut modes: Vec<Vec<ModeCore>> = Vec::new();
    let mut macs: Vec<Vec<f64>> = Vec::new();
    for (k, mut cores) in all.into_iter().enumerate() {
        if k == 0 {
            cores.truncate(n_modes);
            for c in cores {
                modes.push(vec![c]);
                macs.push(vec![1.0]);
            }
            continue;
        }
        let nt = modes.len();
        let mut pairs: Vec<(f64, f64, usize, usize)> = Vec::with_capacity(nt * cores.len());
        for (t, hist) in modes.iter().enumerate() {
            let Some(last) = hist.last() else { continue };
            for (c, cand) in cores.iter().enumerate() {
                let (s, m) = score(last, cand, &trans);
                pairs.push((s, m, t, c));
            }
        }
        pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
        let mut t_done = vec![false; nt];
        let mut c_done = vec![false; cores.len()];
        let mut chosen: Vec<Option<(usize, f64)>> = vec![None; nt];
        for (_, m, t, c) in pairs {
            if t_done[t] || c_done[c] {
                continue;
            }
            t_done[t] = true;
            c_done[c] = true;
            chosen[t] = Some((c, m));
        }
        for t in 0..nt {
            match chosen[t] {
                Some((c, m)) => {
                    modes[t].push(cores[c].clone());
                    macs[t].push(m);
                }
                None => {
                    // Fewer modes than tracks: the mode vanished (overdamped). Repeat the
                    // previous record with MAC 0 so that the track stays aligned.
                    let prev = modes[t].last().cloned();
                    if let Some(p) = prev {
                        modes[t].push(p);
                    }
                    macs[t].push(0.0);
                }
            }
        }
    }
    Ok(Tracked { modes, mac: macs })
}

/// Campbell diagram over `speeds_rad_s` for the `n_modes` lowest modes at the first
/// speed, followed by shape (MAC) from speed to speed.
///
/// Speeds may be in any order (they are followed in the order given; increasing is
/// the usual choice) and must be finite; `n_modes` ≥ 1.
pub fn campbell(
    sys: &RotorSystem,
    speeds_rad_s: &[f64],
    n_modes: usize,
    lin: Linearization,
) -> Result<CampbellResult, LinearError> {
    if n_modes == 0 {
        return Err(LinearError::param("n_modes", 0, ">= 1"));
    }
    if speeds_rad_s.is_empty() {
        return Err(LinearError::param("speeds", "[]", "at least one speed"));
    }
    let tr = track(sys, lin, speeds_rad_s, n_modes)?;
    let tracks = tr
        .modes
        .iter()
        .zip(&tr.mac)
        .enumerate()
        .map(|(id, (hist, mac))| CampbellTrack {
            id,
            frequencies_hz: hist.iter().map(|m| m.wd_hz()).collect(),
            wn_hz: hist.iter().map(|m| m.lambda.norm() / (2.0 * PI)).collect(),
            damping_ratios: hist.iter().map(|m| m.zeta()).collect(),
            log_decs: hist
                .iter()
                .map(|m| crate::modal::log_dec(m.zeta()))
                .collect(),
            whirl: hist.iter().map(|m| Whirl::from_share(m.share)).collect(),
            forward_share: hist.iter().map(|m| m.share).collect(),
            mac: mac.clone(),
        })
        .collect();
    Ok(CampbellResult {
        speeds_rad_s: speeds_rad_s.to_vec(),
        speeds_rpm: speeds_rad_s.iter().map(|w| w * 30.0 / PI).collect(),
        linearization: lin,
        tracks,
    })
}
