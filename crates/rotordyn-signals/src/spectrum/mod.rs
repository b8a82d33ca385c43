//! One-sided amplitude spectrum in true amplitude units.
//!
//! For a record x\[n\], n = 0..N−1, sampled at f_s, windowed by w\[n\]:
//!
//! X_k = Σ_n w\[n\] x\[n\] e^{−2πi kn/N},   f_k = k f_s / N,
//!
//! A_k = 2|X_k| / Σ w  (0 < k < N/2),   A_0 = |X_0| / Σ w,   A_{N/2} = |X_{N/2}| / Σ w,
//!
//! φ_k = arg X_k.
//!
//! **Normalization:** a component A cos(2π f t + φ) lying on bin k reads A_k = A and
//! φ_k = φ (radians; time origin t = 0 at the first sample of the record). This holds
//! for every window here: the periodic windows have a real, positive DFT at zero
//! offset (Σ w), so on a bin the window only scales the line, and the scale is undone
//! by Σ w. Frequencies are in Hz; the order axis is f / f_rev, f_rev the running speed
//! in Hz (rev/s).
//!
//! **Usage:** [`SpectrumPlan`] builds the FFT plan and buffers once and computes many
//! records of the same length without allocating; [`amplitude_spectrum`] is the
//! owning convenience form.

mod measures;
mod orders;
mod window;

pub use measures::{
    harmonic_power_fraction, line_power_fraction, spectral_flatness, spectral_flatness_band,
};
pub use orders::{
    order_table, order_table_of_spectrum, standard_orders, Order, OrderLine, OrderTable,
};
pub use window::Window;

use crate::error::{check_finite, check_positive, Result, SignalError};
use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};
use serde::{Deserialize, Serialize};
use std::cell::RefCell;
use std::sync::Arc;

thread_local! {
    /// One FFT planner per thread: planning a long mixed-radix transform
    /// costs more than running it, and a sweep analyses records of the same
    /// length point after point. A plan depends only on the length and the
    /// CPU, so reusing it changes no result.
    static PLANNER: RefCell<RealFftPlanner<f64>> = RefCell::new(RealFftPlanner::new());
    /// The last few window sample sets (one cos per sample and term: for a
    /// 196,608-point Hann record that is more than its FFT), newest last.
    static WINDOWS: RefCell<Vec<(Window, usize, Vec<f64>)>> = const { RefCell::new(Vec::new()) };
}

/// How many window sample sets each thread keeps.
const WINDOW_CACHE: usize = 4;

/// The window's samples for length `n`, from the thread's cache.
fn window_samples(window: Window, n: usize) -> Vec<f64> {
    WINDOWS.with(|c| {
        let mut c = c.borrow_mut();
        if let Some((_, _, w)) = c.iter().find(|(wi, ni, _)| *wi == window && *ni == n) {
            return w.clone();
        }
        let w = window.coefficients_of_length(n);
        if c.len() == WINDOW_CACHE {
            c.remove(0);
        }
        c.push((window, n, w.clone()));
        w
    })
}

/// One-sided amplitude spectrum of a real record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Spectrum {
    /// Frequency of each bin, Hz (f_k = k f_s / N, or the kept bins after decimation).
    pub freq_hz: Vec<f64>,
    /// The same axis in orders of the running speed: f_k / f_rev (1.0 = 1X).
    pub order: Vec<f64>,
    /// Amplitude of each bin in the units of the signal (peak, not RMS).
    pub amplitude: Vec<f64>,
    /// Phase of each bin, rad, of a cosine referenced to the first sample:
    /// x ≈ A cos(2π f t + φ). Exact on a bin for every window here (see module doc);
    /// meaningless where the amplitude is at round-off level.
    pub phase_rad: Vec<f64>,
    /// Window used.
    pub window: Window,
    /// Sampling frequency, Hz.
    pub fs_hz: f64,
    /// Running speed, Hz (revolutions per second).
    pub rev_hz: f64,
    /// Record length N in samples.
    pub n_samples: usize,
    /// Bin spacing f_s/N, Hz (before decimation).
    pub bin_hz: f64,
    /// True when the bins were decimated for output (see [`Spectrum::decimated`]).
    pub decimated: bool,
}

impl Spectrum {
    /// Peak-preserving decimation for plots and reports: keeps bins with
    /// `order ≤ max_order` (when given) and, if more than `max_points` remain, groups
    /// consecutive bins and keeps in each group the bin of largest amplitude (so no
    /// spectral line disappears). `max_points = 0` keeps all bins.
    pub fn decimated(&self, max_order: Option<f64>, max_points: usize) -> Spectrum {
        let len = self
            .order
            .len()
            .min(self.freq_hz.len())
            .min(self.amplitude.len())
            .min(self.phase_rad.len());
        let keep = match max_order {
            Some(m) => self.order[..len].iter().take_while(|&&o| o <= m).count(),
            None => len,
        };
        let mut out = Spectrum {
            freq_hz: Vec::new(),
            order: Vec::new(),
            amplitude: Vec::new(),
            phase_rad: Vec::new(),
            decimated: true,
            ..self.clone()
        };
        let group = if max_points == 0 || keep <= max_points {
            1
        } else {
            keep.div_ceil(max_points)
        };
        let mut start = 0;
        while start < keep {
            let end = (start + group).min(keep);
            let mut best = start;
            for i in start..end {
                if self.amplitude[i] > self.amplitude[best] {
                    best = i;
                }
            }
            out.freq_hz.push(self.freq_hz[best]);
            out.order.push(self.order[best]);
            out.amplitude.push(self.amplitude[best]);
            out.phase_rad.push(self.phase_rad[best]);
            start = end;
        }
        out.decimated = group > 1 || keep < len;
        out
    }
}

/// Reusable FFT plan, window and buffers for records of one length.
pub struct SpectrumPlan {
    n: usize,
    window: Window,
    w: Vec<f64>,
    w_sum: f64,
    fft: Arc<dyn RealToComplex<f64>>,
    input: Vec<f64>,
    output: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
}

impl std::fmt::Debug for SpectrumPlan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SpectrumPlan")
            .field("n", &self.n)
            .field("window", &self.window)
            .finish()
    }
}

impl SpectrumPlan {
    /// Plans an N-point real FFT with the given window. N ≥ 2.
    pub fn new(n: usize, window: Window) -> Result<Self> {
        if n < 2 {
            return Err(SignalError::TooShort {
                what: "spectrum",
                found: n,
                needed: 2,
            });
        }
        let fft = PLANNER.with(|p| p.borrow_mut().plan_fft_forward(n));
        let w = window_samples(window, n);
        let w_sum = w.iter().sum();
        Ok(Self {
            n,
            window,
            input: fft.make_input_vec(),
            output: fft.make_output_vec(),
            scratch: fft.make_scratch_vec(),
            w,
            w_sum,
            fft,
        })
    }

    /// Number of one-sided bins, N/2 + 1.
    pub fn n_bins(&self) -> usize {
        self.n / 2 + 1
    }

    /// Record length N.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false (N ≥ 2); present for API symmetry.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Sum of the window, Σ w\[n\] (N for rectangular).
    pub fn window_sum(&self) -> f64 {
        self.w_sum
    }

    /// Computes amplitude and phase into caller buffers of length N/2+1 without
    /// allocating. `x` must have length N.
    pub fn compute_into(
        &mut self,
        x: &[f64],
        amplitude: &mut [f64],
        phase: &mut [f64],
    ) -> Result<()> {
        let nb = self.n_bins();
        if x.len() != self.n {
            return Err(SignalError::LengthMismatch {
                what: "spectrum record vs plan",
                a: x.len(),
                b: self.n,
            });
        }
        if amplitude.len() != nb || phase.len() != nb {
            return Err(SignalError::LengthMismatch {
                what: "spectrum output buffers vs N/2+1",
                a: amplitude.len().min(phase.len()),
                b: nb,
            });
        }
        for ((inp, &xi), &wi) in self.input.iter_mut().zip(x).zip(&self.w) {
            *inp = xi * wi;
        }
        self.fft
            .process_with_scratch(&mut self.input, &mut self.output, &mut self.scratch)
            .map_err(|_| SignalError::LengthMismatch {
                what: "FFT buffers",
                a: x.len(),
                b: self.n,
            })?;
        let nyquist = if self.n % 2 == 0 {
            Some(self.n / 2)
        } else {
            None
        };
        for (k, c) in self.output.iter().enumerate() {
            let scale = if k == 0 || Some(k) == nyquist {
                1.0
            } else {
                2.0
            };
            amplitude[k] = scale * c.norm() / self.w_sum;
            phase[k] = c.im.atan2(c.re);
        }
        Ok(())
    }

    /// Complex one-sided DFT of the last computed record (X_k, unscaled).
    pub fn last_dft(&self) -> &[Complex<f64>] {
        &self.output
    }

    /// The window samples.
    pub fn window_samples(&self) -> &[f64] {
        &self.w
    }
}

/// One-sided amplitude spectrum of `x` sampled at `fs_hz` (Hz), with the order axis
/// referred to the running speed `rev_hz` (rev/s).
///
/// Errors: `fs_hz` or `rev_hz` not finite/positive, fewer than 2 samples, non-finite
/// samples.
pub fn amplitude_spectrum(x: &[f64], fs_hz: f64, rev_hz: f64, window: Window) -> Result<Spectrum> {
    check_positive("fs_hz", fs_hz)?;
    check_positive("rev_hz", rev_hz)?;
    check_finite("spectrum input", x)?;
    let mut plan = SpectrumPlan::new(x.len(), window)?;
    let nb = plan.n_bins();
    let mut amplitude = vec![0.0; nb];
    let mut phase_rad = vec![0.0; nb];
    plan.compute_into(x, &mut amplitude, &mut phase_rad)?;
    Ok(spectrum_of(
        x.len(),
        fs_hz,
        rev_hz,
        window,
        amplitude,
        phase_rad,
    ))
}

/// The [`Spectrum`] of an N-sample record from its amplitudes and phases.
fn spectrum_of(
    n: usize,
    fs_hz: f64,
    rev_hz: f64,
    window: Window,
    amplitude: Vec<f64>,
    phase_rad: Vec<f64>,
) -> Spectrum {
    let bin_hz = fs_hz / n as f64;
    let freq_hz: Vec<f64> = (0..amplitude.len()).map(|k| k as f64 * bin_hz).collect();
    let order = freq_hz.iter().map(|f| f / rev_hz).collect();
    Spectrum {
        freq_hz,
        order,
        amplitude,
        phase_rad,
        window,
        fs_hz,
        rev_hz,
        n_samples: n,
        bin_hz,
        decimated: false,
    }
}

/// One-sided amplitude spectra of `x` under several windows from a single
/// FFT: every window here is a cosine sum, w[n] = Σₖ (−1)ᵏ aₖ cos(2πkn/N),
/// so the DFT of the windowed record is
/// Yₘ = a₀Xₘ + Σₖ₌₁ (−1)ᵏ (aₖ/2)(Xₘ₋ₖ + Xₘ₊ₖ) of the rectangular DFT X (indices
/// mod N, X₋ⱼ = conj Xⱼ), and Σ w = N a₀. The same spectra as
/// [`amplitude_spectrum`] per window, up to rounding. Errors as
/// [`amplitude_spectrum`].
pub fn amplitude_spectra(
    x: &[f64],
    fs_hz: f64,
    rev_hz: f64,
    windows: &[Window],
) -> Result<Vec<Spectrum>> {
    check_positive("fs_hz", fs_hz)?;
    check_positive("rev_hz", rev_hz)?;
    check_finite("spectrum input", x)?;
    let n = x.len();
    let mut plan = SpectrumPlan::new(n, Window::Rectangular)?;
    let nb = plan.n_bins();
    let (mut amp, mut ph) = (vec![0.0; nb], vec![0.0; nb]);
    plan.compute_into(x, &mut amp, &mut ph)?;
    let rect = spectrum_of(n, fs_hz, rev_hz, Window::Rectangular, amp, ph);
    let dft = plan.last_dft();
    // X_j for any integer j (one-sided storage, conjugate symmetry)
    let at = |j: i64| -> Complex<f64> {
        let j = j.rem_euclid(n as i64) as usize;
        if j < nb {
            dft[j]
        } else {
            dft[n - j].conj()
        }
    };
    let nyquist = (n % 2 == 0).then_some(n / 2);
    Ok(windows
        .iter()
        .map(|&window| {
            if window == Window::Rectangular {
                return rect.clone();
            }
            let a = window.coefficients();
            let w_sum = n as f64 * a[0];
            let mut amplitude = vec![0.0; nb];
            let mut phase_rad = vec![0.0; nb];
            for m in 0..nb {
                let mut y = at(m as i64) * a[0];
                for (k, &ak) in a.iter().enumerate().skip(1) {
                    let sign = if k % 2 == 0 { 0.5 } else { -0.5 };
                    let k = k as i64;
                    y += (at(m as i64 - k) + at(m as i64 + k)) * (sign * ak);
                }
                let scale = if m == 0 || Some(m) == nyquist {
                    1.0
                } else {
                    2.0
                };
                amplitude[m] = scale * y.norm() / w_sum;
                phase_rad[m] = y.im.atan2(y.re);
            }
            Spectrum {
                amplitude,
                phase_rad,
                window,
                ..rect.clone()
            }
        })
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The windowed spectra derived from one rectangular FFT equal the
    /// spectra computed with each window applied before its own FFT (to
    /// 1e-12 of the largest amplitude), for even and odd record lengths and
    /// a record with incommensurate tones, noise-like content and an offset.
    #[test]
    fn spectra_from_one_fft_equal_windowed_ffts() {
        for n in [4096_usize, 3001] {
            let x: Vec<f64> = (0..n)
                .map(|i| {
                    let t = i as f64 / n as f64;
                    0.3 + (2.0 * std::f64::consts::PI * 37.3 * t).cos()
                        + 0.2 * (2.0 * std::f64::consts::PI * 401.7 * t + 0.4).sin()
                        + 0.05 * ((i * 7919 % 1013) as f64 / 1013.0 - 0.5)
                })
                .collect();
            let windows = [Window::Hann, Window::Rectangular, Window::FlatTop];
            let derived = amplitude_spectra(&x, 1000.0, 10.0, &windows).unwrap();
            for (w, d) in windows.iter().zip(&derived) {
                let direct = amplitude_spectrum(&x, 1000.0, 10.0, *w).unwrap();
                let peak = direct.amplitude.iter().fold(0.0_f64, |a, &b| a.max(b));
                let worst = direct
                    .amplitude
                    .iter()
                    .zip(&d.amplitude)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0_f64, f64::max);
                assert!(
                    worst < 1e-12 * peak,
                    "{w:?}, N = {n}: {worst:e} of {peak:e}"
                );
                assert_eq!(d.window, *w);
                assert_eq!(d.amplitude.len(), direct.amplitude.len());
                // phases where the amplitude is well above rounding
                for k in 0..direct.amplitude.len() {
                    if direct.amplitude[k] > 1e-6 * peak {
                        let dp = (direct.phase_rad[k] - d.phase_rad[k]).sin().abs();
                        assert!(dp < 1e-8, "{w:?}, N = {n}, bin {k}: phase {dp:e}");
                    }
                }
            }
        }
    }
}
