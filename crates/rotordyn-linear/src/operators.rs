//! Access to the speed-dependent system operators K(Ω), C(Ω) with nonlinear supports
//! replaced by their tangent (MODEL.md §3), plus input validation.
//!
//! This is the single place where the linear analyses read `K` and `C` from a
//! [`RotorSystem`]: K_lin(Ω) = K₀ + K_tab(Ω) + Σ k_t e_d e_dᵀ, C(Ω) = C₀ + C_tab(Ω),
//! where K_tab, C_tab interpolate the tabulated bearings linearly in Ω (held
//! constant outside the table) and k_t is the looseness-support tangent: kf3 for
//! [`Linearization::Closed`] (pedestal on its foundation), kf2 for
//! [`Linearization::Open`]. A rub contact with clearance contributes nothing.

use crate::error::LinearError;
use faer::Mat;
use rotordyn_fe::{FaultSpec, Linearization, RotorSystem, TabulatedBearing};

/// Linearised stiffness K(Ω) (N/m).
pub(crate) fn stiffness(sys: &RotorSystem, omega: f64, lin: Linearization) -> Mat<f64> {
    let mut k = sys.k.clone();
    for tb in &sys.tabulated {
        let coeffs = interpolate(tb, omega, &tb.k);
        add_bearing(&mut k, tb, coeffs);
    }
    for f in &sys.faults {
        if let FaultSpec::Looseness(l) = f {
            let kt = match lin {
                Linearization::Closed => l.kf3,
                Linearization::Open => l.kf2,
            };
            k[(l.dof, l.dof)] += kt;
        }
    }
    k
}

/// Damping C(Ω) (N·s/m), without the gyroscopic part.
pub(crate) fn damping(sys: &RotorSystem, omega: f64) -> Mat<f64> {
    let mut c = sys.c.clone();
    for tb in &sys.tabulated {
        let coeffs = interpolate(tb, omega, &tb.c);
        add_bearing(&mut c, tb, coeffs);
    }
    c
}

/// Linear interpolation of a coefficient table at |Ω|, constant outside the table.
fn interpolate(tb: &TabulatedBearing, omega: f64, table: &[[f64; 4]]) -> [f64; 4] {
    let s = &tb.speeds_rad_s;
    let n = s.len().min(table.len());
    if n == 0 {
        return [0.0; 4];
    }
    let w = omega.abs();
    if n == 1 || w <= s[0] {
        return table[0];
    }
    if w >= s[n - 1] {
        return table[n - 1];
    }
    let mut i = 0;
    while i + 2 < n && s[i + 1] < w {
        i += 1;
    }
    let span = s[i + 1] - s[i];
    let t = if span > 0.0 { (w - s[i]) / span } else { 0.0 };
    let mut out = [0.0; 4];
    for (j, o) in out.iter_mut().enumerate() {
        *o = table[i][j] + t * (table[i + 1][j] - table[i][j]);
    }
    out
}

/// Adds a 2×2 bearing block [kxx kxy; kyx kyy] between inner and outer ends.
fn add_bearing(mat: &mut Mat<f64>, tb: &TabulatedBearing, c: [f64; 4]) {
    let inner = [tb.dof_x, tb.dof_y];
    let blk = [[c[0], c[1]], [c[2], c[3]]];
    for a in 0..2 {
        for b in 0..2 {
            mat[(inner[a], inner[b])] += blk[a][b];
        }
    }
    if let Some((ox, oy)) = tb.outer {
        let outer = [ox, oy];
        for a in 0..2 {
            for b in 0..2 {
                mat[(outer[a], outer[b])] += blk[a][b];
                mat[(inner[a], outer[b])] -= blk[a][b];
                mat[(outer[a], inner[b])] -= blk[a][b];
            }
        }
    }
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
    for tb in &sys.tabulated {
        check("tabulated bearing", tb.dof_x)?;
        check("tabulated bearing", tb.dof_y)?;
        if let Some((a, b)) = tb.outer {
            check("tabulated bearing", a)?;
            check("tabulated bearing", b)?;
        }
    }
    for f in &sys.faults {
        match f {
            FaultSpec::Looseness(l) => check("looseness support", l.dof)?,
            FaultSpec::Rub(r) => {
                check("rub contact", r.dof_x)?;
                check("rub contact", r.dof_y)?;
            }
        }
    }
    for b in &sys.bearings {
        for idx in [b.inner.0, b.inner.1, b.outer.0, b.outer.1]
            .into_iter()
            .flatten()
        {
            check(&format!("bearing '{}'", b.name), idx)?;
        }
    }
    Ok(n)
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
