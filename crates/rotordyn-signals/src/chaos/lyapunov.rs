//! Largest Lyapunov exponent.
//!
//! **Rosenstein's method** (M. T. Rosenstein, J. J. Collins, C. J. De Luca, Physica D
//! 65 (1993) 117–134) for a measured series x_i sampled every Δt:
//!
//! 1. delay-embed with dimension m and delay τ ([`super::embedding`]);
//! 2. for each reference point X_i find its nearest neighbour X_ĵ (Euclidean) with
//!    |i − ĵ| > w, the Theiler window (default: the mean period, 1/(power-weighted mean
//!    frequency), so that the neighbour lies on another pass of the trajectory);
//! 3. follow both for k = 0 … k_max steps: y(k) = mean_i ln ‖X_{i+k} − X_{ĵ+k}‖;
//! 4. λ = least-squares slope of y(k) against kΔt over the linear region.
//!
//! The linear region is chosen automatically: with Δ = y_sat − y(0), y_sat the mean of
//! y over the last quarter of k, the fit runs from the first k with
//! y ≥ y(0) + 0.1Δ to the first k with y ≥ y(0) + 0.7Δ (at least 3 points); when
//! Δ ≤ 0.5 (less than e^{0.5} growth: no divergence), the slope over all k is
//! reported (≈ 0 for regular motion). Units: 1/s (per unit of the time axis Δt).
//!
//! Distances are floored at `distance_floor`·(max x − min x) (default 1e-8) before
//! the logarithm: for exactly periodic data the neighbours coincide to round-off and
//! the growth of round-off is not a Lyapunov exponent; with the floor y(k) stays flat.
//!
//! Nearest neighbours are found exactly, by sorting the points on their first
//! coordinate and scanning outwards until the coordinate gap exceeds the best
//! distance. At most `max_reference` reference points (evenly strided) are used.
//!
//! **Two-trajectory estimate** (Benettin): a simulator integrates a second trajectory
//! at distance d₀, renormalises it every interval T and records the separations d_k
//! before each renormalisation: λ = Σ ln(d_k/d₀) / (K T). [`lyapunov_from_renormalisations`]
//! wraps such a record; a value computed elsewhere can be wrapped with
//! [`LyapunovExponent::two_trajectory`].

use super::embedding::{choose_delay, DelayChoice};
use crate::error::{check_finite, check_positive, Result, SignalError};
use serde::{Deserialize, Serialize};

/// How an exponent was obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LyapunovMethod {
    /// Rosenstein's method on a delay embedding.
    Rosenstein,
    /// Two nearby trajectories integrated by the simulator (Benettin).
    TwoTrajectory,
}

/// A largest-Lyapunov-exponent estimate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LyapunovExponent {
    /// λ in 1/s (positive: exponential divergence, chaos).
    pub per_second: f64,
    /// How it was obtained.
    pub method: LyapunovMethod,
    /// Time span the estimate averages over, s.
    pub averaging_time_s: f64,
}

impl LyapunovExponent {
    /// Wraps a two-trajectory estimate λ (1/s) averaged over `averaging_time_s`.
    pub fn two_trajectory(per_second: f64, averaging_time_s: f64) -> Self {
        Self {
            per_second,
            method: LyapunovMethod::TwoTrajectory,
            averaging_time_s,
        }
    }

    /// λ per revolution, λ/f_rev (dimensionless growth exponent per shaft turn).
    pub fn per_revolution(&self, rev_hz: f64) -> f64 {
        self.per_second / rev_hz
    }
}

/// Benettin estimate from a renormalisation record: `d0` the initial separation,
/// `separations` the separations just before each renormalisation, `interval_s` the
/// time between renormalisations. Errors on empty record, non-positive values.
pub fn lyapunov_from_renormalisations(
    d0: f64,
    separations: &[f64],
    interval_s: f64,
) -> Result<LyapunovExponent> {
    check_positive("d0", d0)?;
    check_positive("interval_s", interval_s)?;
    if separations.is_empty() {
        return Err(SignalError::TooShort {
            what: "two-trajectory Lyapunov record",
            found: 0,
            needed: 1,
        });
    }
    let mut s = 0.0;
    for &d in separations {
        check_positive("separation", d)?;
        s += (d / d0).ln();
    }
    let t = separations.len() as f64 * interval_s;
    Ok(LyapunovExponent::two_trajectory(s / t, t))
}

/// Options of [`rosenstein`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RosensteinOptions {
    /// Embedding dimension m (default 4).
    pub dim: usize,
    /// Delay choice (default: first zero of the autocorrelation).
    pub delay: DelayChoice,
    /// Theiler window w in samples (None: the mean period).
    pub theiler: Option<usize>,
    /// Number of divergence steps k_max (None: 3 Theiler windows, at least 20).
    pub max_steps: Option<usize>,
    /// Maximum number of reference points (default 2000).
    pub max_reference: usize,
    /// Fixed fit range [k_a, k_b] in steps (None: automatic).
    pub fit_range: Option<(usize, usize)>,
    /// Distance floor relative to the signal range (default 1e-8).
    pub distance_floor: f64,
}

impl Default for RosensteinOptions {
    fn default() -> Self {
        Self {
            dim: 4,
            delay: DelayChoice::AutocorrelationZero,
            theiler: None,
            max_steps: None,
            max_reference: 2000,
            fit_range: None,
            distance_floor: 1e-8,
        }
    }
}

/// Result of [`rosenstein`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RosensteinResult {
    /// The estimate.
    pub exponent: LyapunovExponent,
    /// Embedding delay used, samples.
    pub delay: usize,
    /// Embedding dimension.
    pub dim: usize,
    /// Theiler window used, samples.
    pub theiler: usize,
    /// Mean log divergence y(k), k = 0 … k_max.
    pub divergence: Vec<f64>,
    /// Fit range [k_a, k_b] (inclusive).
    pub fit_range: (usize, usize),
    /// Sampling interval Δt, s.
    pub dt_s: f64,
}

/// Mean period in samples: 1/(power-weighted mean frequency) of the series, from its
/// rectangular-window periodogram (DC excluded).
fn mean_period_samples(x: &[f64]) -> usize {
    let Ok(spec) =
        crate::spectrum::amplitude_spectrum(x, 1.0, 1.0, crate::spectrum::Window::Rectangular)
    else {
        return 1;
    };
    let (mut sp, mut sfp) = (0.0, 0.0);
    for (a, f) in spec.amplitude.iter().zip(&spec.freq_hz).skip(1) {
        let p = a * a;
        sp += p;
        sfp += p * f;
    }
    if sp <= 0.0 || sfp <= 0.0 {
        return 1;
    }
    ((sp / sfp).round() as usize).max(1)
}

fn slope(y: &[f64], k0: usize, dt: f64) -> f64 {
    let n = y.len() as f64;
    let mx = y
        .iter()
        .enumerate()
        .map(|(i, _)| (k0 + i) as f64 * dt)
        .sum::<f64>()
        / n;
    let my = y.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx) = (0.0, 0.0);
    for (i, &v) in y.iter().enumerate() {
        let a = (k0 + i) as f64 * dt - mx;
        sxy += a * (v - my);
        sxx += a * a;
    }
    if sxx > 0.0 {
        sxy / sxx
    } else {
        0.0
    }
}

/// Rosenstein estimate of the largest Lyapunov exponent of `x` sampled at `fs_hz`.
/// See module doc. Errors: bad options, a series too short for the embedding and
/// k_max, constant series (no delay found).
pub fn rosenstein(x: &[f64], fs_hz: f64, opts: &RosensteinOptions) -> Result<RosensteinResult> {
    check_positive("fs_hz", fs_hz)?;
    check_finite("Rosenstein input", x)?;
    if opts.dim == 0 || opts.max_reference == 0 {
        return Err(SignalError::InvalidArgument {
            name: "dim / max_reference",
            value: 0.0,
            allowed: "≥ 1",
        });
    }
    if x.len() < 100 {
        return Err(SignalError::TooShort {
            what: "Rosenstein exponent",
            found: x.len(),
            needed: 100,
        });
    }
    let dt = 1.0 / fs_hz;
    let delay = choose_delay(x, opts.delay, x.len() / 10).ok_or(SignalError::InvalidArgument {
        name: "delay",
        value: 0.0,
        allowed: "a delay found by the chosen rule within N/10 lags (series constant or too slow)",
    })?;
    let theiler = opts.theiler.unwrap_or_else(|| mean_period_samples(x));
    let k_max = opts.max_steps.unwrap_or((3 * theiler).max(20));
    let span = (opts.dim - 1) * delay;
    let needed = span + k_max + 2 * theiler + 10;
    if x.len() < needed {
        return Err(SignalError::TooShort {
            what: "Rosenstein exponent (embedding span + k_max + Theiler window)",
            found: x.len(),
            needed,
        });
    }
    let m_pts = x.len() - span; // embedded points
    let point = |i: usize, d: usize| x[i + d * delay];
    // Neighbour candidates must be followable for k_max steps.
    let usable = m_pts - k_max;
    let mut order: Vec<usize> = (0..usable).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]).then(a.cmp(&b)));
    let mut rank = vec![0usize; usable];
    for (r, &i) in order.iter().enumerate() {
        rank[i] = r;
    }
    let stride = usable.div_ceil(opts.max_reference).max(1);
    let mut sum = vec![0.0; k_max + 1];
    let mut count = vec![0usize; k_max + 1];
    let range = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - x.iter().cloned().fold(f64::INFINITY, f64::min);
    let floor2 = (opts.distance_floor * range).powi(2);
    let dist2 = |i: usize, j: usize| -> f64 {
        (0..opts.dim)
            .map(|d| (point(i, d) - point(j, d)).powi(2))
            .sum()
    };
    for i in (0..usable).step_by(stride) {
        let r = rank[i];
        let mut best = f64::INFINITY;
        let mut best_j = usize::MAX;
        // scan up
        for &j in &order[r + 1..] {
            let g = x[j] - x[i];
            if g * g > best {
                break;
            }
            if j.abs_diff(i) > theiler {
                let d = dist2(i, j);
                if d < best && d > 0.0 {
                    best = d;
                    best_j = j;
                }
            }
        }
        for &j in order[..r].iter().rev() {
            let g = x[i] - x[j];
            if g * g > best {
                break;
            }
            if j.abs_diff(i) > theiler {
                let d = dist2(i, j);
                if d < best && d > 0.0 {
                    best = d;
                    best_j = j;
                }
            }
        }
        if best_j == usize::MAX {
            continue;
        }
        for k in 0..=k_max {
            let d = dist2(i + k, best_j + k).max(floor2);
            if d > 0.0 {
                sum[k] += 0.5 * d.ln();
                count[k] += 1;
            }
        }
    }
    if count[0] == 0 {
        return Err(SignalError::TooShort {
            what: "Rosenstein exponent (no neighbour pairs found)",
            found: 0,
            needed: 1,
        });
    }
    let divergence: Vec<f64> = sum
        .iter()
        .zip(&count)
        .map(|(s, &c)| if c > 0 { s / c as f64 } else { f64::NAN })
        .collect();
    let valid = divergence.iter().take_while(|v| v.is_finite()).count();
    let y = &divergence[..valid];
    let fit_range = match opts.fit_range {
        Some((a, b)) if a < b && b < valid => (a, b),
        Some(_) => {
            return Err(SignalError::InvalidArgument {
                name: "fit_range",
                value: valid as f64,
                allowed: "k_a < k_b < k_max + 1",
            })
        }
        None => {
            let q = (valid * 3) / 4;
            let tail = &y[q..];
            let y_sat = tail.iter().sum::<f64>() / tail.len().max(1) as f64;
            let y0 = y[0];
            let delta = y_sat - y0;
            if delta <= 0.5 {
                (0, valid - 1)
            } else {
                let ka = y.iter().position(|&v| v >= y0 + 0.1 * delta).unwrap_or(0);
                let kb = y
                    .iter()
                    .position(|&v| v >= y0 + 0.7 * delta)
                    .unwrap_or(valid - 1);
                if kb >= ka + 2 {
                    (ka, kb)
                } else {
                    (0, kb.max(2).min(valid - 1))
                }
            }
        }
    };
    let lambda = slope(&y[fit_range.0..=fit_range.1], fit_range.0, dt);
    Ok(RosensteinResult {
        exponent: LyapunovExponent {
            per_second: lambda,
            method: LyapunovMethod::Rosenstein,
            averaging_time_s: x.len() as f64 * dt,
        },
        delay,
        dim: opts.dim,
        theiler,
        divergence: divergence
            .iter()
            .map(|v| if v.is_finite() { *v } else { 0.0 })
            .collect(),
        fit_range,
        dt_s: dt,
    })
}
