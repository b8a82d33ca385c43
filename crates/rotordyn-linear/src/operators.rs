//! Access to the speed-dependent system operators K(Ω), C(Ω) with nonlinear supports
//! replaced by their tangent (MODEL.md §3), plus input validation.
//!
//! This is the single place where the linear analyses read `K` and `C` from a
//! [`RotorSystem`]: K_lin(Ω) = K₀ + K_tab(Ω) + Σ k_t e_d e_dᵀ, C(Ω) = C₀ + C_tab(Ω)
//! (computed by `rotordyn-fe`), where K_tab, C_tab interpolate the tabulated
//! bearings linearly in Ω (held constant outside the table) and k_t is the
//! looseness-support tangent: kf3 for
//! [`Linearization::Closed`] (pedestal on its foundation), kf2 for
//! [`Linearization::Open`]. A rub contact with clearance contributes nothing.

use crate::error::LinearError;
use faer::Mat;
use rotordyn_fe::{FaultSpec, Linearization, RotorSystem};

/// Linearised stiffness K_lin(Ω) (N/m), from [`RotorSystem::k_linearized`].
/// Callers must have run [`validate`] (indices in range).
pub(crate) fn stiffness(sys: &RotorSystem, omega: f64, lin: Linearization) -> Mat<f64> {
    sys.k_linearized(omega, lin)
}

/// Damping C(Ω) (N·s/m) without the gyroscopic part, from [`RotorSystem::c_at`].
pub(crate) fn damping(sys: &RotorSystem, omega: f64) -> Mat<f64> {
    sys.c_at(omega)
}

/// Checks sizes, finiteness and every DOF index the system refers to, so that the
/// analyses can index without panicking.
pub(crate) fn validate(sys: &RotorSystem) -> Result<usize, LinearError> {
    let n = sys.dofs.len();
    if n == 0 {
        return Err(LinearError::EmptySystem);
    }
    for (name, m) in [("M", &sys.m), ("C", &sys.c), ("K", &sys.k), ("G", &sys.g)] {
        if m.nrows() != n || m.ncols() != n {
            return Err(LinearError::DimensionMismatch {
                what: name.to_string(),
                expected: n,
                found: format!("{}x{}", m.nrows(), m.ncols()),
            });
        }
        for j in 0..n {
            for i in 0..n {
                if !m[(i, j)].is_finite() {
                    return Err(LinearError::NonFinite {
                        what: name.to_string(),
                        row: i,
                        col: j,
                    });
                }
            }
        }
    }
    if sys.gravity.len() != n {
        return Err(LinearError::DimensionMismatch {
            what: "gravity".to_string(),
            expected: n,
            found: sys.gravity.len().to_string(),
        });
    }
    let check = |what: &str, idx: usize| -> Result<(), LinearError> {
        if idx < n {
            Ok(())
        } else {
            Err(LinearError::DofOutOfRange {
                what: what.to_string(),
                index: idx,
                ndof: n,
            })
        }
    };
    for u in &sys.unbalance {
        check("unbalance", u.dof_x)?;
        check("unbalance", u.dof_y)?;
    }
    for u in &sys.unbalance {
        finite("unbalance", [u.magnitude_kg_m, u.phase_rad])?;
    }
    for h in &sys.harmonic {
        check("harmonic force", h.dof)?;
        finite("harmonic force", [h.amplitude_n, h.phase_rad])?;
    }
    for tb in &sys.tabulated {
        finite(
            "tabulated bearing table",
            tb.speeds_rad_s
                .iter()
                .copied()
                .chain(tb.k.iter().flatten().copied())
                .chain(tb.c.iter().flatten().copied()),
        )?;
        check("tabulated bearing", tb.dof_x)?;
        check("tabulated bearing", tb.dof_y)?;
        if let Some((a, b)) = tb.outer {
            check("tabulated bearing", a)?;
            check("tabulated bearing", b)?;
        }
    }
    for f in &sys.faults {
        match f {
            FaultSpec::Looseness(l) => {
                check("looseness support", l.dof)?;
                finite("looseness support", [l.kf2, l.kf3])?;
            }
            FaultSpec::Rub(r) => {
                check("rub contact", r.dof_x)?;
                check("rub contact", r.dof_y)?;
            }
        }
    }
    for b in &sys.bearings {
        finite(&format!("bearing '{}' stiffness", b.name), b.k)?;
        for idx in [b.inner.0, b.inner.1, b.outer.0, b.outer.1]
            .into_iter()
            .flatten()
        {
            check(&format!("bearing '{}'", b.name), idx)?;
        }
    }
    Ok(n)
}

/// Fails with [`LinearError::NonFinite`] at the first NaN or infinite value.
fn finite(what: &str, vals: impl IntoIterator<Item = f64>) -> Result<(), LinearError> {
    match vals.into_iter().position(|v| !v.is_finite()) {
        None => Ok(()),
        Some(i) => Err(LinearError::NonFinite {
            what: what.to_string(),
            row: i,
            col: 0,
        }),
    }
}

/// Checks that a speed is finite.
pub(crate) fn check_speed(field: &str, omega: f64) -> Result<(), LinearError> {
    if omega.is_finite() {
        Ok(())
    } else {
        Err(LinearError::param(field, omega, "a finite speed in rad/s"))
    }
}

/// The same system with every damping term removed (C₀ = 0, tabulated damping = 0,
/// bearing records' damping = 0); the gyroscopic matrix is kept. Used for the
/// undamped critical speeds (the classical "undamped critical speed map").
pub fn undamped(sys: &RotorSystem) -> RotorSystem {
    let mut out = sys.clone();
    out.c = Mat::zeros(sys.c.nrows(), sys.c.ncols());
    for tb in &mut out.tabulated {
        for row in &mut tb.c {
            *row = [0.0; 4];
        }
    }
    for b in &mut out.bearings {
        b.c = [0.0; 4];
    }
    out
}
