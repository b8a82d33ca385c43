//! Verdicts on noisy measured records with known motion (closed-form signals
//! plus seeded white noise), sampled at a rate that is not a whole multiple
//! of the running speed, so the section is interpolated as on rig data.
//!
//! Each record is a rotor-like orbit of span ≈ 2 (1X of amplitude 1 plus a
//! 2X and a 3X), noise σ = 1.5 % of that span, 25.6 kHz against 75 Hz
//! (341.33 samples per revolution), 200 revolutions. What must hold:
//! - a period-1 and a period-2 motion are found as such with the noise floor
//!   ([`AnalyzeOptions::measured`]) and are not found without it (the floor,
//!   not luck, makes the difference);
//! - a quasi-periodic motion whose modulation is above the period test's
//!   noise floor is never called periodic;
//! - the estimated σ is the true σ (5 %: the median of ≈ 10⁴ exponential
//!   bins has a standard error of about 1 %), and band-limiting to 0–10X
//!   leaves σ·√(B/(f_s/2)) in the section channel.

use rotordyn_signals::analyze::{analyze_input, AnalysisExtras, AnalyzeOptions};
use rotordyn_signals::classify::Motion;
use rotordyn_signals::measured::NoiseFloor;
use rotordyn_signals::rng::SplitMix64;

const FS: f64 = 25_600.0;
const REV: f64 = 75.0;
const SIGMA: f64 = 0.03;

/// (x, y) of the orbit with an extra term `extra(θ)` in y, plus noise.
fn record(extra: &dyn Fn(f64) -> f64, seed: u64) -> (Vec<f64>, Vec<f64>) {
    let n = (200.0 * FS / REV) as usize;
    let mut rng = SplitMix64::new(seed);
    let mut x = Vec::with_capacity(n);
    let mut y = Vec::with_capacity(n);
    for i in 0..n {
        let th = std::f64::consts::TAU * REV * i as f64 / FS;
        x.push(th.sin() + 0.1 * (2.0 * th).sin() + SIGMA * rng.next_normal());
        y.push(
            th.cos()
                + 0.1 * (2.0 * th + 0.4).cos()
                + 0.05 * (3.0 * th).cos()
                + extra(th)
                + SIGMA * rng.next_normal(),
        );
    }
    (x, y)
}

fn verdict(x: &[f64], y: &[f64], opts: &AnalyzeOptions) -> Motion {
    analyze_input(x, y, FS, REV, &AnalysisExtras::default(), opts)
        .unwrap()
        .classification
        .verdict
}

fn without_floor() -> AnalyzeOptions {
    let mut o = AnalyzeOptions::measured();
    o.measured.as_mut().unwrap().noise = NoiseFloor::Off;
    o
}

#[test]
fn noisy_periodic_motions_are_found_and_only_with_the_floor() {
    let cases: [(&dyn Fn(f64) -> f64, Motion); 2] = [
        (&|_| 0.0, Motion::Period(1)),
        (&|th| 0.2 * (th / 2.0 + 0.3).cos(), Motion::Period(2)),
    ];
    for (k, (extra, want)) in cases.into_iter().enumerate() {
        let (x, y) = record(extra, 11 + k as u64);
        assert_eq!(verdict(&x, &y, &AnalyzeOptions::measured()), want);
        assert_ne!(verdict(&x, &y, &without_floor()), want, "{want:?}");
    }
}

/// Modulation at the golden-ratio order g = 0.618…X: no period. Its section
/// comes back closest after n = 8 revolutions (|8g − 5| = 0.056) among n ≤ 8,
/// where the largest section difference is a·2 sin(π·0.056) = 0.35·a. Band-
/// limited to 0–10X the noise floor is z√2·σ·√(B/(f_s/2)) ≈ 7.2 × 0.0074 ≈ 0.05, so
/// a = 0.4 (0.14) is resolved and must never be called periodic; the floor
/// of the unfiltered record (≈ 0.21) does not resolve it, and its report says
/// so through `period_floor`.
#[test]
fn a_noisy_quasi_periodic_motion_above_the_floor_is_never_called_periodic() {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let a = 0.4;
    let (x, y) = record(&|th| a * (g * th).cos(), 5);
    let mut opts = AnalyzeOptions::measured();
    opts.measured.as_mut().unwrap().band_orders = Some([0.0, 10.0]);
    let r = analyze_input(&x, &y, FS, REV, &AnalysisExtras::default(), &opts).unwrap();
    let m = r.measured.as_ref().unwrap();
    let closest = a * 2.0 * (std::f64::consts::PI * (8.0 * g - 5.0)).abs().sin();
    let resolved = m.period_floor + opts.classify.rel_tol * r.classification.numbers.span;
    assert!(closest > 1.5 * resolved, "{closest} vs {resolved}");
    assert!(
        !matches!(r.classification.verdict, Motion::Period(_)),
        "{:?}",
        r.classification
    );
    // unfiltered, the same modulation lies under the floor: the report shows it
    let u = analyze_input(
        &x,
        &y,
        FS,
        REV,
        &AnalysisExtras::default(),
        &AnalyzeOptions::measured(),
    )
    .unwrap();
    assert!(u.measured.unwrap().period_floor > closest);
}

#[test]
fn the_noise_estimate_and_the_band_agree_with_the_noise_put_in() {
    let (x, y) = record(&|_| 0.0, 3);
    let mut opts = AnalyzeOptions::measured();
    let a = analyze_input(&x, &y, FS, REV, &AnalysisExtras::default(), &opts).unwrap();
    let m = a.measured.as_ref().unwrap();
    let s = m.noise_std.unwrap();
    assert!((s / SIGMA - 1.0).abs() < 0.05, "σ̂ = {s}");
    assert_eq!(m.section_noise_std, s);
    // band 0–10X: B = 10 f_rev + 3/8 of the 1-order raised-cosine edge
    opts.measured.as_mut().unwrap().band_orders = Some([0.0, 10.0]);
    let b = analyze_input(&x, &y, FS, REV, &AnalysisExtras::default(), &opts).unwrap();
    let mb = b.measured.as_ref().unwrap();
    let share = ((10.0 + 0.375) * REV / (FS / 2.0)).sqrt();
    let want = mb.noise_std.unwrap() * share;
    assert!(
        (mb.section_noise_std / want - 1.0).abs() < 2e-3,
        "{} vs {want}",
        mb.section_noise_std
    );
    assert_eq!(b.classification.verdict, Motion::Period(1));
    // the band keeps the 1X line: 1 to the Hann window's 1 % accuracy
    let one = b.y.orders.lines.iter().find(|l| l.label == "1X").unwrap();
    assert!((one.amplitude - 1.0).abs() < 0.01, "1X = {}", one.amplitude);
    // and two revolutions are dropped at each end
    let trim = (2.0 * FS / REV).ceil() as usize;
    assert_eq!((b.record_start, b.record_end), (trim, x.len() - trim));
}
