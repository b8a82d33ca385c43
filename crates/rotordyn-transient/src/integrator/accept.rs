//! Accepting a sub-step: element bookkeeping (state times, output
//! extrema), the energy integrals, and the swap of the candidate into the
//! state.

use super::*;

#[derive(Clone, Debug, Default)]
pub(super) struct EnergyAcc {
    pub(super) work_unb: f64,
    pub(super) work_nl: f64,
    pub(super) dissipated: f64,
    pub(super) t0: f64,
    pub(super) v0: f64,
    pub(super) q_start: Vec<f64>,
    /// The DOFs the unbalance and damping integrals read, and those terms
    /// in indices into it: (k, Fc_i, Fs_i) and (k_i, k_j, c_ij).
    pub(super) dofs: Vec<usize>,
    pub(super) unb: Vec<(usize, f64, f64)>,
    pub(super) damp: Vec<(usize, usize, f64)>,
    /// Per DOF of `dofs`: the sub-step's displacement increment and mean
    /// velocity (work).
    pub(super) dq: Vec<f64>,
    pub(super) v_mean: Vec<f64>,
}

impl EnergyAcc {
    /// The accumulators for `model`'s unbalance and damping terms.
    pub(super) fn new(model: &LinearModel) -> Self {
        let dofs = model.energy_dofs();
        let at = |i: usize| dofs.binary_search(&i).unwrap_or_default();
        let unb = model
            .unb_nz
            .iter()
            .map(|&i| (at(i), model.fc[i], model.fs[i]))
            .collect();
        let damp = model
            .damp_nz
            .iter()
            .map(|&(i, j, c)| (at(i), at(j), c))
            .collect();
        Self {
            dq: vec![0.0; dofs.len()],
            v_mean: vec![0.0; dofs.len()],
            dofs,
            unb,
            damp,
            ..Self::default()
        }
    }
}

impl Integrator<'_> {
    /// Bookkeeping for an accepted sub-step of length `len` (x → xb).
    pub(super) fn accept(&mut self, len: f64, t_end: f64) {
        match self.kernel_m() {
            2 => self.accept_m::<2>(len, t_end),
            3 => self.accept_m::<3>(len, t_end),
            4 => self.accept_m::<4>(len, t_end),
            _ => self.accept_m::<0>(len, t_end),
        }
    }

    pub(super) fn accept_m<const M: usize>(&mut self, len: f64, t_end: f64) {
        let n = self.model.n;
        if self.energy_check {
            self.accumulate_energy(len, t_end);
        }
        let mut affine = true;
        let mut crossed = false;
        // Output extrema at the end; the state over the sub-step is the
        // end state's unless a switching function changed sign in it (then
        // the state at its midpoint).
        let omega = self.model.omega;
        for (ei, (e, rows)) in self.elements.iter().zip(&self.elem_rows).enumerate() {
            let k = rows.len();
            let (o0, o1) = (self.sw_off[ei], self.sw_off[ei + 1]);
            let switched = self.sw0[o0..o1]
                .iter()
                .zip(&self.sw1[o0..o1])
                .any(|(a, b)| a * b < 0.0);
            crossed |= switched;
            if switched {
                for (a, &d) in rows.iter().enumerate() {
                    let (q, v) = hermite(
                        0.5,
                        len,
                        self.x[d],
                        self.x[n + d],
                        self.xb[d],
                        self.xb[n + d],
                    );
                    self.eq[a] = q;
                    self.ev[a] = v;
                }
                let code = e.state_code(&self.eq[..k], &self.ev[..k]);
                if let Some(slot) = self.state_time[ei].get_mut(code) {
                    *slot += len;
                }
            }
            let (eq, ev) = (&mut self.eq[..k], &mut self.ev[..k]);
            for ((q, v), &d) in eq.iter_mut().zip(ev.iter_mut()).zip(rows) {
                *q = self.xb[d];
                *v = self.xb[n + d];
            }
            let code = e.state_code(eq, ev);
            if !switched {
                if let Some(slot) = self.state_time[ei].get_mut(code) {
                    *slot += len;
                }
            }
            affine &= e.affine_on_state(code);
            let out = &mut self.out_local[..self.extrema[ei].len()];
            e.outputs(t_end, omega, eq, ev, out);
            widen(&mut self.extrema[ei], out);
        }
        if crossed {
            self.stats.crossings += 1;
        }
        self.commit_accept::<M>(len, t_end, affine);
    }

    /// The energy integrals over the accepted sub-step of length `len`
    /// ending at `t_end` (the candidate `xb`, `fb`).
    pub(super) fn accumulate_energy(&mut self, len: f64, t_end: f64) {
        let n = self.model.n;
        let (s0, c0) = self.sincos(self.t);
        let (s1, c1) = self.sincos(t_end);
        // displacement increment and mean velocity of each DOF read; the
        // modal propagator keeps the velocity rows only: the increment is
        // len·(q̇₀ + q̇₁)/2, the trapezoidal rule's own
        let modal = self.linear.is_modal();
        let (x, xb) = (&self.x, &self.xb);
        let acc = &mut self.energy;
        for ((&i, dq), vm) in acc.dofs.iter().zip(&mut acc.dq).zip(&mut acc.v_mean) {
            let v_sum = x[n + i] + xb[n + i];
            *dq = if modal {
                0.5 * len * v_sum
            } else {
                xb[i] - x[i]
            };
            *vm = 0.5 * v_sum;
        }
        let (dq, v_mean) = (&acc.dq[..], &acc.v_mean[..]);
        let mut wu = 0.0;
        for &(k, fc, fs) in &acc.unb {
            let (f0, f1) = (c0 * fc + s0 * fs, c1 * fc + s1 * fs);
            wu += dq[k] * 0.5 * (f0 + f1);
        }
        // four partial sums: the terms are independent
        let mut d = [0.0; 4];
        for (l, &(k, kj, c)) in acc.damp.iter().enumerate() {
            d[l % 4] += dq[k] * c * v_mean[kj];
        }
        let mut wn = 0.0;
        for (b, &dd) in self.model.nl_dofs.iter().enumerate() {
            wn += (xb[dd] - x[dd]) * 0.5 * (self.f0[b] + self.fb[b]);
        }
        acc.work_unb += wu;
        acc.dissipated += (d[0] + d[1]) + (d[2] + d[3]);
        acc.work_nl += wn;
    }

    /// Makes the candidate `xb` (forces `fb`, tangents per `xb_tangents`)
    /// the state at `t_end` after a sub-step of length `len`; `affine`:
    /// every element is affine on its branch there.
    pub(super) fn commit_accept<const M: usize>(&mut self, len: f64, t_end: f64, affine: bool) {
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        match self.xb_tangents {
            Tangents::None => self.tangents_ok = false,
            Tangents::Buffers => {
                if !(self.tangents_ok && self.fq0 == self.fq && self.fv0 == self.fv) {
                    self.fq0.copy_from_slice(&self.fq);
                    self.fv0.copy_from_slice(&self.fv);
                    self.tangent_gen += 1;
                }
                self.tangents_ok = true;
            }
            Tangents::Unchanged => {}
        }
        self.branch_affine = affine;
        std::mem::swap(&mut self.x, &mut self.xb);
        if let Some(md) = self.linear.modal_mut() {
            md.accept();
        }
        std::mem::swap(&mut self.sw0, &mut self.sw1);
        self.f_prev[..m].copy_from_slice(&self.f0[..m]);
        self.f_prev_len = len;
        self.f0[..m].copy_from_slice(&self.fb[..m]);
        self.t = t_end;
        let (gamma, beta, alpha) = self.scheme;
        if alpha == 0.0 && !(gamma == 0.5 && beta == 0.25) && !self.linear.is_modal() {
            // Newmark β ≠ ¼: the base step map eliminates the start
            // acceleration with the equilibrium, but q̃, ṽ of the next step
            // read the stored one, whose own recursion a₁ = a₀c(q₁ − q₀ −
            // hv₀) − ((½ − β)/β)·a₀ amplifies its rounding by (½ − β)/β > 1
            // per step for β < ¼: keep it at the equilibrium
            self.equilibrium_acceleration();
        }
    }

    /// Energy balance from the start to the current state.
    pub(crate) fn energy_balance(&self) -> Option<EnergyBalance> {
        if !self.energy_check {
            return None;
        }
        let n = self.model.n;
        let (t1, v1) = self.model.energies(&self.x[..n], &self.x[n..2 * n]);
        let mut wg = 0.0;
        for i in 0..n {
            wg += self.model.fg[i] * (self.x[i] - self.energy.q_start[i]);
        }
        let e = &self.energy;
        let dk = t1 - e.t0;
        let dp = v1 - e.v0;
        let resid = dk + dp - (e.work_unb + wg + e.work_nl - e.dissipated);
        let scale = [dk, dp, e.work_unb, wg, e.work_nl, e.dissipated, t1 + v1]
            .iter()
            .fold(0.0_f64, |a, &b| a.max(b.abs()));
        Some(EnergyBalance {
            delta_kinetic: dk,
            delta_potential: dp,
            work_unbalance: e.work_unb,
            work_gravity: wg,
            work_nonlinear: e.work_nl,
            dissipated: e.dissipated,
            relative_residual: if scale > 0.0 {
                resid.abs() / scale
            } else {
                0.0
            },
        })
    }
}

/// Widens the (min, max) of each output by its value `out` (f64::min/max
/// semantics: a NaN output is skipped).
#[inline]
pub(super) fn widen(ext: &mut [(f64, f64)], out: &[f64]) {
    for (slot, &val) in ext.iter_mut().zip(out) {
        if val < slot.0 {
            slot.0 = val;
        }
        if val > slot.1 {
            slot.1 = val;
        }
    }
}
