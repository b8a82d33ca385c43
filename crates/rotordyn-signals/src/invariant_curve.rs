//! Recognising a closed invariant curve (the section of a 2-torus) from a
//! few hundred Poincaré points.
//!
//! A quasi-periodic motion with two incommensurate frequencies meets the
//! once-per-revolution section on a closed curve, visited by an irrational
//! rotation: each revolution moves the point along the curve by the same
//! angle 2πρ on average (ρ the rotation number). The nearest-neighbour
//! dimension needs thousands of points to tell a curve (D = 1) from a
//! filled area (D = 2); the geometry below needs a few hundred:
//!
//! 1. normalise the section (displacement and velocity each by its span;
//!    a 1-D section is lifted to the delay plane (P_k, P_{k+1})) and take the
//!    angle θ_k and radius r_k of every point about the centroid;
//! 2. **closed and dense**: ordered by angle, the largest angular gap is at
//!    most [`MAX_GAP_FACTOR`] times the mean gap 2π/N (N points spread along
//!    the curve; a period-p orbit leaves gaps of 2π/p);
//! 3. **smooth**: ordered by angle, the radius varies little from point to
//!    neighbour: the median |r_{i+1} − r_i| is at most [`MAX_ROUGHNESS`] of
//!    the mean radius (a curve star-shaped about its centroid is a
//!    continuous r(θ); a chaotic cloud jumps by O(its width));
//! 4. **a rotation number exists**: the per-revolution turn
//!    Δθ_k = θ_{k+1} − θ_k (wrapped to (−π, π]) keeps one sign for at least
//!    [`MIN_SAME_SIGN`] of the revolutions; ρ = |mean Δθ|/2π ∈ (0, ½] (mod 1,
//!    up to orientation).
//!
//! That ρ is irrational-looking is the classifier's part: no period ≤
//! `max_period` was found before the curve is looked for.

use crate::poincare::PoincareSection;
use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

/// Largest angular gap, in mean gaps 2π/N, of a dense closed curve.
pub const MAX_GAP_FACTOR: f64 = 10.0;

/// Largest median radius step between angular neighbours, fraction of the
/// mean radius, of a smooth curve.
pub const MAX_ROUGHNESS: f64 = 0.05;

/// Smallest share of revolutions turning the same way for a rotation
/// number to exist.
pub const MIN_SAME_SIGN: f64 = 0.95;

/// Fewest points the test is made on.
pub const MIN_POINTS: usize = 100;

/// The numbers of a section recognised as a closed curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClosedCurve {
    /// Points used (the last ≤ 2000).
    pub points: usize,
    /// Rotation number ρ ∈ (0, ½] (mod 1, up to orientation).
    pub rotation_number: f64,
    /// Largest angular gap / mean gap (2π/N).
    pub max_gap: f64,
    /// Median radius step between angular neighbours / mean radius.
    pub roughness: f64,
    /// Share of revolutions turning with the majority.
    pub same_sign: f64,
}

fn span(v: &[f64]) -> f64 {
    let (lo, hi) = v
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
            (a.min(x), b.max(x))
        });
    if hi > lo {
        hi - lo
    } else {
        0.0
    }
}

fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(TAU);
    if w > PI {
        w - TAU
    } else {
        w
    }
}

/// The closed-curve numbers of `section`, or None when its points are not a
/// dense smooth closed curve with a rotation number (see the module docs).
pub fn closed_curve(section: &PoincareSection) -> Option<ClosedCurve> {
    let n = section.x.len().min(2000);
    if n < MIN_POINTS || section.x.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let x = &section.x[section.x.len() - n..];
    let sx = span(x);
    if sx <= 0.0 {
        return None;
    }
    let pts: Vec<[f64; 2]> = match &section.v {
        Some(v) if v.len() == section.x.len() && v.iter().all(|a| a.is_finite()) => {
            let v = &v[v.len() - n..];
            let sv = span(v);
            if sv <= 0.0 {
                return None;
            }
            x.iter().zip(v).map(|(a, b)| [a / sx, b / sv]).collect()
        }
        _ => x.windows(2).map(|w| [w[0] / sx, w[1] / sx]).collect(),
    };
    let m = pts.len() as f64;
    let c = pts
        .iter()
        .fold([0.0, 0.0], |s, p| [s[0] + p[0] / m, s[1] + p[1] / m]);
    let polar: Vec<(f64, f64)> = pts
        .iter()
        .map(|p| {
            let (dx, dy) = (p[0] - c[0], p[1] - c[1]);
            (dy.atan2(dx), dx.hypot(dy))
        })
        .collect();
    let r_mean = polar.iter().map(|p| p.1).sum::<f64>() / m;
    if r_mean <= 0.0 {
        return None;
    }
    // rotation: per-revolution turn in time order
    let turns: Vec<f64> = polar.windows(2).map(|w| wrap(w[1].0 - w[0].0)).collect();
    let pos = turns.iter().filter(|t| **t > 0.0).count() as f64;
    let same_sign = pos.max(turns.len() as f64 - pos) / turns.len() as f64;
    let rho = (turns.iter().sum::<f64>() / turns.len() as f64).abs() / TAU;
    // geometry: ordered by angle
    let mut by_angle = polar.clone();
    by_angle.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut max_gap = TAU - (by_angle[by_angle.len() - 1].0 - by_angle[0].0);
    let mut steps = Vec::with_capacity(by_angle.len());
    for w in by_angle.windows(2) {
        max_gap = max_gap.max(w[1].0 - w[0].0);
        steps.push((w[1].1 - w[0].1).abs());
    }
    steps.push((by_angle[0].1 - by_angle[by_angle.len() - 1].1).abs());
    steps.sort_by(f64::total_cmp);
    let roughness = steps[steps.len() / 2] / r_mean;
    let max_gap = max_gap / (TAU / m);
    let curve = ClosedCurve {
        points: pts.len(),
        rotation_number: rho,
        max_gap,
        roughness,
        same_sign,
    };
    (max_gap <= MAX_GAP_FACTOR
        && roughness <= MAX_ROUGHNESS
        && same_sign >= MIN_SAME_SIGN
        && rho > 0.0)
        .then_some(curve)
}
