//! Measured-signal files for `analyze` and `bands`, chosen by extension:
//! `.parquet` / `.pq` (float64 or float32 columns, by name as in CSV), `.npy`
//! (a float64 or float32 array: 1-D is one channel, 2-D has one row per
//! sample and one column per channel; columns are named by their 0-based
//! index, `0`, `1`, …, so a time axis is given with `--time 0` or the rate
//! with `--fs`), anything else CSV. The column rules are the CSV ones
//! (`rotordyn_signals::csv_signal`).

use crate::error::{CliError, CliResult};
use rotordyn_signals::columnar::{read_signal_columns, ColumnValues};
use rotordyn_signals::csv_signal::{read_signal_csv_path, CsvOptions, SignalTable};
use std::path::Path;

/// The file formats a signal can come in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SignalFormat {
    /// Text with a header line.
    Csv,
    /// Apache Parquet.
    Parquet,
    /// NumPy `.npy`.
    Npy,
}

impl SignalFormat {
    /// The format of `path` by its extension (case-insensitive).
    pub fn of(path: &Path) -> SignalFormat {
        let ext = path
            .extension()
            .map(|e| e.to_string_lossy().to_ascii_lowercase());
        match ext.as_deref() {
            Some("parquet" | "pq") => SignalFormat::Parquet,
            Some("npy") => SignalFormat::Npy,
            _ => SignalFormat::Csv,
        }
    }
}

/// Reads a measured record from `path` in the format its extension names.
/// Errors name the file.
pub fn read_signal(path: &Path, opts: &CsvOptions) -> CliResult<SignalTable> {
    let named = |e: String| CliError::input(format!("{}: {e}", path.display()));
    let columns = match SignalFormat::of(path) {
        SignalFormat::Csv => {
            return read_signal_csv_path(path, opts).map_err(|e| named(e.to_string()))
        }
        SignalFormat::Parquet => {
            let cols = rotordyn_io::read_parquet_floats(path)
                .map_err(|e| CliError::input(e.to_string()))?;
            cols.into_iter()
                .map(|c| {
                    let v = match c.values {
                        Ok(v) => ColumnValues::F64(v),
                        Err(type_name) => ColumnValues::Other {
                            type_name,
                            len: c.len,
                        },
                    };
                    (c.name, v)
                })
                .collect()
        }
        SignalFormat::Npy => {
            let a = rotordyn_io::read_npy(path).map_err(|e| CliError::input(e.to_string()))?;
            npy_columns(a).map_err(named)?
        }
    };
    let format = match SignalFormat::of(path) {
        SignalFormat::Npy => ".npy",
        _ => "Parquet",
    };
    read_signal_columns(format, columns, opts).map_err(|e| named(e.to_string()))
}

/// The channels of a 1-D or 2-D array, named `0`, `1`, … .
fn npy_columns(a: rotordyn_io::NpyArray) -> Result<Vec<(String, ColumnValues)>, String> {
    let (rows, cols) = match a.shape[..] {
        [n] => (n, 1),
        [r, c] => (r, c),
        _ => {
            return Err(format!(
                ".npy: shape {:?}: a signal array is 1-D (one channel) or 2-D (rows = samples, columns = channels)",
                a.shape
            ))
        }
    };
    Ok((0..cols)
        .map(|j| {
            let v: Vec<f64> = (0..rows).map(|i| a.data[i * cols + j]).collect();
            (j.to_string(), ColumnValues::F64(v))
        })
        .collect())
}
