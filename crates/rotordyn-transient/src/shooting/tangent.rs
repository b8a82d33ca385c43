//! The exact tangent of one trapezoidal (average-acceleration) grid step.
//!
//! With consistent accelerations (`M a = r(t, q, v)` at every accepted
//! state, which the integrator keeps), average acceleration is the
//! trapezoidal rule on the first-order system, and one step
//! `z₀ = (q₀, v₀) ↦ z₁ = (q₁, v₁)` is the root of
//!
//! ```text
//! G₁ = q₁ − q₀ − h/2 (v₀ + v₁)                     = 0
//! G₂ = M (v₁ − v₀) − h/2 (r(t₀, z₀) + r(t₁, z₁))   = 0
//! r(t, q, v) = F(t) − C_Ω v − K q + P f(t, q, v).
//! ```
//!
//! By the implicit function theorem `dz₁/dz₀ = −(∂G/∂z₁)⁻¹ ∂G/∂z₀` with the
//! tangent stiffness `K_j = K − P ∂f/∂q Pᵀ` and damping `C_j = C_Ω − P ∂f/∂q̇ Pᵀ`
//! at z₀ (j = 0) and at the converged end state z₁ (j = 1). Eliminating
//! dq₁ (first row):
//!
//! ```text
//! a   = dq₀ + h/2 dv₀
//! b   = −h/2 K₀ dq₀ + (M − h/2 C₀) dv₀
//! (M + h/2 C₁ + h²/4 K₁) dv₁ = b − h/2 K₁ a,     dq₁ = a + h/2 dv₁.
//! ```
//!
//! Applied to the columns of the running monodromy matrix Φ (2n × 2n) after
//! every step, Φ ← (dz₁/dz₀) Φ, this is the derivative of the discrete
//! period map itself (not an approximation of the flow's), to the Newton
//! tolerance of the step solves. The effective matrix is factorised again
//! only when the element tangents at the end state change (never on an
//! affine branch).
//!
//! Runs of steps with the same tangents at both ends (a linear system, an
//! affine branch: a free rub, a looseness piece) share one step matrix J:
//! it is formed once and the run's power J^k applied by binary powering
//! (⌈log₂ k⌉ squarings instead of k products) when the run ends.

use crate::elements::NonlinearElement;
use crate::model::LinearModel;
use faer::linalg::solvers::Solve;
use faer::Mat;

/// Element tangents ∂f/∂q, ∂f/∂q̇ on the nonlinear DOFs (m × m,
/// column-major, indices into `nl_dofs`).
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct NlTangents {
    pub fq: Vec<f64>,
    pub fv: Vec<f64>,
}

impl NlTangents {
    /// The elements' tangents at the model state `x` = [q; v; …] and time `t`.
    pub fn at(
        model: &LinearModel,
        elements: &[Box<dyn NonlinearElement>],
        t: f64,
        x: &[f64],
    ) -> Self {
        let m = model.nl_dofs.len();
        let mut fq = vec![0.0; m * m];
        let mut fv = vec![0.0; m * m];
        let kmax = model.elem_map.iter().map(Vec::len).max().unwrap_or(0);
        let (mut eq, mut ev) = (vec![0.0; kmax], vec![0.0; kmax]);
        let (mut ef, mut dq, mut dv) = (
            vec![0.0; kmax],
            vec![0.0; kmax * kmax],
            vec![0.0; kmax * kmax],
        );
        for (ei, e) in elements.iter().enumerate() {
            let k = model.element_state(ei, x, &mut eq, &mut ev);
            e.evaluate(
                t,
                model.omega,
                &eq[..k],
                &ev[..k],
                &mut ef[..k],
                &mut dq[..k * k],
                &mut dv[..k * k],
            );
            let map = &model.elem_map[ei];
            for (a, &ia) in map.iter().enumerate() {
                for (b, &ib) in map.iter().enumerate() {
                    fq[ia + ib * m] += dq[a * k + b];
                    fv[ia + ib * m] += dv[a * k + b];
                }
            }
        }
        Self { fq, fv }
    }
}

/// Propagates the monodromy matrix step by step (see the module docs).
pub(crate) struct StepTangent {
    n: usize,
    h: f64,
    mass: Mat<f64>,
    stiff: Mat<f64>,
    damp: Mat<f64>,
    nl: Vec<usize>,
    /// LU of M + h/2 C₁ + h²/4 K₁ for the cached end tangents.
    lu: Option<(NlTangents, faer::linalg::solvers::PartialPivLu<f64>)>,
    /// Effective-matrix factorisations done (cost accounting).
    pub factorisations: u64,
    /// A run of steps with one step matrix: its tangents, J, the count.
    pending: Option<(NlTangents, Mat<f64>, u64)>,
}

impl StepTangent {
    pub fn new(model: &LinearModel, h: f64) -> Self {
        let n = model.n;
        let mat = |v: &[f64]| Mat::<f64>::from_fn(n, n, |i, j| v[i + j * n]);
        Self {
            n,
            h,
            mass: mat(&model.mass),
            stiff: mat(&model.stiff),
            damp: mat(&model.damp_gyro),
            nl: model.nl_dofs.clone(),
            lu: None,
            factorisations: 0,
            pending: None,
        }
    }

    /// `K − P fq Pᵀ` (or `C_Ω − P fv Pᵀ` with `base` = C_Ω).
    fn with_tangent(&self, base: &Mat<f64>, f: &[f64]) -> Mat<f64> {
        let m = self.nl.len();
        let mut out = base.clone();
        for (b, &db) in self.nl.iter().enumerate() {
            for (a, &da) in self.nl.iter().enumerate() {
                out[(da, db)] -= f[a + b * m];
            }
        }
        out
    }

    /// Φ ← (dz₁/dz₀) Φ for a step with start tangents `t0` and end
    /// tangents `t1` (possibly deferred: call [`Self::flush`] before
    /// reading Φ).
    pub fn step(&mut self, phi: &mut Mat<f64>, t0: &NlTangents, t1: &NlTangents) {
        if t0 == t1 {
            if let Some((key, _, count)) = &mut self.pending {
                if key == t1 {
                    *count += 1;
                    return;
                }
            }
            self.flush(phi);
            let d = 2 * self.n;
            let mut j = Mat::<f64>::identity(d, d);
            self.apply(&mut j, t0, t1);
            self.pending = Some((t1.clone(), j, 1));
        } else {
            self.flush(phi);
            self.apply(phi, t0, t1);
        }
    }

    /// Applies a deferred run J^k to Φ.
    pub fn flush(&mut self, phi: &mut Mat<f64>) {
        let Some((_, j, mut k)) = self.pending.take() else {
            return;
        };
        let mut base = j;
        while k > 0 {
            if k & 1 == 1 {
                *phi = &base * &*phi;
            }
            k >>= 1;
            if k > 0 {
                base = &base * &base;
            }
        }
    }

    /// Φ ← (dz₁/dz₀) Φ now. Φ is 2n × c: rows 0..n the q part, n..2n the v
    /// part.
    fn apply(&mut self, phi: &mut Mat<f64>, t0: &NlTangents, t1: &NlTangents) {
        let (n, hh) = (self.n, 0.5 * self.h);
        let k0 = self.with_tangent(&self.stiff, &t0.fq);
        let c0 = self.with_tangent(&self.damp, &t0.fv);
        let fresh = !matches!(&self.lu, Some((key, _)) if key == t1);
        if fresh {
            let k1 = self.with_tangent(&self.stiff, &t1.fq);
            let c1 = self.with_tangent(&self.damp, &t1.fv);
            let keff = Mat::<f64>::from_fn(n, n, |i, j| {
                self.mass[(i, j)] + hh * c1[(i, j)] + hh * hh * k1[(i, j)]
            });
            self.lu = Some((t1.clone(), keff.partial_piv_lu()));
            self.factorisations += 1;
        }
        let k1 = self.with_tangent(&self.stiff, &t1.fq);
        let phiq = phi.subrows(0, n).to_owned();
        let phiv = phi.subrows(n, n).to_owned();
        let a = &phiq + hh * &phiv;
        let m_c0 = &self.mass - hh * &c0;
        let b = &m_c0 * &phiv - hh * (&k0 * &phiq);
        let rhs = b - hh * (&k1 * &a);
        let lu = &self.lu.as_ref().expect("factorised above").1;
        let dv1 = lu.solve(&rhs);
        let dq1 = &a + hh * &dv1;
        phi.subrows_mut(0, n).copy_from(&dq1);
        phi.subrows_mut(n, n).copy_from(&dv1);
    }
}
