//! Speed-dependent and linearised matrices of a [`RotorSystem`].
//!
//! - `K(Ω) = K₀ + Σ K_tab(Ω)`, `C(Ω) = C₀ + Σ C_tab(Ω)`: tabulated bearings
//!   interpolated linearly in Ω between table speeds, held constant outside.
//! - `K_lin(Ω) = K(Ω) + Σ k_t e_d e_dᵀ` over looseness supports, with the
//!   tangent k_t = kf3 (`closed`, pedestal on its foundation, y < 0) or
//!   kf2 (`open`, pedestal inside the gap, 0 ≤ y ≤ δ). Rub contacts with a
//!   clearance contribute nothing (MODEL.md §3).

use crate::assemble::add_connection;
use crate::system::*;
use faer::Mat;

/// Optional (x, y) global DOF indices of one end of a connection.
type DofPair = (Option<usize>, Option<usize>);
use rotordyn_model::{LinearizationChoice, Model};

/// Linear interpolation of a table of 2×2 coefficients at `omega` (rad/s).
pub fn interpolate(speeds: &[f64], table: &[[f64; 4]], omega: f64) -> [f64; 4] {
    let n = speeds.len().min(table.len());
    if n == 0 {
        return [0.0; 4];
    }
    if n == 1 || omega <= speeds[0] {
        return table[0];
    }
    if omega >= speeds[n - 1] {
        return table[n - 1];
    }
    let j = speeds[..n].partition_point(|&s| s <= omega).clamp(1, n - 1);
    let (s0, s1) = (speeds[j - 1], speeds[j]);
    let t = (omega - s0) / (s1 - s0);
    let mut out = [0.0; 4];
    for (i, o) in out.iter_mut().enumerate() {
        *o = table[j - 1][i] + t * (table[j][i] - table[j - 1][i]);
    }
    out
}

impl TabulatedBearing {
    /// Stiffness `[kxx, kxy, kyx, kyy]` (N/m) at `omega` (rad/s).
    pub fn k_at(&self, omega: f64) -> [f64; 4] {
        interpolate(&self.speeds_rad_s, &self.k, omega)
    }

    /// Damping `[cxx, cxy, cyx, cyy]` (N·s/m) at `omega` (rad/s).
    pub fn c_at(&self, omega: f64) -> [f64; 4] {
        interpolate(&self.speeds_rad_s, &self.c, omega)
    }

    fn ends(&self) -> (DofPair, DofPair) {
        let outer = match self.outer {
            Some((x, y)) => (Some(x), Some(y)),
            None => (None, None),
        };
        ((Some(self.dof_x), Some(self.dof_y)), outer)
    }
}

impl From<LinearizationChoice> for Linearization {
    fn from(c: LinearizationChoice) -> Self {
        match c {
            LinearizationChoice::Closed => Linearization::Closed,
            LinearizationChoice::Open => Linearization::Open,
        }
    }
}

/// The model's looseness linearisation choice (`linearization = ...`).
pub fn linearization_of(model: &Model) -> Linearization {
    model.linearization.into()
}

impl RotorSystem {
    /// Number of DOFs.
    pub fn n_dofs(&self) -> usize {
        self.dofs.len()
    }

    /// Linear stiffness K(Ω) (N/m) at spin speed `omega` (rad/s).
    pub fn k_at(&self, omega: f64) -> Mat<f64> {
        let mut k = self.k.clone();
        for t in &self.tabulated {
            let (inner, outer) = t.ends();
            add_connection(&mut k, &t.k_at(omega), inner, outer);
        }
        k
    }

    /// Linear damping C(Ω) (N·s/m) at spin speed `omega` (rad/s); the
    /// gyroscopic term Ω·G is NOT included.
    pub fn c_at(&self, omega: f64) -> Mat<f64> {
        let mut c = self.c.clone();
        for t in &self.tabulated {
            let (inner, outer) = t.ends();
            add_connection(&mut c, &t.c_at(omega), inner, outer);
        }
        c
    }

    /// K(Ω) plus the looseness supports' tangents: kf3 (`Closed`) or kf2 (`Open`).
    pub fn k_linearized(&self, omega: f64, lin: Linearization) -> Mat<f64> {
        let mut k = self.k_at(omega);
        for f in &self.faults {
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

    /// Number of shaft nodes.
    pub fn n_shaft_nodes(&self) -> usize {
        self.nodes
            .iter()
            .filter(|n| n.kind == crate::dofs::NodeKind::Shaft)
            .count()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolation_clamps_and_is_linear() {
        let s = [0.0, 10.0, 20.0];
        let t = [
            [0.0, 1.0, 2.0, 3.0],
            [10.0, 11.0, 12.0, 13.0],
            [30.0, 31.0, 32.0, 33.0],
        ];
        assert_eq!(interpolate(&s, &t, -5.0), t[0]);
        assert_eq!(interpolate(&s, &t, 25.0), t[2]);
        assert_eq!(interpolate(&s, &t, 10.0), t[1]);
        let v = interpolate(&s, &t, 15.0);
        assert!((v[0] - 20.0).abs() < 1e-12 && (v[3] - 23.0).abs() < 1e-12);
        let v = interpolate(&s, &t, 2.5);
        assert!((v[1] - 3.5).abs() < 1e-12);
    }
}
