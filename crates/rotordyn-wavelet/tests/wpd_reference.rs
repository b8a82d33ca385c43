//! Wavelet packet decomposition against `reference/wavelet/wpd_cases.json`
//! (PyWavelets 1.8.0, agreeing with a literal port of MATLAB dwt.m/wextend.m to
//! 7e-15; README §2–3). Tolerances from the README: coefficients ≤ 1e-12·max|x|,
//! ratios ≤ 1e-12 absolute.

mod common;

use rotordyn_wavelet::{
    band_energies, dwt, wavelet_packet_leaves, BandOrder, ExtensionMode, Wavelet,
};
use serde_json::Value;

fn signal(json: &Value, name: &str) -> Vec<f64> {
    common::floats(&json["signals"][name]["x"])
}

fn mode(name: &str) -> ExtensionMode {
    name.parse().expect("mode name")
}

/// Level-1 a/d and all 16 level-4 natural nodes for the 6 stored cases
/// (rotor × {db4, db44} × {sym, per}, odd3001 × db10 × {sym, per}).
#[test]
fn coefficients_match() {
    let Some(json) = common::load("wpd_cases.json") else {
        return;
    };
    let cases = json["coefficients"].as_array().unwrap();
    assert_eq!(cases.len(), 6);
    let mut worst = 0.0f64;
    for c in cases {
        let name = c["signal"].as_str().unwrap();
        let x = signal(&json, name);
        let w = Wavelet::from_name(c["wavelet"].as_str().unwrap()).unwrap();
        let m = mode(c["mode"].as_str().unwrap());
        let tol = 1e-12 * x.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        let (a, d) = dwt(&x, &w, m).unwrap();
        let ea = common::floats(&c["level1"]["a"]);
        let ed = common::floats(&c["level1"]["d"]);
        let e1 = common::max_abs_diff(&a, &ea).max(common::max_abs_diff(&d, &ed));
        assert!(e1 <= tol, "{name} {} {m}: level 1 {e1:e}", w.name);
        let leaves = wavelet_packet_leaves(&x, &w, 4, m).unwrap();
        let expected = c["level4_natural"].as_array().unwrap();
        let paths = c["level4_natural_paths"].as_array().unwrap();
        assert_eq!(leaves.len(), 16);
        for (p, (node, exp)) in leaves.iter().zip(expected).enumerate() {
            let e = common::max_abs_diff(node, &common::floats(exp));
            assert!(e <= tol, "{name} {} {m}: node {} {e:e}", w.name, paths[p]);
            worst = worst.max(e / tol * 1e-12);
        }
        worst = worst.max(e1 / tol * 1e-12);
    }
    eprintln!("worst coefficient error / max|x|: {worst:e}");
}

/// All 80 cases: ratios in frequency and natural order (≤ 1e-12 absolute),
/// node lengths per level (exact), energies and total coefficient energy
/// (relative 1e-12), band metadata (index, natural index via Gray code, edges).
#[test]
fn ratios_all_cases() {
    let Some(json) = common::load("wpd_cases.json") else {
        return;
    };
    let cases = json["cases"].as_array().unwrap();
    assert_eq!(cases.len(), 80);
    let mut worst = 0.0f64;
    for c in cases {
        let name = c["signal"].as_str().unwrap();
        let x = signal(&json, name);
        let fs = json["signals"][name]["fs_hz"].as_f64().unwrap();
        let w = Wavelet::from_name(c["wavelet"].as_str().unwrap()).unwrap();
        let m = mode(c["mode"].as_str().unwrap());
        let tag = format!("{name} {} {m}", w.name);

        let freq = band_energies(&x, &w, 4, m, fs, BandOrder::Frequency).unwrap();
        let nat = band_energies(&x, &w, 4, m, fs, BandOrder::Natural).unwrap();
        let ef = common::max_abs_diff(&freq.ratios(), &common::floats(&c["ratios_freq"]));
        let en = common::max_abs_diff(&nat.ratios(), &common::floats(&c["ratios_natural"]));
        assert!(ef <= 1e-12 && en <= 1e-12, "{tag}: ratios {ef:e} / {en:e}");
        // MATLAB wenergy = 100·ratio in natural order, from the frequency-ordered result.
        let pct: Vec<f64> = common::floats(&c["ratios_natural"])
            .iter()
            .map(|r| 100.0 * r)
            .collect();
        let ew = common::max_abs_diff(&freq.wenergy_percent(), &pct);
        assert!(ew <= 1e-10, "{tag}: wenergy {ew:e}");
        worst = worst.max(ef).max(en);

        let total = c["total_energy_coeffs"].as_f64().unwrap();
        assert!(
            (freq.total_energy / total - 1.0).abs() <= 1e-12,
            "{tag}: total energy"
        );
        let sig = c["signal_energy"].as_f64().unwrap();
        assert!(
            (freq.signal_energy / sig - 1.0).abs() <= 1e-12,
            "{tag}: signal energy"
        );
        for (b, e) in freq.bands.iter().zip(common::floats(&c["energies_freq"])) {
            assert!(
                (b.energy - e).abs() <= 1e-12 * total,
                "{tag}: energy band {}",
                b.index
            );
        }
        for (f, b) in freq.bands.iter().enumerate() {
            assert_eq!(b.index, f + 1);
            assert_eq!(b.natural_index, f ^ (f >> 1));
            assert_eq!(
                (b.f_lo_hz, b.f_hi_hz),
                (32.0 * f as f64, 32.0 * (f + 1) as f64)
            );
        }
        for (p, b) in nat.bands.iter().enumerate() {
            assert_eq!(b.natural_index, p);
        }

        let lengths: Vec<usize> = c["level_lengths"]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_u64().unwrap() as usize)
            .collect();
        for (level, &len) in lengths.iter().enumerate().skip(1) {
            let leaves = wavelet_packet_leaves(&x, &w, level, m).unwrap();
            assert!(
                leaves.iter().all(|l| l.len() == len),
                "{tag}: length at level {level}"
            );
        }
    }
    eprintln!("worst |Δratio| over 80 cases × 2 orders: {worst:e}");
}

/// Parseval for periodization (an orthogonal transform for n divisible by 2^4):
/// Σ band energies = Σ x² to 1e-12 relative (README §3 suggested tolerance), on
/// every 4096-sample reference signal and all four wavelets.
#[test]
fn parseval_periodization() {
    let Some(json) = common::load("wpd_cases.json") else {
        return;
    };
    for (name, s) in json["signals"].as_object().unwrap() {
        let x = common::floats(&s["x"]);
        if x.len() % 16 != 0 {
            continue;
        }
        let sig: f64 = x.iter().map(|v| v * v).sum();
        for wn in ["db4", "db10", "db38", "db44"] {
            let w = Wavelet::from_name(wn).unwrap();
            let be = band_energies(
                &x,
                &w,
                4,
                ExtensionMode::Periodization,
                1024.0,
                BandOrder::Frequency,
            )
            .unwrap();
            assert!((be.total_energy / sig - 1.0).abs() <= 1e-12, "{name} {wn}");
        }
    }
}

/// The paper's reading (README §2.4): the rotor signal (75/150/225 Hz) with db44
/// and periodization puts ≈ 0.749 in band 3 (64–96 Hz, 1X) and ≈ 0.186 in band 5
/// (128–160 Hz, 2X). Independent of the ratio test above only in that it uses the
/// 2X helper; tolerance 5e-4 = the README's 3-digit rounding.
#[test]
fn rotor_two_x_band() {
    let Some(json) = common::load("wpd_cases.json") else {
        return;
    };
    let x = signal(&json, "rotor_1x2x3x_75Hz_noise");
    let w = Wavelet::from_name("db44").unwrap();
    let be = band_energies(
        &x,
        &w,
        4,
        ExtensionMode::Periodization,
        1024.0,
        BandOrder::Natural,
    )
    .unwrap();
    let b = rotordyn_wavelet::two_x_band(&be, 75.0 * 60.0).unwrap();
    assert_eq!(b.frequency_hz, 150.0);
    assert_eq!(b.band.index, 5);
    assert!((b.band.ratio - 0.186).abs() < 5e-4, "{}", b.band.ratio);
    let one_x = rotordyn_wavelet::harmonic_band(&be, 4500.0, 1.0).unwrap();
    assert_eq!(one_x.band.index, 3);
    assert!((one_x.band.ratio - 0.749).abs() < 5e-4);
}
