//! Resampling against `reference/wavelet/resample_case.json` (scipy 1.17.1
//! `resample_poly(x, 128, 625)` defaults, = a literal port of MATLAB resample.m to
//! 4.4e-16; README §4). Tolerance 1e-12 absolute (README suggestion; independent
//! summation orders differ by ~1e-16).

mod common;

use rotordyn_wavelet::{
    band_energies, resample_filter, resample_poly, resample_to, BandOrder, ExtensionMode, Wavelet,
};

#[test]
fn filter_taps_match() {
    let Some(json) = common::load("resample_case.json") else {
        return;
    };
    let expected = common::floats(&json["filter_taps_h"]);
    let h = resample_filter(1024, 5000).unwrap();
    assert_eq!(h.len(), 12501);
    let e = common::max_abs_diff(&h, &expected);
    eprintln!("filter taps max |Δ| = {e:e}");
    assert!(e <= 1e-12, "{e:e}");
}

#[test]
fn output_matches_scipy() {
    let Some(json) = common::load("resample_case.json") else {
        return;
    };
    let x = common::floats(&json["x"]);
    let expected = common::floats(&json["y_resample_poly"]);
    let y = resample_poly(&x, 128, 625).unwrap();
    let e = common::max_abs_diff(&y, &expected);
    eprintln!("resample_poly max |Δ| = {e:e}");
    assert!(e <= 1e-12, "{e:e}");
    // Unreduced factors and the rate-based entry point give the same samples.
    assert_eq!(resample_poly(&x, 1024, 5000).unwrap(), y);
    let r = resample_to(&x, 5000.0, 1024.0).unwrap();
    assert_eq!((r.up, r.down, r.fs_actual_hz), (128, 625, 1024.0));
    assert_eq!(r.samples, y);
}

/// The WPD ratios of the resampled record (`wpd_on_resampled`, db4/db44 ×
/// sym/per) — the full pipeline of the paper. Tolerance 1e-12 on ratios (the
/// resampled samples agree to ~1e-16, and the WPD is linear and well conditioned).
#[test]
fn pipeline_ratios() {
    let Some(json) = common::load("resample_case.json") else {
        return;
    };
    let x = common::floats(&json["x"]);
    let y = resample_to(&x, 5000.0, 1024.0).unwrap().samples;
    for (key, v) in json["wpd_on_resampled"].as_object().unwrap() {
        let (wn, mn) = key.split_once('/').unwrap();
        let w = Wavelet::from_name(wn).unwrap();
        let m: ExtensionMode = mn.parse().unwrap();
        let be = band_energies(&y, &w, 4, m, 1024.0, BandOrder::Frequency).unwrap();
        let e = common::max_abs_diff(
            &be.ratios(),
            &common::floats(&v["ratios_freq_resample_poly"]),
        );
        assert!(e <= 1e-12, "{key}: {e:e}");
    }
}

/// Closed-form check independent of scipy: a pure 75 Hz tone at 5 kHz resampled
/// to 1024 Hz must be the same tone sampled at 1024 Hz on the inner samples.
/// Tolerance 2e-3: the README measures 1.6e-3 for Kaiser β = 5 (passband ripple
/// ~ -50 dB) on in-band tones up to 400 Hz.
#[test]
fn tone_is_preserved() {
    let f = 75.0;
    let x: Vec<f64> = (0..10_000)
        .map(|i| (std::f64::consts::TAU * f * i as f64 / 5000.0).sin())
        .collect();
    let y = resample_to(&x, 5000.0, 1024.0).unwrap().samples;
    assert_eq!(y.len(), 2048);
    for (k, v) in y.iter().enumerate().take(2048 - 200).skip(200) {
        let ideal = (std::f64::consts::TAU * f * k as f64 / 1024.0).sin();
        assert!((v - ideal).abs() < 2e-3, "sample {k}: {v} vs {ideal}");
    }
}
