//! Waveform peak measures and orbit shape, against closed forms.

use rotordyn_signals::orbit::{fit_ellipse, orbit_shape};
use rotordyn_signals::waveform::{local_maxima, peak_measures, WaveformOptions};
use std::f64::consts::{PI, TAU};

/// Period-2 "alternating high and low peaks": y = cos θ + 0.3 cos(θ/2) has one
/// maximum per revolution, alternately near 1.3 and 0.7 (the θ/2 term changes sign
/// each revolution). Closed form: heights alternate between h_hi and h_lo, so
/// pair_ratio = h_lo/h_hi, alternation_index = 1, distinct_levels = 2, and
/// mean_successive_change = (|h_lo/h_hi − 1| + |h_hi/h_lo − 1|)/2 to round-off of
/// the peak location (≤ 1e-3 with 400 samples per revolution: the maxima are sampled
/// within half a step, error ∝ step², ≈ 1e-5 of the height).
#[test]
fn alternating_peaks_period_two() {
    let spr = 400;
    let y: Vec<f64> = (0..spr * 40)
        .map(|i| {
            let th = TAU * i as f64 / spr as f64;
            th.cos() + 0.3 * (th / 2.0).cos()
        })
        .collect();
    let m = peak_measures(&y, &WaveformOptions::default()).unwrap();
    assert_eq!(m.distinct_levels, 2, "{m:?}");
    assert!((m.alternation_index.unwrap() - 1.0).abs() < 1e-12);
    // exact peak heights by dense maximisation of the closed form around θ = 0 and 2π
    let f = |th: f64| th.cos() + 0.3 * (th / 2.0).cos();
    let peak = |c: f64| {
        (-2000..=2000)
            .map(|k| f(c + k as f64 * 1e-5))
            .fold(f64::MIN, f64::max)
    };
    let (h_hi, h_lo) = (peak(0.0) - m.mean, peak(TAU) - m.mean);
    assert!((m.pair_ratio.unwrap() - h_lo / h_hi).abs() < 1e-3);
    let msc = 0.5 * ((h_lo / h_hi - 1.0).abs() + (h_hi / h_lo - 1.0).abs());
    assert!((m.mean_successive_change.unwrap() - msc).abs() < 1e-3);
    assert_eq!(m.n_peaks, 40 - 1); // first sample (θ=0) is an end point, not a peak
}

/// Period-1 pure cosine: equal peaks, one level, no alternation.
#[test]
fn equal_peaks_period_one() {
    let y: Vec<f64> = (0..10_000)
        .map(|i| (TAU * i as f64 / 100.0 + 0.3).cos())
        .collect();
    let m = peak_measures(&y, &WaveformOptions::default()).unwrap();
    assert_eq!(m.distinct_levels, 1);
    assert!(m.mean_successive_change.unwrap() < 1e-9);
    assert_eq!(m.alternation_index.unwrap(), 0.0);
    assert_eq!(
        local_maxima(&[0.0, 1.0, 1.0, 1.0, 0.0, 2.0, 0.5], 0.0),
        vec![2, 5]
    );
}

/// Ellipse: the fit returns the closed-form axes, centre and angle to 1e-9 and a
/// residual at round-off (< 1e-10). Clipped ellipse (y limited at 0.8 b): the residual
/// rises above 1e-2, and the y-top dwell ratio matches its closed form: the fraction of
/// time with y ≥ 0.8b − 0.01·1.8b, i.e. sin θ ≥ 0.782, is (π − 2 asin 0.782)/(2π),
/// divided by acos(0.98)/π; the ellipse's own ratio is 1 (to the sampling, 1 %).
#[test]
fn orbit_ellipse_vs_clipped() {
    let (a, b, ang, cx, cy) = (3.0, 1.2, 0.4f64, 0.5, -0.2);
    let n = 20_000;
    let pts: Vec<(f64, f64)> = (0..n)
        .map(|i| {
            let t = TAU * i as f64 / n as f64;
            let (u, v) = (a * t.cos(), b * t.sin());
            (
                cx + u * ang.cos() - v * ang.sin(),
                cy + u * ang.sin() + v * ang.cos(),
            )
        })
        .collect();
    let (x, y): (Vec<f64>, Vec<f64>) = pts.iter().cloned().unzip();
    let e = fit_ellipse(&x, &y).unwrap().unwrap();
    assert!(
        (e.semi_major - a).abs() < 1e-9 && (e.semi_minor - b).abs() < 1e-9,
        "{e:?}"
    );
    assert!((e.center[0] - cx).abs() < 1e-9 && (e.center[1] - cy).abs() < 1e-9);
    assert!((e.angle_rad - ang).abs() < 1e-9);
    assert!(e.relative_residual < 1e-10);
    let s = orbit_shape(&x, &y, 0.01).unwrap();
    assert!(s.clipping_index < 1.05 && s.clipping_index > 0.95, "{s:?}");

    // axis-aligned ellipse with y clipped at 0.8 b (a pedestal stop)
    let xc: Vec<f64> = (0..n)
        .map(|i| a * (TAU * i as f64 / n as f64).cos())
        .collect();
    let yc: Vec<f64> = (0..n)
        .map(|i| (b * (TAU * i as f64 / n as f64).sin()).min(0.8 * b))
        .collect();
    let s = orbit_shape(&xc, &yc, 0.01).unwrap();
    let res = s
        .ellipse
        .as_ref()
        .map(|e| e.relative_residual)
        .unwrap_or(f64::INFINITY);
    assert!(res > 1e-2, "clipped residual {res}");
    let lo: f64 = 0.8 - 0.01 * 1.8;
    let expected = (PI - 2.0 * lo.asin()) / TAU / ((1.0f64 - 0.02).acos() / PI);
    assert!(
        (s.y_top_dwell_ratio - expected).abs() < 0.01 * expected,
        "{} vs {expected}",
        s.y_top_dwell_ratio
    );
    assert!(s.clipping_index > 3.0);
}
