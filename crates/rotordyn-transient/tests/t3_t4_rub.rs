//! VALIDATION.md T3 (Jeffcott rub contact onset) and T4 (second order with
//! a continuous contact law).

mod common;

use common::*;
use rotordyn_fe::{FrictionLaw, NormalLaw};
use rotordyn_transient::{simulate, Start, TransientSettings};

/// Does a run at Ω starting on the linear steady state touch the stator?
fn contacts(clearance: f64, omega: f64) -> bool {
    let mut sys = jeffcott();
    sys.faults.push(rub(
        clearance,
        NormalLaw::Linear { k_r: 1e6 },
        0.1,
        FrictionLaw::Eq8,
    ));
    let (q, v) = harmonic_state(&sys, omega, 0.0);
    let settings = TransientSettings {
        steps_per_period: 128,
        periods: 6,
        discard_periods: 1,
        ..Default::default()
    };
    let r = simulate(&sys, omega, &settings, &Start::State { t0_s: 0.0, q, v }).unwrap();
    r.summary.state_time[0].time_s[1].1 > 0.0
}

/// T3: clearance 5e-4 m, first contact at 292.568148 and 348.848886 rad/s
/// within 0.1 %. Speed is stepped through steady states (each run starts on
/// the linear steady state, as a caller would) in 0.5 % steps towards the
/// resonance from both sides, then the bracket is bisected to 0.01 %.
#[test]
fn t3_contact_onset_speeds() {
    let c = 5e-4;
    let wn = (JK / JM).sqrt();
    for (from, towards, expect) in [(0.85 * wn, wn, 292.568148), (1.25 * wn, wn, 348.848886)] {
        let mut prev = from;
        assert!(!contacts(c, prev));
        let step = 0.005 * (towards - from).signum() * wn;
        let mut cur = prev + step;
        while !contacts(c, cur) {
            prev = cur;
            cur += step;
            assert!((cur - towards) * step.signum() < 0.0, "no contact found");
        }
        let (mut free, mut touch) = (prev, cur);
        while (touch - free).abs() > 1e-4 * expect {
            let mid = 0.5 * (free + touch);
            if contacts(c, mid) {
                touch = mid;
            } else {
                free = mid;
            }
        }
        let rel = (touch - expect).abs() / expect;
        println!("T3 onset {touch:.6} rad/s vs {expect} (rel {rel:.2e})");
        assert!(rel < 1e-3, "onset {touch} vs {expect}");
    }
}

/// Poincaré point (x, y, ẋ/Ω, ẏ/Ω) after 40 revolutions from rest of a
/// gravity-loaded Jeffcott rotor with a partial rub (linear normal law, Eq. 8
/// friction f = 0.1: a continuous force law), N steps per revolution.
fn poincare_point(n: usize) -> [f64; 4] {
    let mut sys = jeffcott();
    sys.gravity = vec![0.0, -JM * 9.81];
    sys.faults.push(rub(
        4.5e-4,
        NormalLaw::Linear { k_r: 1e6 },
        0.1,
        FrictionLaw::Eq8,
    ));
    let omega = 0.9 * (JK / JM).sqrt();
    let settings = TransientSettings {
        steps_per_period: n,
        periods: 40,
        discard_periods: 39,
        ..Default::default()
    };
    let r = simulate(&sys, omega, &settings, &Start::Rest).unwrap();
    let st = &r.summary.state_time[0].time_s;
    assert!(
        st[0].1 > 0.0 && st[1].1 > 0.0,
        "partial rub expected: {st:?}"
    );
    let p = &r.poincare;
    let k = p.t.len() - 1;
    [p.q[0][k], p.q[1][k], p.v[0][k] / omega, p.v[1][k] / omega]
}

/// T4: the error against a reference at N = 2048 falls ×4 per halving (order
/// 1.9–2.1) at N = 64, 128, 256. The reference's own error (≈ e₂₅₆/64) biases
/// the last order by < 0.03.
#[test]
fn t4_second_order_with_contact() {
    let reference = poincare_point(2048);
    let err = |n: usize| {
        let p = poincare_point(n);
        (0..4)
            .map(|i| (p[i] - reference[i]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let e: Vec<f64> = [64, 128, 256].iter().map(|&n| err(n)).collect();
    let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
    println!("T4 errors {e:?} orders {orders:?}");
    for o in &orders {
        assert!((1.9..=2.1).contains(o), "errors {e:?} orders {orders:?}");
    }
}
