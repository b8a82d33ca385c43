//! Measured signals from CSV files.
//!
//! Format: a header line with column names, then one row per sample, numeric cells
//! (comma separated by default; blank lines and lines starting with `#` are
//! skipped). Column choice:
//!
//! - time: the column named by [`CsvOptions::time_column`], else the first column
//!   whose header names a time axis ([`time_header`]): `time` (any case) or `t`,
//!   alone or with a unit as `time_s`, `t [s]`, `Time (s)`, `time [ms]` — s, ms,
//!   µs (`us`), ns or min, converted to seconds; `time` with any other unit in
//!   brackets is an error naming it. The time must increase strictly and
//!   uniformly (each step within 1 % of the mean step), and gives
//!   f_s = (N − 1)/(t_{N−1} − t_0). Without a time column, [`CsvOptions::fs_hz`]
//!   is required; when both exist `fs_hz` wins.
//! - signals: the named x/y columns, else columns named `x` and `y`, else the first
//!   numeric column (numeric in the first data row) and its partner (`node4.y [m]`
//!   for `node4.x [m]`, as in a run's `probes.csv`) or the next numeric column,
//!   leaving out the tachometer column and every column with a time header. y is
//!   optional (a single-channel record). A time column is never a signal: naming
//!   it as x or y is an error.
//! - tachometer / key-phasor (optional, named): a pulse train with one rising edge
//!   per revolution; the edges ([`crate::poincare::tach_instants`]) give the
//!   once-per-revolution instants and the mean running speed. Otherwise the running
//!   speed comes from [`CsvOptions::rev_hz`] (may be absent: then no revolution check).
//!
//! Errors carry the 1-based line (header = line 1) and 1-based column: ragged rows,
//! non-numeric cells in a used column, empty input, missing named column, bad time
//! axis, f_s ≤ 0, and a record shorter than `min_revolutions` (default 2).

use crate::columns::{check_headers, choose, finish, Samples};
use crate::error::{Result, SignalError};
use crate::poincare::{phased_instants, uniform_instants};
use serde::{Deserialize, Serialize};
use std::io::Read;
use std::path::Path;

/// Options of [`read_signal_csv`].
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CsvOptions {
    /// Name of the x column (None: `x` or the first numeric signal column).
    pub x_column: Option<String>,
    /// Name of the y column (None: `y` or the second numeric signal column).
    pub y_column: Option<String>,
    /// Name of the time column (None: the first time header, see [`time_header`]);
    /// in seconds unless its header carries a unit (`time [ms]`).
    pub time_column: Option<String>,
    /// Name of the tachometer column (None: no tachometer).
    pub tach_column: Option<String>,
    /// Sampling frequency, Hz (required without a time column).
    pub fs_hz: Option<f64>,
    /// Running speed, Hz (used without a tachometer).
    pub rev_hz: Option<f64>,
    /// Tachometer threshold (None: midpoint of its range).
    pub tach_threshold: Option<f64>,
    /// Field delimiter (default b',').
    pub delimiter: u8,
    /// Minimum number of revolutions in the record (default 2).
    pub min_revolutions: usize,
    /// Longest run of missing signal samples (empty or NaN cells of the x
    /// and y columns) filled by linear interpolation between its neighbours
    /// (default 0: a missing sample is an error). A longer gap, or one at the
    /// record's start or end, is an error naming its line.
    pub max_gap: usize,
}

impl Default for CsvOptions {
    fn default() -> Self {
        Self {
            x_column: None,
            y_column: None,
            time_column: None,
            tach_column: None,
            fs_hz: None,
            rev_hz: None,
            tach_threshold: None,
            delimiter: b',',
            min_revolutions: 2,
            max_gap: 0,
        }
    }
}

/// A measured record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SignalTable {
    /// Header names as read.
    pub headers: Vec<String>,
    /// Name of the x column.
    pub x_name: String,
    /// x samples, signal units.
    pub x: Vec<f64>,
    /// Name of the y column, if any.
    pub y_name: Option<String>,
    /// y samples, if any.
    pub y: Option<Vec<f64>>,
    /// Time column, s, if any.
    pub time_s: Option<Vec<f64>>,
    /// Sampling frequency, Hz.
    pub fs_hz: f64,
    /// Tachometer rising edges, s from the first sample, if a tachometer was read.
    pub tach_edges_s: Option<Vec<f64>>,
    /// Running speed, Hz (mean over the tachometer edges, or as given).
    pub rev_hz: Option<f64>,
    /// Number of revolutions covered (complete revolutions between edges with a
    /// tachometer, N f_rev / f_s otherwise).
    pub revolutions: Option<f64>,
    /// Missing signal samples filled ([`CsvOptions::max_gap`]): (samples, gaps).
    #[serde(default)]
    pub filled: (usize, usize),
}

impl SignalTable {
    /// Once-per-revolution instants (s from the first sample) at shaft phase `phase` ∈
    /// [0, 1) revolutions: between tachometer edges when available, else uniform at the
    /// given running speed from t = 0. Empty when the running speed is unknown.
    pub fn revolution_instants(&self, phase: f64) -> Vec<f64> {
        if let Some(e) = &self.tach_edges_s {
            return phased_instants(e, phase);
        }
        match self.rev_hz {
            Some(r) => {
                uniform_instants(self.x.len(), self.fs_hz, r, 0.0, phase).unwrap_or_default()
            }
            None => Vec::new(),
        }
    }
}

/// What a column header says about time: `None` when it does not name a time axis;
/// `Some(Ok(scale))` when it does, `scale` being seconds per unit of its values;
/// `Some(Err(unit))` when it is `time` with a unit in brackets or parentheses that is
/// not a time unit (`time [h]`: an error to report, not a signal to analyse).
///
/// Time axes are `time` (case-insensitive) and `t` (lower case: `T` is often a
/// temperature or a torque), alone (seconds) or with a unit: `t [s]`, `Time (s)`,
/// `time [ms]`, `t (us)`, or `time_s`, `t_ms` (after an underscore known units only:
/// `t_1` is not time). Units: `s`, `sec`, `seconds`; `ms`; `us`, `µs`, `μs`; `ns`;
/// `min`. `t [°C]` is not a time axis.
///
/// ```
/// use rotordyn_signals::csv_signal::time_header;
/// assert_eq!(time_header("t [s]"), Some(Ok(1.0)));
/// assert_eq!(time_header("Time (ms)"), Some(Ok(1e-3)));
/// assert_eq!(time_header("time_s"), Some(Ok(1.0)));
/// assert_eq!(time_header("time [h]"), Some(Err("h".to_string())));
/// assert_eq!(time_header("node4.x [m]"), None);
/// assert_eq!(time_header("T [°C]"), None);
/// assert_eq!(time_header("t_1"), None);
/// ```
pub fn time_header(header: &str) -> Option<std::result::Result<f64, String>> {
    let h = header.trim();
    let is_time = |b: &str| b.trim().eq_ignore_ascii_case("time");
    let is_base = |b: &str| is_time(b) || b.trim() == "t";
    let scale = |u: &str| -> Option<f64> {
        match u.trim() {
            "s" | "sec" | "secs" | "second" | "seconds" => Some(1.0),
            "ms" | "msec" => Some(1e-3),
            "us" | "µs" | "μs" | "usec" => Some(1e-6),
            "ns" => Some(1e-9),
            "min" => Some(60.0),
            _ => None,
        }
    };
    if is_base(h) {
        return Some(Ok(1.0));
    }
    // `base [unit]`, `base (unit)`: an explicit unit
    for (open, close) in [('[', ']'), ('(', ')')] {
        if let (Some(i), true) = (h.find(open), h.ends_with(close)) {
            let base = &h[..i];
            let unit = &h[i + open.len_utf8()..h.len() - close.len_utf8()];
            return match scale(unit) {
                Some(k) if is_base(base) => Some(Ok(k)),
                None if is_time(base) => Some(Err(unit.trim().to_string())),
                _ => None,
            };
        }
    }
    // `base_unit`: known units only
    let (b, u) = h.split_once('_')?;
    scale(u).filter(|_| is_base(b)).map(Ok)
}

/// A cell's number: the cell trimmed of surrounding (Unicode) whitespace, as
/// the CSV reader's `Trim::All` would, then parsed; finite values only.
fn parse_cell(cell: &str, line: u64, col: usize, headers: &[String]) -> Result<f64> {
    let cell = cell.trim();
    match cell.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(SignalError::CsvNotNumeric {
            line,
            column: col + 1,
            name: headers.get(col).cloned().unwrap_or_default(),
            value: cell.to_string(),
        }),
    }
}

/// Reads a measured record from a CSV file at `path`. See [`read_signal_csv`].
pub fn read_signal_csv_path(path: impl AsRef<Path>, opts: &CsvOptions) -> Result<SignalTable> {
    let f = std::fs::File::open(path.as_ref()).map_err(|e| SignalError::CsvIo {
        line: None,
        message: format!("{}: {e}", path.as_ref().display()),
    })?;
    read_signal_csv(f, opts)
}

/// Reads a measured record from any reader (see module doc for format, column choice
/// and errors).
///
/// One pass over the rows with a single reused record (no allocation per row):
/// the columns are chosen from the header and the first row, then each row's
/// used cells are parsed straight into the sample vectors. The errors are those
/// of reading every row first: a malformed row anywhere (ragged, invalid UTF-8)
/// wins over a bad column choice, which wins over the first unparsable cell.
pub fn read_signal_csv<R: Read>(reader: R, opts: &CsvOptions) -> Result<SignalTable> {
    // Fields are trimmed when parsed (`parse_cell`), not by the reader: its
    // `Trim::All` rebuilds every record (two allocations per row).
    let mut rdr = csv::ReaderBuilder::new()
        .has_headers(true)
        .flexible(true)
        .trim(csv::Trim::Headers)
        .comment(Some(b'#'))
        .delimiter(opts.delimiter)
        .buffer_capacity(1 << 16)
        .from_reader(reader);
    let io_err = |e: csv::Error| SignalError::CsvIo {
        line: e.position().map(|p| p.line()),
        message: e.to_string(),
    };
    let headers: Vec<String> = rdr
        .headers()
        .map_err(io_err)?
        .iter()
        .map(str::to_string)
        .collect();
    check_headers(&headers)?;
    let mut rec = csv::StringRecord::new();
    // reads the next row into `rec`: Ok(Some(line)), Ok(None) at the end
    let mut next = |rec: &mut csv::StringRecord| -> Result<Option<u64>> {
        if !rdr.read_record(rec).map_err(io_err)? {
            return Ok(None);
        }
        let line = rec.position().map(|p| p.line()).unwrap_or(0);
        if rec.len() != headers.len() {
            return Err(SignalError::CsvRagged {
                line,
                expected: headers.len(),
                found: rec.len(),
            });
        }
        Ok(Some(line))
    };
    let Some(first_line) = next(&mut rec)? else {
        return Err(SignalError::CsvEmpty {
            detail: "header but no data rows",
        });
    };
    let choice = choose(
        &headers,
        &|c| {
            rec.get(c)
                .is_some_and(|s| s.trim().parse::<f64>().is_ok_and(f64::is_finite))
        },
        &|c| parse_cell(rec.get(c).unwrap_or(""), first_line, c, &headers).map(|_| ()),
        opts,
    );
    let (mut x, mut y, mut t, mut tach) = (Vec::new(), None, None, None);
    let mut lines: Vec<u64> = Vec::new();
    // the first unparsable cell; reported once every row has been read
    let mut bad_cell: Option<SignalError> = None;
    if let Ok(ch) = &choice {
        y = ch.y.map(|_| Vec::new());
        t = ch.time.map(|_| Vec::new());
        tach = ch.tach.map(|_| Vec::new());
    }
    let mut line = Some(first_line);
    while let Some(l) = line {
        if let (Ok(ch), None) = (&choice, &bad_cell) {
            let mut row = || -> Result<()> {
                let cell = |c: usize| parse_cell(rec.get(c).unwrap_or(""), l, c, &headers);
                // a signal cell may be missing (empty or NaN) when gaps are filled
                let signal = |c: usize| {
                    let text = rec.get(c).unwrap_or("").trim();
                    if opts.max_gap > 0 && (text.is_empty() || text.eq_ignore_ascii_case("nan")) {
                        Ok(f64::NAN)
                    } else {
                        cell(c)
                    }
                };
                let vx = signal(ch.x)?;
                let vy = ch.y.map(signal).transpose()?;
                let vt = ch.time.map(cell).transpose()?;
                let vk = ch.tach.map(cell).transpose()?;
                x.push(vx);
                if let (Some(v), Some(s)) = (vy, y.as_mut()) {
                    s.push(v);
                }
                if let (Some(v), Some(s)) = (vt, t.as_mut()) {
                    s.push(v * ch.time_scale);
                }
                if let (Some(v), Some(s)) = (vk, tach.as_mut()) {
                    s.push(v);
                }
                lines.push(l);
                Ok(())
            };
            if let Err(e) = row() {
                bad_cell = Some(e);
            }
        }
        line = next(&mut rec)?;
    }
    let ch = choice?;
    if let Some(e) = bad_cell {
        return Err(e);
    }
    let samples = Samples { x, y, t, tach };
    finish(headers, &ch, samples, &|i| lines[i], opts)
}
