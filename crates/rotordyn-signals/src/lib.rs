//! # rotordyn-signals — diagnosis signals and motion classification
//!
//! Works on plain `&[f64]` series (displacements from the transient solver or measured
//! probes) and returns plain `serde` results:
//!
//! - [`spectrum`]: one-sided amplitude spectrum in true amplitude units, windows,
//!   order table (1X, 2X, 3X, ½X, ⅓X, ¼X, any k/m).
//! - [`waveform`]: local peaks, "alternating high and low peaks" measures.
//! - [`orbit`]: orbit shape — best-fit ellipse residual, clipping/flatness index.
//! - [`poincare`]: once-per-revolution sections (exact indices or interpolation).
//! - [`chaos`]: Gottwald–Melbourne 0-1 test, largest Lyapunov exponent (Rosenstein,
//!   or a two-trajectory estimate from the caller).
//! - [`classify`]: period-n / quasi-periodic / chaos / undetermined verdict with the
//!   numbers behind it, and verdict comparison at Δt vs Δt/2.
//! - [`csv_signal`]: measured signals from CSV (with tachometer), with line/column errors.
//! - [`analyze`]: the bundle of all of the above for one observation point.
//!
//! Units: time in s, frequencies in Hz (f_rev = running speed in rev/s), phases in rad,
//! amplitudes in the units of the signal.

pub mod analyze;
pub mod chaos;
pub mod classify;
pub mod csv_signal;
pub mod error;
pub mod orbit;
pub mod poincare;
pub mod rng;
pub mod spectrum;
pub mod waveform;

pub use error::{Result, SignalError};
