//! The Δt vs Δt/2 workflow (VALIDATION.md, closing paragraph of "Time integration"):
//! the period tolerance is tied to the change of the section when the step halves,
//! and the two verdicts are compared.

use rotordyn_signals::analyze::{analyze_input, AnalysisExtras, AnalyzeOptions, Channel};
use rotordyn_signals::classify::{compare_verdicts, ClassifyOptions, Motion};
use std::f64::consts::TAU;

/// ẍ + c ẋ + k x + a x³ = F cos t, RK4 with `steps` per forcing period; returns x and
/// ẋ at every step after `skip` periods.
fn duffing(
    c: f64,
    k: f64,
    a: f64,
    f: f64,
    steps: usize,
    periods: usize,
    skip: usize,
) -> (Vec<f64>, Vec<f64>) {
    let h = TAU / steps as f64;
    let rhs = |t: f64, s: [f64; 2]| [s[1], -c * s[1] - k * s[0] - a * s[0].powi(3) + f * t.cos()];
    let mut s = [0.1, 0.0];
    let (mut xs, mut vs) = (Vec::new(), Vec::new());
    for i in 0..steps * (periods + skip) {
        if i >= steps * skip {
            xs.push(s[0]);
            vs.push(s[1]);
        }
        let t = i as f64 * h;
        let k1 = rhs(t, s);
        let k2 = rhs(
            t + h / 2.0,
            [s[0] + h / 2.0 * k1[0], s[1] + h / 2.0 * k1[1]],
        );
        let k3 = rhs(
            t + h / 2.0,
            [s[0] + h / 2.0 * k2[0], s[1] + h / 2.0 * k2[1]],
        );
        let k4 = rhs(t + h, [s[0] + h * k3[0], s[1] + h * k3[1]]);
        for j in 0..2 {
            s[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    (xs, vs)
}

fn run(
    steps: usize,
    c: f64,
    k: f64,
    a: f64,
    f: f64,
    rel_tol: f64,
) -> rotordyn_signals::analyze::AnalysisResult {
    let (x, v) = duffing(c, k, a, f, steps, 600, 200);
    let opts = AnalyzeOptions {
        channel: Channel::X,
        classify: ClassifyOptions {
            rel_tol,
            ..Default::default()
        },
        ..Default::default()
    };
    let ex = AnalysisExtras {
        velocity: Some(&v),
        ..Default::default()
    };
    analyze_input(&x, &v, steps as f64 / TAU, 1.0 / TAU, &ex, &opts).unwrap()
}

/// Mildly hardening Duffing (c = 0.3, k = 1, a = 0.1, F = 0.5): a single period-1
/// orbit. The section at Δt = 2π/100 and Δt/2 differ by d (RK4: O(Δt⁴), measured
/// 2.5e-7 of max x); rel_tol = 10 d (the Δt/2 section is ≈ 16× closer to the exact one, so the Δt
/// error is ≈ d and 10 d bounds it with margin). Both verdicts: period-1, agreeing.
#[test]
fn period_one_agrees_at_dt_and_half_dt() {
    let (c, k, a, f) = (0.3, 1.0, 0.1, 0.5);
    let coarse = run(100, c, k, a, f, 1.0);
    let fine = run(200, c, k, a, f, 1.0);
    let span = coarse
        .poincare
        .x
        .iter()
        .cloned()
        .fold(f64::MIN, f64::max)
        .max(1e-300);
    let d = coarse
        .poincare
        .x
        .iter()
        .zip(&fine.poincare.x)
        .map(|(p, q)| (p - q).abs())
        .fold(0.0, f64::max)
        / span;
    eprintln!("section change at Δt/2: {d:e} of |x|");
    let tol = (10.0 * d).max(1e-12);
    let a1 = run(100, c, k, a, f, tol);
    let a2 = run(200, c, k, a, f, tol);
    assert_eq!(
        a1.classification.verdict,
        Motion::Period(1),
        "{}",
        a1.classification.reason
    );
    let cmp = compare_verdicts(&a1.classification, &a2.classification);
    assert!(cmp.agree, "{}", cmp.message);
}

/// Ueda's chaotic Duffing (c = 0.05, k = 0, a = 1, F = 7.5) at 200 and 400 steps per
/// period: chaos at both, agreeing (the trajectories themselves diverge — chaos — but
/// the verdict must not change).
#[test]
fn chaos_agrees_at_dt_and_half_dt() {
    let a1 = run(200, 0.05, 0.0, 1.0, 7.5, 1e-6);
    let a2 = run(400, 0.05, 0.0, 1.0, 7.5, 1e-6);
    assert_eq!(
        a1.classification.verdict,
        Motion::Chaos,
        "{}",
        a1.classification.reason
    );
    let cmp = compare_verdicts(&a1.classification, &a2.classification);
    assert!(cmp.agree, "{}", cmp.message);
    assert_eq!(cmp.message, "chaos at Δt and at Δt/2");
}
