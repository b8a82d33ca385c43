//! `[[harmonic_forces]]` (issue 16 item 5): a synchronous force
//! A cos(Ωt + φ) on a DOF, through the linear harmonic response, the
//! shooting's linear steady state and the transient run.
//!
//! Reference: the dense complex solve Q_h = (K − Ω²M + iΩ(C + ΩG))⁻¹ F̂ with
//! F̂ = A e^{iφ} on the force's DOF, built here from the assembled matrices
//! and the numbers of the model text (the system is linear, so the force's
//! part is the response with it minus the response without it). The
//! transient run's steady state is compared with the harmonic response at
//! two step sizes: Newmark's error is O(Δt²).

use faer::c64;
use faer::linalg::solvers::Solve;
use faer::Mat;
use rotordyn_study::{Case, CaseConfig, LoadedModel, RunOverrides, VerdictChecks};

const A_N: f64 = 50.0;
const PHASE_DEG: f64 = 30.0;

/// The paper rotor (faults off: linear), with a harmonic force on node 3's x.
fn text(with_force: bool, start: &str) -> String {
    let t = LoadedModel::preset("paper").unwrap().text;
    let t = t.replacen(
        "\nstart = \"rest\"\n",
        &format!("\nstart = \"{start}\"\n"),
        1,
    );
    if !with_force {
        return t;
    }
    format!(
        "{t}\n[[harmonic_forces]]\nnode = 3\ndirection = \"x\"\namplitude = {A_N}\nphase_deg = {PHASE_DEG}\n"
    )
}

fn case(text: &str, steps: usize) -> Case {
    let lm = LoadedModel::from_toml(text, "harmonic.toml").unwrap();
    let config = CaseConfig {
        overrides: RunOverrides {
            revs: Some(12),
            discard: Some(2),
            steps_per_rev: Some(steps),
            ..RunOverrides::default()
        },
        no_faults: true,
        ..CaseConfig::default()
    };
    Case::configure(lm, &config).unwrap()
}

#[test]
fn the_linear_response_to_a_harmonic_force_is_the_dense_complex_solve() {
    let with = case(&text(true, "rest"), 64);
    let without = case(&text(false, "rest"), 64);
    let sys = with.system();
    assert!(sys.tabulated.is_empty() && sys.faults.is_empty());
    let omega = with.speed_rpm() * std::f64::consts::PI / 30.0;
    let lin = rotordyn_fe::linearization_of(with.model());
    let q1 = rotordyn_linear::harmonic_response(sys, omega, lin).unwrap();
    let q0 = rotordyn_linear::harmonic_response(without.system(), omega, lin).unwrap();
    // the reference
    let n = sys.dofs.len();
    let z = Mat::<c64>::from_fn(n, n, |i, j| {
        c64::new(
            sys.k[(i, j)] - omega * omega * sys.m[(i, j)],
            omega * (sys.c[(i, j)] + omega * sys.g[(i, j)]),
        )
    });
    let dof = sys.dofs.index_by_name("node3.x").unwrap();
    let phi = PHASE_DEG.to_radians();
    let f = Mat::<c64>::from_fn(n, 1, |i, _| {
        if i == dof {
            c64::new(A_N * phi.cos(), A_N * phi.sin())
        } else {
            c64::new(0.0, 0.0)
        }
    });
    let qh = z.partial_piv_lu().solve(&f);
    let scale = (0..n).map(|i| qh[(i, 0)].norm()).fold(0.0, f64::max);
    let worst = (0..n)
        .map(|i| (q1[i] - q0[i] - qh[(i, 0)]).norm())
        .fold(0.0, f64::max);
    eprintln!("linear: {worst:.3e} of {scale:.3e}");
    assert!(scale > 1e-7, "the force's response is visible: {scale}");
    // measured 4e-17 of 5.4e-4 m: rounding
    assert!(worst <= 1e-9 * scale, "{worst} of {scale}");
    // the shooting's linear steady state at t = 0 (its own dense solve)
    let z0 = rotordyn_transient::shooting::linear_steady_state(sys, omega, 0.0).unwrap();
    let worst = (0..n).map(|i| (z0[i] - q1[i].re).abs()).fold(0.0, f64::max);
    assert!(worst <= 1e-9 * scale, "shooting: {worst} of {scale}");
}

/// Largest deviation of node3.x from Re(Q e^{iΩt}) over the kept window,
/// relative to |Q| (the run starts on the linear steady state).
fn transient_deviation(steps: usize) -> f64 {
    let c = case(&text(true, "linear-steady"), steps)
        .observe("node3.x")
        .unwrap();
    let sys = c.system();
    let omega = c.speed_rpm() * std::f64::consts::PI / 30.0;
    let lin = rotordyn_fe::linearization_of(c.model());
    let q = rotordyn_linear::harmonic_response(sys, omega, lin).unwrap();
    let run = c.run(&VerdictChecks::default()).unwrap();
    let dof = sys.dofs.index_by_name("node3.x").unwrap();
    let x = run.probe("node3.x").unwrap();
    run.time()
        .iter()
        .zip(x)
        .map(|(&t, &x)| {
            let exact = q[dof].re * (omega * t).cos() - q[dof].im * (omega * t).sin();
            (x - exact).abs() / q[dof].norm()
        })
        .fold(0.0, f64::max)
}

#[test]
fn a_transient_run_reaches_the_harmonic_response_to_second_order() {
    let d256 = transient_deviation(256);
    let d512 = transient_deviation(512);
    eprintln!("transient: {d256:.3e} (256 steps), {d512:.3e} (512)");
    // (ΩΔt)²/12 ≈ 5e-5 at 256 steps per revolution (measured 6.0e-5, and
    // 1.5e-5 at 512)
    assert!(d256 < 3e-4, "{d256}");
    let rate = d256 / d512;
    assert!((3.5..4.5).contains(&rate), "Δt halved: ratio {rate}");
}

#[test]
fn a_bad_harmonic_force_names_line_field_and_range() {
    let t = text(true, "rest");
    for (from, to, field) in [
        (
            "amplitude = 50",
            "amplitude = -1",
            "harmonic_forces[0].amplitude",
        ),
        (
            "node = 3\ndirection",
            "node = 99\ndirection",
            "harmonic_forces[0].node",
        ),
        (
            "phase_deg = 30\n",
            "phase_deg = inf\n",
            "harmonic_forces[0].phase_deg",
        ),
    ] {
        assert!(t.contains(from), "{from}");
        let e = LoadedModel::from_toml(&t.replacen(from, to, 1), "h.toml")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("h.toml:") && e.contains(field), "{e}");
    }
    let e = LoadedModel::from_toml(&t.replacen("\"x\"", "\"z\"", 1), "h.toml")
        .unwrap_err()
        .to_string();
    assert!(e.contains("direction") && e.contains("`x`"), "{e}");
}
