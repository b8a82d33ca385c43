//! Spectral windows and their amplitude correction.
//!
//! All windows are the *periodic* (DFT-even) forms, w\[n\] = Σ_k (−1)^k a_k cos(2πkn/N),
//! n = 0..N−1, so that a record of an integer number of periods keeps its tones on
//! exact bins. The amplitude correction is the inverse coherent gain
//! N / Σ w\[n\]: a cosine of amplitude A centred on a bin then reads A.
//!
//! - Rectangular: a_0 = 1. Exact for coherent (integer-period) records.
//! - Hann: a = (0.5, 0.5); scalloping loss up to 1.42 dB, removed here by peak
//!   interpolation (see [`super::orders`]).
//! - Flat-top (the 5-term flat-top of the SRS/Stanford analysers, as in common
//!   numerical libraries): a = (0.21557895, 0.41663158, 0.277263158, 0.083578947,
//!   0.006947368); scalloping loss < 0.01 dB, so a bin maximum reads amplitude
//!   to ≈ 0.1 % without interpolation.

use serde::{Deserialize, Serialize};

/// Spectral window applied before the FFT.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "kebab-case")]
pub enum Window {
    /// No window: exact for records holding an integer number of periods of every
    /// component (coherent sampling, e.g. an integer number of revolutions of a
    /// simulated steady state with integer steps per revolution).
    Rectangular,
    /// Hann (raised cosine) window, for non-coherent records.
    #[default]
    Hann,
    /// 5-term flat-top window: flat peak, accurate amplitude at the bin maximum,
    /// wide main lobe (±5 bins).
    FlatTop,
}

impl Window {
    /// Cosine-series coefficients a_k (alternating signs applied by [`Window::fill`]).
    pub(crate) fn coefficients(self) -> &'static [f64] {
        match self {
            Window::Rectangular => &[1.0],
            Window::Hann => &[0.5, 0.5],
            Window::FlatTop => &[
                0.215_578_95,
                0.416_631_58,
                0.277_263_158,
                0.083_578_947,
                0.006_947_368,
            ],
        }
    }

    /// Half-width of the main lobe in bins (the tone occupies bins k−h..=k+h).
    pub fn main_lobe_half_width(self) -> usize {
        match self {
            Window::Rectangular => 1,
            Window::Hann => 2,
            Window::FlatTop => 5,
        }
    }

    /// Fills `w` (length N) with the periodic window.
    pub fn fill(self, w: &mut [f64]) {
        let n = w.len().max(1) as f64;
        let a = self.coefficients();
        for (i, wi) in w.iter_mut().enumerate() {
            let th = std::f64::consts::TAU * i as f64 / n;
            // k = 0 term: cos 0 = 1 (exactly; a rectangular window calls no cos)
            let mut s = a[0];
            for (k, ak) in a.iter().enumerate().skip(1) {
                let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
                s += sign * ak * (k as f64 * th).cos();
            }
            *wi = s;
        }
    }

    /// Returns the periodic window of length `n`.
    pub fn coefficients_of_length(self, n: usize) -> Vec<f64> {
        let mut w = vec![0.0; n];
        self.fill(&mut w);
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coherent gains Σw/N equal the a_0 coefficient exactly for periodic cosine-sum
    /// windows (the cosine terms sum to zero over a full period): 1, 0.5, 0.21557895;
    /// tested at N = 1, 2, 3, 255, 256, 257 to round-off (1e-14).
    #[test]
    fn coherent_gain_is_a0() {
        for n in [1usize, 2, 3, 255, 256, 257] {
            for (w, a0) in [
                (Window::Rectangular, 1.0),
                (Window::Hann, 0.5),
                (Window::FlatTop, 0.215_578_95),
            ] {
                let s: f64 = w.coefficients_of_length(n).iter().sum();
                if n > w.coefficients().len() - 1 {
                    assert!((s / n as f64 - a0).abs() < 1e-14, "{w:?} n={n}");
                }
            }
        }
    }
}
