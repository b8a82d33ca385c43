//! Shooting on a linear rotor (the paper preset with its faults switched
//! off, `Model::without_faults`), against two independent answers:
//!
//! - the periodic orbit against the harmonic unbalance response of
//!   `rotordyn-linear` (a complex frequency-domain solve): the trapezoidal
//!   rule's orbit differs from it by O(Δt²), checked by the error ratio
//!   over a halving of Δt (4 ± 0.1: the next term is O(Δt⁴), relative
//!   (ΩΔt)² ≈ 2.4e-3 at 128 steps per revolution);
//! - the Floquet multipliers against the closed form of the discrete map:
//!   the trapezoidal rule maps each eigenvalue λ of the state matrix
//!   A = [0 I; −M⁻¹K −M⁻¹(C+ΩG)] (computed here by faer from the assembled
//!   matrices) to ((1 + λh/2)/(1 − λh/2))^N per period, to rounding; and to
//!   exp(λT) as h → 0 (the error falls ×4 per halving for the slow modes).

use faer::{c64, Mat};
use rotordyn_transient::{linear_steady_state, shoot, PeriodMap, ShootingSettings};
use std::time::Instant;

mod common;
use common::{jeffcott, JK, JM, JZETA};

fn linear_paper() -> (rotordyn_fe::RotorSystem, f64) {
    let model = rotordyn_model::presets::get("paper")
        .expect("paper preset")
        .without_faults();
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    assert!(sys.faults.is_empty() && sys.tabulated.is_empty());
    (sys, model.operating.speed_rpm * std::f64::consts::PI / 30.0)
}

fn settings(n: usize) -> ShootingSettings {
    common::exact_shooting(n)
}

/// The state matrix A of the assembled system at Ω.
fn state_matrix(sys: &rotordyn_fe::RotorSystem, omega: f64) -> Mat<f64> {
    use faer::linalg::solvers::Solve;
    let n = sys.dofs.len();
    let lu = sys.m.partial_piv_lu();
    let mk = lu.solve(&sys.k);
    let cg = Mat::<f64>::from_fn(n, n, |i, j| sys.c[(i, j)] + omega * sys.g[(i, j)]);
    let mc = lu.solve(&cg);
    Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| match (i < n, j < n) {
        (true, true) => 0.0,
        (true, false) => f64::from(u8::from(j - n == i)),
        (false, true) => -mk[(i - n, j)],
        (false, false) => -mc[(i - n, j - n)],
    })
}

/// ((I − hA/2)⁻¹(I + hA/2))^N by repeated products.
fn discrete_monodromy(a: &Mat<f64>, h: f64, steps: usize) -> Mat<f64> {
    use faer::linalg::solvers::Solve;
    let d = a.nrows();
    let eye = Mat::<f64>::identity(d, d);
    let minus = &eye - (0.5 * h) * a;
    let plus = &eye + (0.5 * h) * a;
    let step = minus.partial_piv_lu().solve(&plus);
    let mut phi = eye;
    for _ in 0..steps {
        phi = &step * &phi;
    }
    phi
}

/// Condition number σ_max/σ_min of the eigenvector matrix of A (the
/// Bauer–Fike factor of every function of A, the discrete map included).
fn eigenvector_condition(a: &Mat<f64>) -> f64 {
    let evd = a.eigen().expect("eigen");
    let sv = evd.U().to_owned().singular_values().expect("svd");
    let (mx, mn) = sv
        .iter()
        .fold((0.0_f64, f64::INFINITY), |(a, b), s| (a.max(*s), b.min(*s)));
    mx / mn
}

/// Greedy nearest matching: the largest distance of a closed-form value to
/// the nearest unused computed multiplier.
fn worst_match(expected: &[c64], got: &[(f64, f64)]) -> f64 {
    let mut used = vec![false; got.len()];
    let mut worst: f64 = 0.0;
    for e in expected {
        let (k, d) = got
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, g)| (k, (e.re - g.0).hypot(e.im - g.1)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("as many multipliers as eigenvalues");
        used[k] = true;
        worst = worst.max(d);
    }
    worst
}

#[test]
fn linear_orbit_is_the_harmonic_response_to_second_order() {
    let (sys, omega) = linear_paper();
    let n = sys.dofs.len();
    let qhat =
        rotordyn_linear::harmonic_response(&sys, omega, rotordyn_linear::Linearization::Closed)
            .expect("harmonic response");
    // q(0) = Re q̂, q̇(0) = Re(iΩ q̂)
    let reference: Vec<f64> = (0..2 * n)
        .map(|i| {
            if i < n {
                qhat[i].re
            } else {
                -omega * qhat[i - n].im
            }
        })
        .collect();
    let amp = qhat.iter().fold(0.0_f64, |a, z| a.max(z.norm()));
    let mut errors = Vec::new();
    for steps in [128, 256] {
        // start away from the answer: rest
        let orbit = shoot(&sys, omega, &[], &vec![0.0; 2 * n], &settings(steps)).expect("orbit");
        // a linear map: Newton converges in one iteration (to rounding)
        assert!(orbit.iterations <= 2, "iterations {}", orbit.iterations);
        let e = orbit.z[..n]
            .iter()
            .zip(&reference[..n])
            .fold(0.0_f64, |a, (x, r)| a.max((x - r).abs()))
            / amp;
        errors.push(e);
    }
    let ratio = errors[0] / errors[1];
    println!("orbit error / amplitude: {errors:?}, ratio {ratio}");
    assert!(
        (3.9..=4.1).contains(&ratio),
        "ratio {ratio}, errors {errors:?}"
    );
    // and the size: the trapezoidal phase error (ΩΔt)²/12 of the forcing
    // frequency, amplified near resonance; bounded by 10× that here
    let wh = 2.0 * std::f64::consts::PI / 256.0;
    assert!(errors[1] < 10.0 * wh * wh / 12.0 * 100.0, "{errors:?}");
    // the crate's own linear steady state (another solve) agrees with rotordyn-linear
    let z = linear_steady_state(&sys, omega, 0.0).expect("steady state");
    for (a, b) in z.iter().zip(&reference) {
        assert!((a - b).abs() <= 1e-9 * amp * omega.max(1.0), "{a} vs {b}");
    }
}

#[test]
fn linear_multipliers_equal_the_discrete_closed_form() {
    let (sys, omega) = linear_paper();
    let amat = state_matrix(&sys, omega);
    let lambdas = amat.eigenvalues().expect("eigenvalues");
    let kappa = eigenvector_condition(&amat);
    let mut prev_err = f64::NAN;
    for steps in [256, 512] {
        let s = settings(steps);
        let orbit = shoot(&sys, omega, &[], &vec![0.0; 2 * sys.dofs.len()], &s).expect("orbit");
        let h = orbit.period_s / steps as f64;
        let one = c64::new(1.0, 0.0);
        let discrete: Vec<c64> = lambdas
            .iter()
            .map(|&l| ((one + l * (h / 2.0)) / (one - l * (h / 2.0))).powi(steps as i32))
            .collect();
        let got: Vec<(f64, f64)> = orbit
            .floquet
            .multipliers
            .iter()
            .map(|m| (m.re, m.im))
            .collect();
        // the matrix itself: Φ = ((I − hA/2)⁻¹(I + hA/2))^N to rounding
        // (N products of relative error ~ε·cond(I − hA/2) ≲ 1e3 ε each)
        let phic = discrete_monodromy(&amat, h, steps);
        let dphi = (&orbit.monodromy - &phic).norm_l2();
        let rel = dphi / phic.norm_l2();
        let bound = 1e3 * f64::EPSILON * steps as f64;
        println!("N = {steps}: ‖Φ − Φ_closed‖_F/‖Φ_closed‖_F = {rel:.3e} (bound {bound:.1e}), κ(V) = {kappa:.2e}");
        assert!(rel < bound, "N = {steps}: matrix error {rel:e}");
        // the multipliers: the near-isotropic bearing pairs make the
        // eigenvector matrix ill-conditioned (κ(V) ≈ 4e8), so the
        // eigenvalues of any matrix this close to Φ_closed are only as
        // accurate as faer's eigenvalues of Φ_closed itself: the computed
        // multipliers must be within twice that of the closed form
        let worst = worst_match(&discrete, &got);
        let solver: Vec<(f64, f64)> = phic
            .eigenvalues()
            .expect("eigenvalues")
            .iter()
            .map(|z| (z.re, z.im))
            .collect();
        let floor = worst_match(&discrete, &solver);
        let tol = 2.0 * floor + 1e3 * f64::EPSILON;
        println!("N = {steps}: worst |μ − closed form| = {worst:.3e} (eigen-solver floor on Φ_closed {floor:.1e})");
        assert!(worst < tol, "N = {steps}: {worst:e} > {tol:e}");
        assert!(orbit.floquet.stable);
        // h → 0: the slow modes' multipliers approach exp(λT), error ×4 per halving
        let slow: Vec<c64> = lambdas
            .iter()
            .copied()
            .filter(|l| l.norm() * h < 0.05)
            .collect();
        let cont: Vec<c64> = slow.iter().map(|&l| (l * orbit.period_s).exp()).collect();
        let disc_slow: Vec<(f64, f64)> = slow
            .iter()
            .map(|&l| {
                let m = ((one + l * (h / 2.0)) / (one - l * (h / 2.0))).powi(steps as i32);
                (m.re, m.im)
            })
            .collect();
        let err = worst_match(&cont, &disc_slow);
        let err_got = worst_match(&cont, &got);
        println!("N = {steps}: slow modes {} worst |closed − exp(λT)| = {err:.3e} (computed {err_got:.3e})", slow.len());
        if prev_err.is_finite() {
            let r = prev_err / err_got;
            assert!((3.5..=4.5).contains(&r), "exp(λT) convergence ratio {r}");
        }
        prev_err = err_got;
    }
}

/// The same closed form on the L1 Jeffcott rotor (VALIDATION.md L1:
/// m = 10 kg, k = 1e6 N/m, ζ = 0.05, isotropic: a well-conditioned
/// eigenvector matrix), where the multipliers must match to rounding:
/// |δμ| ≤ κ(V)·‖δΦ‖ with κ(V) measured, ‖δΦ‖ ≤ 1e3·N·ε.
#[test]
fn jeffcott_multipliers_equal_the_discrete_closed_form_to_rounding() {
    let sys = jeffcott();
    let omega = 0.9 * (JK / JM).sqrt();
    let amat = state_matrix(&sys, omega);
    let kappa = eigenvector_condition(&amat);
    let lambdas = amat.eigenvalues().expect("eigenvalues");
    for steps in [64, 256] {
        let orbit = shoot(&sys, omega, &[], &[0.0; 4], &settings(steps)).expect("orbit");
        let h = orbit.period_s / steps as f64;
        let one = c64::new(1.0, 0.0);
        let discrete: Vec<c64> = lambdas
            .iter()
            .map(|&l| ((one + l * (h / 2.0)) / (one - l * (h / 2.0))).powi(steps as i32))
            .collect();
        let got: Vec<(f64, f64)> = orbit
            .floquet
            .multipliers
            .iter()
            .map(|m| (m.re, m.im))
            .collect();
        let worst = worst_match(&discrete, &got);
        let tol = kappa * 1e3 * steps as f64 * f64::EPSILON;
        println!("Jeffcott N = {steps}: κ(V) = {kappa:.2}, worst |μ − closed form| = {worst:.3e} (tol {tol:.1e})");
        assert!(worst < tol, "{worst:e}");
        // ζ = 0.05 at Ω = 0.9 ω_n: |μ| = exp(−ζ ω_n T) to O(h²)
        let expect = (-JZETA * (JK / JM).sqrt() * orbit.period_s).exp();
        let lead = orbit.floquet.leading_modulus();
        assert!((lead - expect).abs() < 1e-2 * expect, "{lead} vs {expect}");
    }
}

/// Benchmark for the report (no assertion on time): one period map with
/// and without the monodromy matrix.
#[test]
fn monodromy_cost_relative_to_one_period() {
    let (sys, omega) = linear_paper();
    let z = linear_steady_state(&sys, omega, 0.0).expect("steady state");
    let s = settings(1024);
    let map = PeriodMap::new(&sys, omega, &[], &s.transient, 1, 0.0).expect("map");
    let reps = 5;
    let t = Instant::now();
    for _ in 0..reps {
        map.eval(&z, false).expect("period");
    }
    let plain = t.elapsed().as_secs_f64() / reps as f64;
    let t = Instant::now();
    for _ in 0..reps {
        map.eval(&z, true).expect("period");
    }
    let with = t.elapsed().as_secs_f64() / reps as f64;
    println!("BENCH linear paper {} DOF, 1024 steps: period {plain:.4e} s, with monodromy {with:.4e} s, ratio {:.1}", sys.dofs.len(), with / plain);
    // the monodromy of the linear map is the same whichever way it is
    // computed: propagated (binary powering of the constant step matrix)
    // and by central differences of the map (exact for a linear map up to
    // rounding/ε: 1e-6 of ‖Φ‖ at ε = 1e-6 of the state scale)
    let phi = map.eval(&z, true).expect("period").monodromy.expect("Φ");
    let scale: Vec<f64> = z.iter().map(|x| x.abs().max(1e-9)).collect();
    let fd = map.fd_monodromy(&z, &scale, 1e-3).expect("fd");
    let rel = (&phi - &fd).norm_l2() / phi.norm_l2();
    println!("linear: ‖Φ − Φ_fd‖/‖Φ‖ = {rel:.2e}");
    assert!(rel < 1e-6, "{rel:e}");

    // the paper model with its faults, without event location (the exact
    // tangent's domain), from the linear steady state: cost only
    let model = rotordyn_model::presets::get("paper").expect("paper preset");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    let elements =
        rotordyn_transient::elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
    let map = PeriodMap::new(&sys, omega, &elements, &s.transient, 1, 0.0).expect("map");
    let t = Instant::now();
    for _ in 0..reps {
        map.eval(&z, false).expect("period");
    }
    let plain = t.elapsed().as_secs_f64() / reps as f64;
    let t = Instant::now();
    for _ in 0..reps {
        map.eval(&z, true).expect("period");
    }
    let with = t.elapsed().as_secs_f64() / reps as f64;
    println!("BENCH paper with faults, no event location, 1024 steps: period {plain:.4e} s, with monodromy {with:.4e} s, ratio {:.1}", with / plain);
}
