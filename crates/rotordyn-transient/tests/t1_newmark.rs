//! VALIDATION.md T1 — Newmark period error (closed form) and energy
//! conservation of an undamped free run.

mod common;

use common::*;
use rotordyn_transient::{
    simulate, Probe, ProbeQuantity, Propagator, Scheme, Start, TransientSettings,
};

/// Undamped ü + ω²u = 0 with ω = 2π (T = 1 s), u₀ = 1, v₀ = 0, N steps per
/// period, 100 periods. Returns (recorded u_k, period ratio estimated from
/// the data by the exact three-term recurrence u_{k+1} + u_{k−1} = 2cos φ u_k
/// of the trapezoidal map, least squares over all steps).
fn run(n: usize) -> (Vec<f64>, f64) {
    run_with(n, Scheme::default(), Propagator::Auto)
}

/// As [`run`] with another scheme and propagator.
fn run_with(n: usize, scheme: Scheme, propagator: Propagator) -> (Vec<f64>, f64) {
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
        scheme,
        propagator,
        probes: vec![Probe {
            dof: 0,
            quantity: ProbeQuantity::Displacement,
        }],
        // the default bound of a model without elements is 1 m, the
        // start amplitude itself: |cos kφ| may round above it
        divergence_bound: Some(2.0),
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

/// T1, general γ = ½: the recurrence
/// (1 + βh²)(u_{k+1} + u_{k−1}) = (2 − (1 − 2β)h²)u_k gives exactly
/// u_k = cos kφ with cos φ = (1 − (½ − β)h²)/(1 + βh²) (u₁ = cos φ from the
/// start a₀ = −ω²u₀; |z| = 1, no amplitude error), so T̄/T = h/φ, whose
/// expansion is T̄/T = 1 + (β/2 − 1/24)h² + O(h⁴). At N = 50, 100
/// (h ≤ 0.126, inside every member's stability limit, h < √6 for β = 1/12):
/// - u_k = cos kφ to 1e-8 and the measured ratio = h/φ to 1e-11 (rounding
///   over 1e4 steps; measured ≤ 2e-12);
/// - (T̄/T − 1)/h² = β/2 − 1/24 to 0.02·h² (the O(h⁴) coefficient of h/φ,
///   from its series, is −1/480 for β = 1/12, −0.0029 for 1/6, −0.0137 for
///   ¼, −0.0079 for 0.3);
/// - error ratio per halving 50 → 100 = `order_ratio` ± `tol`.
///
/// The physical propagator is forced so that β = ¼ runs the same step code
/// as the other members (Auto would take the modal trapezoidal path).
fn check_general_beta(beta: f64, order_ratio: f64, tol: f64) {
    let tau = 2.0 * std::f64::consts::PI;
    let scheme = Scheme::Newmark { gamma: 0.5, beta };
    let c2 = beta / 2.0 - 1.0 / 24.0;
    let mut err = Vec::new();
    for n in [50usize, 100] {
        let h = tau / n as f64;
        let phi = ((1.0 - (0.5 - beta) * h * h) / (1.0 + beta * h * h)).acos();
        let (u, ratio) = run_with(n, scheme, Propagator::Physical);
        // the whole run was recorded (a divergence stop would truncate it)
        assert_eq!(u.len(), 100 * n, "β={beta} N={n}: run stopped early");
        let worst = u
            .iter()
            .enumerate()
            .map(|(k, &uk)| (uk - (k as f64 * phi).cos()).abs())
            .fold(0.0, f64::max);
        let c = (ratio - 1.0) / (h * h);
        println!("β={beta} N={n}: max |u_k − cos kφ| {worst:.2e}, T̄/T = {ratio:.12} (exact {:.12}), (T̄/T − 1)/h² = {c:.6e} vs {c2:.6e}", h / phi);
        assert!(
            worst < 1e-8,
            "β={beta} N={n}: max |u_k − cos kφ| = {worst:e}"
        );
        assert!(
            (ratio - h / phi).abs() < 1e-11,
            "β={beta} N={n}: ratio {ratio} vs {}",
            h / phi
        );
        assert!((c - c2).abs() < 0.02 * h * h, "β={beta} N={n}: {c} vs {c2}");
        err.push(ratio - 1.0);
    }
    let q = err[0] / err[1];
    println!("β={beta}: error ratio {q}");
    assert!((q - order_ratio).abs() < tol, "β={beta}: error ratio {q}");
}

/// T1 general γ = ½ for the unconditionally stable members β = ¼ (c₂ = 1/12)
/// and β = 0.3 (c₂ = 13/120): error ratio 4 ± 0.05 (measured 3.997).
#[test]
fn t1_period_error_general_beta() {
    check_general_beta(0.25, 4.0, 0.05);
    check_general_beta(0.3, 4.0, 0.05);
}

/// T1 general γ = ½ for β = 1/6 (linear acceleration, c₂ = 1/24, ratio 4 ±
/// 0.05; measured 3.997) and β = 1/12 (Fox–Goodwin, c₂ = 0: fourth order,
/// ratio 16 ± 0.3; measured 16.008), u_k = cos kφ to 1e-8 (measured
/// 2e-11).
///
/// This test found a bug (issue 22): with β < ¼ the physical step drifted
/// from the recurrence (1.7e-3 at β = 1/6, N = 50) until the divergence
/// watch stopped it. The base step map eliminates the start acceleration
/// with the equilibrium, but the next step's predictors read the stored
/// one, whose own recursion a₁ = a₀c(q₁ − q₀ − hv₀) − ((½ − β)/β)·a₀
/// multiplies its rounding by (½ − β)/β > 1 per step for β < ¼; the stored
/// acceleration is now kept at the equilibrium (`commit_accept`).
#[test]
fn t1_period_error_conditionally_stable_beta() {
    check_general_beta(1.0 / 6.0, 4.0, 0.05);
    check_general_beta(1.0 / 12.0, 16.0, 0.3);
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

/// A general Newmark member (γ = 0.6, β = 0.3025: numerically damped, not
/// the trapezoidal rule, so the acceleration-free step map's g₁·C_Ω M⁻¹
/// terms are in play) on a coupled 2-DOF rotor (non-diagonal M, C and K,
/// gyroscopic G, unbalance forcing) equals the textbook acceleration-form
/// recurrence computed here with faer: a₀ = M⁻¹(F₀ − C_Ω v₀ − K q₀);
/// (M + γh C_Ω + βh² K) a₁ = F₁ − C_Ω ṽ − K q̃; q₁ = q̃ + βh² a₁,
/// v₁ = ṽ + γh a₁. Tolerance 1e-9 of the response amplitude over 5 periods
/// of 64 steps (both are the same linear map; rounding alone separates them).
#[test]
fn general_newmark_equals_textbook_recurrence() {
    use faer::{linalg::solvers::Solve, Mat};
    use rotordyn_fe::UnbalanceLoad;
    let (gamma, beta) = (0.6, 0.3025);
    let mut sys = system(
        xy_dofs(1),
        mat(2, &[(0, 0, 2.0), (1, 1, 3.0), (0, 1, 0.4), (1, 0, 0.4)]),
        mat(
            2,
            &[(0, 0, 30.0), (1, 1, 50.0), (0, 1, -10.0), (1, 0, -10.0)],
        ),
        mat(2, &[(0, 0, 4e4), (1, 1, 9e4), (0, 1, -1e4), (1, 0, -1e4)]),
        mat(2, &[(0, 1, 0.3), (1, 0, -0.3)]),
    );
    sys.unbalance.push(UnbalanceLoad {
        node: 1,
        dof_x: 0,
        dof_y: 1,
        magnitude_kg_m: 1e-3,
        phase_rad: 0.7,
    });
    let omega = 150.0;
    let (n_per, periods) = (64, 5);
    let probes = (0..2)
        .flat_map(|dof| {
            [ProbeQuantity::Displacement, ProbeQuantity::Velocity]
                .map(|quantity| Probe { dof, quantity })
        })
        .collect();
    let settings = TransientSettings {
        steps_per_period: n_per,
        periods,
        discard_periods: 0,
        scheme: Scheme::Newmark { gamma, beta },
        energy_check: false,
        probes,
        ..Default::default()
    };
    let (q0, v0) = (vec![1e-3, -2e-3], vec![0.1, 0.05]);
    let r = simulate(
        &sys,
        omega,
        &settings,
        &Start::State {
            t0_s: 0.0,
            q: q0.clone(),
            v: v0.clone(),
        },
    )
    .unwrap();

    // the textbook recurrence
    let h = 2.0 * std::f64::consts::PI / omega / n_per as f64;
    let cg = Mat::<f64>::from_fn(2, 2, |i, j| sys.c[(i, j)] + omega * sys.g[(i, j)]);
    let force = |t: f64| {
        let u = &sys.unbalance[0];
        let amp = u.magnitude_kg_m * omega * omega;
        let th = omega * t + u.phase_rad;
        Mat::<f64>::from_fn(2, 1, |i, _| amp * if i == 0 { th.cos() } else { th.sin() })
    };
    let col = |x: &[f64]| Mat::<f64>::from_fn(2, 1, |i, _| x[i]);
    let mut q = col(&q0);
    let mut v = col(&v0);
    let mut a = sys
        .m
        .partial_piv_lu()
        .solve(force(0.0) - &cg * &v - &sys.k * &q);
    let lhs = &sys.m + &cg * gamma * h + &sys.k * (beta * h * h);
    let lu = lhs.partial_piv_lu();
    let (mut worst, mut scale) = (0.0_f64, 0.0_f64);
    assert_eq!(r.probes[0].values.len(), n_per * periods);
    for k in 0..n_per * periods {
        for dof in 0..2 {
            let (qs, vs) = (&r.probes[2 * dof].values, &r.probes[2 * dof + 1].values);
            worst = worst
                .max((qs[k] - q[(dof, 0)]).abs() * omega)
                .max((vs[k] - v[(dof, 0)]).abs());
            scale = scale.max(q[(dof, 0)].abs() * omega).max(v[(dof, 0)].abs());
        }
        let qt = &q + &v * h + &a * (h * h * (0.5 - beta));
        let vt = &v + &a * (h * (1.0 - gamma));
        let t1 = (k + 1) as f64 * h;
        let a1 = lu.solve(force(t1) - &cg * &vt - &sys.k * &qt);
        q = &qt + &a1 * (beta * h * h);
        v = &vt + &a1 * (gamma * h);
        a = a1;
    }
    println!("worst {worst:e} of scale {scale:e}");
    assert!(
        scale > 0.0 && worst < 1e-9 * scale,
        "worst {worst:e}, scale {scale:e}"
    );
}
