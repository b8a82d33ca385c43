//! Critical speeds from a Campbell diagram's own tracks (issue 20): the
//! crossings ω_d(Ω) = kΩ bracketed between the diagram's speeds and refined
//! with Brent must be the crossings the full search (`critical_speeds`, a
//! tracking of its own over 81 grid speeds) finds.
//!
//! References: (a) `critical_speeds` over the same range — same number of
//! crossings, each within 1e-8 relative in speed and frequency (both refine
//! to 1e-10 from different brackets) with the same whirl; (b) for the paper
//! preset, the first damped 1X pair from the ROSS reference tracks
//! (`paper_rotor_modal_n4.json`, interpolated as in `models.rs`, 1e-4: the
//! preset's pedestal softens one bearing by 2e-4); (c) the tracks are those
//! of `campbell`, bit for bit.

mod common;
use common::reference_json;
use rotordyn_linear::*;
use std::f64::consts::PI;

fn rpm(r: f64) -> f64 {
    r * PI / 30.0
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn assert_same(label: &str, got: &[CriticalSpeed], want: &[CriticalSpeed]) {
    let show = |l: &[CriticalSpeed]| -> Vec<String> {
        l.iter()
            .map(|c| format!("{:.3} rpm {:?}", c.speed_rpm, c.whirl))
            .collect()
    };
    println!("{label}: markers {:?}", show(got));
    println!("{label}: search  {:?}", show(want));
    assert_eq!(
        got.len(),
        want.len(),
        "{label}: {:?} vs {:?}",
        show(got),
        show(want)
    );
    assert!(!got.is_empty(), "{label}: no crossing in range");
    for (g, w) in got.iter().zip(want) {
        assert!(
            rel(g.speed_rad_s, w.speed_rad_s) < 1e-8,
            "{label}: {} vs {} rad/s",
            g.speed_rad_s,
            w.speed_rad_s
        );
        assert!(
            rel(g.frequency_hz, w.frequency_hz) < 1e-8,
            "{label}: {} vs {} Hz",
            g.frequency_hz,
            w.frequency_hz
        );
        assert_eq!(g.whirl, w.whirl, "{label}: at {} rpm", w.speed_rpm);
        assert!(
            g.residual_rel <= MAX_RESIDUAL,
            "{label}: {}",
            g.residual_rel
        );
    }
}

/// The paper preset, 0–10000 rpm in 100 steps, 8 tracks (the `campbell`
/// command's defaults), closed linearisation.
#[test]
fn paper_markers_equal_the_full_search() {
    let text = rotordyn_model::presets::toml("paper").unwrap();
    let model = rotordyn_model::Model::from_toml_str(text, "paper").unwrap();
    let sys = rotordyn_fe::assemble(&model).unwrap();
    let speeds: Vec<f64> = (0..=100).map(|i| rpm(100.0 * i as f64)).collect();
    let lin = Linearization::Closed;
    let (camp, markers) = campbell_with_criticals(&sys, &speeds, 8, lin, 1.0).unwrap();
    assert_eq!(camp, campbell(&sys, &speeds, 8, lin).unwrap());
    let full = critical_speeds(&sys, (0.0, rpm(10000.0)), lin, 1).unwrap();
    assert_same("paper 1X", &markers, &full.damped);

    let Some(r) = reference_json("paper_rotor_modal_n4.json") else {
        return;
    };
    // ROSS's first damped pair: f(n) = f0 + (f1 − f0)·n/4500, crossing f = n/60.
    let modes = |speed: &str| {
        r["cases"]["n4_damped"][speed]["modes"]
            .as_array()
            .unwrap()
            .clone()
    };
    let (m0, m1) = (modes("0rpm"), modes("4500rpm"));
    let mut want: Vec<f64> = (0..2)
        .map(|i| {
            let f0 = m0[i]["wd_hz"].as_f64().unwrap();
            let f1 = m1[i]["wd_hz"].as_f64().unwrap();
            f0 / (1.0 / 60.0 - (f1 - f0) / 4500.0)
        })
        .collect();
    want.sort_by(f64::total_cmp);
    for (w, c) in want.iter().zip(&markers) {
        println!("paper marker {:.2} rpm vs ROSS {w:.2} rpm", c.speed_rpm);
        assert!(rel(c.speed_rpm, *w) < 1e-4, "{} vs {w} rpm", c.speed_rpm);
    }
}

/// ROSS's example rotor (anisotropic, undamped bearings; the model the
/// Campbell tracking tests use), 0–1000 rad/s in 20 rad/s steps, 1X and 2X.
#[test]
fn ross_example_markers_equal_the_full_search() {
    let t = include_str!("data/ross_example.toml");
    let m = rotordyn_model::Model::from_toml_str(t, "ross example").unwrap();
    let sys = rotordyn_fe::assemble(&m).unwrap();
    let speeds: Vec<f64> = (0..=50).map(|i| 20.0 * i as f64).collect();
    let lin = Linearization::Closed;
    for k in [1u32, 2] {
        let (_, markers) = campbell_with_criticals(&sys, &speeds, 8, lin, f64::from(k)).unwrap();
        let full = critical_speeds(&sys, (0.0, 1000.0), lin, k).unwrap();
        assert_same(&format!("ross example {k}X"), &markers, &full.damped);
    }
}

/// A harmonic that is not a positive finite number is refused.
#[test]
fn bad_harmonic_is_refused() {
    let text = rotordyn_model::presets::toml("paper").unwrap();
    let model = rotordyn_model::Model::from_toml_str(text, "paper").unwrap();
    let sys = rotordyn_fe::assemble(&model).unwrap();
    for k in [0.0, -1.0, f64::NAN] {
        let e =
            campbell_with_criticals(&sys, &[0.0, 100.0], 2, Linearization::Closed, k).unwrap_err();
        assert!(e.to_string().contains("harmonic"), "{e}");
    }
}
