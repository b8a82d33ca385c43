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
//! [`TransientSettings`] and call [`simulate`]; the [`TimeResponse`] holds the
//! probes, Poincaré samples, solver statistics, energy balance, and a
//! divergence diagnosis when the run had to stop.
//!
//! ## Elements
//!
//! Fault forces implement [`NonlinearElement`] ([`LoosenessElement`],
//! [`RubElement`]); [`elements_from_faults`] builds them from the system's
//! `FaultSpec`s. The solver knows nothing else about them.
//!
//! ## Performance
//!
//! The linear effective matrix is factorised once per run; a step costs one
//! dense n × 3n product (the step-transition map) plus the solve on the m
//! nonlinear DOFs only (Woodbury/Schur correction). While every element is
//! affine on its current branch ([`NonlinearElement::affine_on_state`]:
//! looseness always, rub while free) that solve is one m × m linear solve
//! with the current tangents, without evaluating the elements; otherwise
//! full Newton (with backtracking and a time-extrapolated start). Events are
//! approached on a lattice of 16–128 cells per step whose sub-step
//! operators are factorised once each; the last approach to the switching
//! surface inside one cell is an explicit central-difference drift, used
//! when it is stable for the fastest eigenvalue of the linear model (else
//! event sub-steps refactorise K_eff as a band in reverse Cuthill–McKee
//! order, O(n·b²)). From ≈ 130 DOF the grid step uses banded factors
//! (O(n·b) instead of 3n²). No allocation in the step loop after the
//! lattice operators are built. Dense kernels are dispatched at run time to
//! AVX2 without fused multiply–add: the same bits on every CPU.
//!
//! Measured (`cargo bench --bench newmark`: paper preset at 4500 rpm,
//! k_r = 5e6, 20 revolutions from a warm contact state, one core of a
//! shared 2-core VM), steps/s:
//!
//! | DOF | steps/rev | event location (default) | no event location |
//! |-----|-----------|--------------------------|-------------------|
//! | 21  | 1024 | 0.79 M | 1.20 M |
//! | 21  | 256  | 0.49 M | 1.00 M |
//! | 69  | 1024 | 224 k  | 309 k  |
//! | 69  | 256  | 61 k   | 287 k  |
//! | 133 | 1024 | 74 k   | 105 k  |
//! | 133 | 256  | 23 k   | 105 k  |
//!
//! (Previous revision at 21 DOF: 0.50 M / 0.78 M at 1024 and 0.17 M /
//! 0.75 M at 256 steps/rev.) The 3 M steps/s target is not met: a plain
//! 21-DOF step costs ≈ 0.8 µs, ≈ 30 % of it the step-map product, the rest
//! Newton bookkeeping on m = 3, element outputs for the summary and the
//! divergence watch.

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
pub(crate) mod dense;
pub mod elements;
mod error;
pub(crate) mod events;
mod integrator;
mod lyapunov;
pub(crate) mod modal;
pub(crate) mod model;
pub(crate) mod operator;
pub mod reduction;
mod response;
mod settings;
mod simulate;

pub use elements::{
    elements_from_faults, LoosenessElement, NonlinearElement, OutputSpec, RubElement,
};
pub use error::TransientError;
pub use integrator::Integrator;
pub use lyapunov::{lyapunov_two_trajectory, LyapunovResult, LyapunovSettings};
pub use reduction::{CraigBampton, ReductionSummary};
pub use response::{
    Divergence, EnergyBalance, OutputExtremum, PoincareSection, ProbeSeries, StateTime,
    StateVector, Summary, TimeResponse,
};
pub use settings::{
    NewtonSettings, Probe, ProbeQuantity, Propagator, Scheme, Start, TransientSettings,
};
pub use simulate::{simulate, simulate_with_elements};
