//! Two crossings of one switching surface inside one step (a grazing
//! excursion past a stop). A linear oscillator (m = 1, k = 1, released at
//! y = 0 with v0 = 1.0001·ωδ) reaches y = δ(1 + 1e-4) at t = T/4, past a
//! stop at δ whose secant law jumps there to k_above = 25; run over 0.4 T
//! in 36 or 76 steps, the peak lies in the middle of a step and both ends
//! of it are below δ, so only the step's interpolant shows the excursion. Its
//! force jump turns the mass back: missing it changes the motion at order
//! one. The adaptive reference integrator, which locates every crossing,
//! is the reference.

mod common;

use common::*;
use rotordyn_fe::{LoosenessForm, RotorSystem};
use rotordyn_transient::{
    elements_from_faults, simulate, simulate_reference, Plan, ReferenceSettings, Start,
    TimeResponse, TransientSettings,
};

const GAP: f64 = 0.3;

fn oscillator() -> RotorSystem {
    looseness_oscillator(1.0, LoosenessForm::Secant, GAP, 1.0, 1.0, 25.0)
}

fn settings(steps_per_period: usize) -> TransientSettings {
    TransientSettings {
        // 0.4 T: the excursion at T/4 and nothing else
        period_s: Some(0.4 * 2.0 * std::f64::consts::PI),
        steps_per_period,
        periods: 1,
        discard_periods: 0,
        ..Default::default()
    }
}

fn start() -> Start {
    Start::State {
        t0_s: 0.0,
        q: vec![0.0],
        v: vec![1.0001 * GAP],
    }
}

fn reference() -> TimeResponse {
    let sys = oscillator();
    let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let plan = Plan::new(&sys, 0.0, &elements, None).expect("plan");
    let rs = ReferenceSettings {
        rtol: 1e-12,
        ..Default::default()
    };
    simulate_reference(&plan, &sys, &elements, &settings(36), &start(), &rs).expect("runs")
}

/// Newmark locates the excursion inside the step (its two crossings, as
/// the reference) and its state after one period approaches
/// the reference's at second order (error ratio 4 ± 0.6 from 62 to 126
/// steps per period), within 1 % of the amplitude at 62.
#[test]
fn an_excursion_inside_one_step_is_located() {
    let r = reference();
    assert_eq!(r.summary.events, 2, "reference crossings");
    let amp = 1.0001 * GAP;
    let err = |spr: usize| {
        let n = simulate(&oscillator(), 0.0, &settings(spr), &start()).expect("runs");
        assert_eq!(n.summary.events, 2, "{spr} steps: crossings");
        // the same time: one period of the grid
        assert!((n.final_state.t_s - r.final_state.t_s).abs() < 1e-12);
        ((n.final_state.q[0] - r.final_state.q[0]).abs()
            + (n.final_state.v[0] - r.final_state.v[0]).abs())
            / amp
    };
    let (e36, e76) = (err(36), err(76));
    // second order: e ∝ h², the step ratio 76/36
    let order = (e36 / e76).ln() / (76.0_f64 / 36.0).ln();
    println!("grazing excursion: errors {e36:.3e} (36 steps), {e76:.3e} (76); order {order:.2}");
    assert!(e36 < 1e-2, "{e36:.3e}");
    assert!((order - 2.0).abs() < 0.3, "{order}");
}
