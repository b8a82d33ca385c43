//! Static deflection under gravity: K_lin(0) u = F_g, and the bearing reactions.
//!
//! K is the linearised stiffness at rest (nonlinear supports by their tangent,
//! see `operators`). K is refused as singular when its reciprocal condition
//! σ_min/σ_max (from the singular values) is below [`STATIC_RCOND_MIN`]: a
//! free-free rotor has rigid-body modes with σ ≈ ε·σ_max. Each support transmits
//! F = k·(u_inner − u_outer), with k the 2×2 block [kxx kxy; kyx kyy]: that is
//! the force the shaft (or pedestal) exerts on the support, positive along +x, +y.
//! Under gravity in −y the supports to ground together carry the whole weight:
//! their forces sum to Σ F_g (a check the tests use).

use crate::error::LinearError;
use crate::operators;
use faer::linalg::solvers::Solve;
use faer::Mat;
use rotordyn_fe::{FaultSpec, Linearization, RotorSystem};
use serde::{Deserialize, Serialize};

/// Reciprocal condition number below which K is treated as singular.
pub const STATIC_RCOND_MIN: f64 = 1e-13;

/// Force carried by one support.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SupportReaction {
    /// Bearing name, or `looseness support at nodeN.y (closed, kf3)`.
    pub name: String,
    /// Inner node number.
    pub node: usize,
    /// True when the outer end is ground.
    pub to_ground: bool,
    /// Force transmitted along x (N).
    pub fx_n: f64,
    /// Force transmitted along y (N).
    pub fy_n: f64,
}

/// Result of [`static_deflection`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StaticResult {
    /// Linearisation of nonlinear supports.
    pub linearization: Linearization,
    /// DOF names, the order of `deflection`.
    pub dof_names: Vec<String>,
    /// Static displacement per DOF (m or rad).
    pub deflection: Vec<f64>,
    /// Reactions of the linear bearings and linearised looseness supports.
    pub reactions: Vec<SupportReaction>,
    /// Sum of the applied static force along x and y (N).
    pub total_load_n: [f64; 2],
    /// Reciprocal condition number of K.
    pub rcond: f64,
}

/// Static deflection under the system's gravity vector.
pub fn static_deflection(
    sys: &RotorSystem,
    lin: Linearization,
) -> Result<StaticResult, LinearError> {
    static_deflection_under(sys, lin, &sys.gravity)
}

/// Static deflection under an arbitrary constant force vector (N per DOF).
pub fn static_deflection_under(
    sys: &RotorSystem,
    lin: Linearization,
    force: &[f64],
) -> Result<StaticResult, LinearError> {
    let n = operators::validate(sys)?;
    if force.len() != n {
        return Err(LinearError::DimensionMismatch {
            what: "force".to_string(),
            expected: n,
            found: force.len().to_string(),
        });
    }
    if let Some(i) = force.iter().position(|f| !f.is_finite()) {
        return Err(LinearError::NonFinite {
            what: "force".to_string(),
            row: i,
            col: 0,
        });
    }
    let k = operators::stiffness(sys, 0.0, lin);
    let sv = k
        .singular_values()
        .map_err(|_| LinearError::SingularStiffness {
            rcond: f64::NAN,
            threshold: STATIC_RCOND_MIN,
        })?;
    let smax = sv.iter().copied().fold(0.0f64, f64::max);
    let smin = sv.iter().copied().fold(f64::INFINITY, f64::min);
    let rcond = if smax > 0.0 { smin / smax } else { 0.0 };
    if rcond.is_nan() || rcond < STATIC_RCOND_MIN {
        return Err(LinearError::SingularStiffness {
            rcond,
            threshold: STATIC_RCOND_MIN,
        });
    }
    let mut rhs = Mat::<f64>::zeros(n, 1);
    for (i, f) in force.iter().enumerate() {
        rhs[(i, 0)] = *f;
    }
    let u = k.partial_piv_lu().solve(&rhs);
    let deflection: Vec<f64> = (0..n).map(|i| u[(i, 0)]).collect();
    let at = |i: Option<usize>| i.and_then(|i| deflection.get(i).copied()).unwrap_or(0.0);

    let mut reactions = Vec::new();
    for b in &sys.bearings {
        let dx = at(b.inner.0) - at(b.outer.0);
        let dy = at(b.inner.1) - at(b.outer.1);
        reactions.push(SupportReaction {
            name: b.name.clone(),
            node: b.node,
            to_ground: b.outer.0.is_none() && b.outer.1.is_none(),
            fx_n: b.k[0] * dx + b.k[1] * dy,
            fy_n: b.k[2] * dx + b.k[3] * dy,
        });
    }
    for f in &sys.faults {
        if let FaultSpec::Looseness(l) = f {
            let (kt, label) = match lin {
                Linearization::Closed => (l.kf3, "closed, kf3"),
                Linearization::Open => (l.kf2, "open, kf2"),
            };
            let dof = sys.dofs.get(l.dof);
            let (fx, fy) = match dof.map(|d| d.dir) {
                Some(rotordyn_fe::Direction::X) => (kt * at(Some(l.dof)), 0.0),
                _ => (0.0, kt * at(Some(l.dof))),
            };
            reactions.push(SupportReaction {
                name: format!("looseness support at {} ({label})", sys.dofs.name(l.dof)),
                node: dof.map_or(0, |d| d.node),
                to_ground: true,
                fx_n: fx,
                fy_n: fy,
            });
        }
    }
    let mut total = [0.0; 2];
    for (i, f) in force.iter().enumerate() {
        match sys.dofs.get(i).map(|d| d.dir) {
            Some(rotordyn_fe::Direction::X) => total[0] += f,
            Some(rotordyn_fe::Direction::Y) => total[1] += f,
            _ => {}
        }
    }
    Ok(StaticResult {
        linearization: lin,
        dof_names: (0..n).map(|i| sys.dofs.name(i)).collect(),
        deflection,
        reactions,
        total_load_n: total,
        rcond,
    })
}
