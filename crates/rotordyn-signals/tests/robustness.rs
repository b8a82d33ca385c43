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
