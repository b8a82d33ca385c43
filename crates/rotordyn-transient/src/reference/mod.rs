//! A reference integrator independent of Newmark: adaptive, error-
//! controlled explicit Runge–Kutta on the first-order form
//!
//! ```text
//! ẏ = [q̇; M⁻¹(F(t) + P f(q, q̇, t) − C_Ω q̇ − K q)],   y = [q; q̇],
//! ```
//!
//! with the Dormand–Prince 5(4) pair (module `tableau`), local error control
//! `‖e‖ ≤ 1` in the weighted RMS norm with weights
//! `rtol·max(|y_i|, ŷ)`, ŷ the largest |q_j| (for a displacement) or |q̇_j|
//! (for a velocity) of the run so far, floored at 1e-9·L and 1e-9·L·Ω_ref
//! (L the elements' length scale, Ω_ref = 2π/period): the tolerance is
//! relative to the motion's amplitude, whatever the units' scale, and the
//! step controller
//! `h ← h·min(5, max(0.2, 0.9‖e‖^(−1/5)))`, and event location at every
//! element's switching functions: a step whose end lies across a surface
//! is located on the step's cubic Hermite interpolant (Illinois on each
//! changed function, the earliest wins) and re-taken to end just before it
//! (½ of the event tolerance short), so no step integrates across a kink or
//! a force jump; the next step then starts with the derivative of the side
//! the motion heads to (forces evaluated a further ½ tolerance along the
//! trajectory). Steps also end exactly on every grid point `t₀ + kΔt`, so
//! the observers of [`crate::observe`] see the same grid as under Newmark.
//!
//! It is the second algorithm against which Newmark's results are checked:
//! different discretisation (explicit, adaptive, fifth order), different
//! event handling, the same model and elements. On a surface where a
//! law's force jumps (the secant looseness law at y = δ), bounces that
//! accumulate come to rest on it with the equivalent force inside the
//! jump (the Filippov sliding mode, module `rest`), counted per surface
//! in the summary. Not for stiff models (the step is bounded by the
//! explicit stability limit, |hλ| ≲ 3.3 for the fastest mode) nor for
//! accumulations it cannot rest on (the run stops with an error after
//! `max_steps` internal steps per grid step).
//!
//! Accuracy: the global error is proportional to `rtol` (tested on the
//! Jeffcott rotor's closed-form response and the VALIDATION.md T2 periods).

mod rest;
mod tableau;

use crate::elements::NonlinearElement;
use crate::error::TransientError;
use crate::events::illinois;
use crate::integrator::{Plan, StepOutcome};
use crate::model::LinearModel;
use crate::observe::Stepper;
use crate::settings::{Start, TransientSettings};
use rest::Resting;
pub(crate) use rest::SurfaceCount;
use std::sync::Arc;
use tableau::{A, B, B_HAT, C};

/// Settings of the reference integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReferenceSettings {
    /// Relative tolerance of the local error (–), in [1e-13, 1e-3].
    pub rtol: f64,
    /// Most internal steps in one grid step before the run is stopped
    /// (≥ 1).
    pub max_steps: usize,
    /// Capture threshold of a rest on a force jump, κ in (0, 1e6]: bounces
    /// whose next excursion past the surface would be lower than
    /// κ·rtol·(the displacement scale) come to rest (module `rest`).
    pub rest_capture: f64,
}

impl Default for ReferenceSettings {
    fn default() -> Self {
        Self {
            rtol: 1e-10,
            max_steps: 100_000,
            rest_capture: 1.0,
        }
    }
}

/// Counters of a reference run.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReferenceStats {
    /// Grid steps.
    pub grid_steps: u64,
    /// Accepted internal steps.
    pub accepted: u64,
    /// Rejected internal steps (error too large).
    pub rejected: u64,
    /// Located switching crossings.
    pub events: u64,
}

/// The reference integrator (see the module docs).
pub struct ReferenceIntegrator<'e> {
    plan: Arc<Plan>,
    elements: &'e [Box<dyn NonlinearElement>],
    rtol: f64,
    max_steps: usize,
    /// Running maxima of |q| and |q̇| (the error weights' floors, see the
    /// module docs).
    y_max: [f64; 2],
    h_grid: f64,
    t_origin: f64,
    k: u64,
    t: f64,
    /// State [q; q̇] and its derivative (2n each).
    y: Vec<f64>,
    dy: Vec<f64>,
    /// Length of the next internal step (s).
    h_next: f64,
    ev_tol: f64,
    stages: Vec<Vec<f64>>,
    y_stage: Vec<f64>,
    y_new: Vec<f64>,
    err: Vec<f64>,
    sw0: Vec<f64>,
    sw1: Vec<f64>,
    sw_off: Vec<usize>,
    // element work
    eq: Vec<f64>,
    ev: Vec<f64>,
    ef: Vec<f64>,
    edq: Vec<f64>,
    edv: Vec<f64>,
    sl: Vec<f64>,
    /// Nonlinear forces on the nonlinear DOFs (m).
    f_nl: Vec<f64>,
    out: Vec<f64>,
    stats: ReferenceStats,
    /// Time in each state, per element (s).
    pub(crate) state_time: Vec<Vec<f64>>,
    /// Per element, per output: (min, max) at the internal steps' ends.
    pub(crate) extrema: Vec<Vec<(f64, f64)>>,
    /// Per switching function (at `sw_off`): crossings and rests.
    pub(crate) surfaces: Vec<SurfaceCount>,
    /// The surface of the last located crossing (element, function).
    crossed: (usize, usize),
    /// The rest on a force jump, if resting.
    rest: Option<Resting>,
    /// λ of the last right-hand side evaluated while resting.
    rest_lambda: f64,
    /// Capture threshold κ (–).
    rest_capture: f64,
}

impl<'e> ReferenceIntegrator<'e> {
    /// The integrator on `plan` (a full, unreduced model) with `elements`,
    /// the time grid of `settings` (period, steps per period, event
    /// tolerance) and the start `start`.
    pub fn with_plan(
        plan: &Arc<Plan>,
        elements: &'e [Box<dyn NonlinearElement>],
        settings: &TransientSettings,
        start: &Start,
        reference: &ReferenceSettings,
    ) -> Result<Self, TransientError> {
        settings.validate()?;
        if !(reference.rtol >= 1e-13 && reference.rtol <= 1e-3) {
            return Err(TransientError::InvalidSetting {
                field: "rtol",
                value: format!("{}", reference.rtol),
                allowed: "1e-13 <= rtol <= 1e-3",
            });
        }
        if !(reference.rest_capture > 0.0 && reference.rest_capture <= 1e6) {
            return Err(TransientError::InvalidSetting {
                field: "rest_capture",
                value: format!("{}", reference.rest_capture),
                allowed: "0 < rest_capture <= 1e6",
            });
        }
        if reference.max_steps == 0 {
            return Err(TransientError::InvalidSetting {
                field: "max_steps",
                value: "0".into(),
                allowed: ">= 1",
            });
        }
        plan.check(elements, None)?;
        if plan.reduction().is_some() {
            return Err(TransientError::InvalidSetting {
                field: "reduction",
                value: format!("{:?}", plan.reduction()),
                allowed: "the reference integrator runs the full model (reduction = None)",
            });
        }
        let model = plan.model();
        let omega = model.omega;
        let period = settings.period(omega)?;
        let n = model.n;
        let (mut t0, mut y) = (0.0, vec![0.0; 2 * n]);
        if let Start::State { t0_s, q, v } = start {
            if q.len() != n || v.len() != n {
                return Err(TransientError::DimensionMismatch {
                    what: "start state q, v",
                    expected: n,
                    got: q.len().min(v.len()),
                });
            }
            if !t0_s.is_finite() || q.iter().chain(v).any(|x| !x.is_finite()) {
                return Err(TransientError::InvalidSetting {
                    field: "start",
                    value: "non-finite entry".into(),
                    allowed: "finite t0, q, v",
                });
            }
            t0 = *t0_s;
            y[..n].copy_from_slice(q);
            y[n..].copy_from_slice(v);
        }
        let scale = crate::elements::length_scale(elements).unwrap_or(1e-3);
        let w_ref = 2.0 * std::f64::consts::PI / period;
        let amax = |v: &[f64]| v.iter().fold(0.0_f64, |a, &b| a.max(b.abs()));
        let y_max = [
            amax(&y[..n]).max(1e-9 * scale),
            amax(&y[n..]).max(1e-9 * scale * w_ref),
        ];
        let kmax = elements.iter().map(|e| e.dofs().len()).max().unwrap_or(0);
        let sw_off = crate::elements::switching_offsets(elements);
        let nsw = sw_off[elements.len()];
        let swmax = elements.iter().map(|e| e.n_switching()).max().unwrap_or(0);
        let h_grid = period / settings.steps_per_period as f64;
        let mut me = Self {
            plan: plan.clone(),
            elements,
            rtol: reference.rtol,
            max_steps: reference.max_steps,
            y_max,
            h_grid,
            t_origin: t0,
            k: 0,
            t: t0,
            dy: vec![0.0; 2 * n],
            y,
            h_next: h_grid,
            ev_tol: settings.event_tolerance * h_grid,
            stages: vec![vec![0.0; 2 * n]; 7],
            y_stage: vec![0.0; 2 * n],
            y_new: vec![0.0; 2 * n],
            err: vec![0.0; 2 * n],
            sw0: vec![0.0; nsw],
            sw1: vec![0.0; nsw],
            sw_off,
            eq: vec![0.0; kmax],
            ev: vec![0.0; kmax],
            ef: vec![0.0; kmax],
            edq: vec![0.0; kmax * kmax],
            edv: vec![0.0; kmax * kmax],
            sl: vec![0.0; swmax],
            f_nl: vec![0.0; model.nl_dofs.len()],
            out: vec![
                0.0;
                elements
                    .iter()
                    .map(|e| e.output_specs().len())
                    .max()
                    .unwrap_or(0)
            ],
            stats: ReferenceStats::default(),
            state_time: crate::elements::state_time_slots(elements),
            extrema: crate::elements::extrema_slots(elements),
            surfaces: vec![SurfaceCount::default(); nsw],
            crossed: (0, 0),
            rest: None,
            rest_lambda: f64::NAN,
            rest_capture: reference.rest_capture,
        };
        me.refresh_start();
        Ok(me)
    }

    /// The derivative `dy` and the switching functions `sw0` of the current
    /// state (at the start, and after a rest's projection or its end).
    fn refresh_start(&mut self) {
        let y = self.y.clone();
        let mut dy = std::mem::take(&mut self.dy);
        self.rhs(self.t, &y, &mut dy);
        self.dy = dy;
        let mut sw = std::mem::take(&mut self.sw0);
        self.switching(&y, &mut sw);
        self.sw0 = sw;
    }

    /// The counters so far.
    pub fn stats(&self) -> ReferenceStats {
        self.stats
    }

    /// Grid step Δt (s).
    pub fn dt(&self) -> f64 {
        self.h_grid
    }

    /// Time of the run's start (s).
    pub fn start_time(&self) -> f64 {
        self.t_origin
    }

    /// While the motion rests on a force jump: the equivalent force λ on
    /// the resting DOF (N or N·m), inside the jump's interval (module
    /// `rest`); `None` otherwise.
    pub fn resting_force(&self) -> Option<f64> {
        self.rest.map(|_| self.rest_lambda)
    }

    /// Acceleration of the current state (n).
    pub fn a(&self) -> &[f64] {
        &self.dy[self.plan.model().n..]
    }

    /// `out = ẏ(t, y)`.
    fn rhs(&mut self, t: f64, y: &[f64], out: &mut [f64]) {
        let model: &LinearModel = self.plan.model();
        let n = model.n;
        let omega = model.omega;
        out[..n].copy_from_slice(&y[n..]);
        let f = &mut self.f_nl;
        f.fill(0.0);
        for (ei, (e, map)) in self.elements.iter().zip(&model.elem_map).enumerate() {
            let k = model.element_state(ei, y, &mut self.eq, &mut self.ev);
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
                if !self.rest.is_some_and(|r| r.ei == ei && r.a == a) {
                    f[ia] += self.ef[a];
                }
            }
        }
        self.plan.acceleration_into(t, y, f, &mut out[n..]);
        if let Some(r) = &self.rest {
            // the equivalent force keeps the resting DOF on its surface
            let mp = self.plan.minv_p_column(r.b);
            let lambda = -out[n + r.d] / mp[r.d];
            for (o, &m) in out[n..].iter_mut().zip(mp) {
                *o += lambda * m;
            }
            out[n + r.d] = 0.0;
            self.rest_lambda = lambda;
        }
    }

    /// Switching functions of every element at `y` into `out`.
    fn switching(&mut self, y: &[f64], out: &mut [f64]) {
        crate::elements::switching_into(
            self.elements,
            self.plan.model(),
            &self.sw_off,
            y,
            (&mut self.eq, &mut self.ev),
            out,
        );
    }

    /// One Dormand–Prince step of length `h` from the current state into
    /// `y_new` (its derivative in `stages[6]`); returns the weighted RMS
    /// norm of the local error estimate.
    fn try_step(&mut self, h: f64) -> f64 {
        let nn = self.y.len();
        let mut stages = std::mem::take(&mut self.stages);
        stages[0].copy_from_slice(&self.dy);
        let mut ys = std::mem::take(&mut self.y_stage);
        for s in 1..7 {
            for i in 0..nn {
                let mut acc = 0.0;
                for (j, st) in stages.iter().enumerate().take(s) {
                    acc += A[s][j] * st[i];
                }
                ys[i] = self.y[i] + h * acc;
            }
            let t_stage = if s >= 5 {
                self.t + h
            } else {
                self.t + C[s] * h
            };
            let mut out = std::mem::take(&mut stages[s]);
            self.rhs(t_stage, &ys, &mut out);
            stages[s] = out;
        }
        // stage 7 was evaluated at y₁ (the last row of A is B)
        self.y_new.copy_from_slice(&ys);
        let n = nn / 2;
        let mut sum = 0.0;
        for i in 0..nn {
            let mut e = 0.0;
            for (s, st) in stages.iter().enumerate() {
                e += (B[s] - B_HAT[s]) * st[i];
            }
            self.err[i] = h * e;
            let floor = self.y_max[usize::from(i >= n)];
            let w = self.rtol * self.y[i].abs().max(self.y_new[i].abs()).max(floor);
            sum += (self.err[i] / w).powi(2);
        }
        self.stages = stages;
        self.y_stage = ys;
        (sum / nn as f64).sqrt()
    }

    /// Earliest crossing fraction θ ∈ (0, 1) of a switching function over
    /// the step of length `h` just tried (`sw1` filled), on the cubic
    /// Hermite interpolant of the step.
    fn earliest_crossing(&mut self, h: f64) -> Option<f64> {
        let model = self.plan.model();
        let n = model.n;
        let mut best: Option<f64> = None;
        for (ei, (e, map)) in self.elements.iter().zip(&model.elem_map).enumerate() {
            let (o0, o1) = (self.sw_off[ei], self.sw_off[ei + 1]);
            let k = map.len();
            for j in 0..o1 - o0 {
                let (s0, s1) = (self.sw0[o0 + j], self.sw1[o0 + j]);
                if s0 * s1 >= 0.0 || s0.is_nan() || s1.is_nan() {
                    continue;
                }
                let (y0, f0, y1, f1) = (&self.y, &self.dy, &self.y_new, &self.stages[6]);
                let (eq, ev, sl) = (&mut self.eq, &mut self.ev, &mut self.sl);
                let theta = illinois(
                    |th| {
                        let h00 = (2.0 * th - 3.0) * th * th + 1.0;
                        let h10 = ((th - 2.0) * th + 1.0) * th;
                        let h01 = (3.0 - 2.0 * th) * th * th;
                        let h11 = (th - 1.0) * th * th;
                        let at = |i: usize| {
                            h00 * y0[i] + h10 * h * f0[i] + h01 * y1[i] + h11 * h * f1[i]
                        };
                        for (a, &ia) in map.iter().enumerate() {
                            let d = model.nl_dofs[ia];
                            eq[a] = at(d);
                            ev[a] = at(n + d);
                        }
                        e.switching(model.omega, &eq[..k], &ev[..k], &mut sl[..o1 - o0]);
                        sl[j]
                    },
                    s0,
                    s1,
                );
                if best.is_none_or(|b| theta < b) {
                    best = Some(theta);
                    self.crossed = (ei, j);
                }
            }
        }
        best
    }

    /// Accepts the step just tried: the state moves to its end at `t_end`.
    /// `landed`: the step was aimed to end just before a surface, so the
    /// next step starts with the derivative of the side the motion heads
    /// to (the forces ½ event tolerance further along the trajectory; a
    /// change of O(tolerance) for a continuous law, the jump for one that
    /// jumps).
    fn accept(&mut self, t_end: f64, landed: bool) {
        self.bookkeeping(t_end - self.t, t_end);
        if let Some(r) = &mut self.rest {
            self.surfaces[self.sw_off[r.ei] + r.j].rest_time += t_end - self.t;
            r.lambda0 = self.rest_lambda;
        }
        std::mem::swap(&mut self.y, &mut self.y_new);
        let n = self.y.len() / 2;
        for (i, &x) in self.y.iter().enumerate() {
            let m = &mut self.y_max[usize::from(i >= n)];
            *m = m.max(x.abs());
        }
        std::mem::swap(&mut self.sw0, &mut self.sw1);
        self.t = t_end;
        self.stats.accepted += 1;
        if landed {
            let nn = self.y.len();
            let dt = self.ev_tol;
            let mut ahead = std::mem::take(&mut self.y_stage);
            for i in 0..nn {
                ahead[i] = self.y[i] + dt * self.stages[6][i];
            }
            let mut d = std::mem::take(&mut self.dy);
            self.rhs(self.t, &ahead, &mut d);
            // the velocity rows stay the state's own
            d[..nn / 2].copy_from_slice(&self.y[nn / 2..]);
            self.dy = d;
            self.y_stage = ahead;
        } else {
            self.dy.copy_from_slice(&self.stages[6]);
        }
    }

    /// State times and output extrema for the step of length `len` ending
    /// at `t_end` in `y_new` (its end state's branch: a step never crosses a
    /// surface).
    fn bookkeeping(&mut self, len: f64, t_end: f64) {
        let model = self.plan.model();
        for (ei, e) in self.elements.iter().enumerate() {
            let k = model.element_state(ei, &self.y_new, &mut self.eq, &mut self.ev);
            let code = e.state_code(&self.eq[..k], &self.ev[..k]);
            if let Some(slot) = self.state_time[ei].get_mut(code) {
                *slot += len;
            }
            let out = &mut self.out[..self.extrema[ei].len()];
            e.outputs(t_end, model.omega, &self.eq[..k], &self.ev[..k], out);
            for (slot, &val) in self.extrema[ei].iter_mut().zip(out.iter()) {
                slot.0 = slot.0.min(val);
                slot.1 = slot.1.max(val);
            }
        }
    }

    /// Advances one grid step (see the module docs).
    pub fn step(&mut self) -> Result<StepOutcome, TransientError> {
        let before = self.stats;
        let t_end = self.t_origin + (self.k + 1) as f64 * self.h_grid;
        let tiny = 1e-12 * self.h_grid + 8.0 * f64::EPSILON * t_end.abs();
        // the length of a step re-taken to end just before a located
        // surface, or where a rest's force reaches an end of its interval
        let mut aim: Option<(f64, Aim)> = None;
        // the last accepted step landed on a surface: a crossing at the
        // start of the next one is that surface's
        let mut landed = false;
        let mut steps = 0usize;
        while t_end - self.t > tiny {
            steps += 1;
            if steps > self.max_steps {
                return Err(TransientError::InvalidSetting {
                    field: "max_steps",
                    value: format!(
                        "{} internal steps in one grid step at t = {:.6e} s (h = {:.3e} s)",
                        self.max_steps, self.t, self.h_next
                    ),
                    allowed: "a motion the reference integrator can follow: not stiff, \
                              and no accumulation of crossings it cannot rest on (a \
                              continuous law's grazing, a velocity-level jump)",
                });
            }
            let rem = t_end - self.t;
            let aimed = aim.take();
            let want = aimed.map_or(self.h_next, |(len, _)| len);
            let (h, t1, clipped) = if want >= rem - tiny {
                (rem, t_end, true)
            } else {
                (want, self.t + want, false)
            };
            let err = self.try_step(h);
            if !err.is_finite() || err > 1.0 {
                self.stats.rejected += 1;
                self.h_next = h * step_factor(err).min(1.0);
                continue;
            }
            let mut sw1 = std::mem::take(&mut self.sw1);
            let y1 = std::mem::take(&mut self.y_new);
            self.switching(&y1, &mut sw1);
            self.y_new = y1;
            self.sw1 = sw1;
            let exit = if matches!(aimed, Some((_, Aim::Exit))) {
                None
            } else {
                self.rest_exit()
            };
            let crossing = self.earliest_crossing(h);
            if let Some(theta) = exit.filter(|&te| crossing.is_none_or(|tc| te <= tc)) {
                let split = theta * h;
                if split > self.ev_tol {
                    aim = Some((split, Aim::Exit));
                } else {
                    // the force leaves its interval at the start
                    self.leave_rest();
                }
                continue;
            }
            if let Some(theta) = crossing {
                let split = theta * h;
                if split > self.ev_tol {
                    // re-take the step to end just before the surface
                    aim = Some((split - 0.5 * self.ev_tol, Aim::Crossing));
                    continue;
                }
                // the crossing is at the start: the step carries over it
                let counted = !landed;
                if counted {
                    self.count_crossing();
                }
                landed = false;
                self.accept(t1, false);
                self.control(h, err, clipped);
                if counted && self.rest.is_none() {
                    let (ei, j) = self.crossed;
                    self.try_capture(ei, j);
                }
                continue;
            }
            landed = matches!(aimed, Some((_, Aim::Crossing)));
            if landed {
                self.count_crossing();
            }
            self.accept(t1, landed);
            match aimed {
                None => self.control(h, err, clipped),
                Some((_, Aim::Exit)) => self.leave_rest(),
                Some((_, Aim::Crossing)) => {
                    let (ei, j) = self.crossed;
                    if self.rest.is_none() && self.try_capture(ei, j) {
                        landed = false;
                    }
                }
            }
        }
        self.t = t_end;
        self.k += 1;
        self.stats.grid_steps += 1;
        let st = self.stats;
        Ok(StepOutcome {
            t: self.t,
            k: self.k,
            substeps: st.accepted - before.accepted,
            events: st.events - before.events,
            cuts: st.rejected - before.rejected,
            crossings: st.events - before.events,
            newton_iterations: 0,
            affine: false,
        })
    }

    /// Counts a located crossing (of the surface in `crossed`).
    fn count_crossing(&mut self) {
        self.stats.events += 1;
        let (ei, j) = self.crossed;
        self.surfaces[self.sw_off[ei] + j].crossings += 1;
    }

    /// The step controller after an accepted step of length `h` with error
    /// norm `err` (`clipped`: shortened to end on the grid point, which
    /// must not shrink the next step).
    fn control(&mut self, h: f64, err: f64, clipped: bool) {
        let next = h * step_factor(err);
        self.h_next = if clipped { self.h_next.max(next) } else { next }.min(self.h_grid);
    }
}

impl Stepper for ReferenceIntegrator<'_> {
    fn advance(&mut self) -> Result<StepOutcome, TransientError> {
        self.step()
    }

    fn time(&self) -> f64 {
        self.t
    }

    fn omega(&self) -> f64 {
        self.plan.model().omega
    }

    fn q(&self) -> &[f64] {
        &self.y[..self.y.len() / 2]
    }

    fn v(&self) -> &[f64] {
        &self.y[self.y.len() / 2..]
    }

    fn sync(&mut self) {}

    fn sync_rows(&mut self, _rows: &[usize]) {}

    fn is_lean(&self) -> bool {
        false
    }

    fn nonlinear_rows_within(&self, bound: f64) -> bool {
        let n = self.y.len() / 2;
        self.plan
            .model()
            .nl_dofs
            .iter()
            .all(|&d| self.y[d].abs() <= bound && self.y[n + d].is_finite())
    }

    fn q_bound(&mut self) -> f64 {
        f64::NAN
    }

    fn energy(&self) -> f64 {
        let n = self.y.len() / 2;
        let (t, p) = self.plan.model().energies(&self.y[..n], &self.y[n..]);
        t + p
    }

    fn nonlinear_dofs(&self) -> &[usize] {
        &self.plan.model().nl_dofs
    }
}

/// What a re-taken step is aimed at.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Aim {
    /// To end just before a located crossing.
    Crossing,
    /// To end where a rest's force reaches an end of its interval.
    Exit,
}

/// The step-size factor for a local error norm `err`: 0.9·err^(−1/5)
/// within [0.2, 5] (0.2 for a non-finite error, 5 for a zero one).
fn step_factor(err: f64) -> f64 {
    if !err.is_finite() {
        0.2
    } else if err > 0.0 {
        (0.9 * err.powf(-0.2)).clamp(0.2, 5.0)
    } else {
        5.0
    }
}
