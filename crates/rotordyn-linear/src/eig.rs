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
//!
//! Two routes (see [`EigenMethod`]):
//! - conservative systems (C(Ω) = 0, Ω·G = 0, K(Ω) and M symmetric: an undamped
//!   rotor at rest, or one without gyroscopic terms) go to the symmetric K–M
//!   solver of `eig_sym` (roots ±i√μ, real M-orthonormal modes), which is both
//!   the accurate method there and immune to the real-Schur stall below;
//! - everything else goes to the state-space solve above, run under the guard
//!   of `eig_guard` (a time limit and an unblocked, residual-checked retry), so
//!   that no input can hang: faer 0.24's blocked real Schur can loop forever on
//!   exactly repeated complex pairs (the isotropic undamped rotor at rest with
//!   32 or more Rayleigh elements).

use crate::eig_guard::{self, GeneralBuffers, GeneralOutcome};
use crate::eig_sym::{self, SymmetricWorkspace};
use crate::error::LinearError;
use crate::operators;
use faer::linalg::solvers::{Llt, SolveCore};
use faer::{c64, Conj, Mat, Side};
use rotordyn_fe::{Linearization, RotorSystem};
use std::time::Duration;

/// Which eigen-solver produced a modal solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EigenMethod {
    /// Symmetric K–M problem (conservative system: C = 0, Ω·G = 0).
    Symmetric,
    /// Non-symmetric state-space problem, faer's default real Schur.
    General,
    /// Non-symmetric state-space problem, unblocked QR retry after the default
    /// solve stalled or failed (residual-checked).
    GeneralUnblocked,
}

/// Options of the eigen-solve ([`ModalSolver::with_options`](crate::ModalSolver::with_options)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EigenOptions {
    /// Solve conservative systems (C(Ω) = 0, Ω·G = 0, symmetric K) as the
    /// symmetric K–M problem (default `true`).
    pub symmetric_when_conservative: bool,
    /// Wall-clock limit of one default general solve before the unblocked retry;
    /// `None` = [`default_time_limit`](crate::default_time_limit) of the order 2n.
    pub time_limit: Option<Duration>,
}

impl Default for EigenOptions {
    fn default() -> Self {
        EigenOptions {
            symmetric_when_conservative: true,
            time_limit: None,
        }
    }
}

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
    /// K_lin(Ω) itself (the symmetric route needs K, not M⁻¹K).
    k: Mat<f64>,
    k_symmetric: bool,
    m_symmetric: bool,
    g_zero: bool,
    general: GeneralBuffers,
    spare: Mat<f64>,
    sym: Option<SymmetricWorkspace>,
    options: EigenOptions,
    last: EigenMethod,
}

impl EigenWorkspace {
    /// Validates the system, factors M and allocates every buffer.
    pub fn new(
        sys: &RotorSystem,
        lin: Linearization,
        options: EigenOptions,
    ) -> Result<Self, LinearError> {
        let n = operators::validate(sys)?;
        let llt = factor_mass(sys)?;
        let speed_dependent = !sys.tabulated.is_empty();
        let nn = 2 * n;
        let mut ws = EigenWorkspace {
            n,
            lin,
            llt,
            speed_dependent,
            minv_k: Mat::zeros(n, n),
            minv_c: Mat::zeros(n, n),
            minv_g: sys.g.clone(),
            scale: 1.0,
            k: Mat::zeros(n, n),
            k_symmetric: false,
            m_symmetric: eig_sym::is_symmetric(sys.m.as_ref()),
            g_zero: eig_sym::is_zero(sys.g.as_ref()),
            general: GeneralBuffers::new(nn),
            spare: Mat::zeros(nn, nn),
            sym: None,
            options,
            last: EigenMethod::General,
        };
        ws.llt
            .solve_in_place_with_conj(Conj::No, ws.minv_g.as_mut());
        ws.update_operators(sys, 0.0);
        Ok(ws)
    }

    /// Recomputes M⁻¹K(Ω), M⁻¹C(Ω) and the balancing scale.
    fn update_operators(&mut self, sys: &RotorSystem, omega: f64) {
        self.k = operators::stiffness(sys, omega, self.lin);
        self.k_symmetric = eig_sym::is_symmetric(self.k.as_ref());
        self.minv_k.copy_from(&self.k);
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

    /// The route of the last [`solve`](Self::solve).
    pub fn last_method(&self) -> EigenMethod {
        self.last
    }

    /// C(Ω) = 0, Ω·G = 0 and symmetric K, M at Ω (rad/s).
    fn conservative(&self, omega: f64) -> bool {
        self.k_symmetric
            && self.m_symmetric
            && (omega == 0.0 || self.g_zero)
            && eig_sym::is_zero(self.minv_c.as_ref())
    }

    /// Solves the eigenproblem at speed Ω (rad/s); returns the roots with Im λ ≥ 0.
    pub fn solve(&mut self, sys: &RotorSystem, omega: f64) -> Result<Vec<RawMode>, LinearError> {
        operators::check_speed("speed", omega)?;
        if self.speed_dependent {
            self.update_operators(sys, omega);
        }
        let n = self.n;
        if self.options.symmetric_when_conservative && self.conservative(omega) {
            let sym = self.sym.get_or_insert_with(|| SymmetricWorkspace::new(n));
            if let Some(out) = sym.solve(self.llt.L(), self.k.as_ref()) {
                self.last = EigenMethod::Symmetric;
                return Ok(out);
            }
            // Non-convergence of the symmetric solver: the general route decides.
        }
        let s = self.scale;
        let a = &mut self.general.a;
        a.fill(0.0);
        for i in 0..n {
            a[(i, n + i)] = s;
        }
        for j in 0..n {
            for i in 0..n {
                a[(n + i, j)] = -self.minv_k[(i, j)] / s;
                a[(n + i, n + j)] = -(self.minv_c[(i, j)] + omega * self.minv_g[(i, j)]);
            }
        }
        let nn = 2 * n;
        let limit = self
            .options
            .time_limit
            .unwrap_or_else(|| eig_guard::default_time_limit(nn));
        let outcome = eig_guard::solve_general(&mut self.general, &mut self.spare, omega, limit)?;
        self.last = match outcome {
            GeneralOutcome::Default => EigenMethod::General,
            GeneralOutcome::Unblocked => EigenMethod::GeneralUnblocked,
        };

        let (s_re, s_im, u) = (&self.general.s_re, &self.general.s_im, &self.general.u);
        let mut out = Vec::with_capacity(n + 4);
        let mut j = 0;
        while j < nn {
            let re = s_re[j];
            let im = s_im[j];
            if im == 0.0 {
                let shape = (0..n).map(|i| c64::new(u[(i, j)], 0.0)).collect();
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
                        .map(|i| c64::new(u[(i, j)], sign * u[(i, j + 1)]))
                        .collect()
                } else {
                    (0..n).map(|i| c64::new(u[(i, j)], 0.0)).collect()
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
