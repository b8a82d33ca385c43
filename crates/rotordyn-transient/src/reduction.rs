//! Craig–Bampton (fixed-interface) modal reduction of the linear part.
//!
//! The DOFs are split into the *boundary* set `b`, kept physically, and the
//! *interior* set `i`. The boundary of a run ([`boundary_dofs`]) is the m
//! DOFs the nonlinear elements act on, followed by the DOFs of the discrete
//! dampers (bearings and supports with a nonzero damping coefficient at Ω,
//! m_b DOFs in all). The dampers are kept because a concentrated damper on
//! an interior DOF is an interior load the undamped fixed-interface modes
//! converge to only slowly: on the paper rotor (c = 2e3 N·s/m bearings,
//! 133 DOF) the linear unbalance response at 4500 rpm is off by 17 % with
//! 20 or 60 modes when only the 3 nonlinear DOFs are kept, and by 1e-5 with
//! 20 modes when the 6 bearing DOFs are kept too. The basis is
//!
//! ```text
//!        ⎡ q_b ⎤   ⎡ I   0 ⎤ ⎡ q_b ⎤
//!    q = ⎢     ⎥ = ⎢       ⎥ ⎢     ⎥ = T η,        η = [q_b; p]   (m_b + N)
//!        ⎣ q_i ⎦   ⎣ Ψ   Φ ⎦ ⎣  p  ⎦
//!
//!    Ψ = −K_ii⁻¹ K_ib                  (n−m_b) × m_b   static constraint modes
//!    K̂_ii φ_r = ω_r² M_ii φ_r,  φ_rᵀ M_ii φ_s = δ_rs,  r = 1 … N (lowest N)
//! ```
//!
//! with `K = K(Ω)` the linear stiffness at the run's speed (speed-dependent
//! bearings included) and `K̂_ii = ½(K_ii + K_iiᵀ)` its symmetric part on
//! the interior (equal to K_ii for the usual symmetric bearings; a
//! cross-coupled bearing makes K(Ω) non-symmetric, and the modes are then
//! those of the symmetric part while the reduced matrices below keep the
//! full K). The fixed-interface modes are the undamped, non-spinning
//! eigenmodes with the boundary clamped: Cholesky `M_ii = L Lᵀ`, the
//! symmetric eigenproblem `L⁻¹ K̂_ii L⁻ᵀ u = ω² u` (faer, sequential, so the
//! same bits on every machine), `φ = L⁻ᵀ u`.
//!
//! The reduced equations are the Galerkin projection of the full ones:
//!
//! ```text
//! TᵀMT η̈ + Tᵀ(C(Ω) + ΩG)T η̇ + TᵀK(Ω)T η = Tᵀ(Fc cos Ωt + Fs sin Ωt + F_g) + P̂ f(q_b, q̇_b, t)
//! ```
//!
//! (m_b + N coordinates) and the element forces act on the first m boundary
//! coordinates through the identity (`P̂` selects η_b = q_b), so the elements see the physical
//! displacements and velocities of their DOFs exactly. Energies are
//! invariant under q = Tη (½q̇ᵀMq̇ = ½η̇ᵀTᵀMTη̇, …), so the energy balance
//! of a reduced run is the physical one of its trajectory.
//!
//! What is approximated:
//! - interior dynamics above the N retained fixed-interface modes are
//!   represented only statically, through the constraint modes Ψ (exact for
//!   loads and motions slow compared with ω_{N+1});
//! - gyroscopic and damping coupling (C(Ω) + ΩG, not used to build the basis)
//!   is kept exactly *within* the retained basis, not outside it;
//! - the basis is computed once at the run's Ω from K(Ω) and M: it is not
//!   updated with the speed during a run (the run's speed is constant).
//!
//! With N = n − m_b the basis is complete (T square and invertible) and the
//! reduced run reproduces the full one up to rounding.
//!
//! A start state (q, q̇) given in physical coordinates is *projected* onto the
//! basis: the boundary values are kept exactly, the interior remainder
//! `q_i − Ψ q_b` is projected M_ii-orthogonally onto the modes,
//! `p = Φᵀ M_ii (q_i − Ψ q_b)`. A start state outside the span of T (e.g.
//! the end of a full-model run) therefore loses its component along the
//! discarded modes.

use crate::dense::{lu_in_place, lu_solve, matvec};
use crate::error::TransientError;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Mat, Par};
use rotordyn_fe::RotorSystem;
use serde::{Deserialize, Serialize};

/// The boundary DOFs a reduced run keeps physically: the nonlinear DOFs
/// `nl_dofs` (in that order), then the inner and outer DOFs of every bearing
/// (constant or speed-tabulated) with a nonzero damping coefficient at
/// `omega` (rad/s), in the system's bearing order, without repeats.
pub fn boundary_dofs(sys: &RotorSystem, omega: f64, nl_dofs: &[usize]) -> Vec<usize> {
    let mut out = nl_dofs.to_vec();
    let n = sys.dofs.len();
    let mut add = |d: usize| {
        if d < n && !out.contains(&d) {
            out.push(d);
        }
    };
    for b in &sys.bearings {
        if b.c.iter().any(|&c| c != 0.0) {
            for d in [b.inner.0, b.inner.1, b.outer.0, b.outer.1]
                .into_iter()
                .flatten()
            {
                add(d);
            }
        }
    }
    for t in &sys.tabulated {
        if t.c_at(omega).iter().any(|&c| c != 0.0) {
            add(t.dof_x);
            add(t.dof_y);
            if let Some((x, y)) = t.outer {
                add(x);
                add(y);
            }
        }
    }
    out
}

/// Largest number of fixed-interface modes a reduced run of `sys` at
/// `omega` (rad/s) accepts: n − m_b, with the boundary of
/// [`boundary_dofs`] for the nonlinear elements built from the system's
/// faults. Errors: a fault the elements cannot be built from.
pub fn max_modes(sys: &RotorSystem, omega: f64) -> Result<usize, TransientError> {
    let elements = crate::elements::elements_from_faults(&sys.faults, &sys.dofs)?;
    let mut nl: Vec<usize> = Vec::new();
    for e in &elements {
        for &d in e.dofs() {
            if !nl.contains(&d) {
                nl.push(d);
            }
        }
    }
    let b = boundary_dofs(sys, omega, &nl).len();
    Ok(sys.dofs.len().saturating_sub(b))
}

/// A Craig–Bampton basis `q = T η`, `η = [q_b; p]` (see the module docs).
///
/// Matrices are column-major; displacements in m or rad, like the DOFs of
/// the full model; modal coordinates p in √kg·m (mass-normalised modes).
#[derive(Clone, Debug)]
pub struct CraigBampton {
    n: usize,
    boundary: Vec<usize>,
    modes: usize,
    /// T, n × (m_b + N), column-major.
    t: Vec<f64>,
    /// Projection R, (m_b + N) × n column-major: η = R q (rows of the boundary:
    /// selection; rows of the modes: Φᵀ M_ii [−Ψ  I]).
    proj: Vec<f64>,
    /// ω_r² of the retained fixed-interface modes (rad²/s²), ascending.
    omega2: Vec<f64>,
}

/// Which reduction a run used (reported in the solver [`crate::Summary`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReductionSummary {
    /// Method: always `"craig-bampton"` (fixed-interface modes + static
    /// constraint modes).
    pub method: String,
    /// DOFs of the full model, n.
    pub full_dofs: usize,
    /// Boundary DOFs kept physically (the nonlinear elements' DOFs and the
    /// discrete dampers' DOFs, see [`boundary_dofs`]), m_b.
    pub boundary_dofs: usize,
    /// Fixed-interface normal modes retained, N.
    pub modes: usize,
    /// Coordinates of the reduced model, m_b + N.
    pub reduced_dofs: usize,
    /// Lowest retained fixed-interface natural frequency (Hz).
    pub lowest_mode_hz: f64,
    /// Highest retained fixed-interface natural frequency (Hz): interior
    /// dynamics above it are represented only statically.
    pub highest_mode_hz: f64,
}

/// Lower Cholesky factor of the symmetric positive definite `a` (n × n,
/// column-major; only the lower triangle is read). None when not positive
/// definite (or not finite).
fn cholesky(a: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    for j in 0..n {
        let mut d = a[j + j * n];
        for k in 0..j {
            d -= l[j + k * n] * l[j + k * n];
        }
        if !(d > 0.0 && d.is_finite()) {
            return None;
        }
        let d = d.sqrt();
        l[j + j * n] = d;
        for i in j + 1..n {
            let mut s = a[i + j * n];
            for k in 0..j {
                s -= l[i + k * n] * l[j + k * n];
            }
            l[i + j * n] = s / d;
        }
    }
    Some(l)
}

/// Solves L x = b in place (L lower triangular, column-major).
fn forward(l: &[f64], n: usize, b: &mut [f64]) {
    for j in 0..n {
        b[j] /= l[j + j * n];
        let bj = b[j];
        for i in j + 1..n {
            b[i] -= l[i + j * n] * bj;
        }
    }
}

/// Solves Lᵀ x = b in place.
fn backward_t(l: &[f64], n: usize, b: &mut [f64]) {
    for j in (0..n).rev() {
        let mut s = b[j];
        for i in j + 1..n {
            s -= l[i + j * n] * b[i];
        }
        b[j] = s / l[j + j * n];
    }
}

impl CraigBampton {
    /// Builds the basis from the mass matrix `mass` (kg, kg·m²) and the
    /// stiffness `stiffness` (N/m, N·m/rad), both n × n column-major flat,
    /// keeping the DOFs `boundary` physically (distinct indices < n, in the
    /// order of η_b) and the lowest `modes` fixed-interface modes.
    ///
    /// Errors: `modes` outside 1 … n − m_b (m_b = `boundary.len()`), a bad boundary index, M_ii not
    /// positive definite, K_ii singular.
    pub fn from_matrices(
        mass: &[f64],
        stiffness: &[f64],
        n: usize,
        boundary: &[usize],
        modes: usize,
    ) -> Result<Self, TransientError> {
        if mass.len() != n * n || stiffness.len() != n * n {
            return Err(TransientError::DimensionMismatch {
                what: "reduction: mass/stiffness matrix entries",
                expected: n * n,
                got: mass.len().min(stiffness.len()),
            });
        }
        let m = boundary.len();
        let mut is_b = vec![false; n];
        for &d in boundary {
            if d >= n || is_b[d] {
                return Err(TransientError::DofOutOfRange {
                    what: "reduction boundary DOF (out of range or repeated)".into(),
                    index: d,
                    n,
                });
            }
            is_b[d] = true;
        }
        let ni = n - m;
        if modes == 0 || modes > ni {
            return Err(TransientError::InvalidSetting {
                field: "reduction",
                value: format!(
                    "{modes} modes (n = {n} DOFs, {m} boundary DOFs, at most {ni} modes)"
                ),
                allowed: "1 <= modes <= n - (boundary DOFs: the nonlinear elements' and the bearing dampers')",
            });
        }
        let interior: Vec<usize> = (0..n).filter(|&d| !is_b[d]).collect();
        let at = |a: &[f64], i: usize, j: usize| a[i + j * n];
        // interior blocks
        let mut m_ii = vec![0.0; ni * ni];
        let mut k_ii = vec![0.0; ni * ni];
        let mut ks_ii = vec![0.0; ni * ni];
        for (jj, &j) in interior.iter().enumerate() {
            for (ii, &i) in interior.iter().enumerate() {
                m_ii[ii + jj * ni] = 0.5 * (at(mass, i, j) + at(mass, j, i));
                k_ii[ii + jj * ni] = at(stiffness, i, j);
                ks_ii[ii + jj * ni] = 0.5 * (at(stiffness, i, j) + at(stiffness, j, i));
            }
        }
        // Ψ = −K_ii⁻¹ K_ib
        let mut lu = k_ii.clone();
        let mut piv = vec![0; ni];
        if !lu_in_place(&mut lu, ni, &mut piv) {
            return Err(TransientError::Singular {
                what: "reduction: interior stiffness K_ii (boundary DOFs clamped)".into(),
            });
        }
        let mut psi = vec![0.0; ni * m];
        for (b, &db) in boundary.iter().enumerate() {
            let col = &mut psi[b * ni..(b + 1) * ni];
            for (ii, &i) in interior.iter().enumerate() {
                col[ii] = -at(stiffness, i, db);
            }
            lu_solve(&lu, ni, &piv, col);
        }
        if psi.iter().any(|x| !x.is_finite()) {
            return Err(TransientError::Singular {
                what: "reduction: interior stiffness K_ii (boundary DOFs clamped)".into(),
            });
        }
        // fixed-interface modes: L⁻¹ K̂_ii L⁻ᵀ u = ω² u
        let l = cholesky(&m_ii, ni).ok_or_else(|| TransientError::Singular {
            what: "reduction: interior mass M_ii (not positive definite)".into(),
        })?;
        // X = L⁻¹ K̂ (columns), then A = L⁻¹ Xᵀ
        let mut x = ks_ii;
        for j in 0..ni {
            forward(&l, ni, &mut x[j * ni..(j + 1) * ni]);
        }
        let mut a = vec![0.0; ni * ni];
        for j in 0..ni {
            for i in 0..ni {
                a[i + j * ni] = x[j + i * ni];
            }
        }
        for j in 0..ni {
            forward(&l, ni, &mut a[j * ni..(j + 1) * ni]);
        }
        let amat = Mat::<f64>::from_fn(ni, ni, |i, j| 0.5 * (a[i + j * ni] + a[j + i * ni]));
        let mut s = Diag::<f64>::zeros(ni);
        let mut u = Mat::<f64>::zeros(ni, ni);
        let mut mem = MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(
            ni,
            ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        ));
        evd::self_adjoint_evd(
            amat.as_ref(),
            s.as_mut(),
            Some(u.as_mut()),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .map_err(|_| TransientError::Singular {
            what: "reduction: fixed-interface eigenproblem (did not converge)".into(),
        })?;
        let sv = s.column_vector();
        let omega2: Vec<f64> = (0..modes).map(|r| sv[r]).collect();
        if omega2.iter().any(|w| !w.is_finite()) {
            return Err(TransientError::Singular {
                what: "reduction: fixed-interface eigenproblem (non-finite eigenvalue)".into(),
            });
        }
        // Φ = L⁻ᵀ U (first N columns), with a deterministic sign (largest
        // entry positive)
        let mut phi = vec![0.0; ni * modes];
        for r in 0..modes {
            let col = &mut phi[r * ni..(r + 1) * ni];
            for (i, c) in col.iter_mut().enumerate() {
                *c = u[(i, r)];
            }
            backward_t(&l, ni, col);
            let big = col
                .iter()
                .fold(0.0_f64, |acc, &v| if v.abs() > acc.abs() { v } else { acc });
            if big < 0.0 {
                col.iter_mut().for_each(|v| *v = -*v);
            }
        }
        // T = [[I, 0], [Ψ, Φ]] in physical row order
        let nr = m + modes;
        let mut t = vec![0.0; n * nr];
        for (b, &db) in boundary.iter().enumerate() {
            t[db + b * n] = 1.0;
            for (ii, &i) in interior.iter().enumerate() {
                t[i + b * n] = psi[ii + b * ni];
            }
        }
        for r in 0..modes {
            for (ii, &i) in interior.iter().enumerate() {
                t[i + (m + r) * n] = phi[ii + r * ni];
            }
        }
        // R: η_b = q_b; p = Φᵀ M_ii (q_i − Ψ q_b)
        let mut proj = vec![0.0; nr * n];
        for (b, &db) in boundary.iter().enumerate() {
            proj[b + db * nr] = 1.0;
        }
        let mut w = vec![0.0; ni]; // M_ii φ_r
        for r in 0..modes {
            matvec(&m_ii, ni, &phi[r * ni..(r + 1) * ni], &mut w);
            for (ii, &i) in interior.iter().enumerate() {
                proj[(m + r) + i * nr] = w[ii];
            }
            for (b, &db) in boundary.iter().enumerate() {
                let dot: f64 = (0..ni).map(|ii| w[ii] * psi[ii + b * ni]).sum();
                proj[(m + r) + db * nr] = -dot;
            }
        }
        Ok(Self {
            n,
            boundary: boundary.to_vec(),
            modes,
            t,
            proj,
            omega2,
        })
    }

    /// Builds the basis of `sys` at spin speed `omega` (rad/s) from M and
    /// K(Ω) (speed-dependent bearings at Ω), see [`Self::from_matrices`].
    pub fn at_speed(
        sys: &RotorSystem,
        omega: f64,
        boundary: &[usize],
        modes: usize,
    ) -> Result<Self, TransientError> {
        let n = sys.dofs.len();
        let k = sys.k_at(omega);
        if sys.m.nrows() != n || sys.m.ncols() != n || k.nrows() != n || k.ncols() != n {
            return Err(TransientError::DimensionMismatch {
                what: "reduction: mass/stiffness matrix rows/cols",
                expected: n,
                got: sys.m.nrows(),
            });
        }
        let flat = |a: &Mat<f64>| -> Vec<f64> { crate::model::to_col_major(a) };
        Self::from_matrices(&flat(&sys.m), &flat(&k), n, boundary, modes)
    }

    /// DOFs of the full model, n.
    pub fn full_dofs(&self) -> usize {
        self.n
    }

    /// Coordinates of the reduced model, m_b + N.
    pub fn reduced_dofs(&self) -> usize {
        self.boundary.len() + self.modes
    }

    /// Retained fixed-interface modes, N.
    pub fn modes(&self) -> usize {
        self.modes
    }

    /// Boundary DOFs (full-model indices) in the order of η_b.
    pub fn boundary(&self) -> &[usize] {
        &self.boundary
    }

    /// Natural frequencies ω_r/2π (Hz) of the retained fixed-interface modes
    /// (boundary clamped, undamped, not spinning), ascending.
    pub fn fixed_interface_frequencies_hz(&self) -> Vec<f64> {
        self.omega2
            .iter()
            .map(|&w2| w2.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect()
    }

    /// The transformation T (n × (m_b + N)).
    pub fn transformation(&self) -> Mat<f64> {
        let nr = self.reduced_dofs();
        Mat::from_fn(self.n, nr, |i, j| self.t[i + j * self.n])
    }

    /// `Tᵀ A T` for a full-model matrix `a` (n × n, column-major flat),
    /// column-major (m_b + N) × (m_b + N) flat.
    pub fn reduce_flat(&self, a: &[f64]) -> Vec<f64> {
        let (n, nr) = (self.n, self.reduced_dofs());
        let mut at = vec![0.0; n * nr];
        for j in 0..nr {
            matvec(
                a,
                n,
                &self.t[j * n..(j + 1) * n],
                &mut at[j * n..(j + 1) * n],
            );
        }
        let mut out = vec![0.0; nr * nr];
        for j in 0..nr {
            let col = &at[j * n..(j + 1) * n];
            for i in 0..nr {
                let ti = &self.t[i * n..(i + 1) * n];
                out[i + j * nr] = ti.iter().zip(col).map(|(a, b)| a * b).sum();
            }
        }
        out
    }

    /// `Tᵀ A T` for a full-model matrix `a` (n × n).
    pub fn reduce_matrix(&self, a: &Mat<f64>) -> Mat<f64> {
        let nr = self.reduced_dofs();
        let r = self.reduce_flat(&crate::model::to_col_major(a));
        Mat::from_fn(nr, nr, |i, j| r[i + j * nr])
    }

    /// Generalised force `Tᵀ f` of a full-model force vector `f` (length n;
    /// N and N·m → N, N·m on η_b and √kg·m/s² on p).
    pub fn reduce_vector(&self, f: &[f64]) -> Vec<f64> {
        let n = self.n;
        (0..self.reduced_dofs())
            .map(|j| {
                self.t[j * n..(j + 1) * n]
                    .iter()
                    .zip(f)
                    .map(|(a, b)| a * b)
                    .sum()
            })
            .collect()
    }

    /// Physical `q = T η` into `q` (length n; η of length m_b + N). The
    /// boundary DOFs are copied from η_b exactly. Does not allocate.
    pub fn recover_into(&self, eta: &[f64], q: &mut [f64]) {
        matvec(&self.t, self.n, &eta[..self.reduced_dofs()], q);
        for (b, &d) in self.boundary.iter().enumerate() {
            q[d] = eta[b];
        }
    }

    /// Physical `q = T η` (length n).
    pub fn recover(&self, eta: &[f64]) -> Vec<f64> {
        let mut q = vec![0.0; self.n];
        self.recover_into(eta, &mut q);
        q
    }

    /// Coordinates η of a physical vector `q` (length n): η_b = q_b exactly,
    /// `p = Φᵀ M_ii (q_i − Ψ q_b)` (M_ii-orthogonal projection of the
    /// interior remainder onto the modes). Exact for q in the span of T.
    pub fn project(&self, q: &[f64]) -> Vec<f64> {
        let nr = self.reduced_dofs();
        let mut eta = vec![0.0; nr];
        matvec(&self.proj, nr, &q[..self.n], &mut eta);
        for (b, &d) in self.boundary.iter().enumerate() {
            eta[b] = q[d];
        }
        eta
    }

    /// Summary of this basis for the run report.
    pub fn summary(&self) -> ReductionSummary {
        let f = self.fixed_interface_frequencies_hz();
        ReductionSummary {
            method: "craig-bampton".into(),
            full_dofs: self.n,
            boundary_dofs: self.boundary.len(),
            modes: self.modes,
            reduced_dofs: self.reduced_dofs(),
            lowest_mode_hz: f.first().copied().unwrap_or(f64::NAN),
            highest_mode_hz: f.last().copied().unwrap_or(f64::NAN),
        }
    }
}

/// A reduced [`crate::model::LinearModel`]'s link to the physical DOFs: the
/// basis and the physical state [q; q̇; q̈] recovered after every step.
#[derive(Clone, Debug)]
pub(crate) struct Physical {
    pub basis: CraigBampton,
    /// Physical indices of the nonlinear DOFs (the full model's `nl_dofs`).
    pub nl_dofs: Vec<usize>,
    /// Recovered [q; q̇; q̈] (3n).
    pub x: Vec<f64>,
}

impl Physical {
    /// Recovers [q; q̇; q̈] = T [η; η̇; η̈] from the model state `x` (3(m_b + N)).
    pub fn recover(&mut self, x: &[f64]) {
        let (n, nr) = (self.basis.n, self.basis.reduced_dofs());
        for k in 0..3 {
            self.basis
                .recover_into(&x[k * nr..(k + 1) * nr], &mut self.x[k * n..(k + 1) * n]);
        }
    }
}
