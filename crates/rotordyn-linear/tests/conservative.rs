//! The conservative, non-rotating case (issue 17, item 1): the paper rotor with
//! undamped bearings at exactly 0 rpm hung in faer 0.24's real Schur with
//! Rayleigh beams at 32 or 64 elements and Euler–Bernoulli at 64. Such systems
//! (C = 0, Ω·G = 0, symmetric K and M) now take the symmetric K–M route.
//!
//! References, independent of that route:
//! - the general state-space route at Ω = 1e-9 rad/s (which returns): its
//!   frequencies differ from the Ω = 0 ones by O(Ω·Ip/Id) ≈ 1e-9 relative; it
//!   splits each exactly repeated pair by δ (up to 1.3e-7) and errs by up to
//!   5e-8 at 64 elements (order-520 state matrix, eigenvalue spread ~1e12; see
//!   the h⁴ test below, where it fails). Bound: 1e-8 + 2δ relative at 32
//!   elements, 1e-7 + 2δ at 64;
//! - h⁴ mesh convergence of the symmetric route itself (16/32/64 elements);
//! - ROSS 2.3.0 for 4 elements (`paper_rotor_modal_n4.json`, `n4_undamped`,
//!   0 rpm): 1e-8 relative (VALIDATION.md L4; same matrices to ~1e-15).

mod common;
use common::*;
use rotordyn_linear::*;

/// Preset `paper-ross` with `elements` elements of `theory` and bearing damping `c`.
fn paper(theory: &str, elements: usize, c: f64) -> rotordyn_fe::RotorSystem {
    let t = rotordyn_model::presets::toml("paper-ross").unwrap();
    let t = t
        .replace("theory = \"timoshenko\"", &format!("theory = \"{theory}\""))
        .replace("elements = 4", &format!("elements = {elements}"))
        .replace("c = 2e3", &format!("c = {c:e}"));
    let m = rotordyn_model::Model::from_toml_str(&t, "paper-ross variant").unwrap();
    rotordyn_fe::assemble(&m).unwrap()
}

fn check_against_general(theory: &str, elements: usize, tol: f64) {
    let sys = paper(theory, elements, 0.0);
    let mut solver = ModalSolver::new(&sys, Linearization::Closed).unwrap();
    let at_rest = solver.modal(0.0).unwrap();
    assert_eq!(solver.last_method(), EigenMethod::Symmetric);
    let slow = solver.modal(1e-9).unwrap();
    assert_eq!(solver.last_method(), EigenMethod::General);
    assert_eq!(at_rest.modes.len(), slow.modes.len());
    let mut worst: f64 = 0.0;
    // The lowest 8 modes (four repeated pairs): the Campbell range in use.
    for k in (0..8).step_by(2) {
        let (a, b) = (&slow.modes[k], &slow.modes[k + 1]);
        let split = rel(a.wd_hz, b.wd_hz);
        for m in [&at_rest.modes[k], &at_rest.modes[k + 1]] {
            assert!(
                m.degenerate,
                "{theory} {elements}: mode {k} not flagged degenerate"
            );
            assert_eq!(m.damping_ratio, 0.0);
            let e = rel(m.wd_hz, 0.5 * (a.wd_hz + b.wd_hz));
            worst = worst.max(e);
            assert!(
                e < tol + 2.0 * split,
                "{theory} {elements} mode {k}: {} Hz vs general {} / {} Hz",
                m.wd_hz,
                a.wd_hz,
                b.wd_hz
            );
        }
        // The split members whirl backward then forward, as on the general route.
        assert_eq!(at_rest.modes[k].whirl, Whirl::Backward);
        assert_eq!(at_rest.modes[k + 1].whirl, Whirl::Forward);
        // Exactly repeated roots come out repeated to rounding (ε‖B‖/μ ≈ 1e-8).
        assert!(rel(at_rest.modes[k].wd_hz, at_rest.modes[k + 1].wd_hz) < 1e-8);
    }
    println!("{theory} {elements}: worst relative difference to the general route {worst:.1e}");
}

#[test]
fn rayleigh_32_at_rest_undamped() {
    check_against_general("rayleigh", 32, 1e-8);
}

#[test]
fn rayleigh_64_at_rest_undamped() {
    check_against_general("rayleigh", 64, 1e-7);
}

#[test]
fn euler_bernoulli_64_at_rest_undamped() {
    check_against_general("euler-bernoulli", 64, 1e-7);
}

/// 4 elements at rest, undamped: the symmetric route against ROSS to 1e-8.
#[test]
fn four_elements_against_ross() {
    let Some(r) = reference_json("paper_rotor_modal_n4.json") else {
        return;
    };
    let sys = paper("timoshenko", 4, 0.0);
    let mut solver = ModalSolver::new(&sys, Linearization::Closed).unwrap();
    let res = solver.modal(0.0).unwrap();
    assert_eq!(solver.last_method(), EigenMethod::Symmetric);
    let modes = r["cases"]["n4_undamped"]["0rpm"]["modes"]
        .as_array()
        .unwrap();
    assert!(modes.len() >= 8);
    for (m, rm) in res.modes.iter().zip(modes) {
        let want = rm["wd_hz"].as_f64().unwrap();
        assert!(
            rel(m.wd_hz, want) < 1e-8,
            "{} Hz vs ROSS {want} Hz",
            m.wd_hz
        );
        assert!(rel(m.wn_hz, want) < 1e-8);
    }
}

/// Damped bearings or a spinning rotor keep the general route (results there
/// are unchanged), and the route can be switched off.
#[test]
fn route_selection() {
    let sys = paper("timoshenko", 4, 2e3);
    let mut s = ModalSolver::new(&sys, Linearization::Closed).unwrap();
    s.modal(0.0).unwrap();
    assert_eq!(s.last_method(), EigenMethod::General);
    let und = undamped(&sys);
    let mut s = ModalSolver::new(&und, Linearization::Closed).unwrap();
    s.modal(100.0).unwrap();
    assert_eq!(s.last_method(), EigenMethod::General);
    let opt = EigenOptions {
        symmetric_when_conservative: false,
        ..EigenOptions::default()
    };
    let mut s = ModalSolver::with_options(&und, Linearization::Closed, opt).unwrap();
    s.modal(0.0).unwrap();
    assert_eq!(s.last_method(), EigenMethod::General);
}

/// VALIDATION.md L2: shear-free Hermite elements converge as h⁴, so the error
/// ratio (f₁₆ − f₃₂)/(f₃₂ − f₆₄) tends to 16. On the four lowest pairs the
/// 64-element differences are ~1.3e-6 Hz while the rounding of the symmetric
/// route is ε‖B‖/μ ≈ 4e-9 relative (3e-7 Hz): the ratio must lie in [12, 20]
/// (measured 12.9–16.4). The general route at Ω = 1e-9 rad/s, 64 elements,
/// gives 4.6, 6.3 or negative ratios here: it errs by up to 5e-8.
#[test]
fn h4_convergence_at_rest() {
    for theory in ["rayleigh", "euler-bernoulli"] {
        let f: Vec<Vec<f64>> = [16, 32, 64]
            .iter()
            .map(|&e| {
                let sys = paper(theory, e, 0.0);
                let r = modal(&sys, 0.0, Linearization::Closed).unwrap();
                r.modes.iter().take(8).map(|m| m.wd_hz).collect()
            })
            .collect();
        for k in 0..8 {
            let ratio = (f[0][k] - f[1][k]) / (f[1][k] - f[2][k]);
            println!("{theory} mode {k}: h⁴ error ratio {ratio:.3}");
            assert!(
                (12.0..=20.0).contains(&ratio),
                "{theory} mode {k}: ratio {ratio} ({:?})",
                (f[0][k], f[1][k], f[2][k])
            );
        }
    }
}
