//! The reference integrator (adaptive Dormand–Prince 5(4) with event
//! location) against closed forms — the Jeffcott rotor's steady unbalance
//! response, the VALIDATION.md T2 periods of the bilinear and one-sided
//! stop oscillators, with the kink and with the force jump — and against
//! Newmark on the paper model, whose error must fall ×4 per Δt halving
//! towards it.

mod common;

use common::*;
use rotordyn_fe::{LoosenessForm, RotorSystem};
use rotordyn_transient::{
    elements_from_faults, simulate, simulate_reference, NewtonSettings, Plan, Propagator,
    ReferenceSettings, Start, TimeResponse, TransientSettings,
};

fn reference(
    sys: &RotorSystem,
    omega: f64,
    settings: &TransientSettings,
    start: &Start,
    rtol: f64,
) -> TimeResponse {
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let plan = Plan::new(sys, omega, &elements, None).expect("plan");
    let rs = ReferenceSettings {
        rtol,
        ..Default::default()
    };
    simulate_reference(&plan, sys, &elements, settings, start, &rs).expect("reference runs")
}

/// Jeffcott rotor (L1) started on its steady unbalance orbit stays on it:
/// after 10 revolutions the error against the closed form is below
/// 10·rtol of the orbit radius and falls at least ×100 from rtol = 1e-6 to
/// 1e-9 (tolerance-proportional global error).
#[test]
fn the_jeffcott_orbit_error_is_proportional_to_the_tolerance() {
    let sys = jeffcott();
    let omega = 0.8 * (JK / JM).sqrt();
    let (q0, v0) = harmonic_state(&sys, omega, 0.0);
    let start = Start::State {
        t0_s: 0.0,
        q: q0,
        v: v0,
    };
    let settings = TransientSettings {
        steps_per_period: 16,
        periods: 10,
        discard_periods: 9,
        ..Default::default()
    };
    let err = |rtol: f64| {
        let r = reference(&sys, omega, &settings, &start, rtol);
        let (q, _) = harmonic_state(&sys, omega, r.final_state.t_s);
        let radius = q[0].hypot(q[1]);
        (r.final_state.q[0] - q[0]).hypot(r.final_state.q[1] - q[1]) / radius
    };
    let (e6, e9) = (err(1e-6), err(1e-9));
    println!("Jeffcott orbit error: rtol 1e-6 → {e6:.2e}, 1e-9 → {e9:.2e}");
    assert!(e6 < 1e-5 && e9 < 1e-8, "{e6:.2e} {e9:.2e}");
    assert!(e6 / e9 > 100.0, "{e6:.2e} / {e9:.2e}");
}

/// One DOF of mass `m` on a looseness element released at y = 0 with
/// velocity v0; the state after 4 exact periods T (the motion is
/// T-periodic) against the start, |y|/A + |v − v0|/v0.
fn t2_error(
    m: f64,
    form: LoosenessForm,
    (gap, kgap, kbelow, kabove): (f64, f64, f64, f64),
    v0: f64,
    t: f64,
    rtol: f64,
) -> f64 {
    let sys = looseness_oscillator(m, form, gap, kgap, kbelow, kabove);
    let settings = TransientSettings {
        period_s: Some(t),
        steps_per_period: 8,
        periods: 4,
        discard_periods: 0,
        event_tolerance: 1e-9,
        ..Default::default()
    };
    let start = Start::State {
        t0_s: 0.0,
        q: vec![0.0],
        v: vec![v0],
    };
    let r = reference(&sys, 0.0, &settings, &start, rtol);
    assert!(r.summary.events >= 8, "{} events", r.summary.events);
    let amp = v0 / (kgap / m).sqrt();
    r.final_state.q[0].abs() / amp + (r.final_state.v[0] - v0).abs() / v0
}

/// T2(a) bilinear m = 1.1, k1 = 8e5 (y ≥ 0), k2 = 1e9 (y < 0):
/// T = 3.788038764e-3 s; T2(b) one-sided stop (m = 1, k1 = 1 on y ≤ δ,
/// k2 = 25 above, δ = 0.3, v0 = 1) with the kink law, T = 4.354170754218,
/// and the jump law, T = 3.977554558343. Four periods return to the start
/// within 1e-8 at rtol 1e-11; the error falls with the tolerance.
#[test]
fn t2_periods_of_the_kink_and_the_jump_laws() {
    let (m, k1, k2): (f64, f64, f64) = (1.1, 8e5, 1e9);
    let ta = std::f64::consts::PI * ((m / k1).sqrt() + (m / k2).sqrt());
    let a = |rtol| {
        t2_error(
            m,
            LoosenessForm::Continuous,
            (1.0, k1, k2, k1),
            0.1,
            ta,
            rtol,
        )
    };
    let kink = |rtol| {
        t2_error(
            1.0,
            LoosenessForm::Continuous,
            (0.3, 1.0, 1.0, 25.0),
            1.0,
            4.354170754218,
            rtol,
        )
    };
    let jump = |rtol| {
        t2_error(
            1.0,
            LoosenessForm::Secant,
            (0.3, 1.0, 1.0, 25.0),
            1.0,
            3.977554558343,
            rtol,
        )
    };
    for (name, f) in [
        ("T2(a) bilinear", &a as &dyn Fn(f64) -> f64),
        ("T2(b) kink", &kink),
        ("T2(b) jump", &jump),
    ] {
        let (coarse, fine) = (f(1e-7), f(1e-11));
        println!("{name}: rtol 1e-7 → {coarse:.2e}, 1e-11 → {fine:.2e}");
        assert!(fine < 1e-8, "{name}: {fine:.2e}");
        assert!(coarse > 10.0 * fine, "{name}: {coarse:.2e} vs {fine:.2e}");
    }
}

/// The paper model (continuous law, 4500 rpm, one revolution from rest,
/// rub and looseness crossings located): the reference agrees with itself
/// from rtol 1e-11 to 1e-12 within 1e-9 of the orbit, and Newmark's final
/// state approaches it at second order — every error ratio from 512 to
/// 4096 steps/rev in 4 ± 0.5 (measured 3.96, 3.83, 4.19) — on both
/// propagators.
#[test]
fn newmark_converges_to_the_reference_at_second_order_on_the_paper_model() {
    let model = rotordyn_model::presets::get("paper").expect("paper preset");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    let omega = 4500.0 * std::f64::consts::PI / 30.0;
    let base = TransientSettings {
        periods: 1,
        discard_periods: 0,
        record_elements: false,
        newton: NewtonSettings {
            tol_residual: 1e-12,
            tol_increment: 1e-12,
            ..Default::default()
        },
        ..Default::default()
    };
    let coarse = TransientSettings {
        steps_per_period: 64,
        ..base.clone()
    };
    let r = reference(&sys, omega, &coarse, &Start::Rest, 1e-12);
    assert!(r.summary.propagator.starts_with("reference"));
    assert!(r.summary.events > 10, "{} events", r.summary.events);
    let scale = r.final_state.q.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
    let dist = |q: &[f64]| {
        q.iter()
            .zip(&r.final_state.q)
            .fold(0.0_f64, |a, (x, y)| a.max((x - y).abs()))
            / scale
    };
    let r11 = reference(&sys, omega, &coarse, &Start::Rest, 1e-11);
    assert!(
        dist(&r11.final_state.q) < 1e-9,
        "{:.2e}",
        dist(&r11.final_state.q)
    );
    for propagator in [Propagator::Modal, Propagator::Physical] {
        let e: Vec<f64> = [512, 1024, 2048, 4096]
            .iter()
            .map(|&spr| {
                let s = TransientSettings {
                    steps_per_period: spr,
                    propagator,
                    ..base.clone()
                };
                dist(
                    &simulate(&sys, omega, &s, &Start::Rest)
                        .expect("runs")
                        .final_state
                        .q,
                )
            })
            .collect();
        let ratios: Vec<f64> = e.windows(2).map(|w| w[0] / w[1]).collect();
        println!("{propagator:?}: errors {e:?}, ratios {ratios:?}");
        for q in &ratios {
            assert!((q - 4.0).abs() < 0.5, "{propagator:?}: ratios {ratios:?}");
        }
    }
}
