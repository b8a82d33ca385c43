//! Jeffcott rotor in full annular rub, continued in speed through the jump
//! region, against the closed form of its synchronous forward whirl
//! (issue 16). VALIDATION.md L1 rotor (m = 10 kg, k = 1e6 N/m, ζ = 0.05,
//! e = 1e-4 m) with T3's clearance δ = 5e-4 m, a linear contact k_r = 1e6
//! N/m and Eq. 8 friction μ = 0.1: the exact 2-DOF system (`common::jeffcott`,
//! no shaft) with the project's rub element.
//!
//! Why these values: with μ = 0.2 the upper contact branch loses stability
//! to a complex pair (friction-driven backward whirl, a Neimark–Sacker
//! point near r = 1.41δ), so "outer branches stable" would be false; with
//! μ = 0.1 the rotating-frame eigenvalues below say the outer branch is
//! stable throughout. The contact reaches r = 1.76δ, beyond the 0.5δ
//! penetration that `RubElement::validity` flags as physically doubtful
//! for a rigid stator; that gate concerns the model's meaning, not the
//! equations checked here.
//!
//! ## The closed form
//!
//! With z = x + iy the rub element's force on the rotor (`elements/rub.rs`:
//! F = −F_n n − μ F_n s t, n = z/r, t = i z/r, F_n = k_r (r − δ) for r > δ,
//! s = 1 under Eq. 8 and also under the exact slip law, whose slip velocity
//! ΩR + rΩ is positive in forward synchronous whirl) is
//! F_rub = −κ(r)(1 + iμ) z with κ(r) = k_r max(0, 1 − δ/r), so
//!
//! ```text
//! m z̈ + c ż + k z + κ(|z|)(1 + iμ) z = m e Ω² e^{iΩt}.
//! ```
//!
//! The synchronous circular orbit z = r e^{i(Ωt − φ)} solves it when
//!
//! ```text
//! E(r, φ; Ω) = D(r, Ω) r e^{−iφ} − m e Ω² = 0,
//! D(r, Ω) = k + κ(r) − mΩ² + i(cΩ + μκ(r)),
//! ```
//!
//! i.e. g(r, Ω) = |D| r − meΩ² = 0 and φ = arg D ∈ (0, π). In (Ω, r) the
//! contact branch leaves the linear response at its two clearance
//! crossings (T3: 292.568 and 348.849 rad/s), hardens (κ grows with r),
//! passes its top and folds back at Ω_f where ∂g/∂r = 0 (dΩ/dr = 0 along
//! g = 0); the middle branch between the fold and the grazing point at
//! 348.849 rad/s (a corner, where the contact starts) coexists with the
//! upper contact branch and the free linear orbit: the jump.
//!
//! ## Stability of the closed form
//!
//! In the rotating frame z = e^{iΩt} w the orbit is an equilibrium w₀ and
//! the system autonomous; a perturbation u (a real 2-vector) obeys
//! m ü + (c I + 2mΩJ) u̇ + K_eff u = 0 with J the rotation by π/2,
//! K_eff = (k − mΩ²) I + cΩJ + K_r and K_r = k_r (I + μJ)(I − (δ/r) P) the
//! rub tangent (P = I − n nᵀ). Written out (at w₀ = (r, 0)) its determinant
//! is |D|² + r κ' Re(D̄(1 + iμ)) = |D|·∂g/∂r at any (r, Ω), so ∂g/∂r < 0
//! (the middle branch) gives det K_eff < 0: the characteristic quartic's
//! constant term det K_eff/m² is negative, so a real eigenvalue λ > 0
//! exists — a Floquet multiplier e^{λT} > 1. The outer branches have
//! det K_eff > 0; they are stable when all four λ have Re λ < 0 (computed
//! here by faer, not assumed). So the sign of ∂g/∂r — not of dΩ/dr, which
//! is positive on both the upper and the middle branch of a hardening
//! curve — is the closed form's own stability test; ∂g/∂r = 0 is the fold.
//!
//! ## What the trapezoidal grid changes (the tolerance)
//!
//! Average acceleration is the trapezoidal rule on (q, q̇). Put
//! q_k = Z ε^k, q̇_k = V ε^k with ε = e^{iΩh}: the velocity update gives
//! V = iΩ̃ Z with Ω̃ = (2/h) tan(Ωh/2), the momentum update
//! −mΩ̃² Z + icΩ̃ Z + k Z + κ(|Z|)(1 + iμ) Z = meΩ² — the rub force is
//! evaluated at the grid points, where |q_k| = |Z|, and the unbalance force
//! is sampled exactly. So the discrete periodic orbit is **exactly** the
//! closed form with Ω̃ in the inertia and damping terms (E_h = 0) and the
//! forcing at Ω. With N steps per revolution Ωh = 2π/N and
//! Ω̃/Ω = tan(π/N)/(π/N) = 1 + (π/N)²/3 + O(N⁻⁴) along the whole branch.
//! Hence, on the computed point (E_h = 0):
//!
//! ```text
//! |E|/(meΩ²) = (r/e)·|(Ω̃² − Ω²)/Ω² − i (c/mΩ)(Ω̃ − Ω)/Ω|,
//! ```
//!
//! an O((ΩΔt)²) mismatch against the continuous closed form, falling ×4
//! per halving of Δt. The test asserts, at every point: (a) |E_h|/(meΩ²)
//! at the solver's tolerance (step Newton 1e-10 relative, N steps:
//! 1e-10·N·max(1, r/e)); (b) |E|/(meΩ²) within 1.01× the expression above
//! (plus (a)); (c) over the branch, the ratio of the worst (b) mismatch per
//! unit r/e under halving N (4 ± 0.05: the next term is O(N⁻⁴)); and r, φ
//! against the continuous closed form at the same Ω within twice their
//! first-order shift δr = (g − g_h)/g_r where that shift is below 1e-3 r
//! (away from the fold, where Ω is the wrong parameter for r).
//!
//! Stability of the discrete map: with δq_k = R_k a_k, δq̇_k = R_k b_k
//! (R_k the rotation by kΩh) the linearised trapezoidal step has constant
//! coefficients, (a, b)_{k+1} = S (a, b)_k, and R_N = I, so the monodromy
//! matrix is exactly S^N: the computed multipliers must equal eig(S)^N to
//! rounding. S = diag(Rᵀ, Rᵀ) L⁻¹ N with
//! L = [[I, −h/2 I], [(h/2m) R K Rᵀ, (1 + hc/2m) I]],
//! N = [[I, h/2 I], [−(h/2m) K, (1 − hc/2m) I]], K = k I + K_r, R = R(Ωh).
//!
//! Stability per point: the computed verdict equals that of eig(S)^N; a
//! point with ∂g_h/∂r < 0 (the middle branch of the grid's closed form)
//! must be reported unstable with a real μ > 1, the others stable; and on
//! the continuous closed form ∂g/∂r < 0 ⇔ det K_eff < 0 ⇔ some Re λ > 0.
//!
//! Folds: the continuation must locate the fold of the discrete closed
//! form (g_h = 0, ∂g_h/∂r = 0) to its location tolerance, which is within
//! the O((π/N)²) shift of the continuous fold: |Ω_fold − Ω_f| ≤ 2|Ω_fh − Ω_f|
//! plus the location tolerance. The grazing corner (T3's speed, shifted by
//! the grid like the rest) is not a smooth fold — the multipliers jump
//! there instead of crossing 1 — and is checked as the least Ω after the
//! fold, reached within one continuation step.
//!
//! Measured (N = 128): 225 points (194 in contact, 65 on the middle
//! branch), 2.0 corrector iterations per point; |E_h| ≤ 4e-12;
//! |E|/(meΩ²)/(r/e) ≤ 4.023e-4 (the prediction 2(π/N)²/3 = 4.016e-4);
//! N = 256: 1.006e-4, ratio 4.001; multipliers within 1.4e-9 of eig(S)^N;
//! fold at 383.568894 rad/s (grid closed form 383.568894, continuous
//! 383.675988).

use faer::{c64, Mat};
use rotordyn_fe::{FrictionLaw, NormalLaw, RotorSystem};
use rotordyn_transient::{
    continue_branch, elements_from_faults, BifurcationKind, Branch, ContinuationSettings,
    ForcedProblem, ShootingError,
};
use std::f64::consts::PI;

mod common;
use common::{jeffcott, rub, JE, JK, JM, JZETA};

const DELTA: f64 = 5e-4;
const KR: f64 = 1e6;
const MU: f64 = 0.1;
/// Branch start (rad/s): upper contact branch, r ≈ 1.04 δ.
const P_START: f64 = 300.0;
const P_END: f64 = 400.0;
/// |r/δ − 1| below which a point counts as grazing (see `check_branch`).
const GRAZING: f64 = 1e-9;

fn damping() -> f64 {
    2.0 * JZETA * (JK * JM).sqrt()
}

/// κ(r) and dκ/dr (N/m, N/m²).
fn kappa(r: f64) -> (f64, f64) {
    if r > DELTA {
        (KR * (1.0 - DELTA / r), KR * DELTA / (r * r))
    } else {
        (0.0, 0.0)
    }
}

/// The closed form's frequencies: `wi` in inertia and damping, `wf` in the
/// forcing (wi = wf = Ω: continuous; wi = Ω̃: the trapezoidal grid).
#[derive(Clone, Copy)]
struct Freq {
    wi: f64,
    wf: f64,
}

impl Freq {
    fn continuous(omega: f64) -> Self {
        Self {
            wi: omega,
            wf: omega,
        }
    }
    fn grid(omega: f64, n: usize) -> Self {
        let x = PI / n as f64;
        Self {
            wi: omega * x.tan() / x,
            wf: omega,
        }
    }
}

/// D(r, Ω).
fn d_of(r: f64, f: Freq) -> c64 {
    let (kap, _) = kappa(r);
    c64::new(JK + kap - JM * f.wi * f.wi, damping() * f.wi + MU * kap)
}

/// E(r, φ)/(meΩ²) (complex, dimensionless).
fn residual(r: f64, phi: f64, f: Freq) -> c64 {
    let d = d_of(r, f);
    let rot = c64::new(phi.cos(), -phi.sin());
    let force = JM * JE * f.wf * f.wf;
    (d * rot * r - c64::new(force, 0.0)) / force
}

/// g(r, Ω) = |D| r − meΩ² and ∂g/∂r.
fn g_and_gr(r: f64, f: Freq) -> (f64, f64) {
    let d = d_of(r, f);
    let (_, dk) = kappa(r);
    let dd = c64::new(dk, MU * dk);
    let gr = d.norm() + r * (d.conj() * dd).re / d.norm();
    (d.norm() * r - JM * JE * f.wf * f.wf, gr)
}

/// The closed-form lag φ = arg D.
fn lag(r: f64, f: Freq) -> f64 {
    let d = d_of(r, f);
    d.im.atan2(d.re)
}

/// Root r of g(·, Ω) nearest `r0` (Newton; `None` if it leaves the branch).
fn r_at(omega_freq: Freq, r0: f64) -> Option<f64> {
    let mut r = r0;
    for _ in 0..100 {
        let (g, gr) = g_and_gr(r, omega_freq);
        let dr = -g / gr;
        r += dr;
        if !r.is_finite() || r <= 0.0 {
            return None;
        }
        if dr.abs() <= 1e-15 * r {
            return Some(r);
        }
    }
    Some(r)
}

/// Largest root Ω of g(r, ·) on (250, 500) rad/s for the grid with `n`
/// steps (0: continuous), by bisection.
fn omega_right(r: f64, n: usize) -> Option<f64> {
    let fr = |w: f64| {
        if n == 0 {
            Freq::continuous(w)
        } else {
            Freq::grid(w, n)
        }
    };
    let g = |w: f64| g_and_gr(r, fr(w)).0;
    let ws: Vec<f64> = (0..=2500).map(|i| 250.0 + 0.1 * i as f64).collect();
    let w = ws.windows(2).rev().find(|w| g(w[0]) * g(w[1]) < 0.0)?;
    let (mut lo, mut hi) = (w[0], w[1]);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(lo) * g(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

/// The fold (Ω_f, r_f) of the contact branch: the maximum of the right
/// root Ω(r), i.e. ∂g/∂r = 0 on g = 0, by bisection on ∂g/∂r in r.
fn fold(n: usize) -> (f64, f64) {
    let fr = |w: f64| {
        if n == 0 {
            Freq::continuous(w)
        } else {
            Freq::grid(w, n)
        }
    };
    let h = |r: f64| {
        let w = omega_right(r, n).expect("right root");
        g_and_gr(r, fr(w)).1
    };
    // ∂g/∂r < 0 on the middle branch just above grazing, > 0 near the top
    let (mut lo, mut hi) = (DELTA * 1.01, DELTA * 1.74);
    assert!(h(lo) < 0.0 && h(hi) > 0.0, "fold bracket");
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if h(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let r = 0.5 * (lo + hi);
    (omega_right(r, n).expect("root"), r)
}

/// The rub stiffness −∂F/∂q at q = (x, y) (independent of the element's
/// own tangent): K_r = k_r (I + μJ)(n nᵀ + (1 − δ/r) P) in contact, 0
/// when free (r ≤ δ).
fn rub_tangent(x: f64, y: f64) -> [[f64; 2]; 2] {
    let r = x.hypot(y);
    if r <= DELTA {
        return [[0.0; 2]; 2];
    }
    let n = [x / r, y / r];
    let (kap, _) = kappa(r);
    let a =
        |i: usize, j: usize| KR * n[i] * n[j] + kap * (f64::from(u8::from(i == j)) - n[i] * n[j]);
    let b = [[a(0, 0), a(0, 1)], [a(1, 0), a(1, 1)]];
    // (I + μJ) b with J = [[0, −1], [1, 0]]
    [
        [b[0][0] - MU * b[1][0], b[0][1] - MU * b[1][1]],
        [b[1][0] + MU * b[0][0], b[1][1] + MU * b[0][1]],
    ]
}

/// Multipliers of the discrete map, eig(S)^N (see the module docs), largest
/// modulus first.
fn grid_multipliers(x: f64, y: f64, omega: f64, n: usize) -> Vec<c64> {
    let h = 2.0 * PI / (omega * n as f64);
    let c = damping();
    let kr = rub_tangent(x, y);
    let kk = |i: usize, j: usize| kr[i][j] + if i == j { JK } else { 0.0 };
    let (s, co) = (omega * h).sin_cos();
    let rot = [[co, -s], [s, co]];
    // R K Rᵀ
    let rkr = Mat::<f64>::from_fn(2, 2, |i, j| {
        let mut v = 0.0;
        for a in 0..2 {
            for b in 0..2 {
                v += rot[i][a] * kk(a, b) * rot[j][b];
            }
        }
        v
    });
    let eye = |i: usize, j: usize| f64::from(u8::from(i == j));
    let l = Mat::<f64>::from_fn(4, 4, |i, j| match (i < 2, j < 2) {
        (true, true) => eye(i, j),
        (true, false) => -0.5 * h * eye(i, j - 2),
        (false, true) => 0.5 * h / JM * rkr[(i - 2, j)],
        (false, false) => (1.0 + 0.5 * h * c / JM) * eye(i - 2, j - 2),
    });
    let nn = Mat::<f64>::from_fn(4, 4, |i, j| match (i < 2, j < 2) {
        (true, true) => eye(i, j),
        (true, false) => 0.5 * h * eye(i, j - 2),
        (false, true) => -0.5 * h / JM * kk(i - 2, j),
        (false, false) => (1.0 - 0.5 * h * c / JM) * eye(i - 2, j - 2),
    });
    use faer::linalg::solvers::Solve;
    let lin = l.partial_piv_lu().solve(&nn);
    let rt = Mat::<f64>::from_fn(4, 4, |i, j| {
        if (i < 2) == (j < 2) {
            rot[j % 2][i % 2]
        } else {
            0.0
        }
    });
    let step = &rt * &lin;
    let ev = step.eigenvalues().expect("eigenvalues of S");
    let mut mu: Vec<c64> = ev.iter().map(|z| z.powi(n as i32)).collect();
    mu.sort_by(|a, b| b.norm().total_cmp(&a.norm()));
    mu
}

/// Eigenvalues λ of the continuous rotating-frame linearisation
/// m ü + (cI + 2mΩJ) u̇ + K_eff u = 0 at the closed-form point (r, Ω).
fn rotating_eigenvalues(r: f64, omega: f64) -> Vec<c64> {
    let c = damping();
    // at w₀ = (r, 0): n = (1, 0)
    let kr = rub_tangent(r, 0.0);
    let j = [[0.0, -1.0], [1.0, 0.0]];
    let eye = |i: usize, k: usize| f64::from(u8::from(i == k));
    let keff =
        |i: usize, k: usize| (JK - JM * omega * omega) * eye(i, k) + c * omega * j[i][k] + kr[i][k];
    let cg = |i: usize, k: usize| c * eye(i, k) + 2.0 * JM * omega * j[i][k];
    let a = Mat::<f64>::from_fn(4, 4, |i, k| match (i < 2, k < 2) {
        (true, true) => 0.0,
        (true, false) => eye(i, k - 2),
        (false, true) => -keff(i - 2, k) / JM,
        (false, false) => -cg(i - 2, k - 2) / JM,
    });
    a.eigenvalues().expect("eigenvalues").to_vec()
}

fn det_keff(r: f64, omega: f64) -> f64 {
    let c = damping();
    let kr = rub_tangent(r, 0.0);
    let a = JK - JM * omega * omega;
    let k00 = a + kr[0][0];
    let k01 = -c * omega + kr[0][1];
    let k10 = c * omega + kr[1][0];
    let k11 = a + kr[1][1];
    k00 * k11 - k01 * k10
}

fn family(omega: f64) -> Result<ForcedProblem, ShootingError> {
    let mut sys: RotorSystem = jeffcott();
    sys.faults.push(rub(
        DELTA,
        NormalLaw::Linear { k_r: KR },
        MU,
        FrictionLaw::Eq8,
    ));
    let elements = elements_from_faults(&sys.faults, &sys.dofs)?;
    Ok(ForcedProblem {
        sys,
        omega,
        elements,
    })
}

fn settings(n: usize) -> ContinuationSettings {
    ContinuationSettings {
        shooting: common::exact_shooting(n),
        p_start: P_START,
        p_end: P_END,
        ds_initial: 0.01,
        ds_max: 0.03,
        max_points: 400,
        locate_tolerance: 1e-8,
        switch_at_period_doubling: false,
        ..Default::default()
    }
}

/// The start: the grid closed form's upper contact orbit at `P_START`.
fn start(n: usize) -> Vec<f64> {
    let f = Freq::grid(P_START, n);
    let r = r_at(f, 1.05 * DELTA).expect("start root");
    let phi = lag(r, f);
    // z(0) = r e^{−iφ}, ż(0) = iΩ z(0)
    let (x, y) = (r * phi.cos(), -r * phi.sin());
    vec![x, y, -P_START * y, P_START * x]
}

fn run(n: usize) -> Branch {
    let branches = continue_branch(&family, Some(&start(n)), &settings(n)).expect("branch");
    branches.into_iter().next().expect("main branch")
}

/// The point's (r, φ) from its state at t₀ = 0: z(0) = r e^{−iφ}.
fn r_phi(z: &[f64]) -> (f64, f64) {
    (z[0].hypot(z[1]), (-z[1]).atan2(z[0]))
}

struct Checked {
    /// max over contact points of |E|/(meΩ²)/(r/e) against the continuous
    /// form (≈ Ω̃²/Ω² − 1 at every point).
    worst_continuous: f64,
    contact_points: usize,
}

fn check_branch(b: &Branch, n: usize) -> Checked {
    let ratio = {
        let x = PI / n as f64;
        x.tan() / x
    };
    let mut worst_continuous = 0.0_f64;
    let mut worst_grid = 0.0_f64;
    let mut contact_points = 0;
    let (mut middle, mut upper) = (0, 0);
    let mut worst_mu = 0.0_f64;
    let mut grazing = 0;
    let mut fixed_omega = 0;
    for p in &b.points {
        let omega = p.p;
        let (r, phi) = r_phi(&p.z);
        // (a) the discrete closed form holds to the solver tolerance: the
        // scaled shooting residual 1e-11 and the step Newton's 1e-10
        // relative acceleration error over N steps: 1e-10·N·(r/e) at most
        let eh = residual(r, phi, Freq::grid(omega, n)).norm();
        let tol_h = 1e-10 * n as f64 * (r / JE).max(1.0);
        assert!(eh <= tol_h, "Ω = {omega}: |E_h| = {eh:e} > {tol_h:e}");
        worst_grid = worst_grid.max(eh);
        // (b) the continuous closed form within the grid's mismatch
        let e = residual(r, phi, Freq::continuous(omega)).norm();
        let pred = (r / JE)
            * c64::new(
                ratio * ratio - 1.0,
                -damping() / (JM * omega) * (ratio - 1.0),
            )
            .norm();
        assert!(
            e <= 1.01 * pred + tol_h,
            "Ω = {omega}: |E| = {e:e} against the predicted {pred:e}"
        );
        // multipliers: exactly eig(S)^N, except at the grazing corner,
        // where the map is not differentiable (the grid points of the
        // orbit straddle r = δ within the solver tolerance)
        if (r / DELTA - 1.0).abs() < GRAZING {
            println!("grazing point Ω = {omega}, r/δ − 1 = {:e}", r / DELTA - 1.0);
            grazing += 1;
            continue;
        }
        let mu_grid = grid_multipliers(p.z[0], p.z[1], omega, n);
        // as multisets: each computed μ against its nearest unused one
        let mut unused: Vec<c64> = mu_grid.clone();
        for a in &p.floquet.multipliers {
            let (j, d) = unused
                .iter()
                .map(|b| (a.re - b.re).hypot(a.im - b.im))
                .enumerate()
                .min_by(|x, y| x.1.total_cmp(&y.1))
                .expect("as many multipliers");
            let b = unused.remove(j);
            worst_mu = worst_mu.max(d);
            assert!(
                d <= 1e-7 * b.norm().max(1.0),
                "Ω = {omega} (r/δ − 1 = {:e}): μ {a:?} vs {b:?}",
                r / DELTA - 1.0
            );
        }
        let grid_stable = mu_grid[0].norm() < 1.0;
        assert_eq!(p.floquet.stable, grid_stable, "Ω = {omega}: stability");
        if r <= DELTA {
            continue;
        }
        contact_points += 1;
        // per unit r/e: the grid mismatch is then the same at every point
        worst_continuous = worst_continuous.max(e * JE / r);
        // closed-form stability (continuous): ∂g/∂r < 0 ⇔ det K_eff < 0
        let (_, gr) = g_and_gr(r, Freq::continuous(omega));
        let det = det_keff(r, omega);
        assert_eq!(
            gr < 0.0,
            det < 0.0,
            "Ω = {omega}: sign of ∂g/∂r and det K_eff"
        );
        let lam = rotating_eigenvalues(r, omega);
        let cont_stable = lam.iter().all(|l| l.re < 0.0);
        assert_eq!(
            gr < 0.0,
            !cont_stable,
            "Ω = {omega}: middle ⇔ unstable (closed form), λ {lam:?}"
        );
        // the computed point lies on the grid's closed form: classify by
        // its ∂g_h/∂r (the two differ only within O((π/N)²) of the fold)
        let (_, grh) = g_and_gr(r, Freq::grid(omega, n));
        if grh < 0.0 {
            middle += 1;
            let lead = p.floquet.multipliers[0];
            assert!(
                !p.floquet.stable && lead.im == 0.0 && lead.re > 1.0,
                "Ω = {omega}: middle-branch point not reported unstable with a real μ > 1: {lead:?}"
            );
        } else {
            upper += 1;
            assert!(
                p.floquet.stable,
                "Ω = {omega}: outer-branch point reported unstable"
            );
        }
        // r, φ at the same Ω against the continuous closed form, where the
        // first-order shift of the grid is small against the distance to
        // the fold (|δr| < 1e-3 r)
        if let Some(rc) = r_at(Freq::continuous(omega), r) {
            let fc = Freq::continuous(omega);
            let fh = Freq::grid(omega, n);
            let (gc, grc) = g_and_gr(r, fc);
            let (gh, _) = g_and_gr(r, fh);
            // δr ≈ −(g − g_h)/g_r at r
            let dr_pred = ((gc - gh) / grc).abs();
            if dr_pred < 1e-3 * r && (rc - r).abs() < 1e-2 * r {
                fixed_omega += 1;
                assert!(
                    (rc - r).abs() <= 2.0 * dr_pred + 1e-12,
                    "Ω = {omega}: r = {r:e} vs closed form {rc:e} (first-order shift {dr_pred:e})"
                );
                let dphi_pred =
                    (lag(r, fh) - lag(r, fc)).abs() + (lag(r + dr_pred, fc) - lag(r, fc)).abs();
                let pc = lag(rc, fc);
                assert!(
                    (pc - phi).abs() <= 2.0 * dphi_pred + 1e-12,
                    "Ω = {omega}: φ = {phi} vs closed form {pc} (shift {dphi_pred:e})"
                );
            }
        }
    }
    println!(
        "N = {n}: {} points, {contact_points} in contact ({upper} outer, {middle} middle), \
         worst |E_h| {worst_grid:.2e}, worst |E|/(r/e) {worst_continuous:.3e}, worst μ diff \
         {worst_mu:.2e}; r, φ compared at fixed Ω on {fixed_omega}",
        b.points.len()
    );
    assert!(
        fixed_omega >= contact_points / 2,
        "r, φ compared on most points"
    );
    assert!(middle >= 5 && upper >= 5, "both branches sampled");
    assert!(grazing <= 2, "{grazing} grazing points");
    Checked {
        worst_continuous,
        contact_points,
    }
}

#[test]
fn jeffcott_full_rub_branch_matches_closed_form() {
    let n = 128;
    let b = run(n);
    let iters: usize = b.points.iter().map(|p| p.iterations).sum();
    println!(
        "stop: {}; {} points, {:.2} corrector iterations per point, {} map evaluations",
        b.stop,
        b.points.len(),
        iters as f64 / b.points.len() as f64,
        b.map_evaluations
    );
    let c1 = check_branch(&b, n);

    // folds: the smooth fold of the closed form, and the grazing corner
    let (wf, rf) = fold(0);
    let (wfh, rfh) = fold(n);
    println!(
        "closed-form fold Ω = {wf:.6} (r = {:.5} δ); grid {wfh:.6} (r = {:.5} δ)",
        rf / DELTA,
        rfh / DELTA
    );
    let folds: Vec<_> = b
        .bifurcations
        .iter()
        .filter(|f| f.kind == BifurcationKind::Fold)
        .collect();
    for f in &folds {
        let (r, _) = r_phi(&f.point.z);
        println!(
            "located fold Ω = {:.6}, r = {:.5} δ, bracket {:.1e}, μ = {:?}",
            f.p,
            r / DELTA,
            f.p_bracket,
            f.multiplier
        );
    }
    let smooth = folds
        .iter()
        .min_by(|a, b| (a.p - wf).abs().total_cmp(&(b.p - wf).abs()))
        .expect("a fold");
    let loc = settings(n).locate_tolerance * (P_END - P_START) + smooth.p_bracket;
    assert!(
        (smooth.p - wfh).abs() <= loc + 1e-9 * wfh,
        "fold {} vs the grid closed form {wfh}",
        smooth.p
    );
    assert!(
        (smooth.p - wf).abs() <= 2.0 * (wfh - wf).abs() + loc,
        "fold {} vs the closed form {wf}",
        smooth.p
    );

    // the grazing corner: the branch leaves contact once, where the middle
    // branch meets the free orbit at r = δ (T3's 348.848886 rad/s for the
    // continuous form). There the branch turns in Ω (a corner, not a smooth
    // fold: the multiplier jumps instead of crossing 1), so Ω_g is the
    // least Ω after the fold, reached within one step.
    let wg = omega_right(DELTA, 0).expect("grazing");
    assert!((wg - 348.848886).abs() <= 1e-6, "T3 grazing speed {wg}");
    let wgh = omega_right(DELTA, n).expect("grid grazing");
    let exits = b
        .points
        .windows(2)
        .filter(|w| (r_phi(&w[0].z).0 > DELTA) != (r_phi(&w[1].z).0 > DELTA))
        .count();
    assert_eq!(exits, 1, "one contact exit");
    let after = smooth.after_index;
    let least = b.points[after..]
        .iter()
        .map(|p| p.p)
        .fold(f64::INFINITY, f64::min);
    let max_dp = b
        .points
        .windows(2)
        .map(|w| (w[1].p - w[0].p).abs())
        .fold(0.0, f64::max);
    println!(
        "grazing: closed form {wg:.6}, grid {wgh:.6}; least Ω after the fold {least:.6} (largest step in Ω {max_dp:.3})"
    );
    assert!(
        least >= wgh && least - wgh <= max_dp,
        "least Ω {least} after the fold vs the grid grazing speed {wgh}"
    );

    // halving Δt: the mismatch against the continuous closed form falls ×4
    let b2 = run(2 * n);
    let c2 = check_branch(&b2, 2 * n);
    let ratio = c1.worst_continuous / c2.worst_continuous;
    println!(
        "worst |E|/(meΩ²)/(r/e): N = {n} {:.4e}, N = {} {:.4e}, ratio {ratio:.4} ({} and {} contact points)",
        c1.worst_continuous,
        2 * n,
        c2.worst_continuous,
        c1.contact_points,
        c2.contact_points
    );
    assert!((ratio - 4.0).abs() <= 0.05, "error ratio {ratio}");
}
