//! Short quasi-periodic records (issue 15 item 4): a closed invariant curve
//! is recognised from a few hundred section points — the points ordered by
//! angle about their centroid lie on a smooth closed curve and the section
//! turns by a consistent angle per revolution (a rotation number exists) —
//! while a chaotic and a period-7 section are not taken for one.

use rotordyn_signals::analyze::{analyze, AnalyzeOptions};
use rotordyn_signals::classify::{classify, ClassifyInput, ClassifyOptions, Motion};
use rotordyn_signals::invariant_curve::closed_curve;
use rotordyn_signals::poincare::PoincareSection;
use std::f64::consts::{SQRT_2, TAU};

/// x = cos Ωt + 0.5 cos √2Ωt, y = sin Ωt + 0.5 sin √2Ωt (y the same tones
/// phase-shifted), sampled at 4096 Hz at 3000 rpm for `revs` revolutions.
fn torus(revs: usize) -> (Vec<f64>, Vec<f64>) {
    let (fs, rev_hz) = (4096.0, 50.0);
    let n = (revs as f64 * fs / rev_hz) as usize;
    let w = TAU * rev_hz;
    let t = |i: usize| i as f64 / fs;
    let x = (0..n)
        .map(|i| (w * t(i)).cos() + 0.5 * (SQRT_2 * w * t(i)).cos())
        .collect();
    let y = (0..n)
        .map(|i| (w * t(i)).sin() + 0.5 * (SQRT_2 * w * t(i)).sin())
        .collect();
    (x, y)
}

#[test]
fn four_hundred_revolutions_of_a_torus_are_quasi_periodic() {
    for revs in [400, 1600] {
        let (x, y) = torus(revs);
        let a = analyze(&x, &y, 4096.0, 50.0, &AnalyzeOptions::default()).expect("analyses");
        assert_eq!(
            a.classification.verdict,
            Motion::QuasiPeriodic,
            "{revs} revolutions: {}",
            a.classification.reason
        );
        // once per revolution the √2 tone advances by √2 − 1 turns: the
        // rotation number (mod 1, up to orientation, in (0, ½]) is √2 − 1
        let rho = a
            .classification
            .numbers
            .closed_curve
            .as_ref()
            .expect("closed curve numbers")
            .rotation_number;
        assert!((rho - (SQRT_2 - 1.0)).abs() < 1e-3, "ρ = {rho}");
    }
}

/// The Hénon map (a = 1.4, b = 0.3): a chaotic section (a strange
/// attractor, not a curve).
#[test]
fn a_chaotic_section_is_not_a_closed_curve() {
    let (mut x, mut y) = (0.1, 0.0);
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for k in 0..1400 {
        let nx = 1.0 - 1.4 * x * x + y;
        y = 0.3 * x;
        x = nx;
        if k >= 1000 {
            xs.push(x);
            ys.push(y);
        }
    }
    let sec = PoincareSection { x: xs, v: Some(ys) };
    assert!(closed_curve(&sec).is_none(), "{:?}", closed_curve(&sec));
    let c = classify(
        &ClassifyInput {
            section: &sec,
            spectrum: None,
            lyapunov: None,
            rev_hz: 50.0,
            attractor_span: None,
            extra: &[],
        },
        &ClassifyOptions::default(),
    );
    assert_ne!(c.verdict, Motion::QuasiPeriodic, "{}", c.reason);
}

/// A period-7 orbit (7 points on a circle, visited with rotation 3/7, plus
/// a little noise so no exact period is found): its points cluster at 7
/// angles, not along a curve.
#[test]
fn a_period_seven_section_is_not_a_closed_curve() {
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut noise = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng as f64 / u64::MAX as f64 - 0.5) * 1e-4
    };
    let (mut xs, mut vs) = (Vec::new(), Vec::new());
    for k in 0..400 {
        let th = TAU * 3.0 * k as f64 / 7.0;
        xs.push(th.cos() + noise());
        vs.push(th.sin() + noise());
    }
    let sec = PoincareSection { x: xs, v: Some(vs) };
    assert!(closed_curve(&sec).is_none(), "{:?}", closed_curve(&sec));
    let noisy = classify(
        &ClassifyInput {
            section: &sec,
            spectrum: None,
            lyapunov: None,
            rev_hz: 50.0,
            attractor_span: None,
            extra: &[],
        },
        &ClassifyOptions::default(),
    );
    assert_ne!(noisy.verdict, Motion::QuasiPeriodic, "{}", noisy.reason);
    // and exactly periodic it is period-7
    let exact = PoincareSection {
        x: (0..400)
            .map(|k| (TAU * 3.0 * k as f64 / 7.0).cos())
            .collect(),
        v: Some(
            (0..400)
                .map(|k| (TAU * 3.0 * k as f64 / 7.0).sin())
                .collect(),
        ),
    };
    let c = classify(
        &ClassifyInput {
            section: &exact,
            spectrum: None,
            lyapunov: None,
            rev_hz: 50.0,
            attractor_span: None,
            extra: &[],
        },
        &ClassifyOptions::default(),
    );
    assert_eq!(c.verdict, Motion::Period(7), "{}", c.reason);
}
