//! The crate's single error type.
//!
//! Every variant carries the offending value and, where one exists, the allowed
//! range, so that a CLI can print it verbatim.

use thiserror::Error;

/// Shorthand for `Result<T, WaveletError>`.
pub type Result<T> = std::result::Result<T, WaveletError>;

/// Everything that can go wrong in `rotordyn-wavelet`. No function of this crate
/// panics on user input; it returns one of these instead.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum WaveletError {
    /// The wavelet name is not one this crate knows.
    #[error("unknown wavelet `{name}`; allowed: `haar`, `db1` .. `db45` (exact table), `db46` .. `db{max_computed}` (computed in f64)")]
    UnknownWavelet {
        /// The name as given.
        name: String,
        /// Largest Daubechies order accepted through the f64 fallback.
        max_computed: usize,
    },
    /// A Daubechies order outside the supported range.
    #[error("Daubechies order N = {n} is outside 1..={max}")]
    DaubechiesOrder {
        /// Requested number of vanishing moments.
        n: usize,
        /// Largest supported order.
        max: usize,
    },
    /// A user filter has an unusable length.
    #[error(
        "filter `{name}` has {len} taps; an orthogonal scaling filter needs an even length >= 2"
    )]
    FilterLength {
        /// Wavelet name.
        name: String,
        /// Number of taps given.
        len: usize,
    },
    /// A user filter contains NaN or infinity.
    #[error("filter `{name}` tap {index} is not finite ({value})")]
    NonFiniteTap {
        /// Wavelet name.
        name: String,
        /// Index of the first bad tap.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// A user filter fails an orthonormality condition.
    #[error("filter `{name}` is not an orthonormal scaling filter: {condition} is off by {error:e} (tolerance {tolerance:e}); rec_lo must satisfy sum h[n] h[n+2k] = delta_k and sum h = sqrt(2) (MATLAB Lo_R / pywt rec_lo normalisation; MATLAB dbwavf output must be multiplied by sqrt(2))")]
    NotOrthogonal {
        /// Wavelet name.
        name: String,
        /// Which condition failed, e.g. `sum h[n] h[n+2*1]`.
        condition: String,
        /// Absolute error of that condition.
        error: f64,
        /// Tolerance that was applied.
        tolerance: f64,
    },
    /// An extension-mode name this crate does not implement.
    #[error("unknown extension mode `{name}`; allowed: `symmetric` (`sym`, default), `periodization` (`per`), `zero` (`zpd`)")]
    UnknownMode {
        /// The name as given.
        name: String,
    },
    /// A band-order name this crate does not know.
    #[error(
        "unknown band order `{name}`; allowed: `frequency` (`freq`, default), `natural` (`paley`)"
    )]
    UnknownOrder {
        /// The name as given.
        name: String,
    },
    /// Resampling factors so large that the filter (20·max(up, down) + 1 taps)
    /// would not fit in memory sensibly.
    #[error(
        "resampling factors up = {up}, down = {down} (after gcd reduction) exceed the limit {max}"
    )]
    FactorTooLarge {
        /// Interpolation factor.
        up: usize,
        /// Decimation factor.
        down: usize,
        /// Largest allowed factor.
        max: usize,
    },
    /// The resampled record would not fit in memory.
    #[error("resampled output of {len} samples cannot be allocated")]
    OutputTooLarge {
        /// Requested output length.
        len: usize,
    },
    /// Decomposition level zero was requested.
    #[error("decomposition level must be >= 1, got 0")]
    LevelZero,
    /// The level asks for more bands than the signal has samples.
    #[error("level {level} is too deep for a signal of {n} samples: the maximum level is {max_level} (2^level <= n)")]
    LevelTooDeep {
        /// Requested level.
        level: usize,
        /// Signal length.
        n: usize,
        /// Largest allowed level, floor(log2(n)).
        max_level: usize,
    },
    /// A sampling rate (or other rate) is not finite and positive.
    #[error("`{field}` = {value} Hz must be finite and > 0")]
    InvalidRate {
        /// Which argument, e.g. `fs_hz`.
        field: &'static str,
        /// Its value.
        value: f64,
    },
    /// The input signal has no samples.
    #[error("the signal `{field}` is empty")]
    EmptySignal {
        /// Which argument.
        field: &'static str,
    },
    /// The input signal contains NaN or infinity.
    #[error("sample {index} of `{field}` is not finite ({value})")]
    NonFiniteSample {
        /// Which argument.
        field: &'static str,
        /// Index of the first bad sample.
        index: usize,
        /// Its value.
        value: f64,
    },
    /// All samples are zero: band ratios E_b / sum E are 0/0.
    #[error(
        "the signal has zero energy ({n} samples, all zero): band energy ratios are undefined"
    )]
    ZeroEnergy {
        /// Signal length.
        n: usize,
    },
    /// Two coefficient arrays that must match in length do not.
    #[error("length mismatch: `{field}` has {got} values, expected {expected}")]
    LengthMismatch {
        /// Which argument.
        field: &'static str,
        /// Its length.
        got: usize,
        /// The required length.
        expected: usize,
    },
    /// Up/down factors of zero.
    #[error("resampling factors must be >= 1, got up = {up}, down = {down}")]
    InvalidFactors {
        /// Interpolation factor.
        up: usize,
        /// Decimation factor.
        down: usize,
    },
    /// `fs_out / fs_in` has no rational approximation p/q within the tolerance.
    #[error("rate ratio fs_out/fs_in = {fs_out_hz}/{fs_in_hz} = {ratio} has no approximation p/q with max(p, q) <= {max_factor} within relative {rel_tol:e}")]
    UnapproximableRatio {
        /// Input rate in Hz.
        fs_in_hz: f64,
        /// Output rate in Hz.
        fs_out_hz: f64,
        /// The ratio to approximate.
        ratio: f64,
        /// Largest allowed factor.
        max_factor: usize,
        /// Relative tolerance.
        rel_tol: f64,
    },
    /// A frequency outside [0, fs/2].
    #[error("frequency `{field}` = {f_hz} Hz is outside [0, fs/2 = {nyquist_hz}] Hz")]
    FrequencyOutOfRange {
        /// Which quantity, e.g. `2X`.
        field: &'static str,
        /// The frequency in Hz.
        f_hz: f64,
        /// Nyquist frequency in Hz.
        nyquist_hz: f64,
    },
    /// A speed or harmonic order that is not finite and positive.
    #[error("`{field}` = {value} must be finite and > 0")]
    InvalidParameter {
        /// Which argument.
        field: &'static str,
        /// Its value.
        value: f64,
    },
}

/// Checks that a signal is non-empty and finite.
pub(crate) fn check_signal(x: &[f64], field: &'static str) -> Result<()> {
    if x.is_empty() {
        return Err(WaveletError::EmptySignal { field });
    }
    if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(WaveletError::NonFiniteSample {
            field,
            index,
            value,
        });
    }
    Ok(())
}

/// Checks that a rate is finite and strictly positive.
pub(crate) fn check_rate(value: f64, field: &'static str) -> Result<()> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(WaveletError::InvalidRate { field, value })
    }
}
