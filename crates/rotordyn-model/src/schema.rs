//! The model file schema: plain serde data mirroring the TOML file one to one.
//!
//! Units are SI (m, kg, N, s, Pa) except where a field name says otherwise
//! (`speed_rpm`, `phase_deg`). Every table rejects unknown keys. The meaning of
//! each key, its default and its allowed range are documented on the fields
//! below and in `docs/model-file.md`; the checks themselves live in
//! [`crate::validate`].
//!
//! Axial positions: every item that sits on the shaft (disk, point mass,
//! bearing, unbalance, rub) is placed either by `z` (m from the left end of the
//! shaft) or by `node` (shaft node number, from 1 at the left end, after the
//! sections have been subdivided into elements). Exactly one of the two must
//! be given, and `z` must coincide with a node.

use serde::{Deserialize, Serialize};

fn is_zero(x: &f64) -> bool {
    *x == 0.0
}
fn is_true(b: &bool) -> bool {
    *b
}

fn default_true() -> bool {
    true
}
fn default_g() -> f64 {
    9.80665
}
fn default_one() -> usize {
    1
}
fn default_directions() -> Vec<PedestalDirection> {
    vec![PedestalDirection::Y]
}

/// A complete rotor-bearing model (one model file).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Model {
    /// Free-text title.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub title: String,
    /// How linear analyses treat looseness supports (MODEL.md §3):
    /// `closed` (tangent kf3, default) or `open` (tangent kf2).
    #[serde(default)]
    pub linearization: LinearizationChoice,
    /// Operating point.
    pub operating: Operating,
    /// Gravity (off by default; acts along −y).
    #[serde(default)]
    pub gravity: Gravity,
    /// Materials, referenced by name (at least one with a `[shaft]`; a
    /// lumped rotor needs none unless a disk uses the geometry form).
    #[serde(default)]
    pub materials: Vec<Material>,
    /// The shaft: sections from left to right. Absent: the rotor is lumped
    /// (its nodes are the disks, see [`crate::lumped`]); an absent shaft is
    /// left out of the canonical form, so models with a shaft serialise as
    /// before.
    #[serde(default, skip_serializing_if = "Shaft::is_absent")]
    pub shaft: Shaft,
    /// Rigid disks.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub disks: Vec<Disk>,
    /// Point masses (e.g. journal masses m1, m3, m5); none by default.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub point_masses: Vec<PointMass>,
    /// Linear bearings (constant or tabulated against speed).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub bearings: Vec<Bearing>,
    /// Pedestals: support masses with their own DOFs under bearings.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub pedestals: Vec<Pedestal>,
    /// Springs between two nodes of a lumped rotor (no `[shaft]` only).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub couplings: Vec<Coupling>,
    /// Unbalances at arbitrary shaft nodes (in addition to the disks' own).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unbalance: Vec<Unbalance>,
    /// Synchronous harmonic forces of given amplitude (not U·Ω²) on a shaft
    /// node's x or y DOF; none by default (see [`crate::harmonic`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub harmonic_forces: Vec<crate::harmonic::HarmonicForce>,
    /// Nonlinear faults (rub contacts). Looseness is a pedestal support law.
    #[serde(default, skip_serializing_if = "Faults::is_empty")]
    pub faults: Faults,
    /// Settings of the transient solver.
    #[serde(default)]
    pub integrator: Integrator,
    /// Output selection.
    #[serde(default)]
    pub output: Output,
}

/// Looseness linearisation state for linear analyses (MODEL.md §3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum LinearizationChoice {
    /// Pedestal resting on its foundation: tangent kf3 (default).
    #[default]
    Closed,
    /// Pedestal lifted inside the gap: tangent kf2.
    Open,
}

/// Operating point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Operating {
    /// Spin speed (rpm), ≥ 0. Ω = speed_rpm·2π/60 rad/s, positive from x to y.
    pub speed_rpm: f64,
}

/// Gravity along −y (y is vertical, up).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Gravity {
    /// Gravity on/off (default off: the paper's equations have none).
    #[serde(default)]
    pub enabled: bool,
    /// Gravitational acceleration g (m/s²), > 0; default 9.80665.
    #[serde(default = "default_g")]
    pub g: f64,
}

impl Default for Gravity {
    fn default() -> Self {
        Gravity {
            enabled: false,
            g: default_g(),
        }
    }
}

/// An isotropic linear-elastic material.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Material {
    /// Name used by `material = "..."` references.
    pub name: String,
    /// Young's modulus E (Pa), > 0.
    #[serde(rename = "E")]
    pub e: f64,
    /// Density ρ (kg/m³), > 0.
    pub rho: f64,
    /// Poisson's ratio ν, 0 < ν < 0.5. Give `nu` or `G` (or both, consistently).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu: Option<f64>,
    /// Shear modulus G (Pa), > 0. If only `G` is given, ν = E/(2G) − 1.
    #[serde(rename = "G", default, skip_serializing_if = "Option::is_none")]
    pub g: Option<f64>,
}

/// Beam theory of the shaft elements.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ElementTheory {
    /// Shear deformation and rotary inertia (default).
    #[default]
    Timoshenko,
    /// Rotary inertia, no shear deformation.
    Rayleigh,
    /// Neither shear deformation nor rotary inertia.
    EulerBernoulli,
}

/// Named shear-coefficient formulas for circular (solid or hollow) sections.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ShearFormula {
    /// Cowper (1966): solid κ = 6(1+ν)/(7+6ν); hollow with m = d_i/d_o:
    /// κ = 6(1+ν)(1+m²)² / ((7+6ν)(1+m²)² + (20+12ν)m²). ROSS's choice (default).
    #[default]
    Cowper,
    /// Hutchinson (2001): solid κ = 6(1+ν)²/(7+12ν+4ν²); hollow
    /// κ = 6(a²+b²)²(1+ν)² / (7a⁴+34a²b²+7b⁴ + ν(12a⁴+48a²b²+12b⁴) + ν²(4a⁴+16a²b²+4b⁴)).
    /// (The hollow form as commonly tabulated; only the solid limit is
    /// checked against an independent value in this crate's tests.)
    Hutchinson,
}

/// Shear coefficient κ: a named formula or a number in (0, 1].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ShearCoefficient {
    /// `"cowper"` or `"hutchinson"`.
    Formula(ShearFormula),
    /// A fixed value for every section.
    Value(f64),
}

impl Default for ShearCoefficient {
    fn default() -> Self {
        ShearCoefficient::Formula(ShearFormula::Cowper)
    }
}

/// The shaft: sections from left (z = 0) to right.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shaft {
    /// Default material of the sections.
    pub material: String,
    /// Element theory (default `timoshenko`).
    #[serde(default)]
    pub theory: ElementTheory,
    /// Shear coefficient (default `cowper`); used by `timoshenko` only.
    #[serde(default)]
    pub shear_coefficient: ShearCoefficient,
    /// Shaft gyroscopic terms (polar inertia 2ρI per unit length, i.e. twice
    /// the rotary inertia's ρI); default on. Without an explicit
    /// [`rotary_inertia`](Self::rotary_inertia) they apply only when the theory
    /// has rotary inertia (so `euler-bernoulli` alone has none); with it the
    /// two switches are independent, as ROSS's `rotary_inertia` and
    /// `gyroscopic`. Disks always carry their polar inertia.
    #[serde(default = "default_true")]
    pub gyroscopic: bool,
    /// Shaft rotary inertia ρI per unit length in M (default: from `theory`,
    /// on for `timoshenko` and `rayleigh`, off for `euler-bernoulli`). Giving
    /// it explicitly makes `gyroscopic` independent of it: ROSS's
    /// `rotary_inertia=False, gyroscopic=True` is `theory = "euler-bernoulli"`,
    /// `rotary_inertia = false`, `gyroscopic = true`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rotary_inertia: Option<bool>,
    /// Sections (stations are their boundaries), ≥ 1.
    pub sections: Vec<Section>,
}

impl Default for Shaft {
    /// The absent shaft of a lumped rotor: no material, no sections.
    fn default() -> Self {
        Shaft {
            material: String::new(),
            theory: ElementTheory::default(),
            shear_coefficient: ShearCoefficient::default(),
            gyroscopic: true,
            rotary_inertia: None,
            sections: Vec::new(),
        }
    }
}

impl Shaft {
    /// True for the absent shaft of a lumped rotor (no `[shaft]` table).
    pub fn is_absent(&self) -> bool {
        *self == Shaft::default()
    }

    /// Whether the shaft elements carry rotary inertia ρI in M.
    pub fn has_rotary_inertia(&self) -> bool {
        self.rotary_inertia
            .unwrap_or(self.theory != ElementTheory::EulerBernoulli)
    }

    /// Whether the shaft elements carry gyroscopic terms (2ρI per length).
    pub fn has_gyroscopic(&self) -> bool {
        self.gyroscopic && (self.has_rotary_inertia() || self.rotary_inertia.is_some())
    }
}

/// A uniform, possibly hollow, shaft section subdivided into equal elements.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Section {
    /// Length (m), > 0.
    pub length: f64,
    /// Outer diameter (m), > 0.
    pub outer_diameter: f64,
    /// Inner diameter (m), 0 ≤ d_i < d_o (default 0: solid).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub inner_diameter: f64,
    /// Number of equal elements, ≥ 1 (default 1).
    #[serde(default = "default_one")]
    pub elements: usize,
    /// Material (default: the shaft's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
}

/// A rigid disk: by geometry (`width`, `bore`, `outer_diameter`, `material`)
/// or by inertia (`m`, `Id`, `Ip`).
///
/// Geometry: m = ρπ(D²−d²)w/4, Ip = m(D²+d²)/8, Id = Ip/2 + m·w²/12 (ROSS).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Disk {
    /// Label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Axial position (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// Shaft node number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Material (geometry form; default: the shaft's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub material: Option<String>,
    /// Axial width w (m), > 0 (geometry form).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub width: Option<f64>,
    /// Bore diameter d (m), 0 ≤ d < D (geometry form).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bore: Option<f64>,
    /// Outer diameter D (m), > 0. Required by the geometry form; optional in
    /// the inertia form (gives the default rub contact radius).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub outer_diameter: Option<f64>,
    /// Mass (kg), > 0 (inertia form).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub m: Option<f64>,
    /// Diametral moment of inertia (kg·m²), ≥ 0 (inertia form).
    #[serde(rename = "Id", default, skip_serializing_if = "Option::is_none")]
    pub id: Option<f64>,
    /// Polar moment of inertia (kg·m²), ≥ 0 (inertia form).
    #[serde(rename = "Ip", default, skip_serializing_if = "Option::is_none")]
    pub ip: Option<f64>,
    /// Unbalance U = m·e (kg·m), ≥ 0 (default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub unbalance: f64,
    /// Unbalance phase φ (degrees) (default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub unbalance_phase_deg: f64,
}

/// A point mass on the two lateral DOFs of a shaft node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMass {
    /// Label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Axial position (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// Shaft node number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Mass (kg), ≥ 0.
    pub m: f64,
}

/// A bearing coefficient: one value, or one value per table speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Coefficient {
    /// Constant value.
    Value(f64),
    /// One value per entry of `speeds_rpm`.
    Table(Vec<f64>),
}

/// A linear bearing between a shaft node and ground or a pedestal.
///
/// Force on the shaft: f = −K (q_shaft − q_outer) − C (q̇_shaft − q̇_outer),
/// K = [[kxx, kxy], [kyx, kyy]]. `k`/`c` are isotropic shorthands
/// (kxx = kyy = k); cross terms default to 0. With `speeds_rpm` the bearing
/// is tabulated: every coefficient may be a list of the same length,
/// interpolated linearly in speed and held constant outside the table.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Bearing {
    /// Label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Axial position (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// Shaft node number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Isotropic stiffness (N/m), ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k: Option<Coefficient>,
    /// Isotropic damping (N·s/m), ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub c: Option<Coefficient>,
    /// Direct stiffness xx (N/m), ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kxx: Option<Coefficient>,
    /// Direct stiffness yy (N/m), ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kyy: Option<Coefficient>,
    /// Cross stiffness xy (N/m), any sign.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kxy: Option<Coefficient>,
    /// Cross stiffness yx (N/m), any sign.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kyx: Option<Coefficient>,
    /// Direct damping xx (N·s/m), ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cxx: Option<Coefficient>,
    /// Direct damping yy (N·s/m), ≥ 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cyy: Option<Coefficient>,
    /// Cross damping xy (N·s/m), any sign.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cxy: Option<Coefficient>,
    /// Cross damping yx (N·s/m), any sign.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cyx: Option<Coefficient>,
    /// Table speeds (rpm), ≥ 0 and strictly increasing; makes the bearing tabulated.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub speeds_rpm: Option<Vec<f64>>,
    /// Name of the pedestal the bearing's outer ring sits on (default: ground).
    /// Directions the pedestal lacks connect to ground.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pedestal: Option<String>,
}

/// An isotropic translational spring (and damper) between two nodes of a
/// lumped rotor: f_a = −k (q_a − q_b) − c (q̇_a − q̇_b) on x and y.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Coupling {
    /// Label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// The two node numbers it connects (distinct, 1 ≤ node ≤ number of disks).
    pub nodes: [usize; 2],
    /// Stiffness (N/m), > 0.
    pub k: f64,
    /// Damping (N·s/m), ≥ 0 (default 0).
    #[serde(default, skip_serializing_if = "is_zero")]
    pub c: f64,
}

/// A lateral direction of a pedestal DOF.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PedestalDirection {
    /// Horizontal.
    X,
    /// Vertical.
    Y,
}

/// A pedestal: a support mass with its own DOFs, between bearing(s) and ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Pedestal {
    /// Name, referenced by `bearings[].pedestal`.
    pub name: String,
    /// DOFs of the pedestal node: `["y"]` (default), `["x"]` or `["x", "y"]`.
    #[serde(default = "default_directions")]
    pub directions: Vec<PedestalDirection>,
    /// Mass (kg), > 0.
    pub mass: f64,
    /// Linear damping to ground c_f (N·s/m), ≥ 0, on every pedestal DOF (default 0).
    #[serde(default)]
    pub c_f: f64,
    /// Support law to ground.
    pub support: Support,
}

/// Support law of a pedestal to ground.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "law", rename_all = "kebab-case", deny_unknown_fields)]
pub enum Support {
    /// Linear spring k (N/m), > 0, on every pedestal DOF.
    Linear {
        /// Stiffness (N/m).
        k: f64,
    },
    /// The pedestal does not move: it has no DOFs, its bearings act to
    /// ground (its `mass` and `c_f` are not used). The ROSS models' middle
    /// bearing.
    Rigid,
    /// Piecewise-linear looseness support (paper Eq. 1/2, MODEL.md §3) on one
    /// direction; the other pedestal direction (if any) rests on `k_other`.
    Looseness {
        /// `two-piece` (Eq. 2, default) or `three-piece` (Eq. 1).
        #[serde(default)]
        pieces: Pieces,
        /// `continuous` (default) or `secant` (paper-literal F = −k_f(y)·y).
        #[serde(default)]
        form: Form,
        /// Gap δ (m), > 0.
        gap: f64,
        /// Loose-bolt stiffness kf1 (N/m), ≥ 0; default kf3 − kf2 (three-piece only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        kf1: Option<f64>,
        /// Bolt stiffness kf2 (N/m), > 0.
        kf2: f64,
        /// Foundation stiffness kf3 (N/m), > 0.
        kf3: f64,
        /// Direction of the loose support (default `y`).
        #[serde(default = "default_y")]
        direction: PedestalDirection,
        /// Linear stiffness (N/m) of the other direction when the pedestal
        /// has both; default kf3.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        k_other: Option<f64>,
        /// `false` switches the looseness off: the bolts hold, the pedestal
        /// rests on its foundation, a linear spring kf3 in the loose direction
        /// (the `closed` linearisation). Default `true`.
        #[serde(default = "default_true", skip_serializing_if = "is_true")]
        enabled: bool,
    },
}

fn default_y() -> PedestalDirection {
    PedestalDirection::Y
}

/// Looseness law pieces.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Pieces {
    /// Eq. 2: kf2 on [0, δ], kf3 elsewhere.
    #[default]
    TwoPiece,
    /// Eq. 1: kf1 + kf2 above δ, kf2 on [0, δ], kf3 below 0.
    ThreePiece,
}

/// Looseness force form (MODEL.md §3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Form {
    /// Continuous piecewise-linear force with slope k_f(y) on each piece.
    #[default]
    Continuous,
    /// F = −k_f(y)·y, jumps at y = δ.
    Secant,
}

/// An unbalance at a shaft node: F_x = U Ω² cos(Ωt + φ), F_y = U Ω² sin(Ωt + φ).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Unbalance {
    /// Axial position (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// Shaft node number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Magnitude U = m·e (kg·m), ≥ 0.
    pub magnitude: f64,
    /// Phase φ (degrees), default 0.
    #[serde(default)]
    pub phase_deg: f64,
}

/// Nonlinear faults.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Faults {
    /// Rotor–stator rub contacts.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub rub: Vec<Rub>,
}

impl Faults {
    /// True when no fault is listed.
    pub fn is_empty(&self) -> bool {
        self.rub.is_empty()
    }
}

impl Model {
    /// The same model with every fault switched off: each rub `enabled =
    /// false`, each looseness support `enabled = false` (pedestal on its
    /// foundation, kf3). The linear rotor-bearing-pedestal system is kept.
    pub fn without_faults(&self) -> Model {
        let mut m = self.clone();
        for r in &mut m.faults.rub {
            r.enabled = false;
        }
        for p in &mut m.pedestals {
            if let Support::Looseness { enabled, .. } = &mut p.support {
                *enabled = false;
            }
        }
        m
    }
}

/// Normal contact law of a rub.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum NormalKind {
    /// F_n = k_r·δr (default).
    #[default]
    Linear,
    /// F_n = (δr/a)^{3/2} (paper Eq. 3).
    Hertz,
}

/// Which of the paper's formulas gives the Hertz structure constant `a`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum HertzFormula {
    /// Eq. 4: a = 0.8·∛(9/16·S²·(1/ρ1 − 1/ρ2)), S = (1−ν1²)/E1 + (1−ν2²)/E2.
    Eq4,
    /// Eq. 5: a = 0.8·∛(9/16·S²·c/ρ1²) (clearance c ≪ ρ1).
    Eq5,
}

/// Friction law of a rub.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum FrictionKind {
    /// Friction opposes the actual slip velocity Ω·R + whirl tangential velocity (default).
    #[default]
    Slip,
    /// Paper Eq. 8 literal: fixed sign (spin assumed to dominate).
    Eq8,
}

/// A rotor–stator rub contact at a shaft node.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rub {
    /// Label.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    /// Axial position (m).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub z: Option<f64>,
    /// Shaft node number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<usize>,
    /// Radial clearance c (m), > 0.
    pub clearance: f64,
    /// Normal law: `linear` (default) or `hertz`.
    #[serde(default)]
    pub normal: NormalKind,
    /// Linear contact stiffness k_r (N/m), > 0 (`linear`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_r: Option<f64>,
    /// Hertz structure constant a (m), > 0 (`hertz`, given directly).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub a: Option<f64>,
    /// Hertz: compute `a` from the materials by `eq4` or `eq5`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hertz_formula: Option<HertzFormula>,
    /// Rotor Young's modulus E1 (Pa), > 0.
    #[serde(rename = "E1", default, skip_serializing_if = "Option::is_none")]
    pub e1: Option<f64>,
    /// Rotor Poisson's ratio ν1, 0 < ν1 < 0.5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu1: Option<f64>,
    /// Stator Young's modulus E2 (Pa), > 0.
    #[serde(rename = "E2", default, skip_serializing_if = "Option::is_none")]
    pub e2: Option<f64>,
    /// Stator Poisson's ratio ν2, 0 < ν2 < 0.5.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub nu2: Option<f64>,
    /// Rotor curvature radius ρ1 (m), > 0 (default: the contact radius).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rho1: Option<f64>,
    /// Stator curvature radius ρ2 (m), > ρ1 (Eq. 4 only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rho2: Option<f64>,
    /// Friction coefficient f, ≥ 0 (default 0).
    #[serde(default)]
    pub friction_coefficient: f64,
    /// Friction law: `slip` (default) or `eq8`.
    #[serde(default)]
    pub friction: FrictionKind,
    /// Regularisation velocity of the `slip` law (m/s), ≥ 0; 0 = exact Coulomb sign.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub v_reg: f64,
    /// Contact radius R (m), > 0; default: outer radius of the disk at that node.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub contact_radius: Option<f64>,
    /// `false` leaves the contact out of the assembled system (no force, no
    /// node label); its fields are still validated. Default `true`.
    #[serde(default = "default_true", skip_serializing_if = "is_true")]
    pub enabled: bool,
}

/// Time-integration scheme.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Scheme {
    /// Newmark-β (default average acceleration γ = ½, β = ¼).
    #[default]
    Newmark,
    /// Hilber–Hughes–Taylor α (−⅓ ≤ α ≤ 0); γ = ½ − α, β = (1 − α)²/4 unless given.
    Hht,
}

/// Initial state of a transient run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Start {
    /// Zero displacement and velocity (default).
    #[default]
    Rest,
    /// The linear steady unbalance response (faults ignored).
    LinearSteady,
    /// A given state: `start_values` (named DOFs, the others at rest) or
    /// `start_file` (the `end_state.json` of an earlier run); exactly one
    /// of the two (see [`crate::start`]).
    State,
}

/// Settings of the transient solver (types and validation only).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Integrator {
    /// `newmark` (default) or `hht`.
    #[serde(default)]
    pub scheme: Scheme,
    /// Newmark γ; default ½ (Newmark) or ½ − α (HHT). Range [½, 1].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma: Option<f64>,
    /// Newmark β; default ¼ (Newmark) or (1 − α)²/4 (HHT). Range (0, ½].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub beta: Option<f64>,
    /// HHT α in [−⅓, 0] (default 0; must be 0 for `newmark`).
    #[serde(default)]
    pub alpha: f64,
    /// Time steps per revolution, ≥ 1 (default 1024).
    #[serde(default = "default_steps")]
    pub steps_per_rev: usize,
    /// Revolutions simulated, ≥ 1 (default 200).
    #[serde(default = "default_revs")]
    pub revs: usize,
    /// Revolutions discarded as transient, < revs (default 100).
    #[serde(default = "default_discard")]
    pub discard_revs: usize,
    /// Newton relative residual tolerance, > 0 (default 1e-10).
    #[serde(default = "default_tol")]
    pub tol_residual: f64,
    /// Newton relative increment tolerance, > 0 (default 1e-10).
    #[serde(default = "default_tol")]
    pub tol_increment: f64,
    /// Newton iteration limit per step, ≥ 1 (default 50).
    #[serde(default = "default_iter")]
    pub max_iterations: usize,
    /// Locate force-law switching events inside a step (default on).
    #[serde(default = "default_true")]
    pub event_location: bool,
    /// Initial state: `rest` (default), `linear-steady` or `state`.
    #[serde(default)]
    pub start: Start,
    /// Resting-capture threshold κ of the Newmark integrator (in steps,
    /// `TransientSettings::rest_capture`), in [0, 1e6]; 0 never rests.
    /// Absent: the library default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rest_capture: Option<f64>,
    /// With `start = "state"`: the state file of an earlier run
    /// (`end_state.json`), relative to the model file's folder.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_file: Option<crate::start::StateFile>,
    /// With `start = "state"`: displacement and velocity `[q, v]` (SI: m and
    /// m/s, or rad and rad/s for `rx`/`ry`) of named DOFs (`"node3.x"`),
    /// every other DOF at rest; the run starts at t = 0.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub start_values: Option<std::collections::BTreeMap<String, [f64; 2]>>,
}

fn default_steps() -> usize {
    1024
}
fn default_revs() -> usize {
    200
}
fn default_discard() -> usize {
    100
}
fn default_tol() -> f64 {
    1e-10
}
fn default_iter() -> usize {
    50
}

impl Default for Integrator {
    fn default() -> Self {
        Integrator {
            scheme: Scheme::Newmark,
            gamma: None,
            beta: None,
            alpha: 0.0,
            steps_per_rev: default_steps(),
            revs: default_revs(),
            discard_revs: default_discard(),
            tol_residual: default_tol(),
            tol_increment: default_tol(),
            max_iterations: default_iter(),
            event_location: true,
            start: Start::Rest,
            rest_capture: None,
            start_file: None,
            start_values: None,
        }
    }
}

impl Integrator {
    /// Effective γ: as given, else ½ (Newmark) or ½ − α (HHT).
    pub fn gamma(&self) -> f64 {
        self.gamma.unwrap_or(match self.scheme {
            Scheme::Newmark => 0.5,
            Scheme::Hht => 0.5 - self.alpha,
        })
    }

    /// Effective β: as given, else ¼ (Newmark) or (1 − α)²/4 (HHT).
    pub fn beta(&self) -> f64 {
        self.beta.unwrap_or(match self.scheme {
            Scheme::Newmark => 0.25,
            Scheme::Hht => (1.0 - self.alpha).powi(2) / 4.0,
        })
    }
}

/// Output selection.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    /// DOFs to record, named `node<N>.<x|y|rx|ry>` (e.g. `node4.y`, `node6.y`).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub probes: Vec<String>,
}
