//! Resting on a force jump (the reference integrator's Filippov sliding
//! mode, module `reference::rest`): one DOF (m = 1 kg, c = 4 N·s/m)
//! pressed by P(t) = 3 + A·sin(0.2 t) N onto a stop at δ = 0.1 m whose
//! secant law jumps from −k_gap·δ = −0.1 N to −k_above·δ = −10 N there.
//! While resting, the equivalent force is exactly −P(t) (the DOF does not
//! move: m·0 = P + λ); the rest ends when P leaves (0.1, 10) N.

mod common;

use common::*;
use rotordyn_fe::RotorSystem;
use rotordyn_transient::observe::Stepper;
use rotordyn_transient::{
    elements_from_faults, Plan, ReferenceIntegrator, ReferenceSettings, Start, TransientSettings,
};
use std::sync::Arc;

/// The grid times with their resting force, over one forcing period
/// (Δt = 0.01 s).
fn rests(sys: &RotorSystem, rest_capture: f64) -> (Vec<(f64, Option<f64>)>, Vec<f64>) {
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let plan = Arc::new(Plan::new(sys, PRESSED_OMEGA, &elements, None).expect("plan"));
    let settings = TransientSettings {
        steps_per_period: 3142,
        periods: 1,
        discard_periods: 0,
        ..Default::default()
    };
    let rs = ReferenceSettings {
        rtol: 1e-10,
        rest_capture,
        ..Default::default()
    };
    let mut integ = ReferenceIntegrator::with_plan(&plan, &elements, &settings, &Start::Rest, &rs)
        .expect("integrator");
    let mut out = Vec::new();
    for _ in 0..3142 {
        let o = integ.step().expect("steps");
        out.push((o.t, integ.resting_force()));
    }
    (out, integ.q().to_vec())
}

/// max |λ + P(t)| over the rest.
fn force_error(run: &[(f64, Option<f64>)], p: impl Fn(f64) -> f64) -> f64 {
    let (start, end) = rest_span(run);
    run[start..end]
        .iter()
        .map(|&(t, f)| (f.expect("resting") + p(t)).abs())
        .fold(0.0_f64, f64::max)
}

/// Pressed with A = 4 N: the bounces on the stop come to rest, the force
/// while resting is −P(t) to 1e-9, and the rest ends within one grid step
/// of P(t) = 0.1 N (t = 19.763 s, the force reaching the gap's end of the
/// interval); a capture threshold 100× larger moves neither.
#[test]
fn a_pressed_mass_rests_on_the_jump_with_the_analytic_force_and_leaves_at_its_end() {
    let sys = pressed(3.0, 4.0, 0.0);
    let (run, q_end) = rests(&sys, 1.0);
    let (start, end) = rest_span(&run);
    let (t_rest, t_leave) = (run[start].0, run[end].0);
    let t_exact = (std::f64::consts::PI + (2.9_f64 / 4.0).asin()) / PRESSED_OMEGA;
    println!("rest from {t_rest:.3} s to {t_leave:.3} s (P = 0.1 N at {t_exact:.4} s)");
    assert!(t_rest < 15.0, "{t_rest}");
    assert!(
        (t_leave - t_exact).abs() <= 0.0101,
        "{t_leave} vs {t_exact}"
    );
    let worst = force_error(&run, |t| 3.0 + 4.0 * (PRESSED_OMEGA * t).sin());
    assert!(worst < 1e-9 * 7.0, "|λ + P| up to {worst:.3e} N");

    let (run2, q2) = rests(&sys, 0.01);
    let (start2, end2) = rest_span(&run2);
    // a lower capture height: more bounces, a later capture, the same end
    assert!(run2[start2].0 >= t_rest && run2[start2].0 < 15.0);
    assert_eq!(run2[end2].0, t_leave);
    let dq = (q2[1] - q_end[1]).abs() / 0.1;
    println!(
        "capture κ = 0.01: rest from {:.3} s; end state differs by {dq:.2e} of δ",
        run2[start2].0
    );
    assert!(dq < 1e-6, "{dq:.3e}");
}

/// Pressed with P(t) = 6 − 4.5·cos(0.2 t) N: the rest ends within one grid
/// step of P(t) = 10 N (t = 13.33 s, the stop's end of the interval) and
/// the mass leaves upward onto the stop's stiff side.
#[test]
fn a_mass_pressed_ever_harder_leaves_the_rest_onto_the_stop() {
    let sys = pressed(6.0, 4.5, -std::f64::consts::FRAC_PI_2);
    let (run, _) = rests(&sys, 1.0);
    let (start, end) = rest_span(&run);
    let t_exact = (std::f64::consts::PI - (4.0_f64 / 4.5).acos()) / PRESSED_OMEGA;
    println!(
        "rest from {:.3} s to {:.3} s (P = 10 N at {t_exact:.4} s)",
        run[start].0, run[end].0
    );
    assert!(
        (run[end].0 - t_exact).abs() <= 0.0101,
        "{} vs {t_exact}",
        run[end].0
    );
    let worst = force_error(&run, |t| 6.0 - 4.5 * (PRESSED_OMEGA * t).cos());
    assert!(worst < 1e-9 * 10.0, "|λ + P| up to {worst:.3e} N");
}

/// The paper model with the secant looseness law at 4500 rpm (the
/// issue's case): the reference comes to rest on the stop about once per
/// revolution, after a bounce sequence; a capture height 100× lower
/// (κ = 0.01) lengthens the bounces before each rest and shortens the
/// rest (its time depends on κ like ln κ: the bounces decay exponentially
/// and never end), but moves the state after 40 revolutions by less than
/// 1e-4 of its largest displacement.
#[test]
fn the_paper_model_rests_on_the_secant_stop_once_per_revolution() {
    let text = rotordyn_model::presets::toml("paper")
        .expect("paper preset")
        .replacen("form = \"continuous\"", "form = \"secant\"", 1);
    let model = rotordyn_model::Model::from_toml_str(&text, "paper").expect("parses");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    let omega = 4500.0 * std::f64::consts::PI / 30.0;
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let plan = Arc::new(Plan::new(&sys, omega, &elements, None).expect("plan"));
    let settings = TransientSettings {
        steps_per_period: 2048,
        periods: 40,
        discard_periods: 20,
        ..Default::default()
    };
    let run = |kappa: f64| {
        let rs = ReferenceSettings {
            rtol: 1e-8,
            rest_capture: kappa,
            ..Default::default()
        };
        rotordyn_transient::simulate_reference(&plan, &sys, &elements, &settings, &Start::Rest, &rs)
            .expect("runs")
    };
    let (a, b) = (run(1.0), run(0.01));
    let (sa, sb) = (&a.summary.surfaces[0], &b.summary.surfaces[0]);
    println!("κ = 1: {sa:?}\nκ = 0.01: {sb:?}");
    assert!((36..=44).contains(&sa.rests), "{} rests", sa.rests);
    assert!(sb.crossings > sa.crossings && sb.rest_time_s < sa.rest_time_s);
    let scale = a.final_state.q.iter().fold(0.0_f64, |m, &x| m.max(x.abs()));
    let dq = a
        .final_state
        .q
        .iter()
        .zip(&b.final_state.q)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()))
        / scale;
    println!("state after 40 revolutions: κ moves it by {dq:.2e} of {scale:.3e} m");
    assert!(dq < 1e-4, "{dq:.2e}");
}
