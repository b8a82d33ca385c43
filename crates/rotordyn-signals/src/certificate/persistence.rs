//! Persistence of a verdict over a longer run (see the module docs of
//! [`super`]).
//!
//! The run's kept window is the *first part*; a continuation of the same
//! length from its final state is the *last part*. When their verdicts
//! differ, the section is still moving toward its final state: with the
//! final period n the distance d_k = |P(k+n) − P(k)| of the section points
//! from their n-periodic repeat contracts as e^{μk} (k in revolutions; for a
//! decaying ½X component B e^{μk}(−1)^k, d_k = B e^{μk}(1 + e^μ) exactly).
//! μ is the least-squares slope of ln d_k over the points where d_k is above
//! 1 % of the classifier's tolerance (tol·S, S the motion's scale): the
//! contraction that decides the verdict, not the plateau of integration
//! noise it ends on. Contracting by a factor 1/tol takes ln(1/tol)/|μ|
//! revolutions.

use super::Outcome;
use crate::classify::{Classification, Motion};
use serde::{Deserialize, Serialize};

/// The persistence evidence.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Persistence {
    /// Verdict of the first kept part.
    pub first: Motion,
    /// Verdict of the last part.
    pub last: Motion,
    /// Revolutions of the first and of the last part.
    pub revolutions: (usize, usize),
    /// Contraction rate μ of the section toward the final period, per
    /// revolution (negative: contracting), when the verdicts differ.
    pub contraction_per_rev: Option<f64>,
    /// ln(1/tol)/|μ|: revolutions to contract by 1/tol.
    pub revs_per_tolerance: Option<f64>,
    /// ln(d_end/(tol·S))/|μ|: revolutions still needed from the last
    /// mismatch d_end down to tol of the motion's scale S.
    pub revs_remaining: Option<f64>,
    /// Order amplitudes ([`super::FEATURE_ORDERS`]) of the first and of the
    /// last part, when the caller has them: a spectral view of the same
    /// contraction (a decaying component's amplitude over two adjacent equal
    /// windows falls by e^{μL}, L revolutions per window).
    #[serde(default)]
    pub order_amplitudes: Option<[[f64; 6]; 2]>,
}

/// Least-squares slope of ln d_k against k, d_k = |P(k+n) − P(k)|, over the
/// points with d_k > `floor` (None with fewer than 16 such points).
pub fn contraction_rate(section: &[f64], n: usize, floor: f64) -> Option<f64> {
    if n == 0 || section.len() <= n {
        return None;
    }
    let pts: Vec<(f64, f64)> = (0..section.len() - n)
        .filter_map(|k| {
            let d = (section[k + n] - section[k]).abs();
            (d > floor && d.is_finite()).then(|| (k as f64, d.ln()))
        })
        .collect();
    if pts.len() < 16 {
        return None;
    }
    let m = pts.len() as f64;
    let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
    let (mx, my) = (sx / m, sy / m);
    let (sxy, sxx) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x - mx) * (y - my), b + (x - mx) * (x - mx))
    });
    (sxx > 0.0).then(|| sxy / sxx)
}

/// Number of revolutions covered by the points above `floor` (first to last).
fn contracting_span(section: &[f64], n: usize, floor: f64) -> f64 {
    let above: Vec<usize> = (0..section.len().saturating_sub(n))
        .filter(|&k| (section[k + n] - section[k]).abs() > floor)
        .collect();
    match (above.first(), above.last()) {
        (Some(a), Some(b)) => (b - a) as f64,
        _ => 0.0,
    }
}

/// Judges the verdicts of the first kept part and the last part.
/// `section`: the whole section of both parts in order (displacement),
/// `scale`: the motion's displacement scale, `tol`: the classifier's
/// relative tolerance. Returns the finding (None: persistent) and the
/// evidence.
pub fn judge_persistence(
    first: &Classification,
    last: &Classification,
    revolutions: (usize, usize),
    section: &[f64],
    scale: f64,
    tol: f64,
) -> (Option<Outcome>, Persistence) {
    let (a, b) = (first.verdict, last.verdict);
    let mut p = Persistence {
        first: a,
        last: b,
        revolutions,
        contraction_per_rev: None,
        revs_per_tolerance: None,
        revs_remaining: None,
        order_amplitudes: None,
    };
    // both parts periodic with the same period: persistent
    if a == b && a != Motion::Undetermined {
        return (None, p);
    }
    let rounding = 1e3 * f64::EPSILON * section.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let floor = rounding.max(0.01 * tol * scale);
    // the smallest period toward which the section contracts: n = 1 … the
    // last part's period (or best candidate), a fit over a decay of at
    // least ×10
    let n_max = match (b, a) {
        (Motion::Period(n), _) | (_, Motion::Period(n)) => n,
        _ => last.numbers.best_period_candidate.map_or(2, |c| c.0),
    }
    .clamp(1, 32) as usize;
    let found = (1..=n_max).find_map(|n| {
        let mu = contraction_rate(section, n, floor)?;
        let span = contracting_span(section, n, floor);
        (mu < 0.0 && mu.abs() * span >= 10f64.ln()).then_some((n, mu))
    });
    if a == b && found.is_none() {
        // undetermined in both parts and no contraction: no finding here
        return (None, p);
    }
    let (n, mu) = match found {
        Some((n, mu)) => (n, Some(mu)),
        None => (n_max, None),
    };
    p.contraction_per_rev = mu;
    match mu {
        Some(mu) if mu < 0.0 => {
            let per_tol = (1.0 / tol).ln() / mu.abs();
            let d_end = section
                .len()
                .checked_sub(n + 1)
                .map(|k| (section[k + n] - section[k]).abs())
                .unwrap_or(0.0);
            let remaining = ((d_end / (tol * scale)).ln() / mu.abs()).max(0.0);
            p.revs_per_tolerance = Some(per_tol);
            p.revs_remaining = Some(remaining);
            (
                Some(Outcome::Transient(format!(
                    "{a} over the first {} kept revolutions, {b} over the next {}: a slow transient; the section contracts toward period-{n} at μ = {mu:.3e} per revolution, so contracting by 1/tol = {:.0e} takes ln(1/tol)/|μ| = {per_tol:.0} revolutions ({remaining:.0} more from here)",
                    revolutions.0,
                    revolutions.1,
                    1.0 / tol
                ))),
                p,
            )
        }
        _ => (
            Some(Outcome::Unresolved(format!(
                "{a} in the first kept part but {b} in the last part, and the section does not contract toward period-{n}"
            ))),
            p,
        ),
    }
}
