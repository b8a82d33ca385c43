//! Scalar measures of a spectrum used by the motion classifier.
//!
//! Power per bin is P_k = A_k² (proportional to the power A²/2 of the line). DC and the
//! first h bins (h = main-lobe half-width of the window, where DC leaks) are excluded
//! from every total.
//!
//! - **Harmonic power fraction** H(f₀) = Σ_{k near m f₀, m ≥ 1} P_k / Σ_k P_k: the share
//!   of power in the lines at multiples of a fundamental f₀ (for period-n motion
//!   f₀ = f_rev/n and H → 1; chaos and quasi-periodic motion leave power elsewhere).
//! - **Spectral flatness** F = exp(mean ln P_k) / mean P_k ∈ (0, 1]: geometric over
//!   arithmetic mean. A discrete (line) spectrum gives F ≪ 1 (≈ 1e-10 and below for
//!   clean synthetic lines), a broadband spectrum larger values (white noise ≈ e^{−γ} =
//!   0.56). A floor of 1e-30·max P keeps ln finite.
//! - **Line power fraction** L(n_lines) = share of power in the n strongest local
//!   maxima of P, each with its main lobe (±h bins): ≈ 1 for a discrete spectrum with at
//!   most n lines (commensurate or not), clearly below 1 for a continuous spectrum.

use super::Spectrum;

fn first_bin(spec: &Spectrum) -> usize {
    spec.window.main_lobe_half_width() + 1
}

fn total_power(spec: &Spectrum) -> f64 {
    spec.amplitude
        .iter()
        .skip(first_bin(spec))
        .map(|a| a * a)
        .sum()
}

/// Share of the (non-DC) power in lines at multiples of `fundamental_hz`, each line
/// taking the bins within ±(`half_width_bins`) of m·f₀. Returns 0 for an all-zero
/// spectrum or a non-positive fundamental, 1 when f₀ is below the bin spacing (every
/// bin is then a multiple). Needs an undecimated spectrum.
pub fn harmonic_power_fraction(
    spec: &Spectrum,
    fundamental_hz: f64,
    half_width_bins: usize,
) -> f64 {
    let total = total_power(spec);
    if total <= 0.0 || fundamental_hz.is_nan() || fundamental_hz <= 0.0 || spec.bin_hz <= 0.0 {
        return 0.0;
    }
    if fundamental_hz < spec.bin_hz {
        // lines closer than one bin: every bin lies at a multiple
        return 1.0;
    }
    let nb = spec.amplitude.len();
    let k0 = first_bin(spec);
    let mut mask = vec![false; nb];
    let mut m = 1.0;
    loop {
        let b = m * fundamental_hz / spec.bin_hz;
        if b > nb as f64 + half_width_bins as f64 {
            break;
        }
        let c = b.round() as i64;
        let lo = (c - half_width_bins as i64).max(k0 as i64);
        let hi = (c + half_width_bins as i64).min(nb as i64 - 1);
        for k in lo..=hi {
            if k >= 0 {
                mask[k as usize] = true;
            }
        }
        m += 1.0;
    }
    let inside: f64 = (k0..nb)
        .filter(|&k| mask[k])
        .map(|k| spec.amplitude[k].powi(2))
        .sum();
    inside / total
}

/// Spectral flatness (Wiener entropy) of the non-DC power spectrum; see module doc.
pub fn spectral_flatness(spec: &Spectrum) -> f64 {
    spectral_flatness_band(spec, f64::INFINITY)
}

/// Spectral flatness over the bins from the first non-DC bin up to `max_hz`. For an
/// oversampled signal the empty band above its content (round-off) would dominate the
/// geometric mean; restricting the band (e.g. to 10X) measures the content itself.
pub fn spectral_flatness_band(spec: &Spectrum, max_hz: f64) -> f64 {
    let k0 = first_bin(spec);
    let p: Vec<f64> = spec
        .amplitude
        .iter()
        .zip(&spec.freq_hz)
        .skip(k0)
        .take_while(|(_, f)| **f <= max_hz)
        .map(|(a, _)| a * a)
        .collect();
    if p.is_empty() {
        return 0.0;
    }
    let max = p.iter().cloned().fold(0.0, f64::max);
    if max <= 0.0 {
        return 0.0;
    }
    let floor = 1e-30 * max;
    let n = p.len() as f64;
    let mean_ln = p.iter().map(|&v| (v + floor).ln()).sum::<f64>() / n;
    let mean = p.iter().map(|&v| v + floor).sum::<f64>() / n;
    mean_ln.exp() / mean
}

/// Share of the non-DC power in the `n_lines` strongest local maxima of the power
/// spectrum, each with its main lobe (±h bins of the window); see module doc.
pub fn line_power_fraction(spec: &Spectrum, n_lines: usize) -> f64 {
    let total = total_power(spec);
    if total <= 0.0 {
        return 0.0;
    }
    let k0 = first_bin(spec);
    let h = spec.window.main_lobe_half_width();
    let a = &spec.amplitude;
    let nb = a.len();
    let mut peaks: Vec<usize> = (k0..nb)
        .filter(|&k| {
            let left = if k > k0 { a[k - 1] } else { 0.0 };
            let right = if k + 1 < nb { a[k + 1] } else { 0.0 };
            a[k] > left && a[k] >= right
        })
        .collect();
    peaks.sort_by(|&i, &j| a[j].total_cmp(&a[i]).then(i.cmp(&j)));
    let mut mask = vec![false; nb];
    for &p in peaks.iter().take(n_lines) {
        let lo = p.saturating_sub(h).max(k0);
        let hi = (p + h).min(nb - 1);
        for m in &mut mask[lo..=hi] {
            *m = true;
        }
    }
    let inside: f64 = (k0..nb).filter(|&k| mask[k]).map(|k| a[k] * a[k]).sum();
    inside / total
}
