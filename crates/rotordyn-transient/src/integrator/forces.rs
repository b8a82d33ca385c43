//! Element evaluation (forces, tangents, switching functions), the
//! forcing phase and the equilibrium accelerations.

use super::*;

impl Integrator<'_> {
    /// Modal propagator: the accelerations of the nonlinear DOFs in `x`
    /// from the modal state (events need them; grid steps do not).
    pub(super) fn ensure_nl_acceleration(&mut self) {
        if self.linear.modal().is_none_or(|md| md.accel_ok) {
            return;
        }
        let sc = self.sincos(self.t);
        let n = self.model.n;
        if let Some(md) = self.linear.modal_mut() {
            // events follow: the state in form z
            md.make_form_z(&self.f0);
            md.nl_acceleration(&self.f0, sc, &mut self.a_nl);
            for (&a, &d) in self.a_nl.iter().zip(&self.model.nl_dofs) {
                self.x[2 * n + d] = a;
            }
            md.accel_ok = true;
        }
    }

    /// Sets the acceleration of the current state from the equilibrium
    /// `M a = F(t) + P f₀ − C_Ω v − K q` (f₀: the current start forces).
    pub(super) fn equilibrium_acceleration(&mut self) {
        let n = self.model.n;
        let mut x = std::mem::take(&mut self.x);
        let (qv, a) = x.split_at_mut(2 * n);
        self.equilibrium_acceleration_into(self.t, qv, &self.f0, a);
        self.x = x;
    }

    /// `a = M⁻¹(F(t) + P f − C_Ω v − K q)` for `qv` = [q; v] and the
    /// nonlinear forces `f`.
    pub(super) fn equilibrium_acceleration_into(
        &self,
        t: f64,
        qv: &[f64],
        f: &[f64],
        a: &mut [f64],
    ) {
        self.plan.acceleration_into(t, qv, f, a);
    }

    /// Loads u, vu from the current state x (for the start force evaluation).
    pub(super) fn gather_start(&mut self) {
        let n = self.model.n;
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            self.u[b] = self.x[d];
            self.vu[b] = self.x[n + d];
        }
    }

    /// Evaluates all elements at (u, vu): forces into `fb`, tangents into
    /// fq, fv (column-major m × m) when `tangents`.
    pub(super) fn eval_forces(&mut self, t: f64, tangents: bool) {
        self.eval_forces_m::<0>(t, tangents)
    }

    /// [`Self::eval_forces`] with the number of nonlinear DOFs known at
    /// compile time when `M > 0` (see [`fixed_m`]).
    pub(super) fn eval_forces_m<const M: usize>(&mut self, t: f64, tangents: bool) {
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        self.fb[..m].fill(0.0);
        if tangents {
            self.fq[..m * m].fill(0.0);
            self.fv[..m * m].fill(0.0);
        }
        let omega = self.model.omega;
        for (e, map) in self.elements.iter().zip(&self.model.elem_map) {
            let k = map.len();
            for (a, &ia) in map.iter().enumerate() {
                self.eq[a] = self.u[ia];
                self.ev[a] = self.vu[ia];
            }
            e.evaluate(
                t,
                omega,
                &self.eq[..k],
                &self.ev[..k],
                &mut self.ef[..k],
                &mut self.edq[..k * k],
                &mut self.edv[..k * k],
            );
            for (a, &ia) in map.iter().enumerate() {
                self.fb[ia] += self.ef[a];
                if tangents {
                    for (b, &ib) in map.iter().enumerate() {
                        self.fq[ia + ib * m] += self.edq[a * k + b];
                        self.fv[ia + ib * m] += self.edv[a * k + b];
                    }
                }
            }
        }
    }

    /// (sin Ωt, cos Ωt), remembered for the last two distinct times: a step
    /// starts where the previous one ended, so most calls are hits (the same
    /// `t` bits give the same values, so results do not depend on the cache).
    pub(super) fn sincos(&mut self, t: f64) -> (f64, f64) {
        for &(tc, s, c) in &self.trig {
            if tc.to_bits() == t.to_bits() {
                return (s, c);
            }
        }
        let (s, c) = (self.model.omega * t).sin_cos();
        self.trig[self.trig_next] = (t, s, c);
        self.trig_next ^= 1;
        (s, c)
    }

    /// Switching functions of every element at the state `x` ([q; v; …]).
    pub(super) fn switching_at(&mut self, x: &[f64], out: &mut [f64]) {
        crate::elements::switching_into(
            self.elements,
            &self.model,
            &self.sw_off,
            x,
            (&mut self.eq, &mut self.ev),
            out,
        );
    }
}
