//! The walks over one grid step: on the event lattice (explicit drifts
//! inside a cell) and the free walk with refactorised sub-steps and step
//! cutting.

use super::*;

/// Modal propagator, event approach: an implicit sub-step aimed at a located
/// crossing ends this fraction of its length short of it (the implicit end
/// state differs from the Hermite interpolant the crossing was located on
/// by ≈ 4e-4 of a step), and the rest, at most a few thousandths of a step,
/// is an explicit second-order Taylor drift of the modal state onto the
/// surface (local error O(τ³)): one implicit re-solve per crossing instead
/// of three or four.
const APPROACH_MARGIN: f64 = 2e-3;

/// Shortest located split (fraction of Δt) approached that way; shorter
/// ones are re-solved implicitly.
const APPROACH_MIN: f64 = 1e-3;

impl Integrator<'_> {
    /// One grid step on the lattice (see [`Self::step`]); needs the drift
    /// operators.
    pub(super) fn walk_lattice(&mut self, t_end: f64) -> Result<(), TransientError> {
        let t_k = self.t;
        let cells_n = self.linear.cells();
        let cell = self.h / cells_n as f64;
        let lattice_t = |i: u32| {
            if i >= cells_n {
                t_end
            } else {
                t_k + i as f64 * cell
            }
        };
        // rounding of t itself: long runs make ulp(t) exceed 1e-10 Δt
        let tiny = 1e-10 * self.h + 8.0 * f64::EPSILON * t_end.abs();
        let ev_tol = self.event_tol * self.h;
        let mut events_here = 0;
        let mut start_reinit = false;
        // lattice point at or before `t`, and whether `t` is on it
        let mut pos: u32 = 0;
        let mut on_lattice = true;
        // lattice point the next implicit sub-step aims at
        let mut target = cells_n;
        // the crossing lies in the current cell: drift through it
        let mut in_cell = false;
        // the crossing lies in the cell after the current sub-step
        let mut cell_next = false;
        let mut fallback: Option<f64> = None;
        while t_end - self.t > tiny {
            if in_cell || !on_lattice {
                let i_next = pos + 1;
                let t_next = lattice_t(i_next);
                let len = t_next - self.t;
                if self.event_location && events_here < self.max_events && len > ev_tol {
                    if let Some(theta) = self.predicted_crossing(len, true) {
                        let split = theta * len;
                        if split > ev_tol {
                            let t_event = self.t + split;
                            let tau = split - 0.5 * ev_tol;
                            let t1 = self.t + tau;
                            self.explicit_drift(tau, t1);
                            self.end_switching();
                            self.accept(tau, t1);
                            events_here += 1;
                            if self.try_rest() {
                                self.located(t_event);
                                return self.walk_resting(t_end, events_here);
                            }
                            self.reinit_after_event(10.0 * ev_tol);
                            self.located(t_event);
                            self.stats.substeps += 1;
                            on_lattice = false;
                            in_cell = true;
                            continue;
                        }
                    }
                }
                if len > tiny {
                    self.explicit_drift(len, t_next);
                    self.end_switching();
                    self.accept(len, t_next);
                    self.stats.substeps += 1;
                } else {
                    self.t = t_next;
                }
                pos = i_next;
                on_lattice = true;
                in_cell = false;
                start_reinit = false;
                continue;
            }
            let op_idx = if pos == 0 && target == cells_n {
                BASE
            } else {
                self.lattice_op(target - pos)?
            };
            let t1 = lattice_t(target);
            let len = t1 - self.t;
            // lattice cell of a crossing at t_c, within this sub-step
            let cell_of = |t_c: f64| -> u32 {
                let j = ((t_c - t_k) / cell).floor();
                if j.is_finite() && j > pos as f64 {
                    (j as u32).min(target - 1)
                } else {
                    pos
                }
            };
            match self.solve_substep(op_idx, t1) {
                Err(fail) => {
                    // A force jump inside the step can leave the implicit
                    // equation without a root: predict the crossing on the
                    // old-side Taylor trajectory and stop short of it.
                    if self.event_location && events_here < self.max_events {
                        if let Some(theta) = self.predicted_crossing(len, false) {
                            let split = theta * len;
                            if split > ev_tol {
                                (target, cell_next, in_cell) =
                                    aim_at(cell_of(self.t + split), pos, cells_n);
                                continue;
                            }
                        }
                    }
                    self.stats.cuts += 1;
                    if self.max_cuts == 0 {
                        return Err(self.newton_failed(&fail, len, 0));
                    }
                    fallback = Some(0.5 * len);
                    break;
                }
                Ok(iters) => {
                    self.stats.record_solve(iters);
                    if !self.sw1.is_empty() {
                        self.end_switching();
                        if self.event_location && events_here < self.max_events {
                            if let Some(theta) = self.earliest_crossing(len) {
                                let split = theta * len;
                                if split > ev_tol {
                                    (target, cell_next, in_cell) =
                                        aim_at(cell_of(self.t + split), pos, cells_n);
                                    continue;
                                } else if !start_reinit {
                                    // the crossing is at the start: switch the start
                                    // force to the new side and redo the sub-step
                                    self.reinit_after_event(10.0 * ev_tol);
                                    start_reinit = true;
                                    continue;
                                }
                            }
                        }
                    }
                    if op_idx != BASE {
                        self.stats.substeps += 1;
                    }
                    self.accept(len, t1);
                    start_reinit = false;
                    pos = target;
                    target = cells_n;
                    if cell_next {
                        in_cell = true;
                        cell_next = false;
                    }
                }
            }
        }
        if let Some(try_len) = fallback {
            self.walk(t_end, try_len, 1, false, events_here)?;
        }
        Ok(())
    }

    /// Index in the physical operators of the lattice operator for
    /// `cells`·Δt/(cells per grid step)
    /// (1 ≤ `cells` < cells per grid step), factorised on first use.
    pub(super) fn lattice_op(&mut self, cells: u32) -> Result<usize, TransientError> {
        let Linear::Physical(p) = &mut self.linear else {
            return Err(TransientError::InvalidSetting {
                field: "propagator",
                value: "modal".into(),
                allowed: "the event lattice runs on the physical step operators",
            });
        };
        let slot = p.lattice_idx[cells as usize];
        if slot != 0 {
            return Ok(slot);
        }
        let (gamma, beta, alpha) = self.scheme;
        let len = self.h * cells as f64 / p.cells as f64;
        let op = StepOperator::grid(&self.model, len, gamma, beta, alpha)?;
        p.ops.push(op);
        let idx = p.ops.len() - 1;
        p.lattice_idx[cells as usize] = idx;
        Ok(idx)
    }

    /// The error for a Newton failure that step cutting could not cure.
    pub(super) fn newton_failed(&self, fail: &NewtonFail, dt: f64, cuts: usize) -> TransientError {
        let ei = self
            .model
            .elem_map
            .iter()
            .position(|map| map.contains(&fail.nl_index))
            .unwrap_or(0);
        TransientError::NewtonFailed {
            t: self.t,
            dt,
            cuts,
            residual: fail.residual,
            iterations: fail.iterations,
            element: self
                .elements
                .get(ei)
                .map(|e| e.name().to_string())
                .unwrap_or_default(),
        }
    }

    /// Steps from `t` to `t_end` with sub-steps of `try_len` (the grid
    /// operator when `first` and `try_len` = Δt, else the refactorised
    /// scratch operator): a crossing shortens the sub-step to end on the
    /// switching surface; a Newton failure halves it (up to
    /// `max_step_cuts`, `depth` halvings so far) for the rest of the step.
    /// Used for every step when the explicit drift of the lattice path is
    /// not stable for the model's fastest eigenvalue, and after a Newton
    /// failure on the lattice.
    pub(super) fn walk(
        &mut self,
        t_end: f64,
        mut try_len: f64,
        mut depth: usize,
        mut first: bool,
        mut events_here: usize,
    ) -> Result<(), TransientError> {
        // rounding of t itself: long runs make ulp(t) exceed 1e-10 Δt
        let tiny = 1e-10 * self.h + 8.0 * f64::EPSILON * t_end.abs();
        let ev_tol = self.event_tol * self.h;
        let mut at_event = false;
        let mut start_reinit = false;
        // modal propagator: the crossing time the sub-step being solved is
        // aimed short of (`aim`), and after it is accepted (`approach`), see
        // `APPROACH_MARGIN`
        let mut aim: Option<f64> = None;
        let mut approach: Option<f64> = None;
        loop {
            let rem = t_end - self.t;
            if rem <= tiny {
                return Ok(());
            }
            if let Some(t_c) = approach.take() {
                // the surface lies just ahead: drift onto it explicitly
                let window = (2.0 * (t_c - self.t)).min(rem);
                if window > ev_tol {
                    self.ensure_nl_acceleration();
                    if let Some(theta) = self.predicted_crossing(window, true) {
                        let tau = theta * window - 0.5 * ev_tol;
                        if tau > 0.5 * ev_tol {
                            let t1 = self.t + tau;
                            self.modal_drift(tau, t1);
                            self.end_switching();
                            self.accept(tau, t1);
                            self.reinit_after_event(10.0 * ev_tol);
                            self.stats.substeps += 1;
                            start_reinit = true;
                            try_len = t_end - self.t;
                            continue;
                        }
                    }
                }
                // no crossing on the drift trajectory: step on implicitly
                try_len = t_end - self.t;
                continue;
            }
            if try_len > rem - tiny {
                try_len = rem;
            }
            let use_base = first && (try_len - self.h).abs() <= tiny;
            first = false;
            match &mut self.linear {
                Linear::Modal(md) => {
                    if !use_base {
                        md.set_scratch_length(try_len);
                    }
                }
                Linear::Physical(p) => {
                    if !use_base
                        && try_len >= 1e-3 * self.h
                        && !p.ops[SCRATCH].refactor(&self.model, try_len)
                    {
                        return Err(TransientError::Singular {
                            what: format!("effective matrix K_eff at dt = {try_len:e} s"),
                        });
                    }
                }
            }
            // Sub-steps much shorter than Δt lose the acceleration to
            // cancellation in (q₁ − q̃)/(βh²): drift them with Taylor instead
            // (the modal step has no such cancellation).
            let drift = !use_base
                && try_len < 1e-3 * self.h
                && !self.linear.is_modal()
                && self.drift_stable(try_len);
            let t1 = if try_len == rem {
                t_end
            } else {
                self.t + try_len
            };
            let result = if drift {
                self.drift_substep(try_len);
                Ok(0)
            } else {
                let r = self.solve_substep(if use_base { BASE } else { SCRATCH }, t1);
                if r.is_ok() && !use_base && try_len < 1e-3 * self.h && !self.linear.is_modal() {
                    // a short implicit sub-step of a stiff model (no stable
                    // drift): its end acceleration from the equilibrium
                    // instead of the cancelling (q₁ − q̃)/(βh²)
                    self.equilibrium_end_acceleration(t1);
                }
                r
            };
            match result {
                Err(fail) => {
                    // the aimed-short sub-step did not solve: no approach
                    aim = None;
                    if self.event_location && events_here < self.max_events {
                        self.ensure_nl_acceleration();
                        if let Some(theta) = self.predicted_crossing(try_len, false) {
                            let split = theta * try_len;
                            if split > ev_tol {
                                events_here += 1;
                                self.located(self.t + split);
                                try_len = split - 0.5 * ev_tol;
                                at_event = true;
                                continue;
                            }
                        }
                    }
                    depth += 1;
                    self.stats.cuts += 1;
                    if depth > self.max_cuts {
                        return Err(self.newton_failed(&fail, try_len, depth - 1));
                    }
                    try_len *= 0.5;
                    continue;
                }
                Ok(iters) => {
                    self.stats.record_solve(iters);
                    if !self.sw1.is_empty() {
                        self.end_switching();
                        if self.event_location && events_here < self.max_events {
                            if let Some(theta) = self.earliest_crossing(try_len) {
                                let split = theta * try_len;
                                if split > ev_tol {
                                    // end the sub-step just before the surface, so its
                                    // end force is the old side's limit (a sub-step
                                    // ending past it, however little, would carry the
                                    // new side's force over the whole sub-step in the
                                    // trapezoidal average: an O(len·jump) error for a
                                    // force jump); a crossing counts once however many
                                    // re-solves it takes to end before it
                                    if !at_event && aim.is_none() {
                                        events_here += 1;
                                        self.located(self.t + split);
                                    }
                                    if self.linear.is_modal() && split > APPROACH_MIN * self.h {
                                        // end the implicit sub-step a little short of
                                        // the surface, then drift onto it
                                        try_len = split * (1.0 - APPROACH_MARGIN);
                                        aim = Some(self.t + split);
                                        at_event = false;
                                        continue;
                                    }
                                    aim = None;
                                    try_len = split - 0.5 * ev_tol;
                                    at_event = true;
                                    continue;
                                } else if !start_reinit {
                                    self.reinit_after_event(10.0 * ev_tol);
                                    start_reinit = true;
                                    continue;
                                }
                            }
                        }
                    }
                    if !use_base {
                        self.stats.substeps += 1;
                    }
                    let done = try_len;
                    let t_done = if done == t_end - self.t {
                        t_end
                    } else {
                        self.t + done
                    };
                    self.accept(done, t_done);
                    start_reinit = false;
                    approach = aim.take();
                    if at_event {
                        if self.try_rest() {
                            return self.walk_resting(t_end, events_here);
                        }
                        self.reinit_after_event(10.0 * ev_tol);
                        at_event = false;
                        start_reinit = true;
                    }
                    try_len = if depth > 0 {
                        self.h / (1u64 << depth.min(62)) as f64
                    } else {
                        t_end - self.t
                    };
                }
            }
        }
    }
}

/// Where the lattice walk goes after a crossing located in cell `j` of a
/// sub-step from lattice point `pos`: `(target, cell_next, in_cell)`. A
/// later cell shortens the sub-step to end at its lattice point (the drift
/// through the cell follows); the current cell is drifted through at once.
fn aim_at(j: u32, pos: u32, cells: u32) -> (u32, bool, bool) {
    if j > pos {
        (j, true, false)
    } else {
        (cells, false, true)
    }
}
