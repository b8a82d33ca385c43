//! Modal (diagonal) propagation of the average-acceleration Newmark step.
//!
//! For γ = ½, β = ¼, α = 0 one step is exactly the trapezoidal rule on the
//! first-order form of the equation of motion,
//!
//! ```text
//! ẋ = A x + B u,   x = [q; q̇],   A = [0 I; −M⁻¹K −M⁻¹C_Ω],   B u = [0; M⁻¹u],
//! u(t) = Fc cos Ωt + Fs sin Ωt + F_g + P f,
//! x₁ = x₀ + (h/2)(A(x₀ + x₁) + B(u₀ + u₁))
//! ```
//!
//! (q₁ = q₀ + h q̇₀ + h²/4 (q̈₀ + q̈₁) is q₁ = q₀ + h/2 (q̇₀ + q̇₁)). With the
//! eigen-decomposition A vⱼ = λⱼ vⱼ the state is `x = Σⱼ Re(vⱼ zⱼ)` with one
//! complex coordinate per conjugate pair (and a real one per real
//! eigenvalue), and each coordinate steps on its own:
//!
//! ```text
//! z₁ = μ z₀ + κ (w(u₀) + w(u₁)),   μ = (1 + hλ/2)/(1 − hλ/2),   κ = (h/2)/(1 − hλ/2),
//! ```
//!
//! `w(u)` the modal projection of B u. The eigenvectors are the same for
//! every step length, so a sub-step of any length (an event split) costs n_c
//! complex divisions instead of a refactorisation, and a grid step costs
//! O(n_c (m + 3)) for the propagation plus O(n_c m) for the linear
//! prediction of the m nonlinear DOFs, instead of the dense O(n²) step map.
//! The nonlinear DOFs' end state follows from `u = u_lin + S f₁`,
//! `S = Re Σⱼ c_j κⱼ w_j(P)`, exactly as with the physical operator; the rest
//! of the physical state is reconstructed only when it is read.
//!
//! The decomposition is done once per run on the balanced matrix of
//! `rotordyn-linear` (`[q; q̇/s]`, s² the largest diagonal entry of M⁻¹K)
//! with faer's real Schur-based solver. It is used only when it is
//! trustworthy: eigenpair residuals ≤ 1e-9 ‖A‖ and condition number
//! ‖U‖₁‖U⁻¹‖₁ ≤ [`MAX_CONDITION`] of the eigenvector matrix (a defective or
//! nearly defective A — free rigid-body modes, coalescing eigenvalues — is
//! refused and the physical operator steps instead). Rounding in the modal
//! coordinates reaches the physical state amplified by at most that
//! condition number.
//!
//! Every kernel runs four coordinates at a time with explicit partial sums
//! and no fused multiply–add (see `dense`), so every CPU gives the same bits.

use crate::dense::dispatch;
use crate::model::LinearModel;
use crate::operator::Coef;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd;
use faer::linalg::solvers::Solve;
use faer::{Mat, Par};

/// Coordinates per kernel pass (the arrays are padded with zeros to it).
const LANES: usize = 4;

/// Largest accepted condition number of the eigenvector matrix.
pub(crate) const MAX_CONDITION: f64 = 1e9;

/// Largest accepted eigenpair residual ‖A v − λ v‖ / (‖A‖ ‖v‖).
const MAX_RESIDUAL: f64 = 1e-9;

/// Complex vector in split storage, padded to a multiple of [`LANES`].
#[derive(Clone, Debug, Default)]
pub(crate) struct CVec {
    pub re: Vec<f64>,
    pub im: Vec<f64>,
}

impl CVec {
    fn zeros(len: usize) -> Self {
        Self {
            re: vec![0.0; len],
            im: vec![0.0; len],
        }
    }
}

/// The modal form of one linear model (see the module documentation).
pub(crate) struct ModalBasis {
    n: usize,
    m: usize,
    /// Modal coordinates (one per conjugate pair or real eigenvalue).
    pub nc: usize,
    /// `nc` rounded up to [`LANES`].
    np: usize,
    lam: CVec,
    /// Rows of V in physical units: row r of [q; q̇] at `r·np`.
    rec: CVec,
    /// Projection: coordinate j of `z = Σ_r p_r x_r` with `p_r` at `r·np`.
    proj: CVec,
    /// Modal input of a unit force on nonlinear DOF b (at `b·np`).
    wf: CVec,
    /// Modal inputs of Fc, Fs, F_g.
    wc: CVec,
    ws: CVec,
    wg: CVec,
    /// V rows of the nonlinear DOFs' displacements and velocities (`a·np`),
    /// and the velocity rows times λ (for accelerations).
    cq: CVec,
    cv: CVec,
    cvl: CVec,
    /// `c_q,a ⊙ w(P_b)` (at `(a + b·m)·np`): S of any step length is
    /// `Re Σⱼ (c_q,a w(P_b))ⱼ κⱼ`.
    cw: CVec,
    /// M⁻¹P at the nonlinear DOFs (`[a + b·m]`) and M⁻¹Fc, M⁻¹Fs, M⁻¹F_g there.
    minv_p: Vec<f64>,
    minv_f: [Vec<f64>; 3],
    /// max_r |V_rj| over the displacement rows (for [`Self::q_bound`]).
    q_weight: Vec<f64>,
    /// ‖U‖₁‖U⁻¹‖₁ of the balanced eigenvector matrix.
    pub condition: f64,
}

/// One step length's modal operator.
pub(crate) struct ModalOp {
    pub coef: Coef,
    mu: CVec,
    /// κ = (h/2)/(1 − hλ/2).
    kap: CVec,
    /// κ·w of the nonlinear forces (`b·np`), of Fc, Fs and 2κ·w of F_g.
    kf: CVec,
    /// (1 + μ) κ w of the nonlinear forces (the grid step from form y).
    g: CVec,
    kc: CVec,
    ks: CVec,
    kg2: CVec,
    /// S (m × m, column-major): the end displacement of the nonlinear DOFs
    /// per unit end force.
    pub s: Vec<f64>,
    /// The input vectors are built (see [`ModalOp::set_length`]).
    full: bool,
    /// The grid step's data chunk by chunk for the AVX2 kernel: per four
    /// coordinates, 4-lane vectors of [Re μ, Im μ, κw_c, κw_s, 2κw_g (re, im
    /// each), κw(P_b) (re, im; b = 0…m−1), (1+μ)κw(P_b) (re, im), then per
    /// nonlinear DOF a: c_q,a and c_v,a (re, im)] — one pointer, fixed
    /// offsets.
    pack: Vec<f64>,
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

/// `Re Σⱼ cⱼ zⱼ` with four partial sums in a fixed order.
#[inline(always)]
fn dot_re(cr: &[f64], ci: &[f64], zr: &[f64], zi: &[f64]) -> f64 {
    let mut acc = [0.0; LANES];
    for (((cr, ci), zr), zi) in cr
        .chunks_exact(LANES)
        .zip(ci.chunks_exact(LANES))
        .zip(zr.chunks_exact(LANES))
        .zip(zi.chunks_exact(LANES))
    {
        for l in 0..LANES {
            acc[l] += cr[l] * zr[l] - ci[l] * zi[l];
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3])
}

/// `z += k·x` for a complex vector `k` and a real `x`.
#[inline(always)]
fn axpy_c(kr: &[f64], ki: &[f64], x: f64, z: &mut CVec) {
    let np = kr.len();
    axpy(&mut z.re[..np], kr, x);
    axpy(&mut z.im[..np], &ki[..np], x);
}

/// `o = s·a·b` elementwise for complex `a`, `b` and a real `s`.
#[inline(always)]
fn cmul_into(
    (or, oi): (&mut [f64], &mut [f64]),
    (ar, ai): (&[f64], &[f64]),
    (br, bi): (&[f64], &[f64]),
    s: f64,
) {
    let np = or.len();
    let (oi, ar, ai, br, bi) = (&mut oi[..np], &ar[..np], &ai[..np], &br[..np], &bi[..np]);
    for c in 0..np {
        or[c] = s * (ar[c] * br[c] - ai[c] * bi[c]);
        oi[c] = s * (ar[c] * bi[c] + ai[c] * br[c]);
    }
}

/// `o = w_c cc + w_s ss + 2 w_g` elementwise.
#[inline(always)]
fn forcing_into(
    (or, oi): (&mut [f64], &mut [f64]),
    [(cr, ci), (sr, si), (gr, gi)]: [(&[f64], &[f64]); 3],
    (cc, ss): (f64, f64),
) {
    let np = or.len();
    let (cr, sr, gr) = (&cr[..np], &sr[..np], &gr[..np]);
    for c in 0..np {
        or[c] = cr[c] * cc + sr[c] * ss + 2.0 * gr[c];
    }
    let (oi, ci, si, gi) = (&mut oi[..np], &ci[..np], &si[..np], &gi[..np]);
    for c in 0..np {
        oi[c] = ci[c] * cc + si[c] * ss + 2.0 * gi[c];
    }
}

/// `o = μ z + κ o` elementwise (complex).
#[inline(always)]
fn rotate_add_scaled(
    (or, oi): (&mut [f64], &mut [f64]),
    (zr, zi): (&[f64], &[f64]),
    (mr, mi): (&[f64], &[f64]),
    (kr, ki): (&[f64], &[f64]),
) {
    let np = or.len();
    let (oi, zr, zi, mr, mi, kr, ki) = (
        &mut oi[..np],
        &zr[..np],
        &zi[..np],
        &mr[..np],
        &mi[..np],
        &kr[..np],
        &ki[..np],
    );
    for c in 0..np {
        let (ar, ai) = (or[c], oi[c]);
        or[c] = (mr[c] * zr[c] - mi[c] * zi[c]) + (kr[c] * ar - ki[c] * ai);
        oi[c] = (mr[c] * zi[c] + mi[c] * zr[c]) + (kr[c] * ai + ki[c] * ar);
    }
}

/// `y += k·x` (separate slices, so the loop vectorises without alias checks).
#[inline(always)]
fn axpy(y: &mut [f64], k: &[f64], x: f64) {
    for (yi, &ki) in y.iter_mut().zip(k) {
        *yi += ki * x;
    }
}

/// `o = μ z + k_c cc + k_s ss + k_g` elementwise (complex μ, z, k).
#[inline(always)]
fn rotate_and_force(
    (or, oi): (&mut [f64], &mut [f64]),
    (zr, zi): (&[f64], &[f64]),
    (mr, mi): (&[f64], &[f64]),
    [(kcr, kci), (ksr, ksi), (kgr, kgi)]: [(&[f64], &[f64]); 3],
    (cc, ss): (f64, f64),
) {
    let np = or.len();
    let (zr, zi, mr, mi) = (&zr[..np], &zi[..np], &mr[..np], &mi[..np]);
    let (kcr, ksr, kgr) = (&kcr[..np], &ksr[..np], &kgr[..np]);
    for c in 0..np {
        or[c] = (mr[c] * zr[c] - mi[c] * zi[c]) + kcr[c] * cc + ksr[c] * ss + kgr[c];
    }
    let (oi, kci, ksi, kgi) = (&mut oi[..np], &kci[..np], &ksi[..np], &kgi[..np]);
    for c in 0..np {
        oi[c] = (mr[c] * zi[c] + mi[c] * zr[c]) + kci[c] * cc + ksi[c] * ss + kgi[c];
    }
}

impl ModalOp {
    /// The operator of step length `h` (s).
    pub fn new(basis: &ModalBasis, h: f64) -> Self {
        let (np, m) = (basis.np, basis.m);
        let mut op = Self {
            coef: Coef::new(h, 0.5, 0.25, 0.0),
            mu: CVec::zeros(np),
            kap: CVec::zeros(np),
            kf: CVec::zeros(m * np),
            g: CVec::zeros(m * np),
            kc: CVec::zeros(np),
            ks: CVec::zeros(np),
            kg2: CVec::zeros(np),
            s: vec![0.0; m * m],
            full: true,
            pack: vec![0.0; np / LANES * pack_stride(m)],
        };
        op.set_length(basis, h, true);
        op
    }

    /// The prediction of a scratch operator (κ applied here):
    /// `out = μ z + κ ⊙ (w_c cc + w_s ss + 2 w_g + Σ_b w(P_b) f_b)` and the
    /// nonlinear DOFs' displacements and velocities of `out`.
    #[allow(clippy::too_many_arguments)]
    fn predict_scratch(
        &self,
        basis: &ModalBasis,
        z: &CVec,
        f: &[f64],
        (cc, ss): (f64, f64),
        out: &mut CVec,
        u_lin: &mut [f64],
        v_lin: &mut [f64],
    ) {
        dispatch(
            #[inline(always)]
            || {
                let (np, m) = (basis.np, basis.m);
                forcing_into(
                    (&mut out.re[..np], &mut out.im[..np]),
                    [
                        (&basis.wc.re[..np], &basis.wc.im[..np]),
                        (&basis.ws.re[..np], &basis.ws.im[..np]),
                        (&basis.wg.re[..np], &basis.wg.im[..np]),
                    ],
                    (cc, ss),
                );
                for (b, &fb) in f[..m].iter().enumerate() {
                    axpy_c(
                        &basis.wf.re[b * np..][..np],
                        &basis.wf.im[b * np..][..np],
                        fb,
                        out,
                    );
                }
                rotate_add_scaled(
                    (&mut out.re[..np], &mut out.im[..np]),
                    (&z.re[..np], &z.im[..np]),
                    (&self.mu.re[..np], &self.mu.im[..np]),
                    (&self.kap.re[..np], &self.kap.im[..np]),
                );
                for a in 0..m {
                    let r = a * np..(a + 1) * np;
                    let (qr, qi) = (&basis.cq.re[r.clone()], &basis.cq.im[r.clone()]);
                    u_lin[a] = dot_re(qr, qi, &out.re, &out.im);
                    v_lin[a] = dot_re(&basis.cv.re[r.clone()], &basis.cv.im[r], &out.re, &out.im);
                }
            },
        )
    }

    /// End state of a scratch sub-step: `zb = zt + κ ⊙ Σ_b w(P_b) f_b`.
    fn finish_scratch(&self, basis: &ModalBasis, f: &[f64], zt: &CVec, zb: &mut CVec) {
        dispatch(
            #[inline(always)]
            || {
                let np = basis.np;
                zb.re.fill(0.0);
                zb.im.fill(0.0);
                for (b, &fb) in f.iter().enumerate() {
                    axpy_c(
                        &basis.wf.re[b * np..][..np],
                        &basis.wf.im[b * np..][..np],
                        fb,
                        zb,
                    );
                }
                let (zbr, zbi) = (&mut zb.re[..np], &mut zb.im[..np]);
                let (ztr, zti) = (&zt.re[..np], &zt.im[..np]);
                let (kr, ki) = (&self.kap.re[..np], &self.kap.im[..np]);
                for c in 0..np {
                    let (ar, ai) = (zbr[c], zbi[c]);
                    zbr[c] = ztr[c] + (kr[c] * ar - ki[c] * ai);
                    zbi[c] = zti[c] + (kr[c] * ai + ki[c] * ar);
                }
            },
        )
    }

    /// Rebuilds the operator for the step length `h` (no allocation).
    /// `full`: also the input vectors κ w (forces and forcing) and the
    /// form-y inputs (1 + μ) κ w(P), for the grid step, which runs every
    /// step; a scratch (event) operator keeps μ, κ and S only and applies κ
    /// in its prediction.
    pub fn set_length(&mut self, basis: &ModalBasis, h: f64, full: bool) {
        self.full = full;
        dispatch(
            #[inline(always)]
            || self.set_length_kernel(basis, h, full),
        )
    }

    #[inline(always)]
    fn set_length_kernel(&mut self, basis: &ModalBasis, h: f64, full: bool) {
        let (np, m) = (basis.np, basis.m);
        self.coef = Coef::new(h, 0.5, 0.25, 0.0);
        let hh = 0.5 * h;
        // elementwise over the coordinates (padding: λ = 0, inputs 0)
        {
            let (lr, li) = (&basis.lam.re[..np], &basis.lam.im[..np]);
            let (mr, mi) = (&mut self.mu.re[..np], &mut self.mu.im[..np]);
            let (kr, ki) = (&mut self.kap.re[..np], &mut self.kap.im[..np]);
            for c in 0..np {
                // 1/(1 − hλ/2), μ = (1 + hλ/2)/(1 − hλ/2), κ = (h/2)/(1 − hλ/2)
                let (dr, di) = (1.0 - hh * lr[c], -hh * li[c]);
                let den = dr * dr + di * di;
                let (ir, ii) = (dr / den, -di / den);
                let (nr, ni) = (1.0 + hh * lr[c], hh * li[c]);
                mr[c] = nr * ir - ni * ii;
                mi[c] = nr * ii + ni * ir;
                kr[c] = hh * ir;
                ki[c] = hh * ii;
            }
        }
        let kap = (&self.kap.re[..np], &self.kap.im[..np]);
        if !full {
            for b in 0..m {
                for a in 0..m {
                    let r = (a + b * m) * np..(a + b * m + 1) * np;
                    self.s[a + b * m] =
                        dot_re(&basis.cw.re[r.clone()], &basis.cw.im[r], kap.0, kap.1);
                }
            }
            return;
        }
        for b in 0..m {
            let r = b * np..(b + 1) * np;
            cmul_into(
                (&mut self.kf.re[r.clone()], &mut self.kf.im[r.clone()]),
                kap,
                (&basis.wf.re[r.clone()], &basis.wf.im[r.clone()]),
                1.0,
            );
            {
                let (gr, gi) = (&mut self.g.re[r.clone()], &mut self.g.im[r.clone()]);
                let (fr, fi) = (&self.kf.re[r.clone()], &self.kf.im[r]);
                let (mr, mi) = (&self.mu.re[..np], &self.mu.im[..np]);
                for c in 0..np {
                    gr[c] = (1.0 + mr[c]) * fr[c] - mi[c] * fi[c];
                    gi[c] = (1.0 + mr[c]) * fi[c] + mi[c] * fr[c];
                }
            }
        }
        for (out, w, scale) in [
            (&mut self.kc, &basis.wc, 1.0),
            (&mut self.ks, &basis.ws, 1.0),
            (&mut self.kg2, &basis.wg, 2.0),
        ] {
            cmul_into(
                (&mut out.re[..np], &mut out.im[..np]),
                kap,
                (&w.re[..np], &w.im[..np]),
                scale,
            );
        }
        for b in 0..m {
            let (kr, ki) = (&self.kf.re[b * np..][..np], &self.kf.im[b * np..][..np]);
            for a in 0..m {
                let (cr, ci) = (&basis.cq.re[a * np..][..np], &basis.cq.im[a * np..][..np]);
                self.s[a + b * m] = dot_re(cr, ci, kr, ki);
            }
        }
        let stride = pack_stride(m);
        for (ch, rec) in self.pack.chunks_exact_mut(stride).enumerate() {
            let mut put = |k: usize, v: &[f64], off: usize| {
                let c0 = off + ch * LANES;
                rec[k * LANES..(k + 1) * LANES].copy_from_slice(&v[c0..c0 + LANES]);
            };
            for (k, v) in [
                &self.mu.re,
                &self.mu.im,
                &self.kc.re,
                &self.kc.im,
                &self.ks.re,
                &self.ks.im,
                &self.kg2.re,
                &self.kg2.im,
            ]
            .into_iter()
            .enumerate()
            {
                put(k, v, 0);
            }
            for b in 0..m {
                put(8 + 2 * b, &self.kf.re, b * np);
                put(9 + 2 * b, &self.kf.im, b * np);
                put(8 + 2 * m + 2 * b, &self.g.re, b * np);
                put(9 + 2 * m + 2 * b, &self.g.im, b * np);
            }
            for a in 0..m {
                let o = 8 + 4 * m + 4 * a;
                put(o, &basis.cq.re, a * np);
                put(o + 1, &basis.cq.im, a * np);
                put(o + 2, &basis.cv.re, a * np);
                put(o + 3, &basis.cv.im, a * np);
            }
        }
    }

    /// Linear prediction `out = μ z + Σ_b inp_b f_b + κ(w_c (c₀ + c₁) +
    /// w_s (s₀ + s₁) + 2 w_g)` with the force input vectors `inp` (κ w(P) or
    /// (1 + μ) κ w(P), see [`ModalEngine`]); the nonlinear DOFs'
    /// displacements and velocities of `out` into `u_lin`, `v_lin`.
    #[allow(clippy::too_many_arguments)]
    fn predict<const M: usize>(
        &self,
        basis: &ModalBasis,
        z: &CVec,
        inp: &CVec,
        f: &[f64],
        (cc, ss): (f64, f64),
        out: &mut CVec,
        u_lin: &mut [f64],
        v_lin: &mut [f64],
    ) {
        #[cfg(target_arch = "x86_64")]
        if M > 0 && self.full {
            if let Some(simd) = pulp::x86::V3::try_new() {
                let use_g = std::ptr::eq(inp, &self.g);
                simd.vectorize(
                    #[inline(always)]
                    || self.predict_v3::<M>(simd, basis, z, use_g, f, (cc, ss), out, u_lin, v_lin),
                );
                return;
            }
        }
        self.predict_portable::<M>(basis, z, inp, f, (cc, ss), out, u_lin, v_lin)
    }

    /// [`Self::predict`] in elementwise passes and separate dot products
    /// (any instruction set; the reference for the AVX2 kernel's bits).
    #[allow(clippy::too_many_arguments)]
    fn predict_portable<const M: usize>(
        &self,
        basis: &ModalBasis,
        z: &CVec,
        inp: &CVec,
        f: &[f64],
        (cc, ss): (f64, f64),
        out: &mut CVec,
        u_lin: &mut [f64],
        v_lin: &mut [f64],
    ) {
        dispatch(
            #[inline(always)]
            || {
                let m = if M > 0 { M } else { basis.m };
                let np = basis.np;
                // elementwise passes (separate slices: no aliasing, vectorised)
                rotate_and_force(
                    (&mut out.re[..np], &mut out.im[..np]),
                    (&z.re[..np], &z.im[..np]),
                    (&self.mu.re[..np], &self.mu.im[..np]),
                    [
                        (&self.kc.re[..np], &self.kc.im[..np]),
                        (&self.ks.re[..np], &self.ks.im[..np]),
                        (&self.kg2.re[..np], &self.kg2.im[..np]),
                    ],
                    (cc, ss),
                );
                for (b, &fb) in f[..m].iter().enumerate() {
                    axpy_c(&inp.re[b * np..][..np], &inp.im[b * np..][..np], fb, out);
                }
                for a in 0..m {
                    let r = a * np..(a + 1) * np;
                    let (qr, qi) = (&basis.cq.re[r.clone()], &basis.cq.im[r.clone()]);
                    u_lin[a] = dot_re(qr, qi, &out.re, &out.im);
                    v_lin[a] = dot_re(&basis.cv.re[r.clone()], &basis.cv.im[r], &out.re, &out.im);
                }
            },
        )
    }

    /// [`Self::predict`] for M > 0 on AVX2 in one pass, four coordinates
    /// per 256-bit vector: the same IEEE operations in the same order as
    /// the portable kernel (no fused multiply–add), so the same bits.
    #[cfg(target_arch = "x86_64")]
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn predict_v3<const M: usize>(
        &self,
        simd: pulp::x86::V3,
        basis: &ModalBasis,
        z: &CVec,
        use_g: bool,
        f: &[f64],
        (cc, ss): (f64, f64),
        out: &mut CVec,
        u_lin: &mut [f64],
        v_lin: &mut [f64],
    ) {
        use pulp::{f64x4, Simd};
        let np = basis.np;
        debug_assert_eq!(basis.m, M);
        let stride = pack_stride(M);
        // which force inputs: κ w(P) or (1 + μ) κ w(P) (see the pack layout)
        let inp0 = if use_g { 8 + 2 * M } else { 8 };
        let (add, sub, mul) = (
            |a, b| simd.add_f64s(a, b),
            |a, b| simd.sub_f64s(a, b),
            |a, b| simd.mul_f64s(a, b),
        );
        let (vcc, vss) = (simd.splat_f64s(cc), simd.splat_f64s(ss));
        let fv: [f64x4; M] = std::array::from_fn(|b| simd.splat_f64s(f[b]));
        let zero = simd.splat_f64s(0.0);
        let mut ua = [zero; M];
        let mut va = [zero; M];
        let (zr_all, zi_all) = (&z.re[..np], &z.im[..np]);
        let (or_all, oi_all) = (&mut out.re[..np], &mut out.im[..np]);
        for (ch, rec) in self.pack.chunks_exact(stride).enumerate() {
            let c0 = ch * LANES;
            let ld = |k: usize| -> f64x4 { pulp::cast(*lanes(rec, k * LANES)) };
            let (mr, mi) = (ld(0), ld(1));
            let zr: f64x4 = pulp::cast(*lanes(zr_all, c0));
            let zi: f64x4 = pulp::cast(*lanes(zi_all, c0));
            let mut re = sub(mul(mr, zr), mul(mi, zi));
            re = add(re, mul(ld(2), vcc));
            re = add(re, mul(ld(4), vss));
            re = add(re, ld(6));
            let mut im = add(mul(mr, zi), mul(mi, zr));
            im = add(im, mul(ld(3), vcc));
            im = add(im, mul(ld(5), vss));
            im = add(im, ld(7));
            for (b, &fb) in fv.iter().enumerate() {
                re = add(re, mul(ld(inp0 + 2 * b), fb));
                im = add(im, mul(ld(inp0 + 2 * b + 1), fb));
            }
            let (rea, ima): ([f64; LANES], [f64; LANES]) = (pulp::cast(re), pulp::cast(im));
            or_all[c0..c0 + LANES].copy_from_slice(&rea);
            oi_all[c0..c0 + LANES].copy_from_slice(&ima);
            for a in 0..M {
                let o = 8 + 4 * M + 4 * a;
                ua[a] = add(ua[a], sub(mul(ld(o), re), mul(ld(o + 1), im)));
                va[a] = add(va[a], sub(mul(ld(o + 2), re), mul(ld(o + 3), im)));
            }
        }
        for a in 0..M {
            let (u, v): ([f64; LANES], [f64; LANES]) = (pulp::cast(ua[a]), pulp::cast(va[a]));
            u_lin[a] = (u[0] + u[1]) + (u[2] + u[3]);
            v_lin[a] = (v[0] + v[1]) + (v[2] + v[3]);
        }
    }
}

/// Doubles per coordinate chunk in [`ModalOp::pack`] for m nonlinear DOFs.
const fn pack_stride(m: usize) -> usize {
    (8 + 8 * m) * LANES
}

/// Entries `off … off + LANES` of `v` (the arrays are padded to LANES).
#[inline(always)]
fn lanes(v: &[f64], off: usize) -> &[f64; LANES] {
    v[off..off + LANES]
        .try_into()
        .expect("modal arrays are padded to whole lanes")
}

/// `out = z + Σ_b k_b f_b` for the m complex vectors `k` (at `b·np`).
fn add_inputs(k: &CVec, f: &[f64], z: &CVec, out: &mut CVec) {
    dispatch(
        #[inline(always)]
        || {
            let np = z.re.len();
            out.re.copy_from_slice(&z.re);
            out.im.copy_from_slice(&z.im);
            for (b, &fb) in f.iter().enumerate() {
                if fb != 0.0 {
                    axpy_c(&k.re[b * np..][..np], &k.im[b * np..][..np], fb, out);
                }
            }
        },
    )
}

/// The modal propagator's run state inside the integrator: the basis, the
/// grid-step and scratch operators, the current and candidate coordinates.
///
/// After a grid step the state is kept as `y = z − κ w(P f)` (`form_y`),
/// f the state's own nonlinear forces: then the next grid step is
/// `y₁ = μ y₀ + (1 + μ) κ w(P f₀) + forcing` and `z₁ = y₁ + κ w(P f₁)`, so
/// the end force enters through `S f₁` on the nonlinear DOFs only and no pass
/// over the coordinates is needed once f₁ is known. A sub-step of another
/// length first converts to `z` (events only), and so does every read of the
/// physical state (into a scratch vector: reading does not change the
/// trajectory's arithmetic).
pub(crate) struct ModalEngine {
    pub basis: ModalBasis,
    /// `[grid step Δt, scratch (any length)]`, indexed like the physical
    /// operators.
    ops: [ModalOp; 2],
    /// The state (`y` when `form_y`, else `z`).
    z: CVec,
    form_y: bool,
    /// The scratch sub-step's prediction z̃.
    zt: CVec,
    /// The candidate end state and its form.
    zb: CVec,
    zb_form_y: bool,
    /// Scratch for the true z of a state.
    zs: CVec,
    /// The nonlinear DOFs' accelerations in the integrator's state are
    /// those of the modal state (they are computed only when an event needs
    /// them).
    pub accel_ok: bool,
    /// State rows the energy integrals read besides the nonlinear DOFs'
    /// (the velocities of the unbalance and damper DOFs).
    energy_rows: Vec<usize>,
    /// `Re(V_r κ w(P_b))` of the grid operator for those rows (`[k·m + b]`).
    energy_kf: Vec<f64>,
    /// Per state row of [q; q̇]: a nonlinear DOF's row, kept by the solver.
    pub nl_row: Vec<bool>,
}

/// Index of the grid-step operator.
const GRID: usize = 0;

impl ModalEngine {
    /// The engine for `model` stepping Δt = `h`, or why it does not apply.
    pub fn new(model: &LinearModel, h: f64) -> Result<Self, String> {
        let basis = ModalBasis::new(model)?;
        let n = model.n;
        let mut nl_row = vec![false; 2 * n];
        for &d in &model.nl_dofs {
            nl_row[d] = true;
            nl_row[n + d] = true;
        }
        // velocities only: a trapezoidal sub-step moves q by len·(q̇₀ + q̇₁)/2
        let mut energy_rows: Vec<usize> = model
            .unb_nz
            .iter()
            .copied()
            .chain(model.damp_nz.iter().flat_map(|&(i, j, _)| [i, j]))
            .map(|i| n + i)
            .filter(|&r| !nl_row[r])
            .collect();
        energy_rows.sort_unstable();
        energy_rows.dedup();
        let mut scratch = ModalOp::new(&basis, h);
        scratch.set_length(&basis, h, false);
        let ops = [ModalOp::new(&basis, h), scratch];
        let np = basis.np;

        let m = basis.m;
        let mut energy_kf = vec![0.0; energy_rows.len() * m];
        for (k, &r) in energy_rows.iter().enumerate() {
            for b in 0..m {
                let kf = &ops[GRID].kf;
                let rr = r * np..(r + 1) * np;
                energy_kf[k * m + b] = dot_re(
                    &basis.rec.re[rr.clone()],
                    &basis.rec.im[rr],
                    &kf.re[b * np..(b + 1) * np],
                    &kf.im[b * np..(b + 1) * np],
                );
            }
        }
        Ok(Self {
            energy_kf,
            z: basis.zero_state(),
            form_y: false,
            zt: basis.zero_state(),
            zb: basis.zero_state(),
            zb_form_y: false,
            zs: basis.zero_state(),
            ops,
            accel_ok: false,
            energy_rows,
            nl_row,
            basis,
        })
    }

    /// The operator `op_idx` (0: grid step, 1: scratch).
    pub fn op(&self, op_idx: usize) -> &ModalOp {
        &self.ops[op_idx]
    }

    /// Sets the scratch operator's length (kept when unchanged).
    pub fn set_scratch_length(&mut self, h: f64) {
        let op = &mut self.ops[1];
        if op.coef.h.to_bits() != h.to_bits() {
            op.set_length(&self.basis, h, false);
        }
    }

    /// The state from the physical [q; q̇] (form z).
    pub fn project(&mut self, qv: &[f64]) {
        self.basis.project(qv, &mut self.z);
        self.form_y = false;
    }

    /// Converts the state to form z (its forces `f0` are about to change,
    /// or a sub-step of another length follows).
    pub fn make_form_z(&mut self, f0: &[f64]) {
        if self.form_y {
            let np = self.basis.np;
            for (b, &fb) in f0.iter().enumerate() {
                if fb != 0.0 {
                    let k = &self.ops[GRID].kf;
                    axpy_c(
                        &k.re[b * np..][..np],
                        &k.im[b * np..][..np],
                        fb,
                        &mut self.z,
                    );
                }
            }
            self.form_y = false;
        }
    }

    /// Linear prediction of sub-step `op_idx` from the state with forces
    /// `f0` (see [`ModalOp::predict`]).
    pub fn predict<const M: usize>(
        &mut self,
        op_idx: usize,
        f0: &[f64],
        phases: (f64, f64),
        u_lin: &mut [f64],
        v_lin: &mut [f64],
    ) {
        if op_idx == GRID {
            // y₁ = μ (y₀ or z₀) + ((1 + μ) κ w or κ w)(P f₀) + forcing
            let op = &self.ops[GRID];
            let inp = if self.form_y { &op.g } else { &op.kf };
            op.predict::<M>(
                &self.basis,
                &self.z,
                inp,
                f0,
                phases,
                &mut self.zb,
                u_lin,
                v_lin,
            );
            self.zb_form_y = true;
        } else {
            self.make_form_z(f0);
            let op = &self.ops[op_idx];
            op.predict_scratch(&self.basis, &self.z, f0, phases, &mut self.zt, u_lin, v_lin);
            self.zb_form_y = false;
        }
    }

    /// Candidate end state of a solved sub-step with end forces `f1`
    /// (repeatable: a sub-step may be solved twice).
    pub fn finish(&mut self, op_idx: usize, f1: &[f64]) {
        if op_idx != GRID {
            self.ops[op_idx].finish_scratch(&self.basis, f1, &self.zt, &mut self.zb);
        }
    }

    /// The energy integrals' rows of the candidate's physical state (end
    /// forces `f1`) into `x`.
    pub fn candidate_energy_rows(&self, f1: &[f64], x: &mut [f64]) {
        let m = f1.len();
        for (k, &r) in self.energy_rows.iter().enumerate() {
            let mut v = self.basis.row(&self.zb, r);
            if self.zb_form_y {
                // z = y + κ w(P f₁): row r of V κ w(P) per unit force
                for (b, &fb) in f1.iter().enumerate() {
                    v += self.energy_kf[k * m + b] * fb;
                }
            }
            x[r] = v;
        }
    }

    /// The candidate becomes the state.
    pub fn accept(&mut self) {
        std::mem::swap(&mut self.z, &mut self.zb);
        self.form_y = self.zb_form_y;
        self.accel_ok = false;
    }

    /// The state's true modal coordinates z (forces `f0`), in `zs` when
    /// the state is in form y.
    fn true_state(&mut self, f0: &[f64]) -> (&ModalBasis, &CVec) {
        if self.form_y {
            add_inputs(&self.ops[GRID].kf, f0, &self.z, &mut self.zs);
            (&self.basis, &self.zs)
        } else {
            (&self.basis, &self.z)
        }
    }

    /// The state's physical rows [q; q̇] except the nonlinear DOFs' (which
    /// the solver keeps) into `x`: all of them, or `only` those listed.
    pub fn state_rows(&mut self, f0: &[f64], only: Option<&[usize]>, x: &mut [f64]) {
        let nn = self.nl_row.len();
        let nl_row = std::mem::take(&mut self.nl_row);
        let (basis, z) = self.true_state(f0);
        let mut put = |r: usize| {
            if !nl_row[r] {
                x[r] = basis.row(z, r);
            }
        };
        match only {
            Some(rows) => rows.iter().for_each(|&r| put(r)),
            None => (0..nn).for_each(put),
        }
        self.nl_row = nl_row;
    }

    /// Accelerations of the nonlinear DOFs of the state (forces `f0`,
    /// forcing phase (sin Ωt, cos Ωt)).
    pub fn nl_acceleration(&mut self, f0: &[f64], sc: (f64, f64), out: &mut [f64]) {
        let (basis, z) = self.true_state(f0);
        basis.nl_acceleration(z, f0, sc, out);
    }

    /// Upper bound of max |q_i| of the state (forces `f0`), see
    /// [`ModalBasis::q_bound`]; NaN when the state is not finite.
    pub fn q_bound(&mut self, f0: &[f64]) -> f64 {
        // on the true z: in form y the parts y and κ w(P f) nearly cancel
        let (basis, z) = self.true_state(f0);
        basis.q_bound(z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn paper_model() -> LinearModel {
        let model = rotordyn_model::presets::get("paper").expect("paper preset");
        let sys = rotordyn_fe::assemble(&model).expect("assembles");
        let elements =
            crate::elements::elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
        LinearModel::prepare(&sys, 4500.0 * std::f64::consts::PI / 30.0, &elements, None)
            .expect("model")
    }

    /// Deterministic pseudo-random numbers in [−1, 1).
    fn noise(seed: u64, len: usize) -> Vec<f64> {
        let mut x = seed.wrapping_mul(6364136223846793005).wrapping_add(1);
        (0..len)
            .map(|_| {
                x = x
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (x >> 11) as f64 / (1u64 << 52) as f64 - 1.0
            })
            .collect()
    }

    /// Reconstructing the physical state of a projected one returns it
    /// (to the eigenvector condition number × ε), and the eigenvalues come
    /// in the model's count: one coordinate per pair or real root, 2n real
    /// dimensions in all.
    #[test]
    fn projection_and_reconstruction_invert_each_other() {
        let model = paper_model();
        let basis = ModalBasis::new(&model).expect("diagonalisable");
        let nn = 2 * model.n;
        let pairs = (0..basis.nc).filter(|&c| basis.lam.im[c] != 0.0).count();
        assert_eq!(2 * pairs + (basis.nc - pairs), nn);
        let x = noise(7, nn);
        let mut z = basis.zero_state();
        basis.project(&x, &mut z);
        let err = (0..nn)
            .map(|r| (basis.row(&z, r) - x[r]).abs())
            .fold(0.0, f64::max);
        // rows mix m and m/s: compare with the largest entry
        assert!(
            err < 10.0 * basis.condition * f64::EPSILON,
            "{err:e} (condition {:.1e})",
            basis.condition
        );
    }

    /// The AVX2 prediction kernel performs the portable kernel's operations
    /// in the same order: identical bits, for both input forms.
    #[test]
    fn avx2_prediction_has_the_portable_bits() {
        let model = paper_model();
        let basis = ModalBasis::new(&model).expect("diagonalisable");
        assert_eq!(basis.m, 3);
        let op = ModalOp::new(&basis, 1e-4);
        let np = basis.np;
        let mut z = basis.zero_state();
        z.re[..basis.nc].copy_from_slice(&noise(1, basis.nc));
        z.im[..basis.nc].copy_from_slice(&noise(2, basis.nc));
        let f = noise(3, 3);
        let run = |portable: bool, inp: &CVec| {
            let mut out = CVec::zeros(np);
            let (mut u, mut v) = (vec![0.0; 3], vec![0.0; 3]);
            if portable {
                op.predict_portable::<3>(
                    &basis,
                    &z,
                    inp,
                    &f,
                    (0.3, -0.7),
                    &mut out,
                    &mut u,
                    &mut v,
                );
            } else {
                op.predict::<3>(&basis, &z, inp, &f, (0.3, -0.7), &mut out, &mut u, &mut v);
            }
            let bits = |x: &[f64]| x.iter().map(|y| y.to_bits()).collect::<Vec<_>>();
            (bits(&out.re), bits(&out.im), bits(&u), bits(&v))
        };
        for inp in [&op.kf, &op.g] {
            assert_eq!(run(true, inp), run(false, inp));
        }
    }
}
