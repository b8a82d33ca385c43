//! The Newton solve of one implicit sub-step on the nonlinear DOFs and
//! the end state it gives (see the module docs of `integrator`).

use super::*;

/// Halvings of one Newton step whose residual did not decrease.
pub(super) const MAX_BACKTRACKS: u32 = 6;

pub(super) struct NewtonFail {
    pub(super) residual: f64,
    pub(super) iterations: usize,
    pub(super) nl_index: usize,
}

impl Integrator<'_> {
    /// Newton solve of one sub-step with the operator `ops[op_idx]`.
    /// On success the candidate end state is in `xb`, its forces in `fb`.
    /// `t1` is the end time of the sub-step (the grid time when it reaches
    /// the grid point, so consecutive steps share the forcing phase bits).
    pub(super) fn solve_substep(&mut self, op_idx: usize, t1: f64) -> Result<u32, NewtonFail> {
        // the Newton systems' small loops unrolled for the usual sizes
        match self.kernel_m() {
            2 => self.solve_substep_m::<2>(op_idx, t1),
            3 => self.solve_substep_m::<3>(op_idx, t1),
            4 => self.solve_substep_m::<4>(op_idx, t1),
            _ => self.solve_substep_m::<0>(op_idx, t1),
        }
    }

    pub(super) fn solve_substep_m<const M: usize>(
        &mut self,
        op_idx: usize,
        t1: f64,
    ) -> Result<u32, NewtonFail> {
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        self.sw1_ready = false;
        let sc0 = self.sincos(self.t);
        let sc1 = self.sincos(t1);
        let nl = &self.model.nl_dofs;
        let c = match &mut self.linear {
            Linear::Modal(md) => {
                // q̃, ṽ of the nonlinear DOFs: the linear prediction, so that
                // v(u) = ṽ + (2/h)(u − q̃) is the trapezoidal end velocity
                md.predict::<M>(
                    op_idx,
                    &self.f0,
                    (sc0.1 + sc1.1, sc0.0 + sc1.0),
                    &mut self.u_lin,
                    &mut self.v_lin,
                );
                let op = md.op(op_idx);
                if op_idx == BASE {
                    grid_velocities(
                        op.coef.a1c,
                        (&self.x, self.model.n),
                        nl,
                        &self.u_lin,
                        &mut self.v_lin,
                    );
                }
                for (b, &d) in nl.iter().enumerate() {
                    self.q_t[d] = self.u_lin[b];
                    self.v_t[d] = self.v_lin[b];
                }
                self.s_cur[..m * m].copy_from_slice(&op.s[..m * m]);
                op.coef
            }
            Linear::Physical(p) => {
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
                for (b, &d) in nl.iter().enumerate() {
                    self.u_lin[b] = self.q_lin[d];
                }
                self.s_cur[..m * m].copy_from_slice(&op.s[..m * m]);
                op.coef
            }
        };
        let w = 1.0 + c.alpha;
        let mut iters: u32 = 0;
        self.trace.clear();
        if m > 0 {
            if self.branch_affine && self.tangents_ok && self.affine_solve::<M>(op_idx, c) {
                self.finish_substep::<M>(op_idx);
                self.end_switching();
                let crossed = self.sw0.iter().zip(&self.sw1).any(|(a, b)| a * b < 0.0);
                if !crossed {
                    self.sw1_ready = true;
                    self.xb_tangents = Tangents::Unchanged;
                    self.trace.clear();
                    return Ok(1);
                }
                // the step leaves the branch: full Newton below
            }
            // Full Newton starts from u = u_lin + (1+α) S f₁ with the force
            // extrapolated linearly in time from the last two accepted
            // states, f₁ ≈ f₀ + (h/h₋)(f₀ − f₋) (O(h²) instead of O(h) for
            // f₁ ≈ f₀: fewer iterations in sustained contact), else f₁ ≈ f₀.
            let ratio = c.h / self.f_prev_len;
            let extrapolate = ratio.is_finite() && ratio > 0.0 && ratio <= 2.0;
            for a in 0..m {
                let mut acc = self.u_lin[a];
                for b in 0..m {
                    let fe = if extrapolate {
                        self.f0[b] + ratio * (self.f0[b] - self.f_prev[b])
                    } else {
                        self.f0[b]
                    };
                    acc += w * self.s_cur[a + b * m] * fe;
                }
                self.u[a] = acc;
            }
            let (tol_r, tol_i) = self.newton_tolerances();
            let mut converged = false;
            let mut last_res = f64::INFINITY;
            let mut worst_idx = 0;
            let mut prev_rn = f64::INFINITY;
            let mut lambda = 1.0;
            let mut backtracks = 0;
            for it in 0..=self.newton.max_iterations {
                for (b, &d) in self.model.nl_dofs.iter().enumerate() {
                    self.vu[b] = self.v_t[d] + c.a1c * (self.u[b] - self.q_t[d]);
                }
                self.eval_forces_m::<M>(t1, true);
                let mut rn: f64 = 0.0;
                for a in 0..m {
                    let mut sf = 0.0;
                    for b in 0..m {
                        sf += self.s_cur[a + b * m] * self.fb[b];
                    }
                    let r = self.u[a] - self.u_lin[a] - w * sf;
                    self.res[a] = r;
                    if r.abs() > rn || r.is_nan() {
                        rn = r.abs();
                        worst_idx = a;
                    }
                }
                // Backtracking: a full Newton step that did not reduce the
                // residual (stiff regularised friction near rolling, a kink
                // overshot) is halved along the same direction, up to
                // MAX_BACKTRACKS times, before a new tangent is taken.
                if it > 0
                    && rn > tol_r
                    && (rn >= prev_rn || rn.is_nan())
                    && backtracks < MAX_BACKTRACKS
                {
                    backtracks += 1;
                    lambda *= 0.5;
                    for a in 0..m {
                        self.u[a] = self.u_guess[a] + lambda * self.du[a];
                    }
                    continue;
                }
                backtracks = 0;
                lambda = 1.0;
                prev_rn = rn;
                self.trace.push(rn);
                last_res = rn;
                // Converged residual: estimate the next increment with the
                // previous factorisation (the tangent barely changes) before
                // paying for a new one.
                if it > 0 && rn <= tol_r {
                    for a in 0..m {
                        self.du[a] = -self.res[a];
                    }
                    lu_solve(&self.jac, m, &self.piv, &mut self.du);
                    let dn = self.du.iter().fold(0.0_f64, |acc, &x| acc.max(x.abs()));
                    if dn <= tol_i {
                        converged = true;
                        iters = it as u32;
                        break;
                    }
                }
                // J = I − (1+α) S (Fq + a1c Fv)
                for b in 0..m {
                    for a in 0..m {
                        let mut acc = 0.0;
                        for l in 0..m {
                            acc += self.s_cur[a + l * m]
                                * (self.fq[l + b * m] + c.a1c * self.fv[l + b * m]);
                        }
                        self.jac[a + b * m] = if a == b { 1.0 } else { 0.0 } - w * acc;
                    }
                }
                if !lu_in_place(&mut self.jac, m, &mut self.piv) {
                    break;
                }
                for a in 0..m {
                    self.du[a] = -self.res[a];
                }
                lu_solve(&self.jac, m, &self.piv, &mut self.du);
                let dn = self.du.iter().fold(0.0_f64, |acc, &x| {
                    if x.abs() > acc || x.is_nan() {
                        x.abs()
                    } else {
                        acc
                    }
                });
                if rn <= tol_r && dn <= tol_i {
                    converged = true;
                    iters = it as u32;
                    break;
                }
                if !rn.is_finite() || !dn.is_finite() || it == self.newton.max_iterations {
                    break;
                }
                self.u_guess[..m].copy_from_slice(&self.u[..m]);
                for a in 0..m {
                    self.u[a] += self.du[a];
                }
            }
            if !converged {
                return Err(NewtonFail {
                    residual: last_res / self.length_scale,
                    iterations: self.newton.max_iterations,
                    nl_index: worst_idx,
                });
            }
        }
        self.finish_substep::<M>(op_idx);
        self.xb_tangents = Tangents::Buffers;
        Ok(iters)
    }

    /// Newton tolerances (residual, increment) of a sub-step from its start
    /// guess `u` and linear prediction `u_lin`: relative to the step
    /// increment of the nonlinear DOFs (an error R in q₁ is an acceleration
    /// error R/(βh²): relative to the increment it stays scale-free as h
    /// shrinks), floored at 1e3·ε·|u| (rounding of u itself).
    #[inline]
    pub(super) fn newton_tolerances(&self) -> (f64, f64) {
        let mut inc: f64 = 0.0;
        let mut mag: f64 = 0.0;
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            inc = inc
                .max((self.u[b] - self.x[d]).abs())
                .max((self.u_lin[b] - self.x[d]).abs());
            mag = mag.max(self.u[b].abs()).max(self.x[d].abs());
        }
        let floor = 1e3 * f64::EPSILON * mag;
        (
            (self.newton.tol_residual * inc).max(floor),
            (self.newton.tol_increment * inc).max(floor),
        )
    }

    /// End state of a solved sub-step: `q₁ = q_lin + (1+α) Z f₁` (the
    /// nonlinear DOFs then set to the Newton solution `u`), then
    /// `a₁ = (q₁ − q̃)/(βh²)` and `v₁ = ṽ + γh a₁` — for the trapezoidal
    /// rule the same velocity as `v₁ = 2(q₁ − q₀)/h − v₀`.
    pub(super) fn finish_substep<const M: usize>(&mut self, op_idx: usize) {
        let n = self.model.n;
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        let p = match &mut self.linear {
            Linear::Modal(md) => {
                // z₁ = z̃ + κ w(P f₁); the nonlinear DOFs at the Newton solution
                // with the trapezoidal velocity; the energy integrals' rows
                let c = md.op(op_idx).coef;
                md.finish(op_idx, &self.fb[..m]);
                for (b, &d) in self.model.nl_dofs.iter().enumerate() {
                    let u = self.u[b];
                    self.xb[d] = u;
                    self.xb[n + d] = self.v_t[d] + c.a1c * (u - self.q_t[d]);
                }
                if self.energy_check {
                    md.candidate_energy_rows(&self.fb[..m], &mut self.xb);
                }
                return;
            }
            Linear::Physical(p) => p,
        };
        let op = &p.ops[op_idx];
        let c = op.coef;
        let w = 1.0 + c.alpha;
        let (qb, rest) = self.xb.split_at_mut(n);
        let (vb, ab) = rest.split_at_mut(n);
        for b in 0..m {
            self.fw[b] = w * self.fb[b];
        }
        let gh = c.a1c / c.a0c; // γ h
        let (q_lin, q_t, v_t) = (&self.q_lin[..n], &self.q_t[..n], &self.v_t[..n]);
        let z = &op.z[..n * m];
        // q₁ = q_lin + Σ_b (1+α) f_b Z_b (short columns: no SIMD dispatch)
        qb.copy_from_slice(q_lin);
        for (b, &fbw) in self.fw[..m].iter().enumerate() {
            if fbw != 0.0 {
                for (qi, &zi) in qb.iter_mut().zip(&z[b * n..(b + 1) * n]) {
                    *qi += zi * fbw;
                }
            }
        }
        // nonlinear DOFs exactly at the Newton solution
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            qb[d] = self.u[b];
        }
        if c.trapezoidal {
            // v₁ = 2(q₁ − q₀)/h − v₀: the trapezoidal velocity without the
            // start acceleration (which cancels), so its rounding does not
            // enter the velocity
            let (q0, v0) = (&self.x[..n], &self.x[n..2 * n]);
            let start = q0.iter().zip(v0).zip(q_t);
            for (((a1, v1), &q1), ((&q0, &v0), &qt)) in
                ab.iter_mut().zip(vb.iter_mut()).zip(qb.iter()).zip(start)
            {
                *a1 = c.a0c * (q1 - qt);
                *v1 = c.a1c * (q1 - q0) - v0;
            }
        } else {
            for (((a1, v1), &q1), (&qt, &vt)) in ab
                .iter_mut()
                .zip(vb.iter_mut())
                .zip(qb.iter())
                .zip(q_t.iter().zip(v_t))
            {
                *a1 = c.a0c * (q1 - qt);
                *v1 = vt + gh * *a1;
            }
        }
    }
}

/// The grid prediction's velocities of the nonlinear DOFs `nl` from its
/// displacements `u_lin` by the trapezoidal rule, `ṽ = a₁(q̃ − q₀) − v₀`
/// (a₁ = 2/Δt; q₀, v₀ from the state `x` = [q; q̇; …] of n DOFs).
#[inline]
pub(super) fn grid_velocities(
    a1c: f64,
    (x, n): (&[f64], usize),
    nl: &[usize],
    u_lin: &[f64],
    v_lin: &mut [f64],
) {
    for ((v, &u), &d) in v_lin.iter_mut().zip(u_lin).zip(nl) {
        *v = a1c * (u - x[d]) - x[n + d];
    }
}
