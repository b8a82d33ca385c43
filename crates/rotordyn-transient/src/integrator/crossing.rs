//! Switching crossings: location on the Hermite interpolant and on the
//! Taylor trajectory, the explicit drifts onto a surface, and the start
//! force's switch to the new side after an event.

use super::*;

impl Integrator<'_> {
    /// Counts a located crossing at `t` (on the element and surface of the
    /// last [`Self::earliest_crossing`] / [`Self::predicted_crossing`]) and
    /// lists it in the step's events.
    pub(super) fn located(&mut self, t: f64) {
        self.stats.events += 1;
        let (element, surface) = self.crossing_at;
        self.step_events.push(LocatedEvent {
            element,
            surface,
            t,
        });
    }

    /// Earliest switching crossing fraction θ ∈ (0, 1) over a candidate
    /// sub-step of length `len` (needs `sw1` filled).
    pub(super) fn earliest_crossing(&mut self, len: f64) -> Option<f64> {
        let n = self.model.n;
        let omega = self.model.omega;
        let mut best: Option<f64> = None;
        for (ei, (e, map)) in self.elements.iter().zip(&self.model.elem_map).enumerate() {
            let off = self.sw_off[ei];
            let ns = self.sw_off[ei + 1] - off;
            let k = map.len();
            for j in 0..ns {
                let (s0, s1) = (self.sw0[off + j], self.sw1[off + j]);
                if s0 * s1 >= 0.0 || s0.is_nan() || s1.is_nan() {
                    continue;
                }
                let x0 = &self.x;
                let x1 = &self.xb;
                let nl = &self.model.nl_dofs;
                let (eq, ev, sl) = (&mut self.eq, &mut self.ev, &mut self.sw_local);
                let theta = illinois(
                    |th| {
                        for (a, &ia) in map.iter().enumerate() {
                            let d = nl[ia];
                            let (q, v) = hermite(th, len, x0[d], x0[n + d], x1[d], x1[n + d]);
                            eq[a] = q;
                            ev[a] = v;
                        }
                        e.switching(omega, &eq[..k], &ev[..k], &mut sl[..ns]);
                        sl[j]
                    },
                    s0,
                    s1,
                );
                if best.is_none_or(|b| theta < b) {
                    best = Some(theta);
                    self.crossing_at = (ei, j);
                }
            }
        }
        best
    }

    /// Earliest switching crossing fraction on the explicit Taylor trajectory
    /// `q + q̇τ + ½q̈τ²`, `q̇ + q̈τ`, τ = θ·len: where a sub-step whose
    /// Newton failed would cross, and where a drift inside a lattice cell
    /// meets the surface.
    pub(super) fn predicted_crossing(&mut self, len: f64) -> Option<f64> {
        let n = self.model.n;
        let omega = self.model.omega;
        let mut best: Option<f64> = None;
        for (ei, (e, map)) in self.elements.iter().zip(&self.model.elem_map).enumerate() {
            let off = self.sw_off[ei];
            let ns = self.sw_off[ei + 1] - off;
            let k = map.len();
            let x0 = &self.x;
            let nl = &self.model.nl_dofs;
            let (eq, ev, sl) = (&mut self.eq, &mut self.ev, &mut self.sw_local);
            let mut g = |th: f64, j: usize| {
                let tau = th * len;
                for (a, &ia) in map.iter().enumerate() {
                    let d = nl[ia];
                    eq[a] = x0[d] + x0[n + d] * tau + 0.5 * x0[2 * n + d] * tau * tau;
                    ev[a] = x0[n + d] + x0[2 * n + d] * tau;
                }
                e.switching(omega, &eq[..k], &ev[..k], &mut sl[..ns]);
                sl[j]
            };
            for j in 0..ns {
                let s0 = self.sw0[off + j];
                let s1 = g(1.0, j);
                if s0 * s1 >= 0.0 || s0.is_nan() || s1.is_nan() {
                    continue;
                }
                let theta = illinois(|th| g(th, j), s0, s1);
                if best.is_none_or(|b| theta < b) {
                    best = Some(theta);
                    self.crossing_at = (ei, j);
                }
            }
        }
        best
    }

    /// Switching functions at the candidate end state `xb` into `sw1`.
    pub(super) fn end_switching(&mut self) {
        if self.sw1_ready {
            self.sw1_ready = false;
            return;
        }
        if self.sw1.is_empty() {
            return;
        }
        let xb = std::mem::take(&mut self.xb);
        let mut sw1 = std::mem::take(&mut self.sw1);
        self.switching_at(&xb, &mut sw1);
        self.xb = xb;
        self.sw1 = sw1;
    }

    /// Taylor drift over a very short sub-step τ (< 1e-3 Δt, local error
    /// O(τ³)): q₁ = q + q̇τ + ½q̈τ², q̇₁ = q̇ + q̈τ; forces at the end, and
    /// q̈₁ from the equilibrium with them (the grid step map assumes it; a
    /// force jump crossed in the drift would otherwise stay out of q̈).
    pub(super) fn drift_substep(&mut self, tau: f64) {
        let n = self.model.n;
        self.sw1_ready = false;
        self.xb_tangents = Tangents::None;
        for i in 0..n {
            let (q, v, a) = (self.x[i], self.x[n + i], self.x[2 * n + i]);
            self.xb[i] = q + v * tau + 0.5 * a * tau * tau;
            self.xb[n + i] = v + a * tau;
            self.xb[2 * n + i] = a;
        }
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            self.u[b] = self.xb[d];
            self.vu[b] = self.xb[n + d];
        }
        self.eval_forces(self.t + tau, false);
        let n = self.model.n;
        let mut acc = std::mem::take(&mut self.xb);
        let (qv, a) = acc.split_at_mut(2 * n);
        self.equilibrium_acceleration_into(self.t + tau, qv, &self.fb, a);
        self.xb = acc;
        self.trace.clear();
    }

    /// Explicit central-difference (Newmark β = 0, γ = ½) drift over τ
    /// ending at `t1`: `q₁ = q + τq̇ + ½τ²q̈`, `q̈₁` from equilibrium at
    /// (q₁, q̇ + τq̈), `q̇₁ = q̇ + ½τ(q̈ + q̈₁)`; forces at the end state.
    /// Second order, and stable while ρ(A)·τ < 2 (checked at set-up).
    pub(super) fn explicit_drift(&mut self, tau: f64, t1: f64) {
        let n = self.model.n;
        self.sw1_ready = false;
        self.xb_tangents = Tangents::None;
        let m = self.model.nl_dofs.len();
        for i in 0..n {
            let (q, v, a) = (self.x[i], self.x[n + i], self.x[2 * n + i]);
            self.xb[i] = q + v * tau + 0.5 * a * tau * tau;
            self.xb[n + i] = v + a * tau;
        }
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            self.u[b] = self.xb[d];
            self.vu[b] = self.xb[n + d];
        }
        self.eval_forces(t1, false);
        let (s1, c1) = self.sincos(t1);
        let Some(ops) = self.plan.drift_ops() else {
            return;
        };
        let (qv, acc) = self.xb.split_at_mut(2 * n);
        for i in 0..n {
            acc[i] = c1 * ops.mfc[i] + s1 * ops.mfs[i] + ops.mfg[i];
        }
        matvec_acc(&ops.neg_mkc, n, qv, acc);
        for b in 0..m {
            let f = self.fb[b];
            if f != 0.0 {
                for (ai, &mp) in acc.iter_mut().zip(&self.plan.minv_p[b * n..(b + 1) * n]) {
                    *ai += mp * f;
                }
            }
        }
        for i in 0..n {
            qv[n + i] = self.x[n + i] + 0.5 * tau * (self.x[2 * n + i] + acc[i]);
        }
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            self.vu[b] = self.xb[n + d];
        }
        self.eval_forces(t1, false);
        self.trace.clear();
    }

    /// Modal propagator: explicit second-order Taylor drift of the modal
    /// state over τ ending at `t1` (`z + τż + ½τ²z̈`, see
    /// `ModalEngine::drift`): the candidate end state with its forces, for
    /// the final approach to a switching surface.
    pub(super) fn modal_drift(&mut self, tau: f64, t1: f64) {
        self.sw1_ready = false;
        self.xb_tangents = Tangents::None;
        let n = self.model.n;
        let m = self.model.nl_dofs.len();
        let (s0, c0) = self.sincos(self.t);
        let omega = self.model.omega;
        let Some(md) = self.linear.modal_mut() else {
            return;
        };
        md.drift(
            tau,
            &self.f0[..m],
            (s0, c0),
            omega,
            &mut self.u_lin,
            &mut self.v_lin,
        );
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            self.xb[d] = self.u_lin[b];
            self.xb[n + d] = self.v_lin[b];
            self.u[b] = self.u_lin[b];
            self.vu[b] = self.v_lin[b];
        }
        self.eval_forces(t1, false);
        if self.energy_check {
            if let Some(md) = self.linear.modal() {
                md.candidate_energy_rows(&self.fb[..m], &mut self.xb);
            }
        }
        self.trace.clear();
    }

    /// At a located switching point the force may jump (secant looseness,
    /// slip reversal): replace the start force by its one-sided limit on the
    /// side the motion is heading to, evaluated at the state advanced by `dt`
    /// along the trajectory (q + q̇ dt + ½q̈ dt², q̇ + q̈ dt), and update the
    /// acceleration consistently, a ← a + M⁻¹P (f⁺ − f⁻). For a continuous
    /// law the change is O(dt) ≈ 1e-5 Δt (rounding-level in practice).
    pub(super) fn reinit_after_event(&mut self, dt: f64) {
        // the start forces change: the modal state must not be in form y
        // (whose meaning depends on them), even when its accelerations are
        // current (after a sync)
        if let Some(md) = self.linear.modal_mut() {
            md.make_form_z(&self.f0);
        }
        self.ensure_nl_acceleration();
        self.f_prev_len = f64::NAN;
        self.tangents_ok = false;
        let n = self.model.n;
        let m = self.model.nl_dofs.len();
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            let (q, v, a) = (self.x[d], self.x[n + d], self.x[2 * n + d]);
            self.u[b] = q + v * dt + 0.5 * a * dt * dt;
            self.vu[b] = v + a * dt;
        }
        self.eval_forces(self.t, false);
        for b in 0..m {
            let df = self.fb[b] - self.f0[b];
            if df != 0.0 {
                let (_, acc) = self.x.split_at_mut(2 * n);
                for (ai, &mp) in acc.iter_mut().zip(&self.plan.minv_p[b * n..(b + 1) * n]) {
                    *ai += mp * df;
                }
                self.f0[b] = self.fb[b];
            }
        }
    }
}
