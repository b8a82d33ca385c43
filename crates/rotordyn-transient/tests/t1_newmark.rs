//! VALIDATION.md T1 — Newmark period error (closed form) and energy
//! conservation of an undamped free run.

mod common;

use common::*;
use rotordyn_transient::{simulate, Probe, ProbeQuantity, Scheme, Start, TransientSettings};

/// Undamped ü + ω²u = 0 with ω = 2π (T = 1 s), u₀ = 1, v₀ = 0, N steps per
/// period, 100 periods. Returns (recorded u_k, period ratio estimated from
/// the data by the exact three-term recurrence u_{k+1} + u_{k−1} = 2cos φ u_k
/// of the trapezoidal map, least squares over all steps).
fn run(n: usize) -> (Vec<f64>, f64) {
    let w = 2.0 * std::f64::consts::PI;
    let sys = system(
        y_dof(),
        mat(1, &[(0, 0, 1.0)]),
        mat(1, &[]),
        mat(1, &[(0, 0, w * w)]),
        mat(1, &[]),
    );
    let settings = TransientSettings {
        period_s: Some(1.0),
        steps_per_period: n,
        periods: 100,
        discard_periods: 0,
        probes: vec![Probe {
            dof: 0,
            quantity: ProbeQuantity::Displacement,
        }],
        ..Default::default()
    };
    let r = simulate(
        &sys,
        0.0,
        &settings,
        &Start::State {
            t0_s: 0.0,
            q: vec![1.0],
            v: vec![0.0],
        },
    )
    .unwrap();
    let u = r.probes[0].values.clone();
    let (mut num, mut den) = (0.0, 0.0);
    for k in 1..u.len() - 1 {
        num += u[k] * (u[k + 1] + u[k - 1]);
        den += 2.0 * u[k] * u[k];
    }
    let phi = (num / den).acos();
    let ratio = 2.0 * std::f64::consts::PI / (n as f64 * phi);
    (u, ratio)
}

fn exact_ratio(n: usize) -> f64 {
    let h = 2.0 * std::f64::consts::PI / n as f64;
    (h / 2.0) / (h / 2.0).atan()
}

/// The discrete solution is exactly u_k = cos(kφ), tan(φ/2) = h/2 (no
/// amplitude error): checked to 1e-8 over 100 periods (rounding over ≤ 1e4
/// steps is ~1e-12). Measured period ratio = (h/2)/atan(h/2) to 1e-8;
/// tabulated values 1.00817124, 1.00131456, 1.00032890 to their 8 digits;
/// error ratio 4.00 ± 0.05 when Δt halves (50 → 100 steps).
#[test]
fn t1_period_ratio_exact() {
    for (n, table) in [(20, 1.00817124), (50, 1.00131456), (100, 1.00032890)] {
        let (u, ratio) = run(n);
        let phi = 2.0 * (std::f64::consts::PI / n as f64).atan();
        let worst = u
            .iter()
            .enumerate()
            .map(|(k, &uk)| (uk - (k as f64 * phi).cos()).abs())
            .fold(0.0, f64::max);
        assert!(worst < 1e-8, "N={n}: max |u_k − cos kφ| = {worst:e}");
        assert!(
            (ratio - exact_ratio(n)).abs() < 1e-8,
            "N={n}: ratio {ratio} vs {}",
            exact_ratio(n)
        );
        assert!(
            (ratio - table).abs() < 5e-9,
            "N={n}: ratio {ratio} vs table {table}"
        );
    }
    let (_, r50) = run(50);
    let (_, r100) = run(100);
    let q = (r50 - 1.0) / (r100 - 1.0);
    assert!((q - 4.0).abs() < 0.05, "error ratio {q}");
}

/// Energy conservation of an undamped free run (average acceleration):
/// 2-DOF isotropic rotor with gyroscopic coupling (ΩG does no work) and a
/// cross mass-spring coupling; ½q̇ᵀMq̇ + ½qᵀKq is a discrete invariant, so
/// |ΔT + ΔV| must stay at rounding level: each of the N = 7400 steps may
/// add O(ε) (the step map's entries are rounded once, so the drift is
/// coherent, ≈ N·ε = 1.6e-12); bound 4 N ε ≈ 6.6e-12 relative (HHT-α below
/// loses more than 1e-3), and the energy balance residual likewise.
#[test]
fn t1_energy_conserved_undamped() {
    let sys = system(
        xy_dofs(1),
        mat(2, &[(0, 0, 2.0), (1, 1, 3.0), (0, 1, 0.5), (1, 0, 0.5)]),
        mat(2, &[]),
        mat(2, &[(0, 0, 4e4), (1, 1, 9e4), (0, 1, -1e4), (1, 0, -1e4)]),
        mat(2, &[(0, 1, 0.3), (1, 0, -0.3)]),
    );
    let settings = TransientSettings {
        steps_per_period: 37,
        periods: 200,
        discard_periods: 0,
        ..Default::default()
    };
    let r = simulate(
        &sys,
        150.0,
        &settings,
        &Start::State {
            t0_s: 0.0,
            q: vec![1e-3, -2e-3],
            v: vec![0.1, 0.0],
        },
    )
    .unwrap();
    let e = r.summary.energy.unwrap();
    let e0 = 0.5 * 2.0 * 0.01 + 0.5 * (4e4 * 1e-6 + 9e4 * 4e-6 - 2.0 * 1e4 * -2e-6);
    let bound = 4.0 * 7400.0 * f64::EPSILON;
    assert_eq!(r.summary.steps, 7400);
    assert!(
        (e.delta_kinetic + e.delta_potential).abs() < bound * e0,
        "{e:?}"
    );
    assert!(e.relative_residual < bound, "{e:?}");
    // HHT-α dissipates: the same run loses energy
    let hht = TransientSettings {
        scheme: Scheme::Hht { alpha: -0.1 },
        ..settings
    };
    let r = simulate(
        &sys,
        150.0,
        &hht,
        &Start::State {
            t0_s: 0.0,
            q: vec![1e-3, -2e-3],
            v: vec![0.1, 0.0],
        },
    )
    .unwrap();
    let e = r.summary.energy.unwrap();
    assert!(e.delta_kinetic + e.delta_potential < -1e-3 * e0, "{e:?}");
}
