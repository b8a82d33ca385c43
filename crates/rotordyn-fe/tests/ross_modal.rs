//! VALIDATION.md L4: undamped natural frequencies at 0 rpm of the seed rotor
//! against ROSS 2.3.0 (`paper_rotor_modal_n4.json`, cases `n4_undamped*`).
//!
//! L4 asks for rel 1e-4 with the same element formulation. Since our global
//! matrices equal ROSS's to ~1e-15 (see `ross_matrices.rs`), the frequencies
//! agree far better; we assert 1e-8, the eigensolver's accuracy on this
//! 20-DOF problem (eigenvalue spread ~1e4, ε·spread ≈ 1e-12) with margin.

mod common;
use common::*;
use rotordyn_fe::assemble;
use rotordyn_model::{presets, ElementTheory, Model};
use serde_json::Value;
use std::path::PathBuf;

fn reference() -> Option<Value> {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/reference/ross/paper_rotor_modal_n4.json");
    match std::fs::read_to_string(&p) {
        // the file holds Python's non-JSON `Infinity`/`NaN` (log_dec of
        // overdamped roots): map them to null before parsing
        Ok(t) => {
            let t = t
                .replace("-Infinity", "null")
                .replace("Infinity", "null")
                .replace("NaN", "null");
            Some(serde_json::from_str(&t).unwrap())
        }
        Err(_) => {
            assert!(
                std::env::var_os("ROTORDYN_REQUIRE_REFERENCE").is_none(),
                "reference data {} missing, and ROTORDYN_REQUIRE_REFERENCE is set (CI needs ../shared beside the clone)",
                p.display()
            );
            println!("SKIP: reference folder absent ({})", p.display());
            None
        }
    }
}

fn check(model: &Model, r: &Value, case: &str) {
    let sys = assemble(model).unwrap();
    let ours = paired_frequencies_hz(&sys.k, &sys.m, 0);
    let modes = r["cases"][case]["0rpm"]["modes"].as_array().unwrap();
    // ROSS lists each degenerate x/y pair twice
    let theirs: Vec<f64> = modes
        .iter()
        .step_by(2)
        .map(|m| m["wn_hz"].as_f64().unwrap())
        .collect();
    assert!(theirs.len() >= 4, "{case}");
    for (i, t) in theirs.iter().enumerate() {
        let e = (ours[i] - t) / t;
        println!(
            "{case} mode {}: ours {:.9} ROSS {t:.9} rel {e:e}",
            i + 1,
            ours[i]
        );
        assert!(e.abs() < 1e-8, "{case} mode {}: {} vs {t}", i + 1, ours[i]);
    }
}

#[test]
fn undamped_frequencies_match_ross() {
    let Some(r) = reference() else { return };
    let base = presets::get("paper-ross").unwrap();
    check(&base, &r, "n4_undamped");

    let mut m = base.clone();
    m.shaft.theory = ElementTheory::Rayleigh;
    check(&m, &r, "n4_undamped_rayleigh");

    // ROSS's Euler–Bernoulli variant: no shear, no shaft rotary inertia
    let mut m = base.clone();
    m.shaft.theory = ElementTheory::EulerBernoulli;
    check(&m, &r, "n4_undamped_eulerbernoulli_gyro");

    let mut m = base.clone();
    for d in &mut m.disks {
        d.bore = Some(0.0);
    }
    check(&m, &r, "n4_undamped_soliddisk");
}
