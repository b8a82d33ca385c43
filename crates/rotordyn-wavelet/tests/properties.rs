//! Property tests of the DWT step (proptest): perfect reconstruction and
//! Parseval. Source: orthonormality of the filter bank (Σ h[n]h[n+2k] = δ_k);
//! tolerance 1e-12·max|x| — the transform and its inverse each add O(L·ε) ≈
//! 88·1.1e-16 ≈ 1e-14 relative, two orders below.

use proptest::prelude::*;
use rotordyn_wavelet::{dwt, idwt, ExtensionMode, Wavelet};

fn signal() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1e3f64..1e3, 1..400)
}

fn wavelet() -> impl Strategy<Value = Wavelet> {
    (1usize..=45).prop_map(|n| Wavelet::daubechies(n).unwrap())
}

fn scale(x: &[f64]) -> f64 {
    x.iter().fold(1e-300f64, |a, v| a.max(v.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    /// Periodization: idwt(dwt(x)) = x (odd n: x plus its repeated last sample).
    #[test]
    fn perfect_reconstruction_periodization(x in signal(), w in wavelet()) {
        let (a, d) = dwt(&x, &w, ExtensionMode::Periodization).unwrap();
        let y = idwt(&a, &d, &w, ExtensionMode::Periodization).unwrap();
        prop_assert_eq!(y.len(), x.len() + x.len() % 2);
        let tol = 1e-12 * scale(&x);
        for (i, v) in y.iter().enumerate() {
            let xi = x[i.min(x.len() - 1)];
            prop_assert!((v - xi).abs() <= tol, "i = {} {} vs {}", i, v, xi);
        }
    }

    /// Symmetric and zero: the first n samples of idwt(dwt(x)) equal x; the
    /// output length is pywt's 2·len(a) − L + 2 (= n, or n + 1 for odd n).
    #[test]
    fn perfect_reconstruction_redundant_modes(x in signal(), w in wavelet(), zero in any::<bool>()) {
        let m = if zero { ExtensionMode::Zero } else { ExtensionMode::Symmetric };
        let (a, d) = dwt(&x, &w, m).unwrap();
        let y = idwt(&a, &d, &w, m).unwrap();
        prop_assert_eq!(y.len(), x.len() + x.len() % 2);
        let tol = 1e-12 * scale(&x);
        for (i, xi) in x.iter().enumerate() {
            prop_assert!((y[i] - xi).abs() <= tol, "i = {} {} vs {}", i, y[i], xi);
        }
    }

    /// Parseval for periodization with even n: Σ(a² + d²) = Σx², relative 1e-12.
    #[test]
    fn parseval_one_step(x in signal(), w in wavelet()) {
        let mut x = x;
        if x.len() % 2 == 1 { x.pop(); }
        prop_assume!(!x.is_empty());
        let (a, d) = dwt(&x, &w, ExtensionMode::Periodization).unwrap();
        let ex: f64 = x.iter().map(|v| v * v).sum();
        let ec: f64 = a.iter().chain(&d).map(|v| v * v).sum();
        prop_assume!(ex > 0.0);
        prop_assert!((ec / ex - 1.0).abs() <= 1e-12, "{} vs {}", ec, ex);
    }
}
