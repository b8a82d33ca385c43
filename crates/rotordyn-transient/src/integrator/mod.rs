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

use crate::dense::{lu_in_place, lu_solve, matvec_acc};
use crate::elements::NonlinearElement;
use crate::error::TransientError;
use crate::events::{hermite, illinois};
use crate::modal::ModalEngine;
use crate::model::LinearModel;
use crate::operator::{Coef, StepOperator};
use crate::response::EnergyBalance;
use crate::settings::{NewtonSettings, Propagator, Start, TransientSettings};
use rotordyn_fe::RotorSystem;

mod affine_grid;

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
/// Halvings of one Newton step whose residual did not decrease.
const MAX_BACKTRACKS: u32 = 6;
/// Index of the grid-step operator in `Integrator::ops`.
const BASE: usize = 0;
/// Index of the refactorised any-length operator in `Integrator::ops`.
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

#[derive(Clone, Debug, Default)]
struct EnergyAcc {
    work_unb: f64,
    work_nl: f64,
    dissipated: f64,
    t0: f64,
    v0: f64,
    q_start: Vec<f64>,
    /// The DOFs the unbalance and damping integrals read, and those terms
    /// in indices into it: (k, Fc_i, Fs_i) and (k_i, k_j, c_ij).
    dofs: Vec<usize>,
    unb: Vec<(usize, f64, f64)>,
    damp: Vec<(usize, usize, f64)>,
    /// Per DOF of `dofs`: the sub-step's displacement increment and mean
    /// velocity (work).
    dq: Vec<f64>,
    v_mean: Vec<f64>,
}

impl EnergyAcc {
    /// The accumulators for `model`'s unbalance and damping terms.
    fn new(model: &LinearModel) -> Self {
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

/// Operators of the explicit central-difference drift (column-major):
/// `a = M⁻¹F(t) − M⁻¹K q − M⁻¹C_Ω q̇ + M⁻¹P f`.
struct DriftOps {
    /// [−M⁻¹K | −M⁻¹C_Ω] (n × 2n), applied to [q; q̇].
    neg_mkc: Vec<f64>,
    /// M⁻¹Fc, M⁻¹Fs, M⁻¹F_g (n each).
    mfc: Vec<f64>,
    mfs: Vec<f64>,
    mfg: Vec<f64>,
}

/// Matrices of the affine-branch solve (m × m, column-major), valid for
/// the (operator index, step length bits, tangent generation) in `key`.
struct AffineSolve {
    key: Option<(usize, u64, u64)>,
    /// T = F_q + γ/(βh) F_v.
    t: Vec<f64>,
    /// LU of J = I − (1+α) S T.
    lu: Vec<f64>,
    piv: Vec<usize>,
    /// J⁻¹ and J⁻¹ (1+α) S.
    jinv: Vec<f64>,
    jinv_ws: Vec<f64>,
}

impl AffineSolve {
    /// The step's solution on an affine branch (m nonlinear DOFs, the
    /// matrices prepared): with the tangents and forces `(F_q, F_v, f₀)` of
    /// the start, `dv = ṽ − a₁ q̃ − v₀` and `q0 = q₀`, the intercept
    /// `g = f₀ − F_q q₀ + F_v dv` (into `g`), then `u = J⁻¹ u_lin +
    /// J⁻¹(1+α)S g` and `f₁ = g + T u` (into `u`, `f1`).
    #[inline(always)]
    fn step(
        &self,
        (fq0, fv0, f0): (&[f64], &[f64], &[f64]),
        (dv, q0): (&[f64], &[f64]),
        u_lin: &[f64],
        g: &mut [f64],
        (u, f1): (&mut [f64], &mut [f64]),
    ) {
        let m = u.len();
        for a in 0..m {
            let mut acc = f0[a];
            for b in 0..m {
                acc += fv0[a + b * m] * dv[b] - fq0[a + b * m] * q0[b];
            }
            g[a] = acc;
        }
        let (jinv, jws, t) = (
            &self.jinv[..m * m],
            &self.jinv_ws[..m * m],
            &self.t[..m * m],
        );
        for a in 0..m {
            let mut acc = 0.0;
            for b in 0..m {
                acc += jinv[a + b * m] * u_lin[b] + jws[a + b * m] * g[b];
            }
            u[a] = acc;
        }
        for a in 0..m {
            let mut f = g[a];
            for b in 0..m {
                f += t[a + b * m] * u[b];
            }
            f1[a] = f;
        }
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

struct NewtonFail {
    residual: f64,
    iterations: usize,
    nl_index: usize,
}

/// Time integrator over a [`RotorSystem`] at a fixed speed Ω, stepping on the
/// grid `t_k = t₀ + kΔt`.
pub struct Integrator<'e> {
    pub(crate) model: LinearModel,
    pub(crate) elements: &'e [Box<dyn NonlinearElement>],
    /// Physical step operators: `ops[BASE]` the grid step Δt,
    /// `ops[SCRATCH]` any length (refactorised on demand), then the lattice
    /// operators of ℓ·Δt/`cells` built on first use (`lattice_idx[ℓ]`, 0 =
    /// not built). Empty under the modal propagator.
    ops: Vec<StepOperator>,
    lattice_idx: Vec<usize>,
    /// Lattice cells per grid step (0 until the drift check at set-up).
    cells: u32,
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
    /// Per element, per output: (min, max).
    pub(crate) extrema: Vec<Vec<(f64, f64)>>,
    pub(crate) length_scale: f64,
    trace: Vec<f64>,
    /// M⁻¹ P (n × m, column-major): acceleration change per unit force jump.
    minv_p: Vec<f64>,
    /// LU factors of M (column-major) and their pivots.
    mass_lu: Vec<f64>,
    mass_piv: Vec<usize>,
    /// Explicit drift operators, when the lattice path is stable.
    drift: Option<DriftOps>,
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
    /// The modal propagator, when it runs (see `modal`): the linear part of
    /// every sub-step is then diagonal and the physical state outside the
    /// nonlinear DOFs is reconstructed only by [`Self::sync`].
    modal: Option<Box<ModalEngine>>,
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
        let model = LinearModel::prepare(sys, omega, elements, settings.reduction)?;
        let start = &model.start_in_model(start)?;
        let period = match settings.period_s {
            Some(p) => p,
            None => {
                if !(omega.is_finite() && omega.abs() > 0.0) {
                    return Err(TransientError::InvalidSetting {
                        field: "period_s",
                        value: "None".into(),
                        allowed: "a period in s when omega = 0 (one revolution is undefined)",
                    });
                }
                2.0 * std::f64::consts::PI / omega.abs()
            }
        };
        let h = period / settings.steps_per_period as f64;
        let (gamma, beta, alpha) = settings.scheme.coefficients();
        let (modal, propagator_note) = choose_propagator(&model, elements, settings, h)?;
        // the physical step operators (the modal propagator needs none)
        let ops = if modal.is_some() {
            Vec::new()
        } else {
            vec![
                StepOperator::grid(&model, h, gamma, beta, alpha)?,
                StepOperator::scratch(&model, gamma, beta, alpha),
            ]
        };
        let n = model.n;
        let m = model.nl_dofs.len();
        let kmax = elements.iter().map(|e| e.dofs().len()).max().unwrap_or(0);
        let swmax = elements.iter().map(|e| e.n_switching()).max().unwrap_or(0);
        let mut out_off = vec![0];
        for e in elements {
            out_off.push(out_off[out_off.len() - 1] + e.output_specs().len());
        }
        let mut sw_off = Vec::with_capacity(elements.len() + 1);
        let mut acc = 0;
        for e in elements {
            sw_off.push(acc);
            acc += e.n_switching();
        }
        sw_off.push(acc);
        let length_scale = elements
            .iter()
            .map(|e| e.length_scale())
            .fold(0.0_f64, f64::max);
        let length_scale = if length_scale > 0.0 {
            length_scale
        } else {
            1.0
        };
        let energy = EnergyAcc::new(&model);
        let mut me = Self {
            model,
            elements,
            ops,
            lattice_idx: Vec::new(),
            cells: 0,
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
            out_local: vec![0.0; out_off[elements.len()]],
            out_off,
            obs_code: vec![0; elements.len()],
            sw_off,
            stats: Stats::default(),
            energy,
            state_time: elements
                .iter()
                .map(|e| vec![0.0; e.state_labels().len()])
                .collect(),
            extrema: elements
                .iter()
                .map(|e| vec![(f64::INFINITY, f64::NEG_INFINITY); e.output_specs().len()])
                .collect(),
            length_scale,
            trace: Vec::with_capacity(settings.newton.max_iterations + 2),
            minv_p: vec![0.0; n * m],
            mass_lu: Vec::new(),
            mass_piv: Vec::new(),
            drift: None,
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
            modal,
            propagator_note,
            s_cur: vec![0.0; m * m],
            v_lin: vec![0.0; m],
            a_nl: vec![0.0; m],
            q_nl: vec![0.0; m],
            elem_rows: Vec::new(),
            affine_grid: true,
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

    fn set_start(&mut self, start: &Start) -> Result<(), TransientError> {
        self.f_prev_len = f64::NAN;
        self.tangents_ok = false;
        self.branch_affine = false;
        let n = self.model.n;
        match start {
            Start::Rest => {
                self.t_origin = 0.0;
                self.x.fill(0.0);
            }
            Start::State { t0_s, q, v } => {
                for (what, vec) in [("start q", q), ("start v", v)] {
                    if vec.len() != n {
                        return Err(TransientError::DimensionMismatch {
                            what: if what == "start q" {
                                "start displacement q"
                            } else {
                                "start velocity v"
                            },
                            expected: n,
                            got: vec.len(),
                        });
                    }
                }
                if !t0_s.is_finite() || q.iter().chain(v.iter()).any(|x| !x.is_finite()) {
                    return Err(TransientError::InvalidSetting {
                        field: "start",
                        value: "non-finite entry".into(),
                        allowed: "finite t0, q, v",
                    });
                }
                self.t_origin = *t0_s;
                self.x[..n].copy_from_slice(q);
                self.x[n..2 * n].copy_from_slice(v);
            }
        }
        self.t = self.t_origin;
        self.k = 0;
        let mut lu = self.model.mass.clone();
        let mut piv = vec![0; n];
        if !lu_in_place(&mut lu, n, &mut piv) {
            return Err(TransientError::Singular {
                what: "mass matrix M (a consistent initial acceleration needs M invertible)".into(),
            });
        }
        self.mass_lu = lu.clone();
        self.mass_piv = piv.clone();
        self.gather_start();
        self.eval_forces(self.t, false);
        let m = self.model.nl_dofs.len();
        self.f0[..m].copy_from_slice(&self.fb[..m]);
        self.equilibrium_acceleration();
        for b in 0..m {
            let col = &mut self.minv_p[b * n..(b + 1) * n];
            col.fill(0.0);
            col[self.model.nl_dofs[b]] = 1.0;
            lu_solve(&lu, n, &piv, col);
        }
        self.drift = None;
        if self.event_drift && m > 0 && self.modal.is_none() {
            let mut neg_mkc = vec![0.0; 2 * n * n];
            for j in 0..n {
                for (blk, src) in [(0, &self.model.stiff), (n, &self.model.damp_gyro)] {
                    let col = &mut neg_mkc[(blk + j) * n..(blk + j + 1) * n];
                    for i in 0..n {
                        col[i] = -src[i + j * n];
                    }
                    lu_solve(&lu, n, &piv, col);
                }
            }
            let solve = |f: &[f64]| {
                let mut v = f.to_vec();
                lu_solve(&lu, n, &piv, &mut v);
                v
            };
            let ops = DriftOps {
                mfc: solve(&self.model.fc),
                mfs: solve(&self.model.fs),
                mfg: solve(&self.model.fg),
                neg_mkc,
            };
            let rho = spectral_radius(&ops.neg_mkc, n);
            let mut cells = CELLS;
            while cells < MAX_CELLS && (rho.is_nan() || rho * self.h / cells as f64 > DRIFT_LIMIT) {
                cells *= 2;
            }
            if rho.is_finite() && rho * self.h / cells as f64 <= DRIFT_LIMIT {
                self.drift = Some(ops);
                if self.cells != cells {
                    self.cells = cells;
                    self.lattice_idx = vec![0; cells as usize];
                    self.ops.truncate(2);
                }
            }
        }
        let x = std::mem::take(&mut self.x);
        let mut sw = std::mem::take(&mut self.sw0);
        self.switching_at(&x, &mut sw);
        self.x = x;
        self.sw0 = sw;
        let (t0, v0) = self.model.energies(&self.x[..n], &self.x[n..2 * n]);
        let acc = &mut self.energy;
        (acc.work_unb, acc.work_nl, acc.dissipated) = (0.0, 0.0, 0.0);
        (acc.t0, acc.v0) = (t0, v0);
        acc.q_start = self.x[..n].to_vec();
        self.project_modal();
        self.model.sync_physical(&self.x);
        Ok(())
    }

    /// The modal coordinates of the current physical state (modal
    /// propagator only; the state's accelerations are then consistent).
    fn project_modal(&mut self) {
        if let Some(md) = self.modal.as_deref_mut() {
            let n = self.model.n;
            md.project(&self.x[..2 * n]);
            md.accel_ok = true;
        }
    }

    /// Modal propagator: the accelerations of the nonlinear DOFs in `x`
    /// from the modal state (events need them; grid steps do not).
    fn ensure_nl_acceleration(&mut self) {
        if self.modal.as_ref().is_none_or(|md| md.accel_ok) {
            return;
        }
        let sc = self.sincos(self.t);
        let n = self.model.n;
        if let Some(md) = self.modal.as_deref_mut() {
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
    fn equilibrium_acceleration(&mut self) {
        let n = self.model.n;
        let mut x = std::mem::take(&mut self.x);
        let (qv, a) = x.split_at_mut(2 * n);
        self.equilibrium_acceleration_into(self.t, qv, &self.f0, a);
        self.x = x;
    }

    /// `a = M⁻¹(F(t) + P f − C_Ω v − K q)` for `qv` = [q; v] and the
    /// nonlinear forces `f`.
    fn equilibrium_acceleration_into(&self, t: f64, qv: &[f64], f: &[f64], a: &mut [f64]) {
        let n = self.model.n;
        self.model.external_force(t, a);
        for (&fb, &d) in f.iter().zip(&self.model.nl_dofs) {
            a[d] += fb;
        }
        for j in 0..n {
            let (qj, vj) = (qv[j], qv[n + j]);
            for i in 0..n {
                a[i] -= self.model.damp_gyro[i + j * n] * vj + self.model.stiff[i + j * n] * qj;
            }
        }
        lu_solve(&self.mass_lu, n, &self.mass_piv, a);
    }

    /// Loads u, vu from the current state x (for the start force evaluation).
    fn gather_start(&mut self) {
        let n = self.model.n;
        for (b, &d) in self.model.nl_dofs.iter().enumerate() {
            self.u[b] = self.x[d];
            self.vu[b] = self.x[n + d];
        }
    }

    /// Evaluates all elements at (u, vu): forces into `fb`, tangents into
    /// fq, fv (column-major m × m) when `tangents`.
    fn eval_forces(&mut self, t: f64, tangents: bool) {
        self.eval_forces_m::<0>(t, tangents)
    }

    /// [`Self::eval_forces`] with the number of nonlinear DOFs known at
    /// compile time when `M > 0` (see [`fixed_m`]).
    fn eval_forces_m<const M: usize>(&mut self, t: f64, tangents: bool) {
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
    fn sincos(&mut self, t: f64) -> (f64, f64) {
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
    fn switching_at(&mut self, x: &[f64], out: &mut [f64]) {
        let n = self.model.n;
        let omega = self.model.omega;
        for (ei, (e, map)) in self.elements.iter().zip(&self.model.elem_map).enumerate() {
            let k = map.len();
            for (a, &ia) in map.iter().enumerate() {
                let d = self.model.nl_dofs[ia];
                self.eq[a] = x[d];
                self.ev[a] = x[n + d];
            }
            let off = self.sw_off[ei];
            let ns = self.sw_off[ei + 1] - off;
            e.switching(omega, &self.eq[..k], &self.ev[..k], &mut out[off..off + ns]);
        }
    }

    /// Newton solve of one sub-step with the operator `ops[op_idx]`.
    /// On success the candidate end state is in `xb`, its forces in `fb`.
    /// `t1` is the end time of the sub-step (the grid time when it reaches
    /// the grid point, so consecutive steps share the forcing phase bits).
    fn solve_substep(&mut self, op_idx: usize, t1: f64) -> Result<u32, NewtonFail> {
        // the Newton systems' small loops unrolled for the usual sizes
        match self.model.nl_dofs.len() {
            2 => self.solve_substep_m::<2>(op_idx, t1),
            3 => self.solve_substep_m::<3>(op_idx, t1),
            4 => self.solve_substep_m::<4>(op_idx, t1),
            _ => self.solve_substep_m::<0>(op_idx, t1),
        }
    }

    fn solve_substep_m<const M: usize>(
        &mut self,
        op_idx: usize,
        t1: f64,
    ) -> Result<u32, NewtonFail> {
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        self.sw1_ready = false;
        let sc0 = self.sincos(self.t);
        let sc1 = self.sincos(t1);
        let nl = &self.model.nl_dofs;
        let c = match self.modal.as_deref_mut() {
            Some(md) => {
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
            None => {
                let op = &mut self.ops[op_idx];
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
            // Tolerances relative to the step increment of the nonlinear DOFs
            // (an error R in q₁ is an acceleration error R/(βh²): relative to
            // the increment it stays scale-free as h shrinks), floored at
            // 1e3·ε·|u| (rounding of u itself).
            let mut inc: f64 = 0.0;
            let mut mag: f64 = 0.0;
            for (b, &d) in self.model.nl_dofs.iter().enumerate() {
                inc = inc
                    .max((self.u[b] - self.x[d]).abs())
                    .max((self.u_lin[b] - self.x[d]).abs());
                mag = mag.max(self.u[b].abs()).max(self.x[d].abs());
            }
            let floor = 1e3 * f64::EPSILON * mag;
            let tol_r = (self.newton.tol_residual * inc).max(floor);
            let tol_i = (self.newton.tol_increment * inc).max(floor);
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

    /// End state of a solved sub-step: `q₁ = q_lin + (1+α) Z f₁` (the
    /// nonlinear DOFs then set to the Newton solution `u`), then
    /// `a₁ = (q₁ − q̃)/(βh²)` and `v₁ = ṽ + γh a₁` — for the trapezoidal
    /// rule the same velocity as `v₁ = 2(q₁ − q₀)/h − v₀`.
    fn finish_substep<const M: usize>(&mut self, op_idx: usize) {
        let n = self.model.n;
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        if let Some(md) = self.modal.as_deref_mut() {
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
        let c = self.ops[op_idx].coef;
        let w = 1.0 + c.alpha;
        let op = &self.ops[op_idx];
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

    /// The affine solve's matrices for the operator `op_idx` (coefficients
    /// `c`, S in `s_cur`) and the current tangents: T = F_q + a₁F_v,
    /// J = I − (1+α) S T factorised, J⁻¹ and J⁻¹(1+α)S (kept while the
    /// operator and the tangents stay the same). False when J is singular.
    fn affine_prepare<const M: usize>(&mut self, op_idx: usize, c: Coef) -> bool {
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        let w = 1.0 + c.alpha;
        let key = (op_idx, c.h.to_bits(), self.tangent_gen);
        let lin = &mut self.affine;
        if lin.key != Some(key) {
            lin.key = None;
            for b in 0..m {
                for a in 0..m {
                    lin.t[a + b * m] = self.fq0[a + b * m] + c.a1c * self.fv0[a + b * m];
                }
            }
            for b in 0..m {
                for a in 0..m {
                    let mut acc = 0.0;
                    for l in 0..m {
                        acc += self.s_cur[a + l * m] * lin.t[l + b * m];
                    }
                    lin.lu[a + b * m] = if a == b { 1.0 } else { 0.0 } - w * acc;
                }
            }
            if !lu_in_place(&mut lin.lu, m, &mut lin.piv) {
                return false;
            }
            // J⁻¹ and J⁻¹(1+α)S, column by column
            for b in 0..m {
                let col = &mut lin.jinv[b * m..(b + 1) * m];
                col.fill(0.0);
                col[b] = 1.0;
                lu_solve(&lin.lu, m, &lin.piv, col);
                let col = &mut lin.jinv_ws[b * m..(b + 1) * m];
                for a in 0..m {
                    col[a] = w * self.s_cur[a + b * m];
                }
                lu_solve(&lin.lu, m, &lin.piv, col);
            }
            lin.key = Some(key);
        }
        true
    }

    /// One sub-step on an affine branch: with every element affine on the
    /// current state's branch, `f(u) = f₀ + F_q (u − u₀) + F_v (v(u) − v₀)`
    /// exactly (tangents of the current state) with `v(u) = ṽ + a₁ (u − q̃)`
    /// on the nonlinear DOFs, i.e. `f(u) = g + T u`, `T = F_q + a₁ F_v`.
    /// The step equation `u − u_lin − (1+α) S f(u) = 0` is then linear:
    /// `u = J⁻¹ u_lin + J⁻¹(1+α)S g` with `J = I − (1+α) S T`, whose inverse
    /// products are kept while the operator and the tangents stay the same.
    /// Leaves `u` and `fb`; returns false when J is singular.
    fn affine_solve<const M: usize>(&mut self, op_idx: usize, c: Coef) -> bool {
        let n = self.model.n;
        let m = fixed_m::<M>(self.model.nl_dofs.len());
        if !self.affine_prepare::<M>(op_idx, c) {
            return false;
        }
        // g = f₀ − F_q u₀ + F_v (ṽ − a₁ q̃ − v₀) on the nonlinear DOFs
        // (slices of the known lengths: no bounds checks in the loops)
        let nl = &self.model.nl_dofs[..m];
        let (du, res, q0) = (&mut self.du[..m], &mut self.res[..m], &mut self.q_nl[..m]);
        for (b, &d) in nl.iter().enumerate() {
            du[b] = self.v_t[d] - c.a1c * self.q_t[d] - self.x[n + d];
            q0[b] = self.x[d];
        }
        let tangents = (&self.fq0[..m * m], &self.fv0[..m * m], &self.f0[..m]);
        let (u, fb) = (&mut self.u[..m], &mut self.fb[..m]);
        self.affine
            .step(tangents, (du, q0), &self.u_lin[..m], res, (u, fb));
        true
    }

    /// Earliest switching crossing fraction θ ∈ (0, 1) over a candidate
    /// sub-step of length `len` (needs `sw1` filled).
    fn earliest_crossing(&mut self, len: f64) -> Option<f64> {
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
                }
            }
        }
        best
    }

    /// Taylor drift over a very short sub-step τ (< 1e-3 Δt, local error
    /// O(τ³)): q₁ = q + q̇τ + ½q̈τ², q̇₁ = q̇ + q̈τ; forces at the end, and
    /// q̈₁ from the equilibrium with them (the grid step map assumes it; a
    /// force jump crossed in the drift would otherwise stay out of q̈).
    fn drift_substep(&mut self, tau: f64) {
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
    fn explicit_drift(&mut self, tau: f64, t1: f64) {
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
        let Some(ops) = self.drift.as_ref() else {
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
                for (ai, &mp) in acc.iter_mut().zip(&self.minv_p[b * n..(b + 1) * n]) {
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
    fn modal_drift(&mut self, tau: f64, t1: f64) {
        self.sw1_ready = false;
        self.xb_tangents = Tangents::None;
        let n = self.model.n;
        let m = self.model.nl_dofs.len();
        let (s0, c0) = self.sincos(self.t);
        let omega = self.model.omega;
        let Some(md) = self.modal.as_deref_mut() else {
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
            if let Some(md) = self.modal.as_deref() {
                md.candidate_energy_rows(&self.fb[..m], &mut self.xb);
            }
        }
        self.trace.clear();
    }

    /// Earliest switching crossing fraction on the explicit Taylor trajectory
    /// `q + q̇τ + ½q̈τ²`, `q̇ + q̈τ`, τ = θ·len: where a sub-step whose
    /// Newton failed would cross, and where a drift inside a lattice cell
    /// meets the surface.
    fn predicted_crossing(&mut self, len: f64) -> Option<f64> {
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
                }
            }
        }
        best
    }

    /// Bookkeeping for an accepted sub-step of length `len` (x → xb).
    fn accept(&mut self, len: f64, t_end: f64) {
        match self.model.nl_dofs.len() {
            2 => self.accept_m::<2>(len, t_end),
            3 => self.accept_m::<3>(len, t_end),
            4 => self.accept_m::<4>(len, t_end),
            _ => self.accept_m::<0>(len, t_end),
        }
    }

    fn accept_m<const M: usize>(&mut self, len: f64, t_end: f64) {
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
    fn accumulate_energy(&mut self, len: f64, t_end: f64) {
        let n = self.model.n;
        let (s0, c0) = self.sincos(self.t);
        let (s1, c1) = self.sincos(t_end);
        // displacement increment and mean velocity of each DOF read; the
        // modal propagator keeps the velocity rows only: the increment is
        // len·(q̇₀ + q̇₁)/2, the trapezoidal rule's own
        let modal = self.modal.is_some();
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
    fn commit_accept<const M: usize>(&mut self, len: f64, t_end: f64, affine: bool) {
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
        if let Some(md) = self.modal.as_deref_mut() {
            md.accept();
        }
        std::mem::swap(&mut self.sw0, &mut self.sw1);
        self.f_prev[..m].copy_from_slice(&self.f0[..m]);
        self.f_prev_len = len;
        self.f0[..m].copy_from_slice(&self.fb[..m]);
        self.t = t_end;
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
    pub fn step(&mut self) -> Result<(), TransientError> {
        self.advance()?;
        self.sync();
        Ok(())
    }

    /// [`Self::step`] without reconstructing the physical state under the
    /// modal propagator: only the nonlinear DOFs' displacements and
    /// velocities (and the energy integrals' rows) are current until
    /// [`Self::sync`] or [`Self::sync_rows`].
    pub(crate) fn advance(&mut self) -> Result<(), TransientError> {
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
        if self.drift.is_some() {
            self.walk_lattice(t_end)?;
        } else if !(self.affine_grid && self.affine_grid_step(t_end)) {
            self.walk(t_end, self.h, 0, true, 0)?;
        }
        self.k += 1;
        self.t = t_end;
        self.stats.steps += 1;
        if self.modal.is_none() {
            self.model.sync_physical(&self.x);
        }
        Ok(())
    }

    /// Reconstructs the whole physical state [q; q̇; q̈] from the modal
    /// coordinates (the accelerations from the equilibrium with the current
    /// forces); nothing to do for the physical propagator.
    pub(crate) fn sync(&mut self) {
        let Some(md) = self.modal.as_deref_mut() else {
            return;
        };
        let m = self.model.nl_dofs.len();
        md.state_rows(&self.f0[..m], None, &mut self.x);
        self.equilibrium_acceleration();
        if let Some(md) = self.modal.as_deref_mut() {
            md.accel_ok = true;
        }
        self.model.sync_physical(&self.x);
    }

    /// Reconstructs the rows `rows` of [q; q̇] only (modal propagator; the
    /// nonlinear DOFs' rows are always current).
    pub(crate) fn sync_rows(&mut self, rows: &[usize]) {
        if let Some(md) = self.modal.as_deref_mut() {
            let m = self.model.nl_dofs.len();
            md.state_rows(&self.f0[..m], Some(rows), &mut self.x);
        }
    }

    /// Modal propagator: an upper bound of max |q_i| of the current state
    /// without reconstructing it (NaN when the state is not finite);
    /// physical: NaN.
    pub(crate) fn q_bound(&mut self) -> f64 {
        let m = self.model.nl_dofs.len();
        self.modal
            .as_deref_mut()
            .map_or(f64::NAN, |md| md.q_bound(&self.f0[..m]))
    }

    /// Whether only the nonlinear DOFs' rows stay current between syncs.
    pub(crate) fn is_modal(&self) -> bool {
        self.modal.is_some()
    }

    /// Which linear propagator runs (see [`crate::Propagator`]).
    pub(crate) fn propagator(&self) -> &str {
        &self.propagator_note
    }

    /// One grid step on the lattice (see [`Self::step`]); needs the drift
    /// operators.
    fn walk_lattice(&mut self, t_end: f64) -> Result<(), TransientError> {
        let t_k = self.t;
        let cells_n = self.cells;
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
                    if let Some(theta) = self.predicted_crossing(len) {
                        let split = theta * len;
                        if split > ev_tol {
                            let tau = split - 0.5 * ev_tol;
                            let t1 = self.t + tau;
                            self.explicit_drift(tau, t1);
                            self.end_switching();
                            self.accept(tau, t1);
                            self.reinit_after_event(10.0 * ev_tol);
                            events_here += 1;
                            self.stats.events += 1;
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
                        if let Some(theta) = self.predicted_crossing(len) {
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

    /// Switching functions at the candidate end state `xb` into `sw1`.
    fn end_switching(&mut self) {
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

    /// Index in `ops` of the lattice operator for `cells`·Δt/`self.cells`
    /// (1 ≤ cells < `self.cells`), factorised on first use.
    fn lattice_op(&mut self, cells: u32) -> Result<usize, TransientError> {
        let slot = self.lattice_idx[cells as usize];
        if slot != 0 {
            return Ok(slot);
        }
        let (gamma, beta, alpha) = self.scheme;
        let len = self.h * cells as f64 / self.cells as f64;
        let op = StepOperator::grid(&self.model, len, gamma, beta, alpha)?;
        self.ops.push(op);
        let idx = self.ops.len() - 1;
        self.lattice_idx[cells as usize] = idx;
        Ok(idx)
    }

    /// The error for a Newton failure that step cutting could not cure.
    fn newton_failed(&self, fail: &NewtonFail, dt: f64, cuts: usize) -> TransientError {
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
    fn walk(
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
                    if let Some(theta) = self.predicted_crossing(window) {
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
            if let Some(md) = self.modal.as_deref_mut() {
                if !use_base {
                    md.set_scratch_length(try_len);
                }
            } else if !use_base
                && try_len >= 1e-3 * self.h
                && !self.ops[SCRATCH].refactor(&self.model, try_len)
            {
                return Err(TransientError::Singular {
                    what: format!("effective matrix K_eff at dt = {try_len:e} s"),
                });
            }
            // Sub-steps much shorter than Δt lose the acceleration to
            // cancellation in (q₁ − q̃)/(βh²): drift them with Taylor instead
            // (the modal step has no such cancellation).
            let drift = !use_base && try_len < 1e-3 * self.h && self.modal.is_none();
            let t1 = if try_len == rem {
                t_end
            } else {
                self.t + try_len
            };
            let result = if drift {
                self.drift_substep(try_len);
                Ok(0)
            } else {
                self.solve_substep(if use_base { BASE } else { SCRATCH }, t1)
            };
            match result {
                Err(fail) => {
                    // the aimed-short sub-step did not solve: no approach
                    aim = None;
                    if self.event_location && events_here < self.max_events {
                        self.ensure_nl_acceleration();
                        if let Some(theta) = self.predicted_crossing(try_len) {
                            let split = theta * try_len;
                            if split > ev_tol {
                                events_here += 1;
                                self.stats.events += 1;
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
                                        self.stats.events += 1;
                                    }
                                    if self.modal.is_some() && split > APPROACH_MIN * self.h {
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

    /// At a located switching point the force may jump (secant looseness,
    /// slip reversal): replace the start force by its one-sided limit on the
    /// side the motion is heading to, evaluated at the state advanced by `dt`
    /// along the trajectory (q + q̇ dt + ½q̈ dt², q̇ + q̈ dt), and update the
    /// acceleration consistently, a ← a + M⁻¹P (f⁺ − f⁻). For a continuous
    /// law the change is O(dt) ≈ 1e-5 Δt (rounding-level in practice).
    fn reinit_after_event(&mut self, dt: f64) {
        // the start forces change: the modal state must not be in form y
        // (whose meaning depends on them), even when its accelerations are
        // current (after a sync)
        if let Some(md) = self.modal.as_deref_mut() {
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
                for (ai, &mp) in acc.iter_mut().zip(&self.minv_p[b * n..(b + 1) * n]) {
                    *ai += mp * df;
                }
                self.f0[b] = self.fb[b];
            }
        }
    }

    /// Whether events are approached on the lattice with explicit drifts.
    pub fn uses_lattice(&self) -> bool {
        self.drift.is_some()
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

/// Where the lattice walk goes after a crossing located in cell `j` of a
/// sub-step from lattice point `pos`: `(target, cell_next, in_cell)`. A
/// later cell shortens the sub-step to end at its lattice point (the drift
/// through the cell follows); the current cell is drifted through at once.
/// `M` when it is nonzero (the caller dispatched on the number of
/// nonlinear DOFs, so loops over them unroll), else the runtime count `m`.
#[inline(always)]
fn fixed_m<const M: usize>(m: usize) -> usize {
    if M > 0 {
        debug_assert_eq!(M, m);
        M
    } else {
        m
    }
}

fn aim_at(j: u32, pos: u32, cells: u32) -> (u32, bool, bool) {
    if j > pos {
        (j, true, false)
    } else {
        (cells, false, true)
    }
}

/// Spectral radius of the state matrix `A = [0 I; B]` with `B = [−M⁻¹K | −M⁻¹C_Ω]`
/// (n × 2n, column-major) from faer's eigenvalues; NaN if they fail.
fn spectral_radius(neg_mkc: &[f64], n: usize) -> f64 {
    let a = faer::Mat::<f64>::from_fn(2 * n, 2 * n, |i, j| {
        if i < n {
            if j == n + i {
                1.0
            } else {
                0.0
            }
        } else {
            neg_mkc[(i - n) + j * n]
        }
    });
    match a.eigenvalues() {
        Ok(ev) => ev.iter().fold(0.0_f64, |r, l| r.max(l.norm())),
        Err(_) => f64::NAN,
    }
}

/// The modal propagator when `settings.propagator` and the model allow it,
/// with the summary's description of what runs.
fn choose_propagator(
    model: &LinearModel,
    elements: &[Box<dyn NonlinearElement>],
    settings: &TransientSettings,
    h: f64,
) -> Result<(Option<Box<ModalEngine>>, String), TransientError> {
    if settings.propagator == Propagator::Physical {
        return Ok((None, "physical (requested)".into()));
    }
    if settings.propagator == Propagator::Auto
        && settings.event_location
        && elements.iter().any(|e| e.has_force_jump())
    {
        return Ok((
            None,
            "physical (a force law jumps: its event lattice is the more accurate at the same step)"
                .into(),
        ));
    }
    let (gamma, beta, alpha) = settings.scheme.coefficients();
    let why_not = if !(gamma == 0.5 && beta == 0.25 && alpha == 0.0) {
        "the scheme is not average acceleration (γ = ½, β = ¼, α = 0)".to_string()
    } else if model.physical.is_some() {
        "a Craig–Bampton reduced model".to_string()
    } else {
        match ModalEngine::new(model, h, settings.energy_check) {
            Ok(md) => {
                let note = format!(
                    "modal ({} coordinates, eigenvector condition {:.1e})",
                    md.basis.nc, md.basis.condition
                );
                return Ok((Some(Box::new(md)), note));
            }
            Err(e) => e,
        }
    };
    if settings.propagator == Propagator::Modal {
        return Err(TransientError::InvalidSetting {
            field: "propagator",
            value: format!("modal ({why_not})"),
            allowed:
                "modal needs average acceleration, no reduction and a diagonalisable state matrix",
        });
    }
    Ok((None, format!("physical (modal not used: {why_not})")))
}

/// Widens the (min, max) of each output by its value `out` (f64::min/max
/// semantics: a NaN output is skipped).
#[inline]
fn widen(ext: &mut [(f64, f64)], out: &[f64]) {
    for (slot, &val) in ext.iter_mut().zip(out) {
        if val < slot.0 {
            slot.0 = val;
        }
        if val > slot.1 {
            slot.1 = val;
        }
    }
}

/// The grid prediction's velocities of the nonlinear DOFs `nl` from its
/// displacements `u_lin` by the trapezoidal rule, `ṽ = a₁(q̃ − q₀) − v₀`
/// (a₁ = 2/Δt; q₀, v₀ from the state `x` = [q; q̇; …] of n DOFs).
#[inline]
fn grid_velocities(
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
