//! Speed-dependent (tabulated) bearings: K(Ω) is re-evaluated at every speed.
//!
//! A 2-DOF Jeffcott mass m = 10 kg held only by a tabulated isotropic bearing with
//! k(Ω) = k0 + k1·Ω (exactly linear between the table's two speeds, so linear
//! interpolation is exact), no damping: ωn(Ω) = √(k(Ω)/m); the 1X critical speed
//! solves mΩ² = k0 + k1·Ω; the unbalance response is |x| = UΩ²/|k(Ω) − mΩ²|.

mod common;
use common::*;
use rotordyn_fe::{Direction, DofMap, TabulatedBearing, UnbalanceLoad};
use rotordyn_linear::*;
use std::f64::consts::PI;

const M: f64 = 10.0;
const K0: f64 = 5e5;
const K1: f64 = 1000.0;
const U: f64 = 1e-3;

fn system() -> rotordyn_fe::RotorSystem {
    let mut map = DofMap::new();
    let ix = push_node(&mut map, 1, &[Direction::X, Direction::Y]);
    let mut s = blank(map);
    s.m[(0, 0)] = M;
    s.m[(1, 1)] = M;
    let k_end = K0 + K1 * 1000.0;
    s.tabulated.push(TabulatedBearing {
        dof_x: ix[0],
        dof_y: ix[1],
        outer: None,
        speeds_rad_s: vec![0.0, 1000.0],
        k: vec![[K0, 0.0, 0.0, K0], [k_end, 0.0, 0.0, k_end]],
        c: vec![[0.0; 4], [0.0; 4]],
    });
    s.unbalance.push(UnbalanceLoad {
        node: 1,
        dof_x: ix[0],
        dof_y: ix[1],
        magnitude_kg_m: U,
        phase_rad: 0.0,
    });
    s
}

/// Modal and Campbell frequencies follow √(k(Ω)/m) (1e-12 relative).
#[test]
fn frequencies_follow_the_table() {
    let sys = system();
    let speeds: Vec<f64> = (0..=10).map(|i| 90.0 * i as f64).collect();
    let camp = campbell(&sys, &speeds, 2, Linearization::Closed).unwrap();
    for (k, &w) in speeds.iter().enumerate() {
        let wn = ((K0 + K1 * w) / M).sqrt();
        let r = modal(&sys, w, Linearization::Closed).unwrap();
        assert!(rel(r.modes[0].wd_hz * 2.0 * PI, wn) < 1e-12, "modal Ω={w}");
        for t in &camp.tracks {
            assert!(
                rel(t.frequencies_hz[k] * 2.0 * PI, wn) < 1e-12,
                "campbell Ω={w}"
            );
        }
    }
}

/// Critical speed: Ω = (k1 + √(k1² + 4 m k0)) / (2m) = 279.128785 rad/s (closed
/// form), to the root finder's 1e-10.
#[test]
fn critical_speed_with_speed_dependent_stiffness() {
    let sys = system();
    let exact = (K1 + (K1 * K1 + 4.0 * M * K0).sqrt()) / (2.0 * M);
    let res = critical_speeds(&sys, (10.0, 900.0), Linearization::Closed, 1).unwrap();
    assert_eq!(res.undamped.len(), 2, "{:?}", res.undamped);
    for c in &res.undamped {
        assert!(
            rel(c.speed_rad_s, exact) < 1e-9,
            "{} vs {exact}",
            c.speed_rad_s
        );
    }
}

/// Unbalance response |x| = UΩ²/|k(Ω) − mΩ²| (1e-12 relative).
#[test]
fn unbalance_with_speed_dependent_stiffness() {
    let sys = system();
    let speeds = [50.0, 150.0, 400.0, 800.0];
    let res = unbalance_response(&sys, &speeds, &[1], Linearization::Closed).unwrap();
    for (k, &w) in speeds.iter().enumerate() {
        let exact = U * w * w / (K0 + K1 * w - M * w * w).abs();
        assert!(rel(res.nodes[0].amplitude_x_m[k], exact) < 1e-12, "Ω={w}");
        // Below the critical speed the response is in phase, above it in antiphase.
        let lag = res.nodes[0].phase_lag_x_deg[k];
        let expect = if M * w * w < K0 + K1 * w { 0.0 } else { 180.0 };
        assert!((lag - expect).abs() < 1e-9, "Ω={w}: lag {lag}");
    }
}
