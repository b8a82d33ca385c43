//! Daubechies dbN scaling filters.
//!
//! dbN is the unique orthonormal, minimum-phase scaling filter of length 2N with
//! N vanishing moments:
//!
//! |m0(ω)|² = cos^{2N}(ω/2) · P_N(sin²(ω/2)),   P_N(y) = Σ_{k<N} C(N-1+k, k) yᵏ,
//!
//! with H(ω) = Σ h[n] e^{-iωn} = √2 · m0(ω). Orientation (MATLAB/PyWavelets): the
//! returned taps are pywt `rec_lo` = MATLAB `wfilters` `Lo_R` = √2 · `dbwavf`,
//! Σh = √2, Σh² = 1, minimum-phase taps first.
//!
//! Two sources:
//! * [`daubechies_table`]: N = 1..45, generated once by `tools/gen_daubechies.py`
//!   (mpmath, 160 digits) and rounded to the nearest f64 — bit-identical to pywt
//!   for N ≤ 38 and exact to rounding above.
//! * [`daubechies_computed`]: the root-free real-cepstrum factorisation in f64
//!   (reference README §1.3), accurate to ~1e-14; used as a cross-check of the
//!   table and as the fallback for N > 45. Steps, on an M-point grid ω_k = 2πk/M:
//!   1. Q_k = P_N(sin²(ω_k/2)) (Horner, Q ≥ 1);
//!   2. real cepstrum c = IDFT(ln Q);
//!   3. fold: f_0 = c_0/2, f_n = c_n (0 < n < M/2), f_{M/2} = c_{M/2}/2, 0 above;
//!   4. Q_min = exp(DFT(f)), scaled so that Q_min(0) = 1 (minimum-phase factor);
//!   5. H_k = cos^N(ω_k/2) · e^{-iNω_k/2} · Q_min,k  (= ((1+e^{-iω})/2)^N · Q_min);
//!   6. h = √2 · Re(IDFT(H))[0..2N].

use rustfft::num_complex::Complex64;
use rustfft::FftPlanner;

use crate::daubechies_table::DB_TABLE;
use crate::error::{Result, WaveletError};

// The generator's own high-precision self-checks (README §1.2 reports 1.3e-155 and
// 4e-150 at 160 digits) must be far below f64 resolution: checked at compile time.
const _: () = assert!(crate::daubechies_table::GEN_WORST_ORTH_ERR < 1e-100);
const _: () = assert!(crate::daubechies_table::GEN_WORST_VM_ERR < 1e-100);

/// Largest order stored in the exact table.
pub const MAX_TABLE_ORDER: usize = 45;

/// Largest order accepted by [`daubechies_computed`].
///
/// The f64 construction stays at ~1e-13 orthonormality error up to here (checked
/// by the test suite); beyond it the taps fall below f64 resolution relative to
/// the largest one and nothing has been validated.
pub const MAX_COMPUTED_ORDER: usize = 96;

/// The exact dbN rec_lo taps (length 2N, Σh = √2) rounded to f64, N = 1..=45.
///
/// Returns a reference into the embedded `const` table.
///
/// # Errors
/// [`WaveletError::DaubechiesOrder`] if N is 0 or above [`MAX_TABLE_ORDER`].
pub fn daubechies_table(n: usize) -> Result<&'static [f64]> {
    match n.checked_sub(1).and_then(|i| DB_TABLE.get(i)) {
        Some(taps) => Ok(taps),
        None => Err(WaveletError::DaubechiesOrder {
            n,
            max: MAX_TABLE_ORDER,
        }),
    }
}

/// dbN rec_lo taps computed in f64 by the root-free cepstral factorisation
/// (module docs), N = 1..=[`MAX_COMPUTED_ORDER`]. Length 2N, Σh = √2 (exactly
/// normalised), minimum phase, same orientation as [`daubechies_table`].
///
/// Accuracy against the exact filter: ≤ ~1e-14 per tap for N ≤ 45.
///
/// # Errors
/// [`WaveletError::DaubechiesOrder`] if N is 0 or above [`MAX_COMPUTED_ORDER`].
pub fn daubechies_computed(n: usize) -> Result<Vec<f64>> {
    if n == 0 || n > MAX_COMPUTED_ORDER {
        return Err(WaveletError::DaubechiesOrder {
            n,
            max: MAX_COMPUTED_ORDER,
        });
    }
    // Grid: the cepstrum decays like r^n with r ≈ 0.75 (largest root modulus), so
    // M = 1024 leaves aliasing far below f64 resolution; larger N gets a larger grid.
    let m = (32 * n).next_power_of_two().max(1024);
    let mut planner = FftPlanner::<f64>::new();
    let fwd = planner.plan_fft_forward(m);
    let inv = planner.plan_fft_inverse(m);

    // Binomials C(N-1+k, k), k = 0..N-1, as f64 (relative error ~1e-16 each).
    let mut binom = Vec::with_capacity(n);
    let mut b = 1.0_f64;
    for k in 0..n {
        binom.push(b);
        b *= (n + k) as f64 / (k + 1) as f64;
    }

    // 1-2: ln Q on the grid, then the real cepstrum.
    let mut buf: Vec<Complex64> = (0..m)
        .map(|k| {
            let w = std::f64::consts::TAU * k as f64 / m as f64;
            let s = (0.5 * w).sin();
            let y = s * s;
            let q = binom.iter().rev().fold(0.0, |acc, &c| acc * y + c);
            Complex64::new(q.ln(), 0.0)
        })
        .collect();
    inv.process(&mut buf);
    let scale = 1.0 / m as f64;
    // 3: fold to the causal (minimum-phase) cepstrum.
    let half = m / 2;
    for (i, c) in buf.iter_mut().enumerate() {
        let re = c.re * scale;
        *c = if i == 0 || i == half {
            Complex64::new(0.5 * re, 0.0)
        } else if i < half {
            Complex64::new(re, 0.0)
        } else {
            Complex64::new(0.0, 0.0)
        };
    }
    // 4: Q_min = exp(DFT(f)).
    fwd.process(&mut buf);
    for c in buf.iter_mut() {
        *c = c.exp();
    }
    let q0 = buf[0];
    // 5: multiply by ((1 + e^{-iω})/2)^N in polar form.
    for (k, c) in buf.iter_mut().enumerate() {
        let w = std::f64::consts::TAU * k as f64 / m as f64;
        let mag = (0.5 * w).cos().powi(n as i32);
        let phase = Complex64::from_polar(1.0, -(n as f64) * 0.5 * w);
        *c = *c / q0 * phase * mag;
    }
    // 6: back to taps.
    inv.process(&mut buf);
    let mut h: Vec<f64> = buf[..2 * n].iter().map(|c| c.re * scale).collect();
    // Exact normalisation Σh = √2 (removes the O(1e-16) DC drift of the FFTs).
    let s: f64 = h.iter().sum();
    let f = std::f64::consts::SQRT_2 / s;
    h.iter_mut().for_each(|v| *v *= f);
    Ok(h)
}

/// Orthonormality error max_k |Σ_n h\[n\] h\[n+2k\] − δ_k| of a scaling filter.
pub fn orthonormality_error(h: &[f64]) -> f64 {
    let l = h.len();
    (0..l.div_ceil(2))
        .map(|k| {
            let acc: f64 = h.iter().zip(&h[2 * k..]).map(|(a, b)| a * b).sum();
            (acc - if k == 0 { 1.0 } else { 0.0 }).abs()
        })
        .fold(0.0, f64::max)
}

/// Scaled vanishing-moment error max_{p<N} |Σ_n (−1)ⁿ (n/(L−1))ᵖ h\[n\]| of a
/// length-L = 2N scaling filter (zero for an exact dbN: H has an N-fold zero at ω = π).
pub fn vanishing_moment_error(h: &[f64], n_moments: usize) -> f64 {
    let denom = (h.len().max(2) - 1) as f64;
    (0..n_moments)
        .map(|p| {
            h.iter()
                .enumerate()
                .map(|(i, &v)| {
                    let sign = if i % 2 == 0 { 1.0 } else { -1.0 };
                    sign * (i as f64 / denom).powi(p as i32) * v
                })
                .sum::<f64>()
                .abs()
        })
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// db2 closed form (Daubechies 1988): h = [1+√3, 3+√3, 3−√3, 1−√3] / (4√2).
    /// Tolerance: 2 ulp of values ≤ 1 (the closed form itself is evaluated in f64).
    #[test]
    fn db2_closed_form() {
        let s3 = 3.0_f64.sqrt();
        let d = 4.0 * std::f64::consts::SQRT_2;
        let exact = [
            (1.0 + s3) / d,
            (3.0 + s3) / d,
            (3.0 - s3) / d,
            (1.0 - s3) / d,
        ];
        let t = daubechies_table(2).unwrap();
        let c = daubechies_computed(2).unwrap();
        for i in 0..4 {
            assert!((t[i] - exact[i]).abs() <= 4.5e-16, "table tap {i}");
            assert!((c[i] - exact[i]).abs() <= 1e-15, "computed tap {i}");
        }
    }

    /// Haar closed form h = [1/√2, 1/√2]: correctly rounded, so exactly FRAC_1_SQRT_2.
    #[test]
    fn db1_is_haar() {
        let t = daubechies_table(1).unwrap();
        assert_eq!(t, &[std::f64::consts::FRAC_1_SQRT_2; 2]);
    }

    #[test]
    fn order_range_errors() {
        assert!(matches!(
            daubechies_table(0),
            Err(WaveletError::DaubechiesOrder { n: 0, .. })
        ));
        assert!(daubechies_table(46).is_err());
        assert!(daubechies_computed(0).is_err());
        assert!(daubechies_computed(MAX_COMPUTED_ORDER + 1).is_err());
    }
}
