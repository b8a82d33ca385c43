//! Daubechies filters against `reference/wavelet/daubechies.json` (independent
//! mpmath computation at 160 digits, README §1.2) and against the crate's own
//! second algorithm (f64 cepstral factorisation, README §1.3).

mod common;

use rotordyn_wavelet::{
    daubechies_computed, daubechies_table, orthonormality_error, vanishing_moment_error, Wavelet,
    MAX_COMPUTED_ORDER,
};

/// Embedded table == reference `f64` for every tap of db1..db45: exact equality
/// (both are the correctly rounded exact values; README "Suggested tolerances").
#[test]
fn table_equals_reference_exactly() {
    let Some(json) = common::load("daubechies.json") else {
        return;
    };
    let mut taps = 0;
    for n in 1..=45usize {
        let entry = &json[n.to_string()];
        let expected = common::floats(&entry["f64"]);
        let table = daubechies_table(n).unwrap();
        assert_eq!(table.len(), 2 * n);
        assert_eq!(table, expected.as_slice(), "db{n}");
        // The decimal strings (25 digits) must round to the same doubles too.
        let from_str: Vec<f64> = entry["dec_str"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap().parse::<f64>().unwrap())
            .collect();
        assert_eq!(table, from_str.as_slice(), "db{n} dec_str");
        taps += table.len();
    }
    assert_eq!(taps, 2070);
}

/// Cepstral f64 construction vs the exact table: ≤ 1e-13 per tap (README §1.3
/// reports 8e-15 worst for an independent Rust implementation; 1e-13 is the
/// README's suggested test bound).
#[test]
fn computed_matches_table() {
    let mut worst = 0.0f64;
    for n in 1..=45 {
        let c = daubechies_computed(n).unwrap();
        let t = daubechies_table(n).unwrap();
        let e = c
            .iter()
            .zip(t)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        assert!(e <= 1e-13, "db{n}: {e:e}");
        worst = worst.max(e);
    }
    eprintln!("computed vs table, worst over db1..db45: {worst:e}");
}

/// Orthonormality ≤ 1e-13, Σh = √2 (to 1e-14, i.e. ~45 ulp accumulated over 90
/// taps), scaled vanishing moments ≤ 1e-13 — for the table and for the computed
/// filters (README §1.3 test list).
#[test]
fn orthonormality_sum_and_moments() {
    let mut worst = [0.0f64; 3];
    for n in 1..=45 {
        for (what, h) in [
            ("table", daubechies_table(n).unwrap().to_vec()),
            ("computed", daubechies_computed(n).unwrap()),
        ] {
            let o = orthonormality_error(&h);
            let v = vanishing_moment_error(&h, n);
            let s = h.iter().sum::<f64>() - std::f64::consts::SQRT_2;
            assert!(o <= 1e-13, "{what} db{n}: orthonormality {o:e}");
            assert!(v <= 1e-13, "{what} db{n}: moments {v:e}");
            assert!(s.abs() <= 1e-14, "{what} db{n}: sum {s:e}");
            if what == "computed" {
                worst = [worst[0].max(o), worst[1].max(v), worst[2].max(s.abs())];
            }
        }
    }
    eprintln!(
        "computed db1..db45 worst: orthonormality {:e}, moments {:e}, sum {:e}",
        worst[0], worst[1], worst[2]
    );
}

/// The f64 fallback beyond the table (db46..db96) has no outside reference; it is
/// checked by the properties that define dbN uniquely (orthonormality, N
/// vanishing moments, length 2N, minimum phase ⇒ largest tap near the front).
/// Tolerance 1e-13, as for db1..db45 (measured ~1.2e-14 up to db96).
#[test]
fn fallback_beyond_table() {
    for n in [46, 50, 64, 80, MAX_COMPUTED_ORDER] {
        let w = Wavelet::from_name(&format!("db{n}")).unwrap();
        let h = &w.rec_lo;
        assert_eq!(h.len(), 2 * n);
        let o = orthonormality_error(h);
        let v = vanishing_moment_error(h, n);
        assert!(o <= 1e-13 && v <= 1e-13, "db{n}: orth {o:e} vm {v:e}");
        eprintln!("fallback db{n}: orthonormality {o:e}, moments {v:e}");
        let peak = h
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap()
            .0;
        assert!(
            peak < n / 2,
            "db{n}: minimum phase puts the peak early, got {peak}"
        );
    }
}

/// pywt's filter-bank relations for db44 (README §3): dec_lo = reverse(rec_lo),
/// rec_hi[n] = (−1)ⁿ rec_lo[L−1−n], dec_hi = reverse(rec_hi); and the high-pass
/// has zero sum (N = 44 zeros at ω = π of the low-pass ⇒ zero at ω = 0 of the high-pass).
#[test]
fn db44_filter_bank() {
    let w = Wavelet::from_name("db44").unwrap();
    let l = 88;
    for n in 0..l {
        assert_eq!(w.dec_lo[n], w.rec_lo[l - 1 - n]);
        let s = if n % 2 == 0 { 1.0 } else { -1.0 };
        assert_eq!(w.rec_hi[n], s * w.rec_lo[l - 1 - n]);
        assert_eq!(w.dec_hi[n], w.rec_hi[l - 1 - n]);
    }
    assert!(w.rec_hi.iter().sum::<f64>().abs() < 1e-15);
}
