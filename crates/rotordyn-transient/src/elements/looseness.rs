//! Pedestal looseness support (paper Eq. 1 and Eq. 2, MODEL.md §3).
//!
//! One DOF `y` (the pedestal's vertical displacement, m). The support
//! stiffness is piecewise constant,
//!
//! ```text
//! k_f(y) = k_below = kf3          y < 0
//!          kf2                    0 ≤ y ≤ δ
//!          k_above                y > δ
//! ```
//!
//! with `k_above = kf3` for the two-piece law (Eq. 2) and `kf1 + kf2` for the
//! three-piece law (Eq. 1). Two force laws are offered:
//!
//! * `Continuous`: F(y) = −kf3·y (y < 0), −kf2·y on [0, δ],
//!   −kf2·δ − k_above·(y − δ) above δ: continuous, slope −k_f(y);
//! * `Secant` (paper literal): F(y) = −k_f(y)·y, which jumps by
//!   −(k_above − kf2)·δ at y = δ.
//!
//! The tangent is ∂F/∂y = −k_f(y) for both laws (exact away from the
//! breakpoints; at a breakpoint the branch of the closed interval [0, δ] is
//! taken). Switching functions: `s₀ = y`, `s₁ = y − δ` (m).

use super::{
    check_positive, ElementWindow, ForceJump, NonlinearElement, OutputSpec, ValidityBreach,
};
use crate::error::TransientError;
use rotordyn_fe::{LoosenessForm, LoosenessPieces, LoosenessSpec};

/// Piecewise-linear pedestal support between one DOF and ground.
#[derive(Clone, Debug)]
pub struct LoosenessElement {
    name: String,
    dofs: [usize; 1],
    form: LoosenessForm,
    gap: f64,
    k_below: f64,
    k_gap: f64,
    k_above: f64,
}

/// Largest travel of the pedestal beyond the gap band [0, δ], in gaps δ, at
/// which the support law is meaningful (see
/// [`LoosenessElement::validity`](NonlinearElement::validity)).
pub const MAX_TRAVEL_BEYOND_GAP: f64 = 1.0;

const OUTPUTS: &[OutputSpec] = &[OutputSpec {
    name: "support_force",
    unit: "N",
}];

impl LoosenessElement {
    /// Validates a resolved spec (δ > 0, stiffnesses ≥ 0, kf3 > 0).
    pub fn from_spec(spec: &LoosenessSpec, name: String) -> Result<Self, TransientError> {
        check_positive(&name, "gap_m", spec.gap_m, false)?;
        check_positive(&name, "kf2", spec.kf2, true)?;
        check_positive(&name, "kf3", spec.kf3, false)?;
        let k_above = match spec.pieces {
            LoosenessPieces::TwoPiece => spec.kf3,
            LoosenessPieces::ThreePiece => {
                check_positive(&name, "kf1", spec.kf1, true)?;
                spec.kf1 + spec.kf2
            }
        };
        Ok(Self {
            name,
            dofs: [spec.dof],
            form: spec.form,
            gap: spec.gap_m,
            k_below: spec.kf3,
            k_gap: spec.kf2,
            k_above,
        })
    }

    /// Support stiffness k_f(y) on the piece containing `y` (N/m).
    pub fn stiffness(&self, y: f64) -> f64 {
        if y < 0.0 {
            self.k_below
        } else if y <= self.gap {
            self.k_gap
        } else {
            self.k_above
        }
    }

    /// Support force F(y) on the pedestal DOF (N, positive along +y).
    pub fn force(&self, y: f64) -> f64 {
        match self.form {
            LoosenessForm::Secant => -self.stiffness(y) * y,
            LoosenessForm::Continuous => {
                if y < 0.0 {
                    -self.k_below * y
                } else if y <= self.gap {
                    -self.k_gap * y
                } else {
                    -self.k_gap * self.gap - self.k_above * (y - self.gap)
                }
            }
        }
    }
}

impl NonlinearElement for LoosenessElement {
    fn name(&self) -> &str {
        &self.name
    }

    fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    fn evaluate(
        &self,
        _t: f64,
        _omega: f64,
        q: &[f64],
        _v: &[f64],
        force: &mut [f64],
        dfdq: &mut [f64],
        dfdv: &mut [f64],
    ) {
        let y = q[0];
        force[0] = self.force(y);
        dfdq[0] = -self.stiffness(y);
        dfdv[0] = 0.0;
    }

    fn n_switching(&self) -> usize {
        2
    }

    fn switching(&self, _omega: f64, q: &[f64], _v: &[f64], out: &mut [f64]) {
        out[0] = q[0];
        out[1] = q[0] - self.gap;
    }

    /// Both functions are y − const: their rate is ẏ.
    fn switching_rate(&self, _omega: f64, _q: &[f64], v: &[f64], out: &mut [f64]) {
        out[0] = v[0];
        out[1] = v[0];
    }

    /// The secant law jumps at y = δ from −kf2·δ (in the gap) to
    /// −k_above·δ; at y = 0 both pieces give 0.
    fn force_jump(&self, j: usize, _omega: f64, _q: &[f64], _v: &[f64]) -> Option<ForceJump> {
        (j == 1 && matches!(self.form, LoosenessForm::Secant)).then(|| ForceJump {
            dof: 0,
            below: -self.k_gap * self.gap,
            above: -self.k_above * self.gap,
        })
    }

    fn state_code(&self, q: &[f64], _v: &[f64]) -> usize {
        let y = q[0];
        if y < 0.0 {
            0
        } else if y <= self.gap {
            1
        } else {
            2
        }
    }

    /// Piecewise linear in y on every branch (both forms).
    fn affine_on_state(&self, _code: usize) -> bool {
        true
    }

    /// The law describes a bolted pedestal that lifts off within its bolt
    /// play δ and is stopped on either side by the foundation and the bolt
    /// (elastic, linear). Beyond the band [0, δ] the pedestal deflects the
    /// stiff pieces: that deflection is meant to be small against the play
    /// itself. The law is taken as meaningful while the travel beyond the
    /// band over the kept window, `max(−y_min, y_max − δ)`, is at most one
    /// play δ ([`MAX_TRAVEL_BEYOND_GAP`]): on the paper's kf3 = 1e9 N/m one
    /// δ = 10 µm is already a support force of 1e4 N, ~300× the unbalance
    /// force, far beyond what a linear bolt and foundation spring describe
    /// (yield, separation of the foundation).
    fn validity(&self, w: &ElementWindow<'_>) -> Option<ValidityBreach> {
        let (lo, hi) = *w.q.first()?;
        let travel = (-lo).max(hi - self.gap).max(0.0);
        let limit = MAX_TRAVEL_BEYOND_GAP * self.gap;
        (travel > limit).then(|| ValidityBreach {
            element: self.name.clone(),
            quantity: "pedestal travel beyond the gap band".into(),
            unit: "m".into(),
            value: travel,
            limit,
            ratio: travel / limit,
            why: format!(
                "a piecewise-linear support holds while the pedestal stays within its play \
                 δ = {:.3e} m plus at most {MAX_TRAVEL_BEYOND_GAP}·δ of elastic deflection of the stops",
                self.gap
            ),
        })
    }

    /// The secant form jumps by (k_f3 − k_f2)·δ at the gap edges.
    fn has_force_jump(&self) -> bool {
        matches!(self.form, LoosenessForm::Secant)
    }

    fn state_labels(&self) -> &'static [&'static str] {
        &["on_foundation", "in_gap", "above_gap"]
    }

    fn output_specs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }

    fn outputs(&self, _t: f64, _omega: f64, q: &[f64], _v: &[f64], out: &mut [f64]) {
        out[0] = self.force(q[0]);
    }

    fn length_scale(&self) -> f64 {
        self.gap
    }
}
