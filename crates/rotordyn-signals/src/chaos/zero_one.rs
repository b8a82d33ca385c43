//! Gottwald–Melbourne 0-1 test for chaos, correlation method.
//!
//! After G. A. Gottwald and I. Melbourne, "On the implementation of the 0-1 test for
//! chaos", SIAM J. Appl. Dyn. Syst. 8 (2009). For a series φ(j), j = 1..N, and a
//! frequency c ∈ (0, π):
//!
//! p_c(n) = Σ_{j≤n} φ(j) cos(jc),   q_c(n) = Σ_{j≤n} φ(j) sin(jc),
//!
//! M_c(n) = mean_{j=1}^{N−n} [(p_c(j+n) − p_c(j))² + (q_c(j+n) − q_c(j))²],  n ≤ n_cut,
//!
//! D_c(n) = M_c(n) − (Eφ)² (1 − cos nc)/(1 − cos c)   (oscillatory term removed),
//!
//! K_c = corr(n, D_c(n)) over n = 1..n_cut  (Pearson correlation),
//!
//! K = median of K_c over `n_c` values of c drawn uniformly in (π/5, 4π/5) from the
//! seeded [`crate::rng::SplitMix64`] (deterministic). The translation variables
//! (p, q) are bounded for regular motion (K → 0) and diffuse like Brownian motion for
//! chaos (M grows linearly, K → 1). n_cut = N/10 (paper's recommendation).
//!
//! M_c is computed for all n at once: with z = p + iq, Σ_j |z_{j+n} − z_j|² is two
//! prefix sums of |z|² minus 2 Re Σ_j z_{j+n} z̄_j, the last an autocorrelation done by a
//! zero-padded FFT, O(N log N) per c instead of O(N n_cut).
//!
//! The test needs a series that is not oversampled: for flows use once-per-revolution
//! samples (a Poincaré section) or a coarse subsampling.

use crate::error::{check_finite, Result, SignalError};
use crate::rng::SplitMix64;
use rustfft::num_complex::Complex;
use rustfft::FftPlanner;
use serde::{Deserialize, Serialize};

/// Options of the 0-1 test.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ZeroOneOptions {
    /// Number of random frequencies c (default 100).
    pub n_c: usize,
    /// Seed of the generator drawing c (default 2009).
    pub seed: u64,
    /// n_cut as a fraction of N (default 0.1).
    pub ncut_fraction: f64,
}

impl Default for ZeroOneOptions {
    fn default() -> Self {
        Self {
            n_c: 100,
            seed: 2009,
            ncut_fraction: 0.1,
        }
    }
}

/// Result of the 0-1 test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ZeroOneResult {
    /// Median of K_c: ≈ 0 regular, ≈ 1 chaotic.
    pub k: f64,
    /// K_c for each c, in draw order.
    pub k_values: Vec<f64>,
    /// The frequencies c used, rad.
    pub c_values: Vec<f64>,
    /// Number of series points N.
    pub n_points: usize,
    /// n_cut used.
    pub n_cut: usize,
}

/// Pearson correlation of (1..=len) with `d`; 0 when `d` is constant.
fn correlation_with_index(d: &[f64]) -> f64 {
    let n = d.len() as f64;
    let mx = (n + 1.0) / 2.0;
    let md = d.iter().sum::<f64>() / n;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (i, &v) in d.iter().enumerate() {
        let a = i as f64 + 1.0 - mx;
        let b = v - md;
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    if syy <= 0.0 || sxx <= 0.0 {
        0.0
    } else {
        sxy / (sxx * syy).sqrt()
    }
}

/// Mean-square displacement M_c(n), n = 1..=n_cut, of the translation variables for
/// frequency `c`, by FFT (see module doc). `buf` is a workspace of length ≥ 2N.
fn mean_square_displacement(
    phi: &[f64],
    c: f64,
    n_cut: usize,
    fft: &dyn rustfft::Fft<f64>,
    ifft: &dyn rustfft::Fft<f64>,
    buf: &mut [Complex<f64>],
    out: &mut Vec<f64>,
) {
    let n = phi.len();
    let mut z = Complex::new(0.0, 0.0);
    let mut prefix = Vec::with_capacity(n + 1);
    prefix.push(0.0);
    for b in buf.iter_mut() {
        *b = Complex::new(0.0, 0.0);
    }
    for (j, &v) in phi.iter().enumerate() {
        let jc = (j as f64 + 1.0) * c;
        z += Complex::new(v * jc.cos(), v * jc.sin());
        buf[j] = z;
        let last = prefix.last().copied().unwrap_or(0.0);
        prefix.push(last + z.norm_sqr());
    }
    fft.process(buf);
    for b in buf.iter_mut() {
        *b = Complex::new(b.norm_sqr(), 0.0);
    }
    ifft.process(buf);
    let l = buf.len() as f64;
    out.clear();
    for lag in 1..=n_cut {
        let cross = buf[lag].re / l;
        // Σ_{j=lag}^{N−1} |z_j|² + Σ_{j=0}^{N−1−lag} |z_j|²
        let s = (prefix[n] - prefix[lag]) + prefix[n - lag] - 2.0 * cross;
        out.push(s / (n - lag) as f64);
    }
}

/// The 0-1 test on the series `phi` (at least 100 points). See module doc.
pub fn zero_one_test(phi: &[f64], opts: &ZeroOneOptions) -> Result<ZeroOneResult> {
    if phi.len() < 100 {
        return Err(SignalError::TooShort {
            what: "0-1 test",
            found: phi.len(),
            needed: 100,
        });
    }
    check_finite("0-1 test series", phi)?;
    if opts.n_c == 0 {
        return Err(SignalError::InvalidArgument {
            name: "n_c",
            value: 0.0,
            allowed: "≥ 1",
        });
    }
    if !(opts.ncut_fraction > 0.0 && opts.ncut_fraction <= 0.5) {
        return Err(SignalError::InvalidArgument {
            name: "ncut_fraction",
            value: opts.ncut_fraction,
            allowed: "(0, 0.5]",
        });
    }
    let n = phi.len();
    let n_cut = ((n as f64 * opts.ncut_fraction) as usize).max(10);
    let mean = phi.iter().sum::<f64>() / n as f64;
    let l = (2 * n).next_power_of_two();
    let mut planner = FftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(l);
    let ifft = planner.plan_fft_inverse(l);
    let mut buf = vec![Complex::new(0.0, 0.0); l];
    let mut m = Vec::with_capacity(n_cut);
    let mut rng = SplitMix64::new(opts.seed);
    let pi = std::f64::consts::PI;
    let mut k_values = Vec::with_capacity(opts.n_c);
    let mut c_values = Vec::with_capacity(opts.n_c);
    for _ in 0..opts.n_c {
        let c = pi / 5.0 + rng.next_f64() * (3.0 * pi / 5.0);
        mean_square_displacement(phi, c, n_cut, fft.as_ref(), ifft.as_ref(), &mut buf, &mut m);
        let denom = 1.0 - c.cos();
        for (i, v) in m.iter_mut().enumerate() {
            let lag = (i + 1) as f64;
            *v -= mean * mean * (1.0 - (lag * c).cos()) / denom;
        }
        k_values.push(correlation_with_index(&m));
        c_values.push(c);
    }
    let mut sorted = k_values.clone();
    sorted.sort_by(f64::total_cmp);
    let mid = sorted.len() / 2;
    let k = if sorted.len() % 2 == 1 {
        sorted[mid]
    } else {
        0.5 * (sorted[mid - 1] + sorted[mid])
    };
    Ok(ZeroOneResult {
        k,
        k_values,
        c_values,
        n_points: n,
        n_cut,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The FFT form of M_c(n) equals the direct double sum (second algorithm), to
    /// round-off: relative 1e-9 of M (|z|² sums of ≈ 1e4 terms, FFT error ≈ 1e-13 each).
    #[test]
    fn fft_msd_matches_direct_sum() {
        let mut rng = SplitMix64::new(7);
        let phi: Vec<f64> = (0..500).map(|_| rng.next_f64() - 0.3).collect();
        let c = 1.1;
        let n_cut = 50;
        let l = 1024;
        let mut planner = FftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(l);
        let ifft = planner.plan_fft_inverse(l);
        let mut buf = vec![Complex::new(0.0, 0.0); l];
        let mut m = Vec::new();
        mean_square_displacement(
            &phi,
            c,
            n_cut,
            fft.as_ref(),
            ifft.as_ref(),
            &mut buf,
            &mut m,
        );
        let mut p = vec![0.0; phi.len()];
        let mut q = vec![0.0; phi.len()];
        let (mut sp, mut sq) = (0.0, 0.0);
        for (j, &v) in phi.iter().enumerate() {
            let jc = (j as f64 + 1.0) * c;
            sp += v * jc.cos();
            sq += v * jc.sin();
            p[j] = sp;
            q[j] = sq;
        }
        for lag in 1..=n_cut {
            let mut s = 0.0;
            for j in 0..phi.len() - lag {
                s += (p[j + lag] - p[j]).powi(2) + (q[j + lag] - q[j]).powi(2);
            }
            let direct = s / (phi.len() - lag) as f64;
            assert!((m[lag - 1] - direct).abs() <= 1e-9 * direct.abs().max(1.0));
        }
    }
}
