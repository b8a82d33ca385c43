//! No panic on user input: degenerate inputs give errors (or empty results), never a
//! panic. Also Rosenstein against the logistic map's exact exponent, and a property
//! test of the coherent order table.

use proptest::prelude::*;
use rotordyn_signals::analyze::{analyze, AnalyzeOptions};
use rotordyn_signals::chaos::{
    rosenstein, zero_one_test, DelayChoice, RosensteinOptions, ZeroOneOptions,
};
use rotordyn_signals::classify::{classify, ClassifyInput, ClassifyOptions, Motion};
use rotordyn_signals::orbit::orbit_shape;
use rotordyn_signals::poincare::{
    poincare, poincare_at_instants, tach_instants, uniform_instants, PoincareSection,
};
use rotordyn_signals::spectrum::{amplitude_spectrum, order_table, standard_orders, Order, Window};
use rotordyn_signals::waveform::{peak_measures, WaveformOptions};
use std::f64::consts::{LN_2, TAU};

#[test]
fn degenerate_inputs_are_errors_not_panics() {
    let empty: [f64; 0] = [];
    let one = [1.0];
    let nan = [1.0, f64::NAN, 2.0, 3.0, 4.0, 5.0];
    assert!(amplitude_spectrum(&empty, 1.0, 1.0, Window::Hann).is_err());
    assert!(amplitude_spectrum(&one, 1.0, 1.0, Window::Hann).is_err());
    assert!(amplitude_spectrum(&nan, 1.0, 1.0, Window::Hann).is_err());
    assert!(amplitude_spectrum(&[1.0, 2.0], 0.0, 1.0, Window::Hann).is_err());
    assert!(amplitude_spectrum(&[1.0, 2.0], 1.0, f64::NAN, Window::Hann).is_err());
    assert!(order_table(
        &[1.0, 2.0, 3.0],
        10.0,
        1.0,
        &[Order::new(0, 1)],
        Window::Hann
    )
    .is_err());
    assert!(order_table(
        &[1.0, 2.0, 3.0],
        10.0,
        100.0,
        &standard_orders(),
        Window::Hann
    )
    .is_ok());
    assert!(peak_measures(&one, &WaveformOptions::default()).is_err());
    assert!(peak_measures(&nan, &WaveformOptions::default()).is_err());
    assert!(peak_measures(&[0.0; 10], &WaveformOptions::default()).is_ok());
    assert!(orbit_shape(&[1.0; 3], &[1.0; 3], 0.01).is_err());
    assert!(orbit_shape(&[1.0; 10], &[1.0; 9], 0.01).is_err());
    assert!(orbit_shape(&[1.0; 10], &[1.0; 10], 0.7).is_err());
    assert!(orbit_shape(&[1.0; 10], &[2.0; 10], 0.01)
        .unwrap()
        .ellipse
        .is_none());
    assert!(poincare(&[1.0; 10], 0, 0).is_err());
    assert!(poincare(&[1.0; 10], 3, 10).is_err());
    assert!(poincare(&empty, 3, 0).unwrap().is_empty());
    assert!(poincare_at_instants(&one, 1.0, &[0.0]).is_err());
    assert!(poincare_at_instants(&[1.0; 10], 1.0, &[-1.0, 100.0])
        .unwrap()
        .is_empty());
    assert!(uniform_instants(10, 1.0, 2.0, 0.0, 0.0).is_err());
    assert!(tach_instants(&empty, 1.0, None).unwrap().is_empty());
    assert!(tach_instants(&[0.0; 5], -1.0, None).is_err());
    assert!(zero_one_test(&[0.5; 50], &ZeroOneOptions::default()).is_err());
    assert!(zero_one_test(
        &[0.5; 500],
        &ZeroOneOptions {
            n_c: 0,
            ..Default::default()
        }
    )
    .is_err());
    assert!(zero_one_test(&[0.5; 500], &ZeroOneOptions::default()).is_ok());
    assert!(rosenstein(&[0.5; 500], 1.0, &RosensteinOptions::default()).is_err());
    assert!(rosenstein(&[0.5; 10], 1.0, &RosensteinOptions::default()).is_err());
    assert!(rosenstein(
        &[0.5; 500],
        1.0,
        &RosensteinOptions {
            dim: 0,
            ..Default::default()
        }
    )
    .is_err());
    let c = classify(
        &ClassifyInput {
            section: &PoincareSection {
                x: vec![f64::NAN; 100],
                v: Some(vec![1.0; 3]),
            },
            spectrum: None,
            lyapunov: None,
            rev_hz: 0.0,
            attractor_span: Some([f64::NAN, -1.0]),
            extra: &[],
        },
        &ClassifyOptions::default(),
    );
    assert_eq!(c.verdict, Motion::Undetermined);
    let o = AnalyzeOptions::default();
    assert!(analyze(&empty, &empty, 100.0, 1.0, &o).is_err());
    assert!(analyze(&[1.0; 100], &[1.0; 99], 100.0, 1.0, &o).is_err());
    assert!(analyze(&[1.0; 100], &[1.0; 100], 100.0, 60.0, &o).is_err()); // < 4 samples/rev
    assert!(analyze(&[1.0; 100], &[1.0; 100], 100.0, 1.5, &o).is_err()); // 1.5 revolutions
    let a = analyze(&[1.0; 100], &[1.0; 100], 100.0, 10.0, &o).unwrap(); // constant: no panic
    assert_eq!(a.classification.verdict, Motion::Undetermined); // 10 revolutions are too few
}

/// Rosenstein on the logistic map r = 4 (a map: Δt = 1 iteration, delay 1, dim 2,
/// Theiler 10): exact exponent ln 2 (VALIDATION.md S3). Fit over the first 5 steps,
/// before saturation (a 2000-point attractor of size 1 with NN distance ≈ 1e-4 saturates
/// after ln(1e4)/ln 2 ≈ 13 steps). Tolerance 10 %: Rosenstein et al. report errors of a
/// few % for the logistic map with N ≥ 1000.
#[test]
fn rosenstein_logistic_map_ln2() {
    let mut x = 0.2;
    let s: Vec<f64> = (0..3000)
        .map(|_| {
            x = 4.0 * x * (1.0 - x);
            x
        })
        .collect();
    let o = RosensteinOptions {
        dim: 2,
        delay: DelayChoice::Fixed(1),
        theiler: Some(10),
        max_steps: Some(30),
        fit_range: Some((0, 5)),
        ..Default::default()
    };
    let r = rosenstein(&s, 1.0, &o).unwrap();
    eprintln!(
        "logistic Rosenstein λ = {} (ln 2 = {LN_2})",
        r.exponent.per_second
    );
    assert!((r.exponent.per_second - LN_2).abs() < 0.1 * LN_2);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]
    /// Coherent synthetic data, random amplitudes and phases of the six standard orders:
    /// every order amplitude within 1e-9 (brief), every phase within 1e-9 rad when the
    /// amplitude is ≥ 1e-3.
    #[test]
    fn coherent_orders_exact(amps in proptest::collection::vec(0.0f64..2.0, 6), phases in proptest::collection::vec(-3.1f64..3.1, 6), spr in 8usize..80) {
        let orders = standard_orders();
        let revs = 24;
        let n = revs * spr;
        let x: Vec<f64> = (0..n).map(|i| {
            let th = TAU * i as f64 / spr as f64;
            orders.iter().zip(&amps).zip(&phases).map(|((o, a), p)| a * (o.value() * th + p).cos()).sum()
        }).collect();
        let t = order_table(&x, spr as f64, 1.0, &orders, Window::Rectangular).unwrap();
        for ((l, a), p) in t.lines.iter().zip(&amps).zip(&phases) {
            prop_assert!((l.amplitude - a).abs() < 1e-9);
            if *a >= 1e-3 {
                let d = (l.phase_rad - p + std::f64::consts::PI).rem_euclid(TAU) - std::f64::consts::PI;
                prop_assert!(d.abs() < 1e-9);
            }
        }
    }
}

/// White noise (seeded) is not chaos: K ≈ 1 and Rosenstein's λ > 0 as for chaos, but
/// the spectral flatness is that of white noise, e^{−γ} = 0.5615 (periodogram bins are
/// exponentially distributed: E ln P = ln E P − γ); ±10 % covers the estimate over the
/// ≈ 3000 bins up to 10X and the Hann window's correlation of neighbouring bins.
#[test]
fn white_noise_numbers() {
    let mut rng = rotordyn_signals::rng::SplitMix64::new(42);
    let spr = 50;
    let n = 600 * spr;
    let y: Vec<f64> = (0..n).map(|_| rng.next_normal()).collect();
    let x: Vec<f64> = (0..n).map(|_| rng.next_normal()).collect();
    let a = analyze(&x, &y, 50.0 * spr as f64, 50.0, &AnalyzeOptions::default()).unwrap();
    let c = &a.classification;
    eprintln!(
        "noise: {} — {} — flatness {:?}",
        c.verdict, c.reason, c.numbers.spectral_flatness
    );
    let f = c.numbers.spectral_flatness.unwrap();
    assert!((f - 0.5615).abs() < 0.1 * 0.5615, "flatness {f}");
    assert!(c.numbers.zero_one_k.unwrap() > 0.8); // the 0-1 test alone calls noise chaotic
    assert_eq!(c.verdict, Motion::Undetermined, "{}", c.reason);
    assert!(c.reason.contains("noise-like"));
}

/// Cubic Lagrange section interpolation converges at its order: the sup error of
/// the value falls ×16 (h⁴) and of the derivative ×8 (h³) per halving of the step,
/// measured on cos(2πt) at 997 irrational-phase instants; accepted 16 ± 2 and 8 ± 1.
#[test]
fn interpolation_convergence_rate() {
    let err = |spr: usize| {
        let fs = spr as f64;
        let x: Vec<f64> = (0..spr * 40).map(|i| (TAU * i as f64 / fs).cos()).collect();
        let t: Vec<f64> = (1..998)
            .map(|k| k as f64 * 0.038_196_601_125 + 0.1)
            .collect();
        let s = poincare_at_instants(&x, fs, &t).unwrap();
        let v = s.v.unwrap();
        let ev = t
            .iter()
            .zip(&s.x)
            .map(|(t, a)| (a - (TAU * t).cos()).abs())
            .fold(0.0, f64::max);
        let ed = t
            .iter()
            .zip(&v)
            .map(|(t, a)| (a + TAU * (TAU * t).sin()).abs())
            .fold(0.0, f64::max);
        (ev, ed)
    };
    let (v1, d1) = err(16);
    let (v2, d2) = err(32);
    eprintln!("value ratio {}, derivative ratio {}", v1 / v2, d1 / d2);
    assert!((v1 / v2 - 16.0).abs() < 2.0);
    assert!((d1 / d2 - 8.0).abs() < 1.0);
}

/// Two-trajectory wrapper: separations growing by e^{λT} each interval give λ exactly
/// (to round-off, 1e-12).
#[test]
fn renormalisation_record_gives_exact_exponent() {
    let (lam, t, d0): (f64, f64, f64) = (0.37, 0.05, 1e-8);
    let seps = vec![d0 * (lam * t).exp(); 200];
    let e = rotordyn_signals::chaos::lyapunov_from_renormalisations(d0, &seps, t).unwrap();
    assert!((e.per_second - lam).abs() < 1e-12);
    assert!((e.averaging_time_s - 10.0).abs() < 1e-12);
    assert!(rotordyn_signals::chaos::lyapunov_from_renormalisations(d0, &[], t).is_err());
    assert!(rotordyn_signals::chaos::lyapunov_from_renormalisations(d0, &[0.0], t).is_err());
}

/// Measured period-2 signal with Gaussian noise σ = 1e-3 (seeded), f_s/f_rev not an
/// integer: with the tolerance tied to the noise, rel_tol = 8σ/span (two section points
/// differ by N(0, 2σ²); > 8σ = 5.7 std has probability 1e-8 per pair), period-2 is
/// found; at the default 1e-6 it is not (the noise is far above it).
#[test]
fn noisy_measured_period_two() {
    let mut rng = rotordyn_signals::rng::SplitMix64::new(3);
    let (fs, rev, sigma) = (1000.0, 11.3, 1e-3);
    let n = 40_000;
    let th = |i: usize| TAU * rev * i as f64 / fs;
    let y: Vec<f64> = (0..n)
        .map(|i| th(i).cos() + 0.3 * (th(i) / 2.0).cos() + sigma * rng.next_normal())
        .collect();
    let x: Vec<f64> = (0..n)
        .map(|i| th(i).sin() + sigma * rng.next_normal())
        .collect();
    let span =
        y.iter().cloned().fold(f64::MIN, f64::max) - y.iter().cloned().fold(f64::MAX, f64::min);
    let tight = analyze(
        &x,
        &y,
        fs,
        rev,
        &AnalyzeOptions {
            lyapunov: rotordyn_signals::analyze::LyapunovChoice::Never,
            ..Default::default()
        },
    )
    .unwrap();
    assert_ne!(tight.classification.verdict, Motion::Period(2));
    // the velocity coordinate (cubic derivative) carries noise ≈ σ·f_s·1.2, so
    // classify on the displacement section alone
    let mut sec = tight.poincare.clone();
    sec.v = None;
    let c = classify(
        &ClassifyInput {
            section: &sec,
            spectrum: None,
            lyapunov: None,
            rev_hz: rev,
            attractor_span: Some([span, 0.0]),
            extra: &[],
        },
        &ClassifyOptions {
            rel_tol: 8.0 * sigma / span,
            ..Default::default()
        },
    );
    assert_eq!(c.verdict, Motion::Period(2), "{}", c.reason);
}
