//! With faults disabled the steady orbit equals the harmonic response
//! (VALIDATION.md L1: Newmark steady state at ≥ 200 steps/rev within 1e-4),
//! checked against the complex solve (K − Ω²M + iΩ(C + ΩG)) X = F with faer.

mod common;

use common::*;
use rotordyn_transient::{simulate, Probe, ProbeQuantity, Start, TransientSettings};

/// Trapezoidal (= average-acceleration Newmark) steady state: with
/// z = e^{iΩh} the scheme maps s → (2/h)(z − 1)/(z + 1) = iΩ̃, Ω̃ = (2/h) tan(Ωh/2),
/// so q_k = Re(X_d e^{iΩt_k}) with (K − Ω̃²M + iΩ̃(C + ΩG)) X_d = F: the exact
/// discrete answer (forcing is sampled exactly at the steps), q̇_k = −Ω̃ Im X_d at Ωt = 2πk.
fn discrete_harmonic(
    sys: &rotordyn_fe::RotorSystem,
    omega: f64,
    n: usize,
) -> (Vec<f64>, Vec<f64>, f64) {
    use faer::{c64, linalg::solvers::Solve, Mat};
    let h = 2.0 * std::f64::consts::PI / (omega * n as f64);
    let wt = 2.0 / h * (omega * h / 2.0).tan();
    let d = sys.dofs.len();
    let a = Mat::<c64>::from_fn(d, d, |i, j| {
        c64::new(
            sys.k[(i, j)] - wt * wt * sys.m[(i, j)],
            wt * (sys.c[(i, j)] + omega * sys.g[(i, j)]),
        )
    });
    let mut f = Mat::<c64>::zeros(d, 1);
    for u in &sys.unbalance {
        let amp = u.magnitude_kg_m * omega * omega;
        let e = c64::new(u.phase_rad.cos(), u.phase_rad.sin());
        f[(u.dof_x, 0)] += e * amp;
        f[(u.dof_y, 0)] += e * c64::new(0.0, -amp);
    }
    let x = a.partial_piv_lu().solve(&f);
    (
        (0..d).map(|i| x[(i, 0)].re).collect(),
        (0..d).map(|i| x[(i, 0)].im).collect(),
        wt,
    )
}

/// (error vs the continuous harmonic response, error vs the exact discrete one)
/// `decay_s`: run length that decays the start transient below 1e-13.
fn steady_error(sys: &rotordyn_fe::RotorSystem, omega: f64, n: usize, decay_s: f64) -> (f64, f64) {
    let dofs = sys.dofs.len();
    let periods = (decay_s * omega / (2.0 * std::f64::consts::PI)).ceil() as usize;
    let settings = TransientSettings {
        steps_per_period: n,
        periods,
        discard_periods: periods - 1,
        probes: (0..dofs)
            .map(|d| Probe {
                dof: d,
                quantity: ProbeQuantity::Displacement,
            })
            .collect(),
        ..Default::default()
    };
    let r = simulate(sys, omega, &settings, &Start::Rest).unwrap();
    let (re, im) = harmonic(sys, omega);
    let amp = re
        .iter()
        .zip(&im)
        .map(|(a, b)| a.hypot(*b))
        .fold(0.0, f64::max);
    // Poincaré samples at Ωt = 2πk: q = Re X, q̇ = −Ω Im X
    let (dre, dim, wt) = discrete_harmonic(sys, omega, n);
    let mut worst: f64 = 0.0;
    let mut worst_d: f64 = 0.0;
    for d in 0..dofs {
        let q = *r.poincare.q[d].last().unwrap();
        let v = *r.poincare.v[d].last().unwrap();
        worst = worst
            .max((q - re[d]).abs() / amp)
            .max((v + omega * im[d]).abs() / (omega * amp));
        worst_d = worst_d
            .max((q - dre[d]).abs() / amp)
            .max((v + wt * dim[d]).abs() / (omega * amp));
    }
    (worst, worst_d)
}

/// L1 Jeffcott at r = 0.5, 0.9, 1.0, 1.1, 2 (closed-form |x|/e checked too):
/// rel 1e-4 against the continuous response at 256 steps/rev off resonance;
/// near resonance the scheme's frequency warp Ω̃/Ω − 1 ≈ (ΩΔt)²/12 is
/// amplified by the resonance (≈ 2.5e-4 at r = 1, N = 512), so N = 1024 is
/// used there, and N = 512 at r = 2 (1.4e-4 at N = 256). Independently, the run must equal the exact discrete steady
/// state (trapezoidal transfer function) to 1e-9: rounding plus the
/// transient left after 80 revolutions (e^{−ζωn·80T} < 1e-13).
#[test]
fn jeffcott_steady_state_matches_harmonic() {
    let sys = jeffcott();
    let wn = (JK / JM).sqrt();
    for (r, closed) in [
        (0.5, 0.332595),
        (0.9, 3.852777),
        (1.0, 10.0),
        (1.1, 5.104077),
        (2.0, 1.330380),
    ] {
        let (re, im) = harmonic(&sys, r * wn);
        assert!(
            (re[0].hypot(im[0]) / JE - closed).abs() < 2e-6,
            "closed form at r={r}"
        );
        let n = if (r - 1.0_f64).abs() < 0.15 {
            1024
        } else if r > 1.5 {
            512
        } else {
            256
        };
        // slowest decay rate ζωn = 15.8 1/s: 2 s gives e^{−31.6} ≈ 2e-14
        let (e, ed) = steady_error(&sys, r * wn, n, 2.0);
        println!("Jeffcott r={r}: N={n} rel error {e:e} (vs exact discrete {ed:e})");
        assert!(e < 1e-4, "r={r}: {e:e}");
        assert!(ed < 1e-9, "r={r}: discrete {ed:e}");
    }
}

/// 4-DOF rotor-like system with gyroscopic coupling, cross-coupled springs
/// and non-proportional damping; unbalance on both nodes with phases.
#[test]
fn gyroscopic_mdof_steady_state_matches_harmonic() {
    let m = mat(4, &[(0, 0, 2.0), (1, 1, 2.0), (2, 2, 1.0), (3, 3, 1.0)]);
    let k = mat(
        4,
        &[
            (0, 0, 3e5),
            (1, 1, 3.2e5),
            (2, 2, 2e5),
            (3, 3, 2e5),
            (0, 2, -1e5),
            (2, 0, -1e5),
            (1, 3, -1e5),
            (3, 1, -1e5),
        ],
    );
    let c = mat(4, &[(0, 0, 40.0), (1, 1, 40.0), (2, 2, 10.0), (3, 3, 25.0)]);
    let g = mat(
        4,
        &[(0, 1, 0.02), (1, 0, -0.02), (2, 3, 0.01), (3, 2, -0.01)],
    );
    let mut sys = system(xy_dofs(2), m, c, k, g);
    for (node, dx, phase) in [(1, 0, 0.0), (2, 2, 1.0)] {
        sys.unbalance.push(rotordyn_fe::UnbalanceLoad {
            node,
            dof_x: dx,
            dof_y: dx + 1,
            magnitude_kg_m: 1e-4,
            phase_rad: phase,
        });
    }
    // slowest modal decay ≥ 4.5 1/s (damping 10..40 N·s/m on 1..2 kg): 7 s → < 3e-14
    let (e, ed) = steady_error(&sys, 250.0, 512, 7.0);
    println!("4-DOF gyroscopic: rel error {e:e} (vs exact discrete {ed:e})");
    assert!(e < 1e-4, "{e:e}");
    assert!(ed < 1e-9, "discrete {ed:e}");
}
