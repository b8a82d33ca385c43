//! The plan of a run: everything that depends on the model and the speed Ω
//! but not on the state, nor (where it can be avoided) on the step Δt.
//!
//! A [`Plan`] holds the prepared linear model (assembled, optionally
//! Craig–Bampton reduced), the LU factors of M with `M⁻¹P` (the
//! acceleration change per unit nonlinear force), and, built on first use
//! and then shared, the explicit drift operators of the event lattice with
//! the spectral radius ρ(A) of the state matrix and the eigenvector basis
//! of the modal propagator. Building those is the cost of a run's set-up
//! (an eigen-decomposition of the 2n × 2n state matrix each): integrators
//! made from one plan — the Lyapunov pair, the Δt/2 twin, every sweep point
//! at the same speed, a shooting method's repeated periods — pay it once.
//!
//! Δt-dependent operators (the physical K_eff factors, the modal step
//! coefficients μ, κ) stay in each [`Integrator`]: they cost O(n³) /
//! O(n·m) once per integrator and carry work buffers.
//!
//! A plan is immutable once built (its lazily built parts use
//! [`OnceLock`]), so it is `Send + Sync` and shared through an [`Arc`].

use super::setup::{spectral_radius, DriftOps};
use super::*;
use crate::modal::ModalBasis;
use std::sync::{Arc, OnceLock};

/// The explicit drift operators with the spectral radius they are stable
/// under.
pub(super) struct DriftPlan {
    pub(super) ops: DriftOps,
    /// ρ(A) of the state matrix (NaN when the eigenvalues failed).
    pub(super) rho: f64,
}

/// The state-independent part of a transient run at one speed (see the
/// module docs).
pub struct Plan {
    pub(super) model: LinearModel,
    /// `settings.reduction` the plan was prepared for.
    pub(super) reduction: Option<usize>,
    /// Each element's model DOFs, to check an integrator's elements.
    element_dofs: Vec<Vec<usize>>,
    /// LU factors of M (column-major) and their pivots.
    pub(super) mass_lu: Vec<f64>,
    pub(super) mass_piv: Vec<usize>,
    /// M⁻¹ P (n × m, column-major): acceleration change per unit force jump.
    pub(super) minv_p: Vec<f64>,
    drift: OnceLock<Option<DriftPlan>>,
    basis: OnceLock<Result<Arc<ModalBasis>, String>>,
}

impl std::fmt::Debug for Plan {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Plan")
            .field("omega", &self.model.omega)
            .field("coordinates", &self.model.n)
            .field("nonlinear_dofs", &self.model.nl_dofs.len())
            .field("reduction", &self.reduction)
            .finish_non_exhaustive()
    }
}

impl Plan {
    /// The plan for `sys` at spin speed `omega` (rad/s) with the nonlinear
    /// `elements` and the Craig–Bampton `reduction` (number of modes; `None`
    /// for the full model) of the settings it will run with.
    ///
    /// Errors: an invalid reduction, a singular mass matrix.
    pub fn new(
        sys: &RotorSystem,
        omega: f64,
        elements: &[Box<dyn NonlinearElement>],
        reduction: Option<usize>,
    ) -> Result<Arc<Self>, TransientError> {
        let model = LinearModel::prepare(sys, omega, elements, reduction)?;
        let n = model.n;
        let m = model.nl_dofs.len();
        let mut lu = model.mass.clone();
        let mut piv = vec![0; n];
        if !lu_in_place(&mut lu, n, &mut piv) {
            return Err(TransientError::Singular {
                what: "mass matrix M (a consistent initial acceleration needs M invertible)".into(),
            });
        }
        let mut minv_p = vec![0.0; n * m];
        for b in 0..m {
            let col = &mut minv_p[b * n..(b + 1) * n];
            col[model.nl_dofs[b]] = 1.0;
            lu_solve(&lu, n, &piv, col);
        }
        Ok(Arc::new(Self {
            element_dofs: elements.iter().map(|e| e.dofs().to_vec()).collect(),
            model,
            reduction,
            mass_lu: lu,
            mass_piv: piv,
            minv_p,
            drift: OnceLock::new(),
            basis: OnceLock::new(),
        }))
    }

    /// Spin speed Ω (rad/s) of the plan.
    pub fn omega(&self) -> f64 {
        self.model.omega
    }

    /// Number of coordinates the integrator steps (the model's DOFs, or the
    /// Craig–Bampton coordinates when reduced).
    pub fn coordinates(&self) -> usize {
        self.model.n
    }

    /// The prepared linear model.
    pub(crate) fn model(&self) -> &LinearModel {
        &self.model
    }

    /// `a = M⁻¹(F(t) + P f − C_Ω v − K q)` for `qv` = [q; v] (model
    /// coordinates) and the nonlinear forces `f` on the nonlinear DOFs.
    pub(crate) fn acceleration_into(&self, t: f64, qv: &[f64], f: &[f64], a: &mut [f64]) {
        let model = &self.model;
        let n = model.n;
        model.external_force(t, a);
        for (&fb, &d) in f.iter().zip(&model.nl_dofs) {
            a[d] += fb;
        }
        for j in 0..n {
            let (qj, vj) = (qv[j], qv[n + j]);
            for i in 0..n {
                a[i] -= model.damp_gyro[i + j * n] * vj + model.stiff[i + j * n] * qj;
            }
        }
        lu_solve(&self.mass_lu, n, &self.mass_piv, a);
    }

    /// The Craig–Bampton reduction the plan was built for.
    pub(crate) fn reduction(&self) -> Option<usize> {
        self.reduction
    }

    /// Whether `elements` and `reduction` are those the plan was built for.
    pub(crate) fn check(
        &self,
        elements: &[Box<dyn NonlinearElement>],
        reduction: Option<usize>,
    ) -> Result<(), TransientError> {
        if reduction != self.reduction {
            return Err(TransientError::InvalidSetting {
                field: "reduction",
                value: format!(
                    "{reduction:?} (the plan was built for {:?})",
                    self.reduction
                ),
                allowed: "the reduction the plan was built for",
            });
        }
        let same = elements.len() == self.element_dofs.len()
            && elements
                .iter()
                .zip(&self.element_dofs)
                .all(|(e, d)| e.dofs() == d.as_slice());
        if !same {
            return Err(TransientError::InvalidSetting {
                field: "elements",
                value: format!("{} elements on other DOFs", elements.len()),
                allowed: "the nonlinear elements the plan was built for",
            });
        }
        Ok(())
    }

    /// The explicit drift operators and ρ(A) (built on first call; `None`
    /// without nonlinear DOFs).
    pub(super) fn drift(&self) -> Option<&DriftPlan> {
        self.drift
            .get_or_init(|| {
                let model = &self.model;
                let n = model.n;
                if model.nl_dofs.is_empty() {
                    return None;
                }
                let (lu, piv) = (&self.mass_lu, &self.mass_piv);
                let mut neg_mkc = vec![0.0; 2 * n * n];
                for j in 0..n {
                    for (blk, src) in [(0, &model.stiff), (n, &model.damp_gyro)] {
                        let col = &mut neg_mkc[(blk + j) * n..(blk + j + 1) * n];
                        for i in 0..n {
                            col[i] = -src[i + j * n];
                        }
                        lu_solve(lu, n, piv, col);
                    }
                }
                let solve = |f: &[f64]| {
                    let mut v = f.to_vec();
                    lu_solve(lu, n, piv, &mut v);
                    v
                };
                let ops = DriftOps {
                    mfc: solve(&model.fc),
                    mfs: solve(&model.fs),
                    mfg: solve(&model.fg),
                    neg_mkc,
                };
                let rho = spectral_radius(&ops.neg_mkc, n);
                Some(DriftPlan { ops, rho })
            })
            .as_ref()
    }

    /// Column `b` of M⁻¹P: the accelerations of a unit force on nonlinear
    /// DOF `b` (n).
    pub(crate) fn minv_p_column(&self, b: usize) -> &[f64] {
        let n = self.model.n;
        &self.minv_p[b * n..(b + 1) * n]
    }

    /// ρ(A) when [`Self::drift`] has computed it (no eigenvalues computed
    /// here).
    pub(super) fn computed_rho(&self) -> Option<f64> {
        self.drift.get().and_then(Option::as_ref).map(|d| d.rho)
    }

    /// The drift operators when the lattice is in use.
    pub(super) fn drift_ops(&self) -> Option<&DriftOps> {
        self.drift.get().and_then(Option::as_ref).map(|d| &d.ops)
    }

    /// The modal propagator's eigenvector basis (built on first call), or
    /// why it does not apply.
    pub(super) fn modal_basis(&self) -> Result<Arc<ModalBasis>, String> {
        self.basis
            .get_or_init(|| ModalBasis::new(&self.model).map(Arc::new))
            .clone()
    }
}
