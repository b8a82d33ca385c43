//! Resting on a force jump under Newmark: the Filippov sliding mode on the
//! grid (physical step operators).
//!
//! At a switching surface `s = q_d − c = 0` where an element's force on DOF
//! d jumps from `F⁻` (side s < 0) to `F⁺` (s > 0) (see
//! [`crate::NonlinearElement::force_jump`]), the law is set-valued on the
//! surface. With `a₀` the acceleration of d with that element's force on d
//! left out and `μ = (M⁻¹P)_dd > 0` the acceleration of a unit force on
//! it, the force that holds the DOF on the surface is `λ = −a₀/μ`; when
//! `F⁺ < λ < F⁻` both sides push the state into the surface and the motion
//! bounces on it with excursions that shrink under damping toward resting
//! there (module docs of `crate::reference::rest` for the Zeno argument).
//!
//! **Capture rule** (the grid's version of the reference integrator's):
//! at a located crossing of such a surface, when λ is inside the interval
//! and the next bounce — the excursion past the surface and the one back,
//! each lasting `2|q̇_d|/|q̈_d|` on its side (the field reverses q̇_d on
//! both sides while λ holds) — would last less than κ·Δt on both sides (κ
//! = [`crate::TransientSettings::rest_capture`], default 1): shorter than
//! one grid step, below what the step can resolve, the state is put on
//! the surface (`q_d = c`, `q̇_d = 0`, `q̈_d = 0`) and rests. The skipped
//! bounces are O(κ²Δt²) high and carry O(κ²Δt²) kinetic energy, and the
//! threshold falls with Δt, so the rest converges to the exact sliding
//! motion. Both sides count: a short excursion into the stiff side
//! followed by a long one back (a nearly elastic bounce the step
//! resolves) is followed, not captured — capturing it would turn an
//! elastic bounce into an inelastic stop (the paper's secant case k_r =
//! 5e6 N/m at 4500 rpm bounces ≈ 160 times per revolution that way and
//! lifts off with the bounces still resolvable).
//!
//! **Resting sub-steps**: the Newton unknown of the resting DOF is λ
//! instead of its displacement, which stays `c`: the residual
//! `u − u_lin − (1+α) S f(u, v(u))` keeps its m rows with
//! `f_b = f_b^other + λ`, and the Jacobian's column b is `−(1+α) S e_b`.
//! With `q₀ = c`, `q̇₀ = q̈₀ = 0` the step map gives `q̇₁ = q̈₁ = 0`
//! exactly (trapezoidal and every Newmark β, γ), so the DOF stays on the
//! surface.
//!
//! **Leaving**: when λ leaves the interval over a sub-step, the sub-step
//! is re-taken to end where it reaches the end (λ interpolated linearly
//! over the sub-step) and the motion leaves to that end's side: λ reaching
//! `F⁻` leaves below (s < 0), reaching `F⁺` above.
//!
//! Only the physical propagator rests (the modal propagator keeps modal
//! coordinates a projection would have to rebuild; a law with a force jump
//! selects the physical propagator under `auto`).

use super::*;

/// Rests and rest time of one switching surface (its crossings are
/// counted with every other surface's).
#[derive(Clone, Copy, Debug, Default)]
pub(crate) struct RestCount {
    pub rests: u64,
    pub rest_time: f64,
}

/// A rest on one force-jump surface.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Rest {
    /// Element and its switching function.
    pub ei: usize,
    pub j: usize,
    /// The element's local DOF normal to the surface, its nonlinear index
    /// and its global DOF.
    pub a: usize,
    pub b: usize,
    pub d: usize,
    /// Displacement of d on the surface (m or rad).
    pub c: f64,
    /// The one-sided forces (F⁻, F⁺).
    pub below: f64,
    pub above: f64,
    /// λ at the current state and at the candidate end state.
    pub lambda0: f64,
    pub lambda1: f64,
}

impl Rest {
    /// Whether λ holds the DOF: both sides push into the surface.
    fn holds(&self, lambda: f64) -> bool {
        lambda > self.above && lambda < self.below
    }
}

impl Integrator<'_> {
    /// At a located crossing of the surface `crossing_at` (the state just
    /// before it, its forces the old side's): starts resting when the
    /// capture rule holds; returns whether it did.
    pub(super) fn try_rest(&mut self) -> bool {
        if self.rest_capture <= 0.0 || self.linear.is_modal() || self.rest.is_some() {
            return false;
        }
        let (ei, j) = self.crossing_at;
        let n = self.model.n;
        let omega = self.model.omega;
        let e = &self.elements[ei];
        let k = self
            .model
            .element_state(ei, &self.x, &mut self.eq, &mut self.ev);
        let Some(jump) = e.force_jump(j, omega, &self.eq[..k], &self.ev[..k]) else {
            return false;
        };
        let b = self.model.elem_map[ei][jump.dof];
        let d = self.model.nl_dofs[b];
        let mu = self.plan.minv_p_column(b)[d];
        if mu.is_nan() || mu <= 0.0 || jump.above >= jump.below {
            return false;
        }
        // the acceleration of d without the element's force on it
        self.set_u_from_state();
        let f_elem = self.element_force(ei, jump.dof, self.t);
        let a_free = self.x[2 * n + d] - mu * f_elem;
        let lambda = -a_free / mu;
        // a bounce: the excursion past the surface and the one back, each
        // lasting 2|q̇_d|/|q̈_d| on its side (the field reverses q̇_d on both
        // sides while λ holds)
        let v = self.x[n + d].abs();
        let slowest = (a_free + mu * jump.above)
            .abs()
            .min((a_free + mu * jump.below).abs());
        let duration = 2.0 * v / slowest;
        if !(lambda > jump.above && lambda < jump.below)
            || duration.is_nan()
            || duration >= self.rest_capture * self.h
        {
            return false;
        }
        // onto the surface: s_j = q_d − c
        let s = self.sw0[self.sw_off[ei] + j];
        let c = self.x[d] - s;
        self.x[d] = c;
        self.x[n + d] = 0.0;
        self.rest = Some(Rest {
            ei,
            j,
            a: jump.dof,
            b,
            d,
            c,
            below: jump.below,
            above: jump.above,
            lambda0: f64::NAN,
            lambda1: f64::NAN,
        });
        self.set_u_from_state();
        self.eval_forces(self.t, false);
        self.hold_forces();
        self.after_projection();
        self.rest_counts[self.sw_off[ei] + j].rests += 1;
        true
    }

    /// The nonlinear DOFs' Newton buffers `u`, `vu` at the current state.
    fn set_u_from_state(&mut self) {
        let n = self.model.n;
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            self.u[b] = self.x[d];
            self.vu[b] = self.x[n + d];
        }
    }

    /// The force of element `ei` on its local DOF `a` at `u`, `vu` (and its
    /// tangent row into `edq`, `edv`).
    fn element_force(&mut self, ei: usize, a: usize, t: f64) -> f64 {
        let map = &self.model.elem_map[ei];
        let k = map.len();
        for (l, &il) in map.iter().enumerate() {
            self.eq[l] = self.u[il];
            self.ev[l] = self.vu[il];
        }
        self.elements[ei].evaluate(
            t,
            self.model.omega,
            &self.eq[..k],
            &self.ev[..k],
            &mut self.ef[..k],
            &mut self.edq[..k * k],
            &mut self.edv[..k * k],
        );
        self.ef[a]
    }

    /// Resting: the start forces `f0` from `fb` (all elements at `u`,
    /// `vu`) with the resting element's force on d replaced by the holding
    /// force λ, and the accelerations from the equilibrium (`q̈_d = 0`).
    pub(super) fn hold_forces(&mut self) {
        let Some(r) = self.rest else {
            return;
        };
        let n = self.model.n;
        let m = self.model.nl_dofs.len();
        let f_elem = self.element_force(r.ei, r.a, self.t);
        self.fb[r.b] -= f_elem;
        self.f0[..m].copy_from_slice(&self.fb[..m]);
        self.equilibrium_acceleration();
        let mp = self.plan.minv_p_column(r.b);
        let lambda = -self.x[2 * n + r.d] / mp[r.d];
        for (ai, &mpi) in self.x[2 * n..3 * n].iter_mut().zip(mp) {
            *ai += lambda * mpi;
        }
        self.x[2 * n + r.d] = 0.0;
        self.f0[r.b] += lambda;
        if let Some(r) = &mut self.rest {
            r.lambda0 = lambda;
        }
    }

    /// After the state was moved (a rest's projection or its end): the
    /// switching functions of the start, no force history, no tangents.
    fn after_projection(&mut self) {
        let x = std::mem::take(&mut self.x);
        let mut sw0 = std::mem::take(&mut self.sw0);
        self.switching_at(&x, &mut sw0);
        self.x = x;
        self.sw0 = sw0;
        self.f_prev_len = f64::NAN;
        self.tangents_ok = false;
        self.branch_affine = false;
    }

    /// Newton solve of one resting sub-step with the physical operator
    /// `ops[op_idx]` ending at `t1`: unknowns the other nonlinear DOFs'
    /// displacements and λ (module docs). On success the candidate end
    /// state is in `xb`, its forces (λ included) in `fb`, λ in
    /// `rest.lambda1`.
    pub(super) fn solve_resting(&mut self, op_idx: usize, t1: f64) -> Result<u32, NewtonFail> {
        let Some(r) = self.rest else {
            return Err(NewtonFail {
                residual: f64::NAN,
                iterations: 0,
                nl_index: 0,
            });
        };
        let m = self.model.nl_dofs.len();
        self.sw1_ready = false;
        let sc0 = self.sincos(self.t);
        let sc1 = self.sincos(t1);
        let Linear::Physical(p) = &mut self.linear else {
            return Err(NewtonFail {
                residual: f64::NAN,
                iterations: 0,
                nl_index: r.b,
            });
        };
        let op = &mut p.ops[op_idx];
        op.predict(
            &self.model,
            &self.x,
            sc0,
            sc1,
            &self.f0,
            &mut self.q_lin,
            &mut self.q_t,
            &mut self.v_t,
        );
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            self.u_lin[b] = self.q_lin[d];
        }
        self.s_cur[..m * m].copy_from_slice(&op.s[..m * m]);
        let c = op.coef;
        let w = 1.0 + c.alpha;
        // start: the linear prediction plus the start forces' response
        for a in 0..m {
            let mut acc = self.u_lin[a];
            for l in 0..m {
                acc += w * self.s_cur[a + l * m] * self.f0[l];
            }
            self.u[a] = acc;
        }
        let mut lambda = r.lambda0;
        let (tol_r, tol_i) = self.newton_tolerances();
        // λ's increment is compared in displacement units: S_bb·Δλ
        let s_bb = self.s_cur[r.b + r.b * m].abs();
        let mut last_res = f64::INFINITY;
        let mut worst = r.b;
        self.trace.clear();
        for it in 0..=self.newton.max_iterations {
            self.u[r.b] = r.c;
            for (b, &d) in self.model.nl_dofs.iter().enumerate() {
                self.vu[b] = self.v_t[d] + c.a1c * (self.u[b] - self.q_t[d]);
            }
            self.eval_forces(t1, true);
            // the resting element's force on d (and its tangent row) out,
            // λ in
            let f_elem = self.element_force(r.ei, r.a, t1);
            let map = &self.model.elem_map[r.ei];
            let k = map.len();
            self.fb[r.b] += lambda - f_elem;
            for (l, &il) in map.iter().enumerate() {
                self.fq[r.b + il * m] -= self.edq[r.a * k + l];
                self.fv[r.b + il * m] -= self.edv[r.a * k + l];
            }
            let mut rn: f64 = 0.0;
            for a in 0..m {
                let mut sf = 0.0;
                for l in 0..m {
                    sf += self.s_cur[a + l * m] * self.fb[l];
                }
                let res = self.u[a] - self.u_lin[a] - w * sf;
                self.res[a] = res;
                if res.abs() > rn || res.is_nan() {
                    rn = res.abs();
                    worst = a;
                }
            }
            self.trace.push(rn);
            last_res = rn;
            // J: column l ≠ b as in the free solve, column b ∂R/∂λ = −w S e_b
            for l in 0..m {
                for a in 0..m {
                    let v = if l == r.b {
                        -w * self.s_cur[a + r.b * m]
                    } else {
                        let mut acc = 0.0;
                        for q in 0..m {
                            acc += self.s_cur[a + q * m]
                                * (self.fq[q + l * m] + c.a1c * self.fv[q + l * m]);
                        }
                        if a == l {
                            1.0 - w * acc
                        } else {
                            -w * acc
                        }
                    };
                    self.jac[a + l * m] = v;
                }
            }
            if !lu_in_place(&mut self.jac, m, &mut self.piv) {
                break;
            }
            for a in 0..m {
                self.du[a] = -self.res[a];
            }
            lu_solve(&self.jac, m, &self.piv, &mut self.du);
            let mut dn: f64 = 0.0;
            for a in 0..m {
                let x = if a == r.b {
                    self.du[a] * s_bb
                } else {
                    self.du[a]
                };
                if x.abs() > dn || x.is_nan() {
                    dn = x.abs();
                }
            }
            if rn <= tol_r && dn <= tol_i {
                let iters = it as u32;
                self.u[r.b] = r.c;
                self.finish_substep::<0>(op_idx);
                let n = self.model.n;
                self.xb[n + r.d] = 0.0;
                self.xb[2 * n + r.d] = 0.0;
                self.xb_tangents = Tangents::None;
                if let Some(rest) = &mut self.rest {
                    rest.lambda1 = lambda;
                }
                return Ok(iters);
            }
            if !rn.is_finite() || !dn.is_finite() {
                break;
            }
            for a in 0..m {
                if a == r.b {
                    lambda += self.du[a];
                } else {
                    self.u[a] += self.du[a];
                }
            }
        }
        Err(NewtonFail {
            residual: last_res / self.length_scale,
            iterations: self.newton.max_iterations,
            nl_index: worst,
        })
    }

    /// Resting: the fraction θ ∈ [0, 1] of the sub-step just solved at
    /// which λ (linear from `lambda0` to `lambda1`) leaves the interval,
    /// and whether it leaves above; `None` while it holds.
    fn rest_exit(&self) -> Option<(f64, bool)> {
        let r = self.rest.as_ref()?;
        if r.holds(r.lambda1) {
            return None;
        }
        let up = r.lambda1 <= r.above;
        let bound = if up { r.above } else { r.below };
        let theta = (bound - r.lambda0) / (r.lambda1 - r.lambda0);
        Some((
            if theta.is_finite() {
                theta.clamp(0.0, 1.0)
            } else {
                1.0
            },
            up,
        ))
    }

    /// Ends the rest: the motion leaves to the side `up` (s > 0) or below,
    /// placed a few roundings onto it so the law reads that side; forces
    /// and accelerations of the new side.
    fn leave_rest(&mut self, up: bool) {
        let Some(r) = self.rest.take() else {
            return;
        };
        let off = self.sw_off[r.ei] + r.j;
        let step = (4.0 * f64::EPSILON * r.c.abs()).max(f64::MIN_POSITIVE);
        let sign = if up { 1.0 } else { -1.0 };
        let mut x = std::mem::take(&mut self.x);
        let mut sw = std::mem::take(&mut self.sw0);
        for i in 1..=64 {
            x[r.d] = r.c + sign * step * i as f64;
            self.switching_at(&x, &mut sw);
            if sw[off] * sign > 0.0 {
                break;
            }
        }
        self.x = x;
        self.sw0 = sw;
        self.set_u_from_state();
        self.eval_forces(self.t, false);
        let m = self.model.nl_dofs.len();
        self.f0[..m].copy_from_slice(&self.fb[..m]);
        self.equilibrium_acceleration();
        self.after_projection();
    }

    /// Rests, rest time (s) of switching function `j` of element `ei`.
    pub(crate) fn rest_count(&self, ei: usize, j: usize) -> (u64, f64) {
        let c = self.rest_counts[self.sw_off[ei] + j];
        (c.rests, c.rest_time)
    }

    /// The holding force λ while resting on a force jump (N or N·m; see the
    /// module docs), `None` otherwise.
    pub fn resting_force(&self) -> Option<f64> {
        self.rest.map(|r| r.lambda0)
    }

    /// Steps from `t` to the grid point `t_end` while resting: resting
    /// sub-steps (the grid operator for a whole grid step, else the
    /// refactorised scratch operator), shortened to end before another
    /// surface's crossing or where λ leaves its interval; after leaving,
    /// the free walk does the rest of the step.
    pub(super) fn walk_resting(
        &mut self,
        t_end: f64,
        mut events_here: usize,
    ) -> Result<(), TransientError> {
        let tiny = 1e-10 * self.h + 8.0 * f64::EPSILON * t_end.abs();
        let ev_tol = self.event_tol * self.h;
        let mut try_len = t_end - self.t;
        let mut depth = 0;
        // the sub-step was shortened to end before a crossing (time and
        // surface) or where λ leaves (and to which side)
        let mut at_event: Option<(f64, (usize, usize))> = None;
        let mut exiting: Option<bool> = None;
        loop {
            let rem = t_end - self.t;
            if rem <= tiny {
                return Ok(());
            }
            if try_len > rem - tiny {
                try_len = rem;
            }
            let use_base = (try_len - self.h).abs() <= tiny;
            if !use_base {
                if let Linear::Physical(p) = &mut self.linear {
                    if !p.ops[SCRATCH].refactor(&self.model, try_len) {
                        return Err(TransientError::Singular {
                            what: format!("effective matrix K_eff at dt = {try_len:e} s"),
                        });
                    }
                }
            }
            let t1 = if try_len == rem {
                t_end
            } else {
                self.t + try_len
            };
            let op = if use_base { BASE } else { SCRATCH };
            let iters = match self.solve_resting(op, t1) {
                Ok(iters) => iters,
                Err(fail) => {
                    depth += 1;
                    self.stats.cuts += 1;
                    if depth > self.max_cuts {
                        return Err(self.newton_failed(&fail, try_len, depth - 1));
                    }
                    try_len *= 0.5;
                    at_event = None;
                    exiting = None;
                    continue;
                }
            };
            self.stats.record_solve(iters);
            if try_len < 1e-3 * self.h {
                // short sub-step: the end acceleration from the equilibrium
                self.equilibrium_end_acceleration(t1);
                let n = self.model.n;
                if let Some(r) = self.rest {
                    self.xb[2 * n + r.d] = 0.0;
                }
            }
            self.end_switching();
            let cross =
                if at_event.is_none() && self.event_location && events_here < self.max_events {
                    self.earliest_crossing(try_len)
                        .map(|th| th * try_len)
                        .filter(|&s| s > ev_tol)
                } else {
                    None
                };
            let exit = if exiting.is_none() {
                self.rest_exit()
            } else {
                None
            };
            match (cross, exit) {
                (Some(split), ex) if ex.is_none_or(|(th, _)| split <= th * try_len) => {
                    at_event = Some((self.t + split, self.crossing_at));
                    exiting = None;
                    try_len = split - 0.5 * ev_tol;
                    continue;
                }
                (_, Some((theta, up))) => {
                    let split = theta * try_len;
                    if split <= ev_tol {
                        self.leave_rest(up);
                        return self.walk(t_end, t_end - self.t, 0, false, events_here);
                    }
                    if theta < 1.0 {
                        try_len = split;
                        at_event = None;
                        exiting = Some(up);
                        continue;
                    }
                    exiting = Some(up);
                }
                _ => {}
            }
            if !use_base {
                self.stats.substeps += 1;
            }
            let t_done = if try_len == t_end - self.t {
                t_end
            } else {
                self.t + try_len
            };
            self.accept(try_len, t_done);
            if let Some(r) = &mut self.rest {
                self.rest_counts[self.sw_off[r.ei] + r.j].rest_time += try_len;
                r.lambda0 = r.lambda1;
            }
            if let Some(up) = exiting.take() {
                self.leave_rest(up);
                return self.walk(t_end, t_end - self.t, 0, false, events_here);
            }
            if let Some((t_event, at)) = at_event.take() {
                events_here += 1;
                self.crossing_at = at;
                self.located(t_event);
                self.reinit_after_event(10.0 * ev_tol);
                self.hold_forces();
            }
            try_len = if depth > 0 {
                self.h / (1u64 << depth.min(62)) as f64
            } else {
                t_end - self.t
            };
        }
    }
}
