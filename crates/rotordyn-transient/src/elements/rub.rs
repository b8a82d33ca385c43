//! Rotor–stator rub-impact at one shaft node (paper Eq. 3–8, MODEL.md §4).
//!
//! Local DOFs `(x, y)` (m). With `r = √(x² + y²)`, unit normal `n = (x, y)/r`,
//! unit tangent `t = (−y, x)/r` (the direction of positive spin Ω, from x to
//! y) and penetration `δr = r − c`:
//!
//! * no contact for `δr ≤ 0`: zero force;
//! * normal force `F_n = k_r·δr` (`Linear`) or `(δr/a)^{3/2}` (`Hertz`);
//! * force on the rotor `F = −F_n·n − f·F_n·s·t`, where the friction sign
//!   `s` is
//!   - `Eq8`: `s = 1` (the paper's literal law:
//!     `F_x = −(F_n/r)(x − f y)`, `F_y = −(F_n/r)(f x + y)`),
//!   - `Slip`: `s = sign(v_s)`, or `tanh(v_s/v_reg)` when `v_reg > 0`, with the
//!     slip velocity of the rotor surface against the stator
//!     `v_s = Ω·R + (x ẏ − y ẋ)/r` (spin surface speed plus whirl tangential
//!     velocity). When spin dominates, `v_s > 0` and `Slip` equals `Eq8`.
//!
//! Tangents (exact, for `δr > 0`): with `P = I − n nᵀ`, `J = [[0, −1], [1, 0]]`,
//! `g = f F_n s`, `∂n/∂q = P/r`, `∂t/∂q = J P/r`,
//! `∂v_s/∂q = (ẏ, −ẋ)/r − (x ẏ − y ẋ)/r²·nᵀ`, `∂v_s/∂q̇ = tᵀ`:
//!
//! ```text
//! ∂F/∂q = −F_n' n nᵀ − F_n P/r − t (f F_n' s nᵀ + f F_n s' ∂v_s/∂q) − g J P/r
//! ∂F/∂q̇ = −f F_n s' t tᵀ
//! ```
//!
//! Contact needs `r > c > 0`, so `1/r` is bounded by `1/c`: no NaN near
//! `r = 0`. Switching functions: `s₀ = δr` (m), and for un-regularised `Slip`
//! `s₁ = v_s` (m/s).

use super::{check_positive, ElementWindow, NonlinearElement, OutputSpec, ValidityBreach};
use crate::error::TransientError;
use rotordyn_fe::{FrictionLaw, NormalLaw, RubSpec};

/// Rub contact between a shaft node and a circular stator of clearance `c`.
#[derive(Clone, Debug)]
pub struct RubElement {
    name: String,
    dofs: [usize; 2],
    clearance: f64,
    normal: NormalLaw,
    mu: f64,
    friction: FrictionLaw,
    radius: f64,
}

/// Largest penetration, as a fraction of the clearance, at which the contact
/// law is meaningful (see [`RubElement::validity`](NonlinearElement::validity)).
pub const MAX_PENETRATION_PER_CLEARANCE: f64 = 0.5;

/// Index of the `penetration` output in `OUTPUTS`.
const PENETRATION: usize = 3;

const OUTPUTS: &[OutputSpec] = &[
    OutputSpec {
        name: "normal_force",
        unit: "N",
    },
    OutputSpec {
        name: "friction_force",
        unit: "N",
    },
    OutputSpec {
        name: "contact_force",
        unit: "N",
    },
    OutputSpec {
        name: "penetration",
        unit: "m",
    },
    OutputSpec {
        name: "slip_velocity",
        unit: "m/s",
    },
];

/// Kinematics of one evaluation.
struct Kin {
    r: f64,
    pen: f64,
    n: [f64; 2],
    t: [f64; 2],
    vs: f64,
}

impl RubElement {
    /// Validates a resolved spec (c > 0, k_r or a > 0, f ≥ 0, R ≥ 0, v_reg ≥ 0).
    pub fn from_spec(spec: &RubSpec, name: String) -> Result<Self, TransientError> {
        check_positive(&name, "clearance_m", spec.clearance_m, false)?;
        match spec.normal {
            NormalLaw::Linear { k_r } => check_positive(&name, "k_r", k_r, true)?,
            NormalLaw::Hertz { a_m } => check_positive(&name, "a_m", a_m, false)?,
        }
        check_positive(
            &name,
            "friction_coefficient",
            spec.friction_coefficient,
            true,
        )?;
        check_positive(&name, "contact_radius_m", spec.contact_radius_m, true)?;
        if let FrictionLaw::Slip { v_reg_m_s } = spec.friction {
            check_positive(&name, "v_reg_m_s", v_reg_m_s, true)?;
        }
        Ok(Self {
            name,
            dofs: [spec.dof_x, spec.dof_y],
            clearance: spec.clearance_m,
            normal: spec.normal,
            mu: spec.friction_coefficient,
            friction: spec.friction,
            radius: spec.contact_radius_m,
        })
    }

    fn kin(&self, omega: f64, q: &[f64], v: &[f64]) -> Kin {
        let (x, y) = (q[0], q[1]);
        let r = (x * x + y * y).sqrt();
        let pen = r - self.clearance;
        let (n, t, w_over_r) = if r > 0.0 {
            let n = [x / r, y / r];
            ([n[0], n[1]], [-n[1], n[0]], (x * v[1] - y * v[0]) / r)
        } else {
            ([1.0, 0.0], [0.0, 1.0], 0.0)
        };
        Kin {
            r,
            pen,
            n,
            t,
            vs: omega * self.radius + w_over_r,
        }
    }

    /// Normal force F_n(δr) and its derivative dF_n/dδr, for δr > 0.
    fn normal_force(&self, pen: f64) -> (f64, f64) {
        match self.normal {
            NormalLaw::Linear { k_r } => (k_r * pen, k_r),
            NormalLaw::Hertz { a_m } => {
                let s = (pen / a_m).sqrt();
                (s * s * s, 1.5 * s / a_m)
            }
        }
    }

    /// Friction sign s(v_s) and ds/dv_s.
    fn friction_sign(&self, vs: f64) -> (f64, f64) {
        match self.friction {
            FrictionLaw::Eq8 => (1.0, 0.0),
            FrictionLaw::Slip { v_reg_m_s } => {
                if v_reg_m_s > 0.0 {
                    let s = (vs / v_reg_m_s).tanh();
                    (s, (1.0 - s * s) / v_reg_m_s)
                } else if vs >= 0.0 {
                    (1.0, 0.0)
                } else {
                    (-1.0, 0.0)
                }
            }
        }
    }

    /// Switching functions from the kinematics: the penetration, and the
    /// slip velocity for an exact friction sign.
    fn switching_of(&self, k: &Kin, out: &mut [f64]) {
        out[0] = k.pen;
        if self.n_switching() > 1 {
            out[1] = k.vs;
        }
    }

    /// Outputs from the kinematics (see `OUTPUTS`).
    fn outputs_of(&self, k: &Kin, out: &mut [f64]) {
        let (fnn, ft) = if k.pen > 0.0 {
            let (fnn, _) = self.normal_force(k.pen);
            let (s, _) = self.friction_sign(k.vs);
            (fnn, -self.mu * fnn * s)
        } else {
            (0.0, 0.0)
        };
        out[0] = fnn;
        out[1] = ft;
        // forces stay far below the range where the squares would overflow
        out[2] = (fnn * fnn + ft * ft).sqrt();
        out[3] = k.pen;
        out[4] = k.vs;
    }
}

impl NonlinearElement for RubElement {
    fn name(&self) -> &str {
        &self.name
    }

    fn dofs(&self) -> &[usize] {
        &self.dofs
    }

    fn evaluate(
        &self,
        _t: f64,
        omega: f64,
        q: &[f64],
        v: &[f64],
        force: &mut [f64],
        dfdq: &mut [f64],
        dfdv: &mut [f64],
    ) {
        force[..2].fill(0.0);
        dfdq[..4].fill(0.0);
        dfdv[..4].fill(0.0);
        let k = self.kin(omega, q, v);
        if k.pen <= 0.0 {
            return;
        }
        let (fnn, dfn) = self.normal_force(k.pen);
        let (s, ds) = self.friction_sign(k.vs);
        let g = self.mu * fnn * s;
        let (n, t, r) = (k.n, k.t, k.r);
        for i in 0..2 {
            force[i] = -fnn * n[i] - g * t[i];
        }
        // P = I − n nᵀ; J P = [[0,−1],[1,0]]·P
        let p = [
            [1.0 - n[0] * n[0], -n[0] * n[1]],
            [-n[1] * n[0], 1.0 - n[1] * n[1]],
        ];
        let jp = [[-p[1][0], -p[1][1]], [p[0][0], p[0][1]]];
        let w = q[0] * v[1] - q[1] * v[0];
        let dvs_dq = [
            v[1] / r - w / (r * r) * n[0],
            -v[0] / r - w / (r * r) * n[1],
        ];
        for i in 0..2 {
            for j in 0..2 {
                let dg_dqj = self.mu * dfn * s * n[j] + self.mu * fnn * ds * dvs_dq[j];
                dfdq[2 * i + j] =
                    -dfn * n[i] * n[j] - fnn * p[i][j] / r - t[i] * dg_dqj - g * jp[i][j] / r;
                dfdv[2 * i + j] = -self.mu * fnn * ds * t[i] * t[j];
            }
        }
    }

    /// An exact friction sign (slip law without regularisation) jumps at
    /// slip reversal.
    fn has_force_jump(&self) -> bool {
        matches!(self.friction, FrictionLaw::Slip { v_reg_m_s: 0.0 })
    }

    fn n_switching(&self) -> usize {
        match self.friction {
            FrictionLaw::Slip { v_reg_m_s: 0.0 } => 2,
            _ => 1,
        }
    }

    fn switching(&self, omega: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        self.switching_of(&self.kin(omega, q, v), out);
    }

    /// The penetration's rate is the radial velocity ṙ = (x ẋ + y ẏ)/r
    /// (0 at the centre); the slip velocity's needs the acceleration: NaN.
    fn switching_rate(&self, _omega: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        // no overflow: displacements stay far below 1e150 m
        let r = (q[0] * q[0] + q[1] * q[1]).sqrt();
        out[0] = if r > 0.0 {
            (q[0] * v[0] + q[1] * v[1]) / r
        } else {
            0.0
        };
        if out.len() > 1 {
            out[1] = f64::NAN;
        }
    }

    fn state_code(&self, q: &[f64], _v: &[f64]) -> usize {
        usize::from(q[0] * q[0] + q[1] * q[1] > self.clearance * self.clearance)
    }

    /// No force while free; the contact force is nonlinear (r = |q|).
    fn affine_on_state(&self, code: usize) -> bool {
        code == 0
    }

    fn state_labels(&self) -> &'static [&'static str] {
        &["free", "contact"]
    }

    fn output_specs(&self) -> &'static [OutputSpec] {
        OUTPUTS
    }

    fn outputs(&self, _t: f64, omega: f64, q: &[f64], v: &[f64], out: &mut [f64]) {
        self.outputs_of(&self.kin(omega, q, v), out);
    }

    /// The kinematics computed once for all three.
    fn observe(
        &self,
        _t: f64,
        omega: f64,
        q: &[f64],
        v: &[f64],
        sw: &mut [f64],
        out: &mut [f64],
    ) -> usize {
        let k = self.kin(omega, q, v);
        self.switching_of(&k, sw);
        self.outputs_of(&k, out);
        self.state_code(q, v)
    }

    fn length_scale(&self) -> f64 {
        self.clearance
    }

    fn whirl_pair(&self) -> Option<(usize, usize)> {
        Some((0, 1))
    }

    /// The contact law stands for a small local deformation of disk and
    /// casing about a rigid circular stator of radius `c`: the normal force
    /// `k_r·δr` (or Hertz) and the normal `n = q/r` of the undeformed
    /// circle. It is meaningful while the largest penetration over the kept
    /// window is small against the clearance, `max δr ≤ ½c`
    /// ([`MAX_PENETRATION_PER_CLEARANCE`]): at δr = c the "local"
    /// deformation is as large as the whole gap, the casing would have to
    /// move as a body (its own mass and supports, not modelled) and the
    /// penetration is no longer small against the contact geometry. The
    /// paper preset at 4500 rpm reaches δr/c ≈ 0.07; in full annular rub
    /// above ≈ 5000 rpm the disk orbit is ≈ 10 mm, δr/c ≈ 47.
    fn validity(&self, w: &ElementWindow<'_>) -> Option<ValidityBreach> {
        let pen = w.outputs.get(PENETRATION)?.1;
        let limit = MAX_PENETRATION_PER_CLEARANCE * self.clearance;
        (pen > limit).then(|| ValidityBreach {
            element: self.name.clone(),
            quantity: "max penetration".into(),
            unit: "m".into(),
            value: pen,
            limit,
            ratio: pen / limit,
            why: format!(
                "a contact spring on a rigid stator holds for penetrations small against the \
                 clearance (≤ {MAX_PENETRATION_PER_CLEARANCE}·c, c = {:.3e} m); this run reaches {:.2}·c",
                self.clearance,
                pen / self.clearance
            ),
        })
    }

    fn divergence_hint(&self, backward_whirl: bool, growth_rate: f64) -> Option<String> {
        match (self.friction, backward_whirl, growth_rate > 0.0) {
            (FrictionLaw::Eq8, true, true) => Some(format!(
                "dry whip at `{}`: backward whirl with orbit radius growing at {growth_rate:.3e} 1/s \
                 under Eq. 8 fixed-sign friction (the friction keeps pushing the orbit backwards \
                 even when the contact rolls); use the slip-velocity friction law",
                self.name
            )),
            (_, true, true) => Some(format!(
                "backward whirl growing at {growth_rate:.3e} 1/s at `{}` (rub-induced whirl)",
                self.name
            )),
            _ => None,
        }
    }
}
