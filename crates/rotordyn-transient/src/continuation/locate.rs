//! Detection and location of bifurcations between two branch points.
//!
//! Detection: a sign change of a product test function (ψ_fold, ψ_pd,
//! ψ_ns of [`Floquet::test_functions`]). Location: the Illinois variant of
//! the secant method along the arclength s from the earlier point, on the
//! *critical factor* of the kind — μ − 1 for the real multiplier nearest
//! +1, μ + 1 for the real one nearest −1, |μ|² − 1 for the complex pair
//! nearest the unit circle — which is smooth and crosses zero linearly
//! (the products' log-mean magnitude is not). Bisection on the product's
//! sign when the critical factor does not change sign over the bracket.
//! A located point whose critical multiplier is not within 1e-3 of its
//! bifurcation value is discarded (e.g. ψ_ns changing sign because a
//! complex pair met on the real axis inside the circle).

use super::corrector::Context;
use super::*;

/// Iterations of the location at most.
const MAX_LOCATE: usize = 40;
/// A located multiplier must be this close to its bifurcation value.
const ON_CIRCLE: f64 = 1e-3;

fn index(kind: BifurcationKind) -> usize {
    match kind {
        BifurcationKind::Fold => 0,
        BifurcationKind::PeriodDoubling => 1,
        BifurcationKind::NeimarkSacker => 2,
    }
}

/// The kinds whose test function changed sign from `a` to `b`.
pub(super) fn crossed(a: &Floquet, b: &Floquet) -> Vec<BifurcationKind> {
    [
        BifurcationKind::Fold,
        BifurcationKind::PeriodDoubling,
        BifurcationKind::NeimarkSacker,
    ]
    .into_iter()
    .filter(|&k| {
        let (x, y) = (a.test_functions[index(k)], b.test_functions[index(k)]);
        // a complex pair meeting on the real axis changes ψ_ns without
        // crossing the circle: a Neimark–Sacker crossing needs a pair at both ends
        let pairs = k != BifurcationKind::NeimarkSacker || (has_pair(a) && has_pair(b));
        x * y < 0.0 && pairs
    })
    .collect()
}

fn has_pair(f: &Floquet) -> bool {
    f.multipliers
        .iter()
        .any(|m| m.im > 1e-10 * m.modulus().max(1.0))
}

/// The critical factor of `kind` and its multiplier (see the module docs).
pub(super) fn critical_factor(f: &Floquet, kind: BifurcationKind) -> Option<(f64, Multiplier)> {
    let real = |m: &&Multiplier| m.im.abs() <= 1e-10 * m.modulus().max(1.0);
    match kind {
        BifurcationKind::Fold => f
            .multipliers
            .iter()
            .filter(real)
            .min_by(|a, b| (a.re - 1.0).abs().total_cmp(&(b.re - 1.0).abs()))
            .map(|m| (m.re - 1.0, *m)),
        BifurcationKind::PeriodDoubling => f
            .multipliers
            .iter()
            .filter(real)
            .min_by(|a, b| (a.re + 1.0).abs().total_cmp(&(b.re + 1.0).abs()))
            .map(|m| (m.re + 1.0, *m)),
        BifurcationKind::NeimarkSacker => f
            .multipliers
            .iter()
            .filter(|m| m.im > 1e-10 * m.modulus().max(1.0))
            .min_by(|a, b| {
                (a.modulus() - 1.0)
                    .abs()
                    .total_cmp(&(b.modulus() - 1.0).abs())
            })
            .map(|m| (m.modulus().powi(2) - 1.0, *m)),
    }
}

/// Locates a `kind` bifurcation between the point at y0 (tangent τ0) and
/// the one reached with step `ds`; returns it (or `None` when it does not
/// check out) and the map evaluations spent.
pub(super) fn locate(
    ctx: &Context<'_, '_>,
    kind: BifurcationKind,
    (y0, tau0): (&[f64], &[f64]),
    ds: f64,
    (a, b): (&BranchPoint, &BranchPoint),
    periods: usize,
) -> (Option<BifurcationPoint>, u64) {
    let tol = ctx.settings.locate_tolerance;
    let k = index(kind);
    let value = |f: &Floquet| {
        critical_factor(f, kind)
            .map(|c| c.0)
            .unwrap_or(f.test_functions[k])
    };
    let (mut s_lo, mut s_hi) = (0.0, ds);
    let (mut f_lo, mut f_hi) = (value(&a.floquet), value(&b.floquet));
    let (mut p_lo, mut p_hi) = (a.p, b.p);
    let secant_ok = f_lo * f_hi < 0.0;
    let mut g_lo = a.floquet.test_functions[k];
    let mut best: Option<BranchPoint> = None;
    let mut evals = 0u64;
    let mut side = 0i32;
    for _ in 0..MAX_LOCATE {
        if (s_hi - s_lo).abs() <= tol {
            break;
        }
        let s = if secant_ok {
            let s = s_lo - f_lo * (s_hi - s_lo) / (f_hi - f_lo);
            if s > s_lo && s < s_hi {
                s
            } else {
                0.5 * (s_lo + s_hi)
            }
        } else {
            0.5 * (s_lo + s_hi)
        };
        let pred: Vec<f64> = y0.iter().zip(tau0).map(|(y, t)| y + s * t).collect();
        let Ok(solved) = ctx.correct(&pred, tau0, periods) else {
            evals += 2 * (ctx.settings.max_corrector_iterations as u64 + 1);
            break;
        };
        evals += 2 * (solved.iterations as u64 + 1);
        let Ok(pt) = ctx.point(&solved, s) else {
            break;
        };
        let (f, g) = (value(&pt.floquet), pt.floquet.test_functions[k]);
        let lower = if secant_ok {
            f * f_lo > 0.0
        } else {
            g * g_lo > 0.0
        };
        if lower {
            (s_lo, f_lo, g_lo, p_lo) = (s, f, g, pt.p);
            if side == -1 {
                f_hi *= 0.5; // Illinois
            }
            side = -1;
        } else {
            (s_hi, f_hi, p_hi) = (s, f, pt.p);
            if side == 1 {
                f_lo *= 0.5;
            }
            side = 1;
        }
        best = Some(pt);
    }
    let Some(point) = best else {
        return (None, evals);
    };
    let (factor, mu) = match critical_factor(&point.floquet, kind) {
        Some(c) => c,
        None => return (None, evals),
    };
    let near = match kind {
        BifurcationKind::NeimarkSacker => (mu.modulus() - 1.0).abs(),
        _ => factor.abs(),
    };
    if near > ON_CIRCLE {
        return (None, evals);
    }
    (
        Some(BifurcationPoint {
            kind,
            p: point.p,
            p_bracket: (p_hi - p_lo).abs(),
            point,
            after_index: 0,
            multiplier: mu,
        }),
        evals,
    )
}
