//! The modal propagator's run state inside the integrator.

use super::kernels::{add_inputs, axpy_c, dot_re};
use super::{CVec, ModalBasis, ModalOp};
use crate::model::LinearModel;
use std::sync::Arc;

/// The modal propagator's run state inside the integrator: the basis, the
/// grid-step and scratch operators, the current and candidate coordinates.
///
/// After a grid step the state is kept as `y = z − κ w(P f)` (`form_y`),
/// f the state's own nonlinear forces: then the next grid step is
/// `y₁ = μ y₀ + (1 + μ) κ w(P f₀) + forcing` and `z₁ = y₁ + κ w(P f₁)`, so
/// the end force enters through `S f₁` on the nonlinear DOFs only and no pass
/// over the coordinates is needed once f₁ is known. A sub-step of another
/// length first converts to `z` (events only), and so does every read of the
/// physical state (into a scratch vector: reading does not change the
/// trajectory's arithmetic).
pub(crate) struct ModalEngine {
    pub basis: Arc<ModalBasis>,
    /// `[grid step Δt, scratch (any length)]`, indexed like the physical
    /// operators.
    ops: [ModalOp; 2],
    /// The state (`y` when `form_y`, else `z`).
    z: CVec,
    form_y: bool,
    /// The scratch sub-step's prediction z̃.
    zt: CVec,
    /// The candidate end state and its form.
    zb: CVec,
    zb_form_y: bool,
    /// Scratch for the true z of a state.
    zs: CVec,
    /// The nonlinear DOFs' accelerations in the integrator's state are
    /// those of the modal state (they are computed only when an event needs
    /// them).
    pub accel_ok: bool,
    /// State rows the energy integrals read besides the nonlinear DOFs'
    /// (the velocities of the unbalance and damper DOFs).
    energy_rows: Vec<usize>,
    /// `Re(V_r κ w(P_b))` of the grid operator for those rows (`[k·m + b]`).
    energy_kf: Vec<f64>,
    /// Those rows of the grid prediction (see [`ModalOp::rows`]).
    energy_lin: Vec<f64>,
    /// Per state row of [q; q̇]: a nonlinear DOF's row, kept by the solver.
    pub nl_row: Vec<bool>,
}

/// A saved run state of the engine (see [`ModalEngine::save`]).
#[derive(Clone, Debug)]
pub(crate) struct ModalState {
    z: CVec,
    form_y: bool,
    accel_ok: bool,
}

/// Index of the grid-step operator.
const GRID: usize = 0;

impl ModalEngine {
    /// The engine on the eigenvector `basis` of `model` stepping Δt = `h`;
    /// `energy`: the energy integrals are kept.
    pub fn new(
        basis: Arc<ModalBasis>,
        model: &LinearModel,
        h: f64,
        energy: bool,
    ) -> Result<Self, String> {
        let n = model.n;
        let mut nl_row = vec![false; 2 * n];
        for &d in &model.nl_dofs {
            nl_row[d] = true;
            nl_row[n + d] = true;
        }
        // velocities only: a trapezoidal sub-step moves q by len·(q̇₀ + q̇₁)/2
        let energy_rows: Vec<usize> = if energy {
            model
                .energy_dofs()
                .into_iter()
                .map(|i| n + i)
                .filter(|&r| !nl_row[r])
                .collect()
        } else {
            Vec::new()
        };
        let mut scratch = ModalOp::new(&basis, h, &[]);
        scratch.set_length(&basis, h, false);
        // the grid prediction returns the energy rows
        let ops = [ModalOp::new(&basis, h, &energy_rows), scratch];
        let np = basis.np;

        let m = basis.m;
        let mut energy_kf = vec![0.0; energy_rows.len() * m];
        for (k, &r) in energy_rows.iter().enumerate() {
            for b in 0..m {
                let kf = &ops[GRID].kf;
                let rr = r * np..(r + 1) * np;
                energy_kf[k * m + b] = dot_re(
                    &basis.rec.re[rr.clone()],
                    &basis.rec.im[rr],
                    &kf.re[b * np..(b + 1) * np],
                    &kf.im[b * np..(b + 1) * np],
                );
            }
        }
        Ok(Self {
            energy_kf,
            energy_lin: vec![0.0; ops[GRID].rows.len()],
            z: basis.zero_state(),
            form_y: false,
            zt: basis.zero_state(),
            zb: basis.zero_state(),
            zb_form_y: false,
            zs: basis.zero_state(),
            ops,
            accel_ok: false,
            energy_rows,
            nl_row,
            basis,
        })
    }

    /// The operator `op_idx` (0: grid step, 1: scratch).
    pub fn op(&self, op_idx: usize) -> &ModalOp {
        &self.ops[op_idx]
    }

    /// Sets the scratch operator's length (kept when unchanged).
    pub fn set_scratch_length(&mut self, h: f64) {
        let op = &mut self.ops[1];
        if op.coef.h.to_bits() != h.to_bits() {
            op.set_length(&self.basis, h, false);
        }
    }

    /// The state from the physical [q; q̇] (form z).
    pub fn project(&mut self, qv: &[f64]) {
        self.basis.project(qv, &mut self.z);
        self.form_y = false;
    }

    /// Converts the state to form z (its forces `f0` are about to change,
    /// or a sub-step of another length follows).
    pub fn make_form_z(&mut self, f0: &[f64]) {
        if self.form_y {
            let np = self.basis.np;
            for (b, &fb) in f0.iter().enumerate() {
                if fb != 0.0 {
                    let k = &self.ops[GRID].kf;
                    axpy_c(
                        &k.re[b * np..][..np],
                        &k.im[b * np..][..np],
                        fb,
                        &mut self.z,
                    );
                }
            }
            self.form_y = false;
        }
    }

    /// Linear prediction of sub-step `op_idx` from the state with forces
    /// `f0` (see [`ModalOp::predict`]): the nonlinear DOFs' displacements
    /// into `u_lin`, and for a scratch sub-step their velocities into
    /// `v_lin`. The grid step leaves `v_lin` to the caller: the trapezoidal
    /// rule gives `ṽ = (2/Δt)(q̃ − q₀) − v₀` exactly (the velocity update of
    /// the physical propagator), which saves the kernel m dot products.
    pub fn predict<const M: usize>(
        &mut self,
        op_idx: usize,
        f0: &[f64],
        phases: (f64, f64),
        u_lin: &mut [f64],
        v_lin: &mut [f64],
    ) {
        if op_idx == GRID {
            // y₁ = μ (y₀ or z₀) + ((1 + μ) κ w or κ w)(P f₀) + forcing
            let op = &self.ops[GRID];
            let inp = if self.form_y { &op.g } else { &op.kf };
            op.predict::<M>(
                &self.basis,
                &self.z,
                inp,
                f0,
                phases,
                &mut self.zb,
                (u_lin, &mut self.energy_lin),
            );
            self.zb_form_y = true;
        } else {
            self.make_form_z(f0);
            let op = &self.ops[op_idx];
            op.predict_scratch(&self.basis, &self.z, f0, phases, &mut self.zt, u_lin, v_lin);
            self.zb_form_y = false;
        }
    }

    /// Explicit second-order Taylor drift of the state (forces `f0`,
    /// forcing phase (sin Ωt, cos Ωt) at its start) over τ into the
    /// candidate: `zb = z + τ ż + ½ τ² z̈` with `ż = λz + w(u)`,
    /// `z̈ = λż + w(u̇)` (u̇: the forcing's rate; the nonlinear forces' rate is
    /// not known, an O(τ²) term of the velocities only — the displacements
    /// are exactly the Taylor polynomial q + τq̇ + ½τ²q̈ the crossing was
    /// predicted on). The nonlinear DOFs' displacements and velocities of
    /// the candidate into `u`, `v`.
    pub fn drift(
        &mut self,
        tau: f64,
        f0: &[f64],
        (s0, c0): (f64, f64),
        omega: f64,
        u: &mut [f64],
        v: &mut [f64],
    ) {
        self.make_form_z(f0);
        let b = &self.basis;
        let np = b.np;
        let m = f0.len();
        let (zr, zi) = (&self.z.re[..np], &self.z.im[..np]);
        let (lr, li) = (&b.lam.re[..np], &b.lam.im[..np]);
        for c in 0..np {
            // w(u) and w(u̇) of coordinate c
            let mut wr = b.wc.re[c] * c0 + b.ws.re[c] * s0 + b.wg.re[c];
            let mut wi = b.wc.im[c] * c0 + b.ws.im[c] * s0 + b.wg.im[c];
            for (k, &fk) in f0[..m].iter().enumerate() {
                wr += b.wf.re[k * np + c] * fk;
                wi += b.wf.im[k * np + c] * fk;
            }
            let dwr = omega * (b.ws.re[c] * c0 - b.wc.re[c] * s0);
            let dwi = omega * (b.ws.im[c] * c0 - b.wc.im[c] * s0);
            let (dr, di) = (
                lr[c] * zr[c] - li[c] * zi[c] + wr,
                lr[c] * zi[c] + li[c] * zr[c] + wi,
            );
            let (ar, ai) = (lr[c] * dr - li[c] * di + dwr, lr[c] * di + li[c] * dr + dwi);
            self.zb.re[c] = zr[c] + tau * dr + 0.5 * tau * tau * ar;
            self.zb.im[c] = zi[c] + tau * di + 0.5 * tau * tau * ai;
        }
        self.zb_form_y = false;
        self.basis.nl_displacements_velocities(&self.zb, u, v);
    }

    /// Candidate end state of a solved sub-step with end forces `f1`
    /// (repeatable: a sub-step may be solved twice).
    pub fn finish(&mut self, op_idx: usize, f1: &[f64]) {
        if op_idx != GRID {
            self.ops[op_idx].finish_scratch(&self.basis, f1, &self.zt, &mut self.zb);
        }
    }

    /// The energy integrals' rows of the candidate's physical state (end
    /// forces `f1`) into `x`.
    pub fn candidate_energy_rows(&self, f1: &[f64], x: &mut [f64]) {
        let m = f1.len();
        for (k, &r) in self.energy_rows.iter().enumerate() {
            x[r] = if self.zb_form_y {
                // a grid prediction y (which returned its rows):
                // z = y + κ w(P f₁), row r of V κ w(P) per unit force
                let mut v = self.energy_lin[k];
                for (b, &fb) in f1.iter().enumerate() {
                    v += self.energy_kf[k * m + b] * fb;
                }
                v
            } else {
                self.basis.row(&self.zb, r)
            };
        }
    }

    /// The run state (coordinates, their form, whether the nonlinear DOFs'
    /// accelerations are current) for a checkpoint.
    pub fn save(&self) -> ModalState {
        ModalState {
            z: self.z.clone(),
            form_y: self.form_y,
            accel_ok: self.accel_ok,
        }
    }

    /// Restores a state saved by [`Self::save`] on the same basis.
    pub fn restore(&mut self, s: &ModalState) {
        self.z.re.copy_from_slice(&s.z.re);
        self.z.im.copy_from_slice(&s.z.im);
        self.form_y = s.form_y;
        self.accel_ok = s.accel_ok;
    }

    /// The candidate becomes the state.
    pub fn accept(&mut self) {
        std::mem::swap(&mut self.z, &mut self.zb);
        self.form_y = self.zb_form_y;
        self.accel_ok = false;
    }

    /// The state's true modal coordinates z (forces `f0`), in `zs` when
    /// the state is in form y.
    fn true_state(&mut self, f0: &[f64]) -> (&ModalBasis, &CVec) {
        if self.form_y {
            add_inputs(&self.ops[GRID].kf, f0, &self.z, &mut self.zs);
            (&self.basis, &self.zs)
        } else {
            (&self.basis, &self.z)
        }
    }

    /// The state's physical rows [q; q̇] except the nonlinear DOFs' (which
    /// the solver keeps) into `x`: all of them, or `only` those listed.
    pub fn state_rows(&mut self, f0: &[f64], only: Option<&[usize]>, x: &mut [f64]) {
        let nn = self.nl_row.len();
        let nl_row = std::mem::take(&mut self.nl_row);
        let (basis, z) = self.true_state(f0);
        let mut put = |r: usize| {
            if !nl_row[r] {
                x[r] = basis.row(z, r);
            }
        };
        match only {
            Some(rows) => rows.iter().for_each(|&r| put(r)),
            None => (0..nn).for_each(put),
        }
        self.nl_row = nl_row;
    }

    /// Accelerations of the nonlinear DOFs of the state (forces `f0`,
    /// forcing phase (sin Ωt, cos Ωt)).
    pub fn nl_acceleration(&mut self, f0: &[f64], sc: (f64, f64), out: &mut [f64]) {
        let (basis, z) = self.true_state(f0);
        basis.nl_acceleration(z, f0, sc, out);
    }

    /// Upper bound of max |q_i| of the state (forces `f0`), see
    /// [`ModalBasis::q_bound`]; NaN when the state is not finite.
    pub fn q_bound(&mut self, f0: &[f64]) -> f64 {
        // on the true z: in form y the parts y and κ w(P f) nearly cancel
        let (basis, z) = self.true_state(f0);
        basis.q_bound(z)
    }
}
