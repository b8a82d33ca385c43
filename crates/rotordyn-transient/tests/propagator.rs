//! The two linear propagators (`Propagator::Modal`, `Propagator::Physical`)
//! integrate the same average-acceleration Newmark equations: on a linear
//! run they must agree to rounding (amplified by the eigenvector condition
//! number), and the modal one must refuse what it cannot do.

use rotordyn_transient::{simulate, Propagator, Scheme, Start, TransientError, TransientSettings};

/// The paper preset with `elements` shaft elements and the looseness law in
/// `form` (`continuous` or `secant`), faults on or off; Ω = 4500 rpm.
fn paper(elements: usize, faults: bool, form: &str) -> (rotordyn_fe::RotorSystem, f64) {
    let text = rotordyn_model::presets::toml("paper")
        .expect("paper preset")
        .replace("elements = 4", &format!("elements = {elements}"))
        .replacen("form = \"continuous\"", &format!("form = \"{form}\""), 1);
    let model = rotordyn_model::Model::from_toml_str(&text, "paper").expect("parses");
    let mut sys = rotordyn_fe::assemble(&model).expect("assembles");
    if !faults {
        sys.faults.clear();
    }
    (sys, 4500.0 * std::f64::consts::PI / 30.0)
}

/// Faults off (a linear rotor under unbalance, 21 and 69 DOF), 20
/// revolutions from rest at 256 steps/rev: the modal and the physical step
/// give the same response to 1e-10 and 1e-8 of its amplitude (measured
/// 2.9e-11 and 7.0e-10: the eigenvector condition numbers are 2.7e4 and 1.7e7).
#[test]
fn modal_and_physical_propagators_agree_on_a_linear_run() {
    for (elements, tol) in [(4, 1e-10), (16, 1e-8)] {
        let (sys, omega) = paper(elements, false, "continuous");
        let run = |propagator| {
            let settings = TransientSettings {
                steps_per_period: 256,
                periods: 20,
                discard_periods: 19,
                propagator,
                ..Default::default()
            };
            simulate(&sys, omega, &settings, &Start::Rest).expect("runs")
        };
        let (modal, physical) = (run(Propagator::Modal), run(Propagator::Physical));
        assert!(modal.summary.propagator.starts_with("modal"));
        assert!(physical.summary.propagator.starts_with("physical"));
        let scale = physical
            .final_state
            .q
            .iter()
            .fold(0.0_f64, |a, &b| a.max(b.abs()));
        let d = modal
            .final_state
            .q
            .iter()
            .zip(&physical.final_state.q)
            .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()))
            / scale;
        println!(
            "{} DOF: modal vs physical {d:.2e} ({})",
            sys.dofs.len(),
            modal.summary.propagator
        );
        assert!(d < tol, "{d:e}");
        // and the energy balance closes on both
        for r in [&modal, &physical] {
            let e = r.summary.energy.as_ref().unwrap().relative_residual;
            assert!(e < 1e-9, "{e:e}");
        }
    }
}

/// HHT-α is not the trapezoidal rule: `Auto` falls back to the physical
/// propagator and says why; an explicit `Modal` is an error naming the field.
#[test]
fn modal_propagator_refuses_hht() {
    let (sys, omega) = paper(4, true, "continuous");
    let settings = |propagator| TransientSettings {
        scheme: Scheme::Hht { alpha: -0.05 },
        steps_per_period: 256,
        periods: 2,
        discard_periods: 1,
        propagator,
        ..Default::default()
    };
    let auto = simulate(&sys, omega, &settings(Propagator::Auto), &Start::Rest).unwrap();
    assert!(
        auto.summary.propagator.starts_with("physical")
            && auto.summary.propagator.contains("average acceleration"),
        "{}",
        auto.summary.propagator
    );
    match simulate(&sys, omega, &settings(Propagator::Modal), &Start::Rest) {
        Err(TransientError::InvalidSetting { field, .. }) => assert_eq!(field, "propagator"),
        other => panic!("expected an InvalidSetting error, got {other:?}"),
    }
}

/// A force law that jumps (the secant looseness form) takes the physical
/// propagator's event lattice under `Auto` (measured more accurate at the
/// same step, see `NonlinearElement::has_force_jump`); the continuous form
/// and an explicit `Modal` take the modal one.
#[test]
fn automatic_choice_takes_the_lattice_for_jump_laws() {
    let propagator_of = |form: &str, propagator| {
        let (sys, omega) = paper(4, true, form);
        let settings = TransientSettings {
            steps_per_period: 256,
            periods: 2,
            discard_periods: 1,
            propagator,
            ..Default::default()
        };
        simulate(&sys, omega, &settings, &Start::Rest)
            .expect("runs")
            .summary
            .propagator
    };
    assert!(propagator_of("secant", Propagator::Auto).contains("force law jumps"));
    assert!(propagator_of("continuous", Propagator::Auto).starts_with("modal"));
    assert!(propagator_of("secant", Propagator::Modal).starts_with("modal"));
}
