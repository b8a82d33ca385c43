//! VALIDATION.md S2 (Poincaré period) and S3 (0-1 test), and classification of
//! synthetic periodic / quasi-periodic signals.

use rotordyn_signals::chaos::{zero_one_test, ZeroOneOptions};
use rotordyn_signals::classify::{
    classify, compare_verdicts, ClassifyInput, ClassifyOptions, Motion,
};
use rotordyn_signals::poincare::{poincare, poincare_2d, PoincareSection};
use rotordyn_signals::spectrum::{amplitude_spectrum, Window};
use std::f64::consts::TAU;

fn logistic(r: f64, n: usize) -> Vec<f64> {
    let mut x = 0.3;
    for _ in 0..1000 {
        x = r * x * (1.0 - x);
    }
    (0..n)
        .map(|_| {
            x = r * x * (1.0 - x);
            x
        })
        .collect()
}

/// S3: logistic map, 5000 points: r = 4 → K ≈ 1 (> 0.9), r = 3.55 (period 8) → K ≈ 0
/// (< 0.1); a quasi-periodic series → K ≈ 0 (< 0.1). Thresholds from the brief.
#[test]
fn s3_zero_one_logistic_and_quasiperiodic() {
    let o = ZeroOneOptions::default();
    let k4 = zero_one_test(&logistic(4.0, 5000), &o).unwrap().k;
    let k355 = zero_one_test(&logistic(3.55, 5000), &o).unwrap().k;
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let qp: Vec<f64> = (0..5000)
        .map(|k| (TAU * g * k as f64).cos() + 0.5 * (TAU * 2.0 * g * k as f64 + 0.3).cos())
        .collect();
    let kq = zero_one_test(&qp, &o).unwrap().k;
    eprintln!("K(r=4) = {k4}, K(r=3.55) = {k355}, K(qp) = {kq}");
    assert!(k4 > 0.9);
    assert!(k355 < 0.1);
    assert!(kq < 0.1);
    // determinism: same input, same numbers, bit for bit
    let again = zero_one_test(&logistic(4.0, 5000), &o).unwrap().k;
    assert_eq!(k4.to_bits(), again.to_bits());
}

/// S2: cos(Ωt) + 0.3 cos(Ωt/2 + 0.4) + 0.1 cos(Ωt/3) sampled once per revolution has
/// period 6 (lcm of 1, 2, 3).
#[test]
fn s2_poincare_period_six() {
    let spr = 100;
    let n = 400 * spr;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let th = TAU * i as f64 / spr as f64;
            th.cos() + 0.3 * (th / 2.0 + 0.4).cos() + 0.1 * (th / 3.0).cos()
        })
        .collect();
    for offset in [0, 17, 99] {
        let p = poincare(&x, spr, offset).unwrap();
        assert_eq!(p.len(), 400);
        let c = classify(
            &ClassifyInput {
                section: &PoincareSection { x: p, v: None },
                spectrum: None,
                lyapunov: None,
                rev_hz: 1.0,
                attractor_span: None,
                extra: &[],
            },
            &ClassifyOptions::default(),
        );
        assert_eq!(c.verdict, Motion::Period(6), "{}", c.reason);
        assert_eq!(c.verdict.to_string(), "period-6");
    }
}

/// Period-1/2/3/4 synthetic signals with harmonics are classified right, with a 2-D
/// section (y, ẏ from the closed-form derivative) and the spectrum; the harmonic power
/// fraction at f_rev/n is 1 to leakage-free round-off (coherent rectangular record).
/// The tolerance is scaled by the attractor span (the signals' max − min), as
/// recommended: the phase argument's round-off (|θ|·ε ≈ 3e-13) is far below 1e-6 of it.
#[test]
fn period_one_to_four() {
    let spr = 128;
    let rev = 75.0;
    let fs = rev * spr as f64;
    for n in 1..=4u32 {
        let revs = 240; // multiple of 1..4
        let len = revs * spr;
        let sub = 1.0 / n as f64;
        let y: Vec<f64> = (0..len)
            .map(|i| {
                let th = TAU * i as f64 / spr as f64;
                th.cos()
                    + 0.2 * (2.0 * th + 1.0).cos()
                    + if n > 1 {
                        0.4 * (sub * th + 0.2).cos()
                    } else {
                        0.0
                    }
            })
            .collect();
        let v: Vec<f64> = (0..len)
            .map(|i| {
                let th = TAU * i as f64 / spr as f64;
                let w = TAU * rev;
                -w * th.sin()
                    - 0.4 * w * (2.0 * th + 1.0).sin()
                    - if n > 1 {
                        0.4 * sub * w * (sub * th + 0.2).sin()
                    } else {
                        0.0
                    }
            })
            .collect();
        let pts = poincare_2d(&y, &v, spr, 5).unwrap();
        let sec = PoincareSection {
            x: pts.iter().map(|p| p[0]).collect(),
            v: Some(pts.iter().map(|p| p[1]).collect()),
        };
        let spec = amplitude_spectrum(&y, fs, rev, Window::Rectangular).unwrap();
        let span = |s: &[f64]| {
            s.iter().cloned().fold(f64::MIN, f64::max) - s.iter().cloned().fold(f64::MAX, f64::min)
        };
        let c = classify(
            &ClassifyInput {
                section: &sec,
                spectrum: Some(&spec),
                lyapunov: None,
                rev_hz: rev,
                attractor_span: Some([span(&y), span(&v)]),
                extra: &[],
            },
            &ClassifyOptions::default(),
        );
        assert_eq!(c.verdict, Motion::Period(n), "{}", c.reason);
        let (hn, h) = c.numbers.harmonic_power_fraction.unwrap();
        assert_eq!(hn, n);
        assert!(h > 1.0 - 1e-12, "harmonic fraction {h}");
    }
}

/// A two-tone quasi-periodic signal (ratio = golden mean) is quasi-periodic: K ≈ 0
/// (< 0.1, S3), a closed-curve section and a discrete spectrum (Hann window: the
/// main lobes of the two lines hold > 99 % of the power).
#[test]
fn quasi_periodic_two_tone() {
    let spr = 50;
    let rev = 50.0;
    let fs = rev * spr as f64;
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let revs = 1500;
    let y: Vec<f64> = (0..revs * spr)
        .map(|i| {
            let th = TAU * i as f64 / spr as f64;
            th.cos() + 0.5 * (g * th + 0.3).cos()
        })
        .collect();
    let sec = PoincareSection {
        x: poincare(&y, spr, 0).unwrap(),
        v: None,
    };
    let spec = amplitude_spectrum(&y, fs, rev, Window::Hann).unwrap();
    let c = classify(
        &ClassifyInput {
            section: &sec,
            spectrum: Some(&spec),
            lyapunov: None,
            rev_hz: rev,
            attractor_span: None,
            extra: &[],
        },
        &ClassifyOptions::default(),
    );
    eprintln!("{:?}", c.numbers);
    assert_eq!(c.verdict, Motion::QuasiPeriodic, "{}", c.reason);
    assert_eq!(c.verdict.to_string(), "quasi-periodic");
    // K ≈ 0 (S3: a quasi-periodic signal; < 0.1 as for the logistic map),
    // both as the classifier used it and from the 0-1 test on the section.
    let k = c.numbers.zero_one_k.expect("0-1 test run");
    let k_direct = zero_one_test(&sec.x, &ZeroOneOptions::default()).unwrap().k;
    assert!(k < 0.1 && k_direct < 0.1, "K = {k}, direct {k_direct}");
    // Two lines hold > 99 % of the power, counted here from the amplitudes
    // (not by the classifier): the Hann main lobe of each tone is ±2 bins
    // around the bin nearest 1X (1.0 amplitude) and g·1X (0.5).
    let p: Vec<f64> = spec.amplitude.iter().map(|a| a * a).collect();
    let total: f64 = p.iter().sum();
    let lobe = |f: f64| -> f64 {
        let i = (f / spec.bin_hz).round() as usize;
        p[i - 2..=i + 2].iter().sum()
    };
    let two = (lobe(rev) + lobe(g * rev)) / total;
    assert!(two > 0.99, "two lines hold {two}");
}

/// Too few points → undetermined with the reason; Δt vs Δt/2 comparison.
#[test]
fn too_few_points_and_verdict_comparison() {
    let sec = PoincareSection {
        x: vec![1.0; 10],
        v: None,
    };
    let c = classify(
        &ClassifyInput {
            section: &sec,
            spectrum: None,
            lyapunov: None,
            rev_hz: 1.0,
            attractor_span: None,
            extra: &[],
        },
        &ClassifyOptions::default(),
    );
    assert_eq!(c.verdict, Motion::Undetermined);
    assert!(c.reason.contains("only 10"));
    assert_eq!(c.verdict.to_string(), "undetermined — lengthen the run");
    let p1 = classify(
        &ClassifyInput {
            section: &PoincareSection {
                x: vec![1.0; 100],
                v: None,
            },
            spectrum: None,
            lyapunov: None,
            rev_hz: 1.0,
            attractor_span: None,
            extra: &[],
        },
        &ClassifyOptions::default(),
    );
    assert_eq!(p1.verdict, Motion::Period(1));
    let x2: Vec<f64> = (0..100)
        .map(|k| if k % 2 == 0 { 1.0 } else { 0.5 })
        .collect();
    let p2 = classify(
        &ClassifyInput {
            section: &PoincareSection { x: x2, v: None },
            spectrum: None,
            lyapunov: None,
            rev_hz: 1.0,
            attractor_span: None,
            extra: &[],
        },
        &ClassifyOptions::default(),
    );
    assert_eq!(p2.verdict, Motion::Period(2));
    assert!(compare_verdicts(&p1, &p1).agree);
    assert!(!compare_verdicts(&p1, &p2).agree);
    assert!(!compare_verdicts(&p1, &c).agree);
}
