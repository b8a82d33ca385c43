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
//! - [`csv_signal`]: measured signals from CSV (with tachometer), with line/column errors;
//!   [`columnar`]: the same from columns already read (Parquet, `.npy`).
//! - [`analyze`]: the bundle of all of the above for one observation point.
//!
//! Units: time in s, frequencies in Hz (f_rev = running speed in rev/s), phases in rad,
//! amplitudes in the units of the signal (peak, not RMS).
//!
//! ## Usage
//!
//! ```
//! use rotordyn_signals::analyze::{analyze, AnalyzeOptions};
//! use rotordyn_signals::classify::Motion;
//! use rotordyn_signals::spectrum::Order;
//!
//! // a simulated steady state: 128 steps per revolution at 75 Hz, 120 revolutions,
//! // period-2 motion (a ½X component)
//! let (spr, rev_hz) = (128usize, 75.0);
//! let th = |i: usize| std::f64::consts::TAU * i as f64 / spr as f64;
//! let y: Vec<f64> = (0..120 * spr).map(|i| th(i).cos() + 0.3 * (th(i) / 2.0).cos()).collect();
//! let x: Vec<f64> = (0..120 * spr).map(|i| th(i).sin()).collect();
//! let a = analyze(&x, &y, rev_hz * spr as f64, rev_hz, &AnalyzeOptions::default()).unwrap();
//! assert_eq!(a.classification.verdict, Motion::Period(2));
//! assert_eq!(a.classification.verdict.to_string(), "period-2");
//! let half = a.y.orders.get(Order::new(1, 2)).unwrap();
//! assert!((half.amplitude - 0.3).abs() < 1e-9);
//! ```
//!
//! ## Normalization
//!
//! Spectra are one-sided with amplitude correction: a cosine of amplitude A reads A
//! on its bin (rectangular window on coherent records, exactly; Hann/flat-top with
//! the window's coherent gain removed). Phases are those of A cos(2πft + φ) with t = 0
//! at the first analysed sample.
//!
//! ## Determinism
//!
//! No randomness except the 0-1 test's frequencies, drawn from a seeded SplitMix64
//! ([`rng`]); no threads, no clocks: the same input gives the same numbers bit for bit.
//!
//! ## For the simulator (rotordyn-transient) and the CLI
//!
//! - Pass the steady-state part of the run (transient discarded) with an integer
//!   number of steps per revolution: the section then takes exact samples and the
//!   spectrum is coherent. Pass the velocity through
//!   [`analyze::AnalysisExtras::velocity`] for a (y, ẏ) section.
//! - Tie [`classify::ClassifyOptions::rel_tol`] to the integration accuracy (e.g. the
//!   change of the section between Δt and Δt/2) and compare the two verdicts with
//!   [`classify::compare_verdicts`].
//! - A two-trajectory Lyapunov estimate goes in
//!   [`analyze::AnalysisExtras::lyapunov`] ([`chaos::LyapunovExponent::two_trajectory`]
//!   or [`chaos::lyapunov_from_renormalisations`]); Rosenstein is then skipped.

pub mod analyze;
pub mod certificate;
pub mod chaos;
pub mod classify;
pub mod columnar;
mod columns;
pub mod csv_signal;
pub mod error;
pub mod invariant_curve;
pub mod measured;
pub mod orbit;
pub mod poincare;
pub mod rng;
pub mod spectrum;
pub mod waveform;

pub use error::{Result, SignalError};
