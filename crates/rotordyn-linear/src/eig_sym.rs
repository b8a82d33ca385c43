//! Symmetric K–M eigenproblem of a conservative rotor.
//!
//! When the damping C(Ω) vanishes, the gyroscopic term Ω·G vanishes (Ω = 0 or
//! G = 0) and K(Ω) is symmetric, the equation M q̈ + K q = 0 has the roots
//! λ = ±i·√μ of the symmetric-definite generalised problem
//!
//! ```text
//! K φ = μ M φ,   M = L Lᵀ (Cholesky),   B = L⁻¹ K L⁻ᵀ,   B y = μ y,   φ = L⁻ᵀ y
//! ```
//!
//! solved with faer's self-adjoint eigen-solver (tridiagonalisation and a
//! bounded QR / divide-and-conquer iteration: it cannot loop forever). This is
//! the right method for the conservative case (real μ, M-orthonormal real
//! modes ΦᵀMΦ = I, accuracy ε·‖B‖ on every μ even for exactly repeated roots),
//! and it avoids the non-symmetric real Schur iteration, which in faer 0.24
//! can stall on the exactly repeated spectrum of an isotropic undamped rotor
//! at rest (see `eig`).
//!
//! Output convention = that of the general path: one root per conjugate pair,
//! λ = 0 + i√μ (1/s) for μ > 0; for μ < 0 (a statically unstable system) the
//! two real roots ±√(−μ); for μ = 0 two roots λ = 0. The shape is φ as a real
//! phasor; callers normalise it (largest shaft translation = 1).

use crate::eig::RawMode;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::SelfAdjointEvdParams;
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::linalg::triangular_solve::{
    solve_lower_triangular_in_place, solve_upper_triangular_in_place,
};
use faer::{c64, Mat, MatRef, Par, Spec};

/// Largest |K_ij − K_ji| relative to max |K| for K to count as symmetric
/// (exact assembly gives 0; a few ulps of slack for summation order).
pub(crate) const SYMMETRY_REL_TOL: f64 = 8.0 * f64::EPSILON;

/// Reusable buffers of the symmetric solve.
pub(crate) struct SymmetricWorkspace {
    b: Mat<f64>,
    x: Mat<f64>,
    s: Diag<f64>,
    q: Mat<f64>,
    mem: MemBuffer,
}

impl SymmetricWorkspace {
    /// Buffers for an n-DOF system.
    pub fn new(n: usize) -> Self {
        let req =
            evd::self_adjoint_evd_scratch::<f64>(n, ComputeEigenvectors::Yes, Par::Seq, qr_only());
        SymmetricWorkspace {
            b: Mat::zeros(n, n),
            x: Mat::zeros(n, n),
            s: Diag::zeros(n),
            q: Mat::zeros(n, n),
            mem: MemBuffer::new(req),
        }
    }

    /// Roots of M q̈ + K q = 0 for the Cholesky factor `l` of M (lower) and a
    /// symmetric K; `None` if the eigen-solver reports non-convergence.
    pub fn solve(&mut self, l: MatRef<'_, f64>, k: MatRef<'_, f64>) -> Option<Vec<RawMode>> {
        let n = k.nrows();
        // X = L⁻¹ K, then B = L⁻¹ Xᵀ = L⁻¹ K L⁻ᵀ (K symmetric).
        self.x.copy_from(k);
        solve_lower_triangular_in_place(l, self.x.as_mut(), Par::Seq);
        self.b.copy_from(self.x.transpose());
        solve_lower_triangular_in_place(l, self.b.as_mut(), Par::Seq);
        for j in 0..n {
            for i in j + 1..n {
                let v = 0.5 * (self.b[(i, j)] + self.b[(j, i)]);
                self.b[(i, j)] = v;
                self.b[(j, i)] = v;
            }
        }
        evd::self_adjoint_evd(
            self.b.as_ref(),
            self.s.as_mut(),
            Some(self.q.as_mut()),
            Par::Seq,
            MemStack::new(&mut self.mem),
            qr_only(),
        )
        .ok()?;
        // Φ = L⁻ᵀ Y.
        solve_upper_triangular_in_place(l.transpose(), self.q.as_mut(), Par::Seq);
        let mut out = Vec::with_capacity(n + 2);
        for j in 0..n {
            let mu = self.s[j];
            if !mu.is_finite() {
                return None;
            }
            let shape: Vec<c64> = (0..n).map(|i| c64::new(self.q[(i, j)], 0.0)).collect();
            if mu > 0.0 {
                out.push(RawMode {
                    lambda: c64::new(0.0, mu.sqrt()),
                    shape,
                });
            } else {
                let r = (-mu).sqrt();
                out.push(RawMode {
                    lambda: c64::new(r, 0.0),
                    shape: shape.clone(),
                });
                out.push(RawMode {
                    lambda: c64::new(-r, 0.0),
                    shape,
                });
            }
        }
        Some(out)
    }
}

/// Tridiagonal QR iteration at every size. faer 0.24's divide-and-conquer
/// (used from order 128 up by default) returns eigenpairs with relative
/// residuals ‖Kφ − μMφ‖/‖Kφ‖ of ~0.1 on the graded B of a 32-element rotor
/// (μ from 1.8e5 to 1.8e12), while the QR iteration's are ~1e-12 (tested in
/// this module); QR costs O(n³) like the rest of the solve.
fn qr_only() -> Spec<SelfAdjointEvdParams, f64> {
    let mut p: SelfAdjointEvdParams = faer::auto!(f64);
    p.recursion_threshold = usize::MAX;
    Spec::new(p)
}

/// True when `a` is square and symmetric to [`SYMMETRY_REL_TOL`] of max |a|.
pub(crate) fn is_symmetric(a: MatRef<'_, f64>) -> bool {
    let n = a.nrows();
    if a.ncols() != n {
        return false;
    }
    let mut amax: f64 = 0.0;
    let mut dmax: f64 = 0.0;
    for j in 0..n {
        for i in 0..n {
            amax = amax.max(a[(i, j)].abs());
            if i > j {
                dmax = dmax.max((a[(i, j)] - a[(j, i)]).abs());
            }
        }
    }
    dmax <= SYMMETRY_REL_TOL * amax
}

/// True when every entry of `a` is exactly zero.
pub(crate) fn is_zero(a: MatRef<'_, f64>) -> bool {
    (0..a.ncols()).all(|j| (0..a.nrows()).all(|i| a[(i, j)] == 0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Side;
    use rotordyn_fe::Linearization;

    /// The paper rotor (preset `paper-ross`, undamped) with `elements`
    /// elements of `theory`.
    fn system(theory: &str, elements: usize) -> rotordyn_fe::RotorSystem {
        let t = rotordyn_model::presets::toml("paper-ross").unwrap();
        let t = t
            .replace("theory = \"timoshenko\"", &format!("theory = \"{theory}\""))
            .replace("elements = 4", &format!("elements = {elements}"))
            .replace("c = 2e3", "c = 0.0");
        let m = rotordyn_model::Model::from_toml_str(&t, "paper-ross variant").unwrap();
        rotordyn_fe::assemble(&m).unwrap()
    }

    /// Every eigenpair of the 32-element Rayleigh rotor (n = 132, above the
    /// order 128 where faer switches to divide and conquer by default) satisfies
    /// K φ = μ M φ: ‖Kφ − μMφ‖ ≤ 1e-7·(‖Kφ‖ + μ‖Mφ‖). A backward-stable solve
    /// of B = L⁻¹KL⁻ᵀ errs by ε‖B‖ ≈ 1.6e-3 on μ, i.e. ≤ 1e-8 relative for the
    /// lowest μ = 1.8e5 (measured 5e-10); the divide-and-conquer route gives 0.1.
    /// And ΦᵀMΦ = I to 1e-10.
    #[test]
    fn eigenpairs_solve_k_m_problem() {
        let sys = system("rayleigh", 32);
        let n = sys.dofs.len();
        let llt = sys.m.llt(Side::Lower).unwrap();
        let k = sys.k_linearized(0.0, Linearization::Closed);
        let mut ws = SymmetricWorkspace::new(n);
        let roots = ws.solve(llt.L(), k.as_ref()).unwrap();
        assert_eq!(roots.len(), n);
        for j in 0..n {
            let mu = ws.s[j];
            assert!(mu > 0.0, "mode {j}: μ = {mu}");
            let phi = ws.q.col(j);
            let (kp, mp) = (&k * phi, &sys.m * phi);
            let r = (&kp - &mp * faer::Scale(mu)).norm_l2();
            let bound = 1e-7 * (kp.norm_l2() + mu * mp.norm_l2());
            assert!(r <= bound, "mode {j}: residual {r:e} > {bound:e}");
            assert_eq!(roots[j].lambda, c64::new(0.0, mu.sqrt()));
        }
        let g = ws.q.transpose() * &sys.m * &ws.q;
        for j in 0..n {
            for i in 0..n {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!(
                    (g[(i, j)] - want).abs() < 1e-10,
                    "ΦᵀMΦ[{i},{j}] = {}",
                    g[(i, j)]
                );
            }
        }
    }

    /// Symmetry test: exact symmetry passes, a relative defect of 1e-12 fails.
    #[test]
    fn symmetry_and_zero_checks() {
        let mut a = Mat::<f64>::from_fn(4, 4, |i, j| 1.0 + (i + j) as f64);
        assert!(is_symmetric(a.as_ref()));
        a[(3, 0)] += 1e-11;
        assert!(!is_symmetric(a.as_ref()));
        assert!(is_zero(Mat::<f64>::zeros(3, 3).as_ref()));
        assert!(!is_zero(a.as_ref()));
    }
}
