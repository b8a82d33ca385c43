//! The affine-branch solve: with every element affine on the current
//! state's branch a sub-step is one linear solve with kept factors.

use super::*;

/// Matrices of the affine-branch solve (m × m, column-major), valid for
/// the (operator index, step length bits, tangent generation) in `key`.
pub(super) struct AffineSolve {
    pub(super) key: Option<(usize, u64, u64)>,
    /// T = F_q + γ/(βh) F_v.
    pub(super) t: Vec<f64>,
    /// LU of J = I − (1+α) S T.
    pub(super) lu: Vec<f64>,
    pub(super) piv: Vec<usize>,
    /// J⁻¹ and J⁻¹ (1+α) S.
    pub(super) jinv: Vec<f64>,
    pub(super) jinv_ws: Vec<f64>,
}

impl AffineSolve {
    /// The step's solution on an affine branch (m nonlinear DOFs, the
    /// matrices prepared): with the tangents and forces `(F_q, F_v, f₀)` of
    /// the start, `dv = ṽ − a₁ q̃ − v₀` and `q0 = q₀`, the intercept
    /// `g = f₀ − F_q q₀ + F_v dv` (into `g`), then `u = J⁻¹ u_lin +
    /// J⁻¹(1+α)S g` and `f₁ = g + T u` (into `u`, `f1`).
    #[inline(always)]
    pub(super) fn step(
        &self,
        (fq0, fv0, f0): (&[f64], &[f64], &[f64]),
        (dv, q0): (&[f64], &[f64]),
        u_lin: &[f64],
        g: &mut [f64],
        (u, f1): (&mut [f64], &mut [f64]),
    ) {
        let m = u.len();
        for a in 0..m {
            let mut acc = f0[a];
            for b in 0..m {
                acc += fv0[a + b * m] * dv[b] - fq0[a + b * m] * q0[b];
            }
            g[a] = acc;
        }
        let (jinv, jws, t) = (
            &self.jinv[..m * m],
            &self.jinv_ws[..m * m],
            &self.t[..m * m],
        );
        for a in 0..m {
            let mut acc = 0.0;
            for b in 0..m {
                acc += jinv[a + b * m] * u_lin[b] + jws[a + b * m] * g[b];
            }
            u[a] = acc;
        }
        for a in 0..m {
            let mut f = g[a];
            for b in 0..m {
                f += t[a + b * m] * u[b];
            }
            f1[a] = f;
        }
    }
}

impl Integrator<'_> {
    /// The affine solve's matrices for the operator `op_idx` (coefficients
    /// `c`, S in `s_cur`) and the current tangents: T = F_q + a₁F_v,
    /// J = I − (1+α) S T factorised, J⁻¹ and J⁻¹(1+α)S (kept while the
    /// operator and the tangents stay the same). False when J is singular.
    pub(super) fn affine_prepare<const M: usize>(&mut self, op_idx: usize, c: Coef) -> bool {
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        let w = 1.0 + c.alpha;
        let key = (op_idx, c.h.to_bits(), self.tangent_gen);
        let lin = &mut self.affine;
        if lin.key != Some(key) {
            lin.key = None;
            for b in 0..m {
                for a in 0..m {
                    lin.t[a + b * m] = self.fq0[a + b * m] + c.a1c * self.fv0[a + b * m];
                }
            }
            for b in 0..m {
                for a in 0..m {
                    let mut acc = 0.0;
                    for l in 0..m {
                        acc += self.s_cur[a + l * m] * lin.t[l + b * m];
                    }
                    lin.lu[a + b * m] = if a == b { 1.0 } else { 0.0 } - w * acc;
                }
            }
            if !lu_in_place(&mut lin.lu, m, &mut lin.piv) {
                return false;
            }
            // J⁻¹ and J⁻¹(1+α)S, column by column
            for b in 0..m {
                let col = &mut lin.jinv[b * m..(b + 1) * m];
                col.fill(0.0);
                col[b] = 1.0;
                lu_solve(&lin.lu, m, &lin.piv, col);
                let col = &mut lin.jinv_ws[b * m..(b + 1) * m];
                for a in 0..m {
                    col[a] = w * self.s_cur[a + b * m];
                }
                lu_solve(&lin.lu, m, &lin.piv, col);
            }
            lin.key = Some(key);
        }
        true
    }

    /// One sub-step on an affine branch: with every element affine on the
    /// current state's branch, `f(u) = f₀ + F_q (u − u₀) + F_v (v(u) − v₀)`
    /// exactly (tangents of the current state) with `v(u) = ṽ + a₁ (u − q̃)`
    /// on the nonlinear DOFs, i.e. `f(u) = g + T u`, `T = F_q + a₁ F_v`.
    /// The step equation `u − u_lin − (1+α) S f(u) = 0` is then linear:
    /// `u = J⁻¹ u_lin + J⁻¹(1+α)S g` with `J = I − (1+α) S T`, whose inverse
    /// products are kept while the operator and the tangents stay the same.
    /// Leaves `u` and `fb`; returns false when J is singular.
    pub(super) fn affine_solve<const M: usize>(&mut self, op_idx: usize, c: Coef) -> bool {
        let n = self.model.n;
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        if !self.affine_prepare::<M>(op_idx, c) {
            return false;
        }
        // g = f₀ − F_q u₀ + F_v (ṽ − a₁ q̃ − v₀) on the nonlinear DOFs
        // (slices of the known lengths: no bounds checks in the loops)
        let nl = &self.model.nl_dofs[..m];
        let (du, res, q0) = (&mut self.du[..m], &mut self.res[..m], &mut self.q_nl[..m]);
        for (b, &d) in nl.iter().enumerate() {
            du[b] = self.v_t[d] - c.a1c * self.q_t[d] - self.x[n + d];
            q0[b] = self.x[d];
        }
        let tangents = (&self.fq0[..m * m], &self.fv0[..m * m], &self.f0[..m]);
        let (u, fb) = (&mut self.u[..m], &mut self.fb[..m]);
        self.affine
            .step(tangents, (du, q0), &self.u_lin[..m], res, (u, fb));
        true
    }
}
