//! The orthogonal two-channel filter bank of a wavelet.
//!
//! From the scaling (low-pass reconstruction) filter `rec_lo` = g of length L
//! (MATLAB `orthfilt`, pywt convention):
//!
//! * `rec_hi[n] = (−1)ⁿ · rec_lo[L−1−n]` (quadrature mirror),
//! * `dec_lo = reverse(rec_lo)`, `dec_hi = reverse(rec_hi)`.
//!
//! The DWT convolves with `dec_*`; since they are reversed copies, the
//! implementation correlates with `rec_*` directly. Orthonormality of g
//! (Σ g[n] g[n+2k] = δ_k, Σg = √2) makes the bank a perfect-reconstruction,
//! energy-preserving (periodization) transform.

use serde::{Deserialize, Serialize};

use crate::daubechies::{
    daubechies_computed, daubechies_table, MAX_COMPUTED_ORDER, MAX_TABLE_ORDER,
};
use crate::error::{Result, WaveletError};

/// Default tolerance of [`Wavelet::from_rec_lo`] on every orthonormality
/// condition. Loose enough for filters printed with ~10 digits, tight enough to
/// reject anything that is not an orthonormal filter bank. MATLAB's run-time
/// db11..db45 (orthonormality error up to 3e-4, README §1.3) need
/// [`Wavelet::from_rec_lo_with_tolerance`].
pub const DEFAULT_ORTHO_TOL: f64 = 1e-8;

/// An orthogonal wavelet: name and its four filters (MATLAB `wfilters` /
/// pywt `Wavelet.filter_bank` order `dec_lo, dec_hi, rec_lo, rec_hi`).
///
/// All filters have the same even length L (88 for db44); `rec_lo` sums to √2 and
/// has unit norm.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Wavelet {
    /// Name, e.g. `db44` (or the user's name for a custom filter).
    pub name: String,
    /// Decomposition low-pass = MATLAB `Lo_D` = reverse(`rec_lo`).
    pub dec_lo: Vec<f64>,
    /// Decomposition high-pass = MATLAB `Hi_D` = reverse(`rec_hi`).
    pub dec_hi: Vec<f64>,
    /// Reconstruction low-pass (scaling filter) = MATLAB `Lo_R` = √2·`dbwavf`.
    pub rec_lo: Vec<f64>,
    /// Reconstruction high-pass = MATLAB `Hi_R`, `rec_hi[n] = (−1)ⁿ rec_lo[L−1−n]`.
    pub rec_hi: Vec<f64>,
}

/// `e ≤ tol`, false for NaN on either side (so a NaN tolerance rejects).
fn within(e: f64, tol: f64) -> bool {
    e <= tol
}

impl Wavelet {
    /// Looks a wavelet up by name: `haar` (= db1), `db1` .. `db45` from the exact
    /// table, `db46` .. `db96` computed in f64 ([`daubechies_computed`]).
    /// Case-insensitive; surrounding whitespace is ignored.
    ///
    /// # Errors
    /// [`WaveletError::UnknownWavelet`] for any other name.
    pub fn from_name(name: &str) -> Result<Self> {
        let lower = name.trim().to_ascii_lowercase();
        let unknown = || WaveletError::UnknownWavelet {
            name: name.to_string(),
            max_computed: MAX_COMPUTED_ORDER,
        };
        if lower == "haar" {
            let taps = daubechies_table(1)?;
            return Ok(Self::from_orthogonal_unchecked("haar", taps.to_vec()));
        }
        let digits = lower.strip_prefix("db").ok_or_else(unknown)?;
        if digits.is_empty()
            || !digits.bytes().all(|b| b.is_ascii_digit())
            || digits.starts_with('0')
        {
            return Err(unknown());
        }
        let n: usize = digits.parse().map_err(|_| unknown())?;
        Self::daubechies(n).map_err(|_| unknown())
    }

    /// The Daubechies wavelet dbN (N vanishing moments, 2N taps): exact table for
    /// N ≤ 45, f64 cepstral construction for 46 ≤ N ≤ 96.
    ///
    /// # Errors
    /// [`WaveletError::DaubechiesOrder`] outside 1..=96.
    pub fn daubechies(n: usize) -> Result<Self> {
        let name = format!("db{n}");
        if n <= MAX_TABLE_ORDER {
            let taps = daubechies_table(n)?;
            Ok(Self::from_orthogonal_unchecked(&name, taps.to_vec()))
        } else {
            let taps = daubechies_computed(n)?;
            // The fallback is validated like a user filter (its own accuracy is ~1e-13).
            Self::from_rec_lo_with_tolerance(&name, &taps, 1e-11)
        }
    }

    /// A user-supplied orthogonal wavelet from its scaling filter `rec_lo`
    /// (MATLAB `Lo_R`, pywt `rec_lo`: Σh = √2), checked with [`DEFAULT_ORTHO_TOL`].
    ///
    /// # Errors
    /// [`WaveletError::FilterLength`] (odd or < 2 taps), [`WaveletError::NonFiniteTap`],
    /// [`WaveletError::NotOrthogonal`] naming the failed condition.
    pub fn from_rec_lo(name: &str, rec_lo: &[f64]) -> Result<Self> {
        Self::from_rec_lo_with_tolerance(name, rec_lo, DEFAULT_ORTHO_TOL)
    }

    /// As [`Wavelet::from_rec_lo`] with an explicit absolute tolerance on each of
    /// the conditions |Σ h\[n\]h\[n+2k\] − δ_k| and |Σh − √2|.
    ///
    /// # Errors
    /// As [`Wavelet::from_rec_lo`].
    pub fn from_rec_lo_with_tolerance(name: &str, rec_lo: &[f64], tolerance: f64) -> Result<Self> {
        let len = rec_lo.len();
        if len < 2 || len % 2 != 0 {
            return Err(WaveletError::FilterLength {
                name: name.to_string(),
                len,
            });
        }
        if let Some((index, &value)) = rec_lo.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(WaveletError::NonFiniteTap {
                name: name.to_string(),
                index,
                value,
            });
        }
        let not_orth = |condition: String, error: f64| WaveletError::NotOrthogonal {
            name: name.to_string(),
            condition,
            error,
            tolerance,
        };
        let sum: f64 = rec_lo.iter().sum();
        let e = (sum - std::f64::consts::SQRT_2).abs();
        if !within(e, tolerance) {
            return Err(not_orth(format!("sum h = {sum} (expected sqrt 2)"), e));
        }
        for k in 0..len / 2 {
            let acc: f64 = rec_lo
                .iter()
                .zip(&rec_lo[2 * k..])
                .map(|(a, b)| a * b)
                .sum();
            let e = (acc - if k == 0 { 1.0 } else { 0.0 }).abs();
            if !within(e, tolerance) {
                return Err(not_orth(format!("sum h[n] h[n+2*{k}]"), e));
            }
        }
        Ok(Self::from_orthogonal_unchecked(name, rec_lo.to_vec()))
    }

    /// Builds the bank from a scaling filter already known to be orthonormal.
    fn from_orthogonal_unchecked(name: &str, rec_lo: Vec<f64>) -> Self {
        let l = rec_lo.len();
        let rec_hi: Vec<f64> = (0..l)
            .map(|n| {
                let v = rec_lo[l - 1 - n];
                if n % 2 == 0 {
                    v
                } else {
                    -v
                }
            })
            .collect();
        let dec_lo = rec_lo.iter().rev().copied().collect();
        let dec_hi = rec_hi.iter().rev().copied().collect();
        Self {
            name: name.to_string(),
            dec_lo,
            dec_hi,
            rec_lo,
            rec_hi,
        }
    }

    /// Filter length L (= 2N for dbN).
    pub fn filter_len(&self) -> usize {
        self.rec_lo.len()
    }

    /// Checks the internal consistency of a (possibly deserialised) bank: equal
    /// even lengths and the QMF / reversal relations.
    ///
    /// # Errors
    /// [`WaveletError::FilterLength`] or [`WaveletError::LengthMismatch`] or
    /// [`WaveletError::NotOrthogonal`] (condition `filter bank relations`).
    pub fn validate(&self) -> Result<()> {
        let l = self.rec_lo.len();
        if l < 2 || l % 2 != 0 {
            return Err(WaveletError::FilterLength {
                name: self.name.clone(),
                len: l,
            });
        }
        for (field, f) in [
            ("dec_lo", &self.dec_lo),
            ("dec_hi", &self.dec_hi),
            ("rec_hi", &self.rec_hi),
        ] {
            if f.len() != l {
                return Err(WaveletError::LengthMismatch {
                    field,
                    got: f.len(),
                    expected: l,
                });
            }
        }
        // Relations checked in place (no allocation: this runs on every `dwt_into`).
        let g = &self.rec_lo;
        let consistent = (0..l).all(|n| {
            let qmf = if n % 2 == 0 {
                g[l - 1 - n]
            } else {
                -g[l - 1 - n]
            };
            self.rec_hi[n] == qmf
                && self.dec_lo[n] == g[l - 1 - n]
                && self.dec_hi[n] == self.rec_hi[l - 1 - n]
        });
        if !consistent {
            return Err(WaveletError::NotOrthogonal {
                name: self.name.clone(),
                condition: "filter bank relations (dec = reverse(rec), rec_hi = qmf(rec_lo))"
                    .to_string(),
                error: f64::NAN,
                tolerance: 0.0,
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert_eq!(Wavelet::from_name("db44").unwrap().filter_len(), 88);
        assert_eq!(Wavelet::from_name(" DB4 ").unwrap().name, "db4");
        assert_eq!(
            Wavelet::from_name("haar").unwrap().rec_lo,
            Wavelet::from_name("db1").unwrap().rec_lo
        );
        for bad in ["db0", "db", "db007", "sym4", "db97", "db-1", "", "db4x"] {
            let e = Wavelet::from_name(bad).unwrap_err();
            assert!(matches!(e, WaveletError::UnknownWavelet { .. }), "{bad}");
            assert!(e.to_string().contains("db1` .. `db45"), "{e}");
        }
    }

    /// QMF relations of MATLAB orthfilt, checked on db2 by hand:
    /// rec_hi = [h3, −h2, h1, −h0], dec_lo = [h3, h2, h1, h0].
    #[test]
    fn filter_bank_relations() {
        let w = Wavelet::from_name("db2").unwrap();
        let h = &w.rec_lo;
        assert_eq!(w.rec_hi, vec![h[3], -h[2], h[1], -h[0]]);
        assert_eq!(w.dec_lo, vec![h[3], h[2], h[1], h[0]]);
        assert_eq!(w.dec_hi, vec![-h[0], h[1], -h[2], h[3]]);
        assert!(w.validate().is_ok());
    }

    #[test]
    fn user_filters() {
        let db4 = Wavelet::from_name("db4").unwrap();
        let w = Wavelet::from_rec_lo("mine", &db4.rec_lo).unwrap();
        assert_eq!(w.rec_hi, db4.rec_hi);
        // MATLAB dbwavf normalisation (sum 1) is rejected with a hint.
        let half: Vec<f64> = db4
            .rec_lo
            .iter()
            .map(|v| v / std::f64::consts::SQRT_2)
            .collect();
        let e = Wavelet::from_rec_lo("dbwavf", &half).unwrap_err();
        assert!(e.to_string().contains("dbwavf"), "{e}");
        // A low-pass that sums to √2 but is not orthogonal: [1, 1, 1, 1]·√2/4.
        let box4 = [std::f64::consts::SQRT_2 / 4.0; 4];
        let e = Wavelet::from_rec_lo("box", &box4).unwrap_err();
        assert!(matches!(e, WaveletError::NotOrthogonal { .. }), "{e}");
        assert!(matches!(
            Wavelet::from_rec_lo("odd", &[1.0, 0.4, 0.0]),
            Err(WaveletError::FilterLength { len: 3, .. })
        ));
        assert!(matches!(
            Wavelet::from_rec_lo("nan", &[f64::NAN, 1.0]),
            Err(WaveletError::NonFiniteTap { index: 0, .. })
        ));
    }
}
