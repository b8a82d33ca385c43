//! Measured signals from columns already read from a binary file (Parquet,
//! `.npy`): the column choice, time axis, tachometer and revolution rules of
//! [`crate::csv_signal`], applied to named columns of numbers instead of text
//! cells, so that the same record saved as CSV, Parquet or `.npy` reads to the
//! same [`SignalTable`] (the same f64 values: CSV written with
//! round-trip digits parses back to the bits).
//!
//! A column is numeric when it holds floats ([`ColumnValues::F64`]; a reader
//! widens float32 exactly); any other type ([`ColumnValues::Other`]) can be
//! neither time nor signal nor tachometer, like a text column of a CSV file.
//! Every used value must be finite (a NaN or an infinity is an error naming
//! its row). Errors are [`SignalError::ColumnInput`], rows counted from 0.

use crate::columns::{check_headers, choose, finish, for_columns, Samples};
use crate::csv_signal::{CsvOptions, SignalTable};
use crate::error::{Result, SignalError};

/// The values of one column.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnValues {
    /// Floating-point samples (float64, or float32 widened exactly).
    F64(Vec<f64>),
    /// A column of another type (named for errors: `Utf8`, `Int64`…) and its length.
    Other {
        /// Type name as the file gives it.
        type_name: String,
        /// Number of rows.
        len: usize,
    },
}

impl ColumnValues {
    fn len(&self) -> usize {
        match self {
            ColumnValues::F64(v) => v.len(),
            ColumnValues::Other { len, .. } => *len,
        }
    }
}

/// Reads a measured record from named columns of equal length; `format`
/// (`Parquet`, `.npy`) words the errors. Options as for CSV
/// ([`CsvOptions::delimiter`] is unused).
pub fn read_signal_columns(
    format: &'static str,
    columns: Vec<(String, ColumnValues)>,
    opts: &CsvOptions,
) -> Result<SignalTable> {
    read(format, columns, opts).map_err(|e| for_columns(format, e))
}

fn read(
    format: &'static str,
    columns: Vec<(String, ColumnValues)>,
    opts: &CsvOptions,
) -> Result<SignalTable> {
    let headers: Vec<String> = columns.iter().map(|(n, _)| n.clone()).collect();
    check_headers(&headers)?;
    let rows = columns.first().map_or(0, |(_, v)| v.len());
    if let Some((name, v)) = columns.iter().find(|(_, v)| v.len() != rows) {
        return Err(SignalError::ColumnInput {
            format,
            message: format!(
                "column '{name}' has {} rows, the first column {rows}",
                v.len()
            ),
        });
    }
    if rows == 0 {
        return Err(SignalError::CsvEmpty {
            detail: "columns but no rows",
        });
    }
    let first_numeric = |c: usize| match &columns[c].1 {
        ColumnValues::F64(v) => v[0].is_finite(),
        ColumnValues::Other { .. } => false,
    };
    let not_numeric = |c: usize, row: usize| -> SignalError {
        let value = match &columns[c].1 {
            ColumnValues::F64(v) => format!("{}", v[row]),
            ColumnValues::Other { type_name, .. } => format!("a {type_name} value"),
        };
        SignalError::CsvNotNumeric {
            line: row as u64,
            column: c + 1,
            name: headers[c].clone(),
            value,
        }
    };
    let ch = choose(
        &headers,
        &first_numeric,
        &|c| {
            if first_numeric(c) {
                Ok(())
            } else {
                Err(not_numeric(c, 0))
            }
        },
        opts,
    )?;
    // the used columns, checked finite, in the order the CSV reader parses them
    let used = |c: usize| -> Result<Vec<f64>> {
        match &columns[c].1 {
            ColumnValues::F64(v) => match v.iter().position(|x| !x.is_finite()) {
                Some(row) => Err(not_numeric(c, row)),
                None => Ok(v.clone()),
            },
            ColumnValues::Other { .. } => Err(not_numeric(c, 0)),
        }
    };
    // a signal column may hold NaN (a missing sample) when gaps are filled
    let signal = |c: usize| -> Result<Vec<f64>> {
        match &columns[c].1 {
            ColumnValues::F64(v) if opts.max_gap > 0 => {
                match v.iter().position(|x| x.is_infinite()) {
                    Some(row) => Err(not_numeric(c, row)),
                    None => Ok(v.clone()),
                }
            }
            _ => used(c),
        }
    };
    let x = signal(ch.x)?;
    let y = ch.y.map(signal).transpose()?;
    let t = ch
        .time
        .map(|c| used(c).map(|v| v.into_iter().map(|s| s * ch.time_scale).collect()))
        .transpose()?;
    let tach = ch.tach.map(used).transpose()?;
    finish(headers, &ch, Samples { x, y, t, tach }, &|i| i as u64, opts)
}
