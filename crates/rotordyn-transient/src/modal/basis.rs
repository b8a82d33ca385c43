//! The eigen-decomposition of the state matrix and the modal data of one
//! linear model: projection, reconstruction, inputs and outputs (see the
//! [module documentation](super)).

use super::kernels::dot_re;
use super::{CVec, LANES};
use crate::dense::dispatch;
use crate::model::LinearModel;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd;
use faer::linalg::solvers::Solve;
use faer::{Mat, Par};

/// Largest accepted condition number of the eigenvector matrix.
pub(crate) const MAX_CONDITION: f64 = 1e9;

/// Largest accepted eigenpair residual ‖A v − λ v‖ / (‖A‖ ‖v‖).
const MAX_RESIDUAL: f64 = 1e-9;
/// The modal form of one linear model (see the module documentation).
pub(crate) struct ModalBasis {
    pub(super) n: usize,
    pub(super) m: usize,
    /// Modal coordinates (one per conjugate pair or real eigenvalue).
    pub nc: usize,
    /// `nc` rounded up to [`LANES`].
    pub(super) np: usize,
    pub(super) lam: CVec,
    /// Rows of V in physical units: row r of [q; q̇] at `r·np`.
    pub(super) rec: CVec,
    /// Projection: coordinate j of `z = Σ_r p_r x_r` with `p_r` at `r·np`.
    pub(super) proj: CVec,
    /// Modal input of a unit force on nonlinear DOF b (at `b·np`).
    pub(super) wf: CVec,
    /// Modal inputs of Fc, Fs, F_g.
    pub(super) wc: CVec,
    pub(super) ws: CVec,
    pub(super) wg: CVec,
    /// V rows of the nonlinear DOFs' displacements and velocities (`a·np`),
    /// and the velocity rows times λ (for accelerations).
    pub(super) cq: CVec,
    pub(super) cv: CVec,
    pub(super) cvl: CVec,
    /// `c_q,a ⊙ w(P_b)` (at `(a + b·m)·np`): S of any step length is
    /// `Re Σⱼ (c_q,a w(P_b))ⱼ κⱼ`.
    pub(super) cw: CVec,
    /// M⁻¹P at the nonlinear DOFs (`[a + b·m]`) and M⁻¹Fc, M⁻¹Fs, M⁻¹F_g there.
    pub(super) minv_p: Vec<f64>,
    pub(super) minv_f: [Vec<f64>; 3],
    /// max_r |V_rj| over the displacement rows (for [`Self::q_bound`]).
    pub(super) q_weight: Vec<f64>,
    /// ‖U‖₁‖U⁻¹‖₁ of the balanced eigenvector matrix.
    pub condition: f64,
}

/// 1-norm (largest column sum) of a dense matrix.
fn norm1(a: &Mat<f64>) -> f64 {
    (0..a.ncols())
        .map(|j| (0..a.nrows()).map(|i| a[(i, j)].abs()).sum::<f64>())
        .fold(0.0, f64::max)
}
impl ModalBasis {
    /// Decomposes the model's state matrix; `Err` says why the modal form
    /// is not used (the physical operator then steps).
    pub fn new(model: &LinearModel) -> Result<Self, String> {
        let n = model.n;
        let m = model.nl_dofs.len();
        let nn = 2 * n;
        if n == 0 {
            return Err("empty model".into());
        }
        let mass = Mat::<f64>::from_fn(n, n, |i, j| model.mass[i + j * n]);
        // M⁻¹ [K | C_Ω | P | Fc Fs F_g]
        let rhs = Mat::<f64>::from_fn(n, 2 * n + m + 3, |i, j| {
            if j < n {
                model.stiff[i + j * n]
            } else if j < 2 * n {
                model.damp_gyro[i + (j - n) * n]
            } else if j < 2 * n + m {
                f64::from(u8::from(model.nl_dofs[j - 2 * n] == i))
            } else {
                [&model.fc, &model.fs, &model.fg][j - 2 * n - m][i]
            }
        });
        let x = mass.partial_piv_lu().solve(&rhs);
        if !(0..x.ncols()).all(|j| (0..n).all(|i| x[(i, j)].is_finite())) {
            return Err("singular mass matrix".into());
        }
        let dmax = (0..n).fold(0.0_f64, |a, i| a.max(x[(i, i)].abs()));
        let s = if dmax.is_finite() && dmax > 0.0 {
            dmax.sqrt()
        } else {
            1.0
        };
        // balanced state [q; q̇/s]
        let a = Mat::<f64>::from_fn(nn, nn, |i, j| {
            if i < n {
                if j == n + i {
                    s
                } else {
                    0.0
                }
            } else if j < n {
                -x[(i - n, j)] / s
            } else {
                -x[(i - n, j)]
            }
        });
        let mut s_re = Diag::<f64>::zeros(nn);
        let mut s_im = Diag::<f64>::zeros(nn);
        let mut u = Mat::<f64>::zeros(nn, nn);
        let mut mem = MemBuffer::new(evd::evd_scratch::<f64>(
            nn,
            evd::ComputeEigenvectors::No,
            evd::ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        ));
        evd::evd_real(
            a.as_ref(),
            s_re.as_mut(),
            s_im.as_mut(),
            None,
            Some(u.as_mut()),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|_| "eigenvalue solver did not converge".to_string())?;
        let (s_re, s_im) = (s_re.column_vector(), s_im.column_vector());
        let au = &a * &u;
        let norm_a = norm1(&a);
        // (λ, first column, pair?) with v = U_j + i U_{j+1} an eigenvector of λ
        let mut modes: Vec<(f64, f64, usize, bool)> = Vec::with_capacity(n + 2);
        let mut j = 0;
        while j < nn {
            let (lr, li) = (s_re[j], s_im[j]);
            if !(lr.is_finite() && li.is_finite()) {
                return Err("non-finite eigenvalue".into());
            }
            let pair = li != 0.0 && j + 1 < nn;
            let vnorm: f64 = (0..nn)
                .map(|i| u[(i, j)].abs() + if pair { u[(i, j + 1)].abs() } else { 0.0 })
                .sum();
            // residual of A v = λ v for λ = lr ± i|li|: the sign that fits
            let resid = |b: f64| -> f64 {
                (0..nn)
                    .map(|i| {
                        let (vr, vi) = (u[(i, j)], if pair { u[(i, j + 1)] } else { 0.0 });
                        let (ar, ai) = (au[(i, j)], if pair { au[(i, j + 1)] } else { 0.0 });
                        (ar - (lr * vr - b * vi)).abs() + (ai - (lr * vi + b * vr)).abs()
                    })
                    .sum()
            };
            let b = if pair {
                let (p, q) = (resid(li.abs()), resid(-li.abs()));
                if p <= q {
                    li.abs()
                } else {
                    -li.abs()
                }
            } else {
                0.0
            };
            let r = resid(b) / (norm_a * vnorm).max(f64::MIN_POSITIVE);
            if r.is_nan() || r > MAX_RESIDUAL {
                return Err(format!("eigenvector residual {r:.1e}"));
            }
            modes.push((lr, b, j, pair));
            j += if pair { 2 } else { 1 };
        }
        let uinv = u.partial_piv_lu().solve(Mat::<f64>::identity(nn, nn));
        let condition = norm1(&u) * norm1(&uinv);
        if condition.is_nan() || condition > MAX_CONDITION {
            return Err(format!(
                "eigenvector condition number {condition:.1e} > {MAX_CONDITION:.0e}"
            ));
        }
        let nc = modes.len();
        let np = nc.div_ceil(LANES) * LANES;
        let mut me = Self {
            n,
            m,
            nc,
            np,
            lam: CVec::zeros(np),
            rec: CVec::zeros(nn * np),
            proj: CVec::zeros(nn * np),
            wf: CVec::zeros(m * np),
            wc: CVec::zeros(np),
            ws: CVec::zeros(np),
            wg: CVec::zeros(np),
            cq: CVec::zeros(m * np),
            cv: CVec::zeros(m * np),
            cvl: CVec::zeros(m * np),
            cw: CVec::zeros(m * m * np),
            minv_p: vec![0.0; m * m],
            minv_f: [vec![0.0; m], vec![0.0; m], vec![0.0; m]],
            q_weight: vec![0.0; np],
            condition,
        };
        for (c, &(lr, li, j, pair)) in modes.iter().enumerate() {
            me.lam.re[c] = lr;
            me.lam.im[c] = li;
            for r in 0..nn {
                // physical units: q̇ rows are s × the balanced ones
                let sc = if r < n { 1.0 } else { s };
                me.rec.re[r * np + c] = sc * u[(r, j)];
                me.rec.im[r * np + c] = if pair { sc * u[(r, j + 1)] } else { 0.0 };
                // z = ξ_j − i ξ_{j+1}, ξ = U⁻¹ [q; q̇/s]
                let sp = if r < n { 1.0 } else { 1.0 / s };
                me.proj.re[r * np + c] = sp * uinv[(j, r)];
                me.proj.im[r * np + c] = if pair { -sp * uinv[(j + 1, r)] } else { 0.0 };
            }
        }
        // inputs: w(u) = Σ_i p_{n+i} (M⁻¹u)_i
        let project = |col: usize, out_re: &mut [f64], out_im: &mut [f64]| {
            for c in 0..nc {
                let (mut wr, mut wi) = (0.0, 0.0);
                for i in 0..n {
                    let v = x[(i, col)];
                    wr += me.proj.re[(n + i) * np + c] * v;
                    wi += me.proj.im[(n + i) * np + c] * v;
                }
                out_re[c] = wr;
                out_im[c] = wi;
            }
        };
        let (mut wf, mut wc, mut ws, mut wg) = (
            CVec::zeros(m * np),
            CVec::zeros(np),
            CVec::zeros(np),
            CVec::zeros(np),
        );
        for b in 0..m {
            let r = b * np..(b + 1) * np;
            project(2 * n + b, &mut wf.re[r.clone()], &mut wf.im[r]);
        }
        project(2 * n + m, &mut wc.re, &mut wc.im);
        project(2 * n + m + 1, &mut ws.re, &mut ws.im);
        project(2 * n + m + 2, &mut wg.re, &mut wg.im);
        (me.wf, me.wc, me.ws, me.wg) = (wf, wc, ws, wg);
        for a in 0..m {
            for b in 0..m {
                for c in 0..nc {
                    let (qr, qi) = (
                        me.rec.re[model.nl_dofs[a] * np + c],
                        me.rec.im[model.nl_dofs[a] * np + c],
                    );
                    let (wr, wi) = (me.wf.re[b * np + c], me.wf.im[b * np + c]);
                    let i = (a + b * m) * np + c;
                    me.cw.re[i] = qr * wr - qi * wi;
                    me.cw.im[i] = qr * wi + qi * wr;
                }
            }
        }
        for c in 0..nc {
            me.q_weight[c] = (0..n)
                .map(|r| me.rec.re[r * np + c].hypot(me.rec.im[r * np + c]))
                .fold(0.0, f64::max);
        }
        for (a, &d) in model.nl_dofs.iter().enumerate() {
            for c in 0..nc {
                let (qr, qi) = (me.rec.re[d * np + c], me.rec.im[d * np + c]);
                let (vr, vi) = (me.rec.re[(n + d) * np + c], me.rec.im[(n + d) * np + c]);
                me.cq.re[a * np + c] = qr;
                me.cq.im[a * np + c] = qi;
                me.cv.re[a * np + c] = vr;
                me.cv.im[a * np + c] = vi;
                me.cvl.re[a * np + c] = vr * me.lam.re[c] - vi * me.lam.im[c];
                me.cvl.im[a * np + c] = vr * me.lam.im[c] + vi * me.lam.re[c];
            }
            for b in 0..m {
                me.minv_p[a + b * m] = x[(d, 2 * n + b)];
            }
            for k in 0..3 {
                me.minv_f[k][a] = x[(d, 2 * n + m + k)];
            }
        }
        Ok(me)
    }

    /// A zero modal state.
    pub fn zero_state(&self) -> CVec {
        CVec::zeros(self.np)
    }

    /// `z` of the physical state `qv` = [q; q̇] (length 2n).
    pub fn project(&self, qv: &[f64], z: &mut CVec) {
        let np = self.np;
        z.re.fill(0.0);
        z.im.fill(0.0);
        for (r, &xr) in qv[..2 * self.n].iter().enumerate() {
            if xr != 0.0 {
                let (pr, pi) = (&self.proj.re[r * np..][..np], &self.proj.im[r * np..][..np]);
                for c in 0..np {
                    z.re[c] += pr[c] * xr;
                    z.im[c] += pi[c] * xr;
                }
            }
        }
    }

    /// An upper bound of max_i |q_i| for the state `z`:
    /// `Σⱼ maxᵢ|V_ij| (|Re zⱼ| + |Im zⱼ|)` (NaN when `z` is not finite), so a
    /// runaway check needs no reconstruction while the bound holds.
    pub fn q_bound(&self, z: &CVec) -> f64 {
        dispatch(
            #[inline(always)]
            || {
                let mut acc = [0.0; LANES];
                for ((w, zr), zi) in self
                    .q_weight
                    .chunks_exact(LANES)
                    .zip(z.re.chunks_exact(LANES))
                    .zip(z.im.chunks_exact(LANES))
                {
                    for l in 0..LANES {
                        acc[l] += w[l] * (zr[l].abs() + zi[l].abs());
                    }
                }
                (acc[0] + acc[1]) + (acc[2] + acc[3])
            },
        )
    }

    /// Displacements of the nonlinear DOFs of the state `z` into `u` (m).
    #[inline(always)]
    pub fn nl_displacements(&self, z: &CVec, u: &mut [f64]) {
        let np = self.np;
        for (a, ua) in u[..self.m].iter_mut().enumerate() {
            let r = a * np..(a + 1) * np;
            *ua = dot_re(&self.cq.re[r.clone()], &self.cq.im[r], &z.re, &z.im);
        }
    }

    /// Displacements and velocities of the nonlinear DOFs of the state `z`
    /// into `u`, `v` (m each).
    #[inline(always)]
    pub fn nl_displacements_velocities(&self, z: &CVec, u: &mut [f64], v: &mut [f64]) {
        let np = self.np;
        for (a, (ua, va)) in u[..self.m].iter_mut().zip(&mut v[..self.m]).enumerate() {
            let r = a * np..(a + 1) * np;
            *ua = dot_re(&self.cq.re[r.clone()], &self.cq.im[r.clone()], &z.re, &z.im);
            *va = dot_re(&self.cv.re[r.clone()], &self.cv.im[r], &z.re, &z.im);
        }
    }

    /// Row `r` of the physical state [q; q̇] from `z`.
    #[inline]
    pub fn row(&self, z: &CVec, r: usize) -> f64 {
        let np = self.np;
        dot_re(
            &self.rec.re[r * np..][..np],
            &self.rec.im[r * np..][..np],
            &z.re,
            &z.im,
        )
    }

    /// Accelerations of the nonlinear DOFs from `z` at the forces `f` and
    /// the forcing phase (sin Ωt, cos Ωt): `q̈ = Re(c_v λ z) + M⁻¹(F(t) + P f)`.
    pub fn nl_acceleration(&self, z: &CVec, f: &[f64], (s, c): (f64, f64), out: &mut [f64]) {
        let (np, m) = (self.np, self.m);
        for (a, o) in out[..m].iter_mut().enumerate() {
            let r = a * np..(a + 1) * np;
            let mut acc = dot_re(&self.cvl.re[r.clone()], &self.cvl.im[r], &z.re, &z.im);
            acc += c * self.minv_f[0][a] + s * self.minv_f[1][a] + self.minv_f[2][a];
            for (b, &fb) in f[..m].iter().enumerate() {
                acc += self.minv_p[a + b * m] * fb;
            }
            *o = acc;
        }
    }
}
