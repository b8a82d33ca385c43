//! VALIDATION.md S1 — FFT amplitude; and the order table on coherent synthetic data.

use rotordyn_signals::spectrum::{amplitude_spectrum, order_table, standard_orders, Order, Window};
use std::f64::consts::{PI, TAU};

/// S1: A cos(2π f0 t + φ), integer number of periods, rectangular window: amplitude to
/// 1e-12 (relative), phase to 1e-10 rad. Reference: the closed form (A, φ); FFT
/// round-off is ≈ 1e-15·log N.
#[test]
fn s1_coherent_rectangular_amplitude_and_phase() {
    let fs = 1000.0;
    let n = 4000; // 4 s
    for &(a, f0, phi) in &[(1.0, 12.5, 0.3), (3.7e-5, 75.0, -2.1), (0.25, 0.25, 3.0)] {
        let x: Vec<f64> = (0..n)
            .map(|i| a * (TAU * f0 * i as f64 / fs + phi).cos())
            .collect();
        let s = amplitude_spectrum(&x, fs, 75.0, Window::Rectangular).unwrap();
        let k = (f0 * n as f64 / fs).round() as usize;
        assert!((s.freq_hz[k] - f0).abs() < 1e-12);
        assert!(
            (s.amplitude[k] - a).abs() <= 1e-12 * a,
            "A={a} got {}",
            s.amplitude[k]
        );
        assert!(
            (s.phase_rad[k] - phi).abs() <= 1e-10,
            "phi={phi} got {}",
            s.phase_rad[k]
        );
        // every other bin is round-off
        let leak = s
            .amplitude
            .iter()
            .enumerate()
            .filter(|(i, _)| *i != k)
            .map(|(_, v)| *v)
            .fold(0.0, f64::max);
        assert!(leak <= 1e-12 * a);
    }
}

/// S1: Hann window with amplitude correction on a non-coherent tone: 1 %. The order
/// table's interpolated peak must also meet it, and the raw bin maximum of the Hann
/// window must not be better than its worst-case scalloping loss allows (≤ 15.2 %).
#[test]
fn s1_hann_non_coherent_within_one_percent() {
    let fs = 1000.0;
    let n = 3000;
    let rev = 10.0;
    for &f0 in &[10.37, 23.5, 47.91] {
        let a = 2.0;
        let x: Vec<f64> = (0..n)
            .map(|i| a * (TAU * f0 * i as f64 / fs + 0.7).cos())
            .collect();
        let s = amplitude_spectrum(&x, fs, rev, Window::Hann).unwrap();
        let peak = s.amplitude.iter().cloned().fold(0.0, f64::max);
        assert!(
            peak <= a * 1.01 && peak >= a * (1.0 - 0.152),
            "bin max {peak}"
        );
        let ord = Order::new((f0 * 100.0).round() as u32, 1000); // f0/rev as k/m
        let t = order_table(&x, fs, rev, &[ord], Window::Hann).unwrap();
        let l = &t.lines[0];
        assert!(
            (l.amplitude - a).abs() <= 0.01 * a,
            "f0={f0}: {}",
            l.amplitude
        );
        // flat-top bin maximum: ≤ 0.01 dB scalloping → 0.2 % bound
        let sf = amplitude_spectrum(&x, fs, rev, Window::FlatTop).unwrap();
        let pf = sf.amplitude.iter().cloned().fold(0.0, f64::max);
        assert!((pf - a).abs() <= 0.002 * a, "flat-top {pf}");
    }
}

/// Order table on coherent data: every order's amplitude within 1e-9 (brief) and
/// phase within 1e-9 rad of the synthesis, 24 revolutions (multiple of 2, 3, 4).
#[test]
fn order_table_coherent_exact() {
    let spr = 64usize;
    let rev = 50.0;
    let fs = rev * spr as f64;
    let n = 24 * spr;
    let comps = [
        (1.0, 1.0, 0.1),
        (2.0, 0.3, -0.5),
        (3.0, 0.05, 1.2),
        (0.5, 0.4, 2.0),
        (1.0 / 3.0, 0.2, -1.0),
        (0.25, 0.1, 0.0),
    ];
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 / fs;
            comps
                .iter()
                .map(|(o, a, p)| a * (TAU * o * rev * t + p).cos())
                .sum()
        })
        .collect();
    let t = order_table(&x, fs, rev, &standard_orders(), Window::Rectangular).unwrap();
    assert_eq!(t.lines.len(), 6);
    for ((o, a, p), l) in comps.iter().zip(&t.lines) {
        assert!((l.order.value() - o).abs() < 1e-15);
        assert!(
            (l.amplitude - a).abs() <= 1e-9,
            "{}: {} vs {a}",
            l.label,
            l.amplitude
        );
        let dp = (l.phase_rad - p + PI).rem_euclid(TAU) - PI;
        assert!(
            dp.abs() <= 1e-9,
            "{}: phase {} vs {p}",
            l.label,
            l.phase_rad
        );
    }
    assert_eq!(t.lines[3].label, "1/2X");
}

/// Decimation keeps the largest line of each group (the 1X line survives).
#[test]
fn decimation_preserves_peaks() {
    let fs = 1024.0;
    let n = 8192;
    let x: Vec<f64> = (0..n)
        .map(|i| (TAU * 100.0 * i as f64 / fs).cos())
        .collect();
    let s = amplitude_spectrum(&x, fs, 100.0, Window::Rectangular).unwrap();
    let d = s.decimated(Some(4.0), 100);
    assert!(d.amplitude.len() <= 100);
    let m = d.amplitude.iter().cloned().fold(0.0, f64::max);
    assert!((m - 1.0).abs() < 1e-12);
    assert!(d.order.iter().all(|&o| o <= 4.0));
}
