//! Linear rotordynamics of an assembled [`RotorSystem`](rotordyn_fe::RotorSystem):
//! modal analysis, Campbell diagram, critical speeds, unbalance response and
//! static deflection.
//!
//! Equation (SI units, Ω in rad/s, positive from x to y; DOFs per shaft node
//! `[x, y, rx, ry]`):
//!
//! ```text
//! M q̈ + (C(Ω) + Ω G) q̇ + K(Ω) q = F
//! ```
//!
//! Nonlinear elements enter through their tangent at a stated state
//! ([`Linearization`]: `closed` = looseness support on its foundation, kf3, the
//! default; `open` = kf2); rub contacts with clearance contribute nothing. Every
//! result records the linearisation it used.
//!
//! # Usage
//!
//! - [`modal`] / [`ModalSolver`]: eigenvalues, frequencies (Hz), damping ratio,
//!   log decrement, whirl and shapes at one speed;
//! - [`campbell`]: modes followed across speed by shape (MAC);
//! - [`critical_speeds`]: crossings ω_d(Ω) = kΩ by bracketing and Brent, for the
//!   damped and the [`undamped`] system;
//! - [`unbalance_response`], [`harmonic_response`], [`forced_response`]: steady
//!   harmonic response (complex solve per speed);
//! - [`static_deflection`]: K u = gravity and support reactions.

mod campbell;
mod complex;
mod critical;
mod eig;
mod error;
mod harmonic;
mod modal;
mod operators;
mod root;
mod statics;
mod whirl;

pub use campbell::{campbell, CampbellResult, CampbellTrack};
pub use complex::ComplexValue;
pub use critical::{
    critical_speeds, critical_speeds_with, CriticalOptions, CriticalSpeed, CriticalSpeedsResult,
};
pub use error::LinearError;
pub use faer::c64;
pub use harmonic::{
    forced_response, harmonic_response, orbit, unbalance_force, unbalance_response, NodeResponse,
    UnbalanceResult,
};
pub use modal::{
    log_dec, modal, ModalResult, ModalSolver, Mode, NodeShape, OverdampedRoot, DEGENERATE_REL_TOL,
    OVERDAMPED_ZETA,
};
pub use operators::undamped;
pub use rotordyn_fe::Linearization;
pub use statics::{
    static_deflection, static_deflection_under, StaticResult, SupportReaction, STATIC_RCOND_MIN,
};
pub use whirl::{Whirl, MIXED_BAND};
