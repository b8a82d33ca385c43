//! State-space eigenproblem of the linearised rotor.
//!
//! With z = [q; q̇/s] the equation M q̈ + (C(Ω) + Ω G) q̇ + K(Ω) q = 0 becomes ż = A z,
//!
//! ```text
//!     A = [      0           s·I        ]
//!         [ −M⁻¹K / s   −M⁻¹(C + ΩG) ]
//! ```
//!
//! where the scale s (rad/s) balances the two block rows so that the eigenvalue
//! solver sees a matrix of moderate norm (the eigenvalues λ are unchanged and the
//! upper half of each eigenvector is the displacement shape). M is factored once
//! by Cholesky (M must be symmetric positive definite: a massless DOF is refused
//! with [`LinearError::SingularMass`]). The 2n×2n real eigenproblem is solved with
//! faer's real Schur-based `evd_real` into a reusable workspace; of each complex
//! conjugate pair only the member with Im λ > 0 is kept, real roots are kept once.

use crate::error::LinearError;
use crate::operators;
use faer::diag::Diag;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::linalg::solvers::{Llt, SolveCore};
use faer::{c64, Conj, Mat, Par, Side};
use rotordyn_fe::{Linearization, RotorSystem};

/// One eigenpair: λ (1/s) and the displacement part of its eigenvector.
#[derive(Clone, Debug)]
pub(crate) struct RawMode {
    pub lambda: c64,
    pub shape: Vec<c64>,
}

/// Reusable buffers for repeated eigen-solves of one system at many speeds.
pub(crate) struct EigenWorkspace {
    n: usize,
    lin: Linearization,
    llt: Llt<f64>,
    speed_dependent: bool,
    minv_k: Mat<f64>,
    minv_c: Mat<f64>,
    minv_g: Mat<f64>,
    scale: f64,
    a: Mat<f64>,
    s_re: Diag<f64>,
    s_im: Diag<f64>,
    u: Mat<f64>,
    mem: MemBuffer,
}

impl EigenWorkspace {
    /// Validates the system, factors M and allocates every buffer.
    pub fn new(sys: &RotorSystem, lin: Linearization) -> Result<Self, LinearError> {
        let n = operators::validate(sys)?;
        let llt = factor_mass(sys)?;
        let speed_dependent = !sys.tabulated.is_empty();
        let nn = 2 * n;
        let req = evd::evd_scratch::<f64>(
            nn,
            ComputeEigenvectors::No,
            ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        );
        let mut ws = EigenWorkspace {
            n,
            lin,
            llt,
            speed_dependent,
            minv_k: Mat::zeros(n, n),
            minv_c: Mat::zeros(n, n),
            minv_g: sys.g.clone(),
            scale: 1.0,
            a: Mat::zeros(nn, nn),
            s_re: Diag::zeros(nn),
            s_im: Diag::zeros(nn),
            u: Mat::zeros(nn, nn),
            mem: MemBuffer::new(req),
        };
        ws.llt
            .solve_in_place_with_conj(Conj::No, ws.minv_g.as_mut());
        ws.update_operators(sys, 0.0);
        Ok(ws)
    }

    /// Recomputes M⁻¹K(Ω), M⁻¹C(Ω) and the balancing scale.
    fn update_operators(&mut self, sys: &RotorSystem, omega: f64) {
        self.minv_k = operators::stiffness(sys, omega, self.lin);
        self.llt
            .solve_in_place_with_conj(Conj::No, self.minv_k.as_mut());
        self.minv_c = operators::damping(sys, omega);
        self.llt
            .solve_in_place_with_conj(Conj::No, self.minv_c.as_mut());
        let mut max_diag: f64 = 0.0;
        for i in 0..self.n {
            max_diag = max_diag.max(self.minv_k[(i, i)].abs());
        }
        self.scale = if max_diag.is_finite() && max_diag > 0.0 {
            max_diag.sqrt()
        } else {
            1.0
        };
    }

    /// Solves the eigenproblem at speed Ω (rad/s); returns the roots with Im λ ≥ 0.
    pub fn solve(&mut self, sys: &RotorSystem, omega: f64) -> Result<Vec<RawMode>, LinearError> {
        operators::check_speed("speed", omega)?;
        if self.speed_dependent {
            self.update_operators(sys, omega);
        }
        let n = self.n;
        let s = self.scale;
        self.a.fill(0.0);
        for i in 0..n {
            self.a[(i, n + i)] = s;
        }
        for j in 0..n {
            for i in 0..n {
                self.a[(n + i, j)] = -self.minv_k[(i, j)] / s;
                self.a[(n + i, n + j)] = -(self.minv_c[(i, j)] + omega * self.minv_g[(i, j)]);
            }
        }
        evd::evd_real(
            self.a.as_ref(),
            self.s_re.as_mut(),
            self.s_im.as_mut(),
            None,
            Some(self.u.as_mut()),
            Par::Seq,
            MemStack::new(&mut self.mem),
            Default::default(),
        )
        .map_err(|_| LinearError::EigenNoConvergence { omega_rad_s: omega })?;

        let nn = 2 * n;
        let mut out = Vec::with_capacity(n + 4);
        let mut j = 0;
        while j < nn {
            let re = self.s_re[j];
            let im = self.s_im[j];
            if im == 0.0 {
                let shape = (0..n).map(|i| c64::new(self.u[(i, j)], 0.0)).collect();
                out.push(RawMode {
                    lambda: c64::new(re, 0.0),
                    shape,
                });
                j += 1;
            } else {
                // Columns j, j+1 hold Re v and Im v of the eigenvector of re + i·im.
                let sign = if im > 0.0 { 1.0 } else { -1.0 };
                let shape = if j + 1 < nn {
                    (0..n)
                        .map(|i| c64::new(self.u[(i, j)], sign * self.u[(i, j + 1)]))
                        .collect()
                } else {
                    (0..n).map(|i| c64::new(self.u[(i, j)], 0.0)).collect()
                };
                out.push(RawMode {
                    lambda: c64::new(re, im.abs()),
                    shape,
                });
                j += 2;
            }
        }
        Ok(out)
    }
}

/// Cholesky factor of M, or the DOF where positive definiteness fails.
pub(crate) fn factor_mass(sys: &RotorSystem) -> Result<Llt<f64>, LinearError> {
    let n = sys.dofs.len();
    // A DOF with an empty mass row is the usual cause: name it directly.
    let mut max_abs: f64 = 0.0;
    for j in 0..n {
        for i in 0..n {
            max_abs = max_abs.max(sys.m[(i, j)].abs());
        }
    }
    for i in 0..n {
        let row_max = (0..n).fold(0.0f64, |a, j| a.max(sys.m[(i, j)].abs()));
        if row_max <= f64::EPSILON * max_abs || sys.m[(i, i)] <= 0.0 {
            return Err(LinearError::SingularMass {
                dof: sys.dofs.name(i),
                index: i,
            });
        }
    }
    sys.m.llt(Side::Lower).map_err(|e| {
        let index = match e {
            faer::linalg::cholesky::llt::factor::LltError::NonPositivePivot { index } => index,
        };
        LinearError::SingularMass {
            dof: sys.dofs.name(index),
            index,
        }
    })
}
