//! The bundled analysis on synthetic records with known answers.

use rotordyn_signals::analyze::{analyze, analyze_input, AnalysisExtras, AnalyzeOptions};
use rotordyn_signals::classify::{ClassifyOptions, Motion};
use rotordyn_signals::csv_signal::{read_signal_csv, CsvOptions};
use rotordyn_signals::spectrum::{Order, Window};
use std::f64::consts::{PI, TAU};

fn wrap(a: f64) -> f64 {
    (a + PI).rem_euclid(TAU) - PI
}

/// Coherent simulated-like record (64 steps/rev, 101 revolutions: not a multiple of
/// 12, so the analysis keeps the last 96): period-2 motion y = cos θ + 0.3 cos(θ/2 +
/// 0.4) + 0.1 cos(2θ), x = sin θ. Order amplitudes to 1e-9 and phases to 1e-9 rad
/// (brief: coherent 1e-9); phases refer to the record start (sample 5·64), where
/// θ = 5·2π: ½X phase = 0.4 + 5π. Verdict period-2; 2 peak levels alternate.
#[test]
fn coherent_period_two() {
    let spr = 64;
    let rev = 75.0;
    let fs = rev * spr as f64;
    let n = 101 * spr;
    let th = |i: usize| TAU * i as f64 / spr as f64;
    let y: Vec<f64> = (0..n)
        .map(|i| th(i).cos() + 0.3 * (th(i) / 2.0 + 0.4).cos() + 0.1 * (2.0 * th(i)).cos())
        .collect();
    let x: Vec<f64> = (0..n).map(|i| th(i).sin()).collect();
    let a = analyze(&x, &y, fs, rev, &AnalyzeOptions::default()).unwrap();
    assert!(a.coherent);
    assert_eq!((a.record_start, a.record_end), (5 * spr, 101 * spr));
    assert_eq!(a.y.orders.window, Window::Rectangular);
    let half = a.y.orders.get(Order::new(1, 2)).unwrap();
    assert!((half.amplitude - 0.3).abs() < 1e-9);
    assert!(
        wrap(half.phase_rad - (0.4 + 5.0 * PI)).abs() < 1e-9,
        "{}",
        half.phase_rad
    );
    let one = a.y.orders.get(Order::new(1, 1)).unwrap();
    assert!((one.amplitude - 1.0).abs() < 1e-9 && wrap(one.phase_rad).abs() < 1e-9);
    assert!((a.y.orders.get(Order::new(2, 1)).unwrap().amplitude - 0.1).abs() < 1e-9);
    for o in [Order::new(3, 1), Order::new(1, 3), Order::new(1, 4)] {
        assert!(a.y.orders.get(o).unwrap().amplitude < 1e-9);
    }
    let xo = a.x.orders.get(Order::new(1, 1)).unwrap();
    assert!((xo.amplitude - 1.0).abs() < 1e-9 && wrap(xo.phase_rad + PI / 2.0).abs() < 1e-9);
    assert_eq!(
        a.classification.verdict,
        Motion::Period(2),
        "{}",
        a.classification.reason
    );
    assert_eq!(a.y.peaks.distinct_levels, 2);
    assert!(a.rosenstein.is_none());
    assert_eq!(a.poincare.len(), 96);
    // JSON round trip of the whole result
    let j = serde_json_roundtrip(&a);
    assert_eq!(j, a);
}

fn serde_json_roundtrip<T: serde::Serialize + serde::de::DeserializeOwned>(v: &T) -> T {
    serde_json::from_str(&serde_json::to_string(v).unwrap()).unwrap()
}

/// Measured-like record: f_s/f_rev = 1000/13.7 (not an integer) → Hann window, the
/// section is interpolated. Period-2 found with a tolerance tied to the cubic
/// interpolation error (h⁴ x''''/… ≈ (2π/73)⁴·(1/24)·|x| ≈ 2e-6 of the span: rel_tol
/// 1e-4 leaves margin). Order amplitudes within 1 % (S1 Hann tolerance).
#[test]
fn non_coherent_period_two_interpolated() {
    let fs = 1000.0;
    let rev = 13.7;
    let n = 30_000; // 411 revolutions
    let th = |i: usize| TAU * rev * i as f64 / fs;
    let y: Vec<f64> = (0..n)
        .map(|i| th(i).cos() + 0.3 * (th(i) / 2.0 + 0.4).cos())
        .collect();
    let x: Vec<f64> = (0..n).map(|i| th(i).sin()).collect();
    let opts = AnalyzeOptions {
        classify: ClassifyOptions {
            rel_tol: 1e-4,
            ..Default::default()
        },
        ..Default::default()
    };
    let a = analyze(&x, &y, fs, rev, &opts).unwrap();
    assert!(!a.coherent);
    assert_eq!(a.y.orders.window, Window::Hann);
    assert!((a.y.orders.get(Order::new(1, 2)).unwrap().amplitude - 0.3).abs() < 0.003);
    assert!((a.y.orders.get(Order::new(1, 1)).unwrap().amplitude - 1.0).abs() < 0.01);
    assert_eq!(
        a.classification.verdict,
        Motion::Period(2),
        "{}",
        a.classification.reason
    );
}

/// CSV with a key-phasor column → table → analysis with the tachometer instants:
/// period-1 orbit, section from interpolation at the edges.
#[test]
fn csv_to_analysis_with_tachometer() {
    let fs = 2000.0;
    let rev = 24.3;
    let mut s = String::from("time,x,y,kp\n");
    for i in 0..8000 {
        let t = i as f64 / fs;
        let ph = (rev * t).fract();
        let kp = if ph < 0.2 { 1.0 } else { 0.0 };
        s += &format!(
            "{t:.17e},{},{},{kp}\n",
            (TAU * rev * t).sin(),
            (TAU * rev * t).cos() + 0.2 * (2.0 * TAU * rev * t).cos()
        );
    }
    let o = CsvOptions {
        tach_column: Some("kp".into()),
        ..Default::default()
    };
    let t = read_signal_csv(s.as_bytes(), &o).unwrap();
    let edges = t.tach_edges_s.clone().unwrap();
    let r = t.rev_hz.unwrap();
    // edges are located by linear interpolation of a pulse that jumps within one
    // sample: each edge is uncertain by one sample (1/fs), the mean speed over 96
    // revolutions to (1/fs)/(96/rev) relative ≈ 1.3e-4.
    assert!((r - rev).abs() / rev < 2e-4, "{r}");
    let ex = AnalysisExtras {
        rev_instants_s: Some(&edges),
        ..Default::default()
    };
    // Each edge sits within ±½ sample (Δt = 2.5e-4 s) of the true one. At the section
    // phase θ = 0, ẏ = 0 (y moves to second order) but ẏ moves by |ÿ|Δt = 1.8ω²Δt,
    // i.e. 1.8ωΔt/2.4 = 2.9 % of the velocity span 2.4ω; two points differ by ≤ 5.7 %:
    // rel_tol = 0.06.
    let opts = AnalyzeOptions {
        classify: ClassifyOptions {
            rel_tol: 0.06,
            ..Default::default()
        },
        ..Default::default()
    };
    let a = analyze_input(&t.x, t.y.as_ref().unwrap(), t.fs_hz, r, &ex, &opts).unwrap();
    assert_eq!(
        a.classification.verdict,
        Motion::Period(1),
        "{}",
        a.classification.reason
    );
    eprintln!(
        "tach section mismatch {:?}",
        a.classification.numbers.best_period_candidate
    );
}

/// The trapezoidal (clipped) orbit of a loose pedestal vs an elliptical one through
/// `analyze`: clipping index ≥ 3 vs ≈ 1 (see orbit module closed form).
#[test]
fn clipped_vs_elliptical_orbit() {
    let spr = 200;
    let n = 24 * spr;
    let th = |i: usize| TAU * i as f64 / spr as f64;
    let x: Vec<f64> = (0..n).map(|i| 2.0 * th(i).cos()).collect();
    let y: Vec<f64> = (0..n).map(|i| th(i).sin()).collect();
    let yc: Vec<f64> = y.iter().map(|v| v.clamp(-0.75, 0.75)).collect();
    let e = analyze(
        &x,
        &y,
        100.0 * spr as f64,
        100.0,
        &AnalyzeOptions::default(),
    )
    .unwrap();
    let c = analyze(
        &x,
        &yc,
        100.0 * spr as f64,
        100.0,
        &AnalyzeOptions::default(),
    )
    .unwrap();
    assert!((e.orbit.clipping_index - 1.0).abs() < 0.1);
    assert!(e.orbit.ellipse.as_ref().unwrap().relative_residual < 1e-10);
    assert!(c.orbit.clipping_index > 3.0, "{:?}", c.orbit);
    assert!(c
        .orbit
        .ellipse
        .as_ref()
        .is_none_or(|f| f.relative_residual > 1e-2));
    // a clipped sine has odd harmonics: 3X present, 2X absent
    assert!(c.y.orders.get(Order::new(3, 1)).unwrap().amplitude > 1e-2);
    assert!(c.y.orders.get(Order::new(2, 1)).unwrap().amplitude < 1e-12);
}

/// Quasi-periodic two-tone orbit (second tone at the golden mean of 1X) through the
/// full analysis, Rosenstein included: quasi-periodic, and the Rosenstein exponent is
/// not positive (regular motion: λ = 0; bound 0.01 per revolution, the classifier's).
#[test]
fn quasi_periodic_through_analyze() {
    let spr = 64;
    let rev = 50.0;
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let n = 1200 * spr;
    let th = |i: usize| TAU * i as f64 / spr as f64;
    let y: Vec<f64> = (0..n)
        .map(|i| th(i).cos() + 0.5 * (g * th(i) + 0.3).cos())
        .collect();
    let x: Vec<f64> = (0..n)
        .map(|i| th(i).sin() + 0.5 * (g * th(i)).sin())
        .collect();
    let a = analyze(&x, &y, rev * spr as f64, rev, &AnalyzeOptions::default()).unwrap();
    let c = &a.classification;
    eprintln!(
        "{} — {} — {:?}",
        c.verdict, c.reason, c.numbers.lyapunov_per_rev
    );
    assert_eq!(c.verdict, Motion::QuasiPeriodic, "{}", c.reason);
    assert!(c.numbers.lyapunov_per_rev.unwrap() <= 0.01);
}
