//! Measured records: band-limiting, the measurement-noise floor, and a
//! Poincaré section that does not differentiate noise.
//!
//! A simulated record is exact to round-off; a record from a rig carries
//! broadband measurement noise. Three things then change in
//! [`crate::analyze`] when [`crate::analyze::AnalyzeOptions::measured`] is set.
//!
//! **Band-limiting** (optional, [`band_limit`]). The record is extended by its
//! mirror image (x₀ … x_{N−1}, x_{N−1} … x₀: continuous at both joins, so the
//! FFT's periodic extension adds no jump), transformed, multiplied by a mask
//! H(f) that is 1 on [f_lo, f_hi] = [lo, hi]·f_rev and falls to 0 over
//! w = 1·f_rev outside it with a raised cosine, and transformed back; the
//! first N samples are kept. The filter has zero phase: a line inside the band
//! keeps its amplitude and phase, a line more than w outside it is removed.
//! The mirror's kink in slope at the ends is still felt about 1/w away from
//! them, so the analysis drops the first and last two revolutions of a
//! band-limited record.
//!
//! **Noise floor** ([`noise_std`]). White noise of variance σ² has a flat
//! spectrum up to f_s/2, while a rotor's motion lies below a few tens of
//! orders. With the Hann window w_n, the noise's DFT bins X_k are complex
//! Gaussian with E|X_k|² = σ²·Σw_n², so |X_k|²/(σ²Σw²) is exponentially
//! distributed with median ln 2, and
//!
//! σ̂² = median_k |X_k|² / (ln 2 · Σw_n²)
//!
//! over the bins of the upper band [max(f_s/4, 32·f_rev), 0.95·f_s/2]. The
//! median ignores the few lines a stiff mode may put there, and the motion's
//! own leakage into that band falls as d⁻³ with the Hann window. There is no
//! estimate (`None`) when the band is empty (f_s ≤ 67·f_rev): the motion may
//! then fill the spectrum and cannot be told from noise. After band-limiting,
//! the noise left is σ_b² = σ̂²·B/(f_s/2), with B = ∫|H|² df the mask's noise
//! bandwidth.
//!
//! **The period test's floor** ([`period_floor`]). The section differences
//! P(k+n) − P(k) of a truly period-n record are differences of two noise
//! samples, N(0, 2σ_b²) (interpolation weights have Σw² ≤ 1, so σ_b bounds the
//! noise of an interpolated section point). Over M compared pairs, max |Δ|
//! exceeds z·√2·σ_b with probability at most M·exp(−z²/2) (Gaussian tail bound
//! and a union over the pairs), so z = √(2 ln(M/p)) refuses a truly periodic
//! record with probability at most p (default 10⁻³). That floor becomes the
//! classifier's absolute displacement tolerance
//! ([`crate::classify::ClassifyOptions::abs_tol`]): a difference below it is
//! not structure. The price is resolution: a sub-harmonic or modulation
//! smaller than about z·√2·σ_b in the section is not seen by the period test
//! (the order table still shows it, averaged over the whole record).
//!
//! **Delay section.** The velocity of an interpolated section is the
//! derivative of the interpolant; for noise σ at the rate f_s it is of order
//! σ·f_s·√2, which on rig data (3 µm at 25.6 kHz: 0.1 m/s) exceeds the
//! motion's own velocity. The measured-data section pairs each displacement
//! P_k = y(t_k) with the displacement a quarter revolution later,
//! D_k = y(t_k + T/4) (delay coordinates, after Takens; for a 1X orbit D is
//! −ẏ/Ω): a second coordinate with the displacement's noise, not amplified
//! noise. It is judged on the displacement's scale and floor.

use crate::error::{check_finite, check_positive, Result, SignalError};
use crate::spectrum::Window;
use realfft::RealFftPlanner;
use serde::{Deserialize, Serialize};

/// Where the measurement-noise standard deviation comes from.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum NoiseFloor {
    /// Estimated from the record's upper band ([`noise_std`]).
    #[default]
    Estimate,
    /// Given, in the units of the signal (e.g. a probe's specified noise).
    Given(f64),
    /// No floor: differences are judged against the relative tolerance only.
    Off,
}

/// Options for measured records (see the module doc).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeasuredOptions {
    /// Band kept before the analysis, in orders of the running speed
    /// `[lo, hi]` (0 ≤ lo < hi); `None` keeps the whole record.
    pub band_orders: Option<[f64; 2]>,
    /// Source of the noise level.
    pub noise: NoiseFloor,
    /// Probability that a truly periodic noisy record is refused by the
    /// period test (default 1e-3), in (0, 0.5].
    pub false_alarm: f64,
}

impl Default for MeasuredOptions {
    fn default() -> Self {
        Self {
            band_orders: None,
            noise: NoiseFloor::Estimate,
            false_alarm: 1e-3,
        }
    }
}

/// What the measured-data treatment found and used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MeasuredReport {
    /// Band kept, in orders (None: the whole record).
    pub band_orders: Option<[f64; 2]>,
    /// Band of the noise estimate, Hz (None when given, off, or not estimable).
    pub noise_band_hz: Option<[f64; 2]>,
    /// Noise standard deviation of the raw section channel, signal units
    /// (None: off, or not estimable).
    pub noise_std: Option<f64>,
    /// Noise left in the analysed section channel after band-limiting, signal units.
    pub section_noise_std: f64,
    /// z of the floor z·√2·σ_b.
    pub z: f64,
    /// Absolute floor given to the period test, signal units.
    pub period_floor: f64,
    /// Delay of the section's second coordinate, revolutions (¼).
    pub delay_revolutions: f64,
    /// The delayed coordinate D_k, one per section point.
    pub delayed: Vec<f64>,
}

/// Checks the options; errors name the option and its allowed range.
pub fn check(opts: &MeasuredOptions) -> Result<()> {
    if let Some([lo, hi]) = opts.band_orders {
        if !(lo.is_finite() && lo >= 0.0) {
            return Err(SignalError::InvalidArgument {
                name: "band_orders[0]",
                value: lo,
                allowed: "finite and ≥ 0 (orders of the running speed)",
            });
        }
        if !(hi.is_finite() && hi > lo) {
            return Err(SignalError::InvalidArgument {
                name: "band_orders[1]",
                value: hi,
                allowed: "finite and > the lower edge (orders of the running speed)",
            });
        }
    }
    if let NoiseFloor::Given(s) = opts.noise {
        if !(s.is_finite() && s >= 0.0) {
            return Err(SignalError::InvalidArgument {
                name: "noise",
                value: s,
                allowed: "finite and ≥ 0 (signal units)",
            });
        }
    }
    if !(opts.false_alarm > 0.0 && opts.false_alarm <= 0.5) {
        return Err(SignalError::InvalidArgument {
            name: "false_alarm",
            value: opts.false_alarm,
            allowed: "(0, 0.5]",
        });
    }
    Ok(())
}

/// The FFT's buffer-length error (cannot happen with buffers from its plan).
fn fft_error(n: usize) -> SignalError {
    SignalError::LengthMismatch {
        what: "FFT buffers",
        a: n,
        b: n,
    }
}

/// Width of the mask's raised-cosine edges, in orders.
const EDGE_ORDERS: f64 = 1.0;

/// The band mask H(f) (see the module doc).
fn mask(f: f64, lo_hz: f64, hi_hz: f64, w_hz: f64) -> f64 {
    let taper = |d: f64| 0.5 * (1.0 + (std::f64::consts::PI * d / w_hz).cos());
    if f >= lo_hz && f <= hi_hz {
        1.0
    } else if f > hi_hz && f < hi_hz + w_hz {
        taper(f - hi_hz)
    } else if f < lo_hz && f > lo_hz - w_hz {
        taper(lo_hz - f)
    } else {
        0.0
    }
}

/// `x` band-limited to `[lo, hi]` orders of `rev_hz` (zero phase, mirrored
/// extension; see the module doc), and the mask's noise bandwidth B = ∫|H|² df
/// in Hz (at most f_s/2).
pub fn band_limit(x: &[f64], fs_hz: f64, rev_hz: f64, band: [f64; 2]) -> Result<(Vec<f64>, f64)> {
    check_positive("fs_hz", fs_hz)?;
    check_positive("rev_hz", rev_hz)?;
    check_finite("band-limit input", x)?;
    check(&MeasuredOptions {
        band_orders: Some(band),
        ..Default::default()
    })?;
    let n = x.len();
    if n < 2 {
        return Err(SignalError::TooShort {
            what: "band-limited record",
            found: n,
            needed: 2,
        });
    }
    let m = 2 * n;
    let mut planner = RealFftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(m);
    let inv = planner.plan_fft_inverse(m);
    let mut buf: Vec<f64> = x.iter().chain(x.iter().rev()).copied().collect();
    let mut spec = fwd.make_output_vec();
    fwd.process(&mut buf, &mut spec).map_err(|_| fft_error(m))?;
    let (lo_hz, hi_hz, w_hz) = (band[0] * rev_hz, band[1] * rev_hz, EDGE_ORDERS * rev_hz);
    let df = fs_hz / m as f64;
    let mut bandwidth = 0.0;
    for (k, c) in spec.iter_mut().enumerate() {
        let h = mask(k as f64 * df, lo_hz, hi_hz, w_hz);
        *c *= h / m as f64;
        // the one-sided bins k = 1 … m/2 − 1 each carry df of bandwidth
        if k > 0 && k < m / 2 {
            bandwidth += h * h * df;
        }
    }
    // the DC and Nyquist bins of a real transform must stay real
    spec[0].im = 0.0;
    if let Some(last) = spec.last_mut() {
        last.im = 0.0;
    }
    inv.process(&mut spec, &mut buf).map_err(|_| fft_error(m))?;
    buf.truncate(n);
    Ok((buf, bandwidth.min(fs_hz / 2.0)))
}

/// The upper band of the noise estimate, Hz, or None when it is empty
/// (f_s ≤ 64/0.95·f_rev ≈ 67·f_rev).
pub fn noise_band_hz(fs_hz: f64, rev_hz: f64) -> Option<[f64; 2]> {
    let lo = (fs_hz / 4.0).max(32.0 * rev_hz);
    let hi = 0.95 * fs_hz / 2.0;
    (lo < hi).then_some([lo, hi])
}

/// The white-noise standard deviation of `x` estimated from its upper band
/// (see the module doc) and that band in Hz; None when the band is empty or
/// holds fewer than 32 bins.
pub fn noise_std(x: &[f64], fs_hz: f64, rev_hz: f64) -> Result<Option<(f64, [f64; 2])>> {
    check_positive("fs_hz", fs_hz)?;
    check_positive("rev_hz", rev_hz)?;
    check_finite("noise-estimate input", x)?;
    let Some(band) = noise_band_hz(fs_hz, rev_hz) else {
        return Ok(None);
    };
    let n = x.len();
    if n < 64 {
        return Ok(None);
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let w = Window::Hann.coefficients_of_length(n);
    let sum_w2: f64 = w.iter().map(|v| v * v).sum();
    let mut buf: Vec<f64> = x.iter().zip(&w).map(|(v, w)| (v - mean) * w).collect();
    let fwd = RealFftPlanner::<f64>::new().plan_fft_forward(n);
    let mut spec = fwd.make_output_vec();
    fwd.process(&mut buf, &mut spec).map_err(|_| fft_error(n))?;
    let df = fs_hz / n as f64;
    let mut power: Vec<f64> = spec
        .iter()
        .enumerate()
        .filter(|(k, _)| {
            let f = *k as f64 * df;
            f >= band[0] && f <= band[1]
        })
        .map(|(_, c)| c.norm_sqr())
        .collect();
    if power.len() < 32 {
        return Ok(None);
    }
    let mid = power.len() / 2;
    let (_, median, _) = power.select_nth_unstable_by(mid, f64::total_cmp);
    let sigma2 = *median / (std::f64::consts::LN_2 * sum_w2);
    Ok(Some((sigma2.sqrt(), band)))
}

/// z = √(2 ln(M/p)) and the floor z·√2·σ for `pairs` compared section
/// differences and false-alarm probability `p` (see the module doc).
pub fn period_floor(sigma: f64, pairs: usize, p: f64) -> (f64, f64) {
    let z = (2.0 * (pairs.max(1) as f64 / p).ln()).max(0.0).sqrt();
    (z, z * std::f64::consts::SQRT_2 * sigma)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::SplitMix64;

    /// σ̂ of white noise under a strong 1X–3X motion is the noise's σ: the
    /// median of 2^14-odd exponential bins has a relative standard error of
    /// about 1/√(4·0.48·M) ≈ 1 % for M ≈ 8000 bins, so 5 % is five of them.
    #[test]
    fn the_noise_estimate_finds_white_noise_under_a_rotor_motion() {
        let (fs, rev) = (25_600.0, 75.0);
        let mut rng = SplitMix64::new(7);
        let sigma = 3e-6;
        let x: Vec<f64> = (0..65_536)
            .map(|i| {
                let th = std::f64::consts::TAU * rev * i as f64 / fs;
                2e-4 * th.cos()
                    + 3e-5 * (2.0 * th).sin()
                    + 1e-5 * (3.0 * th).cos()
                    + sigma * rng.next_normal()
            })
            .collect();
        let (s, band) = noise_std(&x, fs, rev).unwrap().unwrap();
        assert!((s / sigma - 1.0).abs() < 0.05, "σ̂ = {s:e}");
        assert_eq!(band, [6400.0, 0.95 * 12_800.0]);
        // a noise-free motion reads at round-off, far below any probe
        let clean: Vec<f64> = (0..65_536)
            .map(|i| 2e-4 * (std::f64::consts::TAU * rev * i as f64 / fs).cos())
            .collect();
        let (s0, _) = noise_std(&clean, fs, rev).unwrap().unwrap();
        assert!(s0 < 1e-12 * 2e-4 * 1e3, "σ̂ of a clean tone = {s0:e}");
        // too slow a rate for an upper band: no estimate
        assert!(noise_std(&x, 60.0 * rev, rev).unwrap().is_none());
    }

    /// A line inside the band keeps amplitude and phase; one two edge widths
    /// outside is removed; the noise bandwidth is the mask's integral.
    #[test]
    fn band_limiting_keeps_the_band_and_removes_the_rest() {
        let (fs, rev) = (4096.0, 50.0);
        let n = 8192;
        let t = |i: usize| i as f64 / fs;
        let keep = |i: usize| (std::f64::consts::TAU * 2.0 * rev * t(i) + 0.3).cos();
        let drop = |i: usize| 0.5 * (std::f64::consts::TAU * 20.0 * rev * t(i)).sin();
        let x: Vec<f64> = (0..n).map(|i| keep(i) + drop(i)).collect();
        let (y, b) = band_limit(&x, fs, rev, [0.0, 10.0]).unwrap();
        // mirrored extension: the ends see a reflected copy, so judge the middle
        let err = (n / 8..7 * n / 8)
            .map(|i| (y[i] - keep(i)).abs())
            .fold(0.0, f64::max);
        assert!(err < 1e-3, "max error in the middle {err:e}");
        // B = 10·f_rev + ∫ taper² over w = ¼ f_rev (the taper² integrates to 3w/8)
        let want = 10.0 * rev + 0.375 * EDGE_ORDERS * rev;
        assert!(
            (b - want).abs() < 2.0 * fs / (2.0 * n as f64),
            "B = {b}, want {want}"
        );
        assert!(band_limit(&x, fs, rev, [3.0, 2.0]).is_err());
        assert!(band_limit(&x, fs, rev, [-1.0, 2.0]).is_err());
    }

    #[test]
    fn the_floor_refuses_a_periodic_record_with_probability_p() {
        let (z, f) = period_floor(1.0, 1000, 1e-3);
        assert!((z * z / 2.0 - (1e6f64).ln()).abs() < 1e-12);
        assert!((f - z * 2f64.sqrt()).abs() < 1e-15);
    }
}
