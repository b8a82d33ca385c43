//! The one error type of `rotordyn-signals`.
//!
//! Every variant carries the context needed to fix the input: the argument or
//! CSV field, the offending value and the allowed range; CSV errors carry the
//! 1-based line number (as an editor shows it, the header being line 1) and the
//! 1-based column number and name.

use thiserror::Error;

/// Errors of the signal-analysis layer. No function of this crate panics on
/// user data; every invalid input is reported through one of these variants.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum SignalError {
    /// A numeric argument is outside its allowed range (or not finite).
    #[error("invalid {name} = {value}: allowed {allowed}")]
    InvalidArgument {
        /// Name of the argument (e.g. `fs_hz`).
        name: &'static str,
        /// The value that was passed.
        value: f64,
        /// Human-readable allowed range.
        allowed: &'static str,
    },
    /// A series is too short for the requested operation.
    #[error("{what}: {found} samples/points given, at least {needed} needed")]
    TooShort {
        /// What was being computed.
        what: &'static str,
        /// Length that was given.
        found: usize,
        /// Minimum length.
        needed: usize,
    },
    /// Two series that must have equal length do not.
    #[error("{what}: lengths differ ({a} vs {b})")]
    LengthMismatch {
        /// What was being computed.
        what: &'static str,
        /// First length.
        a: usize,
        /// Second length.
        b: usize,
    },
    /// A series contains a NaN or infinite sample.
    #[error("{what}: non-finite sample at index {index}")]
    NonFinite {
        /// Which series.
        what: &'static str,
        /// 0-based sample index.
        index: usize,
    },
    /// The record covers fewer revolutions than needed.
    #[error("record covers {revolutions:.3} revolutions; at least {needed} are needed")]
    TooFewRevolutions {
        /// Number of revolutions in the record.
        revolutions: f64,
        /// Minimum number.
        needed: usize,
    },
    /// The CSV input has no header or no data rows.
    #[error("CSV input is empty: {detail}")]
    CsvEmpty {
        /// What is missing (header / data rows).
        detail: &'static str,
    },
    /// A CSV data row has a different number of fields than the header.
    #[error("CSV line {line}: {found} fields, header has {expected}")]
    CsvRagged {
        /// 1-based line number.
        line: u64,
        /// Number of header fields.
        expected: usize,
        /// Number of fields found on this line.
        found: usize,
    },
    /// A CSV cell of a used column does not parse as a finite number.
    #[error("CSV line {line}, column {column} ('{name}'): '{value}' is not a finite number")]
    CsvNotNumeric {
        /// 1-based line number.
        line: u64,
        /// 1-based column number.
        column: usize,
        /// Header name of the column.
        name: String,
        /// The cell text.
        value: String,
    },
    /// A named column does not exist in the header.
    #[error("CSV: no column named '{name}' (line 1 has: {available})")]
    CsvMissingColumn {
        /// The requested name.
        name: String,
        /// Comma-separated list of header names.
        available: String,
    },
    /// Two header cells carry the same name (case-insensitive): a column
    /// chosen by name would be ambiguous.
    #[error("CSV: line 1, columns {first} and {second}: duplicate column name '{name}'")]
    CsvDuplicateColumn {
        /// The repeated name.
        name: String,
        /// 1-based column of the first occurrence.
        first: usize,
        /// 1-based column of the repetition.
        second: usize,
    },
    /// The CSV has no usable signal column.
    #[error("CSV: {detail}")]
    CsvNoSignal {
        /// Explanation.
        detail: String,
    },
    /// No time column and no sampling rate.
    #[error("no time column (a header such as `time`, `t [s]`, `Time (s)` or `time [ms]`) among: {columns}; give the sampling rate (--fs HZ) or name the time column (--time COL)")]
    CsvNoTime {
        /// Comma-separated list of header names.
        columns: String,
    },
    /// A time header with a unit that is not a time unit.
    #[error("CSV column {column} ('{name}'): unit `{unit}` is not a time unit (allowed: s, ms, us or µs, ns, min)")]
    CsvTimeUnit {
        /// 1-based column number.
        column: usize,
        /// Header name.
        name: String,
        /// The unit as written.
        unit: String,
    },
    /// A column chosen as a signal is the time axis (or has a time header).
    #[error("CSV column {column} ('{name}') is a time axis and cannot be the {role} signal; choose another column")]
    CsvTimeAsSignal {
        /// `x` or `y`.
        role: &'static str,
        /// 1-based column number.
        column: usize,
        /// Header name.
        name: String,
    },
    /// The time column is not strictly increasing or not uniformly sampled.
    #[error("CSV line {line}, column {column} ('{name}'): {detail}")]
    CsvBadTime {
        /// 1-based line number.
        line: u64,
        /// 1-based column number.
        column: usize,
        /// Header name of the time column.
        name: String,
        /// What is wrong.
        detail: String,
    },
    /// Missing signal samples that cannot be filled (too long a run, or at an
    /// end of the record; see `CsvOptions::max_gap`).
    #[error("CSV line {line}, column {column} ('{name}'): {detail}")]
    CsvGap {
        /// 1-based line of the first missing sample.
        line: u64,
        /// 1-based column number.
        column: usize,
        /// Header name of the column.
        name: String,
        /// What is wrong.
        detail: String,
    },
    /// Low-level CSV parse or I/O failure (bad UTF-8, unreadable file).
    #[error("CSV read error{}: {message}", line.map(|l| format!(" at line {l}")).unwrap_or_default())]
    CsvIo {
        /// 1-based line, when known.
        line: Option<u64>,
        /// Underlying message.
        message: String,
    },
    /// A Parquet or `.npy` signal file whose columns cannot be used: the
    /// checks of the CSV variants, worded for columns and (0-based) rows.
    #[error("{format}: {message}")]
    ColumnInput {
        /// `Parquet` or `.npy`.
        format: &'static str,
        /// What is wrong, naming the column and row.
        message: String,
    },
}

/// Result alias of this crate.
pub type Result<T> = std::result::Result<T, SignalError>;

/// Checks that `v` is finite and strictly positive.
pub(crate) fn check_positive(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SignalError::InvalidArgument {
            name,
            value: v,
            allowed: "finite and > 0",
        })
    }
}

/// Checks that every sample of `x` is finite.
pub(crate) fn check_finite(what: &'static str, x: &[f64]) -> Result<()> {
    match x.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(SignalError::NonFinite { what, index }),
        None => Ok(()),
    }
}
