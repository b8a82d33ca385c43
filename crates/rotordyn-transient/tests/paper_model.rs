//! Smoke run of the paper preset (MODEL.md §1–§5) through the full contract:
//! `presets::get("paper")` → `rotordyn_fe::assemble` → `simulate`.
//! Checks only what is known independently: the run stays finite and
//! bounded, and the discrete energy balance closes: average acceleration
//! makes it exact up to the Newton tolerance (rel < 1e-9 without event
//! location); event location adds the O(event_tolerance = 1e-6 Δt)
//! one-sided re-initialisations and Taylor drifts at every located crossing
//! (≈ 140 per revolution here: the pedestal chatters), rel < 1e-5.

use rotordyn_transient::{simulate, Start, TransientSettings};

#[test]
fn paper_preset_runs_and_balances_energy() {
    let model = rotordyn_model::presets::get("paper").expect("paper preset");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    let omega = model.operating.speed_rpm * std::f64::consts::PI / 30.0;
    for (events, tol) in [(false, 1e-9), (true, 1e-5)] {
        let settings = TransientSettings {
            steps_per_period: 256,
            periods: 20,
            discard_periods: 10,
            event_location: events,
            ..Default::default()
        };
        let r = simulate(&sys, omega, &settings, &Start::Rest).unwrap();
        assert!(r.diverged.is_none(), "{:?}", r.diverged);
        let e = r.summary.energy.clone().unwrap();
        println!(
            "paper: {} DOF, events {events}: summary {:?}",
            sys.dofs.len(),
            r.summary
        );
        assert!(e.relative_residual < tol, "{e:?}");
        assert!(r
            .final_state
            .q
            .iter()
            .all(|x| x.is_finite() && x.abs() < 1e-2));
    }
}

/// The 32-element mesh (133 DOF) takes the banded paths: the grid step and
/// the event sub-steps factorise K_eff as a band in reverse Cuthill–McKee
/// order (bandwidth 14 ≪ n). The discrete energy balance is accumulated from
/// M, C, K and the forces directly, independently of how K_eff is solved, so
/// a wrong band solve cannot close it: same tolerances as above (1e-9 without
/// event location; 1e-5 with, from the O(1e-6 Δt) re-initialisations).
#[test]
fn paper_preset_fine_mesh_banded_paths_balance_energy() {
    let text = rotordyn_model::presets::toml("paper")
        .expect("paper preset")
        .replace("elements = 4", "elements = 32");
    let model = rotordyn_model::Model::from_toml_str(&text, "paper").expect("parses");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    assert_eq!(sys.dofs.len(), 133);
    let omega = model.operating.speed_rpm * std::f64::consts::PI / 30.0;
    for (events, tol) in [(false, 1e-9), (true, 1e-5)] {
        let settings = TransientSettings {
            steps_per_period: 256,
            periods: 6,
            discard_periods: 5,
            event_location: events,
            ..Default::default()
        };
        let r = simulate(&sys, omega, &settings, &Start::Rest).unwrap();
        assert!(r.diverged.is_none(), "{:?}", r.diverged);
        let e = r.summary.energy.clone().unwrap();
        println!("paper 133 DOF, events {events}: {:?}", r.summary);
        assert!(e.relative_residual < tol, "{e:?}");
        if events {
            assert!(
                r.summary.events > 0,
                "the run must exercise event sub-steps"
            );
        }
    }
}
