//! Orbit shape: ellipse or "trapezoidal"/clipped orbit.
//!
//! A linear synchronous orbit is an ellipse. Two numbers tell a clipped orbit (flat
//! sides, as when the loose pedestal hits its stop) from an ellipse:
//!
//! **Ellipse residual.** The centred, scaled points (u, v) are fitted in least squares
//! by the conic Q(u, v) = a u² + b uv + c v² + d u + e v − 1 = 0 (the centroid is inside
//! the orbit, so the constant can be fixed). For each point the Sampson distance
//! Q/|∇Q| approximates the geometric distance to the conic; the residual is
//! rms(Q/|∇Q|) divided by the mean semi-axis of the fitted ellipse. It is ≈ 1e-15 for
//! an exact ellipse, O(1e-2) for a visibly clipped or two-loop orbit. When the fitted
//! conic is not an ellipse (b² ≥ 4ac) or the points are collinear, no ellipse is
//! reported.
//!
//! **Dwell (clipping) ratio.** For each coordinate and each extreme (top/bottom) the
//! fraction of samples lying within `band`·(max − min) of that extreme is divided by the
//! same fraction for a sinusoid, acos(1 − 2·band)/π. Uniformly sampled, the fraction of
//! samples is the fraction of time. The ratio is 1 for a sinusoid (any ellipse), > 1
//! when the motion dwells at the extreme (flat side: a cosine clipped at 0.8 of its
//! amplitude gives ≈ 3.4 with band = 0.01), < 1 at a sharp peak. The
//! `clipping_index` is the largest of the four ratios.

use crate::error::{check_finite, Result, SignalError};
use serde::{Deserialize, Serialize};

/// Best-fit ellipse of an orbit, in the units of the signals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EllipseFit {
    /// Centre (x, y).
    pub center: [f64; 2],
    /// Semi-major axis.
    pub semi_major: f64,
    /// Semi-minor axis.
    pub semi_minor: f64,
    /// Angle of the major axis from the x axis, rad, in (−π/2, π/2].
    pub angle_rad: f64,
    /// rms Sampson distance / mean semi-axis (dimensionless).
    pub relative_residual: f64,
}

/// Orbit shape measures (see module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrbitShape {
    /// Best-fit ellipse, when the fitted conic is an ellipse.
    pub ellipse: Option<EllipseFit>,
    /// Dwell ratio at max x.
    pub x_top_dwell_ratio: f64,
    /// Dwell ratio at min x.
    pub x_bottom_dwell_ratio: f64,
    /// Dwell ratio at max y.
    pub y_top_dwell_ratio: f64,
    /// Dwell ratio at min y.
    pub y_bottom_dwell_ratio: f64,
    /// Largest of the four dwell ratios.
    pub clipping_index: f64,
    /// Band used, fraction of peak-to-peak.
    pub band: f64,
}

/// Solves the n×n system `a x = b` in place by Gaussian elimination with partial
/// pivoting; returns None when singular.
fn solve_small<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> Option<[f64; N]> {
    for col in 0..N {
        let piv = (col..N).max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))?;
        if a[piv][col].abs() < 1e-14 * (1.0 + a[col][col].abs()) {
            return None;
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..N {
            let f = a[r][col] / a[col][col];
            for c in col..N {
                a[r][c] -= f * a[col][c];
            }
            b[r] -= f * b[col];
        }
    }
    let mut x = [0.0; N];
    for r in (0..N).rev() {
        let mut s = b[r];
        for c in r + 1..N {
            s -= a[r][c] * x[c];
        }
        x[r] = s / a[r][r];
    }
    Some(x)
}

/// Least-squares ellipse through the orbit points (x_i, y_i); None when the fitted
/// conic is not an ellipse or the points are degenerate. Errors on length mismatch,
/// fewer than 5 points or non-finite samples.
pub fn fit_ellipse(x: &[f64], y: &[f64]) -> Result<Option<EllipseFit>> {
    if x.len() != y.len() {
        return Err(SignalError::LengthMismatch {
            what: "orbit x vs y",
            a: x.len(),
            b: y.len(),
        });
    }
    if x.len() < 5 {
        return Err(SignalError::TooShort {
            what: "ellipse fit",
            found: x.len(),
            needed: 5,
        });
    }
    check_finite("orbit x", x)?;
    check_finite("orbit y", y)?;
    let n = x.len() as f64;
    let mx = x.iter().sum::<f64>() / n;
    let my = y.iter().sum::<f64>() / n;
    let s = (x
        .iter()
        .zip(y)
        .map(|(a, b)| (a - mx).powi(2) + (b - my).powi(2))
        .sum::<f64>()
        / n)
        .sqrt();
    if s <= 0.0 || !s.is_finite() {
        return Ok(None);
    }
    let mut ata = [[0.0; 5]; 5];
    let mut atb = [0.0; 5];
    for (xi, yi) in x.iter().zip(y) {
        let u = (xi - mx) / s;
        let v = (yi - my) / s;
        let r = [u * u, u * v, v * v, u, v];
        for i in 0..5 {
            for j in 0..5 {
                ata[i][j] += r[i] * r[j];
            }
            atb[i] += r[i];
        }
    }
    let Some([a, b, c, d, e]) = solve_small(ata, atb) else {
        return Ok(None);
    };
    let det = a * c - 0.25 * b * b;
    if det <= 0.0 {
        return Ok(None);
    }
    // centre: 2A p0 + g = 0
    let u0 = (-(c * d) + 0.5 * b * e) / (2.0 * det);
    let v0 = (-(a * e) + 0.5 * b * d) / (2.0 * det);
    // Q(p0 + r) = rᵀA r + Q(p0): the ellipse is rᵀA r = μ = −Q(p0).
    let mu = 1.0 - (a * u0 * u0 + b * u0 * v0 + c * v0 * v0 + d * u0 + e * v0);
    let tr = a + c;
    let disc = ((a - c).powi(2) + b * b).sqrt();
    let l1 = 0.5 * (tr + disc);
    let l2 = 0.5 * (tr - disc);
    if l2 <= 0.0 || mu <= 0.0 {
        return Ok(None);
    }
    let semi_minor = (mu / l1).sqrt() * s;
    let semi_major = (mu / l2).sqrt() * s;
    let angle_rad = 0.5 * (-b).atan2(c - a);
    let mut sum = 0.0;
    for (xi, yi) in x.iter().zip(y) {
        let u = (xi - mx) / s;
        let v = (yi - my) / s;
        let q = a * u * u + b * u * v + c * v * v + d * u + e * v - 1.0;
        let gu = 2.0 * a * u + b * v + d;
        let gv = b * u + 2.0 * c * v + e;
        let g = (gu * gu + gv * gv).sqrt();
        let dist = if g > 0.0 { q / g } else { 0.0 };
        sum += dist * dist;
    }
    let rms = (sum / n).sqrt() * s;
    Ok(Some(EllipseFit {
        center: [mx + u0 * s, my + v0 * s],
        semi_major,
        semi_minor,
        angle_rad,
        relative_residual: rms / (0.5 * (semi_major + semi_minor)),
    }))
}

/// Fraction of samples within `band`·(max − min) of the max (`top`) or min, divided
/// by the sinusoid's fraction acos(1 − 2 band)/π.
fn dwell_ratio(x: &[f64], band: f64, top: bool) -> f64 {
    let max = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = x.iter().cloned().fold(f64::INFINITY, f64::min);
    let w = band * (max - min);
    if w.is_nan() || w <= 0.0 {
        return 1.0;
    }
    let count = x
        .iter()
        .filter(|&&v| if top { v >= max - w } else { v <= min + w })
        .count();
    let frac = count as f64 / x.len() as f64;
    frac / ((1.0 - 2.0 * band).acos() / std::f64::consts::PI)
}

/// Orbit shape of (x, y) with dwell band `band` ∈ (0, 0.5) (0.01 recommended).
pub fn orbit_shape(x: &[f64], y: &[f64], band: f64) -> Result<OrbitShape> {
    if !(band > 0.0 && band < 0.5) {
        return Err(SignalError::InvalidArgument {
            name: "band",
            value: band,
            allowed: "0 < band < 0.5",
        });
    }
    let ellipse = fit_ellipse(x, y)?;
    let r = [
        dwell_ratio(x, band, true),
        dwell_ratio(x, band, false),
        dwell_ratio(y, band, true),
        dwell_ratio(y, band, false),
    ];
    Ok(OrbitShape {
        ellipse,
        x_top_dwell_ratio: r[0],
        x_bottom_dwell_ratio: r[1],
        y_top_dwell_ratio: r[2],
        y_bottom_dwell_ratio: r[3],
        clipping_index: r.iter().cloned().fold(0.0, f64::max),
        band,
    })
}
