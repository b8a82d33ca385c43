//! The assembled rotor-bearing system: the contract between assembly and every
//! analysis (linear and transient).
//!
//! Equation of motion, SI units, Ω in rad/s (positive from x to y):
//!
//! ```text
//! M q̈ + (C(Ω) + Ω G) q̇ + K(Ω) q = F_unbalance(t) + F_gravity + F_nonlinear(q, q̇)
//! ```
//!
//! `K(Ω)` and `C(Ω)` hold every *linear* part (shaft, disks, bearings, linear
//! supports; bearings tabulated against speed are interpolated at Ω). Nonlinear
//! elements (looseness supports, rub contacts) are listed in `faults` and
//! contribute nothing to `K`; a linear analysis adds their tangent at a stated
//! state with [`RotorSystem::k_linearized`].

use crate::dofs::DofMap;
use faer::Mat;
use serde::{Deserialize, Serialize};

/// A synchronous harmonic force on one DOF: F(t) = A cos(Ωt + φ) (N), at
/// the running speed Ω, of an amplitude A that does not depend on Ω (the
/// model file's `[[harmonic_forces]]`).
#[derive(Clone, Debug, PartialEq)]
pub struct HarmonicLoad {
    /// Shaft node number.
    pub node: usize,
    /// Global DOF index (the node's x or y).
    pub dof: usize,
    /// Amplitude A (N).
    pub amplitude_n: f64,
    /// Phase φ (rad).
    pub phase_rad: f64,
}

/// Unbalance at a shaft node: F_x = U Ω² cos(Ωt + φ), F_y = U Ω² sin(Ωt + φ).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct UnbalanceLoad {
    /// Shaft node number.
    pub node: usize,
    /// Global index of the node's x DOF.
    pub dof_x: usize,
    /// Global index of the node's y DOF.
    pub dof_y: usize,
    /// Magnitude U = m·e (kg·m).
    pub magnitude_kg_m: f64,
    /// Phase φ (rad).
    pub phase_rad: f64,
}

/// State at which nonlinear supports are linearised for linear analyses.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Linearization {
    /// Pedestal on its foundation: looseness support stiffness kf3 (default).
    #[default]
    Closed,
    /// Pedestal lifted inside the gap: looseness support stiffness kf2.
    Open,
}

/// Which piecewise law a looseness support follows (paper Eq. 1 / Eq. 2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LoosenessPieces {
    /// Eq. 2: kf2 on [0, δ], kf3 elsewhere.
    TwoPiece,
    /// Eq. 1: kf1 + kf2 above δ, kf2 on [0, δ], kf3 below 0.
    ThreePiece,
}

/// How the paper's stiffness k_f(y) becomes a force (MODEL.md §3).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LoosenessForm {
    /// Continuous piecewise-linear force with slope k_f(y) on each piece.
    Continuous,
    /// Paper-literal F = −k_f(y)·y; jumps at y = δ.
    Secant,
}

/// Pedestal looseness support between one pedestal DOF and ground.
///
/// The linear pedestal damping `c_f` is already in `C`; this element carries
/// only the piecewise-linear spring force.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoosenessSpec {
    /// Global index of the pedestal DOF (the paper's y6).
    pub dof: usize,
    /// Two- or three-piece law.
    pub pieces: LoosenessPieces,
    /// Continuous or secant form.
    pub form: LoosenessForm,
    /// Gap δ (m), > 0.
    pub gap_m: f64,
    /// Loose-bolt stiffness kf1 (N/m); used by the three-piece law.
    pub kf1: f64,
    /// Bolt (looseness) stiffness kf2 (N/m), active on [0, δ].
    pub kf2: f64,
    /// Foundation stiffness kf3 (N/m).
    pub kf3: f64,
}

/// Normal contact law of a rub element.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "lowercase")]
pub enum NormalLaw {
    /// F_n = k_r·δr (N/m).
    Linear {
        /// Contact stiffness k_r (N/m), > 0.
        k_r: f64,
    },
    /// F_n = (δr/a)^{3/2}, structure constant a (m).
    Hertz {
        /// Structure constant a (m), > 0 (paper Eq. 4/5).
        a_m: f64,
    },
}

/// Friction law of a rub element.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "kebab-case")]
pub enum FrictionLaw {
    /// Paper Eq. 8: F_t = f·F_n with fixed sign (opposes counter-clockwise
    /// surface motion, i.e. assumes spin dominates whirl).
    Eq8,
    /// Friction opposes the relative slip velocity v_s = Ω·R + (x ẏ − y ẋ)/r;
    /// regularised as f·F_n·tanh(v_s / v_reg) when `v_reg_m_s` > 0.
    Slip {
        /// Regularisation velocity (m/s), ≥ 0; 0 = exact Coulomb sign.
        v_reg_m_s: f64,
    },
}

/// Rotor–stator rub contact at one shaft node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RubSpec {
    /// Shaft node number.
    pub node: usize,
    /// Global index of the node's x DOF.
    pub dof_x: usize,
    /// Global index of the node's y DOF.
    pub dof_y: usize,
    /// Radial clearance c (m), > 0.
    pub clearance_m: f64,
    /// Normal law.
    pub normal: NormalLaw,
    /// Friction coefficient f (–), ≥ 0.
    pub friction_coefficient: f64,
    /// Friction law.
    pub friction: FrictionLaw,
    /// Radius of the rubbing surface R (m), for the spin surface speed Ω·R.
    pub contact_radius_m: f64,
}

/// A nonlinear element resolved to global DOF indices.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum FaultSpec {
    /// Pedestal looseness support.
    Looseness(LoosenessSpec),
    /// Rotor–stator rub-impact.
    Rub(RubSpec),
}

/// A bearing whose coefficients are tabulated against speed: its contribution
/// is added to `K(Ω)` and `C(Ω)` by linear interpolation (held constant
/// outside the table).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TabulatedBearing {
    /// Global DOF indices (x, y) of the bearing's inner end.
    pub dof_x: usize,
    /// Global index of the y DOF of the inner end.
    pub dof_y: usize,
    /// Outer end (pedestal) x and y indices, or `None` for ground.
    pub outer: Option<(usize, usize)>,
    /// Table speeds (rad/s), increasing.
    pub speeds_rad_s: Vec<f64>,
    /// Per speed: [kxx, kxy, kyx, kyy] (N/m).
    pub k: Vec<[f64; 4]>,
    /// Per speed: [cxx, cxy, cyx, cyy] (N·s/m).
    pub c: Vec<[f64; 4]>,
}

/// A node of the model: shaft node on the axis or pedestal node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NodeInfo {
    /// Node number, from 1 (paper numbering: shaft nodes left to right, then pedestals).
    pub number: usize,
    /// Shaft or pedestal.
    pub kind: crate::dofs::NodeKind,
    /// Axial position z (m); for a pedestal, the position of the bearing above it.
    pub z_m: f64,
    /// Optional label from the model file (e.g. "disk 2", "middle bearing").
    pub label: String,
}

/// A linear bearing or support as assembled, for reactions and reports.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BearingRecord {
    /// Name from the model file (or a generated one like "bearing 2").
    pub name: String,
    /// Inner node number (the shaft node, or the pedestal for a support to ground).
    pub node: usize,
    /// Inner end global indices (x, y); an absent direction is `None`.
    pub inner: (Option<usize>, Option<usize>),
    /// Outer end global indices (x, y); `None` = ground.
    pub outer: (Option<usize>, Option<usize>),
    /// Stiffness at zero speed [kxx, kxy, kyx, kyy] (N/m).
    pub k: [f64; 4],
    /// Damping at zero speed [cxx, cxy, cyx, cyy] (N·s/m).
    pub c: [f64; 4],
}

/// The assembled system.
#[derive(Clone, Debug)]
pub struct RotorSystem {
    /// DOF names and order.
    pub dofs: DofMap,
    /// Nodes, in number order.
    pub nodes: Vec<NodeInfo>,
    /// Linear bearings and supports (including tabulated ones at zero speed).
    pub bearings: Vec<BearingRecord>,
    /// Mass matrix M (kg, kg·m²), symmetric positive (semi)definite.
    pub m: Mat<f64>,
    /// Speed-independent damping C₀ (N·s/m).
    pub c: Mat<f64>,
    /// Speed-independent linear stiffness K₀ (N/m).
    pub k: Mat<f64>,
    /// Gyroscopic matrix G (skew-symmetric), multiplied by Ω.
    pub g: Mat<f64>,
    /// Bearings whose coefficients depend on speed.
    pub tabulated: Vec<TabulatedBearing>,
    /// Unbalance loads.
    pub unbalance: Vec<UnbalanceLoad>,
    /// Synchronous harmonic forces of fixed amplitude.
    pub harmonic: Vec<HarmonicLoad>,
    /// Constant gravity force vector (N); all zeros when gravity is off.
    pub gravity: Vec<f64>,
    /// Nonlinear elements.
    pub faults: Vec<FaultSpec>,
}
