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
//! - [`campbell`]: modes followed across speed by shape (MAC) and frequency
//!   continuity, with the step refined where the MAC drops;
//!   [`campbell_with_criticals`] adds the crossings of those tracks;
//! - [`critical_speeds`]: crossings ω_d(Ω) = kΩ by bracketing and Brent, for the
//!   damped and the [`undamped`] system;
//! - [`unbalance_response`], [`harmonic_response`], [`forced_response`]: steady
//!   harmonic response (complex solve per speed);
//! - [`static_deflection`]: K u = gravity and support reactions.
//!
//! ```
//! use rotordyn_linear::{critical_speeds, modal, Linearization, Whirl};
//! use std::f64::consts::PI;
//! let model = rotordyn_model::presets::get("paper-ross").unwrap();
//! let sys = rotordyn_fe::assemble(&model).unwrap();
//! let omega = 4500.0 * PI / 30.0; // rad/s
//! let res = modal(&sys, omega, Linearization::Closed).unwrap();
//! // ROSS (shared reference): 75.0267 Hz backward, 75.0360 Hz forward.
//! assert!((res.modes[0].wd_hz - 75.0267).abs() < 1e-3);
//! assert_eq!(res.modes[0].whirl, Whirl::Backward);
//! assert_eq!(res.modes[1].whirl, Whirl::Forward);
//! let cs = critical_speeds(&sys, (100.0, 1000.0), Linearization::Closed, 1).unwrap();
//! assert!(!cs.undamped.is_empty());
//! ```
//!
//! # Conventions
//!
//! - Frequencies in results are in Hz (modal modes also in rad/s and in cycles
//!   per minute, `wd_rpm` = 60·f_d), speeds in rad/s with an rpm copy.
//! - Whirl: forward = the orbit turns with the spin (x → y); decided by the forward
//!   share Σ|X+iY|² / (Σ|X+iY|² + Σ|X−iY|²) of the shaft translations.
//! - Phase lag: response behind the force of a phase-0 unbalance, degrees in
//!   [0, 360): x(t) = A_x cos(Ωt − lag_x), y(t) = A_y sin(Ωt − lag_y).
//! - Repeated roots (isotropic rotor at rest) are split into their
//!   maximal-forward and maximal-backward members, flagged `degenerate`.
//!
//! # Eigen-solver routes
//!
//! Conservative systems (C(Ω) = 0, Ω·G = 0, symmetric K and M: an undamped
//! rotor at rest, or one without gyroscopic terms) are solved as the symmetric
//! K–M problem (roots ±i√μ, damping exactly 0); everything else as the
//! state-space problem with faer's real Schur, run under a time limit
//! ([`default_time_limit`]) with an unblocked, residual-checked retry, because
//! faer 0.24's blocked real Schur can loop forever on exactly repeated roots.
//! [`ModalSolver::last_method`] tells which route a solve took;
//! [`EigenOptions`] switches the symmetric route off or sets the limit.
//!
//! # Errors
//!
//! One enum, [`LinearError`]: a massless DOF (no state-space form), a singular
//! static stiffness (free-free rotor), an undamped resonance hit exactly,
//! malformed systems, out-of-range parameters. No function panics on user data.
//!
//! # Performance
//!
//! Measured with `benches/campbell.rs` (release, 2 shared cores, load ≈ 4): one
//! modal solve of the paper rotor with 32 elements (133 DOFs, a 266 × 266 real
//! eigenproblem with eigenvectors) 34 ms; a 100-speed Campbell diagram
//! (0–10000 rpm, 8 tracks) 3.2 s. The speeds are solved in parallel (rayon), the
//! MAC matching is sequential. Critical speeds cost one such grid (81 speeds by
//! default) per system (damped and undamped) plus ~10 solves per crossing.
//! [`campbell_with_criticals`] (the `campbell` command's markers) instead
//! brackets the crossings on the diagram's own tracks and adds only the ~10
//! solves per crossing (refined in parallel): measured on the 32-element paper
//! rotor, 100 speeds, 8 tracks, whole `rotordyn campbell` process 13.7 s →
//! 5.4 s wall, 6.4 → 2.5 s CPU on a 2-core machine under load ≈ 8 (the tracks'
//! ~100 eigen-solves of ~25 ms each are what remains).

mod campbell;
mod complex;
mod critical;
mod eig;
mod eig_guard;
mod eig_sym;
mod error;
mod harmonic;
mod modal;
mod operators;
mod root;
mod shape;
mod statics;
mod tracking;
mod whirl;

pub use campbell::{campbell, campbell_with_criticals, CampbellResult, CampbellTrack};
pub use complex::ComplexValue;
pub use critical::{
    critical_speeds, critical_speeds_with, CriticalOptions, CriticalSpeed, CriticalSpeedsResult,
    MAX_RESIDUAL,
};
pub use eig::{EigenMethod, EigenOptions};
pub use eig_guard::{default_time_limit, RESIDUAL_MAX as EIGEN_RESIDUAL_MAX};
pub use error::LinearError;
pub use faer::c64;
pub use harmonic::{
    forced_response, harmonic_response, orbit, synchronous_force, unbalance_force,
    unbalance_response, NodeResponse, UnbalanceResult,
};
pub use modal::{
    log_dec, modal, ModalResult, ModalSolver, Mode, NodeShape, OverdampedRoot, DEGENERATE_REL_TOL,
    OVERDAMPED_ZETA,
};
pub use operators::undamped;
pub use rotordyn_fe::Linearization;
pub use shape::signed_major_axis;
pub use statics::{
    static_deflection, static_deflection_under, StaticResult, SupportReaction, STATIC_RCOND_MIN,
};
pub use tracking::{MAC_REFINE, MAX_REFINE_DEPTH};
pub use whirl::{Whirl, MIXED_BAND};
