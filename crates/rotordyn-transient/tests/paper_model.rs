//! Smoke run of the paper preset (MODEL.md §1–§5) through the full contract:
//! `presets::get("paper")` → `rotordyn_fe::assemble` → `simulate`.
//! Checks only what is known independently: the run stays finite, the
//! rub node within 2 clearances and the pedestal within 2 gaps, and the
//! discrete energy balance closes: average acceleration makes it exact up
//! to the Newton tolerance (rel < 1e-9 without event location); event
//! location adds the O(event_tolerance = 1e-6 Δt)
//! one-sided re-initialisations and Taylor drifts at every located crossing
//! (≈ 140 per revolution here: the pedestal chatters), rel < 1e-5.

use rotordyn_transient::{simulate, Propagator, Start, TransientSettings};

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
        assert!(r.final_state.q.iter().all(|x| x.is_finite()));
        // Physical bounds. Rub at node 4, clearance c = 210 µm, k_r = 5e6 N/m:
        // the disk cannot pass the casing by more than F_n/k_r (measured peak
        // F_n ≈ 70 N → 1.4e-5 m = 0.07 c), so its radial displacement stays
        // below 2c. Pedestal node 6 on the looseness support (gap δ = 10 µm,
        // kf3 = 1e9 N/m): it moves inside the gap plus F/kf3 (≈ 6e-7 m for
        // the measured 620 N peak) on either side, so |y6| < 2δ.
        let q = &r.final_state.q;
        let at = |name: &str| q[sys.dofs.index_by_name(name).expect(name)];
        let r4 = at("node4.x").hypot(at("node4.y"));
        assert!(r4 < 2.0 * 210e-6, "rub node radial displacement {r4}");
        let y6 = at("node6.y");
        assert!(y6.abs() < 2.0 * 10e-6, "pedestal y6 = {y6}");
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

/// The two event paths of the physical propagator — the Δt/16 lattice of
/// pre-factorised sub-steps with an explicit drift onto the switching
/// surface, and refactorising K_eff for every event sub-step — are
/// independent second-order discretisations of the same piecewise-smooth
/// motion: at 1024 steps/rev (where the drift is stable for this rotor) they
/// must agree to the integrator's own accuracy after 30 revolutions of
/// pedestal chatter and rub, and both must close the energy balance. The
/// modal propagator (the default here) takes the same implicit event
/// sub-steps as the refactorising path through a different linear algebra
/// (diagonal modal coordinates instead of LU factors of K_eff): it must
/// agree with it to far below the discretisation error.
#[test]
fn lattice_events_agree_with_refactorised_events() {
    let model = rotordyn_model::presets::get("paper").expect("paper preset");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    let omega = model.operating.speed_rpm * std::f64::consts::PI / 30.0;
    let run = |propagator: Propagator, drift: bool, spr: usize| {
        let settings = TransientSettings {
            steps_per_period: spr,
            periods: 30,
            discard_periods: 29,
            event_drift: drift,
            propagator,
            ..Default::default()
        };
        simulate(&sys, omega, &settings, &Start::Rest).unwrap()
    };
    let lat = run(Propagator::Physical, true, 1024);
    let exact = run(Propagator::Physical, false, 1024);
    let modal = run(Propagator::Auto, true, 1024);
    let fine = run(Propagator::Physical, false, 2048);
    assert!(lat.summary.lattice_events && !exact.summary.lattice_events);
    assert!(
        modal.summary.propagator.starts_with("modal") && !modal.summary.lattice_events,
        "{}",
        modal.summary.propagator
    );
    assert!(lat.summary.events > 500, "{}", lat.summary.events);
    let scale = fine
        .final_state
        .q
        .iter()
        .fold(0.0_f64, |a, &b| a.max(b.abs()));
    let diff = |a: &[f64], b: &[f64]| {
        a.iter()
            .zip(b)
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
            / scale
    };
    let d_paths = diff(&lat.final_state.q, &exact.final_state.q);
    let d_modal = diff(&modal.final_state.q, &exact.final_state.q);
    let e_lat = diff(&lat.final_state.q, &fine.final_state.q);
    let e_exact = diff(&exact.final_state.q, &fine.final_state.q);
    println!(
        "modal vs refactorised {d_modal:.3e}; lattice vs refactorised {d_paths:.3e}; vs Δt/2: lattice {e_lat:.3e}, refactorised {e_exact:.3e}; energy residual lattice {:.3e}, refactorised {:.3e}",
        lat.summary.energy.as_ref().unwrap().relative_residual,
        exact.summary.energy.as_ref().unwrap().relative_residual
    );
    // measured: paths differ by 1.1e-6 of the orbit scale, both 8.9e-5 from
    // the Δt/2 run: the lattice adds < 10 % of the discretisation error
    assert!(e_exact > 1e-6, "the Δt/2 reference must resolve the error");
    assert!(e_lat < 1.2 * e_exact, "{e_lat} vs {e_exact}");
    assert!(d_paths < 0.1 * e_exact, "{d_paths} vs {e_exact}");
    assert!(d_modal < 1e-3 * e_exact, "{d_modal} vs {e_exact}");
    for r in [&lat, &exact, &modal] {
        let e = r.summary.energy.as_ref().unwrap();
        assert!(e.relative_residual < 1e-5, "{e:?}");
    }
}
