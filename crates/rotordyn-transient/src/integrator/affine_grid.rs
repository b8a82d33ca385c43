//! The common grid step under the modal propagator, in one pass: every
//! element affine on the current branch, the affine solve's matrices
//! current, and no switching function changing sign over the step.

use super::accept::widen;
use super::newton::grid_velocities;
use super::{Integrator, Tangents, BASE};

impl Integrator<'_> {
    /// One grid step Δt ending at `t_end` on the current affine branch
    /// (see [`Self::affine_solve`]) when it applies: the modal propagator,
    /// every element affine on the current state's branch with its tangents
    /// known (the affine solve's matrices are prepared when they changed),
    /// and no switching function changing sign over the step. It performs the
    /// general path's operations in the same order (the same bits) without
    /// its bookkeeping. Returns false, having committed nothing, when it
    /// does not apply; the general path then takes the step.
    pub(super) fn affine_grid_step(&mut self, t_end: f64) -> bool {
        match self.kernel_m() {
            2 => self.affine_grid_step_m::<2>(t_end),
            3 => self.affine_grid_step_m::<3>(t_end),
            4 => self.affine_grid_step_m::<4>(t_end),
            _ => false,
        }
    }

    fn affine_grid_step_m<const M: usize>(&mut self, t_end: f64) -> bool {
        if !(self.branch_affine && self.tangents_ok) {
            return false;
        }
        let Some(md) = self.linear.modal() else {
            return false;
        };
        let c = md.op(BASE).coef;
        if self.affine.key != Some((BASE, c.h.to_bits(), self.tangent_gen)) {
            // new tangents: the affine solve's matrices first
            self.s_cur[..M * M].copy_from_slice(&md.op(BASE).s[..M * M]);
            if !self.affine_prepare::<M>(BASE, c) {
                return false;
            }
        }
        let (s0, c0) = self.sincos(self.t);
        let (s1, c1) = self.sincos(t_end);
        let Some(md) = self.linear.modal_mut() else {
            return false;
        };
        let n = self.model.n;
        md.predict::<M>(
            BASE,
            &self.f0,
            (c0 + c1, s0 + s1),
            &mut self.u_lin,
            &mut self.v_lin,
        );
        let a1c = c.a1c;
        let nl = &self.model.nl_dofs[..M];
        grid_velocities(
            a1c,
            (&self.x, n),
            nl,
            &self.u_lin[..M],
            &mut self.v_lin[..M],
        );
        let (mut u_lin, mut v_lin) = ([0.0; M], [0.0; M]);
        u_lin.copy_from_slice(&self.u_lin[..M]);
        v_lin.copy_from_slice(&self.v_lin[..M]);
        // the affine solve (see `AffineSolve::step`; q̃ = u_lin here)
        let mut dv = [0.0; M];
        let mut q0 = [0.0; M];
        for b in 0..M {
            dv[b] = v_lin[b] - a1c * u_lin[b] - self.x[n + nl[b]];
            q0[b] = self.x[nl[b]];
        }
        let tangents = (&self.fq0[..M * M], &self.fv0[..M * M], &self.f0[..M]);
        let (mut g, mut u, mut f1) = ([0.0; M], [0.0; M], [0.0; M]);
        self.affine
            .step(tangents, (&dv, &q0), &u_lin, &mut g, (&mut u, &mut f1));
        let mut v = [0.0; M];
        for a in 0..M {
            v[a] = v_lin[a] + a1c * (u[a] - u_lin[a]);
        }
        // switching functions, outputs and state codes at the end state in
        // one call per element; a sign change: the general path
        let omega = self.model.omega;
        let mut crossed = false;
        for (ei, (e, map)) in self.elements.iter().zip(&self.model.elem_map).enumerate() {
            let k = map.len();
            for (a, &ia) in map.iter().enumerate() {
                self.eq[a] = u[ia];
                self.ev[a] = v[ia];
            }
            let (o0, o1) = (self.sw_off[ei], self.sw_off[ei + 1]);
            let sw1 = &mut self.sw1[o0..o1];
            let out = &mut self.out_local[self.out_off[ei]..self.out_off[ei + 1]];
            self.obs_code[ei] = e.observe(t_end, omega, &self.eq[..k], &self.ev[..k], sw1, out);
            crossed |= self.sw0[o0..o1]
                .iter()
                .zip(sw1.iter())
                .any(|(a, b)| a * b < 0.0);
        }
        if crossed {
            return false;
        }
        // the sub-step length as the general path measures it
        let len = t_end - self.t;
        for (b, &d) in nl.iter().enumerate() {
            self.xb[d] = u[b];
            self.xb[n + d] = v[b];
        }
        if self.event_location && self.grazes(len) {
            return false;
        }
        let nl = &self.model.nl_dofs[..M];
        self.fb[..M].copy_from_slice(&f1);
        for (b, &d) in nl.iter().enumerate() {
            self.u[b] = u[b];
            self.q_t[d] = u_lin[b];
            self.v_t[d] = v_lin[b];
        }
        if self.energy_check {
            let Some(md) = self.linear.modal_mut() else {
                return false;
            };
            md.candidate_energy_rows(&self.fb[..M], &mut self.xb);
            self.accumulate_energy(len, t_end);
        }
        // the accept of `accept_m` for a sub-step without a crossing
        let mut affine = true;
        for (ei, e) in self.elements.iter().enumerate() {
            let code = self.obs_code[ei];
            if let Some(slot) = self.state_time[ei].get_mut(code) {
                *slot += len;
            }
            affine &= e.affine_on_state(code);
            let out = &self.out_local[self.out_off[ei]..self.out_off[ei + 1]];
            widen(&mut self.extrema[ei], out);
        }
        self.stats.record_solve(1);
        self.stats.affine_grid_steps += 1;
        self.trace.clear();
        self.sw1_ready = false;
        self.xb_tangents = Tangents::Unchanged;
        self.commit_accept::<M>(len, t_end, affine);
        true
    }
}

#[cfg(test)]
mod tests {
    use crate::elements::elements_from_faults;
    use crate::{Integrator, Start, TransientSettings};

    /// The one-pass affine grid step is the general path's arithmetic: the
    /// paper model through rub and looseness crossings with and without it
    /// gives the same bits (state, counters, state times, extrema, energy).
    #[test]
    fn affine_grid_step_has_the_general_paths_bits() {
        let model = rotordyn_model::presets::get("paper").expect("paper preset");
        let sys = rotordyn_fe::assemble(&model).expect("assembles");
        let elements = elements_from_faults(&sys.faults, &sys.dofs).expect("elements");
        let omega = 4500.0 * std::f64::consts::PI / 30.0;
        let settings = TransientSettings {
            steps_per_period: 512,
            ..Default::default()
        };
        let run = |fast: bool| {
            let mut integ =
                Integrator::new(&sys, omega, &elements, &settings, &Start::Rest).expect("set-up");
            assert!(integ.is_modal());
            integ.affine_grid = fast;
            for _ in 0..40 * 512 {
                integ.step().expect("steps");
            }
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            let st = integ.stats.clone();
            let e = integ.energy_balance().expect("energy kept");
            (
                (bits(&integ.x), bits(&integ.f0)),
                (
                    st.steps,
                    st.substeps,
                    st.events,
                    st.crossings,
                    st.newton_iterations,
                ),
                integ.state_time.iter().map(|v| bits(v)).collect::<Vec<_>>(),
                integ
                    .extrema
                    .iter()
                    .map(|v| v.iter().map(|p| (p.0.to_bits(), p.1.to_bits())).collect())
                    .collect::<Vec<Vec<_>>>(),
                format!("{e:?}"),
                st.affine_grid_steps,
            )
        };
        let (fast, general) = (run(true), run(false));
        // the path was taken, and the run crossed switching surfaces
        assert!(fast.5 > 20 * 512, "{} affine grid steps", fast.5);
        assert_eq!(general.5, 0);
        assert!(fast.1 .3 > 40, "{} crossings", fast.1 .3);
        assert_eq!(fast.0, general.0);
        assert_eq!(fast.1, general.1);
        assert_eq!(fast.2, general.2);
        assert_eq!(fast.3, general.3);
        assert_eq!(fast.4, general.4);
    }
}
