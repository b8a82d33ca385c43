//! Resting on a force jump under Newmark (module `integrator::rest`): the
//! pressed mass of `rest.rs` (one DOF, m = 1 kg, c = 4 N·s/m, pressed by
//! P(t) onto a stop at δ = 0.1 m whose secant law jumps from −0.1 N to
//! −10 N there). While resting the DOF does not move, so the holding force
//! is exactly −P(t) (m·0 = P + λ); the rest ends where P leaves
//! (0.1, 10) N. And the paper model with the secant law where the bounces
//! accumulate, against the reference integrator.

mod common;

use common::*;
use rotordyn_fe::RotorSystem;
use rotordyn_transient::{
    elements_from_faults, Integrator, Plan, ReferenceSettings, Start, TransientSettings,
};
use std::sync::Arc;

/// Newmark over one forcing period at Δt = 0.01 s: the grid times with
/// the holding force (while resting), and the end state.
fn newmark(sys: &RotorSystem, rest_capture: f64) -> (Vec<(f64, Option<f64>)>, Vec<f64>) {
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let plan = Arc::new(Plan::new(sys, PRESSED_OMEGA, &elements, None).expect("plan"));
    let settings = TransientSettings {
        steps_per_period: 3142,
        periods: 1,
        discard_periods: 0,
        rest_capture,
        ..Default::default()
    };
    let mut integ =
        Integrator::with_plan(&plan, &elements, &settings, &Start::Rest).expect("integrator");
    let mut out = Vec::new();
    for _ in 0..3142 {
        let o = integ.step().expect("steps");
        out.push((o.t, integ.resting_force()));
    }
    (out, integ.q().to_vec())
}

/// max |λ + P(t)| / max |P| over the rest.
fn force_error(run: &[(f64, Option<f64>)], p: impl Fn(f64) -> f64) -> f64 {
    let (start, end) = rest_span(run);
    let (mut worst, mut scale) = (0.0_f64, 0.0_f64);
    for &(t, f) in &run[start..end] {
        worst = worst.max((f.expect("resting") + p(t)).abs());
        scale = scale.max(p(t).abs());
    }
    worst / scale
}

/// Pressed with P = 3 + 4·sin(0.2 t) N: the bounces come to rest, the
/// holding force is −P(t) to the Newton tolerance (1e-10 of P: the
/// trapezoidal rule averages P + λ = 0 over each step from an exact start;
/// the residual's floor is 1e3·ε of the displacement), and the rest
/// ends within one grid step of P(t) = 0.1 N (t = 19.763 s), as in the
/// reference integrator's test.
#[test]
fn newmark_rests_on_the_jump_with_the_analytic_force_and_leaves_at_its_end() {
    let sys = pressed(3.0, 4.0, 0.0);
    let (run, _) = newmark(&sys, 1.0);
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
    assert!(worst < 1e-10, "|λ + P| up to {worst:.3e} of P");
}

/// Pressed with P(t) = 6 − 4.5·cos(0.2 t) N: the rest ends within one grid
/// step of P(t) = 10 N (t = 13.33 s) and the mass leaves upward onto the
/// stop's stiff side (above δ right after).
#[test]
fn newmark_leaves_the_rest_onto_the_stop_when_pressed_ever_harder() {
    let sys = pressed(6.0, 4.5, -std::f64::consts::FRAC_PI_2);
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let plan = Arc::new(Plan::new(&sys, PRESSED_OMEGA, &elements, None).expect("plan"));
    let settings = TransientSettings {
        steps_per_period: 3142,
        periods: 1,
        discard_periods: 0,
        ..Default::default()
    };
    let mut integ =
        Integrator::with_plan(&plan, &elements, &settings, &Start::Rest).expect("integrator");
    let t_exact = (std::f64::consts::PI - (4.0_f64 / 4.5).acos()) / PRESSED_OMEGA;
    let (mut rested, mut left) = (None, None);
    let mut worst: f64 = 0.0;
    for _ in 0..3142 {
        let o = integ.step().expect("steps");
        match (integ.resting_force(), rested) {
            (Some(f), _) => {
                rested.get_or_insert(o.t);
                let p = 6.0 - 4.5 * (PRESSED_OMEGA * o.t).cos();
                worst = worst.max((f + p).abs() / 10.0);
            }
            (None, Some(_)) if left.is_none() => {
                left = Some((o.t, integ.q()[1]));
            }
            _ => {}
        }
    }
    let (t_left, y_left) = left.expect("leaves the rest");
    println!("rest from {rested:?} s to {t_left:.3} s (P = 10 N at {t_exact:.4} s); y = {y_left}");
    assert!((t_left - t_exact).abs() <= 0.0101, "{t_left} vs {t_exact}");
    assert!(y_left > 0.1, "leaves onto the stop: y = {y_left}");
    assert!(worst < 1e-10, "|λ + P| up to {worst:.3e} of 10 N");
}

/// A capture threshold 10× lower (κ = 0.1): more bounces are followed
/// before the capture, the rest ends at the same grid step, and the state
/// at the period's end moves by less than 1e-6 of δ (the skipped bounces
/// are O(κ²Δt²) high).
#[test]
fn a_lower_capture_threshold_moves_neither_the_rest_end_nor_the_motion() {
    let sys = pressed(3.0, 4.0, 0.0);
    let (run, q1) = newmark(&sys, 1.0);
    let (run2, q2) = newmark(&sys, 0.1);
    let ((s1, e1), (s2, e2)) = (rest_span(&run), rest_span(&run2));
    println!(
        "κ = 1: rest {:.3}–{:.3} s; κ = 0.1: {:.3}–{:.3} s",
        run[s1].0, run[e1].0, run2[s2].0, run2[e2].0
    );
    assert!(run2[s2].0 >= run[s1].0);
    assert_eq!(run2[e2].0, run[e1].0);
    let dq = (q2[1] - q1[1]).abs() / 0.1;
    println!("end state differs by {dq:.2e} of δ");
    assert!(dq < 1e-6, "{dq:.3e}");
}

/// The paper model with the secant law, kf2 = 1e5 N/m, k_r = 5e6 N/m at
/// 3500 rpm, where the bounces on the stop accumulate once per
/// revolution: Newmark at 2048 steps/rev (event location, resting) against
/// the reference (rtol 1e-10), 40 revolutions, the last 20 compared: both
/// rest once per revolution; the 1X amplitude of node 4's y agrees to
/// 1e-4 (the O(Δt²) error of the Newmark step at this Δt on the
/// continuous-law cases is ≈ 1e-5); the time resting per revolution to
/// 20 % (the two capture rules differ: below a step vs below rtol).
#[test]
fn the_paper_model_rests_like_the_reference_where_the_bounces_accumulate() {
    let text = rotordyn_model::presets::toml("paper")
        .expect("paper preset")
        .replacen("form = \"continuous\"", "form = \"secant\"", 1)
        .replacen("\nkf2 = 8e5", "\nkf2 = 1e5", 1);
    let model = rotordyn_model::Model::from_toml_str(&text, "paper").expect("parses");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    let omega = 3500.0 * std::f64::consts::PI / 30.0;
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let plan = Arc::new(Plan::new(&sys, omega, &elements, None).expect("plan"));
    let node4_y = sys.dofs.index_by_name("node4.y").expect("node 4");
    let settings = TransientSettings {
        steps_per_period: 2048,
        periods: 40,
        discard_periods: 20,
        probes: vec![rotordyn_transient::Probe {
            dof: node4_y,
            quantity: rotordyn_transient::ProbeQuantity::Displacement,
        }],
        ..Default::default()
    };
    let nm =
        rotordyn_transient::simulate_with_plan(&plan, &sys, &elements, &settings, &Start::Rest)
            .expect("Newmark runs");
    let rs = ReferenceSettings {
        rtol: 1e-10,
        ..Default::default()
    };
    let rf = rotordyn_transient::simulate_reference(
        &plan,
        &sys,
        &elements,
        &settings,
        &Start::Rest,
        &rs,
    )
    .expect("reference runs");
    let (sn, sr) = (&nm.summary.surfaces[0], &rf.summary.surfaces[0]);
    println!("Newmark: {sn:?}\nreference: {sr:?}");
    assert!((38..=42).contains(&sn.rests), "{} Newmark rests", sn.rests);
    assert!(
        (38..=42).contains(&sr.rests),
        "{} reference rests",
        sr.rests
    );
    let rel = (sn.rest_time_s - sr.rest_time_s).abs() / sr.rest_time_s;
    assert!(
        rel < 0.2,
        "rest time {} vs {} s",
        sn.rest_time_s,
        sr.rest_time_s
    );
    let amp = |r: &rotordyn_transient::TimeResponse| {
        let y = &r.probes[0].values;
        let fs = 2048.0 * omega / (2.0 * std::f64::consts::PI);
        one_x(y, fs, omega / (2.0 * std::f64::consts::PI))
    };
    let (an, ar) = (amp(&nm), amp(&rf));
    println!("1X: Newmark {an:.7e}, reference {ar:.7e} m");
    assert!((an - ar).abs() / ar < 1e-4, "{an} vs {ar}");
}

/// Amplitude of the component at `f` Hz of `y` sampled at `fs` Hz over
/// whole periods (a single DFT bin).
fn one_x(y: &[f64], fs: f64, f: f64) -> f64 {
    let (mut c, mut s) = (0.0, 0.0);
    for (i, &v) in y.iter().enumerate() {
        let ph = 2.0 * std::f64::consts::PI * f * i as f64 / fs;
        c += v * ph.cos();
        s += v * ph.sin();
    }
    2.0 * (c * c + s * s).sqrt() / y.len() as f64
}
