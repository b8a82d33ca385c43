//! VALIDATION.md T2 — bilinear and gap springs, free oscillation (exact
//! periods). With event location the error falls ×4 per Δt halving; without
//! it the error stalls.

mod common;

use common::*;
use rotordyn_fe::LoosenessForm;
use rotordyn_transient::{simulate, Start, TransientSettings};

/// Free oscillation of mass `m` on a looseness element (no linear stiffness),
/// released at y = 0 with velocity v0, integrated over `periods` exact
/// periods T with N steps per period. Returns the state error after the
/// run, |y|/A + |v − v0|/v0 (the motion is exactly T-periodic).
fn error(
    m: f64,
    form: LoosenessForm,
    gap: f64,
    kgap: f64,
    kout: f64,
    v0: f64,
    t: f64,
    n: usize,
    events: bool,
) -> f64 {
    error3(m, form, gap, kgap, kout, kout, v0, t, n, events)
}

/// As `error` with distinct stiffnesses below 0 (`kbelow`) and above δ
/// (`kabove`): the three-piece law with kf3 = kbelow, kf1 + kf2 = kabove.
/// A Newton failure (no root at a force jump, possible without event
/// location) counts as an infinite error.
fn error3(
    m: f64,
    form: LoosenessForm,
    gap: f64,
    kgap: f64,
    kbelow: f64,
    kabove: f64,
    v0: f64,
    t: f64,
    n: usize,
    events: bool,
) -> f64 {
    let sys = looseness_oscillator(m, form, gap, kgap, kbelow, kabove);
    let settings = TransientSettings {
        period_s: Some(t),
        steps_per_period: n,
        periods: 4,
        discard_periods: 0,
        event_location: events,
        record_elements: false,
        event_tolerance: 1e-9,
        ..Default::default()
    };
    let r = match simulate(
        &sys,
        0.0,
        &settings,
        &Start::State {
            t0_s: 0.0,
            q: vec![0.0],
            v: vec![v0],
        },
    ) {
        Ok(r) => r,
        Err(rotordyn_transient::TransientError::NewtonFailed { .. }) if !events => {
            return f64::INFINITY
        }
        Err(e) => panic!("{e}"),
    };
    let amp = v0 / (kgap / m).sqrt();
    r.final_state.q[0].abs() / amp + (r.final_state.v[0] - v0).abs() / v0
}

/// Halving sequence: errors and their successive ratios.
fn ratios(f: impl Fn(usize) -> f64, ns: &[usize]) -> (Vec<f64>, Vec<f64>) {
    let e: Vec<f64> = ns.iter().map(|&n| f(n)).collect();
    let r = e.windows(2).map(|w| w[0] / w[1]).collect();
    (e, r)
}

/// (a) F = −k1·y (y ≥ 0), −k2·y (y < 0); m = 1.1, k1 = 8e5, k2 = 1e9:
/// T = π/ω1 + π/ω2 = 3.788038764e-3 s for any amplitude. Tolerance on the
/// ratio: 4 ± 0.6 (second order with O(h) higher terms still visible at
/// these N); without events the ratios are irregular and the finest error
/// is larger.
#[test]
fn t2a_bilinear() {
    let (m, k1, k2): (f64, f64, f64) = (1.1, 8e5, 1e9);
    let t = std::f64::consts::PI * ((m / k1).sqrt() + (m / k2).sqrt());
    assert!((t - 3.788038764e-3).abs() < 1e-12);
    // gap δ = 1 m: the [0, δ] piece (k1) covers every y ≥ 0 reached here
    let ns = [1600, 3200, 6400, 12800];
    let (e, r) = ratios(
        |n| error(m, LoosenessForm::Continuous, 1.0, k1, k2, 0.1, t, n, true),
        &ns,
    );
    for q in &r {
        assert!((q - 4.0).abs() < 0.6, "errors {e:?} ratios {r:?}");
    }
    let (e_no, r_no) = ratios(
        |n| error(m, LoosenessForm::Continuous, 1.0, k1, k2, 0.1, t, n, false),
        &ns,
    );
    println!("T2a N={ns:?}: errors {e:?}, ratios {r:?}; without events {e_no:?} ratios {r_no:?}");
    // kink law without event location: irregular convergence and a larger error
    assert!(
        r_no.iter().any(|q| (q - 4.0).abs() > 0.6) && e_no[3] > 2.0 * e[3],
        "no events {e_no:?} ({r_no:?})"
    );
}

/// (b) gap law, m = 1, δ = 0.3, released at y = 0 with v = 1: kink law
/// T = 4.354170754218, jump law T = 3.977554558343. Note: these periods are
/// those of k = 1 for y ≤ δ (below 0 too) and k = 25 above δ (a one-sided
/// stop), not of "25 outside [0, δ]" as VALIDATION.md words it (that law has
/// T = 1.8409 / 1.4643, checked independently by RK4 with dt = 1e-5); the
/// one-sided law is the three-piece law with kf3 = kf2 = 1, kf1 + kf2 = 25.
#[test]
fn t2b_gap_laws() {
    for (form, t) in [
        (LoosenessForm::Continuous, 4.354170754218),
        (LoosenessForm::Secant, 3.977554558343),
    ] {
        let ns = [100, 200, 400, 800];
        let (e, r) = ratios(
            |n| error3(1.0, form, 0.3, 1.0, 1.0, 25.0, 1.0, t, n, true),
            &ns,
        );
        for q in &r {
            assert!((q - 4.0).abs() < 0.6, "{form:?}: errors {e:?} ratios {r:?}");
        }
        let (e_no, r_no) = ratios(
            |n| error3(1.0, form, 0.3, 1.0, 1.0, 25.0, 1.0, t, n, false),
            &ns,
        );
        println!("T2b {form:?} N={ns:?}: errors {e:?} ratios {r:?}; without events {e_no:?}");
        match form {
            // jump law: without event location the error stalls (≥ 10× the
            // located error at the finest step)
            LoosenessForm::Secant => {
                assert!(
                    e_no[3] > 10.0 * e[3],
                    "{form:?}: no events {e_no:?} ({r_no:?}) vs events {e:?}"
                )
            }
            // kink law: without event location convergence is irregular (the
            // ratio leaves 4 ± 0.6 somewhere), with it it is a clean ×4
            LoosenessForm::Continuous => {
                assert!(
                    r_no.iter().any(|q| (q - 4.0).abs() > 0.6),
                    "{form:?}: no events {e_no:?} ({r_no:?})"
                )
            }
        }
    }
}
