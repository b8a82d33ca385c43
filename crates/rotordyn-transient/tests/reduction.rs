//! Craig–Bampton reduction (`TransientSettings::reduction`):
//! (a) the complete basis (N = n − m) reproduces the full run to rounding;
//! (b) the reduced model's natural frequencies (boundary free) converge from
//!     above to the full model's as N grows (Rayleigh–Ritz on nested bases),
//!     against eigenvalues of the full K, M computed independently here
//!     (general eigenvalues of M⁻¹K, no Cholesky, no reduction code);
//! (c) the documented accuracy check: paper preset refined to 32 shaft
//!     elements (133 DOF), 4500 rpm, rub k_r = 5e6 N/m, N = 20.

use faer::Mat;
use rotordyn_fe::RotorSystem;
use rotordyn_transient::reduction::boundary_dofs;
use rotordyn_transient::{
    elements_from_faults, lyapunov_two_trajectory, simulate, CraigBampton, LyapunovSettings, Probe,
    ProbeQuantity, Propagator, Start, TimeResponse, TransientError, TransientSettings,
};

fn paper(elements: usize) -> (RotorSystem, f64) {
    let text = rotordyn_model::presets::toml("paper")
        .expect("paper preset")
        .replace("elements = 4", &format!("elements = {elements}"));
    let model = rotordyn_model::Model::from_toml_str(&text, "paper").expect("parses");
    let sys = rotordyn_fe::assemble(&model).expect("assembles");
    (sys, 4500.0 * std::f64::consts::PI / 30.0)
}

/// (rub x, rub y, pedestal y, disk 1 x, disk 1 y): the first three are the
/// boundary DOFs, the disk-1 DOFs are interior (recovered through T).
fn watched(sys: &RotorSystem) -> [usize; 5] {
    let elements = elements_from_faults(&sys.faults, &sys.dofs).unwrap();
    let rub = elements
        .iter()
        .find(|e| e.name().starts_with("rub"))
        .unwrap();
    let loose = elements
        .iter()
        .find(|e| e.name().starts_with("looseness"))
        .unwrap();
    // disk 1 at z = 0.16 m of 0.64 m: node 1 + elements/4
    let n_el = (sys.dofs.nodes().len() - 2) as f64; // shaft nodes − 1 (pedestal node excluded)
    let node1 = 1 + (n_el / 4.0).round() as usize;
    let dx = sys.dofs.index_by_name(&format!("node{node1}.x")).unwrap();
    let dy = sys.dofs.index_by_name(&format!("node{node1}.y")).unwrap();
    [rub.dofs()[0], rub.dofs()[1], loose.dofs()[0], dx, dy]
}

fn settings(
    sys: &RotorSystem,
    periods: usize,
    discard: usize,
    modes: Option<usize>,
) -> TransientSettings {
    TransientSettings {
        steps_per_period: 256,
        periods,
        discard_periods: discard,
        probes: watched(sys)
            .iter()
            .flat_map(|&dof| {
                [ProbeQuantity::Displacement, ProbeQuantity::Velocity]
                    .map(|quantity| Probe { dof, quantity })
            })
            .collect(),
        reduction: modes,
        // the reduced model always steps with the physical propagator: the
        // full run takes the same path, so the two differ only by the basis
        propagator: Propagator::Physical,
        ..Default::default()
    }
}

/// max |a − b| / max |b| over two equally long series.
fn rel_diff(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = b.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
    let d = a
        .iter()
        .zip(b)
        .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
    if scale > 0.0 {
        d / scale
    } else {
        d
    }
}

fn run(sys: &RotorSystem, omega: f64, s: &TransientSettings) -> TimeResponse {
    let r = simulate(sys, omega, s, &Start::Rest).expect("run");
    assert!(r.diverged.is_none(), "{:?}", r.diverged);
    r
}

/// Largest difference (relative to each series' amplitude) of the
/// displacement probes, and of the velocity probes and element outputs.
fn probe_diffs(a: &TimeResponse, b: &TimeResponse, label: &str) -> (f64, f64) {
    let (mut disp, mut other) = (0.0_f64, 0.0_f64);
    for (pa, pb) in a.probes.iter().zip(&b.probes) {
        assert_eq!(pa.name, pb.name);
        let d = rel_diff(&pa.values, &pb.values);
        println!("{label}: {} rel diff {d:.2e}", pa.name);
        if pa.name.starts_with("node") && !pa.name.ends_with(".vel") {
            disp = disp.max(d);
        } else if !pa.name.ends_with(".state") {
            other = other.max(d);
        }
    }
    (disp, other)
}

/// With N = n − m_b the basis is complete (T invertible) and the reduced run
/// is the full one in other coordinates. Measured (12 revolutions, 4500 rpm,
/// events on): probes agree to ≤ 6e-8 of their amplitude (21 and 69 DOF),
/// element outputs to ≤ 5e-7. That is the solver's own noise floor on this
/// model, not a reduction error: the chattering pedestal (≈ 140 located
/// crossings per revolution, kf3 = 1e9 N/m) amplifies rounding, and the
/// full model alone moves by 6.5e-7 when only its Newton tolerance goes
/// from 1e-10 to 1e-12. (Without event location a 1e-18 m start
/// perturbation changes the full run by 8 %, so that mode is not compared.)
#[test]
fn complete_basis_reproduces_the_full_run() {
    for elements in [4, 16] {
        let (sys, omega) = paper(elements);
        let n = sys.dofs.len();
        // boundary: rub x, y, pedestal y + x, y at the three bearings
        let mb = 9;
        let full = run(&sys, omega, &settings(&sys, 12, 8, None));
        let red = run(&sys, omega, &settings(&sys, 12, 8, Some(n - mb)));
        let info = red.summary.reduction.clone().expect("reduction reported");
        assert_eq!((info.full_dofs, info.boundary_dofs), (n, mb));
        assert_eq!((info.modes, info.reduced_dofs), (n - mb, n));
        assert!(full.summary.reduction.is_none());
        let (disp, other) = probe_diffs(&red, &full, &format!("{n} DOF complete basis"));
        assert!(disp < 1e-7, "{n} DOF: displacements differ by {disp:e}");
        assert!(
            other < 2e-6,
            "{n} DOF: velocities / outputs differ by {other:e}"
        );
        // physical final state and Poincaré samples
        assert_eq!(red.final_state.q.len(), n);
        assert!(rel_diff(&red.final_state.q, &full.final_state.q) < 2e-7);
        assert!(rel_diff(&red.final_state.v, &full.final_state.v) < 2e-6);
        assert_eq!(red.poincare.dofs, full.poincare.dofs);
        for (j, (a, b)) in red.poincare.q.iter().zip(&full.poincare.q).enumerate() {
            let amp = full.probes[2 * j]
                .values
                .iter()
                .fold(0.0_f64, |m, x| m.max(x.abs()));
            let d = a
                .iter()
                .zip(b)
                .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(
                d < 2e-7 * amp,
                "Poincaré {}: {d:e} of {amp:e}",
                full.poincare.dofs[j]
            );
        }
        // the energy balance is invariant under q = Tη
        let (ef, er) = (
            full.summary.energy.clone().unwrap(),
            red.summary.energy.clone().unwrap(),
        );
        assert!(
            (ef.work_unbalance - er.work_unbalance).abs() < 1e-6 * ef.work_unbalance.abs(),
            "{ef:?} vs {er:?}"
        );
        assert!((ef.dissipated - er.dissipated).abs() < 1e-6 * ef.dissipated.abs());
        assert!(er.relative_residual < 1e-5, "{er:?}");
    }
}

/// Natural frequencies (Hz) of (K, M), ascending, computed here with faer's
/// own Cholesky (M = LLᵀ) and symmetric eigenvalue solver on L⁻¹KL⁻ᵀ
/// (independently of the reduction code).
fn natural_frequencies(k: &Mat<f64>, m: &Mat<f64>) -> Vec<f64> {
    use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
    use faer::{Par, Side};
    let l = m
        .llt(Side::Lower)
        .expect("M positive definite")
        .L()
        .to_owned();
    let mut x = Mat::<f64>::from_fn(k.nrows(), k.ncols(), |i, j| 0.5 * (k[(i, j)] + k[(j, i)]));
    solve_lower_triangular_in_place(l.as_ref(), x.as_mut(), Par::Seq);
    let mut a = x.transpose().to_owned();
    solve_lower_triangular_in_place(l.as_ref(), a.as_mut(), Par::Seq);
    let a = Mat::<f64>::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    let w2 = a
        .self_adjoint_eigenvalues(Side::Lower)
        .expect("eigenvalues");
    w2.iter()
        .map(|&x| x.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
        .collect()
}

/// Ritz values on the nested Craig–Bampton bases: upper bounds of the full
/// model's natural frequencies (boundary free, undamped, not spinning),
/// non-increasing in N. Measured on the 69-DOF mesh (boundary 9), lowest
/// six: relative errors ≤ 7.7e-2 (N = 4), 2.3e-3 (8), 1.6e-4 (16), 3.9e-6
/// (30), rounding with the complete basis.
#[test]
fn reduced_frequencies_converge_from_above() {
    let (sys, omega) = paper(16);
    let n = sys.dofs.len();
    let boundary = boundary_dofs(&sys, omega, &watched(&sys)[..3]);
    let k = sys.k_at(omega);
    let full = natural_frequencies(&k, &sys.m);
    let lowest = 6;
    let mut prev = vec![f64::INFINITY; lowest];
    for modes in [4, 8, 16, 30, n - boundary.len()] {
        let cb = CraigBampton::at_speed(&sys, omega, &boundary, modes).unwrap();
        let red = natural_frequencies(&cb.reduce_matrix(&k), &cb.reduce_matrix(&sys.m));
        let err: Vec<f64> = (0..lowest).map(|r| red[r] / full[r] - 1.0).collect();
        println!("N = {modes}: relative errors {err:?}");
        for r in 0..lowest {
            // Ritz values are upper bounds, non-increasing on nested bases
            // (within the eigensolver's rounding, ≈ 1e-9 for the lowest
            // mode next to the highest at ≈ 2e5 Hz)
            assert!(err[r] > -3e-9, "N = {modes}, mode {r}: {err:?}");
            assert!(red[r] <= prev[r] * (1.0 + 1e-9), "N = {modes}, mode {r}");
        }
        prev = red[..lowest].to_vec();
        let bound = match modes {
            4 => 0.2,
            8 => 1e-2,
            16 => 1e-3,
            30 => 2e-5,
            _ => 3e-9,
        };
        assert!(err.iter().all(|e| *e < bound), "N = {modes}: {err:?}");
    }
}

#[test]
fn invalid_mode_counts_are_refused() {
    let (sys, omega) = paper(4);
    let n = sys.dofs.len();
    for bad in [0, n - 8, n + 5] {
        let s = TransientSettings {
            periods: 2,
            discard_periods: 1,
            reduction: Some(bad),
            ..Default::default()
        };
        let e = simulate(&sys, omega, &s, &Start::Rest).unwrap_err();
        assert!(
            matches!(
                e,
                TransientError::InvalidSetting {
                    field: "reduction",
                    ..
                }
            ),
            "{bad}: {e}"
        );
    }
}

#[test]
fn start_state_is_projected_onto_the_basis() {
    // A start state in the span of T is reproduced exactly (physical q of
    // the reduced run at t₀); one outside loses only the discarded modes.
    let (sys, omega) = paper(16);
    let n = sys.dofs.len();
    let boundary = boundary_dofs(&sys, omega, &watched(&sys)[..3]);
    let cb = CraigBampton::at_speed(&sys, omega, &boundary, 10).unwrap();
    let eta: Vec<f64> = (0..cb.reduced_dofs())
        .map(|i| 1e-6 * ((i as f64) * 0.7).sin())
        .collect();
    let q = cb.recover(&eta);
    let back = cb.project(&q);
    assert!(rel_diff(&back, &eta) < 1e-12, "{back:?} vs {eta:?}");
    let s = TransientSettings {
        periods: 1,
        discard_periods: 0,
        steps_per_period: 64,
        reduction: Some(10),
        ..Default::default()
    };
    let start = Start::State {
        t0_s: 0.0,
        q: q.clone(),
        v: vec![0.0; n],
    };
    let r = simulate(&sys, omega, &s, &start).unwrap();
    // first Poincaré sample is the start state, physical
    for (j, name) in r.poincare.dofs.iter().enumerate() {
        let d = sys.dofs.index_by_name(name).unwrap();
        assert_eq!(r.poincare.q[j][0], q[d], "{name}");
    }
}

/// The documented accuracy check (crate docs): paper preset with 32 shaft
/// elements (133 DOF), 4500 rpm, rub k_r = 5e6 N/m, N = 20 modes (29
/// coordinates), 60 revolutions from rest, the last 10 compared with the
/// full model at 256 steps/rev. The rub barely grazes here (orbit radius ≈
/// the 210 µm clearance), the most sensitive regime. Measured: orbit of
/// the rub node (disk 2) and of disk 1 within 4.2e-4 of the orbit
/// amplitude, pedestal y within 7.4e-3 of its amplitude, Poincaré points
/// within 7e-4 of the amplitude; the same or smaller than the full model's
/// own time-step error (full at Δt vs Δt/2: 1.9e-4 and 3.1e-2).
#[test]
fn accuracy_check_133_dof_20_modes() {
    let (sys, omega) = paper(32);
    assert_eq!(sys.dofs.len(), 133);
    let full = run(&sys, omega, &settings(&sys, 60, 50, None));
    let red = run(&sys, omega, &settings(&sys, 60, 50, Some(20)));
    let mut half = settings(&sys, 60, 50, None);
    half.steps_per_period = 512;
    half.decimation = 2;
    let fine = run(&sys, omega, &half);
    assert_eq!(red.summary.reduction.as_ref().unwrap().reduced_dofs, 29);
    let diff = |a: &TimeResponse, name: &str| -> f64 {
        let pa = a.probes.iter().find(|p| p.name == name).unwrap();
        let pf = full.probes.iter().find(|p| p.name == name).unwrap();
        rel_diff(&pa.values, &pf.values)
    };
    let w = watched(&sys);
    let names: Vec<String> = w.iter().map(|&d| sys.dofs.name(d)).collect();
    for (k, name) in names.iter().enumerate() {
        let (dr, dt) = (diff(&red, name), diff(&fine, name));
        println!("{name}: reduction {dr:.2e}, full Δt/2 {dt:.2e}");
        // orbit DOFs (rub node, disk 1) and the pedestal
        let tol = if k == 2 { 2e-2 } else { 1e-3 };
        assert!(dr < tol, "{name}: {dr:e}");
        assert!(
            dr < 3.0 * dt,
            "{name}: reduction error {dr:e} vs time-step error {dt:e}"
        );
    }
    for (j, name) in full.poincare.dofs.iter().enumerate() {
        let pf = full.probes.iter().find(|p| &p.name == name).unwrap();
        let amp = pf.values.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        let d = red.poincare.q[j]
            .iter()
            .zip(&full.poincare.q[j])
            .fold(0.0_f64, |m, (x, y)| m.max((x - y).abs()));
        println!("Poincaré {name}: {:.2e} of the amplitude", d / amp);
        assert!(d < 2e-3 * amp, "Poincaré {name}: {d:e} of {amp:e}");
    }
    let max_force = |r: &TimeResponse| {
        r.summary
            .output_extrema
            .iter()
            .find(|e| e.output == "normal_force")
            .unwrap()
            .max
    };
    let (ff, fr) = (max_force(&full), max_force(&red));
    println!("largest rub normal force: full {ff:.4} N, reduced {fr:.4} N");
    assert!(ff > 0.0 && (fr - ff).abs() < 0.1 * ff);
}

/// `lyapunov_two_trajectory` on the reduced model: the physical start
/// perturbation is projected (exactly, with the complete basis) and the
/// separation is measured on the recovered physical states, so d₀ and the
/// exponent match the full model's.
#[test]
fn lyapunov_uses_physical_states() {
    let (sys, omega) = paper(4);
    let n = sys.dofs.len();
    let s = TransientSettings {
        steps_per_period: 256,
        periods: 10,
        discard_periods: 6,
        ..Default::default()
    };
    // d₀ = 1e-3 L: well above the ≈ 5e-8-of-amplitude noise floor of the
    // chattering pedestal (with the default 1e-6 L both estimates are noise)
    let lyap = LyapunovSettings {
        periods: 8,
        relative_separation: 1e-3,
        ..Default::default()
    };
    let full = lyapunov_two_trajectory(&sys, omega, &s, &Start::Rest, &lyap).unwrap();
    let reduced = TransientSettings {
        reduction: Some(n - 9),
        ..s.clone()
    };
    let red = lyapunov_two_trajectory(&sys, omega, &reduced, &Start::Rest, &lyap).unwrap();
    println!(
        "d0 {:e} vs {:e}; λ {} vs {}",
        full.d0, red.d0, full.exponent_per_s, red.exponent_per_s
    );
    assert!((red.d0 - full.d0).abs() < 1e-6 * full.d0);
    assert!(
        // measured 1.5 % (λ ≈ −25 1/s): over 8 periods the chattering
        // pedestal still leaves ~1 % noise in each ln(d/d₀)
        (red.exponent_per_s - full.exponent_per_s).abs() < 5e-2 * full.exponent_per_s.abs(),
        "{} vs {}",
        red.exponent_per_s,
        full.exponent_per_s
    );
}
