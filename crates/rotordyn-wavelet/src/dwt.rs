//! One level of the discrete wavelet transform and its inverse (MATLAB `dwt.m`
//! with shift 0 / pywt `dwt`, identical to each other; reference README §2.1).
//!
//! With y the extended record (see [`ExtensionMode`]) and `Lo_D`, `Hi_D` the
//! decomposition filters of length L:
//!
//! z = conv(y, Lo_D, 'valid'),   cA[i] = z[2i+1]   (odd samples, 0-based),
//!
//! and likewise cD with `Hi_D`. Because `Lo_D` = reverse(`rec_lo`), this is the
//! correlation cA[i] = Σ_k rec_lo[k] · y[2i+1+k], which is what the code computes
//! (cD with `rec_hi`), both in one pass over each window.
//!
//! The inverse [`idwt`] applies the adjoint (transpose) of that analysis
//! operator. For an orthonormal bank the adjoint is the inverse: exactly for
//! `Periodization` (output length 2·len(cA)), and on the interior record
//! positions for `Symmetric`/`Zero` (output length 2·len(cA) − L + 2 as in pywt;
//! for odd n that is n + 1: drop the last sample).

use crate::error::{check_signal, Result, WaveletError};
use crate::mode::ExtensionMode;
use crate::wavelet::Wavelet;

/// Length of cA (and of cD) after one DWT step of a length-`n` record with a
/// filter of length `filter_len`: ⌊(n+L−1)/2⌋ for `Symmetric`/`Zero`, ⌈n/2⌉ for
/// `Periodization`.
pub fn dwt_len(n: usize, filter_len: usize, mode: ExtensionMode) -> usize {
    match mode {
        ExtensionMode::Symmetric | ExtensionMode::Zero => (n + filter_len).saturating_sub(1) / 2,
        ExtensionMode::Periodization => n.div_ceil(2),
    }
}

/// Half-point symmetric index map with repetition: i ↦ k = i mod 2n, then
/// 2n−1−k if k ≥ n.
#[inline]
fn reflect(i: isize, n: usize) -> usize {
    let p = 2 * n as isize;
    let k = i.rem_euclid(p) as usize;
    if k >= n {
        2 * n - 1 - k
    } else {
        k
    }
}

/// Writes the extended record for one DWT step into `ext` (cleared first; no
/// allocation once its capacity suffices). `x` must be non-empty.
pub(crate) fn extend_into(x: &[f64], filter_len: usize, mode: ExtensionMode, ext: &mut Vec<f64>) {
    let n = x.len();
    ext.clear();
    match mode {
        ExtensionMode::Symmetric => {
            let pad = filter_len - 1;
            ext.extend((0..pad).map(|t| x[reflect(t as isize - pad as isize, n)]));
            ext.extend_from_slice(x);
            ext.extend((0..pad).map(|t| x[reflect((n + t) as isize, n)]));
        }
        ExtensionMode::Zero => {
            let pad = filter_len - 1;
            ext.resize(pad, 0.0);
            ext.extend_from_slice(x);
            ext.resize(n + 2 * pad, 0.0);
        }
        ExtensionMode::Periodization => {
            // Even length n' (last sample repeated once for odd n), period n'.
            let ne = n + n % 2;
            let pad = filter_len / 2;
            let at = |j: usize| x[j.min(n - 1)];
            ext.extend((0..pad).map(|t| at((t + ne - pad % ne) % ne)));
            ext.extend_from_slice(x);
            if ne > n {
                ext.push(x[n - 1]);
            }
            ext.extend((0..pad).map(|t| at(t % ne)));
        }
    }
}

/// Both correlations Σ g[k]·w[k] and Σ h[k]·w[k] over one window, with four
/// partial sums each (the filters are long: 88 taps for db44).
#[inline]
fn dot2(g: &[f64], h: &[f64], w: &[f64]) -> (f64, f64) {
    let mut a = [0.0f64; 4];
    let mut d = [0.0f64; 4];
    let gc = g.chunks_exact(4);
    let hc = h.chunks_exact(4);
    let wc = w.chunks_exact(4);
    let (gr, hr, wr) = (gc.remainder(), hc.remainder(), wc.remainder());
    for ((g4, h4), w4) in gc.zip(hc).zip(wc) {
        for j in 0..4 {
            a[j] += g4[j] * w4[j];
            d[j] += h4[j] * w4[j];
        }
    }
    let mut ar = 0.0;
    let mut dr = 0.0;
    for ((gv, hv), wv) in gr.iter().zip(hr).zip(wr) {
        ar += gv * wv;
        dr += hv * wv;
    }
    (
        (a[0] + a[1]) + (a[2] + a[3]) + ar,
        (d[0] + d[1]) + (d[2] + d[3]) + dr,
    )
}

/// Analysis on an already extended record: cA[i] = Σ_k rec_lo[k]·ext[2i+1+k].
#[inline]
pub(crate) fn analyse(ext: &[f64], w: &Wavelet, ca: &mut [f64], cd: &mut [f64]) {
    let lf = w.rec_lo.len();
    for (i, (a, d)) in ca.iter_mut().zip(cd.iter_mut()).enumerate() {
        let s = 2 * i + 1;
        let (va, vd) = dot2(&w.rec_lo, &w.rec_hi, &ext[s..s + lf]);
        *a = va;
        *d = vd;
    }
}

/// One DWT step into caller buffers (the allocation-free layer).
///
/// `ext` is scratch space (grown as needed, then reused); `ca` and `cd` must have
/// length [`dwt_len`]`(x.len(), L, mode)`. Samples are not checked for
/// finiteness here (NaN in, NaN out); [`dwt`] checks them.
///
/// # Errors
/// [`WaveletError::EmptySignal`] for empty `x`, [`WaveletError::LengthMismatch`]
/// for wrongly sized outputs.
pub fn dwt_into(
    x: &[f64],
    wavelet: &Wavelet,
    mode: ExtensionMode,
    ext: &mut Vec<f64>,
    ca: &mut [f64],
    cd: &mut [f64],
) -> Result<()> {
    if x.is_empty() {
        return Err(WaveletError::EmptySignal { field: "x" });
    }
    wavelet.validate()?;
    let expected = dwt_len(x.len(), wavelet.filter_len(), mode);
    for (field, got) in [("ca", ca.len()), ("cd", cd.len())] {
        if got != expected {
            return Err(WaveletError::LengthMismatch {
                field,
                got,
                expected,
            });
        }
    }
    extend_into(x, wavelet.filter_len(), mode, ext);
    analyse(ext, wavelet, ca, cd);
    Ok(())
}

/// One DWT step: approximation and detail coefficients `(cA, cD)`, each of
/// length [`dwt_len`]. Equal to pywt `dwt(x, w, mode)` and MATLAB
/// `dwt(x, Lo_D, Hi_D, 'mode', m)` (to rounding).
///
/// # Errors
/// [`WaveletError::EmptySignal`], [`WaveletError::NonFiniteSample`].
pub fn dwt(x: &[f64], wavelet: &Wavelet, mode: ExtensionMode) -> Result<(Vec<f64>, Vec<f64>)> {
    check_signal(x, "x")?;
    let m = dwt_len(x.len(), wavelet.filter_len(), mode);
    let mut ca = vec![0.0; m];
    let mut cd = vec![0.0; m];
    let mut ext = Vec::new();
    dwt_into(x, wavelet, mode, &mut ext, &mut ca, &mut cd)?;
    Ok((ca, cd))
}

/// Inverse of one DWT step (the adjoint of [`dwt`]'s analysis operator).
///
/// * `Periodization`: returns 2·len(cA) samples; equals the original record for
///   even n (for odd n drop the appended last sample).
/// * `Symmetric`, `Zero`: returns 2·len(cA) − L + 2 samples (pywt's length); the
///   first n equal the original record.
///
/// # Errors
/// [`WaveletError::LengthMismatch`] if cA and cD differ in length or (for
/// `Symmetric`/`Zero`) are shorter than L/2; [`WaveletError::EmptySignal`];
/// [`WaveletError::NonFiniteSample`].
pub fn idwt(ca: &[f64], cd: &[f64], wavelet: &Wavelet, mode: ExtensionMode) -> Result<Vec<f64>> {
    check_signal(ca, "ca")?;
    check_signal(cd, "cd")?;
    wavelet.validate()?;
    let m = ca.len();
    if cd.len() != m {
        return Err(WaveletError::LengthMismatch {
            field: "cd",
            got: cd.len(),
            expected: m,
        });
    }
    let lf = wavelet.filter_len();
    let g = &wavelet.rec_lo;
    let h = &wavelet.rec_hi;
    match mode {
        ExtensionMode::Periodization => {
            // cA[i] = Σ_k g[k] x[(2i+1+k−L/2) mod 2m]  ⇒  scatter the transpose.
            let ne = 2 * m;
            let mut x = vec![0.0; ne];
            let off = lf / 2;
            for i in 0..m {
                for k in 0..lf {
                    let t = (2 * i + 1 + k + ne * lf - off) % ne;
                    x[t] += ca[i] * g[k] + cd[i] * h[k];
                }
            }
            Ok(x)
        }
        ExtensionMode::Symmetric | ExtensionMode::Zero => {
            if 2 * m + 2 <= lf {
                return Err(WaveletError::LengthMismatch {
                    field: "ca",
                    got: m,
                    expected: lf / 2,
                });
            }
            // cA[i] = Σ_k g[k] x̃[2i+2+k−L]  ⇒  x[t] = Σ over t = 2i+2+k−L.
            let len = 2 * m + 2 - lf;
            let mut x = vec![0.0; len];
            for i in 0..m {
                for k in 0..lf {
                    let t = 2 * i + 2 + k;
                    if t >= lf && t - lf < len {
                        x[t - lf] += ca[i] * g[k] + cd[i] * h[k];
                    }
                }
            }
            Ok(x)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Haar by hand (periodization, L/2 = 1): the window ext[2i+1..2i+3] is
    /// x[2i..2i+2], rec_lo = [r, r], rec_hi = [r, −r] with r = 1/√2, so
    /// cA[i] = r(x[2i] + x[2i+1]) and cD[i] = r(x[2i] − x[2i+1]). Tolerance: 2 ulp.
    #[test]
    fn haar_by_hand() {
        let w = Wavelet::from_name("haar").unwrap();
        let x = [1.0, 3.0, -2.0, 5.0];
        let (a, d) = dwt(&x, &w, ExtensionMode::Periodization).unwrap();
        let r = std::f64::consts::FRAC_1_SQRT_2;
        let ea = [4.0 * r, 3.0 * r];
        let ed = [-2.0 * r, -7.0 * r];
        for i in 0..2 {
            assert!((a[i] - ea[i]).abs() < 1e-15 && (d[i] - ed[i]).abs() < 1e-15);
        }
    }

    /// Repeated reflection for n < L: x = [a, b], L−1 = 3 left samples are
    /// (i = −3, −2, −1) ↦ (k = 1, 2, 3 mod 4) ↦ (x1, x1, x0) — i.e. … b a | a b | b a a …
    #[test]
    fn repeated_reflection() {
        let mut ext = Vec::new();
        extend_into(&[1.0, 2.0], 4, ExtensionMode::Symmetric, &mut ext);
        assert_eq!(ext, vec![2.0, 2.0, 1.0, 1.0, 2.0, 2.0, 1.0, 1.0]);
        extend_into(&[1.0, 2.0, 3.0], 4, ExtensionMode::Periodization, &mut ext);
        // n' = 4: [1 2 3 3], pad 2 each side: 3 3 | 1 2 3 3 | 1 2
        assert_eq!(ext, vec![3.0, 3.0, 1.0, 2.0, 3.0, 3.0, 1.0, 2.0]);
        extend_into(&[1.0], 6, ExtensionMode::Periodization, &mut ext);
        assert_eq!(ext, vec![1.0; 8]);
        extend_into(&[1.0, 2.0], 2, ExtensionMode::Zero, &mut ext);
        assert_eq!(ext, vec![0.0, 1.0, 2.0, 0.0]);
    }

    #[test]
    fn lengths() {
        assert_eq!(dwt_len(4096, 88, ExtensionMode::Symmetric), 2091);
        assert_eq!(dwt_len(3001, 20, ExtensionMode::Periodization), 1501);
        let w = Wavelet::from_name("db2").unwrap();
        let mut ext = Vec::new();
        let mut a = vec![0.0; 2];
        let mut d = vec![0.0; 3];
        assert!(matches!(
            dwt_into(
                &[1.0; 4],
                &w,
                ExtensionMode::Periodization,
                &mut ext,
                &mut a,
                &mut d
            ),
            Err(WaveletError::LengthMismatch { field: "cd", .. })
        ));
        assert!(dwt(&[], &w, ExtensionMode::Zero).is_err());
        assert!(dwt(&[1.0, f64::INFINITY], &w, ExtensionMode::Zero).is_err());
        assert!(idwt(&[1.0], &[1.0, 2.0], &w, ExtensionMode::Zero).is_err());
    }
}
