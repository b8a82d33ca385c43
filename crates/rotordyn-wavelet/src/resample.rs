//! Rational-factor resampling equal to scipy `resample_poly(x, up, down)` with
//! its defaults and to MATLAB `resample(x, p, q)` (reference README §4).
//!
//! 1. Reduce up/down by their gcd. With M = max(up, down), half_len = 10·M:
//! 2. h[m] = f_c·sinc(f_c·(m − half_len)) · w[m], m = 0..2·half_len, f_c = 1/M
//!    (cut-off relative to the Nyquist of the up-sampled rate), w the symmetric
//!    Kaiser window with β = 5: w[m] = I₀(β√(1 − ((m − half_len)/half_len)²)) / I₀(β);
//!    then h ← up · h / Σh (DC gain `up`, compensating the zero insertion).
//! 3. Delay bookkeeping (scipy): prepend n_pre = down − (half_len mod down) zeros
//!    to h, take y = upfirdn(h, x, up, down) with zero-padded input
//!    (y[k] = Σ_i x[i]·h_pad[k·down − i·up]), drop the first
//!    ⌊(half_len + n_pre)/down⌋ outputs and keep ⌈n·up/down⌉.
//!
//! Only the kept outputs are computed, each as a polyphase dot product of about
//! (20·M + 1)/up taps.

use serde::{Deserialize, Serialize};

use crate::error::{check_rate, check_signal, Result, WaveletError};

/// Largest max(up, down) after gcd reduction accepted by [`resample_poly`]
/// (the filter then has 20·M + 1 = 20 000 001 taps, 160 MB).
pub const MAX_POLY_FACTOR: usize = 1_000_000;

/// Kaiser β of the default window (scipy `('kaiser', 5.0)`, MATLAB `resample` default).
pub const KAISER_BETA: f64 = 5.0;

/// Relative tolerance used by [`resample_to`] for |p/q − fs_out/fs_in| / (fs_out/fs_in)
/// (MATLAB `rat` default: 1e-6·|X|).
pub const RATIONAL_REL_TOL: f64 = 1e-6;

/// Largest factor max(p, q) that [`resample_to`] will use (filter 20·M + 1 taps).
/// 44 100 Hz → 1024 Hz needs 256/11025.
pub const MAX_RATIONAL_FACTOR: usize = 65_536;

fn gcd(mut a: usize, mut b: usize) -> usize {
    while b != 0 {
        (a, b) = (b, a % b);
    }
    a
}

/// Modified Bessel function I₀ by its power series Σ ((x/2)^k / k!)², summed
/// until the term no longer changes the sum (|x| ≤ ~700 before overflow).
pub fn bessel_i0(x: f64) -> f64 {
    let q = 0.25 * x * x;
    let mut term = 1.0;
    let mut sum = 1.0;
    let mut k = 1.0;
    while term > sum * 1e-17 {
        term *= q / (k * k);
        sum += term;
        k += 1.0;
        if k > 2000.0 {
            break;
        }
    }
    sum
}

/// The anti-aliasing filter of [`resample_poly`] for the gcd-reduced factors:
/// 20·max(up, down) + 1 taps, Kaiser-windowed sinc, Σh = up (scipy
/// `firwin(2·half_len+1, 1/max, window=('kaiser', 5)) * up`).
///
/// # Errors
/// [`WaveletError::InvalidFactors`] (a factor is 0), [`WaveletError::FactorTooLarge`].
pub fn resample_filter(up: usize, down: usize) -> Result<Vec<f64>> {
    let (up, down) = reduce(up, down)?;
    Ok(design(up, down))
}

fn reduce(up: usize, down: usize) -> Result<(usize, usize)> {
    if up == 0 || down == 0 {
        return Err(WaveletError::InvalidFactors { up, down });
    }
    let g = gcd(up, down);
    let (u, d) = (up / g, down / g);
    if u.max(d) > MAX_POLY_FACTOR {
        return Err(WaveletError::FactorTooLarge {
            up: u,
            down: d,
            max: MAX_POLY_FACTOR,
        });
    }
    Ok((u, d))
}

fn design(up: usize, down: usize) -> Vec<f64> {
    let max_rate = up.max(down);
    let half_len = 10 * max_rate;
    let fc = 1.0 / max_rate as f64;
    let alpha = half_len as f64;
    let i0_beta = bessel_i0(KAISER_BETA);
    let mut h: Vec<f64> = (0..=2 * half_len)
        .map(|m| {
            let t = m as f64 - alpha;
            let arg = std::f64::consts::PI * fc * t;
            let sinc = if t == 0.0 { 1.0 } else { arg.sin() / arg };
            let r = t / alpha;
            let w = bessel_i0(KAISER_BETA * (1.0 - r * r).max(0.0).sqrt()) / i0_beta;
            fc * sinc * w
        })
        .collect();
    let s: f64 = h.iter().sum();
    let g = up as f64 / s;
    h.iter_mut().for_each(|v| *v *= g);
    h
}

/// Output length ⌈n·up/down⌉ of [`resample_poly`] (gcd-reduced factors give the
/// same value).
/// Saturates at `usize::MAX` (and returns 0 for `down` = 0).
pub fn resample_len(n: usize, up: usize, down: usize) -> usize {
    if down == 0 {
        return 0;
    }
    usize::try_from((n as u128 * up as u128).div_ceil(down as u128)).unwrap_or(usize::MAX)
}

/// Resamples `x` by up/down: scipy `resample_poly(x, up, down)` with default
/// arguments (Kaiser β = 5, half_len = 10·max, zero padding) = MATLAB
/// `resample(x, up, down)`. Output length ⌈n·up/down⌉; the output rate is
/// fs·up/down. The first and last ~10 output samples carry the zero-padding
/// edge transient, as in scipy/MATLAB.
///
/// # Errors
/// [`WaveletError::EmptySignal`], [`WaveletError::NonFiniteSample`],
/// [`WaveletError::InvalidFactors`], [`WaveletError::FactorTooLarge`],
/// [`WaveletError::OutputTooLarge`].
pub fn resample_poly(x: &[f64], up: usize, down: usize) -> Result<Vec<f64>> {
    check_signal(x, "x")?;
    let (up, down) = reduce(up, down)?;
    if up == 1 && down == 1 {
        return Ok(x.to_vec());
    }
    let h = design(up, down);
    let half_len = 10 * up.max(down);
    let n_in = x.len();
    let n_out = resample_len(n_in, up, down);
    let n_pre_pad = down - half_len % down;
    let n_pre_remove = (half_len + n_pre_pad) / down;
    let mut y = Vec::new();
    y.try_reserve_exact(n_out)
        .map_err(|_| WaveletError::OutputTooLarge { len: n_out })?;
    let lh = h.len() as i128;
    let (up_i, down_i) = (up as i128, down as i128);
    y.extend((n_pre_remove..n_pre_remove + n_out).map(|k| {
        // y[k] = Σ_i x[i] h[u − i·up], u = k·down − n_pre, 0 ≤ u − i·up < len(h).
        let u = k as i128 * down_i - n_pre_pad as i128;
        let i_hi = u.div_euclid(up_i).min(n_in as i128 - 1);
        let i_lo = (u - lh + 1).div_euclid(up_i) + i128::from((u - lh + 1).rem_euclid(up_i) != 0);
        let i_lo = i_lo.max(0);
        let mut acc = 0.0;
        let mut i = i_hi;
        while i >= i_lo {
            let tap = (u - i * up_i) as usize;
            acc += x[i as usize] * h[tap];
            i -= 1;
        }
        acc
    }));
    Ok(y)
}

/// Best rational p/q ≈ `ratio` with max(p, q) ≤ `max_factor` and
/// |p/q − ratio| ≤ `rel_tol`·ratio, by continued-fraction convergents (the first
/// convergent within tolerance is returned, as MATLAB `rat` does). `None` if no
/// convergent qualifies or the inputs are not finite and positive.
pub fn rational_approximation(
    ratio: f64,
    rel_tol: f64,
    max_factor: usize,
) -> Option<(usize, usize)> {
    if !(ratio.is_finite() && ratio > 0.0 && rel_tol >= 0.0) {
        return None;
    }
    let (mut p0, mut q0, mut p1, mut q1) = (0.0f64, 1.0f64, 1.0f64, 0.0f64);
    let mut r = ratio;
    for _ in 0..64 {
        let a = r.floor();
        let (p2, q2) = (a * p1 + p0, a * q1 + q0);
        if p2.max(q2) > max_factor as f64 {
            return None;
        }
        if p2 >= 1.0 && ((p2 / q2 - ratio) / ratio).abs() <= rel_tol {
            return Some((p2 as usize, q2 as usize));
        }
        (p0, q0, p1, q1) = (p1, q1, p2, q2);
        let frac = r - a;
        if frac <= 0.0 {
            return None;
        }
        r = 1.0 / frac;
    }
    None
}

/// A resampled record and the factors used.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Resampled {
    /// The output samples.
    pub samples: Vec<f64>,
    /// Interpolation factor p.
    pub up: usize,
    /// Decimation factor q.
    pub down: usize,
    /// Input rate in Hz.
    pub fs_in_hz: f64,
    /// Requested output rate in Hz.
    pub fs_out_hz: f64,
    /// Achieved output rate fs_in·p/q in Hz (equals `fs_out_hz` to `RATIONAL_REL_TOL`).
    pub fs_actual_hz: f64,
}

/// Factors p/q for fs_in → fs_out: exact (gcd-reduced) when both rates are
/// integers and the reduced factors are ≤ [`MAX_RATIONAL_FACTOR`]; otherwise
/// [`rational_approximation`] with [`RATIONAL_REL_TOL`].
///
/// # Errors
/// [`WaveletError::InvalidRate`], [`WaveletError::UnapproximableRatio`].
pub fn resample_factors(fs_in_hz: f64, fs_out_hz: f64) -> Result<(usize, usize)> {
    check_rate(fs_in_hz, "fs_in_hz")?;
    check_rate(fs_out_hz, "fs_out_hz")?;
    const EXACT: f64 = 9.007_199_254_740_992e15; // 2^53
    if fs_in_hz.fract() == 0.0 && fs_out_hz.fract() == 0.0 && fs_in_hz < EXACT && fs_out_hz < EXACT
    {
        let (a, b) = (fs_out_hz as usize, fs_in_hz as usize);
        let g = gcd(a, b);
        if (a / g).max(b / g) <= MAX_RATIONAL_FACTOR {
            return Ok((a / g, b / g));
        }
    }
    let ratio = fs_out_hz / fs_in_hz;
    rational_approximation(ratio, RATIONAL_REL_TOL, MAX_RATIONAL_FACTOR).ok_or(
        WaveletError::UnapproximableRatio {
            fs_in_hz,
            fs_out_hz,
            ratio,
            max_factor: MAX_RATIONAL_FACTOR,
            rel_tol: RATIONAL_REL_TOL,
        },
    )
}

/// Resamples `x` from `fs_in_hz` to (approximately, see [`resample_factors`])
/// `fs_out_hz` with [`resample_poly`].
///
/// # Errors
/// [`WaveletError::InvalidRate`], [`WaveletError::UnapproximableRatio`], and the
/// errors of [`resample_poly`].
pub fn resample_to(x: &[f64], fs_in_hz: f64, fs_out_hz: f64) -> Result<Resampled> {
    let (up, down) = resample_factors(fs_in_hz, fs_out_hz)?;
    let samples = resample_poly(x, up, down)?;
    Ok(Resampled {
        samples,
        up,
        down,
        fs_in_hz,
        fs_out_hz,
        fs_actual_hz: fs_in_hz * up as f64 / down as f64,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// I₀ reference values (Abramowitz & Stegun Table 9.8): I₀(0) = 1,
    /// I₀(1) = 1.2660658777520082, I₀(5) = 27.239871823604442. Tolerance 4 ulp.
    #[test]
    fn bessel_values() {
        assert_eq!(bessel_i0(0.0), 1.0);
        assert!((bessel_i0(1.0) - 1.266_065_877_752_008_2).abs() < 1e-15);
        assert!((bessel_i0(5.0) / 27.239_871_823_604_442 - 1.0).abs() < 1e-15);
    }

    #[test]
    fn factors() {
        assert_eq!(resample_factors(5000.0, 1024.0).unwrap(), (128, 625));
        assert_eq!(resample_factors(25600.0, 1024.0).unwrap(), (1, 25));
        assert_eq!(resample_factors(44100.0, 1024.0).unwrap(), (256, 11025));
        // π·1000 Hz → 1024 Hz: irrational, approximated within 1e-6.
        let fs = std::f64::consts::PI * 1000.0;
        let (p, q) = resample_factors(fs, 1024.0).unwrap();
        assert!(((fs * p as f64 / q as f64) / 1024.0 - 1.0).abs() <= RATIONAL_REL_TOL);
        assert_eq!(rational_approximation(0.75, 0.0, 10), Some((3, 4)));
        assert_eq!(rational_approximation(2.5, 0.0, 10), Some((5, 2)));
        assert!(rational_approximation(std::f64::consts::E, 1e-12, 1000).is_none());
        assert!(matches!(
            resample_factors(1.0, 1e-9),
            Err(WaveletError::UnapproximableRatio { .. })
        ));
        assert!(resample_factors(0.0, 1024.0).is_err());
        assert!(resample_factors(1024.0, f64::NAN).is_err());
    }

    /// Identity and the filter's DC gain Σh = up (after gcd reduction: 6/4 → 3/2).
    #[test]
    fn identity_and_gain() {
        let x = [1.0, -2.0, 3.5];
        assert_eq!(resample_poly(&x, 7, 7).unwrap(), x.to_vec());
        let h = resample_filter(6, 4).unwrap();
        assert_eq!(h.len(), 61);
        assert!((h.iter().sum::<f64>() - 3.0).abs() < 1e-14);
        assert!(resample_poly(&x, 0, 1).is_err());
        assert!(resample_poly(&[], 1, 2).is_err());
        assert_eq!(resample_len(10000, 128, 625), 2048);
    }
}
