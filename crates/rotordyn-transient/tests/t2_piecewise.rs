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
/// T = π/ω1 + π/ω2 = 3.788038764e-3 s for any amplitude. With events the
/// error ratio per halving is 4 ± 0.15 (second order; the O(h³) remainder
/// shifts it by ~2c·h: measured 4.27 from N = 1600, then 4.07 and 4.04, so
/// the sequence is N = 3200, 6400, 12800; at 25600 the error, 5e-7 of the
/// amplitude, nears the event and Newton tolerances and the ratio drifts to
/// 4.4). Without events the
/// kink inside a step costs O(h) per crossing: the error falls only ×2 per
/// halving (2 ± 0.5, measured ≈ 1.9) and ends > 4× the located one.
#[test]
fn t2a_bilinear() {
    let (m, k1, k2): (f64, f64, f64) = (1.1, 8e5, 1e9);
    let t = std::f64::consts::PI * ((m / k1).sqrt() + (m / k2).sqrt());
    assert!((t - 3.788038764e-3).abs() < 1e-12);
    // gap δ = 1 m: the [0, δ] piece (k1) covers every y ≥ 0 reached here
    let ns = [3200, 6400, 12800];
    let (e, r) = ratios(
        |n| error(m, LoosenessForm::Continuous, 1.0, k1, k2, 0.1, t, n, true),
        &ns,
    );
    for q in &r {
        assert!((q - 4.0).abs() < 0.15, "errors {e:?} ratios {r:?}");
    }
    let (e_no, r_no) = ratios(
        |n| error(m, LoosenessForm::Continuous, 1.0, k1, k2, 0.1, t, n, false),
        &ns,
    );
    println!("T2a N={ns:?}: errors {e:?}, ratios {r:?}; without events {e_no:?} ratios {r_no:?}");
    // kink law without event location: first order, and a larger error
    for q in &r_no {
        assert!((q - 2.0).abs() < 0.5, "no events {e_no:?} ({r_no:?})");
    }
    assert!(e_no[2] > 4.0 * e[2], "no events {e_no:?} vs events {e:?}");
}

/// (b) gap law, m = 1, δ = 0.3, released at y = 0 with v = 1, one-sided
/// stop (VALIDATION.md T2(b): k1 = 1 for y ≤ δ, below 0 too, k2 = 25
/// above δ; the three-piece law with kf3 = kf2 = 1, kf1 + kf2 = 25): kink
/// law T = 4.354170754218, jump law T = 3.977554558343.
/// With events: ratio 4 ± 0.15 (measured 3.88–3.98, the O(h³) remainder
/// ≈ 3 % at N = 100 halving with N). Without events (VALIDATION.md: the
/// error stalls at 1e-5 to 1e-2, worst for the jump law): the jump law's
/// error stays ≥ 1e-2 at every N and falls less than ×8 over three
/// halvings (first order at best would be ×8, events give ×60; measured
/// 0.136 → 0.038, ×3.6); the kink law converges irregularly (ratios
/// spread by more than ×2; measured 1.9, 3.1, 9.1).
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
            assert!(
                (q - 4.0).abs() < 0.15,
                "{form:?}: errors {e:?} ratios {r:?}"
            );
        }
        let (e_no, r_no) = ratios(
            |n| error3(1.0, form, 0.3, 1.0, 1.0, 25.0, 1.0, t, n, false),
            &ns,
        );
        println!("T2b {form:?} N={ns:?}: errors {e:?} ratios {r:?}; without events {e_no:?}");
        match form {
            LoosenessForm::Secant => {
                assert!(
                    e_no.iter().all(|&x| x >= 1e-2) && e_no[0] / e_no[3] < 8.0,
                    "{form:?}: no events {e_no:?} ({r_no:?}) vs events {e:?}"
                );
                assert!(e_no[3] > 100.0 * e[3], "{e_no:?} vs {e:?}");
            }
            LoosenessForm::Continuous => {
                let (lo, hi) = r_no
                    .iter()
                    .fold((f64::INFINITY, 0.0f64), |(a, b), &q| (a.min(q), b.max(q)));
                assert!(hi / lo > 2.0, "{form:?}: no events {e_no:?} ({r_no:?})");
            }
        }
    }
}

/// (b) two-sided variant (VALIDATION.md T2(b)): k1 = 1 on [0, δ], k2 = 25
/// for y < 0 and y > δ (three-piece with kf3 = 25, kf1 + kf2 = 25), same
/// release: kink T = 1.840896631, jump T = 1.464280436 (RK45, rtol 1e-12;
/// ten digits, far below the errors checked here). With events the error
/// falls ×4 per halving (4 ± 0.15) and stays below the one-step error
/// scale (< 1e-2 at N = 100).
#[test]
fn t2b_two_sided_gap_laws() {
    for (form, t) in [
        (LoosenessForm::Continuous, 1.840896631),
        (LoosenessForm::Secant, 1.464280436),
    ] {
        let ns = [100, 200, 400, 800];
        let (e, r) = ratios(
            |n| error3(1.0, form, 0.3, 1.0, 25.0, 25.0, 1.0, t, n, true),
            &ns,
        );
        println!("T2b two-sided {form:?} N={ns:?}: errors {e:?} ratios {r:?}");
        assert!(e[0] < 1e-2, "{form:?}: {e:?}");
        for q in &r {
            assert!(
                (q - 4.0).abs() < 0.15,
                "{form:?}: errors {e:?} ratios {r:?}"
            );
        }
    }
}
