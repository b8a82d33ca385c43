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
//! loop; event sub-steps refactorise K_eff in place (faer LU, preallocated).
//!
//! Measured (`benches/newmark.rs`, paper preset at 4500 rpm, k_r = 5e6,
//! 256 steps/rev, one shared core, release): without event location and
//! energy balance ≈ 0.55–0.67 M steps/s at 21 DOF, 0.17 M at 69 DOF,
//! 0.037 M at 133 DOF; with the defaults (event location on: the pedestal
//! chatters across y = 0 and y = δ ≈ 140 times per revolution, each event
//! refactorising twice or three times) 0.15 M, 0.022 M and 0.0056 M steps/s.
//! The 3 M steps/s target is not met: at 21 DOF the step is dominated by
//! per-step overhead (Newton bookkeeping, element calls, output extrema),
//! not by the n × 3n product.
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
pub(crate) mod model;
pub(crate) mod operator;
mod response;
mod settings;
mod simulate;

pub use elements::{
    elements_from_faults, LoosenessElement, NonlinearElement, OutputSpec, RubElement,
};
pub use error::TransientError;
pub use integrator::Integrator;
pub use lyapunov::{lyapunov_two_trajectory, LyapunovResult, LyapunovSettings};
pub use response::{
    Divergence, EnergyBalance, OutputExtremum, PoincareSection, ProbeSeries, StateTime,
    StateVector, Summary, TimeResponse,
};
pub use settings::{NewtonSettings, Probe, ProbeQuantity, Scheme, Start, TransientSettings};
pub use simulate::{simulate, simulate_with_elements};
