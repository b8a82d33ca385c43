//! Step operators: the linear algebra of one implicit step of length `h`.
//!
//! With `q̃ = q₀ + h v₀ + h²(½ − β) a₀`, `ṽ = v₀ + h(1 − γ) a₀`,
//! `a₁ = (q₁ − q̃)/(β h²)`, `v₁ = ṽ + γ/(β h)·(q₁ − q̃)`, the HHT-α equilibrium
//! (α = 0: Newmark) `M a₁ + (1+α)(C_Ω v₁ + K q₁) − α(C_Ω v₀ + K q₀) =
//! (1+α)F₁ − αF₀` (C_Ω = C + ΩG) becomes
//!
//! ```text
//! K_eff q₁ = A_q q₀ + A_v v₀ + A_a a₀ + (1+α)F_ext(t₁) − αF_ext(t₀) + P[(1+α) f₁ − α f₀]
//! K_eff = a₀ M + (1+α)(a₁ C_Ω + K),  a₀ = 1/(βh²), a₁ = γ/(βh)
//! A_q = a₀ M + (1+α) a₁ C_Ω + α K
//! A_v = a₀ h M + ((1+α)(a₁ h − 1) + α) C_Ω
//! A_a = a₀ h²(½−β) M + (1+α)(a₁ h²(½−β) − h(1−γ)) C_Ω
//! ```
//!
//! so `q₁ = q_lin + (1+α) Z f₁` with `Z = K_eff⁻¹ P` (n × m) and the linear
//! predictor `q_lin = T [q₀; v₀; a₀] + c_c w_c + c_s w_s + w_g − α Z f₀`,
//! `T = K_eff⁻¹ [A_q A_v A_a]` (n × 3n), `w_• = K_eff⁻¹ F_•`. On the nonlinear
//! DOFs `u = Pᵀ q₁` this leaves the m-dimensional problem
//! `u = Pᵀ q_lin + (1+α) S f(u, v(u))`, `S = Pᵀ Z` (Woodbury / Schur
//! complement on the nonlinear DOFs).
//!
//! The *base* operator (the grid step) is factorised once with faer's LU and
//! stores `T`: a step costs one dense n × 3n product. When K_eff is banded
//! (after a reverse Cuthill–McKee reordering, see `band`) and the band is
//! narrow, the grid step uses the banded factors instead: three band
//! products and one band solve, O(n·bandwidth) instead of O(n²). The *scratch* operator
//! (event and cut sub-steps of any length) refactorises in place with a small
//! dense LU and forms the predictor from M, C_Ω, K products; it caches the
//! last length.

use crate::band::{band_lu_in_place, band_lu_solve, band_matvec_acc, rcm, BandOrder};
use crate::dense::{matvec, matvec_acc, perm_lu_solve};
use crate::error::TransientError;
use crate::model::LinearModel;
use dyn_stack::{MemBuffer, MemStack};
use faer::linalg::solvers::Solve;
use faer::{Mat, MatMut, Par};

/// Largest size always refactorised with the banded kernel of `band` (below
/// it faer's blocking does not pay off; its overhead dominates at 21 DOF).
const SMALL_N: usize = 64;

/// Newmark/HHT coefficients for one step length.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Coef {
    pub h: f64,
    pub alpha: f64,
    pub a0c: f64,
    pub a1c: f64,
    /// h²(½ − β)
    pub qa: f64,
    /// h(1 − γ)
    pub va: f64,
    /// γ = ½, β = ¼, α = 0 (average acceleration, the trapezoidal rule).
    pub trapezoidal: bool,
}

impl Coef {
    pub fn new(h: f64, gamma: f64, beta: f64, alpha: f64) -> Self {
        Self {
            h,
            alpha,
            a0c: 1.0 / (beta * h * h),
            a1c: gamma / (beta * h),
            qa: h * h * (0.5 - beta),
            va: h * (1.0 - gamma),
            trapezoidal: gamma == 0.5 && beta == 0.25 && alpha == 0.0,
        }
    }
}

/// Columns of the base operator's step map (see [`StepOperator::base`]).
enum MapForm {
    /// `[T | w_c | w_s | w_g]` on `[q₀; v₀; a₀; c₁; s₁; 1]` (HHT-α, or a
    /// singular mass matrix).
    Full,
    /// The acceleration eliminated with the start equilibrium
    /// `M a₀ = F(t₀) + P f₀ − C_Ω v₀ − K q₀` (Newmark, α = 0):
    /// `q₀ + [T_q' − I | T_v' | w_c | w_s | w_g' | u_c | u_s | Y]` on
    /// `[q₀; v₀; c₁; s₁; 1; c₀; s₀; f₀]`: 2n + 5 + m columns instead of 3n + 3.
    Equilibrium,
}

enum Kind {
    Base {
        /// The step map's columns padded to `ld` rows (a multiple of 4,
        /// zeros below row n), so the product has no scalar remainder rows;
        /// its forcing and force columns are part of it.
        t_pad: Vec<f64>,
        ld: usize,
        form: MapForm,
        /// The product's input vector (the column order of `form`).
        x_ext: Vec<f64>,
        /// Padded result of the product (length `ld`).
        y_pad: Vec<f64>,
    },
    Scratch {
        /// P K_eff = L U (column-major n × n, no padding) with faer's
        /// blocked LU: used when K_eff is neither small nor banded.
        lu: Vec<f64>,
        /// Banded LU in a bandwidth-reducing order (see `band`), used when
        /// n ≤ [`SMALL_N`] or kl + ku ≤ n/2.
        band: Option<Box<Banded>>,
        /// Row permutation: (P b)ᵢ = b[fwd[i]].
        fwd: Vec<usize>,
        bwd: Vec<usize>,
        mem: MemBuffer,
        rhs: Vec<f64>,
        tmp: Vec<f64>,
    },
}

/// Banded form of the scratch operator: M, C_Ω, K in the RCM order and the
/// factors of K_eff in that order.
struct Banded {
    order: BandOrder,
    mass: Vec<f64>,
    damp_gyro: Vec<f64>,
    stiff: Vec<f64>,
    lu: Vec<f64>,
    piv: Vec<usize>,
    /// Work vectors in the permuted order.
    xp: Vec<f64>,
    rp: Vec<f64>,
}

impl Banded {
    fn new(model: &LinearModel) -> Self {
        let n = model.n;
        let order = rcm(n, |i, j| {
            let idx = i + j * n;
            model.mass[idx] != 0.0 || model.damp_gyro[idx] != 0.0 || model.stiff[idx] != 0.0
        });
        let permute = |a: &[f64]| -> Vec<f64> {
            let mut out = vec![0.0; n * n];
            for j in 0..n {
                for i in 0..n {
                    out[i + j * n] = a[order.perm[i] + order.perm[j] * n];
                }
            }
            out
        };
        Self {
            mass: permute(&model.mass),
            damp_gyro: permute(&model.damp_gyro),
            stiff: permute(&model.stiff),
            order,
            lu: vec![0.0; n * n],
            piv: vec![0; n],
            xp: vec![0.0; n],
            rp: vec![0.0; n],
        }
    }

    /// Fills the extended band (rows j−kl−ku … j+kl of column j, the only
    /// entries the banded LU touches) with K_eff and factorises.
    fn factor(&mut self, n: usize, c: &Coef) -> bool {
        let (kl, ku) = (self.order.kl, self.order.ku);
        let w = 1.0 + c.alpha;
        for j in 0..n {
            let r0 = j.saturating_sub(kl + ku);
            let r1 = (j + kl + 1).min(n);
            for idx in j * n + r0..j * n + r1 {
                self.lu[idx] =
                    c.a0c * self.mass[idx] + w * (c.a1c * self.damp_gyro[idx] + self.stiff[idx]);
            }
        }
        band_lu_in_place(&mut self.lu, n, kl, ku, &mut self.piv)
    }

    /// Solves K_eff x = `rp` (permuted order) in place.
    fn solve_permuted(&mut self, n: usize) {
        let (kl, ku) = (self.order.kl, self.order.ku);
        band_lu_solve(&self.lu, n, kl, ku, &self.piv, &mut self.rp);
    }

    /// `rp += A xp` for a permuted band matrix `which` (0 M, 1 C_Ω, 2 K).
    fn matvec_acc(&mut self, n: usize, which: usize) {
        let (kl, ku) = (self.order.kl, self.order.ku);
        let a = match which {
            0 => &self.mass,
            1 => &self.damp_gyro,
            _ => &self.stiff,
        };
        band_matvec_acc(a, n, kl, ku, &self.xp, &mut self.rp);
    }
}

/// One step operator (see module docs).
pub(crate) struct StepOperator {
    pub coef: Coef,
    /// Z = K_eff⁻¹ P, column-major n × m.
    pub z: Vec<f64>,
    /// S = Pᵀ Z, column-major m × m.
    pub s: Vec<f64>,
    kind: Kind,
    gamma: f64,
    beta: f64,
}

fn fill_keff(model: &LinearModel, c: &Coef, out: &mut [f64]) {
    let w = 1.0 + c.alpha;
    for idx in 0..out.len() {
        out[idx] = c.a0c * model.mass[idx] + w * (c.a1c * model.damp_gyro[idx] + model.stiff[idx]);
    }
}

/// `A_a M⁻¹ X` for X = K, C_Ω, F_c, F_s, F_g and P (see
/// [`StepOperator::base`]), column-major n × (columns of X).
struct Eliminated {
    k: Vec<f64>,
    c: Vec<f64>,
    fc: Vec<f64>,
    fs: Vec<f64>,
    fg: Vec<f64>,
    p: Vec<f64>,
}

/// The acceleration-elimination columns for Newmark (α = 0); `None` when
/// the mass matrix is singular (then the map keeps the acceleration).
fn equilibrium_columns(model: &LinearModel, c: &Coef) -> Option<Eliminated> {
    let n = model.n;
    let m = model.nl_dofs.len();
    let g0 = c.a0c * c.qa;
    let g1 = c.a1c * c.qa - c.va;
    // the trapezoidal rule's g₀ = 1, g₁ = 0 up to rounding of the
    // coefficients: exact values keep its discrete energy invariant exact
    let g0 = if (g0 - 1.0).abs() <= 16.0 * f64::EPSILON {
        1.0
    } else {
        g0
    };
    let g1 = if g1.abs() <= 16.0 * f64::EPSILON * c.va.abs() {
        0.0
    } else {
        g1
    };
    let mass = Mat::<f64>::from_fn(n, n, |i, j| model.mass[i + j * n]);
    let cols = 2 * n + 3 + m;
    // X = [K | C_Ω | F_c | F_s | F_g | P]
    let x = Mat::<f64>::from_fn(n, cols, |i, j| {
        if j < n {
            model.stiff[i + j * n]
        } else if j < 2 * n {
            model.damp_gyro[i + (j - n) * n]
        } else if j == 2 * n {
            model.fc[i]
        } else if j == 2 * n + 1 {
            model.fs[i]
        } else if j == 2 * n + 2 {
            model.fg[i]
        } else if model.nl_dofs[j - 2 * n - 3] == i {
            1.0
        } else {
            0.0
        }
    });
    let out = if g1 == 0.0 {
        Mat::<f64>::from_fn(n, cols, |i, j| g0 * x[(i, j)])
    } else {
        let minv_x = mass.partial_piv_lu().solve(&x);
        if !(0..cols).all(|j| (0..n).all(|i| minv_x[(i, j)].is_finite())) {
            return None;
        }
        let cg = Mat::<f64>::from_fn(n, n, |i, j| model.damp_gyro[i + j * n]);
        let cmx = &cg * &minv_x;
        Mat::<f64>::from_fn(n, cols, |i, j| g0 * x[(i, j)] + g1 * cmx[(i, j)])
    };
    let col = |j0: usize, j1: usize| -> Vec<f64> {
        (j0..j1)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .map(|(i, j)| out[(i, j)])
            .collect()
    };
    Some(Eliminated {
        k: col(0, n),
        c: col(n, 2 * n),
        fc: col(2 * n, 2 * n + 1),
        fs: col(2 * n + 1, 2 * n + 2),
        fg: col(2 * n + 2, 2 * n + 3),
        p: col(2 * n + 3, cols),
    })
}

impl StepOperator {
    /// Base operator for the grid step `h`, factorised with faer: the step
    /// map `q_lin = T [q₀; v₀; a₀] + c₁ w_c + s₁ w_s + w_g` as dense columns.
    ///
    /// For Newmark (α = 0) with an invertible mass matrix the acceleration
    /// is eliminated: every state the integrator steps from satisfies the
    /// equilibrium `M a₀ = F(t₀) + P f₀ − C_Ω v₀ − K q₀` (the start and
    /// every accepted sub-step end; an event's force switch updates a₀ with
    /// it), so `A_a a₀ = A_a M⁻¹(…)` with `A_a M⁻¹ X = g₀ X + g₁ C_Ω M⁻¹ X`,
    /// `g₀ = a₀c h²(½−β)`, `g₁ = a₁c h²(½−β) − h(1−γ)`. For the average
    /// acceleration rule g₀ = 1 and g₁ = 0 (the classical trapezoidal map
    /// `K_eff q₁ = (4M/h² + 2C/h − K) q₀ + (4M/h) v₀ + F₀ + F₁ + …`). The
    /// product then has 2n + 5 + m columns instead of 3n + 3.
    pub fn base(
        model: &LinearModel,
        h: f64,
        gamma: f64,
        beta: f64,
        alpha: f64,
    ) -> Result<Self, TransientError> {
        let n = model.n;
        let m = model.nl_dofs.len();
        let c = Coef::new(h, gamma, beta, alpha);
        let mut keff = vec![0.0; n * n];
        fill_keff(model, &c, &mut keff);
        let a = Mat::<f64>::from_fn(n, n, |i, j| keff[i + j * n]);
        let w = 1.0 + alpha;
        let idx = |i: usize, j: usize| i + j * n;
        // A_q, A_v, A_a of the module docs, entry (i, j)
        let a_q = |i: usize, j: usize| {
            c.a0c * model.mass[idx(i, j)]
                + w * c.a1c * model.damp_gyro[idx(i, j)]
                + alpha * model.stiff[idx(i, j)]
        };
        let a_v = |i: usize, j: usize| {
            c.a0c * h * model.mass[idx(i, j)]
                + (w * (c.a1c * h - 1.0) + alpha) * model.damp_gyro[idx(i, j)]
        };
        let a_a = |i: usize, j: usize| {
            c.a0c * c.qa * model.mass[idx(i, j)]
                + w * (c.a1c * c.qa - c.va) * model.damp_gyro[idx(i, j)]
        };
        let p_col = |i: usize, k: usize| if model.nl_dofs[k] == i { 1.0 } else { 0.0 };
        let elim = if alpha == 0.0 {
            equilibrium_columns(model, &c)
        } else {
            None
        };
        let (form, map_cols, rhs) = match &elim {
            Some(e) => {
                // [q | v | c1 | s1 | 1 | c0 | s0 | f0 (m)] then Z (m)
                let map_cols = 2 * n + 5 + m;
                let rhs = Mat::<f64>::from_fn(n, map_cols + m, |i, j| {
                    if j < n {
                        // T_q' = K_eff⁻¹(A_q − A_a M⁻¹K) = I − K_eff⁻¹(K + A_a M⁻¹K):
                        // the product adds q₀ itself, so the map's rounding
                        // is relative to the (small) change of q per step
                        -(model.stiff[idx(i, j)] + e.k[idx(i, j)])
                    } else if j < 2 * n {
                        a_v(i, j - n) - e.c[idx(i, j - n)]
                    } else if j == 2 * n {
                        model.fc[i]
                    } else if j == 2 * n + 1 {
                        model.fs[i]
                    } else if j == 2 * n + 2 {
                        model.fg[i] + e.fg[i]
                    } else if j == 2 * n + 3 {
                        e.fc[i]
                    } else if j == 2 * n + 4 {
                        e.fs[i]
                    } else if j < map_cols {
                        e.p[i + (j - 2 * n - 5) * n]
                    } else {
                        p_col(i, j - map_cols)
                    }
                });
                (MapForm::Equilibrium, map_cols, rhs)
            }
            None => {
                // [q | v | a | c1 | s1 | 1] then Z (m)
                let map_cols = 3 * n + 3;
                let rhs = Mat::<f64>::from_fn(n, map_cols + m, |i, j| {
                    if j < n {
                        a_q(i, j)
                    } else if j < 2 * n {
                        a_v(i, j - n)
                    } else if j < 3 * n {
                        a_a(i, j - 2 * n)
                    } else if j == 3 * n {
                        model.fc[i]
                    } else if j == 3 * n + 1 {
                        model.fs[i]
                    } else if j == 3 * n + 2 {
                        model.fg[i]
                    } else {
                        p_col(i, j - map_cols)
                    }
                });
                (MapForm::Full, map_cols, rhs)
            }
        };
        let lu = a.partial_piv_lu();
        let sol = lu.solve(&rhs);
        let all_finite = (0..map_cols + m).all(|j| (0..n).all(|i| sol[(i, j)].is_finite()));
        // residual check of the factorisation on the map: catches a singular K_eff
        let mut ok = all_finite;
        if ok {
            // backward-stable LU: |K_eff x − b| ≲ n ε |K_eff| |x|; allow 1e4 × that
            let kmax = keff.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
            let mut r = vec![0.0; n];
            let mut xj = vec![0.0; n];
            for j in 0..map_cols {
                for i in 0..n {
                    xj[i] = sol[(i, j)];
                }
                matvec(&keff, n, &xj, &mut r);
                let xmax = xj.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
                for i in 0..n {
                    let bound = 1e4 * (n as f64) * f64::EPSILON * (kmax * xmax + rhs[(i, j)].abs());
                    if (r[i] - rhs[(i, j)]).abs() > bound.max(f64::MIN_POSITIVE) {
                        ok = false;
                    }
                }
            }
            ok &= kmax > 0.0;
        }
        if !ok {
            return Err(TransientError::Singular {
                what: format!("effective matrix K_eff at dt = {h:e} s"),
            });
        }
        let z: Vec<f64> = (map_cols..map_cols + m)
            .flat_map(|j| (0..n).map(move |i| (i, j)))
            .map(|(i, j)| sol[(i, j)])
            .collect();
        let mut s = vec![0.0; m * m];
        for b in 0..m {
            for a in 0..m {
                s[a + b * m] = z[model.nl_dofs[a] + b * n];
            }
        }
        let ld = n.div_ceil(4) * 4;
        let mut t_pad = vec![0.0; ld * map_cols];
        for j in 0..map_cols {
            for i in 0..n {
                t_pad[i + j * ld] = sol[(i, j)];
            }
        }
        Ok(Self {
            coef: c,
            z,
            s,
            kind: Kind::Base {
                t_pad,
                ld,
                form,
                x_ext: vec![0.0; map_cols],
                y_pad: vec![0.0; ld],
            },
            gamma,
            beta,
        })
    }

    /// Operator for the grid step `h`: the banded form when it is cheaper
    /// than the dense step-transition map (a step then costs three band
    /// products and one band solve, ≈ n·(4kl + 4ku + 4) multiply–adds,
    /// instead of 3n²), else [`Self::base`].
    pub fn grid(
        model: &LinearModel,
        h: f64,
        gamma: f64,
        beta: f64,
        alpha: f64,
    ) -> Result<Self, TransientError> {
        let n = model.n;
        let mut op = Self::scratch(model, gamma, beta, alpha);
        let band_cost = match &op.kind {
            Kind::Scratch { band: Some(bd), .. } => n * (4 * (bd.order.kl + bd.order.ku) + 4),
            _ => usize::MAX,
        };
        // Measured crossover (AVX2, paper model): the dense map's blocked
        // product runs ~3× more flops per second than the short band
        // columns, so the band wins below ~0.3 of the dense flop count
        // (it does at 133 DOF, bandwidth 14; it does not at 69 DOF).
        if band_cost.saturating_mul(10) < 3 * (3 * n * n) {
            if !op.refactor(model, h) {
                return Err(TransientError::Singular {
                    what: format!("effective matrix K_eff at dt = {h:e} s"),
                });
            }
            Ok(op)
        } else {
            Self::base(model, h, gamma, beta, alpha)
        }
    }

    /// Scratch operator: buffers only; call [`Self::refactor`] before use.
    pub fn scratch(model: &LinearModel, gamma: f64, beta: f64, alpha: f64) -> Self {
        let n = model.n;
        let m = model.nl_dofs.len();
        let banded = Banded::new(model);
        let use_band = n <= SMALL_N || banded.order.kl + banded.order.ku <= n / 2;
        let (band, lu) = if use_band {
            (Some(Box::new(banded)), Vec::new())
        } else {
            (None, vec![0.0; n * n])
        };
        Self {
            coef: Coef::new(f64::NAN, gamma, beta, alpha),
            z: vec![0.0; n * m],
            s: vec![0.0; m * m],
            kind: Kind::Scratch {
                lu,
                band,
                fwd: vec![0; n],
                bwd: vec![0; n],
                mem: MemBuffer::new(
                    faer::linalg::lu::partial_pivoting::factor::lu_in_place_scratch::<usize, f64>(
                        n,
                        n,
                        Par::Seq,
                        Default::default(),
                    ),
                ),
                rhs: vec![0.0; n],
                tmp: vec![0.0; n],
            },
            gamma,
            beta,
        }
    }

    /// Refactorises a scratch operator for step length `h` (no-op when
    /// already at `h`). Returns false when K_eff is singular.
    pub fn refactor(&mut self, model: &LinearModel, h: f64) -> bool {
        if self.coef.h == h {
            return true;
        }
        let n = model.n;
        let m = model.nl_dofs.len();
        let c = Coef::new(h, self.gamma, self.beta, self.coef.alpha);
        let Kind::Scratch {
            lu,
            band,
            fwd,
            bwd,
            mem,
            tmp,
            ..
        } = &mut self.kind
        else {
            return true;
        };
        if let Some(bd) = band {
            if !bd.factor(n, &c) {
                self.coef.h = f64::NAN;
                return false;
            }
            for b in 0..m {
                bd.rp.fill(0.0);
                bd.rp[bd.order.inv[model.nl_dofs[b]]] = 1.0;
                bd.solve_permuted(n);
                let col = &mut self.z[b * n..(b + 1) * n];
                for (zi, &p) in col.iter_mut().zip(&bd.order.inv) {
                    *zi = bd.rp[p];
                }
            }
        } else {
            fill_keff(model, &c, lu);
            faer::linalg::lu::partial_pivoting::factor::lu_in_place(
                MatMut::from_column_major_slice_mut(lu, n, n),
                fwd,
                bwd,
                Par::Seq,
                MemStack::new(mem),
                Default::default(),
            );
            if (0..n).any(|i| {
                let d = lu[i + i * n];
                d == 0.0 || !d.is_finite()
            }) {
                self.coef.h = f64::NAN;
                return false;
            }
            for b in 0..m {
                let col = &mut self.z[b * n..(b + 1) * n];
                col.fill(0.0);
                col[model.nl_dofs[b]] = 1.0;
                perm_lu_solve(lu, n, fwd, col, tmp);
            }
        }
        for b in 0..m {
            for a in 0..m {
                self.s[a + b * m] = self.z[model.nl_dofs[a] + b * n];
            }
        }
        self.coef = c;
        true
    }

    /// Linear predictor q_lin (see module docs) for a step from (x = [q₀; v₀; a₀], t₀)
    /// with nonlinear start forces `f0`; `sc0`, `sc1` are (sin, cos) of Ωt₀
    /// and Ω(t₀ + h). Also writes q̃ and ṽ.
    #[allow(clippy::too_many_arguments)]
    pub fn predict(
        &mut self,
        model: &LinearModel,
        x: &[f64],
        (s0, c0): (f64, f64),
        (s1, c1): (f64, f64),
        f0: &[f64],
        q_lin: &mut [f64],
        q_t: &mut [f64],
        v_t: &mut [f64],
    ) {
        let n = model.n;
        let c = self.coef;
        let (q0, rest) = x.split_at(n);
        let (v0, a0) = rest.split_at(n);
        for ((qt, vt), ((&q, &v), &a)) in q_t[..n]
            .iter_mut()
            .zip(&mut v_t[..n])
            .zip(q0.iter().zip(v0).zip(a0))
        {
            *qt = q + c.h * v + c.qa * a;
            *vt = v + c.va * a;
        }
        let w = 1.0 + c.alpha;
        let cc = w * c1 - c.alpha * c0;
        let cs = w * s1 - c.alpha * s0;
        match &mut self.kind {
            Kind::Base {
                t_pad,
                ld,
                form,
                x_ext,
                y_pad,
            } => {
                match form {
                    MapForm::Full => {
                        x_ext[..3 * n].copy_from_slice(&x[..3 * n]);
                        x_ext[3 * n..].copy_from_slice(&[cc, cs, 1.0]);
                        y_pad.fill(0.0);
                    }
                    MapForm::Equilibrium => {
                        x_ext[..2 * n].copy_from_slice(&x[..2 * n]);
                        x_ext[2 * n..2 * n + 5].copy_from_slice(&[c1, s1, 1.0, c0, s0]);
                        x_ext[2 * n + 5..].copy_from_slice(f0);
                        y_pad[..n].copy_from_slice(&x[..n]);
                    }
                }
                matvec_acc(t_pad, *ld, x_ext, y_pad);
                q_lin[..n].copy_from_slice(&y_pad[..n]);
            }
            Kind::Scratch { band: Some(bd), .. } => {
                let perm = &bd.order.perm;
                for (x, &i) in bd.xp.iter_mut().zip(perm) {
                    *x = c.a0c * q_t[i];
                }
                bd.rp.fill(0.0);
                bd.matvec_acc(n, 0);
                for (x, &i) in bd.xp.iter_mut().zip(&bd.order.perm) {
                    *x = w * (c.a1c * q_t[i] - v_t[i]) + c.alpha * v0[i];
                }
                bd.matvec_acc(n, 1);
                if c.alpha != 0.0 {
                    for (x, &i) in bd.xp.iter_mut().zip(&bd.order.perm) {
                        *x = c.alpha * q0[i];
                    }
                    bd.matvec_acc(n, 2);
                }
                for (r, &i) in bd.rp.iter_mut().zip(&bd.order.perm) {
                    *r += cc * model.fc[i] + cs * model.fs[i] + model.fg[i];
                }
                bd.solve_permuted(n);
                for (ql, &p) in q_lin[..n].iter_mut().zip(&bd.order.inv) {
                    *ql = bd.rp[p];
                }
            }
            Kind::Scratch {
                lu, fwd, rhs, tmp, ..
            } => {
                for i in 0..n {
                    tmp[i] = c.a0c * q_t[i];
                }
                matvec(&model.mass, n, tmp, rhs);
                for i in 0..n {
                    tmp[i] = w * (c.a1c * q_t[i] - v_t[i]) + c.alpha * v0[i];
                }
                matvec_acc(&model.damp_gyro, n, tmp, rhs);
                if c.alpha != 0.0 {
                    for i in 0..n {
                        tmp[i] = c.alpha * q0[i];
                    }
                    matvec_acc(&model.stiff, n, tmp, rhs);
                }
                for i in 0..n {
                    rhs[i] += cc * model.fc[i] + cs * model.fs[i] + model.fg[i];
                }
                perm_lu_solve(lu, n, fwd, rhs, tmp);
                q_lin[..n].copy_from_slice(&rhs[..n]);
            }
        }
        if c.alpha != 0.0 {
            let m = f0.len();
            for b in 0..m {
                let fb = -c.alpha * f0[b];
                if fb != 0.0 {
                    for (ql, &zz) in q_lin.iter_mut().zip(&self.z[b * n..(b + 1) * n]) {
                        *ql += zz * fb;
                    }
                }
            }
        }
    }
}
