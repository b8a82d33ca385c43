//! The linear part of the equation of motion prepared for time stepping at
//! one speed Ω:
//!
//! ```text
//! M q̈ + (C(Ω) + ΩG) q̇ + K(Ω) q = Fc cos Ωt + Fs sin Ωt + F_g + P f(q_m, q̇_m, t)
//! ```
//!
//! Unbalance U at phase φ on DOFs (x, y): `U Ω² cos(Ωt + φ)` on x and
//! `U Ω² sin(Ωt + φ)` on y, split into `Fc` (the cos Ωt part: `U Ω² (cos φ, sin φ)`)
//! and `Fs` (the sin Ωt part: `U Ω² (−sin φ, cos φ)`). `P` selects the
//! nonlinear DOFs `q_m` (the union of the elements' DOFs, m of them).
//! Matrices are stored column-major in flat vectors.

use crate::elements::NonlinearElement;
use crate::error::TransientError;
use crate::reduction::{CraigBampton, Physical};
use crate::settings::Start;
use faer::Mat;
use rotordyn_fe::RotorSystem;

/// Linear stiffness and damping at Ω (speed-dependent bearings included).
/// The one place that reads `K(Ω)`, `C(Ω)` from the system.
fn linear_k_c(sys: &RotorSystem, omega: f64) -> (Mat<f64>, Mat<f64>) {
    (sys.k_at(omega), sys.c_at(omega))
}

pub(crate) fn to_col_major(a: &Mat<f64>) -> Vec<f64> {
    let (r, c) = (a.nrows(), a.ncols());
    let mut out = Vec::with_capacity(r * c);
    for j in 0..c {
        for i in 0..r {
            out.push(a[(i, j)]);
        }
    }
    out
}

/// Nonzero entries (i, j, a_ij) of a column-major n × n matrix, column by column.
fn nonzeros(a: &[f64], n: usize) -> Vec<(usize, usize, f64)> {
    (0..n)
        .flat_map(|j| (0..n).map(move |i| (i, j, a[i + j * n])))
        .filter(|&(_, _, v)| v != 0.0)
        .collect()
}

/// Prepared linear model plus the element → nonlinear-DOF map.
#[derive(Clone, Debug)]
pub(crate) struct LinearModel {
    pub n: usize,
    pub omega: f64,
    pub mass: Vec<f64>,
    pub stiff: Vec<f64>,
    /// C(Ω) + ΩG.
    pub damp_gyro: Vec<f64>,
    /// Nonzeros (i, j, c_ij) of C(Ω) alone (for the dissipation integral).
    pub damp_nz: Vec<(usize, usize, f64)>,
    pub fc: Vec<f64>,
    pub fs: Vec<f64>,
    pub fg: Vec<f64>,
    /// Indices where Fc or Fs is nonzero.
    pub unb_nz: Vec<usize>,
    /// Global indices of the nonlinear DOFs.
    pub nl_dofs: Vec<usize>,
    /// Per element: its local DOFs as indices into `nl_dofs`.
    pub elem_map: Vec<Vec<usize>>,
    /// `Some` for a Craig–Bampton reduced model (the coordinates are then
    /// η = [q_b; p], see `reduction`): the basis and the recovered physical
    /// state. `None`: the coordinates are the physical DOFs.
    pub physical: Option<Box<Physical>>,
}

impl LinearModel {
    /// The DOFs the energy integrals read (sorted, once each): those of the
    /// unbalance forces and of the damping matrix's nonzeros.
    pub fn energy_dofs(&self) -> Vec<usize> {
        let mut dofs: Vec<usize> = self
            .unb_nz
            .iter()
            .copied()
            .chain(self.damp_nz.iter().flat_map(|&(i, j, _)| [i, j]))
            .collect();
        dofs.sort_unstable();
        dofs.dedup();
        dofs
    }

    pub fn new(
        sys: &RotorSystem,
        omega: f64,
        elements: &[Box<dyn NonlinearElement>],
    ) -> Result<Self, TransientError> {
        let n = sys.dofs.len();
        for (what, a) in [("M", &sys.m), ("C", &sys.c), ("K", &sys.k), ("G", &sys.g)] {
            if a.nrows() != n || a.ncols() != n {
                return Err(TransientError::DimensionMismatch {
                    what: match what {
                        "M" => "mass matrix rows/cols",
                        "C" => "damping matrix rows/cols",
                        "K" => "stiffness matrix rows/cols",
                        _ => "gyroscopic matrix rows/cols",
                    },
                    expected: n,
                    got: if a.nrows() != n { a.nrows() } else { a.ncols() },
                });
            }
        }
        if !omega.is_finite() {
            return Err(TransientError::InvalidSetting {
                field: "omega",
                value: format!("{omega}"),
                allowed: "finite",
            });
        }
        let (k, c) = linear_k_c(sys, omega);
        let mass = to_col_major(&sys.m);
        let stiff = to_col_major(&k);
        let cmat = to_col_major(&c);
        let g = to_col_major(&sys.g);
        let damp_gyro: Vec<f64> = cmat.iter().zip(&g).map(|(c, g)| c + omega * g).collect();
        let damp_nz = nonzeros(&cmat, n);
        let mut fc = vec![0.0; n];
        let mut fs = vec![0.0; n];
        let w2 = omega * omega;
        for u in &sys.unbalance {
            for d in [u.dof_x, u.dof_y] {
                if d >= n {
                    return Err(TransientError::DofOutOfRange {
                        what: format!("unbalance at node {}", u.node),
                        index: d,
                        n,
                    });
                }
            }
            let a = u.magnitude_kg_m * w2;
            let (s, co) = u.phase_rad.sin_cos();
            fc[u.dof_x] += a * co;
            fc[u.dof_y] += a * s;
            fs[u.dof_x] -= a * s;
            fs[u.dof_y] += a * co;
        }
        // synchronous harmonic forces A cos(Ωt + φ) (amplitude fixed)
        for h in &sys.harmonic {
            if h.dof >= n {
                return Err(TransientError::DofOutOfRange {
                    what: format!("harmonic force at node {}", h.node),
                    index: h.dof,
                    n,
                });
            }
            let (s, co) = h.phase_rad.sin_cos();
            fc[h.dof] += h.amplitude_n * co;
            fs[h.dof] -= h.amplitude_n * s;
        }
        let unb_nz = (0..n).filter(|&i| fc[i] != 0.0 || fs[i] != 0.0).collect();
        let fg = if sys.gravity.is_empty() {
            vec![0.0; n]
        } else if sys.gravity.len() == n {
            sys.gravity.clone()
        } else {
            return Err(TransientError::DimensionMismatch {
                what: "gravity vector",
                expected: n,
                got: sys.gravity.len(),
            });
        };
        let mut nl_dofs: Vec<usize> = Vec::new();
        let mut elem_map = Vec::with_capacity(elements.len());
        for e in elements {
            let mut map = Vec::with_capacity(e.dofs().len());
            for &d in e.dofs() {
                if d >= n {
                    return Err(TransientError::DofOutOfRange {
                        what: format!("element `{}`", e.name()),
                        index: d,
                        n,
                    });
                }
                let idx = match nl_dofs.iter().position(|&x| x == d) {
                    Some(p) => p,
                    None => {
                        nl_dofs.push(d);
                        nl_dofs.len() - 1
                    }
                };
                map.push(idx);
            }
            elem_map.push(map);
        }
        Ok(Self {
            n,
            omega,
            mass,
            stiff,
            damp_gyro,
            damp_nz,
            fc,
            fs,
            fg,
            unb_nz,
            nl_dofs,
            elem_map,
            physical: None,
        })
    }

    /// The model a run integrates: the full one (`modes = None`) or its
    /// Craig–Bampton reduction with `modes` fixed-interface modes (boundary =
    /// the nonlinear DOFs, basis from M and K(Ω) at `omega`).
    pub fn prepare(
        sys: &RotorSystem,
        omega: f64,
        elements: &[Box<dyn NonlinearElement>],
        modes: Option<usize>,
    ) -> Result<Self, TransientError> {
        let full = Self::new(sys, omega, elements)?;
        match modes {
            None => Ok(full),
            Some(nm) => {
                let boundary = crate::reduction::boundary_dofs(sys, omega, &full.nl_dofs);
                full.reduced(nm, &boundary)
            }
        }
    }

    /// Galerkin projection of this (full) model onto its Craig–Bampton
    /// basis with `modes` fixed-interface modes and the boundary DOFs
    /// `boundary` (starting with `nl_dofs`): TᵀMT, Tᵀ(C + ΩG)T, TᵀKT, TᵀF;
    /// the nonlinear DOFs become the first m coordinates.
    fn reduced(&self, modes: usize, boundary: &[usize]) -> Result<Self, TransientError> {
        let n = self.n;
        debug_assert_eq!(&boundary[..self.nl_dofs.len()], &self.nl_dofs[..]);
        let basis = CraigBampton::from_matrices(&self.mass, &self.stiff, n, boundary, modes)?;
        let nr = basis.reduced_dofs();
        let mut c = vec![0.0; n * n];
        for &(i, j, v) in &self.damp_nz {
            c[i + j * n] = v;
        }
        let c_r = basis.reduce_flat(&c);
        let damp_nz = nonzeros(&c_r, nr);
        let fc = basis.reduce_vector(&self.fc);
        let fs = basis.reduce_vector(&self.fs);
        let unb_nz = (0..nr).filter(|&i| fc[i] != 0.0 || fs[i] != 0.0).collect();
        let m = self.nl_dofs.len();
        Ok(Self {
            n: nr,
            omega: self.omega,
            mass: basis.reduce_flat(&self.mass),
            stiff: basis.reduce_flat(&self.stiff),
            damp_gyro: basis.reduce_flat(&self.damp_gyro),
            damp_nz,
            fc,
            fs,
            fg: basis.reduce_vector(&self.fg),
            unb_nz,
            nl_dofs: (0..m).collect(),
            elem_map: self.elem_map.clone(),
            physical: Some(Box::new(Physical {
                basis,
                nl_dofs: self.nl_dofs.clone(),
                x: vec![0.0; 3 * n],
            })),
        })
    }

    /// DOFs of the physical model (n of the full model, also when reduced).
    pub fn physical_n(&self) -> usize {
        self.physical
            .as_ref()
            .map_or(self.n, |p| p.basis.full_dofs())
    }

    /// Physical indices of the nonlinear DOFs.
    pub fn physical_nl_dofs(&self) -> &[usize] {
        match &self.physical {
            Some(p) => &p.nl_dofs,
            None => &self.nl_dofs,
        }
    }

    /// The start state in this model's coordinates: unchanged for a full
    /// model; for a reduced one, (q, q̇) given physically are projected onto
    /// the basis (boundary values exactly, modal coordinates by the
    /// M_ii-orthogonal projection, see `reduction`).
    pub fn start_in_model(&self, start: &Start) -> Result<Start, TransientError> {
        let (Some(p), Start::State { t0_s, q, v }) = (&self.physical, start) else {
            return Ok(start.clone());
        };
        let n = p.basis.full_dofs();
        if q.len() != n {
            return Err(TransientError::DimensionMismatch {
                what: "start displacement q",
                expected: n,
                got: q.len(),
            });
        }
        if v.len() != n {
            return Err(TransientError::DimensionMismatch {
                what: "start velocity v",
                expected: n,
                got: v.len(),
            });
        }
        Ok(Start::State {
            t0_s: *t0_s,
            q: p.basis.project(q),
            v: p.basis.project(v),
        })
    }

    /// After the model state `x` ([q; q̇; q̈] in model coordinates) changed:
    /// refreshes the physical state of a reduced model (no-op when full).
    /// Does not allocate.
    pub fn sync_physical(&mut self, x: &[f64]) {
        if let Some(p) = &mut self.physical {
            p.recover(x);
        }
    }

    /// Physical [q; q̇; q̈] (3 × [`Self::physical_n`]) for the model state `x`
    /// (as of the last [`Self::sync_physical`] when reduced).
    pub fn physical_state<'a>(&'a self, x: &'a [f64]) -> &'a [f64] {
        match &self.physical {
            Some(p) => &p.x,
            None => x,
        }
    }

    /// The local displacements and velocities of element `ei` from a model
    /// state `x` = [q; q̇; …] into `eq`, `ev`; returns the element's DOF
    /// count.
    #[inline]
    pub fn element_state(&self, ei: usize, x: &[f64], eq: &mut [f64], ev: &mut [f64]) -> usize {
        let map = &self.elem_map[ei];
        for (a, &ia) in map.iter().enumerate() {
            let d = self.nl_dofs[ia];
            eq[a] = x[d];
            ev[a] = x[self.n + d];
        }
        map.len()
    }

    /// External (unbalance + gravity) force at time t into `out` (length n).
    pub fn external_force(&self, t: f64, out: &mut [f64]) {
        let (s, c) = (self.omega * t).sin_cos();
        for i in 0..self.n {
            out[i] = c * self.fc[i] + s * self.fs[i] + self.fg[i];
        }
    }

    /// ½ q̇ᵀ M q̇ and ½ qᵀ K q.
    pub fn energies(&self, q: &[f64], v: &[f64]) -> (f64, f64) {
        let n = self.n;
        let (mut t, mut p) = (0.0, 0.0);
        for j in 0..n {
            let (mut mv, mut kq) = (0.0, 0.0);
            for i in 0..n {
                mv += self.mass[i + j * n] * v[i];
                kq += self.stiff[i + j * n] * q[i];
            }
            t += mv * v[j];
            p += kq * q[j];
        }
        (0.5 * t, 0.5 * p)
    }
}
