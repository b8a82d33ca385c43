//! Following modes from speed to speed (Campbell diagram, critical speeds).
//!
//! A track carries the mode it matched last. At the next speed every track is
//! matched to one candidate mode by the cost
//!
//! ```text
//! cost = (1 − MAC) + |ω_cand − ω_pred| / ω_pred
//! ```
//!
//! where MAC is the modal assurance criterion on the translational DOFs (see
//! `whirl`) and ω_pred the track's damped frequency extrapolated linearly from
//! its last two speeds (frequency continuity). Pairs are assigned in order of
//! increasing cost, each track and each candidate once. Shape decides between
//! modes of similar frequency (a forward and a backward mode crossing keep
//! their tracks: their MAC is ~0); frequency decides where shapes change fast
//! (near-coincident x and y modes of anisotropic bearings mix within a few
//! rad/s of spin, so the MAC with the planar shape at rest drops to ~0.5 while
//! a far-away mode may score 0.8).
//!
//! Where the worst MAC of a step is below [`MAC_REFINE`], the step is bisected
//! (solving the intermediate speed, at most [`MAX_REFINE_DEPTH`] times, i.e.
//! down to 1/64 of the step) and the tracks are followed through the
//! intermediate speeds; the MAC recorded for the step is the worst along the
//! way. A track still below the threshold at the finest step cannot be
//! continued reliably: it is reported in the warnings once and no longer
//! triggers refinement (it is still assigned, after the others).

use crate::error::LinearError;
use crate::modal::{ModalSolver, ModeCore};
use crate::whirl;
use rotordyn_fe::{Linearization, RotorSystem};

/// MAC below which a step is refined.
pub const MAC_REFINE: f64 = 0.9;

/// Largest number of bisections of one step.
pub const MAX_REFINE_DEPTH: u32 = 6;

/// Internal tracking output: per track, per speed, the matched mode.
pub(crate) struct Tracked {
    pub modes: Vec<Vec<ModeCore>>, // [track][speed]
    pub mac: Vec<Vec<f64>>,
    pub warnings: Vec<String>,
}

/// How many candidate modes are considered for `n` tracks.
pub(crate) fn n_candidates(n: usize) -> usize {
    2 * n + 4
}

/// State of one track between speeds.
#[derive(Clone)]
struct TrackState {
    last: ModeCore,
    w_last: f64,
    prev: Option<(f64, f64)>, // (speed, ω_d) one step earlier
    lost: bool,
}

impl TrackState {
    /// ω_d extrapolated linearly to speed `w`.
    fn predict(&self, w: f64) -> f64 {
        let im = self.last.lambda.im;
        match self.prev {
            Some((wp, imp)) if wp != self.w_last => {
                im + (im - imp) / (self.w_last - wp) * (w - self.w_last)
            }
            _ => im,
        }
    }

    fn advance(&mut self, mode: &ModeCore, w: f64) {
        self.prev = Some((self.w_last, self.last.lambda.im));
        self.last = mode.clone();
        self.w_last = w;
    }
}

/// Assignment of the candidates at speed `w` to the tracks: per track the
/// candidate index and its MAC (`None`: no candidate left).
fn assign(
    states: &[TrackState],
    cands: &[ModeCore],
    w: f64,
    trans: &[usize],
) -> Vec<Option<(usize, f64)>> {
    let mut pairs: Vec<(bool, f64, f64, usize, usize)> =
        Vec::with_capacity(states.len() * cands.len());
    for (t, st) in states.iter().enumerate() {
        let pred = st.predict(w);
        let scale = pred.abs().max(st.last.lambda.im.abs()).max(1e-12);
        for (c, cand) in cands.iter().enumerate() {
            let m = whirl::mac(&st.last.shape, &cand.shape, trans);
            let df = ((cand.lambda.im - pred) / scale).abs();
            pairs.push((st.lost, (1.0 - m) + df, m, t, c));
        }
    }
    // Tracks still followed first, then by cost; ties by index (deterministic).
    pairs.sort_by(|a, b| {
        a.0.cmp(&b.0)
            .then(a.1.total_cmp(&b.1))
            .then(a.3.cmp(&b.3))
            .then(a.4.cmp(&b.4))
    });
    let mut t_done = vec![false; states.len()];
    let mut c_done = vec![false; cands.len()];
    let mut chosen = vec![None; states.len()];
    for (_, _, m, t, c) in pairs {
        if t_done[t] || c_done[c] {
            continue;
        }
        t_done[t] = true;
        c_done[c] = true;
        chosen[t] = Some((c, m));
    }
    chosen
}

/// Sequential part of the tracking: a solver for intermediate speeds.
struct Refiner<'s, 'a> {
    solver: &'s mut ModalSolver<'a>,
    keep: usize,
    trans: Vec<usize>,
}

impl Refiner<'_, '_> {
    /// Matches the tracks at `w_a` (states) to the candidates at `w_b`,
    /// bisecting while the worst MAC of a followed track is below
    /// [`MAC_REFINE`]. Returns the assignment at `w_b`, the worst MAC per
    /// track along the way and the finest step used.
    #[allow(clippy::type_complexity)]
    fn step(
        &mut self,
        states: &[TrackState],
        w_a: f64,
        w_b: f64,
        cands_b: &[ModeCore],
        depth: u32,
    ) -> Result<(Vec<Option<(usize, f64)>>, Vec<f64>, f64), LinearError> {
        let a = assign(states, cands_b, w_b, &self.trans);
        let macs: Vec<f64> = a.iter().map(|x| x.map_or(0.0, |(_, m)| m)).collect();
        let weak = states
            .iter()
            .zip(&macs)
            .any(|(st, &m)| !st.lost && m < MAC_REFINE);
        if !weak || depth >= MAX_REFINE_DEPTH {
            return Ok((a, macs, (w_b - w_a).abs()));
        }
        let w_m = 0.5 * (w_a + w_b);
        let (mut cands_m, _, _) = self.solver.cores(w_m)?;
        cands_m.truncate(self.keep);
        let (am, macs_m, h1) = self.step(states, w_a, w_m, &cands_m, depth + 1)?;
        let mut mid = states.to_vec();
        for (st, x) in mid.iter_mut().zip(&am) {
            if let Some((c, _)) = x {
                st.advance(&cands_m[*c], w_m);
            }
        }
        let (ab, macs_b, h2) = self.step(&mid, w_m, w_b, cands_b, depth + 1)?;
        let worst = macs_m.iter().zip(&macs_b).map(|(a, b)| a.min(*b)).collect();
        Ok((ab, worst, h1.min(h2)))
    }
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

/// Follows the `n_modes` lowest modes at the first speed over `speeds` (rad/s).
pub(crate) fn track(
    sys: &RotorSystem,
    lin: Linearization,
    speeds: &[f64],
    n_modes: usize,
) -> Result<Tracked, LinearError> {
    let keep = n_candidates(n_modes);
    let all = solve_all(sys, lin, speeds, keep)?;
    let mut solver = ModalSolver::new(sys, lin)?;
    let trans = solver.translational().to_vec();
    let mut refiner = Refiner {
        solver: &mut solver,
        keep,
        trans,
    };
    let mut modes: Vec<Vec<ModeCore>> = Vec::new();
    let mut macs: Vec<Vec<f64>> = Vec::new();
    let mut states: Vec<TrackState> = Vec::new();
    let mut warnings = Vec::new();
    let mut iter = all.into_iter().zip(speeds.iter().copied());
    let mut w_a = speeds.first().copied().unwrap_or(0.0);
    if let Some((mut first, w0)) = iter.next() {
        first.truncate(n_modes);
        for c in first {
            states.push(TrackState {
                last: c.clone(),
                w_last: w0,
                prev: None,
                lost: false,
            });
            modes.push(vec![c]);
            macs.push(vec![1.0]);
        }
    }
    for (cores, w) in iter {
        let (a, worst, h) = refiner.step(&states, w_a, w, &cores, 0)?;
        for t in 0..states.len() {
            match a[t] {
                Some((c, _)) => {
                    states[t].advance(&cores[c], w);
                    modes[t].push(cores[c].clone());
                }
                None => {
                    // Fewer modes than tracks: the mode vanished (overdamped). Repeat the
                    // previous record with MAC 0 so that the track stays aligned.
                    let prev = modes[t].last().cloned();
                    if let Some(p) = prev {
                        modes[t].push(p);
                    }
                }
            }
            macs[t].push(worst[t]);
            if !states[t].lost && worst[t] < MAC_REFINE {
                states[t].lost = true;
                warnings.push(match a[t] {
                    Some(_) => format!(
                        "track {t} cannot be followed reliably from {w_a} to {w} rad/s: \
                         best MAC {:.3} < {MAC_REFINE} even with the step refined to {h:.3e} rad/s \
                         (the mode may turn overdamped or veer); later values of this track \
                         may belong to another mode",
                        worst[t]
                    ),
                    None => format!(
                        "track {t} ends between {w_a} and {w} rad/s: no mode left to continue it \
                         (it turned overdamped or left the {keep} lowest modes)"
                    ),
                });
            }
        }
        w_a = w;
    }
    Ok(Tracked {
        modes,
        mac: macs,
        warnings,
    })
}
