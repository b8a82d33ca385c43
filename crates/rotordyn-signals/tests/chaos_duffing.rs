//! Chaotic forced Duffing oscillator (Ueda: ẍ + 0.05ẋ + x³ = 7.5 cos t) classified
//! chaos with a positive Rosenstein exponent; the exponent is checked against an
//! independent Benettin estimate from the variational equation integrated alongside.

use rotordyn_signals::analyze::{analyze_input, AnalysisExtras, AnalyzeOptions};
use rotordyn_signals::chaos::{lyapunov_from_renormalisations, rosenstein, RosensteinOptions};
use rotordyn_signals::classify::Motion;
use std::f64::consts::TAU;

const STEPS: usize = 200; // RK4 steps per forcing period 2π

/// State (x, v, δx, δv): Ueda oscillator and its tangent linear system.
fn rhs(t: f64, s: [f64; 4]) -> [f64; 4] {
    let [x, v, dx, dv] = s;
    [
        v,
        -0.05 * v - x * x * x + 7.5 * t.cos(),
        dv,
        -0.05 * dv - 3.0 * x * x * dx,
    ]
}

fn rk4(t: f64, s: [f64; 4], h: f64) -> [f64; 4] {
    let add = |a: [f64; 4], b: [f64; 4], c: f64| {
        [
            a[0] + c * b[0],
            a[1] + c * b[1],
            a[2] + c * b[2],
            a[3] + c * b[3],
        ]
    };
    let k1 = rhs(t, s);
    let k2 = rhs(t + h / 2.0, add(s, k1, h / 2.0));
    let k3 = rhs(t + h / 2.0, add(s, k2, h / 2.0));
    let k4 = rhs(t + h, add(s, k3, h));
    let mut o = s;
    for i in 0..4 {
        o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    o
}

/// Returns x(t), v(t) sampled every step after `skip` periods, and the Benettin
/// renormalisation record (tangent vector renormalised to 1 once per period).
fn ueda(periods: usize, skip: usize) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let h = TAU / STEPS as f64;
    let mut s = [2.5, 0.0, 1.0, 0.0];
    let (mut xs, mut vs, mut growth) = (Vec::new(), Vec::new(), Vec::new());
    for p in 0..periods + skip {
        for k in 0..STEPS {
            if p >= skip {
                xs.push(s[0]);
                vs.push(s[1]);
            }
            s = rk4((p * STEPS + k) as f64 * h, s, h);
        }
        let d = (s[2] * s[2] + s[3] * s[3]).sqrt();
        s[2] /= d;
        s[3] /= d;
        if p >= skip {
            growth.push(d);
        }
    }
    (xs, vs, growth)
}

/// Ueda's attractor is chaotic: Benettin λ > 0; the 0-1 test on the section gives
/// K > 0.8; Rosenstein's exponent is positive and within 50 % of Benettin's (the
/// reported accuracy of Rosenstein's method on ~1e3 cycles is ±25 % at best; the
/// Euclidean (x) norm for δ vs the embedding norm adds to it).
#[test]
fn ueda_duffing_is_chaos_with_positive_exponent() {
    let (x, v, growth) = ueda(1000, 100);
    let benettin = lyapunov_from_renormalisations(1.0, &growth, TAU).unwrap();
    let lam_ref = benettin.per_second;
    assert!(lam_ref > 0.05, "Benettin λ = {lam_ref}");

    let rev_hz = 1.0 / TAU;
    let fs = STEPS as f64 / TAU;
    // Rosenstein on x subsampled to 25 samples per period
    let sub: Vec<f64> = x.iter().step_by(8).copied().collect();
    let r = rosenstein(&sub, fs / 8.0, &RosensteinOptions::default()).unwrap();
    eprintln!(
        "Benettin λ = {lam_ref:.4}, Rosenstein λ = {:.4} (delay {}, theiler {}, fit {:?})",
        r.exponent.per_second, r.delay, r.theiler, r.fit_range
    );
    assert!(r.exponent.per_second > 0.0);
    assert!((r.exponent.per_second - lam_ref).abs() <= 0.5 * lam_ref);

    // full analysis (x as both channels: the Duffing oscillator is 1-DOF), with velocity
    let extras = AnalysisExtras {
        velocity: Some(&v),
        ..Default::default()
    };
    let a = analyze_input(
        &x,
        &v,
        fs,
        rev_hz,
        &extras,
        &AnalyzeOptions {
            channel: rotordyn_signals::analyze::Channel::X,
            ..Default::default()
        },
    )
    .unwrap();
    let c = &a.classification;
    eprintln!(
        "{} — {} — flatness {:?} lines {:?}",
        c.verdict, c.reason, c.numbers.spectral_flatness, c.numbers.line_power_fraction
    );
    assert_eq!(c.verdict, Motion::Chaos, "{}", c.reason);
    assert!(c.numbers.zero_one_k.unwrap() > 0.8);
    assert!(c.numbers.lyapunov_per_rev.unwrap() > 0.0);
    // with the simulator's two-trajectory estimate instead
    let extras = AnalysisExtras {
        velocity: Some(&v),
        lyapunov: Some(&benettin),
        ..Default::default()
    };
    let b = analyze_input(
        &x,
        &v,
        fs,
        rev_hz,
        &extras,
        &AnalyzeOptions {
            channel: rotordyn_signals::analyze::Channel::X,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(b.classification.verdict, Motion::Chaos);
    assert!(b.rosenstein.is_none());
    // determinism
    let a2 = analyze_input(
        &x,
        &v,
        fs,
        rev_hz,
        &AnalysisExtras {
            velocity: Some(&v),
            ..Default::default()
        },
        &AnalyzeOptions {
            channel: rotordyn_signals::analyze::Channel::X,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(a, a2);
}

/// Rosenstein on a periodic signal: no divergence, |λ|/f_rev < 0.05 (regular motion
/// has λ = 0; the bound is 5 % growth per revolution).
#[test]
fn rosenstein_periodic_is_not_positive() {
    let spr = 25;
    let x: Vec<f64> = (0..spr * 800)
        .map(|i| {
            let th = TAU * i as f64 / spr as f64;
            th.cos() + 0.3 * (2.0 * th + 0.5).cos() + 0.2 * (0.5 * th).sin()
        })
        .collect();
    let r = rosenstein(&x, spr as f64, &RosensteinOptions::default()).unwrap();
    eprintln!("periodic Rosenstein λ/f_rev = {}", r.exponent.per_second);
    assert!(r.exponent.per_second.abs() < 0.05);
}
