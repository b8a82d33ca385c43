//! # rotordyn-transient
//!
//! Nonlinear transient response of rotor-bearing systems:
//!
//! ```text
//! M q̈ + (C + ΩG) q̇ + K q = F_unb(t) + F_grav + F_nl(q, q̇, t)
//! ```
//!
//! integrated with implicit Newmark-β (default average acceleration) or
//! HHT-α, full Newton on the nonlinear forces, event location at the
//! elements' switching surfaces and step cutting on Newton failure.
//!
//! ## Usage
//!
//! Build a [`rotordyn_fe::RotorSystem`] (assembly crate), pick
//! [`TransientSettings`] and call [`simulate`] (or see the engine's layers
//! below); the [`TimeResponse`] holds the
//! probes, Poincaré samples, solver statistics, energy balance, and a
//! divergence diagnosis when the run had to stop.
//!
//! ## Engine: plan, state, observers
//!
//! [`simulate`] is three layers a caller can also use one by one:
//!
//! - a [`Plan`] — the prepared linear model at one speed, M's factors,
//!   the event lattice's drift operators and the modal basis (built once,
//!   immutable, shared through an `Arc`: the Lyapunov pair, the Δt/2 twin
//!   and any other run at the same speed pay the set-up once;
//!   [`simulate_with_plan`], [`lyapunov_with_plan`]);
//! - an [`Integrator`] made from it ([`Integrator::with_plan`]) that steps
//!   the grid: [`Integrator::step`] returns a [`StepOutcome`] (sub-steps,
//!   located crossings with their element, surface and time in
//!   [`Integrator::events`], cuts, Newton iterations); its state is a value,
//!   [`Integrator::checkpoint`] / [`Integrator::restore`], so a period can be
//!   integrated again from a corrected start (shooting) bit-reproducibly;
//! - the driver [`observe::drive`] with observers ([`observe`]: probe
//!   recording, Poincaré sampling, divergence watch, whirl tracking) over
//!   any [`observe::Stepper`], not only this integrator.
//!
//! ## Elements
//!
//! Fault forces implement [`NonlinearElement`] ([`LoosenessElement`],
//! [`RubElement`]); [`elements_from_faults`] builds them from the system's
//! `FaultSpec`s. The solver knows nothing else about them.
//!
//! ## Performance
//!
//! Two linear propagators solve the same Newmark equations
//! ([`TransientSettings::propagator`], [`Propagator`]); the run's summary
//! says which one ran.
//!
//! - **Modal** (default wherever it applies: average acceleration, no
//!   reduction, eigenvector condition ≤ 1e9). Average acceleration is the
//!   trapezoidal rule on `ẋ = A x + B u`; in the eigenvector coordinates of
//!   A (one complex coordinate per mode pair, `modal`) every coordinate
//!   steps on its own, `z₁ = μ z₀ + κ (w₀ + w₁)`, for any step length. A grid
//!   step is one pass over the n_c ≈ n coordinates (AVX2, packed data) and
//!   2m dot products for the nonlinear DOFs' linear prediction; the end
//!   force enters through the m × m matrix S only (the state is kept as
//!   `y = z − κ w(P f)`). Event sub-steps of any length cost n_c complex
//!   divisions, no factorisation; the implicit sub-step aimed at a located
//!   crossing ends 2e-3 of its length short of it and an explicit
//!   second-order Taylor drift of the modal state covers the rest. The physical state outside the nonlinear
//!   DOFs is reconstructed only when it is read (recorded probes, once per
//!   period, at the end); the energy integrals read only the velocity rows
//!   of the dampers and unbalances. Set-up: one real eigen-decomposition
//!   of the 2n × 2n state matrix (0.8 ms at 21 DOF, 11 ms at 69, 44 ms at
//!   133).
//! - **Physical**: the effective matrix is factorised once per run; a grid
//!   step is one dense n × (2n + m + 5) product (the step map with the start
//!   acceleration eliminated) plus the solve on the m nonlinear DOFs
//!   (Woodbury/Schur correction). Events are approached on a lattice of
//!   16–128 cells per step whose sub-step operators are factorised once
//!   each, with an explicit central-difference drift inside the crossing's
//!   cell when it is stable (else event sub-steps refactorise K_eff as a
//!   band in reverse Cuthill–McKee order). Used for HHT-α, general Newmark
//!   β, Craig–Bampton models and ill-conditioned eigenvector matrices.
//!
//! Both: while every element is affine on its current branch
//! ([`NonlinearElement::affine_on_state`]: looseness always, rub while free)
//! the Newton solve is one m × m linear solve with the current tangents;
//! otherwise full Newton (backtracking, time-extrapolated start). No
//! allocation in the step loop; SIMD kernels without fused multiply–add, so
//! the same bits on every CPU (a test checks the AVX2 kernel against the
//! portable one bit for bit).
//!
//! Measured (`cargo bench -p rotordyn-transient --bench newmark`: paper
//! preset at 4500 rpm, k_r = 5e6 N/m, 20 revolutions from a warm contact
//! state, one core of the 2-core VM, each iteration including the run's
//! set-up), steps/s:
//!
//! | DOF | steps/rev | events + energy (default) | events, no energy (sweeps) | no events | physical propagator (default settings) |
//! |-----|-----|--------|--------|--------|--------|
//! | 21  | 1024 | 1.19 M | 1.68 M | 2.25 M | 1.11 M |
//! | 21  | 256  | 538 k  | 668 k  | 1.52 M | 612 k  |
//! | 69  | 1024 | 543 k  | 732 k  | 909 k  | 278 k  |
//! | 69  | 256  | 193 k  | 231 k  | 366 k  | 70 k   |
//! | 133 | 1024 | 246 k  | 294 k  | 325 k  | 72 k   |
//! | 133 | 256  | 80 k   | 86 k   | 104 k  | 22 k   |
//!
//! Without set-up a plain step costs 0.44 µs at 21 DOF, 0.63 µs at 69 and
//! 1.0 µs at 133: ≈ 0.35 µs of nonlinear-DOF work (Newton or affine solve,
//! switching functions, state codes, output extrema, divergence watch) plus
//! ≈ 5 ns per modal coordinate. A located crossing (≈ 30 per revolution
//! here) costs two extra implicit sub-steps and a drift; at 256 steps/rev on
//! 21 DOF the physical lattice is still a little faster with the energy
//! integrals on (612 k vs 538 k). The 3 M steps/s target of the issue is not
//! met (2.25 M without event location, 1.68 M with it and without the
//! energy integrals, 1.19 M with both).

//! ## Modal reduction for large meshes
//!
//! [`TransientSettings::reduction`] = `Some(N)` integrates a Craig–Bampton
//! model instead of the full one ([`reduction`]): the nonlinear elements'
//! DOFs and the bearing dampers' DOFs are kept physically (m_b boundary
//! DOFs, with their static constraint modes), the rest is represented by
//! the N lowest fixed-interface normal modes of K(Ω), M (boundary clamped,
//! undamped, computed once at the run's Ω). The reduced matrices TᵀMT,
//! Tᵀ(C + ΩG)T, TᵀKT and forces TᵀF go through the same step operators.
//! The elements see their physical DOFs exactly; probes, Poincaré samples,
//! the final state, the divergence diagnosis and the energy balance are
//! physical (q, q̇, q̈ = T η, η̇, η̈ after every step); a `Start::State` is
//! projected onto the basis. Approximated: interior dynamics above the
//! retained modes (kept only statically), and damping / gyroscopic
//! coupling outside the basis.
//!
//! Accuracy check (test `accuracy_check_133_dof_20_modes`): paper preset
//! with 32 shaft elements (133 DOF), 4500 rpm, rub k_r = 5e6 N/m, N = 20
//! (29 coordinates, modes 97 Hz … 4.0 kHz), 60 revolutions from rest at 256
//! steps/rev, the last 10 compared with the full model: the orbits of disk 2
//! (the rub node) and disk 1 agree within 4.2e-4 of the orbit amplitude,
//! the pedestal y within 7.4e-3 of its amplitude, the Poincaré points within
//! 1.4e-3, the largest rub force within 0.1 %. Each is at most ~2× the full
//! model's own change from Δt to Δt/2 (pedestal: a quarter of it). With
//! N = n − m_b the run reproduces the full one to the solver's noise floor
//! (≈ 5e-8 of the amplitude for displacements here: the chattering pedestal
//! amplifies rounding). Keeping only the 3 nonlinear DOFs (without the
//! bearing dampers) would leave a 17 % error in the linear unbalance response
//! even with 60 modes: heavy concentrated dampers on interior DOFs are why
//! they are kept.
//!
//! ## Conventions
//!
//! SI units, Ω in rad/s positive from x to y; forces positive along the DOF.
//! Element names: `looseness@node6.y`, `rub@node4`; probe names `node4.x`,
//! `node4.x.vel`, `rub@node4.normal_force`, `rub@node4.state`.

pub(crate) mod band;
pub mod continuation;
pub(crate) mod dense;
pub mod elements;
mod error;
pub(crate) mod events;
mod integrator;
mod lyapunov;
pub(crate) mod modal;
pub(crate) mod model;
pub mod observe;
pub(crate) mod operator;
pub mod reduction;
pub mod reference;
mod response;
mod settings;
pub mod shooting;
mod simulate;

pub use continuation::{
    continue_branch, BifurcationKind, BifurcationPoint, Branch, BranchPoint, ContinuationSettings,
    ForcedProblem,
};
pub use elements::{
    elements_from_faults, ElementWindow, ForceJump, LoosenessElement, NonlinearElement, OutputSpec,
    RubElement, ValidityBreach,
};
pub use error::TransientError;
pub use integrator::{Checkpoint, Integrator, LocatedEvent, Plan, StepOutcome};
pub use lyapunov::{lyapunov_two_trajectory, lyapunov_with_plan, LyapunovResult, LyapunovSettings};
pub use reduction::{CraigBampton, ReductionSummary};
pub use reference::{ReferenceIntegrator, ReferenceSettings, ReferenceStats};
pub use response::{
    Divergence, EnergyBalance, OutputExtremum, PoincareSection, ProbeSeries, StateTime,
    StateVector, Summary, SurfaceStats, TimeResponse,
};
pub use settings::{
    NewtonSettings, Probe, ProbeQuantity, Propagator, Scheme, Start, TransientSettings,
};
pub use shooting::{
    linear_steady_state, shoot, CriticalType, Floquet, Jacobian, PeriodMap, PeriodicOrbit,
    ShootingError, ShootingSettings,
};
pub use simulate::{simulate, simulate_reference, simulate_with_elements, simulate_with_plan};
