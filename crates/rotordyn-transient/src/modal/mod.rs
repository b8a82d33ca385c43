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

mod basis;
mod engine;
mod kernels;
mod op;

pub(crate) use basis::ModalBasis;
pub(crate) use engine::{ModalEngine, ModalState};
pub(crate) use op::ModalOp;

/// Coordinates per kernel pass (the arrays are padded with zeros to it).
const LANES: usize = 4;

/// Complex vector in split storage, padded to a multiple of [`LANES`].
#[derive(Clone, Debug, Default)]
pub(crate) struct CVec {
    pub re: Vec<f64>,
    pub im: Vec<f64>,
}

impl CVec {
    pub(crate) fn zeros(len: usize) -> Self {
        Self {
            re: vec![0.0; len],
            im: vec![0.0; len],
        }
    }
}
