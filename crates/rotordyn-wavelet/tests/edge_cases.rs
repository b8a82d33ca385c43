//! Edge cases: short and odd records (against a literal, naive transcription of
//! MATLAB dwt.m/wextend.m written here independently of the crate), constant and
//! all-zero records, and the error paths.

use rotordyn_wavelet::{
    band_energies, band_of_frequency, dwt, resample_poly, two_x_band, wavelet_packet_leaves,
    BandOrder, ExtensionMode, Wavelet, WaveletError,
};

/// MATLAB dwt.m, literally: y = wextend(x) by L−1 (sym/zpd) or L/2 (per, after
/// making the length even); z = conv(y, Lo_D, 'valid'); keep z(2:2:end) in
/// 1-based MATLAB indexing, i.e. odd 0-based indices. Extension by explicit
/// repeated mirroring of the sequence (not by an index formula).
fn naive_dwt(x: &[f64], w: &Wavelet, m: ExtensionMode) -> (Vec<f64>, Vec<f64>) {
    let lf = w.dec_lo.len();
    let y: Vec<f64> = match m {
        ExtensionMode::Symmetric => {
            // Mirror the current sequence until it is long enough on both sides.
            let mut left: Vec<f64> = Vec::new();
            while left.len() < lf - 1 {
                let mirror: Vec<f64> = x.iter().rev().copied().collect();
                let block = if (left.len() / x.len()) % 2 == 0 {
                    mirror
                } else {
                    x.to_vec()
                };
                let mut nl = block;
                nl.extend(&left);
                left = nl;
            }
            let left = left[left.len() - (lf - 1)..].to_vec();
            let mut right: Vec<f64> = Vec::new();
            let mut k = 0;
            while right.len() < lf - 1 {
                if k % 2 == 0 {
                    right.extend(x.iter().rev());
                } else {
                    right.extend(x);
                }
                k += 1;
            }
            right.truncate(lf - 1);
            [left, x.to_vec(), right].concat()
        }
        ExtensionMode::Zero => [vec![0.0; lf - 1], x.to_vec(), vec![0.0; lf - 1]].concat(),
        ExtensionMode::Periodization => {
            let mut xe = x.to_vec();
            if xe.len() % 2 == 1 {
                xe.push(*x.last().unwrap());
            }
            let p = lf / 2;
            // xe repeated often enough; the window starts p samples before a period.
            let rep: Vec<f64> = std::iter::repeat_n(xe.clone(), 2 * (p / xe.len()) + 3)
                .flatten()
                .collect();
            let start = xe.len() * (1 + p / xe.len()) - p;
            rep[start..start + xe.len() + 2 * p].to_vec()
        }
    };
    let valid = y.len() - lf + 1;
    let conv = |f: &[f64]| -> Vec<f64> {
        (0..valid)
            .map(|j| (0..lf).map(|k| f[k] * y[j + lf - 1 - k]).sum())
            .collect()
    };
    let ca: Vec<f64> = conv(&w.dec_lo).into_iter().skip(1).step_by(2).collect();
    let cd: Vec<f64> = conv(&w.dec_hi).into_iter().skip(1).step_by(2).collect();
    (ca, cd)
}

/// Short (n < L, down to n = 1: repeated reflection) and odd records, all three
/// modes, db1/db2/db10/db44, against the naive transcription. Tolerance
/// 1e-13·max|x|: same maths, different summation order (≤ L·ε ≈ 2e-14).
#[test]
fn short_and_odd_records_match_naive_matlab() {
    for wn in ["db1", "db2", "db10", "db44"] {
        let w = Wavelet::from_name(wn).unwrap();
        for n in (1..=40).chain([87, 88, 89, 101, 175, 176, 177]) {
            let x: Vec<f64> = (0..n)
                .map(|i| ((i * 7 + 3) % 11) as f64 - 4.5 + 0.1 * i as f64)
                .collect();
            let tol = 1e-13 * x.iter().fold(1.0f64, |a, v| a.max(v.abs()));
            for m in [
                ExtensionMode::Symmetric,
                ExtensionMode::Periodization,
                ExtensionMode::Zero,
            ] {
                let (a, d) = dwt(&x, &w, m).unwrap();
                let (ea, ed) = naive_dwt(&x, &w, m);
                assert_eq!(a.len(), ea.len(), "{wn} n={n} {m}");
                for i in 0..a.len() {
                    assert!(
                        (a[i] - ea[i]).abs() <= tol && (d[i] - ed[i]).abs() <= tol,
                        "{wn} n={n} {m} i={i}"
                    );
                }
            }
        }
    }
}

/// A constant record: with symmetric or periodic extension the extended record is
/// constant, every detail coefficient is c·Σrec_hi = c·O(1e-17) (zero-sum
/// high-pass), so band 1 holds all energy: ratio ≥ 1 − 1e-12.
#[test]
fn constant_record() {
    let x = vec![3.25; 300];
    let w = Wavelet::from_name("db44").unwrap();
    for m in [ExtensionMode::Symmetric, ExtensionMode::Periodization] {
        let be = band_energies(&x, &w, 4, m, 1024.0, BandOrder::Frequency).unwrap();
        assert!(
            be.bands[0].ratio >= 1.0 - 1e-12,
            "{m}: {}",
            be.bands[0].ratio
        );
        assert!(be
            .bands
            .iter()
            .all(|b| b.ratio.is_finite() && b.ratio >= 0.0));
    }
    // Zero padding makes edges, so energy spreads, but it stays a distribution.
    let be = band_energies(&x, &w, 4, ExtensionMode::Zero, 1024.0, BandOrder::Frequency).unwrap();
    let s: f64 = be.ratios().iter().sum();
    assert!((s - 1.0).abs() < 1e-12);
}

/// All-zero record: defined as an error (ratios would be 0/0), never NaN.
#[test]
fn zero_record_is_an_error() {
    let w = Wavelet::from_name("db4").unwrap();
    let e = band_energies(
        &[0.0; 64],
        &w,
        4,
        ExtensionMode::Symmetric,
        1024.0,
        BandOrder::Frequency,
    )
    .unwrap_err();
    assert_eq!(e, WaveletError::ZeroEnergy { n: 64 });
    // The coefficients themselves are fine (all zero).
    let leaves = wavelet_packet_leaves(&[0.0; 64], &w, 4, ExtensionMode::Symmetric).unwrap();
    assert!(leaves.iter().flatten().all(|&v| v == 0.0));
}

/// Ratios are scale invariant; with the exact power-of-two energy scaling they do
/// not overflow (1e300) or underflow (1e-300). Tolerance 1e-14: the only
/// difference is the rounding of x·scale itself (1 ulp per sample).
#[test]
fn extreme_amplitudes() {
    let w = Wavelet::from_name("db10").unwrap();
    let x: Vec<f64> = (0..512)
        .map(|i| (0.37 * i as f64).sin() + 0.2 * (1.9 * i as f64).cos())
        .collect();
    let r0 = band_energies(
        &x,
        &w,
        4,
        ExtensionMode::Symmetric,
        1024.0,
        BandOrder::Frequency,
    )
    .unwrap()
    .ratios();
    for s in [1e300, 1e-300, 2f64.powi(-1060)] {
        let xs: Vec<f64> = x.iter().map(|v| v * s).collect();
        let r = band_energies(
            &xs,
            &w,
            4,
            ExtensionMode::Symmetric,
            1024.0,
            BandOrder::Frequency,
        )
        .unwrap()
        .ratios();
        let tol = if s < 1e-310 { 1e-3 } else { 1e-14 }; // subnormal input keeps ~10 bits
        for (a, b) in r.iter().zip(&r0) {
            assert!(
                a.is_finite() && (a - b).abs() <= tol,
                "scale {s:e}: {a} vs {b}"
            );
        }
    }
}

#[test]
fn error_paths() {
    let w = Wavelet::from_name("db4").unwrap();
    let x = vec![1.0; 15];
    let be = |x: &[f64], level, fs| {
        band_energies(
            x,
            &w,
            level,
            ExtensionMode::Symmetric,
            fs,
            BandOrder::Frequency,
        )
    };
    assert_eq!(
        be(&x, 4, 1024.0).unwrap_err(),
        WaveletError::LevelTooDeep {
            level: 4,
            n: 15,
            max_level: 3
        }
    );
    assert!(be(&x, 3, 1024.0).is_ok());
    assert_eq!(be(&x, 0, 1024.0).unwrap_err(), WaveletError::LevelZero);
    assert!(be(&[1.0], 1, 1024.0)
        .unwrap_err()
        .to_string()
        .contains("maximum level is 0"));
    for fs in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(
            matches!(be(&x, 1, fs), Err(WaveletError::InvalidRate { .. })),
            "{fs}"
        );
    }
    assert!(matches!(
        be(&[], 1, 1024.0),
        Err(WaveletError::EmptySignal { .. })
    ));
    let mut bad = x.clone();
    bad[7] = f64::NAN;
    assert!(matches!(
        be(&bad, 1, 1024.0),
        Err(WaveletError::NonFiniteSample { index: 7, .. })
    ));
    assert!(matches!(
        resample_poly(&bad, 1, 2),
        Err(WaveletError::NonFiniteSample { index: 7, .. })
    ));
    let ok = be(&[1.0, 2.0, 3.0, 4.0], 2, 1024.0).unwrap();
    assert!(matches!(
        two_x_band(&ok, 20_000.0),
        Err(WaveletError::FrequencyOutOfRange { .. })
    ));
    assert!(matches!(
        two_x_band(&ok, -5.0),
        Err(WaveletError::InvalidParameter { .. })
    ));
    assert_eq!(band_of_frequency(100.0, 1024.0, 4).unwrap(), 4);
}

/// Serde round trip of the result type (plain data for the CLI / reports).
#[test]
fn results_serialise() {
    let w = Wavelet::from_name("db2").unwrap();
    let x: Vec<f64> = (0..64).map(|i| (i as f64).sin()).collect();
    let be = band_energies(
        &x,
        &w,
        3,
        ExtensionMode::Periodization,
        100.0,
        BandOrder::Natural,
    )
    .unwrap();
    let s = serde_json::to_string(&be).unwrap();
    assert!(s.contains("\"mode\":\"periodization\"") && s.contains("\"order\":\"natural\""));
    let back: rotordyn_wavelet::BandEnergies = serde_json::from_str(&s).unwrap();
    assert_eq!(back, be);
}
