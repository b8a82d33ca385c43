//! Delay embedding and the choice of delay.
//!
//! The embedding of x with dimension m and delay τ (samples) is
//! X_i = (x_i, x_{i+τ}, …, x_{i+(m−1)τ}), i = 0 … N − (m−1)τ − 1.
//!
//! Delay choices:
//! - **first zero of the autocorrelation** r(τ) = Σ (x_i − x̄)(x_{i+τ} − x̄) / Σ (x_i − x̄)²
//!   (a quarter period for a sinusoid);
//! - **first minimum of the mutual information** I(τ) = Σ p_ab ln(p_ab / (p_a p_b))
//!   between x_i and x_{i+τ}, from a 2-D histogram with `bins` equal-width bins
//!   over [min x, max x]. Caveat: for a nearly periodic signal the histogram estimate
//!   has spurious early minima (a sine of period 40 samples shows one at τ = 5, not
//!   T/4 = 10); the mutual-information rule is meant for irregular (chaotic) series,
//!   the autocorrelation rule is the robust default.

use serde::{Deserialize, Serialize};

/// How to choose the embedding delay.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DelayChoice {
    /// A fixed delay in samples (≥ 1).
    Fixed(usize),
    /// First zero crossing of the autocorrelation.
    AutocorrelationZero,
    /// First local minimum of the mutual information (16 bins).
    MutualInformationMin,
}

/// First lag τ ∈ 1..=max_lag where the autocorrelation becomes ≤ 0; None if it
/// stays positive (or the series is constant).
pub fn delay_by_autocorrelation(x: &[f64], max_lag: usize) -> Option<usize> {
    let n = x.len();
    if n < 3 {
        return None;
    }
    let mean = x.iter().sum::<f64>() / n as f64;
    let var: f64 = x.iter().map(|v| (v - mean).powi(2)).sum();
    if var <= 0.0 {
        return None;
    }
    for lag in 1..=max_lag.min(n - 1) {
        let r: f64 = x[..n - lag]
            .iter()
            .zip(&x[lag..])
            .map(|(a, b)| (a - mean) * (b - mean))
            .sum();
        if r <= 0.0 {
            return Some(lag);
        }
    }
    None
}

/// Mutual information (nats) between x_i and x_{i+lag} from a `bins`×`bins` histogram.
pub fn mutual_information(x: &[f64], lag: usize, bins: usize) -> f64 {
    let n = x.len();
    if lag >= n || bins < 2 {
        return 0.0;
    }
    let min = x.iter().cloned().fold(f64::INFINITY, f64::min);
    let max = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if max.partial_cmp(&min) != Some(std::cmp::Ordering::Greater) {
        return 0.0;
    }
    let scale = bins as f64 / (max - min);
    let bin = |v: f64| (((v - min) * scale) as usize).min(bins - 1);
    let mut joint = vec![0usize; bins * bins];
    let mut pa = vec![0usize; bins];
    let mut pb = vec![0usize; bins];
    let m = n - lag;
    for i in 0..m {
        let a = bin(x[i]);
        let b = bin(x[i + lag]);
        joint[a * bins + b] += 1;
        pa[a] += 1;
        pb[b] += 1;
    }
    let mf = m as f64;
    let mut mi = 0.0;
    for a in 0..bins {
        for b in 0..bins {
            let c = joint[a * bins + b];
            if c > 0 {
                let pab = c as f64 / mf;
                mi += pab * (pab / ((pa[a] as f64 / mf) * (pb[b] as f64 / mf))).ln();
            }
        }
    }
    mi
}

/// First lag τ ∈ 1..max_lag at which the mutual information has a local minimum
/// (I(τ) < I(τ−1) and I(τ) ≤ I(τ+1)); None if it decreases monotonically.
pub fn delay_by_mutual_information(x: &[f64], max_lag: usize, bins: usize) -> Option<usize> {
    let mut prev = mutual_information(x, 0, bins);
    let mut cur = mutual_information(x, 1, bins);
    for lag in 1..max_lag {
        let next = mutual_information(x, lag + 1, bins);
        if cur < prev && cur <= next {
            return Some(lag);
        }
        prev = cur;
        cur = next;
    }
    None
}

/// Resolves a [`DelayChoice`] for `x`, searching lags up to `max_lag`.
pub fn choose_delay(x: &[f64], choice: DelayChoice, max_lag: usize) -> Option<usize> {
    match choice {
        DelayChoice::Fixed(d) => (d >= 1).then_some(d),
        DelayChoice::AutocorrelationZero => delay_by_autocorrelation(x, max_lag),
        DelayChoice::MutualInformationMin => delay_by_mutual_information(x, max_lag, 16),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// cos(2π i/40) has autocorrelation ≈ cos(2π τ/40): first zero at τ = 10 (a quarter
    /// period; the finite-record bias shifts it by < 1 sample).
    #[test]
    fn autocorrelation_zero_of_cosine_is_quarter_period() {
        let x: Vec<f64> = (0..4000)
            .map(|i| (std::f64::consts::TAU * i as f64 / 40.0).cos())
            .collect();
        assert_eq!(delay_by_autocorrelation(&x, 100), Some(10));
    }

    /// The histogram estimator against closed forms: at lag 0 the MI is the entropy
    /// of the binned distribution, ln 16 for a series spread evenly over 16 bins (exact
    /// up to round-off); for independent samples (seeded uniform) it is the estimator's
    /// bias ≈ (B − 1)²/(2N) = 0.011 for B = 16, N = 1e4 (accepted < 0.03).
    #[test]
    fn mutual_information_closed_forms() {
        let x: Vec<f64> = (0..16_000).map(|i| (i % 16) as f64 + 0.5).collect();
        assert!((mutual_information(&x, 0, 16) - 16f64.ln()).abs() < 1e-12);
        let mut rng = crate::rng::SplitMix64::new(11);
        let u: Vec<f64> = (0..10_000).map(|_| rng.next_f64()).collect();
        let mi = mutual_information(&u, 1, 16);
        assert!(mi > 0.0 && mi < 0.03, "{mi}");
    }
}
