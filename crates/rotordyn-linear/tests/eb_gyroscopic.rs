//! Euler–Bernoulli elements with shaft gyroscopics (issue 17, item 3): ROSS's
//! `rotary_inertia=False, gyroscopic=True` variant of the seed rotor
//! (`paper_rotor_modal_n4.json`, cases `n4_damped_eulerbernoulli_gyro` and
//! `n4_undamped_eulerbernoulli_gyro`), expressed as `theory =
//! "euler-bernoulli"`, `rotary_inertia = false`, `gyroscopic = true`.
//!
//! Tolerance 1e-8 relative on f_d and f_n, 1e-8 absolute on ζ (the assembled
//! matrices equal ROSS's to ~1e-15, see `ross_l4.rs`); the shaft's G moves
//! the 4500 rpm frequencies by up to 1.3e-4 and ζ by 7.6e-4, so the check
//! fails without it. Without the explicit `rotary_inertia` key the legacy
//! meaning stays (no shaft G for `euler-bernoulli`): those models are
//! unchanged, and they miss the reference by more than 1e-5.

mod common;
use common::*;
use rotordyn_linear::*;
use std::f64::consts::PI;

fn system(text: &str) -> rotordyn_fe::RotorSystem {
    let m = rotordyn_model::Model::from_toml_str(text, "paper-ross EB").unwrap();
    rotordyn_fe::assemble(&m).unwrap()
}

/// Worst relative frequency error and absolute ζ error against a case.
fn worst(sys: &rotordyn_fe::RotorSystem, case: &serde_json::Value) -> (f64, f64) {
    let (mut ef, mut ez): (f64, f64) = (0.0, 0.0);
    for (key, rpm) in [("0rpm", 0.0), ("4500rpm", 4500.0)] {
        let res = modal(sys, rpm * PI / 30.0, Linearization::Closed).unwrap();
        let mut used = vec![false; res.modes.len()];
        for rm in case[key]["modes"].as_array().unwrap() {
            let wd = rm["wd_hz"].as_f64().unwrap();
            let want = match rm["whirl"].as_str().unwrap() {
                "Forward" => Some(Whirl::Forward),
                "Backward" => Some(Whirl::Backward),
                _ => None,
            };
            let (i, m) = res
                .modes
                .iter()
                .enumerate()
                .filter(|(i, m)| !used[*i] && want.is_none_or(|w| m.whirl == w))
                .min_by(|a, b| (a.1.wd_hz - wd).abs().total_cmp(&(b.1.wd_hz - wd).abs()))
                .unwrap();
            used[i] = true;
            ef = ef
                .max(rel(m.wd_hz, wd))
                .max(rel(m.wn_hz, rm["wn_hz"].as_f64().unwrap()));
            ez = ez.max((m.damping_ratio - rm["damping_ratio"].as_f64().unwrap()).abs());
        }
    }
    (ef, ez)
}

#[test]
fn euler_bernoulli_with_shaft_gyroscopics_matches_ross() {
    let Some(r) = reference_json("paper_rotor_modal_n4.json") else {
        return;
    };
    let base = rotordyn_model::presets::toml("paper-ross").unwrap();
    let eb = base.replace("theory = \"timoshenko\"", "theory = \"euler-bernoulli\"");
    let ross_like = eb.replace(
        "gyroscopic = true",
        "gyroscopic = true\nrotary_inertia = false",
    );
    assert_ne!(ross_like, eb);
    let sys = system(&ross_like);
    for (s, case) in [
        (sys.clone(), "n4_damped_eulerbernoulli_gyro"),
        (undamped(&sys), "n4_undamped_eulerbernoulli_gyro"),
    ] {
        let (ef, ez) = worst(&s, &r["cases"][case]);
        println!("{case}: worst rel. frequency error {ef:.1e}, |Δζ| {ez:.1e}");
        assert!(ef < 1e-8 && ez < 1e-8, "{case}: {ef:e} {ez:e}");
    }
    // Legacy: no rotary_inertia key → no shaft G with euler-bernoulli.
    let legacy = system(&eb);
    let (ef, _) = worst(&legacy, &r["cases"]["n4_damped_eulerbernoulli_gyro"]);
    println!("legacy euler-bernoulli (no shaft G): worst rel. frequency error {ef:.1e}");
    assert!(ef > 1e-5);
    let shaft_g: f64 = legacy.g.norm_l2();
    let disks_only = {
        let mut m = rotordyn_model::Model::from_toml_str(&eb, "x").unwrap();
        m.shaft.gyroscopic = false;
        rotordyn_fe::assemble(&m).unwrap().g.norm_l2()
    };
    assert_eq!(shaft_g, disks_only);
}
