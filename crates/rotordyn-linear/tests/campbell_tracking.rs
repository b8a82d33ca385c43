//! Campbell tracking by shape and frequency continuity with step refinement
//! (issue 17, item 2).
//!
//! ROSS's example rotor (`ross.rotor_example()`: 6 Timoshenko elements of
//! 0.25 m, d = 50 mm, steel E = 211 GPa, G = 81.2 GPa, ρ = 7810; disks of
//! 280 mm at 0.5 and 1.0 m, bore 50 mm, width 70 mm; bearings kxx = 1e6,
//! kyy = 0.8e6 N/m at both ends, undamped). At 0–1000 rad/s in steps of
//! 20 rad/s, tracks 8–11 (2042.4, 2053.9, 2604.8, 2609.7 rad/s at rest) used
//! to jump at the first step to ~19,036 rad/s (MAC 0.78–0.80).
//!
//! References: (a) `modal` at the same speeds — every tracked value must be
//! one of its frequencies, each used once (same solver: 1e-12); (b) tracking
//! at a 1 rad/s step (0.05 rad/s below 10 rad/s), where consecutive shapes differ so little that every MAC
//! is ≥ 0.99 (asserted), i.e. shape alone identifies the continuation; the
//! 20 rad/s tracks must equal those at the common speeds.

mod common;
use common::*;
use rotordyn_fe::{Direction, DofMap, TabulatedBearing};
use rotordyn_linear::*;
use std::f64::consts::PI;

fn ross_example() -> rotordyn_fe::RotorSystem {
    let t = include_str!("data/ross_example.toml");
    let m = rotordyn_model::Model::from_toml_str(t, "ross example").unwrap();
    rotordyn_fe::assemble(&m).unwrap()
}

fn rad(hz: f64) -> f64 {
    hz * 2.0 * PI
}

#[test]
fn ross_example_tracks_follow_their_modes() {
    let sys = ross_example();
    let n = 12;
    let coarse: Vec<f64> = (0..=50).map(|i| 20.0 * i as f64).collect();
    // 1 rad/s, and 0.05 rad/s below 10 rad/s, where the near-coincident x and
    // y modes mix fastest (MAC 0.979 over the first 1 rad/s step).
    let fine: Vec<f64> = (0..200)
        .map(|i| 0.05 * i as f64)
        .chain((10..=1000).map(|i| i as f64))
        .collect();
    let c = campbell(&sys, &coarse, n, Linearization::Closed).unwrap();
    let f = campbell(&sys, &fine, n, Linearization::Closed).unwrap();
    assert!(c.warnings.is_empty(), "{:?}", c.warnings);
    assert!(f.warnings.is_empty(), "{:?}", f.warnings);
    let fine_min = f
        .tracks
        .iter()
        .flat_map(|t| t.mac.iter().copied())
        .fold(1.0, f64::min);
    println!("1 rad/s step: worst MAC {fine_min:.4}");
    assert!(
        fine_min >= 0.99,
        "fine reference not unambiguous: MAC {fine_min}"
    );

    // The numbers: at 20 rad/s tracks 8–11 continue to 2036.1, 2060.3,
    // 2592.4, 2622.2 rad/s (what `modal` gives).
    let at20: Vec<f64> = (8..12)
        .map(|t| rad(c.tracks[t].frequencies_hz[1]))
        .collect();
    for (got, want) in at20.iter().zip([2036.1, 2060.3, 2592.4, 2622.2]) {
        assert!(
            (got - want).abs() < 0.05,
            "{got} vs {want} rad/s ({at20:?})"
        );
    }
    let mut worst_mac: f64 = 1.0;
    for (k, &w) in coarse.iter().enumerate() {
        // (a) one-to-one with the modal frequencies at that speed.
        let m = modal(&sys, w, Linearization::Closed).unwrap();
        let mut used = vec![false; m.modes.len()];
        for t in &c.tracks {
            let fk = t.frequencies_hz[k];
            let j = m
                .modes
                .iter()
                .position(|md| rel(md.wd_hz, fk) < 1e-12)
                .unwrap_or_else(|| panic!("track {} at {w} rad/s: {fk} Hz not a mode", t.id));
            assert!(!used[j], "two tracks on mode {j} at {w} rad/s");
            used[j] = true;
            worst_mac = worst_mac.min(t.mac[k]);
        }
        // (b) equal to the fine-step tracks.
        for (tc, tf) in c.tracks.iter().zip(&f.tracks) {
            let kf = fine.iter().position(|&x| x == w).unwrap();
            let (a, b) = (tc.frequencies_hz[k], tf.frequencies_hz[kf]);
            assert!(
                rel(a, b) < 1e-12,
                "track {} at {w} rad/s: {a} vs fine {b} Hz",
                tc.id
            );
            assert_eq!(tc.whirl[k], tf.whirl[kf], "track {} whirl at {w}", tc.id);
        }
    }
    println!("20 rad/s step: worst recorded MAC {worst_mac:.4}");
    assert!(worst_mac >= MAC_REFINE);
}

/// A track whose mode turns overdamped is reported, not silently continued.
/// Jeffcott mass m = 10 kg on a tabulated isotropic bearing, k = 5e5 N/m,
/// c(Ω) rising linearly from 0 to 1.6·c_crit at 1000 rad/s (c_crit = 2√(km)):
/// ζ(Ω) = 1.6·Ω/1000, so both modes leave the oscillatory list at ζ = 0.9
/// (OVERDAMPED_ZETA), Ω = 562.5 rad/s. Before that the tracks follow the closed
/// form ω_d = ωn√(1 − ζ²) (1e-10 relative).
#[test]
fn vanishing_mode_is_warned() {
    let (m, k): (f64, f64) = (10.0, 5e5);
    let c_end = 1.6 * 2.0 * (k * m).sqrt();
    let mut map = DofMap::new();
    let ix = push_node(&mut map, 1, &[Direction::X, Direction::Y]);
    let mut s = blank(map);
    s.m[(0, 0)] = m;
    s.m[(1, 1)] = m;
    s.tabulated.push(TabulatedBearing {
        dof_x: ix[0],
        dof_y: ix[1],
        outer: None,
        speeds_rad_s: vec![0.0, 1000.0],
        k: vec![[k, 0.0, 0.0, k], [k, 0.0, 0.0, k]],
        c: vec![[0.0; 4], [c_end, 0.0, 0.0, c_end]],
    });
    let speeds: Vec<f64> = (0..=10).map(|i| 100.0 * i as f64).collect();
    let res = campbell(&s, &speeds, 2, Linearization::Closed).unwrap();
    println!("{:?}", res.warnings);
    assert_eq!(res.warnings.len(), 2, "{:?}", res.warnings);
    for (t, w) in res.warnings.iter().enumerate() {
        assert!(
            w.starts_with(&format!("track {t} ends between 500 and 600")),
            "{w}"
        );
    }
    let wn = (k / m).sqrt();
    for (i, &w) in speeds.iter().enumerate().take(6) {
        let zeta = 1.6 * w / 1000.0;
        let wd = wn * (1.0 - zeta * zeta).sqrt();
        for t in &res.tracks {
            assert!(rel(rad(t.frequencies_hz[i]), wd) < 1e-10, "Ω = {w}");
        }
    }
}
