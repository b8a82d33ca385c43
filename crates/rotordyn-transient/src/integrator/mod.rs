//! The stepping engine: implicit Newmark-β / HHT-α with full Newton on the
//! nonlinear DOFs, event location at switching surfaces and step cutting.
//!
//! One grid step `[t_k, t_k + Δt]`:
//! 1. try the whole remaining interval with the pre-factorised base operator
//!    (or the scratch operator for a shorter sub-step);
//! 2. Newton on the m nonlinear DOFs `u`:
//!    `R(u) = u − u_lin − (1+α) S f(u, v(u)) = 0`, `v(u) = ṽ_m + γ/(βh)(u − q̃_m)`,
//!    Jacobian `I − (1+α) S (∂f/∂q + γ/(βh) ∂f/∂q̇)`; converged when both
//!    ‖R‖∞ and the next Newton increment are below their tolerances (× the
//!    element length scale L);
//! 3. if Newton fails: halve the sub-step (up to `max_step_cuts` times);
//! 4. if a switching function changes sign over the sub-step: locate the
//!    crossing fraction θ on the Hermite interpolant, retry the sub-step with
//!    length θ·h (so the step ends on the switching surface), then continue
//!    to the grid point: the grid stays aligned and the kink or jump no longer
//!    lies inside a step, which keeps the method second order;
//! 5. accept: `q₁ = q_lin + (1+α) Z f₁`, `a₁ = (q₁ − q̃)/(βh²)`, `v₁ = ṽ + γ h a₁`.
//!
//! The linear prediction `u_lin`, `S` and the end state come from the
//! physical step operators (`operator`) or, for average acceleration, from
//! the modal propagator (`modal`, see [`crate::Propagator`]); the Newton
//! solve, event location and bookkeeping above are shared. Under the modal
//! propagator only the nonlinear DOFs' rows of the state are kept current;
//! [`Integrator::step`] reconstructs the rest after every step, the
//! driver's `advance` / `sync` only when it reads them.
//!
//! Nothing allocates inside [`Integrator::step`].
//!
//! Layout: the state-independent operators are a shared [`Plan`] (`plan`);
//! this file holds the integrator's state and its set-up, the grid step and
//! the accessors; the components each have a file: `setup` (start state,
//! propagator choice), `forces` (element evaluation, forcing phase,
//! equilibrium accelerations), `newton` (the sub-step's Newton solve and
//! end state), `affine` and `affine_grid` (the linear solve on affine
//! branches), `crossing` (event location, drifts onto a surface, the force
//! switch after an event), `walk` (the lattice walk and the free walk over a
//! grid step), `accept` (bookkeeping, energy integrals), `checkpoint`
//! ([`Checkpoint`]) and `stepper` (the [`crate::observe::Stepper`] the
//! driver's observers read).

use crate::dense::{lu_in_place, lu_solve, matvec_acc};
use crate::elements::NonlinearElement;
use crate::error::TransientError;
use crate::events::{graze_extremum, hermite, switching_crossing};
use crate::modal::ModalEngine;
use crate::model::LinearModel;
use crate::operator::{Coef, StepOperator};
use crate::response::EnergyBalance;
use crate::settings::{NewtonSettings, Propagator, Start, TransientSettings};
use rotordyn_fe::RotorSystem;

mod accept;
mod affine;
mod affine_grid;
mod checkpoint;
mod crossing;
mod forces;
mod newton;
mod plan;
mod rest;
mod setup;
mod stepper;
#[cfg(test)]
mod tests;
mod walk;

use accept::EnergyAcc;
use affine::AffineSolve;
pub use checkpoint::Checkpoint;
use newton::NewtonFail;
pub use plan::Plan;
use setup::choose_propagator;
use std::sync::Arc;

/// Fewest lattice cells per grid step (a power of two, so the step cuts
/// Δt/2 … Δt/16 fall on the lattice too). An event sub-step runs from
/// lattice point to lattice point with a pre-factorised operator of that
/// length; only the final approach to a switching surface inside one cell is
/// an explicit central-difference drift, so locating an event costs no
/// refactorisation.
const CELLS: u32 = 16;
/// Most lattice cells per grid step (finer lattices for long steps, see
/// [`DRIFT_LIMIT`]).
const MAX_CELLS: u32 = 128;
/// The lattice has the fewest cells (a power of two from [`CELLS`] to
/// [`MAX_CELLS`]) with `ρ(A)·Δt/cells ≤ DRIFT_LIMIT`; the lattice path is
/// used only when such a count exists. ρ(A) is for the
/// fastest eigenvalue of the linear state matrix `A = [0 I; −M⁻¹K −M⁻¹C_Ω]`:
/// the central-difference drift is then stable (its limit is 2) with margin
/// and accurate. Otherwise (fine meshes, coarse steps) every event sub-step
/// refactorises K_eff.
const DRIFT_LIMIT: f64 = 1.0;
/// Index of the grid-step operator (physical and modal).
const BASE: usize = 0;
/// Index of the refactorised any-length operator (physical and modal).
const SCRATCH: usize = 1;

/// Counters kept by the integrator.
#[derive(Clone, Debug, Default)]
pub(crate) struct Stats {
    pub steps: u64,
    pub substeps: u64,
    pub cuts: u64,
    pub events: u64,
    pub newton_iterations: u64,
    pub newton_solves: u64,
    pub newton_max: u32,
    /// Accepted sub-steps whose end lies across a switching surface.
    pub crossings: u64,
    /// Grid steps taken by the one-pass affine path (`affine_grid`).
    pub affine_grid_steps: u64,
}

impl Stats {
    /// Counts one converged sub-step solve of `iters` Newton iterations.
    fn record_solve(&mut self, iters: u32) {
        self.newton_iterations += iters as u64;
        self.newton_solves += 1;
        self.newton_max = self.newton_max.max(iters);
    }
}

/// Tangents of a candidate end state.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Tangents {
    /// Not evaluated (drifts): the next sub-step evaluates the elements.
    None,
    /// In `fq`, `fv` (the last Newton evaluation was at the end state).
    Buffers,
    /// Those of the current state (affine branch, not left).
    Unchanged,
}

/// The linear part of every sub-step (see [`crate::Propagator`]).
enum Linear {
    /// Physical step operators.
    Physical(PhysicalOps),
    /// The trapezoidal rule in the state matrix's eigenvector coordinates:
    /// the linear part of every sub-step is diagonal and the physical state
    /// outside the nonlinear DOFs is reconstructed only by
    /// [`Integrator::sync`].
    Modal(Box<ModalEngine>),
}

/// The physical step operators: `ops[BASE]` the grid step Δt,
/// `ops[SCRATCH]` any length (refactorised on demand), then the lattice
/// operators of ℓ·Δt/`cells` built on first use (`lattice_idx[ℓ]`, 0 =
/// not built).
struct PhysicalOps {
    ops: Vec<StepOperator>,
    lattice_idx: Vec<usize>,
    /// Lattice cells per grid step (0 until the drift check at set-up).
    cells: u32,
}

impl Linear {
    fn modal(&self) -> Option<&ModalEngine> {
        match self {
            Linear::Modal(md) => Some(md),
            Linear::Physical(_) => None,
        }
    }

    fn modal_mut(&mut self) -> Option<&mut ModalEngine> {
        match self {
            Linear::Modal(md) => Some(md),
            Linear::Physical(_) => None,
        }
    }

    fn is_modal(&self) -> bool {
        matches!(self, Linear::Modal(_))
    }

    /// Lattice cells per grid step (0: no lattice).
    fn cells(&self) -> u32 {
        match self {
            Linear::Physical(p) => p.cells,
            Linear::Modal(_) => 0,
        }
    }
}

/// Time integrator over a [`RotorSystem`] at a fixed speed Ω, stepping on the
/// grid `t_k = t₀ + kΔt`.
pub struct Integrator<'e> {
    pub(crate) model: LinearModel,
    pub(crate) elements: &'e [Box<dyn NonlinearElement>],
    /// The linear part of every sub-step: physical step operators or the
    /// modal propagator.
    linear: Linear,
    scheme: (f64, f64, f64),
    newton: NewtonSettings,
    event_location: bool,
    event_drift: bool,
    max_events: usize,
    event_tol: f64,
    max_cuts: usize,
    energy_check: bool,
    pub(crate) h: f64,
    pub(crate) t_origin: f64,
    pub(crate) k: u64,
    pub(crate) t: f64,
    /// Current state [q; v; a] (3n).
    pub(crate) x: Vec<f64>,
    /// Nonlinear forces at the current state (m).
    pub(crate) f0: Vec<f64>,
    sw0: Vec<f64>,
    // candidate end state
    xb: Vec<f64>,
    fb: Vec<f64>,
    sw1: Vec<f64>,
    // work
    q_t: Vec<f64>,
    v_t: Vec<f64>,
    q_lin: Vec<f64>,
    u: Vec<f64>,
    u_lin: Vec<f64>,
    vu: Vec<f64>,
    res: Vec<f64>,
    du: Vec<f64>,
    fq: Vec<f64>,
    fv: Vec<f64>,
    /// (1+α)·f₁ (m).
    fw: Vec<f64>,
    jac: Vec<f64>,
    piv: Vec<usize>,
    eq: Vec<f64>,
    ev: Vec<f64>,
    ef: Vec<f64>,
    edq: Vec<f64>,
    edv: Vec<f64>,
    sw_local: Vec<f64>,
    /// Switching-function rates of one element at a sub-step's start and
    /// end (grazing detection).
    rate0: Vec<f64>,
    rate1: Vec<f64>,
    /// Outputs of every element (at `out_off[e]`).
    out_local: Vec<f64>,
    out_off: Vec<usize>,
    /// State code of every element at the candidate end state (the affine
    /// grid step's).
    obs_code: Vec<usize>,
    /// Offsets of each element's switching functions in `sw0`.
    sw_off: Vec<usize>,
    pub(crate) stats: Stats,
    energy: EnergyAcc,
    /// Time in each state, per element.
    pub(crate) state_time: Vec<Vec<f64>>,
    /// Located crossings per switching function (at `sw_off`).
    surface_crossings: Vec<u64>,
    /// Rests and rest time per switching function (at `sw_off`).
    rest_counts: Vec<rest::RestCount>,
    /// The rest on a force jump, if resting (module `rest`).
    rest: Option<rest::Rest>,
    /// Capture threshold κ of a rest (fraction of Δt; 0: never).
    rest_capture: f64,
    /// Per element, per output: (min, max).
    pub(crate) extrema: Vec<Vec<(f64, f64)>>,
    pub(crate) length_scale: f64,
    trace: Vec<f64>,
    /// The state-independent operators (shared, see [`Plan`]).
    plan: Arc<Plan>,
    /// Events are approached on the lattice with the plan's explicit drift
    /// operators (stable for the model's fastest eigenvalue at this Δt).
    lattice: bool,
    /// Tangents ∂f/∂q, ∂f/∂q̇ (m × m) at the current state, valid when
    /// `tangents_ok`; `tangent_gen` changes whenever they change.
    fq0: Vec<f64>,
    fv0: Vec<f64>,
    tangents_ok: bool,
    tangent_gen: u64,
    /// Every element is affine on the current state's branch
    /// ([`NonlinearElement::affine_on_state`]): sub-steps are linear solves.
    branch_affine: bool,
    /// Where the tangents of the candidate end state `xb` are.
    xb_tangents: Tangents,
    /// `sw1` already holds the switching functions of `xb`.
    sw1_ready: bool,
    /// Matrices of the affine-branch solve ([`Self::affine_solve`]).
    affine: AffineSolve,
    /// Start of a backtracked Newton step.
    u_guess: Vec<f64>,
    /// Nonlinear forces at the previous accepted state and the length of
    /// the sub-step since (NaN: none, e.g. after a force jump).
    f_prev: Vec<f64>,
    f_prev_len: f64,
    /// Cache of (t, sin Ωt, cos Ωt) for the last two times ([`Self::sincos`]).
    trig: [(f64, f64, f64); 2],
    trig_next: usize,
    /// (sin ΩΔt, cos ΩΔt).
    trig_step: (f64, f64),
    /// Which propagator runs, and why (for the summary).
    propagator_note: String,
    /// S of the current sub-step's operator (m × m, column-major).
    s_cur: Vec<f64>,
    /// Linear velocity prediction of the nonlinear DOFs (m; modal).
    v_lin: Vec<f64>,
    /// Accelerations of the nonlinear DOFs (m; modal).
    a_nl: Vec<f64>,
    /// Displacements of the nonlinear DOFs (m; the affine solve's work).
    q_nl: Vec<f64>,
    /// Per element: the state rows (model DOF indices) of its DOFs.
    elem_rows: Vec<Vec<usize>>,
    /// Whether grid steps may take the one-pass affine path
    /// (`affine_grid`; off only to compare it with the general path).
    affine_grid: bool,
    /// Whether the Newton and accept kernels run their generic (runtime
    /// m) form for every m (on only to compare them with the forms
    /// specialised for m = 2, 3, 4).
    generic_kernels: bool,
    /// (element, switching function) of the last located crossing.
    crossing_at: (usize, usize),
    /// The crossings located in the current step.
    step_events: Vec<LocatedEvent>,
}

/// A switching crossing located during a step: the element (index in the
/// integrator's element list), its switching function (index in
/// [`NonlinearElement::switching`]'s output) and the time it was located at
/// (s). A sub-step ends just before it (see [`Integrator::step`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LocatedEvent {
    pub element: usize,
    pub surface: usize,
    pub t: f64,
}

/// What one grid step did (returned by [`Integrator::step`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepOutcome {
    /// Time at the end of the step, the grid point t₀ + kΔt (s).
    pub t: f64,
    /// Grid steps from the run's start, this one included.
    pub k: u64,
    /// Sub-steps besides the grid step itself (event splits, drifts, cut
    /// halves).
    pub substeps: u64,
    /// Switching crossings located (see [`Integrator::events`]).
    pub events: u64,
    /// Sub-steps halved after a Newton failure.
    pub cuts: u64,
    /// Accepted sub-steps whose end lies across a switching surface.
    pub crossings: u64,
    /// Newton iterations of the step's sub-steps.
    pub newton_iterations: u64,
    /// The step was one linear solve on every element's affine branch.
    pub affine: bool,
}

impl<'e> Integrator<'e> {
    /// Prepares the integrator: validates, assembles the step operators
    /// (one LU of K_eff), sets the start state and its consistent
    /// acceleration `M a₀ = F(t₀) + P f(q₀, q̇₀) − C_Ω q̇₀ − K q₀`.
    pub fn new(
        sys: &RotorSystem,
        omega: f64,
        elements: &'e [Box<dyn NonlinearElement>],
        settings: &TransientSettings,
        start: &Start,
    ) -> Result<Self, TransientError> {
        settings.validate()?;
        let plan = Plan::new(sys, omega, elements, settings.reduction)?;
        Self::with_plan(&plan, elements, settings, start)
    }

    /// As [`Self::new`] on a prepared [`Plan`] (shared with other
    /// integrators of the same model and speed: their set-up is paid once).
    /// `elements` and `settings.reduction` must be those the plan was built
    /// with.
    pub fn with_plan(
        plan: &Arc<Plan>,
        elements: &'e [Box<dyn NonlinearElement>],
        settings: &TransientSettings,
        start: &Start,
    ) -> Result<Self, TransientError> {
        settings.validate()?;
        plan.check(elements, settings.reduction)?;
        let omega = plan.omega();
        let model = plan.model.clone();
        let start = &model.start_in_model(start)?;
        let period = settings.period(omega)?;
        let h = period / settings.steps_per_period as f64;
        let (gamma, beta, alpha) = settings.scheme.coefficients();
        let (modal, propagator_note) = choose_propagator(plan, elements, settings, h)?;
        // the physical step operators (the modal propagator needs none)
        let linear = match modal {
            Some(md) => Linear::Modal(md),
            None => Linear::Physical(PhysicalOps {
                ops: vec![
                    StepOperator::grid(&model, h, gamma, beta, alpha)?,
                    StepOperator::scratch(&model, gamma, beta, alpha),
                ],
                lattice_idx: Vec::new(),
                cells: 0,
            }),
        };
        let n = model.n;
        let m = model.nl_dofs.len();
        let kmax = elements.iter().map(|e| e.dofs().len()).max().unwrap_or(0);
        let swmax = elements.iter().map(|e| e.n_switching()).max().unwrap_or(0);
        let mut out_off = vec![0];
        for e in elements {
            out_off.push(out_off[out_off.len() - 1] + e.output_specs().len());
        }
        let sw_off = crate::elements::switching_offsets(elements);
        let acc = sw_off[elements.len()];
        let length_scale = crate::elements::length_scale(elements).unwrap_or(1.0);
        let energy = EnergyAcc::new(&model);
        let mut me = Self {
            model,
            elements,
            linear,
            scheme: (gamma, beta, alpha),
            newton: settings.newton,
            event_location: settings.event_location,
            event_drift: settings.event_location && settings.event_drift,
            max_events: settings.max_events_per_step,
            event_tol: settings.event_tolerance,
            max_cuts: settings.max_step_cuts,
            energy_check: settings.energy_check,
            h,
            t_origin: 0.0,
            k: 0,
            t: 0.0,
            x: vec![0.0; 3 * n],
            f0: vec![0.0; m],
            sw0: vec![0.0; acc],
            xb: vec![0.0; 3 * n],
            fb: vec![0.0; m],
            sw1: vec![0.0; acc],
            q_t: vec![0.0; n],
            v_t: vec![0.0; n],
            q_lin: vec![0.0; n],
            u: vec![0.0; m],
            u_lin: vec![0.0; m],
            vu: vec![0.0; m],
            res: vec![0.0; m],
            du: vec![0.0; m],
            fq: vec![0.0; m * m],
            fv: vec![0.0; m * m],
            fw: vec![0.0; m],
            jac: vec![0.0; m * m],
            piv: vec![0; m.max(n)],
            eq: vec![0.0; kmax],
            ev: vec![0.0; kmax],
            ef: vec![0.0; kmax],
            edq: vec![0.0; kmax * kmax],
            edv: vec![0.0; kmax * kmax],
            sw_local: vec![0.0; swmax],
            rate0: vec![0.0; swmax],
            rate1: vec![0.0; swmax],
            out_local: vec![0.0; out_off[elements.len()]],
            out_off,
            obs_code: vec![0; elements.len()],
            sw_off,
            stats: Stats::default(),
            energy,
            state_time: crate::elements::state_time_slots(elements),
            surface_crossings: vec![0; acc],
            rest_counts: vec![rest::RestCount::default(); acc],
            rest: None,
            rest_capture: settings.rest_capture,
            extrema: crate::elements::extrema_slots(elements),
            length_scale,
            trace: Vec::with_capacity(settings.newton.max_iterations + 2),
            plan: plan.clone(),
            lattice: false,
            fq0: vec![0.0; m * m],
            fv0: vec![0.0; m * m],
            tangents_ok: false,
            tangent_gen: 0,
            branch_affine: false,
            xb_tangents: Tangents::None,
            sw1_ready: false,
            affine: AffineSolve {
                key: None,
                t: vec![0.0; m * m],
                lu: vec![0.0; m * m],
                piv: vec![0; m],
                jinv: vec![0.0; m * m],
                jinv_ws: vec![0.0; m * m],
            },
            u_guess: vec![0.0; m],
            f_prev: vec![0.0; m],
            f_prev_len: f64::NAN,
            trig: [(f64::NAN, 0.0, 0.0); 2],
            trig_next: 0,
            trig_step: (omega * h).sin_cos(),
            propagator_note,
            s_cur: vec![0.0; m * m],
            v_lin: vec![0.0; m],
            a_nl: vec![0.0; m],
            q_nl: vec![0.0; m],
            elem_rows: Vec::new(),
            affine_grid: true,
            generic_kernels: false,
            crossing_at: (0, 0),
            step_events: Vec::with_capacity(settings.max_events_per_step + 1),
        };
        me.elem_rows = me
            .model
            .elem_map
            .iter()
            .map(|map| map.iter().map(|&ia| me.model.nl_dofs[ia]).collect())
            .collect();
        me.set_start(start)?;
        Ok(me)
    }

    /// Advances one grid step Δt (with event splits and cuts inside).
    ///
    /// When the explicit drift is stable for the model (see
    /// `DRIFT_LIMIT`), sub-steps run between points of a lattice of
    /// `CELLS`–`MAX_CELLS` cells per grid step, each with an operator
    /// factorised once for its length. A switching crossing located inside a
    /// candidate sub-step shortens it to the lattice point below the
    /// crossing; inside the crossing's cell the state drifts (explicit
    /// central difference) to the switching surface, ending just before it so the end force is the old
    /// side's limit; the start force then switches to the new side
    /// (`reinit_after_event`) and the drift goes on to the next
    /// lattice point. The kink or jump thus never lies inside an implicit
    /// step and the drift's local error is O(cell³), so the method
    /// stays second order without refactorising K_eff per event. A Newton
    /// failure that no predicted crossing explains falls back to halving
    /// the sub-step with the refactorised scratch operator
    /// (`walk`) for the rest of the grid step.
    ///
    /// Returns what the step did ([`StepOutcome`]); the switching crossings
    /// it located are in [`Self::events`].
    pub fn step(&mut self) -> Result<StepOutcome, TransientError> {
        let out = self.advance()?;
        self.sync();
        Ok(out)
    }

    /// [`Self::step`] without reconstructing the physical state under the
    /// modal propagator: only the nonlinear DOFs' displacements and
    /// velocities (and the energy integrals' rows) are current until
    /// [`Self::sync`] or [`Self::sync_rows`].
    pub(crate) fn advance(&mut self) -> Result<StepOutcome, TransientError> {
        let before = self.stats.clone();
        self.step_events.clear();
        let t_end = self.t_origin + (self.k + 1) as f64 * self.h;
        // forcing phase at the grid point by rotating the step start's by
        // ΩΔt (exact sin_cos every 64 steps bounds the rounding drift)
        if (self.k + 1) % 64 != 0 {
            let (s0, c0) = self.sincos(self.t);
            let (sh, ch) = self.trig_step;
            // keep the start's entry, replace the other
            let slot = usize::from(self.trig[0].0.to_bits() == self.t.to_bits());
            self.trig[slot] = (t_end, s0 * ch + c0 * sh, c0 * ch - s0 * sh);
            self.trig_next = slot ^ 1;
        }
        if self.rest.is_some() {
            self.walk_resting(t_end, 0)?;
        } else if self.lattice {
            self.walk_lattice(t_end)?;
        } else if !(self.affine_grid && self.affine_grid_step(t_end)) {
            self.walk(t_end, self.h, 0, true, 0)?;
        }
        self.k += 1;
        self.t = t_end;
        self.stats.steps += 1;
        if !self.linear.is_modal() {
            self.model.sync_physical(&self.x);
        }
        let st = &self.stats;
        Ok(StepOutcome {
            t: self.t,
            k: self.k,
            substeps: st.substeps - before.substeps,
            events: st.events - before.events,
            cuts: st.cuts - before.cuts,
            crossings: st.crossings - before.crossings,
            newton_iterations: st.newton_iterations - before.newton_iterations,
            affine: st.affine_grid_steps > before.affine_grid_steps,
        })
    }

    /// The number of nonlinear DOFs the kernels dispatch on (0, the generic
    /// form, when `generic_kernels`).
    #[inline(always)]
    fn kernel_m(&self) -> usize {
        if self.generic_kernels {
            0
        } else {
            self.model.nl_dofs.len()
        }
    }

    /// Located crossings of switching function `j` of element `ei` so far.
    pub(crate) fn surface_crossing_count(&self, ei: usize, j: usize) -> u64 {
        self.surface_crossings[self.sw_off[ei] + j]
    }

    /// The switching crossings located in the last step, in the order
    /// they were met.
    pub fn events(&self) -> &[LocatedEvent] {
        &self.step_events
    }

    /// Reconstructs the whole physical state [q; q̇; q̈] from the modal
    /// coordinates (the accelerations from the equilibrium with the current
    /// forces); nothing to do for the physical propagator.
    pub(crate) fn sync(&mut self) {
        let Some(md) = self.linear.modal_mut() else {
            return;
        };
        let m = self.model.nl_dofs.len();
        md.state_rows(&self.f0[..m], None, &mut self.x);
        self.equilibrium_acceleration();
        if let Some(md) = self.linear.modal_mut() {
            md.accel_ok = true;
        }
        self.model.sync_physical(&self.x);
    }

    /// Reconstructs the rows `rows` of [q; q̇] only (modal propagator; the
    /// nonlinear DOFs' rows are always current).
    pub(crate) fn sync_rows(&mut self, rows: &[usize]) {
        if let Some(md) = self.linear.modal_mut() {
            let m = self.model.nl_dofs.len();
            md.state_rows(&self.f0[..m], Some(rows), &mut self.x);
        }
    }

    /// Modal propagator: an upper bound of max |q_i| of the current state
    /// without reconstructing it (NaN when the state is not finite);
    /// physical: NaN.
    pub(crate) fn q_bound(&mut self) -> f64 {
        let m = self.model.nl_dofs.len();
        self.linear
            .modal_mut()
            .map_or(f64::NAN, |md| md.q_bound(&self.f0[..m]))
    }

    /// Whether only the nonlinear DOFs' rows stay current between syncs.
    #[cfg(test)]
    pub(crate) fn is_modal(&self) -> bool {
        self.linear.is_modal()
    }

    /// Which linear propagator runs (see [`crate::Propagator`]).
    pub(crate) fn propagator(&self) -> &str {
        &self.propagator_note
    }

    /// Whether events are approached on the lattice with explicit drifts.
    pub fn uses_lattice(&self) -> bool {
        self.lattice
    }

    /// Current time (s).
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Grid step Δt (s).
    pub fn dt(&self) -> f64 {
        self.h
    }

    /// Current displacements q (length n, physical DOFs also when reduced).
    pub fn q(&self) -> &[f64] {
        let n = self.model.physical_n();
        &self.model.physical_state(&self.x)[..n]
    }

    /// Current velocities q̇ (length n, physical DOFs also when reduced).
    pub fn v(&self) -> &[f64] {
        let n = self.model.physical_n();
        &self.model.physical_state(&self.x)[n..2 * n]
    }

    /// Current accelerations q̈ (length n, physical DOFs also when reduced).
    pub fn a(&self) -> &[f64] {
        let n = self.model.physical_n();
        &self.model.physical_state(&self.x)[2 * n..3 * n]
    }

    /// Scaled residual norms ‖R‖∞/L of every Newton iteration of the last
    /// accepted or attempted sub-step (for convergence-rate checks).
    pub fn last_newton_residuals(&self) -> Vec<f64> {
        self.trace.iter().map(|r| r / self.length_scale).collect()
    }

    /// Replaces the state difference to a reference: `x ← x_ref + s (x − x_ref)`
    /// on [q; v], then re-evaluates forces, the consistent acceleration and
    /// the switching functions. (Scaling the acceleration difference too
    /// would amplify, period after period, the rounding in the part of a
    /// that no equilibrium constrains.)
    pub(crate) fn rescale_towards(&mut self, x_ref: &[f64], s: f64) {
        self.f_prev_len = f64::NAN;
        self.tangents_ok = false;
        self.branch_affine = false;
        let n = self.model.n;
        for (xi, &ri) in self.x[..2 * n].iter_mut().zip(x_ref) {
            *xi = ri + s * (*xi - ri);
        }
        self.gather_start();
        self.eval_forces(self.t, false);
        let m = self.model.nl_dofs.len();
        self.f0[..m].copy_from_slice(&self.fb[..m]);
        self.equilibrium_acceleration();
        let x = std::mem::take(&mut self.x);
        let mut sw = std::mem::take(&mut self.sw0);
        self.switching_at(&x, &mut sw);
        self.x = x;
        self.sw0 = sw;
        self.project_modal();
        self.model.sync_physical(&self.x);
    }
}

/// `M` when it is nonzero (the caller dispatched on the number of
/// nonlinear DOFs, so loops over them unroll), else the runtime count `m`.
#[inline(always)]
pub(super) fn fixed_m<const M: usize>(m: usize) -> usize {
    if M > 0 {
        debug_assert_eq!(M, m);
        M
    } else {
        m
    }
}
