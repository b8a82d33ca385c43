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
//! dense n × 3n product (the step-transition map) plus Newton on the m
//! nonlinear DOFs only (Woodbury/Schur correction). No allocation in the step
//! loop. Event sub-steps refactorise K_eff in place as a band: the FE
//! matrices are reordered once by reverse Cuthill–McKee (bandwidth 14 for the
//! paper shaft line with its pedestal border), so a refactorisation costs
//! O(n·b²) instead of O(n³). When the band is narrow enough (≈ 130 DOF and
//! up) the grid step also uses the banded factors (O(n·b) per step instead
//! of the dense 3n² map). Dense kernels are dispatched at run time to AVX2
//! without fused multiply–add: the same bits on every CPU.
//!
//! Measured (paper preset at 4500 rpm, k_r = 5e6, 256 steps/rev, 20
//! revolutions from a warm contact state, one core of a loaded 2-core VM,
//! CPU time, best of 3; before → after this revision's kernels):
//!
//! | DOF | no event location | event location (default) |
//! |-----|-------------------|--------------------------|
//! | 21  | 0.72 M → 0.75 M steps/s | 0.155 M → 0.175 M steps/s |
//! | 69  | 0.24 M → 0.26 M | 23 k → 47 k |
//! | 133 | 78 k → 100 k | 6.4 k → 23 k |
//!
//! The 3 M steps/s target is not met. At 21 DOF the plain step (≈ 1.3 µs)
//! is dominated by per-step overhead (Newton bookkeeping on m = 3, virtual
//! element calls, output extrema), not by the n × 3n product; with events
//! the pedestal crosses y = 0 and y = δ ≈ 140 times per revolution and each
//! crossing costs two or three small refactorisations (≈ 8 µs per event).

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
pub use settings::{NewtonSettings, Probe, ProbeQuantity, Scheme, Start, TransientSettings};
pub use simulate::{simulate, simulate_with_elements};
