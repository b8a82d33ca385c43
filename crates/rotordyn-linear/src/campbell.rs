//! Campbell diagram: natural frequencies against spin speed, with modes followed
//! by shape rather than by index.
//!
//! At each speed the modes are matched to the tracks of the previous speed by
//! shape (MAC on the translational DOFs) and frequency continuity together,
//! with the speed step bisected where the best MAC drops (see `tracking`).
//! Because forward and backward shapes are orthogonal, a forward and a backward
//! mode that cross in frequency keep their tracks. Each track records the
//! (worst) MAC of every step; tracks that cannot be continued are listed in
//! [`CampbellResult::warnings`]. The eigenproblems of the given speeds are
//! independent and solved in parallel (rayon); the matching and the refinement
//! solves are sequential.
//!
//! [`campbell_with_criticals`] also returns the critical speeds ω_d(Ω) = kΩ
//! the diagram's markers show, from the tracked curves themselves: every
//! sign change of ω_d − kΩ between two given speeds of a track brackets a
//! crossing, which is refined with Brent exactly as [`critical_speeds`]
//! does (relative tolerance 1e-10 in Ω, each evaluation one eigen-solve).
//! Only those few brackets cost extra solves; the tracks' solves are reused,
//! instead of a second tracking over a grid of its own. The markers are the
//! crossings of the tracked modes inside the given speed range; a crossing
//! two given speeds bracket twice (a track crossing kΩ and back between
//! them) is not seen, as on the full search's grid.
//!
//! [`critical_speeds`]: crate::critical_speeds

use crate::critical::{refine_crossings, CriticalSpeed};
use crate::error::LinearError;
use crate::modal::ModeCore;
use crate::tracking::{n_candidates, track, Tracked};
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
    /// MAC with the track's shape at the previous speed (1 at the first speed;
    /// the worst along the intermediate speeds where the step was refined).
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
    /// Tracks that could not be followed reliably (weak MAC after refining the
    /// step, or no mode left), one sentence each; empty when all went well.
    #[serde(default)]
    pub warnings: Vec<String>,
}

/// Greedy score MAC − 10⁻³·|Δf|/f of a candidate against a reference shape
/// (critical-speed refinement inside a bracket: the small frequency term only
/// breaks ties between equally similar shapes). Returns (score, MAC).
pub(crate) fn score(reference: &ModeCore, cand: &ModeCore, trans: &[usize]) -> (f64, f64) {
    let m = whirl::mac(&reference.shape, &cand.shape, trans);
    let f0 = reference.lambda.im.abs().max(1e-12);
    let df = ((cand.lambda.im - reference.lambda.im) / f0).abs().min(1.0);
    (m - 1e-3 * df, m)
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
    Ok(tracked(sys, speeds_rad_s, n_modes, lin)?.0)
}

/// [`campbell`] and the crossings ω_d(Ω) = kΩ of its tracks (`harmonic` = k > 0,
/// 1 for unbalance), refined to a relative tolerance of 1e-10 in Ω (see the
/// module documentation), sorted by speed. The tracks are those of
/// [`campbell`], bit for bit.
pub fn campbell_with_criticals(
    sys: &RotorSystem,
    speeds_rad_s: &[f64],
    n_modes: usize,
    lin: Linearization,
    harmonic: f64,
) -> Result<(CampbellResult, Vec<CriticalSpeed>), LinearError> {
    if !(harmonic.is_finite() && harmonic > 0.0) {
        return Err(LinearError::param("harmonic", harmonic, "> 0"));
    }
    let (r, tr) = tracked(sys, speeds_rad_s, n_modes, lin)?;
    let rel_tol = crate::CriticalOptions::new((0.0, 1.0)).rel_tol;
    let crit = refine_crossings(
        sys,
        lin,
        speeds_rad_s,
        &tr.modes,
        harmonic,
        rel_tol,
        n_candidates(n_modes),
    )?;
    Ok((r, crit))
}

/// The Campbell result and the tracked modes it was made from.
fn tracked(
    sys: &RotorSystem,
    speeds_rad_s: &[f64],
    n_modes: usize,
    lin: Linearization,
) -> Result<(CampbellResult, Tracked), LinearError> {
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
    let r = CampbellResult {
        speeds_rad_s: speeds_rad_s.to_vec(),
        speeds_rpm: speeds_rad_s.iter().map(|w| w * 30.0 / PI).collect(),
        linearization: lin,
        tracks,
        warnings: tr.warnings.clone(),
    };
    Ok((r, tr))
}
