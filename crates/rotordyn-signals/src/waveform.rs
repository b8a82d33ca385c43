//! Waveform measures: local peaks and "alternating high and low peaks".
//!
//! **Peaks.** Sample i is a local maximum when x\[i−1\] < x\[i\] ≥ x\[i+1\] (a flat top
//! counts once, at its middle sample; the two end samples never count). Its
//! prominence is x\[i\] minus the higher of the two minima of x between i and the
//! nearest sample on each side that is at least as high as x\[i\] (or the record end).
//! Kept peaks are those with prominence ≥ `min_prominence`·(max x − min x) that lie
//! above the mean of x. Their **height** is h_i = x\[p_i\] − mean(x) (signal units),
//! the amplitude read from the waveform.
//!
//! **Measures of alternation** over the sequence h_1, h_2, … (all dimensionless):
//! - `mean_successive_change` = mean |h_{i+1}/h_i − 1|: 0 for equal peaks; e.g. 0.25 for
//!   h alternating 1, 0.8, 1, 0.8 (|0.8−1| and |1/0.8−1| averaged).
//! - `pair_ratio` = mean min(h_i, h_{i+1}) / mean max(h_i, h_{i+1}): 1 for equal peaks,
//!   the low/high ratio for a strict high-low alternation.
//! - `alternation_index` = fraction of interior peaks that are strict extrema of the
//!   sequence (h_i − h_{i−1})(h_{i+1} − h_i) < 0 with both differences larger than the
//!   level tolerance: 1 for strict high-low-high, 0 for equal peaks, ≈ 2/3 for a random
//!   sequence.
//! - `distinct_levels` = number of clusters of the sorted heights separated by gaps
//!   larger than `level_tolerance`·(max x − min x): 1 for period-1 with one peak per
//!   revolution, 2 for period-2 "high and low peaks", many for chaos.

use crate::error::{check_finite, Result, SignalError};
use serde::{Deserialize, Serialize};

/// Options of [`peak_measures`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct WaveformOptions {
    /// Minimum prominence of a peak as a fraction of the peak-to-peak value (default 0.01).
    pub min_prominence: f64,
    /// Tolerance separating distinct peak levels, fraction of peak-to-peak (default 0.01).
    pub level_tolerance: f64,
}

impl Default for WaveformOptions {
    fn default() -> Self {
        Self {
            min_prominence: 0.01,
            level_tolerance: 0.01,
        }
    }
}

/// Peak statistics of a waveform (see module doc for definitions).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PeakMeasures {
    /// Number of kept peaks.
    pub n_peaks: usize,
    /// Mean of the signal, signal units (heights are measured from it).
    pub mean: f64,
    /// Peak-to-peak value max − min, signal units.
    pub peak_to_peak: f64,
    /// Largest peak height, signal units.
    pub max_height: f64,
    /// Smallest peak height, signal units.
    pub min_height: f64,
    /// mean |h_{i+1}/h_i − 1| (None with fewer than 2 peaks).
    pub mean_successive_change: Option<f64>,
    /// mean of pair minima / mean of pair maxima (None with fewer than 2 peaks).
    pub pair_ratio: Option<f64>,
    /// Fraction of interior peaks that alternate high/low (None with fewer than 3 peaks).
    pub alternation_index: Option<f64>,
    /// Number of distinct peak levels.
    pub distinct_levels: usize,
    /// Centres of the first (lowest) 32 levels, signal units above the mean.
    pub levels: Vec<f64>,
}

/// Indices of the local maxima of `x` with prominence ≥ `min_prominence_abs`
/// (signal units). See the module doc for the definition.
pub fn local_maxima(x: &[f64], min_prominence_abs: f64) -> Vec<usize> {
    let n = x.len();
    let mut out = Vec::new();
    if n < 3 {
        return out;
    }
    let mut i = 1;
    while i + 1 < n {
        if x[i] > x[i - 1] {
            let mut j = i;
            while j + 1 < n && x[j + 1] == x[i] {
                j += 1;
            }
            if j + 1 < n && x[j + 1] < x[i] {
                let p = (i + j) / 2;
                if prominence(x, p) >= min_prominence_abs {
                    out.push(p);
                }
            }
            i = j + 1;
        } else {
            i += 1;
        }
    }
    out
}

/// Prominence of the sample `p` (see module doc); a flat top is skipped as a whole.
fn prominence(x: &[f64], p: usize) -> f64 {
    let h = x[p];
    let mut lo = p;
    while lo > 0 && x[lo - 1] == h {
        lo -= 1;
    }
    let mut hi = p;
    while hi + 1 < x.len() && x[hi + 1] == h {
        hi += 1;
    }
    let mut left_min = h;
    for &v in x[..lo].iter().rev() {
        if v >= h {
            break;
        }
        left_min = left_min.min(v);
    }
    let mut right_min = h;
    for &v in &x[hi + 1..] {
        if v >= h {
            break;
        }
        right_min = right_min.min(v);
    }
    h - left_min.max(right_min)
}

/// Peak statistics of the waveform `x` (see module doc).
///
/// Errors: fewer than 3 samples, non-finite samples.
pub fn peak_measures(x: &[f64], opts: &WaveformOptions) -> Result<PeakMeasures> {
    if x.len() < 3 {
        return Err(SignalError::TooShort {
            what: "peak measures",
            found: x.len(),
            needed: 3,
        });
    }
    check_finite("waveform", x)?;
    let mean = x.iter().sum::<f64>() / x.len() as f64;
    let max = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let min = x.iter().cloned().fold(f64::INFINITY, f64::min);
    let p2p = max - min;
    let peaks = local_maxima(x, opts.min_prominence * p2p);
    let h: Vec<f64> = peaks
        .iter()
        .map(|&p| x[p] - mean)
        .filter(|&v| v > 0.0)
        .collect();
    let tol = opts.level_tolerance * p2p;
    let mean_successive_change = (h.len() >= 2).then(|| {
        h.windows(2).map(|w| (w[1] / w[0] - 1.0).abs()).sum::<f64>() / (h.len() - 1) as f64
    });
    let pair_ratio = (h.len() >= 2).then(|| {
        let lo: f64 = h.windows(2).map(|w| w[0].min(w[1])).sum();
        let hi: f64 = h.windows(2).map(|w| w[0].max(w[1])).sum();
        lo / hi
    });
    let alternation_index = (h.len() >= 3).then(|| {
        let alt = h
            .windows(3)
            .filter(|w| {
                let d1 = w[1] - w[0];
                let d2 = w[2] - w[1];
                d1 * d2 < 0.0 && d1.abs() > tol && d2.abs() > tol
            })
            .count();
        alt as f64 / (h.len() - 2) as f64
    });
    let mut sorted = h.clone();
    sorted.sort_by(f64::total_cmp);
    let mut levels = Vec::new();
    let mut distinct_levels = 0;
    let mut start = 0;
    for i in 0..sorted.len() {
        let last = i + 1 == sorted.len();
        if last || sorted[i + 1] - sorted[i] > tol {
            distinct_levels += 1;
            if levels.len() < 32 {
                let c = &sorted[start..=i];
                levels.push(c.iter().sum::<f64>() / c.len() as f64);
            }
            start = i + 1;
        }
    }
    Ok(PeakMeasures {
        n_peaks: h.len(),
        mean,
        peak_to_peak: p2p,
        max_height: sorted.last().copied().unwrap_or(0.0),
        min_height: sorted.first().copied().unwrap_or(0.0),
        mean_successive_change,
        pair_ratio,
        alternation_index,
        distinct_levels,
        levels,
    })
}
