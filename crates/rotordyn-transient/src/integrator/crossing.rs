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
        self.surface_crossings[self.sw_off[element] + surface] += 1;
        self.step_events.push(LocatedEvent {
            element,
            surface,
            t,
        });
    }

    /// Earliest switching crossing fraction θ ∈ (0, 1) over a candidate
    /// sub-step of length `len` (needs `sw1` filled), on the Hermite
    /// interpolant: a sign change of a switching function between the
    /// ends, or a dip through zero and back inside (grazing, see
    /// [`graze_extremum`]), whose first crossing is located between the
    /// start and the dip (or, when that one is the start's own, located
    /// by the last event, between the dip and the end).
    pub(super) fn earliest_crossing(&mut self, len: f64) -> Option<f64> {
        let n = self.model.n;
        let ev_tol = self.event_tol * self.h;
        let omega = self.model.omega;
        let mut best: Option<f64> = None;
        // the surface the motion rests on is held, not crossed
        let resting = self.rest.map(|r| (r.ei, r.j));
        for (ei, (e, map)) in self.elements.iter().zip(&self.model.elem_map).enumerate() {
            let off = self.sw_off[ei];
            let ns = self.sw_off[ei + 1] - off;
            let k = map.len();
            let (sw0, sw1) = (&self.sw0[off..off + ns], &self.sw1[off..off + ns]);
            if sw0
                .iter()
                .zip(sw1)
                .all(|(a, b)| a * b == 0.0 || (a * b).is_nan())
            {
                continue;
            }
            // rates at both ends, when some function keeps its sign
            let rates = sw0.iter().zip(sw1).any(|(a, b)| a * b > 0.0);
            if rates {
                for (x, r) in [(&self.x, &mut self.rate0), (&self.xb, &mut self.rate1)] {
                    let k = self.model.element_state(ei, x, &mut self.eq, &mut self.ev);
                    e.switching_rate(omega, &self.eq[..k], &self.ev[..k], &mut r[..ns]);
                }
            }
            let x0 = &self.x;
            let x1 = &self.xb;
            let nl = &self.model.nl_dofs;
            let (eq, ev, sl) = (&mut self.eq, &mut self.ev, &mut self.sw_local);
            let mut g = |th: f64, j: usize| {
                for (a, &ia) in map.iter().enumerate() {
                    let d = nl[ia];
                    let (q, v) = hermite(th, len, x0[d], x0[n + d], x1[d], x1[n + d]);
                    eq[a] = q;
                    ev[a] = v;
                }
                e.switching(omega, &eq[..k], &ev[..k], &mut sl[..ns]);
                sl[j]
            };
            for j in 0..ns {
                if resting == Some((ei, j)) {
                    continue;
                }
                let slopes = rates.then(|| (self.rate0[j] * len, self.rate1[j] * len));
                let ends = (sw0[j], sw1[j]);
                let Some(theta) = switching_crossing(|th| g(th, j), ends, slopes, ev_tol / len)
                else {
                    continue;
                };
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
    /// meets the surface; with `grazing`, also dips through zero and back
    /// as in [`Self::earliest_crossing`] (the drifts; not after a Newton
    /// failure, whose cause is the crossing into the other side: a dip
    /// split there leaves sub-steps whose implicit equation on a force jump
    /// has no root — the paper's secant case with kf2 = 5e5 at 512
    /// steps/rev failed so).
    pub(super) fn predicted_crossing(&mut self, len: f64, grazing: bool) -> Option<f64> {
        let n = self.model.n;
        let ev_tol = self.event_tol * self.h;
        let omega = self.model.omega;
        let mut best: Option<f64> = None;
        // the surface the motion rests on is held, not crossed
        let resting = self.rest.map(|r| (r.ei, r.j));
        for (ei, (e, map)) in self.elements.iter().zip(&self.model.elem_map).enumerate() {
            let off = self.sw_off[ei];
            let ns = self.sw_off[ei + 1] - off;
            let k = map.len();
            let x0 = &self.x;
            let nl = &self.model.nl_dofs;
            let (eq, ev, sl) = (&mut self.eq, &mut self.ev, &mut self.sw_local);
            let (r0, r1) = (&mut self.rate0, &mut self.rate1);
            // the Taylor state at θ into eq, ev
            let at = |th: f64, eq: &mut [f64], ev: &mut [f64]| {
                let tau = th * len;
                for (a, &ia) in map.iter().enumerate() {
                    let d = nl[ia];
                    eq[a] = x0[d] + x0[n + d] * tau + 0.5 * x0[2 * n + d] * tau * tau;
                    ev[a] = x0[n + d] + x0[2 * n + d] * tau;
                }
            };
            let mut rates_ready = false;
            for j in 0..ns {
                if resting == Some((ei, j)) {
                    continue;
                }
                let s0 = self.sw0[off + j];
                at(1.0, eq, ev);
                e.switching(omega, &eq[..k], &ev[..k], &mut sl[..ns]);
                let s1 = sl[j];
                if grazing && s0 * s1 > 0.0 && !rates_ready {
                    for (th, r) in [(0.0, &mut *r0), (1.0, &mut *r1)] {
                        at(th, eq, ev);
                        e.switching_rate(omega, &eq[..k], &ev[..k], &mut r[..ns]);
                    }
                    rates_ready = true;
                }
                let mut g = |th: f64| {
                    at(th, eq, ev);
                    e.switching(omega, &eq[..k], &ev[..k], &mut sl[..ns]);
                    sl[j]
                };
                let slopes = (grazing && s0 * s1 > 0.0).then(|| (r0[j] * len, r1[j] * len));
                let Some(theta) = switching_crossing(&mut g, (s0, s1), slopes, ev_tol / len) else {
                    continue;
                };
                if best.is_none_or(|b| theta < b) {
                    best = Some(theta);
                    self.crossing_at = (ei, j);
                }
            }
        }
        best
    }

    /// Whether a switching function that keeps its sign at the ends of the
    /// sub-step `x` → `xb` of length `len` (`sw0`, `sw1`) dips through
    /// zero inside by the cubic of its end values and rates (see
    /// [`graze_extremum`]; exact for functions linear in q): the affine
    /// fast paths then leave the step to the general path, which locates
    /// the crossing.
    pub(super) fn grazes(&mut self, len: f64) -> bool {
        let omega = self.model.omega;
        for (ei, e) in self.elements.iter().enumerate() {
            let (o0, o1) = (self.sw_off[ei], self.sw_off[ei + 1]);
            let (sw0, sw1) = (&self.sw0[o0..o1], &self.sw1[o0..o1]);
            if !sw0.iter().zip(sw1).any(|(a, b)| a * b > 0.0) {
                continue;
            }
            let ns = o1 - o0;
            for (x, r) in [(&self.x, &mut self.rate0), (&self.xb, &mut self.rate1)] {
                let k = self.model.element_state(ei, x, &mut self.eq, &mut self.ev);
                e.switching_rate(omega, &self.eq[..k], &self.ev[..k], &mut r[..ns]);
            }
            for j in 0..ns {
                let (m0, m1) = (self.rate0[j] * len, self.rate1[j] * len);
                if graze_extremum(sw0[j], sw1[j], m0, m1).is_some() {
                    return true;
                }
            }
        }
        false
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

    /// Whether an explicit drift over `tau` is stable for the model's
    /// fastest eigenvalue, ρ(A)·τ ≤ `DRIFT_LIMIT` (true when ρ(A) was not
    /// computed: the set-up computes it whenever event drifts can run on
    /// the physical operators). An explicit sub-step of a stiff, nearly
    /// massless mode (ρ(A)·τ ≫ 1) amplifies that mode's round-off at every
    /// located event: such sub-steps are solved implicitly instead.
    pub(super) fn drift_stable(&self, tau: f64) -> bool {
        self.plan
            .computed_rho()
            .is_none_or(|rho| rho.is_nan() || rho * tau <= DRIFT_LIMIT)
    }

    /// The candidate end state's accelerations from the equilibrium with
    /// its forces `fb` at `t1` (the trapezoidal end acceleration in exact
    /// arithmetic, without its cancellation on very short sub-steps).
    pub(super) fn equilibrium_end_acceleration(&mut self, t1: f64) {
        let n = self.model.n;
        let mut acc = std::mem::take(&mut self.xb);
        let (qv, a) = acc.split_at_mut(2 * n);
        self.equilibrium_acceleration_into(t1, qv, &self.fb, a);
        self.xb = acc;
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
        self.equilibrium_end_acceleration(self.t + tau);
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
