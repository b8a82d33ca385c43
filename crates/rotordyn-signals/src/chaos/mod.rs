//! Tests for chaos: the Gottwald–Melbourne 0-1 test and the largest Lyapunov exponent.
//!
//! - [`zero_one`]: K ≈ 0 for regular (periodic or quasi-periodic) series, K ≈ 1 for
//!   chaotic ones; apply it to a non-oversampled series such as a Poincaré section.
//! - [`lyapunov`]: Rosenstein's method on a delay embedding of a measured series, and
//!   the wrapper for a two-trajectory (Benettin) estimate computed by a simulator.
//! - [`embedding`]: delay embedding and the choice of delay (first zero of the
//!   autocorrelation, first minimum of the mutual information).

pub mod embedding;
pub mod lyapunov;
pub mod zero_one;

pub use embedding::{delay_by_autocorrelation, delay_by_mutual_information, DelayChoice};
pub use lyapunov::{
    lyapunov_from_renormalisations, rosenstein, LyapunovExponent, LyapunovMethod,
    RosensteinOptions, RosensteinResult,
};
pub use zero_one::{zero_one_test, ZeroOneOptions, ZeroOneResult};
